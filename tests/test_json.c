/* The JSON scene format: valid scenes read back field by field, the thesis
 * scene file equal to the built-in one, and every kind of bad input giving
 * one message "file:line:col: path: what" with the right place in it. */
#include <stdio.h>
#include <string.h>

#include "load/json_locate.h"
#include "scene/scene_impl.h"
#include "test.h"

static struct srt_scene *load(const char *json, struct srt_error *err)
{
	return srt_scene_load_json(json, strlen(json), "t.json", NULL, err);
}

static bool contains(const char *s, const char *part)
{
	bool ok = strstr(s, part) != NULL;
	if (!ok)
		fprintf(stderr, "  message \"%s\"\n  lacks \"%s\"\n", s, part);
	return ok;
}

/* Loading json must fail with code and a message that starts with
 * "t.json:LINE:COL: PATH: " (or "t.json:LINE:COL: " for an empty path)
 * and contains what. */
static void expect_fail(const char *json, enum srt_status code, int line, int col,
			const char *path, const char *what)
{
	struct srt_error err = {.code = SRT_OK};
	char prefix[256];
	struct srt_scene *s = load(json, &err);
	CHECK(s == NULL);
	srt_scene_destroy(s);
	CHECK(err.code == code);
	if (path[0])
		snprintf(prefix, sizeof prefix, "t.json:%d:%d: %s: ", line, col, path);
	else
		snprintf(prefix, sizeof prefix, "t.json:%d:%d: ", line, col);
	if (!CHECK(!strncmp(err.message, prefix, strlen(prefix))))
		fprintf(stderr, "  message \"%s\"\n  wanted prefix \"%s\"\n", err.message,
			prefix);
	CHECK(contains(err.message, what));
	CHECK(strchr(err.message, '\n') == NULL);
	/* the place travels as data too, and the detail without it */
	if (!CHECK(err.line == line && err.column == col && !strcmp(err.path, path) &&
		   !strcmp(err.file, "t.json") && !strcmp(srt_error_detail(&err), err.message + strlen(prefix))))
		fprintf(stderr, "  place %s:%d:%d path \"%s\" detail \"%s\"\n", err.file, err.line,
			err.column, err.path, srt_error_detail(&err));
}

/* ---- valid scenes --------------------------------------------------------- */

static void minimal_scene_gets_defaults(void)
{
	struct srt_error err;
	struct srt_scene *s = load("{\"objects\": [{\"type\": \"sphere\", \"radius\": 2}]}", &err);
	if (!CHECK(s != NULL)) {
		fprintf(stderr, "  %s\n", err.message);
		return;
	}
	CHECK(err.code == SRT_OK);
	CHECK(srt_scene_object_count(s) == 1);
	CHECK(srt_scene_light_count(s) == 0);
	CHECK(s->nmaterials == 0);
	const struct object *o = &s->objects[0];
	CHECK(o->shape.kind == SHAPE_SPHERE);
	CHECK(o->material == -1);
	CHECK(o->shape.local.sphere.radius == 2);
	CHECK(o->shape.local.sphere.center.x == 0 && o->shape.local.sphere.center.y == 0 &&
	      o->shape.local.sphere.center.z == 0);
	CHECK(o->pivot.scale == 1 && o->pivot.translate.x == 0 && o->pivot.rotate_deg.z == 0);

	struct srt_camera_desc c = srt_scene_camera(s), dc = scene_default_camera();
	CHECK(c.kind == dc.kind);
	CHECK(c.position.z == dc.position.z && c.look_at.x == dc.look_at.x);
	CHECK(c.up.y == dc.up.y && c.real_width == dc.real_width);
	CHECK(c.fov_deg == dc.fov_deg && c.pinhole_distance == dc.pinhole_distance);
	struct srt_render_settings st = srt_scene_settings(s), ds = scene_default_settings();
	CHECK(st.width == ds.width && st.height == ds.height);
	CHECK(st.max_depth == ds.max_depth && st.bounding_spheres == ds.bounding_spheres);
	CHECK(st.background.b == ds.background.b && st.ambient.r == ds.ambient.r);
	srt_scene_destroy(s);
}

static void empty_object_is_an_empty_scene(void)
{
	struct srt_error err;
	struct srt_scene *s = load(" \n{ }\n", &err);
	CHECK(s != NULL);
	if (s)
		CHECK(srt_scene_object_count(s) == 0);
	srt_scene_destroy(s);
}

static const char full_scene[] =
	"{\n"
	"  \"version\": 1,\n"
	"  \"comment\": \"every section once\",\n"
	"  \"render\": {\"width\": 320, \"height\": 200, \"max_depth\": 0,\n"
	"             \"background\": [0.1, 0.2, 0.3], \"ambient\": [0.5, 0.5, 0.25],\n"
	"             \"bounding_spheres\": false},\n"
	"  \"camera\": {\"type\": \"plain\", \"position\": [1, 2, 3], \"look_at\": [1, 2, 0],\n"
	"             \"up\": [1, 0, 0], \"real_width\": 4, \"real_height\": 3},\n"
	"  \"materials\": {\n"
	"    \"glass\": {\"color\": [0.9, 1, 1], \"ambient\": 0, \"diffuse\": 0.1, \"specular\": 0.9,\n"
	"              \"shininess\": 100, \"reflection\": 0.1, \"transparency\": 0.8, \"ior\": 1.5},\n"
	"    \"chalk\": {\"comment\": \"defaults but the colour\", \"color\": [1, 1, 1]}\n"
	"  },\n"
	"  \"lights\": [\n"
	"    {\"position\": [0, 10, 0]},\n"
	"    {\"position\": [1, 2, 3], \"color\": [1, 0.5, 0], \"intensity\": 30,\n"
	"     \"falloff\": \"inverse_square\"}\n"
	"  ],\n"
	"  \"objects\": [\n"
	"    {\"type\": \"board\", \"width\": 10, \"material\": \"chalk\"},\n"
	"    {\"type\": \"board\", \"width\": 4, \"depth\": 2, \"material\": {\"diffuse\": 0.5},\n"
	"     \"pivot\": {\"translate\": [0, -1, 0], \"rotate\": [90, 0, 45], \"scale\": 3}},\n"
	"    {\"type\": \"sphere\", \"center\": [1, 2, 3], \"radius\": 0.5, \"material\": \"glass\"}\n"
	"  ]\n"
	"}\n";

static void full_scene_reads_every_field(void)
{
	struct srt_error err;
	struct srt_scene *s = load(full_scene, &err);
	if (!CHECK(s != NULL)) {
		fprintf(stderr, "  %s\n", err.message);
		return;
	}
	struct srt_render_settings st = srt_scene_settings(s);
	CHECK(st.width == 320 && st.height == 200 && st.max_depth == 0);
	CHECK(!st.bounding_spheres);
	CHECK(st.background.r == 0.1 && st.background.g == 0.2 && st.background.b == 0.3);
	CHECK(st.ambient.b == 0.25);

	struct srt_camera_desc c = srt_scene_camera(s);
	CHECK(c.kind == SRT_CAMERA_PLAIN);
	CHECK(c.position.x == 1 && c.position.y == 2 && c.position.z == 3);
	CHECK(c.look_at.z == 0 && c.up.x == 1 && c.up.y == 0);
	CHECK(c.real_width == 4 && c.real_height == 3);
	CHECK(c.fov_deg == scene_default_camera().fov_deg);

	/* named materials first, in file order, then the inline one */
	CHECK(s->nmaterials == 3);
	if (s->nmaterials == 3) {
		const struct srt_material *g = &s->materials[0], *ch = &s->materials[1];
		CHECK(g->color.r == 0.9 && g->ambient == 0 && g->diffuse == 0.1);
		CHECK(g->specular == 0.9 && g->shininess == 100 && g->reflection == 0.1);
		CHECK(g->transparency == 0.8 && g->ior == 1.5);
		struct srt_material d = srt_material_default();
		CHECK(ch->color.g == 1 && ch->ambient == d.ambient && ch->diffuse == d.diffuse);
		CHECK(ch->shininess == d.shininess && ch->ior == d.ior);
		CHECK(s->materials[2].diffuse == 0.5 && s->materials[2].color.r == d.color.r);
	}

	CHECK(srt_scene_light_count(s) == 2);
	if (s->nlights == 2) {
		const struct srt_light *a = &s->lights[0], *b = &s->lights[1];
		CHECK(a->position.y == 10 && a->intensity == 1);
		CHECK(a->color.r == 1 && a->color.g == 1 && a->color.b == 1);
		CHECK(a->falloff == SRT_FALLOFF_NONE);
		CHECK(b->color.g == 0.5 && b->intensity == 30);
		CHECK(b->falloff == SRT_FALLOFF_INVERSE_SQUARE);
	}

	CHECK(srt_scene_object_count(s) == 3);
	if (s->nobjects == 3) {
		const struct object *o = s->objects;
		CHECK(o[0].shape.kind == SHAPE_BOARD && o[0].material == 1);
		CHECK(o[0].shape.local.board.width == 10 && o[0].shape.local.board.depth == 10);
		CHECK(o[1].shape.kind == SHAPE_BOARD && o[1].material == 2);
		CHECK(o[1].shape.local.board.width == 4 && o[1].shape.local.board.depth == 2);
		CHECK(o[1].pivot.translate.y == -1 && o[1].pivot.rotate_deg.x == 90);
		CHECK(o[1].pivot.rotate_deg.z == 45 && o[1].pivot.scale == 3);
		CHECK(o[2].shape.kind == SHAPE_SPHERE && o[2].material == 0);
		CHECK(o[2].shape.local.sphere.radius == 0.5 && o[2].shape.local.sphere.center.z == 3);
	}
	CHECK(srt_scene_commit(s, &err));
	srt_scene_destroy(s);
}

static void pinhole_distance_replaces_fov(void)
{
	struct srt_error err;
	struct srt_scene *s = load("{\"camera\": {\"pinhole_distance\": 1.5}}", &err);
	CHECK(s != NULL);
	if (s) {
		CHECK(s->camera.pinhole_distance == 1.5);
		CHECK(s->camera.fov_deg == 0);
	}
	srt_scene_destroy(s);
}

static void every_camera_type_reads(void)
{
	static const struct {
		const char *name;
		enum srt_camera_kind kind;
	} types[] = {
		{"plain", SRT_CAMERA_PLAIN}, {"pinhole", SRT_CAMERA_PINHOLE},
		{"fisheye180", SRT_CAMERA_FISHEYE180}, {"fisheye360", SRT_CAMERA_FISHEYE360},
		{"fisheye", SRT_CAMERA_FISHEYE}, {"kannala_brandt", SRT_CAMERA_KANNALA_BRANDT},
		{"double_sphere", SRT_CAMERA_DOUBLE_SPHERE}, {"ucm", SRT_CAMERA_UCM},
		{"eucm", SRT_CAMERA_EUCM}, {"equirectangular", SRT_CAMERA_EQUIRECTANGULAR},
		{"cylindrical", SRT_CAMERA_CYLINDRICAL},
	};
	for (size_t k = 0; k < sizeof types / sizeof types[0]; k++) {
		char json[128];
		struct srt_error err;
		/* the unified models need an alpha that sees 180 degrees */
		bool unified = types[k].kind == SRT_CAMERA_DOUBLE_SPHERE ||
			       types[k].kind == SRT_CAMERA_UCM || types[k].kind == SRT_CAMERA_EUCM;
		snprintf(json, sizeof json, "{\"camera\": {\"type\": \"%s\"%s}}", types[k].name,
			 unified ? ", \"alpha\": 0.6" : "");
		struct srt_scene *s = load(json, &err);
		CHECK(s != NULL);
		if (s)
			CHECK(s->camera.kind == types[k].kind);
		srt_scene_destroy(s);
	}
}

static void load_without_error_struct(void)
{
	struct srt_scene *s = srt_scene_load_json("{\"x\": 1}", 8, "t.json", NULL, NULL);
	CHECK(s == NULL);
	s = srt_scene_load_json("{}", 2, NULL, NULL, NULL);
	CHECK(s != NULL);
	srt_scene_destroy(s);
}

/* A text that is not NUL-terminated must be read only up to len. */
static void text_is_bounded_by_len(void)
{
	const char text[] = "{\"render\": {\"width\": 64}}GARBAGE";
	struct srt_error err;
	struct srt_scene *s = srt_scene_load_json(text, 25, "t.json", NULL, &err);
	CHECK(s != NULL);
	if (s)
		CHECK(s->settings.width == 64);
	srt_scene_destroy(s);
}

/* ---- the thesis scene ---------------------------------------------------- */

static bool same_color(struct srt_color a, struct srt_color b)
{
	return a.r == b.r && a.g == b.g && a.b == b.b;
}

static bool same_vec(struct srt_vec3 a, struct srt_vec3 b)
{
	return a.x == b.x && a.y == b.y && a.z == b.z;
}

static bool same_material(const struct srt_material *a, const struct srt_material *b)
{
	return same_color(a->color, b->color) && a->ambient == b->ambient &&
	       a->diffuse == b->diffuse && a->specular == b->specular &&
	       a->shininess == b->shininess && a->reflection == b->reflection &&
	       a->transparency == b->transparency && a->ior == b->ior;
}

static void thesis_file_equals_default_scene(void)
{
	struct srt_error err;
	struct srt_scene *f = srt_scene_load_file("scenes/thesis.json", &err);
	struct srt_scene *d = srt_scene_create_default(&err);
	if (!CHECK(f != NULL) || !CHECK(d != NULL)) {
		fprintf(stderr, "  %s\n", err.message);
		srt_scene_destroy(f);
		srt_scene_destroy(d);
		return;
	}
	CHECK(f->nmaterials == d->nmaterials);
	for (size_t k = 0; k < f->nmaterials && k < d->nmaterials; k++)
		CHECK(same_material(&f->materials[k], &d->materials[k]));
	CHECK(f->nobjects == d->nobjects);
	for (size_t k = 0; k < f->nobjects && k < d->nobjects; k++) {
		const struct object *a = &f->objects[k], *b = &d->objects[k];
		CHECK(a->shape.kind == b->shape.kind);
		CHECK(a->material == b->material);
		CHECK(same_vec(a->pivot.translate, b->pivot.translate));
		CHECK(same_vec(a->pivot.rotate_deg, b->pivot.rotate_deg));
		CHECK(a->pivot.scale == b->pivot.scale);
		if (a->shape.kind == SHAPE_SPHERE && b->shape.kind == SHAPE_SPHERE) {
			CHECK(a->shape.local.sphere.radius == b->shape.local.sphere.radius);
			CHECK(a->shape.local.sphere.center.x == b->shape.local.sphere.center.x);
			CHECK(a->shape.local.sphere.center.y == b->shape.local.sphere.center.y);
			CHECK(a->shape.local.sphere.center.z == b->shape.local.sphere.center.z);
		} else if (a->shape.kind == SHAPE_BOARD && b->shape.kind == SHAPE_BOARD) {
			CHECK(a->shape.local.board.width == b->shape.local.board.width);
			CHECK(a->shape.local.board.depth == b->shape.local.board.depth);
		}
	}
	CHECK(f->nlights == d->nlights);
	for (size_t k = 0; k < f->nlights && k < d->nlights; k++) {
		const struct srt_light *a = &f->lights[k], *b = &d->lights[k];
		CHECK(same_vec(a->position, b->position));
		CHECK(same_color(a->color, b->color));
		CHECK(a->intensity == b->intensity && a->falloff == b->falloff);
	}
	struct srt_camera_desc a = f->camera, b = d->camera;
	CHECK(a.kind == b.kind && same_vec(a.position, b.position));
	CHECK(same_vec(a.look_at, b.look_at) && same_vec(a.up, b.up));
	CHECK(a.real_width == b.real_width && a.real_height == b.real_height);
	CHECK(a.pinhole_distance == b.pinhole_distance && a.fov_deg == b.fov_deg);
	struct srt_render_settings x = f->settings, y = d->settings;
	CHECK(x.width == y.width && x.height == y.height && x.max_depth == y.max_depth);
	CHECK(same_color(x.background, y.background) && same_color(x.ambient, y.ambient));
	CHECK(x.bounding_spheres == y.bounding_spheres && x.threads == y.threads);
	srt_scene_destroy(f);
	srt_scene_destroy(d);
}

/* ---- bad input: syntax --------------------------------------------------- */

static void not_json(void)
{
	expect_fail("{\n  \"render\": {\"width\": 10,,}\n}\n", SRT_ERR_PARSE, 2, 26, "",
		    "not valid JSON: expected a \"key\" in double quotes, got ','");
	expect_fail("{\n  \"objects\": [\n    {\"type\": \"sphere\"\n", SRT_ERR_PARSE, 4, 1, "",
		    "unexpected end of the text");
	expect_fail("{\"a\" 1}", SRT_ERR_PARSE, 1, 6, "", "unexpected '1'");
	expect_fail("{}\n{}\n", SRT_ERR_PARSE, 2, 1, "", "after the end of the document");
	expect_fail(" \n\t", SRT_ERR_PARSE, 2, 2, "", "empty");
	expect_fail("", SRT_ERR_PARSE, 1, 1, "", "empty");
	expect_fail("{\"camera\": {\"fov\": NaN}}", SRT_ERR_PARSE, 1, 20, "", "'NaN'");
}

static void nul_byte_is_rejected(void)
{
	struct srt_error err;
	struct srt_scene *s = srt_scene_load_json("{}\0", 3, "t.json", NULL, &err);
	CHECK(s == NULL);
	CHECK(err.code == SRT_ERR_PARSE);
	CHECK(contains(err.message, "t.json:1:3: not valid JSON: a NUL byte"));
}

static void top_level_must_be_an_object(void)
{
	expect_fail("[1, 2]", SRT_ERR_INVALID, 1, 1, "", "must be an object (a scene), got an array of 2");
	expect_fail("\n  \"scene\"", SRT_ERR_INVALID, 2, 3, "", "got \"scene\"");
}

/* ---- bad input: keys ----------------------------------------------------- */

static void unknown_keys_are_errors(void)
{
	expect_fail("{\n  \"objetcs\": []\n}", SRT_ERR_INVALID, 2, 3, "objetcs",
		    "unknown key in a scene (did you mean \"objects\"?)");
	expect_fail("{\"render\": {\"width\": 10, \"depth\": 3}}", SRT_ERR_INVALID, 1, 26,
		    "render.depth", "unknown key in render settings (expected one of: width,");
	expect_fail("{\"camera\": {\"lookat\": [0, 0, 0]}}", SRT_ERR_INVALID, 1, 13,
		    "camera.lookat", "did you mean \"look_at\"?");
	expect_fail("{\"materials\": {\"m\": {\"colour\": [1, 1, 1]}}}", SRT_ERR_INVALID, 1, 22,
		    "materials.m.colour", "unknown key in a material (did you mean \"color\"?)");
	expect_fail("{\"lights\": [{\"position\": [0, 1, 0], \"power\": 3}]}", SRT_ERR_INVALID,
		    1, 37, "lights[0].power", "unknown key in a light");
	expect_fail("{\"objects\": [\n"
		    "  {\"type\": \"sphere\", \"radius\": 1},\n"
		    "  {\"type\": \"sphere\", \"raduis\": 1}\n"
		    "]}", SRT_ERR_INVALID, 3, 22, "objects[1].raduis",
		    "unknown key in a sphere (did you mean \"radius\"?)");
	/* a sphere's key on a board is unknown there */
	expect_fail("{\"objects\": [{\"type\": \"board\", \"width\": 2, \"radius\": 1}]}",
		    SRT_ERR_INVALID, 1, 44, "objects[0].radius", "unknown key in a board");
	expect_fail("{\"objects\": [{\"type\": \"sphere\", \"radius\": 1,\n"
		    "  \"pivot\": {\"translation\": [1, 2, 3]}}]}", SRT_ERR_INVALID, 2, 13,
		    "objects[0].pivot.translation", "did you mean \"translate\"?");
}

static void repeated_keys_are_errors(void)
{
	expect_fail("{\"render\": {\"width\": 10,\n"
		    "            \"width\": 20}}", SRT_ERR_INVALID, 2, 13, "render.width",
		    "repeated key (first given on line 1)");
	expect_fail("{\"materials\": {\"a\": {},\n \"a\": {}}}", SRT_ERR_INVALID, 2, 2,
		    "materials.a", "repeated material name (first defined on line 1)");
}

static void comment_must_be_a_string(void)
{
	expect_fail("{\"camera\": {\"comment\": 3}}", SRT_ERR_INVALID, 1, 24, "camera.comment",
		    "must be a string, got 3");
}

static void odd_keys_are_quoted_in_paths(void)
{
	expect_fail("{\"materials\": {\"my glass\": {\"ior\": -1}}}", SRT_ERR_INVALID, 1, 36,
		    "materials[\"my glass\"].ior", "must be a finite number > 0, got -1");
}

/* ---- bad input: types and values ----------------------------------------- */

static void wrong_types(void)
{
	expect_fail("{\"objects\": [\n  {\"type\": \"sphere\", \"radius\": \"big\"}\n]}",
		    SRT_ERR_INVALID, 2, 32, "objects[0].radius",
		    "must be a number, got \"big\"");
	expect_fail("{\"objects\": [{\"type\": \"sphere\", \"radius\": 1, \"center\": [1, 2]}]}",
		    SRT_ERR_INVALID, 1, 56, "objects[0].center",
		    "must be an array of 3 numbers [x, y, z], got an array of 2");
	expect_fail("{\"objects\": [{\"type\": \"sphere\", \"radius\": 1,\n"
		    "  \"center\": [1, null, 3]}]}", SRT_ERR_INVALID, 2, 17,
		    "objects[0].center[1]", "must be a number, got null");
	expect_fail("{\"render\": {\"bounding_spheres\": 1}}", SRT_ERR_INVALID, 1, 33,
		    "render.bounding_spheres", "must be true or false, got 1");
	expect_fail("{\"render\": {\"background\": \"black\"}}", SRT_ERR_INVALID, 1, 27,
		    "render.background", "must be an array of 3 numbers [r, g, b]");
	expect_fail("{\"objects\": {\"type\": \"sphere\"}}", SRT_ERR_INVALID, 1, 13, "objects",
		    "must be an array of objects, got an object");
	expect_fail("{\"lights\": [[0, 1, 0]]}", SRT_ERR_INVALID, 1, 13, "lights[0]",
		    "must be an object (a light), got an array of 3");
	expect_fail("{\"objects\": [{\"type\": \"sphere\", \"radius\": 1, \"material\": 3}]}",
		    SRT_ERR_INVALID, 1, 58, "objects[0].material",
		    "must be a material name or a material object, got 3");
	expect_fail("{\"render\": {\"width\": 1.5}}", SRT_ERR_INVALID, 1, 22, "render.width",
		    "must be an integer from 1 to 65536, got 1.5");
}

static void non_finite_numbers(void)
{
	expect_fail("{\"objects\": [\n  {\"type\": \"sphere\", \"radius\": 1e999}\n]}",
		    SRT_ERR_INVALID, 2, 32, "objects[0].radius",
		    "must be a finite number, got 1e999");
	expect_fail("{\"camera\": {\"position\": [0, -1e400, 5]}}", SRT_ERR_INVALID, 1, 29,
		    "camera.position[1]", "must be a finite number, got -1e400");
	expect_fail("{\"render\": {\"width\": 1e999}}", SRT_ERR_INVALID, 1, 22, "render.width",
		    "got 1e999");
}

static void radius_must_be_positive(void)
{
	expect_fail("{\n"
		    "  \"objects\": [\n"
		    "    {\"type\": \"sphere\", \"radius\": 1},\n"
		    "    {\"type\": \"sphere\", \"radius\": 1},\n"
		    "    {\"type\": \"sphere\",\n"
		    "     \"radius\": -1}\n"
		    "  ]\n"
		    "}\n", SRT_ERR_INVALID, 6, 16, "objects[2].radius",
		    "must be a finite number > 0, got -1");
	expect_fail("{\"objects\": [{\"type\": \"sphere\", \"radius\": 0}]}", SRT_ERR_INVALID,
		    1, 43, "objects[0].radius", "> 0, got 0");
	expect_fail("{\"objects\": [{\"type\": \"board\", \"width\": 3, \"depth\": -2}]}",
		    SRT_ERR_INVALID, 1, 53, "objects[0].depth", "> 0, got -2");
}

static void required_members(void)
{
	expect_fail("{\"objects\": [\n  {\"radius\": 1}\n]}", SRT_ERR_INVALID, 2, 3, "objects[0]",
		    "missing \"type\"");
	expect_fail("{\"objects\": [\n  {\"type\": \"sphere\", \"center\": [0, 0, 0]}\n]}",
		    SRT_ERR_INVALID, 2, 3, "objects[0]", "missing \"radius\", which a sphere needs");
	expect_fail("{\"objects\": [{\"type\": \"board\"}]}", SRT_ERR_INVALID, 1, 14,
		    "objects[0]", "missing \"width\"");
	expect_fail("{\"objects\": [{\"type\": \"mesh\"}]}", SRT_ERR_INVALID, 1, 14,
		    "objects[0]", "missing \"file\"");
	expect_fail("{\"lights\": [{\"color\": [1, 1, 1]}]}", SRT_ERR_INVALID, 1, 13,
		    "lights[0]", "missing \"position\", which a light needs");
}

static void camera_direction_instead_of_look_at(void)
{
	/* look_at = position + direction / max|component|: (1,2,3) + (0,0,-1) */
	struct srt_error err;
	struct srt_scene *s = load("{\"camera\": {\"position\": [1, 2, 3], "
				   "\"direction\": [0, 0, -4]}}", &err);
	if (CHECK(s != NULL)) {
		struct srt_camera_desc c = srt_scene_camera(s);
		CHECK(c.look_at.x == 1 && c.look_at.y == 2 && c.look_at.z == 2);
	}
	srt_scene_destroy(s);
	expect_fail("{\"camera\": {\n"
		    "  \"direction\": [0, 0, 0]\n"
		    "}}", SRT_ERR_INVALID, 2, 16, "camera.direction", "zero vector");
	expect_fail("{\"camera\": {\"look_at\": [0, 0, 0],\n"
		    "  \"direction\": [0, 0, 1]}}", SRT_ERR_INVALID, 2, 16,
		    "camera.direction", "either look_at or direction");
}

static void camera_geometry(void)
{
	expect_fail("{\"camera\": {\n"
		    "  \"position\": [1, 2, 3],\n"
		    "  \"look_at\": [1, 2, 3]\n"
		    "}}", SRT_ERR_INVALID, 3, 14, "camera.look_at",
		    "equals position (zero-length view direction)");
	/* only position given: it equals the default look_at */
	expect_fail("{\"camera\": {\"position\": [0, 0, 0]}}", SRT_ERR_INVALID, 1, 25,
		    "camera.position", "equals look_at");
	expect_fail("{\"camera\": {\n"
		    "  \"position\": [0, 5, 0],\n"
		    "  \"look_at\": [0, 0, 0],\n"
		    "  \"up\": [0, 2, 0]\n"
		    "}}", SRT_ERR_INVALID, 4, 9, "camera.up", "parallel to the view direction");
	/* the default up (0, 1, 0) is parallel to a view straight down */
	expect_fail("{\"camera\": {\"position\": [0, 5, 0], \"look_at\": [0, 0, 0]}}",
		    SRT_ERR_INVALID, 1, 12, "camera.up", "parallel");
	expect_fail("{\"camera\": {\"up\": [0, 0, 0]}}", SRT_ERR_INVALID, 1, 19, "camera.up",
		    "zero");
	expect_fail("{\"camera\": {\"fov\": 180}}", SRT_ERR_INVALID, 1, 20, "camera.fov",
		    "must be in [0, 180), got 180");
	expect_fail("{\"camera\": {\"fov\": 0}}", SRT_ERR_INVALID, 1, 20, "camera.fov", "got 0");
	expect_fail("{\"camera\": {\"fov\": 40,\n \"pinhole_distance\": 2}}", SRT_ERR_INVALID,
		    2, 22, "camera.pinhole_distance", "either fov or pinhole_distance");
	expect_fail("{\"camera\": {\"real_width\": 0}}", SRT_ERR_INVALID, 1, 27,
		    "camera.real_width", "> 0, got 0");
	expect_fail("{\"camera\": {\"real_height\": -1}}", SRT_ERR_INVALID, 1, 28,
		    "camera.real_height", ">= 0, got -1");
	/* the hint lists every model's name and aliases, as the registry has them */
	char names[1024] = "unknown camera type \"spherical\" (expected one of: ";
	for (int k = 0; k < SRT_CAMERA_KIND_COUNT; k++) {
		size_t len = strlen(names);
		snprintf(names + len, sizeof names - len, "%s%s", k ? ", " : "",
			 srt_camera_model_name(k));
		for (const char *const *a = srt_camera_model_aliases(k); *a; a++) {
			len = strlen(names);
			snprintf(names + len, sizeof names - len, ", %s", *a);
		}
	}
	strncat(names, ")", sizeof names - strlen(names) - 1);
	CHECK(strstr(names, "plain, pinhole, fisheye, fisheye180, fisheye360, kannala_brandt"));
	expect_fail("{\"camera\": {\"type\": \"spherical\"}}", SRT_ERR_INVALID, 1, 21,
		    "camera.type", names);
	expect_fail("{\"camera\": {\"type\": \"pinhol\"}}", SRT_ERR_INVALID, 1, 21,
		    "camera.type", "did you mean \"pinhole\"?");
}

/* Every model's fields, read into the description (docs/scene-format.md). */
static void camera_model_fields_read(void)
{
	struct srt_error err;
	struct srt_scene *s = load("{\"camera\": {\"type\": \"fisheye\", \"law\": \"equisolid\","
				   " \"fov\": 270, \"circle\": \"diagonal\","
				   " \"intrinsics\": {\"fx\": 120, \"fy\": 121, \"cx\": 400.5, \"cy\": 300}}}",
				   &err);
	if (CHECK(s != NULL)) {
		struct srt_camera_desc c = srt_scene_camera(s);
		CHECK(c.kind == SRT_CAMERA_FISHEYE && c.law == SRT_FISHEYE_EQUISOLID);
		CHECK(c.fov_deg == 270 && c.circle == SRT_CIRCLE_DIAGONAL);
		CHECK(c.fx == 120 && c.fy == 121 && c.cx == 400.5 && c.cy == 300);
	} else {
		fprintf(stderr, "  %s\n", err.message);
	}
	srt_scene_destroy(s);
	/* a fisheye without fov: the model's default, not the pinhole's 60 */
	s = load("{\"camera\": {\"type\": \"fisheye180\"}}", &err);
	if (CHECK(s != NULL))
		CHECK(srt_scene_camera(s).fov_deg == 0);
	srt_scene_destroy(s);
	s = load("{\"camera\": {\"type\": \"pinhole\", \"pinhole_distance\": 1.5,"
		 " \"intrinsics\": {\"fx\": 500},"
		 " \"distortion\": {\"k1\": -0.2, \"k2\": 0.05, \"k3\": 0.01, \"p1\": 0.001, \"p2\": -0.002},"
		 " \"aperture\": 0.1, \"focus_distance\": 7}}", &err);
	if (CHECK(s != NULL)) {
		struct srt_camera_desc c = srt_scene_camera(s);
		CHECK(c.fx == 500 && c.fy == 0 && c.pinhole_distance == 1.5 && c.fov_deg == 0);
		CHECK(c.k1 == -0.2 && c.k2 == 0.05 && c.k3 == 0.01 && c.p1 == 0.001 && c.p2 == -0.002);
		CHECK(c.aperture == 0.1 && c.focus_distance == 7);
	} else {
		fprintf(stderr, "  %s\n", err.message);
	}
	srt_scene_destroy(s);
	s = load("{\"camera\": {\"type\": \"kannala_brandt\", \"fov\": 200,"
		 " \"distortion\": {\"k1\": 0.01, \"k4\": -0.001}}}", &err);
	if (CHECK(s != NULL)) {
		struct srt_camera_desc c = srt_scene_camera(s);
		CHECK(c.kind == SRT_CAMERA_KANNALA_BRANDT && c.k1 == 0.01 && c.k4 == -0.001);
	}
	srt_scene_destroy(s);
	s = load("{\"camera\": {\"type\": \"double_sphere\", \"xi\": -0.2, \"alpha\": 0.6, \"fov\": 195}}",
		 &err);
	if (CHECK(s != NULL)) {
		struct srt_camera_desc c = srt_scene_camera(s);
		CHECK(c.kind == SRT_CAMERA_DOUBLE_SPHERE && c.xi == -0.2 && c.alpha == 0.6);
	}
	srt_scene_destroy(s);
	s = load("{\"camera\": {\"type\": \"eucm\", \"alpha\": 0.6, \"beta\": 1.1,"
		 " \"circle\": \"fill_width\"}}", &err);
	if (CHECK(s != NULL)) {
		struct srt_camera_desc c = srt_scene_camera(s);
		CHECK(c.kind == SRT_CAMERA_EUCM && c.beta == 1.1 && c.circle == SRT_CIRCLE_FILL_WIDTH);
	}
	srt_scene_destroy(s);
	s = load("{\"camera\": {\"type\": \"equirectangular\", \"fov\": 200, \"vfov\": 90}}", &err);
	if (CHECK(s != NULL)) {
		struct srt_camera_desc c = srt_scene_camera(s);
		CHECK(c.fov_deg == 200 && c.vfov_deg == 90);
	}
	srt_scene_destroy(s);
}

static void render_sampling_fields_read(void)
{
	struct srt_error err;
	struct srt_scene *s = load("{\"render\": {\"samples\": 16, \"filter\": \"tent\","
				   " \"seed\": 9007199254740992, \"adaptive\": 0.1,"
				   " \"accel\": \"linear\"}}", &err);
	if (CHECK(s != NULL)) {
		struct srt_render_settings st = srt_scene_settings(s);
		CHECK(st.samples == 16 && st.filter == SRT_FILTER_TENT);
		CHECK(st.seed == 9007199254740992ull && st.adaptive == 0.1);
		CHECK(st.accel == SRT_ACCEL_LINEAR);
	}
	srt_scene_destroy(s);
	s = load("{}", &err);
	if (CHECK(s != NULL)) {
		struct srt_render_settings st = srt_scene_settings(s);
		CHECK(st.samples == 0 && st.filter == SRT_FILTER_BOX && st.seed == 0 &&
		      st.adaptive == 0 && st.accel == SRT_ACCEL_BVH);
	}
	srt_scene_destroy(s);
}

static void camera_model_errors(void)
{
	expect_fail("{\"camera\": {\"type\": \"fisheye\", \"law\": \"equidistnt\"}}",
		    SRT_ERR_INVALID, 1, 39, "camera.law",
		    "unknown law \"equidistnt\" (did you mean \"equidistant\"?)");
	expect_fail("{\"camera\": {\"type\": \"fisheye\", \"circle\": \"full\"}}",
		    SRT_ERR_INVALID, 1, 42, "camera.circle",
		    "unknown circle \"full\" (expected one of: inscribed, fill_width, diagonal)");
	expect_fail("{\"camera\": {\"type\": \"pinhole\", \"xi\": 0.5}}",
		    SRT_ERR_INVALID, 1, 32, "camera.xi",
		    "\"xi\" is not a parameter of the pinhole camera");
	expect_fail("{\"camera\": {\"type\": \"fisheye180\", \"aperture\": 0.5}}",
		    SRT_ERR_INVALID, 1, 35, "camera.aperture",
		    "\"aperture\" is not a parameter of the fisheye camera");
	expect_fail("{\"camera\": {\"distortion\": {\"k1\": 0.1, \"k4\": 0.2}}}",
		    SRT_ERR_INVALID, 1, 39, "camera.distortion.k4",
		    "unknown key in the pinhole camera's distortion, which takes k1, k2, p1, p2, k3 (did you mean \"k1\"?)");
	expect_fail("{\"camera\": {\"type\": \"kannala_brandt\", \"distortion\": {\"p1\": 0.2}}}",
		    SRT_ERR_INVALID, 1, 54, "camera.distortion.p1",
		    "unknown key in the Kannala-Brandt model's distortion");
	expect_fail("{\"camera\": {\"type\": \"fisheye\", \"fov\": 200}}",
		    SRT_ERR_INVALID, 1, 39, "camera.fov",
		    "200 degrees is beyond the orthographic fisheye's field (at most 180 degrees; equidistant");
	expect_fail("{\"camera\": {\"type\": \"fisheye\", \"law\": \"stereographic\", \"fov\": 360}}",
		    SRT_ERR_INVALID, 1, 63, "camera.fov",
		    "less than 360");
	expect_fail("{\"camera\": {\"type\": \"fisheye\", \"fov\": 361}}",
		    SRT_ERR_INVALID, 1, 39, "camera.fov",
		    "must be in [0, 360], got 361");
	expect_fail("{\"camera\": {\"type\": \"ucm\", \"alpha\": 1.5}}",
		    SRT_ERR_INVALID, 1, 37, "camera.alpha",
		    "must be in [0, 1], got 1.5");
	/* the pinhole's field comes from fov or from its focal length, not
	 * both; the principal point is no conflict */
	expect_fail("{\"camera\": {\"fov\": 50, \"intrinsics\": {\"fx\": 500}}}",
		    SRT_ERR_INVALID, 1, 45, "camera.intrinsics.fx",
		    "give either fov or fx for the pinhole camera, not both");
	{
		struct srt_error e = {.code = SRT_OK};
		struct srt_scene *ok = load("{\"camera\": {\"fov\": 48, \"intrinsics\": "
					    "{\"cx\": 16, \"cy\": 12}}}", &e);
		if (CHECK(ok != NULL))
			CHECK(srt_scene_camera(ok).fov_deg == 48 && srt_scene_camera(ok).cx == 16);
		srt_scene_destroy(ok);
	}
	/* alpha 0 is the pinhole's limit: no 180 degree field */
	expect_fail("{\"camera\": {\"type\": \"ucm\", \"alpha\": 0}}",
		    SRT_ERR_INVALID, 1, 12, "camera.fov",
		    "180 degrees (the default) is beyond the unified camera model's field");
	expect_fail("{\"camera\": {\"type\": \"double_sphere\", \"xi\": -1, \"alpha\": 0.5}}",
		    SRT_ERR_INVALID, 1, 44, "camera.xi",
		    "must be in (-1, 1], got -1");
	expect_fail("{\"camera\": {\"type\": \"eucm\", \"alpha\": 0.5, \"beta\": 0}}",
		    SRT_ERR_INVALID, 1, 51, "camera.beta",
		    "must be > 0, got 0 (0 means 1, the UCM: leave beta out");
	expect_fail("{\"camera\": {\"type\": \"fisheye\", \"intrinsics\": {\"fy\": 100}}}",
		    SRT_ERR_INVALID, 1, 53, "camera.intrinsics.fy",
		    "needs fx as well");
	expect_fail("{\"camera\": {\"type\": \"fisheye\", \"intrinsics\": {\"fx\": 100, \"cx\": 0}}}",
		    SRT_ERR_INVALID, 1, 64, "camera.intrinsics.cx",
		    "(0 means the image centre: leave cx out for that)");
	expect_fail("{\"camera\": {\"type\": \"fisheye\", \"intrinsics\": {\"fx\": -1}}}",
		    SRT_ERR_INVALID, 1, 53, "camera.intrinsics.fx",
		    ">= 0, got -1");
	expect_fail("{\"camera\": {\"type\": \"fisheye\", \"intrinsics\": {\"f\": 1}}}",
		    SRT_ERR_INVALID, 1, 47, "camera.intrinsics.f",
		    "unknown key in the fisheye's intrinsics, which takes fx, fy, cx, cy (did you mean \"fx\"?)");
	expect_fail("{\"camera\": {\"type\": \"cylindrical\", \"vfov\": 180}}",
		    SRT_ERR_INVALID, 1, 44, "camera.vfov",
		    "in [0, 180)");
	expect_fail("{\"camera\": {\"type\": \"equirectangular\", \"vfov\": 190}}",
		    SRT_ERR_INVALID, 1, 48, "camera.vfov",
		    "in [0, 180], got 190");
	expect_fail("{\"camera\": {\"aperture\": -1}}",
		    SRT_ERR_INVALID, 1, 25, "camera.aperture",
		    ">= 0, got -1");
	expect_fail("{\"camera\": {\"aperture\": 0.5, \"focus_distance\": 0}}",
		    SRT_ERR_INVALID, 1, 48, "camera.focus_distance",
		    "> 0, got 0");
	expect_fail("{\"camera\": {\"position\": [0, 0, 10], \"aperture\": 0.5, \"pinhole_distance\": 20}}",
		    SRT_ERR_INVALID, 1, 12, "camera.focus_distance",
		    "0 focuses on look_at");
	expect_fail("{\"render\": {\"samples\": 5000}}",
		    SRT_ERR_INVALID, 1, 24, "render.samples",
		    "from 0 to 4096, got 5000");
	expect_fail("{\"render\": {\"filter\": \"gauss\"}}",
		    SRT_ERR_INVALID, 1, 23, "render.filter",
		    "unknown filter \"gauss\" (expected one of: box, tent)");
	expect_fail("{\"render\": {\"seed\": -1}}",
		    SRT_ERR_INVALID, 1, 21, "render.seed",
		    "integer from 0 to 2^53, got -1");
	expect_fail("{\"render\": {\"seed\": 1.5}}",
		    SRT_ERR_INVALID, 1, 21, "render.seed",
		    "got 1.5");
	expect_fail("{\"render\": {\"adaptive\": -0.5}}",
		    SRT_ERR_INVALID, 1, 25, "render.adaptive",
		    ">= 0, got -0.5");
	expect_fail("{\"render\": {\"accel\": \"bhv\"}}",
		    SRT_ERR_INVALID, 1, 22, "render.accel",
		    "did you mean \"bvh\"?");
	expect_fail("{\"render\": {\"accel\": 1}}",
		    SRT_ERR_INVALID, 1, 22, "render.accel",
		    "must be a string");
}

/* The camera examples of docs/scene-format.md load. */
static void documented_camera_examples_load(void)
{
	static const char *const cams[] = {
		"{\"type\": \"plain\", \"position\": [0, 6, 13], \"look_at\": [0, 0.5, 0], \"real_width\": 14}",
		"{\"type\": \"pinhole\", \"position\": [0, 7, 16], \"look_at\": [0, 0, 1], \"fov\": 48}",
		"{\"type\": \"pinhole\", \"position\": [0, 7, 16], \"look_at\": [0, 0, 1],"
		" \"real_width\": 2, \"pinhole_distance\": 2.25}",
		"{\"type\": \"pinhole\", \"position\": [0, 7, 16], \"look_at\": [0, 0, 1],"
		" \"intrinsics\": {\"fx\": 520, \"fy\": 518, \"cx\": 321.5, \"cy\": 240.5},"
		" \"distortion\": {\"k1\": -0.28, \"k2\": 0.07, \"p1\": 0.0002, \"p2\": -0.0001},"
		" \"aperture\": 0.3, \"focus_distance\": 15}",
		"{\"type\": \"fisheye180\", \"position\": [0, 1, 0], \"look_at\": [0, 1, -1]}",
		"{\"type\": \"fisheye\", \"law\": \"equidistant\", \"fov\": 360, \"circle\": \"diagonal\","
		" \"position\": [0, 1, 0], \"look_at\": [0, 1, -1]}",
		"{\"type\": \"fisheye360\", \"position\": [0, 1, 0], \"look_at\": [0, 1, -1], \"up\": [0, 1, 0]}",
		"{\"type\": \"kannala_brandt\", \"fov\": 220,"
		" \"distortion\": {\"k1\": -0.01, \"k2\": 0.005, \"k3\": -0.002, \"k4\": 0.0003}}",
		"{\"type\": \"double_sphere\", \"xi\": -0.2, \"alpha\": 0.6, \"fov\": 195}",
		"{\"type\": \"eucm\", \"alpha\": 0.6, \"beta\": 1.1,"
		" \"intrinsics\": {\"fx\": 160, \"cx\": 320, \"cy\": 240}}",
		"{\"type\": \"equirectangular\", \"position\": [0, 1, 0], \"look_at\": [0, 1, -1]}",
		"{\"type\": \"cylindrical\", \"fov\": 180, \"vfov\": 90}",
	};
	for (size_t k = 0; k < sizeof cams / sizeof cams[0]; k++) {
		char json[1024];
		struct srt_error err;
		snprintf(json, sizeof json, "{\"camera\": %s}", cams[k]);
		struct srt_scene *s = load(json, &err);
		if (!CHECK(s != NULL))
			fprintf(stderr, "  example %zu: %s\n", k, err.message);
		srt_scene_destroy(s);
	}
}

static void image_size_limits(void)
{
	expect_fail("{\"render\": {\n  \"width\": 0\n}}", SRT_ERR_INVALID, 2, 12, "render.width",
		    "must be an integer from 1 to 65536, got 0");
	expect_fail("{\"render\": {\"height\": 1000000000}}", SRT_ERR_INVALID, 1, 23,
		    "render.height", "got 1000000000");
	expect_fail("{\"render\": {\"max_depth\": -1}}", SRT_ERR_INVALID, 1, 26,
		    "render.max_depth", "from 0 to 64");
}

static void materials_and_lights(void)
{
	expect_fail("{\"materials\": {\"gold\": {}},\n"
		    " \"objects\": [{\"type\": \"sphere\", \"radius\": 1, \"material\": \"glod\"}]}",
		    SRT_ERR_INVALID, 2, 58, "objects[0].material",
		    "unknown material \"glod\" (did you mean \"gold\"?)");
	expect_fail("{\"objects\": [{\"type\": \"sphere\", \"radius\": 1, \"material\": \"red\"}]}",
		    SRT_ERR_INVALID, 1, 58, "objects[0].material",
		    "unknown material \"red\" (\"materials\" defines none)");
	expect_fail("{\"materials\": {\"m\": {\"reflection\": 1.5}}}", SRT_ERR_INVALID, 1, 36,
		    "materials.m.reflection", "must be a finite number >= 0 and <= 1, got 1.5");
	expect_fail("{\"materials\": {\"m\": {\n  \"ambient\": -0.5}}}", SRT_ERR_INVALID, 2, 14,
		    "materials.m.ambient", "must be a finite number >= 0, got -0.5");
	expect_fail("{\"materials\": {\"m\": {\"color\": [1, -1, 1]}}}", SRT_ERR_INVALID, 1, 35,
		    "materials.m.color[1]", ">= 0, got -1");
	expect_fail("{\"objects\": [{\"type\": \"sphere\", \"radius\": 1,\n"
		    "  \"material\": {\"transparency\": 2}}]}", SRT_ERR_INVALID, 2, 32,
		    "objects[0].material.transparency", ">= 0 and <= 1, got 2");
	expect_fail("{\"materials\": {\"\": {}}}", SRT_ERR_INVALID, 1, 16, "materials[\"\"]",
		    "must not be empty");
	expect_fail("{\"lights\": [{\"position\": [0, 9, 0],\n \"intensity\": -2}]}",
		    SRT_ERR_INVALID, 2, 15, "lights[0].intensity",
		    "must be a finite number >= 0, got -2");
	expect_fail("{\"lights\": [{\"position\": [0, 9, 0], \"falloff\": \"quadratic\"}]}",
		    SRT_ERR_INVALID, 1, 48, "lights[0].falloff",
		    "unknown falloff \"quadratic\" (expected one of: none, inverse_square)");
}

static void objects_and_pivots(void)
{
	expect_fail("{\"objects\": [{\"type\": \"cube\", \"size\": 1}]}", SRT_ERR_INVALID, 1, 23,
		    "objects[0].type", "unknown object type \"cube\" (expected one of: sphere, board, mesh, target)");
	expect_fail("{\"objects\": [{\"type\": \"spere\"}]}", SRT_ERR_INVALID, 1, 23,
		    "objects[0].type", "did you mean \"sphere\"?");
	expect_fail("{\"objects\": [{\"type\": \"sphere\", \"radius\": 1,\n"
		    "  \"pivot\": {\"scale\": 0}}]}", SRT_ERR_INVALID, 2, 22,
		    "objects[0].pivot.scale", "must be a finite number > 0, got 0");
	expect_fail("{\"objects\": [{\"type\": \"board\", \"width\": 1, \"pivot\": [0, 0, 0]}]}",
		    SRT_ERR_INVALID, 1, 53, "objects[0].pivot", "must be an object (a pivot)");
	expect_fail("{\"version\": 2}", SRT_ERR_INVALID, 1, 13, "version",
		    "format version 2 is newer than this sewerrt reads (1)");
	expect_fail("{\"version\": 0}", SRT_ERR_INVALID, 1, 13, "version", "got 0");
}

/* ---- meshes and files ---------------------------------------------------- */

static void missing_mesh_names_the_file(void)
{
	struct srt_error err;
	const char *json = "{\"objects\": [\n  {\"type\": \"mesh\", \"file\": \"no-such-mesh.obj\"}\n]}";
	struct srt_scene *s = srt_scene_load_json(json, strlen(json), "t.json",
						  "tests/data/json", &err);
	CHECK(s == NULL);
	srt_scene_destroy(s);
	CHECK(err.code == SRT_ERR_IO);
	CHECK(contains(err.message, "t.json:2:28: objects[0].file: "));
	CHECK(contains(err.message, "tests/data/json/no-such-mesh.obj"));
}

static void mesh_paths_are_relative_to_the_scene_file(void)
{
	struct srt_error err;
	struct srt_scene *s = srt_scene_load_file("tests/data/json/mesh_missing.json", &err);
	CHECK(s == NULL);
	CHECK(err.code == SRT_ERR_IO);
	CHECK(contains(err.message, "tests/data/json/mesh_missing.json:3:28: objects[0].file: "));
	CHECK(contains(err.message, "tests/data/json/no-such-mesh.obj"));

	/* an absolute path is taken as it is */
	const char *json = "{\"objects\": [{\"type\": \"mesh\", \"file\": \"/no/such/mesh.ply\"}]}";
	s = srt_scene_load_json(json, strlen(json), "t.json", "tests/data/json", &err);
	CHECK(s == NULL);
	CHECK(contains(err.message, ": /no/such/mesh.ply"));
}

static void broken_mesh_names_the_file(void)
{
	struct srt_error err;
	struct srt_scene *s = srt_scene_load_file("tests/data/json/mesh_broken.json", &err);
	CHECK(s == NULL);
	CHECK(err.code != SRT_OK);
	CHECK(contains(err.message, "tests/data/json/mesh_broken.json:3:28: objects[0].file: "));
	CHECK(contains(err.message, "tests/data/json/broken.obj"));
}

static void mesh_loads_with_material_and_pivot(void)
{
	struct srt_error err;
	struct srt_scene *s = srt_scene_load_file("tests/data/json/mesh_ok.json", &err);
	if (!CHECK(s != NULL)) {
		fprintf(stderr, "  %s\n", err.message);
		return;
	}
	CHECK(s->nobjects == 1);
	if (s->nobjects == 1) {
		const struct object *o = &s->objects[0];
		CHECK(o->shape.kind == SHAPE_MESH);
		CHECK(o->material == 0);
		CHECK(o->shape.mesh && o->shape.mesh->ntri == 1);
		CHECK(o->pivot.scale == 2 && o->pivot.rotate_deg.y == 90);
		CHECK(o->pivot.translate.y == 1);
	}
	srt_scene_destroy(s);
}

static void missing_scene_file(void)
{
	struct srt_error err;
	struct srt_scene *s = srt_scene_load_file("tests/data/json/no-such-scene.json", &err);
	CHECK(s == NULL);
	CHECK(err.code == SRT_ERR_IO);
	CHECK(contains(err.message, "tests/data/json/no-such-scene.json: cannot open"));
	/* a folder opens on Linux but cannot be read */
	s = srt_scene_load_file("tests/data/json", &err);
	CHECK(s == NULL);
	CHECK(err.code == SRT_ERR_IO);
	CHECK(contains(err.message, "tests/data/json: cannot"));
	s = srt_scene_load_file("", &err);
	CHECK(s == NULL && err.code == SRT_ERR_INVALID);
}

static void errors_in_files_name_the_file(void)
{
	struct srt_error err;
	struct srt_scene *s = srt_scene_load_file("tests/data/json/broken.obj", &err);
	CHECK(s == NULL);
	CHECK(err.code == SRT_ERR_PARSE);
	CHECK(contains(err.message, "tests/data/json/broken.obj:1:1: not valid JSON"));
}

/* ---- json_locate ---------------------------------------------------------- */

static const char located[] =
	"{\n"
	"\t\"a\": {\"b\": [10, {\"c\": true}, [1, [2, 3]]]},\n"
	"\t\"k\\u00e9y\\n\": \"v\",\n"
	"\t\"é\": 1, \"x\": 2,\n"
	"\t\"a\": \"second\"\n"
	"}\n";

static struct json_loc locate(const struct json_path *p, bool at_key, bool *found)
{
	struct json_loc loc;
	*found = json_locate(located, sizeof located - 1, p, at_key, &loc);
	return loc;
}

static void locate_by_key_index_and_ordinal(void)
{
	bool found;
	struct json_loc loc;
	struct json_path root = {0, {{NULL, 0}}};
	loc = locate(&root, false, &found);
	CHECK(found && loc.line == 1 && loc.col == 1 && loc.offset == 0);

	struct json_path p = {4, {{"a", JSON_BY_KEY}, {"b", JSON_BY_KEY}, {NULL, 1},
				  {"c", JSON_BY_KEY}}};
	loc = locate(&p, false, &found);
	CHECK(found && loc.line == 2 && loc.col == 24);
	CHECK(json_token_length(located, sizeof located - 1, loc.offset) == 4);
	loc = locate(&p, true, &found);
	CHECK(found && loc.line == 2 && loc.col == 19);

	struct json_path q = {5, {{"a", 0}, {"b", 0}, {NULL, 2}, {NULL, 1}, {NULL, 1}}};
	loc = locate(&q, false, &found);
	CHECK(found && loc.line == 2 && loc.col == 39);

	/* the second "a", found by its ordinal */
	struct json_path dup = {1, {{"a", 4}}};
	loc = locate(&dup, false, &found);
	CHECK(found && loc.line == 5 && loc.col == 7);
	CHECK(json_token_length(located, sizeof located - 1, loc.offset) == 8);
}

static void locate_decodes_keys_and_counts_characters(void)
{
	bool found;
	struct json_path esc = {1, {{"k\xC3\xA9y\n", JSON_BY_KEY}}};
	struct json_loc loc = locate(&esc, false, &found);
	CHECK(found && loc.line == 3 && loc.col == 16);
	/* "é" is two bytes but one column */
	struct json_path x = {1, {{"x", JSON_BY_KEY}}};
	loc = locate(&x, true, &found);
	CHECK(found && loc.line == 4 && loc.col == 10);
}

static void locate_not_found_gives_the_deepest(void)
{
	bool found;
	struct json_path p = {3, {{"a", JSON_BY_KEY}, {"b", JSON_BY_KEY}, {NULL, 7}}};
	struct json_loc loc = locate(&p, false, &found);
	CHECK(!found);
	CHECK(loc.line == 2 && loc.col == 13);
	struct json_path wrong = {2, {{"x", JSON_BY_KEY}, {"y", JSON_BY_KEY}}};
	loc = locate(&wrong, false, &found);
	CHECK(!found && loc.line == 4 && loc.col == 15);
	/* cut-short and broken text is no trouble */
	const char *cut = "{\"a\": [1, 2";
	struct json_path deep = {2, {{"a", JSON_BY_KEY}, {NULL, 5}}};
	CHECK(!json_locate(cut, strlen(cut), &deep, false, &loc));
	CHECK(loc.col == 7);
	CHECK(!json_locate("", 0, &deep, false, &loc) && loc.line == 1 && loc.col == 1);
}

static void locate_skips_a_byte_order_mark(void)
{
	const char *t = "\xEF\xBB\xBF{\"a\": 1}";
	struct json_path p = {1, {{"a", JSON_BY_KEY}}};
	struct json_loc loc;
	CHECK(json_locate(t, strlen(t), &p, false, &loc));
	CHECK(loc.line == 1 && loc.col == 7 && loc.offset == 9);
}

static void path_format(void)
{
	char buf[64];
	struct json_path p = {4, {{"objects", 0}, {NULL, 2}, {"pivot", 1}, {"scale", 0}}};
	CHECK(!strcmp(json_path_format(&p, buf, sizeof buf), "objects[2].pivot.scale"));
	struct json_path q = {2, {{"materials", 0}, {"a \"b\"\n", 0}}};
	CHECK(!strcmp(json_path_format(&q, buf, sizeof buf),
		      "materials[\"a \\\"b\\\"\\u000a\"]"));
	char small[8];
	CHECK(!strcmp(json_path_format(&p, small, sizeof small), "objects"));
	struct json_path none = {0, {{NULL, 0}}};
	CHECK(!strcmp(json_path_format(&none, buf, sizeof buf), ""));
}

const struct test_case tests_json[] = {
	{"minimal_scene_gets_defaults", minimal_scene_gets_defaults},
	{"empty_object_is_an_empty_scene", empty_object_is_an_empty_scene},
	{"full_scene_reads_every_field", full_scene_reads_every_field},
	{"pinhole_distance_replaces_fov", pinhole_distance_replaces_fov},
	{"every_camera_type_reads", every_camera_type_reads},
	{"load_without_error_struct", load_without_error_struct},
	{"text_is_bounded_by_len", text_is_bounded_by_len},
	{"thesis_file_equals_default_scene", thesis_file_equals_default_scene},
	{"not_json", not_json},
	{"nul_byte_is_rejected", nul_byte_is_rejected},
	{"top_level_must_be_an_object", top_level_must_be_an_object},
	{"unknown_keys_are_errors", unknown_keys_are_errors},
	{"repeated_keys_are_errors", repeated_keys_are_errors},
	{"comment_must_be_a_string", comment_must_be_a_string},
	{"odd_keys_are_quoted_in_paths", odd_keys_are_quoted_in_paths},
	{"wrong_types", wrong_types},
	{"non_finite_numbers", non_finite_numbers},
	{"radius_must_be_positive", radius_must_be_positive},
	{"required_members", required_members},
	{"camera_geometry", camera_geometry},
	{"camera_direction_instead_of_look_at", camera_direction_instead_of_look_at},
	{"camera_model_fields_read", camera_model_fields_read},
	{"render_sampling_fields_read", render_sampling_fields_read},
	{"camera_model_errors", camera_model_errors},
	{"documented_camera_examples_load", documented_camera_examples_load},
	{"image_size_limits", image_size_limits},
	{"materials_and_lights", materials_and_lights},
	{"objects_and_pivots", objects_and_pivots},
	{"missing_mesh_names_the_file", missing_mesh_names_the_file},
	{"mesh_paths_are_relative_to_the_scene_file", mesh_paths_are_relative_to_the_scene_file},
	{"broken_mesh_names_the_file", broken_mesh_names_the_file},
	{"mesh_loads_with_material_and_pivot", mesh_loads_with_material_and_pivot},
	{"missing_scene_file", missing_scene_file},
	{"errors_in_files_name_the_file", errors_in_files_name_the_file},
	{"locate_by_key_index_and_ordinal", locate_by_key_index_and_ordinal},
	{"locate_decodes_keys_and_counts_characters", locate_decodes_keys_and_counts_characters},
	{"locate_not_found_gives_the_deepest", locate_not_found_gives_the_deepest},
	{"locate_skips_a_byte_order_mark", locate_skips_a_byte_order_mark},
	{"path_format", path_format},
	{NULL, NULL},
};
