/* The FOV model of Devernay and Faugeras (src/camera/pinhole_fov.c):
 * - the paper's r_d(r_u) and its inverse against values derived by hand,
 *   and the camera's pixels against them, in front of and behind it;
 * - the forward and inverse maps against basalt's documented formulas
 *   (FovCamera::project / unproject) and, in front of the camera, Kalibr's
 *   (pinhole projection onto Z = 1, then the fov distortion);
 * - seeded round trips over the whole valid field for several parameter
 *   sets: direction -> pixel -> direction to 1e-9 rad, pixel -> direction
 *   -> pixel to 1e-6 px;
 * - the edges: the field's limit, straight back, the image circle, small
 *   radii, bad input; set-up errors name their field.
 * The maps are called in the camera frame (x right, y down, z forward)
 * through the model's descriptor. */
#include <cJSON.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "camera/camera.h"
#include "camera/model.h"
#include "camera/pinhole_fov.h"
#include "reproject.h"
#include "test.h"

extern const struct camera_model camera_model_pinhole_fov;
#define M camera_model_pinhole_fov

/* w = params[0]; intrinsics 0 derive from fov and the circle. */
static struct srt_camera_desc fov_desc(double w, double fx, double fy, double cx, double cy,
				       double fov, enum srt_image_circle circle)
{
	struct srt_camera_desc d = {.kind = SRT_CAMERA_PINHOLE_FOV,
				    .position = {0, 0, 10},
				    .look_at = {0, 0, 0},
				    .up = {0, 1, 0},
				    .fov_deg = fov,
				    .circle = circle,
				    .fx = fx,
				    .fy = fy,
				    .cx = cx,
				    .cy = cy};
	d.params[0] = w;
	return d;
}

/* The model's set-up alone, on a camera with only its kind and size. */
static bool setup_fov(struct camera *cam, const struct srt_camera_desc *d, int width,
		      int height, struct srt_error *err)
{
	*cam = (struct camera){.kind = SRT_CAMERA_PINHOLE_FOV,
			       .width = width,
			       .height = height,
			       .theta_max = PI,
			       .radius_max = INFINITY};
	*err = (struct srt_error){.code = SRT_OK};
	return M.setup(cam, d, err);
}

static bool make_fov(struct camera *cam, struct srt_camera_desc d, int width, int height)
{
	struct srt_error err;
	if (!setup_fov(cam, &d, width, height, &err)) {
		CHECK(!"pinhole_fov set-up failed unexpectedly");
		fprintf(stderr, "    set-up: %s\n", err.message);
		return false;
	}
	return true;
}

/* ---- the paper's radial map, by hand ---------------------------------------- */

/* r_d = atan(2 r_u tan(w/2)) / w:
 * - r_u = 1/2 is a fixed point for every w: atan(tan(w/2)) / w = 1/2;
 * - w = pi/2, tan(w/2) = 1: r_u = sqrt3/2 -> atan(sqrt3) / (pi/2) =
 *   (pi/3) / (pi/2) = 2/3; r_u = 1/(2 sqrt3) -> atan(1/sqrt3) = pi/6 ->
 *   1/3; r_u = 1 -> atan 2 / (pi/2);
 * - w = 2pi/3, tan(w/2) = sqrt3: r_u = 1/6 -> atan(1/sqrt3) = pi/6 ->
 *   (pi/6) / (2pi/3) = 1/4; r_u = 1/(2 sqrt3) -> atan 1 = pi/4 -> 3/8;
 * - w = pi/3, tan(w/2) = 1/sqrt3: r_u = sqrt3/2 -> atan 1 = pi/4 ->
 *   3/4; r_u = 3/2 -> atan sqrt3 = pi/3 -> 1;
 * - w = 0.9, r_u = 1: atan(2 tan 0.45) / 0.9, with tan 0.45 =
 *   0.48305506561657837051, is 0.85351428417111786778 (30-digit
 *   arithmetic); the inverse at r_d = 1, tan 0.9 / (2 tan 0.45), is
 *   1.30436290523302475651. */
static void paper_values(void)
{
	const double s3 = sqrt(3.0);
	const double ws[] = {1e-6, 0.3, 0.9, 0.9259487501905697, PI / 2, 2.5, 3.1};
	for (size_t n = 0; n < sizeof ws / sizeof ws[0]; n++) {
		CHECK_NEAR(camera_fov_distort(ws[n], 0.5), 0.5, 1e-15);
		CHECK_NEAR(camera_fov_undistort(ws[n], 0.5), 0.5, 1e-15);
		CHECK(camera_fov_distort(ws[n], 0) == 0);
	}
	CHECK_NEAR(camera_fov_distort(PI / 2, s3 / 2), 2.0 / 3, 1e-15);
	CHECK_NEAR(camera_fov_distort(PI / 2, 1 / (2 * s3)), 1.0 / 3, 1e-15);
	CHECK_NEAR(camera_fov_distort(PI / 2, 1), atan(2.0) / (PI / 2), 1e-15);
	CHECK_NEAR(camera_fov_distort(2 * PI / 3, 1.0 / 6), 0.25, 1e-15);
	CHECK_NEAR(camera_fov_distort(2 * PI / 3, 1 / (2 * s3)), 0.375, 1e-15);
	CHECK_NEAR(camera_fov_distort(PI / 3, s3 / 2), 0.75, 1e-15);
	CHECK_NEAR(camera_fov_distort(PI / 3, 1.5), 1, 1e-15);
	CHECK_NEAR(camera_fov_distort(0.9, 1), 0.85351428417111786778, 1e-15);
	/* the inverse, r_u = tan(r_d w) / (2 tan(w/2)) */
	CHECK_NEAR(camera_fov_undistort(PI / 2, 2.0 / 3), s3 / 2, 1e-14);
	CHECK_NEAR(camera_fov_undistort(2 * PI / 3, 0.25), 1.0 / 6, 1e-15);
	CHECK_NEAR(camera_fov_undistort(PI / 3, 1), 1.5, 1e-14);
	CHECK_NEAR(camera_fov_undistort(0.9, 1), 1.30436290523302475651, 1e-14);
	/* the tan form ends at r_d w = pi/2 (90 degrees) */
	CHECK(isnan(camera_fov_undistort(PI / 2, 1)));
	CHECK(isnan(camera_fov_undistort(0.9, 2)));
	CHECK(isnan(camera_fov_undistort(0.9, -0.1)));
	/* the atan2 form: psi(theta) = atan2(2 tan(w/2) sin theta, cos theta);
	 * w = pi/2: psi(90) = pi/2, psi(180 - atan(sqrt3/2)) = atan2(sqrt3, -1)
	 * = 2pi/3 */
	CHECK_NEAR(camera_fov_psi(2, PI / 2), PI / 2, 1e-15);
	CHECK_NEAR(camera_fov_psi(2, PI - atan(s3 / 2)), 2 * PI / 3, 1e-15);
	CHECK_NEAR(camera_fov_psi(2, PI), PI, 1e-15);
}

/* The camera: fx 400, fy 300, (cx, cy) = (320, 240), w = pi/2.
 * - (3, 4, 10): r_u = 1/2, so r_d = 1/2 along (0.6, 0.8):
 *   (320 + 400 0.5 0.6, 240 + 300 0.5 0.8) = (440, 360);
 * - (1, 0, 0), 90 degrees: psi = atan2(2, 0) = pi/2, r_d = 1: (720, 240);
 * - (0.6 sqrt3, 0.8 sqrt3, -2), 139.1 degrees: psi = atan2(2 sqrt3, -2)
 *   = 2pi/3, r_d = 4/3: (320 + 400 (4/3) 0.6, 240 + 300 (4/3) 0.8) =
 *   (640, 560);
 * - (0, -1, -2 sqrt3), 163.9 degrees: psi = atan2(-2, -2 sqrt3) along
 *   -y, |psi| = 5pi/6, r_d = 5/3: (320, 240 - 300 (5/3)) = (320, -260). */
static void expect_scaled(const struct camera *cam, struct vec3 dir, double scale, double wx,
			  double wy)
{
	double px = NAN, py = NAN;
	CHECK(M.project(cam, v3_scale(dir, scale), &px, &py));
	CHECK_NEAR(px, wx, 1e-10);
	CHECK_NEAR(py, wy, 1e-10);
	struct vec3 back = v3(NAN, NAN, NAN);
	if (CHECK(M.unproject(cam, wx, wy, &back)))
		CHECK_NEAR(v3_angle(back, dir), 0, 1e-13);
}

static void expect(const struct camera *cam, struct vec3 dir, double wx, double wy)
{
	expect_scaled(cam, dir, 1, wx, wy);
}

static void camera_values(void)
{
	struct camera cam;
	const double s3 = sqrt(3.0);
	if (!make_fov(&cam, fov_desc(PI / 2, 400, 300, 320, 240, 0, SRT_CIRCLE_INSCRIBED),
		      640, 480))
		return;
	expect(&cam, v3(3, 4, 10), 440, 360);
	expect(&cam, v3(1, 0, 0), 720, 240);
	expect(&cam, v3(0.6 * s3, 0.8 * s3, -2), 640, 560);
	expect(&cam, v3(0, -1, -2 * s3), 320, -260);
	expect(&cam, v3(0, 0, 1), 320, 240);
	/* any length */
	expect_scaled(&cam, v3(3, 4, 10), 1e-200, 440, 360);
	expect_scaled(&cam, v3(3, 4, 10), 1e200, 440, 360);
	/* the whole open field: straight back has no single image point */
	CHECK_NEAR(cam.theta_max, PI, 1e-15);
	CHECK(cam.theta_max < PI);
	CHECK_NEAR(cam.radius_max, 2, 1e-15); /* pi / w */
}

/* f from the field: fov 180 on 640 x 480 inscribed puts 90 degrees on
 * R = 240 px: r_d(90) = pi / (2 w), f = 480 w / pi; w = 0.9: 137.5099...
 * fov 240, w = pi/2 on a 300 x 300 diagonal circle: psi(120) =
 * atan2(2 sin 120, cos 120) = atan2(sqrt3, -1/2), r_d = psi / (pi/2),
 * R = 150 sqrt2. */
static void derived_focal(void)
{
	struct camera cam;
	if (make_fov(&cam, fov_desc(0.9, 0, 0, 0, 0, 0, SRT_CIRCLE_INSCRIBED), 640, 480)) {
		CHECK_NEAR(cam.fx, 480 * 0.9 / PI, 1e-12);
		CHECK(cam.fy == cam.fx);
		CHECK(cam.cx == 320 && cam.cy == 240);
		CHECK_NEAR(cam.theta_max, PI / 2, 1e-15);
		double px, py;
		CHECK(M.project(&cam, v3(0, -1, 0), &px, &py)); /* up: the circle's top */
		CHECK_NEAR(px, 320, 1e-12);
		CHECK_NEAR(py, 0, 1e-12);
		CHECK(!M.project(&cam, v3(0, -1, -1e-9), &px, &py)); /* just behind */
	}
	if (make_fov(&cam, fov_desc(PI / 2, 0, 0, 0, 0, 240, SRT_CIRCLE_DIAGONAL), 300, 300)) {
		double rd = atan2(sqrt(3.0), -0.5) / (PI / 2);
		CHECK_NEAR(cam.fx, 150 * sqrt(2.0) / rd, 1e-10);
		CHECK_NEAR(cam.radius_max, rd, 1e-15);
		double px, py; /* 120 degrees, towards the image's bottom-right corner */
		CHECK(M.project(&cam, v3(sin(2 * PI / 3) / sqrt(2.0), sin(2 * PI / 3) / sqrt(2.0),
					 cos(2 * PI / 3)), &px, &py));
		CHECK_NEAR(px, 300, 1e-9);
		CHECK_NEAR(py, 300, 1e-9);
	}
}

/* ---- basalt's and Kalibr's formulas ------------------------------------------ */

/* basalt's FovCamera, as its documentation states it (pixel centres at
 * integers):
 *     project:   r_u = sqrt(x^2 + y^2), r_d = atan2(2 r_u tan(w/2), z) / w,
 *                u = fx r_d x / r_u + cx, v alike;
 *     unproject: m = ((u - cx)/fx, (v - cy)/fy), r_d = |m|,
 *                d = norm(m sin(r_d w) / (2 r_d tan(w/2)), cos(r_d w)).
 * Kalibr's pinhole-fov: (x/z, y/z) distorted by r_d / r_u with the paper's
 * r_d, defined for z > 0. Compared over random directions and pixels,
 * for basalt's EuRoC calibration and a strong lens. */
static void basalt_and_kalibr(void)
{
	struct {
		double w, fx, fy, cx, cy;
		int width, height;
	} sets[] = {
		/* basalt's FovCamera::getTestProjections (EuRoC), OpenCV's cx, cy */
		{0.9259487501905697, 379.045, 379.008, 505.512, 509.969, 752, 480},
		{2.4, 150, 160, 200.25, 199.5, 400, 400},
	};
	struct test_rng rng = {4242};
	for (size_t n = 0; n < sizeof sets / sizeof sets[0]; n++) {
		struct camera cam;
		/* sewerrt's principal point is OpenCV's + 0.5 */
		if (!make_fov(&cam, fov_desc(sets[n].w, sets[n].fx, sets[n].fy, sets[n].cx + 0.5,
					     sets[n].cy + 0.5, 0, SRT_CIRCLE_INSCRIBED),
			      sets[n].width, sets[n].height))
			continue;
		double w = sets[n].w, tw = tan(w / 2), worst_b = 0, worst_k = 0, worst_u = 0;
		int compared = 0, kalibr = 0;
		for (int s = 0; s < 5000; s++) {
			double z = 2 * test_rand(&rng) - 1, phi = 2 * PI * test_rand(&rng);
			double rr = sqrt(fmax(0.0, 1 - z * z));
			struct vec3 d = v3_scale(v3(rr * cos(phi), rr * sin(phi), z),
						 0.1 + 10 * test_rand(&rng));
			double px, py;
			if (!M.project(&cam, d, &px, &py))
				continue;
			compared++;
			double ru = hypot(d.x, d.y);
			double rd = atan2(2 * ru * tw, d.z) / w;
			double ub = sets[n].fx * rd * d.x / ru + sets[n].cx;
			double vb = sets[n].fy * rd * d.y / ru + sets[n].cy;
			worst_b = fmax(worst_b, fmax(fabs(px - 0.5 - ub), fabs(py - 0.5 - vb)));
			if (d.z > 0) {
				double xn = d.x / d.z, yn = d.y / d.z, run = hypot(xn, yn);
				double f = atan(run * 2 * tw) / w / run;
				double uk = sets[n].fx * xn * f + sets[n].cx;
				double vk = sets[n].fy * yn * f + sets[n].cy;
				worst_k = fmax(worst_k, fmax(fabs(px - 0.5 - uk), fabs(py - 0.5 - vk)));
				kalibr++;
			}
			/* basalt's unprojection of basalt's pixel */
			double mx = (ub - sets[n].cx) / sets[n].fx, my = (vb - sets[n].cy) / sets[n].fy;
			double r = hypot(mx, my);
			double k = sin(r * w) / (2 * r * tw);
			struct vec3 db = v3(mx * k, my * k, cos(r * w)), ours;
			if (CHECK(M.unproject(&cam, ub + 0.5, vb + 0.5, &ours)))
				worst_u = fmax(worst_u, v3_angle(ours, db));
		}
		if (!CHECK(compared > 2000) || !CHECK(kalibr > 1000) || !CHECK(worst_b <= 1e-9) ||
		    !CHECK(worst_k <= 1e-9) || !CHECK(worst_u <= 1e-12))
			fprintf(stderr,
				"    w %g: %d compared (%d in front), worst basalt %g px, "
				"Kalibr %g px, unproject %g rad\n",
				w, compared, kalibr, worst_b, worst_k, worst_u);
	}
}

/* ---- round trips ----------------------------------------------------------- */

struct fov_case {
	const char *name;
	struct srt_camera_desc d;
	int w, h;
};

static int fov_cases(struct fov_case *out)
{
	int n = 0;
	out[n++] = (struct fov_case){"default w 0.9, fov 180",
				     fov_desc(0.9, 0, 0, 0, 0, 0, SRT_CIRCLE_INSCRIBED), 640, 480};
	out[n++] = (struct fov_case){"basalt EuRoC, whole field",
				     fov_desc(0.9259487501905697, 379.045, 379.008, 506.012,
					      510.469, 0, SRT_CIRCLE_INSCRIBED),
				     752, 480};
	out[n++] = (struct fov_case){"strong w 2.5, fov 300, diagonal",
				     fov_desc(2.5, 0, 0, 0, 0, 300, SRT_CIRCLE_DIAGONAL), 400, 400};
	out[n++] = (struct fov_case){"mild w 0.3, fx fy, fov 120",
				     fov_desc(0.3, 300, 310, 250.5, 180.25, 120,
					      SRT_CIRCLE_INSCRIBED),
				     500, 400};
	out[n++] = (struct fov_case){"w 3.1 near pi, whole field",
				     fov_desc(3.1, 100, 100, 0, 0, 0, SRT_CIRCLE_INSCRIBED), 400,
				     300};
	out[n++] = (struct fov_case){"near pinhole w 1e-3, whole field",
				     fov_desc(1e-3, 120, 120, 0, 0, 0, SRT_CIRCLE_INSCRIBED), 400,
				     400};
	out[n++] = (struct fov_case){"near pinhole w 1e-6, fov 170 fill width",
				     fov_desc(1e-6, 0, 0, 0, 0, 170, SRT_CIRCLE_FILL_WIDTH), 400,
				     300};
	return n;
}

/* >= 4000 directions the camera sees, uniform on the sphere, to a pixel
 * and back to within 1e-9 rad. */
static void round_trip_direction(void)
{
	struct fov_case cases[8];
	int n = fov_cases(cases);
	struct test_rng rng = {90210};
	for (int c = 0; c < n; c++) {
		struct camera cam;
		if (!make_fov(&cam, cases[c].d, cases[c].w, cases[c].h))
			continue;
		int seen = 0, bad = 0, behind = 0;
		double worst = 0;
		for (int s = 0; s < 400000 && seen < 4000; s++) {
			double z = 2 * test_rand(&rng) - 1, phi = 2 * PI * test_rand(&rng);
			double rr = sqrt(fmax(0.0, 1 - z * z));
			struct vec3 d = v3(rr * cos(phi), rr * sin(phi), z), back;
			double px, py;
			if (!M.project(&cam, d, &px, &py))
				continue;
			seen++;
			behind += z < 0;
			double e = M.unproject(&cam, px, py, &back) && v3_finite(back)
					   ? v3_angle(back, d)
					   : INFINITY;
			worst = fmax(worst, e);
			bad += !(e <= 1e-9);
		}
		bool wide = cam.theta_max > PI / 2 + 0.1;
		if (!CHECK(seen == 4000) || !CHECK(bad == 0) || (wide && !CHECK(behind > 500)))
			fprintf(stderr, "    %s: %d seen (%d behind), %d off, worst %g rad\n",
				cases[c].name, seen, behind, bad, worst);
	}
}

/* >= 4000 pixels with a ray, uniform over the image, to a direction and
 * back to within 1e-6 px; every pixel inside the image circle has one. */
static void round_trip_pixel(void)
{
	struct fov_case cases[8];
	int n = fov_cases(cases);
	struct test_rng rng = {31337};
	for (int c = 0; c < n; c++) {
		struct camera cam;
		if (!make_fov(&cam, cases[c].d, cases[c].w, cases[c].h))
			continue;
		int valid = 0, bad = 0, missing = 0;
		double worst = 0;
		for (int s = 0; s < 400000 && valid < 4000; s++) {
			double px = test_rand(&rng) * cam.width, py = test_rand(&rng) * cam.height;
			double rd = hypot((px - cam.cx) / cam.fx, (py - cam.cy) / cam.fy);
			struct vec3 d;
			if (!M.unproject(&cam, px, py, &d)) {
				/* no ray only outside (or on) the circle */
				missing += rd < cam.radius_max * (1 - 1e-12);
				continue;
			}
			valid++;
			double qx = NAN, qy = NAN;
			double e = v3_finite(d) && M.project(&cam, d, &qx, &qy)
					   ? fmax(fabs(qx - px), fabs(qy - py))
					   : INFINITY;
			worst = fmax(worst, e);
			bad += !(e <= 1e-6);
		}
		if (!CHECK(valid == 4000) || !CHECK(bad == 0) || !CHECK(missing == 0))
			fprintf(stderr, "    %s: %d valid, %d off, %d missing, worst %g px\n",
				cases[c].name, valid, bad, missing, worst);
	}
}

/* ---- edges --------------------------------------------------------------------- */

/* fov 200 (theta_max 100 degrees): 99.999 seen, 100.001 not; the image
 * circle r_d(100) is the last radius with a ray. */
static void field_limit(void)
{
	struct camera cam;
	if (!make_fov(&cam, fov_desc(1.2, 200, 200, 0, 0, 200, SRT_CIRCLE_INSCRIBED), 800,
		      800))
		return;
	double px, py, t_in = (100 - 1e-3) * PI / 180, t_out = (100 + 1e-3) * PI / 180;
	CHECK(M.project(&cam, v3(sin(t_in), 0, cos(t_in)), &px, &py));
	CHECK(!M.project(&cam, v3(0, sin(t_out), cos(t_out)), &px, &py));
	CHECK(!M.project(&cam, v3(0, 0, -1), &px, &py));
	double rd = camera_fov_psi(2 * tan(0.6), 100 * PI / 180) / 1.2;
	CHECK_NEAR(cam.radius_max, rd, 1e-15);
	struct vec3 d;
	CHECK(M.unproject(&cam, 400 + 200 * rd * (1 - 1e-9), 400, &d));
	CHECK_NEAR(camera_theta_of(d), 100 * PI / 180, 1e-6);
	CHECK(!M.unproject(&cam, 400 + 200 * rd * (1 + 1e-9), 400, &d));
	CHECK(!M.unproject(&cam, 400, 400 - 200 * rd * 1.01, &d));
	/* bad input */
	CHECK(!M.project(&cam, v3(0, 0, 0), &px, &py));
	CHECK(!M.project(&cam, v3(NAN, 0, 1), &px, &py));
	CHECK(!M.project(&cam, v3(INFINITY, 0, 1), &px, &py));
	CHECK(!M.unproject(&cam, NAN, 400, &d));
	CHECK(!M.unproject(&cam, 400, INFINITY, &d));
}

/* The whole field: everything but straight back, which would be the
 * whole circle r_d = pi / w. Directions a hair off it are seen, at the
 * rim, and come back. */
static void straight_back(void)
{
	struct camera cam;
	if (!make_fov(&cam, fov_desc(0.9, 100, 100, 0, 0, 0, SRT_CIRCLE_INSCRIBED), 400, 400))
		return;
	double px, py;
	CHECK(!M.project(&cam, v3(0, 0, -1), &px, &py));
	struct vec3 d = v3(1e-6, -2e-6, -1), back;
	if (CHECK(M.project(&cam, d, &px, &py))) {
		/* r_d = (pi - 2 tan(0.45) |lateral| + ...) / w, just inside pi / w */
		double rd = hypot(px - 200, py - 200) / 100;
		CHECK(rd < PI / 0.9);
		CHECK_NEAR(rd, (PI - 2 * tan(0.45) * sqrt(5e-12)) / 0.9, 1e-12);
		CHECK(M.unproject(&cam, px, py, &back));
		CHECK_NEAR(v3_angle(back, d), 0, 1e-9);
	}
	/* the rim itself, r_d = pi / w, has no ray */
	CHECK(!M.unproject(&cam, 200 + 100 * PI / 0.9, 200, &back));
}

/* Small radii keep full relative precision. With the principal point at
 * 0 (set after set-up, so that pixel offsets are not rounded against
 * cx), r_d = atan(t2 r_u) / w = (t2 / w) r_u (1 - (t2 r_u)^2 / 3 + ...)
 * and r_u = tan(w r_d) / t2 = (w / t2) r_d (1 + (w r_d)^2 / 3 + ...),
 * t2 = 2 tan(0.45) = 0.96611013123315674102 at w = 0.9; the next terms
 * are below 1e-19 relative for r <= 1e-5. */
static void small_radii(void)
{
	struct camera cam;
	if (!make_fov(&cam, fov_desc(0.9, 500, 500, 320, 240, 0, SRT_CIRCLE_INSCRIBED), 640,
		      480))
		return;
	cam.cx = cam.cy = 0;
	const double t2 = 0.96611013123315674102, slope = t2 / 0.9;
	const double us[] = {1e-5, 1e-9, 1e-13, 1e-200};
	for (size_t n = 0; n < sizeof us / sizeof us[0]; n++) {
		double u = us[n], px, py;
		struct vec3 d;
		if (CHECK(M.project(&cam, v3(u, 0, 1), &px, &py))) {
			double want = 500 * slope * u * (1 - t2 * t2 * u * u / 3);
			CHECK_NEAR(px / want, 1, 1e-15);
			CHECK(py == 0);
		}
		/* pixel offset 500 u: r_d = u */
		if (CHECK(M.unproject(&cam, 0, 500 * u, &d))) {
			double want = u / slope * (1 + 0.81 * u * u / 3);
			CHECK(d.x == 0);
			CHECK_NEAR(d.y / d.z / want, 1, 1e-15);
		}
	}
	cam.cx = 320, cam.cy = 240;
	struct vec3 d;
	if (CHECK(M.unproject(&cam, 320, 240, &d)))
		CHECK(d.x == 0 && d.y == 0 && d.z > 0);
	/* the near-pinhole limit: w = 1e-8, r_d = r_u to 1e-15 in front */
	if (make_fov(&cam, fov_desc(1e-8, 500, 500, 320, 240, 150, SRT_CIRCLE_INSCRIBED), 640,
		     480)) {
		double px, py;
		CHECK(M.project(&cam, v3(0.3, 0.4, 1), &px, &py));
		CHECK_NEAR(px, 320 + 500 * 0.3, 1e-9);
		CHECK_NEAR(py, 240 + 500 * 0.4, 1e-9);
		CHECK(M.unproject(&cam, 320 + 500 * 0.3, 240 + 500 * 0.4, &d));
		CHECK_NEAR(d.x / d.z, 0.3, 1e-12);
		CHECK_NEAR(d.y / d.z, 0.4, 1e-12);
	}
}

/* ---- set-up errors ------------------------------------------------------------ */

/* Through camera_init: the registry's range check from the table, then
 * the model's set-up. */
static void expect_refused(struct srt_camera_desc d, const char *field)
{
	struct camera cam;
	struct srt_error err = {.code = SRT_OK};
	bool ok = camera_init(&cam, &d, 640, 480, &err);
	if (!CHECK(!ok) || !CHECK(!strcmp(err.field, field)) ||
	    !CHECK(strncmp(err.message, field, strlen(field)) == 0))
		fprintf(stderr, "    want field %s: got \"%s\" (%s)\n", field, err.field,
			err.message);
}

static void setup_errors(void)
{
	expect_refused(fov_desc(0, 0, 0, 0, 0, 0, 0), "w");
	expect_refused(fov_desc(PI, 0, 0, 0, 0, 0, 0), "w");
	expect_refused(fov_desc(-0.5, 0, 0, 0, 0, 0, 0), "w");
	expect_refused(fov_desc(NAN, 0, 0, 0, 0, 0, 0), "w");
	expect_refused(fov_desc(INFINITY, 0, 0, 0, 0, 0, 0), "w");
	expect_refused(fov_desc(0.9, 0, 0, 0, 0, 360, 0), "fov");
	expect_refused(fov_desc(0.9, 0, 0, 0, 0, -1, 0), "fov");
	expect_refused(fov_desc(0.9, 300, 300, 0, 0, 400, 0), "fov");
	expect_refused(fov_desc(0.9, -1, 0, 0, 0, 0, 0), "fx");
	expect_refused(fov_desc(0.9, 0, 100, 0, 0, 0, 0), "fy");
	expect_refused(fov_desc(0.9, 100, 100, NAN, 0, 0, 0), "cx");
	expect_refused(fov_desc(0.9, 0, 0, 0, 0, 0, (enum srt_image_circle)7), "circle");
	/* the limits themselves are fine */
	struct camera cam;
	struct srt_error err;
	struct srt_camera_desc d = fov_desc(3.14159, 0, 0, 0, 0, 359.9, 0);
	CHECK(camera_init(&cam, &d, 640, 480, &err));
	d = fov_desc(1e-9, 0, 0, 0, 0, 0, 0);
	CHECK(camera_init(&cam, &d, 640, 480, &err));
	/* the set-up called on its own still refuses w out of range, and
	 * says why 0 is */
	d = fov_desc(0, 0, 0, 0, 0, 0, 0);
	CHECK(!setup_fov(&cam, &d, 640, 480, &err));
	CHECK(!strcmp(err.field, "w"));
	CHECK(strstr(err.message, "pinhole") != NULL);
	d = fov_desc(4, 0, 0, 0, 0, 0, 0);
	CHECK(!setup_fov(&cam, &d, 640, 480, &err));
	CHECK(!strcmp(err.field, "w"));
}

/* ---- the descriptor and the camera file ------------------------------------------- */

static const struct srt_camera_param *param(const char *key)
{
	for (int n = 0; n < M.nparams; n++)
		if (!strcmp(M.params[n].key, key))
			return &M.params[n];
	return NULL;
}

static void descriptor(void)
{
	CHECK(M.kind == SRT_CAMERA_PINHOLE_FOV);
	CHECK(!strcmp(M.name, "pinhole_fov"));
	CHECK(!strcmp(M.aliases[0], "devernay_faugeras"));
	CHECK(!strcmp(M.aliases[1], "pinhole-fov"));
	CHECK(M.aliases[2] == NULL);
	const struct srt_camera_param *w = param("w");
	if (CHECK(w != NULL)) {
		CHECK(!strcmp(w->group, "distortion"));
		CHECK(w->offset == offsetof(struct srt_camera_desc, params[0]));
		CHECK(w->def == 0.9);
		CHECK(w->min == 0 && w->min_open && w->max_open);
		CHECK_NEAR(w->max, PI, 1e-15);
	}
	const char *intr[] = {"fx", "fy", "cx", "cy"};
	const size_t offs[] = {offsetof(struct srt_camera_desc, fx),
			       offsetof(struct srt_camera_desc, fy),
			       offsetof(struct srt_camera_desc, cx),
			       offsetof(struct srt_camera_desc, cy)};
	for (int n = 0; n < 4; n++) {
		const struct srt_camera_param *p = param(intr[n]);
		if (CHECK(p != NULL))
			CHECK(!strcmp(p->group, "intrinsics") && p->offset == offs[n]);
	}
	const struct srt_camera_param *f = param("fov");
	if (CHECK(f != NULL))
		CHECK(f->offset == offsetof(struct srt_camera_desc, fov_deg) && f->max == 360);
	const struct srt_camera_param *c = param("circle");
	if (CHECK(c != NULL))
		CHECK(c->type == SRT_PARAM_CHOICE && c->nchoices == 3 &&
		      !strcmp(c->choices[2], "diagonal"));
}

static double num(const cJSON *o, const char *key)
{
	const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
	return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static void camera_file_block(void)
{
	struct camera cam;
	if (!make_fov(&cam, fov_desc(0.9259487501905697, 379.045, 379.008, 506.012, 510.469,
				     200, SRT_CIRCLE_INSCRIBED),
		      752, 480))
		return;
	cJSON *root = cJSON_CreateObject(), *s = cJSON_CreateObject();
	struct srt_camera_desc d = {0};
	M.export_json(&cam, &d, root, s);
	const cJSON *in = cJSON_GetObjectItemCaseSensitive(root, "intrinsics");
	CHECK_NEAR(num(in, "fx"), 379.045, 1e-12);
	CHECK_NEAR(num(in, "cx"), 505.512, 1e-12); /* OpenCV's */
	CHECK_NEAR(num(in, "cy"), 509.969, 1e-12);
	const cJSON *dc = cJSON_GetObjectItemCaseSensitive(root, "dist_coeffs");
	CHECK(cJSON_GetArraySize(dc) == 1);
	CHECK(cJSON_GetArrayItem(dc, 0) &&
	      cJSON_GetArrayItem(dc, 0)->valuedouble == 0.9259487501905697);
	CHECK(!strcmp(cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(root,
									     "distortion_model")),
		      "fov"));
	CHECK_NEAR(num(root, "fov_deg"), 200, 1e-9);
	const cJSON *k = cJSON_GetObjectItemCaseSensitive(root, "kalibr");
	const cJSON *ki = cJSON_GetObjectItemCaseSensitive(k, "intrinsics");
	CHECK(cJSON_GetArraySize(ki) == 4);
	CHECK_NEAR(cJSON_GetArrayItem(ki, 1)->valuedouble, 379.008, 1e-12);
	CHECK_NEAR(cJSON_GetArrayItem(ki, 2)->valuedouble, 505.512, 1e-12);
	const cJSON *b = cJSON_GetObjectItemCaseSensitive(
		cJSON_GetObjectItemCaseSensitive(root, "basalt"), "intrinsics");
	CHECK(num(b, "w") == 0.9259487501905697);
	CHECK_NEAR(num(b, "cy"), 509.969, 1e-12);
	const cJSON *circ = cJSON_GetObjectItemCaseSensitive(root, "image_circle");
	CHECK_NEAR(num(circ, "radius_px"),
		   379.045 * camera_fov_psi(2 * tan(0.9259487501905697 / 2), 100 * PI / 180) /
			   0.9259487501905697,
		   1e-9);
	cJSON_Delete(root);
	cJSON_Delete(s);
}

/* ---- through the public API (the registry) ---------------------------------------- */

static struct srt_camera_desc public_desc(double w, double fov)
{
	struct srt_camera_desc d = {.position = {3, -2, 7}, .look_at = {4, 1, 5},
				    .up = {0, 0, 1}};
	srt_camera_desc_reset(&d, SRT_CAMERA_PINHOLE_FOV);
	struct srt_error err;
	CHECK(srt_camera_desc_set(&d, "w", &w, 1, &err));
	CHECK(srt_camera_desc_set(&d, "fov", &fov, 1, &err));
	return d;
}

static void public_registry(void)
{
	enum srt_camera_kind k = SRT_CAMERA_PLAIN;
	CHECK(srt_camera_model_find("pinhole_fov", &k) && k == SRT_CAMERA_PINHOLE_FOV);
	k = SRT_CAMERA_PLAIN;
	CHECK(srt_camera_model_find("pinhole-fov", &k) && k == SRT_CAMERA_PINHOLE_FOV);
	k = SRT_CAMERA_PLAIN;
	CHECK(srt_camera_model_find("devernay_faugeras", &k) && k == SRT_CAMERA_PINHOLE_FOV);
	/* "fov" is a key, not this model's name */
	k = SRT_CAMERA_PLAIN;
	CHECK(!srt_camera_model_find("fov", &k) || k != SRT_CAMERA_PINHOLE_FOV);
	CHECK(!strcmp(srt_camera_model_name(SRT_CAMERA_PINHOLE_FOV), "pinhole_fov"));
	const struct srt_camera_param *p =
		srt_camera_model_find_param(SRT_CAMERA_PINHOLE_FOV, "distortion.w");
	CHECK(p && p->offset == offsetof(struct srt_camera_desc, params[0]));
	struct srt_camera_desc d = {.look_at = {0, 0, -1}, .up = {0, 1, 0}};
	srt_camera_desc_reset(&d, SRT_CAMERA_PINHOLE_FOV);
	double w = 0;
	CHECK(srt_camera_desc_get(&d, "w", &w, 1) == 1 && w == 0.9);
	CHECK(d.kind == SRT_CAMERA_PINHOLE_FOV && d.params[0] == 0.9);
	/* refused at creation, naming the field */
	double bad = 3.5;
	struct srt_error err;
	CHECK(srt_camera_desc_set(&d, "w", &bad, 1, &err));
	struct srt_camera *cam = srt_camera_create(&d, 64, 48, &err);
	CHECK(d.look_at.z == -1); /* the pose was kept */
	CHECK(cam == NULL);
	CHECK(!strcmp(err.field, "w"));
	CHECK(strstr(err.message, "camera: w:") == err.message);
	srt_camera_destroy(cam);
}

/* A rotated camera, placed off the origin: pixel -> ray -> point ->
 * pixel within 1e-6 px, world direction -> pixel -> ray within 1e-9 rad. */
static void public_round_trips(void)
{
	struct srt_camera_desc d = public_desc(1.4, 250);
	struct srt_error err;
	struct srt_camera *cam = srt_camera_create(&d, 320, 240, &err);
	if (!CHECK(cam != NULL)) {
		fprintf(stderr, "    %s\n", err.message);
		return;
	}
	struct test_rng rng = {5150};
	int valid = 0, bad = 0, seen = 0, behind = 0, bad_dir = 0;
	double worst = 0, worst_dir = 0;
	for (int s = 0; s < 100000 && valid < 4000; s++) {
		double px = test_rand(&rng) * 320, py = test_rand(&rng) * 240;
		struct srt_vec3 o, dir;
		if (!srt_camera_ray(cam, px, py, 0.5, 0.5, &o, &dir))
			continue;
		valid++;
		double t = pow(10.0, 3 * test_rand(&rng) - 0.5), qx = NAN, qy = NAN;
		struct srt_vec3 q = {o.x + t * dir.x, o.y + t * dir.y, o.z + t * dir.z};
		double e = srt_camera_project(cam, q, &qx, &qy) ? fmax(fabs(qx - px), fabs(qy - py))
							       : INFINITY;
		worst = fmax(worst, e);
		bad += !(e <= 1e-6);
	}
	struct vec3 fwd = v3_norm(v3(1, 3, -2));
	for (int s = 0; s < 100000 && seen < 4000; s++) {
		double z = 2 * test_rand(&rng) - 1, phi = 2 * PI * test_rand(&rng);
		double rr = sqrt(fmax(0.0, 1 - z * z));
		struct vec3 u = v3(rr * cos(phi), rr * sin(phi), z);
		double t = pow(10.0, 2 * test_rand(&rng) - 0.5), px, py;
		struct srt_vec3 p = {3 + t * u.x, -2 + t * u.y, 7 + t * u.z}, o, dir;
		if (!srt_camera_project(cam, p, &px, &py))
			continue;
		seen++;
		behind += v3_dot(u, fwd) < 0;
		double e = srt_camera_ray(cam, px, py, 0.5, 0.5, &o, &dir)
				   ? v3_angle(v3(dir.x, dir.y, dir.z), u)
				   : INFINITY;
		worst_dir = fmax(worst_dir, e);
		bad_dir += !(e <= 1e-9);
	}
	if (!CHECK(valid == 4000) || !CHECK(bad == 0) || !CHECK(seen == 4000) ||
	    !CHECK(bad_dir == 0) || !CHECK(behind > 500))
		fprintf(stderr,
			"    %d pixels, %d off (worst %g px); %d directions (%d behind), "
			"%d off (worst %g rad)\n",
			valid, bad, worst, seen, behind, bad_dir, worst_dir);
	srt_camera_destroy(cam);
}

/* Ground truth: the default scene through the FOV camera; every pixel
 * centre's first hit projects back onto that pixel centre. */
static void public_ground_truth(void)
{
	struct srt_scene *s = srt_scene_create_default(NULL);
	if (!CHECK(s != NULL))
		return;
	CHECK(srt_scene_commit(s, NULL));
	const double ws[] = {0.9, 2.2};
	const double fovs[] = {0, 230};
	for (int m = 0; m < 2; m++) {
		struct srt_camera_desc d = {.position = {0, 2.5, 7}, .look_at = {0, 1, 0},
					    .up = {0, 1, 0}};
		srt_camera_desc_reset(&d, SRT_CAMERA_PINHOLE_FOV);
		struct srt_error e;
		CHECK(srt_camera_desc_set(&d, "w", &ws[m], 1, &e));
		CHECK(srt_camera_desc_set(&d, "fov", &fovs[m], 1, &e));
		/* fov 180 on 64 x 48 inscribed: the circle of radius 24 holds
		 * pi 24^2 = 1810 of the 3072 pixel centres */
		struct reprojection r;
		if (test_reprojection(s, &d, 64, 48, &r) &&
		    (!CHECK(r.hits > 300 && r.worst <= 1e-6) ||
		     (m == 0 && !CHECK(abs(r.rays - 1810) < 40))))
			fprintf(stderr, "    w %g: %d rays, %d hits, worst %.3g px\n", ws[m], r.rays,
				r.hits, r.worst);
	}
	srt_scene_destroy(s);
}

static const cJSON *item(const cJSON *o, const char *key)
{
	return cJSON_GetObjectItemCaseSensitive(o, key);
}

/* The camera file, written and read back. */
static void public_camera_file(void)
{
	struct srt_camera_desc d = public_desc(0.9259487501905697, 0);
	d.fx = 379.045, d.fy = 379.008, d.cx = 506.012, d.cy = 510.469;
	struct srt_error err;
	struct srt_camera *cam = srt_camera_create(&d, 752, 480, &err);
	if (!CHECK(cam != NULL))
		return;
	char path[512];
	snprintf(path, sizeof path, "%s/pinhole_fov_camera.json", test_build_dir());
	CHECK(srt_camera_write_json(cam, path, &err));
	srt_camera_destroy(cam);
	FILE *f = fopen(path, "rb");
	if (!CHECK(f != NULL))
		return;
	char buf[16384];
	size_t n = fread(buf, 1, sizeof buf - 1, f);
	fclose(f);
	unlink(path);
	buf[n] = 0;
	cJSON *root = cJSON_Parse(buf);
	if (!CHECK(root != NULL))
		return;
	CHECK(!strcmp(cJSON_GetStringValue(item(root, "model")), "pinhole_fov"));
	CHECK(num(root, "image_width") == 752 && num(root, "image_height") == 480);
	CHECK_NEAR(num(item(root, "intrinsics"), "cx"), 505.512, 1e-12);
	CHECK_NEAR(num(item(root, "intrinsics"), "fy"), 379.008, 1e-12);
	CHECK(!strcmp(cJSON_GetStringValue(item(root, "distortion_model")), "fov"));
	CHECK(cJSON_GetArrayItem(item(root, "dist_coeffs"), 0)->valuedouble ==
	      0.9259487501905697);
	CHECK(num(item(item(root, "basalt"), "intrinsics"), "w") == 0.9259487501905697);
	CHECK(!strcmp(cJSON_GetStringValue(item(item(root, "kalibr"), "distortion_model")),
		      "fov"));
	/* fx given, fov 0: the whole open field, 180 degrees from the axis */
	CHECK_NEAR(num(root, "max_theta_deg"), 180, 1e-9);
	CHECK_NEAR(num(root, "fov_deg"), 360, 1e-9);
	CHECK(cJSON_IsObject(item(root, "extrinsics")));
	cJSON_Delete(root);
}

static struct srt_scene *load_text(const char *json, struct srt_error *err)
{
	*err = (struct srt_error){.code = SRT_OK};
	return srt_scene_load_json(json, strlen(json), "t.json", ".", err);
}

/* Scene files: "type" by name or alias, w in the distortion group, the
 * other keys of the vision models; bad values and foreign keys refused
 * with their JSON path. */
static void public_scene_file(void)
{
	struct srt_error err;
	struct srt_scene *s = load_text(
		"{\"camera\": {\"type\": \"pinhole-fov\", \"fov\": 200, \"circle\": \"diagonal\", "
		"\"intrinsics\": {\"cx\": 30.5}, \"distortion\": {\"w\": 1.25}}}",
		&err);
	if (CHECK(s != NULL)) {
		struct srt_camera_desc d = srt_scene_camera(s);
		CHECK(d.kind == SRT_CAMERA_PINHOLE_FOV);
		CHECK(d.params[0] == 1.25);
		CHECK(d.fov_deg == 200 && d.circle == SRT_CIRCLE_DIAGONAL && d.cx == 30.5);
		srt_scene_destroy(s);
	} else {
		fprintf(stderr, "    %s\n", err.message);
	}
	/* left out: the table's default */
	s = load_text("{\"camera\": {\"type\": \"devernay_faugeras\"}}", &err);
	if (CHECK(s != NULL)) {
		CHECK(srt_scene_camera(s).params[0] == 0.9);
		srt_scene_destroy(s);
	}
	const struct {
		const char *json, *want;
	} bad[] = {
		{"{\"camera\": {\"type\": \"pinhole_fov\", \"distortion\": {\"w\": 0}}}",
		 "camera.distortion.w: must be in (0, 3.14159265), got 0"},
		{"{\"camera\": {\"type\": \"pinhole_fov\", \"distortion\": {\"w\": 3.2}}}",
		 "camera.distortion.w:"},
		{"{\"camera\": {\"type\": \"pinhole_fov\", \"distortion\": {\"k1\": 0.1}}}",
		 "camera.distortion.k1:"},
		{"{\"camera\": {\"type\": \"pinhole_fov\", \"fov\": 360}}", "camera.fov:"},
		{"{\"camera\": {\"type\": \"pinhole_fov\", \"alpha\": 0.5}}", "camera.alpha:"},
		{"{\"camera\": {\"type\": \"spherical\"}}",
		 "cylindrical, pinhole_fov, devernay_faugeras, pinhole-fov"},
	};
	for (size_t n = 0; n < sizeof bad / sizeof bad[0]; n++) {
		s = load_text(bad[n].json, &err);
		if (!CHECK(s == NULL) || !CHECK(strstr(err.message, bad[n].want) != NULL))
			fprintf(stderr, "    %s: got \"%s\"\n", bad[n].json, err.message);
		srt_scene_destroy(s);
	}
}

const struct test_case tests_pinhole_fov[] = {
	{"fov_paper_values", paper_values},
	{"fov_camera_values", camera_values},
	{"fov_derived_focal", derived_focal},
	{"fov_basalt_and_kalibr", basalt_and_kalibr},
	{"fov_round_trip_direction", round_trip_direction},
	{"fov_round_trip_pixel", round_trip_pixel},
	{"fov_field_limit", field_limit},
	{"fov_straight_back", straight_back},
	{"fov_small_radii", small_radii},
	{"fov_setup_errors", setup_errors},
	{"fov_descriptor", descriptor},
	{"fov_camera_file_block", camera_file_block},
	{"fov_public_registry", public_registry},
	{"fov_public_round_trips", public_round_trips},
	{"fov_public_ground_truth", public_ground_truth},
	{"fov_public_camera_file", public_camera_file},
	{"fov_public_scene_file", public_scene_file},
	{NULL, NULL},
};
