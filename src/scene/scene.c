#include <stdlib.h>
#include <string.h>

#include "accel/bvh.h"
#include "accel/light_buffer.h"
#include "core/error.h"
#include "scene/scene_impl.h"
#include "shade/light.h"

struct srt_pivot srt_pivot_identity(void)
{
	return (struct srt_pivot){{0, 0, 0}, {0, 0, 0}, 1.0};
}

struct srt_material srt_material_default(void)
{
	return (struct srt_material){
		.color = {0.8, 0.8, 0.8},
		.ambient = 0.1,
		.diffuse = 0.9,
		.specular = 0.0,
		.shininess = 10.0,
		.reflection = 0.0,
		.transparency = 0.0,
		.ior = 1.0,
	};
}

struct srt_camera_desc scene_default_camera(void)
{
	/* the pinhole's defaults (60 degrees across a rectangle 2 wide) */
	struct srt_camera_desc d = {
		.position = {0, 0, 10},
		.look_at = {0, 0, 0},
		.up = {0, 1, 0},
	};
	srt_camera_desc_reset(&d, SRT_CAMERA_PINHOLE);
	return d;
}

struct srt_render_settings scene_default_settings(void)
{
	return (struct srt_render_settings){
		.width = 800,
		.height = 600,
		.max_depth = 5,
		.background = {0.05, 0.05, 0.08},
		.ambient = {1.0, 1.0, 1.0},
		.bounding_spheres = true,
		.min_weight = 1.0 / 512.0,
	};
}

struct srt_scene *srt_scene_create(struct srt_error *err)
{
	struct srt_scene *s = calloc(1, sizeof *s);
	if (!s) {
		error_fail(err, SRT_ERR_NOMEM, "out of memory creating a scene");
		return NULL;
	}
	s->camera = scene_default_camera();
	s->settings = scene_default_settings();
	s->environment = (struct srt_environment){.intensity = 1.0};
	return s;
}

static void object_free(struct object *o)
{
	mesh_destroy(o->shape.mesh);
}

void srt_scene_destroy(struct srt_scene *s)
{
	if (!s)
		return;
	for (size_t i = 0; i < s->nobjects; i++)
		object_free(&s->objects[i]);
	free(s->objects);
	for (size_t i = 0; i < s->nshapes; i++)
		shape_release(&s->shapes[i]);
	free(s->shapes);
	free(s->materials);
	free(s->lights);
	bvh_destroy(s->bvh);
	light_buffer_destroy(s->light_buffer);
	scene_textures_free(s);
	free(s);
}

/* Grows *arr (of elements of size elem) to hold n + 1; false on overflow. */
static bool grow(void **arr, size_t *cap, size_t n, size_t elem)
{
	if (n < *cap)
		return true;
	size_t nc = *cap ? *cap * 2 : 8;
	if (nc > SIZE_MAX / elem)
		return false;
	void *p = realloc(*arr, nc * elem);
	if (!p)
		return false;
	*arr = p;
	*cap = nc;
	return true;
}

/* Squares of coordinates (in dot products) must stay finite. */
static bool coord_ok(struct vec3 p)
{
	return v3_finite(p) && v3_maxabs(p) <= SRT_MAX_COORD;
}

static bool finite_rgb(struct srt_color c)
{
	return isfinite(c.r) && isfinite(c.g) && isfinite(c.b);
}

bool material_valid(const struct srt_material *m, struct srt_error *err)
{
	if (!finite_rgb(m->color) || m->color.r < 0 || m->color.g < 0 || m->color.b < 0)
		return error_fail_field(err, SRT_ERR_INVALID, "color", "must be finite and >= 0");
	const struct { const char *name; double v; } coef[] = {
		{"ambient", m->ambient}, {"diffuse", m->diffuse},
		{"specular", m->specular}, {"shininess", m->shininess},
		{"reflection", m->reflection}, {"transparency", m->transparency},
	};
	for (size_t i = 0; i < sizeof coef / sizeof coef[0]; i++)
		if (!isfinite(coef[i].v) || coef[i].v < 0)
			return error_fail_field(err, SRT_ERR_INVALID, coef[i].name,
						"must be a finite number >= 0, got %g", coef[i].v);
	if (m->reflection > 1 || m->transparency > 1)
		return error_fail_field(err, SRT_ERR_INVALID,
					m->reflection > 1 ? "reflection" : "transparency",
					"must be at most 1");
	if (!isfinite(m->ior) || m->ior <= 0)
		return error_fail_field(err, SRT_ERR_INVALID, "ior",
				"must be a finite number > 0, got %g", m->ior);
	if (m->texture < 0)
		return error_fail_field(err, SRT_ERR_INVALID, "texture",
				"must be a texture id >= 1, or 0 for none, got %d", m->texture);
	return true;
}

bool pivot_valid(const struct srt_pivot *p, struct srt_error *err)
{
	struct vec3 t = {p->translate.x, p->translate.y, p->translate.z};
	struct vec3 r = {p->rotate_deg.x, p->rotate_deg.y, p->rotate_deg.z};
	if (!coord_ok(t))
		return error_fail_field(err, SRT_ERR_INVALID, "translate",
				"must be finite, within +-%g", SRT_MAX_COORD);
	if (!v3_finite(r))
		return error_fail_field(err, SRT_ERR_INVALID, "rotate", "must be finite");
	if (!isfinite(p->scale) || p->scale <= 0)
		return error_fail_field(err, SRT_ERR_INVALID, "scale",
				"must be a finite number > 0, got %g", p->scale);
	if (p->scale > SRT_MAX_COORD)
		return error_fail_field(err, SRT_ERR_INVALID, "scale", "%g is over the limit %g",
				p->scale, SRT_MAX_COORD);
	return true;
}

int srt_scene_add_material(struct srt_scene *s, const struct srt_material *m,
			   struct srt_error *err)
{
	if (!material_valid(m, err))
		return -1;
	if (m->texture > 0 && (size_t)m->texture > s->ntextures) {
		error_fail_field(err, SRT_ERR_INVALID, "texture", "texture %d does not exist",
				 m->texture);
		return -1;
	}
	if (s->nmaterials >= INT32_MAX ||
	    !grow((void **)&s->materials, &s->cap_materials, s->nmaterials,
		  sizeof *s->materials)) {
		error_fail(err, SRT_ERR_NOMEM, "out of memory adding a material");
		return -1;
	}
	s->materials[s->nmaterials] = *m;
	s->committed = false;
	return (int)s->nmaterials++;
}

/* Appends o; the scene owns o's mesh afterwards, even on failure. */
static int add_object(struct srt_scene *s, struct object *o, struct srt_error *err)
{
	if (o->material < -1 || (o->material >= 0 && (size_t)o->material >= s->nmaterials)) {
		error_fail_field(err, SRT_ERR_INVALID, "material", "index %d does not exist",
			 o->material);
		goto fail;
	}
	if (!pivot_valid(&o->pivot, err))
		goto fail;
	if (s->nobjects >= INT32_MAX ||
	    !grow((void **)&s->objects, &s->cap_objects, s->nobjects, sizeof *s->objects)) {
		error_fail(err, SRT_ERR_NOMEM, "out of memory adding an object");
		goto fail;
	}
	s->objects[s->nobjects] = *o;
	s->committed = false;
	return (int)s->nobjects++;
fail:
	mesh_destroy(o->shape.mesh);
	return -1;
}

static struct srt_pivot pivot_or_identity(const struct srt_pivot *p)
{
	return p ? *p : srt_pivot_identity();
}

int srt_scene_add_sphere(struct srt_scene *s, struct srt_vec3 center,
			 double radius, int material, const struct srt_pivot *pivot,
			 struct srt_error *err)
{
	struct vec3 c = {center.x, center.y, center.z};
	if (!coord_ok(c)) {
		error_fail_field(err, SRT_ERR_INVALID, "center", "must be finite, within +-%g",
			 SRT_MAX_COORD);
		return -1;
	}
	if (!isfinite(radius) || radius <= 0) {
		error_fail_field(err, SRT_ERR_INVALID, "radius",
			 "must be a finite number > 0, got %g", radius);
		return -1;
	}
	if (radius > SRT_MAX_COORD) {
		error_fail_field(err, SRT_ERR_INVALID, "radius", "%g is over the limit %g", radius,
			 SRT_MAX_COORD);
		return -1;
	}
	struct object o = {.material = material, .pivot = pivot_or_identity(pivot),
			   .shape = shape_sphere(c, radius)};
	return add_object(s, &o, err);
}

int srt_scene_add_board(struct srt_scene *s, double width, double depth,
			int material, const struct srt_pivot *pivot,
			struct srt_error *err)
{
	if (!isfinite(width) || width <= 0 || !isfinite(depth) || depth <= 0) {
		error_fail_field(err, SRT_ERR_INVALID,
				 !isfinite(width) || width <= 0 ? "width" : "depth",
				 "must be finite numbers > 0, got %g x %g", width, depth);
		return -1;
	}
	if (width > SRT_MAX_COORD || depth > SRT_MAX_COORD) {
		error_fail_field(err, SRT_ERR_INVALID, width > SRT_MAX_COORD ? "width" : "depth",
				 "%g x %g is over the limit %g", width, depth, SRT_MAX_COORD);
		return -1;
	}
	struct object o = {.material = material, .pivot = pivot_or_identity(pivot),
			   .shape = shape_board(width, depth)};
	return add_object(s, &o, err);
}

int scene_add_mesh(struct srt_scene *s, struct mesh *mesh, int material,
		   const struct srt_pivot *pivot, struct srt_error *err)
{
	struct object o = {.material = material, .pivot = pivot_or_identity(pivot),
			   .shape = shape_mesh(mesh)};
	if (!mesh || mesh->ntri == 0) {
		error_fail_field(err, SRT_ERR_INVALID, "mesh", "has no triangles");
		mesh_destroy(mesh);
		return -1;
	}
	return add_object(s, &o, err);
}

int scene_add_materials(struct srt_scene *s, const struct srt_material *m, size_t n,
			struct srt_error *err)
{
	size_t saved = s->nmaterials;
	for (size_t i = 0; i < n; i++)
		if (srt_scene_add_material(s, &m[i], err) < 0) {
			s->nmaterials = saved;
			return -1;
		}
	return (int)saved;
}

/* The shape and an area light's own fields; a point light ignores them
 * (callers from before area lights leave them zero or anything). */
static bool area_light_valid(const struct srt_light *l, struct srt_error *err)
{
	if (l->shape != SRT_LIGHT_POINT && l->shape != SRT_LIGHT_SPHERE &&
	    l->shape != SRT_LIGHT_RECT)
		return error_fail_field(err, SRT_ERR_INVALID, "shape", "unknown value");
	if (l->shape == SRT_LIGHT_POINT)
		return true;
	if (l->samples < 0 || l->samples > LIGHT_MAX_SAMPLES)
		return error_fail_field(err, SRT_ERR_INVALID, "samples",
				"must be 0 (for %d) or 1 to %d, got %d",
				LIGHT_DEFAULT_SAMPLES, LIGHT_MAX_SAMPLES, l->samples);
	if (l->shape == SRT_LIGHT_SPHERE) {
		if (!isfinite(l->radius) || l->radius <= 0 || l->radius > SRT_MAX_COORD)
			return error_fail_field(err, SRT_ERR_INVALID, "radius",
					"must be a finite number > 0, at most %g, got %g",
					SRT_MAX_COORD, l->radius);
		return true;
	}
	struct vec3 u = {l->edge_u.x, l->edge_u.y, l->edge_u.z};
	struct vec3 v = {l->edge_v.x, l->edge_v.y, l->edge_v.z};
	if (!coord_ok(u) || !(v3_maxabs(u) > 0))
		return error_fail_field(err, SRT_ERR_INVALID, "edge_u",
				"must be finite, non-zero, within +-%g", SRT_MAX_COORD);
	if (!coord_ok(v) || !(v3_maxabs(v) > 0))
		return error_fail_field(err, SRT_ERR_INVALID, "edge_v",
				"must be finite, non-zero, within +-%g", SRT_MAX_COORD);
	/* |u x v| = |u| |v| sin(angle), from the edges scaled to a largest
	 * component of 1 (shade/light.h), so that no length overflows or
	 * underflows the test */
	double sin_uv;
	light_rect_normal_sin(u, v, &sin_uv);
	if (!(sin_uv > LIGHT_MIN_EDGE_SIN))
		return error_fail_field(err, SRT_ERR_INVALID, "edge_v",
				"must not be parallel to edge_u");
	return true;
}

int srt_scene_add_light(struct srt_scene *s, const struct srt_light *l,
			struct srt_error *err)
{
	struct vec3 p = {l->position.x, l->position.y, l->position.z};
	if (!coord_ok(p)) {
		error_fail_field(err, SRT_ERR_INVALID, "position", "must be finite, within +-%g",
			 SRT_MAX_COORD);
		return -1;
	}
	if (!finite_rgb(l->color) || l->color.r < 0 || l->color.g < 0 || l->color.b < 0) {
		error_fail_field(err, SRT_ERR_INVALID, "color", "must be finite and >= 0");
		return -1;
	}
	if (!isfinite(l->intensity) || l->intensity < 0) {
		error_fail_field(err, SRT_ERR_INVALID, "intensity",
			 "must be a finite number >= 0, got %g", l->intensity);
		return -1;
	}
	if (l->falloff != SRT_FALLOFF_NONE && l->falloff != SRT_FALLOFF_INVERSE_SQUARE) {
		error_fail_field(err, SRT_ERR_INVALID, "falloff", "unknown value");
		return -1;
	}
	if (!area_light_valid(l, err))
		return -1;
	if (s->nlights >= INT32_MAX ||
	    !grow((void **)&s->lights, &s->cap_lights, s->nlights, sizeof *s->lights)) {
		error_fail(err, SRT_ERR_NOMEM, "out of memory adding a light");
		return -1;
	}
	s->lights[s->nlights] = *l;
	s->committed = false;
	return (int)s->nlights++;
}

size_t srt_scene_object_count(const struct srt_scene *s) { return s->nobjects; }
size_t srt_scene_light_count(const struct srt_scene *s) { return s->nlights; }
struct srt_camera_desc srt_scene_camera(const struct srt_scene *s) { return s->camera; }
struct srt_render_settings srt_scene_settings(const struct srt_scene *s) { return s->settings; }

void srt_scene_set_camera(struct srt_scene *s, const struct srt_camera_desc *cam)
{
	s->camera = *cam;
}

void srt_scene_set_settings(struct srt_scene *s, const struct srt_render_settings *st)
{
	s->settings = *st;
}
