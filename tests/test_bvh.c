/* The BVH (accel/bvh*) and the watertight triangle test: agreement with
 * the linear walk on seeded random scenes, the vector kernels against the
 * portable ones, closed meshes that must not leak, degenerate and
 * non-finite input, and the tree's own invariants. */
#include <float.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "accel/bvh.h"
#include "accel/bvh_sah.h"
#include "render/query.h"
#include "geometry/triangle.h"
#include "geometry/triangle_wt.h"
#include "scene/scene_impl.h"
#include "test.h"

/* Sanitizer builds run fewer leak rays (they are 10-20 times slower); the
 * release run shoots the full million a mesh. */
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define LEAK_POINTS 200
#else
#define LEAK_POINTS 1000
#endif
#define LEAK_DIRS 1000

static struct vec3 random_dir(struct test_rng *g)
{
	for (;;) {
		struct vec3 d = v3(2 * test_rand(g) - 1, 2 * test_rand(g) - 1, 2 * test_rand(g) - 1);
		double l2 = v3_dot(d, d);
		if (l2 > 1e-6 && l2 <= 1.0)
			return v3_scale(d, 1.0 / sqrt(l2));
	}
}

static struct vec3 random_in_box(struct test_rng *g, double h)
{
	return v3(h * (2 * test_rand(g) - 1), h * (2 * test_rand(g) - 1),
		  h * (2 * test_rand(g) - 1));
}

/* ---- an icosphere: the icosahedron, each triangle split in four per level,
 * midpoints pushed to the unit sphere and shared between neighbours */

struct edge_map {
	uint64_t *key;
	uint32_t *val;
	size_t cap;
};

static uint32_t midpoint(struct edge_map *em, struct vec3 *pos, size_t *nv, uint32_t a,
			 uint32_t b)
{
	uint64_t k = a < b ? (uint64_t)a << 32 | b : (uint64_t)b << 32 | a;
	size_t i = (size_t)((k * 0x9e3779b97f4a7c15ull) >> 20) % em->cap;
	while (em->key[i] != UINT64_MAX) {
		if (em->key[i] == k)
			return em->val[i];
		i = (i + 1) % em->cap;
	}
	pos[*nv] = v3_norm(v3_scale(v3_add(pos[a], pos[b]), 0.5));
	em->key[i] = k;
	em->val[i] = (uint32_t)*nv;
	return (uint32_t)(*nv)++;
}

static struct mesh *icosphere(int level)
{
	static const double t = 1.6180339887498949;
	static const double v0[12][3] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
					 {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
					 {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
	static const uint32_t f0[20][3] = {
		{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11},
		{1, 5, 9}, {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
		{3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8}, {3, 8, 9},
		{4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
	size_t ntri = 20, nv = 12;
	for (int l = 0; l < level; l++)
		ntri *= 4;
	size_t maxv = ntri / 2 + 2; /* Euler: V = F / 2 + 2 */
	struct vec3 *pos = malloc(maxv * sizeof *pos);
	uint32_t(*tri)[3] = malloc(ntri * sizeof *tri);
	uint32_t(*next)[3] = malloc(ntri * sizeof *next);
	struct edge_map em = {malloc(3 * ntri * sizeof(uint64_t)),
			      malloc(3 * ntri * sizeof(uint32_t)), 3 * ntri};
	for (int i = 0; i < 12; i++)
		pos[i] = v3_norm(v3(v0[i][0], v0[i][1], v0[i][2]));
	memcpy(tri, f0, sizeof f0);
	size_t n = 20;
	for (int l = 0; l < level; l++) {
		for (size_t i = 0; i < em.cap; i++)
			em.key[i] = UINT64_MAX;
		for (size_t i = 0; i < n; i++) {
			uint32_t a = tri[i][0], b = tri[i][1], c = tri[i][2];
			uint32_t ab = midpoint(&em, pos, &nv, a, b);
			uint32_t bc = midpoint(&em, pos, &nv, b, c);
			uint32_t ca = midpoint(&em, pos, &nv, c, a);
			uint32_t out[4][3] = {{a, ab, ca}, {b, bc, ab}, {c, ca, bc}, {ab, bc, ca}};
			memcpy(next[4 * i], out, sizeof out);
		}
		n *= 4;
		memcpy(tri, next, n * sizeof *tri);
	}
	struct mesh *m = mesh_create(nv, ntri, false, false, false, false);
	memcpy(m->pos, pos, nv * sizeof *pos);
	memcpy(m->tri, tri, ntri * sizeof *tri);
	free(pos);
	free(tri);
	free(next);
	free(em.key);
	free(em.val);
	return m;
}

/* ---- random scenes */

static int add_materials(struct srt_scene *s)
{
	struct srt_material m = srt_material_default();
	int opaque = srt_scene_add_material(s, &m, NULL);
	m.transparency = 0.5;
	m.color = (struct srt_color){0.9, 0.5, 0.2};
	srt_scene_add_material(s, &m, NULL);
	m.transparency = 0.8;
	m.color = (struct srt_color){0.3, 0.9, 0.6};
	srt_scene_add_material(s, &m, NULL);
	return opaque;
}

static struct srt_pivot random_pivot(struct test_rng *g, double spread)
{
	struct srt_pivot p = srt_pivot_identity();
	struct vec3 t = random_in_box(g, spread);
	p.translate = (struct srt_vec3){t.x, t.y, t.z};
	p.rotate_deg = (struct srt_vec3){360 * test_rand(g), 360 * test_rand(g),
					 360 * test_rand(g)};
	p.scale = 0.5 + 1.5 * test_rand(g);
	return p;
}

/* A soup of n random triangles in a box of half-size h, one of the three
 * materials each when per_tri. */
static struct mesh *soup(struct test_rng *g, size_t n, double h, bool per_tri)
{
	struct mesh *m = mesh_create(3 * n, n, false, false, false, per_tri);
	for (size_t i = 0; i < n; i++) {
		struct vec3 c = random_in_box(g, h);
		for (int k = 0; k < 3; k++) {
			m->pos[3 * i + k] = v3_add(c, random_in_box(g, 0.6));
			m->tri[i][k] = (uint32_t)(3 * i + (size_t)k);
		}
		if (per_tri)
			m->tri_material[i] = (int)(test_rand(g) * 3);
	}
	return m;
}

static struct srt_scene *random_scene(struct test_rng *g, bool transparent)
{
	struct srt_scene *s = srt_scene_create(NULL);
	add_materials(s);
	int nsph = 3 + (int)(test_rand(g) * 12), nboard = 1 + (int)(test_rand(g) * 5);
	for (int i = 0; i < nsph; i++) {
		struct vec3 c = random_in_box(g, 5);
		int mat = transparent ? (int)(test_rand(g) * 3) : 0;
		srt_scene_add_sphere(s, (struct srt_vec3){c.x, c.y, c.z}, 0.2 + 1.3 * test_rand(g),
				     mat, NULL, NULL);
	}
	for (int i = 0; i < nboard; i++) {
		struct srt_pivot p = random_pivot(g, 5);
		int mat = transparent ? (int)(test_rand(g) * 3) : 0;
		srt_scene_add_board(s, 0.5 + 2.5 * test_rand(g), 0.5 + 2.5 * test_rand(g), mat,
				    &p, NULL);
	}
	for (int i = 0; i < 2; i++) {
		struct srt_pivot p = random_pivot(g, 4);
		int mat = transparent ? (int)(test_rand(g) * 3) : 0;
		scene_add_mesh(s, icosphere(2), mat, &p, NULL);
	}
	scene_add_mesh(s, soup(g, 150, 5, transparent), 0, NULL, NULL);
	CHECK(srt_scene_commit(s, NULL));
	return s;
}

static bool same_t(double a, double b)
{
	return fabs(a - b) <= 1e-9 * fmax(fabs(a), fabs(b));
}

/* The closest hit through the BVH equals the linear walk's, and so does
 * what shadow rays let through (transparent objects in half the scenes). */
static void agrees_with_linear(void)
{
	struct test_rng g = {2024};
	int rays = 0, hits = 0, bad_hit = 0, bad_obj = 0, bad_t = 0, bad_tr = 0;
	for (int sc = 0; sc < 40; sc++) {
		struct srt_scene *s = random_scene(&g, sc % 2 == 1);
		for (int i = 0; i < 500; i++) {
			struct vec3 o = random_in_box(&g, 8);
			/* toward the objects, at any speed (directions need not be unit) */
			struct vec3 d = v3_scale(v3_sub(random_in_box(&g, 5), o),
						 0.1 + 3 * test_rand(&g));
			struct ray rl = {o, d, 0.0, INFINITY}, rb = rl;
			struct hit hl, hb;
			bool l = scene_intersect(s, &rl, &hl, QUERY_LINEAR);
			bool b = scene_intersect(s, &rb, &hb, QUERY_BVH);
			rays++;
			hits += l;
			if (l != b) {
				bad_hit++;
				continue;
			}
			if (l) {
				bad_obj += hl.object != hb.object;
				bad_t += !same_t(hl.t, hb.t) || rb.tmax != hb.t;
			}
			/* a shadow segment between two points */
			struct vec3 e = random_in_box(&g, 8);
			struct ray sr = {o, v3_sub(e, o), 0.0, 1.0};
			struct rgb tl = scene_transmittance(s, &sr, QUERY_LINEAR);
			struct rgb tb = scene_transmittance(s, &sr, QUERY_BVH);
			bad_tr += !(fabs(tl.r - tb.r) <= 1e-12 && fabs(tl.g - tb.g) <= 1e-12 &&
				    fabs(tl.b - tb.b) <= 1e-12);
		}
		srt_scene_destroy(s);
	}
	printf("  %d rays, %d hits\n", rays, hits);
	CHECK(hits > rays / 3); /* the scenes are not empty to these rays */
	CHECK(bad_hit == 0);
	CHECK(bad_obj == 0);
	CHECK(bad_t == 0);
	CHECK(bad_tr == 0);
	if (bad_hit + bad_obj + bad_t + bad_tr)
		fprintf(stderr, "  %d rays: %d hit/miss, %d object, %d t, %d shadow differ\n",
			rays, bad_hit, bad_obj, bad_t, bad_tr);
}

/* A segment through a glass sphere crosses two of its surfaces and
 * filters once; through a mesh with one opaque triangle, nothing. */
static void shadow_filters_once(void)
{
	struct srt_scene *s = srt_scene_create(NULL);
	add_materials(s);
	srt_scene_add_sphere(s, (struct srt_vec3){0, 0, 0}, 1.0, 1, NULL, NULL);
	struct mesh *m = icosphere(1);
	m->tri_material = malloc(m->ntri * sizeof *m->tri_material);
	for (size_t i = 0; i < m->ntri; i++)
		m->tri_material[i] = 2;
	struct srt_pivot p = srt_pivot_identity();
	p.translate = (struct srt_vec3){0, 5, 0};
	scene_add_mesh(s, m, -1, &p, NULL);
	CHECK(srt_scene_commit(s, NULL));
	struct ray r = {v3(0, 0, -3), v3(0, 0, 1), 0.0, 6.0};
	struct rgb t = scene_transmittance(s, &r, QUERY_BVH);
	CHECK_NEAR(t.r, 0.45, 1e-15);
	CHECK_NEAR(t.g, 0.25, 1e-15);
	CHECK_NEAR(t.b, 0.10, 1e-15);
	/* through the mesh (material 2, twice crossed): 0.8 * (0.3, 0.9, 0.6) */
	struct ray r2 = {v3(0, 5, -3), v3(0, 0, 1), 0.0, 6.0};
	t = scene_transmittance(s, &r2, QUERY_BVH);
	CHECK_NEAR(t.r, 0.24, 1e-15);
	CHECK_NEAR(t.g, 0.72, 1e-15);
	CHECK_NEAR(t.b, 0.48, 1e-15);
	/* one opaque triangle on the far side stops it */
	struct ray probe = {v3(0, 5, -3), v3(0, 0, 1), 0.0, INFINITY};
	struct hit h;
	CHECK(scene_intersect(s, &probe, &h, QUERY_BVH) && h.object == 1);
	struct ray back = {v3(0, 5, 3), v3(0, 0, -1), 0.0, INFINITY};
	CHECK(scene_intersect(s, &back, &h, QUERY_BVH) && h.object == 1);
	s->shapes[1].w.mesh->tri_material[h.prim] = 0;
	t = scene_transmittance(s, &r2, QUERY_BVH);
	CHECK(t.r == 0.0 && t.g == 0.0 && t.b == 0.0);
	/* the segment ending before the sphere sees nothing */
	struct ray shortr = {v3(0, 0, -3), v3(0, 0, 1), 0.0, 1.5};
	t = scene_transmittance(s, &shortr, QUERY_BVH);
	CHECK(t.r == 1.0 && t.g == 1.0 && t.b == 1.0);
	srt_scene_destroy(s);
}

static bool same_hit(bool a, const struct hit *ha, bool b, const struct hit *hb)
{
	if (a != b)
		return false;
	return !a || (ha->t == hb->t && ha->object == hb->object && ha->prim == hb->prim &&
		      ha->alpha == hb->alpha && ha->beta == hb->beta);
}

/* Shoots rays with the AVX2 kernels and the portable ones: bit for bit. */
static int compare_paths(struct srt_scene *s, struct test_rng *g, int n, double spread)
{
	int bad = 0;
	for (int i = 0; i < n; i++) {
		struct vec3 o = random_in_box(g, spread);
		struct vec3 d = random_dir(g);
		struct ray r1 = {o, d, 0.0, INFINITY}, r2 = r1;
		struct hit h1, h2;
		s->bvh->simd = true;
		bool a = scene_intersect(s, &r1, &h1, QUERY_BVH);
		struct ray sr = {o, v3_scale(d, 4.0), 0.0, 1.0};
		struct rgb t1 = scene_transmittance(s, &sr, QUERY_BVH);
		s->bvh->simd = false;
		bool b = scene_intersect(s, &r2, &h2, QUERY_BVH);
		struct rgb t2 = scene_transmittance(s, &sr, QUERY_BVH);
		bad += !same_hit(a, &h1, b, &h2) || r1.tmax != r2.tmax || t1.r != t2.r ||
		       t1.g != t2.g || t1.b != t2.b;
	}
	return bad;
}

static void simd_matches_portable(void)
{
	if (!bvh_simd_available()) {
		printf("  skip: no AVX2 on this machine (the portable path ran everywhere)\n");
		return;
	}
	struct test_rng g = {99};
	int bad = 0;
	for (int sc = 0; sc < 10; sc++) {
		struct srt_scene *s = random_scene(&g, sc % 2 == 0);
		bad += compare_paths(s, &g, 2000, 8);
		srt_scene_destroy(s);
	}
	/* and from inside a finely tessellated closed mesh */
	struct srt_scene *s = srt_scene_create(NULL);
	scene_add_mesh(s, icosphere(5), -1, NULL, NULL);
	CHECK(srt_scene_commit(s, NULL));
	bad += compare_paths(s, &g, 20000, 0.5);
	srt_scene_destroy(s);
	CHECK(bad == 0);
}

static bool same_tree(const struct bvh *a, const struct bvh *b)
{
	return a->nnodes == b->nnodes && a->ntris4 == b->ntris4 && a->nprims == b->nprims &&
	       !memcmp(a->nodes, b->nodes, a->nnodes * sizeof *a->nodes) &&
	       !memcmp(a->tris, b->tris, a->ntris4 * sizeof *a->tris) &&
	       (!a->nprims || !memcmp(a->prims, b->prims, a->nprims * sizeof *a->prims));
}

/* The environment switch of the portable path is read at commit; the
 * build's vector binning and partition make the very same tree. */
static void no_simd_switch(void)
{
	struct test_rng g = {12};
	struct srt_scene *big = random_scene(&g, false);
	scene_add_mesh(big, icosphere(6), -1, NULL, NULL); /* parallel build too */
	CHECK(srt_scene_commit(big, NULL));
	struct bvh *with = big->bvh;
	big->bvh = NULL;
	setenv("SEWERRT_NO_SIMD", "1", 1);
	CHECK(srt_scene_commit(big, NULL));
	unsetenv("SEWERRT_NO_SIMD");
	CHECK(!big->bvh->simd);
	CHECK(same_tree(with, big->bvh));
	bvh_destroy(with);
	srt_scene_destroy(big);

	setenv("SEWERRT_NO_SIMD", "1", 1);
	struct srt_scene *s = srt_scene_create(NULL);
	srt_scene_add_sphere(s, (struct srt_vec3){0, 0, 0}, 1, -1, NULL, NULL);
	CHECK(srt_scene_commit(s, NULL));
	CHECK(!s->bvh->simd);
	unsetenv("SEWERRT_NO_SIMD");
	CHECK(srt_scene_commit(s, NULL));
	CHECK(s->bvh->simd == bvh_simd_available());
	srt_scene_destroy(s);
}

/* ---- closed meshes */

/* Rays from points inside, in random directions: how many escape. */
static long escapes(const struct srt_scene *s, const struct vec3 *inside, int npoints,
		    struct test_rng *g)
{
	long lost = 0;
	for (int p = 0; p < npoints; p++)
		for (int i = 0; i < LEAK_DIRS; i++) {
			struct ray r = {inside[p], random_dir(g), 0.0, INFINITY};
			struct hit h;
			lost += !scene_intersect(s, &r, &h, QUERY_BVH);
		}
	return lost;
}

static void icosphere_does_not_leak(void)
{
	struct srt_scene *s = srt_scene_create(NULL);
	scene_add_mesh(s, icosphere(5), -1, NULL, NULL); /* 20480 triangles */
	CHECK(srt_scene_commit(s, NULL));
	struct test_rng g = {31337};
	struct vec3 *in = malloc(LEAK_POINTS * sizeof *in);
	for (int p = 0; p < LEAK_POINTS; p++) {
		/* uniform in the ball of radius 0.95, well inside (inradius > 0.99) */
		do
			in[p] = random_in_box(&g, 0.95);
		while (v3_dot(in[p], in[p]) > 0.95 * 0.95);
	}
	/* a tenth of the points very near the surface, where leaks show */
	for (int p = 0; p < LEAK_POINTS / 10; p++)
		in[p] = v3_scale(random_dir(&g), 0.99);
	long lost = escapes(s, in, LEAK_POINTS, &g);
	printf("  %ld of %d rays escaped the icosphere\n", lost, LEAK_POINTS * LEAK_DIRS);
	CHECK(lost <= (long)LEAK_POINTS * LEAK_DIRS / 1000000);
	free(in);
	srt_scene_destroy(s);
}

/* Rays aimed exactly at the mesh's vertices and at the midpoints of its
 * edges, from the centre and from outside: the watertight test hits every
 * one; the thesis's two-phase test misses some (printed, not checked: a
 * sample of one ray in 13, the linear walk being slow). */
static void shared_edges_and_vertices(void)
{
	struct srt_scene *s = srt_scene_create(NULL);
	scene_add_mesh(s, icosphere(4), -1, NULL, NULL);
	CHECK(srt_scene_commit(s, NULL));
	const struct mesh *m = s->shapes[0].w.mesh;
	long aimed = 0, lost = 0, lost_thesis = 0;
	for (size_t t = 0; t < m->ntri; t++)
		for (int k = 0; k < 3; k++) {
			struct vec3 a = m->pos[m->tri[t][k]], b = m->pos[m->tri[t][(k + 1) % 3]];
			struct vec3 targets[2] = {a, v3_add(v3_scale(a, 0.5), v3_scale(b, 0.5))};
			for (int j = 0; j < 2; j++) {
				struct vec3 origins[2] = {v3(0, 0, 0), v3_scale(targets[j], 3.0)};
				for (int o = 0; o < 2; o++) {
					struct vec3 d = v3_sub(targets[j], origins[o]);
					struct ray r = {origins[o], d, 0.0, INFINITY}, r2 = r;
					struct hit h;
					lost += !scene_intersect(s, &r, &h, QUERY_BVH);
					/* the linear walk is slow: one ray in 13 (prime to
					 * the 12 a triangle aims) */
					if (aimed++ % 13 == 0)
						lost_thesis += !scene_intersect(s, &r2, &h,
										QUERY_LINEAR);
				}
			}
		}
	printf("  %ld rays at edges and vertices: watertight missed %ld; the thesis's test "
	       "%ld of %ld\n", aimed, lost, lost_thesis, (aimed + 12) / 13);
	CHECK(lost == 0);
	srt_scene_destroy(s);
}

/* The Stanford bunny: inside points are midpoints between the first and
 * second crossing of random lines through it, where the BVH and the linear
 * walk (with the thesis's test) agree on both crossings. */
static void bunny_does_not_leak(void)
{
	struct srt_error err = {0};
	struct srt_scene *s = srt_scene_create(NULL);
	if (!CHECK(srt_scene_add_mesh_file(s, "tests/data/mesh/bunny.ply", -1, NULL, &err) == 0)) {
		fprintf(stderr, "  %s\n", err.message);
		srt_scene_destroy(s);
		return;
	}
	CHECK(srt_scene_commit(s, NULL));
	CHECK(s->shapes[0].w.mesh->ntri == 3674);
	struct bsphere bs = s->shapes[0].bound;
	struct test_rng g = {4242};
	struct vec3 *in = malloc(LEAK_POINTS * sizeof *in);
	int n = 0, tries = 0;
	while (n < LEAK_POINTS && tries++ < 20 * LEAK_POINTS) {
		struct vec3 aim = v3_madd(bs.center, random_in_box(&g, 1.0), 0.3 * bs.radius);
		struct vec3 from = v3_madd(bs.center, random_dir(&g), 2 * bs.radius);
		struct vec3 d = v3_sub(aim, from);
		struct ray r1 = {from, d, 0.0, INFINITY}, l1 = r1;
		struct hit h;
		if (!scene_intersect(s, &r1, &h, QUERY_BVH) ||
		    !scene_intersect(s, &l1, &h, QUERY_LINEAR) || !same_t(r1.tmax, l1.tmax))
			continue;
		double t1 = r1.tmax;
		struct ray r2 = {from, d, t1 * (1 + 1e-7), INFINITY}, l2 = r2;
		if (!scene_intersect(s, &r2, &h, QUERY_BVH) ||
		    !scene_intersect(s, &l2, &h, QUERY_LINEAR) || !same_t(r2.tmax, l2.tmax))
			continue;
		in[n++] = ray_at(&r1, 0.5 * (t1 + r2.tmax));
	}
	CHECK(n == LEAK_POINTS);
	long lost = escapes(s, in, n, &g);
	printf("  %ld of %d rays escaped the bunny\n", lost, n * LEAK_DIRS);
	CHECK(lost <= (long)n * LEAK_DIRS / 1000000);
	free(in);
	srt_scene_destroy(s);
}

/* ---- robustness */

static bool sane_hit(bool hit, const struct ray *r, const struct hit *h, double tmin)
{
	if (!hit)
		return true;
	return isfinite(h->t) && h->t > tmin && h->t == r->tmax && isfinite(h->alpha) &&
	       isfinite(h->beta);
}

static void bad_rays_miss(void)
{
	struct test_rng g = {5};
	struct srt_scene *s = random_scene(&g, true);
	const double bad[] = {NAN, INFINITY, -INFINITY, 0.0, 1e308, -1e308, 1e-310};
	const int nb = (int)(sizeof bad / sizeof bad[0]);
	int insane = 0, hits_nonfinite = 0;
	for (int i = 0; i < 4000; i++) {
		struct vec3 o = random_in_box(&g, 8), d = random_dir(&g);
		double *c = i % 2 ? &o.x + i % 3 : &d.x + i % 3;
		*c = bad[(i / 6) % nb];
		if (i % 7 == 0)
			d = v3(0, 0, 0);
		struct ray r = {o, d, 0.0, INFINITY};
		if (i % 11 == 0)
			r.tmin = NAN;
		if (i % 13 == 0)
			r.tmax = NAN;
		struct hit h;
		bool hit = scene_intersect(s, &r, &h, QUERY_BVH);
		insane += !sane_hit(hit, &r, &h, 0.0);
		bool finite = v3_finite(o) && v3_finite(d) && v3_dot(d, d) > 0 &&
			      !isnan(r.tmin) && !isnan(r.tmax);
		hits_nonfinite += hit && !finite;
		struct rgb t = scene_transmittance(s, &r, QUERY_BVH);
		insane += !(t.r >= 0 && t.r <= 1 && t.g >= 0 && t.g <= 1 && t.b >= 0 && t.b <= 1);
	}
	CHECK(insane == 0);
	CHECK(hits_nonfinite == 0);
	srt_scene_destroy(s);
}

static void degenerate_triangles(void)
{
	struct mesh *m = mesh_create(12, 6, false, false, false, false);
	struct vec3 p[12] = {
		v3(0, 0, 0), v3(1, 0, 0), v3(2, 0, 0),       /* collinear */
		v3(0, 1, 0), v3(0, 1, 0), v3(1, 1, 0),       /* a repeated vertex */
		v3(3, 3, 3), v3(3, 3, 3), v3(3, 3, 3),       /* a point */
		v3(0, 0, 5), v3(1, 0, 5), v3(0, 1, 5)};      /* a proper one */
	memcpy(m->pos, p, sizeof p);
	uint32_t tri[6][3] = {{0, 1, 2}, {3, 4, 5}, {6, 7, 8}, {9, 10, 11}, {0, 0, 0}, {2, 1, 0}};
	memcpy(m->tri, tri, sizeof tri);
	struct srt_scene *s = srt_scene_create(NULL);
	scene_add_mesh(s, m, -1, NULL, NULL);
	CHECK(srt_scene_commit(s, NULL));
	struct test_rng g = {6};
	int insane = 0, proper = 0;
	for (int i = 0; i < 20000; i++) {
		/* rays along the degenerate ones' lines and planes, too */
		struct vec3 o = random_in_box(&g, 4), d = random_dir(&g);
		if (i % 4 == 0)
			o.y = o.z = 0, d = v3(1, 0, 0);
		if (i % 4 == 1)
			o.z = 0, d.z = 0;
		struct ray r = {o, d, 0.0, INFINITY};
		struct hit h;
		bool hit = scene_intersect(s, &r, &h, QUERY_BVH);
		insane += !sane_hit(hit, &r, &h, 0.0);
		insane += hit && h.prim != 3 && !(h.prim == 1 && h.t > 0); /* only 3 has area */
		proper += hit && h.prim == 3;
	}
	CHECK(insane == 0);
	CHECK(proper > 0);
	/* straight at the proper one */
	struct ray r = {v3(0.25, 0.25, 10), v3(0, 0, -1), 0.0, INFINITY};
	struct hit h;
	CHECK(scene_intersect(s, &r, &h, QUERY_BVH) && h.prim == 3);
	CHECK_NEAR(h.t, 5.0, 1e-15);
	CHECK_NEAR(h.alpha, 0.25, 1e-15);
	CHECK_NEAR(h.beta, 0.25, 1e-15);
	srt_scene_destroy(s);
}

/* Coordinates at SRT_MAX_COORD: no overflow into NaN, and hits found. */
static void huge_coordinates(void)
{
	const double H = SRT_MAX_COORD;
	struct mesh *m = mesh_create(4, 4, false, false, false, false);
	struct vec3 p[4] = {v3(-H, -H, -H), v3(H, -H, -H), v3(0, H, -H), v3(0, 0, H)};
	memcpy(m->pos, p, sizeof p);
	uint32_t tri[4][3] = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};
	memcpy(m->tri, tri, sizeof tri);
	struct srt_scene *s = srt_scene_create(NULL);
	scene_add_mesh(s, m, -1, NULL, NULL);
	srt_scene_add_sphere(s, (struct srt_vec3){H, H, H}, H / 2, -1, NULL, NULL);
	CHECK(srt_scene_commit(s, NULL));
	struct test_rng g = {7};
	int insane = 0, inside_hits = 0;
	for (int i = 0; i < 4000; i++) {
		struct vec3 o = random_in_box(&g, H / 10), d = v3_scale(random_dir(&g), i % 2 ? H : 1);
		struct ray r = {o, d, 0.0, INFINITY};
		struct hit h;
		bool hit = scene_intersect(s, &r, &h, QUERY_BVH);
		insane += !sane_hit(hit, &r, &h, 0.0);
		inside_hits += hit && h.object == 0; /* from inside the tetrahedron */
	}
	CHECK(insane == 0);
	CHECK(inside_hits == 4000);
	/* the sphere, from the origin along the diagonal: |(H,H,H)| - H/2 */
	struct ray r = {v3(0, 0, 0), v3(1, 1, 1), H / 2, INFINITY}; /* past the tetrahedron */
	struct hit h;
	CHECK(scene_intersect(s, &r, &h, QUERY_BVH) && h.object == 1);
	CHECK_NEAR(h.t, H - H / (2 * sqrt(3.0)), 1e-12 * H);
	srt_scene_destroy(s);
}

static void empty_and_single(void)
{
	struct srt_scene *s = srt_scene_create(NULL);
	CHECK(srt_scene_commit(s, NULL));
	struct ray r = {v3(0, 0, 5), v3(0, 0, -1), 0.0, INFINITY};
	struct hit h;
	CHECK(!scene_intersect(s, &r, &h, QUERY_BVH));
	struct rgb t = scene_transmittance(s, &r, QUERY_BVH);
	CHECK(t.r == 1.0 && t.g == 1.0 && t.b == 1.0);
	CHECK(bvh_memory_bytes(s->bvh) > 0);
	srt_scene_add_sphere(s, (struct srt_vec3){0, 0, 0}, 1, -1, NULL, NULL);
	CHECK(srt_scene_commit(s, NULL)); /* re-commit rebuilds (ASan: the old is freed) */
	CHECK(scene_intersect(s, &r, &h, QUERY_BVH) && h.object == 0);
	CHECK_NEAR(h.t, 4.0, 1e-15);
	r.tmax = INFINITY;
	t = scene_transmittance(s, &r, QUERY_BVH);
	CHECK(t.r == 0.0 && t.g == 0.0 && t.b == 0.0);
	srt_scene_destroy(s);
}

/* n copies of one triangle: no plane separates their centroids. */
static struct mesh *one_spot_mesh(size_t n)
{
	struct mesh *m = mesh_create(3, n, false, false, false, false);
	m->pos[0] = v3(0, 0, 0);
	m->pos[1] = v3(1, 0, 0);
	m->pos[2] = v3(0, 1, 0);
	for (size_t i = 0; i < m->ntri; i++)
		m->tri[i][0] = 0, m->tri[i][1] = 1, m->tri[i][2] = 2;
	return m;
}

/* Many triangles on one spot (no plane separates their centroids) and
 * spheres spaced exponentially (the SAH peels one off at a time): the
 * build halves instead past its depth bound, and queries still agree. */
static void pathological_builds(void)
{
	struct srt_scene *s = srt_scene_create(NULL);
	scene_add_mesh(s, one_spot_mesh(5000), -1, NULL, NULL);
	for (int i = 0; i < 300; i++) {
		double c = pow(1.6, i - 150.0);
		srt_scene_add_sphere(s, (struct srt_vec3){c, 2, 0}, c / 4, -1, NULL, NULL);
	}
	CHECK(srt_scene_commit(s, NULL));
	struct ray r = {v3(0.2, 0.2, 1), v3(0, 0, -1), 0.0, INFINITY};
	struct hit h;
	CHECK(scene_intersect(s, &r, &h, QUERY_BVH) && h.object == 0);
	CHECK_NEAR(h.t, 1.0, 1e-15);
	int bad = 0;
	for (int i = 0; i < 300; i += 7) {
		double c = pow(1.6, i - 150.0);
		struct ray a = {v3(c, 2, 10 * c), v3(0, 0, -1), 0.0, INFINITY}, b = a;
		struct hit ha, hb;
		bool x = scene_intersect(s, &a, &ha, QUERY_BVH);
		bool y = scene_intersect(s, &b, &hb, QUERY_LINEAR);
		bad += !x || !y || ha.object != hb.object || !same_t(ha.t, hb.t);
	}
	CHECK(bad == 0);
	srt_scene_destroy(s);
}

/* ---- the tree itself */

struct walk {
	const struct bvh *b;
	const struct srt_scene *s;
	char *seen_tri;   /* per (object, prim), flattened */
	size_t *offset;   /* first flattened index of each object */
	long dup, outside, depth_max, bad_ref;
};

static bool box_contains(const struct bvh_node *n, int k, struct vec3 p)
{
	double c[3] = {p.x, p.y, p.z};
	for (int a = 0; a < 3; a++)
		if (!(c[a] >= n->lo[a][k] && c[a] <= n->hi[a][k]))
			return false;
	return true;
}

static void mark(struct walk *w, uint32_t object, uint32_t prim, const struct bvh_node *n,
		 int k)
{
	const struct shape *o = &w->s->shapes[object];
	size_t i = w->offset[object] + prim;
	w->dup += w->seen_tri[i]++ != 0;
	if (o->kind == SHAPE_MESH) {
		for (int v = 0; v < 3; v++)
			w->outside += !box_contains(n, k, o->w.mesh->pos[o->w.mesh->tri[prim][v]]);
	} else if (o->kind == SHAPE_SPHERE) {
		double rr = o->w.sphere.radius;
		struct vec3 c = o->w.sphere.center;
		w->outside += !box_contains(n, k, v3_add(c, v3(rr, rr, rr))) ||
			      !box_contains(n, k, v3_sub(c, v3(rr, rr, rr)));
	}
}

static void walk_node(struct walk *w, uint32_t idx, long depth)
{
	if (depth > w->depth_max)
		w->depth_max = depth;
	const struct bvh_node *n = &w->b->nodes[idx];
	if (n->nchild < 1 || n->nchild > BVH_WIDTH) {
		w->bad_ref++;
		return;
	}
	for (int k = 0; k < (int)n->nchild; k++) {
		uint32_t c = n->child[k];
		if (!(c & BVH_LEAF)) {
			/* children come after their parent: the walk ends */
			if (c <= idx || c >= w->b->nnodes) {
				w->bad_ref++;
				continue;
			}
			/* a child's boxes lie in its parent's box */
			const struct bvh_node *cn = &w->b->nodes[c];
			for (int j = 0; j < (int)cn->nchild; j++)
				w->outside += !box_contains(n, k, v3(cn->lo[0][j], cn->lo[1][j],
								  cn->lo[2][j])) ||
					      !box_contains(n, k, v3(cn->hi[0][j], cn->hi[1][j],
								  cn->hi[2][j]));
			walk_node(w, c, depth + 1);
		} else if (c & BVH_GENERIC) {
			uint32_t first = (c & ~(BVH_LEAF | BVH_GENERIC)) >> 2, cnt = (c & 3u) + 1;
			for (uint32_t i = first; i < first + cnt; i++)
				mark(w, w->b->prims[i].object, w->b->prims[i].prim, n, k);
		} else {
			const struct bvh_tri4 *q = &w->b->tris[c & ~BVH_LEAF];
			for (int l = 0; l < BVH_WIDTH; l++)
				if (q->object[l] != UINT32_MAX)
					mark(w, q->object[l], q->prim[l], n, k);
		}
	}
}

static void tree_invariants(void)
{
	struct test_rng g = {77};
	struct srt_scene *s = random_scene(&g, false);
	scene_add_mesh(s, icosphere(6), -1, NULL, NULL); /* 81920 triangles */
	CHECK(srt_scene_commit(s, NULL));
	const struct bvh *b = s->bvh;
	struct walk w = {b, s, NULL, malloc(s->nobjects * sizeof(size_t)), 0, 0, 0, 0};
	size_t total = 0, tris = 0;
	for (size_t i = 0; i < s->nobjects; i++) {
		w.offset[i] = total;
		size_t k = shape_prim_count(&s->shapes[i]);
		total += k;
		tris += shape_has_triangles(&s->shapes[i]) ? k : 0;
	}
	w.seen_tri = calloc(total, 1);
	walk_node(&w, 0, 1);
	size_t missing = 0;
	for (size_t i = 0; i < total; i++)
		missing += !w.seen_tri[i];
	CHECK(b->nprimitives == total);
	CHECK(b->ntriangles == tris);
	CHECK(missing == 0);
	CHECK(w.dup == 0);
	CHECK(w.outside == 0);
	CHECK(w.bad_ref == 0);
	CHECK(w.depth_max <= 68);
	/* this scene is big enough for the subtrees to be built in parallel
	 * (bvh_build.c): its queries agree with the linear walk too */
	int bad = 0;
	for (int i = 0; i < 300; i++) {
		struct vec3 o = v3_scale(random_dir(&g), 3.0);
		struct vec3 d = v3_sub(random_in_box(&g, 0.8), o);
		struct ray rl = {o, d, 0.0, INFINITY}, rb = rl;
		struct hit hl, hb;
		bool l = scene_intersect(s, &rl, &hl, QUERY_LINEAR_BOUNDS);
		bool x = scene_intersect(s, &rb, &hb, QUERY_BVH);
		bad += l != x || (l && (hl.object != hb.object || !same_t(hl.t, hb.t)));
	}
	CHECK(bad == 0);
	size_t bytes = bvh_memory_bytes(b);
	printf("  %zu primitives, %zu nodes, %zu triangle blocks, depth %ld, %.1f bytes a "
	       "primitive\n", total, b->nnodes, b->ntris4, w.depth_max, (double)bytes / total);
	/* at least a node and a block share per four triangles, at most ten times that */
	CHECK(bytes >= tris / 4 * sizeof(struct bvh_tri4));
	CHECK(bytes <= total * 10 * (sizeof(struct bvh_tri4) + sizeof(struct bvh_node)) / 4);
	free(w.seen_tri);
	free(w.offset);
	srt_scene_destroy(s);
}

/* ---- float triangle blocks (bvh.h) */

/* An icosphere with its vertices rounded to float, as a mesh read from a
 * PLY or OBJ file is. */
static double to_float(double x)
{
	/* through memory: GCC 12.2's SLP vectorizer at -O2 drops the round
	 * trip of the lanes it packs (accel/bvh.h, bvh_float_exact) */
	volatile float f = (float)x;
	return f;
}

static struct mesh *float_icosphere(int level)
{
	struct mesh *m = icosphere(level);
	for (size_t i = 0; i < m->nvert; i++)
		m->pos[i] = v3(to_float(m->pos[i].x), to_float(m->pos[i].y), to_float(m->pos[i].z));
	return m;
}

/* FNV-1a over a tree's arrays, the layout and every byte of it. */
static uint64_t tree_hash(const struct bvh *b)
{
	const struct {
		const void *p;
		size_t n;
	} part[] = {{b->nodes, b->nnodes * sizeof *b->nodes},
		    {b->tris, b->ntris4 * sizeof *b->tris},
		    {b->trisf, b->ntris4f * sizeof *b->trisf},
		    {b->prims, b->nprims * sizeof *b->prims}};
	uint64_t h = 0xcbf29ce484222325u;
	for (size_t k = 0; k < sizeof part / sizeof *part; k++)
		for (size_t i = 0; i < part[k].n; i++) {
			h ^= ((const unsigned char *)part[k].p)[i];
			h *= 0x100000001b3u;
		}
	return h;
}

/* The scenes of the recorded trees below: spheres, boards and meshes in
 * doubles with a float icosphere big enough for the parallel build
 * (81 920 triangles), the same with a soup small enough for the serial
 * one, and 5000 copies of one triangle (halved by index, the SAH has no
 * plane between equal centroids). */
static struct srt_scene *recorded_scene(int which)
{
	struct test_rng g = {31 + (unsigned long long)which};
	struct srt_scene *s = random_scene(&g, false);
	if (which == 0) {
		scene_add_mesh(s, float_icosphere(6), -1, NULL, NULL);
	} else if (which == 1) {
		scene_add_mesh(s, soup(&g, 3000, 4, false), -1, NULL, NULL);
	} else {
		scene_add_mesh(s, one_spot_mesh(5000), -1, NULL, NULL);
	}
	return s;
}

/* The build makes, byte for byte, the trees it made before its binning
 * and partition were rewritten for speed (commit f48d418), with the
 * vector code and the portable: the hashes were recorded then. A change
 * meant to change the tree records new ones, and says what it cost. */
static void build_is_the_recorded_tree(void)
{
	const uint64_t want[3] = {0x31af109afae3f2f9u, 0x603d5579cb7dcdffu, 0xeb99b9051522c155u};
	for (int which = 0; which < 3; which++)
		for (int portable = 0; portable < 2; portable++) {
			if (portable)
				setenv("SEWERRT_NO_SIMD", "1", 1);
			struct srt_scene *s = recorded_scene(which);
			CHECK(srt_scene_commit(s, NULL));
			unsetenv("SEWERRT_NO_SIMD");
			uint64_t h = tree_hash(s->bvh);
			if (h != want[which])
				printf("  scene %d%s: tree hash 0x%016llx\n", which,
				       portable ? " (portable)" : "", (unsigned long long)h);
			CHECK(h == want[which]);
			srt_scene_destroy(s);
		}
}

/* The build on 1, 2, 3 and 16 threads makes the recorded trees: the
 * number of processors never changes the tree (nor, then, an image). */
static void build_same_for_any_threads(void)
{
	const uint64_t want[2] = {0x31af109afae3f2f9u, 0x603d5579cb7dcdffu};
	const int threads[] = {1, 2, 3, 16};
	for (int which = 0; which < 2; which++) {
		struct srt_scene *s = recorded_scene(which);
		CHECK(srt_scene_commit(s, NULL));
		for (size_t t = 0; t < sizeof threads / sizeof *threads; t++) {
			struct bvh *b = bvh_build_threads(s->shapes, s->nshapes, threads[t], NULL);
			CHECK(b != NULL);
			if (b)
				CHECK(tree_hash(b) == want[which]);
			bvh_destroy(b);
		}
		srt_scene_destroy(s);
	}
}


#if (defined(__x86_64__) || defined(__i386__)) && defined(__GNUC__)
/* float_down_avx2 and float_up_avx2 (the vector fill of the references)
 * on four lanes, against float_down and float_up lane by lane; true when
 * all agree bit for bit. */
__attribute__((target("avx2"))) static bool rounding_lanes_agree(const double x[4])
{
	float down[4], up[4];
	_mm_storeu_ps(down, float_down_avx2(_mm256_loadu_pd(x)));
	_mm_storeu_ps(up, float_up_avx2(_mm256_loadu_pd(x)));
	bool same = true;
	for (int k = 0; k < 4; k++) {
		float d = float_down(x[k]), u = float_up(x[k]);
		same &= !memcmp(&d, &down[k], sizeof d) && !memcmp(&u, &up[k], sizeof u);
	}
	return same;
}

/* The vector rounding outwards to float gives float_down's and float_up's
 * bits: at the edges of float's range, its subnormals, zeros of both
 * signs, infinities, NaN, and on random doubles of every magnitude and on
 * floats and their neighbours. */
static void vector_rounding_outwards(void)
{
	if (!bvh_simd_available()) {
		printf("  skip: no AVX2 on this machine (the portable fill ran everywhere)\n");
		return;
	}
	const double edge[] = {0.0, -0.0, 1.0, -1.0, 0.1, -0.1, 1.0 + 0x1p-30, -1.0 - 0x1p-30,
			       FLT_MAX, -FLT_MAX, (double)FLT_MAX * (1.0 + 0x1p-30),
			       -(double)FLT_MAX * (1.0 + 0x1p-30), (double)FLT_MAX * 2,
			       -(double)FLT_MAX * 2, 0x1p-149, -0x1p-149, 0x1p-150, -0x1p-150,
			       0x1p-160, -0x1p-160, DBL_TRUE_MIN, -DBL_TRUE_MIN, FLT_MIN,
			       -FLT_MIN, 0x1p-126 * (1.0 - 0x1p-30), INFINITY, -INFINITY, NAN,
			       -NAN, 1e300, -1e300, 16777217.0, -16777217.0};
	size_t ne = sizeof edge / sizeof *edge;
	int bad = 0;
	for (size_t i = 0; i < ne; i++) {
		double x[4] = {edge[i], edge[(i + 1) % ne], edge[(i + 7) % ne], edge[(i + 13) % ne]};
		bad += !rounding_lanes_agree(x);
	}
	struct test_rng g = {808};
	for (int i = 0; i < 100000; i++) {
		double x[4];
		for (int k = 0; k < 4; k++) {
			double m = ldexp(test_rand(&g), (int)(test_rand(&g) * 600) - 300);
			if (i % 3 == 1) /* a float, or the double next to one */
				m = (double)(float)m + (test_rand(&g) < 0.5 ? 0.0 : m * 0x1p-40);
			x[k] = test_rand(&g) < 0.5 ? -m : m;
		}
		bad += !rounding_lanes_agree(x);
	}
	CHECK(bad == 0);
}
#endif

/* bvh_float_exact against the round trip through a float in memory: at
 * the edges of float's range and precision, and on random bit patterns
 * of floats and of doubles. */
static void float_exact_by_bits(void)
{
	const double edge[] = {0.0, -0.0, 1.0, -1.0, 0.1, 1.0 + 0x1p-23, 1.0 + 0x1p-24,
			       FLT_MAX, -FLT_MAX, (double)FLT_MAX * (1.0 + 0x1p-24),
			       0x1p127, 0x1p128, FLT_MIN, 0x1p-126 * (1.0 + 0x1p-23),
			       0x1p-126 * (1.0 + 0x1p-24), 0x1p-149, -0x1p-149, 0x1p-150,
			       0x1.8p-149, 3 * 0x1p-149, 0x1p-130 + 0x1p-149,
			       0x1p-130 + 0x1p-150, DBL_MIN, DBL_TRUE_MIN, INFINITY,
			       -INFINITY, NAN, 16777217.0, 16777216.0};
	int bad = 0;
	for (size_t i = 0; i < sizeof edge / sizeof *edge; i++)
		bad += bvh_float_exact(edge[i]) != (to_float(edge[i]) == edge[i]);
	struct test_rng g = {5};
	int exact = 0;
	for (int i = 0; i < 200000; i++) {
		uint64_t r = (uint64_t)(test_rand(&g) * 0x1p32) << 32 |
			     (uint64_t)(test_rand(&g) * 0x1p32);
		double x;
		if (i % 2) { /* a float's bits, widened */
			uint32_t fb = (uint32_t)r;
			float f;
			memcpy(&f, &fb, sizeof f);
			x = f;
		} else { /* a double's, sometimes with its low bits cleared */
			if (i % 4 == 0)
				r &= ~(((uint64_t)1 << (int)(test_rand(&g) * 53)) - 1);
			memcpy(&x, &r, sizeof x);
		}
		bool ref = to_float(x) == x;
		exact += ref;
		bad += bvh_float_exact(x) != ref;
	}
	CHECK(bad == 0);
	CHECK(exact > 100000); /* the floats' half, and some doubles */
}

/* The reference: every primitive tested by the kernels' own per-primitive
 * test (shape_prim_intersect, the watertight test for triangles) over the
 * whole range; the least t. */
static bool closest_by_scan(const struct srt_scene *s, const struct ray *r, double *t)
{
	struct wt_ray wt;
	CHECK(wt_ray_setup(r, &wt));
	bool any = false;
	for (size_t o = 0; o < s->nshapes; o++)
		for (size_t p = 0; p < shape_prim_count(&s->shapes[o]); p++) {
			struct tri_hit th;
			if (shape_prim_intersect(&s->shapes[o], (uint32_t)p, r, &wt, &th) &&
			    (!any || th.t < *t)) {
				*t = th.t;
				any = true;
			}
		}
	return any;
}

/* Rays at s's objects (within aim of the origin), both kernel sets: the
 * closest hit is the scan's bit for bit, the primitive it names gives
 * that t and its barycentrics bit for bit, the two kernel sets agree, and
 * a shadow segment is blocked exactly when the scan finds a crossing on
 * it. Returns the rays that differ. */
static int exact_against_scan(struct srt_scene *s, struct test_rng *g, int n, double aim)
{
	int bad = 0, hits = 0;
	bool simd = s->bvh->simd;
	for (int i = 0; i < n; i++) {
		struct vec3 o = v3_scale(random_dir(g), 2.0 + 3.0 * test_rand(g));
		struct vec3 d = v3_sub(random_in_box(g, aim), o);
		struct ray r = {o, d, 0.0, INFINITY};
		double ts = 0.0;
		bool scan = closest_by_scan(s, &r, &ts);
		hits += scan;
		struct ray seg = {o, d, 0.0, 0.25 + test_rand(g)};
		double tseg = 0.0;
		bool scan_seg = closest_by_scan(s, &seg, &tseg);
		struct hit h[2];
		bool hit[2];
		struct rgb pass[2];
		for (int k = 0; k < 2; k++) {
			struct ray rb = r;
			s->bvh->simd = k == 0 ? simd : false;
			hit[k] = scene_intersect(s, &rb, &h[k], QUERY_BVH);
			pass[k] = scene_transmittance(s, &seg, QUERY_BVH);
			if (hit[k] != scan || (scan && (h[k].t != ts || rb.tmax != ts))) {
				bad++;
				continue;
			}
			if (!scan)
				continue;
			struct wt_ray wt;
			wt_ray_setup(&r, &wt);
			struct tri_hit th;
			bad += !shape_prim_intersect(&s->shapes[h[k].object], h[k].prim, &r, &wt,
						     &th) ||
			       th.t != h[k].t || th.alpha != h[k].alpha || th.beta != h[k].beta;
		}
		bad += !same_hit(hit[0], &h[0], hit[1], &h[1]);
		for (int k = 0; k < 2; k++)
			bad += (pass[k].r == 0.0) != scan_seg; /* every material opaque */
	}
	s->bvh->simd = simd;
	CHECK(hits > n / 4); /* the rays do meet the objects */
	return bad;
}

/* A mesh of float vertices, placed without a transform, is kept in float
 * blocks alone; the same mesh scaled by 1/3 (coordinates no float holds)
 * in double blocks alone; both give the exact hits of the scan. */
static void float_blocks_exact(void)
{
	struct test_rng g = {311};
	struct srt_scene *s = srt_scene_create(NULL);
	scene_add_mesh(s, float_icosphere(4), -1, NULL, NULL);
	CHECK(srt_scene_commit(s, NULL));
	CHECK(s->bvh->ntris4f > 0 && s->bvh->ntris4 == 0);
	/* every triangle in a block, the padding lanes NaN */
	size_t lanes = 0;
	for (size_t i = 0; i < s->bvh->ntris4f; i++)
		for (int l = 0; l < BVH_WIDTH; l++) {
			bool used = s->bvh->trisf[i].object[l] != UINT32_MAX;
			lanes += used;
			if (!used)
				CHECK(isnan(s->bvh->trisf[i].v[0][0][l]));
		}
	CHECK(lanes == 20 * 256);
	CHECK(exact_against_scan(s, &g, 3000, 1.0) == 0);
	srt_scene_destroy(s);

	s = srt_scene_create(NULL);
	struct srt_pivot third = srt_pivot_identity();
	third.scale = 1.0 / 3.0;
	scene_add_mesh(s, float_icosphere(4), -1, &third, NULL);
	CHECK(srt_scene_commit(s, NULL));
	CHECK(s->bvh->ntris4 > 0 && s->bvh->ntris4f == 0);
	CHECK(exact_against_scan(s, &g, 3000, 1.0 / 3.0) == 0);
	srt_scene_destroy(s);
}

/* Float and double blocks in one tree, big enough for the parallel build
 * (its parts' references to both arrays moved on merging), with spheres:
 * the scan's hits, and the memory counts both arrays. */
static void float_and_double_blocks(void)
{
	struct test_rng g = {312};
	struct srt_scene *s = srt_scene_create(NULL);
	scene_add_mesh(s, float_icosphere(6), -1, NULL, NULL); /* 81920 triangles */
	struct srt_pivot p = srt_pivot_identity();
	p.scale = 1.0 / 3.0;
	p.translate = (struct srt_vec3){0.4, 0.1, 0.2};
	scene_add_mesh(s, float_icosphere(3), -1, &p, NULL);
	p.scale = 0.7;
	p.translate = (struct srt_vec3){-0.6, 1.0, 0.1};
	p.rotate_deg = (struct srt_vec3){10, 20, 30};
	scene_add_mesh(s, float_icosphere(3), -1, &p, NULL);
	srt_scene_add_sphere(s, (struct srt_vec3){1.2, 0, 0}, 0.3, -1, NULL, NULL);
	CHECK(srt_scene_commit(s, NULL));
	const struct bvh *b = s->bvh;
	CHECK(b->ntris4f >= 81920 / 4 && b->ntris4 >= 2 * 1280 / 4);
	CHECK(exact_against_scan(s, &g, 400, 1.5) == 0);
	size_t held = b->nnodes * sizeof *b->nodes + b->ntris4 * sizeof *b->tris +
		      b->ntris4f * sizeof *b->trisf + b->nprims * sizeof *b->prims;
	CHECK(bvh_memory_bytes(b) >= held);
	CHECK(bvh_memory_bytes(b) <= held + held / 4);
	srt_scene_destroy(s);
}

/* The watertight test on its own: a known hit, its barycentrics, both
 * windings, and the open interval (tmin, tmax). */
static void watertight_kernel(void)
{
	struct vec3 a = v3(0, 0, 0), b = v3(2, 0, 0), c = v3(0, 2, 0);
	struct ray r = {v3(0.5, 0.25, 3), v3(0, 0, -1), 0.0, INFINITY};
	struct tri_hit h, h2;
	CHECK(triangle_wt_intersect(a, b, c, &r, &h));
	CHECK_NEAR(h.t, 3.0, 1e-15);
	CHECK_NEAR(h.alpha, 0.25, 1e-15);
	CHECK_NEAR(h.beta, 0.125, 1e-15);
	CHECK(triangle_wt_intersect(a, c, b, &r, &h2)); /* the other winding */
	CHECK_NEAR(h2.alpha, 0.125, 1e-15);
	CHECK_NEAR(h2.beta, 0.25, 1e-15);
	CHECK(triangle_intersect(a, b, c, &r, &h2) && fabs(h2.t - h.t) < 1e-15);
	r.tmax = 3.0;
	CHECK(!triangle_wt_intersect(a, b, c, &r, &h));
	r.tmax = INFINITY;
	r.tmin = 3.0;
	CHECK(!triangle_wt_intersect(a, b, c, &r, &h));
	/* oblique, every dominant axis and sign */
	struct test_rng g = {8};
	int bad = 0;
	for (int i = 0; i < 10000; i++) {
		struct vec3 p[3] = {random_in_box(&g, 3), random_in_box(&g, 3), random_in_box(&g, 3)};
		double w1 = test_rand(&g), w2 = test_rand(&g) * (1 - w1);
		struct vec3 x = v3_add(v3_add(v3_scale(p[0], 1 - w1 - w2), v3_scale(p[1], w1)),
				       v3_scale(p[2], w2));
		struct vec3 o = v3_add(x, v3_scale(random_dir(&g), 5));
		struct ray q = {o, v3_scale(v3_sub(x, o), 0.2), 0.0, INFINITY};
		struct vec3 n = v3_cross(v3_sub(p[1], p[0]), v3_sub(p[2], p[0]));
		if (fabs(v3_dot(v3_norm(n), v3_norm(q.dir))) < 1e-3 || w1 < 1e-6 || w2 < 1e-6 ||
		    1 - w1 - w2 < 1e-6)
			continue; /* grazing, or too near an edge to call */
		bad += !triangle_wt_intersect(p[0], p[1], p[2], &q, &h) ||
		       fabs(h.t - 5.0) > 1e-9 || fabs(h.alpha - w1) > 1e-9 ||
		       fabs(h.beta - w2) > 1e-9;
	}
	CHECK(bad == 0);
	/* a zero direction, NaN and infinite origins miss */
	struct ray z = {v3(0.5, 0.25, 3), v3(0, 0, 0), 0.0, INFINITY};
	CHECK(!triangle_wt_intersect(a, b, c, &z, &h));
	z.dir = v3(0, 0, -1);
	z.origin.x = NAN;
	CHECK(!triangle_wt_intersect(a, b, c, &z, &h));
	z.origin.x = INFINITY;
	CHECK(!triangle_wt_intersect(a, b, c, &z, &h));
}

/* ---- magnitudes (issue 14, item 4) */

enum { MAG_SPHERE, MAG_BOARD, MAG_TRIANGLE, MAG_MESH, MAG_NSHAPES };
static const char *const mag_shape_name[MAG_NSHAPES] = {"sphere", "board", "triangle",
							"mesh"};

/* One shape of size L about C, placed: what the rays aim at. */
struct mag_target {
	struct srt_scene *scene;
	int kind;
	struct vec3 c;   /* centre */
	double size;     /* the sphere's radius, the board's half-edge, the mesh's radius */
	double bound;    /* a ball about c holding the shape */
	struct vec3 v[3]; /* the triangle's corners */
};

/* A ray from o along the unit d that must hit (aimed inside by a margin)
 * or miss (aimed outside by a margin). */
struct mag_ray {
	struct vec3 o, d;
	bool hit;
};

static struct vec3 perpendicular_offset(struct test_rng *g, struct vec3 d, double len)
{
	struct vec3 p;
	do
		p = v3_cross(d, random_dir(g));
	while (v3_dot(p, p) < 1e-4);
	return v3_scale(v3_norm(p), len);
}

static bool mag_target_make(struct mag_target *t, struct test_rng *g, int kind,
			    struct vec3 c, double L)
{
	*t = (struct mag_target){.scene = srt_scene_create(NULL), .kind = kind, .c = c,
				 .size = L, .bound = L};
	struct srt_pivot p = srt_pivot_identity();
	p.translate = (struct srt_vec3){c.x, c.y, c.z};
	p.rotate_deg = (struct srt_vec3){360 * test_rand(g), 360 * test_rand(g),
					 360 * test_rand(g)};
	switch (kind) {
	case MAG_SPHERE:
		srt_scene_add_sphere(t->scene, (struct srt_vec3){c.x, c.y, c.z}, L, -1, NULL,
				     NULL);
		break;
	case MAG_BOARD:
		srt_scene_add_board(t->scene, 2 * L, 2 * L, -1, &p, NULL);
		t->bound = L * sqrt(2.0);
		break;
	case MAG_TRIANGLE: {
		struct mesh *m = mesh_create(3, 1, false, false, false, false);
		for (;;) { /* corners within L of c, the triangle not a sliver */
			for (int k = 0; k < 3; k++)
				m->pos[k] = v3_add(c, v3_scale(random_dir(g), L));
			struct vec3 n = v3_cross(v3_sub(m->pos[1], m->pos[0]),
						 v3_sub(m->pos[2], m->pos[0]));
			if (v3_len(n) > 0.5 * L * L)
				break;
		}
		m->tri[0][0] = 0, m->tri[0][1] = 1, m->tri[0][2] = 2;
		scene_add_mesh(t->scene, m, -1, NULL, NULL);
		break;
	}
	case MAG_MESH:
		p.scale = L;
		scene_add_mesh(t->scene, icosphere(1), -1, &p, NULL);
		break;
	}
	if (!CHECK(srt_scene_commit(t->scene, NULL)))
		return false;
	if (kind == MAG_TRIANGLE)
		memcpy(t->v, t->scene->shapes[0].w.mesh->pos, sizeof t->v);
	return true;
}

/* A point of the board's plane c + a u + b w. */
static struct vec3 board_point(const struct board_geom *b, double a, double bb)
{
	return v3_add(b->c, v3_add(v3_scale(b->u, a), v3_scale(b->w, bb)));
}

/* Barycentric weights of v1 and v2 at q (in the triangle's plane). */
static void barycentrics(const struct vec3 v[3], struct vec3 q, double *b1, double *b2)
{
	struct vec3 e1 = v3_sub(v[1], v[0]), e2 = v3_sub(v[2], v[0]), x = v3_sub(q, v[0]);
	double d00 = v3_dot(e1, e1), d01 = v3_dot(e1, e2), d11 = v3_dot(e2, e2);
	double d20 = v3_dot(x, e1), d21 = v3_dot(x, e2), den = d00 * d11 - d01 * d01;
	*b1 = (d11 * d20 - d01 * d21) / den;
	*b2 = (d00 * d21 - d01 * d20) / den;
}

/* The distance of q from the triangle v, near enough (the plane's distance
 * or the barycentric overshoot times the size, the larger). */
static double triangle_distance(const struct vec3 v[3], struct vec3 q, double size)
{
	struct vec3 n = v3_norm(v3_cross(v3_sub(v[1], v[0]), v3_sub(v[2], v[0])));
	double b1, b2;
	barycentrics(v, q, &b1, &b2);
	double over = fmax(fmax(-b1, -b2), fmax(b1 + b2 - 1, 0.0));
	return fmax(fabs(v3_dot(n, v3_sub(q, v[0]))), over * size);
}

/* How far q lies from the surface of the target (of its triangle prim). */
static double mag_distance(const struct mag_target *t, uint32_t prim, struct vec3 q)
{
	const struct shape *sh = &t->scene->shapes[0];
	switch (t->kind) {
	case MAG_SPHERE:
		return fabs(v3_len(v3_sub(q, t->c)) - t->size);
	case MAG_BOARD: {
		const struct board_geom *b = &sh->w.board;
		struct vec3 x = v3_sub(q, b->c);
		double lu = v3_len(b->u), lw = v3_len(b->w);
		double ou = fmax(0.0, fabs(v3_dot(x, b->u)) / lu - lu);
		double ow = fmax(0.0, fabs(v3_dot(x, b->w)) / lw - lw);
		return fmax(fabs(v3_dot(b->n, x)), fmax(ou, ow));
	}
	case MAG_TRIANGLE:
	case MAG_MESH: {
		const struct mesh *m = sh->w.mesh;
		struct vec3 v[3] = {m->pos[m->tri[prim][0]], m->pos[m->tri[prim][1]],
				    m->pos[m->tri[prim][2]]};
		return triangle_distance(v, q, t->size);
	}
	}
	return INFINITY;
}

/* A seeded ray at the target from distance s beyond its bounding ball:
 * aimed at a point inside it by a margin (hit) or outside by a margin
 * (miss), along a unit direction (at least 0.3 off a flat shape's plane). */
static struct mag_ray mag_ray_make(const struct mag_target *t, struct test_rng *g, double s,
				   bool hit)
{
	const struct shape *sh = &t->scene->shapes[0];
	double L = t->size;
	struct vec3 d, q;
	for (;;) {
		d = random_dir(g);
		struct vec3 n = t->kind == MAG_BOARD ? sh->w.board.n
				: t->kind == MAG_TRIANGLE
					? v3_norm(v3_cross(v3_sub(t->v[1], t->v[0]),
							   v3_sub(t->v[2], t->v[0])))
					: d;
		if (fabs(v3_dot(n, d)) >= 0.3)
			break;
	}
	switch (t->kind) {
	case MAG_SPHERE: /* within 0.9 L of the centre's line, or beyond 1.02 L */
	case MAG_MESH:   /* the icosphere holds the ball of 0.75 L, lies in that of L */
		q = v3_add(t->c, perpendicular_offset(g, d, L * (hit ? (t->kind == MAG_SPHERE
								       ? 0.9 : 0.75) *
								  test_rand(g)
							    : 1.02 + test_rand(g))));
		break;
	case MAG_BOARD: {
		double a = 2 * test_rand(g) - 1, b = 2 * test_rand(g) - 1;
		if (hit)
			a *= 0.9, b *= 0.9;
		else if (test_rand(g) < 0.5)
			a = copysign(1.05 + test_rand(g), a);
		else
			b = copysign(1.05 + test_rand(g), b);
		q = board_point(&sh->w.board, a, b);
		break;
	}
	default: { /* weights of at least 0.05, or one of at most -0.05 */
		double w[3] = {test_rand(g), test_rand(g), test_rand(g)};
		double sum = w[0] + w[1] + w[2];
		for (int k = 0; k < 3; k++)
			w[k] = hit ? 0.05 + 0.85 * w[k] / sum : w[k] / sum;
		if (!hit) {
			int k = (int)(3 * test_rand(g));
			w[k] = -0.05 - test_rand(g);
			w[(k + 1) % 3] = 1 - w[k] - w[(k + 2) % 3];
		}
		q = v3_add(v3_add(v3_scale(t->v[0], w[0]), v3_scale(t->v[1], w[1])),
			   v3_scale(t->v[2], w[2]));
		break;
	}
	}
	/* back from q along -d to the bounding ball's far side, then s more */
	struct vec3 x = v3_sub(q, t->c);
	double proj = v3_dot(x, d), perp2 = fmax(0.0, v3_dot(x, x) - proj * proj);
	double back = fmax(0.0, proj + sqrt(fmax(0.0, t->bound * t->bound - perp2)));
	return (struct mag_ray){v3_sub(q, v3_scale(d, back + s)), d, hit};
}

/* What one band of magnitudes saw. */
struct mag_tally {
	int rays, ghosts, lost, disagree;
	double worst_t, worst_point; /* relative t between paths, off the surface / scale */
};

/* Rays at one target through the three query paths: the walk with and
 * without bounding spheres and the BVH. */
static void mag_shoot(const struct mag_target *t, struct test_rng *g, double s, int n,
		      struct mag_tally *tl)
{
	static const enum query_mode modes[3] = {QUERY_LINEAR, QUERY_LINEAR_BOUNDS, QUERY_BVH};
	for (int i = 0; i < n; i++) {
		struct mag_ray mr = mag_ray_make(t, g, s, i % 2 == 0);
		/* what the hit's position can be trusted to: a few ulps of the
		 * largest coordinate in play */
		double scale = fmax(v3_maxabs(mr.o), v3_maxabs(t->c) + t->bound);
		bool got[3];
		struct hit h[3];
		for (int k = 0; k < 3; k++) {
			struct ray r = {mr.o, mr.d, 0.0, INFINITY};
			got[k] = scene_intersect(t->scene, &r, &h[k], modes[k]);
			if (!got[k])
				continue;
			double e = mag_distance(t, h[k].prim, ray_at(&r, h[k].t)) / scale;
			tl->worst_point = fmax(tl->worst_point, isnan(e) ? INFINITY : e);
		}
		tl->rays++;
		for (int k = 0; k < 3; k++) {
			tl->ghosts += got[k] && !mr.hit;
			tl->lost += !got[k] && mr.hit;
		}
		tl->disagree += got[0] != got[2] || got[1] != got[2];
		for (int k = 0; k < 2; k++)
			if (got[k] && got[2]) {
				double e = fabs(h[k].t - h[2].t) / fmax(fabs(h[k].t), fabs(h[2].t));
				tl->worst_t = fmax(tl->worst_t, isnan(e) ? INFINITY : e);
			}
	}
}

/* Every shape at every magnitude from 1e-6 to 1e30, both query paths:
 * (far) rays from distance s = 1e-6 .. 1e30 at a shape of size 1 (for s
 * up to 1e10; beyond, of size s / 1e10, since a unit direction is good to
 * 1e-16 only, so a ray from s cannot be aimed finer than about 1e-16 s);
 * (scale) a shape of size m, m away from the world's origin, rays from m
 * away. Rays aimed inside must hit on all paths, at the same t (1e-9),
 * on the surface (1e-13 of the largest coordinate); rays aimed outside by
 * a margin must miss on all paths (no ghost hits: the sphere's h^2 - a c
 * cancelled for origins far from it). */
static void magnitudes_agree(void)
{
	struct test_rng g = {1414};
	static struct mag_tally tally[2][4][MAG_NSHAPES];
	static const char *const band_name[4] = {"1e-6..1e0", "1e1..1e10", "1e11..1e20",
						 "1e21..1e30"};
	memset(tally, 0, sizeof tally);
	for (int e = -6; e <= 30; e++) {
		double m = pow(10.0, e);
		int b = e <= 0 ? 0 : e <= 10 ? 1 : e <= 20 ? 2 : 3;
		for (int kind = 0; kind < MAG_NSHAPES; kind++) {
			struct mag_target t;
			/* far: a unit-size shape (m / 1e10 past 1e10) near the origin */
			double L = fmax(1.0, m * 1e-10);
			if (mag_target_make(&t, &g, kind, random_in_box(&g, L), L))
				mag_shoot(&t, &g, m, 16, &tally[0][b][kind]);
			srt_scene_destroy(t.scene);
			/* scale: size m, m away from the origin */
			if (mag_target_make(&t, &g, kind, v3_add(v3(m, -m, m), random_in_box(&g, m)), m))
				mag_shoot(&t, &g, m, 16, &tally[1][b][kind]);
			srt_scene_destroy(t.scene);
		}
	}
	for (int f = 0; f < 2; f++)
		for (int b = 0; b < 4; b++) {
			struct mag_tally sum = {0};
			for (int k = 0; k < MAG_NSHAPES; k++) {
				const struct mag_tally *tl = &tally[f][b][k];
				sum.rays += tl->rays;
				sum.ghosts += tl->ghosts;
				sum.lost += tl->lost;
				sum.disagree += tl->disagree;
				sum.worst_t = fmax(sum.worst_t, tl->worst_t);
				sum.worst_point = fmax(sum.worst_point, tl->worst_point);
			}
			printf("  %s %-10s: %4d rays, %d ghost, %d lost, %d disagree, t %.2g, "
			       "off surface %.2g\n", f ? "scale" : "far  ", band_name[b], sum.rays,
			       sum.ghosts, sum.lost, sum.disagree, sum.worst_t, sum.worst_point);
			bool ok = CHECK(sum.ghosts == 0 && sum.lost == 0 && sum.disagree == 0);
			ok &= CHECK(sum.worst_t <= 1e-9);
			ok &= CHECK(sum.worst_point <= 1e-13);
			for (int k = 0; k < MAG_NSHAPES && !ok; k++) {
				const struct mag_tally *tl = &tally[f][b][k];
				fprintf(stderr, "    %-8s: %d ghost, %d lost, %d disagree, t %.2g, "
						"off surface %.2g\n", mag_shape_name[k], tl->ghosts,
					tl->lost, tl->disagree, tl->worst_t, tl->worst_point);
			}
		}
}

const struct test_case tests_bvh[] = {
	{"watertight_kernel", watertight_kernel},
	{"agrees_with_linear", agrees_with_linear},
	{"shadow_filters_once", shadow_filters_once},
	{"simd_matches_portable", simd_matches_portable},
	{"no_simd_switch", no_simd_switch},
	{"icosphere_does_not_leak", icosphere_does_not_leak},
	{"shared_edges_and_vertices", shared_edges_and_vertices},
	{"bunny_does_not_leak", bunny_does_not_leak},
	{"bad_rays_miss", bad_rays_miss},
	{"degenerate_triangles", degenerate_triangles},
	{"huge_coordinates", huge_coordinates},
	{"empty_and_single", empty_and_single},
	{"pathological_builds", pathological_builds},
	{"tree_invariants", tree_invariants},
	{"build_is_the_recorded_tree", build_is_the_recorded_tree},
	{"build_same_for_any_threads", build_same_for_any_threads},
	{"float_exact_by_bits", float_exact_by_bits},
#if (defined(__x86_64__) || defined(__i386__)) && defined(__GNUC__)
	{"vector_rounding_outwards", vector_rounding_outwards},
#endif
	{"float_blocks_exact", float_blocks_exact},
	{"float_and_double_blocks", float_and_double_blocks},
	{"magnitudes_agree", magnitudes_agree},
	{NULL, NULL},
};
