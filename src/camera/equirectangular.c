/* The equirectangular (plate carree) panorama, camera frame x right, y
 * down, z forward: longitude lambda = atan2(x, z) (0 straight ahead, +-pi
 * straight behind), latitude phi = atan2(-y, |(x, z)|),
 *     px = cx + lambda W / hfov,  py = cy - phi H / vfov,
 * so every direction around the camera has one pixel. */
#include <cJSON.h>

#include "camera/model.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

bool camera_equirect_unproject(const struct camera *cam, double px, double py,
			       struct vec3 *d)
{
	double lon = (px - cam->cx) / cam->fx, lat = (cam->cy - py) / cam->fy;
	if (!(fabs(lon) <= cam->hfov / 2) || !(fabs(lat) <= cam->vfov / 2))
		return false;
	*d = v3(cos(lat) * sin(lon), -sin(lat), cos(lat) * cos(lon));
	return true;
}

bool camera_equirect_project(const struct camera *cam, struct vec3 d, double *px,
			     double *py)
{
	double lon = atan2(d.x, d.z), lat = atan2(-d.y, hypot(d.x, d.z));
	if (!(fabs(lon) <= cam->hfov / 2) || !(fabs(lat) <= cam->vfov / 2))
		return false;
	*px = cam->cx + cam->fx * lon;
	*py = cam->cy - cam->fy * lat;
	return true;
}

/* The horizontal field (both panoramas): fov, default a full turn. */
void camera_panorama_setup(struct camera *cam, const struct srt_camera_desc *d)
{
	cam->hfov = (d->fov_deg > 0 ? d->fov_deg : 360) * DEG;
	cam->theta_max = PI;
	cam->fx = cam->width / cam->hfov; /* pixels per radian of longitude */
	cam->cx = cam->width / 2.0;
	cam->cy = cam->height / 2.0;
}

static bool equirect_setup(struct camera *cam, const struct srt_camera_desc *d,
			   struct srt_error *err)
{
	(void)err;
	camera_panorama_setup(cam, d);
	cam->vfov = (d->vfov_deg > 0 ? d->vfov_deg : 180) * DEG;
	cam->fy = cam->height / cam->vfov;
	return true;
}

void camera_panorama_export(const struct camera *cam, const struct srt_camera_desc *d,
			    cJSON *root, cJSON *s)
{
	(void)d;
	(void)s;
	cJSON_AddNumberToObject(root, "hfov_deg", cam->hfov / DEG);
	cJSON_AddNumberToObject(root, "vfov_deg", cam->vfov / DEG);
	cJSON_AddNumberToObject(root, "pixels_per_radian", cam->fx);
	if (cam->kind == SRT_CAMERA_CYLINDRICAL)
		cJSON_AddNumberToObject(root, "f_vertical", cam->f_vertical);
	const double ctr[2] = {cam->cx - 0.5, cam->cy - 0.5};
	cJSON_AddItemToObject(root, "center", cJSON_CreateDoubleArray(ctr, 2));
	cJSON_AddStringToObject(root, "projection",
				cam->kind == SRT_CAMERA_EQUIRECTANGULAR
					? "u = cx + f lon, v = cy - fy lat; lon = atan2(X, Z), lat = atan2(-Y, hypot(X, Z))"
					: "u = cx + f lon, v = cy + f_vertical Y / hypot(X, Z); lon = atan2(X, Z)");
}

/* In vision terms: the equirectangular family is the whole sphere on the
 * image (nerfstudio's EQUIRECTANGULAR); a part of it (fov < 360 or
 * vfov < 180) is no family's. */
static bool equirect_calibration(const struct camera *cam, struct camera_calibration *out,
				 const char **why_not)
{
	/* (fov and vfov have 360 and 180 for their largest values) */
	if (!(cam->hfov >= 2 * PI - 1e-12 && cam->vfov >= PI - 1e-12)) {
		*why_not = "covers part of the sphere (fov under 360 or vfov under 180), and the "
			   "vision formats' equirectangular image is the whole sphere";
		return false;
	}
	*out = calibration_of(cam, CALIB_EQUIRECTANGULAR);
	return true;
}

static const struct srt_camera_param equirect_params[] = {
	CAMERA_PARAM_HFOV,
	{.key = "vfov", .type = SRT_PARAM_NUMBER, .offset = CAMERA_DESC_AT(vfov_deg), .min = 0,
	 .max = 180, .def = 0, .def_doc = "0: 180, pole to pole", .zero_default = true,
	 .doc = "vertical field of view, degrees of latitude"},
};

static const char *const equirect_aliases[] = {"latlong", NULL};

const struct camera_model camera_model_equirectangular = {
	.kind = SRT_CAMERA_EQUIRECTANGULAR,
	.name = "equirectangular",
	.aliases = equirect_aliases,
	.title = "equirectangular panorama",
	.doc = "longitude x latitude panorama, 360 x 180 degrees by default",
	.params = equirect_params,
	.nparams = sizeof equirect_params / sizeof equirect_params[0],
	.setup = equirect_setup,
	.unproject = camera_equirect_unproject,
	.project = camera_equirect_project,
	.export_json = camera_panorama_export,
	.calibration = equirect_calibration,
};
