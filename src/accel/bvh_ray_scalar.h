/* The portable tests of one ray: the box and triangle tests one lane at a
 * time, in the very order of operations of accel/bvh_ray_avx2.h. min and
 * max are written as _mm256_min_pd / _mm256_max_pd define them
 * (a < b ? a : b).
 *
 * A header of static inline functions so that every portable traversal
 * (bvh_kernels_scalar.c; a packet traversal's leaves, ray by ray) calls
 * the same code: node_hits for a node, tri_leaf_hits for a triangle leaf
 * of either block kind. */
#ifndef SRT_ACCEL_BVH_RAY_SCALAR_H
#define SRT_ACCEL_BVH_RAY_SCALAR_H

#include "accel/bvh_kernels.h"

static inline double vmin(double a, double b)
{
	return a < b ? a : b;
}

static inline double vmax(double a, double b)
{
	return a > b ? a : b;
}

static inline unsigned node_hits(const struct bvh_node *n, const struct bvh_ray *r,
				 double tmax, double tn[BVH_WIDTH])
{
	const char *base = (const char *)n;
	unsigned mask = 0;
	for (int k = 0; k < BVH_WIDTH; k++) {
		double tnear[3], tfar[3];
		for (int a = 0; a < 3; a++) {
			double nearp = ((const float *)(base + r->near_off[a]))[k];
			double farp = ((const float *)(base + r->far_off[a]))[k];
			tnear[a] = (nearp - r->org[a]) * r->inv[a];
			tfar[a] = (farp - r->org[a]) * r->inv[a];
		}
		double t0 = vmax(vmax(tnear[0], tnear[1]), vmax(tnear[2], r->tmin));
		double t1 = vmin(vmin(tfar[0], tfar[1]), tfar[2]);
		t1 = vmin(t1 * BVH_TFAR_SCALE, tmax);
		tn[k] = t0;
		if (t0 <= t1)
			mask |= 1u << k;
	}
	return mask; /* empty lanes never hit (bvh.h) */
}

/* Lane l of a block, its vertices a, b, c given as doubles. */
static inline bool tri_lane(const struct bvh_ray *r, double tmax, const double a[3],
			    const double b[3], const double c[3], int l, double t[BVH_WIDTH],
			    double al[BVH_WIDTH], double be[BVH_WIDTH])
{
	struct tri_hit th;
	if (!wt_intersect3(&r->wt, a, b, c, r->tmin, tmax, &th))
		return false;
	t[l] = th.t;
	al[l] = th.alpha;
	be[l] = th.beta;
	return true;
}

/* The triangle leaf ref (BVH_LEAF without BVH_GENERIC) against one ray
 * over (tmin, tmax): the mask of the lanes hit, their t and barycentrics
 * in t, al, be, and the block's object and prim arrays in *object, *prim.
 * A float block's vertices are widened exactly (bvh.h). */
static inline unsigned tri_leaf_hits(const struct bvh *b, uint32_t ref,
				     const struct bvh_ray *r, double tmax, double t[BVH_WIDTH],
				     double al[BVH_WIDTH], double be[BVH_WIDTH],
				     const uint32_t **object, const uint32_t **prim)
{
	const struct bvh_tri4f *qf = ref & BVH_FLOAT ? &b->trisf[ref & BVH_INDEX_MAX] : NULL;
	const struct bvh_tri4 *qd = qf ? NULL : &b->tris[ref & BVH_INDEX_MAX];
	*object = qf ? qf->object : qd->object;
	*prim = qf ? qf->prim : qd->prim;
	unsigned mask = 0;
	for (int l = 0; l < BVH_WIDTH; l++) {
		double v[3][3];
		for (int i = 0; i < 3; i++)
			for (int k = 0; k < 3; k++)
				v[i][k] = qf ? (double)qf->v[i][k][l] : qd->v[i][k][l];
		if (tri_lane(r, tmax, v[0], v[1], v[2], l, t, al, be))
			mask |= 1u << l;
	}
	return mask;
}

#endif
