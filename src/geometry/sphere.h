#ifndef SRT_GEOMETRY_SPHERE_H
#define SRT_GEOMETRY_SPHERE_H

#include "math/ray.h"

/* Ray-sphere (thesis eq. 15-17, roots corrected to (-b +- sqrt(D)) / 2a).
 * Returns true with *t the smallest root in (tmin, tmax); a ray starting
 * inside the sphere thus gets the far root. Pure function. */
bool sphere_intersect(struct vec3 center, double radius, const struct ray *r,
		      double *t);

#endif
