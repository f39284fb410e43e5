#include "geometry/board.h"

bool board_intersect(const struct board_geom *b, const struct ray *r, double *t,
		     double *a, double *bb)
{
	double denom = v3_dot(b->n, r->dir);
	if (denom == 0.0 || !isfinite(denom))
		return false;
	double th = v3_dot(b->n, v3_sub(b->c, r->origin)) / denom;
	if (!(th > r->tmin && th < r->tmax))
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
