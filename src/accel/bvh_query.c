/* The BVH queries: per-ray setup and the choice of kernel set. */
#include <float.h>
#include <stddef.h>

#include "accel/bvh_kernels.h"

/* False when no primitive can be hit: a non-finite origin or direction, a
 * zero direction, or an empty or NaN range (the linear walk misses these
 * too, primitive by primitive). */
/* The watertight test's shear is set up only when the scene has
 * triangles: its divisions were a tenth of a sphere scene's time. */
bool bvh_ray_setup(const struct bvh *b, const struct ray *r, struct bvh_ray *br)
{
	const double o[3] = {r->origin.x, r->origin.y, r->origin.z};
	const double d[3] = {r->dir.x, r->dir.y, r->dir.z};
	/* x - x is NaN exactly for an infinite or NaN x: one test for all six */
	double finite = (o[0] - o[0]) + (o[1] - o[1]) + (o[2] - o[2]) + (d[0] - d[0]) +
			(d[1] - d[1]) + (d[2] - d[2]);
	if (!(finite == 0.0) || (d[0] == 0.0 && d[1] == 0.0 && d[2] == 0.0) ||
	    !(r->tmin <= r->tmax))
		return false;
	if (b->ntriangles > 0 && !wt_ray_setup(r, &br->wt))
		return false;
	br->ray = r;
	br->tmin = r->tmin;
	for (int a = 0; a < 3; a++) {
		double inv = 1.0 / d[a];
		if (!(fabs(inv) <= DBL_MAX)) /* a zero or subnormal component */
			inv = copysign(DBL_MAX, d[a]);
		br->org[a] = o[a];
		br->inv[a] = inv;
		size_t lo = offsetof(struct bvh_node, lo) + (size_t)a * sizeof(float[BVH_WIDTH]);
		size_t hi = offsetof(struct bvh_node, hi) + (size_t)a * sizeof(float[BVH_WIDTH]);
		bool neg = signbit(inv);
		br->near_off[a] = neg ? hi : lo;
		br->far_off[a] = neg ? lo : hi;
	}
	return true;
}

bool bvh_intersect(const struct bvh *b, const struct shape *shapes, struct ray *r,
		   struct hit *h)
{
	struct bvh_ray br;
	if (b->nnodes == 0 || !bvh_ray_setup(b, r, &br))
		return false;
#ifdef BVH_HAVE_AVX2
	if (b->simd)
		return bvh_closest_avx2(b, shapes, &br, r, h);
#endif
	return bvh_closest_scalar(b, shapes, &br, r, h);
}

bool bvh_occluded(const struct bvh *b, const struct shape *shapes, const struct ray *r,
		  hit_filter filter, void *ctx, int *blocker)
{
	uint32_t who = UINT32_MAX;
	struct bvh_ray br;
	if (b->nnodes == 0 || !bvh_ray_setup(b, r, &br))
		return false;
	bool stopped;
#ifdef BVH_HAVE_AVX2
	if (b->simd)
		stopped = bvh_anyhit_avx2(b, shapes, &br, filter, ctx, &who);
	else
#endif
		stopped = bvh_anyhit_scalar(b, shapes, &br, filter, ctx, &who);
	if (blocker)
		*blocker = who == UINT32_MAX ? -1 : (int)who;
	return stopped;
}
