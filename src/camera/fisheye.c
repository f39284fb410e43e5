/* The fisheye cameras: the four classical projection laws (the thesis's
 * orthographic one among them, 4.2.3, eq. 30), the thesis's 360 degree
 * double hemisphere (eq. 31, corrected) and Kannala and Brandt's
 * polynomial model ("A generic camera model and calibration method for
 * conventional, wide-angle, and fish-eye lenses", PAMI 2006; OpenCV's
 * cv::fisheye). All rays start at P_k.
 *
 * In the camera frame (x right, y down, z forward) a direction d at angle
 * theta = atan2(|(dx, dy)|, dz) from the axis, azimuth phi = atan2(dy, dx),
 * lands at radius r(theta) from (cx, cy):
 *     px = cx + fx r(theta) cos(phi), py = cy + fy r(theta) sin(phi).
 * atan2 keeps directions behind the camera (theta > 90 degrees) exact. */
#include <cJSON.h>
#include <stdio.h>

#include "camera/model.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

const char *const camera_law_names[4] = {
	[SRT_FISHEYE_ORTHOGRAPHIC] = "orthographic",
	[SRT_FISHEYE_EQUIDISTANT] = "equidistant",
	[SRT_FISHEYE_EQUISOLID] = "equisolid",
	[SRT_FISHEYE_STEREOGRAPHIC] = "stereographic",
};


double camera_fisheye_law(enum srt_fisheye_law law, double theta)
{
	switch (law) {
	case SRT_FISHEYE_ORTHOGRAPHIC: return sin(theta);           /* r = f sin(theta) */
	case SRT_FISHEYE_EQUIDISTANT: return theta;                 /* r = f theta */
	case SRT_FISHEYE_EQUISOLID: return 2 * sin(theta / 2);      /* r = 2 f sin(theta/2) */
	case SRT_FISHEYE_STEREOGRAPHIC: return 2 * tan(theta / 2);  /* r = 2 f tan(theta/2) */
	}
	return NAN;
}

double camera_fisheye_law_inverse(enum srt_fisheye_law law, double r)
{
	switch (law) {
	case SRT_FISHEYE_ORTHOGRAPHIC: return asin(fmin(1.0, r));
	case SRT_FISHEYE_EQUIDISTANT: return r;
	case SRT_FISHEYE_EQUISOLID: return 2 * asin(fmin(1.0, r / 2));
	case SRT_FISHEYE_STEREOGRAPHIC: return 2 * atan(r / 2);
	}
	return NAN;
}

double camera_fisheye_law_limit(enum srt_fisheye_law law)
{
	return law == SRT_FISHEYE_ORTHOGRAPHIC ? PI / 2 : PI;
}

bool camera_fisheye_unproject(const struct camera *cam, double px, double py,
			      struct vec3 *d)
{
	double mx, my, r = camera_normalised(cam, px, py, &mx, &my);
	if (!(r <= cam->radius_max))
		return false; /* outside the image circle */
	if (cam->law == SRT_FISHEYE_ORTHOGRAPHIC) {
		/* eq. 30: d = (x, y, d_k), d_k = sqrt(1 - v^2), already unit */
		*d = v3(mx, my, sqrt(fmax(0.0, 1.0 - r * r)));
		return true;
	}
	*d = camera_at_theta(camera_fisheye_law_inverse(cam->law, r), mx, my, r);
	return true;
}

bool camera_fisheye_project(const struct camera *cam, struct vec3 d, double *px,
			    double *py)
{
	double c, s, theta = camera_polar(d, &c, &s);
	if (!(theta <= cam->theta_max))
		return false;
	double r = camera_fisheye_law(cam->law, theta);
	*px = cam->cx + cam->fx * r * c;
	*py = cam->cy + cam->fy * r * s;
	return isfinite(*px) && isfinite(*py);
}


/* eq. 30: X = O(i, j) + d_k s_k with d_k = sqrt(1 - v^2). */
bool camera_fisheye180_thesis_dir(const struct camera *cam, double i, double j,
				  struct vec3 *dir)
{
	double x, y, v = camera_thesis_xy(cam, i, j, &x, &y);
	if (!(v <= 1.0))
		return false;
	struct vec3 d = v3_scale(cam->forward, sqrt(fmax(0.0, 1.0 - v * v)));
	d = v3_madd(d, cam->right, x);
	d = v3_madd(d, cam->up, y);
	*dir = v3_norm(d);
	return true;
}

static bool fisheye_setup(struct camera *cam, const struct srt_camera_desc *d,
			  struct srt_error *err)
{
	cam->law = d->law;
	cam->circle = d->circle;
	bool derive;
	if (!camera_read_intrinsics(cam, d, &derive, err))
		return false;
	char model[48];
	snprintf(model, sizeof model, "%s fisheye", camera_law_names[d->law]);
	double limit = 2 * camera_fisheye_law_limit(d->law) / DEG;
	bool open = d->law == SRT_FISHEYE_STEREOGRAPHIC;
	if (!camera_read_fov(cam, d, derive, limit, open, model,
			     d->law == SRT_FISHEYE_ORTHOGRAPHIC
				     ? "; equidistant, equisolid and stereographic reach further"
				     : "",
			     err))
		return false;
	if (open && !derive && d->fov_deg == 0)
		cam->theta_max = nextafter(cam->theta_max, 0); /* r finite */
	cam->radius_max = camera_fisheye_law(cam->law, cam->theta_max);
	cam->thesis_fisheye = derive && d->law == SRT_FISHEYE_ORTHOGRAPHIC &&
			      cam->theta_max == PI / 2 && d->circle == SRT_CIRCLE_INSCRIBED &&
			      d->cx == 0 && d->cy == 0;
	return !derive || camera_derive_focal(cam, cam->radius_max, model, err);
}

static void fisheye_export(const struct camera *cam, const struct srt_camera_desc *d,
			   cJSON *root, cJSON *s)
{
	(void)d;
	(void)s;
	camera_json_intrinsics(root, cam->fx, cam->fy, cam->cx, cam->cy);
	cJSON_AddStringToObject(root, "law", camera_law_names[cam->law]);
	cJSON_AddNumberToObject(root, "fov_deg", 2 * cam->theta_max / DEG);
	camera_json_circle(root, cam, cam->fx * cam->radius_max);
	if (cam->law == SRT_FISHEYE_EQUIDISTANT) {
		/* OpenCV's fisheye model with k = 0 is this law */
		cJSON_AddStringToObject(root, "distortion_model", "opencv_fisheye");
		const double dc[4] = {0, 0, 0, 0};
		cJSON_AddItemToObject(root, "dist_coeffs", cJSON_CreateDoubleArray(dc, 4));
	}
}

/* The laws in vision terms. Equidistant r = f theta is Kannala and
 * Brandt's theta_d with k1..k4 = 0. A unit direction at theta has in the
 * unified model (UCM, alpha form) the radius
 *     r = f sin(theta) / (alpha + (1 - alpha) cos(theta)),
 * which at alpha = 1/2 is 2 f sin(theta) / (1 + cos(theta)) = 2 f tan(theta/2),
 * the stereographic law, and at alpha = 1 is f sin(theta), the orthographic
 * one; its azimuth is the law's, (px - cx, py - cy) = (fx, fy) r (cos phi,
 * sin phi), so fx, fy and (cx, cy) carry over unchanged. The UCM's field
 * z > -w |d| (w = 1 at alpha = 1/2: all but straight back; 0 at alpha = 1:
 * the front hemisphere) holds each law's. Equisolid's 2 f sin(theta/2) is
 * no family's. */
static bool fisheye_calibration(const struct camera *cam, struct camera_calibration *out,
				const char **why_not)
{
	switch (cam->law) {
	case SRT_FISHEYE_EQUIDISTANT:
		*out = calibration_of(cam, CALIB_KB4);
		return true;
	case SRT_FISHEYE_STEREOGRAPHIC:
		*out = calibration_of(cam, CALIB_UCM);
		out->alpha = 0.5;
		return true;
	case SRT_FISHEYE_ORTHOGRAPHIC:
		*out = calibration_of(cam, CALIB_UCM);
		out->alpha = 1;
		return true;
	case SRT_FISHEYE_EQUISOLID:
		break;
	}
	*why_not = "follows the equisolid law r = 2 f sin(theta/2), which no calibration model "
		   "states exactly (Kannala-Brandt's polynomial only approximates it)";
	return false;
}

static const struct srt_camera_param fisheye_params[] = {
	{.key = "law", .type = SRT_PARAM_CHOICE, .offset = CAMERA_DESC_AT(law),
	 .choices = camera_law_names, .nchoices = 4, .def = SRT_FISHEYE_ORTHOGRAPHIC,
	 .doc = "projection law r(theta): orthographic (up to 180 degrees), equidistant, "
		"equisolid (360), stereographic (under 360)"},
	CAMERA_PARAM_FOV("field of view across the image circle, degrees"),
	CAMERA_PARAM_CIRCLE,
	CAMERA_PARAMS_INTRINSICS,
};

static const char *const fisheye_aliases[] = {"fisheye180", NULL};

const struct camera_model camera_model_fisheye = {
	.kind = SRT_CAMERA_FISHEYE,
	.name = "fisheye",
	.aliases = fisheye_aliases,
	.title = "fisheye",
	.doc = "a classical fisheye law over its field (the thesis's orthographic 180, eq. 30)",
	.params = fisheye_params,
	.nparams = sizeof fisheye_params / sizeof fisheye_params[0],
	.setup = fisheye_setup,
	.unproject = camera_fisheye_unproject,
	.project = camera_fisheye_project,
	.export_json = fisheye_export,
	.calibration = fisheye_calibration,
};
