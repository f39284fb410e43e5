/* The Mei unified model with radial-tangential distortion (src/camera/mei.c):
 * - the forward map against values worked out by hand, and against
 *   OpenCV's own cv::omnidir::projectPoints (Debian's python3-opencv, run
 *   by tests/mei_opencv.py), so that OpenCV's conventions (xi, k1, k2, p1,
 *   p2, K, pixel centres) are the ones used;
 * - xi = 0 is the distorted pinhole, and without distortion Mei's xi is
 *   the UCM's alpha = xi / (1 + xi) with f_ucm = f_mei / (1 + xi);
 * - seeded round trips over the whole valid field of several parameter
 *   sets, strong distortion included: direction -> pixel -> direction to
 *   1e-9 rad, pixel -> direction -> pixel to 1e-6 px;
 * - the edges of the field, the camera file, and set-up errors by field.
 * The maps are called through the descriptor, camera_model_mei, in the
 * camera frame (x right, y down, z forward), on cameras made by
 * camera_init; the public API (srt_camera_*) is tested end to end. */
#include <cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "camera/camera.h"
#include "camera/model.h"
#include "reproject.h"
#include "test.h"

extern const struct camera_model camera_model_mei;

static struct srt_camera_desc mei_desc(double xi)
{
	return (struct srt_camera_desc){.kind = SRT_CAMERA_MEI,
					.position = {0, 0, 10},
					.look_at = {0, 0, 0},
					.up = {0, 1, 0},
					.xi = xi};
}

/* A camera through the registry (camera_init: the table's ranges, then
 * the model's set-up). */
static bool setup(struct camera *cam, const struct srt_camera_desc *d, int w, int h,
		  struct srt_error *err)
{
	return camera_init(cam, d, w, h, err);
}

static bool make(struct camera *cam, struct srt_camera_desc d, int w, int h)
{
	struct srt_error err = {.code = SRT_OK};
	if (!setup(cam, &d, w, h, &err)) {
		CHECK(!"camera_init failed unexpectedly");
		fprintf(stderr, "    camera_init: %s\n", err.message);
		return false;
	}
	return true;
}

static bool project(const struct camera *cam, struct vec3 d, double *px, double *py)
{
	return camera_model_mei.project(cam, d, px, py);
}

static bool unproject(const struct camera *cam, double px, double py, struct vec3 *d)
{
	return camera_model_mei.unproject(cam, px, py, d);
}

static struct vec3 sphere_dir(struct test_rng *rng)
{
	double z = 2 * test_rand(rng) - 1, phi = 2 * PI * test_rand(rng);
	double r = sqrt(fmax(0.0, 1 - z * z));
	return v3(r * cos(phi), r * sin(phi), z);
}

static void expect_pixel(const struct camera *cam, struct vec3 dir, double wx, double wy)
{
	double px = NAN, py = NAN;
	CHECK(project(cam, dir, &px, &py));
	CHECK_NEAR(px, wx, 1e-9);
	CHECK_NEAR(py, wy, 1e-9);
	struct vec3 back;
	if (CHECK(unproject(cam, wx, wy, &back)))
		CHECK_NEAR(v3_angle(back, dir), 0, 1e-12);
}

/* ---- values worked out by hand ------------------------------------------- */

static void hand_values(void)
{
	struct camera cam;
	struct srt_camera_desc d;

	/* xi = 1 (parabolic mirror), no distortion, gamma = 400, (u0, v0) =
	 * (320, 240): the ray (1, 0, 1) at 45 degrees has Xs = (1, 0, 1) / sqrt 2,
	 * m = (1/sqrt 2) / (1/sqrt 2 + 1) = 1 / (1 + sqrt 2) = sqrt 2 - 1
	 * (= tan 22.5 degrees: r = tan(theta / 2), the stereographic law), so
	 * px = 320 + 400 (sqrt 2 - 1) = 485.68542494923802. Straight up,
	 * (0, -1, 0): Xs.z + xi = 1, m = (0, -1), py = 240 - 400. Straight
	 * back, Xs.z = -1 = -xi, has no image. */
	d = mei_desc(1);
	d.fx = 400, d.cx = 320, d.cy = 240;
	if (make(&cam, d, 640, 480)) {
		expect_pixel(&cam, v3_norm(v3(1, 0, 1)), 485.68542494923802, 240);
		expect_pixel(&cam, v3(0, -1, 0), 320, -160);
		double px, py;
		CHECK(!project(&cam, v3(0, 0, -1), &px, &py));
		CHECK(project(&cam, v3(1e-6, 0, -1), &px, &py)); /* just off the back ray */
	}

	/* xi = 0.8, k1 = -0.2, k2 = 0.05, p1 = 0.001, p2 = -0.002, fx = 400,
	 * fy = 380, (cx, cy) = (320.5, 240.5), the ray (3, 4, 12), |X| = 13:
	 *   Xs.z + xi = 12/13 + 4/5 = 112/65,
	 *   m = (3/13, 4/13) / (112/65) = (15/112, 5/28)
	 *     = (0.13392857142857142, 0.17857142857142858),
	 *   s = r^2 = 625/12544 = 0.049824617346938776,
	 *   1 + k1 s + k2 s^2 = 0.99015920115530070,
	 *   tangential x: 2 p1 mx my + p2 (s + 2 mx^2) = -1.2356505102040815e-4,
	 *   tangential y: p1 (s + 2 my^2) + 2 p2 mx my = 1.793686224489796e-5,
	 *   (xd, yd) = (0.13248704224656452, 0.17683207992569144),
	 *   px = 400 xd + 320.5 = 373.49481689862581,
	 *   py = 380 yd + 240.5 = 307.69619037176275
	 * (exact rational arithmetic, rounded once). */
	d = mei_desc(0.8);
	d.fx = 400, d.fy = 380, d.cx = 320.5, d.cy = 240.5;
	d.k1 = -0.2, d.k2 = 0.05, d.p1 = 0.001, d.p2 = -0.002;
	if (make(&cam, d, 640, 480))
		expect_pixel(&cam, v3_norm(v3(3, 4, 12)), 373.49481689862581, 307.69619037176275);

	/* xi = 2 (a fisheye, field beyond 90 degrees), gamma = 100, centre
	 * (200, 200): the ray (12, 0, -5) (112.6 degrees, cos = -5/13 > -1/2)
	 * has Xs.z + xi = 21/13, m = (12/13) / (21/13) = 4/7: px = 200 + 400/7.
	 * The ray (4, 0, -3) (126.9 degrees, cos = -3/5) lands on the same
	 * m = (4/5) / (7/5) = 4/7: it lies beyond the fold cos(theta) = -1/xi
	 * (120 degrees), where r(theta) turns back, and is refused. */
	d = mei_desc(2);
	d.fx = 100, d.cx = 200, d.cy = 200;
	if (make(&cam, d, 400, 400)) {
		expect_pixel(&cam, v3_norm(v3(12, 0, -5)), 200 + 400.0 / 7, 200);
		double px, py;
		CHECK(!project(&cam, v3(4, 0, -3), &px, &py));
		CHECK_NEAR(cam.theta_max, 2 * PI / 3, 1e-15);
		/* the fold's image: r = 1 / sqrt(xi^2 - 1) = 1 / sqrt 3, 57.735 px */
		struct vec3 dir;
		CHECK(unproject(&cam, 200 + 57.73, 200, &dir));
		/* r(theta) is flat at the fold: 1e-4 px inside it is 119.34 degrees */
		CHECK(camera_theta_of(dir) > 2 * PI / 3 - 0.02 && camera_theta_of(dir) < 2 * PI / 3);
		CHECK(!unproject(&cam, 200 + 57.74, 200, &dir));
	}
}

/* xi = 0 is the pinhole with the same intrinsics and k1, k2, p1, p2. The
 * radial part folds where 1 - 0.9 s + 0.1 s^2 = 0, s = r^2 = 1.2984..,
 * for both (without a fold the pinhole's field is unbounded, Mei's stops
 * at r = 1e3). */
static void xi_zero_is_the_pinhole(void)
{
	struct srt_camera_desc d = mei_desc(0);
	d.fx = 420, d.fy = 400, d.cx = 310, d.cy = 245;
	d.k1 = -0.3, d.k2 = 0.02, d.p1 = 1e-3, d.p2 = -2e-3;
	struct srt_camera_desc p = d;
	p.kind = SRT_CAMERA_PINHOLE;
	p.real_width = 2;
	p.pinhole_distance = 1;
	struct camera mei, pin;
	struct srt_error err = {.code = SRT_OK};
	if (!make(&mei, d, 640, 480) || !CHECK(camera_init(&pin, &p, 640, 480, &err)))
		return;
	CHECK_NEAR(mei.radius_max, sqrt((0.9 - sqrt(0.81 - 0.4)) / 0.2), 1e-12);
	CHECK_NEAR(mei.radius_max, pin.radius_max, 1e-15);
	CHECK_NEAR(mei.theta_max, pin.theta_max, 1e-12);
	struct test_rng rng = {4242};
	int both = 0;
	for (int s = 0; s < 4000; s++) {
		struct vec3 dir = sphere_dir(&rng);
		double ax, ay, bx, by;
		bool a = project(&mei, dir, &ax, &ay), b = camera_pinhole_project(&pin, dir, &bx, &by);
		CHECK(a == b);
		if (a && b) {
			both++;
			CHECK_NEAR(ax, bx, 1e-9 * fmax(1.0, fabs(bx)));
			CHECK_NEAR(ay, by, 1e-9 * fmax(1.0, fabs(by)));
		}
	}
	CHECK(both > 500);
}

/* ---- OpenCV's cv::omnidir ------------------------------------------------- */

struct cv_case {
	double xi, fx, fy, cx, cy, k1, k2, p1, p2;
};

/* The points of each case: random directions the model sees whose pixels
 * lie within one image size of the image (2 cx x 2 cy), at random distances
 * 0.1 .. 100, written as camera-frame points; OpenCV gets K with its
 * principal point (cx - 1/2, cy - 1/2). */
static void opencv_projects_the_same(void)
{
	static const struct cv_case cases[] = {
		{0.8, 400, 380, 320.5, 240.5, -0.2, 0.05, 1e-3, -2e-3},
		{1.0, 300, 300, 330.25, 250.75, 0, 0, 0, 0},
		{1.7, 520, 515, 640, 480, -0.08, 0.012, -4e-4, 7e-4},
		{0.0, 450, 455, 300, 220, -0.3, 0.08, 2e-3, 1e-3},
		{2.4, 900, 880, 512, 512, 0.15, -0.02, 1e-3, 3e-3},
		{0.45, 250, 260, 200, 150, 0.3, 0.1, -2e-3, 5e-4},
	};
	enum { NCASES = sizeof cases / sizeof cases[0], NPTS = 400 };
	static struct vec3 pts[NCASES][NPTS];
	static double want[NCASES][NPTS][2];
	char in[] = "/tmp/sewerrt-mei-cv-in-XXXXXX", out[] = "/tmp/sewerrt-mei-cv-out-XXXXXX";
	int fin = mkstemp(in), fout = mkstemp(out);
	if (!CHECK(fin >= 0 && fout >= 0))
		return;
	close(fout);
	FILE *f = fdopen(fin, "w");
	struct test_rng rng = {907};
	for (int c = 0; c < NCASES; c++) {
		const struct cv_case *k = &cases[c];
		struct srt_camera_desc d = mei_desc(k->xi);
		d.fx = k->fx, d.fy = k->fy, d.cx = k->cx, d.cy = k->cy;
		d.k1 = k->k1, d.k2 = k->k2, d.p1 = k->p1, d.p2 = k->p2;
		struct camera cam;
		if (!make(&cam, d, 2 * (int)k->cx, 2 * (int)k->cy))
			continue;
		fprintf(f, "camera %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", k->fx,
			k->fy, k->cx - 0.5, k->cy - 0.5, k->xi, k->k1, k->k2, k->p1, k->p2);
		for (int n = 0; n < NPTS; n++) {
			struct vec3 dir;
			double px, py;
			do
				dir = sphere_dir(&rng);
			while (!project(&cam, dir, &px, &py) || fabs(px - k->cx) > 3 * k->cx ||
			       fabs(py - k->cy) > 3 * k->cy);
			pts[c][n] = v3_scale(dir, pow(10.0, 3 * test_rand(&rng) - 1));
			CHECK(project(&cam, pts[c][n], &want[c][n][0], &want[c][n][1]));
			fprintf(f, "%.17g %.17g %.17g\n", pts[c][n].x, pts[c][n].y, pts[c][n].z);
		}
	}
	fclose(f);

	/* the project installs python3-opencv (deps/test.txt): its
	 * absence is a failure, not a reason to skip */
	const char *py = "/usr/bin/python3";
	if (!CHECK(access(py, X_OK) == 0)) {
		fprintf(stderr, "    %s is missing: install Debian's python3-opencv\n", py);
		unlink(in);
		unlink(out);
		return;
	}
	char cmd[512];
	snprintf(cmd, sizeof cmd, "%s tests/mei_opencv.py %s %s 2>&1", py, in, out);
	FILE *p = popen(cmd, "r");
	char line[512];
	while (p && fgets(line, sizeof line, p))
		fprintf(stderr, "    mei_opencv.py: %s", line);
	int rc = p ? pclose(p) : -1;
	CHECK(rc == 0);
	FILE *g = fopen(out, "r");
	if (CHECK(g != NULL)) {
		double worst = 0;
		int read = 0;
		for (int c = 0; c < NCASES; c++)
			for (int n = 0; n < NPTS; n++) {
				double u, v;
				if (fscanf(g, "%lf %lf", &u, &v) != 2)
					break;
				read++;
				/* OpenCV's pixel centres are at integers: px = u + 1/2 */
				double e = fmax(fabs(u + 0.5 - want[c][n][0]),
						fabs(v + 0.5 - want[c][n][1]));
				worst = fmax(worst, e);
				if (!CHECK(e <= 1e-6))
					fprintf(stderr, "    case %d point %d: opencv (%.12g, %.12g), "
						"sewerrt (%.12g, %.12g)\n", c, n, u + 0.5, v + 0.5,
						want[c][n][0], want[c][n][1]);
			}
		CHECK(read == NCASES * NPTS);
		/* the comparison is far tighter than the 1e-6 px asked for */
		CHECK(worst <= 1e-8);
		fclose(g);
	}
	unlink(in);
	unlink(out);
}

/* ---- the UCM ------------------------------------------------------------- */

/* Without distortion, px = f_mei Xs.x / (Xs.z + xi) = f_mei x / (z + xi |X|);
 * the UCM's px = f x / (alpha |X| + (1 - alpha) z) with alpha = xi / (1 + xi)
 * is f (1 + xi) x / (xi |X| + z): the same for f = f_mei / (1 + xi). Its
 * field Z > -w d, w = alpha / (1 - alpha) = xi (alpha <= 1/2, xi <= 1) or
 * (1 - alpha) / alpha = 1 / xi, is Mei's. */
static void ucm_is_mei_without_distortion(void)
{
	static const double xis[] = {0.3, 1.0, 1.7, 3.0};
	struct test_rng rng = {31337};
	for (size_t c = 0; c < sizeof xis / sizeof xis[0]; c++) {
		double xi = xis[c], f = 300;
		struct srt_camera_desc d = mei_desc(xi);
		d.fx = f, d.fy = 1.02 * f, d.cx = 205, d.cy = 198;
		struct srt_camera_desc u = d;
		u.kind = SRT_CAMERA_UCM;
		u.xi = 0;
		u.alpha = xi / (1 + xi);
		u.fx = f / (1 + xi), u.fy = 1.02 * f / (1 + xi);
		struct camera mei, ucm;
		struct srt_error err = {.code = SRT_OK};
		if (!make(&mei, d, 400, 400) || !CHECK(camera_init(&ucm, &u, 400, 400, &err)))
			continue;
		CHECK_NEAR(mei.theta_max, ucm.theta_max, 1e-12);
		int both = 0;
		for (int s = 0; s < 2000; s++) {
			struct vec3 dir = sphere_dir(&rng);
			double ax, ay, bx, by;
			bool a = project(&mei, dir, &ax, &ay);
			bool b = camera_eucm_project(&ucm, dir, &bx, &by);
			CHECK(a == b);
			if (a && b) {
				both++;
				CHECK_NEAR(ax, bx, 1e-9 * fmax(1.0, fabs(bx)));
				CHECK_NEAR(ay, by, 1e-9 * fmax(1.0, fabs(by)));
			}
			/* and the inverses agree */
			double px = 400 * test_rand(&rng), py = 400 * test_rand(&rng);
			struct vec3 ra, rb;
			a = unproject(&mei, px, py, &ra);
			b = camera_eucm_unproject(&ucm, px, py, &rb);
			CHECK(a == b);
			if (a && b)
				CHECK_NEAR(v3_angle(ra, rb), 0, 1e-12);
		}
		CHECK(both > 1000);

		/* the UCM's camera file writes these Mei parameters */
		char *text = camera_json_text(&ucm, &u);
		cJSON *root = cJSON_Parse(text);
		const cJSON *m = cJSON_GetObjectItem(root, "mei");
		if (CHECK(m != NULL)) {
			CHECK_NEAR(cJSON_GetObjectItem(m, "xi")->valuedouble, xi, 1e-12);
			CHECK_NEAR(cJSON_GetObjectItem(m, "fx")->valuedouble, f, 1e-9);
			CHECK_NEAR(cJSON_GetObjectItem(m, "fy")->valuedouble, 1.02 * f, 1e-9);
		}
		cJSON_Delete(root);
		free(text);
	}
}

/* ---- round trips --------------------------------------------------------- */

struct rt_case {
	const char *name;
	struct srt_camera_desc d;
	int w, h;
	double min_valid; /* share of image points that must have a ray */
};

static int rt_cases(struct rt_case *out)
{
	int n = 0;
	struct srt_camera_desc d;
#define ADD(nm, W, H, share) (out[n++] = (struct rt_case){nm, d, W, H, share})
	d = mei_desc(1);
	ADD("defaults: xi 1, fov 180 inscribed", 400, 300, 0.5);
	d = mei_desc(0.9);
	d.fx = 300, d.fy = 305, d.k1 = -0.25, d.k2 = 0.05, d.p1 = 1e-3, d.p2 = -5e-4;
	ADD("xi 0.9 radtan, whole field", 640, 480, 0.9);
	d = mei_desc(1.6);
	d.k1 = -0.1, d.k2 = 0.02, d.p1 = 2e-4, d.p2 = 3e-4, d.fov_deg = 200;
	ADD("xi 1.6 fisheye, fov 200", 500, 500, 0.5);
	d = mei_desc(1.0);
	d.fx = 250, d.k1 = -0.35, d.k2 = 0.08, d.p1 = 3e-3, d.p2 = -2e-3;
	ADD("xi 1 strong barrel without a fold, field to r = 1e3", 640, 480, 0.5);
	d = mei_desc(1.0);
	d.fx = 200, d.k1 = -0.3, d.p1 = -1e-3, d.p2 = 2e-3;
	ADD("xi 1 k1 -0.3, field to the distortion's fold (93 degrees)", 640, 480, 0.15);
	d = mei_desc(0.5);
	d.fx = 200, d.fy = 190, d.cx = 300, d.cy = 260, d.k1 = 0.3, d.k2 = 0.1, d.p1 = -2e-3;
	ADD("xi 0.5 pincushion", 640, 480, 0.3);
	d = mei_desc(0);
	d.fx = 300, d.k1 = -0.28, d.k2 = 0.07, d.p1 = 2e-4, d.p2 = -1e-4;
	ADD("xi 0 pinhole radtan", 640, 480, 0.9);
	d = mei_desc(2.5);
	d.fov_deg = 220, d.circle = SRT_CIRCLE_DIAGONAL;
	ADD("xi 2.5 undistorted, fov 220 diagonal", 400, 300, 0.99);
	d = mei_desc(0.3);
	d.fx = 150, d.k1 = 0.05, d.k2 = -0.01;
	ADD("xi 0.3, k2 < 0 folds far out", 400, 400, 0.9);
#undef ADD
	return n;
}

/* pixel -> direction -> pixel, within 1e-6 px, over the image */
static void round_trip_pixels(void)
{
	struct rt_case cases[16];
	int n = rt_cases(cases);
	struct test_rng rng = {20070410};
	for (int c = 0; c < n; c++) {
		struct camera cam;
		if (!make(&cam, cases[c].d, cases[c].w, cases[c].h))
			continue;
		const int samples = 4000;
		int valid = 0, bad = 0;
		double worst = 0;
		for (int s = 0; s < samples; s++) {
			double px = test_rand(&rng) * cam.width, py = test_rand(&rng) * cam.height;
			struct vec3 dir;
			if (!unproject(&cam, px, py, &dir))
				continue;
			valid++;
			/* any length: the model maps directions */
			dir = v3_scale(dir, pow(10.0, 6 * test_rand(&rng) - 3));
			double qx = NAN, qy = NAN;
			bool ok = project(&cam, dir, &qx, &qy);
			double e = ok ? fmax(fabs(qx - px), fabs(qy - py)) : INFINITY;
			worst = fmax(worst, e);
			bad += !(e <= 1e-6);
		}
		if (!CHECK(bad == 0) || !CHECK(valid >= cases[c].min_valid * samples * 0.97))
			fprintf(stderr, "    %s: %d of %d valid, %d off, worst %g px\n",
				cases[c].name, valid, samples, bad, worst);
	}
}

/* direction -> pixel -> direction, within 1e-9 rad, directions uniform on
 * the whole sphere (those the model does not see excepted) */
static void round_trip_directions(void)
{
	struct rt_case cases[16];
	int n = rt_cases(cases);
	struct test_rng rng = {1402};
	for (int c = 0; c < n; c++) {
		struct camera cam;
		if (!make(&cam, cases[c].d, cases[c].w, cases[c].h))
			continue;
		const int samples = 6000;
		int seen = 0, bad = 0, behind = 0;
		double worst = 0;
		for (int s = 0; s < samples; s++) {
			struct vec3 dir = sphere_dir(&rng);
			double px, py;
			if (!project(&cam, dir, &px, &py))
				continue;
			seen++;
			behind += dir.z < 0;
			struct vec3 back;
			double e = unproject(&cam, px, py, &back) ? v3_angle(back, dir) : INFINITY;
			worst = fmax(worst, e);
			bad += !(e <= 1e-9);
		}
		if (!CHECK(bad == 0) || !CHECK(seen >= 1000))
			fprintf(stderr, "    %s: %d seen (%d behind), %d off, worst %g rad\n",
				cases[c].name, seen, behind, bad, worst);
		if (cam.theta_max > PI / 2 + 0.1 && !CHECK(behind > 0))
			fprintf(stderr, "    %s: nothing behind seen\n", cases[c].name);
	}
}

/* ---- edges --------------------------------------------------------------- */

static struct vec3 at_theta(double theta, double phi)
{
	return v3(sin(theta) * cos(phi), sin(theta) * sin(phi), cos(theta));
}

static void field_edges(void)
{
	struct camera cam;
	double px, py;
	struct vec3 dir;
	/* xi = 0.5: Xs.z + xi > 0 is theta < 120 degrees */
	struct srt_camera_desc d = mei_desc(0.5);
	d.fx = 100;
	if (make(&cam, d, 400, 400)) {
		CHECK_NEAR(cam.theta_max, 2 * PI / 3, 1e-15);
		CHECK(project(&cam, at_theta(2 * PI / 3 - 1e-6, 0.3), &px, &py));
		CHECK(!project(&cam, at_theta(2 * PI / 3 + 1e-6, 0.3), &px, &py));
		/* far out in the image, still a ray, just inside the field */
		CHECK(unproject(&cam, 200 + 1e7, 200, &dir));
		CHECK(camera_theta_of(dir) < 2 * PI / 3 && camera_theta_of(dir) > 2 * PI / 3 - 1e-4);
	}
	/* xi = 0: the pinhole sees only z > 0 */
	d = mei_desc(0);
	d.fx = 100;
	if (make(&cam, d, 400, 400)) {
		CHECK(!project(&cam, v3(1, 0, 0), &px, &py));
		CHECK(!project(&cam, v3(0, 1, -1e-9), &px, &py));
		CHECK(project(&cam, v3(1, 0, 1e-6), &px, &py));
	}
	/* barrel k1 = -0.3 alone: r (1 + k1 r^2) grows while 1 - 0.9 r^2 > 0,
	 * r < sqrt(1 / 0.9) = 1.0540925533894598; with xi = 1, r = tan(theta/2)
	 * so theta_max = 2 atan(1.0540925533894598) = 93.0 degrees */
	d = mei_desc(1);
	d.fx = 100, d.k1 = -0.3;
	if (make(&cam, d, 400, 400)) {
		double rmax = sqrt(1 / 0.9), tmax = 2 * atan(rmax);
		CHECK_NEAR(cam.radius_max, rmax, 1e-9);
		CHECK_NEAR(cam.theta_max, tmax, 1e-9);
		CHECK(project(&cam, at_theta(tmax - 1e-6, 1), &px, &py));
		CHECK(!project(&cam, at_theta(tmax + 1e-6, 1), &px, &py));
		/* the largest distorted radius, rmax (1 - 0.3 rmax^2) = 2/3 rmax */
		double rd = rmax * (1 - 0.3 * rmax * rmax);
		CHECK(unproject(&cam, 200 + 100 * rd * 0.9999, 200, &dir));
		CHECK(!unproject(&cam, 200 + 100 * rd * 1.0001, 200, &dir));
	}
	/* the fov narrows the field and is a limit of both maps */
	d = mei_desc(1.5);
	d.fx = 100, d.fov_deg = 150;
	if (make(&cam, d, 400, 400)) {
		CHECK_NEAR(cam.theta_max, 75 * PI / 180, 1e-15);
		CHECK(!project(&cam, at_theta(75.01 * PI / 180, 2), &px, &py));
		double r = sin(75.01 * PI / 180) / (cos(75.01 * PI / 180) + 1.5);
		CHECK(!unproject(&cam, 200 + 100 * r, 200, &dir));
		r = sin(74.99 * PI / 180) / (cos(74.99 * PI / 180) + 1.5);
		CHECK(unproject(&cam, 200 + 100 * r, 200, &dir));
	}
}

/* No image point gets a ray outside the field; every result is finite;
 * degenerate and non-finite inputs are refused. */
static void nothing_outside(void)
{
	struct rt_case cases[16];
	int n = rt_cases(cases);
	struct test_rng rng = {55};
	for (int c = 0; c < n; c++) {
		struct camera cam;
		if (!make(&cam, cases[c].d, cases[c].w, cases[c].h))
			continue;
		int bad = 0;
		for (int s = 0; s < 4000; s++) {
			/* three image widths around the image */
			double px = (3 * test_rand(&rng) - 1) * cam.width;
			double py = (3 * test_rand(&rng) - 1) * cam.height;
			struct vec3 dir;
			if (!unproject(&cam, px, py, &dir))
				continue;
			double len = v3_len(dir);
			bad += !v3_finite(dir) || !(len > 0) || !(camera_theta_of(dir) <= cam.theta_max) ||
			       !(dir.z / len > -cam.w_valid);
		}
		if (!CHECK(bad == 0))
			fprintf(stderr, "    %s: %d rays outside the field\n", cases[c].name, bad);
		double px, py;
		struct vec3 dir;
		CHECK(!project(&cam, v3(0, 0, 0), &px, &py));
		CHECK(!project(&cam, v3(NAN, 0, 1), &px, &py));
		CHECK(!project(&cam, v3(INFINITY, 0, 1), &px, &py));
		CHECK(!unproject(&cam, NAN, 10, &dir));
		CHECK(!unproject(&cam, 10, INFINITY, &dir));
		/* huge and tiny lengths are one direction */
		double ax, ay, bx, by;
		if (CHECK(project(&cam, v3(1e-300, 2e-300, 3e-300), &ax, &ay)) &&
		    CHECK(project(&cam, v3(1e300, 2e300, 3e300), &bx, &by))) {
			CHECK_NEAR(ax, bx, 1e-9);
			CHECK_NEAR(ay, by, 1e-9);
		}
	}
}

/* fx 0: the focal length puts fov/2 on the image circle, R = f rho(fov/2)
 * with rho the radial image radius at f = 1. */
static void derived_focal(void)
{
	struct camera cam;
	double px, py;
	/* xi = 1, fov 180: r(90 deg) = sin 90 / (cos 90 + 1) = 1, so f = R = 150
	 * for a 400 x 300 image (inscribed circle) */
	if (make(&cam, mei_desc(1), 400, 300)) {
		CHECK_NEAR(cam.fx, 150, 1e-9);
		CHECK_NEAR(cam.fy, 150, 1e-9);
		CHECK(project(&cam, v3(1, 0, 0), &px, &py));
		CHECK_NEAR(px, 350, 1e-9);
		CHECK_NEAR(py, 150, 1e-9);
	}
	/* with k1 = 0.1: rho = 1 (1 + 0.1) = 1.1, f = 150 / 1.1 */
	struct srt_camera_desc d = mei_desc(1);
	d.k1 = 0.1;
	if (make(&cam, d, 400, 300))
		CHECK_NEAR(cam.fx, 150 / 1.1, 1e-9);
	/* xi = 2, fov 200, diagonal circle of 640 x 480 (R = 400): theta = 100
	 * deg, r = sin 100 / (cos 100 + 2) = 0.53651409.. */
	d = mei_desc(2);
	d.fov_deg = 200, d.circle = SRT_CIRCLE_DIAGONAL;
	if (make(&cam, d, 640, 480)) {
		double t = 100 * PI / 180, r = sin(t) / (cos(t) + 2);
		CHECK_NEAR(cam.fx, 400 / r, 1e-9);
		CHECK(project(&cam, at_theta(t, PI / 2), &px, &py));
		CHECK_NEAR(py, 240 + 400, 1e-9);
	}
}

/* ---- the camera file ----------------------------------------------------- */

static double num(const cJSON *o, const char *key)
{
	const cJSON *v = cJSON_GetObjectItem(o, key);
	return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static double at(const cJSON *arr, int i)
{
	const cJSON *v = cJSON_GetArrayItem(arr, i);
	return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static void camera_file_block(void)
{
	struct camera cam;
	struct srt_camera_desc d = mei_desc(0.8);
	d.fx = 400, d.fy = 380, d.cx = 320.5, d.cy = 240.5;
	d.k1 = -0.2, d.k2 = 0.05, d.p1 = 0.001, d.p2 = -0.002;
	if (!make(&cam, d, 640, 480))
		return;
	cJSON *root = cJSON_CreateObject(), *s = cJSON_CreateObject();
	camera_model_mei.export_json(&cam, &d, root, s);
	const cJSON *in = cJSON_GetObjectItem(root, "intrinsics");
	CHECK_NEAR(num(in, "fx"), 400, 0);
	CHECK_NEAR(num(in, "fy"), 380, 0);
	CHECK_NEAR(num(in, "cx"), 320, 0); /* OpenCV's pixel centres */
	CHECK_NEAR(num(in, "cy"), 240, 0);
	CHECK_NEAR(num(root, "xi"), 0.8, 0);
	CHECK_NEAR(num(root, "skew"), 0, 0);
	const cJSON *dc = cJSON_GetObjectItem(root, "dist_coeffs");
	CHECK(cJSON_GetArraySize(dc) == 4);
	CHECK_NEAR(at(dc, 0), -0.2, 0);
	CHECK_NEAR(at(dc, 1), 0.05, 0);
	CHECK_NEAR(at(dc, 2), 0.001, 0);
	CHECK_NEAR(at(dc, 3), -0.002, 0);
	const cJSON *k = cJSON_GetObjectItem(root, "kalibr");
	CHECK(cJSON_IsString(cJSON_GetObjectItem(k, "camera_model")) &&
	      strcmp(cJSON_GetObjectItem(k, "camera_model")->valuestring, "omni") == 0);
	const cJSON *ki = cJSON_GetObjectItem(k, "intrinsics");
	CHECK_NEAR(at(ki, 0), 0.8, 0);
	CHECK_NEAR(at(ki, 1), 400, 0);
	CHECK_NEAR(at(ki, 2), 380, 0);
	CHECK_NEAR(at(ki, 3), 320, 0);
	CHECK_NEAR(at(ki, 4), 240, 0);
	CHECK_NEAR(at(cJSON_GetObjectItem(k, "distortion_coeffs"), 3), -0.002, 0);
	CHECK_NEAR(at(cJSON_GetObjectItem(k, "resolution"), 0), 640, 0);
	CHECK_NEAR(num(root, "fov_deg"), 2 * cam.theta_max * 180 / PI, 1e-12);
	CHECK_NEAR(num(root, "max_undistorted_radius"), cam.radius_max, 1e-15);
	CHECK(cJSON_GetObjectItem(root, "ucm") == NULL); /* distorted: no UCM */
	cJSON_Delete(root);
	cJSON_Delete(s);

	/* undistorted: the UCM's alpha = xi / (1 + xi), f = gamma / (1 + xi) */
	d = mei_desc(1.5);
	d.fx = 500, d.fy = 450;
	if (!make(&cam, d, 640, 480))
		return;
	root = cJSON_CreateObject(), s = cJSON_CreateObject();
	camera_model_mei.export_json(&cam, &d, root, s);
	const cJSON *u = cJSON_GetObjectItem(root, "ucm");
	CHECK_NEAR(num(u, "alpha"), 0.6, 1e-15);
	CHECK_NEAR(num(u, "fx"), 200, 1e-12);
	CHECK_NEAR(num(u, "fy"), 180, 1e-12);
	CHECK(cJSON_IsNull(cJSON_GetObjectItem(root, "max_undistorted_radius")));
	cJSON_Delete(root);
	cJSON_Delete(s);
}

/* ---- set-up errors ------------------------------------------------------- */

static void expect_refused(struct srt_camera_desc d, const char *field)
{
	struct camera cam;
	struct srt_error err = {.code = SRT_OK};
	bool ok = setup(&cam, &d, 400, 300, &err);
	CHECK(!ok);
	if (!CHECK(strcmp(err.field, field) == 0))
		fprintf(stderr, "    want field %s, got \"%s\" (%s)\n", field, err.field,
			err.message);
	CHECK(strncmp(err.message, field, strlen(field)) == 0);
}

static void setup_errors(void)
{
	struct srt_camera_desc d;
	d = mei_desc(-0.1);
	expect_refused(d, "xi");
	d = mei_desc(NAN);
	expect_refused(d, "xi");
	d = mei_desc(1), d.k1 = INFINITY;
	expect_refused(d, "k1");
	d = mei_desc(1), d.p2 = NAN;
	expect_refused(d, "p2");
	d = mei_desc(1), d.fy = 300; /* fy without fx */
	expect_refused(d, "fy");
	d = mei_desc(1), d.fx = -5;
	expect_refused(d, "fx");
	d = mei_desc(1), d.circle = (enum srt_image_circle)7;
	expect_refused(d, "circle");
	/* xi = 0.5 sees less than 240 degrees */
	d = mei_desc(0.5), d.fov_deg = 240.001;
	expect_refused(d, "fov");
	/* xi = 0, the pinhole: no 180 degree field for the derived focal */
	d = mei_desc(0);
	expect_refused(d, "fov");
	/* k1 = -0.3 with xi = 1 folds at 2 atan(1.0541) = 93.0 degrees */
	d = mei_desc(1), d.k1 = -0.3, d.fov_deg = 187;
	expect_refused(d, "fov");
	d.fov_deg = 185;
	struct camera cam;
	struct srt_error err = {.code = SRT_OK};
	CHECK(setup(&cam, &d, 400, 300, &err));
}

/* ---- through the public API --------------------------------------------- */

static void registry_entry(void)
{
	enum srt_camera_kind k = SRT_CAMERA_PLAIN;
	static const char *const names[] = {"mei", "omni_radtan", "omni-radtan", "omnidir"};
	for (size_t n = 0; n < sizeof names / sizeof names[0]; n++) {
		k = SRT_CAMERA_PLAIN;
		CHECK(srt_camera_model_find(names[n], &k) && k == SRT_CAMERA_MEI);
	}
	CHECK(strcmp(srt_camera_model_name(SRT_CAMERA_MEI), "mei") == 0);
	/* a fresh description: xi 1, no distortion, fov and intrinsics derived */
	struct srt_camera_desc d = {.position = {1, 2, 3}, .k1 = 5, .alpha = 0.3};
	srt_camera_desc_reset(&d, SRT_CAMERA_MEI);
	CHECK(d.kind == SRT_CAMERA_MEI);
	CHECK(d.position.x == 1 && d.position.z == 3);
	CHECK(d.xi == 1 && d.k1 == 0 && d.k2 == 0 && d.p1 == 0 && d.p2 == 0);
	CHECK(d.fx == 0 && d.fov_deg == 0);
	/* the distortion group in OpenCV's order, as --distortion reads it */
	static const char *const order[] = {"k1", "k2", "p1", "p2"};
	int seen = 0;
	for (int i = 0; i < srt_camera_model_param_count(SRT_CAMERA_MEI); i++) {
		const struct srt_camera_param *p = srt_camera_model_param(SRT_CAMERA_MEI, i);
		if (p->group && strcmp(p->group, "distortion") == 0)
			CHECK(seen < 4 && strcmp(p->key, order[seen++]) == 0);
	}
	CHECK(seen == 4);
	const struct srt_camera_param *xi = srt_camera_model_find_param(SRT_CAMERA_MEI, "xi");
	CHECK(xi && xi->min == 0 && !xi->min_open && xi->def == 1);
	CHECK(srt_camera_model_find_param(SRT_CAMERA_MEI, "distortion.p2") != NULL);
	CHECK(srt_camera_model_find_param(SRT_CAMERA_MEI, "k3") == NULL);
	CHECK(srt_camera_model_find_param(SRT_CAMERA_MEI, "alpha") == NULL);
}

/* srt_camera_desc_set, srt_camera_create, srt_camera_ray and
 * srt_camera_project on a rotated camera placed off the origin. */
static struct srt_camera *api_camera(int w, int h)
{
	struct srt_camera_desc d = {.position = {3, -2, 7}, .look_at = {4, 1, 5},
				    .up = {0, 0, 1}};
	srt_camera_desc_reset(&d, SRT_CAMERA_MEI);
	struct srt_error err = {.code = SRT_OK};
	const double xi = 1.6, fov = 210, k[4] = {-0.12, 0.015, 6e-4, -4e-4};
	static const char *const keys[4] = {"k1", "k2", "p1", "p2"};
	CHECK(srt_camera_desc_set(&d, "xi", &xi, 1, &err));
	CHECK(srt_camera_desc_set(&d, "fov", &fov, 1, &err));
	for (int n = 0; n < 4; n++)
		CHECK(srt_camera_desc_set(&d, keys[n], &k[n], 1, &err));
	CHECK(!srt_camera_desc_set(&d, "beta", &xi, 1, &err)); /* not Mei's */
	CHECK(d.xi == 1.6 && d.k2 == 0.015 && d.p2 == -4e-4);
	struct srt_camera *cam = srt_camera_create(&d, w, h, &err);
	if (!CHECK(cam != NULL))
		fprintf(stderr, "    srt_camera_create: %s\n", err.message);
	return cam;
}

static void public_api_round_trips(void)
{
	struct srt_camera *cam = api_camera(320, 240);
	if (!cam)
		return;
	struct test_rng rng = {8086};
	int rays = 0, bad = 0;
	double worst = 0;
	for (int s = 0; s < 4000; s++) {
		double px = 320 * test_rand(&rng), py = 240 * test_rand(&rng);
		struct srt_vec3 o, d;
		if (!srt_camera_ray(cam, px, py, 0.5, 0.5, &o, &d))
			continue;
		rays++;
		double t = pow(10.0, 3 * test_rand(&rng) - 1);
		struct srt_vec3 p = {o.x + t * d.x, o.y + t * d.y, o.z + t * d.z};
		double qx = NAN, qy = NAN;
		double e = srt_camera_project(cam, p, &qx, &qy) ? fmax(fabs(qx - px), fabs(qy - py))
								: INFINITY;
		worst = fmax(worst, e);
		bad += !(e <= 1e-6);
	}
	/* fov 210 on the inscribed circle: pi 120^2 of 320 x 240 have rays */
	if (!CHECK(bad == 0) || !CHECK(rays > 0.55 * 4000))
		fprintf(stderr, "    %d rays, %d off, worst %g px\n", rays, bad, worst);
	/* world directions: project, then the ray through that point */
	bad = 0;
	int seen = 0;
	for (int s = 0; s < 4000; s++) {
		struct vec3 dir = sphere_dir(&rng);
		struct srt_vec3 p = {3 + 5 * dir.x, -2 + 5 * dir.y, 7 + 5 * dir.z}, o, d;
		double px, py;
		if (!srt_camera_project(cam, p, &px, &py))
			continue;
		seen++;
		bool ok = srt_camera_ray(cam, px, py, 0.5, 0.5, &o, &d);
		double e = ok ? v3_angle(v3(d.x, d.y, d.z), dir) : INFINITY;
		bad += !(e <= 1e-9) || !(o.x == 3 && o.y == -2 && o.z == 7);
	}
	CHECK(bad == 0);
	CHECK(seen > 1000);
	srt_camera_destroy(cam);

	/* errors by field, through the table's ranges and the set-up */
	struct srt_camera_desc d = {.position = {0, 0, 10}, .up = {0, 1, 0}};
	srt_camera_desc_reset(&d, SRT_CAMERA_MEI);
	struct srt_error err = {.code = SRT_OK};
	d.xi = -1;
	CHECK(srt_camera_create(&d, 64, 48, &err) == NULL);
	CHECK(strcmp(err.field, "xi") == 0);
	CHECK(strncmp(err.message, "camera: xi:", 11) == 0);
	d.xi = 0.5, d.fov_deg = 250;
	CHECK(srt_camera_create(&d, 64, 48, &err) == NULL);
	CHECK(strcmp(err.field, "fov") == 0);
	d.fov_deg = 0, d.p1 = INFINITY;
	CHECK(srt_camera_create(&d, 64, 48, &err) == NULL);
	CHECK(strcmp(err.field, "p1") == 0);
}

/* Ground truth: each hit of the default scene, rendered through the Mei
 * camera, projects back onto its pixel centre within 1e-6 px. */
static void ground_truth_reprojects(void)
{
	struct srt_scene *s = srt_scene_create_default(NULL);
	CHECK(srt_scene_commit(s, NULL));
	struct srt_camera_desc d[3];
	for (int m = 0; m < 3; m++) {
		d[m] = (struct srt_camera_desc){.position = {0, 2.5, 7}, .look_at = {0, 1, 0},
						.up = {0, 1, 0}};
		srt_camera_desc_reset(&d[m], SRT_CAMERA_MEI);
	}
	d[0].xi = 1.6, d[0].fov_deg = 210, d[0].k1 = -0.12, d[0].k2 = 0.015,
	d[0].p1 = 6e-4, d[0].p2 = -4e-4;
	d[1].xi = 0.9, d[1].fx = 30, d[1].fy = 31, d[1].cx = 33, d[1].cy = 23.5,
	d[1].k1 = -0.25, d[1].k2 = 0.05, d[1].p1 = 1e-3, d[1].p2 = -5e-4;
	d[2].xi = 0, d[2].fx = 40, d[2].k1 = -0.2; /* the pinhole */
	for (int m = 0; m < 3; m++) {
		struct reprojection r;
		if (test_reprojection(s, &d[m], 64, 48, &r) &&
		    !CHECK(r.hits > 300 && r.worst <= 1e-6))
			fprintf(stderr, "    camera %d: %d hits, worst %.3g px\n", m, r.hits, r.worst);
	}
	srt_scene_destroy(s);
}

/* srt_camera_write_json: the file a vision tool reads, back through cJSON. */
static void camera_file_written(void)
{
	struct srt_camera *cam = api_camera(320, 240);
	if (!cam)
		return;
	char path[] = "/tmp/sewerrt-mei-json-XXXXXX";
	int fd = mkstemp(path);
	if (!CHECK(fd >= 0)) {
		srt_camera_destroy(cam);
		return;
	}
	close(fd);
	struct srt_error err = {.code = SRT_OK};
	CHECK(srt_camera_write_json(cam, path, &err));
	FILE *f = fopen(path, "r");
	char buf[16384];
	size_t n = f ? fread(buf, 1, sizeof buf - 1, f) : 0;
	buf[n] = 0;
	if (f)
		fclose(f);
	unlink(path);
	cJSON *root = cJSON_Parse(buf);
	if (!CHECK(root != NULL)) {
		srt_camera_destroy(cam);
		return;
	}
	const cJSON *model = cJSON_GetObjectItem(root, "model");
	CHECK(cJSON_IsString(model) && strcmp(model->valuestring, "mei") == 0);
	CHECK_NEAR(num(root, "xi"), 1.6, 0);
	const cJSON *dc = cJSON_GetObjectItem(root, "dist_coeffs");
	CHECK_NEAR(at(dc, 0), -0.12, 0);
	CHECK_NEAR(at(dc, 1), 0.015, 0);
	CHECK_NEAR(at(dc, 2), 6e-4, 0);
	CHECK_NEAR(at(dc, 3), -4e-4, 0);
	CHECK_NEAR(num(root, "fov_deg"), 210, 1e-9);
	CHECK_NEAR(num(root, "max_theta_deg"), 105, 1e-9);
	const cJSON *in = cJSON_GetObjectItem(root, "intrinsics");
	/* fx from fov 210 on the inscribed circle (R = 120): 120 / rho(105 deg) */
	double t = 105 * PI / 180, r = sin(t) / (cos(t) + 1.6), q = r * r;
	double focal = 120 / (r * (1 + q * (-0.12 + q * 0.015)));
	CHECK_NEAR(num(in, "fx"), focal, 1e-9);
	CHECK_NEAR(num(in, "fy"), focal, 1e-9);
	CHECK_NEAR(num(in, "cx"), 159.5, 0);
	CHECK_NEAR(num(in, "cy"), 119.5, 0);
	const cJSON *k = cJSON_GetObjectItem(root, "kalibr");
	CHECK_NEAR(at(cJSON_GetObjectItem(k, "intrinsics"), 0), 1.6, 0);
	CHECK_NEAR(at(cJSON_GetObjectItem(k, "intrinsics"), 3), 159.5, 0);
	CHECK_NEAR(num(cJSON_GetObjectItem(root, "image_circle"), "radius_px"), 120, 1e-9);
	/* the extrinsics: the camera centre is the position */
	const cJSON *c = cJSON_GetObjectItem(cJSON_GetObjectItem(root, "extrinsics"), "camera_center");
	CHECK_NEAR(at(c, 0), 3, 1e-12);
	CHECK_NEAR(at(c, 1), -2, 1e-12);
	CHECK_NEAR(at(c, 2), 7, 1e-12);
	cJSON_Delete(root);
	srt_camera_destroy(cam);
}

const struct test_case tests_mei[] = {
	{"mei_hand_values", hand_values},
	{"mei_xi_zero_is_the_pinhole", xi_zero_is_the_pinhole},
	{"mei_opencv_projects_the_same", opencv_projects_the_same},
	{"mei_ucm_is_mei_without_distortion", ucm_is_mei_without_distortion},
	{"mei_round_trip_pixels", round_trip_pixels},
	{"mei_round_trip_directions", round_trip_directions},
	{"mei_field_edges", field_edges},
	{"mei_nothing_outside", nothing_outside},
	{"mei_derived_focal", derived_focal},
	{"mei_camera_file_block", camera_file_block},
	{"mei_setup_errors", setup_errors},
	{"mei_registry_entry", registry_entry},
	{"mei_public_api_round_trips", public_api_round_trips},
	{"mei_ground_truth_reprojects", ground_truth_reprojects},
	{"mei_camera_file_written", camera_file_written},
	{NULL, NULL},
};
