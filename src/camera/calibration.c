/* The calibration families' names and the start every model's
 * calibration hook fills in (camera/calibration.h). */
#include "camera/calibration.h"

#include "camera/state.h"

const char *calibration_family_name(enum calibration_family family)
{
	static const char *const names[CALIB_FAMILY_COUNT] = {
		[CALIB_PINHOLE_RADTAN] = "pinhole-radtan",
		[CALIB_KB4] = "kb4",
		[CALIB_DOUBLE_SPHERE] = "double-sphere",
		[CALIB_UCM] = "ucm",
		[CALIB_EUCM] = "eucm",
		[CALIB_FOV] = "fov",
		[CALIB_OMNI_RADTAN] = "omni-radtan",
		[CALIB_EQUIRECTANGULAR] = "equirectangular",
	};
	if ((int)family < 0 || (int)family >= CALIB_FAMILY_COUNT)
		return NULL;
	return names[family];
}

struct camera_calibration calibration_of(const struct camera *cam,
					 enum calibration_family family)
{
	return (struct camera_calibration){
		.family = family,
		.width = cam->width,
		.height = cam->height,
		.fx = cam->fx,
		.fy = cam->fy,
		.cx = cam->cx,
		.cy = cam->cy,
		.theta_max = cam->theta_max,
		.radius_max = INFINITY,
	};
}
