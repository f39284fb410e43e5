/* The recursive tracer: depth limit, total internal reflection, shadow
 * segments, coloured glass, the weight cut-off. Single rays through a
 * 1 x 1 plain camera, values worked by hand. */
#include <float.h>
#include <stddef.h>

#include "scene/scene_impl.h"
#include "sewerrt/sewerrt.h"
#include "test.h"

static const struct srt_color black = {0, 0, 0};

/* One pixel, the ray from pos along dir (plain camera, 1 x 1). */
static struct srt_color one_ray_w(struct srt_scene *s, struct srt_vec3 pos,
				  struct srt_vec3 at, int depth, double min_weight,
				  struct srt_render_stats *st)
{
	struct srt_camera_desc c = {.kind = SRT_CAMERA_PLAIN, .position = pos, .look_at = at,
				    .up = {0, 1, 0}, .real_width = 1e-6};
	if (pos.x == at.x && pos.z == at.z)
		c.up = (struct srt_vec3){0, 0, -1};
	struct srt_render_settings rs = {.width = 1, .height = 1, .max_depth = depth,
					 .background = black, .ambient = {1, 1, 1},
					 .bounding_spheres = true, .threads = 1,
					 .min_weight = min_weight};
	struct srt_color out = {-1, -1, -1};
	if (!CHECK(srt_scene_commit(s, NULL)))
		return out;
	struct srt_image *img = test_render(s, &c, &rs, st, NULL);
	if (CHECK(img != NULL))
		out = srt_image_pixel(img, 0, 0);
	srt_image_destroy(img);
	return out;
}

/* The same with the default weight cut-off, 1/512. */
static struct srt_color one_ray(struct srt_scene *s, struct srt_vec3 pos,
				struct srt_vec3 at, int depth, struct srt_render_stats *st)
{
	return one_ray_w(s, pos, at, depth, 1.0 / 512, st);
}

static struct srt_material ambient_only(double a, double refl, double transp)
{
	struct srt_material m = {.color = {1, 1, 1}, .ambient = a, .diffuse = 0, .specular = 0,
		.shininess = 1, .reflection = refl, .transparency = transp, .ior = 1.5};
	return m;
}

static void mirror_chain_stops_at_depth(void)
{
	/* Two facing mirrors (reflection 0.5, ambient 0.1), the ray bouncing
	 * between them along z. Each hit adds 0.1 weighted by 0.5^level, the
	 * last one (at the depth limit) spawns nothing: depth 3 gives
	 * 0.1 (1 + 0.5 + 0.25 + 0.125) = 0.1875 from 3 secondary rays. */
	for (int depth = 0; depth <= 3; depth++) {
		struct srt_scene *s = srt_scene_create(NULL);
		struct srt_material m = ambient_only(0.1, 0.5, 0);
		int mi = srt_scene_add_material(s, &m, NULL);
		struct srt_pivot a = {{0, 0, 0}, {90, 0, 0}, 1};  /* normal +z */
		struct srt_pivot b = {{0, 0, 10}, {-90, 0, 0}, 1}; /* normal -z */
		srt_scene_add_board(s, 4, 4, mi, &a, NULL);
		srt_scene_add_board(s, 4, 4, mi, &b, NULL);
		struct srt_render_stats st;
		struct srt_color c = one_ray(s, (struct srt_vec3){0, 0, 5},
					     (struct srt_vec3){0, 0, 0}, depth, &st);
		double want = 0.0, w = 1.0;
		for (int k = 0; k <= depth; k++, w *= 0.5)
			want += 0.1 * w;
		CHECK_NEAR(c.r, want, 1e-6);
		CHECK(st.secondary_rays == (unsigned)depth);
		srt_scene_destroy(s);
	}
}

static void total_internal_reflection_keeps_the_weight(void)
{
	/* Inside a glass sphere (ior 1.5, transparency 1, ambient 0.1), a ray
	 * at height 0.9 along -z meets the surface at cos(incidence) =
	 * sqrt(1 - 0.81) = 0.436, i.e. 64 deg > asin(1/1.5) = 41.8 deg: totally
	 * reflected, and (a sphere keeps the angle) so at every later hit.
	 * The transparency weight goes to the reflection, so each of the
	 * depth + 1 hits adds 0.1 in full: depth 3 -> 0.4. */
	struct srt_scene *s = srt_scene_create(NULL);
	struct srt_material m = ambient_only(0.1, 0, 1.0);
	int mi = srt_scene_add_material(s, &m, NULL);
	srt_scene_add_sphere(s, (struct srt_vec3){0, 0, 0}, 1, mi, NULL, NULL);
	struct srt_render_stats st;
	struct srt_color c = one_ray(s, (struct srt_vec3){0, 0.9, 0},
				     (struct srt_vec3){0, 0.9, -1}, 3, &st);
	CHECK_NEAR(c.g, 0.4, 1e-6);
	CHECK(st.secondary_rays == 3);
	srt_scene_destroy(s);
}

static void refraction_enters_and_leaves(void)
{
	/* A ray through the centre of a glass sphere passes straight (normal
	 * incidence both ways): entering, then leaving, then the background.
	 * The glass is coloured (1, 0.5, 0.25), transparency 0.8, ambient 0:
	 * each surface passes 0.8, the colour filters once (on the way in), so
	 * a white board behind it (ambient 1) shows 0.8^2 * (1, 0.5, 0.25). */
	struct srt_scene *s = srt_scene_create(NULL);
	struct srt_material g = {.color = {1, 0.5, 0.25}, .ambient = 0, .diffuse = 0, .specular = 0,
		.shininess = 1, .reflection = 0, .transparency = 0.8, .ior = 1.5};
	struct srt_material w = {.color = {1, 1, 1}, .ambient = 1, .diffuse = 0, .specular = 0,
		.shininess = 1, .reflection = 0, .transparency = 0, .ior = 1};
	int gi = srt_scene_add_material(s, &g, NULL);
	int wi = srt_scene_add_material(s, &w, NULL);
	srt_scene_add_sphere(s, (struct srt_vec3){0, 0, 0}, 1, gi, NULL, NULL);
	struct srt_pivot back = {{0, 0, -5}, {90, 0, 0}, 1};
	srt_scene_add_board(s, 4, 4, wi, &back, NULL);
	struct srt_render_stats st;
	struct srt_color c = one_ray(s, (struct srt_vec3){0, 0, 5},
				     (struct srt_vec3){0, 0, 0}, 5, &st);
	CHECK_NEAR(c.r, 0.64, 1e-6);
	CHECK_NEAR(c.g, 0.32, 1e-6);
	CHECK_NEAR(c.b, 0.16, 1e-6);
	CHECK(st.secondary_rays == 2);
	srt_scene_destroy(s);
}

static void board_glass_is_thin(void)
{
	/* A transparent board has no inside: a ray at 45 deg passes straight
	 * on. Behind it at z = -4 a small white board (ambient 1) at x = -4
	 * is hit only by an unbent ray from (0,0,0) along (-1,0,-1). */
	struct srt_scene *s = srt_scene_create(NULL);
	struct srt_material g = {.color = {1, 1, 1}, .ambient = 0, .diffuse = 0, .specular = 0,
		.shininess = 1, .reflection = 0, .transparency = 1.0, .ior = 1.5};
	struct srt_material w = {.color = {1, 1, 1}, .ambient = 1, .diffuse = 0, .specular = 0,
		.shininess = 1, .reflection = 0, .transparency = 0, .ior = 1};
	int gi = srt_scene_add_material(s, &g, NULL);
	int wi = srt_scene_add_material(s, &w, NULL);
	struct srt_pivot sheet = {{0, 0, -1}, {90, 0, 0}, 1};
	struct srt_pivot target = {{-4, 0, -4}, {90, 0, 0}, 1};
	srt_scene_add_board(s, 10, 10, gi, &sheet, NULL);
	srt_scene_add_board(s, 0.5, 0.5, wi, &target, NULL);
	struct srt_color c = one_ray(s, (struct srt_vec3){0, 0, 0},
				     (struct srt_vec3){-1, 0, -1}, 5, NULL);
	CHECK_NEAR(c.r, 1.0, 1e-6);
	srt_scene_destroy(s);
}

static void occluder_beyond_the_light_casts_no_shadow(void)
{
	/* A board under a light at height 5 (intensity 1, no fall-off,
	 * diffuse 0.5): the point below it is lit 0.5 even with an opaque
	 * sphere above the light; one between them blocks it. */
	for (int between = 0; between <= 1; between++) {
		struct srt_scene *s = srt_scene_create(NULL);
		struct srt_material m = {.color = {1, 1, 1}, .ambient = 0, .diffuse = 0.5, .specular = 0,
		.shininess = 1, .reflection = 0, .transparency = 0, .ior = 1};
		int mi = srt_scene_add_material(s, &m, NULL);
		srt_scene_add_board(s, 10, 10, mi, NULL, NULL);
		double y = between ? 2.5 : 9.0;
		srt_scene_add_sphere(s, (struct srt_vec3){0, y, 0}, 1, mi, NULL, NULL);
		struct srt_light l = {.position = {0, 5, 0}, .color = {1, 1, 1}, .intensity = 1};
		srt_scene_add_light(s, &l, NULL);
		/* look from the side at the point under the light, (0, 0, 0),
		 * past the sphere (x = 0, y 1.5..3.5) */
		struct srt_color c = one_ray(s, (struct srt_vec3){0.0, 0.5, 3},
					     (struct srt_vec3){0.0, 0.0, 0}, 0, NULL);
		/* hit point (0, 0, 0): l = (0, 1, 0), n = (0, 1, 0) */
		CHECK_NEAR(c.r, between ? 0.0 : 0.5, 1e-6);
		srt_scene_destroy(s);
	}
}

static void geometric_normal_guards_bent_normals(void)
{
	/* A mirror triangle in the plane z = 0 (geometric normal +z) whose
	 * vertex normals all lean to n_s = norm(1, 0, 0.2). A ray from
	 * (-5, 0, 1) to the origin, d = norm(5, 0, -1), has d.n_s > 0, so the
	 * shading normal turned to the viewer is -n_s and the mirror
	 * direction about it, about (-0.83, 0, -0.56), dives below the true
	 * surface. The geometric normal decides instead: (0.98, 0, 0.196),
	 * up to the white board above (ambient 1); the grey board below
	 * (ambient 0.5) must not be what the mirror shows. */
	struct srt_scene *s = srt_scene_create(NULL);
	struct srt_material mirror = {.color = {1, 1, 1}, .ambient = 0, .diffuse = 0, .specular = 0,
		.shininess = 1, .reflection = 1.0, .transparency = 0, .ior = 1};
	struct srt_material white = {.color = {1, 1, 1}, .ambient = 1, .diffuse = 0, .specular = 0,
		.shininess = 1, .reflection = 0, .transparency = 0, .ior = 1};
	struct srt_material grey = {.color = {1, 1, 1}, .ambient = 0.5, .diffuse = 0, .specular = 0,
		.shininess = 1, .reflection = 0, .transparency = 0, .ior = 1};
	int mi = srt_scene_add_material(s, &mirror, NULL);
	int wi = srt_scene_add_material(s, &white, NULL);
	int gi = srt_scene_add_material(s, &grey, NULL);
	struct mesh *m = mesh_create(3, 1, true, false, false, false);
	if (!CHECK(m != NULL))
		return;
	m->pos[0] = v3(-10, -10, 0);
	m->pos[1] = v3(10, -10, 0);
	m->pos[2] = v3(0, 10, 0);
	for (int k = 0; k < 3; k++)
		m->normal[k] = v3_norm(v3(1, 0, 0.2));
	m->tri[0][0] = 0;
	m->tri[0][1] = 1;
	m->tri[0][2] = 2;
	CHECK(scene_add_mesh(s, m, mi, NULL, NULL) == 0);
	struct srt_pivot up = {{0, 0, 5}, {-90, 0, 0}, 1};   /* faces -z */
	struct srt_pivot down = {{0, 0, -5}, {90, 0, 0}, 1}; /* faces +z */
	srt_scene_add_board(s, 100, 100, wi, &up, NULL);
	srt_scene_add_board(s, 100, 100, gi, &down, NULL);
	struct srt_color c = one_ray(s, (struct srt_vec3){-5, 0, 1},
				     (struct srt_vec3){0, 0, 0}, 1, NULL);
	CHECK_NEAR(c.r, 1.0, 1e-6);
	srt_scene_destroy(s);
}

static void weight_cut_off_bounds_the_ray_tree(void)
{
	/* A sphere that reflects and refracts half and half inside a mirror
	 * sphere doubles the rays at each level without a cut-off; with it a
	 * ray weighing less than 1/512 is not traced, so at most about
	 * 2^10 rays follow one pixel however deep the limit. */
	struct srt_scene *s = srt_scene_create(NULL);
	struct srt_material half = {.color = {1, 1, 1}, .ambient = 0.1, .diffuse = 0, .specular = 0,
		.shininess = 1, .reflection = 0.5, .transparency = 0.5, .ior = 1.3};
	struct srt_material mirror = {.color = {1, 1, 1}, .ambient = 0.1, .diffuse = 0, .specular = 0,
		.shininess = 1, .reflection = 0.9, .transparency = 0, .ior = 1};
	int hi = srt_scene_add_material(s, &half, NULL);
	int mi = srt_scene_add_material(s, &mirror, NULL);
	srt_scene_add_sphere(s, (struct srt_vec3){0, 0, 0}, 1, hi, NULL, NULL);
	srt_scene_add_sphere(s, (struct srt_vec3){0, 0, 0}, 3, mi, NULL, NULL);
	struct srt_render_stats st, st0;
	struct srt_vec3 from = {0.3, 0.2, 2}, at = {0.3, 0.2, 0};
	one_ray(s, from, at, SRT_MAX_DEPTH, &st);
	CHECK(st.secondary_rays > 20);
	CHECK(st.secondary_rays < 4096);
	/* min_weight 0 traces them all: at depth 14 more than the cut-off
	 * lets through at depth 64 */
	one_ray_w(s, from, at, 14, 0.0, &st0);
	CHECK(st0.secondary_rays > st.secondary_rays);
	srt_scene_destroy(s);
}

/* Finite but huge colours and intensities (the fuzzer's finding: red
 * 1e300 under a light of 1e300 overflows double in the diffuse term)
 * saturate at FLT_MAX, the image's largest value, instead of storing +inf. */
static void huge_radiance_saturates(void)
{
	struct srt_error err = {.code = SRT_OK};
	struct srt_scene *s = srt_scene_create(&err);
	struct srt_material m = srt_material_default();
	m.color = (struct srt_color){1e300, 1, 1};
	int mat = srt_scene_add_material(s, &m, &err);
	CHECK(srt_scene_add_sphere(s, (struct srt_vec3){0, 0, 0}, 3, mat, NULL, &err) >= 0);
	struct srt_light l = {.position = {0, 0, 10}, .color = {1, 1, 1}, .intensity = 1e300};
	CHECK(srt_scene_add_light(s, &l, &err) >= 0);
	if (!CHECK(srt_scene_commit(s, &err)))
		return;
	struct srt_camera_desc d = srt_scene_camera(s);
	struct srt_render_settings st = srt_scene_settings(s);
	st.width = st.height = 9;
	struct srt_image *img = test_render(s, &d, &st, NULL, &err);
	if (CHECK(img != NULL)) {
		struct srt_color c = srt_image_pixel(img, 4, 4);
		/* red overflows double; green and blue (1e300 x 1) are beyond
		 * FLT_MAX: all three saturate */
		CHECK(c.r == FLT_MAX && c.g == FLT_MAX && c.b == FLT_MAX);
		for (int y = 0; y < 9; y++)
			for (int x = 0; x < 9; x++) {
				struct srt_color p = srt_image_pixel(img, x, y);
				CHECK(isfinite(p.r) && isfinite(p.g) && isfinite(p.b));
			}
	}
	srt_image_destroy(img);
	srt_scene_destroy(s);
}

const struct test_case tests_tracer[] = {
	{"huge_radiance_saturates", huge_radiance_saturates},
	{"mirror_chain_stops_at_depth", mirror_chain_stops_at_depth},
	{"total_internal_reflection_keeps_the_weight",
	 total_internal_reflection_keeps_the_weight},
	{"refraction_enters_and_leaves", refraction_enters_and_leaves},
	{"board_glass_is_thin", board_glass_is_thin},
	{"occluder_beyond_the_light_casts_no_shadow",
	 occluder_beyond_the_light_casts_no_shadow},
	{"geometric_normal_guards_bent_normals", geometric_normal_guards_bent_normals},
	{"weight_cut_off_bounds_the_ray_tree", weight_cut_off_bounds_the_ray_tree},
	{NULL, NULL},
};
