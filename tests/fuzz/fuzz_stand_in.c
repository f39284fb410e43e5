/* The scene harnesses' stand-ins for mesh import and image files: see
 * fuzz_common.h. Linked only into the harnesses built with
 * -Wl,--wrap=srt_scene_add_mesh_file,--wrap=srt_scene_add_texture. */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#include "fuzz_common.h"

#ifndef FUZZ_MESH_DIR
#define FUZZ_MESH_DIR "tests/fuzz/meshes"
#endif

/* The stand-in's list: the mesh files of the folder, each at most 16 KB
 * so that one input's import stays well under a millisecond. */
#define MAX_MESHES 64
#define MAX_MESH_BYTES 16384
static char mesh_names[MAX_MESHES][64];
static int nmeshes = -1; /* -1: not read yet */
static unsigned long stand_in_calls;
static bool real_meshes;

const char *fuzz_mesh_dir(void)
{
	const char *d = getenv("SRT_FUZZ_MESH_DIR");
	return d && *d ? d : FUZZ_MESH_DIR;
}

static bool mesh_extension(const char *name)
{
	static const char *const ext[] = {".obj", ".ply", ".off", ".stl"};
	const char *dot = strrchr(name, '.');
	for (size_t k = 0; dot && k < sizeof ext / sizeof ext[0]; k++)
		if (!strcasecmp(dot, ext[k]))
			return true;
	return false;
}

static void read_mesh_names(void)
{
	nmeshes = 0;
	DIR *d = opendir(fuzz_mesh_dir());
	if (!d) {
		fprintf(stderr, "fuzz: cannot open the mesh folder %s\n", fuzz_mesh_dir());
		abort();
	}
	for (struct dirent *e; (e = readdir(d)) && nmeshes < MAX_MESHES;) {
		char full[4096];
		struct stat st;
		snprintf(full, sizeof full, "%s/%s", fuzz_mesh_dir(), e->d_name);
		if (strlen(e->d_name) < sizeof mesh_names[0] && mesh_extension(e->d_name) &&
		    stat(full, &st) == 0 && S_ISREG(st.st_mode) && st.st_size <= MAX_MESH_BYTES)
			strcpy(mesh_names[nmeshes++], e->d_name);
	}
	closedir(d);
	if (nmeshes == 0) {
		fprintf(stderr, "fuzz: no meshes in %s\n", fuzz_mesh_dir());
		abort();
	}
}

int __real_srt_scene_add_mesh_file(struct srt_scene *s, const char *path, int material,
				   const struct srt_pivot *pivot, struct srt_error *err);

int __wrap_srt_scene_add_mesh_file(struct srt_scene *s, const char *path, int material,
				   const struct srt_pivot *pivot, struct srt_error *err)
{
	stand_in_calls++;
	if (nmeshes < 0)
		read_mesh_names();
	const char *slash = path ? strrchr(path, '/') : NULL;
	const char *base = slash ? slash + 1 : path;
	for (int k = 0; base && k < nmeshes; k++) {
		if (strcmp(base, mesh_names[k]) != 0)
			continue;
		if (!real_meshes)
			return srt_scene_add_sphere(s, (struct srt_vec3){0, 0, 0}, 1, material,
						    pivot, err);
		char full[4096];
		snprintf(full, sizeof full, "%s/%s", fuzz_mesh_dir(), mesh_names[k]);
		return __real_srt_scene_add_mesh_file(s, full, material, pivot, err);
	}
	if (err) {
		*err = (struct srt_error){.code = SRT_ERR_IO};
		snprintf(err->message, sizeof err->message,
			 "%s: cannot open mesh file: not one of the fuzz meshes", path ? path : "");
	}
	return -1;
}

/* The image files of the folder (each at most 16 KB: a decode, in its
 * child, of a millisecond or so), which fuzzed image textures may name. */
#define MAX_IMAGES 32
static char image_names[MAX_IMAGES][64];
static int nimages = -1;
static unsigned long texture_calls;

static bool image_extension(const char *name)
{
	static const char *const ext[] = {".png", ".jpg", ".jpeg", ".hdr", ".ppm", ".bmp",
					  ".tga", ".gif"};
	const char *dot = strrchr(name, '.');
	for (size_t k = 0; dot && k < sizeof ext / sizeof ext[0]; k++)
		if (!strcasecmp(dot, ext[k]))
			return true;
	return false;
}

static void read_image_names(void)
{
	nimages = 0;
	DIR *d = opendir(fuzz_mesh_dir());
	if (!d)
		return;
	for (struct dirent *e; (e = readdir(d)) && nimages < MAX_IMAGES;) {
		char full[4096];
		struct stat st;
		snprintf(full, sizeof full, "%s/%s", fuzz_mesh_dir(), e->d_name);
		if (strlen(e->d_name) < sizeof image_names[0] && image_extension(e->d_name) &&
		    stat(full, &st) == 0 && S_ISREG(st.st_mode) && st.st_size <= MAX_MESH_BYTES)
			strcpy(image_names[nimages++], e->d_name);
	}
	closedir(d);
}

int __real_srt_scene_add_texture(struct srt_scene *s, const struct srt_texture *tex,
				 struct srt_error *err);

/* An image whose file's last component names one of the folder's images
 * is decoded for real (the isolated decoder, the cache, the limits); any
 * other path becomes one that does not exist, so that the texture code
 * (its error, or its fallback and warning) runs as for a missing file
 * without a fuzzed path opening anything on the machine. Patterns pass
 * unchanged. */
int __wrap_srt_scene_add_texture(struct srt_scene *s, const struct srt_texture *tex,
				 struct srt_error *err)
{
	texture_calls++;
	if (!tex || tex->pattern != SRT_PATTERN_IMAGE || !tex->path)
		return __real_srt_scene_add_texture(s, tex, err);
	if (nimages < 0)
		read_image_names();
	const char *slash = strrchr(tex->path, '/');
	const char *base = slash ? slash + 1 : tex->path;
	char full[4096];
	snprintf(full, sizeof full, "/nonexistent/fuzz-image");
	for (int k = 0; k < nimages; k++)
		if (!strcmp(base, image_names[k]))
			snprintf(full, sizeof full, "%s/%s", fuzz_mesh_dir(), image_names[k]);
	struct srt_texture t = *tex;
	t.path = full;
	return __real_srt_scene_add_texture(s, &t, err);
}

void fuzz_mesh_stand_in_init(bool real)
{
	real_meshes = real;
	static const char probe[] =
		"{\"objects\": [{\"type\": \"mesh\", \"file\": \"/nonexistent/probe.obj\"}]}";
	unsigned long before = stand_in_calls;
	struct srt_error err = {0};
	struct srt_scene *s = srt_scene_load_json(probe, sizeof probe - 1, "probe.json",
						  fuzz_mesh_dir(), &err);
	srt_scene_destroy(s);
	if (stand_in_calls == before || s) {
		fprintf(stderr, "fuzz: the scene loader's mesh objects no longer reach "
			"__wrap_srt_scene_add_mesh_file; update tests/fuzz/fuzz_common.c\n");
		abort();
	}
	static const char image_probe[] =
		"{\"textures\": {\"t\": {\"image\": \"/dev/zero\"}}}";
	before = texture_calls;
	s = srt_scene_load_json(image_probe, sizeof image_probe - 1, "probe.json", fuzz_mesh_dir(),
				&err);
	srt_scene_destroy(s);
	if (texture_calls == before || s || !strstr(err.message, "/nonexistent/fuzz-image")) {
		fprintf(stderr, "fuzz: the scene loader's image textures no longer reach "
			"__wrap_srt_scene_add_texture; update tests/fuzz/fuzz_stand_in.c\n");
		abort();
	}
}
