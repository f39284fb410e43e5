#include "geometry/bsphere.h"

struct bsphere bsphere_of_points(const struct vec3 *p, size_t n)
{
	struct vec3 sum = v3(0, 0, 0);
	for (size_t i = 0; i < n; i++)
		sum = v3_add(sum, p[i]);
	struct bsphere b = {v3_scale(sum, 1.0 / (double)n), 0.0}; /* eq. 23 */
	double r2 = 0.0;
	for (size_t i = 0; i < n; i++) {
		struct vec3 d = v3_sub(p[i], b.center);
		r2 = fmax(r2, v3_dot(d, d));
	}
	/* Widen by more than the rounding of the mean and the distances, so
	 * no point (nor a hit the exact test accepts) falls outside. */
	b.radius = sqrt(r2) * (1.0 + 1e-12) + SRT_OFFSET_REL * v3_maxabs(b.center);
	return b;
}

bool bsphere_hit(const struct bsphere *b, const struct ray *r)
{
	struct vec3 oc = v3_sub(b->center, r->origin);
	double a = v3_dot(r->dir, r->dir);
	double t = v3_dot(oc, r->dir) / a;
	/* nearest point of the segment to the centre */
	t = fmin(fmax(t, r->tmin), r->tmax);
	if (!isfinite(t))
		t = r->tmin;
	struct vec3 d = v3_sub(ray_at(r, t), b->center);
	return v3_dot(d, d) <= b->radius * b->radius;
}
