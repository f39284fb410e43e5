#include "geometry/triangle_wt.h"

bool triangle_wt_intersect(struct vec3 v1, struct vec3 v2, struct vec3 v3,
			   const struct ray *r, struct tri_hit *hit)
{
	struct wt_ray w;
	if (!wt_ray_setup(r, &w))
		return false;
	double a[3] = {v1.x, v1.y, v1.z}, b[3] = {v2.x, v2.y, v2.z}, c[3] = {v3.x, v3.y, v3.z};
	return wt_intersect3(&w, a, b, c, r->tmin, r->tmax, hit);
}
