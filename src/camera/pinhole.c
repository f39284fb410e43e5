/* The pinhole camera, thesis 4.2.2, eq. 27, with OpenCV's
 * radial-tangential distortion (Brown-Conrady; OpenCV calib3d's
 * "pinhole camera model").
 *
 * Thesis: the ray from the rectangle point O through the pinhole
 * P_s = P_k + d_s s_k. Pixel (i, j) uses O(-i, -j), so the image arrives
 * upright rather than inverted as on a real camera's sensor. The ray starts
 * at the pinhole: nothing between the rectangle and the pinhole is seen.
 *
 * In OpenCV's terms the same camera has fx = d_s W / real_width,
 * fy = d_s H / real_height and (cx, cy) = (W/2, H/2), and a direction
 * (X, Y, Z) in the camera frame (y down) lands on
 *     x = X / Z, y = Y / Z, r^2 = x^2 + y^2,
 *     x' = x (1 + k1 r^2 + k2 r^4 + k3 r^6) + 2 p1 x y + p2 (r^2 + 2 x^2)
 *     y' = y (1 + k1 r^2 + k2 r^4 + k3 r^6) + p1 (r^2 + 2 y^2) + 2 p2 x y
 *     px = fx x' + cx, py = fy y' + cy.
 * The inverse solves for (x, y) by Newton's method. The valid field is
 * r <= radius_max, where the radial part r (1 + k1 r^2 + ...) still
 * grows, and the Jacobian of the distortion is positive there. */
#include "camera/camera.h"

struct vec3 camera_pinhole_thesis_dir(const struct camera *cam, double i, double j)
{
	struct vec3 d = v3_scale(cam->forward, cam->pinhole_distance);
	d = v3_madd(d, cam->right, i * cam->half_width);
	d = v3_madd(d, cam->up, j * cam->half_height);
	return v3_norm(d);
}

/* 1 + k1 s + k2 s^2 + k3 s^3 and its derivative in s = r^2. */
static double radial(const struct camera *cam, double s, double *dl_ds)
{
	const double *k = cam->k;
	*dl_ds = k[0] + s * (2 * k[1] + s * 3 * k[2]);
	return 1 + s * (k[0] + s * (k[1] + s * k[2]));
}

void camera_radtan_distort(const struct camera *cam, double x, double y, double *xd,
			   double *yd)
{
	double s = x * x + y * y, dl;
	double l = radial(cam, s, &dl);
	*xd = x * l + 2 * cam->p1 * x * y + cam->p2 * (s + 2 * x * x);
	*yd = y * l + cam->p1 * (s + 2 * y * y) + 2 * cam->p2 * x * y;
}

/* The distortion's Jacobian at (x, y): [[a, b], [c, d]]. */
static void radtan_jacobian(const struct camera *cam, double x, double y, double j[4])
{
	double s = x * x + y * y, dl;
	double l = radial(cam, s, &dl);
	double p1 = cam->p1, p2 = cam->p2;
	j[0] = l + 2 * x * x * dl + 2 * p1 * y + 6 * p2 * x;
	j[1] = 2 * x * y * dl + 2 * p1 * x + 2 * p2 * y;
	j[2] = 2 * x * y * dl + 2 * p1 * x + 2 * p2 * y;
	j[3] = l + 2 * y * y * dl + 6 * p1 * y + 2 * p2 * x;
}

/* Solves g(r) = r (1 + k1 r^2 + k2 r^4 + k3 r^6) = rd on [0, hi], where g
 * grows: Newton's method kept inside a shrinking bracket. */
static double radial_inverse(const struct camera *cam, double rd, double hi)
{
	double lo = 0, r = fmin(rd, hi);
	for (int it = 0; it < 100; it++) {
		double dl, l = radial(cam, r * r, &dl);
		double g = r * l - rd, dg = l + 2 * r * r * dl;
		if (g > 0)
			hi = r;
		else
			lo = r;
		double next = dg > 0 ? r - g / dg : 0.5 * (lo + hi);
		if (!(next > lo && next < hi))
			next = 0.5 * (lo + hi);
		if (fabs(next - r) <= 1e-17 * (1 + r))
			return next;
		r = next;
	}
	return r;
}

bool camera_radtan_undistort(const struct camera *cam, double xd, double yd, double *x,
			     double *y)
{
	double rd = hypot(xd, yd);
	if (!isfinite(rd))
		return false;
	/* start from the radial-only inverse along (xd, yd) */
	double hi = fmin(cam->radius_max, 1e3);
	double r = radial_inverse(cam, rd, hi);
	double u = rd > 0 ? xd * (r / rd) : 0, v = rd > 0 ? yd * (r / rd) : 0;
	/* Newton's method on distort(u, v) = (xd, yd), each step halved until
	 * it stays within radius_max and lowers the residual, so that it cannot
	 * wander to the fold beyond radius_max */
	double fx, fy;
	camera_radtan_distort(cam, u, v, &fx, &fy);
	double res = hypot(fx - xd, fy - yd);
	for (int it = 0; it < 60 && res > 0; it++) {
		double j[4];
		radtan_jacobian(cam, u, v, j);
		double det = j[0] * j[3] - j[1] * j[2];
		if (!(det > 0))
			return false;
		double ex = fx - xd, ey = fy - yd;
		double du = (j[3] * ex - j[1] * ey) / det, dv = (j[0] * ey - j[2] * ex) / det;
		double step = 1, nu, nv, nres = INFINITY;
		for (int half = 0; half < 40; half++, step *= 0.5) {
			nu = u - step * du;
			nv = v - step * dv;
			if (hypot(nu, nv) <= cam->radius_max) {
				camera_radtan_distort(cam, nu, nv, &fx, &fy);
				nres = hypot(fx - xd, fy - yd);
				if (nres < res)
					break;
			}
		}
		if (!(nres < res))
			break; /* no progress: converged as far as doubles go */
		u = nu;
		v = nv;
		res = nres;
	}
	double j[4];
	camera_radtan_distort(cam, u, v, &fx, &fy);
	radtan_jacobian(cam, u, v, j);
	/* converged to 1e-12, within the monotone radius, locally invertible */
	if (!(hypot(fx - xd, fy - yd) <= 1e-12 * fmax(1.0, rd)) ||
	    !(hypot(u, v) <= cam->radius_max) || !(j[0] * j[3] - j[1] * j[2] > 0))
		return false;
	*x = u;
	*y = v;
	return true;
}

bool camera_pinhole_unproject(const struct camera *cam, double px, double py,
			      struct vec3 *d)
{
	double x = (px - cam->cx) / cam->fx, y = (py - cam->cy) / cam->fy;
	if (!isfinite(x) || !isfinite(y))
		return false;
	if (cam->distorted && !camera_radtan_undistort(cam, x, y, &x, &y))
		return false;
	*d = v3(x, y, 1);
	return true;
}

bool camera_pinhole_project(const struct camera *cam, struct vec3 d, double *px,
			    double *py)
{
	if (!(d.z > 0))
		return false; /* behind the pinhole, or in its plane */
	double x = d.x / d.z, y = d.y / d.z;
	if (cam->distorted) {
		double j[4];
		radtan_jacobian(cam, x, y, j);
		if (!(hypot(x, y) <= cam->radius_max) || !(j[0] * j[3] - j[1] * j[2] > 0))
			return false;
		camera_radtan_distort(cam, x, y, &x, &y);
	}
	*px = cam->fx * x + cam->cx;
	*py = cam->fy * y + cam->cy;
	return isfinite(*px) && isfinite(*py);
}
