/* Ray cones: the footprint a ray stands for, carried through the tracer
 * so that texture look-ups can filter over what a pixel sees.
 *
 * The cone is kept anisotropic, as Igehy's ray differentials ("Tracing Ray
 * Differentials", SIGGRAPH 1999): the derivatives of the ray's origin and
 * direction with respect to the image coordinates px and py. |dO| is the
 * cone's width at its origin and |dD| its spread angle, along each image
 * axis (Akenine-Moller et al., "Texture Level of Detail Strategies for
 * Real-Time Ray Tracing", Ray Tracing Gems 2019, ch. 20, carry the
 * isotropic one-number version of the same thing). Every camera model's
 * own pixel -> ray map gives the primary cone (cone_primary): a fisheye's
 * compressed rim, a panorama's stretched poles and a thin lens all come
 * out as the model has them, with no formula per model.
 *
 * A pixel's footprint is the parallelogram of the two differentials; the
 * look-up's ellipse is the one inscribed in it, half-axes half the
 * differentials (conjugate half-diameters, as texture.h allows). Samples
 * within a pixel (samples > 1, adaptive subsampling) keep the pixel's
 * cone: each stands for the whole pixel's footprint, which a texture then
 * averages once per sample (slightly blurrier than the pixel's own
 * filter, never aliased). A thin lens's cone is that of its lens point
 * (the pixel's: the lens centre): the defocus blur is the lens samples'
 * work, as without textures. */
#ifndef SRT_RENDER_CONE_H
#define SRT_RENDER_CONE_H

#include <stdbool.h>

#include "camera/state.h"
#include "geometry/shape.h"
#include "shade/texture.h"

struct ray_cone {
	struct vec3 dox, ddx; /* d origin / d px, d direction / d px */
	struct vec3 doy, ddy; /* the same along py */
};

/* The primary cone of the ray r, which camera_generate gave for image
 * point (px, py) and lens point (lens_u, lens_v): from the model's rays
 * at (px + 1, py) and (px, py + 1) (or px - 1, py - 1 where those have
 * none), the direction's derivative being the tangent of length the
 * angle between the two directions. An axis with no neighbour either
 * side has none (zero). */
void cone_primary(const struct camera *cam, double px, double py, double lens_u,
		  double lens_v, const struct ray *r, struct ray_cone *out);

/* The cone's cross-section where r meets the plane through its hit at
 * distance t with unit normal n (Igehy eq. 10-12): dP = dO + t dD + dt D,
 * dt = -(dO + t dD).n / D.n. It is the width at t stretched by 1 / |cos|
 * of the incidence along the plane of incidence. dpx, dpy: dP / dpx,
 * dP / dpy. */
void cone_at_hit(const struct ray_cone *c, const struct ray *r, double t, struct vec3 n,
		 struct vec3 *dpx, struct vec3 *dpy);

/* The footprint in uv of the surface sf (shape_surface_uv filled its uv,
 * dp/du, dp/dv) for a cross-section dpx, dpy: each mapped through the
 * inverse of [dp/du dp/dv] on the surface's plane (least squares: (J^T J)^-1
 * J^T dP), halved. A mapping with no inverse gives a point look-up. */
void cone_footprint(const struct surface *sf, struct vec3 dpx, struct vec3 dpy,
		    struct uv_footprint *out);

/* The cone of the ray reflected at the hit: origin the cross-section dpx,
 * dpy; direction (Igehy eq. 14-15) dR = dD - 2 ((D.n) dn + d(D.n) n),
 * d(D.n) = dD.n + D.dn, n the unit normal the reflection used (on the
 * incident side). inv_radius is the surface's curvature there, dn = dP *
 * inv_radius (a sphere of radius r, n outward: 1 / r; n facing inward:
 * -1 / r; planes and flat triangles: 0, and the spread is unchanged).
 * On a convex sphere, for a cone of width w at incidence angle a: in the
 * plane of incidence dP = w / cos(a) along the surface and the spread
 * grows by 2 w / (r cos a); across that plane dP = w and it grows by
 * 2 w cos(a) / r. At normal incidence both are 2 w / r (a convex mirror of
 * focal length r / 2); towards grazing the in-plane one is unbounded, as
 * the footprint itself is. */
void cone_reflect(const struct ray_cone *c, struct vec3 d, struct vec3 n, double inv_radius,
		  struct vec3 dpx, struct vec3 dpy, struct ray_cone *out);

/* The cone of the ray refracted at the hit into direction tdir (unit),
 * with eta = n1 / n2 (Igehy eq. 16-18): T = eta D - mu n, mu = eta D.n -
 * T.n, dT = eta dD - (dmu n + mu dn), dmu = (eta - eta^2 D.n / T.n)
 * d(D.n). n and inv_radius as for cone_reflect. An approximation where
 * the tracer's refraction fell back to the geometric normal (it then
 * passes inv_radius 0). */
void cone_refract(const struct ray_cone *c, struct vec3 d, struct vec3 n, double inv_radius,
		  double eta, struct vec3 tdir, struct vec3 dpx, struct vec3 dpy,
		  struct ray_cone *out);

#endif
