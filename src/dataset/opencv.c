/* OpenCV's calibration file: one cv::FileStorage YAML file a camera,
 * calibration/opencv/<camera>.yaml, as cv::FileStorage writes a matrix
 * ("!!opencv-matrix" with rows, cols, dt and data; OpenCV's "XML/YAML/JSON
 * persistence" documentation), with the keys OpenCV's calibration samples
 * write (image_width, image_height, camera_matrix,
 * distortion_coefficients) and a "model" naming the projection that reads
 * them:
 *   pinhole  cv::projectPoints, distortion_coefficients (k1, k2, p1, p2, k3);
 *   fisheye  cv::fisheye::projectPoints, D = (k1, k2, k3, k4) (Kannala-Brandt);
 *   omnidir  cv::omnidir::projectPoints (ccalib), xi and D = (k1, k2, p1, p2)
 *            (Mei and Rives); the unified model converts into it.
 * cv::fisheye goes through the plane Z = 1 (theta = atan(r)), so it holds
 * a Kannala-Brandt camera whose image reaches at most 90 degrees off axis.
 * OpenCV's pixel centres are at integers: its cx is sewerrt's cx - 1/2.
 * The camera's place in the rig: R_camera_from_body and t_camera_from_body,
 * p_camera = R p_body + t. */

#include "core/error.h"
#include "dataset/export_format.h"

#define PI 3.14159265358979323846

bool export_opencv_accept(struct export_cam *c, const char **why)
{
	switch (c->calib.family) {
	case CALIB_PINHOLE_RADTAN:
	case CALIB_OMNI_RADTAN:
		return true;
	case CALIB_KB4:
		if (c->theta_image <= PI / 2)
			return true;
		*why = "sees rays more than 90 degrees off its axis, and cv::fisheye projects "
		       "through the plane Z = 1, which ends at 90; give fov at most 180";
		return false;
	case CALIB_UCM:
	case CALIB_EUCM:
		if (c->calib.family == CALIB_EUCM && c->calib.beta != 1)
			break;
		return export_ucm_as_omni(&c->calib, why);
	case CALIB_DOUBLE_SPHERE:
	case CALIB_FOV:
	case CALIB_EQUIRECTANGULAR:
		break;
	}
	*why = "is one that OpenCV has no projection for (it has the pinhole with "
	       "radial-tangential distortion, cv::fisheye's Kannala-Brandt and cv::omnidir's "
	       "Mei model, which the unified model converts into)";
	return false;
}

static void matrix(FILE *f, const char *key, int rows, int cols, const double *v)
{
	char b[EXPORT_NUM];
	fprintf(f, "%s: !!opencv-matrix\n   rows: %d\n   cols: %d\n   dt: d\n   data: [ ", key,
		rows, cols);
	for (int k = 0; k < rows * cols; k++)
		fprintf(f, "%s%s", k ? ", " : "", export_yaml_num(b, v[k]));
	fprintf(f, " ]\n");
}

static bool write_camera(FILE *f, const char *path, const struct export_job *job, size_t index,
			 struct srt_error *err)
{
	(void)path;
	(void)err;
	const struct export_cam *c = &job->cams[index];
	const struct camera_calibration *k = &c->calib;
	const char *model = k->family == CALIB_KB4 ? "fisheye"
			    : k->family == CALIB_OMNI_RADTAN ? "omnidir"
							       : "pinhole";
	fprintf(f, "%%YAML:1.0\n---\n");
	fprintf(f, "# sewerrt: camera %s (%s model) for OpenCV, read with cv::FileStorage.\n",
		c->name, c->model);
	fprintf(f, "# model: the projection that reads the coefficients: pinhole = "
		   "cv::projectPoints,\n#   distortion_coefficients (k1, k2, p1, p2, k3); "
		   "fisheye = cv::fisheye::projectPoints,\n#   D = (k1, k2, k3, k4); omnidir = "
		   "cv::omnidir::projectPoints, xi and D = (k1, k2, p1, p2).\n");
	fprintf(f, "# Pixels: OpenCV's, the centre of the top-left pixel at (0, 0).\n");
	fprintf(f, "# R_camera_from_body, t_camera_from_body: p_camera = R p_body + t, the "
		   "camera frame\n#   x right, y down, z forward, the body frame the rig's "
		   "(poses/%s.txt has the camera's\n#   trajectory).\n",
		c->name);
	fprintf(f, "camera_name: \"%s\"\nimage_width: %d\nimage_height: %d\nmodel: %s\n", c->name,
		k->width, k->height, model);
	const double km[9] = {k->fx, 0, k->cx - 0.5, 0, k->fy, k->cy - 0.5, 0, 0, 1};
	matrix(f, "camera_matrix", 3, 3, km);
	if (k->family == CALIB_KB4) {
		const double d[4] = {k->k1, k->k2, k->k3, k->k4};
		matrix(f, "distortion_coefficients", 1, 4, d);
	} else if (k->family == CALIB_OMNI_RADTAN) {
		const double d[4] = {k->k1, k->k2, k->p1, k->p2};
		matrix(f, "distortion_coefficients", 1, 4, d);
		char b[EXPORT_NUM];
		fprintf(f, "xi: %s\n", export_yaml_num(b, k->xi));
	} else {
		const double d[5] = {k->k1, k->k2, k->p1, k->p2, k->k3};
		matrix(f, "distortion_coefficients", 1, 5, d);
	}
	double r[3][3], t[3];
	export_camera_from_body(c, r, t);
	matrix(f, "R_camera_from_body", 3, 3, &r[0][0]);
	matrix(f, "t_camera_from_body", 3, 1, t);
	return true;
}

bool export_opencv_write(const struct export_job *job, struct srt_error *err)
{
	if (!export_make_folders(job->dir, "calibration/opencv", err))
		return false;
	char **paths = export_camera_paths(job, "calibration/opencv/", ".yaml", err);
	bool ok = paths && export_write_files(job, (const char *const *)paths, job->ncams,
					      write_camera, err);
	export_free_paths(paths, job->ncams);
	return ok;
}
