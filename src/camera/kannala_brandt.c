/* Kannala and Brandt's polynomial model ("A generic camera model and
 * calibration method for conventional, wide-angle, and fish-eye lenses",
 * PAMI 2006; OpenCV's cv::fisheye): a direction at theta from the axis
 * lands at radius theta_d = theta (1 + k1 theta^2 + k2 theta^4 + k3 theta^6
 * + k4 theta^8) from (cx, cy), in units of fx, fy. The inverse solves
 * theta_d(theta) = r by Newton's method inside a bracket, on the field
 * where theta_d grows. */
#include <cJSON.h>

#include "camera/model.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

double camera_kb_theta_d(const double k[4], double t)
{
	double t2 = t * t;
	return t * (1 + t2 * (k[0] + t2 * (k[1] + t2 * (k[2] + t2 * k[3]))));
}

double camera_kb_theta_d_deriv(const double k[4], double t)
{
	double t2 = t * t;
	return 1 + t2 * (3 * k[0] + t2 * (5 * k[1] + t2 * (7 * k[2] + t2 * 9 * k[3])));
}

bool camera_kb_unproject(const struct camera *cam, double px, double py, struct vec3 *d)
{
	double mx, my, td = camera_normalised(cam, px, py, &mx, &my);
	if (!(td <= cam->radius_max))
		return false;
	/* theta_d(theta) = td on [0, theta_max], where theta_d grows: Newton's
	 * method inside a shrinking bracket */
	double lo = 0, hi = cam->theta_max, t = fmin(td, hi);
	for (int it = 0; it < 100; it++) {
		double g = camera_kb_theta_d(cam->k, t) - td;
		double dg = camera_kb_theta_d_deriv(cam->k, t);
		if (g > 0)
			hi = t;
		else
			lo = t;
		double next = dg > 0 ? t - g / dg : 0.5 * (lo + hi);
		if (!(next >= lo && next <= hi))
			next = 0.5 * (lo + hi);
		if (fabs(next - t) <= 1e-17 * (1 + t)) {
			t = next;
			break;
		}
		t = next;
	}
	*d = camera_at_theta(t, mx, my, td);
	return true;
}

bool camera_kb_project(const struct camera *cam, struct vec3 d, double *px, double *py)
{
	double c, s, theta = camera_polar(d, &c, &s);
	if (!(theta <= cam->theta_max))
		return false;
	double td = camera_kb_theta_d(cam->k, theta);
	*px = cam->cx + cam->fx * td * c;
	*py = cam->cy + cam->fy * td * s;
	return isfinite(*px) && isfinite(*py);
}

static bool kb_setup(struct camera *cam, const struct srt_camera_desc *d,
		     struct srt_error *err)
{
	cam->k[0] = d->k1;
	cam->k[1] = d->k2;
	cam->k[2] = d->k3;
	cam->k[3] = d->k4;
	cam->circle = d->circle;
	bool derive;
	if (!camera_read_intrinsics(cam, d, &derive, err))
		return false;
	/* monotone: theta_d'(theta) = 1 + 3 k1 t^2 + 5 k2 t^4 + 7 k3 t^6 +
	 * 9 k4 t^8 > 0 with t^2 = s, up to theta = pi */
	const double c[5] = {1, 3 * d->k1, 5 * d->k2, 7 * d->k3, 9 * d->k4};
	double s = camera_first_nonpositive(c, PI * PI);
	double lim = isfinite(s) ? sqrt(s) : PI;
	if (!camera_read_fov(cam, d, derive, 2 * lim / DEG, isfinite(s), "Kannala-Brandt model",
			     ", where theta_d(theta) is monotone", err))
		return false;
	cam->radius_max = camera_kb_theta_d(cam->k, cam->theta_max);
	return !derive || camera_derive_focal(cam, cam->radius_max, "Kannala-Brandt model", err);
}

static void kb_export(const struct camera *cam, const struct srt_camera_desc *d, cJSON *root,
		      cJSON *s)
{
	(void)d;
	(void)s;
	camera_json_intrinsics(root, cam->fx, cam->fy, cam->cx, cam->cy);
	cJSON_AddStringToObject(root, "distortion_model", "opencv_fisheye");
	cJSON_AddItemToObject(root, "dist_coeffs", cJSON_CreateDoubleArray(cam->k, 4));
	cJSON_AddStringToObject(root, "dist_coeffs_order", "k1, k2, k3, k4 (OpenCV fisheye)");
	cJSON_AddNumberToObject(root, "fov_deg", 2 * cam->theta_max / DEG);
	camera_json_circle(root, cam, cam->fx * cam->radius_max);
}

/* In vision terms the model is itself: KB4, k1..k4. */
static bool kb_calibration(const struct camera *cam, struct camera_calibration *out,
			   const char **why_not)
{
	(void)why_not;
	*out = calibration_of(cam, CALIB_KB4);
	out->k1 = cam->k[0];
	out->k2 = cam->k[1];
	out->k3 = cam->k[2];
	out->k4 = cam->k[3];
	return true;
}

static const struct srt_camera_param kb_params[] = {
	CAMERA_PARAM_FOV("field of view across the image circle, degrees"),
	CAMERA_PARAM_CIRCLE,
	CAMERA_PARAMS_INTRINSICS,
	CAMERA_DISTORTION(k1, "theta^3 coefficient"),
	CAMERA_DISTORTION(k2, "theta^5 coefficient"),
	CAMERA_DISTORTION(k3, "theta^7 coefficient"),
	CAMERA_DISTORTION(k4, "theta^9 coefficient"),
};

static const char *const kb_aliases[] = {"kb4", NULL};

const struct camera_model camera_model_kannala_brandt = {
	.kind = SRT_CAMERA_KANNALA_BRANDT,
	.name = "kannala_brandt",
	.aliases = kb_aliases,
	.title = "Kannala-Brandt model",
	.doc = "OpenCV's fisheye model: theta_d = theta (1 + k1 theta^2 + ... + k4 theta^8)",
	.params = kb_params,
	.nparams = sizeof kb_params / sizeof kb_params[0],
	.setup = kb_setup,
	.unproject = camera_kb_unproject,
	.project = camera_kb_project,
	.export_json = kb_export,
	.calibration = kb_calibration,
};
