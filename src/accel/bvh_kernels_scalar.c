/* The portable kernels: the box and triangle tests one lane at a time,
 * in the very order of operations of bvh_kernels_avx2.c. min and max are
 * written as _mm256_min_pd / _mm256_max_pd define them (a < b ? a : b). */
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

static inline unsigned tri4_hits(const struct bvh_tri4 *q, const struct bvh_ray *r,
				 double tmax, double t[BVH_WIDTH], double al[BVH_WIDTH],
				 double be[BVH_WIDTH])
{
	unsigned mask = 0;
	for (int l = 0; l < BVH_WIDTH; l++) {
		double a[3], b[3], c[3];
		for (int k = 0; k < 3; k++) {
			a[k] = q->v[0][k][l];
			b[k] = q->v[1][k][l];
			c[k] = q->v[2][k][l];
		}
		struct tri_hit th;
		if (wt_intersect3(&r->wt, a, b, c, r->tmin, tmax, &th)) {
			t[l] = th.t;
			al[l] = th.alpha;
			be[l] = th.beta;
			mask |= 1u << l;
		}
	}
	return mask;
}

#define BVH_FN(name) name##_scalar
#define BVH_TARGET
#include "accel/bvh_traverse.h"
#include "accel/bvh_packet_traverse.h"
