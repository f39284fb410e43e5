/* The light buffer (accel/light_buffer.h): on seeded random scenes of
 * spheres and boards, some of them glass, with lights inside, beside and
 * far from them, every shadow segment gets from it bit for bit the answer
 * of the hierarchy and of the linear walk; every shape that crosses a
 * segment is in the cell's list; rays it cannot vouch for, cells a mesh
 * may cross and scenes beyond its budget go to the hierarchy; and on the
 * thesis's scene it answers every shadow ray with a short list. Then rays
 * chosen to break it: directions of any length, scenes from 1e-300 to
 * 1e148 across, origins from afar, along cube edges and cell boundaries,
 * shapes tangent to those and boards edge-on to the light, the budget's
 * edges and recommits, NaN and infinite extents, segments ending at the
 * near bound and beside their light. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "accel/light_buffer.h"
#include "geometry/mesh.h"
#include "render/query.h"
#include "scene/surface.h"
#include "test.h"

static struct vec3 in_box(struct test_rng *g, double h)
{
	return v3(h * (2 * test_rand(g) - 1), h * (2 * test_rand(g) - 1),
		  h * (2 * test_rand(g) - 1));
}

static struct vec3 unit_dir(struct test_rng *g)
{
	for (;;) {
		struct vec3 d = in_box(g, 1.0);
		double l2 = v3_dot(d, d);
		if (l2 > 1e-6 && l2 <= 1.0)
			return v3_scale(d, 1.0 / sqrt(l2));
	}
}

static struct srt_vec3 sv(struct vec3 p)
{
	return (struct srt_vec3){p.x, p.y, p.z};
}

/* 30 spheres and 6 tilted boards in [-5, 5]^3, a third of them glass, and
 * 6 point lights: one inside a sphere, one a hair off a sphere's surface,
 * the others anywhere in [-8, 8]^3. */
static struct srt_scene *random_scene(struct test_rng *g)
{
	struct srt_error err = {.code = SRT_OK};
	struct srt_scene *s = srt_scene_create(&err);
	struct srt_material opaque = srt_material_default(), glass = srt_material_default();
	glass.transparency = 0.7;
	glass.color = (struct srt_color){0.9, 0.6, 0.3};
	int mo = srt_scene_add_material(s, &opaque, &err);
	int mg = srt_scene_add_material(s, &glass, &err);
	struct vec3 first = v3(0, 0, 0);
	double first_r = 1.0;
	for (int i = 0; i < 30; i++) {
		struct vec3 c = in_box(g, 5.0);
		double r = 0.1 + 1.4 * test_rand(g);
		if (i == 0)
			first = c, first_r = r;
		srt_scene_add_sphere(s, sv(c), r, i % 3 ? mo : mg, NULL, &err);
	}
	for (int i = 0; i < 6; i++) {
		struct srt_pivot p = srt_pivot_identity();
		p.translate = sv(in_box(g, 5.0));
		p.rotate_deg = sv(in_box(g, 180.0));
		srt_scene_add_board(s, 1 + 4 * test_rand(g), 1 + 4 * test_rand(g), i % 2 ? mo : mg,
				    &p, &err);
	}
	for (int k = 0; k < 6; k++) {
		struct vec3 p = in_box(g, 8.0);
		if (k == 0)
			p = first; /* inside the first sphere */
		if (k == 1) /* just outside it */
			p = v3_madd(first, v3(0, 1, 0), first_r * (1 + 1e-9));
		struct srt_light L = {.position = sv(p), .color = {1, 1, 1}, .intensity = 10,
				      .falloff = SRT_FALLOFF_INVERSE_SQUARE};
		srt_scene_add_light(s, &L, &err);
	}
	if (!CHECK(err.code == SRT_OK) || !CHECK(srt_scene_commit(s, &err))) {
		srt_scene_destroy(s);
		return NULL;
	}
	return s;
}

static bool same_rgb(struct rgb a, struct rgb b)
{
	return memcmp(&a, &b, sizeof a) == 0;
}

/* The tracer's shadow ray (render/tracer.c) from the hit of a ray from
 * eye in direction d to light k, or false for none (no hit, or the light
 * behind the surface). */
static bool shadow_ray_of(const struct srt_scene *s, struct vec3 eye, struct vec3 d, size_t k,
			  struct ray *sr)
{
	struct ray r = {eye, d, 0.0, INFINITY};
	struct hit h;
	if (!scene_intersect(s, &r, &h, QUERY_BVH))
		return false;
	struct surface sf;
	scene_surface(s, &r, &h, &sf);
	struct vec3 ng = v3_dot(d, sf.ng) < 0.0 ? sf.ng : v3_neg(sf.ng);
	const struct srt_light *L = &s->lights[k];
	struct vec3 to = v3_sub(v3(L->position.x, L->position.y, L->position.z), sf.point);
	double dist = v3_len(to), eps = ray_offset_eps(sf.point, eye);
	if (!(dist > eps))
		return false;
	struct vec3 l = v3_scale(to, 1.0 / dist);
	if (v3_dot(l, ng) <= 0.0)
		return false;
	*sr = (struct ray){ray_offset_origin(sf.point, ng, l, eps), l, 0.0, dist};
	return true;
}

/* Every shape the segment crosses is listed (unless it lies beyond the
 * segment's reach by its near bound, which the query skips anyway). */
static bool lists_every_crossing(const struct srt_scene *s, const struct ray *sr,
				 const struct light_buffer_entry *list, uint32_t n)
{
	double length = sr->tmax * v3_len(sr->dir);
	for (size_t i = 0; i < s->nshapes; i++) {
		struct tri_hit th;
		if (!shape_prim_intersect(&s->shapes[i], 0, sr, NULL, &th))
			continue;
		bool found = false;
		for (uint32_t j = 0; j < n; j++)
			found |= list[j].shape == i && !(list[j].near > length);
		if (!found)
			return false;
	}
	return true;
}

struct tally {
	long rays, vouched, shadowed, through, mismatch, missing;
};

/* One ray to light k: the buffer's answer must be the hierarchy's, and,
 * where the buffer vouches for the ray, the walk's too and its list must
 * hold every shape the segment crosses. (Where it does not, it is the
 * hierarchy's by construction; the hierarchy and the walk can part on
 * rays from 1e16 times a shape's size away, where the sphere test is
 * rounding noise and the boxes cull differently: not the buffer's.) */
static void tally_ray(const struct srt_scene *s, size_t k, const struct ray *r, struct tally *c,
		      const char *what)
{
	c->rays++;
	uint32_t n;
	const struct light_buffer_entry *list = light_buffer_cell(s->light_buffer, k, r, &n);
	if (list) {
		c->vouched++;
		c->missing += !lists_every_crossing(s, r, list, n);
	}
	struct rgb lb = scene_shadow_light(s, k, r, QUERY_BVH, NULL);
	struct rgb bvh = scene_shadow(s, r, QUERY_BVH, NULL);
	struct rgb lin = scene_shadow(s, r, QUERY_LINEAR, NULL);
	if (!same_rgb(lb, bvh) || (list && !same_rgb(lb, lin))) {
		if (c->mismatch < 3)
			printf("    %s: buffer %g, hierarchy %g, walk %g: o (%.17g, %.17g, %.17g) "
			       "d (%.17g, %.17g, %.17g) t [%.17g, %.17g] light %zu\n",
			       what, lb.r, bvh.r, lin.r, r->origin.x, r->origin.y, r->origin.z,
			       r->dir.x, r->dir.y, r->dir.z, r->tmin, r->tmax, k);
		c->mismatch++;
	}
	c->shadowed += lin.r < 1.0;
	c->through += lb.r > 0.0 && lb.r < 1.0; /* filtered by glass */
}

/* A seeded test's report, and what each asserts of its tally: no answer
 * unlike the hierarchy's, no crossing missing from its cell's list. */
static void tally_done(const struct tally *c, const char *what)
{
	printf("    %s: %ld rays, %ld from the buffer, %ld shadowed, %ld through glass\n", what,
	       c->rays, c->vouched, c->shadowed, c->through);
	CHECK(c->missing == 0);
	CHECK(c->mismatch == 0);
}

static void answers_are_the_hierarchys_bit_for_bit(void)
{
	struct test_rng g = {1986};
	struct tally c = {0};
	for (int sc = 0; sc < 6; sc++) {
		struct srt_scene *s = random_scene(&g);
		if (!s)
			return;
		CHECK(s->light_buffer != NULL);
		for (int i = 0; i < 6000; i++) {
			struct vec3 eye = in_box(&g, 9.0), d = unit_dir(&g);
			for (size_t k = 0; k < s->nlights; k++) {
				struct ray sr;
				/* from surfaces as the tracer makes them, and from
				 * anywhere to the light */
				if (i % 2) {
					const struct srt_light *L = &s->lights[k];
					struct vec3 to = v3_sub(v3(L->position.x, L->position.y,
								   L->position.z), eye);
					double dist = v3_len(to);
					sr = (struct ray){eye, v3_scale(to, 1.0 / dist), 0.0, dist};
				} else if (!shadow_ray_of(s, eye, d, k, &sr)) {
					continue;
				}
				tally_ray(s, k, &sr, &c, "random");
			}
		}
		srt_scene_destroy(s);
	}
	CHECK(c.rays > 20000);
	CHECK(c.vouched > c.rays / 2); /* the buffer's own path is what is tested */
	CHECK(c.through > 100);
	tally_done(&c, "answers are the hierarchys bit for bit");
}

/* Area lights: segments from surfaces to points of a sphere light's
 * surface and of a rectangle's, as render/area_light.c makes them (ending
 * an offset short of the light), get the hierarchy's answer too; the
 * buffer widens its cells by the light's reach. */
static void area_light_samples_get_the_hierarchys_answer(void)
{
	struct test_rng g = {1987};
	struct tally tl = {0};
	for (int sc = 0; sc < 4; sc++) {
		struct srt_scene *s = random_scene(&g);
		if (!s)
			return;
		struct srt_error err = {.code = SRT_OK};
		struct srt_light sl = {.position = sv(in_box(&g, 7.0)), .color = {1, 1, 1},
				       .intensity = 10, .shape = SRT_LIGHT_SPHERE,
				       .radius = 0.2 + test_rand(&g)};
		struct srt_light rl = {.position = sv(in_box(&g, 7.0)), .color = {1, 1, 1},
				       .intensity = 10, .shape = SRT_LIGHT_RECT,
				       .edge_u = {1.5, 0, 0.3}, .edge_v = {0, 0.2, 2.0}};
		int ks = srt_scene_add_light(s, &sl, &err), kr = srt_scene_add_light(s, &rl, &err);
		if (!CHECK(ks >= 0 && kr >= 0) || !CHECK(srt_scene_commit(s, &err))) {
			srt_scene_destroy(s);
			return;
		}
		for (int i = 0; i < 8000; i++) {
			/* towards the scene's middle, where the shapes are */
			struct vec3 eye = in_box(&g, 9.0);
			struct vec3 d = v3_norm(v3_sub(in_box(&g, 3.0), eye));
			struct ray r = {eye, d, 0.0, INFINITY};
			struct hit h;
			if (!scene_intersect(s, &r, &h, QUERY_BVH))
				continue;
			struct surface sf;
			scene_surface(s, &r, &h, &sf);
			struct vec3 ng = v3_dot(d, sf.ng) < 0.0 ? sf.ng : v3_neg(sf.ng);
			double eps = ray_offset_eps(sf.point, eye);
			for (int smp = 0; smp < 6; smp++) {
				int which = smp % 2;
				size_t k = (size_t)(which ? kr : ks);
				const struct srt_light *L = &s->lights[k];
				struct vec3 c = v3(L->position.x, L->position.y, L->position.z);
				struct vec3 q = which ? v3_madd(v3_madd(c, v3(1.5, 0, 0.3), test_rand(&g) - 0.5),
								v3(0, 0.2, 2.0), test_rand(&g) - 0.5)
						      : v3_madd(c, unit_dir(&g), L->radius);
				struct vec3 to = v3_sub(q, sf.point);
				double dist = v3_len(to);
				if (!(dist > eps))
					continue;
				struct vec3 l = v3_scale(to, 1.0 / dist);
				if (v3_dot(l, ng) <= 0.0)
					continue;
				struct vec3 o = ray_offset_origin(sf.point, ng, l, eps);
				struct vec3 end = v3_madd(sf.point, l, dist);
				struct ray sr = {o, l, 0.0, dist - ray_offset_eps(end, o)};
				tally_ray(s, k, &sr, &tl, "area");
			}
		}
		srt_scene_destroy(s);
	}
	CHECK(tl.rays > 10000);
	CHECK(tl.vouched > tl.rays / 2);
	tally_done(&tl, "area lights");
}

/* Two glass spheres on one shadow ray: the product of their filters is
 * taken in the objects' order whoever finds them, so the hierarchy, the
 * buffer and the walk agree to the bit (in either order of adding them). */
static void glass_behind_glass_filters_in_one_order(void)
{
	for (int order = 0; order < 2; order++) {
		struct srt_error err = {.code = SRT_OK};
		struct srt_scene *s = srt_scene_create(&err);
		struct srt_material a = srt_material_default(), b = srt_material_default();
		a.transparency = 0.3, a.color = (struct srt_color){0.7, 0.11, 0.9};
		b.transparency = 0.9, b.color = (struct srt_color){0.13, 0.8, 0.3};
		int ma = srt_scene_add_material(s, &a, &err), mb = srt_scene_add_material(s, &b, &err);
		srt_scene_add_sphere(s, (struct srt_vec3){0, 2, 0}, 0.5, order ? mb : ma, NULL, &err);
		srt_scene_add_sphere(s, (struct srt_vec3){0, 4, 0}, 0.5, order ? ma : mb, NULL, &err);
		struct srt_light L = {.position = {0, 6, 0}, .color = {1, 1, 1}, .intensity = 1};
		srt_scene_add_light(s, &L, &err);
		if (!CHECK(srt_scene_commit(s, &err))) {
			srt_scene_destroy(s);
			return;
		}
		struct ray sr = {v3(0, 0, 0), v3(0, 1, 0), 0.0, 6.0};
		uint32_t n = 0;
		CHECK(light_buffer_cell(s->light_buffer, 0, &sr, &n) != NULL && n == 2);
		struct rgb lb = scene_shadow_light(s, 0, &sr, QUERY_BVH, NULL);
		struct rgb lin = scene_shadow(s, &sr, QUERY_LINEAR, NULL);
		CHECK(same_rgb(lb, lin) && same_rgb(lb, scene_shadow(s, &sr, QUERY_BVH, NULL)));
		/* 0.3 (0.7, 0.11, 0.9) x 0.9 (0.13, 0.8, 0.3) */
		CHECK_NEAR(lb.r, 0.27 * 0.7 * 0.13, 1e-15);
		CHECK_NEAR(lb.g, 0.27 * 0.11 * 0.8, 1e-15);
		CHECK_NEAR(lb.b, 0.27 * 0.9 * 0.3, 1e-15);
		srt_scene_destroy(s);
	}
}

/* A triangle at y = 5 under a point light at y = 10, with a unit sphere
 * at the origin or not, committed; NULL (the checks failed) when the
 * commit or the light buffer did not come. */
static struct srt_scene *triangle_under_light(bool with_sphere)
{
	struct srt_error err = {.code = SRT_OK};
	struct srt_scene *s = srt_scene_create(&err);
	if (with_sphere)
		srt_scene_add_sphere(s, (struct srt_vec3){0, 0, 0}, 1.0, -1, NULL, &err);
	struct mesh *m = mesh_create(3, 1, false, false, false, false);
	m->pos[0] = v3(-1, 5, -1), m->pos[1] = v3(1, 5, -1), m->pos[2] = v3(0, 5, 1);
	m->tri[0][0] = 0, m->tri[0][1] = 1, m->tri[0][2] = 2;
	scene_add_mesh(s, m, -1, NULL, &err);
	struct srt_light L = {.position = {0, 10, 0}, .color = {1, 1, 1}, .intensity = 1};
	srt_scene_add_light(s, &L, &err);
	if (!CHECK(srt_scene_commit(s, &err)) || !CHECK(s->light_buffer != NULL)) {
		srt_scene_destroy(s);
		return NULL;
	}
	return s;
}

/* What goes to the hierarchy: a segment that does not end at its light
 * (farther than eta), one starting behind its origin (tmin < 0), and the
 * cells a mesh may cross; a scene beyond the budget has no buffer. */
static void what_it_cannot_vouch_for_goes_to_the_hierarchy(void)
{
	struct srt_scene *s = triangle_under_light(true);
	if (!s)
		return;
	uint32_t n;
	/* straight down from the light: through the triangle's cells */
	struct ray down = {v3(0, 1, 0), v3(0, 1, 0), 0.0, 9.0};
	CHECK(light_buffer_cell(s->light_buffer, 0, &down, &n) == NULL);
	/* sideways, far from the triangle: the buffer answers */
	struct ray side = {v3(10, 10, 0), v3(-1, 0, 0), 0.0, 10.0};
	CHECK(light_buffer_cell(s->light_buffer, 0, &side, &n) != NULL && n == 0);
	struct ray short_of = side;
	short_of.tmax = 9.9; /* ends 0.1 before the light: eta is 1e-5 here */
	CHECK(light_buffer_cell(s->light_buffer, 0, &short_of, &n) == NULL);
	struct ray behind = side;
	behind.tmin = -1.0;
	CHECK(light_buffer_cell(s->light_buffer, 0, &behind, &n) == NULL);
	srt_scene_destroy(s);

	/* the budget: more shapes than LIGHT_BUFFER_MAX_SHAPES */
	struct srt_error err = {.code = SRT_OK};
	struct srt_light L = {.position = {0, 10, 0}, .color = {1, 1, 1}, .intensity = 1};
	s = srt_scene_create(&err);
	size_t nshapes = LIGHT_BUFFER_MAX_SHAPES + 1;
	for (size_t i = 0; i < nshapes; i++)
		srt_scene_add_sphere(s, (struct srt_vec3){(double)i, 0, 0}, 0.25, -1, NULL, &err);
	srt_scene_add_light(s, &L, &err);
	CHECK(srt_scene_commit(s, &err) && s->light_buffer == NULL);
	srt_scene_destroy(s);
}

/* The thesis's scene: every shadow ray from its floor and spheres is
 * answered by the buffer, with a list of 1.7 shapes on average (measured;
 * bound 2.5): what makes it cheaper than the hierarchy. */
static void the_thesis_scene_is_answered_with_short_lists(void)
{
	struct srt_error err = {.code = SRT_OK};
	struct srt_scene *s = srt_scene_create_default(&err);
	if (!CHECK(s != NULL) || !CHECK(srt_scene_commit(s, &err))) {
		srt_scene_destroy(s);
		return;
	}
	struct test_rng g = {2010};
	struct vec3 eye = v3(0, 7, 16);
	long rays = 0, vouched = 0, listed = 0;
	for (int i = 0; i < 20000; i++) {
		struct vec3 at = v3(12 * test_rand(&g) - 6, 2.2 * test_rand(&g), 12 * test_rand(&g) - 6);
		struct vec3 d = v3_norm(v3_sub(at, eye));
		for (size_t k = 0; k < s->nlights; k++) {
			struct ray sr;
			if (!shadow_ray_of(s, eye, d, k, &sr))
				continue;
			rays++;
			uint32_t n;
			if (light_buffer_cell(s->light_buffer, k, &sr, &n)) {
				vouched++;
				listed += n;
			}
		}
	}
	CHECK(rays > 40000);
	CHECK(vouched == rays);
	CHECK(vouched > 0 && (double)listed / (double)vouched < 2.5);
	srt_scene_destroy(s);
}
/* ---- the buffer against the hierarchy on rays chosen to break it ---- */

static struct vec3 light_pos(const struct srt_scene *s, size_t k)
{
	const struct srt_light *L = &s->lights[k];
	return v3(L->position.x, L->position.y, L->position.z);
}

/* A segment from o to light k, aimed as the tracer aims its shadow rays. */
static struct ray to_light(const struct srt_scene *s, size_t k, struct vec3 o)
{
	struct vec3 to = v3_sub(light_pos(s, k), o);
	double dist = v3_len(to);
	return (struct ray){o, v3_scale(to, 1.0 / dist), 0.0, dist};
}

/* The buffer's, the hierarchy's and the linear walk's answers, one bit
 * pattern. */
static bool three_agree(const struct srt_scene *s, size_t k, const struct ray *r)
{
	struct rgb lb = scene_shadow_light(s, k, r, QUERY_BVH, NULL);
	return same_rgb(lb, scene_shadow(s, r, QUERY_BVH, NULL)) &&
	       same_rgb(lb, scene_shadow(s, r, QUERY_LINEAR, NULL));
}

/* A direction of any length, the distance scaled to match (the segment
 * unchanged): the near bound is against the segment's length t |d|, not
 * t, or a shape nearer than |d| t but farther than t from the light is
 * skipped (d of length 2: half the shapes on the way). */
static void directions_of_any_length_keep_the_answers(void)
{
	struct test_rng g = {7};
	struct tally c = {0};
	for (int sc = 0; sc < 3; sc++) {
		struct srt_scene *s = random_scene(&g);
		if (!s)
			return;
		for (int i = 0; i < 3000; i++) {
			size_t k = (size_t)(test_rand(&g) * s->nlights);
			struct ray r = to_light(s, k, in_box(&g, 9.0));
			double f = i % 3 == 0   ? 2.0
				   : i % 3 == 1 ? 0.5
						: ldexp(1 + test_rand(&g), (int)(6 * test_rand(&g)) - 3);
			r.dir = v3_scale(r.dir, f);
			r.tmax /= f;
			tally_ray(s, k, &r, &c, "direction of length f");
		}
		srt_scene_destroy(s);
	}
	CHECK(c.vouched > c.rays * 3 / 4);
	CHECK(c.shadowed > c.rays / 10);
	tally_done(&c, "directions of any length keep the answers");
}

/* A scene of meshes alone lists no shape anywhere; the cells no triangle
 * can reach still answer (an empty list, not "ask the hierarchy"). */
static void a_scene_of_meshes_alone_has_empty_cells(void)
{
	struct srt_scene *s = triangle_under_light(false);
	if (!s)
		return;
	uint32_t n = 7;
	struct ray side = {v3(10, 10, 0), v3(-1, 0, 0), 0.0, 10.0};
	CHECK(light_buffer_cell(s->light_buffer, 0, &side, &n) != NULL && n == 0);
	struct ray down = {v3(0, 1, 0), v3(0, 1, 0), 0.0, 9.0};
	CHECK(light_buffer_cell(s->light_buffer, 0, &down, &n) == NULL);
	CHECK(same_rgb(scene_shadow_light(s, 0, &down, QUERY_BVH, NULL), rgb(0, 0, 0)));
	srt_scene_destroy(s);
}

/* An origin a subnormal distance from its light: the buffer does not
 * take the cell of an infinite face coordinate (an int conversion of inf
 * or NaN, undefined: -fsanitize=float-cast-overflow reports it) but asks
 * the hierarchy, whose answer it then is. */
static void an_origin_on_top_of_the_light_asks_the_hierarchy(void)
{
	struct srt_error err = {.code = SRT_OK};
	struct srt_scene *s = srt_scene_create(&err);
	srt_scene_add_sphere(s, (struct srt_vec3){0, 0, 0}, 1.0, -1, NULL, &err);
	srt_scene_add_sphere(s, (struct srt_vec3){1e-300, 10, 0}, 1e-300, -1, NULL, &err);
	struct srt_light L = {.position = {0, 10, 0}, .color = {1, 1, 1}, .intensity = 1};
	srt_scene_add_light(s, &L, &err);
	if (!CHECK(srt_scene_commit(s, &err)) || !CHECK(s->light_buffer != NULL)) {
		srt_scene_destroy(s);
		return;
	}
	const double gaps[] = {0x1p-1074, 1e-310, 0x1p-1021, 0x1p-1001};
	for (size_t i = 0; i < sizeof gaps / sizeof *gaps; i++) {
		/* the origin gaps[i] beside the light, the direction towards it */
		struct ray r = {v3(gaps[i], 10, 0), v3(-1, 0, 0), 0.0, gaps[i]};
		uint32_t n = 99;
		CHECK(light_buffer_cell(s->light_buffer, 0, &r, &n) == NULL);
		CHECK(three_agree(s, 0, &r));
	}
	/* from 2^-1000 on, the cube's cells answer, and the same */
	struct ray r = {v3(0x1p-1000, 10, 0), v3(-1, 0, 0), 0.0, 0x1p-1000};
	uint32_t n = 99;
	CHECK(light_buffer_cell(s->light_buffer, 0, &r, &n) != NULL && n == 1);
	CHECK(three_agree(s, 0, &r));
	srt_scene_destroy(s);
}

/* A random scene of nsph spheres and nbrd boards (turned anyhow, or a
 * quarter turn about an axis: flat boxes) in [-5, 5]^3 scaled by sc and
 * moved by off, and 6 lights in [-8, 8]^3 likewise: one at a sphere's
 * centre, one on its surface, one at a board's centre (edge-on to it),
 * one in a board's plane beside it. */
static struct srt_scene *scaled_scene(struct test_rng *g, double sc, struct vec3 off, int nsph,
				      int nbrd, bool quarter_turns)
{
	struct srt_error err = {.code = SRT_OK};
	struct srt_scene *s = srt_scene_create(&err);
	struct srt_material glass = srt_material_default();
	glass.transparency = 0.7;
	glass.color = (struct srt_color){0.9, 0.6, 0.3};
	int mg = srt_scene_add_material(s, &glass, &err);
	struct vec3 sphere = v3(0, 0, 0), board = v3(0, 0, 0);
	double radius = 0.0;
	for (int i = 0; i < nsph; i++) {
		struct vec3 c = v3_add(off, v3_scale(in_box(g, 5.0), sc));
		double r = sc * (0.1 + 1.4 * test_rand(g));
		if (i == 0)
			sphere = c, radius = r;
		srt_scene_add_sphere(s, sv(c), r, i % 3 ? -1 : mg, NULL, &err);
	}
	for (int i = 0; i < nbrd; i++) {
		struct srt_pivot p = srt_pivot_identity();
		struct vec3 c = v3_add(off, v3_scale(in_box(g, 5.0), sc));
		if (i == 0)
			board = c;
		p.translate = sv(c);
		p.rotate_deg = quarter_turns ? (struct srt_vec3){i % 3 == 1 ? 90 : 0, 0, i % 3 == 2 ? 90 : 0}
					     : sv(in_box(g, 180.0));
		p.scale = sc * (0.5 + test_rand(g));
		srt_scene_add_board(s, 1 + 4 * test_rand(g), 1 + 4 * test_rand(g), i % 2 ? -1 : mg,
				    &p, &err);
	}
	const struct vec3 at[] = {sphere, v3_add(sphere, v3(radius, 0, 0)), board,
				  v3_add(board, v3(sc * 20 * test_rand(g), 0, 0))};
	for (int k = 0; k < 6; k++) {
		struct vec3 p = k < 4 ? at[k] : v3_add(off, v3_scale(in_box(g, 8.0), sc));
		struct srt_light L = {.position = sv(p), .color = {1, 1, 1}, .intensity = 10};
		srt_scene_add_light(s, &L, &err);
	}
	if (!CHECK(err.code == SRT_OK) || !CHECK(srt_scene_commit(s, &err))) {
		srt_scene_destroy(s);
		return NULL;
	}
	return s;
}

/* Scenes from 1e-300 to 1e148 across, at the origin and away from it;
 * shadow rays from surfaces, from anywhere, from 1 to 1e7 times the scene
 * away and from just inside the buffer's bound on |o| + t (3e11 times its
 * eta: spheres 1e6 times their size away, and at 1e148, products of
 * coordinates beyond the doubles' range), along cube edges, corners and
 * cell boundaries (dyadic offsets from the light: exact), ending a hair
 * either side of the light, and starting anywhere along the segment. */
static void scales_and_offsets_keep_the_answers(void)
{
	struct test_rng g = {31337};
	const double scales[] = {1e-300, 1e-150, 1e-20, 1e-3, 1.0, 1e3, 1e20, 1e100, 1e140, 1e148};
	struct tally c = {0};
	for (size_t i = 0; i < sizeof scales / sizeof *scales; i++)
		for (int moved = 0; moved < 2; moved++) {
			double sc = scales[i];
			struct vec3 off = moved ? v3_scale(v3(1, -2, 3), 7 * sc) : v3(0, 0, 0);
			struct srt_scene *s = scaled_scene(&g, sc, off, 25, 8, i % 2);
			if (!s)
				return;
			double eta = s->light_buffer ? s->light_buffer->eta : 0.0;
			for (int j = 0; j < 300; j++) {
				struct vec3 eye = v3_add(off, v3_scale(in_box(&g, 9.0), sc));
				struct vec3 d = unit_dir(&g);
				for (size_t k = 0; k < s->nlights; k++) {
					struct vec3 L = light_pos(s, k);
					struct ray r;
					if (shadow_ray_of(s, eye, d, k, &r))
						tally_ray(s, k, &r, &c, "from a surface");
					r = to_light(s, k, eye);
					tally_ray(s, k, &r, &c, "from anywhere");
					struct ray moved_end = r;
					moved_end.tmax += (2 * test_rand(&g) - 1) * eta;
					tally_ray(s, k, &moved_end, &c, "its end moved");
					moved_end = r;
					moved_end.tmin = r.tmax * test_rand(&g);
					tally_ray(s, k, &moved_end, &c, "a later start");
					double far = sc * pow(10.0, 7 * test_rand(&g));
					r = to_light(s, k, v3_madd(off, unit_dir(&g), far));
					tally_ray(s, k, &r, &c, "from far");
					if (eta > 0.0) {
						r = to_light(s, k, v3_madd(L, unit_dir(&g), 3e11 * eta));
						tally_ray(s, k, &r, &c, "from the bound");
					}
					double q[3];
					for (int a = 0; a < 3; a++) {
						int m = (int)(5 * test_rand(&g));
						q[a] = m == 0 ? 1.0 : m == 1 ? -1.0 : m == 2 ? 0.0
						     : m == 3 ? -1.0 + 2.0 * (int)(33 * test_rand(&g)) / 32
							      : 2 * test_rand(&g) - 1;
					}
					q[(int)(3 * test_rand(&g))] = test_rand(&g) < 0.5 ? 1.0 : -1.0;
					double D = sc * ldexp(1.0, (int)(8 * test_rand(&g)) - 2);
					r = to_light(s, k, v3_add(L, v3(D * q[0], D * q[1], D * q[2])));
					tally_ray(s, k, &r, &c, "along an edge or boundary");
				}
			}
			srt_scene_destroy(s);
		}
	CHECK(c.vouched > c.rays / 2);
	CHECK(c.shadowed > c.rays / 4);
	tally_done(&c, "scales and offsets keep the answers");
}

/* Shapes laid against the cube's cell boundaries as the light sees them:
 * spheres tangent to a boundary plane q_a = u q_m (u = -1 + 2i/32) from
 * either side, boards edge-on to the light (their plane through it, on a
 * boundary plane: u = 0 and the cube's edges), and rays exactly in those
 * planes and along cube edges and corners (dyadic, so q = o - L is exact
 * and the face coordinate is the boundary itself). */
static void shapes_on_cell_boundaries_and_edge_on_boards(void)
{
	struct test_rng g = {4096};
	struct tally c = {0};
	for (int sc = 0; sc < 8; sc++) {
		struct srt_error err = {.code = SRT_OK};
		struct srt_scene *s = srt_scene_create(&err);
		struct srt_material glass = srt_material_default();
		glass.transparency = 0.5;
		int mg = srt_scene_add_material(s, &glass, &err);
		struct vec3 L = v3(0.5, -0.25, 0.125);
		for (int i = 0; i < 40; i++) {
			/* a direction on a boundary plane of face +-m, then the
			 * sphere beside it, tangent to the plane */
			int m = (int)(3 * test_rand(&g)), a = (m + 1) % 3, b = (m + 2) % 3;
			double sg = test_rand(&g) < 0.5 ? -1.0 : 1.0;
			double u = -1.0 + 2.0 * (int)(33 * test_rand(&g)) / 32;
			double v = 2 * test_rand(&g) - 1, D = 1 + 6 * test_rand(&g), r = 0.05 + 0.4 * test_rand(&g);
			double q[3];
			q[m] = sg * D, q[a] = u * D, q[b] = v * D;
			/* the plane's unit normal: (e_a - u sg e_m) / sqrt(1 + u^2) */
			double nl = sqrt(1 + u * u), side = test_rand(&g) < 0.5 ? -1.0 : 1.0;
			double nrm[3] = {0, 0, 0};
			nrm[a] = side / nl, nrm[m] = -side * u * sg / nl;
			struct vec3 cen = v3(L.x + q[0] + r * nrm[0], L.y + q[1] + r * nrm[1],
					     L.z + q[2] + r * nrm[2]);
			srt_scene_add_sphere(s, sv(cen), r, i % 2 ? mg : -1, NULL, &err);
		}
		for (int i = 0; i < 6; i++) {
			/* boards in the planes x = L.x, y = L.y, z = L.z, off to a side */
			struct srt_pivot p = srt_pivot_identity();
			int ax = i % 3;
			p.rotate_deg = (struct srt_vec3){ax == 1 ? 90.0 : 0.0, 0.0, ax == 0 ? 90.0 : 0.0};
			double off = (i < 3 ? 1 : -1) * (2 + 2 * test_rand(&g));
			struct vec3 t = L;
			if (ax == 0) /* normal x after the z turn: board in x = L.x */
				t.y += off;
			else if (ax == 1) /* normal z: z = L.z */
				t.x += off;
			else /* normal y: y = L.y */
				t.z += off;
			p.translate = sv(t);
			srt_scene_add_board(s, 1 + 2 * test_rand(&g), 1 + 2 * test_rand(&g), i % 2 ? mg : -1,
					    &p, &err);
		}
		struct srt_light Ls = {.position = sv(L), .color = {1, 1, 1}, .intensity = 1};
		srt_scene_add_light(s, &Ls, &err);
		if (!CHECK(err.code == SRT_OK) || !CHECK(srt_scene_commit(s, &err))) {
			srt_scene_destroy(s);
			return;
		}
		for (int i = 0; i < 20000; i++) {
			double q[3];
			int m = (int)(3 * test_rand(&g));
			for (int k = 0; k < 3; k++) {
				int kind = (int)(4 * test_rand(&g));
				q[k] = kind == 0 ? -1.0 + 2.0 * (int)(33 * test_rand(&g)) / 32
				       : kind == 1 ? 0.0
				       : kind == 2 ? (test_rand(&g) < 0.5 ? 1.0 : -1.0)
						   : 2 * test_rand(&g) - 1;
			}
			q[m] = test_rand(&g) < 0.5 ? 1.0 : -1.0;
			double D = ldexp(1.0, (int)(5 * test_rand(&g)) - 1) * (1 + (int)(8 * test_rand(&g)));
			struct vec3 o = v3(L.x + D * q[0], L.y + D * q[1], L.z + D * q[2]);
			struct ray r = to_light(s, 0, o);
			tally_ray(s, 0, &r, &c, "boundary");
		}
		srt_scene_destroy(s);
	}
	CHECK(c.vouched > c.rays / 2);
	CHECK(c.shadowed > c.rays / 20);
	tally_done(&c, "shapes on cell boundaries and edge on boards");
}

/* Rays of NaN, infinite, inverted and empty extents, from r. */
static void odd_rays(const struct srt_scene *s, size_t k, const struct ray *r, int i,
		     struct tally *c)
{
	const double odd[] = {NAN, INFINITY, -INFINITY, -0.0, 0.0, DBL_MIN, 1e300};
	struct ray o = *r;
	double v = odd[i / 8 % 7];
	switch (i % 8) {
	case 0: o.tmax = v; break;
	case 1: o.tmin = v; break;
	case 2: o.tmin = r->tmax, o.tmax = r->tmin; break;
	case 3: o.origin.x = v; break;
	case 4: o.dir.y = v; break;
	case 5: o.tmin = o.tmax; break;
	case 6: o.tmin = nextafter(o.tmax, 0.0); break;
	default: o.dir = v3(0, 0, 0); o.origin = v3_add(o.origin, v3_scale(r->dir, r->tmax)); break;
	}
	tally_ray(s, k, &o, c, "odd");
}

/* The budget's edges: 256 shapes and 64 lights have a buffer, one more
 * shape or light none; a recommit after adding a light and an object
 * rebuilds it for the new scene; a column of 40 glass spheres is more
 * than a list (16) and the hierarchy's shadow set (32) hold; and odd
 * rays. Each answered as the hierarchy and the walk do. */
static void budget_edges_recommits_and_odd_rays(void)
{
	struct test_rng g = {64256};
	struct srt_error err = {.code = SRT_OK};
	struct srt_material glass = srt_material_default();
	glass.transparency = 0.9, glass.color = (struct srt_color){0.99, 0.97, 0.95};
	struct tally c = {0};
	for (int variant = 0; variant < 3; variant++) {
		struct srt_scene *s = srt_scene_create(&err);
		int mg = srt_scene_add_material(s, &glass, &err);
		int nsh = variant == 2 ? 48 : LIGHT_BUFFER_MAX_SHAPES;
		int nli = variant == 1 ? LIGHT_BUFFER_MAX_LIGHTS : 2;
		for (int i = 0; i < 40; i++)
			srt_scene_add_sphere(s, (struct srt_vec3){0, 0.25 * i, 0}, 0.1, mg, NULL, &err);
		for (int i = 40; i < nsh; i++) { /* clear of the column */
			struct vec3 p = in_box(&g, 20.0);
			p.x = 3.0 + fabs(p.x);
			srt_scene_add_sphere(s, sv(p), 0.2 + test_rand(&g), i % 4 ? -1 : mg, NULL,
					     &err);
		}
		struct srt_light L = {.position = {0, 11, 0}, .color = {1, 1, 1}, .intensity = 1};
		srt_scene_add_light(s, &L, &err);
		for (int k = 1; k < nli; k++) {
			L.position = sv(in_box(&g, 25.0));
			srt_scene_add_light(s, &L, &err);
		}
		for (int round = 0; round < 2; round++) {
			if (!CHECK(err.code == SRT_OK) || !CHECK(srt_scene_commit(s, &err)))
				break;
			bool within = s->nshapes <= LIGHT_BUFFER_MAX_SHAPES &&
				      s->nlights <= LIGHT_BUFFER_MAX_LIGHTS;
			CHECK((s->light_buffer != NULL) == within);
			CHECK(!s->light_buffer || s->light_buffer->nlights == s->nlights);
			/* down the glass column */
			struct ray col = {v3(0, -1, 0), v3(0, 1, 0), 0.0, 12.0};
			uint32_t n;
			CHECK(light_buffer_cell(s->light_buffer, 0, &col, &n) == NULL);
			tally_ray(s, 0, &col, &c, "column");
			struct rgb t = scene_shadow_light(s, 0, &col, QUERY_BVH, NULL);
			/* 40 filters, until the added sphere closes the column */
			CHECK_NEAR(t.r, variant != 1 && round == 1 ? 0.0 : pow(0.9 * 0.99, 40), 1e-12);
			for (int i = 0; i < 4000; i++) {
				size_t k = (size_t)(test_rand(&g) * s->nlights);
				struct ray r = to_light(s, k, in_box(&g, 25.0));
				tally_ray(s, k, &r, &c, "budget");
				odd_rays(s, k, &r, i, &c);
			}
			/* one more: a shape (beyond the budget, or a blocker in
			 * the smaller scene) or a light */
			if (variant == 1) {
				L.position = (struct srt_vec3){1, 2, 3};
				srt_scene_add_light(s, &L, &err);
			} else {
				srt_scene_add_sphere(s, (struct srt_vec3){0, 10.5, 0}, 0.2, -1, NULL, &err);
			}
		}
		/* the smaller scene's new sphere now stops the column */
		if (variant == 2) {
			struct ray col = {v3(0, -1, 0), v3(0, 1, 0), 0.0, 12.0};
			CHECK(same_rgb(scene_shadow_light(s, 0, &col, QUERY_BVH, NULL), rgb(0, 0, 0)));
			uint32_t n;
			CHECK(light_buffer_cell(s->light_buffer, 0, &col, &n) == NULL);
			struct ray beside = to_light(s, 0, v3(0.1, 10, 0)); /* through the new one */
			CHECK(light_buffer_cell(s->light_buffer, 0, &beside, &n) != NULL && n >= 1);
			CHECK(same_rgb(scene_shadow_light(s, 0, &beside, QUERY_BVH, NULL), rgb(0, 0, 0)));
			tally_ray(s, 0, &beside, &c, "recommitted");
		}
		srt_scene_destroy(s);
	}
	CHECK(c.vouched > 1000);
	tally_done(&c, "budget edges recommits and odd rays");
}

/* The point of shape sh nearest to L (a sphere's, or a board's: L's
 * projection onto its plane, clamped to the rectangle). */
static struct vec3 nearest_point(const struct shape *sh, struct vec3 L)
{
	if (sh->kind == SHAPE_SPHERE) {
		struct vec3 c = sh->w.sphere.center, to = v3_sub(L, c);
		return v3_madd(c, to, sh->w.sphere.radius / v3_len(to));
	}
	const struct board_geom *b = &sh->w.board;
	struct vec3 d = v3_sub(L, b->c);
	double a = v3_dot(d, b->u) / v3_dot(b->u, b->u), w = v3_dot(d, b->w) / v3_dot(b->w, b->w);
	a = a < -1 ? -1 : a > 1 ? 1 : a;
	w = w < -1 ? -1 : w > 1 ? 1 : w;
	return v3_add(b->c, v3_add(v3_scale(b->u, a), v3_scale(b->w, w)));
}

/* The near bound's edge: shadow rays that cross a shape a hair from its
 * point nearest the light, so that their length is within rounding of
 * the light's distance to the shape (what a near rounded up, or taken
 * without the segment's stray end, would cull): from just behind that
 * point (the crossing), on it, and just before it. */
static void shadows_at_the_near_bound(void)
{
	struct test_rng g = {1234};
	struct tally c = {0};
	long crossed = 0;
	for (int sc = 0; sc < 4; sc++) {
		struct srt_scene *s = random_scene(&g);
		if (!s)
			return;
		for (size_t k = 0; k < s->nlights; k++) {
			struct vec3 L = light_pos(s, k);
			for (size_t i = 0; i < s->nshapes; i++) {
				struct vec3 p = nearest_point(&s->shapes[i], L);
				struct vec3 away = v3_sub(p, L);
				double dist = v3_len(away);
				if (!(dist > 1e-3))
					continue; /* the light inside or on the shape */
				away = v3_scale(away, 1.0 / dist);
				const double gaps[] = {1e-6, 1e-9, 1e-12, 1e-15, 0.0, -1e-15, -1e-12, -1e-9};
				for (size_t j = 0; j < sizeof gaps / sizeof *gaps; j++) {
					struct vec3 o = v3_madd(p, away, gaps[j] * dist);
					/* and sideways a little, off the exact normal */
					if (j % 2)
						o = v3_add(o, v3_scale(in_box(&g, 1e-7), dist));
					struct ray r = to_light(s, k, o);
					/* ending at the light, or as far short of it
					 * as the buffer lets a segment end */
					if (j % 4 >= 2)
						r.tmax -= 0.49 * s->light_buffer->eta * test_rand(&g);
					struct tri_hit th;
					crossed += shape_prim_intersect(&s->shapes[i], 0, &r, NULL, &th);
					tally_ray(s, k, &r, &c, "near");
				}
			}
		}
		srt_scene_destroy(s);
	}
	printf("    %ld crossing their shape\n", crossed);
	CHECK(c.vouched > c.rays * 9 / 10);
	CHECK(crossed > c.rays / 4);
	tally_done(&c, "shadows at the near bound");
}

/* A segment whose end strays from its light by more than the bounds'
 * widening: the shape it ends in lies in another face's cells entirely
 * (off the light's +y side, the segment coming along -x), so only the
 * hierarchy can answer it. Ends within eta of it (0.9 w, w = eta / 0.9
 * for a point light) are the buffer's. */
static void a_segment_ending_beside_its_light_is_not_the_buffers(void)
{
	struct srt_error err = {.code = SRT_OK};
	struct srt_scene *s = srt_scene_create(&err);
	srt_scene_add_sphere(s, (struct srt_vec3){0, 0, 0}, 1.0, -1, NULL, &err);
	struct srt_light L = {.position = {0, 10, 0}, .color = {1, 1, 1}, .intensity = 1};
	srt_scene_add_light(s, &L, &err);
	if (!CHECK(srt_scene_commit(s, &err)) || !CHECK(s->light_buffer != NULL)) {
		srt_scene_destroy(s);
		return;
	}
	double eta = s->light_buffer->eta; /* 1e-5: the scene's extent is 10 */
	CHECK_NEAR(eta, 1e-5, 1e-20);
	srt_scene_destroy(s);
	struct tally c = {0};
	const double strays[] = {0.45, 0.9, 1.1, 2.0, 4.0, 8.0};
	for (size_t i = 0; i < sizeof strays / sizeof *strays; i++) {
		s = srt_scene_create(&err);
		srt_scene_add_sphere(s, (struct srt_vec3){0, 0, 0}, 1.0, -1, NULL, &err);
		/* a sphere of radius eta / 4 where the segment ends, strays[i]
		 * eta above the light */
		double y = 10 + strays[i] * eta;
		srt_scene_add_sphere(s, (struct srt_vec3){0, y, 0}, 0.25 * eta, -1, NULL, &err);
		srt_scene_add_light(s, &L, &err);
		if (!CHECK(srt_scene_commit(s, &err))) {
			srt_scene_destroy(s);
			return;
		}
		struct ray r = {v3(5, y, 0), v3(-1, 0, 0), 0.0, 5.0};
		uint32_t n;
		const struct light_buffer_entry *list = light_buffer_cell(s->light_buffer, 0, &r, &n);
		CHECK((list != NULL) == (strays[i] < 1.0));
		tally_ray(s, 0, &r, &c, "stray");
		CHECK(same_rgb(scene_shadow_light(s, 0, &r, QUERY_BVH, NULL), rgb(0, 0, 0)));
		srt_scene_destroy(s);
	}
	tally_done(&c, "a segment ending beside its light is not the buffers");
}

const struct test_case tests_light_buffer[] = {
	{"answers_are_the_hierarchys_bit_for_bit", answers_are_the_hierarchys_bit_for_bit},
	{"area_light_samples_get_the_hierarchys_answer",
	 area_light_samples_get_the_hierarchys_answer},
	{"glass_behind_glass_filters_in_one_order", glass_behind_glass_filters_in_one_order},
	{"what_it_cannot_vouch_for_goes_to_the_hierarchy",
	 what_it_cannot_vouch_for_goes_to_the_hierarchy},
	{"the_thesis_scene_is_answered_with_short_lists",
	 the_thesis_scene_is_answered_with_short_lists},
	{"directions_of_any_length_keep_the_answers", directions_of_any_length_keep_the_answers},
	{"a_scene_of_meshes_alone_has_empty_cells", a_scene_of_meshes_alone_has_empty_cells},
	{"an_origin_on_top_of_the_light_asks_the_hierarchy",
	 an_origin_on_top_of_the_light_asks_the_hierarchy},
	{"scales_and_offsets_keep_the_answers", scales_and_offsets_keep_the_answers},
	{"shapes_on_cell_boundaries_and_edge_on_boards",
	 shapes_on_cell_boundaries_and_edge_on_boards},
	{"budget_edges_recommits_and_odd_rays", budget_edges_recommits_and_odd_rays},
	{"shadows_at_the_near_bound", shadows_at_the_near_bound},
	{"a_segment_ending_beside_its_light_is_not_the_buffers",
	 a_segment_ending_beside_its_light_is_not_the_buffers},
	{NULL, NULL},
};
