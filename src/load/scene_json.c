/* JSON scene files (docs/scene-format.md). cJSON parses; this file walks
 * the tree keeping a path stack, so that every message can say
 * "file:line:col: json.path: what", and adds everything through
 * srt_scene_add_*, which own the value checks. Unknown and repeated keys
 * are errors at every level: a typo must never fall back to a default.
 * The path stack and messages are in json_report.c, key checking in
 * json_keys.c, syntax errors in json_syntax.c (json_internal.h). */
#include <cJSON.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "load/file_check.h"
#include "load/json_internal.h"
#include "scene/scene_impl.h"

#define FORMAT_VERSION 1

static const char *const filters[] = {[SRT_FILTER_BOX] = "box", [SRT_FILTER_TENT] = "tent"};
static const char *const accels[] = {[SRT_ACCEL_BVH] = "bvh", [SRT_ACCEL_LINEAR] = "linear"};

static bool read_render(struct loader *ld, const cJSON *node,
			struct srt_render_settings *st)
{
	static const char *const keys[] = {"width", "height", "max_depth",
					   "background", "ambient", "bounding_spheres",
					   "min_weight", "samples", "filter", "seed",
					   "adaptive", "accel"};
	enum { WIDTH, HEIGHT, DEPTH, BACKGROUND, AMBIENT, BOUNDS, MIN_WEIGHT, SAMPLES,
	       FILTER, SEED, ADAPTIVE, ACCEL, NKEYS };
	struct member m[NKEYS];
	int filter = (int)st->filter, accel = (int)st->accel;
	if (!loader_read_members(ld, node, "render settings", keys, NKEYS, m) ||
	    !loader_get_int(ld, &m[WIDTH], 1, SRT_MAX_IMAGE_SIDE, &st->width) ||
	    !loader_get_int(ld, &m[HEIGHT], 1, SRT_MAX_IMAGE_SIDE, &st->height) ||
	    !loader_get_int(ld, &m[DEPTH], 0, SRT_MAX_DEPTH, &st->max_depth) ||
	    !loader_get_color(ld, &m[BACKGROUND], &st->background) ||
	    !loader_get_color(ld, &m[AMBIENT], &st->ambient) ||
	    !loader_get_bool(ld, &m[BOUNDS], &st->bounding_spheres) ||
	    !loader_get_range(ld, &m[MIN_WEIGHT], 0, false, 1, false, &st->min_weight) ||
	    !loader_get_int(ld, &m[SAMPLES], 0, SRT_MAX_SAMPLES, &st->samples) ||
	    !loader_get_choice(ld, &m[FILTER], "filter", filters, 2, &filter) ||
	    !loader_get_u64(ld, &m[SEED], &st->seed) ||
	    !loader_get_range(ld, &m[ADAPTIVE], 0, false, INFINITY, false, &st->adaptive) ||
	    !loader_get_choice(ld, &m[ACCEL], "acceleration structure", accels, 2, &accel))
		return false;
	st->filter = (enum srt_filter)filter;
	st->accel = (enum srt_accel)accel;
	return true;
}

static const char *const material_keys[] = {"color", "ambient", "diffuse",
					    "specular", "shininess", "reflection",
					    "transparency", "ior", "texture"};

/* A material object at the current path, added to the scene. */
static bool read_material(struct loader *ld, const cJSON *node, int *index)
{
	enum { COLOR, AMBIENT, DIFFUSE, SPECULAR, SHININESS, REFLECTION,
	       TRANSPARENCY, IOR, TEXTURE, NKEYS };
	struct member m[NKEYS];
	struct srt_material mat = srt_material_default();
	if (!loader_read_members(ld, node, "a material", material_keys, NKEYS, m) ||
	    !loader_get_color(ld, &m[COLOR], &mat.color) ||
	    !loader_get_number(ld, &m[AMBIENT], &mat.ambient) ||
	    !loader_get_number(ld, &m[DIFFUSE], &mat.diffuse) ||
	    !loader_get_number(ld, &m[SPECULAR], &mat.specular) ||
	    !loader_get_number(ld, &m[SHININESS], &mat.shininess) ||
	    /* range-checked here: the scene's message names both at once */
	    !loader_get_range(ld, &m[REFLECTION], 0, false, 1, false, &mat.reflection) ||
	    !loader_get_range(ld, &m[TRANSPARENCY], 0, false, 1, false, &mat.transparency) ||
	    !loader_get_number(ld, &m[IOR], &mat.ior) ||
	    !loader_get_texture_ref(ld, &m[TEXTURE], &mat.texture))
		return false;
	struct srt_error e;
	*index = srt_scene_add_material(ld->scene, &mat, &e);
	if (*index < 0)
		return loader_fail_at_field(ld, &e, m, NKEYS);
	return true;
}

static bool read_materials(struct loader *ld, const cJSON *node)
{
	if (!cJSON_IsObject(node))
		return loader_fail_type(ld, node, "an object of named materials");
	size_t n = (size_t)cJSON_GetArraySize(node), ord = 0;
	ld->materials = calloc(n ? n : 1, sizeof *ld->materials);
	if (!ld->materials)
		return loader_fail(ld, false, SRT_ERR_NOMEM, "out of memory");
	for (const cJSON *c = node->child; c; c = c->next, ord++) {
		for (size_t k = 0; k < ld->nmaterials; k++) {
			if (!strcmp(ld->materials[k].name, c->string)) {
				int first = loader_line_of_member(ld, c->string, k);
				loader_push_key(ld, c->string, ord);
				return loader_fail(ld, true, SRT_ERR_INVALID,
						   "repeated material name (first defined on line %d)",
						   first);
			}
		}
		loader_push_key(ld, c->string, ord);
		if (!c->string[0])
			return loader_fail(ld, true, SRT_ERR_INVALID,
					   "a material name must not be empty");
		int index;
		if (!read_material(ld, c, &index))
			return false;
		ld->materials[ld->nmaterials++] = (struct named_material){c->string, index};
		loader_pop(ld);
	}
	return true;
}

/* An object's "material": a name from "materials", or a material object.
 * Absent, *index stays -1 (the default material, or a mesh's own). */
static bool get_material_ref(struct loader *ld, const struct member *m, int *index)
{
	if (!m->node)
		return true;
	loader_push_member(ld, m);
	if (cJSON_IsObject(m->node)) {
		if (!read_material(ld, m->node, index))
			return false;
	} else if (cJSON_IsString(m->node)) {
		if (!loader_find_name(ld, m->node, ld->materials, ld->nmaterials, "material",
				      "materials", index))
			return false;
	} else {
		return loader_fail_type(ld, m->node, "a material name or a material object");
	}
	loader_pop(ld);
	return true;
}

static bool get_pivot(struct loader *ld, const struct member *pm, struct srt_pivot *p)
{
	static const char *const keys[] = {"translate", "rotate", "scale"};
	enum { TRANSLATE, ROTATE, SCALE, NKEYS };
	struct member m[NKEYS];
	if (!pm->node)
		return true;
	loader_push_member(ld, pm);
	if (!loader_read_members(ld, pm->node, "a pivot", keys, NKEYS, m) ||
	    !loader_get_vec3(ld, &m[TRANSLATE], &p->translate) ||
	    !loader_get_vec3(ld, &m[ROTATE], &p->rotate_deg) ||
	    !loader_get_number(ld, &m[SCALE], &p->scale))
		return false;
	struct srt_error e;
	if (!pivot_valid(p, &e))
		return loader_fail_at_field(ld, &e, m, NKEYS);
	loader_pop(ld);
	return true;
}

static const char *const falloffs[] = {
	[SRT_FALLOFF_NONE] = "none",
	[SRT_FALLOFF_INVERSE_SQUARE] = "inverse_square",
};

static const char *const light_shapes[] = {
	[SRT_LIGHT_POINT] = "point",
	[SRT_LIGHT_SPHERE] = "sphere",
	[SRT_LIGHT_RECT] = "rect",
};

static bool read_light(struct loader *ld, const cJSON *node)
{
	static const char *const keys[] = {"position", "color", "intensity", "falloff",
					   "shape", "radius", "edge_u", "edge_v", "samples"};
	enum { POSITION, COLOR, INTENSITY, FALLOFF, SHAPE, RADIUS, EDGE_U, EDGE_V, SAMPLES,
	       NKEYS };
	struct member m[NKEYS];
	struct srt_light l = {
		.color = {1, 1, 1}, .intensity = 1.0, .falloff = SRT_FALLOFF_NONE,
		.shape = SRT_LIGHT_POINT,
	};
	int falloff = (int)l.falloff, shape = (int)l.shape;
	if (!loader_read_members(ld, node, "a light", keys, NKEYS, m) ||
	    !loader_require(ld, &m[POSITION], "a light") ||
	    !loader_get_vec3(ld, &m[POSITION], &l.position) ||
	    !loader_get_color(ld, &m[COLOR], &l.color) ||
	    !loader_get_number(ld, &m[INTENSITY], &l.intensity) ||
	    !loader_get_choice(ld, &m[FALLOFF], "falloff", falloffs, 2, &falloff) ||
	    !loader_get_choice(ld, &m[SHAPE], "light shape", light_shapes, 3, &shape))
		return false;
	l.falloff = (enum srt_falloff)falloff;
	l.shape = (enum srt_light_shape)shape;
	/* a key of another shape is refused, as one of another object type */
	static const struct {
		int key;
		enum srt_light_shape shape;
	} owner[] = {{RADIUS, SRT_LIGHT_SPHERE}, {EDGE_U, SRT_LIGHT_RECT}, {EDGE_V, SRT_LIGHT_RECT}};
	for (size_t k = 0; k < sizeof owner / sizeof owner[0]; k++) {
		if (m[owner[k].key].node && l.shape != owner[k].shape) {
			loader_push_member(ld, &m[owner[k].key]);
			return loader_fail(ld, true, SRT_ERR_INVALID, "is for a \"%s\" light, not a "
					   "\"%s\" one", light_shapes[owner[k].shape],
					   light_shapes[l.shape]);
		}
	}
	if (m[SAMPLES].node && l.shape == SRT_LIGHT_POINT) {
		loader_push_member(ld, &m[SAMPLES]);
		return loader_fail(ld, true, SRT_ERR_INVALID,
				   "is for area lights (\"shape\": \"sphere\" or \"rect\"); a point "
				   "light casts one shadow ray");
	}
	if (l.shape == SRT_LIGHT_SPHERE && !loader_require(ld, &m[RADIUS], "a sphere light"))
		return false;
	if (l.shape == SRT_LIGHT_RECT && (!loader_require(ld, &m[EDGE_U], "a rect light") ||
					  !loader_require(ld, &m[EDGE_V], "a rect light")))
		return false;
	if (!loader_get_number(ld, &m[RADIUS], &l.radius) ||
	    !loader_get_vec3(ld, &m[EDGE_U], &l.edge_u) ||
	    !loader_get_vec3(ld, &m[EDGE_V], &l.edge_v) ||
	    !loader_get_int(ld, &m[SAMPLES], 1, INT32_MAX, &l.samples))
		return false;
	struct srt_error e;
	if (srt_scene_add_light(ld->scene, &l, &e) < 0)
		return loader_fail_at_field(ld, &e, m, NKEYS);
	return true;
}

enum object_type { OBJ_SPHERE, OBJ_BOARD, OBJ_MESH, OBJ_TARGET };
static const char *const object_types[] = {"sphere", "board", "mesh", "target"};

/* Keys by object type; the first three are common to all. */
enum { K_TYPE, K_MATERIAL, K_PIVOT, K_A, K_B, K_C, K_D, K_E, K_F, K_MAX };
static const char *const sphere_keys[] = {"type", "material", "pivot", "center", "radius"};
static const char *const board_keys[] = {"type", "material", "pivot", "width", "depth"};
static const char *const mesh_keys[] = {"type", "material", "pivot", "file",
					"texture_fallback"};
static const char *const target_keys[] = {"type", "material", "pivot", "rows", "cols",
					  "square", "margin", "dark", "light"};

static bool add_mesh(struct loader *ld, struct member *m, int material,
		     const struct srt_pivot *pivot)
{
	bool fallback = false;
	if (!loader_get_bool(ld, &m[K_B], &fallback))
		return false;
	loader_push_member(ld, &m[K_A]);
	if (!cJSON_IsString(m[K_A].node) || !m[K_A].node->valuestring[0])
		return loader_fail_type(ld, m[K_A].node, "a file name");
	char *path = loader_resolve_path(ld->base_dir, m[K_A].node->valuestring);
	if (!path)
		return loader_fail(ld, false, SRT_ERR_NOMEM, "out of memory");
	struct srt_error e;
	/* the file's textures that cannot be read: stand-ins and a warning
	 * rather than the error (scene_impl.h says why a flag on the scene) */
	ld->scene->mesh_texture_fallback = fallback;
	int id = srt_scene_add_mesh_file(ld->scene, path, material, pivot, &e);
	ld->scene->mesh_texture_fallback = false;
	bool ok = id >= 0;
	if (!ok && !strcmp(e.field, "material") && m[K_MATERIAL].node) {
		/* a given material that does not fit the file: at the material */
		loader_pop(ld);
		loader_push_member(ld, &m[K_MATERIAL]);
		loader_fail(ld, false, e.code, "%s", srt_error_detail(&e));
	}
	/* the importer's message names the file; make sure of it */
	else if (!ok && strstr(e.message, path))
		loader_fail(ld, false, e.code, "%s", e.message);
	else if (!ok)
		loader_fail(ld, false, e.code, "%s: %s", path, e.message);
	free(path);
	if (ok)
		loader_pop(ld);
	return ok;
}

static bool read_object(struct loader *ld, const cJSON *node)
{
	struct member m[K_MAX] = {{NULL, NULL, 0}};
	if (!cJSON_IsObject(node))
		return loader_fail_type(ld, node, "an object (a sphere, board, mesh or target)");
	/* the type decides which keys are allowed, so it is read first */
	struct member type = {"type", NULL, 0};
	size_t ord = 0;
	for (const cJSON *c = node->child; c && !type.node; c = c->next, ord++)
		if (!strcmp(c->string, "type"))
			type = (struct member){"type", c, ord};
	if (!type.node)
		return loader_fail(ld, false, SRT_ERR_INVALID,
				   "missing \"type\" (one of: sphere, board, mesh, target)");
	int kind;
	if (!loader_get_choice(ld, &type, "object type", object_types, 4, &kind))
		return false;

	static const struct {
		const char *what;
		const char *const *keys;
		size_t nkeys;
	} types[] = {
		[OBJ_SPHERE] = {"a sphere", sphere_keys, 5},
		[OBJ_BOARD] = {"a board", board_keys, 5},
		[OBJ_MESH] = {"a mesh", mesh_keys, 5},
		[OBJ_TARGET] = {"a target", target_keys, 9},
	};
	const char *what = types[kind].what;
	int material = -1;
	struct srt_pivot pivot = srt_pivot_identity();
	if (!loader_read_members(ld, node, what, types[kind].keys, types[kind].nkeys, m) ||
	    !get_material_ref(ld, &m[K_MATERIAL], &material) ||
	    !get_pivot(ld, &m[K_PIVOT], &pivot))
		return false;

	struct srt_error e;
	int id = 0;
	switch ((enum object_type)kind) {
	case OBJ_SPHERE: {
		struct srt_vec3 center = {0, 0, 0};
		double radius = 0;
		if (!loader_get_vec3(ld, &m[K_A], &center) || !loader_require(ld, &m[K_B], what) ||
		    !loader_get_number(ld, &m[K_B], &radius))
			return false;
		id = srt_scene_add_sphere(ld->scene, center, radius, material, &pivot, &e);
		break;
	}
	case OBJ_BOARD: {
		double width = 0, depth;
		/* checked one by one: the scene's message names both */
		if (!loader_require(ld, &m[K_A], what) ||
		    !loader_get_range(ld, &m[K_A], 0, true, INFINITY, false, &width))
			return false;
		depth = width; /* square unless told otherwise */
		if (!loader_get_range(ld, &m[K_B], 0, true, INFINITY, false, &depth))
			return false;
		id = srt_scene_add_board(ld->scene, width, depth, material, &pivot, &e);
		break;
	}
	case OBJ_MESH:
		if (!loader_require(ld, &m[K_A], what))
			return false;
		return add_mesh(ld, m, material, &pivot);
	case OBJ_TARGET: {
		/* a printed checkerboard: a margin of one square by default,
		 * black on white */
		struct srt_target t = {
			.dark = {0, 0, 0}, .light = {1, 1, 1}, .material = material,
		};
		if (!loader_require(ld, &m[K_A], what) || !loader_require(ld, &m[K_B], what) ||
		    !loader_require(ld, &m[K_C], what) ||
		    !loader_get_int(ld, &m[K_A], 2, SRT_TARGET_MAX_SQUARES, &t.rows) ||
		    !loader_get_int(ld, &m[K_B], 2, SRT_TARGET_MAX_SQUARES, &t.cols) ||
		    !loader_get_range(ld, &m[K_C], 0, true, SRT_MAX_COORD, false, &t.square))
			return false;
		t.margin = t.square;
		if (!loader_get_range(ld, &m[K_D], 0, false, SRT_MAX_COORD, false, &t.margin) ||
		    !loader_get_color(ld, &m[K_E], &t.dark) ||
		    !loader_get_color(ld, &m[K_F], &t.light))
			return false;
		id = srt_scene_add_target(ld->scene, &t, &pivot, &e);
		break;
	}
	}
	if (id < 0)
		return loader_fail_at_field(ld, &e, m, types[kind].nkeys);
	return true;
}

/* ---- the rig --------------------------------------------------------------- */

/* a rig file is a few cameras; far beyond this it is not one */
#define MAX_RIG_FILE_BYTES ((size_t)1 << 24)

/* The rig object: "body" (world_from_body) and "cameras", each a camera
 * object with a name and a pose in the body frame (json_camera.c), the
 * names unique. */
static bool read_rig_object(struct loader *ld, const cJSON *node,
			    const struct srt_render_settings *st, struct srt_scene *scene,
			    struct srt_rig_camera *first)
{
	static const char *const keys[] = {"body", "cameras"};
	enum { BODY, CAMERAS, NKEYS };
	struct member m[NKEYS];
	struct srt_pose body = srt_pose_identity();
	if (!loader_read_members(ld, node, "a rig", keys, NKEYS, m) ||
	    !loader_get_pose(ld, &m[BODY], "a pose (world_from_body)", &body) ||
	    !loader_require(ld, &m[CAMERAS], "a rig"))
		return false;
	loader_push_member(ld, &m[CAMERAS]);
	const cJSON *list = m[CAMERAS].node;
	if (!cJSON_IsArray(list) || cJSON_GetArraySize(list) == 0)
		return loader_fail_type(ld, list, "an array of 1 or more cameras");
	if (cJSON_GetArraySize(list) > SRT_RIG_MAX_CAMERAS)
		return loader_fail(ld, false, SRT_ERR_INVALID,
				   "a rig holds at most %d cameras, got %d", SRT_RIG_MAX_CAMERAS,
				   cJSON_GetArraySize(list));
	struct loader_rig_camera cams[SRT_RIG_MAX_CAMERAS];
	struct srt_rig_camera plain[SRT_RIG_MAX_CAMERAS];
	int n = 0;
	for (const cJSON *c = list->child; c; c = c->next, n++) {
		loader_push_index(ld, (size_t)n);
		struct srt_camera_desc desc = scene_default_camera();
		if (!loader_read_camera(ld, c, st, &desc, &cams[n]))
			return false;
		for (int j = 0; j < n; j++) {
			if (strcmp(cams[j].cam.name, cams[n].cam.name))
				continue;
			/* the first one's line, from its own place in the list */
			loader_pop(ld);
			loader_push_index(ld, (size_t)j);
			int line = loader_line_of_member(ld, "name", cams[j].name_ordinal);
			loader_pop(ld);
			loader_push_index(ld, (size_t)n);
			loader_push_key(ld, "name", cams[n].name_ordinal);
			return loader_fail(ld, false, SRT_ERR_INVALID,
					   "repeated camera name \"%s\" (first given on line %d, "
					   "cameras[%d])",
					   cams[n].cam.name, line, j);
		}
		plain[n] = cams[n].cam;
		loader_pop(ld);
	}
	loader_pop(ld);
	struct srt_error e;
	if (!srt_scene_set_rig(scene, plain, n, body, &e))
		return loader_fail(ld, false, e.code, "%s", e.message);
	*first = plain[0];
	return true;
}

/* "rig": an object, or the name of a rig file (JSON holding the object;
 * relative to the scene file's folder), whose messages name that file. */
static bool read_rig(struct loader *ld, const struct member *m,
		     const struct srt_render_settings *st, struct srt_rig_camera *first)
{
	loader_push_member(ld, m);
	if (cJSON_IsObject(m->node)) {
		if (!read_rig_object(ld, m->node, st, ld->scene, first))
			return false;
		loader_pop(ld);
		return true;
	}
	if (!cJSON_IsString(m->node) || !m->node->valuestring[0])
		return loader_fail_type(ld, m->node, "a rig object or the name of a rig file");
	char *path = loader_resolve_path(ld->base_dir, m->node->valuestring);
	if (!path)
		return loader_fail(ld, false, SRT_ERR_NOMEM, "out of memory");
	struct srt_error e;
	size_t len = 0;
	char *text = file_read_text(path, "the rig file", MAX_RIG_FILE_BYTES, &len, &e);
	if (!text) {
		loader_fail(ld, false, e.code, "%s", e.message);
		free(path);
		return false;
	}
	/* the rig file's own folder for anything it names ("/" for /rig.json) */
	char *dir = strdup(path);
	char *slash = dir ? strrchr(dir, '/') : NULL;
	if (slash == dir && slash)
		slash[1] = '\0';
	else if (slash)
		slash[0] = '\0';
	struct loader sub = {
		.text = text,
		.len = len,
		.name = path,
		.base_dir = slash ? dir : NULL,
		.err = ld->err,
		.scene = ld->scene,
	};
	bool ok = dir != NULL;
	if (!ok)
		loader_fail(ld, false, SRT_ERR_NOMEM, "out of memory");
	cJSON *root = ok ? loader_parse(&sub) : NULL;
	ok = root && read_rig_object(&sub, root, st, ld->scene, first);
	cJSON_Delete(root);
	free(dir);
	free(text);
	free(path);
	if (ok)
		loader_pop(ld);
	return ok;
}

/* An array section: each element read by fn at path name[k]. */
static bool read_list(struct loader *ld, const cJSON *node, const char *expected,
		      bool (*fn)(struct loader *, const cJSON *))
{
	if (!cJSON_IsArray(node))
		return loader_fail_type(ld, node, expected);
	size_t k = 0;
	for (const cJSON *c = node->child; c; c = c->next, k++) {
		loader_push_index(ld, k);
		if (!fn(ld, c))
			return false;
		loader_pop(ld);
	}
	return true;
}

static bool read_scene(struct loader *ld, const cJSON *root)
{
	static const char *const keys[] = {"version", "render", "camera", "rig", "textures",
					   "environment", "materials", "lights", "objects"};
	enum { VERSION, RENDER, CAMERA, RIG, TEXTURES, ENVIRONMENT, MATERIALS, LIGHTS, OBJECTS,
	       NKEYS };
	struct member m[NKEYS];
	struct srt_render_settings st = scene_default_settings();
	struct srt_camera_desc cam = scene_default_camera();
	int version = FORMAT_VERSION;

	if (!loader_read_members(ld, root, "a scene", keys, NKEYS, m) ||
	    !loader_get_int(ld, &m[VERSION], 1, INT32_MAX, &version))
		return false;
	if (version != FORMAT_VERSION) {
		loader_push_member(ld, &m[VERSION]);
		return loader_fail(ld, false, SRT_ERR_INVALID,
				   "format version %d is newer than this sewerrt reads (%d)",
				   version, FORMAT_VERSION);
	}
	if (m[RENDER].node) {
		loader_push_member(ld, &m[RENDER]);
		if (!read_render(ld, m[RENDER].node, &st))
			return false;
		loader_pop(ld);
	}
	if (m[CAMERA].node) {
		loader_push_member(ld, &m[CAMERA]);
		if (!loader_read_camera(ld, m[CAMERA].node, &st, &cam, NULL))
			return false;
		loader_pop(ld);
	}
	if (m[RIG].node) {
		struct srt_rig_camera first;
		/* the rig's cameras are checked at the settings' size */
		srt_scene_set_settings(ld->scene, &st);
		if (!read_rig(ld, &m[RIG], &st, &first))
			return false;
		if (!m[CAMERA].node) {
			/* the single image is rig camera 0's, at its own size when
			 * "render" gives none */
			const cJSON *r = m[RENDER].node;
			if (first.width && !(r && cJSON_GetObjectItemCaseSensitive(r, "width")))
				st.width = first.width;
			if (first.height && !(r && cJSON_GetObjectItemCaseSensitive(r, "height")))
				st.height = first.height;
			srt_scene_set_settings(ld->scene, &st);
			struct srt_error e;
			if (!srt_scene_rig_camera_at(ld->scene, 0, srt_scene_rig_body(ld->scene),
						     &cam, NULL, NULL, &e))
				return loader_fail(ld, false, e.code, "%s", e.message);
		}
	}
	/* textures before materials before objects, whatever the order in
	 * the file */
	if (m[TEXTURES].node) {
		loader_push_member(ld, &m[TEXTURES]);
		if (!loader_read_textures(ld, m[TEXTURES].node))
			return false;
		loader_pop(ld);
	}
	if (m[ENVIRONMENT].node) {
		loader_push_member(ld, &m[ENVIRONMENT]);
		if (!loader_read_environment(ld, m[ENVIRONMENT].node))
			return false;
		loader_pop(ld);
	}
	if (m[MATERIALS].node) {
		loader_push_member(ld, &m[MATERIALS]);
		if (!read_materials(ld, m[MATERIALS].node))
			return false;
		loader_pop(ld);
	}
	if (m[LIGHTS].node) {
		loader_push_member(ld, &m[LIGHTS]);
		if (!read_list(ld, m[LIGHTS].node, "an array of lights", read_light))
			return false;
		loader_pop(ld);
	}
	if (m[OBJECTS].node) {
		loader_push_member(ld, &m[OBJECTS]);
		if (!read_list(ld, m[OBJECTS].node, "an array of objects", read_object))
			return false;
		loader_pop(ld);
	}
	srt_scene_set_settings(ld->scene, &st);
	srt_scene_set_camera(ld->scene, &cam);
	return true;
}

struct srt_scene *srt_scene_load_json(const char *text, size_t len, const char *name,
				      const char *base_dir, struct srt_error *err)
{
	struct srt_error scratch;
	struct loader ld = {
		.text = text ? text : "",
		.len = text ? len : 0,
		.name = name ? name : "<scene>",
		.base_dir = base_dir,
		.err = err ? err : &scratch,
	};
	error_clear(ld.err);
	cJSON *root = loader_parse(&ld);
	if (!root)
		return NULL;
	ld.scene = srt_scene_create(ld.err);
	if (ld.scene && !read_scene(&ld, root)) {
		srt_scene_destroy(ld.scene);
		ld.scene = NULL;
	}
	free(ld.materials);
	free(ld.textures);
	cJSON_Delete(root);
	return ld.scene;
}
