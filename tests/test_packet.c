/* The packet query (accel/bvh_packet.c) and the renderer's use of it:
 * every ray of a packet gets the single-ray query's very hit (t, object,
 * prim, alpha, beta, bit for bit) on seeded random scenes, with both
 * kernel sets, coherent and scattered packets of every size, rays with
 * no hit possible among them; ties between primitives at exactly the same
 * t go as the single ray decides; and images rendered with packets are
 * the images rendered without, byte for byte, through several camera
 * models. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "accel/bvh.h"
#include "accel/bvh_kernels.h"
#include "render/query.h"
#include "scene/scene_impl.h"
#include "sewerrt/sewerrt.h"
#include "test.h"

static struct vec3 random_in_box(struct test_rng *g, double h)
{
	return v3(h * (2 * test_rand(g) - 1), h * (2 * test_rand(g) - 1),
		  h * (2 * test_rand(g) - 1));
}

/* An n x n grid of squares, each two triangles, in the plane y = 0 over
 * [x0, x0 + size] x [z0, z0 + size]. */
static struct mesh *grid(int n, double x0, double z0, double size)
{
	struct mesh *m = mesh_create((size_t)(n + 1) * (size_t)(n + 1), 2 * (size_t)n * (size_t)n,
				     false, false, false, false);
	for (int j = 0; j <= n; j++)
		for (int i = 0; i <= n; i++)
			m->pos[j * (n + 1) + i] = v3(x0 + size * i / n, 0.0, z0 + size * j / n);
	size_t t = 0;
	for (int j = 0; j < n; j++)
		for (int i = 0; i < n; i++) {
			uint32_t a = (uint32_t)(j * (n + 1) + i), b = a + 1,
				 c = a + (uint32_t)(n + 1), d = c + 1;
			m->tri[t][0] = a, m->tri[t][1] = c, m->tri[t][2] = b, t++;
			m->tri[t][0] = b, m->tri[t][1] = c, m->tri[t][2] = d, t++;
		}
	return m;
}

/* n random triangles about the origin, in a box of half-size h. */
static struct mesh *soup(struct test_rng *g, size_t n, double h)
{
	struct mesh *m = mesh_create(3 * n, n, false, false, false, false);
	for (size_t i = 0; i < n; i++) {
		struct vec3 c = random_in_box(g, h);
		for (int k = 0; k < 3; k++) {
			m->pos[3 * i + k] = v3_add(c, random_in_box(g, 0.6));
			m->tri[i][k] = (uint32_t)(3 * i + (size_t)k);
		}
	}
	return m;
}

static struct srt_scene *random_scene(struct test_rng *g)
{
	struct srt_scene *s = srt_scene_create(NULL);
	struct srt_material mat = srt_material_default();
	int mi = srt_scene_add_material(s, &mat, NULL);
	int nsph = 2 + (int)(test_rand(g) * 10), nboard = 1 + (int)(test_rand(g) * 4);
	for (int i = 0; i < nsph; i++) {
		struct vec3 c = random_in_box(g, 5);
		srt_scene_add_sphere(s, (struct srt_vec3){c.x, c.y, c.z}, 0.2 + 1.3 * test_rand(g),
				     mi, NULL, NULL);
	}
	for (int i = 0; i < nboard; i++) {
		struct srt_pivot p = srt_pivot_identity();
		struct vec3 t = random_in_box(g, 5);
		p.translate = (struct srt_vec3){t.x, t.y, t.z};
		p.rotate_deg = (struct srt_vec3){360 * test_rand(g), 360 * test_rand(g), 0};
		srt_scene_add_board(s, 0.5 + 2.5 * test_rand(g), 0.5 + 2.5 * test_rand(g), mi, &p,
				    NULL);
	}
	scene_add_mesh(s, soup(g, 400, 5), mi, NULL, NULL);
	/* and one of float coordinates: its leaves are the BVH's float blocks */
	struct mesh *f = soup(g, 400, 5);
	for (size_t k = 0; k < f->nvert; k++)
		f->pos[k] = v3((float)f->pos[k].x, (float)f->pos[k].y, (float)f->pos[k].z);
	scene_add_mesh(s, f, mi, NULL, NULL);
	scene_add_mesh(s, grid(24, -6, -6, 12), mi, NULL, NULL);
	CHECK(srt_scene_commit(s, NULL));
	return s;
}

static bool same_hit(bool a, const struct hit *ha, const struct ray *ra, bool b,
		     const struct hit *hb, const struct ray *rb)
{
	/* tmax as bits: a NaN range stays NaN */
	if (a != b || memcmp(&ra->tmax, &rb->tmax, sizeof ra->tmax) != 0)
		return false;
	return !a || (ha->t == hb->t && ha->object == hb->object && ha->prim == hb->prim &&
		      ha->alpha == hb->alpha && ha->beta == hb->beta);
}

/* A packet of n rays from o: coherent (directions within a small cone
 * about d) or scattered; some with no hit possible, some with a finite
 * tmax or a positive tmin. */
static void make_packet(struct test_rng *g, struct vec3 o, struct vec3 d, bool coherent,
			int n, struct ray *r)
{
	for (int i = 0; i < n; i++) {
		struct vec3 di = coherent ? v3_add(d, random_in_box(g, 0.03))
					  : v3_sub(random_in_box(g, 5), o);
		struct vec3 oi = coherent && test_rand(g) < 0.7 ? o
								: v3_add(o, random_in_box(g, 0.1));
		r[i] = (struct ray){oi, di, 0.0, INFINITY};
		double u = test_rand(g);
		if (u < 0.03)
			r[i].dir = v3(NAN, 0, 1);
		else if (u < 0.05)
			r[i].dir = v3(0, 0, 0);
		else if (u < 0.07)
			r[i].tmin = r[i].tmax = NAN;
		else if (u < 0.15)
			r[i].tmax = 4.0 + 10 * test_rand(g);
		else if (u < 0.2)
			r[i].tmin = 2.0 * test_rand(g);
	}
}

/* Packets against one ray at a time on the same scene and kernel set;
 * returns the rays that differ, adds the hits to *hits. */
static int compare_packets(struct srt_scene *s, struct test_rng *g, int npackets, int *rays,
			   int *hits)
{
	int bad = 0;
	for (int p = 0; p < npackets; p++) {
		int n = 1 + (int)(test_rand(g) * BVH_PACKET_MAX);
		struct vec3 o = random_in_box(g, 8);
		struct vec3 d = v3_sub(random_in_box(g, 3), o);
		struct ray r[BVH_PACKET_MAX], q[BVH_PACKET_MAX];
		struct hit h[BVH_PACKET_MAX], hq[BVH_PACKET_MAX];
		make_packet(g, o, d, p % 4 != 3, n, r);
		int axis = (int)(test_rand(g) * 3);
		for (int i = 0; i < n && (p % 8 == 1 || p % 8 == 5); i++) {
			double *c = axis == 0 ? &r[i].dir.x : axis == 1 ? &r[i].dir.y : &r[i].dir.z;
			if (p % 8 == 5) /* a zero component of either sign: 1/d is +-DBL_MAX */
				*c = test_rand(g) < 0.5 ? 0.0 : -0.0;
			else /* a component about zero: the rays' signs differ */
				*c = 0.02 * (2 * test_rand(g) - 1);
		}
		memcpy(q, r, sizeof r);
		unsigned m = scene_intersect_packet(s, q, hq, n, QUERY_BVH);
		CHECK(m >> n == 0);
		for (int i = 0; i < n; i++) {
			bool a = scene_intersect(s, &r[i], &h[i], QUERY_BVH);
			bool ok = same_hit(a, &h[i], &r[i], m >> i & 1u, &hq[i], &q[i]);
			bad += !ok;
			*hits += a;
		}
		*rays += n;
	}
	return bad;
}

static void packet_matches_single_rays(void)
{
	struct test_rng g = {1107};
	int bad = 0, rays = 0, hits = 0;
	for (int sc = 0; sc < 16; sc++) {
		struct srt_scene *s = random_scene(&g);
		bool simd = s->bvh->simd;
		s->bvh->simd = false;
		bad += compare_packets(s, &g, 150, &rays, &hits);
		if (bvh_simd_available()) { /* the AVX2 set too, where it runs */
			s->bvh->simd = true;
			bad += compare_packets(s, &g, 150, &rays, &hits);
		}
		s->bvh->simd = simd;
		srt_scene_destroy(s);
	}
	printf("  %d rays, %d hits\n", rays, hits);
	CHECK(hits > rays / 3);
	CHECK(bad == 0);
}

/* Whether two of the scene's shapes are hit at exactly the closest t,
 * each asked alone by the linear walk. */
static bool tie_of(const struct srt_scene *s, struct ray r)
{
	double t[8];
	int n = 0, at_min = 0;
	for (size_t k = 0; k < s->nobjects && n < 8; k++, n++) {
		struct accel_view v = {&s->shapes[k], 1, NULL};
		struct ray rk = r;
		rk.tmax = INFINITY;
		struct hit h;
		t[n] = accel_intersect(&v, &rk, &h, QUERY_LINEAR) ? h.t : INFINITY;
	}
	double best = INFINITY;
	for (int k = 0; k < n; k++)
		best = fmin(best, t[k]);
	for (int k = 0; k < n; k++)
		at_min += t[k] == best;
	return best < INFINITY && at_min > 1;
}

/* Two grids over one square of the plane y = 0, cut differently (12 and
 * 17 squares a side) and a third the same as the first: a ray down onto
 * it hits a triangle of each, often at exactly the same t (the plane's
 * y are all 0), the first and third always. The single ray keeps the
 * first it meets; the packet, which visits in the order of its first ray,
 * must give the same. */
static void ties_go_as_the_single_ray_decides(void)
{
	struct srt_scene *s = srt_scene_create(NULL);
	struct srt_material mat = srt_material_default();
	int mi = srt_scene_add_material(s, &mat, NULL);
	scene_add_mesh(s, grid(12, -3, -3, 6), mi, NULL, NULL);
	scene_add_mesh(s, grid(17, -3, -3, 6), mi, NULL, NULL);
	scene_add_mesh(s, grid(12, -3, -3, 6), mi, NULL, NULL);
	CHECK(srt_scene_commit(s, NULL));
	struct test_rng g = {42};
	int bad = 0, rays = 0, ties = 0, by_object[3] = {0, 0, 0};
	for (int pass = 0; pass < 2; pass++) {
		s->bvh->simd = pass == 1 && bvh_simd_available();
		for (int p = 0; p < 400; p++) {
			struct vec3 o = v3(6 * test_rand(&g) - 3, 2 + 6 * test_rand(&g),
					   6 * test_rand(&g) - 3);
			struct vec3 d = v3(0.6 * test_rand(&g) - 0.3, -1, 0.6 * test_rand(&g) - 0.3);
			struct ray r[BVH_PACKET_MAX], q[BVH_PACKET_MAX];
			struct hit h[BVH_PACKET_MAX], hq[BVH_PACKET_MAX];
			for (int i = 0; i < BVH_PACKET_MAX; i++)
				r[i] = (struct ray){o, v3_add(d, random_in_box(&g, 0.4)), 0.0,
						    INFINITY};
			memcpy(q, r, sizeof r);
			unsigned m = scene_intersect_packet(s, q, hq, BVH_PACKET_MAX, QUERY_BVH);
			for (int i = 0; i < BVH_PACKET_MAX; i++) {
				bool a = scene_intersect(s, &r[i], &h[i], QUERY_BVH);
				bad += !same_hit(a, &h[i], &r[i], m >> i & 1u, &hq[i], &q[i]);
				if (a) {
					by_object[h[i].object]++;
					ties += tie_of(s, r[i]);
				}
				rays++;
			}
		}
	}
	printf("  %d rays; single-ray hits on grid 0, 1, 2: %d %d %d; %d ties\n", rays,
	       by_object[0], by_object[1], by_object[2], ties);
	/* ties are the rule here, and the grids cut differently both win */
	CHECK(ties > rays / 2);
	CHECK(by_object[0] + by_object[2] > 0 && by_object[1] > 0);
	CHECK(bad == 0);
	srt_scene_destroy(s);
}

/* The default scene with a grid of triangles added, through several
 * models, with packets and with SEWERRT_NO_PACKETS: the same bytes. */
static void packets_change_no_pixel(void)
{
	struct srt_scene *s = srt_scene_create_default(NULL);
	struct srt_material mat = srt_material_default();
	mat.reflection = 0.4;
	int mi = srt_scene_add_material(s, &mat, NULL);
	struct srt_pivot p = srt_pivot_identity();
	p.translate = (struct srt_vec3){-2, 1, 0};
	p.rotate_deg = (struct srt_vec3){60, 20, 0};
	scene_add_mesh(s, grid(30, -2, -2, 4), mi, &p, NULL);
	CHECK(srt_scene_commit(s, NULL));
	struct srt_render_settings st = srt_scene_settings(s);
	st.width = 90;
	st.height = 61; /* blocks cut by the tiles' and the image's edges */
	st.threads = 2;
	st.aovs = SRT_AOV_DEPTH;
	struct srt_camera_desc base = srt_scene_camera(s);
	enum srt_camera_kind kinds[] = {SRT_CAMERA_PINHOLE, SRT_CAMERA_FISHEYE,
					SRT_CAMERA_EQUIRECTANGULAR, SRT_CAMERA_KANNALA_BRANDT,
					SRT_CAMERA_PLAIN};
	const char *was = getenv("SEWERRT_NO_PACKETS");
	char *saved = was ? strdup(was) : NULL;
	for (size_t k = 0; k < sizeof kinds / sizeof kinds[0]; k++) {
		struct srt_camera_desc c = base;
		c.kind = kinds[k];
		if (kinds[k] == SRT_CAMERA_FISHEYE) { /* an image circle: pixels with no ray */
			c.law = SRT_FISHEYE_EQUIDISTANT;
			c.fov_deg = 220;
		}
		unsetenv("SEWERRT_NO_PACKETS");
		struct srt_image *a = test_render(s, &c, &st, NULL, NULL);
		setenv("SEWERRT_NO_PACKETS", "1", 1);
		struct srt_image *b = test_render(s, &c, &st, NULL, NULL);
		CHECK(a && b);
		if (!a || !b) {
			srt_image_destroy(a);
			srt_image_destroy(b);
			continue;
		}
		int differ = 0, valid = 0, lit = 0;
		for (int y = 0; y < st.height; y++)
			for (int x = 0; x < st.width; x++) {
				struct srt_color ca = srt_image_pixel(a, x, y),
						 cb = srt_image_pixel(b, x, y);
				struct srt_ground_truth ga = srt_image_ground_truth(a, x, y),
							gb = srt_image_ground_truth(b, x, y);
				differ += memcmp(&ca, &cb, sizeof ca) != 0 ||
					  srt_image_mask(a, x, y) != srt_image_mask(b, x, y) ||
					  memcmp(&ga.depth, &gb.depth, sizeof ga.depth) != 0;
				valid += srt_image_mask(a, x, y);
				lit += ca.r + ca.g + ca.b > 0;
			}
		printf("  model %d: %d valid pixels, %d lit, %d differ\n", (int)kinds[k], valid, lit,
		       differ);
		CHECK(lit > valid / 4);
		CHECK(differ == 0);
		if (kinds[k] == SRT_CAMERA_FISHEYE)
			CHECK(valid < st.width * st.height); /* some pixels had no ray */
		srt_image_destroy(a);
		srt_image_destroy(b);
	}
	if (saved)
		setenv("SEWERRT_NO_PACKETS", saved, 1);
	else
		unsetenv("SEWERRT_NO_PACKETS");
	free(saved);
	srt_scene_destroy(s);
}

/* A coordinate of a box plane: x rounded to a float down, up or to
 * nearest (a plane exactly through a ray's point, as near as floats go). */
static float plane_at(double x, int how)
{
	if (how == 2)
		return (float)x;
	float f = (float)x;
	if (how == 0 && (double)f > x)
		f = nextafterf(f, -INFINITY);
	if (how == 1 && (double)f < x)
		f = nextafterf(f, INFINITY);
	return f;
}

/* The AVX2 packet box tests (single precision when the rays allow it:
 * each ray's, and the whole packet's interval test before it) pass every
 * box the portable one (each ray's double test) passes: boxes around
 * points of the rays at every magnitude, flat ones through them, boxes
 * whose planes sit on the rays' points, empty lanes, children that are
 * leaves (each ray's own float test) and inner nodes (the interval test
 * alone); and equal it for rays outside the single-precision range. The
 * interval test without its margins is caught culling boxes a ray hits. */
static void packet_box_test_is_conservative(void)
{
	if (!bvh_simd_available()) {
		printf("  skip: no AVX2 on this machine (the portable box test ran everywhere)\n");
		return;
	}
	struct test_rng g = {2026};
	struct bvh b = {.nnodes = 1, .simd = true};
	long double_hits = 0, float_extra = 0, culled = 0, tests = 0, float_packets = 0;
	long interval_culled = 0, interval_children = 0, bare_misses = 0;
	for (int trial = 0; trial < 20000; trial++) {
		double mag = pow(10.0, -3 + 7 * test_rand(&g));
		struct vec3 o = v3_scale(random_in_box(&g, 1), mag);
		struct vec3 d = random_in_box(&g, 1);
		struct ray r[BVH_PACKET_MAX];
		int n = 1 + (int)(test_rand(&g) * BVH_PACKET_MAX);
		for (int i = 0; i < n; i++) {
			struct vec3 di = v3_add(d, random_in_box(&g, trial % 3 == 0 ? 0.001 : 0.05));
			struct vec3 oi = trial % 2 ? o : v3_add(o, v3_scale(random_in_box(&g, 1),
									     mag * 1e-3));
			r[i] = (struct ray){oi, di, 0.0, INFINITY};
			if (trial % 7 == 0)
				r[i].tmax = mag * 3 * test_rand(&g);
			if (trial % 11 == 0)
				r[i].tmin = -mag * test_rand(&g); /* outside the float range */
		}
		struct bvh_ray br[BVH_PACKET_MAX], bs[BVH_PACKET_MAX];
		struct bvh_packet_state ps, pss;
		unsigned active = bvh_packet_setup(&b, r, n, br, &ps);
		CHECK(bvh_packet_setup_scalar(&b, r, n, bs, &pss) == active);
		if (!active)
			continue;
		float_packets += ps.float_ok;
		struct bvh_node node;
		memset(&node, 0, sizeof node);
		node.nchild = BVH_WIDTH;
		for (int k = 0; k < BVH_WIDTH; k++) {
			/* a leaf or an inner node: the kernel tests them differently */
			node.child[k] = (uint32_t)k | (test_rand(&g) < 0.5 ? BVH_LEAF : 0u);
			int i = (int)(test_rand(&g) * n);
			double t = mag * 2 * test_rand(&g);
			double p[3] = {r[i].origin.x + t * r[i].dir.x, r[i].origin.y + t * r[i].dir.y,
				       r[i].origin.z + t * r[i].dir.z};
			int kind = (int)(test_rand(&g) * 4);
			for (int a = 0; a < 3; a++) {
				double w = kind == 0 ? mag * 0.1 * test_rand(&g) : 0.0;
				if (kind == 3) { /* an empty lane */
					node.lo[a][k] = INFINITY;
					node.hi[a][k] = -INFINITY;
				} else if (kind == 2) { /* planes on the point, either way */
					node.lo[a][k] = plane_at(p[a], (int)(test_rand(&g) * 3));
					node.hi[a][k] = plane_at(p[a], (int)(test_rand(&g) * 3));
				} else {
					node.lo[a][k] = plane_at(p[a] - w, 0);
					node.hi[a][k] = plane_at(p[a] + w, kind == 1 ? 2 : 1);
				}
			}
		}
		unsigned cs[BVH_WIDTH], cv[BVH_WIDTH];
		bvh_packet_node_scalar(&node, bs, &pss, active, cs);
		bvh_packet_node_avx2(&node, br, &ps, active, cv);
		unsigned iv = 0, bare = 0;
		if (ps.float_ok) {
			iv = bvh_packet_interval_avx2(&node, &ps, 0x1p-20f);
			bare = bvh_packet_interval_avx2(&node, &ps, 0.0f);
		}
		for (int k = 0; k < BVH_WIDTH; k++) {
			double_hits += __builtin_popcount(cs[k]);
			culled += __builtin_popcount(active & ~cs[k]);
			float_extra += __builtin_popcount(cv[k] & ~cs[k]);
			tests += __builtin_popcount(active);
			CHECK((cs[k] & ~cv[k]) == 0); /* never culls what the double passes */
			if (!ps.float_ok) {
				CHECK(cs[k] == cv[k]);
				continue;
			}
			interval_children++;
			interval_culled += !(iv >> k & 1u);
			if (cs[k]) {
				CHECK(iv >> k & 1u);
				bare_misses += !(bare >> k & 1u);
			}
		}
	}
	printf("  %ld ray-box tests (%ld packets in single precision): %ld pass the double "
	       "test, %ld fail it, %ld of those pass the float tests; the interval test culls "
	       "%ld of %ld children, without its margins %ld a ray hits\n",
	       tests, float_packets, double_hits, culled, float_extra, interval_culled,
	       interval_children, bare_misses);
	CHECK(double_hits > tests / 8 && culled > tests / 8);
	CHECK(float_packets > 10000);
	CHECK(interval_culled > interval_children / 8);
	CHECK(bare_misses > 0); /* the check above would catch an unconservative test */
}

/* A component of a direction: of a scale, zero of either sign, tiny
 * (1/d overflows to the DBL_MAX stand-in), equal in magnitude to
 * another (wt_ray_setup's ties), huge, or not finite. */
static double component(struct test_rng *g, double other)
{
	double u = test_rand(g), s = test_rand(g) < 0.5 ? -1.0 : 1.0;
	if (u < 0.1)
		return s * 0.0;
	if (u < 0.15)
		return s * 1e-310;
	if (u < 0.3)
		return s * fabs(other);
	if (u < 0.33)
		return s * 1e300;
	if (u < 0.35)
		return test_rand(g) < 0.5 ? NAN : s * INFINITY;
	return s * (0.01 + test_rand(g));
}

/* The AVX2 set-up of a packet, four rays at once, gives each ray the
 * very values of bvh_ray_setup (bvh_packet_setup_scalar): 1/d, the
 * shear and its axes (in each ray's struct bvh_ray as a leaf takes it),
 * the structure-of-arrays copies and which rays can hit, over degenerate
 * directions and ranges. */
static void packet_setup_is_the_single_rays(void)
{
	if (!bvh_simd_available()) {
		printf("  skip: no AVX2 on this machine (the portable set-up ran everywhere)\n");
		return;
	}
	struct test_rng g = {4711};
	struct bvh b = {.nnodes = 1, .simd = true, .ntriangles = 1};
	int bad = 0, rays = 0, valid = 0, floats = 0;
	for (int trial = 0; trial < 4000; trial++) {
		int n = 1 + (int)(test_rand(&g) * BVH_PACKET_MAX);
		struct ray r[BVH_PACKET_MAX];
		for (int i = 0; i < n; i++) {
			double x = component(&g, 1.0), y = component(&g, x), z = component(&g, y);
			struct vec3 o = random_in_box(&g, 10);
			if (test_rand(&g) < 0.02)
				o.y = INFINITY;
			r[i] = (struct ray){o, v3(x, y, z), 0.0, INFINITY};
			double u = test_rand(&g);
			if (u < 0.05)
				r[i].tmin = r[i].tmax = NAN;
			else if (u < 0.1)
				r[i].tmin = 2.0, r[i].tmax = 1.0;
			else if (u < 0.2)
				r[i].tmax = 5.0 * test_rand(&g);
		}
		if (trial % 2) /* coherent: the signs of the first ray for most */
			for (int i = 1; i < n; i++)
				if (test_rand(&g) < 0.8)
					r[i].dir = v3_add(r[0].dir, v3(0.01 * test_rand(&g), 0, 0));
		struct bvh_ray bv[BVH_PACKET_MAX], bs[BVH_PACKET_MAX];
		struct bvh_packet_state pv, ps;
		unsigned av = bvh_packet_setup_avx2(&b, r, n, bv, &pv);
		unsigned as = bvh_packet_setup_scalar(&b, r, n, bs, &ps);
		bad += av != as || (as && pv.same_signs != ps.same_signs);
		floats += pv.float_ok;
		int lanes = n < BVH_PACKET_MAX - 7 ? (n + 7) & ~7 : BVH_PACKET_MAX;
		for (int i = 0; i < lanes; i++)
			for (int a = 0; a < 3; a++)
				bad += memcmp(&pv.org[a][i], &ps.org[a][i], sizeof(double)) != 0 ||
				       memcmp(&pv.inv[a][i], &ps.inv[a][i], sizeof(double)) != 0 ||
				       memcmp(&pv.tmin[i], &ps.tmin[i], sizeof(double)) != 0 ||
				       memcmp(&pv.tmax[i], &ps.tmax[i], sizeof(double)) != 0;
		for (unsigned mm = as & av; mm; mm &= mm - 1) {
			int i = __builtin_ctz(mm);
			/* as a leaf takes it: filled then, when the box tests are
			 * the packet's */
			bad += bvh_packet_ray_avx2(bv, &pv, i) != &bv[i];
			const struct wt_ray *wv = &bv[i].wt, *ws = &bs[i].wt;
			bad += bv[i].ray != bs[i].ray || bv[i].tmin != bs[i].tmin || wv->kx != ws->kx ||
			       wv->ky != ws->ky || wv->kz != ws->kz ||
			       memcmp(&wv->sx, &ws->sx, sizeof wv->sx) != 0 ||
			       memcmp(&wv->sy, &ws->sy, sizeof wv->sy) != 0 ||
			       memcmp(&wv->sz, &ws->sz, sizeof wv->sz) != 0 ||
			       memcmp(wv->org, ws->org, sizeof wv->org) != 0;
			for (int a = 0; a < 3 && !pv.float_ok; a++)
				bad += memcmp(&bv[i].org[a], &bs[i].org[a], sizeof(double)) != 0 ||
				       memcmp(&bv[i].inv[a], &bs[i].inv[a], sizeof(double)) != 0 ||
				       bv[i].near_off[a] != bs[i].near_off[a] ||
				       bv[i].far_off[a] != bs[i].far_off[a];
			valid++;
		}
		rays += n;
	}
	printf("  %d rays, %d can hit, %d packets in single precision, %d differ\n", rays, valid,
	       floats, bad);
	CHECK(valid > rays / 4 && valid < rays * 9 / 10);
	CHECK(floats > 100);
	CHECK(bad == 0);
}

const struct test_case tests_packet[] = {
	{"packet_box_test_is_conservative", packet_box_test_is_conservative},
	{"packet_setup_is_the_single_rays", packet_setup_is_the_single_rays},
	{"packet_matches_single_rays", packet_matches_single_rays},
	{"ties_go_as_the_single_ray_decides", ties_go_as_the_single_ray_decides},
	{"packets_change_no_pixel", packets_change_no_pixel},
	{NULL, NULL},
};
