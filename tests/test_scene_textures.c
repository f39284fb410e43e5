/* What a scene file says of textures, the environment, calibration
 * targets and area lights arrives in the scene as written (read back
 * field by field); bad values give one located message; mesh files'
 * colour textures come out of the isolated import as the file says
 * (OBJ/MTL map_Kd, glTF's baseColorTexture and its wrap modes, a .glb's
 * embedded image), and a child that lies about them is refused. */
#include <stdio.h>
#include <string.h>

#include "load/isolate.h"
#include "load/mesh_import.h"
#include "load/mesh_isolated.h"
#include "scene/scene_impl.h"
#include "shade/texture_impl.h"
#include "test.h"

#define TEX "tests/data/textures/"
#define GLTF "/usr/share/assimp/models/glTF2/"

static struct srt_scene *load(const char *json, struct srt_error *err)
{
	return srt_scene_load_json(json, strlen(json), "t.json", NULL, err);
}

/* Loading json fails with a message that starts "t.json:LINE:COL: PATH: "
 * and contains what. */
static void expect_fail(const char *json, int line, int col, const char *path,
			const char *what)
{
	struct srt_error err = {.code = SRT_OK};
	struct srt_scene *s = load(json, &err);
	CHECK(s == NULL);
	srt_scene_destroy(s);
	char prefix[256];
	snprintf(prefix, sizeof prefix, "t.json:%d:%d: %s: ", line, col, path);
	if (!CHECK(!strncmp(err.message, prefix, strlen(prefix)) && strstr(err.message, what)))
		fprintf(stderr, "  message \"%s\"\n  wanted \"%s...%s\"\n", err.message, prefix,
			what);
	CHECK(err.line == line && err.column == col && !strcmp(err.path, path));
}

static void textures_read_back(void)
{
	const char *json =
		"{\"textures\": {\"tiles\": {\"pattern\": \"checker\", \"color\": [1, 0, 0],\n"
		" \"color2\": [0, 0, 1], \"wrap\": \"mirror\", \"filter\": \"nearest\",\n"
		" \"uv\": {\"scale\": 4, \"rotate\": 30, \"offset\": [0.5, 0.25]}},\n"
		" \"lines\": {\"pattern\": \"grid\", \"line_width\": 0.1, \"uv\": {\"scale\": [2, 3]}}},\n"
		" \"materials\": {\"a\": {\"texture\": \"lines\"}, \"b\": {\"texture\": \"tiles\"},\n"
		"   \"c\": {\"texture\": {\"pattern\": \"checker\", \"filter\": \"bilinear\"}}, \"d\": {}}}";
	struct srt_error err = {0};
	struct srt_scene *s = load(json, &err);
	if (!CHECK(s)) {
		fprintf(stderr, "  %s\n", err.message);
		return;
	}
	CHECK(srt_scene_texture_count(s) == 3);
	CHECK(s->nmaterials == 4);
	/* ids in the order the file defines them, the inline one after */
	CHECK(s->materials[0].texture == 2 && s->materials[1].texture == 1 &&
	      s->materials[2].texture == 3 && s->materials[3].texture == 0);
	const struct texture *tiles = scene_texture(s, 1), *lines = scene_texture(s, 2),
			     *inl = scene_texture(s, 3);
	if (CHECK(tiles && lines && inl)) {
		CHECK(tiles->kind == TEXTURE_CHECKER && tiles->wrap == SRT_WRAP_MIRROR &&
		      tiles->filter == SRT_TEXTURE_NEAREST);
		CHECK(tiles->color.r == 1 && tiles->color.b == 0 && tiles->color2.b == 1);
		/* uv' = R(30 deg) (4 uv) + (0.5, 0.25) */
		CHECK_NEAR(tiles->m[0][0], 4 * cos(PI / 6), 1e-12);
		CHECK_NEAR(tiles->m[0][1], -4 * sin(PI / 6), 1e-12);
		CHECK_NEAR(tiles->m[1][0], 4 * sin(PI / 6), 1e-12);
		CHECK_NEAR(tiles->m[1][1], 4 * cos(PI / 6), 1e-12);
		CHECK(tiles->offset[0] == 0.5 && tiles->offset[1] == 0.25);
		CHECK(lines->kind == TEXTURE_GRID && lines->line_width == 0.1 &&
		      lines->wrap == SRT_WRAP_REPEAT && lines->filter == SRT_TEXTURE_FOOTPRINT);
		CHECK(lines->m[0][0] == 2 && lines->m[1][1] == 3 && lines->m[0][1] == 0);
		CHECK(inl->kind == TEXTURE_CHECKER && inl->filter == SRT_TEXTURE_BILINEAR);
	}
	srt_scene_destroy(s);
}

static void environment_lights_targets_read_back(void)
{
	const char *json =
		"{\"textures\": {\"sky\": {\"pattern\": \"checker\"}},\n"
		" \"environment\": {\"texture\": \"sky\", \"rotate\": [0, 90, 0], \"intensity\": 2.5},\n"
		" \"lights\": [{\"position\": [0, 5, 0], \"shape\": \"sphere\", \"radius\": 0.5,\n"
		"   \"samples\": 9},\n"
		"  {\"position\": [1, 4, 0], \"shape\": \"rect\", \"edge_u\": [1, 0, 0],\n"
		"   \"edge_v\": [0, 0, 2]}, {\"position\": [0, 9, 0]}],\n"
		" \"objects\": [{\"type\": \"target\", \"rows\": 4, \"cols\": 6, \"square\": 0.25,\n"
		"   \"margin\": 0.1, \"dark\": [0.1, 0.1, 0.1], \"pivot\": {\"translate\": [1, 2, 3]}}]}";
	struct srt_error err = {0};
	struct srt_scene *s = load(json, &err);
	if (!CHECK(s)) {
		fprintf(stderr, "  %s\n", err.message);
		return;
	}
	struct srt_environment env = srt_scene_environment(s);
	CHECK(env.texture == 1 && env.intensity == 2.5 && env.rotate_deg.y == 90 &&
	      env.rotate_deg.x == 0);
	CHECK(s->nlights == 3);
	if (s->nlights == 3) {
		CHECK(s->lights[0].shape == SRT_LIGHT_SPHERE && s->lights[0].radius == 0.5 &&
		      s->lights[0].samples == 9);
		CHECK(s->lights[1].shape == SRT_LIGHT_RECT && s->lights[1].edge_u.x == 1 &&
		      s->lights[1].edge_v.z == 2 && s->lights[1].samples == 0);
		CHECK(s->lights[2].shape == SRT_LIGHT_POINT && s->lights[2].radius == 0);
	}
	/* a 4 x 6 target: 3 x 5 inner corners, the first at local
	 * (-2 squares, 0, -1 square), moved by the pivot */
	struct srt_vec3 c[16];
	CHECK(srt_scene_object_count(s) == 1);
	CHECK(srt_scene_target_corners(s, 0, c, 16) == 15);
	CHECK_NEAR(c[0].x, 0.5, 1e-12);
	CHECK_NEAR(c[0].y, 2, 1e-12);
	CHECK_NEAR(c[0].z, 2.75, 1e-12);
	CHECK_NEAR(c[14].x, 1.5, 1e-12);
	CHECK_NEAR(c[14].z, 3.25, 1e-12);
	struct srt_target t;
	CHECK(srt_scene_target(s, 0, &t) && t.rows == 4 && t.cols == 6 && t.square == 0.25 &&
	      t.margin == 0.1 && t.dark.g == 0.1 && t.light.r == 1 && t.material == -1);
	CHECK(!srt_scene_target(s, 1, &t) && !srt_scene_target(s, -1, NULL));
	srt_scene_destroy(s);
}

static void bad_texture_values_located(void)
{
	expect_fail("{\"textures\": {\"t\": {\"pattern\": \"stripes\"}}}", 1, 32,
		    "textures.t.pattern", "unknown pattern \"stripes\"");
	expect_fail("{\"textures\": {\"t\": {\"pattern\": \"checker\", \"wrap\": \"clmap\"}}}", 1,
		    51, "textures.t.wrap", "did you mean \"clamp\"?");
	expect_fail("{\"textures\": {\"t\": {\"pattern\": \"checker\", \"filter\": 1}}}", 1, 53,
		    "textures.t.filter", "must be a string, got 1");
	expect_fail("{\"textures\": {\"t\": {}}}", 1, 20, "textures.t",
		    "missing \"image\" (a file) or \"pattern\"");
	expect_fail("{\"textures\": {\"t\": {\"pattern\": \"checker\", \"line_width\": 0.1}}}", 1,
		    43, "textures.t.line_width", "is for the grid pattern alone");
	expect_fail("{\"textures\": {\"t\": {\"image\": \"a.png\", \"color2\": [1, 1, 1]}}}", 1, 39,
		    "textures.t.color2", "is for a pattern, not an image");
	expect_fail("{\"textures\": {\"t\": {\"pattern\": \"grid\", \"line_width\": 1.5}}}", 1, 54,
		    "textures.t.line_width", "1.5");
	expect_fail("{\"textures\": {\"t\": {\"pattern\": \"grid\", \"uv\": {\"scale\": [1, 2, 3]}}}}",
		    1, 56, "textures.t.uv.scale", "must be a number or an array of 2 numbers");
	expect_fail("{\"textures\": {\"t\": {\"pattern\": \"grid\", \"uv\": {\"rotation\": 3}}}}", 1,
		    47, "textures.t.uv.rotation", "did you mean \"rotate\"?");
	expect_fail("{\"textures\": {\"t\": {\"pattern\": \"grid\"}, \"t\": {\"pattern\": \"grid\"}}}",
		    1, 41, "textures.t", "repeated");
	expect_fail("{\"materials\": {\"m\": {\"texture\": \"none\"}}}", 1, 33, "materials.m.texture",
		    "unknown texture \"none\" (\"textures\" defines none)");
	expect_fail("{\"materials\": {\"m\": {\"texture\": 3}}}", 1, 33, "materials.m.texture",
		    "must be a texture name or a texture object");
	expect_fail("{\"environment\": {\"intensity\": 1}}", 1, 17, "environment",
		    "missing \"texture\"");
	expect_fail("{\"textures\": {\"s\": {\"pattern\": \"grid\"}},\n"
		    " \"environment\": {\"texture\": \"s\", \"intensity\": -1}}", 2, 47,
		    "environment.intensity", "must be a finite number >= 0, got -1");
	expect_fail("{\"lights\": [{\"position\": [0, 1, 0], \"shape\": \"disc\"}]}", 1, 46,
		    "lights[0].shape", "unknown light shape \"disc\"");
	expect_fail("{\"lights\": [{\"position\": [0, 1, 0], \"samples\": 4}]}", 1, 37,
		    "lights[0].samples", "is for area lights");
	expect_fail("{\"lights\": [{\"position\": [0, 1, 0], \"shape\": \"sphere\"}]}", 1, 13,
		    "lights[0]", "missing \"radius\", which a sphere light needs");
	expect_fail("{\"objects\": [{\"type\": \"target\", \"rows\": 5, \"cols\": 5}]}", 1, 14,
		    "objects[0]", "missing \"square\", which a target needs");
	expect_fail("{\"objects\": [{\"type\": \"target\", \"rows\": 5, \"cols\": 5, \"square\": 1,"
		    " \"margin\": -1}]}", 1, 78, "objects[0].margin", "got -1");
	expect_fail("{\"objects\": [{\"type\": \"target\", \"rows\": 5, \"cols\": 5, \"square\": 1,"
		    " \"width\": 2}]}", 1, 68, "objects[0].width", "unknown key in a target");
	expect_fail("{\"objects\": [{\"type\": \"mesh\", \"file\": \"x.obj\", \"texture_fallback\": 1}]}",
		    1, 68, "objects[0].texture_fallback", "must be true or false");
}

/* The import of path as the child sends it: file materials asked for. */
static bool import(const char *path, struct mesh_import *im, struct srt_error *err)
{
	bool ok = mesh_import_file(path, true, im, err);
	if (!ok)
		fprintf(stderr, "  %s\n", err->message);
	return ok;
}

static void mesh_textures_from_files(void)
{
	struct srt_error err = {0};
	struct mesh_import im;
	if (CHECK(import(TEX "quad_uv.obj", &im, &err))) {
		CHECK(im.nmaterials == 1 && im.textures && im.mesh->uv);
		const struct mesh_texture_ref *t = &im.textures[0];
		CHECK(t->kind == MESH_TEXTURE_FILE && !strcmp(t->file, "small.png") &&
		      !strcmp(t->material, "painted") && t->wrap == SRT_WRAP_REPEAT && !t->data);
		mesh_import_release(&im);
	}
	/* glTF: the sampler's wrapS MIRRORED_REPEAT (wrapT is CLAMP_TO_EDGE:
	 * one mode a texture, the u one) */
	if (CHECK(import(GLTF "BoxTextured-glTF/BoxTextured.gltf", &im, &err))) {
		CHECK(im.nmaterials == 1);
		const struct mesh_texture_ref *t = &im.textures[0];
		CHECK(t->kind == MESH_TEXTURE_FILE && !strcmp(t->file, "CesiumLogoFlat.png") &&
		      t->wrap == SRT_WRAP_MIRROR && !strcmp(t->material, "Texture"));
		mesh_import_release(&im);
	}
	/* the .glb's image is its first embedded one: a PNG of 2433 bytes */
	if (CHECK(import(GLTF "BoxTextured-glTF-Binary/BoxTextured.glb", &im, &err))) {
		CHECK(im.nmaterials == 1);
		const struct mesh_texture_ref *t = &im.textures[0];
		CHECK(t->kind == MESH_TEXTURE_EMBEDDED && !strcmp(t->file, "*0") &&
		      !strcmp(t->hint, "png") && t->size == 2433 && t->data &&
		      !memcmp(t->data, "\x89PNG\r\n\x1a\n", 8) && t->wrap == SRT_WRAP_REPEAT);
		mesh_import_release(&im);
	}
	/* no texture coordinates: refused in the child, naming both */
	CHECK(!mesh_import_file(TEX "quad_no_uv.obj", true, &im, &err));
	CHECK(strstr(err.message, "quad_no_uv.obj: mesh 0 ") &&
	      strstr(err.message, "material \"painted\" has a texture, but the mesh has no "
				  "texture coordinates"));
	/* without the file's materials the texture is not asked for */
	if (CHECK(mesh_import_file(TEX "quad_no_uv.obj", false, &im, &err))) {
		CHECK(im.nmaterials == 0 && !im.textures);
		mesh_import_release(&im);
	}
}

/* A child that lies about a material's texture. */
struct lie {
	struct wire_head h;
	struct vec3 pos[3];
	double uv[3][2];
	uint32_t tri[3];
	int32_t tri_material;
	struct srt_material mat;
	struct mesh_texture_ref tex;
	unsigned char bytes[8];
	uint32_t tail;
};

static void work_lie(int fd, void *arg)
{
	const struct lie *l = arg;
	isolate_write_all(fd, &l->h, sizeof l->h);
	isolate_write_all(fd, l->pos, sizeof l->pos);
	if (l->h.flags & HAS_UV)
		isolate_write_all(fd, l->uv, sizeof l->uv);
	isolate_write_all(fd, l->tri, sizeof l->tri);
	isolate_write_all(fd, &l->tri_material, sizeof l->tri_material);
	isolate_write_all(fd, &l->mat, sizeof l->mat);
	isolate_write_all(fd, &l->tex, sizeof l->tex);
	if (l->tex.kind == MESH_TEXTURE_EMBEDDED && l->tex.size <= sizeof l->bytes)
		isolate_write_all(fd, l->bytes, (size_t)l->tex.size);
	isolate_write_all(fd, &l->tail, sizeof l->tail);
}

static bool receive_lie(const struct lie *l, struct srt_error *err)
{
	struct isolate_limits lim = {.seconds = 10};
	struct isolate iso;
	struct mesh_import im;
	if (!isolate_start(&iso, "liar.obj", &lim, work_lie, (void *)l, err))
		return false;
	bool ok = mesh_import_receive(&iso, true, &im, err);
	if (ok) {
		ok = im.nmaterials == 1 && im.textures[0].kind == l->tex.kind &&
		     (l->tex.kind != MESH_TEXTURE_EMBEDDED ||
		      !memcmp(im.textures[0].data, l->bytes, (size_t)l->tex.size));
		mesh_import_release(&im);
	}
	return ok;
}

static void lying_child_texture_refused(void)
{
	struct lie truth = {
		.h = {.magic = WIRE_MAGIC, .ok = 1, .flags = HAS_UV | HAS_TRI_MATERIAL, .nvert = 3,
		      .ntri = 1, .nmaterials = 1},
		.pos = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}},
		.uv = {{0, 0}, {1, 0}, {0, 1}},
		.tri = {0, 1, 2},
		.tri_material = 0,
		.mat = srt_material_default(),
		.tex = {.kind = MESH_TEXTURE_EMBEDDED, .wrap = SRT_WRAP_CLAMP, .material = "m",
			.file = "*0", .hint = "png", .size = 8},
		.bytes = "\x89PNG\r\n\x1a",
		.tail = WIRE_TAIL,
	};
	struct srt_error err = {0};
	CHECK(receive_lie(&truth, &err)); /* the honest message passes, bytes and all */
	struct lie l = truth;
	l.tex.kind = 7;
	CHECK(!receive_lie(&l, &err) && strstr(err.message, "liar.obj: the importer's result is "
							    "invalid: a texture reference of no known kind"));
	l = truth;
	l.tex.wrap = 3;
	CHECK(!receive_lie(&l, &err) && strstr(err.message, "no known kind"));
	l = truth;
	memset(l.tex.file, 'x', sizeof l.tex.file);
	CHECK(!receive_lie(&l, &err) && strstr(err.message, "name does not end"));
	l = truth;
	l.tex.size = MESH_EMBEDDED_MAX + 1;
	CHECK(!receive_lie(&l, &err) && strstr(err.message, "size is out of range"));
	l = truth;
	l.tex.kind = MESH_TEXTURE_FILE; /* a file with bytes */
	CHECK(!receive_lie(&l, &err) && strstr(err.message, "size is out of range"));
	l = truth;
	l.h.flags = HAS_TRI_MATERIAL; /* a textured material, no uvs */
	CHECK(!receive_lie(&l, &err) && strstr(err.message, "without texture coordinates"));
}

const struct test_case tests_scene_textures[] = {
	{"textures_read_back", textures_read_back},
	{"environment_lights_targets_read_back", environment_lights_targets_read_back},
	{"bad_texture_values_located", bad_texture_values_located},
	{"mesh_textures_from_files", mesh_textures_from_files},
	{"lying_child_texture_refused", lying_child_texture_refused},
	{NULL, NULL},
};
