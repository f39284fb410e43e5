/* The extended unified camera model (Khomutenko, Garcia and Martinet, "An
 * Enhanced Unified Camera Model", RA-L 2016), in the notation of Usenko,
 * Demmel and Cremers 2018, camera frame x right, y down, z forward: the
 * unit sphere of the unified model becomes an ellipsoid of shape beta > 0
 * (beta = 1 is the UCM, ucm.c). A forward map valid for z > -w d and a
 * closed-form inverse on a disc of the normalised image (alpha > 1/2). */
#include <cJSON.h>

#include "camera/model.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

/* EUCM forward (UCM: beta = 1):
 *     d = sqrt(beta (x^2 + y^2) + z^2),
 *     px = fx x / (alpha d + (1 - alpha) z) + cx, py alike,
 * valid for z > -w d, w = alpha / (1 - alpha) for alpha <= 1/2, else
 * (1 - alpha) / alpha. */
bool camera_eucm_project(const struct camera *cam, struct vec3 d, double *px,
			 double *py)
{
	double dd = sqrt(cam->beta * (d.x * d.x + d.y * d.y) + d.z * d.z);
	if (!(d.z > -cam->w_valid * dd) || !(camera_theta_of(d) <= cam->theta_max))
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
	return d->z > -cam->w_valid * dd && camera_theta_of(*d) <= cam->theta_max;
}

bool camera_eucm_setup(struct camera *cam, const struct srt_camera_desc *d, double beta,
		       const char *model, const char *why, struct srt_error *err)
{
	cam->alpha = d->alpha;
	cam->beta = beta;
	cam->xi = 0;
	cam->circle = d->circle;
	/* z > -w d, d = sqrt(beta (x^2 + y^2) + z^2): on the unit sphere
	 * cos^2 theta < w^2 beta / (1 - w^2 + w^2 beta) where cos < 0 */
	double a = d->alpha, w1 = a <= 0.5 ? a / (1 - a) : (1 - a) / a;
	double w2 = w1 * w1;
	cam->w_valid = w1;
	double lim = acos(-sqrt(w2 * beta / (1 - w2 + w2 * beta)));
	bool derive;
	if (!camera_read_intrinsics(cam, d, &derive, err) ||
	    !camera_read_fov(cam, d, derive, 2 * lim / DEG, true, model, why, err))
		return false;
	double rho = camera_unit_radius(cam, camera_eucm_project, cam->theta_max);
	return !derive || camera_derive_focal(cam, rho, model, err);
}

static bool eucm_setup(struct camera *cam, const struct srt_camera_desc *d,
		       struct srt_error *err)
{
	return camera_eucm_setup(cam, d, d->beta > 0 ? d->beta : 1,
				 "extended unified camera model", " for these alpha and beta",
				 err);
}

void camera_unified_export(const struct camera *cam, const struct srt_camera_desc *d,
			   cJSON *root, cJSON *s)
{
	(void)d;
	(void)s;
	camera_json_intrinsics(root, cam->fx, cam->fy, cam->cx, cam->cy);
	cJSON_AddStringToObject(root, "convention", "Usenko, Demmel, Cremers 2018 (basalt)");
	cJSON_AddNumberToObject(root, "alpha", cam->alpha);
	if (cam->kind == SRT_CAMERA_EUCM)
		cJSON_AddNumberToObject(root, "beta", cam->beta);
	if (cam->kind == SRT_CAMERA_UCM && cam->alpha < 1) {
		/* Mei and Rives's (OpenCV ccalib omnidir) parameters:
		 * xi = alpha / (1 - alpha), gamma = f / (1 - alpha) */
		cJSON *m = cJSON_AddObjectToObject(root, "mei");
		double a = cam->alpha;
		cJSON_AddNumberToObject(m, "xi", a / (1 - a));
		cJSON_AddNumberToObject(m, "fx", cam->fx / (1 - a));
		cJSON_AddNumberToObject(m, "fy", cam->fy / (1 - a));
	}
	cJSON_AddNumberToObject(root, "fov_deg", 2 * cam->theta_max / DEG);
}

bool camera_unified_calibration(const struct camera *cam, struct camera_calibration *out,
				const char **why_not)
{
	(void)why_not;
	*out = calibration_of(cam, cam->kind == SRT_CAMERA_UCM ? CALIB_UCM : CALIB_EUCM);
	out->alpha = cam->alpha;
	if (cam->kind != SRT_CAMERA_UCM)
		out->beta = cam->beta;
	return true;
}

static const struct srt_camera_param eucm_params[] = {
	CAMERA_PARAM_FOV("field of view across the image circle, degrees"),
	CAMERA_PARAM_CIRCLE,
	CAMERA_PARAMS_INTRINSICS,
	CAMERA_PARAM_ALPHA,
	{.key = "beta", .type = SRT_PARAM_NUMBER, .offset = CAMERA_DESC_AT(beta), .min = 0,
	 .max = INFINITY, .def = 0, .def_doc = "0: 1, the UCM", .zero_default = true,
	 .doc = "the ellipsoid's shape"},
};

const struct camera_model camera_model_eucm = {
	.kind = SRT_CAMERA_EUCM,
	.name = "eucm",
	.title = "extended unified camera model",
	.doc = "Khomutenko et al. 2016: the unified model's sphere made an ellipsoid (alpha, beta)",
	.params = eucm_params,
	.nparams = sizeof eucm_params / sizeof eucm_params[0],
	.setup = eucm_setup,
	.unproject = camera_eucm_unproject,
	.project = camera_eucm_project,
	.export_json = camera_unified_export,
	.calibration = camera_unified_calibration,
};
