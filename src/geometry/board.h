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
static inline bool board_intersect(const struct board_geom *b, const struct ray *r,
				   double *t, double *a, double *bb)
{
	double denom = v3_dot(b->n, r->dir);
	if (denom == 0.0 || !isfinite(denom))
		return false;
	/* th = num / denom in (tmin, tmax), tested before dividing: most
	 * rays that meet the board's box miss its plane's range (shadow rays
	 * leaving it, for one) */
	double num = v3_dot(b->n, v3_sub(b->c, r->origin));
	double lo = r->tmin * denom, hi = r->tmax * denom;
	if (denom > 0.0 ? !(num > lo && num < hi) : !(num < lo && num > hi))
		return false;
	double th = num / denom;
	if (!(th > r->tmin && th < r->tmax)) /* rounding at the ends */
		return false;
	struct vec3 d = v3_sub(ray_at(r, th), b->c);
	/* |d.u / u.u| <= 1 without the divisions: u.u > 0 */
	double du = v3_dot(d, b->u), uu = v3_dot(b->u, b->u);
	double dw = v3_dot(d, b->w), ww = v3_dot(b->w, b->w);
	if (!(fabs(du) <= uu && fabs(dw) <= ww))
		return false;
	*t = th;
	if (a)
		*a = du / uu;
	if (bb)
		*bb = dw / ww;
	return true;
}


#endif
