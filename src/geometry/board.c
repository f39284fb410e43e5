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
	double pa = v3_dot(d, b->u) / v3_dot(b->u, b->u);
	double pb = v3_dot(d, b->w) / v3_dot(b->w, b->w);
	if (!(fabs(pa) <= 1.0 && fabs(pb) <= 1.0))
		return false;
	*t = th;
	if (a)
		*a = pa;
	if (bb)
		*bb = pb;
	return true;
}
