/* Scaramuzza's polynomial omnidirectional model (src/camera/scaramuzza.c):
 * - the forward and inverse maps against values derived by hand;
 * - OCamCalib's conventions against a published calibration: its
 *   cam2world and world2cam formulas evaluated on the file's numbers;
 * - the invpol (published, and fitted by the set-up) against the exact
 *   forward map, within its measured fit error;
 * - seeded round trips over the whole valid field: image point -> ray ->
 *   image point to 1e-6 pixel, direction -> image point -> direction to
 *   1e-9 rad, for several parameter sets including a fold inside the
 *   image and a strong affine stretch;
 * - the edges of the field and bad input, each error naming its field.
 * The model's maps are called in the camera frame (OpenCV: x right, y
 * down, z forward). */
#include <cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "camera/camera.h"
#include "camera/scaramuzza.h"
#include "reproject.h"
#include "test.h"

/* A description of the model: zero (every default), then poly a[0..n-1]. */
static struct srt_camera_desc desc_poly(const double *a, int n)
{
	struct srt_camera_desc d = {.kind = SRT_CAMERA_SCARAMUZZA};
	d.params[SCARA_P_POLY] = n;
	for (int i = 0; i < n; i++)
		d.params[SCARA_P_POLY + 1 + i] = a[i];
	return d;
}

static void set_inverse(struct srt_camera_desc *d, const double *p, int n)
{
	d->params[SCARA_P_INV] = n;
	for (int i = 0; i < n; i++)
		d->params[SCARA_P_INV + 1 + i] = p[i];
}

static void set_affine(struct srt_camera_desc *d, double c, double dd, double e)
{
	d->params[SCARA_P_C] = c;
	d->params[SCARA_P_D] = dd;
	d->params[SCARA_P_E] = e;
}

/* camera_init, as srt_camera_create runs it (the table's ranges, then the
 * model's set-up), with the camera frame the world's: at the origin,
 * looking along +z with up -y, so right = +x, down = +y. */
static bool setup(struct camera *cam, const struct srt_camera_desc *d, int w, int h,
		  struct srt_error *err)
{
	struct srt_camera_desc dd = *d;
	dd.position = (struct srt_vec3){0, 0, 0};
	dd.look_at = (struct srt_vec3){0, 0, 1};
	dd.up = (struct srt_vec3){0, -1, 0};
	return camera_init(cam, &dd, w, h, err);
}

static bool make(struct camera *cam, const struct srt_camera_desc *d, int w, int h)
{
	struct srt_error err = {0};
	if (!setup(cam, d, w, h, &err)) {
		CHECK(!"set-up failed unexpectedly");
		fprintf(stderr, "    set-up: %s\n", err.message);
		return false;
	}
	return true;
}

static bool project(const struct camera *cam, struct vec3 d, double *px, double *py)
{
	return camera_model_scaramuzza.project(cam, d, px, py);
}

static bool unproject(const struct camera *cam, double px, double py, struct vec3 *d)
{
	return camera_model_scaramuzza.unproject(cam, px, py, d);
}

/* dir lands on (wx, wy) to 1e-9 pixel, and (wx, wy)'s ray is dir. */
static void expect_pixel(const struct camera *cam, struct vec3 dir, double wx, double wy)
{
	double px = NAN, py = NAN;
	struct vec3 back;
	CHECK(project(cam, dir, &px, &py));
	CHECK_NEAR(px, wx, 1e-9);
	CHECK_NEAR(py, wy, 1e-9);
	if (CHECK(unproject(cam, wx, wy, &back)))
		CHECK_NEAR(v3_angle(back, dir), 0, 1e-12);
}

/* ---- values derived by hand ------------------------------------------------ */

/* f(rho) = -100 + 0.005 rho^2 on 640 x 480, centre (320, 240), no stretch.
 * The ray of sensor radius rho is (u, -f(rho)):
 * - rho = 100 (pixel (420, 240)): f = -50, ray (100, 0, 50);
 * - rho = 200 below (320, 440): f = 100, ray (0, 200, -100), behind;
 * - sideways (1, 0, 0) needs f(rho) = 0: rho = sqrt(100 / 0.005) =
 *   sqrt(20000) = 141.42135623730950;
 * - 45 degrees down (0, 1, 1): rho cos 45 + f sin 45 = 0, rho = -f,
 *   0.005 rho^2 + rho - 100 = 0, rho = 100 (sqrt 3 - 1) = 73.205080756887729;
 * - 135 degrees to the left (-1, 0, -1): rho = f, 0.005 rho^2 - rho - 100
 *   = 0, rho = 100 (1 + sqrt 3) = 273.20508075688772;
 * - h = rho f' - f = 100 + 0.005 rho^2 > 0: no fold; the farthest corner
 *   is rho = 400, theta_max = atan2(400, -700) = 2.6224465393432701. */
static void hand_simple_polynomial(void)
{
	const double a[3] = {-100, 0, 0.005};
	struct srt_camera_desc d = desc_poly(a, 3);
	struct camera cam;
	if (!make(&cam, &d, 640, 480))
		return;
	CHECK_NEAR(cam.theta_max, 2.6224465393432701, 1e-15);
	CHECK_NEAR(cam.extra[SCARA_RHO_MAX], 400, 1e-12);
	struct vec3 r;
	if (CHECK(unproject(&cam, 420, 240, &r)))
		CHECK_NEAR(v3_angle(r, v3(100, 0, 50)), 0, 1e-15);
	if (CHECK(unproject(&cam, 320, 440, &r)))
		CHECK_NEAR(v3_angle(r, v3(0, 200, -100)), 0, 1e-15);
	expect_pixel(&cam, v3(1, 0, 0), 320 + 141.42135623730950, 240);
	expect_pixel(&cam, v3(0, 1, 1), 320, 240 + 73.205080756887729);
	expect_pixel(&cam, v3(-1, 0, -1), 320 - 273.20508075688772, 240);
	expect_pixel(&cam, v3(0, 0, 3), 320, 240);
	/* every corner is inside the field: the top-left one's ray */
	if (CHECK(unproject(&cam, 0, 0, &r)))
		CHECK_NEAR(v3_angle(r, v3(-320, -240, -700)), 0, 1e-15);
}

/* a1 = 0.2 and an affine stretch c = 1.01, d = 0.002, e = -0.003 about
 * (300.5, 250.25): f(rho) = -100 + 0.2 rho + 0.005 rho^2.
 * - sideways (1, 0, 0): f = 0, rho = 100 (sqrt(2.04) - 0.2) =
 *   122.82856857085701, u = (rho, 0): px = cx + rho = 423.32856857085701,
 *   py = cy + d rho = 250.49565713714171;
 * - 45 degrees down: rho = -f, 0.005 rho^2 + 1.2 rho - 100 = 0,
 *   rho = 100 (sqrt(3.44) - 1.2) = 65.472369909914080, u = (0, rho):
 *   px = cx + e rho = 300.30358289027026, py = cy + c rho =
 *   316.37709360901323. */
static void hand_linear_term_and_affine(void)
{
	const double a[3] = {-100, 0.2, 0.005};
	struct srt_camera_desc d = desc_poly(a, 3);
	set_affine(&d, 1.01, 0.002, -0.003);
	d.cx = 300.5, d.cy = 250.25;
	struct camera cam;
	if (!make(&cam, &d, 640, 480))
		return;
	expect_pixel(&cam, v3(1, 0, 0), 423.32856857085701, 250.49565713714171);
	expect_pixel(&cam, v3(0, 1, 1), 300.30358289027026, 316.37709360901323);
	expect_pixel(&cam, v3(0, 0, 1), 300.5, 250.25);
}

/* The default lens: on 640 x 480 the inscribed circle is R = 240 and
 * f(rho) = R f1(rho / R), f1(s) = -0.637 + 0.559 s^2 - 0.122 s^3 + 0.2 s^4.
 * f1(1) = 0: the circle is 90 degrees off axis. f1(1/2) = -0.637 +
 * 0.13975 - 0.01525 + 0.0125 = -0.5, so rho = 120 has f = -120: 45
 * degrees, as the equidistant law (pi/2) s puts it. */
static void hand_default_lens(void)
{
	struct srt_camera_desc d = {.kind = SRT_CAMERA_SCARAMUZZA};
	struct camera cam;
	if (!make(&cam, &d, 640, 480))
		return;
	CHECK(cam.extra[SCARA_DERIVED] == 1);
	CHECK_NEAR(cam.theta_max, PI / 2, 1e-15);
	CHECK_NEAR(cam.extra[SCARA_RHO_MAX], 240, 1e-9);
	CHECK_NEAR(cam.extra[SCARA_POL + 0], -0.637 * 240, 1e-9);
	CHECK_NEAR(cam.extra[SCARA_POL + 2], 0.559 / 240, 1e-15);
	CHECK_NEAR(cam.extra[SCARA_POL + 4], 0.2 / (240.0 * 240 * 240), 1e-18);
	expect_pixel(&cam, v3(1, 0, 0), 560, 240);
	expect_pixel(&cam, v3(0, 1, 1), 320, 360);
	expect_pixel(&cam, v3(-1, 0, 1), 200, 240);
	/* beyond the circle: no ray, and 91 degrees is not visible */
	struct vec3 r;
	double px, py;
	CHECK(!unproject(&cam, 320, 240 - 240.001, &r));
	CHECK(!project(&cam, v3(sin(91 * PI / 180), 0, cos(91 * PI / 180)), &px, &py));
	CHECK(!project(&cam, v3(sin(PI / 2 + 1e-10), 0, cos(PI / 2 + 1e-10)), &px, &py));
	/* a 220-degree field on the diagonal circle of 800 x 600 (R = 500) */
	d.fov_deg = 220, d.circle = SRT_CIRCLE_DIAGONAL;
	if (make(&cam, &d, 800, 600)) {
		CHECK_NEAR(cam.theta_max, 110 * PI / 180, 1e-15);
		CHECK_NEAR(cam.extra[SCARA_RHO_MAX], 500, 1e-9);
		expect_pixel(&cam, v3(sin(110 * PI / 180), 0, cos(110 * PI / 180)), 900, 300);
	}
}

/* ---- a published calibration ----------------------------------------------- */

/* calib_results.txt of github.com/ches00/360-SL-Metasurface (commit
 * 3c8ae98), written by OCamCalib for a 640 x 400 fisheye:
 *   pol     5 -1.890172e+02 0 2.564080e-03 -5.912461e-06 2.369445e-08
 *   invpol  11 266.128731 140.429458 -8.116038 24.186340 7.952007
 *           -2.508722 8.587325 6.530621 -2.919406 -3.251640 -0.658070
 *   centre  (row, column) 199.772421 320.450876, from 0 (C convention)
 *   affine  c d e 1.000124 -0.000228 -0.000155
 *   size    400 640 (height, width) */
static const double pub_pol[5] = {-1.890172e+02, 0, 2.564080e-03, -5.912461e-06, 2.369445e-08};
static const double pub_inv[11] = {266.128731, 140.429458, -8.116038, 24.186340,
				   7.952007,   -2.508722,  8.587325,  6.530621,
				   -2.919406,  -3.251640,  -0.658070};
static const double pub_xc = 199.772421, pub_yc = 320.450876;

static struct srt_camera_desc published_desc(void)
{
	struct srt_camera_desc d = desc_poly(pub_pol, 5);
	set_inverse(&d, pub_inv, 11);
	set_affine(&d, 1.000124, -0.000228, -0.000155);
	d.cx = pub_yc + 0.5; /* column, pixel centres at +0.5 */
	d.cy = pub_xc + 0.5; /* row */
	return d;
}

/* OCamCalib's cam2world on the file's numbers, for image point (row, col):
 *   x' = ((row - xc) - d (col - yc)) / (c - d e),
 *   y' = (-e (row - xc) + c (col - yc)) / (c - d e),
 *   ray (x', y', pol(|(x', y')|)), normalised,
 * evaluated in double precision by hand (a script) and turned into
 * sewerrt's frame as (y', x', -z); sewerrt's image point is
 * (col + 0.5, row + 0.5). */
static void published_cam2world(void)
{
	struct srt_camera_desc d = published_desc();
	struct camera cam;
	if (!make(&cam, &d, 640, 400))
		return;
	static const struct {
		double row, col, x, y, z;
	} pts[] = {
		{100, 400, 0.398809305591723, -0.5001404887341645, 0.7686420683921735},
		{350, 50, -0.8332763910431327, 0.46265322586796437, -0.3026589643874749},
		{199.772421, 470.450876, 0.7327961243935317, 0.00016705680131836177,
		 0.6804482435614372},
	};
	for (size_t k = 0; k < sizeof pts / sizeof pts[0]; k++) {
		struct vec3 r;
		if (CHECK(unproject(&cam, pts[k].col + 0.5, pts[k].row + 0.5, &r)))
			CHECK_NEAR(v3_angle(r, v3(pts[k].x, pts[k].y, pts[k].z)), 0, 1e-12);
	}
	/* the view axis lands on the centre */
	double px, py;
	CHECK(project(&cam, v3(0, 0, 1), &px, &py));
	CHECK_NEAR(px, pub_yc + 0.5, 1e-12);
	CHECK_NEAR(py, pub_xc + 0.5, 1e-12);
}

/* OCamCalib's world2cam on the file's invpol: for an OCamCalib ray
 * (x, y, z) = (Y, X, -Z), t = atan(z / |(x, y)|), rho = invpol(t),
 * (row, col) = (c u + d v + xc, e u + v + yc) with (u, v) = rho (x, y) /
 * |(x, y)|. Evaluated by hand (a script) for three directions; the exact
 * map must agree within the invpol's fit error, which the set-up
 * measures: 0.0102 pixel for this file over its 264-degree field
 * (OCamCalib stops fitting at 0.01 pixel on its own samples, and the file
 * rounds the coefficients to 6 decimals). */
static void published_world2cam(void)
{
	struct srt_camera_desc d = published_desc();
	struct camera cam;
	if (!make(&cam, &d, 640, 400))
		return;
	double fit = cam.extra[SCARA_INV_ERR];
	CHECK(cam.extra[SCARA_INV_FITTED] == 0);
	if (!CHECK(fit > 1e-3 && fit < 0.012))
		fprintf(stderr, "    published invpol: largest error %.4g px over %.1f degrees\n", fit,
		2 * cam.theta_max * 180 / PI);
	static const struct {
		double x, y, z, px, py;
	} pts[] = {
		{1, 0, 0, 587.079607, 200.21174364933202},
		{0.3, -0.4, 0.6, 397.57952054605585, 98.09187165193606},
		{-0.5, 0.2, -0.3, 5.979734241836979, 326.34049747147606},
	};
	for (size_t k = 0; k < sizeof pts / sizeof pts[0]; k++) {
		double px = NAN, py = NAN;
		CHECK(project(&cam, v3(pts[k].x, pts[k].y, pts[k].z), &px, &py));
		/* the fit error is in rho; the affine stretch scales it by at most
		 * its largest singular value, ~1 here */
		CHECK(hypot(px - pts[k].px, py - pts[k].py) <= 1.001 * fit);
	}
	/* the field: no fold, so it ends at the farthest corner (0, 0) */
	CHECK_NEAR(cam.extra[SCARA_RHO_MAX],
		   hypot((1.000124 * -(pub_yc + 0.5) - -0.000155 * -(pub_xc + 0.5)) /
				 (1.000124 - 0.000228 * 0.000155),
			 (-(pub_xc + 0.5) - -0.000228 * -(pub_yc + 0.5)) /
				 (1.000124 - 0.000228 * 0.000155)),
		   1e-9);
	CHECK(cam.theta_max > PI / 2);
}

/* Without invpol the set-up fits one: its error is measured and at most
 * 1e-3 pixel, and OCamCalib's world2cam with it lands that close to the
 * exact projection. */
static void fitted_inverse_polynomial(void)
{
	struct srt_camera_desc d = published_desc();
	d.params[SCARA_P_INV] = 0;
	struct srt_camera_desc dflt = {.kind = SRT_CAMERA_SCARAMUZZA};
	const struct srt_camera_desc *ds[2] = {&d, &dflt};
	const int w[2] = {640, 640}, h[2] = {400, 480};
	for (int k = 0; k < 2; k++) {
		struct camera cam;
		if (!make(&cam, ds[k], w[k], h[k]))
			continue;
		const double *x = cam.extra;
		int n = (int)x[SCARA_NINV];
		CHECK(x[SCARA_INV_FITTED] == 1);
		CHECK(n >= 2 && n <= SCARA_MAX_INV);
		/* the stored error is what the coefficients give */
		CHECK_NEAR(scaramuzza_invpol_error(&cam, x + SCARA_INV, n), x[SCARA_INV_ERR], 1e-15);
		if (!CHECK(x[SCARA_INV_ERR] <= 1e-3))
			fprintf(stderr, "    fitted invpol (%s): %d coefficients, largest error %.3g px\n",
			k == 0 ? "published pol" : "default lens", n, x[SCARA_INV_ERR]);
		struct test_rng rng = {99 + k};
		double worst = 0;
		for (int s = 0; s < 500; s++) {
			double th = cam.theta_max * test_rand(&rng), ph = 2 * PI * test_rand(&rng);
			struct vec3 dir = v3(sin(th) * cos(ph), sin(th) * sin(ph), cos(th));
			double px, py;
			if (!CHECK(project(&cam, dir, &px, &py)))
				break;
			/* world2cam in OCamCalib's frame (Y, X, -Z) */
			double ox = dir.y, oy = dir.x, oz = -dir.z, nn = hypot(ox, oy);
			if (nn == 0)
				continue;
			double rho = scaramuzza_poly(x + SCARA_INV, n, atan(oz / nn));
			double u = ox / nn * rho, v = oy / nn * rho;
			double row = x[SCARA_C] * u + x[SCARA_D] * v + (cam.cy - 0.5);
			double col = x[SCARA_E] * u + v + (cam.cx - 0.5);
			worst = fmax(worst, hypot(col + 0.5 - px, row + 0.5 - py));
		}
		CHECK(worst <= 1.001 * x[SCARA_INV_ERR]);
	}
}

/* ---- round trips over the whole valid field -------------------------------- */

struct scara_case {
	const char *name;
	struct srt_camera_desc d;
	int w, h;
};

static int scara_cases(struct scara_case *out)
{
	int n = 0;
	struct srt_camera_desc d = {.kind = SRT_CAMERA_SCARAMUZZA};
	out[n++] = (struct scara_case){"default lens 180", d, 640, 480};
	d.fov_deg = 250, d.circle = SRT_CIRCLE_FILL_WIDTH;
	out[n++] = (struct scara_case){"default lens 250 fill width", d, 600, 600};
	out[n++] = (struct scara_case){"published 640 x 400", published_desc(), 640, 400};
	/* github.com/renmengqisheng/calib_fisheye calib_results.txt (commit
	 * b531e93): 1920 x 1208, a strong skew d = -0.014257, e = 0.013102 */
	const double p2[5] = {-7.463674e+02, 0, 8.872435e-04, -1.024379e-06, 9.406640e-10};
	d = desc_poly(p2, 5);
	set_affine(&d, 0.996974, -0.014257, 0.013102);
	d.cx = 958.314910 + 0.5, d.cy = 630.102940 + 0.5;
	out[n++] = (struct scara_case){"published 1920 x 1208, skewed", d, 1920, 1208};
	/* strong distortion folding inside the image: h = 100 + 0.004 rho^2
	 * - 3e-5 rho^3 has its root near rho = 213, the corners are at 400 */
	const double p3[4] = {-100, 0, 0.004, -1.5e-5};
	d = desc_poly(p3, 4);
	out[n++] = (struct scara_case){"fold inside the image", d, 640, 480};
	/* a1, a high degree, the affine and an off-centre centre, fov 150 */
	const double p4[8] = {-220, 0.05, 1.2e-3, -1e-6, 2e-9, -1e-12, 3e-16, 1e-19};
	d = desc_poly(p4, 8);
	set_affine(&d, 1.05, 0.01, -0.02);
	d.cx = 350.25, d.cy = 230.75, d.fov_deg = 150;
	out[n++] = (struct scara_case){"degree 7, a1, affine, fov 150", d, 640, 480};
	/* a catadioptric-like mirror: a small a0 and a steep f, to ~170 deg */
	const double p5[3] = {-40, 0, 0.02};
	d = desc_poly(p5, 3);
	out[n++] = (struct scara_case){"catadioptric-like", d, 500, 500};
	return n;
}

static void round_trip_image_point(void)
{
	struct scara_case cases[8];
	int n = scara_cases(cases);
	struct test_rng rng = {314159};
	for (int c = 0; c < n; c++) {
		struct camera cam;
		if (!make(&cam, &cases[c].d, cases[c].w, cases[c].h))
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
			double k = pow(10.0, 3 * test_rand(&rng) - 1.5); /* any length */
			double qx = NAN, qy = NAN;
			bool ok = project(&cam, v3_scale(dir, k), &qx, &qy);
			double e = ok ? hypot(qx - px, qy - py) : INFINITY;
			worst = fmax(worst, e);
			bad += !(e <= 1e-6);
		}
		if (!CHECK(bad == 0) || !CHECK(valid >= 1000))
			fprintf(stderr, "    %s: %d of %d with a ray, %d off, worst %.3g px\n",
				cases[c].name, valid, samples, bad, worst);
	}
}

static void round_trip_direction(void)
{
	struct scara_case cases[8];
	int n = scara_cases(cases);
	struct test_rng rng = {271828};
	for (int c = 0; c < n; c++) {
		struct camera cam;
		if (!make(&cam, &cases[c].d, cases[c].w, cases[c].h))
			continue;
		const int samples = 4000;
		int seen = 0, bad = 0;
		double worst = 0;
		/* uniform over the cap theta <= theta_max, the whole valid field */
		double zmin = cos(cam.theta_max);
		for (int s = 0; s < samples; s++) {
			double z = zmin + (1 - zmin) * test_rand(&rng), ph = 2 * PI * test_rand(&rng);
			double rr = sqrt(fmax(0.0, 1 - z * z));
			struct vec3 dir = v3(rr * cos(ph), rr * sin(ph), z), back;
			double px, py;
			if (!CHECK(project(&cam, dir, &px, &py)))
				break;
			seen++;
			double e = unproject(&cam, px, py, &back) ? v3_angle(back, dir) : INFINITY;
			worst = fmax(worst, e);
			bad += !(e <= 1e-9);
		}
		if (!CHECK(bad == 0) || !CHECK(seen == samples))
			fprintf(stderr, "    %s: field %.2f deg, %d off, worst %.3g rad\n",
				cases[c].name, 2 * cam.theta_max * 180 / PI, bad, worst);
	}
}

/* ---- edges ----------------------------------------------------------------- */

static void edges_of_the_field(void)
{
	struct scara_case cases[8];
	int n = scara_cases(cases);
	struct test_rng rng = {4242};
	for (int c = 0; c < n; c++) {
		struct camera cam;
		if (!make(&cam, &cases[c].d, cases[c].w, cases[c].h))
			continue;
		const double *x = cam.extra;
		double px, py;
		struct vec3 r;
		/* just outside the field in every direction: not visible */
		for (int s = 0; s < 200; s++) {
			double th = cam.theta_max + 1e-10 + (PI - cam.theta_max) * test_rand(&rng);
			double ph = 2 * PI * test_rand(&rng);
			if (th > PI)
				th = PI;
			CHECK(!project(&cam, v3(sin(th) * cos(ph), sin(th) * sin(ph), cos(th)), &px,
				       &py));
		}
		/* the field's edge itself: visible, and its image point has a ray */
		if (CHECK(project(&cam, v3(sin(cam.theta_max), 0, cos(cam.theta_max)), &px, &py)))
			CHECK(unproject(&cam, px, py, &r));
		/* no ray beyond rho_max along the axes of the sensor */
		double out = x[SCARA_RHO_MAX] * (1 + 1e-9);
		CHECK(!unproject(&cam, cam.cx + out, cam.cy + x[SCARA_D] * out, &r));
		/* degenerate and non-finite input */
		CHECK(!project(&cam, v3(0, 0, 0), &px, &py));
		CHECK(!project(&cam, v3(NAN, 0, 1), &px, &py));
		CHECK(!project(&cam, v3(INFINITY, 0, 1), &px, &py));
		CHECK(!project(&cam, v3(0, 0, -1), &px, &py)); /* straight back: theta = pi */
		CHECK(!unproject(&cam, NAN, 10, &r));
		/* the valid field is where theta(rho) grows: theta' = h / (rho^2 +
		 * f^2) > 0 below rho_max, and rho_max ends it at a fold, the image
		 * or fov */
		const double *a = x + SCARA_POL;
		int np = (int)x[SCARA_NPOL];
		for (int s = 1; s <= 1000; s++) {
			double rho = x[SCARA_RHO_MAX] * s / 1000.0, hh = 0;
			for (int i = np - 1; i >= 0; i--)
				hh = hh * rho + (i - 1) * a[i];
			if (s < 1000 && !CHECK(hh > 0))
				break;
		}
		/* every image point inside rho_max gives a finite ray */
		for (int s = 0; s < 500; s++) {
			double qx = test_rand(&rng) * cam.width, qy = test_rand(&rng) * cam.height;
			if (unproject(&cam, qx, qy, &r))
				CHECK(v3_finite(r) && v3_len(r) > 0);
		}
	}
	/* the fold: h(rho_max) = 0 there, and beyond it no ray although the
	 * corner is inside the image */
	const double p3[4] = {-100, 0, 0.004, -1.5e-5};
	struct srt_camera_desc d = desc_poly(p3, 4);
	struct camera cam;
	if (make(&cam, &d, 640, 480)) {
		double rho = cam.extra[SCARA_RHO_MAX];
		CHECK_NEAR(100 + 0.004 * rho * rho - 3e-5 * rho * rho * rho, 0, 1e-9);
		CHECK(rho > 200 && rho < 230);
		struct vec3 r;
		CHECK(!unproject(&cam, 0, 0, &r));
		CHECK(unproject(&cam, 320 + rho * 0.999, 240, &r));
		/* approaching the fold theta' -> 0, so a direction pins rho only
		 * to ~sqrt(1e-16 / theta''): measured up to 6e-7 pixel at 1e-8
		 * rho_max from it, still inside 1e-6 */
		double worst = 0;
		for (int k = 1; k <= 16; k++) {
			double q = rho * (1 - pow(10.0, -k)), px = NAN, py = NAN;
			if (CHECK(unproject(&cam, 320 + q, 240, &r)) &&
			    CHECK(project(&cam, r, &px, &py)))
				worst = fmax(worst, hypot(px - 320 - q, py - 240));
		}
		if (!CHECK(worst <= 1e-6))
			fprintf(stderr, "    approaching the fold: worst %.3g px\n", worst);
	}
}

/* ---- bad input ------------------------------------------------------------- */

static void expect_error(const struct srt_camera_desc *d, int w, int h, const char *field)
{
	struct camera cam;
	struct srt_error err = {0};
	bool ok = setup(&cam, d, w, h, &err);
	if (!CHECK(!ok) || !CHECK(strcmp(err.field, field) == 0))
		fprintf(stderr, "    want field \"%s\", got \"%s\": %s\n", field, err.field,
			err.message);
}

static void setup_errors_name_their_field(void)
{
	const double good[3] = {-100, 0, 0.005};
	const double positive[3] = {100, 0, 0.005};
	struct srt_camera_desc d = desc_poly(positive, 3);
	expect_error(&d, 640, 480, "poly"); /* a0 > 0 */
	d = desc_poly(good, 3);
	d.params[SCARA_P_POLY + 2] = NAN;
	expect_error(&d, 640, 480, "poly");
	d = desc_poly(good, 3);
	d.params[SCARA_P_POLY] = 9;
	expect_error(&d, 640, 480, "poly");
	d.params[SCARA_P_POLY] = 2.5;
	expect_error(&d, 640, 480, "poly");
	d = desc_poly(good, 3);
	d.params[SCARA_P_INV] = 21;
	expect_error(&d, 640, 480, "inverse_poly");
	d = desc_poly(good, 3);
	set_affine(&d, -1, 0, 0);
	expect_error(&d, 640, 480, "c");
	set_affine(&d, 1, 2, 0.5); /* c - d e = 0 */
	expect_error(&d, 640, 480, "c");
	set_affine(&d, 1, INFINITY, 0);
	expect_error(&d, 640, 480, "d");
	set_affine(&d, 1, 0, NAN);
	expect_error(&d, 640, 480, "e");
	d = desc_poly(good, 3);
	d.cx = NAN;
	expect_error(&d, 640, 480, "cx");
	d = desc_poly(good, 3);
	d.cy = INFINITY;
	expect_error(&d, 640, 480, "cy");
	/* the field reaches 300.5 degrees inside 640 x 480: 310 is too much */
	d = desc_poly(good, 3);
	d.fov_deg = 310;
	expect_error(&d, 640, 480, "fov");
	d.fov_deg = -5;
	expect_error(&d, 640, 480, "fov");
	struct srt_camera_desc dflt = {.kind = SRT_CAMERA_SCARAMUZZA, .fov_deg = 360};
	expect_error(&dflt, 640, 480, "fov");
	dflt.fov_deg = 0, dflt.circle = (enum srt_image_circle)7;
	expect_error(&dflt, 640, 480, "circle");
	/* a polynomial whose theta falls at once: h = -a0 - a2... with a2 <
	 * 0 large, h(0) > 0 still, so the field is not empty but small */
	const double steep[3] = {-1, 0, -10};
	d = desc_poly(steep, 3);
	struct camera cam;
	if (make(&cam, &d, 64, 48))
		CHECK_NEAR(cam.extra[SCARA_RHO_MAX], sqrt(0.1), 1e-12); /* 1 - 10 rho^2 = 0 */
}

/* ---- the camera file ------------------------------------------------------- */

/* The numbers of a calib_results.txt text in order (lines starting with
 * '#' skipped), as OCamCalib's reader takes them. */
static int read_numbers(const char *text, double *out, int max)
{
	int n = 0;
	const char *p = text;
	while (*p && n < max) {
		const char *eol = strchr(p, '\n');
		size_t len = eol ? (size_t)(eol - p) : strlen(p);
		if (*p != '#') {
			char line[1024];
			snprintf(line, sizeof line, "%.*s", (int)len, p);
			char *s = line, *end;
			for (;;) {
				double v = strtod(s, &end);
				if (end == s || n >= max)
					break;
				out[n++] = v;
				s = end;
			}
		}
		p += len + (eol != NULL);
	}
	return n;
}

static void camera_file_in_ocamcalib_terms(void)
{
	struct srt_camera_desc d = published_desc();
	struct camera cam;
	if (!make(&cam, &d, 640, 400))
		return;
	cJSON *root = cJSON_CreateObject(), *sew = cJSON_AddObjectToObject(root, "sewerrt");
	camera_model_scaramuzza.export_json(&cam, &d, root, sew);
	cJSON *o = cJSON_GetObjectItem(root, "ocamcalib");
	if (!CHECK(o != NULL)) {
		cJSON_Delete(root);
		return;
	}
	CHECK_NEAR(cJSON_GetObjectItem(o, "xc")->valuedouble, pub_xc, 1e-12);
	CHECK_NEAR(cJSON_GetObjectItem(o, "yc")->valuedouble, pub_yc, 1e-12);
	CHECK_NEAR(cJSON_GetObjectItem(o, "c")->valuedouble, 1.000124, 1e-15);
	CHECK_NEAR(cJSON_GetObjectItem(o, "d")->valuedouble, -0.000228, 1e-15);
	CHECK_NEAR(cJSON_GetObjectItem(o, "e")->valuedouble, -0.000155, 1e-15);
	CHECK(cJSON_GetObjectItem(o, "width")->valueint == 640);
	CHECK(cJSON_GetObjectItem(o, "height")->valueint == 400);
	cJSON *pol = cJSON_GetObjectItem(o, "pol"), *inv = cJSON_GetObjectItem(o, "invpol");
	CHECK(cJSON_GetArraySize(pol) == 5 && cJSON_GetArraySize(inv) == 11);
	for (int i = 0; i < 5; i++)
		CHECK(cJSON_GetArrayItem(pol, i)->valuedouble == pub_pol[i]);
	for (int i = 0; i < 11; i++)
		CHECK(cJSON_GetArrayItem(inv, i)->valuedouble == pub_inv[i]);
	CHECK(cJSON_IsFalse(cJSON_GetObjectItem(o, "invpol_fitted")));
	/* the paraxial intrinsics, OpenCV's pixel convention */
	cJSON *in = cJSON_GetObjectItem(root, "intrinsics");
	CHECK_NEAR(cJSON_GetObjectItem(in, "fx")->valuedouble, 189.0172, 1e-12);
	CHECK_NEAR(cJSON_GetObjectItem(in, "cx")->valuedouble, pub_yc, 1e-12);
	CHECK_NEAR(cJSON_GetObjectItem(in, "cy")->valuedouble, pub_xc, 1e-12);
	/* calib_results.txt: the same numbers in OCamCalib's order */
	cJSON *txt = cJSON_GetObjectItem(o, "calib_results_txt");
	if (CHECK(cJSON_IsString(txt))) {
		double v[64];
		int n = read_numbers(txt->valuestring, v, 64);
		const double want[] = {5, pub_pol[0], pub_pol[1], pub_pol[2], pub_pol[3], pub_pol[4],
				       11, pub_inv[0], pub_inv[1], pub_inv[2], pub_inv[3],
				       pub_inv[4], pub_inv[5], pub_inv[6], pub_inv[7], pub_inv[8],
				       pub_inv[9], pub_inv[10], pub_xc, pub_yc, 1.000124,
				       -0.000228, -0.000155, 400, 640};
		const int nw = (int)(sizeof want / sizeof want[0]);
		if (CHECK(n == nw))
			for (int i = 0; i < nw; i++)
				CHECK_NEAR(v[i], want[i], 1e-12 * fmax(1, fabs(want[i])));
		CHECK(strstr(txt->valuestring, "#center: \"row\" and \"column\", starting from 0") !=
		      NULL);
	}
	cJSON_Delete(root);
}

/* ---- through the public API ------------------------------------------------ */

/* The published calibration through srt_camera_desc_reset / _set. */
static struct srt_camera_desc api_desc(struct srt_error *err)
{
	struct srt_camera_desc d = {.position = {1, 2, 3}, .look_at = {2, 1, -1},
				    .up = {0.2, 1, 0}};
	srt_camera_desc_reset(&d, SRT_CAMERA_SCARAMUZZA);
	const double c = 1.000124, dd = -0.000228, e = -0.000155;
	const double cx = pub_yc + 0.5, cy = pub_xc + 0.5;
	CHECK(srt_camera_desc_set(&d, "poly", pub_pol, 5, err));
	CHECK(srt_camera_desc_set(&d, "inverse_poly", pub_inv, 11, err));
	CHECK(srt_camera_desc_set(&d, "c", &c, 1, err));
	CHECK(srt_camera_desc_set(&d, "affine.d", &dd, 1, err));
	CHECK(srt_camera_desc_set(&d, "e", &e, 1, err));
	CHECK(srt_camera_desc_set(&d, "cx", &cx, 1, err));
	CHECK(srt_camera_desc_set(&d, "intrinsics.cy", &cy, 1, err));
	return d;
}

static void api_names_and_defaults(void)
{
	enum srt_camera_kind k = SRT_CAMERA_PLAIN;
	CHECK(srt_camera_model_find("scaramuzza", &k) && k == SRT_CAMERA_SCARAMUZZA);
	k = SRT_CAMERA_PLAIN;
	CHECK(srt_camera_model_find("ocamcalib", &k) && k == SRT_CAMERA_SCARAMUZZA);
	k = SRT_CAMERA_PLAIN;
	CHECK(srt_camera_model_find("omni-poly", &k) && k == SRT_CAMERA_SCARAMUZZA);
	CHECK(strcmp(srt_camera_model_name(SRT_CAMERA_SCARAMUZZA), "scaramuzza") == 0);
	/* a fresh description: c = 1, no polynomials, the default lens */
	struct srt_camera_desc d = {.position = {0, 0, 5}, .look_at = {0, 0, 0}, .up = {0, 1, 0}};
	srt_camera_desc_reset(&d, SRT_CAMERA_SCARAMUZZA);
	double v[SCARA_MAX_INV];
	CHECK(srt_camera_desc_get(&d, "c", v, 1) == 1 && v[0] == 1);
	CHECK(srt_camera_desc_get(&d, "poly", v, SCARA_MAX_POL) == 0);
	CHECK(srt_camera_desc_get(&d, "inverse_poly", v, SCARA_MAX_INV) == 0);
	struct srt_error err = {0};
	struct srt_camera *cam = srt_camera_create(&d, 640, 480, &err);
	if (!CHECK(cam != NULL))
		return;
	/* straight ahead of the camera at (0, 0, 5): the image centre; 45
	 * degrees down (world -y) at rho = 120 below it */
	double px = NAN, py = NAN;
	CHECK(srt_camera_project(cam, (struct srt_vec3){0, 0, 0}, &px, &py));
	CHECK_NEAR(px, 320, 1e-9);
	CHECK_NEAR(py, 240, 1e-9);
	CHECK(srt_camera_project(cam, (struct srt_vec3){0, -3, 2}, &px, &py));
	CHECK_NEAR(px, 320, 1e-9);
	CHECK_NEAR(py, 360, 1e-9);
	srt_camera_destroy(cam);
}

static void api_round_trips(void)
{
	struct srt_error err = {0};
	struct srt_camera_desc d = api_desc(&err);
	struct srt_camera *cam = srt_camera_create(&d, 640, 400, &err);
	if (!CHECK(cam != NULL)) {
		fprintf(stderr, "    %s\n", err.message);
		return;
	}
	struct test_rng rng = {8086};
	int rays = 0, bad_px = 0;
	double worst_px = 0;
	for (int s = 0; s < 4000; s++) {
		double px = 640 * test_rand(&rng), py = 400 * test_rand(&rng), qx, qy;
		struct srt_vec3 o, dir;
		if (!CHECK(srt_camera_ray(cam, px, py, 0.5, 0.5, &o, &dir)))
			continue;
		rays++;
		double t = pow(10.0, 3 * test_rand(&rng) - 1);
		struct srt_vec3 p = {o.x + t * dir.x, o.y + t * dir.y, o.z + t * dir.z};
		double e = srt_camera_project(cam, p, &qx, &qy) ? hypot(qx - px, qy - py) : INFINITY;
		worst_px = fmax(worst_px, e);
		bad_px += !(e <= 1e-6);
	}
	if (!CHECK(rays == 4000 && bad_px == 0))
		fprintf(stderr, "    %d rays, %d off, worst %.3g px\n", rays, bad_px, worst_px);
	/* directions uniform on the sphere: those the camera sees (in its
	 * field and image) come back to 1e-9 rad */
	int seen = 0, bad_dir = 0;
	double worst_dir = 0;
	for (int s = 0; s < 4000; s++) {
		double z = 2 * test_rand(&rng) - 1, ph = 2 * PI * test_rand(&rng);
		double rr = sqrt(fmax(0.0, 1 - z * z)), px, py, t = 0.5 + 50 * test_rand(&rng);
		struct vec3 u = v3(rr * cos(ph), rr * sin(ph), z);
		struct srt_vec3 p = {1 + t * u.x, 2 + t * u.y, 3 + t * u.z}, o, dir;
		if (!srt_camera_project(cam, p, &px, &py))
			continue;
		seen++;
		double e = srt_camera_ray(cam, px, py, 0.5, 0.5, &o, &dir)
				   ? v3_angle(v3(dir.x, dir.y, dir.z), u)
				   : INFINITY;
		worst_dir = fmax(worst_dir, e);
		bad_dir += !(e <= 1e-9);
	}
	/* the field is 264 degrees, the image cuts it: about 60% seen */
	if (!CHECK(seen > 2000 && bad_dir == 0))
		fprintf(stderr, "    %d seen, %d off, worst %.3g rad\n", seen, bad_dir, worst_dir);
	srt_camera_destroy(cam);
}

/* The default scene through the published lens and the default lens: each
 * pixel centre's first hit projects back onto that centre. */
static void ground_truth_reprojects(void)
{
	struct srt_scene *s = srt_scene_create_default(NULL);
	if (!CHECK(s && srt_scene_commit(s, NULL)))
		return;
	struct srt_error err = {0};
	struct srt_camera_desc ds[2] = {api_desc(&err),
					{.kind = SRT_CAMERA_SCARAMUZZA}};
	srt_camera_desc_reset(&ds[1], SRT_CAMERA_SCARAMUZZA);
	const double fov = 220;
	CHECK(srt_camera_desc_set(&ds[1], "fov", &fov, 1, &err));
	/* the calibration's own image size (its centre is at (321, 200)) */
	const int Ws[2] = {640, 200}, Hs[2] = {400, 150};
	for (int m = 0; m < 2; m++) {
		const int W = Ws[m], H = Hs[m];
		ds[m].position = (struct srt_vec3){0, 2.5, 7};
		ds[m].look_at = (struct srt_vec3){0, 1, 0};
		ds[m].up = (struct srt_vec3){0, 1, 0};
		struct reprojection r;
		if (test_reprojection(s, &ds[m], W, H, &r) &&
		    !CHECK(r.hits > 1000 && r.worst <= 1e-6))
			fprintf(stderr, "    lens %d: %d hits, worst %.3g px\n", m, r.hits, r.worst);
	}
	srt_scene_destroy(s);
}

static void api_camera_file(void)
{
	struct srt_error err = {0};
	struct srt_camera_desc d = api_desc(&err);
	struct srt_camera *cam = srt_camera_create(&d, 640, 400, &err);
	if (!CHECK(cam != NULL))
		return;
	char path[512];
	snprintf(path, sizeof path, "%s/test-scaramuzza-%ld.json", test_build_dir(),
		 (long)getpid());
	if (!CHECK(srt_camera_write_json(cam, path, &err))) {
		srt_camera_destroy(cam);
		return;
	}
	srt_camera_destroy(cam);
	FILE *f = fopen(path, "rb");
	char buf[1 << 16];
	size_t n = f ? fread(buf, 1, sizeof buf - 1, f) : 0;
	if (f)
		fclose(f);
	unlink(path);
	buf[n] = '\0';
	cJSON *root = cJSON_Parse(buf);
	if (!CHECK(root != NULL))
		return;
	CHECK(strcmp(cJSON_GetObjectItem(root, "model")->valuestring, "scaramuzza") == 0);
	CHECK(cJSON_GetObjectItem(root, "image_width")->valueint == 640);
	cJSON *o = cJSON_GetObjectItem(root, "ocamcalib");
	if (CHECK(o != NULL)) {
		CHECK_NEAR(cJSON_GetObjectItem(o, "xc")->valuedouble, pub_xc, 1e-12);
		CHECK_NEAR(cJSON_GetObjectItem(o, "yc")->valuedouble, pub_yc, 1e-12);
		CHECK(cJSON_GetArrayItem(cJSON_GetObjectItem(o, "pol"), 4)->valuedouble ==
		      pub_pol[4]);
		CHECK(cJSON_GetArraySize(cJSON_GetObjectItem(o, "invpol")) == 11);
		double fit = cJSON_GetObjectItem(o, "invpol_max_error_px")->valuedouble;
		CHECK(fit > 1e-3 && fit < 0.012);
	}
	/* the view axis: the camera's forward in the world, row 3 of R */
	cJSON *R = cJSON_GetObjectItem(cJSON_GetObjectItem(root, "extrinsics"), "R");
	struct vec3 fwd = v3_norm(v3(1, -1, -4));
	CHECK_NEAR(cJSON_GetArrayItem(cJSON_GetArrayItem(R, 2), 2)->valuedouble, fwd.z, 1e-12);
	CHECK_NEAR(cJSON_GetObjectItem(root, "max_theta_deg")->valuedouble,
		   cJSON_GetObjectItem(root, "fov_deg")->valuedouble / 2, 1e-9);
	cJSON_Delete(root);
}

static void api_errors_name_their_field(void)
{
	struct srt_error err = {0};
	struct srt_camera_desc d = api_desc(&err);
	const double bad[3] = {10, 0, 1e-3};
	CHECK(srt_camera_desc_set(&d, "poly", bad, 3, &err));
	struct srt_camera *cam = srt_camera_create(&d, 640, 400, &err);
	CHECK(cam == NULL);
	CHECK(strcmp(err.field, "poly") == 0);
	CHECK(strncmp(err.message, "camera: poly: ", 14) == 0);
	srt_camera_destroy(cam);
	/* more than 8 coefficients: refused when set */
	double nine[9] = {-100};
	CHECK(!srt_camera_desc_set(&d, "poly", nine, 9, &err));
	CHECK(strcmp(err.field, "poly") == 0);
	d = api_desc(&err);
	const double neg = -0.5;
	CHECK(srt_camera_desc_set(&d, "c", &neg, 1, &err));
	cam = srt_camera_create(&d, 640, 400, &err);
	CHECK(cam == NULL && strcmp(err.field, "c") == 0);
	srt_camera_destroy(cam);
}

/* The default lens is within 0.04 degrees of the equidistant law over its
 * 180 degrees (the fit's residual), so through the public API its image
 * lies within 0.04 deg x (240 px / 90 deg) = 0.11 pixel of the
 * equidistant fisheye's, in the same orientation (a mirrored or swapped
 * axis would be off by hundreds of pixels). */
static void default_lens_is_nearly_equidistant(void)
{
	struct srt_camera_desc a = {.position = {1, 0, 2}, .look_at = {0, 1, -3}, .up = {0, 0, 1}};
	struct srt_camera_desc b = a;
	srt_camera_desc_reset(&a, SRT_CAMERA_SCARAMUZZA);
	srt_camera_desc_reset(&b, SRT_CAMERA_FISHEYE);
	struct srt_error err = {0};
	CHECK(srt_camera_desc_set_choice(&b, "law", "equidistant", &err));
	struct srt_camera *ca = srt_camera_create(&a, 640, 480, &err);
	struct srt_camera *cb = srt_camera_create(&b, 640, 480, &err);
	if (CHECK(ca && cb)) {
		struct test_rng rng = {1234};
		double worst = 0;
		int both = 0;
		for (int s = 0; s < 2000; s++) {
			struct srt_vec3 p = {1 + 10 * (test_rand(&rng) - 0.5),
					     10 * (test_rand(&rng) - 0.5), 2 + 10 * (test_rand(&rng) - 0.5)};
			double ax, ay, bx, by;
			bool sa = srt_camera_project(ca, p, &ax, &ay);
			bool sb = srt_camera_project(cb, p, &bx, &by);
			if (sa && sb) {
				both++;
				worst = fmax(worst, hypot(ax - bx, ay - by));
			}
		}
		if (!CHECK(both > 500 && worst <= 0.11))
			fprintf(stderr, "    %d seen by both, worst %.3g px\n", both, worst);
	}
	srt_camera_destroy(ca);
	srt_camera_destroy(cb);
}

const struct test_case tests_scaramuzza[] = {
	{"hand_simple_polynomial", hand_simple_polynomial},
	{"hand_linear_term_and_affine", hand_linear_term_and_affine},
	{"hand_default_lens", hand_default_lens},
	{"published_cam2world", published_cam2world},
	{"published_world2cam", published_world2cam},
	{"fitted_inverse_polynomial", fitted_inverse_polynomial},
	{"round_trip_image_point", round_trip_image_point},
	{"round_trip_direction", round_trip_direction},
	{"edges_of_the_field", edges_of_the_field},
	{"setup_errors_name_their_field", setup_errors_name_their_field},
	{"camera_file_in_ocamcalib_terms", camera_file_in_ocamcalib_terms},
	{"api_names_and_defaults", api_names_and_defaults},
	{"api_round_trips", api_round_trips},
	{"default_lens_is_nearly_equidistant", default_lens_is_nearly_equidistant},
	{"ground_truth_reprojects", ground_truth_reprojects},
	{"api_camera_file", api_camera_file},
	{"api_errors_name_their_field", api_errors_name_their_field},
	{NULL, NULL},
};
