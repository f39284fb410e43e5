/* Camera models (thesis chapter 4): basis, plain, pinhole, fisheye 180 and
 * 360, pixel coordinates and validation. Most cases use a 200 x 100 image
 * with real_width 4, so half_width = 2 and (square pixels) half_height = 1. */
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "camera/camera.h"
#include "test.h"

#define TOL 1e-12

static struct srt_camera_desc desc(enum srt_camera_kind kind, struct srt_vec3 pos,
				   struct srt_vec3 look, struct srt_vec3 up)
{
	struct srt_camera_desc d = {.kind = kind, .position = pos, .look_at = look, .up = up,
				    .real_width = 4.0, .pinhole_distance = 2.0};
	return d;
}

/* Looking down -z from (0,0,10) with y up: forward -z, right +x, up +y. */
static struct srt_camera_desc desc_z(enum srt_camera_kind kind)
{
	return desc(kind, (struct srt_vec3){0, 0, 10}, (struct srt_vec3){0, 0, 0},
		    (struct srt_vec3){0, 1, 0});
}

/* Looking along +x from (1,2,3) with z up: forward (1,0,0),
 * right = f x up = (1,0,0) x (0,0,1) = (0,-1,0), up' = right x f = (0,0,1). */
static struct srt_camera_desc desc_x(enum srt_camera_kind kind)
{
	return desc(kind, (struct srt_vec3){1, 2, 3}, (struct srt_vec3){11, 2, 3},
		    (struct srt_vec3){0, 0, 1});
}

static bool init(struct camera *cam, struct srt_camera_desc d, int w, int h)
{
	struct srt_error err = {.code = SRT_OK};
	bool ok = camera_init(cam, &d, w, h, &err);
	if (!ok) {
		CHECK(!"camera_init failed unexpectedly");
		fprintf(stderr, "    camera_init: %s\n", err.message);
	}
	return ok;
}

/* The thesis's parametric (i, j) as an image point: px = (i + 1) W / 2,
 * py = (1 - j) H / 2, through the renderer's camera_generate. */
static bool ray_at_ij(const struct camera *cam, double i, double j, struct ray *out)
{
	return camera_generate(cam, (i + 1) * cam->width / 2, (1 - j) * cam->height / 2,
			       0.5, 0.5, out);
}

/* The ray for (i, j) must exist, be unit, span [0, inf). */
static struct ray ray_ok(const struct camera *cam, double i, double j)
{
	struct ray r = {{NAN, NAN, NAN}, {NAN, NAN, NAN}, NAN, NAN};
	CHECK(ray_at_ij(cam, i, j, &r));
	CHECK_NEAR(v3_len(r.dir), 1.0, TOL);
	CHECK(r.tmin == 0.0);
	CHECK(r.tmax == INFINITY);
	return r;
}

/* ---- basis and pixel coordinates --------------------------------------- */

static void basis_down_z(void)
{
	struct camera c;
	if (!init(&c, desc_z(SRT_CAMERA_PLAIN), 200, 100))
		return;
	CHECK_VEC(c.forward, 0, 0, -1, TOL);
	CHECK_VEC(c.right, 1, 0, 0, TOL);
	CHECK_VEC(c.up, 0, 1, 0, TOL);
	CHECK_NEAR(c.half_width, 2.0, TOL);
	CHECK_NEAR(c.half_height, 1.0, TOL); /* 4 * 100 / 200 / 2 */
}

static void basis_rotated_and_oblique_up(void)
{
	struct camera c;
	if (init(&c, desc_x(SRT_CAMERA_PLAIN), 200, 100)) {
		CHECK_VEC(c.forward, 1, 0, 0, TOL);
		CHECK_VEC(c.right, 0, -1, 0, TOL);
		CHECK_VEC(c.up, 0, 0, 1, TOL);
	}
	/* up = (0,1,5) is not orthogonal to f = -z: right = norm(f x up) =
	 * norm((0*5 - (-1)*1, (-1)*0 - 0*5, 0)) = (1,0,0), up' = (0,1,0) */
	struct srt_camera_desc d = desc_z(SRT_CAMERA_PLAIN);
	d.up = (struct srt_vec3){0, 1, 5};
	if (init(&c, d, 200, 100)) {
		CHECK_VEC(c.right, 1, 0, 0, TOL);
		CHECK_VEC(c.up, 0, 1, 0, TOL);
	}
	/* diagonal: from 0 towards (1,1,0), z up: f = (1,1,0)/sqrt2,
	 * right = f x z = (1,-1,0)/sqrt2, up' = right x f = (0,0,1);
	 * the look_at distance (here sqrt 8) must not matter */
	d = desc(SRT_CAMERA_PLAIN, (struct srt_vec3){0, 0, 0}, (struct srt_vec3){2, 2, 0},
		 (struct srt_vec3){0, 0, 3});
	double s = 1 / sqrt(2.0);
	if (init(&c, d, 200, 100)) {
		CHECK_VEC(c.forward, s, s, 0, TOL);
		CHECK_VEC(c.right, s, -s, 0, TOL);
		CHECK_VEC(c.up, 0, 0, 1, TOL);
	}
}

static void pixel_coordinates(void)
{
	struct camera c;
	double i, j;
	if (!init(&c, desc_z(SRT_CAMERA_PLAIN), 200, 100))
		return;
	camera_pixel_ij(&c, 0, 0, &i, &j); /* top-left image corner */
	CHECK_NEAR(i, -1.0, TOL);
	CHECK_NEAR(j, 1.0, TOL);
	camera_pixel_ij(&c, 200, 100, &i, &j); /* bottom-right */
	CHECK_NEAR(i, 1.0, TOL);
	CHECK_NEAR(j, -1.0, TOL);
	camera_pixel_ij(&c, 100, 50, &i, &j); /* image centre */
	CHECK_NEAR(i, 0.0, TOL);
	CHECK_NEAR(j, 0.0, TOL);
	camera_pixel_ij(&c, 0.5, 0.5, &i, &j); /* centre of pixel (0,0): 1/200 - 1, 1 - 1/100 */
	CHECK_NEAR(i, -0.995, TOL);
	CHECK_NEAR(j, 0.99, TOL);
	camera_pixel_ij(&c, 199.5, 99.5, &i, &j); /* pixel (199,99) */
	CHECK_NEAR(i, 0.995, TOL);
	CHECK_NEAR(j, -0.99, TOL);
	camera_pixel_ij(&c, 150.5, 25.5, &i, &j); /* 301/200 - 1, 1 - 51/100 */
	CHECK_NEAR(i, 0.505, TOL);
	CHECK_NEAR(j, 0.49, TOL);
}

/* ---- plain ------------------------------------------------------------- */

static void plain_rays(void)
{
	struct camera c;
	if (!init(&c, desc_z(SRT_CAMERA_PLAIN), 200, 100))
		return;
	/* O(i,j) = P + 2i right + 1j up, dir = forward everywhere */
	struct ray r = ray_ok(&c, 0, 0);
	CHECK_VEC(r.origin, 0, 0, 10, TOL);
	CHECK_VEC(r.dir, 0, 0, -1, TOL);
	r = ray_ok(&c, 1, 1);
	CHECK_VEC(r.origin, 2, 1, 10, TOL);
	CHECK_VEC(r.dir, 0, 0, -1, TOL);
	r = ray_ok(&c, -1, -1);
	CHECK_VEC(r.origin, -2, -1, 10, TOL);
	r = ray_ok(&c, -0.5, 0.25);
	CHECK_VEC(r.origin, -1, 0.25, 10, TOL);
	/* pixel (150, 25): (i, j) = (0.505, 0.49) -> (1.01, 0.49, 10) */
	double i, j;
	camera_pixel_ij(&c, 150.5, 25.5, &i, &j);
	r = ray_ok(&c, i, j);
	CHECK_VEC(r.origin, 1.01, 0.49, 10, TOL);
	CHECK_VEC(r.dir, 0, 0, -1, TOL);
}

static void plain_explicit_height_and_rotated(void)
{
	struct camera c;
	struct srt_camera_desc d = desc_z(SRT_CAMERA_PLAIN);
	d.real_height = 3; /* explicit: half_height 1.5, whatever the aspect */
	if (init(&c, d, 200, 100)) {
		CHECK_NEAR(c.half_height, 1.5, TOL);
		CHECK_VEC(ray_ok(&c, 1, 1).origin, 2, 1.5, 10, TOL);
	}
	/* rotated: P + 2 (0,-1,0) + 1 (0,0,1) = (1, 0, 4), dir +x */
	if (init(&c, desc_x(SRT_CAMERA_PLAIN), 200, 100)) {
		struct ray r = ray_ok(&c, 1, 1);
		CHECK_VEC(r.origin, 1, 0, 4, TOL);
		CHECK_VEC(r.dir, 1, 0, 0, TOL);
		r = ray_ok(&c, -0.5, 0.5); /* (1,2,3) + (0,1,0) + (0,0,0.5) */
		CHECK_VEC(r.origin, 1, 3, 3.5, TOL);
	}
}

/* ---- pinhole ----------------------------------------------------------- */

static void pinhole_rays(void)
{
	struct camera c;
	/* d = 2: P_s = (0,0,8); dir = norm(2 f + 2i right + 1j up) */
	if (!init(&c, desc_z(SRT_CAMERA_PINHOLE), 200, 100))
		return;
	CHECK_NEAR(c.pinhole_distance, 2.0, TOL);
	struct ray r = ray_ok(&c, 0, 0);
	CHECK_VEC(r.origin, 0, 0, 8, TOL);
	CHECK_VEC(r.dir, 0, 0, -1, TOL);
	/* corner (1,1): norm(2, 1, -2) = (2, 1, -2)/3 -- up and right: upright */
	r = ray_ok(&c, 1, 1);
	CHECK_VEC(r.origin, 0, 0, 8, TOL);
	CHECK_VEC(r.dir, 2.0 / 3, 1.0 / 3, -2.0 / 3, TOL);
	/* (-0.5, 0.5): norm(-1, 0.5, -2), |.| = sqrt(5.25) */
	double l = sqrt(5.25);
	r = ray_ok(&c, -0.5, 0.5);
	CHECK_VEC(r.dir, -1 / l, 0.5 / l, -2 / l, TOL);
	/* pixel (0,0): (i,j) = (-0.995, 0.99): norm(-1.99, 0.99, -2),
	 * |.|^2 = 3.9601 + 0.9801 + 4 = 8.9402 */
	double i, j;
	camera_pixel_ij(&c, 0.5, 0.5, &i, &j);
	l = sqrt(8.9402);
	r = ray_ok(&c, i, j);
	CHECK_VEC(r.dir, -1.99 / l, 0.99 / l, -2 / l, TOL);
	/* the ray passes through P_s and the mirrored rectangle point O(-i,-j):
	 * O(-1,-1) = (-2,-1,10), P_s - O = (2,1,-2) */
	r = ray_ok(&c, 1, 1);
	struct vec3 back = v3_sub(v3(-2, -1, 10), r.origin);
	CHECK_NEAR(v3_len(v3_cross(back, r.dir)), 0.0, TOL);
	CHECK(v3_dot(back, r.dir) < 0);
}

static void pinhole_fov(void)
{
	struct camera c;
	struct srt_camera_desc d = desc_z(SRT_CAMERA_PINHOLE);
	/* fov 90 beats pinhole_distance 5: d = 2 / tan 45 = 2 */
	d.fov_deg = 90;
	d.pinhole_distance = 5;
	if (init(&c, d, 200, 100)) {
		CHECK_NEAR(c.pinhole_distance, 2.0, TOL);
		struct ray r = ray_ok(&c, 1, 0); /* the edge ray at fov/2 = 45 deg */
		CHECK_VEC(r.origin, 0, 0, 8, TOL);
		double s = 1 / sqrt(2.0);
		CHECK_VEC(r.dir, s, 0, -s, TOL);
		r = ray_ok(&c, -1, 0);
		CHECK_VEC(r.dir, -s, 0, -s, TOL);
	}
	/* fov 60: d = 2 / tan 30 = 2 sqrt3; edge ray at 30 deg from forward */
	d.fov_deg = 60;
	if (init(&c, d, 200, 100)) {
		CHECK_NEAR(c.pinhole_distance, 2 * sqrt(3.0), TOL);
		struct ray r = ray_ok(&c, 1, 0);
		CHECK_VEC(r.origin, 0, 0, 10 - 2 * sqrt(3.0), TOL);
		CHECK_NEAR(v3_dot(r.dir, c.forward), cos(PI / 6), TOL);
		/* vertical half-angle: atan(1 / (2 sqrt3)) for half_height 1 */
		r = ray_ok(&c, 0, 1);
		CHECK_NEAR(acos(v3_dot(r.dir, c.forward)), atan(1 / (2 * sqrt(3.0))), 1e-9);
		CHECK(r.dir.y > 0);
	}
}

/* fov_deg = 0 leaves pinhole_distance in charge; a negative fov is bad
 * input, refused rather than silently ignored. */
static void pinhole_fov_zero_uses_distance(void)
{
	struct camera c;
	struct srt_camera_desc d = desc_z(SRT_CAMERA_PINHOLE);
	d.pinhole_distance = 3;
	d.fov_deg = 0;
	if (init(&c, d, 200, 100)) {
		CHECK_NEAR(c.pinhole_distance, 3.0, TOL);
		CHECK_VEC(ray_ok(&c, 0, 0).origin, 0, 0, 7, TOL);
	}
	d.fov_deg = -5;
	struct srt_error err = {0};
	CHECK(!camera_init(&c, &d, 200, 100, &err));
	CHECK(err.code == SRT_ERR_INVALID && strstr(err.message, "fov") != NULL);
}

static void pinhole_rotated(void)
{
	struct camera c;
	/* P_s = (1,2,3) + 2 (1,0,0) = (3,2,3);
	 * (1,1): norm(2 (1,0,0) + 2 (0,-1,0) + (0,0,1)) = (2,-2,1)/3 */
	if (!init(&c, desc_x(SRT_CAMERA_PINHOLE), 200, 100))
		return;
	struct ray r = ray_ok(&c, 1, 1);
	CHECK_VEC(r.origin, 3, 2, 3, TOL);
	CHECK_VEC(r.dir, 2.0 / 3, -2.0 / 3, 1.0 / 3, TOL);
	r = ray_ok(&c, 0, 0);
	CHECK_VEC(r.dir, 1, 0, 0, TOL);
}

/* ---- fisheye 180 ------------------------------------------------------- */

static void fisheye180_rays(void)
{
	struct camera c;
	/* 200 x 100: aspect_x = 2, aspect_y = 1; x = 2i, y = j */
	if (!init(&c, desc_z(SRT_CAMERA_FISHEYE180), 200, 100))
		return;
	CHECK_NEAR(c.aspect_x, 2.0, TOL);
	CHECK_NEAR(c.aspect_y, 1.0, TOL);
	struct ray r = ray_ok(&c, 0, 0);
	CHECK_VEC(r.origin, 0, 0, 10, TOL);
	CHECK_VEC(r.dir, 0, 0, -1, TOL);
	/* i = 0.25: x = 0.5 = v, dir = (0.5, 0, -sqrt(0.75)), theta = asin v = 30 deg */
	r = ray_ok(&c, 0.25, 0);
	CHECK_VEC(r.origin, 0, 0, 10, TOL);
	CHECK_VEC(r.dir, 0.5, 0, -sqrt(0.75), TOL);
	CHECK_NEAR(acos(-r.dir.z), PI / 6, 1e-12);
	/* rim: i = 0.5 -> x = 1 looks along right; j = 1 -> y = 1 along up */
	CHECK_VEC(ray_ok(&c, 0.5, 0).dir, 1, 0, 0, TOL);
	CHECK_VEC(ray_ok(&c, 0, 1).dir, 0, 1, 0, TOL);
	CHECK_VEC(ray_ok(&c, 0, -1).dir, 0, -1, 0, TOL);
	/* off-axis (0.075, 0.2): x = 0.15, y = 0.2, v = 0.25,
	 * dir = (0.15, 0.2, -sqrt(1 - 0.0625)) */
	r = ray_ok(&c, 0.075, 0.2);
	CHECK_VEC(r.dir, 0.15, 0.2, -sqrt(0.9375), TOL);
	/* pixel (125, 25): (i, j) = (0.255, 0.49), x = 0.51, y = 0.49,
	 * v^2 = 0.2601 + 0.2401 = 0.5002, dir = (0.51, 0.49, -sqrt(0.4998)) */
	double i, j;
	camera_pixel_ij(&c, 125.5, 25.5, &i, &j);
	r = ray_ok(&c, i, j);
	CHECK_VEC(r.dir, 0.51, 0.49, -sqrt(0.4998), TOL);
	/* outside the inscribed circle: no ray */
	struct ray none;
	CHECK(!ray_at_ij(&c, 0.6, 0, &none));       /* x = 1.2 */
	CHECK(!ray_at_ij(&c, 1, 1, &none));         /* image corner */
	camera_pixel_ij(&c, 0.5, 0.5, &i, &j);      /* pixel (0,0) */
	CHECK(!ray_at_ij(&c, i, j, &none));
	CHECK(!ray_at_ij(&c, 0.4, 0.7, &none));     /* x = 0.8, y = 0.7: v^2 = 1.13 */
}

static void fisheye180_portrait_and_rotated(void)
{
	struct camera c;
	/* 100 x 200: aspect_x = 1, aspect_y = 2; j = 0.25 -> y = 0.5 */
	if (init(&c, desc_z(SRT_CAMERA_FISHEYE180), 100, 200)) {
		CHECK_NEAR(c.aspect_x, 1.0, TOL);
		CHECK_NEAR(c.aspect_y, 2.0, TOL);
		CHECK_VEC(ray_ok(&c, 0, 0.25).dir, 0, 0.5, -sqrt(0.75), TOL);
		CHECK_VEC(ray_ok(&c, 0.6, 0).dir, 0.6, 0, -0.8, TOL);
		struct ray none;
		CHECK(!ray_at_ij(&c, 0, 0.6, &none)); /* y = 1.2 */
	}
	/* looking along +x, right = -y: i = 0.25 -> 0.5 right + sqrt.75 f */
	if (init(&c, desc_x(SRT_CAMERA_FISHEYE180), 200, 100)) {
		struct ray r = ray_ok(&c, 0.25, 0);
		CHECK_VEC(r.origin, 1, 2, 3, TOL);
		CHECK_VEC(r.dir, sqrt(0.75), -0.5, 0, TOL);
		CHECK_VEC(ray_ok(&c, 0, -0.5).dir, sqrt(0.75), 0, -0.5, TOL);
	}
	/* the rectangle plays no role for the fisheye: real_width 0 is fine */
	struct srt_camera_desc d = desc_z(SRT_CAMERA_FISHEYE180);
	d.real_width = 0;
	struct srt_error err = {.code = SRT_OK};
	CHECK(camera_init(&c, &d, 200, 100, &err));
}

/* Property: theta = asin v over the whole disc, dir unit, forward >= 0. */
static void fisheye180_theta_law(void)
{
	struct camera c;
	if (!init(&c, desc_z(SRT_CAMERA_FISHEYE180), 100, 100))
		return;
	int bad = 0;
	for (int k = 0; k < 1000; k++) {
		double v = k / 1000.0, phi = k * 0.7;
		double i = v * cos(phi), j = v * sin(phi);
		struct ray r;
		if (!ray_at_ij(&c, i, j, &r)) {
			bad++; /* v < 1 here: the ray must exist */
			continue;
		}
		double th = atan2(hypot(r.dir.x, r.dir.y), -r.dir.z);
		if (fabs(th - asin(fmin(1, hypot(i, j)))) > 1e-7 ||
		    fabs(v3_len(r.dir) - 1) > 1e-12)
			bad++;
	}
	CHECK(bad == 0);
}

/* ---- fisheye 360 ------------------------------------------------------- */

static void fisheye360_theta_values(void)
{
	/* asin(2v) on [0, 1/2], pi - asin(2 (1 - v)) on (1/2, 1] */
	CHECK_NEAR(camera_fisheye360_theta(0.0), 0.0, TOL);
	CHECK_NEAR(camera_fisheye360_theta(0.1), asin(0.2), TOL);
	CHECK_NEAR(camera_fisheye360_theta(0.25), PI / 6, TOL);  /* asin 0.5 */
	CHECK_NEAR(camera_fisheye360_theta(0.5), PI / 2, TOL);
	CHECK_NEAR(camera_fisheye360_theta(0.75), 5 * PI / 6, TOL); /* pi - asin 0.5 */
	CHECK_NEAR(camera_fisheye360_theta(0.9), PI - asin(0.2), 1e-12);
	CHECK_NEAR(camera_fisheye360_theta(1.0), PI, TOL);
	/* sqrt3/4 -> asin(sqrt3/2) = 60 deg; 1 - sqrt3/4 -> 120 deg */
	CHECK_NEAR(camera_fisheye360_theta(sqrt(3.0) / 4), PI / 3, 1e-12);
	CHECK_NEAR(camera_fisheye360_theta(1 - sqrt(3.0) / 4), 2 * PI / 3, 1e-12);
}

/* Over a fine sweep the law is non-decreasing and continuous. Near v = 1/2
 * theta ~ pi/2 -+ 2 sqrt|v - 1/2|, so the largest step of h = 1e-5 is
 * ~2 sqrt(h) = 0.0063 there; a jump would be far bigger than 0.01. */
static void fisheye360_theta_sweep(void)
{
	const int n = 100000;
	double prev = camera_fisheye360_theta(0.0), maxstep = 0;
	int nonmono = 0, nonfinite = 0;
	for (int k = 1; k <= n; k++) {
		double th = camera_fisheye360_theta((double)k / n);
		if (!isfinite(th))
			nonfinite++;
		if (!(th >= prev))
			nonmono++;
		maxstep = fmax(maxstep, fabs(th - prev));
		prev = th;
	}
	CHECK(nonfinite == 0);
	CHECK(nonmono == 0);
	CHECK(maxstep < 0.01);
	CHECK_NEAR(prev, PI, TOL);
	/* just either side of 1/2 */
	CHECK_NEAR(camera_fisheye360_theta(0.5 - 1e-12), PI / 2, 1e-5);
	CHECK_NEAR(camera_fisheye360_theta(0.5 + 1e-12), PI / 2, 1e-5);
	CHECK(camera_fisheye360_theta(0.5 + 1e-12) > camera_fisheye360_theta(0.5 - 1e-12));
}

static void fisheye360_rays(void)
{
	struct camera c;
	/* 200 x 100: x = 2i, y = j; dir = sin th (x/v right + y/v up) + cos th f */
	if (!init(&c, desc_z(SRT_CAMERA_FISHEYE360), 200, 100))
		return;
	double h3 = sqrt(3.0) / 2;
	struct ray r = ray_ok(&c, 0, 0); /* v = 0: forward, no 0/0 */
	CHECK_VEC(r.origin, 0, 0, 10, TOL);
	CHECK_VEC(r.dir, 0, 0, -1, TOL);
	CHECK_VEC(ray_ok(&c, 1e-200, 0).dir, 0, 0, -1, TOL); /* tiny v stays finite */
	/* along i: v = 0.25 (30 deg), 0.5 (90), 0.75 (150), 1 (180) */
	CHECK_VEC(ray_ok(&c, 0.125, 0).dir, 0.5, 0, -h3, TOL);
	CHECK_VEC(ray_ok(&c, 0.25, 0).dir, 1, 0, 0, TOL);
	CHECK_VEC(ray_ok(&c, 0.375, 0).dir, 0.5, 0, h3, TOL);
	CHECK_VEC(ray_ok(&c, 0.5, 0).dir, 0, 0, 1, TOL);
	/* j = -0.5: y = -0.5, v = 0.5, sideways down */
	CHECK_VEC(ray_ok(&c, 0, -0.5).dir, 0, -1, 0, TOL);
	/* off-axis front disc: (0.075, 0.2) -> x = 0.15, y = 0.2, v = 0.25,
	 * dir = 0.5 (0.6, 0.8) + h3 f = (0.3, 0.4, -h3) */
	CHECK_VEC(ray_ok(&c, 0.075, 0.2).dir, 0.3, 0.4, -h3, TOL);
	/* back ring: (0.225, 0.6) -> x = 0.45, y = 0.6, v = 0.75, theta 150:
	 * dir = 0.5 (0.6, 0.8) - h3 f = (0.3, 0.4, h3) */
	CHECK_VEC(ray_ok(&c, 0.225, 0.6).dir, 0.3, 0.4, h3, TOL);
	/* pixel (125, 25): x = 0.51, y = 0.49, v = sqrt(0.5002) =
	 * 0.7072481884034769, theta = pi - asin(2 (1 - v)) = 2.516091491777053,
	 * dir = (0.42220942057486316, 0.4056521883954568, 0.8106697892655277)
	 * (python3 from these formulas) */
	double i, j;
	camera_pixel_ij(&c, 125.5, 25.5, &i, &j);
	CHECK_VEC(ray_ok(&c, i, j).dir, 0.42220942057486316, 0.4056521883954568,
		  0.8106697892655277, 1e-12);
	struct ray none;
	CHECK(!ray_at_ij(&c, 0.6, 0, &none)); /* x = 1.2 */
	CHECK(!ray_at_ij(&c, -1, 1, &none));  /* corner */
	camera_pixel_ij(&c, 199.5, 99.5, &i, &j);
	CHECK(!ray_at_ij(&c, i, j, &none));
}

static void fisheye360_rotated(void)
{
	struct camera c;
	/* along +x, right = (0,-1,0), up = (0,0,1); on 200 x 100:
	 * i = 0.25 -> sideways = right = (0,-1,0); i = 0.5 -> back = (-1,0,0);
	 * j = 0.75 -> y = 0.75, theta 150: 0.5 up - h3 f = (-h3, 0, 0.5) */
	if (!init(&c, desc_x(SRT_CAMERA_FISHEYE360), 200, 100))
		return;
	double h3 = sqrt(3.0) / 2;
	struct ray r = ray_ok(&c, 0.25, 0);
	CHECK_VEC(r.origin, 1, 2, 3, TOL);
	CHECK_VEC(r.dir, 0, -1, 0, TOL);
	CHECK_VEC(ray_ok(&c, 0.5, 0).dir, -1, 0, 0, TOL);
	CHECK_VEC(ray_ok(&c, 0, 0.75).dir, -h3, 0, 0.5, TOL);
	CHECK_VEC(ray_ok(&c, 0, 0).dir, 1, 0, 0, TOL);
}

/* Property: the angle of every 360 ray from forward equals the law at v. */
static void fisheye360_angle_matches_law(void)
{
	struct camera c;
	if (!init(&c, desc_z(SRT_CAMERA_FISHEYE360), 100, 100))
		return;
	int bad = 0;
	for (int k = 1; k < 1000; k++) {
		double v = k / 1000.0, phi = k * 1.3;
		struct ray r;
		if (!ray_at_ij(&c, v * cos(phi), v * sin(phi), &r)) {
			bad++;
			continue;
		}
		double th = atan2(hypot(r.dir.x, r.dir.y), -r.dir.z);
		/* lateral part points along (cos phi, sin phi) */
		double lat = hypot(r.dir.x, r.dir.y);
		if (fabs(th - camera_fisheye360_theta(v)) > 1e-7 ||
		    fabs(v3_len(r.dir) - 1) > 1e-12 ||
		    (lat > 1e-9 && fabs(r.dir.x / lat - cos(phi)) > 1e-9))
			bad++;
	}
	CHECK(bad == 0);
}

/* ---- validation -------------------------------------------------------- */

static void expect_invalid(struct srt_camera_desc d, int w, int h, const char *field)
{
	struct camera c;
	struct srt_error err = {.code = SRT_OK};
	bool ok = camera_init(&c, &d, w, h, &err);
	CHECK(!ok);
	CHECK(err.code == SRT_ERR_INVALID);
	if (field && !strstr(err.message, field)) {
		CHECK(!"error message does not name the field");
		fprintf(stderr, "    want \"%s\" in: %s\n", field, err.message);
	}
	/* err may be NULL */
	CHECK(!camera_init(&c, &d, w, h, NULL));
}

static void init_rejects(void)
{
	struct srt_camera_desc d = desc_z(SRT_CAMERA_PINHOLE);
	d.look_at = d.position;
	expect_invalid(d, 200, 100, "look_at");

	d = desc_z(SRT_CAMERA_PINHOLE);
	d.up = (struct srt_vec3){0, 0, 2}; /* parallel to f = -z */
	expect_invalid(d, 200, 100, "up");
	d.up = (struct srt_vec3){0, 0, -1}; /* same direction as f */
	expect_invalid(d, 200, 100, "up");
	d.up = (struct srt_vec3){0, 0, 0};
	expect_invalid(d, 200, 100, "up");

	/* beyond SRT_MAX_COORD: refused, not an all-background image */
	d = desc_z(SRT_CAMERA_PLAIN);
	d.position.z = 1e200;
	expect_invalid(d, 200, 100, "position");
	d = desc_z(SRT_CAMERA_PLAIN);
	d.look_at.x = -1e151;
	expect_invalid(d, 200, 100, "look_at");
	/* a view direction of 1e-310 (subnormal) still normalises */
	d = desc_z(SRT_CAMERA_PLAIN);
	d.position = (struct srt_vec3){0, 0, 1e-310};
	d.look_at = (struct srt_vec3){0, 0, 0};
	struct camera cam;
	struct srt_error e = {0};
	if (CHECK(camera_init(&cam, &d, 200, 100, &e)))
		CHECK_VEC(cam.forward, 0, 0, -1, 0);

	d = desc_z(SRT_CAMERA_PLAIN);
	d.real_width = 0;
	expect_invalid(d, 200, 100, "real_width");
	d = desc_z(SRT_CAMERA_PINHOLE);
	d.real_width = -1;
	expect_invalid(d, 200, 100, "real_width");

	d = desc_z(SRT_CAMERA_PINHOLE);
	d.fov_deg = 180;
	expect_invalid(d, 200, 100, "fov");
	d.fov_deg = 270;
	expect_invalid(d, 200, 100, "fov");

	d = desc_z(SRT_CAMERA_PINHOLE);
	d.fov_deg = 0;
	d.pinhole_distance = -2;
	expect_invalid(d, 200, 100, "pinhole_distance");

	d = desc_z(SRT_CAMERA_PLAIN);
	d.position.x = NAN;
	expect_invalid(d, 200, 100, "position");
	d.position.x = INFINITY;
	expect_invalid(d, 200, 100, "position");

	d = desc_z(SRT_CAMERA_PLAIN);
	expect_invalid(d, 0, 100, NULL);
	expect_invalid(d, 200, -1, NULL);
	expect_invalid(d, SRT_MAX_IMAGE_SIDE + 1, 100, NULL);
	expect_invalid(d, 100, SRT_MAX_IMAGE_SIDE + 1, NULL);
	d.kind = SRT_CAMERA_FISHEYE360;
	expect_invalid(d, 0, 0, NULL);

	/* other non-finite inputs (the header: "finite values") */
	d = desc_z(SRT_CAMERA_PLAIN);
	d.look_at.y = NAN;
	expect_invalid(d, 200, 100, NULL);
	d = desc_z(SRT_CAMERA_PLAIN);
	d.up.z = INFINITY;
	expect_invalid(d, 200, 100, NULL);
	d = desc_z(SRT_CAMERA_PLAIN);
	d.real_width = NAN;
	expect_invalid(d, 200, 100, NULL);
}

static void init_accepts_limits(void)
{
	struct camera c;
	struct srt_error err = {.code = SRT_OK};
	struct srt_camera_desc d = desc_z(SRT_CAMERA_PINHOLE);
	d.fov_deg = 179.9; /* just below the limit */
	CHECK(camera_init(&c, &d, 200, 100, &err));
	CHECK_NEAR(c.pinhole_distance, 2 / tan(89.95 * PI / 180), 1e-12);
	d = desc_z(SRT_CAMERA_PLAIN);
	CHECK(camera_init(&c, &d, SRT_MAX_IMAGE_SIDE, 1, &err)); /* == max is fine */
	CHECK(camera_init(&c, &d, 1, 1, &err));
}

/* The array calls are the single calls n times: a 180-degree fisheye's
 * image corners give no ray (NaN, valid 0), the rest give the ray of
 * srt_camera_ray, and projecting those rays' points 3 along them comes
 * back to the pixels; a point behind gives NaN. */
static void arrays_are_the_single_calls(void)
{
	struct srt_camera_desc d = {.kind = SRT_CAMERA_FISHEYE, .position = {1, 2, 3},
				    .look_at = {1, 2, 0}, .up = {0, 1, 0}};
	struct srt_camera *cam = srt_camera_create(&d, 64, 48, NULL);
	if (!CHECK(cam != NULL))
		return;
	enum { N = 7 };
	const double px[2 * N] = {0.5, 0.5, 32, 24, 10.25, 30.5, 63.5, 47.5, 40, 2, 1e300, 5, 20, 20};
	double o[3 * N], dir[3 * N], pts[3 * N], back[2 * N];
	uint8_t ok[N], ok2[N];
	size_t good = srt_camera_rays(cam, N, px, o, dir, ok);
	size_t want = 0;
	for (int i = 0; i < N; i++) {
		struct srt_vec3 so, sd;
		bool one = srt_camera_ray(cam, px[2 * i], px[2 * i + 1], 0.5, 0.5, &so, &sd);
		want += one;
		CHECK(ok[i] == one);
		if (one)
			CHECK(o[3 * i] == so.x && o[3 * i + 1] == so.y && o[3 * i + 2] == so.z &&
			      dir[3 * i] == sd.x && dir[3 * i + 1] == sd.y && dir[3 * i + 2] == sd.z);
		else
			CHECK(isnan(o[3 * i]) && isnan(dir[3 * i + 2]));
		for (int c = 0; c < 3; c++)
			pts[3 * i + c] = ok[i] ? o[3 * i + c] + 3 * dir[3 * i + c] : 10; /* behind */
	}
	CHECK(good == want && good == 4 && !ok[0] && !ok[3] && !ok[5]);
	/* the seventh ray's point, moved behind the camera (it looks down -z
	 * from z = 3) */
	pts[3 * 6 + 2] = 3.5;
	CHECK(srt_camera_project_points(cam, N, pts, back, ok2) == 3);
	for (int i = 0; i < N; i++)
		if (ok[i] && i != 6) {
			CHECK(ok2[i]);
			CHECK_NEAR(back[2 * i], px[2 * i], 1e-9);
			CHECK_NEAR(back[2 * i + 1], px[2 * i + 1], 1e-9);
		}
	CHECK(!ok2[6] && isnan(back[12]) && isnan(back[13]));
	CHECK(srt_camera_rays(cam, N, px, NULL, NULL, NULL) == 4);
	srt_camera_destroy(cam);
}

const struct test_case tests_camera[] = {
	{"arrays_are_the_single_calls", arrays_are_the_single_calls},
	{"basis_down_z", basis_down_z},
	{"basis_rotated_and_oblique_up", basis_rotated_and_oblique_up},
	{"pixel_coordinates", pixel_coordinates},
	{"plain_rays", plain_rays},
	{"plain_explicit_height_and_rotated", plain_explicit_height_and_rotated},
	{"pinhole_rays", pinhole_rays},
	{"pinhole_fov", pinhole_fov},
	{"pinhole_fov_zero_uses_distance", pinhole_fov_zero_uses_distance},
	{"pinhole_rotated", pinhole_rotated},
	{"fisheye180_rays", fisheye180_rays},
	{"fisheye180_portrait_and_rotated", fisheye180_portrait_and_rotated},
	{"fisheye180_theta_law", fisheye180_theta_law},
	{"fisheye360_theta_values", fisheye360_theta_values},
	{"fisheye360_theta_sweep", fisheye360_theta_sweep},
	{"fisheye360_rays", fisheye360_rays},
	{"fisheye360_rotated", fisheye360_rotated},
	{"fisheye360_angle_matches_law", fisheye360_angle_matches_law},
	{"init_rejects", init_rejects},
	{"init_accepts_limits", init_accepts_limits},
	{NULL, NULL},
};
