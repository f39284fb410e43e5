/* The inside of the BVH queries: the per-ray data the traversal kernels
 * share, the scalar piece both kernel sets call (generic leaves), and the
 * two kernel sets themselves: portable (bvh_kernels_scalar.c over the
 * one-ray tests of bvh_ray_scalar.h) and AVX2 (bvh_kernels_avx2.c over
 * bvh_ray_avx2.h). Both walk the tree in the same order and do the same
 * IEEE operations in the same order, so they give bit-identical answers
 * (tests/test_bvh.c checks). */
#ifndef SRT_ACCEL_BVH_KERNELS_H
#define SRT_ACCEL_BVH_KERNELS_H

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

/* The closest hit of a generic leaf's primitive over (tmin, tmax)
 * (accel/bvh_leaf.c). */
bool bvh_prim_intersect(const struct shape *shapes, const struct bvh_prim *p,
			const struct bvh_ray *br, double tmax, struct tri_hit *out);

bool bvh_closest_scalar(const struct bvh *b, const struct shape *shapes,
			const struct bvh_ray *br, struct ray *r, struct hit *h);
bool bvh_anyhit_scalar(const struct bvh *b, const struct shape *shapes,
		       const struct bvh_ray *br, hit_filter filter, void *ctx,
		       uint32_t *blocker);
#if (defined(__x86_64__) || defined(__i386__)) && defined(__GNUC__)
#define BVH_HAVE_AVX2 1
bool bvh_closest_avx2(const struct bvh *b, const struct shape *shapes,
		      const struct bvh_ray *br, struct ray *r, struct hit *h);
bool bvh_anyhit_avx2(const struct bvh *b, const struct shape *shapes,
		     const struct bvh_ray *br, hit_filter filter, void *ctx,
		     uint32_t *blocker);
#endif

#endif
