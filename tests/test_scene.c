/* Scene building, validation, pivots and commit. */
#include <stddef.h>
#include <string.h>

#include "math/transform.h"
#include "render/query.h"
#include "scene/scene_impl.h"
#include "test.h"

static struct srt_scene *one_sphere(struct srt_vec3 c, double r,
				    const struct srt_pivot *pv)
{
	struct srt_scene *s = srt_scene_create(NULL);
	struct srt_material m = srt_material_default();
	int mi = srt_scene_add_material(s, &m, NULL);
	CHECK(srt_scene_add_sphere(s, c, r, mi, pv, NULL) == 0);
	CHECK(srt_scene_commit(s, NULL));
	return s;
}

static void pivot_moves_sphere(void)
{
	/* centre (1,0,0), rotated 90 deg about z -> (0,1,0), scaled 2 -> (0,2,0),
	 * translated (0,0,5) -> (0,2,5); radius 0.5 * 2 = 1 */
	struct srt_pivot pv = {{0, 0, 5}, {0, 0, 90}, 2.0};
	struct srt_scene *s = one_sphere((struct srt_vec3){1, 0, 0}, 0.5, &pv);
	const struct shape *o = &s->shapes[0];
	CHECK_NEAR(o->w.sphere.center.x, 0.0, 1e-12);
	CHECK_NEAR(o->w.sphere.center.y, 2.0, 1e-12);
	CHECK_NEAR(o->w.sphere.center.z, 5.0, 1e-12);
	CHECK_NEAR(o->w.sphere.radius, 1.0, 1e-15);
	/* a ray down the z axis at y = 2 meets it at z = 6 */
	struct ray r = {v3(0, 2, 20), v3(0, 0, -1), 0, INFINITY};
	struct hit h;
	CHECK(scene_intersect(s, &r, &h, QUERY_LINEAR_BOUNDS));
	CHECK_NEAR(h.t, 14.0, 1e-12);
	srt_scene_destroy(s);
}

static void rotation_order_x_then_y(void)
{
	/* (0,1,0) rotated 90 about x -> (0,0,1), then 90 about y -> (1,0,0).
	 * (y first would leave (0,1,0) alone, then x gives (0,0,1).) */
	struct transform xf;
	struct srt_pivot pv = {{0, 0, 0}, {90, 90, 0}, 1.0};
	transform_from_pivot(&xf, &pv);
	struct vec3 p = transform_point(&xf, v3(0, 1, 0));
	CHECK_NEAR(p.x, 1.0, 1e-15);
	CHECK_NEAR(p.y, 0.0, 1e-15);
	CHECK_NEAR(p.z, 0.0, 1e-15);
}

static void board_world_geometry(void)
{
	/* a 4 x 2 board rotated 90 deg about x: local +y normal -> +z,
	 * local z edge (depth 2) -> -y */
	struct srt_scene *s = srt_scene_create(NULL);
	struct srt_pivot pv = {{0, 0, -3}, {90, 0, 0}, 1.0};
	CHECK(srt_scene_add_board(s, 4, 2, -1, &pv, NULL) == 0);
	CHECK(srt_scene_commit(s, NULL));
	const struct shape *o = &s->shapes[0];
	CHECK_NEAR(o->w.board.n.z, 1.0, 1e-15);
	CHECK_NEAR(o->w.board.u.x, 2.0, 1e-15);
	CHECK_NEAR(o->w.board.w.y, -1.0, 1e-15);
	/* bounding sphere: mean of the corners = centre, radius = sqrt(2^2 + 1^2) */
	CHECK_NEAR(o->bound.center.z, -3.0, 1e-15);
	CHECK_NEAR(o->bound.radius, sqrt(5.0), 1e-8);
	struct ray in = {v3(1.9, 0.9, 0), v3(0, 0, -1), 0, INFINITY};
	struct ray out = {v3(2.1, 0, 0), v3(0, 0, -1), 0, INFINITY};
	struct hit h;
	CHECK(scene_intersect(s, &in, &h, QUERY_LINEAR_BOUNDS));
	CHECK_NEAR(h.t, 3.0, 1e-12);
	CHECK(!scene_intersect(s, &out, &h, QUERY_LINEAR_BOUNDS));
	/* commit gave the material-less board the default material */
	CHECK(s->objects[0].material == 0 && s->nmaterials == 1);
	srt_scene_destroy(s);
}

static void closest_hit_of_many(void)
{
	struct srt_scene *s = srt_scene_create(NULL);
	for (int k = 0; k < 5; k++)
		CHECK(srt_scene_add_sphere(s, (struct srt_vec3){0, 0, -3.0 * k}, 1.0, -1,
					   NULL, NULL) == k);
	CHECK(srt_scene_commit(s, NULL));
	struct ray r = {v3(0, 0, 10), v3(0, 0, -1), 0, INFINITY};
	struct hit h;
	CHECK(scene_intersect(s, &r, &h, QUERY_LINEAR_BOUNDS));
	CHECK(h.object == 0);
	CHECK_NEAR(h.t, 9.0, 1e-12);
	CHECK_NEAR(r.tmax, 9.0, 1e-12); /* the hit shrank the ray */
	/* the same answer without the bounding spheres */
	struct ray r2 = {v3(0, 0, -20), v3(0, 0, 1), 0, INFINITY};
	CHECK(scene_intersect(s, &r2, &h, QUERY_LINEAR));
	CHECK(h.object == 4);
	CHECK_NEAR(h.t, 7.0, 1e-12);
	srt_scene_destroy(s);
}

static void shadow_through_glass_is_filtered(void)
{
	/* transparency 0.5, colour (1, 0.5, 0): lets (0.5, 0.25, 0) through;
	 * an opaque sphere behind it blocks everything */
	struct srt_scene *s = srt_scene_create(NULL);
	struct srt_material glass = srt_material_default();
	glass.color = (struct srt_color){1, 0.5, 0};
	glass.transparency = 0.5;
	glass.ior = 1.5;
	int g = srt_scene_add_material(s, &glass, NULL);
	CHECK(srt_scene_add_sphere(s, (struct srt_vec3){0, 0, 0}, 1, g, NULL, NULL) == 0);
	CHECK(srt_scene_add_sphere(s, (struct srt_vec3){0, 0, -5}, 1, -1, NULL, NULL) == 1);
	CHECK(srt_scene_commit(s, NULL));
	struct ray r = {v3(0, 0, 5), v3(0, 0, -1), 0, 8.0}; /* stops short of sphere 2 */
	struct rgb t = scene_transmittance(s, &r, QUERY_LINEAR_BOUNDS);
	CHECK_NEAR(t.r, 0.5, 1e-15);
	CHECK_NEAR(t.g, 0.25, 1e-15);
	CHECK_NEAR(t.b, 0.0, 1e-15);
	r.tmax = 20.0;
	t = scene_transmittance(s, &r, QUERY_LINEAR_BOUNDS);
	CHECK(t.r == 0.0 && t.g == 0.0 && t.b == 0.0);
	srt_scene_destroy(s);
}

static void bad_values_are_refused(void)
{
	struct srt_scene *s = srt_scene_create(NULL);
	struct srt_error err = {0};
	struct srt_vec3 o = {0, 0, 0};
	CHECK(srt_scene_add_sphere(s, o, -1.0, -1, NULL, &err) == -1);
	CHECK(err.code == SRT_ERR_INVALID && strstr(err.message, "radius"));
	CHECK(srt_scene_add_sphere(s, o, NAN, -1, NULL, &err) == -1);
	CHECK(srt_scene_add_sphere(s, (struct srt_vec3){INFINITY, 0, 0}, 1, -1, NULL, &err) == -1);
	CHECK(strstr(err.message, "center") != NULL);
	/* 1e300 squared overflows: refused at once, not found invisible later */
	CHECK(srt_scene_add_sphere(s, o, 1e300, -1, NULL, &err) == -1);
	CHECK(strstr(err.message, "radius: 1e+300 is over the limit") != NULL);
	CHECK(srt_scene_add_sphere(s, (struct srt_vec3){0, 2e150, 0}, 1, -1, NULL, &err) == -1);
	CHECK(srt_scene_add_sphere(s, o, 1.0, 7, NULL, &err) == -1);
	CHECK(strstr(err.message, "material") != NULL);
	struct srt_pivot pv = {{0, 0, 0}, {0, 0, 0}, 0.0};
	CHECK(srt_scene_add_board(s, 1, 1, -1, &pv, &err) == -1);
	CHECK(strstr(err.message, "scale") != NULL);
	CHECK(srt_scene_add_board(s, 0, 1, -1, NULL, &err) == -1);
	struct srt_material m = srt_material_default();
	m.ior = 0;
	CHECK(srt_scene_add_material(s, &m, &err) == -1 && strstr(err.message, "ior"));
	struct srt_light l = {.position = {0, 0, 0}, .color = {1, 1, 1}, .intensity = -2};
	CHECK(srt_scene_add_light(s, &l, &err) == -1 && strstr(err.message, "intensity"));
	CHECK(srt_scene_object_count(s) == 0 && srt_scene_light_count(s) == 0);
	srt_scene_destroy(s);
}

static void render_needs_commit(void)
{
	struct srt_scene *s = srt_scene_create_default(NULL);
	struct srt_error err = {0};
	struct srt_camera_desc cam = srt_scene_camera(s);
	struct srt_render_settings st = srt_scene_settings(s);
	st.width = 8;
	st.height = 8;
	CHECK(test_render(s, &cam, &st, NULL, &err) == NULL);
	CHECK(err.code == SRT_ERR_STATE);
	CHECK(srt_scene_commit(s, &err));
	struct srt_image *img = test_render(s, &cam, &st, NULL, &err);
	CHECK(img != NULL);
	srt_image_destroy(img);
	/* adding un-commits */
	CHECK(srt_scene_add_sphere(s, (struct srt_vec3){0, 9, 0}, 1, -1, NULL, &err) >= 0);
	CHECK(test_render(s, &cam, &st, NULL, &err) == NULL && err.code == SRT_ERR_STATE);
	srt_scene_destroy(s);
}

static void default_scene_is_the_thesis_scene(void)
{
	/* figure 5.1: one board, 9 spheres on a 3 x 3 grid, 4 lights coloured
	 * red, green, blue, white; at least one mirror and one glass sphere */
	struct srt_scene *s = srt_scene_create_default(NULL);
	CHECK(s->nobjects == 10 && s->nlights == 4);
	CHECK(s->objects[0].shape.kind == SHAPE_BOARD);
	int mirrors = 0, glass = 0;
	for (size_t k = 1; k < s->nobjects; k++) {
		const struct object *o = &s->objects[k];
		CHECK(o->shape.kind == SHAPE_SPHERE);
		const struct srt_material *m = &s->materials[o->material];
		mirrors += m->reflection >= 0.5;
		glass += m->transparency >= 0.5 && m->ior > 1.0;
	}
	CHECK(mirrors >= 1 && glass >= 1);
	const struct srt_color want[4] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
	for (int k = 0; k < 4; k++)
		CHECK(!memcmp(&s->lights[k].color, &want[k], sizeof want[k]));
	srt_scene_destroy(s);
}

const struct test_case tests_scene[] = {
	{"pivot_moves_sphere", pivot_moves_sphere},
	{"rotation_order_x_then_y", rotation_order_x_then_y},
	{"board_world_geometry", board_world_geometry},
	{"closest_hit_of_many", closest_hit_of_many},
	{"shadow_through_glass_is_filtered", shadow_through_glass_is_filtered},
	{"bad_values_are_refused", bad_values_are_refused},
	{"render_needs_commit", render_needs_commit},
	{"default_scene_is_the_thesis_scene", default_scene_is_the_thesis_scene},
	{NULL, NULL},
};
