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

/* Relative size of the offset that lifts a secondary ray's origin off the
 * surface it leaves. Intersection error in double grows with the
 * coordinates' magnitude, so the offset does too (not a fixed 1e-4). */
#define SRT_OFFSET_REL 1e-9

static inline double ray_offset_scale(struct vec3 p)
{
	return SRT_OFFSET_REL * (1.0 + v3_maxabs(p));
}

/* The origin p moved off the surface with geometric normal ng, to the side
 * the direction dir goes. */
static inline struct vec3 ray_offset_origin(struct vec3 p, struct vec3 ng,
					    struct vec3 dir)
{
	double e = ray_offset_scale(p);
	return v3_madd(p, ng, v3_dot(ng, dir) >= 0.0 ? e : -e);
}

static inline struct vec3 ray_at(const struct ray *r, double t)
{
	return v3_madd(r->origin, r->dir, t);
}

#endif
