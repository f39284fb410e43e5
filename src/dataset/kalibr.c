/* Kalibr's camera chain (calibration/kalibr/camchain.yaml), as Kalibr's
 * wiki ("Yaml formats", "Supported models") gives it: cam0, cam1, ...
 * each with
 *   camera_model      pinhole | omni | ds | eucm
 *   intrinsics        pinhole [fu, fv, pu, pv]; omni [xi, fu, fv, pu, pv];
 *                     ds [xi, alpha, fu, fv, pu, pv]; eucm [alpha, beta, fu, fv, pu, pv]
 *   distortion_model  radtan | equidistant | fov | none
 *   distortion_coeffs radtan [k1, k2, r1, r2]; equidistant [k1, k2, k3, k4];
 *                     fov [w]; none []
 *   resolution        [width, height]
 *   T_cam_imu         4 x 4, camera_from_body: p_cam = T p_imu (the rig's body
 *                     frame stands for the IMU's)
 *   T_cn_cnm1         (cam1 on) 4 x 4, camera n from camera n - 1
 *   timeshift_cam_imu 0.0
 *   cam_overlaps      the cameras whose fields share a direction
 *   rostopic          /NAME/image_raw
 * The families as Kalibr writes them: PINHOLE_RADTAN pinhole-radtan (its
 * radtan has no k3), KB4 pinhole-equi and FOV pinhole-fov (both distort
 * the point on the plane Z = 1: an image reaching at most 90 degrees off
 * axis), OMNI_RADTAN omni-radtan, DOUBLE_SPHERE ds-none, EUCM eucm-none,
 * UCM eucm-none with beta = 1. Kalibr's pixel centres are at integers, as
 * OpenCV's: pu = sewerrt's cx - 1/2. */
#include "camera/model.h"
#include "dataset/export_format.h"

#define PI 3.14159265358979323846

bool export_kalibr_accept(struct export_cam *c, const char **why)
{
	switch (c->calib.family) {
	case CALIB_PINHOLE_RADTAN:
		if (c->calib.k3 == 0)
			return true;
		*why = "has k3 (not 0), and Kalibr's radtan distortion has only k1, k2, p1, p2; give k3 = 0 "
		       "or use the opencv, basalt or colmap export";
		return false;
	case CALIB_KB4:
	case CALIB_FOV:
		if (c->theta_image <= PI / 2)
			return true;
		*why = c->calib.family == CALIB_KB4
			       ? "sees rays more than 90 degrees off its axis, and Kalibr's "
				 "pinhole-equi distorts the point on the plane Z = 1, which ends at "
				 "90; give fov at most 180"
			       : "sees rays more than 90 degrees off its axis, and Kalibr's "
				 "pinhole-fov distorts the point on the plane Z = 1, which ends at "
				 "90; give fov at most 180";
		return false;
	case CALIB_UCM:
		return export_ucm_as_eucm(&c->calib);
	case CALIB_OMNI_RADTAN:
	case CALIB_DOUBLE_SPHERE:
	case CALIB_EUCM:
		return true;
	case CALIB_EQUIRECTANGULAR:
		break;
	}
	*why = "is one that Kalibr has no model for (it has pinhole-radtan, pinhole-equi, "
	       "pinhole-fov, omni-radtan, ds and eucm)";
	return false;
}

static void list(FILE *f, const double *v, int n)
{
	char b[EXPORT_NUM];
	fputc('[', f);
	for (int k = 0; k < n; k++)
		fprintf(f, "%s%s", k ? ", " : "", export_yaml_num(b, v[k]));
	fputc(']', f);
}

/* A 4 x 4 transform in Kalibr's block layout, one row a list. */
static void transform(FILE *f, const char *key, struct srt_pose p)
{
	double m[4][4];
	srt_pose_matrix(p, m);
	fprintf(f, "  %s:\n", key);
	for (int r = 0; r < 4; r++) {
		fprintf(f, "  - ");
		list(f, m[r], 4);
		fputc('\n', f);
	}
}

/* Does camera c see body-frame direction d (at infinity) inside its
 * image? */
static bool sees(const struct export_cam *c, struct srt_vec3 d)
{
	struct srt_pose cb = srt_pose_inverse(c->body_from_camera);
	struct srt_vec3 l = srt_pose_apply(cb, d);
	struct srt_vec3 o = srt_pose_apply(cb, (struct srt_vec3){0, 0, 0});
	const struct camera_model *m = camera_model_of(c->cam->kind);
	double px, py;
	return m->project(c->cam, v3(l.x - o.x, l.y - o.y, l.z - o.z), &px, &py) && px >= 0 &&
	       px <= c->cam->width && py >= 0 && py <= c->cam->height;
}

/* Kalibr's cam_overlaps: the cameras that see a common direction, of
 * 4096 spread over the sphere (a Fibonacci lattice), at infinity. */
static void overlaps(FILE *f, const struct export_job *job, size_t c)
{
	enum { N = 4096 };
	const double golden = PI * (3 - sqrt(5.0));
	fprintf(f, "  cam_overlaps: [");
	int listed = 0;
	for (size_t o = 0; o < job->ncams; o++) {
		if (o == c)
			continue;
		bool both = false;
		for (int k = 0; k < N && !both; k++) {
			double z = 1 - (2 * k + 1.0) / N, r = sqrt(1 - z * z), a = golden * k;
			struct srt_vec3 d = {r * cos(a), r * sin(a), z};
			both = sees(&job->cams[c], d) && sees(&job->cams[o], d);
		}
		if (both)
			fprintf(f, "%s%zu", listed++ ? ", " : "", o);
	}
	fprintf(f, "]\n");
}

static bool write_chain(FILE *f, const char *path, const struct export_job *job, size_t index,
			struct srt_error *err)
{
	(void)path;
	(void)index;
	(void)err;
	fprintf(f, "# sewerrt: the rig's cameras as Kalibr's camera chain (camchain-imucam.yaml).\n"
		   "# T_cam_imu: camera from body (the rig's body frame stands for the IMU's);\n"
		   "# T_cn_cnm1: camera n from camera n - 1. Pixels: the centre of the top-left\n"
		   "# pixel is (0, 0).\n");
	for (size_t c = 0; c < job->ncams; c++) {
		const struct export_cam *e = &job->cams[c];
		const struct camera_calibration *k = &e->calib;
		double cx = k->cx - 0.5, cy = k->cy - 0.5;
		fprintf(f, "cam%zu:\n", c);
		const char *model = "pinhole", *dist = "none";
		double in[6], dc[4];
		int nin = 4, ndc = 0;
		switch (k->family) {
		case CALIB_PINHOLE_RADTAN:
		case CALIB_KB4:
		case CALIB_FOV:
		default:
			in[0] = k->fx, in[1] = k->fy, in[2] = cx, in[3] = cy;
			if (k->family == CALIB_KB4) {
				dist = "equidistant";
				dc[0] = k->k1, dc[1] = k->k2, dc[2] = k->k3, dc[3] = k->k4;
				ndc = 4;
			} else if (k->family == CALIB_FOV) {
				dist = "fov";
				dc[0] = k->w;
				ndc = 1;
			} else {
				dist = "radtan";
				dc[0] = k->k1, dc[1] = k->k2, dc[2] = k->p1, dc[3] = k->p2;
				ndc = 4;
			}
			break;
		case CALIB_OMNI_RADTAN:
			model = "omni";
			dist = "radtan";
			in[0] = k->xi, in[1] = k->fx, in[2] = k->fy, in[3] = cx, in[4] = cy;
			nin = 5;
			dc[0] = k->k1, dc[1] = k->k2, dc[2] = k->p1, dc[3] = k->p2;
			ndc = 4;
			break;
		case CALIB_DOUBLE_SPHERE:
			model = "ds";
			in[0] = k->xi, in[1] = k->alpha;
			in[2] = k->fx, in[3] = k->fy, in[4] = cx, in[5] = cy;
			nin = 6;
			break;
		case CALIB_EUCM:
			model = "eucm";
			in[0] = k->alpha, in[1] = k->beta;
			in[2] = k->fx, in[3] = k->fy, in[4] = cx, in[5] = cy;
			nin = 6;
			break;
		}
		fprintf(f, "  camera_model: %s\n  intrinsics: ", model);
		list(f, in, nin);
		fprintf(f, "\n  distortion_model: %s\n  distortion_coeffs: ", dist);
		list(f, dc, ndc);
		fprintf(f, "\n  resolution: [%d, %d]\n", k->width, k->height);
		transform(f, "T_cam_imu", srt_pose_inverse(e->body_from_camera));
		if (c > 0)
			transform(f, "T_cn_cnm1",
				  srt_pose_compose(srt_pose_inverse(e->body_from_camera),
						   job->cams[c - 1].body_from_camera));
		fprintf(f, "  timeshift_cam_imu: 0.0\n");
		overlaps(f, job, c);
		fprintf(f, "  rostopic: /%s/image_raw\n", e->name);
	}
	return true;
}

bool export_kalibr_write(const struct export_job *job, struct srt_error *err)
{
	if (!export_make_folders(job->dir, "calibration/kalibr", err))
		return false;
	static const char *const path = "calibration/kalibr/camchain.yaml";
	return export_write_files(job, &path, 1, write_chain, err);
}
