#include "geometry/triangle_wt.h"

bool wt_ray_setup(const struct ray *r, struct wt_ray *w)
{
	double d[3] = {r->dir.x, r->dir.y, r->dir.z};
	w->org[0] = r->origin.x;
	w->org[1] = r->origin.y;
	w->org[2] = r->origin.z;
	int kz = 0;
	if (fabs(d[1]) > fabs(d[kz]))
		kz = 1;
	if (fabs(d[2]) > fabs(d[kz]))
		kz = 2;
	if (!(fabs(d[kz]) > 0.0) || !isfinite(d[0]) || !isfinite(d[1]) || !isfinite(d[2]))
		return false;
	int kx = kz == 2 ? 0 : kz + 1;
	int ky = kx == 2 ? 0 : kx + 1;
	if (d[kz] < 0.0) { /* a mirrored frame would flip the winding */
		int k = kx;
		kx = ky;
		ky = k;
	}
	w->kx = kx;
	w->ky = ky;
	w->kz = kz;
	w->sx = d[kx] / d[kz];
	w->sy = d[ky] / d[kz];
	w->sz = 1.0 / d[kz];
	return true;
}

bool triangle_wt_intersect(struct vec3 v1, struct vec3 v2, struct vec3 v3,
			   const struct ray *r, struct tri_hit *hit)
{
	struct wt_ray w;
	if (!wt_ray_setup(r, &w))
		return false;
	double a[3] = {v1.x, v1.y, v1.z}, b[3] = {v2.x, v2.y, v2.z}, c[3] = {v3.x, v3.y, v3.z};
	return wt_intersect3(&w, a, b, c, r->tmin, r->tmax, hit);
}
