/* The calibration and pose exports (src/dataset/, srt_export_*), checked
 * by what reads them:
 * - each model's vision form (its calibration hook) against the family's
 *   formula (camera/calibration.h) written out here, for seeded directions
 *   over the whole field: the hooks are exact, the stereographic and
 *   orthographic fisheyes' UCM forms included;
 * - for every model with a vision form, a two-camera rig (camera 1 offset,
 *   turned and with other intrinsics) over three body poses and seeded
 *   world points each camera sees, with their pixels from
 *   srt_camera_project: OpenCV (cv2.FileStorage, cv2.projectPoints,
 *   cv2.fisheye, cv2.omnidir; tests/export_opencv.py), COLMAP (colmap
 *   model_converter writing the model back byte for byte, and COLMAP's
 *   camera models; tests/export_colmap.py), Kalibr, basalt and nerfstudio
 *   (their documented layout, tests/data/, and their own projection
 *   formulas; tests/export_layout.py) re-project every point within
 *   1e-3 px; the TUM poses read back as srt_camera_pose to 1e-12;
 * - the table of models and formats: what each format refuses, with a
 *   message naming the camera, its model and the format;
 * - the numbers written read back exactly, the TUM stamps, bad input.
 * The Python checkers run with /usr/bin/python3 (Debian's python3-opencv,
 * python3-numpy, python3-yaml) and colmap (deps/test.txt): a
 * missing one is a failure, not a skip. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "camera/camera.h"
#include "camera/model.h"
#include "dataset/export_format.h"
#include "test.h"

#define NFRAMES 3
#define NPOINTS 120 /* a camera a frame */
#define PYTHON "/usr/bin/python3"

enum {
	F_OPENCV = 1u << SRT_EXPORT_OPENCV,
	F_KALIBR = 1u << SRT_EXPORT_KALIBR,
	F_BASALT = 1u << SRT_EXPORT_BASALT,
	F_COLMAP = 1u << SRT_EXPORT_COLMAP,
	F_NERF = 1u << SRT_EXPORT_NERFSTUDIO,
	F_TUM = 1u << SRT_EXPORT_TUM,
	F_CALIB = F_OPENCV | F_KALIBR | F_BASALT | F_COLMAP | F_NERF,
};

/* One rig: two cameras of a model (the second's intrinsics moved), and
 * the formats that express it, from docs/exports.md's table. */
struct model_case {
	const char *label, *what;
	struct srt_camera_desc desc, second;
	int width, height;
	unsigned formats;
};

static struct srt_camera_desc desc_of(enum srt_camera_kind kind)
{
	struct srt_camera_desc d = {.position = {0, 0, 0}, .look_at = {0, 0, 1}, .up = {0, -1, 0}};
	srt_camera_desc_reset(&d, kind);
	return d;
}

static struct srt_camera_desc with_intrinsics(struct srt_camera_desc d, double fx, double fy,
					      double cx, double cy)
{
	d.fx = fx, d.fy = fy, d.cx = cx, d.cy = cy;
	return d;
}

/* Camera 1 of a rig: its focal lengths and principal point moved, so that
 * a format that mixed up the cameras' intrinsics would be caught. */
static struct srt_camera_desc moved(struct srt_camera_desc d)
{
	if (d.fx > 0) {
		d.fx *= 1.07;
		d.fy *= 1.04;
		d.cx += 9.25;
		d.cy -= 4.5;
	}
	return d;
}

#define N_CASES 18
static struct model_case cases[N_CASES];
static int ncases;

static void add_case(const char *label, const char *what, struct srt_camera_desc d, int w, int h,
		     unsigned formats)
{
	cases[ncases++] = (struct model_case){
		.label = label, .what = what, .desc = d, .second = moved(d), .width = w, .height = h,
		.formats = formats | F_TUM};
}

static void make_cases(void)
{
	if (ncases)
		return;
	struct srt_camera_desc d;

	d = with_intrinsics(desc_of(SRT_CAMERA_PINHOLE), 520, 515, 322.5, 236.25);
	add_case("pinhole", "pinhole, no distortion", d, 640, 480, F_CALIB);
	d.k1 = -0.21, d.k2 = 0.04, d.p1 = 8e-4, d.p2 = -5e-4;
	add_case("pinhole_radtan", "pinhole, k1 k2 p1 p2", d, 640, 480, F_CALIB);
	d.k3 = 0.012;
	add_case("pinhole_radtan_k3", "pinhole, k1 k2 p1 p2 k3", d, 640, 480, F_CALIB & ~F_KALIBR);
	/* the thesis's rectangle (intrinsics derived, the pose the
	 * rectangle's centre before placing): the same vision form */
	d = desc_of(SRT_CAMERA_PINHOLE);
	d.fov_deg = 70;
	add_case("pinhole_thesis", "pinhole, the thesis's rectangle (fov 70)", d, 320, 240, F_CALIB);

	d = with_intrinsics(desc_of(SRT_CAMERA_KANNALA_BRANDT), 300, 298, 330, 238);
	d.k1 = 0.05, d.k2 = -0.01, d.k3 = 0.002, d.k4 = -3e-4, d.fov_deg = 180;
	add_case("kannala_brandt", "kannala_brandt, fov 180", d, 640, 480, F_CALIB);
	/* 220 degrees, and an image that reaches past 90: the formats that
	 * go through the plane Z = 1 refuse it */
	d = with_intrinsics(d, 150, 150, 320, 240);
	d.fov_deg = 220;
	add_case("kannala_brandt_220", "kannala_brandt, fov 220, image past 90 degrees", d, 640, 480, F_BASALT | F_NERF);

	d = with_intrinsics(desc_of(SRT_CAMERA_FISHEYE), 200, 201, 321, 239);
	d.law = SRT_FISHEYE_EQUIDISTANT, d.fov_deg = 180;
	add_case("fisheye_equidistant", "fisheye, equidistant", d, 640, 480, F_CALIB);
	d.law = SRT_FISHEYE_STEREOGRAPHIC, d.fov_deg = 200;
	d = with_intrinsics(d, 150, 151, 320, 240);
	add_case("fisheye_stereographic", "fisheye, stereographic", d, 640, 480, F_OPENCV | F_KALIBR | F_BASALT);
	d.law = SRT_FISHEYE_ORTHOGRAPHIC, d.fov_deg = 180;
	d = with_intrinsics(d, 230, 230, 320, 240);
	add_case("fisheye_orthographic", "fisheye, orthographic", d, 640, 480, F_KALIBR | F_BASALT);

	d = with_intrinsics(desc_of(SRT_CAMERA_DOUBLE_SPHERE), 350, 349, 376, 240);
	d.xi = -0.2, d.alpha = 0.58;
	add_case("double_sphere", "double_sphere", d, 752, 480, F_KALIBR | F_BASALT);
	d = with_intrinsics(desc_of(SRT_CAMERA_UCM), 420, 418, 320, 240);
	d.alpha = 0.6;
	add_case("ucm", "ucm", d, 640, 480, F_OPENCV | F_KALIBR | F_BASALT);
	d = with_intrinsics(desc_of(SRT_CAMERA_EUCM), 380, 379, 330, 245);
	d.alpha = 0.62, d.beta = 1.1;
	add_case("eucm", "eucm (beta 1.1)", d, 640, 480, F_KALIBR | F_BASALT);

	d = with_intrinsics(desc_of(SRT_CAMERA_PINHOLE_FOV), 330, 331, 320, 240);
	d.params[0] = 0.9, d.fov_deg = 150;
	add_case("pinhole_fov", "pinhole_fov, fov 150", d, 640, 480, F_KALIBR | F_BASALT | F_COLMAP);
	d = with_intrinsics(d, 110, 110, 320, 240);
	d.fov_deg = 240;
	add_case("pinhole_fov_240", "pinhole_fov, fov 240, image past 90 degrees", d, 640, 480, F_BASALT);

	d = with_intrinsics(desc_of(SRT_CAMERA_MEI), 600, 598, 320, 240);
	d.xi = 0.9, d.k1 = -0.15, d.k2 = 0.02, d.p1 = 1e-3, d.p2 = -5e-4;
	add_case("mei", "mei, k1 k2 p1 p2", d, 640, 480, F_OPENCV | F_KALIBR);
	d = with_intrinsics(desc_of(SRT_CAMERA_MEI), 520, 520, 320, 240);
	d.xi = 1.2;
	add_case("mei_undistorted", "mei, no distortion", d, 640, 480, F_OPENCV | F_KALIBR | F_BASALT);

	d = desc_of(SRT_CAMERA_EQUIRECTANGULAR);
	add_case("equirectangular", "equirectangular, 360 x 180", d, 720, 360, F_NERF);

	/* a rig of two models: nerfstudio's one camera_model refuses it */
	add_case("pinhole_and_kb", "a rig: pinhole and kannala_brandt",
		 with_intrinsics(desc_of(SRT_CAMERA_PINHOLE), 500, 500, 320, 240), 640, 480,
		 F_CALIB & ~F_NERF);
	cases[ncases - 1].second = cases[4].desc;
}

/* ---- the rig and its points ------------------------------------------------ */

static struct srt_pose pose_of(double tx, double ty, double tz, double ax, double ay, double az,
			       double angle)
{
	double n = sqrt(ax * ax + ay * ay + az * az), s = sin(angle / 2) / n;
	return (struct srt_pose){.t = {tx, ty, tz}, .q = {ax * s, ay * s, az * s, cos(angle / 2)}};
}

/* Camera 0 a little off the body's origin; camera 1 30 cm to the right,
 * turned 25 degrees about the vertical and 6 about x. */
static struct srt_pose body_from(int c)
{
	return c == 0 ? pose_of(0.02, -0.01, 0.03, 0.3, 1, 0.2, 0.07)
		      : pose_of(0.3, 0.015, -0.02, 0.25, 1, 0.05, 0.45);
}

static struct srt_pose world_from_body(int f)
{
	return pose_of(1.5 - 0.4 * f, 0.2 * f, -3 + 0.25 * f, 0.2 - 0.1 * f, 1, 0.3, 0.4 + 0.6 * f);
}

struct rig {
	char root[64];
	struct srt_camera *cams[2]; /* as the exports see them (pose unused) */
	struct srt_export_camera ecams[2];
	struct srt_export_frame frames[NFRAMES];
	char image[NFRAMES][2][48];
	const char *images[NFRAMES][2];
	int ncams, npoints;
};

static struct srt_camera *create(const struct srt_camera_desc *d, int w, int h)
{
	struct srt_error err = {.code = SRT_OK};
	struct srt_camera *cam = srt_camera_create(d, w, h, &err);
	if (!CHECK(cam != NULL))
		fprintf(stderr, "    %s\n", err.message);
	return cam;
}

static struct srt_vec3 sphere_dir(struct test_rng *rng)
{
	double z = 2 * test_rand(rng) - 1, a = 2 * PI * test_rand(rng), r = sqrt(1 - z * z);
	return (struct srt_vec3){r * cos(a), r * sin(a), z};
}

/* The rig of case mc (its first ncams cameras) in a new folder, with
 * points.txt: the body poses and NPOINTS seeded world points each camera
 * sees at each frame, with their pixels from srt_camera_project of the
 * camera placed there. */
static bool make_rig(const struct model_case *mc, struct rig *rig, int ncams)
{
	memset(rig, 0, sizeof *rig);
	rig->ncams = ncams;
	snprintf(rig->root, sizeof rig->root, "/tmp/sewerrt-export-XXXXXX");
	if (!CHECK(mkdtemp(rig->root) != NULL))
		return false;
	const struct srt_camera_desc *descs[2] = {&mc->desc, &mc->second};
	static const char *const names[2] = {"cam0", "cam1"};
	for (int c = 0; c < ncams; c++) {
		if (!(rig->cams[c] = create(descs[c], mc->width, mc->height)))
			return false;
		rig->ecams[c] = (struct srt_export_camera){
			.name = names[c], .cam = rig->cams[c], .body_from_camera = body_from(c)};
	}
	char path[128];
	snprintf(path, sizeof path, "%s/points.txt", rig->root);
	FILE *f = fopen(path, "w");
	if (!CHECK(f != NULL))
		return false;
	struct test_rng rng = {4242};
	bool ok = true;
	for (int k = 0; k < NFRAMES; k++) {
		struct srt_pose wb = world_from_body(k);
		for (int c = 0; c < 2; c++) {
			snprintf(rig->image[k][c], sizeof rig->image[k][c], "images/%s/%06d.png",
				 names[c], k);
			rig->images[k][c] = rig->image[k][c];
		}
		rig->frames[k] = (struct srt_export_frame){
			.stamp = NULL, .seconds = 10 + 0.05 * k, .world_from_body = wb,
			.images = rig->images[k]};
		fprintf(f, "body %d %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", k, wb.t.x, wb.t.y,
			wb.t.z, wb.q[0], wb.q[1], wb.q[2], wb.q[3]);
		for (int c = 0; c < ncams && ok; c++) {
			struct srt_pose wc = srt_pose_compose(wb, body_from(c));
			struct srt_camera_desc d = *descs[c];
			CHECK(srt_camera_desc_place(&d, wc));
			struct srt_camera *cam = create(&d, mc->width, mc->height);
			if (!cam) {
				ok = false;
				break;
			}
			int n = 0;
			for (int tries = 0; n < NPOINTS && tries < 200000; tries++) {
				struct srt_vec3 u = sphere_dir(&rng);
				double dist = 0.5 * pow(100.0, test_rand(&rng));
				struct srt_vec3 p = srt_pose_apply(
					wc, (struct srt_vec3){u.x * dist, u.y * dist, u.z * dist});
				double px, py;
				if (!srt_camera_project(cam, p, &px, &py))
					continue;
				fprintf(f, "point %d %s %s %.17g %.17g %.17g %.17g %.17g\n", k, names[c],
					rig->image[k][c], p.x, p.y, p.z, px, py);
				n++;
			}
			ok = CHECK(n == NPOINTS);
			rig->npoints += n;
			srt_camera_destroy(cam);
		}
	}
	fclose(f);
	return ok;
}

static void free_rig(struct rig *rig)
{
	for (int c = 0; c < 2; c++)
		srt_camera_destroy(rig->cams[c]);
	if (rig->root[0] && !strncmp(rig->root, "/tmp/sewerrt-export-", 20)) {
		char cmd[128];
		snprintf(cmd, sizeof cmd, "rm -rf '%s'", rig->root);
		CHECK(system(cmd) == 0);
	}
}

static bool write_format(struct rig *rig, enum srt_export_format format)
{
	struct srt_error err = {.code = SRT_OK};
	bool ok = srt_export_write(format, rig->root, rig->ecams, (size_t)rig->ncams, rig->frames,
				   NFRAMES, &err);
	if (!CHECK(ok))
		fprintf(stderr, "    %s\n", err.message);
	return ok;
}

/* Runs a checker on rig's folder; its output, and the points it checked
 * (its "checked N points" line). */
static int run_checker(const char *script, const char *arg, const struct rig *rig, char *out,
		       size_t size)
{
	if (!CHECK(access(PYTHON, X_OK) == 0)) {
		fprintf(stderr, "    %s is missing: install Debian's python3-opencv, python3-numpy "
				"and python3-yaml\n", PYTHON);
		return -1;
	}
	char cmd[512];
	snprintf(cmd, sizeof cmd, "%s tests/%s %s %s 2>&1", PYTHON, script, arg, rig->root);
	FILE *p = popen(cmd, "r");
	size_t n = p ? fread(out, 1, size - 1, p) : 0;
	out[n] = '\0';
	int rc = p ? pclose(p) : -1;
	const char *at = strstr(out, "checked ");
	int count = at ? atoi(at + 8) : -1;
	if (!CHECK(rc == 0) || !CHECK(count == rig->npoints))
		fprintf(stderr, "    %s: exit %d, %d of %d points checked:\n%s", cmd, rc, count,
			rig->npoints, out);
	return count;
}

/* For each case that the format expresses: write its rig of ncams
 * cameras (and what the checker reads beside it) and run the checker. */
static void check_format(enum srt_export_format format, const char *script, const char *arg,
			 int ncams)
{
	make_cases();
	int checked = 0;
	for (int k = 0; k < ncases; k++) {
		const struct model_case *mc = &cases[k];
		if (!(mc->formats & (1u << format)))
			continue;
		struct rig rig;
		if (make_rig(mc, &rig, ncams) && write_format(&rig, format) &&
		    (format != SRT_EXPORT_OPENCV || write_format(&rig, SRT_EXPORT_TUM))) {
			static char out[64 * 1024];
			int n = run_checker(script, arg, &rig, out, sizeof out);
			if (format == SRT_EXPORT_COLMAP && !CHECK(strstr(out, "back byte for byte")))
				fprintf(stderr, "    %s: %s", mc->label, out);
			if (n == rig.npoints)
				checked++;
			else
				fprintf(stderr, "    case %s\n", mc->label);
			/* the worst error, for the log */
			const char *w = strstr(out, "worst ");
			fprintf(stderr, "     %-22s %s: %.*s\n", mc->label, srt_export_name(format),
				w ? (int)strcspn(w, "\n") : 0, w ? w : "");
		}
		free_rig(&rig);
	}
	CHECK(checked > 0);
}

static void opencv_reads_back_every_model_it_expresses(void)
{
	check_format(SRT_EXPORT_OPENCV, "export_opencv.py", "", 2);
}

static void colmap_round_trips_and_projects_every_model_it_expresses(void)
{
	check_format(SRT_EXPORT_COLMAP, "export_colmap.py", "", 2);
}

static void kalibr_camchain_has_kalibrs_layout_and_projects(void)
{
	check_format(SRT_EXPORT_KALIBR, "export_layout.py", "kalibr", 2);
}

static void basalt_calibration_has_basalts_layout_and_projects(void)
{
	check_format(SRT_EXPORT_BASALT, "export_layout.py", "basalt", 2);
}

static void nerfstudio_transforms_have_nerfstudios_layout_and_project(void)
{
	/* a rig: the intrinsics in each frame; one camera: once at the top */
	check_format(SRT_EXPORT_NERFSTUDIO, "export_layout.py", "nerfstudio", 2);
	check_format(SRT_EXPORT_NERFSTUDIO, "export_layout.py", "nerfstudio", 1);
}

/* ---- TUM ----------------------------------------------------------------------- */

static void tum_poses_read_back_as_each_cameras_pose(void)
{
	make_cases();
	struct rig rig;
	const struct model_case *mc = &cases[3]; /* the thesis's pinhole: its centre moves */
	if (make_rig(mc, &rig, 2) && write_format(&rig, SRT_EXPORT_TUM)) {
		for (int c = 0; c < 2; c++) {
			char path[128];
			snprintf(path, sizeof path, "%s/poses/cam%d.txt", rig.root, c);
			FILE *f = fopen(path, "r");
			if (!CHECK(f != NULL))
				continue;
			char line[512];
			int frame = 0;
			while (fgets(line, sizeof line, f)) {
				if (line[0] == '#')
					continue;
				double v[8];
				if (!CHECK(sscanf(line, "%lf %lf %lf %lf %lf %lf %lf %lf", &v[0], &v[1],
						  &v[2], &v[3], &v[4], &v[5], &v[6], &v[7]) == 8) ||
				    !CHECK(frame < NFRAMES))
					break;
				/* the camera placed where the rig puts it, as a render makes it */
				struct srt_camera_desc d = c ? mc->second : mc->desc;
				CHECK(srt_camera_desc_place(
					&d, srt_pose_compose(world_from_body(frame), body_from(c))));
				struct srt_camera *cam = create(&d, mc->width, mc->height);
				struct srt_pose want = cam ? srt_camera_pose(cam) : srt_pose_identity();
				CHECK_NEAR(v[0], rig.frames[frame].seconds, 1e-12);
				CHECK_NEAR(v[1], want.t.x, 1e-12);
				CHECK_NEAR(v[2], want.t.y, 1e-12);
				CHECK_NEAR(v[3], want.t.z, 1e-12);
				/* q and -q are one rotation */
				double s = v[4] * want.q[0] + v[5] * want.q[1] + v[6] * want.q[2] +
					   v[7] * want.q[3] < 0 ? -1 : 1;
				for (int i = 0; i < 4; i++)
					CHECK_NEAR(s * v[4 + i], want.q[i], 1e-12);
				srt_camera_destroy(cam);
				frame++;
			}
			CHECK(frame == NFRAMES);
			fclose(f);
		}
	}
	free_rig(&rig);
}

static void tum_stamps_are_the_trajectorys_own_in_seconds(void)
{
	struct srt_camera_desc d = with_intrinsics(desc_of(SRT_CAMERA_PINHOLE), 100, 100, 50, 40);
	struct srt_camera *cam = create(&d, 100, 80);
	const struct srt_export_camera ec = {.name = "c", .cam = cam,
					     .body_from_camera = srt_pose_identity()};
	const struct srt_export_frame frames[] = {
		/* a TUM stamp: written as it was */
		{.stamp = "1305031102.175304", .seconds = 1305031102.175304,
		 .world_from_body = srt_pose_identity()},
		/* EuRoC's integer nanoseconds: the decimal point put in */
		{.stamp = "1403636579763555584", .seconds = 1403636579.763555584,
		 .world_from_body = srt_pose_identity()},
		{.stamp = "5000", .seconds = 5e-6, .world_from_body = srt_pose_identity()},
		/* none: the seconds, exactly */
		{.stamp = NULL, .seconds = 0.1, .world_from_body = srt_pose_identity()},
	};
	char root[] = "/tmp/sewerrt-export-XXXXXX";
	struct srt_error err = {.code = SRT_OK};
	if (CHECK(cam && mkdtemp(root)) &&
	    CHECK(srt_export_write(SRT_EXPORT_TUM, root, &ec, 1, frames, 4, &err))) {
		char path[96], line[256], stamps[4][64] = {""};
		snprintf(path, sizeof path, "%s/poses/c.txt", root);
		FILE *f = fopen(path, "r");
		int n = 0;
		while (f && fgets(line, sizeof line, f))
			if (line[0] != '#' && n < 4)
				sscanf(line, "%63s", stamps[n++]);
		if (f)
			fclose(f);
		CHECK(n == 4);
		CHECK(!strcmp(stamps[0], "1305031102.175304"));
		CHECK(!strcmp(stamps[1], "1403636579.763555584"));
		CHECK(!strcmp(stamps[2], "0.000005000"));
		CHECK(!strcmp(stamps[3], "0.1"));
	}
	char cmd[96];
	snprintf(cmd, sizeof cmd, "rm -rf '%s'", root);
	CHECK(system(cmd) == 0);
	srt_camera_destroy(cam);
}

/* ---- what each format refuses ------------------------------------------------------ */

static bool refused_by(enum srt_export_format format, const struct srt_export_camera *cams,
		       size_t n, const char *camera, const char *model)
{
	struct srt_error err = {.code = SRT_OK};
	bool ok = srt_export_check(format, cams, n, &err);
	bool named = strstr(err.message, camera) && strstr(err.message, model) &&
		     strstr(err.message, srt_export_name(format));
	if (ok || !named)
		fprintf(stderr, "    %s: %s, said: %s\n", srt_export_name(format),
			ok ? "accepted" : "the message does not name the camera, model and format",
			err.message);
	return !ok && named && err.code == SRT_ERR_INVALID;
}

static void each_format_expresses_exactly_the_models_of_its_table(void)
{
	make_cases();
	for (int k = 0; k < ncases; k++) {
		const struct model_case *mc = &cases[k];
		struct srt_camera *cams[2] = {create(&mc->desc, mc->width, mc->height),
					      create(&mc->second, mc->width, mc->height)};
		if (!cams[0] || !cams[1])
			continue;
		const struct srt_export_camera ec[2] = {
			{.name = "front", .cam = cams[0], .body_from_camera = body_from(0)},
			{.name = "side", .cam = cams[1], .body_from_camera = body_from(1)}};
		for (int f = 0; f < SRT_EXPORT_COUNT; f++) {
			bool want = mc->formats & (1u << f);
			struct srt_error err = {.code = SRT_OK};
			bool got = srt_export_check((enum srt_export_format)f, ec, 2, &err);
			if (!CHECK(got == want))
				fprintf(stderr, "    %s, %s: %s (%s)\n", mc->label,
					srt_export_name((enum srt_export_format)f),
					got ? "accepted" : "refused", err.message);
			if (!want) {
				/* the refused camera is named, with its model */
				const char *cam = strstr(err.message, "camera side") ? "side" : "front";
				const char *model = camera_model_of(
					srt_camera_kind_of(cams[cam[0] == 's']))->name;
				CHECK(refused_by((enum srt_export_format)f, ec, 2, cam, model));
			}
		}
		srt_camera_destroy(cams[0]);
		srt_camera_destroy(cams[1]);
	}
}

/* The cameras no calibration family states. */
struct no_form {
	struct srt_camera_desc d;
	const char *model, *why; /* a word of the model's own reason */
	const char *what;
};

static int no_form_cases(struct no_form none[8])
{
	int n = 0;
	none[n++] = (struct no_form){.d = desc_of(SRT_CAMERA_PLAIN), .model = "plain",
				     .why = "parallel", .what = "plain"};
	none[n++] = (struct no_form){.d = desc_of(SRT_CAMERA_FISHEYE360), .model = "fisheye360",
				     .why = "hemispheres", .what = "fisheye360"};
	none[n++] = (struct no_form){.d = desc_of(SRT_CAMERA_CYLINDRICAL), .model = "cylindrical",
				     .why = "longitude", .what = "cylindrical"};
	none[n++] = (struct no_form){.d = desc_of(SRT_CAMERA_SCARAMUZZA), .model = "scaramuzza",
				     .why = "OCamCalib", .what = "scaramuzza"};
	struct srt_camera_desc d = desc_of(SRT_CAMERA_FISHEYE);
	d.law = SRT_FISHEYE_EQUISOLID;
	none[n++] = (struct no_form){.d = d, .model = "fisheye", .why = "equisolid",
				     .what = "fisheye, equisolid"};
	d = desc_of(SRT_CAMERA_EQUIRECTANGULAR);
	d.fov_deg = 180;
	none[n++] = (struct no_form){.d = d, .model = "equirectangular", .why = "part of the sphere",
				     .what = "equirectangular, fov 180"};
	d = with_intrinsics(desc_of(SRT_CAMERA_PINHOLE), 400, 400, 320, 240);
	d.aperture = 0.05, d.focus_distance = 3;
	none[n++] = (struct no_form){.d = d, .model = "pinhole", .why = "thin lens",
				     .what = "pinhole, thin lens (aperture > 0)"};
	return n;
}

static void models_without_a_vision_form_are_refused_by_every_calibration_format(void)
{
	struct no_form none[8];
	int n = no_form_cases(none);
	for (int k = 0; k < n; k++) {
		struct srt_camera *cam = create(&none[k].d, 640, 480);
		if (!cam)
			continue;
		const struct srt_export_camera ec = {.name = "odd_one", .cam = cam,
						     .body_from_camera = srt_pose_identity()};
		for (int f = 0; f < SRT_EXPORT_COUNT; f++) {
			struct srt_error err = {.code = SRT_OK};
			bool ok = srt_export_check((enum srt_export_format)f, &ec, 1, &err);
			if (f == SRT_EXPORT_TUM) {
				/* a pose is all TUM writes, and every camera has one */
				CHECK(ok);
				continue;
			}
			if (!CHECK(refused_by((enum srt_export_format)f, &ec, 1, "odd_one",
					      none[k].model)) ||
			    !CHECK(strstr(err.message, none[k].why)))
				fprintf(stderr, "    %s: %s\n", none[k].model, err.message);
		}
		/* and nothing is written */
		char root[] = "/tmp/sewerrt-export-XXXXXX";
		struct srt_error err = {.code = SRT_OK};
		if (CHECK(mkdtemp(root) != NULL)) {
			CHECK(!srt_export_write(SRT_EXPORT_KALIBR, root, &ec, 1, NULL, 0, &err));
			char path[96];
			snprintf(path, sizeof path, "%s/calibration", root);
			CHECK(access(path, F_OK) != 0);
			rmdir(root);
		}
		srt_camera_destroy(cam);
	}
}

/* ---- docs/exports.md's table, from the models and the formats ----------------------- */

static bool format_accepts(enum srt_export_format f, struct export_cam *c, const char **why)
{
	switch (f) {
	case SRT_EXPORT_OPENCV: return export_opencv_accept(c, why);
	case SRT_EXPORT_KALIBR: return export_kalibr_accept(c, why);
	case SRT_EXPORT_BASALT: return export_basalt_accept(c, why);
	case SRT_EXPORT_COLMAP: return export_colmap_accept(c, why);
	case SRT_EXPORT_NERFSTUDIO: return export_nerfstudio_accept(c, why);
	case SRT_EXPORT_TUM: return true;
	}
	return false;
}

/* One cell: "yes" (the camera's own family), "as FAMILY" (converted) or
 * "no"; the same answer as srt_export_check. */
static void table_cell(const struct srt_camera *sc, enum srt_export_format f, char *buf,
		       size_t n)
{
	const struct srt_camera_desc *d;
	const struct camera *cam = camera_of(sc, &d);
	const struct camera_model *m = camera_model_of(cam->kind);
	struct export_cam c = {.name = "c", .cam = cam, .model = m->name};
	const char *why = "";
	bool form = m->calibration && m->calibration(cam, &c.calib, &why);
	enum calibration_family before = c.calib.family;
	c.theta_image = form ? export_image_theta(cam) : 0;
	bool ok = f == SRT_EXPORT_TUM || (form && format_accepts(f, &c, &why));
	if (!ok)
		snprintf(buf, n, "no");
	else if (f == SRT_EXPORT_TUM || c.calib.family == before)
		snprintf(buf, n, "yes");
	else
		snprintf(buf, n, "as %s", calibration_family_name(c.calib.family));
	const struct srt_export_camera ec = {.name = "c", .cam = sc,
					     .body_from_camera = srt_pose_identity()};
	struct srt_error err = {.code = SRT_OK};
	CHECK(srt_export_check(f, &ec, 1, &err) == ok);
}

static void table_row(char *doc, size_t size, const char *what, const struct srt_camera *cam)
{
	size_t len = strlen(doc);
	len += (size_t)snprintf(doc + len, size - len, "| %s |", what);
	for (int f = 0; f < SRT_EXPORT_COUNT && len < size; f++) {
		char c[64];
		table_cell(cam, (enum srt_export_format)f, c, sizeof c);
		len += (size_t)snprintf(doc + len, size - len, " %s |", c);
	}
	if (len < size)
		snprintf(doc + len, size - len, "\n");
}

/* The table of docs/exports.md between "<!-- exports:table -->" and
 * "<!-- /exports -->" is this one (SEWERRT_UPDATE_DOCS=1 rewrites it). */
static void exports_md_table_is_the_formats_own(void)
{
	make_cases();
	static char want[16 * 1024];
	want[0] = '\0';
	snprintf(want, sizeof want, "| camera |");
	for (int f = 0; f < SRT_EXPORT_COUNT; f++)
		snprintf(want + strlen(want), sizeof want - strlen(want), " %s |",
			 srt_export_name((enum srt_export_format)f));
	snprintf(want + strlen(want), sizeof want - strlen(want), "\n|---|");
	for (int f = 0; f < SRT_EXPORT_COUNT; f++)
		snprintf(want + strlen(want), sizeof want - strlen(want), "---|");
	snprintf(want + strlen(want), sizeof want - strlen(want), "\n");
	for (int k = 0; k < ncases; k++) {
		if (!strncmp(cases[k].what, "a rig", 5))
			continue; /* a rig's property, in the text */
		struct srt_camera *cam = create(&cases[k].desc, cases[k].width, cases[k].height);
		if (cam)
			table_row(want, sizeof want, cases[k].what, cam);
		srt_camera_destroy(cam);
	}
	struct no_form none[8];
	int n = no_form_cases(none);
	for (int k = 0; k < n; k++) {
		struct srt_camera *cam = create(&none[k].d, 640, 480);
		if (cam)
			table_row(want, sizeof want, none[k].what, cam);
		srt_camera_destroy(cam);
	}

	static char doc[128 * 1024];
	FILE *f = fopen("docs/exports.md", "rb");
	size_t len = f ? fread(doc, 1, sizeof doc - 1, f) : 0;
	if (f)
		fclose(f);
	doc[len] = '\0';
	static const char open[] = "<!-- exports:table -->\n", close[] = "<!-- /exports -->";
	char *a = strstr(doc, open), *b = a ? strstr(a, close) : NULL;
	if (!CHECK(a && b))
		return;
	a += strlen(open);
	if ((size_t)(b - a) == strlen(want) && !memcmp(a, want, strlen(want)))
		return;
	if (getenv("SEWERRT_UPDATE_DOCS") && len + strlen(want) < sizeof doc) {
		static char out[128 * 1024];
		snprintf(out, sizeof out, "%.*s%s%s", (int)(a - doc), doc, want, b);
		FILE *w = fopen("docs/exports.md", "wb");
		if (CHECK(w != NULL)) {
			fputs(out, w);
			fclose(w);
		}
		return;
	}
	CHECK(!"docs/exports.md's table is the formats' own");
	fprintf(stderr, "    (SEWERRT_UPDATE_DOCS=1 rewrites it) the formats say:\n%s", want);
}

static void kalibr_refusal_of_k3_names_k3(void)
{
	make_cases();
	struct srt_camera *cam = create(&cases[2].desc, 640, 480);
	const struct srt_export_camera ec = {.name = "k3cam", .cam = cam,
					     .body_from_camera = srt_pose_identity()};
	struct srt_error err = {.code = SRT_OK};
	CHECK(cam && !srt_export_check(SRT_EXPORT_KALIBR, &ec, 1, &err));
	CHECK(strstr(err.message, "kalibr export: camera k3cam (pinhole model) has k3"));
	srt_camera_destroy(cam);
}

/* COLMAP's FOV model takes a Taylor series below omega = 0.01 whose
 * omega^2 terms have the wrong sign: w = 0.005 is refused for COLMAP,
 * naming w, and kept for basalt (which has no such branch). */
static void colmap_refuses_fov_below_its_taylor_branch(void)
{
	struct srt_camera_desc d = with_intrinsics(desc_of(SRT_CAMERA_PINHOLE_FOV), 330, 331, 320,
						   240);
	struct srt_error err = {.code = SRT_OK};
	const double w = 0.005;
	CHECK(srt_camera_desc_set(&d, "w", &w, 1, &err));
	struct srt_camera *cam = create(&d, 640, 480);
	const struct srt_export_camera ec = {.name = "narrow", .cam = cam,
					     .body_from_camera = srt_pose_identity()};
	CHECK(cam && !srt_export_check(SRT_EXPORT_COLMAP, &ec, 1, &err));
	CHECK(strstr(err.message, "has w below 0.01") != NULL);
	CHECK(cam && srt_export_check(SRT_EXPORT_BASALT, &ec, 1, &err));
	srt_camera_destroy(cam);
}

/* ---- the families' formulas: each model's hook is exact ---------------------------- */

/* The family's projection (camera/calibration.h) of a camera-frame
 * direction, in sewerrt's pixels. */
static bool family_project(const struct camera_calibration *k, struct vec3 d, double *px,
			   double *py)
{
	double mx, my, rho = hypot(d.x, d.y), n = v3_len(d);
	switch (k->family) {
	case CALIB_PINHOLE_RADTAN: {
		if (!(d.z > 0))
			return false;
		double x = d.x / d.z, y = d.y / d.z, r2 = x * x + y * y;
		double l = 1 + r2 * (k->k1 + r2 * (k->k2 + r2 * k->k3));
		mx = x * l + 2 * k->p1 * x * y + k->p2 * (r2 + 2 * x * x);
		my = y * l + k->p1 * (r2 + 2 * y * y) + 2 * k->p2 * x * y;
		break;
	}
	case CALIB_KB4: {
		double t = atan2(rho, d.z), t2 = t * t;
		double td = t * (1 + t2 * (k->k1 + t2 * (k->k2 + t2 * (k->k3 + t2 * k->k4))));
		mx = rho > 0 ? td * d.x / rho : 0, my = rho > 0 ? td * d.y / rho : 0;
		break;
	}
	case CALIB_DOUBLE_SPHERE: {
		double zz = k->xi * n + d.z, d2 = sqrt(d.x * d.x + d.y * d.y + zz * zz);
		double den = k->alpha * d2 + (1 - k->alpha) * zz;
		mx = d.x / den, my = d.y / den;
		break;
	}
	case CALIB_UCM:
	case CALIB_EUCM: {
		double beta = k->family == CALIB_UCM ? 1 : k->beta;
		double dd = sqrt(beta * rho * rho + d.z * d.z);
		double den = k->alpha * dd + (1 - k->alpha) * d.z;
		mx = d.x / den, my = d.y / den;
		break;
	}
	case CALIB_FOV: {
		double rd = atan2(2 * tan(k->w / 2) * rho, d.z) / k->w;
		mx = rho > 0 ? rd * d.x / rho : 0, my = rho > 0 ? rd * d.y / rho : 0;
		break;
	}
	case CALIB_OMNI_RADTAN: {
		double x = d.x / n / (d.z / n + k->xi), y = d.y / n / (d.z / n + k->xi);
		double r2 = x * x + y * y, l = 1 + r2 * (k->k1 + r2 * k->k2);
		mx = x * l + 2 * k->p1 * x * y + k->p2 * (r2 + 2 * x * x);
		my = y * l + k->p1 * (r2 + 2 * y * y) + 2 * k->p2 * x * y;
		break;
	}
	case CALIB_EQUIRECTANGULAR:
		*px = k->width / 2.0 + atan2(d.x, d.z) * k->width / (2 * PI);
		*py = k->height / 2.0 - atan2(-d.y, hypot(d.x, d.z)) * k->height / PI;
		return true;
	default:
		return false;
	}
	*px = k->fx * mx + k->cx;
	*py = k->fy * my + k->cy;
	return true;
}

static void each_models_vision_form_projects_as_the_model(void)
{
	make_cases();
	struct test_rng rng = {77};
	for (int k = 0; k < ncases; k++) {
		for (int c = 0; c < 2; c++) {
			const struct srt_camera_desc *d = c ? &cases[k].second : &cases[k].desc;
			struct srt_camera *sc = create(d, cases[k].width, cases[k].height);
			if (!sc)
				continue;
			const struct srt_camera_desc *dd;
			const struct camera *cam = camera_of(sc, &dd);
			const struct camera_model *m = camera_model_of(cam->kind);
			struct camera_calibration cal;
			const char *why = "";
			if (!CHECK(m->calibration && m->calibration(cam, &cal, &why))) {
				fprintf(stderr, "    %s: %s\n", cases[k].label, why);
				srt_camera_destroy(sc);
				continue;
			}
			double worst = 0;
			int n = 0;
			for (int tries = 0; n < 2000 && tries < 400000; tries++) {
				struct srt_vec3 u = sphere_dir(&rng);
				struct vec3 dir = v3(u.x, u.y, u.z);
				double px, py, fx = NAN, fy = NAN;
				/* (within an image's size of the image: beyond, the
				 * pixels grow to 1e5 and so does their rounding) */
				if (!m->project(cam, dir, &px, &py) ||
				    fabs(px - cam->width / 2.0) > 1.5 * cam->width ||
				    fabs(py - cam->height / 2.0) > 1.5 * cam->height)
					continue;
				n++;
				if (!CHECK(family_project(&cal, dir, &fx, &fy)))
					break;
				worst = fmax(worst, fmax(fabs(px - fx), fabs(py - fy)));
			}
			CHECK(n == 2000);
			/* the same formula, evaluated apart: rounding only */
			if (!CHECK(worst <= 1e-9))
				fprintf(stderr, "    %s: %s differs from the model by %g px\n",
					cases[k].label, calibration_family_name(cal.family), worst);
			srt_camera_destroy(sc);
		}
	}
}

/* The conversions, by hand: alpha 0.6 is xi = 0.6 / 0.4 = 1.5, gamma =
 * f / 0.4; back again. */
static void the_unified_model_converts_into_meis_and_back(void)
{
	struct camera_calibration c = {.family = CALIB_UCM, .fx = 400, .fy = 380, .cx = 320,
				       .cy = 240, .alpha = 0.6, .radius_max = INFINITY};
	const char *why = "";
	CHECK(export_ucm_as_omni(&c, &why));
	CHECK(c.family == CALIB_OMNI_RADTAN);
	CHECK_NEAR(c.xi, 1.5, 1e-15);
	CHECK_NEAR(c.fx, 1000, 1e-12);
	CHECK_NEAR(c.fy, 950, 1e-12);
	CHECK(c.cx == 320 && c.cy == 240 && c.k1 == 0 && c.p2 == 0);
	CHECK(export_omni_as_ucm(&c, &why));
	CHECK(c.family == CALIB_UCM);
	CHECK_NEAR(c.alpha, 0.6, 1e-15);
	CHECK_NEAR(c.fx, 400, 1e-12);
	/* alpha = 1 has no Mei form; a distorted Mei no unified one */
	c.alpha = 1;
	CHECK(!export_ucm_as_omni(&c, &why) && strstr(why, "infinite") && c.family == CALIB_UCM);
	struct camera_calibration m = {.family = CALIB_OMNI_RADTAN, .xi = 1, .k2 = 0.01};
	CHECK(!export_omni_as_ucm(&m, &why) && strstr(why, "distortion"));
	/* an EUCM with beta = 1 is a UCM */
	struct camera_calibration e = {.family = CALIB_EUCM, .fx = 1, .fy = 1, .alpha = 0.5,
				       .beta = 1};
	CHECK(export_ucm_as_omni(&e, &why) && e.xi == 1 && e.fx == 2);
}

/* ---- numbers, names, bad input ------------------------------------------------------- */

static void numbers_are_written_to_read_back_exactly(void)
{
	struct test_rng rng = {5};
	char b[EXPORT_NUM];
	for (int k = 0; k < 20000; k++) {
		double v = (test_rand(&rng) - 0.5) * pow(10.0, 40 * test_rand(&rng) - 20);
		CHECK(strtod(export_num(b, v), NULL) == v);
		CHECK(strtod(export_yaml_num(b, v), NULL) == v);
		CHECK(strchr(b, '.') != NULL);
	}
	CHECK(!strcmp(export_num(b, 0.1), "0.1"));
	CHECK(!strcmp(export_yaml_num(b, 500), "500.0"));
	CHECK(!strcmp(export_yaml_num(b, 1e-5), "1.0e-05"));
	CHECK(!strcmp(export_yaml_num(b, -0.0), "0.0"));
	CHECK(!strcmp(export_yaml_num(b, 1.0 / 3), "0.3333333333333333"));
	CHECK(!strcmp(export_num(b, 0.1 + 0.2), "0.30000000000000004"));
}

static void formats_are_found_by_name(void)
{
	static const char *const names[SRT_EXPORT_COUNT] = {"opencv", "kalibr", "basalt",
							     "colmap", "nerfstudio", "tum"};
	for (int k = 0; k < SRT_EXPORT_COUNT; k++) {
		enum srt_export_format f = SRT_EXPORT_COUNT;
		CHECK(!strcmp(srt_export_name((enum srt_export_format)k), names[k]));
		CHECK(srt_export_find(names[k], &f) && f == (enum srt_export_format)k);
	}
	CHECK(srt_export_name(SRT_EXPORT_COUNT) == NULL);
	CHECK(srt_export_name((enum srt_export_format)-1) == NULL);
	CHECK(!srt_export_find("OpenCV", NULL) && !srt_export_find("", NULL) &&
	      !srt_export_find(NULL, NULL));
}

static void bad_rigs_and_frames_are_refused_and_write_nothing(void)
{
	struct srt_camera_desc d = with_intrinsics(desc_of(SRT_CAMERA_PINHOLE), 100, 100, 50, 40);
	struct srt_camera *cam = create(&d, 100, 80);
	struct srt_export_camera two[2] = {
		{.name = "a", .cam = cam, .body_from_camera = srt_pose_identity()},
		{.name = "a", .cam = cam, .body_from_camera = srt_pose_identity()}};
	struct srt_error err = {.code = SRT_OK};
	CHECK(!srt_export_check(SRT_EXPORT_TUM, two, 2, &err) && strstr(err.message, "two cameras"));
	two[1].name = "b/c";
	CHECK(!srt_export_check(SRT_EXPORT_OPENCV, two, 2, &err) && strstr(err.message, "b/c"));
	two[1].name = "";
	CHECK(!srt_export_check(SRT_EXPORT_OPENCV, two, 2, &err));
	two[1].name = "b";
	two[1].body_from_camera.q[3] = NAN;
	CHECK(!srt_export_check(SRT_EXPORT_OPENCV, two, 2, &err) &&
	      strstr(err.message, "body_from_camera"));
	two[1].body_from_camera = srt_pose_identity();
	two[1].cam = NULL;
	CHECK(!srt_export_check(SRT_EXPORT_OPENCV, two, 2, &err) && strstr(err.message, "camera b"));
	two[1].cam = cam;
	CHECK(!srt_export_check(SRT_EXPORT_OPENCV, two, 0, &err));
	CHECK(!srt_export_check((enum srt_export_format)42, two, 2, &err));
	CHECK(srt_export_check(SRT_EXPORT_COLMAP, two, 2, &err));

	char root[] = "/tmp/sewerrt-export-XXXXXX";
	if (CHECK(mkdtemp(root) != NULL)) {
		const char *imgs[2] = {"images/a/0.png", NULL};
		struct srt_export_frame fr = {.seconds = 1, .world_from_body = srt_pose_identity(),
					      .images = imgs};
		/* an image missing: COLMAP and nerfstudio need each, and write
		 * nothing */
		CHECK(!srt_export_write(SRT_EXPORT_COLMAP, root, two, 2, &fr, 1, &err) &&
		      strstr(err.message, "no image for camera b"));
		CHECK(!srt_export_write(SRT_EXPORT_NERFSTUDIO, root, two, 2, &fr, 1, &err) &&
		      strstr(err.message, "no image for camera b"));
		imgs[1] = "images/b/my image.png";
		CHECK(!srt_export_write(SRT_EXPORT_COLMAP, root, two, 2, &fr, 1, &err) &&
		      strstr(err.message, "white space"));
		char path[96];
		snprintf(path, sizeof path, "%s/colmap", root);
		CHECK(access(path, F_OK) != 0);
		snprintf(path, sizeof path, "%s/transforms.json", root);
		CHECK(access(path, F_OK) != 0);
		/* a frame pose that is not one */
		imgs[1] = "images/b/0.png";
		fr.world_from_body.t.x = INFINITY;
		CHECK(!srt_export_write(SRT_EXPORT_TUM, root, two, 2, &fr, 1, &err) &&
		      strstr(err.message, "frame 0"));
		fr.world_from_body = srt_pose_identity();
		/* the folder must exist */
		snprintf(path, sizeof path, "%s/missing", root);
		CHECK(!srt_export_write(SRT_EXPORT_TUM, path, two, 2, &fr, 1, &err) &&
		      strstr(err.message, "not a folder"));
		/* a file in a subfolder's place: refused, nothing else written */
		snprintf(path, sizeof path, "%s/poses", root);
		FILE *f = fopen(path, "w");
		if (CHECK(f != NULL))
			fclose(f);
		CHECK(!srt_export_write(SRT_EXPORT_TUM, root, two, 2, &fr, 1, &err) &&
		      strstr(err.message, "not a folder"));
		unlink(path);
		/* written twice: the second replaces the first whole */
		CHECK(srt_export_write(SRT_EXPORT_COLMAP, root, two, 2, &fr, 1, &err));
		CHECK(srt_export_write(SRT_EXPORT_COLMAP, root, two, 2, &fr, 1, &err));
		snprintf(path, sizeof path, "%s/colmap/sparse/0/images.txt", root);
		CHECK(access(path, F_OK) == 0);
		char cmd[96];
		snprintf(cmd, sizeof cmd, "rm -rf '%s'", root);
		CHECK(system(cmd) == 0);
	}
	srt_camera_destroy(cam);
}

const struct test_case tests_export[] = {
	{"formats_are_found_by_name", formats_are_found_by_name},
	{"numbers_are_written_to_read_back_exactly", numbers_are_written_to_read_back_exactly},
	{"each_models_vision_form_projects_as_the_model",
	 each_models_vision_form_projects_as_the_model},
	{"the_unified_model_converts_into_meis_and_back",
	 the_unified_model_converts_into_meis_and_back},
	{"each_format_expresses_exactly_the_models_of_its_table",
	 each_format_expresses_exactly_the_models_of_its_table},
	{"models_without_a_vision_form_are_refused_by_every_calibration_format",
	 models_without_a_vision_form_are_refused_by_every_calibration_format},
	{"kalibr_refusal_of_k3_names_k3", kalibr_refusal_of_k3_names_k3},
	{"exports_md_table_is_the_formats_own", exports_md_table_is_the_formats_own},
	{"colmap_refuses_fov_below_its_taylor_branch", colmap_refuses_fov_below_its_taylor_branch},
	{"bad_rigs_and_frames_are_refused_and_write_nothing",
	 bad_rigs_and_frames_are_refused_and_write_nothing},
	{"tum_poses_read_back_as_each_cameras_pose", tum_poses_read_back_as_each_cameras_pose},
	{"tum_stamps_are_the_trajectorys_own_in_seconds",
	 tum_stamps_are_the_trajectorys_own_in_seconds},
	{"opencv_reads_back_every_model_it_expresses", opencv_reads_back_every_model_it_expresses},
	{"colmap_round_trips_and_projects_every_model_it_expresses",
	 colmap_round_trips_and_projects_every_model_it_expresses},
	{"kalibr_camchain_has_kalibrs_layout_and_projects",
	 kalibr_camchain_has_kalibrs_layout_and_projects},
	{"basalt_calibration_has_basalts_layout_and_projects",
	 basalt_calibration_has_basalts_layout_and_projects},
	{"nerfstudio_transforms_have_nerfstudios_layout_and_project",
	 nerfstudio_transforms_have_nerfstudios_layout_and_project},
	{NULL, NULL},
};
