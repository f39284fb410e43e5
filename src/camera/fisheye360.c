/* The thesis's 360 degree fisheye (4.2.3): an orthographic fisheye per
 * hemisphere, the front one on the disc v <= 1/2 of the image circle, the
 * back one on the ring beyond, v = r / R with R the circle's radius. Every
 * direction has a pixel; all rays start at P_k. */
#include <cJSON.h>

#include "camera/model.h"

#define PI 3.14159265358979323846

/* The thesis's eq. 31 keeps the lateral part at length v, so it is not
 * monotonic and tops out at 135 degrees. We keep its intent — an
 * orthographic fisheye per hemisphere, front disc v <= 1/2, back ring —
 * by letting the lateral part be sin(theta): 2v on the disc (d_k =
 * sqrt(1 - 4v^2), as eq. 31) and 2(1 - v) on the ring (d_k negative).
 * theta is continuous and monotonic, 90 degrees at v = 1/2 and 180 at 1. */
double camera_fisheye360_theta(double v)
{
	if (v <= 0.5)
		return asin(fmin(1.0, 2.0 * v));
	return PI - asin(fmin(1.0, 2.0 * (1.0 - v)));
}

double camera_fisheye360_radius(double theta)
{
	return theta <= PI / 2 ? sin(theta) / 2 : 1 - sin(theta) / 2;
}

bool camera_fisheye360_unproject(const struct camera *cam, double px, double py,
				 struct vec3 *d)
{
	double mx, my, v = camera_normalised(cam, px, py, &mx, &my);
	if (!(v <= 1.0))
		return false;
	*d = camera_at_theta(camera_fisheye360_theta(v), mx, my, v);
	return true;
}

bool camera_fisheye360_project(const struct camera *cam, struct vec3 d, double *px,
			       double *py)
{
	double c, s, theta = camera_polar(d, &c, &s);
	if (!(theta <= PI))
		return false;
	double v = camera_fisheye360_radius(theta);
	*px = cam->cx + cam->fx * v * c;
	*py = cam->cy + cam->fy * v * s;
	return isfinite(*px) && isfinite(*py);
}

/* eq. 31 corrected: the lateral part of length sin(theta(v)). */
bool camera_fisheye360_thesis_dir(const struct camera *cam, double i, double j,
				  struct vec3 *dir)
{
	double x, y, v = camera_thesis_xy(cam, i, j, &x, &y);
	if (!(v <= 1.0))
		return false;
	double theta = camera_fisheye360_theta(v);
	struct vec3 d = v3_scale(cam->forward, cos(theta));
	if (v > 0.0) {
		double s = sin(theta) / v;
		d = v3_madd(d, cam->right, x * s);
		d = v3_madd(d, cam->up, y * s);
	}
	*dir = v3_norm(d);
	return true;
}

static bool fisheye360_setup(struct camera *cam, const struct srt_camera_desc *d,
			     struct srt_error *err)
{
	(void)err;
	/* thesis 4.2.3: v = r / R, R the image circle's radius */
	cam->circle = d->circle;
	cam->fx = cam->fy = camera_circle_radius(cam);
	cam->cx = cam->width / 2.0;
	cam->cy = cam->height / 2.0;
	cam->radius_max = 1;
	cam->thesis_fisheye = cam->circle == SRT_CIRCLE_INSCRIBED;
	return true;
}

static void fisheye360_export(const struct camera *cam, const struct srt_camera_desc *d,
			      cJSON *root, cJSON *s)
{
	(void)d;
	(void)s;
	camera_json_intrinsics(root, cam->fx, cam->fy, cam->cx, cam->cy);
	cJSON_AddStringToObject(root, "law",
				"theta = asin(2 v) for v <= 1/2, pi - asin(2 (1 - v)) beyond, "
				"v = r / radius_px");
	camera_json_circle(root, cam, cam->fx);
}

static const struct srt_camera_param fisheye360_params[] = {CAMERA_PARAM_CIRCLE};

static bool fisheye360_calibration(const struct camera *cam, struct camera_calibration *out,
				   const char **why_not)
{
	(void)cam;
	(void)out;
	*why_not = "puts two hemispheres on one image (a disc and a ring), which no vision "
		   "calibration model does";
	return false;
}

const struct camera_model camera_model_fisheye360 = {
	.kind = SRT_CAMERA_FISHEYE360,
	.name = "fisheye360",
	.title = "360 degree fisheye",
	.doc = "the thesis's two hemispheres: front disc and back ring (4.2.3, eq. 31 corrected)",
	.params = fisheye360_params,
	.nparams = 1,
	.setup = fisheye360_setup,
	.unproject = camera_fisheye360_unproject,
	.project = camera_fisheye360_project,
	.export_json = fisheye360_export,
	.calibration = fisheye360_calibration,
};
