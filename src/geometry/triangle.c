#include "geometry/triangle.h"

bool triangle_intersect(struct vec3 v1, struct vec3 v2, struct vec3 v3,
			const struct ray *r, struct tri_hit *hit)
{
	struct vec3 k = v3_sub(v2, v1);
	struct vec3 l = v3_sub(v3, v1);
	struct vec3 n = v3_cross(k, l); /* eq. 7 */

	/* Phase 1: the plane n.X + d = 0 (eq. 6), t from eq. 10. */
	double denom = v3_dot(n, r->dir);
	if (denom == 0.0 || !isfinite(denom))
		return false; /* parallel, or degenerate triangle */
	double t = v3_dot(n, v3_sub(v1, r->origin)) / denom;
	if (!(t > r->tmin && t < r->tmax))
		return false;

	/* Phase 2: m = alpha k + beta l (eq. 11) in the 2-D projection that
	 * drops the normal's dominant axis, where the system is best
	 * conditioned (eq. 13). */
	struct vec3 m = v3_sub(ray_at(r, t), v1);
	double ax = fabs(n.x), ay = fabs(n.y), az = fabs(n.z);
	int u, v;
	if (ax >= ay && ax >= az) {
		u = 1;
		v = 2;
	} else if (ay >= az) {
		u = 2;
		v = 0;
	} else {
		u = 0;
		v = 1;
	}
	double k1 = v3_comp(k, u), k2 = v3_comp(k, v);
	double l1 = v3_comp(l, u), l2 = v3_comp(l, v);
	double m1 = v3_comp(m, u), m2 = v3_comp(m, v);

	double beta = (k1 * m2 - m1 * k2) / (k1 * l2 - l1 * k2); /* eq. 14 */
	/* eq. 14 divides by k1, which may be 0: solve the better row. */
	double alpha = fabs(k1) >= fabs(k2) ? (m1 - beta * l1) / k1
					    : (m2 - beta * l2) / k2;

	if (!(alpha >= 0.0 && beta >= 0.0 && alpha + beta <= 1.0)) /* eq. 12 */
		return false;
	hit->t = t;
	hit->alpha = alpha;
	hit->beta = beta;
	return true;
}
