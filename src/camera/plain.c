/* The plain camera, thesis 4.2.1: a parallel projection. Every ray starts
 * on the projection rectangle (real_width x real_height about P_k) at
 * O(i, j) = P_k + i (real_width / 2) right + j (real_height / 2) up and runs
 * along the view direction (eq. 26); camera_generate builds it, for the
 * model has no centre of projection to unproject from. */
#include <cJSON.h>

#include "camera/model.h"

void camera_set_rectangle(struct camera *cam, const struct srt_camera_desc *d)
{
	double rh = d->real_height > 0 ? d->real_height
				       : d->real_width * cam->height / cam->width;
	cam->half_width = d->real_width / 2;
	cam->half_height = rh / 2;
}

static bool plain_setup(struct camera *cam, const struct srt_camera_desc *d,
			struct srt_error *err)
{
	(void)err;
	camera_set_rectangle(cam, d);
	cam->theta_max = 0;
	cam->full_frame = true;
	return true;
}

static void plain_export(const struct camera *cam, const struct srt_camera_desc *d,
			 cJSON *root, cJSON *s)
{
	(void)d;
	/* orthographic: u = fx X_cam + cx, fx in pixels per scene unit */
	camera_json_intrinsics(root, cam->width / (2 * cam->half_width),
			       cam->height / (2 * cam->half_height), cam->width / 2.0,
			       cam->height / 2.0);
	cJSON_AddStringToObject(root, "projection",
				"orthographic: u = fx X_cam + cx, v = fy Y_cam + cy, Z_cam >= 0");
	cJSON_AddNumberToObject(s, "real_width", 2 * cam->half_width);
	cJSON_AddNumberToObject(s, "real_height", 2 * cam->half_height);
}

static const struct srt_camera_param plain_params[] = {CAMERA_PARAMS_RECTANGLE};

static bool plain_calibration(const struct camera *cam, struct camera_calibration *out,
			      const char **why_not)
{
	(void)cam;
	(void)out;
	*why_not = "is a parallel projection, with no centre of projection for a vision "
		   "calibration model to start from";
	return false;
}

const struct camera_model camera_model_plain = {
	.kind = SRT_CAMERA_PLAIN,
	.name = "plain",
	.title = "plain camera",
	.doc = "parallel projection through the projection rectangle (thesis 4.2.1)",
	.params = plain_params,
	.nparams = sizeof plain_params / sizeof plain_params[0],
	.setup = plain_setup,
	.export_json = plain_export,
	.calibration = plain_calibration,
};
