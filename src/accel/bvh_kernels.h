/* The inside of the BVH queries: the per-ray data the traversal kernels
 * share, the scalar piece both kernel sets call (generic leaves), and the
 * two kernel sets themselves: portable (bvh_kernels_scalar.c over the
 * one-ray tests of bvh_ray_scalar.h) and AVX2 (bvh_kernels_avx2.c over
 * bvh_ray_avx2.h). Both walk the tree in the same order and do the same
 * IEEE operations in the same order, so they give bit-identical answers
 * (tests/test_bvh.c checks). */
#ifndef SRT_ACCEL_BVH_KERNELS_H
#define SRT_ACCEL_BVH_KERNELS_H

#include <float.h>
#include <string.h>

#include "accel/bvh.h"
#include "geometry/triangle_wt.h"

struct bvh_ray {
	const struct ray *ray;
	double tmin; /* of ray, at hand */
	double org[3];
	/* 1 / dir, a zero component as +-DBL_MAX: (lo - o) * inv is then
	 * never 0 * inf = NaN, and a ray lying in a slab's plane is inside it
	 * for t >= 0 */
	double inv[3];
	/* byte offsets in struct bvh_node of the near and far planes of each
	 * axis (lo or hi by the direction's sign: Williams et al. 2005, "An
	 * efficient and robust ray-box intersection algorithm") */
	size_t near_off[3], far_off[3];
	struct wt_ray wt;
};

/* The slab test's exit distance is scaled by this before the comparison:
 * 1 + 2 gamma(3) of Ize, "Robust BVH Ray Traversal", JCGT 2(2), 2013,
 * rounded up, so rounding in the slab test never culls a box the ray
 * touches (the triangle test then decides exactly). */
#define BVH_TFAR_SCALE (1.0 + 0x1p-49)

/* Depth bound of bvh_build.c (68 levels), three pushes a node, and slack. */
#define BVH_STACK 256

/* The per-ray set-up of accel/bvh_query.c: false when no primitive can be
 * hit (a non-finite or zero direction, a non-finite origin, an empty or
 * NaN range). */
bool bvh_ray_setup(const struct bvh *b, const struct ray *r, struct bvh_ray *br);

/* Two hits of a ray nearer than this, relative, are a near tie, which the
 * single-ray query decides (accel/bvh_packet_traverse.h says why). */
#define BVH_NEAR_TIE 0x1p-30

/* What the packet traversal (accel/bvh_packet_traverse.h) keeps a ray:
 * tmax[i], the bound its leaf tests take (strict: a hit counts for t <
 * tmax[i]), is the ray's own tmax until a hit, then just above the best t
 * widened by BVH_NEAR_TIE, so that a second primitive that near is seen:
 * the ray is then marked in tie and left to the single-ray query
 * (accel/bvh_packet.c), whose visiting order decides ties. */
struct bvh_packet_state {
	/* the rays' bvh_ray fields structure-of-arrays, for box tests of
	 * four rays at once (zero in the lanes of inactive rays) */
	_Alignas(32) double org[3][BVH_PACKET_MAX];
	_Alignas(32) double inv[3][BVH_PACKET_MAX];
	_Alignas(32) double tmin[BVH_PACKET_MAX];
	_Alignas(32) double tmax[BVH_PACKET_MAX];
	bool same_signs; /* every active ray's direction has the first's signs,
			    so the near and far planes are the same for all */
	/* The conservative single-precision box test's rays, set up with the
	 * AVX2 kernels only (bvh_packet_float_setup_avx2): float_ok when every
	 * active ray shares the signs, has tmin >= 0, its origin and
	 * 1/direction within 2^100 in magnitude and 1/direction above 2^-100;
	 * then the origin rounded to floats towards the box for the near
	 * planes and away for the far, 1/direction to nearest, tmin down and
	 * tmax up (kept so by packet_take). */
	bool float_ok;
	_Alignas(32) float fo_near[3][BVH_PACKET_MAX];
	_Alignas(32) float fo_far[3][BVH_PACKET_MAX];
	_Alignas(32) float finv[3][BVH_PACKET_MAX];
	_Alignas(32) float ftmin[BVH_PACKET_MAX];
	_Alignas(32) float ftmax[BVH_PACKET_MAX];
	/* With float_ok, the whole packet as intervals, for the box test of
	 * all its rays at once (packet_interval_hits in bvh_kernels_avx2.c):
	 * per axis the bound of the rays' fo_near nearest the far side of a
	 * box (the greatest when 1/direction > 0, else the least) and of
	 * fo_far nearest the near side, the least and greatest finv, and the
	 * least ftmin. */
	float iv_onear[3], iv_ofar[3], iv_imin[3], iv_imax[3], iv_tmin;
	/* the byte offsets of the near and far planes of every ray (with
	 * same_signs), bvh_packet_setup_avx2's: with float_ok the box tests
	 * read no struct bvh_ray */
	size_t near_off[3], far_off[3];
	/* bvh_packet_setup_avx2's makings of each ray's struct bvh_ray, which
	 * it fills when a leaf first takes the ray (packet_ray; lazy, the
	 * rays still to fill): the rays, the signs of 1/direction by axis,
	 * the shear (wt_ray's sx, sy, sz; with sheared) and its axes (kz = 1:
	 * by_y, kz = 2: by_z, kx and ky swapped: flip), as bit masks */
	const struct ray *rays;
	_Alignas(32) double shear[3][BVH_PACKET_MAX];
	unsigned sign[3], by_y, by_z, flip, lazy;
	bool sheared;
	double t[BVH_PACKET_MAX], alpha[BVH_PACKET_MAX], beta[BVH_PACKET_MAX];
	uint32_t object[BVH_PACKET_MAX], prim[BVH_PACKET_MAX];
	unsigned found, tie; /* bit masks over the rays */
};

/* The next double above a finite t, by its bit pattern (nextafter(t,
 * INFINITY) without the library call, a third of a packet's leaf cost). */
static inline double bvh_next_up(double t)
{
	if (t == 0.0)
		return DBL_TRUE_MIN;
	uint64_t u;
	memcpy(&u, &t, sizeof u);
	u = t > 0.0 ? u + 1 : u - 1;
	memcpy(&t, &u, sizeof t);
	return t;
}

/* A float at or above x, and one at or below (x not NaN; within float's
 * range, else +-inf), without branches: x moved out by |x| 2^-23, more
 * than half a float's ulp at x, and 2^-140 for zero and subnormals, then
 * rounded to nearest, which comes back by at most half an ulp. */
static inline float bvh_float_above(double x)
{
	return (float)(x + (fabs(x) * 0x1p-23 + 0x1p-140));
}

static inline float bvh_float_below(double x)
{
	return (float)(x - (fabs(x) * 0x1p-23 + 0x1p-140));
}

/* The closest hit of a generic leaf's primitive over (tmin, tmax)
 * (accel/bvh_leaf.c). */
bool bvh_prim_intersect(const struct shape *shapes, const struct bvh_prim *p,
			const struct bvh_ray *br, double tmax, struct tri_hit *out);

bool bvh_closest_scalar(const struct bvh *b, const struct shape *shapes,
			const struct bvh_ray *br, struct ray *r, struct hit *h);
bool bvh_anyhit_scalar(const struct bvh *b, const struct shape *shapes,
		       const struct bvh_ray *br, hit_filter filter, void *ctx,
		       uint32_t *blocker);
/* The packet's rays r[0 .. n-1] set up into br and ps (accel/bvh_packet.c);
 * the mask of those that can hit anything. */
unsigned bvh_packet_setup(const struct bvh *b, struct ray *r, int n, struct bvh_ray *br,
			  struct bvh_packet_state *ps);
/* The same ray by ray (bvh_ray_setup), for the portable kernels; the
 * AVX2 one (bvh_packet_setup_avx2) gives the same bits and the float
 * rays too. */
unsigned bvh_packet_setup_scalar(const struct bvh *b, struct ray *r, int n,
				 struct bvh_ray *br, struct bvh_packet_state *ps);
/* The packet's box test of one node as its traversal makes it, for the
 * tests (tests/test_packet.c): cm[k] the rays of m sent to child k. */
void bvh_packet_node_scalar(const struct bvh_node *n, const struct bvh_ray *br,
			    const struct bvh_packet_state *ps, unsigned m,
			    unsigned cm[BVH_WIDTH]);
void bvh_closest_packet_scalar(const struct bvh *b, const struct shape *shapes,
			       struct bvh_ray *br, unsigned active, struct bvh_packet_state *ps);
#if (defined(__x86_64__) || defined(__i386__)) && defined(__GNUC__)
#define BVH_HAVE_AVX2 1
bool bvh_closest_avx2(const struct bvh *b, const struct shape *shapes,
		      const struct bvh_ray *br, struct ray *r, struct hit *h);
bool bvh_anyhit_avx2(const struct bvh *b, const struct shape *shapes,
		     const struct bvh_ray *br, hit_filter filter, void *ctx,
		     uint32_t *blocker);
void bvh_packet_float_setup_avx2(struct bvh_packet_state *ps, unsigned active, int first,
				 int lanes);
unsigned bvh_packet_setup_avx2(const struct bvh *b, struct ray *r, int n, struct bvh_ray *br,
			       struct bvh_packet_state *ps);
unsigned bvh_packet_interval_avx2(const struct bvh_node *n, const struct bvh_packet_state *ps,
				  float margin);
void bvh_packet_node_avx2(const struct bvh_node *n, const struct bvh_ray *br,
			  const struct bvh_packet_state *ps, unsigned m, unsigned cm[BVH_WIDTH]);
void bvh_closest_packet_avx2(const struct bvh *b, const struct shape *shapes,
			     struct bvh_ray *br, unsigned active, struct bvh_packet_state *ps);
const struct bvh_ray *bvh_packet_ray_avx2(struct bvh_ray *br, struct bvh_packet_state *ps,
					  int i);
#endif

#endif
