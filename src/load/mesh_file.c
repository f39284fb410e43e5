/* Mesh files into a scene: the import (load/mesh_import.c) reads a file
 * into a mesh, a material list and each material's colour texture; the
 * scene then makes the textures (srt_scene_add_texture: paths relative to
 * the mesh file's folder, embedded images from their bytes), takes the
 * list, and the mesh's per-triangle indices move to where the list
 * landed. */
#define _GNU_SOURCE /* mkstemps */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "core/error.h"
#include "load/mesh_file.h"
#include "load/mesh_import.h"
#include "scene/scene_impl.h"

/* path's folder joined with file ('/'-separated), or file when it is
 * absolute or path has no folder. */
static char *beside(const char *path, const char *file)
{
	const char *slash = strrchr(path, '/');
	size_t nd = file[0] == '/' || !slash ? 0 : (size_t)(slash - path) + 1;
	size_t nf = strlen(file);
	char *p = malloc(nd + nf + 1);
	if (p) {
		memcpy(p, path, nd);
		memcpy(p + nd, file, nf + 1);
	}
	return p;
}

/* An embedded image's bytes, decoded as a file: written to a private
 * temporary file (mode 0600, removed at once after the decode) that the
 * texture unit reads in its isolated child like any other. (The texture
 * unit reads files; this keeps the one decoding path, at the cost of a
 * write of the compressed bytes.) */
static int add_embedded(struct srt_scene *s, struct srt_texture *tex,
			const struct mesh_texture_ref *ref, struct srt_error *err)
{
	const char *dir = getenv("TMPDIR");
	char name[4096];
	char hint[16];
	size_t k = 0;
	for (const char *c = ref->hint; *c && k + 1 < sizeof hint; c++)
		if ((*c >= 'a' && *c <= 'z') || (*c >= '0' && *c <= '9'))
			hint[k++] = *c;
	hint[k] = '\0';
	int n = snprintf(name, sizeof name, "%s/sewerrt-embedded-XXXXXX%s%s",
			 dir && dir[0] ? dir : "/tmp", hint[0] ? "." : "", hint);
	if (n < 0 || (size_t)n >= sizeof name)
		return error_fail(err, SRT_ERR_IO, "TMPDIR is too long"), -1;
	int fd = mkstemps(name, hint[0] ? (int)strlen(hint) + 1 : 0);
	if (fd < 0)
		return error_fail(err, SRT_ERR_IO, "cannot make a temporary file in %s: %s",
				  dir && dir[0] ? dir : "/tmp", strerror(errno)), -1;
	const unsigned char *p = ref->data;
	size_t left = (size_t)ref->size;
	while (left) {
		ssize_t w = write(fd, p, left);
		if (w < 0 && errno == EINTR)
			continue;
		if (w <= 0) {
			int e = errno;
			close(fd);
			unlink(name);
			return error_fail(err, SRT_ERR_IO, "cannot write a temporary file: %s",
					  strerror(w < 0 ? e : ENOSPC)), -1;
		}
		p += w;
		left -= (size_t)w;
	}
	close(fd);
	tex->path = name;
	int id = srt_scene_add_texture(s, tex, err);
	unlink(name);
	return id;
}

/* Makes the import's textures and sets each material's texture id. */
static bool make_textures(struct srt_scene *s, const char *path, struct mesh_import *im,
			  struct srt_error *err)
{
	for (size_t i = 0; im->textures && i < im->nmaterials; i++) {
		const struct mesh_texture_ref *ref = &im->textures[i];
		if (ref->kind == MESH_TEXTURE_NONE)
			continue;
		struct srt_texture tex = srt_texture_default();
		tex.wrap = (enum srt_wrap)ref->wrap;
		tex.fallback = s->mesh_texture_fallback;
		struct srt_error e = {0};
		int id;
		if (ref->kind == MESH_TEXTURE_EMBEDDED) {
			id = add_embedded(s, &tex, ref, &e);
		} else {
			char *file = beside(path, ref->file);
			if (!file)
				return error_fail(err, SRT_ERR_NOMEM, "%s: out of memory", path);
			tex.path = file;
			id = srt_scene_add_texture(s, &tex, &e);
			free(file);
		}
		if (id < 0)
			return error_fail(err, e.code, "%s: material \"%s\": texture \"%s\": %s", path,
					  ref->material, ref->file, srt_error_detail(&e));
		im->materials[i].texture = id;
	}
	return true;
}

struct mesh *mesh_file_load(struct srt_scene *s, const char *path,
			    bool use_file_materials, struct srt_error *err)
{
	struct mesh_import im;
	if (!mesh_import_file(path, use_file_materials, &im, err))
		return NULL;
	if (!make_textures(s, path, &im, err)) {
		mesh_import_release(&im);
		return NULL;
	}
	int base = scene_add_materials(s, im.materials, im.nmaterials, err);
	if (base < 0) {
		error_prefix(err, "%s: material: ", path);
		mesh_import_release(&im);
		return NULL;
	}
	struct mesh *m = im.mesh;
	s->dropped_zero_area += im.zero_area;
	s->dropped_duplicates += im.duplicates;
	if (m->tri_material)
		for (size_t t = 0; t < m->ntri; t++)
			m->tri_material[t] += base;
	im.mesh = NULL;
	mesh_import_release(&im);
	return m;
}

int srt_scene_add_mesh_file(struct srt_scene *s, const char *path, int material,
			    const struct srt_pivot *pivot, struct srt_error *err)
{
	if (material >= 0 && (size_t)material >= s->nmaterials) {
		error_fail_field(err, SRT_ERR_INVALID, "material", "index %d does not exist",
				 material);
		return -1;
	}
	struct srt_pivot pv = pivot ? *pivot : srt_pivot_identity();
	if (!pivot_valid(&pv, err)) /* before the file's materials are added */
		return -1;
	struct mesh *m = mesh_file_load(s, path, material < 0, err);
	if (!m)
		return -1;
	/* the file's own textured materials are checked by the import; a
	 * given one here: without uvs a texture would be one texel */
	if (material >= 0 && s->materials[material].texture > 0 && !m->uv) {
		mesh_destroy(m);
		error_fail_field(err, SRT_ERR_INVALID, "material",
				 "%s: the mesh has no texture coordinates, which the material's "
				 "texture needs", path);
		return -1;
	}
	return scene_add_mesh(s, m, material, pivot, err);
}

size_t srt_scene_dropped_triangles(const struct srt_scene *s, size_t *zero_area,
				   size_t *duplicates)
{
	if (zero_area)
		*zero_area = s->dropped_zero_area;
	if (duplicates)
		*duplicates = s->dropped_duplicates;
	return s->dropped_zero_area + s->dropped_duplicates;
}
