/* basalt's calibration (calibration/basalt/calibration.json): the JSON
 * that basalt's cereal serialisation of basalt::Calibration reads
 * (basalt's serialization/headers_serialization.h and the calibration
 * samples in its data folder):
 *   {"value0": {"T_imu_cam": [{"px", "py", "pz", "qx", "qy", "qz", "qw"}, ...],
 *               "intrinsics": [{"camera_type": ..., "intrinsics": {...}}, ...],
 *               "resolution": [[w, h], ...],
 *               "calib_accel_bias": [9], "calib_gyro_bias": [12], "imu_update_rate",
 *               "accel_noise_std": [3], "gyro_noise_std": [3], "accel_bias_std": [3],
 *               "gyro_bias_std": [3], "cam_time_offset_ns", "vignette": []}}
 * in that order. T_imu_cam is body_from_camera (p_imu = T p_cam; the rig's
 * body frame stands for the IMU's). The camera types and their intrinsics
 * (basalt-headers' camera models):
 *   pinhole          fx fy cx cy                       (no distortion)
 *   pinhole-radtan8  fx fy cx cy k1 k2 p1 p2 k3 k4 k5 k6 rpmax: OpenCV's rational
 *                    radial-tangential model (k4 = k5 = k6 = 0 here), valid for
 *                    |(X/Z, Y/Z)| <= rpmax (0: everywhere), sewerrt's radius_max
 *   kb4              fx fy cx cy k1 k2 k3 k4           (theta = atan2(r, z))
 *   ds               fx fy cx cy xi alpha
 *   ucm              fx fy cx cy alpha                 (Mei without distortion converts)
 *   eucm             fx fy cx cy alpha beta
 *   fov              fx fy cx cy w                     (r_d = atan2(2 r tan(w/2), z) / w)
 * basalt's pixel centres are at integers, as OpenCV's: cx = sewerrt's
 * cx - 1/2. No IMU is simulated: the biases are 0, and the noise densities
 * and rate are those of basalt's EuRoC sample (an ADIS16448 at 200 Hz),
 * there so that the file loads. */
#include "core/error.h"
#include "dataset/export_format.h"

bool export_basalt_accept(struct export_cam *c, const char **why)
{
	switch (c->calib.family) {
	case CALIB_PINHOLE_RADTAN:
	case CALIB_KB4:
	case CALIB_DOUBLE_SPHERE:
	case CALIB_UCM:
	case CALIB_EUCM:
	case CALIB_FOV:
		return true;
	case CALIB_OMNI_RADTAN:
		return export_omni_as_ucm(&c->calib, why);
	case CALIB_EQUIRECTANGULAR:
		break;
	}
	*why = "is one that basalt has no camera model for (it has pinhole, pinhole-radtan8, "
	       "kb4, ds, ucm, eucm and fov)";
	return false;
}

static void member(FILE *f, const char *indent, const char *key, double v, bool last)
{
	char b[EXPORT_NUM];
	fprintf(f, "%s\"%s\": %s%s\n", indent, key, export_yaml_num(b, v), last ? "" : ",");
}

static void array(FILE *f, const char *key, double v, int n, bool last)
{
	char b[EXPORT_NUM];
	fprintf(f, "        \"%s\": [", key);
	for (int k = 0; k < n; k++)
		fprintf(f, "%s%s", k ? ", " : "", export_yaml_num(b, v));
	fprintf(f, "]%s\n", last ? "" : ",");
}

static void intrinsics(FILE *f, const struct camera_calibration *k)
{
	static const char *const in = "                    ";
	const char *type = "pinhole";
	bool radtan8 = k->family == CALIB_PINHOLE_RADTAN &&
		       (k->k1 != 0 || k->k2 != 0 || k->k3 != 0 || k->p1 != 0 || k->p2 != 0);
	switch (k->family) {
	case CALIB_PINHOLE_RADTAN:
		if (radtan8)
			type = "pinhole-radtan8";
		break;
	case CALIB_KB4: type = "kb4"; break;
	case CALIB_DOUBLE_SPHERE: type = "ds"; break;
	case CALIB_UCM: type = "ucm"; break;
	case CALIB_EUCM: type = "eucm"; break;
	case CALIB_FOV: type = "fov"; break;
	case CALIB_OMNI_RADTAN:
	case CALIB_EQUIRECTANGULAR: break; /* refused (or converted) */
	}
	fprintf(f, "            {\n                \"camera_type\": \"%s\",\n"
		   "                \"intrinsics\": {\n",
		type);
	bool more = k->family != CALIB_PINHOLE_RADTAN || radtan8;
	member(f, in, "fx", k->fx, false);
	member(f, in, "fy", k->fy, false);
	member(f, in, "cx", k->cx - 0.5, false);
	member(f, in, "cy", k->cy - 0.5, !more);
	switch (k->family) {
	case CALIB_PINHOLE_RADTAN:
		if (!more)
			break;
		member(f, in, "k1", k->k1, false);
		member(f, in, "k2", k->k2, false);
		member(f, in, "p1", k->p1, false);
		member(f, in, "p2", k->p2, false);
		member(f, in, "k3", k->k3, false);
		member(f, in, "k4", 0, false);
		member(f, in, "k5", 0, false);
		member(f, in, "k6", 0, false);
		member(f, in, "rpmax", isfinite(k->radius_max) ? k->radius_max : 0, true);
		break;
	case CALIB_KB4:
		member(f, in, "k1", k->k1, false);
		member(f, in, "k2", k->k2, false);
		member(f, in, "k3", k->k3, false);
		member(f, in, "k4", k->k4, true);
		break;
	case CALIB_DOUBLE_SPHERE:
		member(f, in, "xi", k->xi, false);
		member(f, in, "alpha", k->alpha, true);
		break;
	case CALIB_UCM:
		member(f, in, "alpha", k->alpha, true);
		break;
	case CALIB_EUCM:
		member(f, in, "alpha", k->alpha, false);
		member(f, in, "beta", k->beta, true);
		break;
	case CALIB_FOV:
		member(f, in, "w", k->w, true);
		break;
	case CALIB_OMNI_RADTAN:
	case CALIB_EQUIRECTANGULAR: break;
	}
	fprintf(f, "                }\n            }");
}

static bool write_calibration(FILE *f, const char *path, const struct export_job *job,
			      size_t index, struct srt_error *err)
{
	(void)path;
	(void)index;
	(void)err;
	static const char *const in = "                ";
	fprintf(f, "{\n    \"value0\": {\n        \"T_imu_cam\": [\n");
	for (size_t c = 0; c < job->ncams; c++) {
		struct srt_pose p = job->cams[c].body_from_camera;
		fprintf(f, "            {\n");
		member(f, in, "px", p.t.x, false);
		member(f, in, "py", p.t.y, false);
		member(f, in, "pz", p.t.z, false);
		member(f, in, "qx", p.q[0], false);
		member(f, in, "qy", p.q[1], false);
		member(f, in, "qz", p.q[2], false);
		member(f, in, "qw", p.q[3], true);
		fprintf(f, "            }%s\n", c + 1 < job->ncams ? "," : "");
	}
	fprintf(f, "        ],\n        \"intrinsics\": [\n");
	for (size_t c = 0; c < job->ncams; c++) {
		intrinsics(f, &job->cams[c].calib);
		fprintf(f, "%s\n", c + 1 < job->ncams ? "," : "");
	}
	fprintf(f, "        ],\n        \"resolution\": [\n");
	for (size_t c = 0; c < job->ncams; c++)
		fprintf(f, "            [%d, %d]%s\n", job->cams[c].calib.width,
			job->cams[c].calib.height, c + 1 < job->ncams ? "," : "");
	fprintf(f, "        ],\n");
	array(f, "calib_accel_bias", 0, 9, false);
	array(f, "calib_gyro_bias", 0, 12, false);
	member(f, "        ", "imu_update_rate", 200, false);
	array(f, "accel_noise_std", 0.016, 3, false);
	array(f, "gyro_noise_std", 0.000282, 3, false);
	array(f, "accel_bias_std", 0.001, 3, false);
	array(f, "gyro_bias_std", 0.0001, 3, false);
	fprintf(f, "        \"cam_time_offset_ns\": 0,\n        \"vignette\": []\n    }\n}\n");
	return true;
}

bool export_basalt_write(const struct export_job *job, struct srt_error *err)
{
	if (!export_make_folders(job->dir, "calibration/basalt", err))
		return false;
	static const char *const path = "calibration/basalt/calibration.json";
	return export_write_files(job, &path, 1, write_calibration, err);
}
