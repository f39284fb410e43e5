/* COLMAP's text model (COLMAP's documentation, "Output Format"):
 * colmap/sparse/0/cameras.txt, images.txt and points3D.txt, the image
 * NAMEs relative to the dataset's folder (COLMAP's --image_path is that
 * folder).
 *
 * cameras.txt: "CAMERA_ID MODEL WIDTH HEIGHT PARAMS[]", one camera of the
 * rig a line, its model as COLMAP's camera models define them (its
 * src/base/camera_models.h), all through the plane Z = 1, (u, v) =
 * (X/Z, Y/Z):
 *   PINHOLE        fx fy cx cy                          (no distortion)
 *   OPENCV         fx fy cx cy k1 k2 p1 p2              (radial-tangential, k3 = 0)
 *   FULL_OPENCV    fx fy cx cy k1 k2 p1 p2 k3 k4 k5 k6  (rational; k4 = k5 = k6 = 0)
 *   OPENCV_FISHEYE fx fy cx cy k1 k2 k3 k4              (Kannala-Brandt, theta = atan(r))
 *   FOV            fx fy cx cy omega                    (Devernay-Faugeras)
 * so the fisheye and the FOV model hold a camera whose image reaches at
 * most 90 degrees off axis. COLMAP's image coordinates are sewerrt's: the
 * top-left corner of the image is (0, 0), the centre of the top-left
 * pixel (0.5, 0.5), so cx is sewerrt's cx.
 *
 * images.txt: "IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME", one image a
 * camera a frame, the pose camera_from_world (p_camera = R(q) p_world +
 * t), then a line of 2D points, empty here; points3D.txt holds no point.
 *
 * The numbers are written as COLMAP writes them (17 significant digits,
 * C++'s default float format, which is C's %.17g), and each quaternion as
 * COLMAP normalises it on reading (q / |q|, the squares summed as Eigen's
 * vectorised norm sums them), so that `colmap model_converter` reads the
 * model and writes each line back byte for byte (tests/export_colmap.py;
 * COLMAP 3.8 writes the lines in its hash maps' order, not by id). */
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "dataset/export_format.h"

#define PI 3.14159265358979323846

bool export_colmap_accept(struct export_cam *c, const char **why)
{
	switch (c->calib.family) {
	case CALIB_PINHOLE_RADTAN:
		return true;
	case CALIB_KB4:
	case CALIB_FOV:
		/* COLMAP's FOVCameraModel (camera_models.h, 3.8) replaces the
		 * formula by its Taylor series for omega^2 < 1e-4, written
		 * 1 - omega^2/12 + omega^2 r^2/3; the series of atan(2 r
		 * tan(omega/2)) / (r omega) is 1 + omega^2/12 - omega^2 r^2/3,
		 * so below omega = 0.01 COLMAP would not project as sewerrt */
		if (c->calib.family == CALIB_FOV && c->calib.w * c->calib.w < 1e-4) {
			*why = "has w below 0.01, where COLMAP's FOV model takes a Taylor series "
			       "whose omega^2 terms have the opposite sign of the model's; give w "
			       "at least 0.01";
			return false;
		}
		if (c->theta_image <= PI / 2)
			return true;
		*why = c->calib.family == CALIB_KB4
			       ? "sees rays more than 90 degrees off its axis, and COLMAP's "
				 "OPENCV_FISHEYE projects through the plane Z = 1, which ends at 90; "
				 "give fov at most 180"
			       : "sees rays more than 90 degrees off its axis, and COLMAP's FOV "
				 "model projects through the plane Z = 1, which ends at 90; give fov "
				 "at most 180";
		return false;
	case CALIB_DOUBLE_SPHERE:
	case CALIB_UCM:
	case CALIB_EUCM:
	case CALIB_OMNI_RADTAN:
	case CALIB_EQUIRECTANGULAR:
		break;
	}
	*why = "is one that COLMAP has no camera model for (it has PINHOLE, OPENCV, FULL_OPENCV, "
	       "OPENCV_FISHEYE and FOV among its models)";
	return false;
}

/* COLMAP's model name and parameters of c; the count. */
static int colmap_model(const struct camera_calibration *k, const char **name, double p[12])
{
	p[0] = k->fx;
	p[1] = k->fy;
	p[2] = k->cx;
	p[3] = k->cy;
	switch (k->family) {
	case CALIB_KB4:
		*name = "OPENCV_FISHEYE";
		p[4] = k->k1, p[5] = k->k2, p[6] = k->k3, p[7] = k->k4;
		return 8;
	case CALIB_FOV:
		*name = "FOV";
		p[4] = k->w;
		return 5;
	default:
		break;
	}
	if (k->k1 == 0 && k->k2 == 0 && k->k3 == 0 && k->p1 == 0 && k->p2 == 0) {
		*name = "PINHOLE";
		return 4;
	}
	p[4] = k->k1, p[5] = k->k2, p[6] = k->p1, p[7] = k->p2;
	if (k->k3 == 0) {
		*name = "OPENCV";
		return 8;
	}
	*name = "FULL_OPENCV";
	p[8] = k->k3, p[9] = p[10] = p[11] = 0;
	return 12;
}

/* q (w, x, y, z) divided by its norm as COLMAP's NormalizeQuaternion
 * divides it: Eigen sums the squares of a 4-vector in two SSE2 lanes,
 * (w^2 + y^2) + (x^2 + z^2). Repeated until it no longer changes, so that
 * COLMAP's own normalisation of the written value changes nothing. */
static void colmap_normalise(double q[4])
{
	for (int it = 0; it < 8; it++) {
		double n = sqrt((q[0] * q[0] + q[2] * q[2]) + (q[1] * q[1] + q[3] * q[3]));
		double next[4] = {q[0] / n, q[1] / n, q[2] / n, q[3] / n};
		bool same = !memcmp(next, q, sizeof next);
		memcpy(q, next, sizeof next);
		if (same)
			return;
	}
}

/* -0 as 0 (%.17g would write "-0"). */
static double plus_zero(double v)
{
	return v == 0 ? 0 : v;
}

static bool write_cameras(FILE *f, const struct export_job *job)
{
	fprintf(f, "# Camera list with one line of data per camera:\n"
		   "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n"
		   "# Number of cameras: %zu\n",
		job->ncams);
	for (size_t c = 0; c < job->ncams; c++) {
		const struct camera_calibration *k = &job->cams[c].calib;
		const char *name;
		double p[12];
		int n = colmap_model(k, &name, p);
		fprintf(f, "%zu %s %d %d", c + 1, name, k->width, k->height);
		for (int i = 0; i < n; i++)
			fprintf(f, " %.17g", plus_zero(p[i]));
		fputc('\n', f);
	}
	return true;
}

static bool write_images(FILE *f, const struct export_job *job)
{
	fprintf(f, "# Image list with two lines of data per image:\n"
		   "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
		   "#   POINTS2D[] as (X, Y, POINT3D_ID)\n"
		   "# Number of images: %zu, mean observations per image: 0\n",
		job->nframes * job->ncams);
	for (size_t k = 0; k < job->nframes; k++)
		for (size_t c = 0; c < job->ncams; c++) {
			struct srt_pose p = srt_pose_inverse(export_world_from_camera(job, k, c));
			double q[4] = {p.q[3], p.q[0], p.q[1], p.q[2]};
			colmap_normalise(q);
			fprintf(f, "%zu %.17g %.17g %.17g %.17g %.17g %.17g %.17g %zu %s\n\n",
				k * job->ncams + c + 1, plus_zero(q[0]), plus_zero(q[1]),
				plus_zero(q[2]), plus_zero(q[3]), plus_zero(p.t.x), plus_zero(p.t.y),
				plus_zero(p.t.z), c + 1, job->frames[k].images[c]);
		}
	return true;
}

static bool write_file(FILE *f, const char *path, const struct export_job *job, size_t index,
		       struct srt_error *err)
{
	(void)path;
	(void)err;
	if (index == 0)
		return write_cameras(f, job);
	if (index == 1)
		return write_images(f, job);
	fprintf(f, "# 3D point list with one line of data per point:\n"
		   "#   POINT3D_ID, X, Y, Z, R, G, B, ERROR, TRACK[] as (IMAGE_ID, POINT2D_IDX)\n"
		   "# Number of points: 0, mean track length: 0\n");
	return true;
}

bool export_colmap_write(const struct export_job *job, struct srt_error *err)
{
	/* every image named, by a name COLMAP reads back (COLMAP 3.8 reads
	 * NAME up to the first space: "my image.png" comes back as "my") */
	for (size_t k = 0; k < job->nframes; k++)
		for (size_t c = 0; c < job->ncams; c++) {
			const char *name = job->frames[k].images ? job->frames[k].images[c] : NULL;
			if (!name || !name[0])
				return error_fail(err, SRT_ERR_INVALID,
						  "colmap export: frame %zu has no image for camera %s",
						  k, job->cams[c].name);
			if (strpbrk(name, " \t\r\n"))
				return error_fail(err, SRT_ERR_INVALID,
						  "colmap export: frame %zu, camera %s: the image name "
						  "\"%s\" holds white space, which COLMAP's images.txt "
						  "cannot",
						  k, job->cams[c].name, name);
		}
	if (!export_make_folders(job->dir, "colmap/sparse/0", err))
		return false;
	static const char *const paths[3] = {"colmap/sparse/0/cameras.txt",
					     "colmap/sparse/0/images.txt",
					     "colmap/sparse/0/points3D.txt"};
	return export_write_files(job, paths, 3, write_file, err);
}
