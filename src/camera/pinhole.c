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
#include <cJSON.h>

#include "camera/model.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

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

/* ---- set-up and description ----------------------------------------------- */

static bool pinhole_setup(struct camera *cam, const struct srt_camera_desc *d,
			  struct srt_error *err)
{
	camera_set_rectangle(cam, d);
	if (d->fov_deg > 0 || d->pinhole_distance == 0) {
		/* tan(fov/2) = (real_width/2) / d_s (thesis 4.2.2); fov 0 without
		 * a distance is 60 degrees */
		double fov = d->fov_deg > 0 ? d->fov_deg : 60;
		cam->pinhole_distance = cam->half_width / tan(fov * DEG / 2);
	} else {
		cam->pinhole_distance = d->pinhole_distance;
	}
	if (d->anchor == SRT_ANCHOR_CENTER) {
		/* placed by its centre of projection: the rectangle behind it */
		cam->center = cam->position;
		cam->position = v3_madd(cam->center, cam->forward, -cam->pinhole_distance);
	} else {
		cam->center = v3_madd(cam->position, cam->forward, cam->pinhole_distance);
	}

	bool derive;
	if (!camera_read_intrinsics(cam, d, &derive, err))
		return false;
	if (derive) {
		/* the thesis's rectangle: u = W/2 + x d_s W / real_width */
		cam->fx = cam->pinhole_distance * cam->width / (2 * cam->half_width);
		cam->fy = cam->pinhole_distance * cam->height / (2 * cam->half_height);
	}
	cam->k[0] = d->k1;
	cam->k[1] = d->k2;
	cam->k[2] = d->k3;
	cam->k[3] = 0;
	cam->p1 = d->p1;
	cam->p2 = d->p2;
	cam->distorted = d->k1 != 0 || d->k2 != 0 || d->k3 != 0 || d->p1 != 0 || d->p2 != 0;
	cam->thesis_pinhole = derive && d->cx == 0 && d->cy == 0 && !cam->distorted;
	cam->full_frame = !cam->distorted; /* r unbounded, every point a ray */
	/* monotone radial distortion: d/dr [r (1 + k1 r^2 + k2 r^4 + k3 r^6)]
	 * = 1 + 3 k1 s + 5 k2 s^2 + 7 k3 s^3 > 0 with s = r^2; searched up to
	 * r = 1e3 (89.94 degrees off axis) */
	cam->radius_max = INFINITY;
	if (d->k1 != 0 || d->k2 != 0 || d->k3 != 0) {
		const double c[5] = {1, 3 * d->k1, 5 * d->k2, 7 * d->k3, 0};
		double s = camera_first_nonpositive(c, 1e6);
		cam->radius_max = isfinite(s) ? sqrt(s) : INFINITY;
	}
	cam->theta_max = isfinite(cam->radius_max) ? atan(cam->radius_max) : PI / 2;

	cam->aperture = d->aperture;
	cam->focus_distance = d->focus_distance;
	if (d->aperture > 0 && d->focus_distance == 0) {
		/* default: the plane through look_at */
		struct vec3 at = v3(d->look_at.x, d->look_at.y, d->look_at.z);
		cam->focus_distance = v3_dot(v3_sub(at, cam->center), cam->forward);
		if (!(cam->focus_distance > 0) || !isfinite(cam->focus_distance))
			return camera_fail(err, "focus_distance",
					   "0 focuses on look_at, which is not in front of the "
					   "pinhole; give focus_distance > 0");
	}
	return true;
}

static void pinhole_export(const struct camera *cam, const struct srt_camera_desc *d,
			   cJSON *root, cJSON *s)
{
	(void)d;
	camera_json_intrinsics(root, cam->fx, cam->fy, cam->cx, cam->cy);
	cJSON_AddStringToObject(root, "distortion_model", "radtan");
	const double dc[5] = {cam->k[0], cam->k[1], cam->p1, cam->p2, cam->k[2]};
	cJSON_AddItemToObject(root, "dist_coeffs", cJSON_CreateDoubleArray(dc, 5));
	cJSON_AddStringToObject(root, "dist_coeffs_order", "k1, k2, p1, p2, k3 (OpenCV)");
	if (isfinite(cam->radius_max))
		cJSON_AddNumberToObject(root, "max_undistorted_radius", cam->radius_max);
	else
		cJSON_AddNullToObject(root, "max_undistorted_radius");
	cJSON_AddNumberToObject(s, "real_width", 2 * cam->half_width);
	cJSON_AddNumberToObject(s, "real_height", 2 * cam->half_height);
	cJSON_AddNumberToObject(s, "pinhole_distance", cam->pinhole_distance);
	if (cam->aperture > 0) {
		cJSON *l = cJSON_AddObjectToObject(root, "thin_lens");
		cJSON_AddNumberToObject(l, "aperture", cam->aperture);
		cJSON_AddNumberToObject(l, "focus_distance", cam->focus_distance);
	}
}

/* In vision terms: OpenCV's five-coefficient radial-tangential model (all
 * 0: the plain pinhole) with the intrinsics as set up (for the thesis's
 * rectangle fx = d_s W / real_width, cx = W/2), valid for r <= radius_max.
 * A thin lens has no vision form: no calibration model blurs. */
static bool pinhole_calibration(const struct camera *cam, struct camera_calibration *out,
				const char **why_not)
{
	if (cam->aperture > 0) {
		*why_not = "has a thin lens (aperture > 0), which no vision calibration model "
			   "has; give aperture 0";
		return false;
	}
	*out = calibration_of(cam, CALIB_PINHOLE_RADTAN);
	out->k1 = cam->k[0];
	out->k2 = cam->k[1];
	out->k3 = cam->k[2];
	out->p1 = cam->p1;
	out->p2 = cam->p2;
	out->radius_max = cam->radius_max;
	return true;
}

/* The distortion in OpenCV's order k1, k2, p1, p2[, k3], as --distortion
 * takes it. */
static const struct srt_camera_param pinhole_params[] = {
	CAMERA_PARAMS_RECTANGLE,
	{.key = "fov", .type = SRT_PARAM_NUMBER, .offset = CAMERA_DESC_AT(fov_deg), .min = 0,
	 .max = 180, .max_open = true, .def = 0,
	 .def_doc = "0: from pinhole_distance when given, else 60", .zero_default = true,
	 .doc = "horizontal field of view across real_width, degrees"},
	{.key = "pinhole_distance", .type = SRT_PARAM_NUMBER,
	 .offset = CAMERA_DESC_AT(pinhole_distance), .min = 0, .max = INFINITY, .def = 0,
	 .def_doc = "0: from fov", .zero_default = true, .doc = "distance d_s from the rectangle to the pinhole"},
	CAMERA_PARAMS_INTRINSICS,
	CAMERA_DISTORTION(k1, "radial, r^2"),
	CAMERA_DISTORTION(k2, "radial, r^4"),
	CAMERA_DISTORTION(p1, "tangential"),
	CAMERA_DISTORTION(p2, "tangential"),
	{.key = "k3", .group = "distortion", .type = SRT_PARAM_NUMBER,
	 .offset = CAMERA_DESC_AT(k3), .min = -INFINITY, .max = INFINITY, .optional = true,
	 .doc = "radial, r^6"},
	{.key = "aperture", .type = SRT_PARAM_NUMBER, .offset = CAMERA_DESC_AT(aperture),
	 .min = 0, .max = INFINITY, .def = 0, .def_doc = "0: a pinhole",
	 .doc = "thin lens diameter, scene units"},
	{.key = "focus_distance", .type = SRT_PARAM_NUMBER,
	 .offset = CAMERA_DESC_AT(focus_distance), .min = 0, .max = INFINITY, .def = 0,
	 .def_doc = "0: the plane through look_at", .zero_default = true,
	 .doc = "thin lens focus distance along the view axis"},
};

static const char *const pinhole_exclusive[][2] = {
	{"fov", "pinhole_distance"},
	/* with a focal length the field is fx's; fov would only move the
	 * centre of projection (the principal point is no conflict) */
	{"fov", "fx"},
	{"fov", "fy"},
};

const struct camera_model camera_model_pinhole = {
	.kind = SRT_CAMERA_PINHOLE,
	.name = "pinhole",
	.title = "pinhole camera",
	.doc = "central projection (thesis 4.2.2), OpenCV radial-tangential distortion, thin lens",
	.params = pinhole_params,
	.nparams = sizeof pinhole_params / sizeof pinhole_params[0],
	.exclusive = pinhole_exclusive,
	.nexclusive = sizeof pinhole_exclusive / sizeof pinhole_exclusive[0],
	.setup = pinhole_setup,
	.unproject = camera_pinhole_unproject,
	.project = camera_pinhole_project,
	.export_json = pinhole_export,
	.calibration = pinhole_calibration,
};
