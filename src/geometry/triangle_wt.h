/* The watertight ray-triangle test of Woop, Benthin and Wald, "Watertight
 * Ray/Triangle Intersection", JCGT 2(1), 2013, in double precision. The
 * BVH path uses it; the linear walk keeps the thesis's test (triangle.h).
 *
 * Why it does not leak: every vertex is moved into a frame where the ray
 * is the +z axis through the origin by the same operations whatever
 * triangle it belongs to (a translation and a shear, section 3 of the
 * paper), and the 2-D edge function of an edge PQ, Qx*Py - Qy*Px, comes out
 * as the exact negation of that of QP (products commute and a - b rounds to
 * -(b - a)). Two triangles sharing an edge thus see the ray on one side
 * of it consistently, so a ray cannot slip between them; a ray exactly on
 * the edge (edge function 0) hits both. */
#ifndef SRT_GEOMETRY_TRIANGLE_WT_H
#define SRT_GEOMETRY_TRIANGLE_WT_H

#include "geometry/triangle.h"

/* The per-ray part of the test: kz is the axis of the direction's largest
 * component, kx and ky the others (swapped when d[kz] < 0, to keep the
 * winding), and the shear s = (dx/dz, dy/dz, 1/dz) (paper, fig. 1). */
struct wt_ray {
	int kx, ky, kz;
	double sx, sy, sz;
	double org[3]; /* the origin in x, y, z order */
};

/* False for a zero or non-finite direction: no triangle can be hit.
 * Inline: it runs once a ray, and rays are many. */
static inline bool wt_ray_setup(const struct ray *r, struct wt_ray *w)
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

/* The test on vertices given as x, y, z arrays. Every step is a plain
 * IEEE operation in a fixed order (no fused multiply-add), so the vector
 * code in accel/bvh_ray_avx2.h that repeats it lane by lane gets
 * bit-identical answers. A hit counts for t in (tmin, tmax); alpha and
 * beta are the weights of v2 and v3 as in struct tri_hit. */
static inline bool wt_intersect3(const struct wt_ray *w, const double *a,
				 const double *b, const double *c, double tmin,
				 double tmax, struct tri_hit *hit)
{
	int kx = w->kx, ky = w->ky, kz = w->kz;
	/* vertices relative to the origin, then sheared (paper, eq. 3-4) */
	double az_ = a[kz] - w->org[kz], bz_ = b[kz] - w->org[kz], cz_ = c[kz] - w->org[kz];
	double ax = (a[kx] - w->org[kx]) - w->sx * az_;
	double ay = (a[ky] - w->org[ky]) - w->sy * az_;
	double bx = (b[kx] - w->org[kx]) - w->sx * bz_;
	double by = (b[ky] - w->org[ky]) - w->sy * bz_;
	double cx = (c[kx] - w->org[kx]) - w->sx * cz_;
	double cy = (c[ky] - w->org[ky]) - w->sy * cz_;
	/* scaled barycentrics: 2-D edge functions at the origin (eq. 5) */
	double u = cx * by - cy * bx;
	double v = ax * cy - ay * cx;
	double ww = bx * ay - by * ax;
	/* both orientations count (no back-face culling); NaN passes here and
	 * fails the range test on t below */
	if ((u < 0.0 || v < 0.0 || ww < 0.0) && (u > 0.0 || v > 0.0 || ww > 0.0))
		return false;
	double det = (u + v) + ww;
	if (det == 0.0)
		return false; /* the ray lies in the triangle's plane, or a sliver */
	/* t interpolates the vertices' sheared z (eq. 6); dividing the weights
	 * first keeps every term at the scale of t (U * Az would overflow for
	 * coordinates near SRT_MAX_COORD). */
	double inv = 1.0 / det;
	double b0 = u * inv, b1 = v * inv, b2 = ww * inv;
	double t = (b0 * (w->sz * az_) + b1 * (w->sz * bz_)) + b2 * (w->sz * cz_);
	if (!(t > tmin && t < tmax))
		return false;
	hit->t = t;
	hit->alpha = b1;
	hit->beta = b2;
	return true;
}

/* The test for one triangle: setup and intersect (prefer wt_ray_setup
 * once per ray and wt_intersect3 per triangle). Pure function. */
bool triangle_wt_intersect(struct vec3 v1, struct vec3 v2, struct vec3 v3,
			   const struct ray *r, struct tri_hit *hit);

#endif
