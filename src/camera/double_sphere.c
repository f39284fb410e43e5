/* The Double Sphere model of Usenko, Demmel and Cremers ("The Double
 * Sphere Camera Model", 3DV 2018, section 3.D), camera frame x right, y
 * down, z forward: a direction goes onto a unit sphere, then onto a second
 * unit sphere xi further along the axis, then through a pinhole shifted by
 * alpha / (1 - alpha). A forward map valid for z > -w2 |d| (eq. 43-45)
 * and a closed-form inverse (eq. 46-50). */
#include <cJSON.h>

#include "camera/model.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

/* Double Sphere forward, eq. 40-42:
 *     d1 = |(x, y, z)|, d2 = |(x, y, xi d1 + z)|,
 *     px = fx x / (alpha d2 + (1 - alpha)(xi d1 + z)) + cx, py alike,
 * valid for z > -w2 d1 (eq. 43-45). */
bool camera_ds_project(const struct camera *cam, struct vec3 d, double *px, double *py)
{
	double d1 = v3_len(d);
	if (!(d.z > -cam->w_valid * d1) || !(camera_theta_of(d) <= cam->theta_max))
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
	return d->z > -cam->w_valid * v3_len(*d) && camera_theta_of(*d) <= cam->theta_max;
}

static bool ds_setup(struct camera *cam, const struct srt_camera_desc *d,
		     struct srt_error *err)
{
	cam->alpha = d->alpha;
	cam->xi = d->xi;
	cam->circle = d->circle;
	/* eq. 45: z > -w2 d1, w2 = (w1 + xi) / sqrt(2 w1 xi + xi^2 + 1) */
	double a = d->alpha, w1 = a <= 0.5 ? a / (1 - a) : (1 - a) / a;
	double w2 = (w1 + d->xi) / sqrt(2 * w1 * d->xi + d->xi * d->xi + 1);
	cam->w_valid = w2;
	double lim = acos(fmax(-1.0, fmin(1.0, -w2)));
	bool derive;
	if (!camera_read_intrinsics(cam, d, &derive, err) ||
	    !camera_read_fov(cam, d, derive, 2 * lim / DEG, true, "Double Sphere model",
			     " for these xi and alpha", err))
		return false;
	double rho = camera_unit_radius(cam, camera_ds_project, cam->theta_max);
	return !derive || camera_derive_focal(cam, rho, "Double Sphere model", err);
}

static void ds_export(const struct camera *cam, const struct srt_camera_desc *d, cJSON *root,
		      cJSON *s)
{
	(void)d;
	(void)s;
	camera_json_intrinsics(root, cam->fx, cam->fy, cam->cx, cam->cy);
	cJSON_AddStringToObject(root, "convention", "Usenko, Demmel, Cremers 2018 (basalt)");
	cJSON_AddNumberToObject(root, "xi", cam->xi);
	cJSON_AddNumberToObject(root, "alpha", cam->alpha);
	cJSON_AddNumberToObject(root, "fov_deg", 2 * cam->theta_max / DEG);
}

/* In vision terms the model is itself: Double Sphere, xi and alpha. */
static bool ds_calibration(const struct camera *cam, struct camera_calibration *out,
			   const char **why_not)
{
	(void)why_not;
	*out = calibration_of(cam, CALIB_DOUBLE_SPHERE);
	out->xi = cam->xi;
	out->alpha = cam->alpha;
	return true;
}

static const struct srt_camera_param ds_params[] = {
	CAMERA_PARAM_FOV("field of view across the image circle, degrees"),
	CAMERA_PARAM_CIRCLE,
	CAMERA_PARAMS_INTRINSICS,
	{.key = "xi", .type = SRT_PARAM_NUMBER, .offset = CAMERA_DESC_AT(xi), .min = -1,
	 .min_open = true, .max = 1, .def = 0, .doc = "distance between the two spheres' centres"},
	CAMERA_PARAM_ALPHA,
};

static const char *const ds_aliases[] = {"ds", NULL};

const struct camera_model camera_model_double_sphere = {
	.kind = SRT_CAMERA_DOUBLE_SPHERE,
	.name = "double_sphere",
	.aliases = ds_aliases,
	.title = "Double Sphere model",
	.doc = "Usenko, Demmel and Cremers 2018: two unit spheres xi apart, then an alpha pinhole",
	.params = ds_params,
	.nparams = sizeof ds_params / sizeof ds_params[0],
	.setup = ds_setup,
	.unproject = camera_ds_unproject,
	.project = camera_ds_project,
	.export_json = ds_export,
	.calibration = ds_calibration,
};
