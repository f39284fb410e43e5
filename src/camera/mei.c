/* The Mei unified model with radial-tangential distortion: C. Mei and
 * P. Rives, "Single View Point Omnidirectional Camera Calibration from
 * Planar Grids" (ICRA 2007); the same model is Kalibr's
 * "omni" camera with "radtan" distortion and OpenCV's cv::omnidir
 * (ccalib). In OpenCV's camera frame (x right, y down, z forward):
 *
 *   1. the direction X onto the unit sphere:  Xs = X / |X|;
 *   2. projected from the point xi behind the sphere's centre onto the
 *      normalised plane (the unified model of Geyer and Daniilidis 2000):
 *          m = (Xs.x / (Xs.z + xi), Xs.y / (Xs.z + xi));
 *   3. OpenCV's radial-tangential distortion (pinhole.c; k3 = 0 here, as
 *      in Mei's model), with s = mx^2 + my^2:
 *          xd = mx (1 + k1 s + k2 s^2) + 2 p1 mx my + p2 (s + 2 mx^2)
 *          yd = my (1 + k1 s + k2 s^2) + p1 (s + 2 my^2) + 2 p2 mx my;
 *   4. the generalised camera matrix, skew 0:
 *          px = gamma1 xd + u0,  py = gamma2 yd + v0
 *      (gamma1 = fx, gamma2 = fy, (u0, v0) = (cx, cy) in sewerrt's
 *      continuous pixel coordinates; OpenCV's cx is cx - 1/2).
 *
 * The valid field. A ray at theta from the axis lands at radius
 * r(theta) = sin(theta) / (cos(theta) + xi), with
 * r'(theta) = (1 + xi cos(theta)) / (cos(theta) + xi)^2. Step 2 needs
 * Xs.z + xi > 0 and is one-to-one while 1 + xi Xs.z > 0, so the field is
 * Xs.z > -w with w = min(xi, 1 / xi): theta < acos(-xi) for xi <= 1 (90
 * degrees for xi = 0, the pinhole; the whole sphere but the back ray for
 * xi = 1, the parabolic mirror), theta < acos(-1 / xi) for xi > 1 (beyond
 * 90 degrees: there the rays beyond the fold would land on the image of
 * rays before it). Step 3 is one-to-one where its radial part
 * r (1 + k1 r^2 + k2 r^4) grows, r < radius_max (the first zero of
 * 1 + 3 k1 s + 5 k2 s^2, searched up to r = 1e3 as for the pinhole), and
 * its Jacobian is positive. theta_max is the smaller of the two limits
 * (and of fov / 2).
 *
 * The inverse: m from the pixel, undistorted by Newton's method
 * (camera_radtan_undistort), then lifted back onto the sphere in closed
 * form (Mei and Rives's lifting of a normalised point onto the sphere):
 * with r^2 = mx^2 + my^2,
 *     eta = (xi + sqrt(1 + (1 - xi^2) r^2)) / (1 + r^2),
 *     Xs  = (eta mx, eta my, eta - xi),
 * the root of |Xs| = 1 on the ray through (m, 1) from (0, 0, -xi) with
 * eta = Xs.z + xi > 0 nearest the axis. It is defined for every r when
 * xi <= 1 and for r^2 <= 1 / (xi^2 - 1) when xi > 1 (that circle is the
 * image of the fold, 1 + xi Xs.z = 0). eta - xi is computed as
 * (sqrt(1 + (1 - xi^2) r^2) - xi r^2) / (1 + r^2), the same value
 * without subtracting xi from a number near it. */
#include <cJSON.h>

#include "camera/model.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

/* Beyond this undistorted radius (89.94 degrees off a pinhole's axis) the
 * distortion polynomial is not searched for its fold, as for the pinhole. */
#define MEI_RADIUS_LIMIT 1e3

static const char *const mei_aliases[] = {"omni_radtan", "omnidir", NULL};

/* Xs.z > -w is the field of steps 1-2: w = min(xi, 1 / xi). */
static double mei_w(double xi)
{
	return xi <= 1 ? xi : 1 / xi;
}

/* The determinant of the distortion's Jacobian at (x, y) (step 3). */
static double radtan_det(const struct camera *cam, double x, double y)
{
	double s = x * x + y * y;
	double l = 1 + s * (cam->k[0] + s * cam->k[1]), dl = cam->k[0] + 2 * s * cam->k[1];
	double p1 = cam->p1, p2 = cam->p2;
	double a = l + 2 * x * x * dl + 2 * p1 * y + 6 * p2 * x;
	double b = 2 * x * y * dl + 2 * p1 * x + 2 * p2 * y;
	double d = l + 2 * y * y * dl + 6 * p1 * y + 2 * p2 * x;
	return a * d - b * b;
}

/* Image radius for gamma = 1 of a ray at theta: the radial part of the
 * distortion at r(theta) = sin(theta) / (cos(theta) + xi). The tangential
 * terms only shift the circle by a small amount, so the derived focal
 * length and the camera file's image circle use this. */
static double mei_rho(const struct camera *cam, double theta)
{
	double r = sin(theta) / (cos(theta) + cam->xi), s = r * r;
	return r * (1 + s * (cam->k[0] + s * cam->k[1]));
}

static bool mei_project(const struct camera *cam, struct vec3 d, double *px, double *py)
{
	double big = fmax(fabs(d.x), fmax(fabs(d.y), fabs(d.z)));
	if (!(big > 0) || !isfinite(big))
		return false;
	d = v3_div(d, big);
	struct vec3 s = v3_div(d, v3_len(d)); /* step 1 */
	if (!(s.z > -cam->w_valid) || !(camera_theta_of(d) <= cam->theta_max))
		return false;
	double den = s.z + cam->xi; /* > 0: s.z > -w >= -xi */
	double x = s.x / den, y = s.y / den;
	if (cam->distorted) {
		if (!(hypot(x, y) <= cam->radius_max) || !(radtan_det(cam, x, y) > 0))
			return false;
		camera_radtan_distort(cam, x, y, &x, &y);
	}
	*px = cam->fx * x + cam->cx;
	*py = cam->fy * y + cam->cy;
	return isfinite(*px) && isfinite(*py);
}

static bool mei_unproject(const struct camera *cam, double px, double py, struct vec3 *dir)
{
	double x = (px - cam->cx) / cam->fx, y = (py - cam->cy) / cam->fy;
	if (!isfinite(x) || !isfinite(y))
		return false;
	if (cam->distorted && !camera_radtan_undistort(cam, x, y, &x, &y))
		return false;
	double xi = cam->xi, r2 = x * x + y * y;
	double q = 1 + (1 - xi * xi) * r2;
	if (!(q >= 0) || !isfinite(r2))
		return false; /* xi > 1: beyond the image of the fold */
	double sq = sqrt(q);
	double eta = (xi + sq) / (1 + r2);
	struct vec3 s = v3(eta * x, eta * y, (sq - xi * r2) / (1 + r2));
	if (!v3_finite(s))
		return false;
	*dir = s;
	/* the forward map's field, so that this is its inverse */
	return s.z > -cam->w_valid && camera_theta_of(s) <= cam->theta_max;
}

static bool mei_setup(struct camera *cam, const struct srt_camera_desc *d,
		      struct srt_error *err)
{
	/* each parameter's range is the table's, checked by the registry */
	cam->circle = d->circle;
	bool derive;
	if (!camera_read_intrinsics(cam, d, &derive, err))
		return false;

	double xi = d->xi;
	cam->xi = xi;
	cam->k[0] = d->k1;
	cam->k[1] = d->k2;
	cam->k[2] = cam->k[3] = 0;
	cam->p1 = d->p1;
	cam->p2 = d->p2;
	cam->distorted = d->k1 != 0 || d->k2 != 0 || d->p1 != 0 || d->p2 != 0;
	cam->w_valid = mei_w(xi);
	double lim = acos(-cam->w_valid);

	/* step 3 grows while d/dr [r (1 + k1 r^2 + k2 r^4)] = 1 + 3 k1 s +
	 * 5 k2 s^2 > 0, s = r^2 */
	cam->radius_max = INFINITY;
	if (cam->distorted) {
		const double c[5] = {1, 3 * d->k1, 5 * d->k2, 0, 0};
		double s = camera_first_nonpositive(c, MEI_RADIUS_LIMIT * MEI_RADIUS_LIMIT);
		cam->radius_max = isfinite(s) ? sqrt(s) : MEI_RADIUS_LIMIT;
		/* the angle whose r(theta) is radius_max: the lift of that radius
		 * (none when xi > 1 and it lies beyond the fold's circle) */
		double r2 = cam->radius_max * cam->radius_max, q = 1 + (1 - xi * xi) * r2;
		if (q > 0) {
			double z = (sqrt(q) - xi * r2) / (1 + r2);
			lim = fmin(lim, acos(fmax(-1.0, fmin(1.0, z))));
		}
	}
	if (!camera_read_fov(cam, d, derive, 2 * lim / DEG, true, "Mei model",
			     " for this xi and distortion", err))
		return false;
	return !derive || camera_derive_focal(cam, mei_rho(cam, cam->theta_max), "Mei model", err);
}

static void mei_export_json(const struct camera *cam, const struct srt_camera_desc *d,
			    cJSON *root, cJSON *sewerrt)
{
	(void)d;
	(void)sewerrt;
	camera_json_intrinsics(root, cam->fx, cam->fy, cam->cx, cam->cy);
	cJSON_AddStringToObject(root, "convention",
				"Mei and Rives 2007; OpenCV cv::omnidir (K, xi, D), Kalibr omni-radtan");
	cJSON_AddNumberToObject(root, "xi", cam->xi);
	cJSON_AddNumberToObject(root, "skew", 0);
	cJSON_AddStringToObject(root, "distortion_model", "radtan");
	const double dc[4] = {cam->k[0], cam->k[1], cam->p1, cam->p2};
	cJSON_AddItemToObject(root, "dist_coeffs", cJSON_CreateDoubleArray(dc, 4));
	cJSON_AddStringToObject(root, "dist_coeffs_order", "k1, k2, p1, p2 (OpenCV omnidir)");
	if (isfinite(cam->radius_max))
		cJSON_AddNumberToObject(root, "max_undistorted_radius", cam->radius_max);
	else
		cJSON_AddNullToObject(root, "max_undistorted_radius");
	cJSON_AddNumberToObject(root, "fov_deg", 2 * cam->theta_max / DEG);
	camera_json_circle(root, cam, cam->fx * mei_rho(cam, cam->theta_max));
	/* Kalibr's camchain entry: intrinsics [xi, fu, fv, pu, pv] with the
	 * principal point in OpenCV's pixel convention */
	cJSON *k = cJSON_AddObjectToObject(root, "kalibr");
	cJSON_AddStringToObject(k, "camera_model", "omni");
	const double in[5] = {cam->xi, cam->fx, cam->fy, cam->cx - 0.5, cam->cy - 0.5};
	cJSON_AddItemToObject(k, "intrinsics", cJSON_CreateDoubleArray(in, 5));
	cJSON_AddStringToObject(k, "distortion_model", "radtan");
	cJSON_AddItemToObject(k, "distortion_coeffs", cJSON_CreateDoubleArray(dc, 4));
	const int res[2] = {cam->width, cam->height};
	cJSON_AddItemToObject(k, "resolution", cJSON_CreateIntArray(res, 2));
	if (!cam->distorted) {
		/* without distortion this is the UCM in Usenko et al.'s alpha
		 * form: alpha = xi / (1 + xi), f = gamma / (1 + xi) */
		cJSON *u = cJSON_AddObjectToObject(root, "ucm");
		cJSON_AddNumberToObject(u, "alpha", cam->xi / (1 + cam->xi));
		cJSON_AddNumberToObject(u, "fx", cam->fx / (1 + cam->xi));
		cJSON_AddNumberToObject(u, "fy", cam->fy / (1 + cam->xi));
	}
}

/* In vision terms the model is itself: Mei's omni-radtan, xi, k1, k2, p1,
 * p2, with gamma1, gamma2 as fx, fy. */
static bool mei_calibration(const struct camera *cam, struct camera_calibration *out,
			    const char **why_not)
{
	(void)why_not;
	*out = calibration_of(cam, CALIB_OMNI_RADTAN);
	out->xi = cam->xi;
	out->k1 = cam->k[0];
	out->k2 = cam->k[1];
	out->p1 = cam->p1;
	out->p2 = cam->p2;
	out->radius_max = cam->radius_max;
	return true;
}

static const struct srt_camera_param mei_params[] = {
	CAMERA_PARAM_FOV("field of view across the image circle, degrees"),
	CAMERA_PARAM_CIRCLE,
	CAMERA_PARAMS_INTRINSICS,
	{.key = "xi", .type = SRT_PARAM_NUMBER, .offset = CAMERA_DESC_AT(xi), .min = 0,
	 .max = INFINITY, .def = 1,
	 .def_doc = "1: a parabolic mirror, whose field holds the default 180 degrees",
	 .doc = "the projection centre's distance behind the unit sphere's centre "
		"(0: pinhole, < 1: hyperbolic mirror, > 1: fisheye lenses)"},
	CAMERA_DISTORTION(k1, "radial, r^2 coefficient (OpenCV's)"),
	CAMERA_DISTORTION(k2, "radial, r^4 coefficient"),
	CAMERA_DISTORTION(p1, "tangential p1 (OpenCV's)"),
	CAMERA_DISTORTION(p2, "tangential p2 (OpenCV's)"),
};

const struct camera_model camera_model_mei = {
	.kind = SRT_CAMERA_MEI,
	.name = "mei",
	.aliases = mei_aliases,
	.title = "Mei model",
	.doc = "Mei and Rives's unified model with radial-tangential distortion "
	       "(Kalibr omni-radtan, OpenCV omnidir): xi, k1, k2, p1, p2",
	.params = mei_params,
	.nparams = (int)(sizeof mei_params / sizeof mei_params[0]),
	.exclusive = NULL,
	.nexclusive = 0,
	.setup = mei_setup,
	.unproject = mei_unproject,
	.project = mei_project,
	.export_json = mei_export_json,
	.calibration = mei_calibration,
};
