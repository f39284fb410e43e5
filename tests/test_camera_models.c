/* Every camera model, forward and inverse (issue 3, items 1-3):
 * - seeded property round trips over the whole valid field of each model
 *   and several parameter sets: image point -> ray -> point -> image point
 *   to 1e-6 pixel, direction -> image point -> direction to 1e-9 radian;
 * - values derived by hand for each model;
 * - the edges of the valid field and of the image circle;
 * - the thin lens;
 * - the JSON camera file;
 * - bad input, each refused with "camera: field: what".
 * Unless said otherwise the camera sits at (0, 0, 10) looking down -z with
 * y up: right = +x, up = +y, forward = -z, so a camera-frame direction
 * (x right, y down, z forward) is the world direction (x, -y, -z). */
#include <cJSON.h>
#include <float.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "camera/camera.h"
#include "camera/model.h"
#include "test.h"

static struct srt_camera_desc base(enum srt_camera_kind kind)
{
	return (struct srt_camera_desc){.kind = kind,
					.position = {0, 0, 10},
					.look_at = {0, 0, 0},
					.up = {0, 1, 0},
					.real_width = 2,
					.fov_deg = kind == SRT_CAMERA_PINHOLE ? 60 : 0};
}

static bool make(struct camera *cam, struct srt_camera_desc d, int w, int h)
{
	struct srt_error err = {.code = SRT_OK};
	if (!camera_init(cam, &d, w, h, &err)) {
		CHECK(!"camera_init failed unexpectedly");
		fprintf(stderr, "    camera_init: %s\n", err.message);
		return false;
	}
	return true;
}

/* ---- the parameter sets ---------------------------------------------------- */

struct model_case {
	const char *name;
	struct srt_camera_desc d;
	int w, h;
	double min_valid; /* share of sampled image points that must have a ray */
};

static int model_cases(struct model_case *out)
{
	int n = 0;
	struct srt_camera_desc d;
#define ADD(nm, desc, W, H, share) (out[n++] = (struct model_case){nm, desc, W, H, share})
	d = base(SRT_CAMERA_PLAIN);
	d.real_width = 4;
	ADD("plain", d, 320, 240, 1.0);
	ADD("pinhole thesis fov 60", base(SRT_CAMERA_PINHOLE), 320, 240, 1.0);
	d = base(SRT_CAMERA_PINHOLE);
	d.pinhole_distance = 1.5, d.fov_deg = 0, d.real_height = 1.2;
	ADD("pinhole thesis distance, own height", d, 300, 200, 1.0);
	d = base(SRT_CAMERA_PINHOLE);
	d.fx = 500, d.fy = 480, d.cx = 330.25, d.cy = 250.5;
	ADD("pinhole intrinsics", d, 640, 480, 1.0);
	d = base(SRT_CAMERA_PINHOLE);
	d.fx = 520, d.fy = 515, d.k1 = -0.28, d.k2 = 0.07, d.p1 = 2e-4, d.p2 = -1e-4;
	ADD("pinhole radtan typical", d, 640, 480, 1.0);
	d = base(SRT_CAMERA_PINHOLE);
	d.fx = 250, d.fy = 250, d.k1 = -0.45, d.k2 = 0.2, d.k3 = -0.03, d.p1 = 1e-3,
	d.p2 = 2e-3;
	ADD("pinhole radtan strong barrel", d, 640, 480, 0.5);
	d = base(SRT_CAMERA_PINHOLE);
	d.fx = 300, d.k1 = 0.3, d.k2 = 0.05, d.p1 = -3e-3;
	ADD("pinhole radtan pincushion", d, 500, 500, 1.0);
	d = base(SRT_CAMERA_PINHOLE);
	d.aperture = 0.5, d.focus_distance = 8;
	ADD("pinhole thin lens", d, 320, 240, 1.0);
	ADD("fisheye thesis orthographic 180", base(SRT_CAMERA_FISHEYE), 400, 300, 0.5);
	d = base(SRT_CAMERA_FISHEYE);
	d.law = SRT_FISHEYE_EQUIDISTANT, d.fov_deg = 360, d.circle = SRT_CIRCLE_DIAGONAL;
	ADD("fisheye equidistant 360 diagonal", d, 400, 300, 0.99);
	d = base(SRT_CAMERA_FISHEYE);
	d.law = SRT_FISHEYE_EQUISOLID, d.fov_deg = 360, d.circle = SRT_CIRCLE_FILL_WIDTH;
	ADD("fisheye equisolid 360 fill width", d, 400, 300, 0.5);
	d = base(SRT_CAMERA_FISHEYE);
	d.law = SRT_FISHEYE_STEREOGRAPHIC, d.fov_deg = 300;
	ADD("fisheye stereographic 300", d, 300, 400, 0.5);
	d = base(SRT_CAMERA_FISHEYE);
	d.law = SRT_FISHEYE_EQUIDISTANT, d.fx = 60, d.fy = 62, d.cx = 190, d.cy = 160;
	ADD("fisheye equidistant fx, whole field", d, 400, 300, 0.5);
	ADD("fisheye360 thesis", base(SRT_CAMERA_FISHEYE360), 400, 300, 0.5);
	d = base(SRT_CAMERA_FISHEYE360);
	d.circle = SRT_CIRCLE_DIAGONAL;
	ADD("fisheye360 diagonal", d, 400, 300, 0.99);
	d = base(SRT_CAMERA_KANNALA_BRANDT);
	d.k1 = -0.01, d.k2 = 0.005, d.k3 = -0.002, d.k4 = 3e-4, d.fov_deg = 220;
	ADD("kannala-brandt fov 220", d, 400, 400, 0.5);
	d = base(SRT_CAMERA_KANNALA_BRANDT);
	d.k1 = 0.1, d.k2 = -0.05, d.fx = 90, d.fy = 92;
	ADD("kannala-brandt fx, monotone field", d, 400, 400, 0.3);
	d = base(SRT_CAMERA_DOUBLE_SPHERE);
	d.xi = -0.2, d.alpha = 0.6, d.fov_deg = 195;
	ADD("double sphere alpha 0.6 fov 195", d, 400, 400, 0.5);
	d = base(SRT_CAMERA_DOUBLE_SPHERE);
	d.xi = 0.5, d.alpha = 0.3, d.fx = 120, d.fy = 120;
	ADD("double sphere fx, whole field", d, 500, 400, 0.3);
	d = base(SRT_CAMERA_DOUBLE_SPHERE);
	d.xi = 0.9, d.alpha = 0.9, d.fx = 150, d.fy = 150;
	ADD("double sphere alpha 0.9 (inverse disc)", d, 400, 400, 0.3);
	d = base(SRT_CAMERA_UCM);
	d.alpha = 0.6, d.fov_deg = 200, d.circle = SRT_CIRCLE_FILL_WIDTH;
	ADD("ucm alpha 0.6 fov 200", d, 400, 300, 0.5);
	d = base(SRT_CAMERA_UCM);
	d.alpha = 0.3;
	ADD("ucm alpha 0.3 fov 180", d, 300, 300, 0.5);
	d = base(SRT_CAMERA_EUCM);
	d.alpha = 0.6, d.beta = 1.1, d.fov_deg = 190;
	ADD("eucm alpha 0.6 beta 1.1", d, 400, 400, 0.5);
	d = base(SRT_CAMERA_EUCM);
	d.alpha = 0.8, d.beta = 0.7, d.fx = 110, d.fy = 100;
	ADD("eucm alpha 0.8 beta 0.7 whole field", d, 400, 400, 0.3);
	ADD("equirectangular 360 x 180", base(SRT_CAMERA_EQUIRECTANGULAR), 640, 320, 1.0);
	d = base(SRT_CAMERA_EQUIRECTANGULAR);
	d.fov_deg = 200, d.vfov_deg = 100;
	ADD("equirectangular 200 x 100", d, 400, 200, 1.0);
	ADD("cylindrical 360", base(SRT_CAMERA_CYLINDRICAL), 720, 300, 1.0);
	d = base(SRT_CAMERA_CYLINDRICAL);
	d.fov_deg = 120, d.vfov_deg = 90;
	ADD("cylindrical 120 x 90", d, 400, 300, 1.0);
	/* rotated and placed elsewhere: the frame must not matter */
	d = base(SRT_CAMERA_DOUBLE_SPHERE);
	d.xi = 0.2, d.alpha = 0.55, d.fov_deg = 200;
	d.position = (struct srt_vec3){3, -2, 7}, d.look_at = (struct srt_vec3){4, 1, 5};
	d.up = (struct srt_vec3){0, 0, 1};
	ADD("double sphere rotated", d, 300, 300, 0.5);
	d = base(SRT_CAMERA_PINHOLE);
	d.fx = 400, d.k1 = -0.2, d.p2 = 5e-3;
	d.position = (struct srt_vec3){-1, 5, 2}, d.look_at = (struct srt_vec3){2, 0, -3};
	ADD("pinhole radtan rotated", d, 400, 300, 1.0);
#undef ADD
	return n;
}

#define MAX_CASES 40

/* Property 1: an image point with a ray, a point on it at a random
 * distance, projected back, lands on the image point to 1e-6 pixel. */
static void round_trip_image_point(void)
{
	struct model_case cases[MAX_CASES];
	int n = model_cases(cases);
	struct test_rng rng = {20261214};
	for (int c = 0; c < n; c++) {
		struct camera cam;
		if (!make(&cam, cases[c].d, cases[c].w, cases[c].h))
			continue;
		const int samples = 4000;
		int valid = 0, bad = 0;
		double worst = 0;
		for (int s = 0; s < samples; s++) {
			double px = test_rand(&rng) * cam.width, py = test_rand(&rng) * cam.height;
			struct ray r;
			if (!camera_generate(&cam, px, py, 0.5, 0.5, &r))
				continue;
			valid++;
			double t = pow(10.0, -0.5 + 3 * test_rand(&rng)); /* 0.3 .. 300 */
			double qx = NAN, qy = NAN;
			bool ok = camera_project(&cam, ray_at(&r, t), &qx, &qy);
			double e = ok ? fmax(fabs(qx - px), fabs(qy - py)) : INFINITY;
			worst = fmax(worst, e);
			if (!(e <= 1e-6))
				bad++;
		}
		if (!CHECK(bad == 0) || !CHECK(valid >= cases[c].min_valid * samples * 0.97))
			fprintf(stderr, "    %s: %d of %d valid, %d off, worst %g px\n",
				cases[c].name, valid, samples, bad, worst);
	}
}

/* Near a law's turning point (the orthographic law at 90 degrees, the 360
 * law at its 90 degree circle) dr/dtheta is 0, so an image radius in
 * double precision pins the angle only to about sqrt(1e-16) = 1e-8 rad;
 * directions within 1e-4 rad of it carry ~1e-12 rad and are included
 * everywhere else. */
static bool near_turning_point(const struct camera *cam, double theta)
{
	bool ortho = (cam->kind == SRT_CAMERA_FISHEYE && cam->law == SRT_FISHEYE_ORTHOGRAPHIC) ||
		     cam->kind == SRT_CAMERA_FISHEYE360;
	return ortho && fabs(theta - PI / 2) < 1e-4;
}

/* Property 2: a random direction the camera sees, projected and turned
 * back into a ray, gives the same direction to 1e-9 rad. Directions are
 * uniform on the sphere, so behind-the-camera ones are tried for every
 * model. The plain camera has one direction: there the point must lie on
 * its image point's ray. */
static void round_trip_direction(void)
{
	struct model_case cases[MAX_CASES];
	int n = model_cases(cases);
	struct test_rng rng = {777};
	for (int c = 0; c < n; c++) {
		struct camera cam;
		if (!make(&cam, cases[c].d, cases[c].w, cases[c].h))
			continue;
		const int samples = 4000;
		int seen = 0, bad = 0, behind = 0;
		double worst = 0;
		for (int s = 0; s < samples; s++) {
			double z = 2 * test_rand(&rng) - 1, phi = 2 * PI * test_rand(&rng);
			double rr = sqrt(fmax(0.0, 1 - z * z));
			struct vec3 dir = v3(rr * cos(phi), rr * sin(phi), z), p;
			if (cam.kind == SRT_CAMERA_PLAIN) {
				/* a point in front of the rectangle */
				p = v3_add(cam.position, v3((test_rand(&rng) - 0.5) * 5,
							    (test_rand(&rng) - 0.5) * 4,
							    -20 * test_rand(&rng)));
			} else {
				p = v3_madd(cam.center, dir, pow(10.0, 2 * test_rand(&rng) - 0.5));
			}
			double px, py;
			if (!camera_project(&cam, p, &px, &py))
				continue;
			struct vec3 local = camera_to_local_dir(&cam, dir);
			double theta = atan2(hypot(local.x, local.y), local.z);
			if (near_turning_point(&cam, theta))
				continue;
			seen++;
			behind += theta > PI / 2;
			struct ray r;
			double e;
			if (!camera_generate(&cam, px, py, 0.5, 0.5, &r)) {
				e = INFINITY;
			} else if (cam.kind == SRT_CAMERA_PLAIN) {
				struct vec3 off = v3_sub(p, r.origin);
				e = v3_len(v3_cross(off, r.dir)) / fmax(1.0, v3_len(off));
			} else {
				e = v3_angle(r.dir, dir);
			}
			worst = fmax(worst, e);
			if (!(e <= 1e-9))
				bad++;
		}
		if (!CHECK(bad == 0) || !CHECK(seen >= 100))
			fprintf(stderr, "    %s: %d seen (%d behind), %d off, worst %g rad\n",
				cases[c].name, seen, behind, bad, worst);
		/* the wide models must see behind themselves */
		bool panorama = cam.kind == SRT_CAMERA_EQUIRECTANGULAR ||
				cam.kind == SRT_CAMERA_CYLINDRICAL;
		bool wide = panorama ? cam.hfov > PI + 0.1 : cam.theta_max > PI / 2 + 0.1;
		if (wide && cam.kind != SRT_CAMERA_PLAIN && !CHECK(behind > 0))
			fprintf(stderr, "    %s: nothing behind seen\n", cases[c].name);
	}
}

/* ---- values derived by hand ------------------------------------------------ */

/* The image point of a world direction seen from the camera's centre. */
static bool project_dir(const struct camera *cam, struct vec3 dir, double *px, double *py)
{
	return camera_project(cam, v3_madd(cam->center, dir, 5), px, py);
}

static void expect_pixel(const struct camera *cam, struct vec3 dir, double wx, double wy)
{
	double px = NAN, py = NAN;
	CHECK(project_dir(cam, v3_norm(dir), &px, &py));
	CHECK_NEAR(px, wx, 1e-9);
	CHECK_NEAR(py, wy, 1e-9);
	struct ray r;
	if (CHECK(camera_generate(cam, wx, wy, 0.5, 0.5, &r)))
		CHECK_NEAR(v3_angle(r.dir, v3_norm(dir)), 0, 1e-12);
}

static void hand_fisheye_laws(void)
{
	struct camera c;
	struct srt_camera_desc d = base(SRT_CAMERA_FISHEYE);
	/* equidistant 360 on 400 x 400: R = 200, f = 200 / pi. r = 100 px is
	 * pi/2: sideways; r = 200 is pi: straight back; below the centre is
	 * camera +y, world -up */
	d.law = SRT_FISHEYE_EQUIDISTANT, d.fov_deg = 360;
	if (make(&c, d, 400, 400)) {
		CHECK_NEAR(c.fx, 200 / PI, 1e-12);
		expect_pixel(&c, v3(1, 0, 0), 300, 200);
		expect_pixel(&c, v3(0, -1, 0), 200, 300);
		/* 135 degrees: r = 150 px, along up (image up) */
		expect_pixel(&c, v3(0, 1, 1), 200, 50);
		struct ray r;
		CHECK(camera_generate(&c, 200, 0, 0.5, 0.5, &r)); /* the rim */
		CHECK_VEC(r.dir, 0, 0, 1, 1e-12);
	}
	/* equisolid 360: f = 200 / (2 sin 90) = 100; 90 degrees at r = 2 f
	 * sin 45 = 100 sqrt2 */
	d.law = SRT_FISHEYE_EQUISOLID;
	if (make(&c, d, 400, 400)) {
		CHECK_NEAR(c.fx, 100, 1e-12);
		expect_pixel(&c, v3(-1, 0, 0), 200 - 100 * sqrt(2.0), 200);
	}
	/* stereographic 180: f = 200 / (2 tan 45) = 100. r = 100 px: tan(t/2) =
	 * 1/2, sin t = 2 (1/2) / (1 + 1/4) = 0.8, cos t = 0.6 */
	d.law = SRT_FISHEYE_STEREOGRAPHIC, d.fov_deg = 180;
	if (make(&c, d, 400, 400)) {
		CHECK_NEAR(c.fx, 100, 1e-12);
		expect_pixel(&c, v3(0.8, 0, -0.6), 300, 200);
	}
	/* orthographic (the thesis's) on 400 x 300 inscribed: f = R = 150;
	 * 30 degrees up: r = 150 sin 30 = 75 */
	d = base(SRT_CAMERA_FISHEYE);
	if (make(&c, d, 400, 300)) {
		CHECK_NEAR(c.fx, 150, 1e-12);
		expect_pixel(&c, v3(0, 0.5, -sqrt(0.75)), 200, 75);
	}
	/* fill width: R = 200; diagonal: R = 250 */
	d.circle = SRT_CIRCLE_FILL_WIDTH;
	if (make(&c, d, 400, 300))
		CHECK_NEAR(c.fx, 200, 1e-12);
	d.circle = SRT_CIRCLE_DIAGONAL;
	if (make(&c, d, 400, 300))
		CHECK_NEAR(c.fx, 250, 1e-12);
}

static void hand_fisheye360(void)
{
	/* 400 x 400: R = 200, v = r / 200. 90 degrees on v = 1/2 (r = 100);
	 * 150 degrees at v = 1 - sin(150)/2 = 0.75 (r = 150) */
	struct camera c;
	if (!make(&c, base(SRT_CAMERA_FISHEYE360), 400, 400))
		return;
	expect_pixel(&c, v3(1, 0, 0), 300, 200);
	expect_pixel(&c, v3(0.5, 0, sqrt(0.75)), 350, 200);
	/* 30 degrees: v = sin(30)/2 = 0.25 (r = 50), image up */
	expect_pixel(&c, v3(0, 0.5, -sqrt(0.75)), 200, 150);
}

static void hand_kannala_brandt(void)
{
	/* k1 = 0.1, fx = fy = 100 on 200 x 200 (c = 100): theta = 0.5 rad to
	 * the right: theta_d = 0.5 (1 + 0.1 * 0.25) = 0.5125, px = 151.25 */
	struct camera c;
	struct srt_camera_desc d = base(SRT_CAMERA_KANNALA_BRANDT);
	d.k1 = 0.1, d.fx = 100;
	if (make(&c, d, 200, 200)) {
		expect_pixel(&c, v3(sin(0.5), 0, -cos(0.5)), 151.25, 100);
		/* theta = 2 rad (behind) downwards: theta_d = 2 (1 + 0.4) = 2.8:
		 * py = 100 + 280 is outside the image; with k1 = 0 it is 300: also
		 * outside. 1.2 rad: 1.2 (1 + 0.144) = 1.3728 -> py = 237.28 out;
		 * 0.8 rad down: 0.8 (1.064) = 0.8512 -> py = 185.12 */
		expect_pixel(&c, v3(0, -sin(0.8), -cos(0.8)), 100, 185.12);
	}
	/* default fov 180 with k = 0: f = R / (pi/2) */
	d = base(SRT_CAMERA_KANNALA_BRANDT);
	if (make(&c, d, 300, 300))
		CHECK_NEAR(c.fx, 150 / (PI / 2), 1e-12);
}

static void hand_double_sphere(void)
{
	/* xi = 0.5, alpha = 0.5, fx = 100, c = 100, 45 degrees right:
	 * d1 = 1, xi d1 + z = 0.5 + sqrt(1/2) = 1.2071067811865475,
	 * d2 = sqrt(1/2 + 1.2071067811865475^2) = 1.3989663259659066,
	 * den = 0.5 (d2 + 1.2071067811865475) = 1.3030365535762272,
	 * px = 100 + 100 sqrt(1/2) / den = 154.26607405953956 */
	struct camera c;
	struct srt_camera_desc d = base(SRT_CAMERA_DOUBLE_SPHERE);
	d.xi = 0.5, d.alpha = 0.5, d.fx = 100;
	if (make(&c, d, 200, 200))
		expect_pixel(&c, v3(1, 0, -1), 154.26607405953956, 100);
	/* xi = 0, alpha = 0: a pinhole, px = 100 + 100 tan(theta) */
	d.xi = 0, d.alpha = 0;
	if (make(&c, d, 200, 200))
		expect_pixel(&c, v3(0.5, 0, -1), 150, 100);
}

static void hand_ucm_eucm(void)
{
	/* UCM alpha 1/2: x / (d/2 + z/2) = 2 tan(theta/2), the stereographic
	 * law: 90 degrees at m = 2 -> px = 100 + 2 * 40 = 180 (fx 40) */
	struct camera c;
	struct srt_camera_desc d = base(SRT_CAMERA_UCM);
	d.alpha = 0.5, d.fx = 40;
	if (make(&c, d, 200, 200))
		expect_pixel(&c, v3(1, 0, 0), 180, 100);
	/* EUCM alpha 1, beta 1: x / d = sin(theta), orthographic: 30 degrees
	 * -> m = 0.5 -> py = 100 - 50 (image up) */
	d = base(SRT_CAMERA_EUCM);
	d.alpha = 1, d.beta = 1, d.fx = 100;
	if (make(&c, d, 200, 200))
		expect_pixel(&c, v3(0, 0.5, -sqrt(0.75)), 100, 50);
	/* EUCM alpha 0.5, beta 4: (1, 0, 1)/sqrt2: d = sqrt(4/2 + 1/2) =
	 * sqrt(2.5), den = 0.5 sqrt(2.5) + 0.5 sqrt(0.5) = 1.1441228056353685,
	 * px = 100 + 100 sqrt(0.5) / den = 161.8033988749895 */
	d.alpha = 0.5, d.beta = 4;
	if (make(&c, d, 200, 200))
		expect_pixel(&c, v3(1, 0, -1), 161.8033988749895, 100);
}

static void hand_panoramas(void)
{
	/* equirectangular 360 x 180 on 360 x 180: one pixel a degree */
	struct camera c;
	if (make(&c, base(SRT_CAMERA_EQUIRECTANGULAR), 360, 180)) {
		expect_pixel(&c, v3(1, 0, 0), 270, 90);   /* lon 90 */
		expect_pixel(&c, v3(-1, 1, 0), 90, 45);   /* lon -90, lat 45 */
		expect_pixel(&c, v3(0, 0, -1), 180, 90);  /* ahead */
		double px, py;
		CHECK(project_dir(&c, v3(0, 0, 1), &px, &py)); /* behind: the seam */
		CHECK(fabs(px - 180) == 180);
		CHECK(project_dir(&c, v3(0, -1, 0), &px, &py)); /* nadir */
		CHECK_NEAR(py, 180, 1e-12);
	}
	/* cylindrical 360 on 360 x 200: f = 360 / 2pi px/rad; 45 degrees up
	 * to the right: lon 90 -> px 270, h = tan 45 = 1 -> py = 100 - f */
	if (make(&c, base(SRT_CAMERA_CYLINDRICAL), 360, 200)) {
		expect_pixel(&c, v3(1, 1, 0), 270, 100 - 180 / PI);
		double px, py;
		CHECK(!project_dir(&c, v3(0, 1, 0), &px, &py)); /* the zenith has no height */
	}
	/* cylindrical vfov 90 on H 200: f_v = 100 / tan 45 = 100 */
	struct srt_camera_desc d = base(SRT_CAMERA_CYLINDRICAL);
	d.vfov_deg = 90, d.fov_deg = 180;
	if (make(&c, d, 360, 200)) {
		CHECK_NEAR(c.f_vertical, 100, 1e-12);
		expect_pixel(&c, v3(0, 0.5, -1), 180, 50);
		double px, py;
		CHECK(!project_dir(&c, v3(0, 0, 1), &px, &py)); /* lon 180 > 90 */
	}
}

static void hand_pinhole_radtan(void)
{
	/* fx = fy = 100, c = 100, k1 = 0.1, p1 = 0.01: the point x = 0.5,
	 * y = 0: r^2 = 0.25, radial 1.025, x' = 0.5125,
	 * y' = p1 (r^2 + 2 y^2) = 0.0025 -> (151.25, 100.25) */
	struct camera c;
	struct srt_camera_desc d = base(SRT_CAMERA_PINHOLE);
	d.fx = 100, d.k1 = 0.1, d.p1 = 0.01;
	if (make(&c, d, 200, 200))
		expect_pixel(&c, v3(0.5, 0, -1), 151.25, 100.25);
	/* p2 = 0.02 alone, x = 0, y = 0.5 (world down): x' = p2 r^2 = 0.005,
	 * y' = 0.5 -> (100.5, 150) */
	d.k1 = 0, d.p1 = 0, d.p2 = 0.02;
	if (make(&c, d, 200, 200))
		expect_pixel(&c, v3(0, -0.5, -1), 100.5, 150);
	/* the thesis pinhole as OpenCV sees it: fx = d_s W / real_width */
	d = base(SRT_CAMERA_PINHOLE);
	if (make(&c, d, 320, 240)) {
		CHECK_NEAR(c.fx, c.pinhole_distance * 320 / 2, 1e-12);
		CHECK_NEAR(c.fy, c.fx, 1e-12);
		CHECK(c.thesis_pinhole);
		/* 30 degrees right is the edge: px = 320 */
		expect_pixel(&c, v3(sin(PI / 6), 0, -cos(PI / 6)), 320, 120);
	}
}

/* The strong barrel distortion's field ends where r (1 + k1 r^2 + k2 r^4 +
 * k3 r^6) stops growing: radius_max solves 1 + 3 k1 s + 5 k2 s^2 +
 * 7 k3 s^3 = 0; image points farther out than its image have no ray. */
static void radtan_monotone_radius(void)
{
	struct camera c;
	struct srt_camera_desc d = base(SRT_CAMERA_PINHOLE);
	d.fx = 250, d.k1 = -0.45, d.k2 = 0.2, d.k3 = -0.03;
	if (!make(&c, d, 640, 480))
		return;
	double s = c.radius_max * c.radius_max;
	CHECK_NEAR(1 + 3 * d.k1 * s + 5 * d.k2 * s * s + 7 * d.k3 * s * s * s, 0, 1e-12);
	double rd_max = c.radius_max * (1 + d.k1 * s + d.k2 * s * s + d.k3 * s * s * s);
	struct ray r;
	CHECK(camera_generate(&c, 320 + 250 * rd_max * 0.999, 240, 0.5, 0.5, &r));
	CHECK(!camera_generate(&c, 320 + 250 * rd_max * 1.001, 240, 0.5, 0.5, &r));
	/* beyond radius_max, nothing is visible, though it would land inside */
	double px, py;
	CHECK(!project_dir(&c, v3(c.radius_max * 1.01, 0, -1), &px, &py));
	CHECK(project_dir(&c, v3(c.radius_max * 0.99, 0, -1), &px, &py));
	/* a fold that closes again: 1 + 3 k1 s + 5 k2 s^2 + 7 k3 s^3 =
	 * (1 - s)(1 - s/2)(1 + s/10) = 1 - 1.4 s + 0.35 s^2 + 0.05 s^3 is
	 * negative only on (1, 2); the field still ends at s = 1 (regression:
	 * a coarse scan stepped over it) */
	struct srt_camera_desc fold = base(SRT_CAMERA_PINHOLE);
	fold.fx = 100, fold.k1 = -1.4 / 3, fold.k2 = 0.35 / 5, fold.k3 = 0.05 / 7;
	struct camera cf;
	if (make(&cf, fold, 200, 200))
		CHECK_NEAR(cf.radius_max, 1, 1e-12);
	/* undistortion meets 1e-12 */
	double x, y, xd, yd;
	camera_radtan_distort(&c, 0.7, -0.4, &xd, &yd);
	if (CHECK(camera_radtan_undistort(&c, xd, yd, &x, &y))) {
		CHECK_NEAR(x, 0.7, 1e-12);
		CHECK_NEAR(y, -0.4, 1e-12);
	}
}

/* The thesis's own formulas and the general ones agree: the pinhole's
 * (i, j) rays and the same camera written as OpenCV intrinsics, the
 * thesis fisheye and the orthographic law with f given. */
static void thesis_models_as_vision_models(void)
{
	struct camera a, b;
	struct srt_camera_desc d = base(SRT_CAMERA_PINHOLE);
	d.position = (struct srt_vec3){1, 2, 3}, d.look_at = (struct srt_vec3){-2, 0, -4};
	if (!make(&a, d, 320, 200))
		return;
	d.fx = a.fx, d.fy = a.fy, d.cx = 160, d.cy = 100;
	if (!make(&b, d, 320, 200))
		return;
	CHECK(a.thesis_pinhole && !b.thesis_pinhole);
	struct test_rng rng = {5};
	int bad = 0;
	for (int s = 0; s < 1000; s++) {
		double px = test_rand(&rng) * 320, py = test_rand(&rng) * 200;
		struct ray ra, rb;
		if (!camera_generate(&a, px, py, 0.5, 0.5, &ra) ||
		    !camera_generate(&b, px, py, 0.5, 0.5, &rb) ||
		    v3_angle(ra.dir, rb.dir) > 1e-14 || v3_len(v3_sub(ra.origin, rb.origin)) > 1e-14)
			bad++;
	}
	CHECK(bad == 0);
	d = base(SRT_CAMERA_FISHEYE);
	if (!make(&a, d, 300, 200))
		return;
	CHECK(a.thesis_fisheye); /* eq. 30 itself, so its images stay as they were */
	d.fx = 100, d.cx = 150, d.cy = 100;
	if (!make(&b, d, 300, 200))
		return;
	bad = 0;
	for (int s = 0; s < 1000; s++) {
		double px = test_rand(&rng) * 300, py = test_rand(&rng) * 200;
		struct ray ra, rb;
		bool ga = camera_generate(&a, px, py, 0.5, 0.5, &ra);
		bool gb = camera_generate(&b, px, py, 0.5, 0.5, &rb);
		if (ga != gb || (ga && v3_angle(ra.dir, rb.dir) > 1e-14))
			bad++;
	}
	CHECK(bad == 0);
}

/* ---- validity edges ---------------------------------------------------------- */

static void image_circle_edges(void)
{
	struct camera c;
	struct ray r;
	/* 400 x 300 inscribed: R = 150 around (200, 150) */
	if (make(&c, base(SRT_CAMERA_FISHEYE), 400, 300)) {
		CHECK(camera_generate(&c, 200 + 150 - 1e-9, 150, 0.5, 0.5, &r));
		CHECK(!camera_generate(&c, 200 + 150 + 1e-9, 150, 0.5, 0.5, &r));
		CHECK(camera_generate(&c, 200, 0, 0.5, 0.5, &r)); /* touches the top */
		CHECK(!camera_generate(&c, 0.5, 150, 0.5, 0.5, &r)); /* left middle */
		/* the share of pixels with a ray is the circle's pi R^2 / (W H) */
		int valid = 0;
		for (int y = 0; y < 300; y++)
			for (int x = 0; x < 400; x++)
				valid += camera_generate(&c, x + 0.5, y + 0.5, 0.5, 0.5, &r);
		CHECK_NEAR(valid / 120000.0, PI * 150 * 150 / 120000.0, 2e-3);
		/* 90 degrees is the edge; a hair beyond is not seen */
		double px, py;
		CHECK(project_dir(&c, v3(1, 0, 0), &px, &py));
		CHECK_NEAR(px, 350, 1e-9);
		CHECK(!project_dir(&c, v3(1, 0, 1e-9), &px, &py));
	}
	/* fill width: the left middle has a ray, the corner not */
	struct srt_camera_desc d = base(SRT_CAMERA_FISHEYE);
	d.circle = SRT_CIRCLE_FILL_WIDTH;
	if (make(&c, d, 400, 300)) {
		CHECK(camera_generate(&c, 0.5, 150, 0.5, 0.5, &r));
		CHECK(!camera_generate(&c, 0.5, 0.5, 0.5, 0.5, &r));
	}
	/* diagonal (full frame): every pixel has a ray */
	d.circle = SRT_CIRCLE_DIAGONAL;
	if (make(&c, d, 400, 300)) {
		CHECK(camera_generate(&c, 0.5, 0.5, 0.5, 0.5, &r));
		CHECK(camera_generate(&c, 399.5, 299.5, 0.5, 0.5, &r));
	}
	/* stereographic 300: 150 degrees is the edge, at the top of the image */
	d = base(SRT_CAMERA_FISHEYE);
	d.law = SRT_FISHEYE_STEREOGRAPHIC, d.fov_deg = 300;
	if (make(&c, d, 400, 300)) {
		double px, py, t = 150 * PI / 180;
		CHECK(project_dir(&c, v3(0, sin(t - 1e-7), -cos(t - 1e-7)), &px, &py));
		CHECK(!project_dir(&c, v3(0, sin(t + 1e-7), -cos(t + 1e-7)), &px, &py));
	}
}

static void pinhole_behind_and_outside(void)
{
	struct camera c;
	double px, py;
	if (!make(&c, base(SRT_CAMERA_PINHOLE), 320, 240))
		return;
	/* the pinhole is at z = 10 - sqrt3 (d_s = 1 / tan 30) */
	CHECK(camera_project(&c, v3(0, 0, 0), &px, &py));
	CHECK_NEAR(px, 160, 1e-9);
	CHECK_NEAR(py, 120, 1e-9);
	CHECK(!camera_project(&c, v3(0, 0, 20), &px, &py));          /* behind */
	CHECK(!camera_project(&c, c.center, &px, &py));               /* the pinhole */
	CHECK(!camera_project(&c, v3_add(c.center, v3(1, 0, 0)), &px, &py)); /* its plane */
	CHECK(!camera_project(&c, v3(10, 0, 0), &px, &py));           /* off the image */
	CHECK(!camera_project(&c, v3(NAN, 0, 0), &px, &py));
	/* the plain camera sees nothing behind its rectangle */
	if (make(&c, base(SRT_CAMERA_PLAIN), 320, 240)) {
		CHECK(camera_project(&c, v3(0.5, 0.25, 9), &px, &py));
		CHECK(!camera_project(&c, v3(0.5, 0.25, 11), &px, &py));
	}
}

/* ---- thin lens ------------------------------------------------------------------ */

static void thin_lens_converges(void)
{
	struct camera c, pin;
	struct srt_camera_desc d = base(SRT_CAMERA_PINHOLE);
	d.fx = 300, d.k1 = -0.1; /* with distortion too */
	if (!make(&pin, d, 320, 240))
		return;
	d.aperture = 0.8, d.focus_distance = 6;
	if (!make(&c, d, 320, 240))
		return;
	struct test_rng rng = {99};
	int bad = 0, spread = 0;
	for (int s = 0; s < 200; s++) {
		double px = test_rand(&rng) * 320, py = test_rand(&rng) * 240;
		struct ray p, r;
		if (!camera_generate(&pin, px, py, 0.5, 0.5, &p))
			continue;
		/* the pinhole ray's point on the focus plane (6 along the axis) */
		struct vec3 focus = ray_at(&p, 6 / v3_dot(p.dir, pin.forward));
		for (int k = 0; k < 16; k++) {
			double u = test_rand(&rng), v = test_rand(&rng);
			if (!camera_generate(&c, px, py, u, v, &r)) {
				bad++;
				continue;
			}
			/* the origin on the lens disc, the ray through focus */
			struct vec3 off = v3_sub(r.origin, c.center);
			spread += v3_len(off) > 1e-3;
			if (v3_len(off) > 0.4 + 1e-12 || fabs(v3_dot(off, c.forward)) > 1e-12 ||
			    v3_len(v3_cross(v3_sub(focus, r.origin), r.dir)) > 1e-9 ||
			    fabs(v3_len(r.dir) - 1) > 1e-12)
				bad++;
		}
	}
	CHECK(bad == 0);
	CHECK(spread > 1000);
	/* the lens centre is the pinhole ray; project goes through it */
	struct ray a, b;
	CHECK(camera_generate(&c, 100.5, 60.5, 0.5, 0.5, &a));
	CHECK(camera_generate(&pin, 100.5, 60.5, 0.5, 0.5, &b));
	CHECK_VEC(a.origin, b.origin.x, b.origin.y, b.origin.z, 1e-12);
	CHECK(v3_angle(a.dir, b.dir) < 1e-12);
	double px, py;
	CHECK(camera_project(&c, ray_at(&b, 3), &px, &py));
	CHECK_NEAR(px, 100.5, 1e-6);
	CHECK_NEAR(py, 60.5, 1e-6);
	/* focus_distance 0 focuses on look_at: 10 - d_s from the pinhole */
	d.focus_distance = 0;
	if (make(&c, d, 320, 240))
		CHECK_NEAR(c.focus_distance, 10 - c.pinhole_distance, 1e-12);
	/* concentric map: corners to the rim, centre to the centre */
	double x, y;
	camera_concentric_disc(0.5, 0.5, &x, &y);
	CHECK(x == 0 && y == 0);
	camera_concentric_disc(1, 0.5, &x, &y);
	CHECK_NEAR(x, 1, 1e-15);
	CHECK_NEAR(y, 0, 1e-15);
	camera_concentric_disc(0, 0, &x, &y);
	CHECK_NEAR(hypot(x, y), 1, 1e-15);
	CHECK(x < 0 && y < 0);
}

/* ---- public API and the camera file ----------------------------------------------- */

static void public_api_matches(void)
{
	struct srt_camera_desc d = base(SRT_CAMERA_KANNALA_BRANDT);
	d.k1 = 0.02, d.fov_deg = 200;
	struct srt_error err;
	struct srt_camera *cam = srt_camera_create(&d, 300, 200, &err);
	if (!CHECK(cam != NULL))
		return;
	struct srt_vec3 o, dir;
	CHECK(srt_camera_ray(cam, 150, 100, 0.5, 0.5, &o, &dir));
	CHECK_NEAR(o.z, 10, 1e-12);
	CHECK_NEAR(dir.z, -1, 1e-12);
	double px, py;
	struct srt_vec3 p = {o.x + 3 * dir.x, o.y + 3 * dir.y, o.z + 3 * dir.z};
	CHECK(srt_camera_project(cam, p, &px, &py));
	CHECK_NEAR(px, 150, 1e-9);
	CHECK_NEAR(py, 100, 1e-9);
	CHECK(!srt_camera_ray(cam, 0.5, 0.5, 0.5, 0.5, &o, &dir)); /* corner, outside */
	CHECK(!srt_camera_ray(cam, NAN, 0.5, 0.5, 0.5, &o, &dir));
	CHECK(!srt_camera_ray(cam, 150, 100, 1.0, 0.5, &o, &dir)); /* lens samples in [0, 1) */
	CHECK(!srt_camera_ray(cam, 150, 100, 0.5, NAN, &o, &dir));
	srt_camera_destroy(cam);
	srt_camera_destroy(NULL);
}

static char *temp_path(const char *name)
{
	static char buf[512];
	snprintf(buf, sizeof buf, "%s/test-camera-%ld-%s", test_build_dir(), (long)getpid(),
		 name);
	return buf;
}

static cJSON *read_json(const char *path)
{
	FILE *f = fopen(path, "rb");
	if (!f)
		return NULL;
	char text[65536];
	size_t n = fread(text, 1, sizeof text - 1, f);
	fclose(f);
	text[n] = 0;
	return cJSON_Parse(text);
}

static double num(const cJSON *o, const char *key)
{
	const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
	return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static double arr(const cJSON *o, const char *key, int k)
{
	const cJSON *a = cJSON_GetObjectItemCaseSensitive(o, key);
	const cJSON *v = cJSON_GetArrayItem(a, k);
	return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

/* rvec (Rodrigues: angle |rvec| about rvec / |rvec|) rebuilds R:
 * R = cos t I + sin t [k]x + (1 - cos t) k k^T. */
static bool rvec_is_r(const cJSON *e)
{
	const cJSON *rm = cJSON_GetObjectItemCaseSensitive(e, "R");
	double rv[3], worst = 0;
	for (int i = 0; i < 3; i++)
		rv[i] = arr(e, "rvec", i);
	double t = sqrt(rv[0] * rv[0] + rv[1] * rv[1] + rv[2] * rv[2]);
	double k[3] = {0, 0, 0};
	for (int i = 0; t > 0 && i < 3; i++)
		k[i] = rv[i] / t;
	const double kx[3][3] = {{0, -k[2], k[1]}, {k[2], 0, -k[0]}, {-k[1], k[0], 0}};
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) {
			double want = (i == j) * cos(t) + sin(t) * kx[i][j] + (1 - cos(t)) * k[i] * k[j];
			double got = cJSON_GetArrayItem(cJSON_GetArrayItem(rm, i), j)->valuedouble;
			worst = fmax(worst, fabs(got - want));
		}
	if (worst > 1e-9)
		fprintf(stderr, "    rvec (%g, %g, %g) misses R by %g\n", rv[0], rv[1], rv[2], worst);
	return worst <= 1e-9;
}

static void json_camera_file(void)
{
	struct srt_camera_desc d = base(SRT_CAMERA_PINHOLE);
	d.fx = 500, d.fy = 490, d.cx = 321, d.cy = 239, d.k1 = -0.2, d.k2 = 0.05,
	d.k3 = 0.001, d.p1 = 1e-3, d.p2 = -2e-3;
	d.position = (struct srt_vec3){1, 2, 3}, d.look_at = (struct srt_vec3){4, 2, -1};
	struct srt_error err;
	struct srt_camera *cam = srt_camera_create(&d, 640, 480, &err);
	if (!CHECK(cam != NULL))
		return;
	const char *path = temp_path("pinhole.json");
	if (!CHECK(srt_camera_write_json(cam, path, &err)))
		fprintf(stderr, "    %s\n", err.message);
	cJSON *root = read_json(path);
	if (CHECK(root != NULL)) {
		const cJSON *model = cJSON_GetObjectItemCaseSensitive(root, "model");
		CHECK(cJSON_IsString(model) && !strcmp(model->valuestring, "pinhole"));
		CHECK(num(root, "image_width") == 640 && num(root, "image_height") == 480);
		const cJSON *in = cJSON_GetObjectItemCaseSensitive(root, "intrinsics");
		CHECK(num(in, "fx") == 500 && num(in, "fy") == 490);
		CHECK(num(in, "cx") == 320.5 && num(in, "cy") == 238.5); /* OpenCV: - 0.5 */
		CHECK(arr(in, "principal_point_sewerrt", 0) == 321);
		const cJSON *k = cJSON_GetObjectItemCaseSensitive(in, "camera_matrix");
		CHECK(cJSON_GetArraySize(k) == 3);
		/* OpenCV order k1, k2, p1, p2, k3 */
		CHECK(arr(root, "dist_coeffs", 0) == -0.2 && arr(root, "dist_coeffs", 1) == 0.05 &&
		      arr(root, "dist_coeffs", 2) == 1e-3 && arr(root, "dist_coeffs", 3) == -2e-3 &&
		      arr(root, "dist_coeffs", 4) == 0.001);
		/* extrinsics: R X + t maps a visible world point to the camera
		 * frame, and OpenCV's projection of it is our pixel - 0.5 */
		const cJSON *e = cJSON_GetObjectItemCaseSensitive(root, "extrinsics");
		const cJSON *rm = cJSON_GetObjectItemCaseSensitive(e, "R");
		double r[3][3], t[3], rv[3];
		for (int i = 0; i < 3; i++) {
			for (int j = 0; j < 3; j++)
				r[i][j] = cJSON_GetArrayItem(cJSON_GetArrayItem(rm, i), j)->valuedouble;
			t[i] = arr(e, "t", i);
			rv[i] = arr(e, "rvec", i);
		}
		struct vec3 wp = v3(3, 2.5, -1);
		double xc[3];
		for (int i = 0; i < 3; i++)
			xc[i] = r[i][0] * wp.x + r[i][1] * wp.y + r[i][2] * wp.z + t[i];
		double x = xc[0] / xc[2], y = xc[1] / xc[2], s = x * x + y * y;
		double l = 1 - 0.2 * s + 0.05 * s * s + 0.001 * s * s * s;
		double xd = x * l + 2 * 1e-3 * x * y + -2e-3 * (s + 2 * x * x);
		double yd = y * l + 1e-3 * (s + 2 * y * y) + 2 * -2e-3 * x * y;
		double px, py;
		if (CHECK(srt_camera_project(cam, (struct srt_vec3){wp.x, wp.y, wp.z}, &px, &py))) {
			CHECK_NEAR(500 * xd + 320.5, px - 0.5, 1e-9);
			CHECK_NEAR(490 * yd + 238.5, py - 0.5, 1e-9);
		}
		CHECK(rvec_is_r(e));
		/* rvec: its angle is R's, acos((trace - 1) / 2) */
		double ang = sqrt(rv[0] * rv[0] + rv[1] * rv[1] + rv[2] * rv[2]);
		CHECK_NEAR(cos(ang), (r[0][0] + r[1][1] + r[2][2] - 1) / 2, 1e-12);
		/* camera_center is the pinhole: -R^T t */
		for (int j = 0; j < 3; j++) {
			double cj = -(r[0][j] * t[0] + r[1][j] * t[1] + r[2][j] * t[2]);
			CHECK_NEAR(cj, arr(e, "camera_center", j), 1e-12);
		}
		cJSON_Delete(root);
	}
	remove(path);
	srt_camera_destroy(cam);
	/* nothing left beside it: the temporary file was renamed */
	char cmd[600];
	snprintf(cmd, sizeof cmd, "ls %s* >/dev/null 2>&1", path);
	CHECK(system(cmd) != 0);

	/* a fisheye: law, field, circle */
	d = base(SRT_CAMERA_FISHEYE);
	d.law = SRT_FISHEYE_EQUISOLID, d.fov_deg = 200;
	cam = srt_camera_create(&d, 400, 300, &err);
	path = temp_path("fisheye.json");
	if (CHECK(cam != NULL) && CHECK(srt_camera_write_json(cam, path, &err))) {
		root = read_json(path);
		if (CHECK(root != NULL)) {
			const cJSON *law = cJSON_GetObjectItemCaseSensitive(root, "law");
			CHECK(cJSON_IsString(law) && !strcmp(law->valuestring, "equisolid"));
			CHECK_NEAR(num(root, "fov_deg"), 200, 1e-9);
			const cJSON *circ = cJSON_GetObjectItemCaseSensitive(root, "image_circle");
			CHECK_NEAR(num(circ, "radius_px"), 150, 1e-9);
			CHECK_NEAR(arr(circ, "center", 0), 199.5, 1e-12);
			cJSON_Delete(root);
		}
	}
	remove(path);
	/* a folder that does not exist: refused, the message names the path */
	const char *bad = "/nonexistent-dir-sewerrt/cam.json";
	CHECK(!srt_camera_write_json(cam, bad, &err));
	CHECK(err.code == SRT_ERR_IO && strstr(err.message, bad) != NULL);
	srt_camera_destroy(cam);

	/* every model writes a file that parses */
	struct model_case cases[MAX_CASES];
	int n = model_cases(cases);
	path = temp_path("any.json");
	for (int c = 0; c < n; c++) {
		cam = srt_camera_create(&cases[c].d, cases[c].w, cases[c].h, &err);
		if (CHECK(cam != NULL) && CHECK(srt_camera_write_json(cam, path, &err))) {
			root = read_json(path);
			const cJSON *e = cJSON_GetObjectItemCaseSensitive(root, "extrinsics");
			if (CHECK(e != NULL))
				CHECK(rvec_is_r(e));
			cJSON_Delete(root);
		}
		srt_camera_destroy(cam);
	}
	remove(path);
}

/* ---- bad input ------------------------------------------------------------------- */

static void expect_refused(struct srt_camera_desc d, int w, int h, const char *prefix,
			   const char *what)
{
	struct srt_error err = {.code = SRT_OK};
	struct srt_camera *cam = srt_camera_create(&d, w, h, &err);
	CHECK(cam == NULL);
	srt_camera_destroy(cam);
	CHECK(err.code == SRT_ERR_INVALID);
	/* the field travels as data too: "camera: fx: " names fx */
	char field[64];
	snprintf(field, sizeof field, "%.*s", (int)(strlen(prefix) - 10), prefix + 8);
	if (!CHECK(!strcmp(err.field, field)))
		fprintf(stderr, "    field \"%s\", want \"%s\"\n", err.field, field);
	if (!CHECK(!strncmp(err.message, prefix, strlen(prefix))) ||
	    (what && !CHECK(strstr(err.message, what) != NULL)))
		fprintf(stderr, "    want \"%s\" ... \"%s\", got: %s\n", prefix, what ? what : "",
			err.message);
}

static void bad_input(void)
{
	struct srt_camera_desc d = base(SRT_CAMERA_FISHEYE);
	d.fx = NAN;
	expect_refused(d, 100, 100, "camera: fx: ", "finite");
	d = base(SRT_CAMERA_FISHEYE);
	d.fov_deg = -10;
	expect_refused(d, 100, 100, "camera: fov: ", "in [0, 360]");
	d.fov_deg = NAN;
	expect_refused(d, 100, 100, "camera: fov: ", "finite");
	d.fov_deg = 181; /* orthographic: at most 180 */
	expect_refused(d, 100, 100, "camera: fov: ", "at most 180");
	d.law = SRT_FISHEYE_STEREOGRAPHIC, d.fov_deg = 360;
	expect_refused(d, 100, 100, "camera: fov: ", "less than 360");
	d.law = SRT_FISHEYE_EQUIDISTANT, d.fov_deg = 361;
	expect_refused(d, 100, 100, "camera: fov: ", "in [0, 360]");
	d.law = (enum srt_fisheye_law)9, d.fov_deg = 0;
	expect_refused(d, 100, 100, "camera: law: ", NULL);
	d = base(SRT_CAMERA_FISHEYE);
	d.circle = (enum srt_image_circle)7;
	expect_refused(d, 100, 100, "camera: circle: ", NULL);
	d = base(SRT_CAMERA_FISHEYE);
	d.fy = 100; /* fy without fx */
	expect_refused(d, 100, 100, "camera: fy: ", "fx");
	d = base(SRT_CAMERA_KANNALA_BRANDT);
	d.fx = -5;
	expect_refused(d, 100, 100, "camera: fx: ", ">= 0");
	/* KB: k1 = -0.2 stops growing at theta = sqrt(1 / 0.6) = 74 degrees */
	d = base(SRT_CAMERA_KANNALA_BRANDT);
	d.k1 = -0.2;
	expect_refused(d, 100, 100, "camera: fov: ", "monotone");
	d.k4 = INFINITY;
	expect_refused(d, 100, 100, "camera: k4: ", NULL);
	/* the pinhole with fov and pinhole_distance 0 is the model's default
	 * of 60 degrees: the distance is (real_width / 2) / tan(30 degrees) */
	d = base(SRT_CAMERA_PINHOLE);
	d.fov_deg = 0;
	d.pinhole_distance = 0;
	{
		struct camera c;
		if (CHECK(camera_init(&c, &d, 100, 100, NULL)))
			CHECK_NEAR(c.pinhole_distance, d.real_width / 2 / tan(PI / 6), 1e-15);
	}
	d.pinhole_distance = -1;
	expect_refused(d, 100, 100, "camera: pinhole_distance: ", ">= 0");
	d = base(SRT_CAMERA_PINHOLE);
	d.k2 = NAN;
	expect_refused(d, 100, 100, "camera: k2: ", NULL);
	d = base(SRT_CAMERA_PINHOLE);
	d.aperture = -1;
	expect_refused(d, 100, 100, "camera: aperture: ", NULL);
	d = base(SRT_CAMERA_PINHOLE);
	d.aperture = 0.1, d.pinhole_distance = 20, d.fov_deg = 0; /* look_at behind the pinhole */
	expect_refused(d, 100, 100, "camera: focus_distance: ", "look_at");
	/* alpha outside [0, 1] */
	d = base(SRT_CAMERA_UCM);
	d.alpha = -0.1;
	expect_refused(d, 100, 100, "camera: alpha: ", "[0, 1]");
	d.alpha = 1.5;
	expect_refused(d, 100, 100, "camera: alpha: ", "[0, 1]");
	d.alpha = 0; /* a pinhole: 180 degrees is beyond it */
	expect_refused(d, 100, 100, "camera: fov: ", "less than 180");
	d = base(SRT_CAMERA_DOUBLE_SPHERE);
	d.alpha = 0.5, d.xi = -1;
	expect_refused(d, 100, 100, "camera: xi: ", "(-1, 1]");
	d.xi = 1.5;
	expect_refused(d, 100, 100, "camera: xi: ", NULL);
	d.xi = NAN;
	expect_refused(d, 100, 100, "camera: xi: ", NULL);
	d.xi = 0.5, d.alpha = NAN;
	expect_refused(d, 100, 100, "camera: alpha: ", NULL);
	d = base(SRT_CAMERA_EUCM);
	d.alpha = 0.5, d.beta = -1;
	expect_refused(d, 100, 100, "camera: beta: ", NULL);
	d = base(SRT_CAMERA_EQUIRECTANGULAR);
	d.vfov_deg = 190;
	expect_refused(d, 100, 100, "camera: vfov: ", "180");
	d.vfov_deg = 0, d.fov_deg = 400;
	expect_refused(d, 100, 100, "camera: fov: ", "360");
	d = base(SRT_CAMERA_CYLINDRICAL);
	d.vfov_deg = 180;
	expect_refused(d, 100, 100, "camera: vfov: ", "180");
	d = base(SRT_CAMERA_PLAIN);
	d.kind = (enum srt_camera_kind)42;
	expect_refused(d, 100, 100, "camera: type: ", NULL);
	/* NULL description */
	struct srt_error err;
	CHECK(srt_camera_create(NULL, 10, 10, &err) == NULL);
}

/* ---- no ray but a good one (issue 14, item 4) ---------------------------------- */

/* A seeded pixel coordinate of any magnitude: 1e-300 .. 1e300 either
 * sign, a subnormal, 0, NaN, the infinities, DBL_MAX, or inside the image. */
static double wild_coordinate(struct test_rng *g, double side)
{
	static const double special[] = {0.0, -0.0, NAN, INFINITY, -INFINITY, DBL_MAX,
					 -DBL_MAX, 4.9e-324, 1e-310, -1e-310};
	double u = test_rand(g);
	if (u < 0.1)
		return special[(int)(test_rand(g) * (sizeof special / sizeof special[0]))];
	if (u < 0.3)
		return side * test_rand(g);
	double m = pow(10.0, -300 + 600 * test_rand(g));
	return test_rand(g) < 0.5 ? -m : m;
}

/* A lens sample: mostly in [0, 1) (its ends too), sometimes outside. */
static double wild_lens(struct test_rng *g)
{
	static const double special[] = {0.0, 0x1.fffffffffffffp-1, 1.0, -1e-300, NAN,
					 INFINITY, 1e300, 0.5};
	if (test_rand(g) < 0.25)
		return special[(int)(test_rand(g) * (sizeof special / sizeof special[0]))];
	return test_rand(g);
}

/* srt_camera_ray for every model of the registry (at its defaults, and in
 * every parameter set above: thin lens, distortion, the thesis's variants)
 * at pixel coordinates of every magnitude, NaN and the infinities, and
 * lens samples in and out of [0, 1): a true answer always carries a finite
 * origin and a finite unit direction (|dir| = 1 to 1e-12). Pixel
 * coordinates of 1e300 once gave a zero direction (the pinhole's
 * normalisation overflowed) with true. */
static void rays_are_finite_and_unit(void)
{
	struct model_case cases[MAX_CASES + SRT_CAMERA_KIND_COUNT];
	int n = model_cases(cases);
	for (int k = 0; k < SRT_CAMERA_KIND_COUNT; k++) {
		struct srt_camera_desc d = {.position = {1, 2, 3}, .look_at = {0, 1, -2},
					    .up = {0, 1, 0}};
		srt_camera_desc_reset(&d, (enum srt_camera_kind)k);
		d.aperture = k == SRT_CAMERA_PINHOLE ? 0.3 : 0; /* a thin lens too */
		d.focus_distance = k == SRT_CAMERA_PINHOLE ? 5 : 0;
		cases[n++] = (struct model_case){camera_models[k]->name, d, 160, 120, 0};
	}
	struct test_rng g = {141414};
	bool seen[SRT_CAMERA_KIND_COUNT] = {false};
	long calls = 0, rays = 0, bad = 0;
	for (int c = 0; c < n; c++) {
		struct srt_error err = {.code = SRT_OK};
		struct srt_camera *cam = srt_camera_create(&cases[c].d, cases[c].w, cases[c].h, &err);
		if (!CHECK(cam != NULL)) {
			fprintf(stderr, "    %s: %s\n", cases[c].name, err.message);
			continue;
		}
		seen[cases[c].d.kind] = true;
		int case_bad = 0;
		for (int i = 0; i < 4000; i++) {
			double px = wild_coordinate(&g, cases[c].w), py = wild_coordinate(&g, cases[c].h);
			double lu = i % 2 ? wild_lens(&g) : 0.5, lv = i % 2 ? wild_lens(&g) : 0.5;
			struct srt_vec3 o, dir;
			calls++;
			if (!srt_camera_ray(cam, px, py, lu, lv, &o, &dir))
				continue;
			rays++;
			struct vec3 vo = v3(o.x, o.y, o.z), vd = v3(dir.x, dir.y, dir.z);
			bool ok = v3_finite(vo) && v3_finite(vd) && fabs(v3_len(vd) - 1) <= 1e-12 &&
				  isfinite(px) && isfinite(py) && lu >= 0 && lu < 1 && lv >= 0 &&
				  lv < 1;
			if (!ok && case_bad++ < 3)
				fprintf(stderr, "    %s: (%.17g, %.17g) lens (%g, %g): origin (%g, %g, "
						"%g), direction (%g, %g, %g)\n", cases[c].name, px, py,
					lu, lv, o.x, o.y, o.z, dir.x, dir.y, dir.z);
			bad += !ok;
		}
		srt_camera_destroy(cam);
	}
	printf("  %ld calls, %ld rays, %ld bad\n", calls, rays, bad);
	CHECK(bad == 0);
	CHECK(rays > calls / 10); /* the in-image share gives rays */
	for (int k = 0; k < SRT_CAMERA_KIND_COUNT; k++)
		CHECK(seen[k]);
}

const struct test_case tests_camera_models[] = {
	{"round_trip_image_point", round_trip_image_point},
	{"round_trip_direction", round_trip_direction},
	{"hand_fisheye_laws", hand_fisheye_laws},
	{"hand_fisheye360", hand_fisheye360},
	{"hand_kannala_brandt", hand_kannala_brandt},
	{"hand_double_sphere", hand_double_sphere},
	{"hand_ucm_eucm", hand_ucm_eucm},
	{"hand_panoramas", hand_panoramas},
	{"hand_pinhole_radtan", hand_pinhole_radtan},
	{"radtan_monotone_radius", radtan_monotone_radius},
	{"thesis_models_as_vision_models", thesis_models_as_vision_models},
	{"image_circle_edges", image_circle_edges},
	{"pinhole_behind_and_outside", pinhole_behind_and_outside},
	{"thin_lens_converges", thin_lens_converges},
	{"public_api_matches", public_api_matches},
	{"json_camera_file", json_camera_file},
	{"bad_input", bad_input},
	{"rays_are_finite_and_unit", rays_are_finite_and_unit},
	{NULL, NULL},
};
