/* The FOV ("field of view") model of Devernay and Faugeras, "Straight
 * lines have to be straight", Machine Vision and Applications 13(1),
 * 2001, section 2.3 (eq. 13-14), in the form Kalibr (`pinhole-fov`) and
 * basalt (`fov`) calibrate: intrinsics fx, fy, cx, cy and one parameter w
 * (radians), the field of view of the ideal fisheye the lens approximates.
 *
 * The paper distorts the radius r_u = |(X/Z, Y/Z)| of a point on the plane
 * Z = 1 into
 *     r_d = atan(2 r_u tan(w/2)) / w,                               (13)
 * with the exact inverse
 *     r_u = tan(r_d w) / (2 tan(w/2)),                              (14)
 * and the image point is (px, py) = (cx, cy) + (fx, fy) r_d (X, Y) / |(X, Y)|.
 * As r_u -> inf (theta -> 90 degrees) r_d -> pi / (2 w).
 *
 * Beyond 90 degrees. Writing r_u = tan(theta) for a direction at theta
 * from the axis, (13) is psi = r_d w = atan2(2 tan(w/2) sin(theta),
 * cos(theta)), which basalt uses for every direction: psi is the polar
 * angle of the point (cos theta, 2 tan(w/2) sin theta) of an ellipse, so
 * it grows strictly from 0 (theta = 0) through pi/2 (theta = pi/2) to pi
 * (theta = pi), with dpsi/dtheta = t2 / (cos^2 theta + t2^2 sin^2 theta),
 * t2 = 2 tan(w/2). (14) is limited to psi < pi/2, because it returns a
 * point on the plane Z = 1; returning the ray instead,
 *     d = (sin(psi) (mx, my) / r_d, t2 cos(psi)),  psi = w r_d,
 * inverts the atan2 form exactly for every psi in [0, pi) (the direction
 * has tan(theta) = sin(psi) / (t2 cos(psi)) in psi's quadrant). So the
 * model is invertible on the open disc r_d < pi / w, the image of every
 * direction but straight back (theta = pi, whose image would be the
 * whole circle r_d = pi / w): the valid field is theta <= theta_max <
 * 180 degrees. (Kalibr projects onto Z = 1 first and stops at 90.)
 *
 * Small radii. Neither map divides two small numbers: the forward map is
 * psi = atan2(t2 rho, Z) (rho = |(X, Y)|), accurate to an ulp for any
 * rho, times the azimuth's unit vector (X, Y) / rho; the inverse is
 * written d = (sinc(psi) (mx, my), (t2 / w) cos(psi)) (d above divided by
 * w), with sinc(psi) = sin(psi) / psi from its series below psi = 1e-4,
 * and t2 / w = 2 tan(w/2) / w, which tends to 1 as w -> 0 without
 * cancellation. w -> 0 is the pinhole (r_d = r_u), whose field ends at 90
 * degrees: w = 0 itself is out of range (use the pinhole camera), and
 * every w in (0, pi) is evaluated by the same formulas without loss.
 * w -> pi makes tan(w/2) infinite (every direction off the axis at
 * r_d = 1/2): w < pi. */
#include <cJSON.h>

#include "camera/model.h"
#include "camera/pinhole_fov.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define TITLE "FOV model"

/* cam->extra slots. */
enum {
	FOV_W = 0,  /* w, radians */
	FOV_T2 = 1, /* 2 tan(w/2) */
	FOV_Q = 2   /* 2 tan(w/2) / w: 1 in the pinhole limit */
};

double camera_fov_distort(double w, double ru)
{
	return atan(2 * tan(w / 2) * ru) / w;
}

double camera_fov_undistort(double w, double rd)
{
	if (!(rd >= 0 && rd * w < PI / 2))
		return NAN;
	return tan(rd * w) / (2 * tan(w / 2));
}

double camera_fov_psi(double t2, double theta)
{
	return atan2(t2 * sin(theta), cos(theta));
}

/* sin(psi) / psi: the series 1 - psi^2/6 + psi^4/120 where its next term,
 * psi^6 / 5040 < 1e-27, is far below an ulp. */
static double sinc(double psi)
{
	if (fabs(psi) < 1e-4) {
		double p2 = psi * psi;
		return 1 - p2 / 6 * (1 - p2 / 20);
	}
	return sin(psi) / psi;
}

/* image point -> direction: psi = w r_d in [0, pi), d = (sinc(psi) m,
 * (t2 / w) cos(psi)). */
static bool fov_unproject(const struct camera *cam, double px, double py, struct vec3 *d)
{
	double mx = (px - cam->cx) / cam->fx, my = (py - cam->cy) / cam->fy;
	double rd = hypot(mx, my);
	if (!(rd <= cam->radius_max))
		return false; /* outside the image circle, or not finite */
	double psi = cam->extra[FOV_W] * rd;
	if (!(psi < PI))
		return false;
	double s = sinc(psi);
	*d = v3(s * mx, s * my, cam->extra[FOV_Q] * cos(psi));
	/* rounding may carry a point on the rim just past theta_max: no ray
	 * there, so that every ray projects back */
	return atan2(hypot(d->x, d->y), d->z) <= cam->theta_max;
}

/* direction -> image point: psi = atan2(t2 rho, Z), r_d = psi / w along
 * the azimuth (X, Y) / rho. */
static bool fov_project(const struct camera *cam, struct vec3 d, double *px, double *py)
{
	double big = v3_maxabs(d);
	if (!(big > 0) || !isfinite(big))
		return false;
	d = v3_div(d, big); /* t2 rho stays finite for any w < pi */
	double rho = hypot(d.x, d.y);
	if (!(atan2(rho, d.z) <= cam->theta_max))
		return false;
	double rd = atan2(cam->extra[FOV_T2] * rho, d.z) / cam->extra[FOV_W];
	double c = rho > 0 ? d.x / rho : 1, s = rho > 0 ? d.y / rho : 0;
	*px = cam->cx + cam->fx * rd * c;
	*py = cam->cy + cam->fy * rd * s;
	return isfinite(*px) && isfinite(*py);
}

static bool fov_setup(struct camera *cam, const struct srt_camera_desc *d,
		      struct srt_error *err)
{
	/* the table's range again: set-up is also called on its own */
	double w = d->params[0];
	if (!(w > 0 && w < PI))
		return camera_fail(err, "w",
				   "must be in (0, pi) radians, got %g%s", w,
				   w == 0 ? " (0 is the pinhole limit r_d = r_u: use the pinhole "
					    "camera with intrinsics)"
					  : "");
	if (d->circle != SRT_CIRCLE_INSCRIBED && d->circle != SRT_CIRCLE_FILL_WIDTH &&
	    d->circle != SRT_CIRCLE_DIAGONAL)
		return camera_fail(err, "circle", "unknown image circle %d", (int)d->circle);
	cam->circle = d->circle;
	bool derive;
	if (!camera_read_intrinsics(cam, d, &derive, err) ||
	    !camera_read_fov(cam, d, derive, 360, true, TITLE,
			     ", where each direction has one image point", err))
		return false;
	if (!derive && d->fov_deg == 0)
		cam->theta_max = nextafter(PI, 0); /* the whole open field */
	double t2 = 2 * tan(w / 2);
	cam->extra[FOV_W] = w;
	cam->extra[FOV_T2] = t2;
	cam->extra[FOV_Q] = t2 / w;
	cam->radius_max = camera_fov_psi(t2, cam->theta_max) / w;
	return !derive || camera_derive_focal(cam, cam->radius_max, TITLE, err);
}

/* Kalibr's camchain (camera_model pinhole, distortion_model fov,
 * distortion_coeffs [w]) and basalt's calibration (camera_type fov,
 * intrinsics fx, fy, cx, cy, w), both with pixel centres at integers as
 * OpenCV's. */
static void fov_export_json(const struct camera *cam, const struct srt_camera_desc *d,
			    cJSON *root, cJSON *sewerrt)
{
	(void)d;
	(void)sewerrt;
	double w = cam->extra[FOV_W];
	double cx = cam->cx - 0.5, cy = cam->cy - 0.5;
	camera_json_intrinsics(root, cam->fx, cam->fy, cam->cx, cam->cy);
	cJSON_AddStringToObject(root, "distortion_model", "fov");
	cJSON_AddItemToObject(root, "dist_coeffs", cJSON_CreateDoubleArray(&w, 1));
	cJSON_AddStringToObject(root, "dist_coeffs_order",
				"w (radians; Devernay and Faugeras 2001)");
	cJSON_AddStringToObject(root, "projection",
				"r_d = atan2(2 tan(w/2) |(X, Y)|, Z) / w, "
				"(u, v) = (cx, cy) + (fx, fy) r_d (X, Y) / |(X, Y)|");
	cJSON_AddNumberToObject(root, "fov_deg", 2 * cam->theta_max / DEG);
	camera_json_circle(root, cam, cam->fx * cam->radius_max);
	cJSON *k = cJSON_AddObjectToObject(root, "kalibr");
	cJSON_AddStringToObject(k, "camera_model", "pinhole");
	cJSON_AddStringToObject(k, "distortion_model", "fov");
	const double kin[4] = {cam->fx, cam->fy, cx, cy};
	cJSON_AddItemToObject(k, "intrinsics", cJSON_CreateDoubleArray(kin, 4));
	cJSON_AddItemToObject(k, "distortion_coeffs", cJSON_CreateDoubleArray(&w, 1));
	cJSON_AddStringToObject(k, "note", "Kalibr projects through Z = 1: directions up to 90 degrees");
	cJSON *b = cJSON_AddObjectToObject(root, "basalt");
	cJSON_AddStringToObject(b, "camera_type", "fov");
	cJSON *bi = cJSON_AddObjectToObject(b, "intrinsics");
	cJSON_AddNumberToObject(bi, "fx", cam->fx);
	cJSON_AddNumberToObject(bi, "fy", cam->fy);
	cJSON_AddNumberToObject(bi, "cx", cx);
	cJSON_AddNumberToObject(bi, "cy", cy);
	cJSON_AddNumberToObject(bi, "w", w);
}

/* In vision terms the model is itself: FOV, w. */
static bool fov_calibration(const struct camera *cam, struct camera_calibration *out,
			    const char **why_not)
{
	(void)why_not;
	*out = calibration_of(cam, CALIB_FOV);
	out->w = cam->extra[FOV_W];
	return true;
}

static const char *const fov_aliases[] = {"devernay_faugeras", "pinhole-fov", NULL};
/* The keys fov, circle and intrinsics mean what they mean for the other
 * vision models (model.h); w is this model's own. */
static const struct srt_camera_param fov_params[] = {
	CAMERA_PARAM_FOV("field of view across the image circle, degrees (less than 360)"),
	CAMERA_PARAM_CIRCLE,
	CAMERA_PARAMS_INTRINSICS,
	{.key = "w", .group = "distortion", .type = SRT_PARAM_NUMBER,
	 .offset = CAMERA_DESC_AT(params[0]), .min = 0, .max = PI, .min_open = true,
	 .max_open = true, .def = 0.9,
	 .def_doc = "0.9: a wide-angle lens (basalt's EuRoC calibration has 0.926)",
	 .doc = "field of view of the ideal fisheye, radians: r_d = atan(2 r_u tan(w/2)) / w"},
};

const struct camera_model camera_model_pinhole_fov = {
	.kind = SRT_CAMERA_PINHOLE_FOV,
	.name = "pinhole_fov",
	.aliases = fov_aliases,
	.title = TITLE,
	.doc = "Devernay-Faugeras FOV model (Kalibr pinhole-fov, basalt fov): "
	       "r_d = atan(2 r_u tan(w/2)) / w",
	.params = fov_params,
	.nparams = (int)(sizeof fov_params / sizeof fov_params[0]),
	.setup = fov_setup,
	.unproject = fov_unproject,
	.project = fov_project,
	.export_json = fov_export_json,
	.calibration = fov_calibration,
};
