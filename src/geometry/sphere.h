#ifndef SRT_GEOMETRY_SPHERE_H
#define SRT_GEOMETRY_SPHERE_H

#include "math/ray.h"

/* Ray-sphere (thesis eq. 15-17, roots corrected to (-b +- sqrt(D)) / 2a).
 * Returns true with *t the smallest root in (tmin, tmax); a ray starting
 * inside the sphere thus gets the far root. Pure function. */
static inline bool sphere_intersect(struct vec3 center, double radius,
				    const struct ray *r, double *t)
{
	/* eq. 16 with P - C folded in and b halved: a t^2 + 2 h t + c = 0. */
	struct vec3 oc = v3_sub(r->origin, center);
	double a = v3_dot(r->dir, r->dir);
	double h = v3_dot(r->dir, oc);
	double c = v3_dot(oc, oc) - radius * radius;
	double disc = h * h - a * c; /* D / 4, eq. 17 */

	if (!(disc >= 0.0) || !(a > 0.0))
		return false;
	/* Outside (c > 0) and moving away (h > 0): both roots are negative
	 * (their product c/a > 0, their sum -2h/a < 0), no sqrt needed. */
	if (c > 0.0 && h > 0.0 && r->tmin >= 0.0)
		return false;
	/* Roots (-h -+ sqrt(disc)) / a; q avoids cancellation between h and
	 * the root (the product of the roots is c / a). */
	double q = -(h + copysign(sqrt(disc), h));
	if (q == 0.0) { /* h = 0 and disc = 0: tangent at the origin */
		if (0.0 > r->tmin && 0.0 < r->tmax) {
			*t = 0.0;
			return true;
		}
		return false;
	}
	/* q > 0 (h < 0, or h = -0) makes c / q <= q / a (their product is
	 * c / a and q^2 >= a c): c / q is the near root; for q < 0 it is q / a.
	 * (q's sign, not h's: copysign gives -0 a negative root.)
	 * The far root is divided out only when the near one is not taken. */
	double near = q > 0.0 ? c / q : q / a;
	if (near > r->tmin && near < r->tmax) {
		*t = near;
		return true;
	}
	double far = q > 0.0 ? q / a : c / q;
	if (far > r->tmin && far < r->tmax) {
		*t = far;
		return true;
	}
	return false;
}


#endif
