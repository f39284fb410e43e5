#ifndef SRT_GEOMETRY_TRIANGLE_H
#define SRT_GEOMETRY_TRIANGLE_H

#include "math/ray.h"

/* A triangle hit: distance t and the barycentric weights alpha of V2 and
 * beta of V3 (V1 weighs 1 - alpha - beta), thesis eq. 11-12. */
struct tri_hit {
	double t, alpha, beta;
};

/* The thesis's two-phase test (after Badouel, eq. 6-14): the plane, then
 * the barycentrics in the 2-D projection that drops the dominant axis of
 * the normal. Hits count for t in (tmin, tmax). Pure function. */
bool triangle_intersect(struct vec3 v1, struct vec3 v2, struct vec3 v3,
			const struct ray *r, struct tri_hit *hit);

#endif
