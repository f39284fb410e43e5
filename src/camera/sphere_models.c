/* The unified models of a central catadioptric or fisheye camera, in the
 * notation of Usenko, Demmel and Cremers, "The Double Sphere Camera
 * Model" (3DV 2018), section 3, camera frame x right, y down, z forward:
 *
 * - Unified Camera Model (Geyer and Daniilidis 2000, Mei and Rives 2007)
 *   in its alpha form: the direction projected onto the unit sphere, then
 *   a pinhole shifted by xi = alpha / (1 - alpha) along the axis;
 * - Extended UCM (Khomutenko, Garcia and Martinet 2016): the sphere becomes
 *   an ellipsoid, beta > 0 (beta = 1 is the UCM);
 * - Double Sphere: two unit spheres xi apart, then the alpha pinhole.
 *
 * Each has a forward map with a valid set z > -w |d| and a closed-form
 * inverse defined on a disc of the normalised image (for alpha > 1/2). */
#include "camera/camera.h"

/* theta of a camera-frame direction from the view axis. */
static double theta_of(struct vec3 d)
{
	return atan2(hypot(d.x, d.y), d.z);
}

/* Double Sphere forward, eq. 40-42:
 *     d1 = |(x, y, z)|, d2 = |(x, y, xi d1 + z)|,
 *     px = fx x / (alpha d2 + (1 - alpha)(xi d1 + z)) + cx, py alike,
 * valid for z > -w2 d1 (eq. 43-45). */
bool camera_ds_project(const struct camera *cam, struct vec3 d, double *px, double *py)
{
	double d1 = v3_len(d);
	if (!(d.z > -cam->w_valid * d1) || !(theta_of(d) <= cam->theta_max))
		return false;
	double zz = cam->xi * d1 + d.z;
	double d2 = sqrt(d.x * d.x + d.y * d.y + zz * zz);
	double den = cam->alpha * d2 + (1 - cam->alpha) * zz;
	if (!(den > 0))
		return false;
	*px = cam->fx * d.x / den + cam->cx;
	*py = cam->fy * d.y / den + cam->cy;
	return isfinite(*px) && isfinite(*py);
}

/* Double Sphere inverse, eq. 46-50: with m = ((px - cx)/fx, (py - cy)/fy),
 * r^2 = |m|^2 (at most 1 / (2 alpha - 1) when alpha > 1/2),
 *     mz = (1 - alpha^2 r^2) / (alpha sqrt(1 - (2 alpha - 1) r^2) + 1 - alpha),
 *     d  = (mz xi + sqrt(mz^2 + (1 - xi^2) r^2)) / (mz^2 + r^2) (mx, my, mz)
 *          - (0, 0, xi). */
bool camera_ds_unproject(const struct camera *cam, double px, double py, struct vec3 *d)
{
	double a = cam->alpha, xi = cam->xi;
	double mx = (px - cam->cx) / cam->fx, my = (py - cam->cy) / cam->fy;
	double r2 = mx * mx + my * my;
	double q = 1 - (2 * a - 1) * r2;
	if (!(q >= 0) || !isfinite(r2))
		return false;
	double mz = (1 - a * a * r2) / (a * sqrt(q) + 1 - a);
	double disc = mz * mz + (1 - xi * xi) * r2;
	if (!(disc >= 0))
		return false;
	double k = (mz * xi + sqrt(disc)) / (mz * mz + r2);
	*d = v3(k * mx, k * my, k * mz - xi);
	/* the forward map's valid set, so that the inverse is its inverse */
	return d->z > -cam->w_valid * v3_len(*d) && theta_of(*d) <= cam->theta_max;
}

/* EUCM forward (UCM: beta = 1):
 *     d = sqrt(beta (x^2 + y^2) + z^2),
 *     px = fx x / (alpha d + (1 - alpha) z) + cx, py alike,
 * valid for z > -w d, w = alpha / (1 - alpha) for alpha <= 1/2, else
 * (1 - alpha) / alpha. */
bool camera_eucm_project(const struct camera *cam, struct vec3 d, double *px,
			 double *py)
{
	double dd = sqrt(cam->beta * (d.x * d.x + d.y * d.y) + d.z * d.z);
	if (!(d.z > -cam->w_valid * dd) || !(theta_of(d) <= cam->theta_max))
		return false;
	double den = cam->alpha * dd + (1 - cam->alpha) * d.z;
	if (!(den > 0))
		return false;
	*px = cam->fx * d.x / den + cam->cx;
	*py = cam->fy * d.y / den + cam->cy;
	return isfinite(*px) && isfinite(*py);
}

/* EUCM inverse: r^2 = |m|^2 (at most 1 / (beta (2 alpha - 1)) when
 * alpha > 1/2),
 *     mz = (1 - beta alpha^2 r^2) / (alpha sqrt(1 - (2 alpha - 1) beta r^2)
 *          + 1 - alpha),
 *     d  = (mx, my, mz) (normalised by the caller). */
bool camera_eucm_unproject(const struct camera *cam, double px, double py,
			   struct vec3 *d)
{
	double a = cam->alpha, b = cam->beta;
	double mx = (px - cam->cx) / cam->fx, my = (py - cam->cy) / cam->fy;
	double r2 = mx * mx + my * my;
	double q = 1 - (2 * a - 1) * b * r2;
	if (!(q >= 0) || !isfinite(r2))
		return false;
	double mz = (1 - b * a * a * r2) / (a * sqrt(q) + 1 - a);
	*d = v3(mx, my, mz);
	double dd = sqrt(b * r2 + mz * mz);
	return d->z > -cam->w_valid * dd && theta_of(*d) <= cam->theta_max;
}
