/* nerfstudio's transforms.json at the dataset's folder (nerfstudio's
 * documentation, "Data conventions" and "Using custom data"; its
 * nerfstudio_dataparser reads it):
 *   {"camera_model": ..., [the intrinsics], "frames": [{"file_path": ...,
 *    [the intrinsics], "transform_matrix": [4 x 4]}, ...]}
 * file_path relative to the dataset's folder; transform_matrix camera to
 * world, in nerfstudio's (OpenGL's) camera frame, x right, y up, z back:
 * the columns x, -y, -z of sewerrt's (OpenCV's) camera axes and the
 * centre of projection. The intrinsics — w, h, fl_x, fl_y, cx, cy, k1,
 * k2, k3, k4, p1, p2 — stand once at the top for one camera and in each
 * frame for a rig (nerfstudio takes either); camera_model is one for the
 * file, so a rig's cameras share their family. The families:
 *   OPENCV            radial-tangential on (X/Z, Y/Z): 1 + k1 r^2 + k2 r^4 + k3 r^6
 *                     + k4 r^8 (k4 = 0 here) with OpenCV's p1, p2 (nerfstudio's
 *                     camera_utils.radial_and_tangential_undistort);
 *   OPENCV_FISHEYE    Kannala-Brandt, theta_d = theta (1 + k1 theta^2 + ... + k4 theta^8),
 *                     the ray at theta from the axis for any theta up to 180 degrees
 *                     (p1 = p2 = 0);
 *   EQUIRECTANGULAR   the whole sphere: nerfstudio takes longitude pi (x - cx) / fl_x and
 *                     the angle from up pi (1/2 + (y - cy) / fl_y), so fl_x = w / 2,
 *                     fl_y = h, cx = w / 2, cy = h / 2 (no distortion).
 * nerfstudio's image coordinates are COLMAP's and sewerrt's (its rays
 * leave pixel centres x + 1/2): cx is sewerrt's cx. */
#include "core/error.h"
#include "dataset/export_format.h"

bool export_nerfstudio_accept(struct export_cam *c, const char **why)
{
	switch (c->calib.family) {
	case CALIB_PINHOLE_RADTAN:
	case CALIB_KB4:
	case CALIB_EQUIRECTANGULAR:
		return true;
	case CALIB_DOUBLE_SPHERE:
	case CALIB_UCM:
	case CALIB_EUCM:
	case CALIB_FOV:
	case CALIB_OMNI_RADTAN:
		break;
	}
	*why = "is one that nerfstudio has no camera_model for (it has OPENCV, OPENCV_FISHEYE "
	       "and EQUIRECTANGULAR among its models)";
	return false;
}

bool export_nerfstudio_rig(const struct export_cam *cams, size_t n, size_t *culprit,
			   const char **why)
{
	for (size_t c = 1; c < n; c++)
		if (cams[c].calib.family != cams[0].calib.family) {
			*culprit = c;
			*why = "transforms.json has one camera_model for all its frames, and this "
			       "camera's (of OPENCV, OPENCV_FISHEYE, EQUIRECTANGULAR) is not the "
			       "first camera's";
			return false;
		}
	return true;
}

static const char *model_name(enum calibration_family family)
{
	return family == CALIB_KB4                ? "OPENCV_FISHEYE"
	       : family == CALIB_EQUIRECTANGULAR ? "EQUIRECTANGULAR"
						  : "OPENCV";
}

/* The intrinsics as members at indent, each line ending in ",". */
static void intrinsics(FILE *f, const char *in, const struct camera_calibration *k)
{
	char b[EXPORT_NUM];
	double v[10] = {k->fx, k->fy, k->cx, k->cy, 0, 0, 0, 0, 0, 0};
	if (k->family == CALIB_EQUIRECTANGULAR) {
		/* the whole sphere on w x h: nerfstudio's scale, pi radians
		 * a fl */
		v[0] = k->width / 2.0;
		v[1] = k->height;
		v[2] = k->width / 2.0;
		v[3] = k->height / 2.0;
	} else if (k->family == CALIB_KB4) {
		v[4] = k->k1, v[5] = k->k2, v[6] = k->k3, v[7] = k->k4;
	} else {
		v[4] = k->k1, v[5] = k->k2, v[6] = k->k3, v[8] = k->p1, v[9] = k->p2;
	}
	static const char *const keys[10] = {"fl_x", "fl_y", "cx", "cy", "k1",
					     "k2",   "k3",   "k4", "p1", "p2"};
	fprintf(f, "%s\"w\": %d,\n%s\"h\": %d,\n", in, k->width, in, k->height);
	for (int i = 0; i < 10; i++)
		fprintf(f, "%s\"%s\": %s,\n", in, keys[i], export_yaml_num(b, v[i]));
}

static bool write_transforms(FILE *f, const char *path, const struct export_job *job,
			     size_t index, struct srt_error *err)
{
	(void)path;
	(void)index;
	(void)err;
	bool rig = job->ncams > 1;
	fprintf(f, "{\n    \"camera_model\": \"%s\",\n", model_name(job->cams[0].calib.family));
	if (!rig)
		intrinsics(f, "    ", &job->cams[0].calib);
	fprintf(f, "    \"frames\": [");
	const char *sep = "\n";
	for (size_t k = 0; k < job->nframes; k++)
		for (size_t c = 0; c < job->ncams; c++) {
			/* file_path is checked to need no escaping */
			fprintf(f, "%s        {\n            \"file_path\": \"%s\",\n", sep,
				job->frames[k].images[c]);
			sep = ",\n";
			if (rig)
				intrinsics(f, "            ", &job->cams[c].calib);
			struct srt_pose p = export_world_from_camera(job, k, c);
			double r[3][3];
			srt_pose_rotation(p, r);
			const double t[3] = {p.t.x, p.t.y, p.t.z};
			fprintf(f, "            \"transform_matrix\": [\n");
			for (int i = 0; i < 3; i++) {
				char b[4][EXPORT_NUM];
				/* OpenGL's camera axes: x, -y, -z of OpenCV's */
				fprintf(f, "                [%s, %s, %s, %s],\n",
					export_yaml_num(b[0], r[i][0]), export_yaml_num(b[1], -r[i][1]),
					export_yaml_num(b[2], -r[i][2]), export_yaml_num(b[3], t[i]));
			}
			fprintf(f, "                [0.0, 0.0, 0.0, 1.0]\n            ]\n        }");
		}
	fprintf(f, "\n    ]\n}\n");
	return true;
}

bool export_nerfstudio_write(const struct export_job *job, struct srt_error *err)
{
	for (size_t k = 0; k < job->nframes; k++)
		for (size_t c = 0; c < job->ncams; c++) {
			const char *name = job->frames[k].images ? job->frames[k].images[c] : NULL;
			if (!name || !name[0])
				return error_fail(err, SRT_ERR_INVALID,
						  "nerfstudio export: frame %zu has no image for "
						  "camera %s",
						  k, job->cams[c].name);
			for (const char *s = name; *s; s++)
				if (*s == '"' || *s == '\\' || (unsigned char)*s < 0x20)
					return error_fail(err, SRT_ERR_INVALID,
							  "nerfstudio export: frame %zu, camera %s: "
							  "the image name \"%s\" holds a quote, "
							  "backslash or control character",
							  k, job->cams[c].name, name);
		}
	static const char *const path = "transforms.json";
	return export_write_files(job, &path, 1, write_transforms, err);
}
