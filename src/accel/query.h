/* The queries over a narrow view of the primitives (accel/view.h), by
 * mode: the BVH (accel/bvh.h) or the linear walk (accel/linear.h). */
#ifndef SRT_ACCEL_QUERY_H
#define SRT_ACCEL_QUERY_H

#include <stddef.h>

#include "accel/view.h"
#include "sewerrt/sewerrt.h"

/* How a query walks the shapes: the thesis's linear walk over them (with
 * or without their bounding spheres), or the BVH. */
enum query_mode { QUERY_LINEAR = 0, QUERY_LINEAR_BOUNDS = 1, QUERY_BVH = 2 };

static inline enum query_mode query_mode_of(const struct srt_render_settings *st)
{
	if (st->accel == SRT_ACCEL_BVH)
		return QUERY_BVH;
	return st->bounding_spheres ? QUERY_LINEAR_BOUNDS : QUERY_LINEAR;
}

/* Closest hit in [r->tmin, r->tmax]; on a hit r->tmax shrinks to its t. */
bool accel_intersect(const struct accel_view *v, struct ray *r, struct hit *h,
		     enum query_mode mode);

/* The closest hits of n <= ACCEL_PACKET_MAX rays at once, ray by ray the
 * answers of accel_intersect (bit for bit); the BVH walks its tree once
 * for them (accel/bvh.h), the linear walk takes them one by one. Returns
 * the bit mask of the rays that hit. */
#define ACCEL_PACKET_MAX 16
unsigned accel_intersect_packet(const struct accel_view *v, struct ray *r, struct hit *h,
				int n, enum query_mode mode);

/* Any hit over [r->tmin, r->tmax] that filter accepts: true when one
 * stopped the ray; then *blocker (may be NULL) names its shape when the
 * BVH found it (-1 otherwise, and when nothing stopped the ray). */
bool accel_occluded(const struct accel_view *v, const struct ray *r, enum query_mode mode,
		    hit_filter filter, void *ctx, int *blocker);

#endif
