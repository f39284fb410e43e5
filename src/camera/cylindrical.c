/* The cylindrical panorama: a pinhole bent round the vertical axis,
 * camera frame x right, y down, z forward. Longitude lambda = atan2(x, z),
 * height on the cylinder h = -y / |(x, z)| = tan(latitude),
 *     px = cx + lambda W / hfov,  py = cy - f_v h,
 * f_v = W / hfov (square pixels) unless vfov gives (H/2) = f_v tan(vfov/2).
 * Straight up and down have no pixel. */
#include "camera/model.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

bool camera_cylindrical_unproject(const struct camera *cam, double px, double py,
				  struct vec3 *d)
{
	double lon = (px - cam->cx) / cam->fx, h = (cam->cy - py) / cam->f_vertical;
	if (!(fabs(lon) <= cam->hfov / 2) || !isfinite(h))
		return false;
	*d = v3(sin(lon), -h, cos(lon));
	return true;
}

bool camera_cylindrical_project(const struct camera *cam, struct vec3 d, double *px,
				double *py)
{
	double rho = hypot(d.x, d.z), lon = atan2(d.x, d.z);
	if (!(rho > 0) || !(fabs(lon) <= cam->hfov / 2))
		return false; /* straight up or down has no height on the cylinder */
	*px = cam->cx + cam->fx * lon;
	*py = cam->cy + cam->f_vertical * d.y / rho;
	return isfinite(*py);
}

static bool cylindrical_setup(struct camera *cam, const struct srt_camera_desc *d,
			      struct srt_error *err)
{
	(void)err;
	camera_panorama_setup(cam, d);
	/* square pixels: f_v = W / hfov; else (H/2) = f_v tan(vfov/2) */
	cam->f_vertical = d->vfov_deg > 0 ? cam->height / 2.0 / tan(d->vfov_deg * DEG / 2)
					  : cam->fx;
	cam->vfov = 2 * atan(cam->height / 2.0 / cam->f_vertical);
	cam->fy = cam->f_vertical;
	return true;
}

static const struct srt_camera_param cylindrical_params[] = {
	CAMERA_PARAM_HFOV,
	{.key = "vfov", .type = SRT_PARAM_NUMBER, .offset = CAMERA_DESC_AT(vfov_deg), .min = 0,
	 .max = 180, .max_open = true, .def = 0, .def_doc = "0: square pixels", .zero_default = true,
	 .doc = "vertical field of view, degrees (height = f tan(latitude))"},
};

static bool cylindrical_calibration(const struct camera *cam, struct camera_calibration *out,
				    const char **why_not)
{
	(void)cam;
	(void)out;
	*why_not = "maps longitude linearly and height perspectively, which no vision "
		   "calibration model does";
	return false;
}

const struct camera_model camera_model_cylindrical = {
	.kind = SRT_CAMERA_CYLINDRICAL,
	.name = "cylindrical",
	.title = "cylindrical panorama",
	.doc = "longitude x perspective height panorama",
	.params = cylindrical_params,
	.nparams = sizeof cylindrical_params / sizeof cylindrical_params[0],
	.setup = cylindrical_setup,
	.unproject = camera_cylindrical_unproject,
	.project = camera_cylindrical_project,
	.export_json = camera_panorama_export,
	.calibration = cylindrical_calibration,
};
