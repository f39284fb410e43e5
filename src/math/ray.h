/* A ray P + t*s restricted to t in [tmin, tmax] (thesis eq. 1). A hit
 * shrinks tmax, so every later intersector culls farther hits for free. */
#ifndef SRT_MATH_RAY_H
#define SRT_MATH_RAY_H

#include "math/vec.h"

struct ray {
	struct vec3 origin;
	struct vec3 dir;
	double tmin, tmax;
};

/* Secondary rays start a little off the surface they leave. A hit point
 * computed in double carries a rounding error of a few ulps of the
 * coordinates involved (more at grazing angles); 1e-9 (about 2^-30) is
 * millions of ulps (2^-52) above that, yet far below anything an image
 * resolves (a 65536-pixel image resolves 1.5e-5 of its view). */
#define SRT_OFFSET_REL 1e-9

/* The offset at the hit p of a ray from origin: the hit's error scales
 * with the larger of the two (the ray that found p may have come from far
 * away), not with anything else in the scene. */
static inline double ray_offset_eps(struct vec3 p, struct vec3 origin)
{
	return SRT_OFFSET_REL * max_num(v3_maxabs(p), v3_maxabs(origin));
}

/* The origin p moved by eps off the surface with geometric normal ng, to
 * the side the direction dir goes. */
static inline struct vec3 ray_offset_origin(struct vec3 p, struct vec3 ng,
					    struct vec3 dir, double eps)
{
	return v3_madd(p, ng, v3_dot(ng, dir) >= 0.0 ? eps : -eps);
}

static inline struct vec3 ray_at(const struct ray *r, double t)
{
	return v3_madd(r->origin, r->dir, t);
}

#endif
