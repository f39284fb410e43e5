#ifndef SRT_GEOMETRY_BSPHERE_H
#define SRT_GEOMETRY_BSPHERE_H

#include <stddef.h>

#include "math/ray.h"

/* A bounding sphere (thesis 3.4.2). */
struct bsphere {
	struct vec3 center;
	double radius;
};

/* Centre = arithmetic mean of the points (eq. 23), radius = distance to the
 * farthest point. n must be > 0. */
struct bsphere bsphere_of_points(const struct vec3 *p, size_t n);

/* Does the ray's segment [tmin, tmax] touch the sphere? Conservative: a
 * pure overlap test of the segment against the ball. */
bool bsphere_hit(const struct bsphere *b, const struct ray *r);

#endif
