/* The unified camera model (Geyer and Daniilidis 2000; Mei and Rives
 * 2007) in its alpha form (Usenko, Demmel and Cremers 2018, section
 * 3.A): the direction onto the unit sphere, then a pinhole shifted by
 * xi = alpha / (1 - alpha) along the axis. It is the EUCM with beta = 1,
 * so it shares eucm.c's maps. */
#include "camera/model.h"

static bool ucm_setup(struct camera *cam, const struct srt_camera_desc *d,
		      struct srt_error *err)
{
	return camera_eucm_setup(cam, d, 1, "unified camera model", " for this alpha", err);
}

static const struct srt_camera_param ucm_params[] = {
	CAMERA_PARAM_FOV("field of view across the image circle, degrees"),
	CAMERA_PARAM_CIRCLE,
	CAMERA_PARAMS_INTRINSICS,
	CAMERA_PARAM_ALPHA,
};

const struct camera_model camera_model_ucm = {
	.kind = SRT_CAMERA_UCM,
	.name = "ucm",
	.title = "unified camera model",
	.doc = "Geyer and Daniilidis 2000, Mei and Rives 2007: the unit sphere, then an alpha pinhole",
	.params = ucm_params,
	.nparams = sizeof ucm_params / sizeof ucm_params[0],
	.setup = ucm_setup,
	.unproject = camera_eucm_unproject,
	.project = camera_eucm_project,
	.export_json = camera_unified_export,
	.calibration = camera_unified_calibration,
};
