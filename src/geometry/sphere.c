#include "geometry/sphere.h"

bool sphere_intersect(struct vec3 center, double radius, const struct ray *r,
		      double *t)
{
	/* eq. 16 with P - C folded in and b halved: a t^2 + 2 h t + c = 0. */
	struct vec3 oc = v3_sub(r->origin, center);
	double a = v3_dot(r->dir, r->dir);
	double h = v3_dot(r->dir, oc);
	double c = v3_dot(oc, oc) - radius * radius;
	double disc = h * h - a * c; /* D / 4, eq. 17 */

	if (!(disc >= 0.0) || !(a > 0.0))
		return false;
	/* Roots (-h -+ sqrt(disc)) / a; q avoids cancellation between h and
	 * the root (the product of the roots is c / a). */
	double q = -(h + copysign(sqrt(disc), h));
	double t0, t1;
	if (q == 0.0) { /* h = 0 and disc = 0: tangent at the origin */
		t0 = t1 = 0.0;
	} else {
		t0 = q / a;
		t1 = c / q;
	}
	if (t0 > t1) {
		double s = t0;
		t0 = t1;
		t1 = s;
	}
	if (t0 > r->tmin && t0 < r->tmax) {
		*t = t0;
		return true;
	}
	if (t1 > r->tmin && t1 < r->tmax) {
		*t = t1;
		return true;
	}
	return false;
}
