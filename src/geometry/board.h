#ifndef SRT_GEOMETRY_BOARD_H
#define SRT_GEOMETRY_BOARD_H

#include "math/ray.h"

/* A finite rectangle: centre c, half-edge vectors u and w (orthogonal),
 * unit normal n = norm(w x u) (+y for the local x-z board). */
struct board_geom {
	struct vec3 c, u, w, n;
};

/* Plane hit, then |a| <= 1 and |b| <= 1 for the hit c + a*u + b*w.
 * Returns t in (tmin, tmax); *a, *b may be NULL. Pure function. */
bool board_intersect(const struct board_geom *b, const struct ray *r, double *t,
		     double *a, double *bb);

#endif
