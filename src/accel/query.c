/* The queries by mode: the BVH, or the linear walk (also when there is no
 * BVH). */
#include "accel/bvh.h"
#include "accel/linear.h"
#include "accel/query.h"

bool accel_intersect(const struct accel_view *v, struct ray *r, struct hit *h,
		     enum query_mode mode)
{
	if (mode == QUERY_BVH && v->bvh)
		return bvh_intersect(v->bvh, v->shapes, r, h);
	return linear_intersect(v->shapes, v->nshapes, r, h, mode != QUERY_LINEAR);
}

unsigned accel_intersect_packet(const struct accel_view *v, struct ray *r, struct hit *h,
				int n, enum query_mode mode)
{
	_Static_assert(ACCEL_PACKET_MAX <= BVH_PACKET_MAX, "a packet fits the BVH's");
	if (mode == QUERY_BVH && v->bvh)
		return bvh_intersect_packet(v->bvh, v->shapes, r, h, n);
	unsigned hits = 0;
	for (int i = 0; i < n; i++)
		if (linear_intersect(v->shapes, v->nshapes, &r[i], &h[i], mode != QUERY_LINEAR))
			hits |= 1u << i;
	return hits;
}

bool accel_occluded(const struct accel_view *v, const struct ray *r, enum query_mode mode,
		    hit_filter filter, void *ctx, int *blocker)
{
	if (blocker)
		*blocker = -1;
	if (mode == QUERY_BVH && v->bvh)
		return bvh_occluded(v->bvh, v->shapes, r, filter, ctx, blocker);
	return linear_occluded(v->shapes, v->nshapes, r, mode != QUERY_LINEAR, filter, ctx);
}
