/* Texture coordinates and footprints: uv and dp/du, dp/dv on every shape
 * against hand-derived values, ray cones from the camera models' own maps
 * against their closed forms, their widening at a curved mirror, the
 * environment's map against the equirectangular camera's, and (with
 * textures) renders: the environment remapped exactly, and footprint
 * filtering against a many-samples reference for three cameras. */
#include <float.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "camera/camera.h"
#include "geometry/shape.h"
#include "render/cone.h"
#include "render/tracer.h"
#include "scene/scene_impl.h"
#include "sewerrt/sewerrt.h"
#include "shade/environment.h"
#include "test.h"

static const struct srt_pivot identity = {.scale = 1};

/* The surface where the ray from `from` towards `to` meets the placed
 * shape sh (its primitive prim), uv and derivatives included. */
static bool surface_towards(const struct shape *sh, struct vec3 from, struct vec3 to,
			    struct surface *sf)
{
	struct ray r = {from, v3_norm(v3_sub(to, from)), 0.0, INFINITY};
	struct tri_hit th;
	if (!shape_prim_intersect(sh, 0, &r, NULL, &th))
		return false;
	struct hit h = {.t = th.t, .object = 0, .prim = 0, .alpha = th.alpha, .beta = th.beta};
	shape_surface(sh, &r, &h, sf);
	shape_surface_uv(sh, &h, sf);
	return true;
}

static void sphere_uv_and_derivatives_at_known_points(void)
{
	/* centre (1, 2, 3), r = 2, unrotated. d = (0, 0, 1): u = v = 1/2,
	 * dp/du = 2 pi r (d.z, 0, -d.x) = (4 pi, 0, 0), dp/dv = pi r (0, 1, 0). */
	struct shape sh;
	struct shape_desc d = shape_sphere(v3(1, 2, 3), 2);
	CHECK(shape_place(&d, &identity, &sh, NULL));
	struct vec3 c = v3(1, 2, 3);
	struct surface sf;
	CHECK(surface_towards(&sh, v3(1, 2, 13), c, &sf));
	CHECK_NEAR(sf.uv[0], 0.5, 1e-12);
	CHECK_NEAR(sf.uv[1], 0.5, 1e-12);
	CHECK_VEC(sf.dpdu, 4 * PI, 0, 0, 1e-12);
	CHECK_VEC(sf.dpdv, 0, 2 * PI, 0, 1e-12);
	/* d = (1, 0, 0): a quarter turn east, u = 3/4; dp/du = (0, 0, -4 pi) */
	CHECK(surface_towards(&sh, v3(11, 2, 3), c, &sf));
	CHECK_NEAR(sf.uv[0], 0.75, 1e-12);
	CHECK_NEAR(sf.uv[1], 0.5, 1e-12);
	CHECK_VEC(sf.dpdu, 0, 0, -4 * PI, 1e-12);
	/* d = (0, s, s), s = sqrt(1/2): latitude 45, v = 3/4; dp/du = 4 pi
	 * (s, 0, 0), dp/dv = 2 pi (-d.y d.x / s, s, -d.y d.z / s) = 2 pi (0, s, -s) */
	double s = sqrt(0.5);
	CHECK(surface_towards(&sh, v3(1, 2 + 10 * s, 3 + 10 * s), c, &sf));
	CHECK_NEAR(sf.uv[0], 0.5, 1e-12);
	CHECK_NEAR(sf.uv[1], 0.75, 1e-12);
	CHECK_VEC(sf.dpdu, 4 * PI * s, 0, 0, 1e-12);
	CHECK_VEC(sf.dpdv, 0, 2 * PI * s, -2 * PI * s, 1e-12);
	/* the north pole: v = 1 and no derivatives */
	CHECK(surface_towards(&sh, v3(1, 12, 3), c, &sf));
	CHECK_NEAR(sf.uv[1], 1.0, 1e-12);
	CHECK_VEC(sf.dpdu, 0, 0, 0, 0);
	CHECK_VEC(sf.dpdv, 0, 0, 0, 0);
	shape_release(&sh);
}

static void rotated_sphere_keeps_its_map_in_its_own_frame(void)
{
	/* Rotated 90 degrees about y (R z = x, R x = -z) and moved to (5, 0,
	 * 0): local d = (0, 0, 1) is seen from world +x, uv (1/2, 1/2), and
	 * dp/du = R (2 pi r, 0, 0) = (0, 0, -2 pi r). */
	struct srt_pivot p = {.translate = {5, 0, 0}, .rotate_deg = {0, 90, 0}, .scale = 1};
	struct shape sh;
	struct shape_desc d = shape_sphere(v3(0, 0, 0), 1.5);
	CHECK(shape_place(&d, &p, &sh, NULL));
	struct surface sf;
	CHECK(surface_towards(&sh, v3(20, 0, 0), v3(5, 0, 0), &sf));
	CHECK_NEAR(sf.uv[0], 0.5, 1e-12);
	CHECK_NEAR(sf.uv[1], 0.5, 1e-12);
	CHECK_VEC(sf.dpdu, 0, 0, -3 * PI, 1e-12);
	CHECK_VEC(sf.dpdv, 0, 1.5 * PI, 0, 1e-12);
	/* world +z is local -x (R^T z = -x): u = 1/2 - 1/4 */
	CHECK(surface_towards(&sh, v3(5, 0, 20), v3(5, 0, 0), &sf));
	CHECK_NEAR(sf.uv[0], 0.25, 1e-12);
	shape_release(&sh);
}

static void board_uv_at_centre_and_corners(void)
{
	/* 4 wide (x), 2 deep (z), at (1, 0, 0): u = 1/2 + x / 4, v = 1/2 -
	 * z / 2; dp/du = (width, 0, 0), dp/dv = (0, 0, -depth). */
	struct srt_pivot p = {.translate = {1, 0, 0}, .scale = 1};
	struct shape sh;
	struct shape_desc d = shape_board(4, 2);
	CHECK(shape_place(&d, &p, &sh, NULL));
	struct surface sf;
	CHECK(surface_towards(&sh, v3(1, 5, 0), v3(1, 0, 0), &sf));
	CHECK_NEAR(sf.uv[0], 0.5, 1e-12);
	CHECK_NEAR(sf.uv[1], 0.5, 1e-12);
	CHECK_VEC(sf.dpdu, 4, 0, 0, 1e-12);
	CHECK_VEC(sf.dpdv, 0, 0, -2, 1e-12);
	/* local (2, -1): the top-right (1, 1); local (-2, 1): (0, 0) */
	CHECK(surface_towards(&sh, v3(3, 5, -1), v3(3, 0, -1), &sf));
	CHECK_NEAR(sf.uv[0], 1.0, 1e-12);
	CHECK_NEAR(sf.uv[1], 1.0, 1e-12);
	CHECK(surface_towards(&sh, v3(-1, 5, 1), v3(-1, 0, 1), &sf));
	CHECK_NEAR(sf.uv[0], 0.0, 1e-12);
	CHECK_NEAR(sf.uv[1], 0.0, 1e-12);
	/* a quarter of the way in from the left, three quarters down */
	CHECK(surface_towards(&sh, v3(0, 5, 0.5), v3(0, 0, 0.5), &sf));
	CHECK_NEAR(sf.uv[0], 0.25, 1e-12);
	CHECK_NEAR(sf.uv[1], 0.25, 1e-12);
	shape_release(&sh);
}

/* A one-triangle mesh (0,0,0), (2,0,0), (0,3,0) with the given uvs. */
static void triangle_case(const double uv[3][2], double a, double b, double want_uv[2],
			  struct vec3 want_du, struct vec3 want_dv)
{
	struct mesh *m = mesh_create(3, 1, false, false, true, false);
	if (!CHECK(m != NULL))
		return;
	m->pos[0] = v3(0, 0, 0);
	m->pos[1] = v3(2, 0, 0);
	m->pos[2] = v3(0, 3, 0);
	for (int k = 0; k < 3; k++) {
		m->uv[k][0] = uv[k][0];
		m->uv[k][1] = uv[k][1];
	}
	m->tri[0][0] = 0;
	m->tri[0][1] = 1;
	m->tri[0][2] = 2;
	struct shape_desc d = shape_mesh(m);
	struct shape sh;
	CHECK(shape_place(&d, &identity, &sh, NULL));
	/* the point with barycentrics (a, b) of V2, V3, from in front */
	struct vec3 p = v3(2 * a, 3 * b, 0);
	struct surface sf;
	CHECK(surface_towards(&sh, v3(p.x, p.y, 5), p, &sf));
	CHECK_NEAR(sf.uv[0], want_uv[0], 1e-12);
	CHECK_NEAR(sf.uv[1], want_uv[1], 1e-12);
	CHECK_VEC(sf.dpdu, want_du.x, want_du.y, want_du.z, 1e-12);
	CHECK_VEC(sf.dpdv, want_dv.x, want_dv.y, want_dv.z, 1e-12);
	shape_release(&sh);
	mesh_destroy(d.mesh);
}

static void triangle_uv_and_derivatives_by_the_2x2_solve(void)
{
	/* uv edges (0.4, 0) and (0, 0.6): dp/du = e1 / 0.4 = (5, 0, 0),
	 * dp/dv = e2 / 0.6 = (0, 5, 0); at (a, b) = (1/4, 1/2) uv = (0.2, 0.5) */
	const double aligned[3][2] = {{0.1, 0.2}, {0.5, 0.2}, {0.1, 0.8}};
	triangle_case(aligned, 0.25, 0.5, (double[2]){0.2, 0.5}, v3(5, 0, 0), v3(0, 5, 0));
	/* sheared: du1 = 0.4, dv1 = 0.1, du2 = 0, dv2 = 0.6, det 0.24:
	 * dp/du = (0.6 e1 - 0.1 e2) / 0.24 = (5, -1.25, 0), dp/dv = 0.4 e2 /
	 * 0.24 = (0, 5, 0); check: 0.4 dp/du + 0.1 dp/dv = e1 */
	const double sheared[3][2] = {{0.1, 0.2}, {0.5, 0.3}, {0.1, 0.8}};
	triangle_case(sheared, 0.25, 0.5, (double[2]){0.2, 0.525}, v3(5, -1.25, 0),
		      v3(0, 5, 0));
	/* collinear uvs: no derivatives, a point look-up */
	const double flat[3][2] = {{0.1, 0.1}, {0.2, 0.2}, {0.3, 0.3}};
	triangle_case(flat, 0.25, 0.5, (double[2]){0.1 + 0.025 + 0.1, 0.225},
		      v3(0, 0, 0), v3(0, 0, 0));
}

static bool make_camera(struct camera *cam, struct srt_camera_desc d, int w, int h)
{
	if (d.up.x == 0 && d.up.y == 0 && d.up.z == 0)
		d.up = (struct srt_vec3){0, 1, 0};
	if (d.look_at.x == 0 && d.look_at.y == 0 && d.look_at.z == 0)
		d.look_at = (struct srt_vec3){0, 0, -1};
	struct srt_error err = {0};
	bool ok = camera_init(cam, &d, w, h, &err);
	if (!ok)
		fprintf(stderr, "  camera: %s\n", err.message);
	return CHECK(ok);
}

static void cone_at(const struct camera *cam, double px, double py, struct ray *r,
		    struct ray_cone *c)
{
	CHECK(camera_generate(cam, px, py, 0.5, 0.5, r));
	cone_primary(cam, px, py, 0.5, 0.5, r, c);
}

static void plain_camera_cone_has_the_pixel_width_and_no_spread(void)
{
	struct camera cam;
	struct srt_camera_desc d = {.kind = SRT_CAMERA_PLAIN, .position = {0, 0, 10},
				    .real_width = 4, .real_height = 3};
	if (!make_camera(&cam, d, 160, 120))
		return;
	struct ray r;
	struct ray_cone c;
	cone_at(&cam, 40.5, 30.5, &r, &c);
	CHECK_VEC(c.dox, 4.0 / 160, 0, 0, 1e-15);
	CHECK_VEC(c.doy, 0, -3.0 / 120, 0, 1e-15); /* py runs down the image */
	CHECK_VEC(c.ddx, 0, 0, 0, 0);
	CHECK_VEC(c.ddy, 0, 0, 0, 0);
}

/* The spherical law of cosines: the angle between the directions at
 * (theta1, phi1) and (theta2, phi2) from the same axis. */
static double angle_between(double t1, double p1, double t2, double p2)
{
	return acos(cos(t1) * cos(t2) + sin(t1) * sin(t2) * cos(p2 - p1));
}

static void equidistant_fisheye_cone_follows_its_law(void)
{
	/* 220 degrees equidistant, inscribed circle R = 60 on 160 x 120: f =
	 * R / theta_max = 60 / (110 deg) pixels a radian. Along the radius
	 * (py = cy) theta = r / f, so the spread along x is 1 / f = fov / (2 R)
	 * at every radius, centre and rim alike; across it (py + 1) the
	 * neighbour is at theta' = sqrt(r^2 + 1) / f and azimuth atan(1 / r)
	 * further, the spread that angle (the law of cosines) -- about
	 * sin(theta) / (f theta) at the rim, narrower than the centre's 1 / f:
	 * in angle the equidistant rim is not wider. What grows is the
	 * footprint on the scene (below). */
	struct camera cam;
	struct srt_camera_desc d = {.kind = SRT_CAMERA_FISHEYE,
				    .law = SRT_FISHEYE_EQUIDISTANT, .fov_deg = 220};
	if (!make_camera(&cam, d, 160, 120))
		return;
	double theta_max = 110 * PI / 180, f = 60 / theta_max;
	CHECK_NEAR(cam.fx, f, 1e-12);
	struct ray r;
	struct ray_cone c;
	for (double rad = 0; rad <= 58; rad += 29) {
		cone_at(&cam, 80 + rad, 60, &r, &c);
		CHECK_NEAR(v3_len(c.ddx), 1 / f, 1e-9);
		CHECK_NEAR(v3_len(c.ddx), (220 * PI / 180) / (2 * 60), 1e-9);
		double want = rad > 0 ? angle_between(rad / f, 0, hypot(rad, 1) / f, atan(1 / rad))
				      : 1 / f;
		CHECK_NEAR(v3_len(c.ddy), want, 1e-9);
		CHECK_VEC(c.dox, 0, 0, 0, 0); /* one centre of projection */
		CHECK_VEC(c.doy, 0, 0, 0, 0);
	}
	/* at the rim (r = 58, theta = 106 deg): across, ~ sin(theta) / (f theta) */
	cone_at(&cam, 138, 60, &r, &c);
	double th = 58 / f;
	CHECK_NEAR(v3_len(c.ddy), sin(th) / (f * th), 2e-4);
	CHECK(v3_len(c.ddy) < 0.6 / f);
	/* beyond the image circle's right edge (r = 60.5 + 1 has no ray):
	 * the neighbour on the left side serves */
	cone_at(&cam, 139.9, 60, &r, &c);
	CHECK_NEAR(v3_len(c.ddx), 1 / f, 1e-9);
}

static void fisheye_rim_footprint_on_a_facing_plane_is_larger(void)
{
	/* A plane z = -Z facing the camera: a ray at theta meets it at
	 * distance Z / cos(theta), and a radial step d theta = 1 / f moves the
	 * hit by Z / (f cos^2 theta) (d(Z tan theta)): four times the centre's
	 * Z / f at 60 degrees. */
	struct camera cam;
	struct srt_camera_desc d = {.kind = SRT_CAMERA_FISHEYE,
				    .law = SRT_FISHEYE_EQUIDISTANT, .fov_deg = 220};
	if (!make_camera(&cam, d, 160, 120))
		return;
	double f = cam.fx, Z = 3;
	struct vec3 n = v3(0, 0, 1);
	for (int k = 0; k < 2; k++) {
		double theta = k ? 60 * PI / 180 : 0;
		struct ray r;
		struct ray_cone c;
		cone_at(&cam, 80 + f * theta, 60, &r, &c);
		double t = Z / cos(theta);
		struct vec3 dpx, dpy;
		cone_at_hit(&c, &r, t, n, &dpx, &dpy);
		CHECK_NEAR(v3_len(dpx), Z / (f * cos(theta) * cos(theta)), 1e-9);
		CHECK_NEAR(dpx.z, 0, 1e-12); /* in the plane */
		CHECK_NEAR(dpy.z, 0, 1e-12);
	}
}

static void reflection_off_a_sphere_widens_the_cone(void)
{
	/* Parallel rays (the plain camera: spread 0, width w the pixel) on a
	 * mirror sphere of radius rs. n = (P - C) / rs gives dn = dP / rs and
	 * (Igehy) dR = dD - 2 ((D.n) dn + (dD.n + D.dn) n). At incidence
	 * angle a, in the plane of incidence dP = w / cos(a) along the
	 * surface, and |dR| = 2 w / (rs cos a); across it dP = w and
	 * |dR| = 2 w cos(a) / rs. At normal incidence both are 2 w / rs. */
	double rs = 2.0, w = 4.0 / 160;
	struct shape sh;
	struct shape_desc sd = shape_sphere(v3(0, 0, 0), rs);
	CHECK(shape_place(&sd, &identity, &sh, NULL));
	struct camera cam;
	struct srt_camera_desc d = {.kind = SRT_CAMERA_PLAIN, .position = {0, 0, 10},
				    .real_width = 4, .real_height = 3};
	if (!make_camera(&cam, d, 160, 120))
		return;
	/* pixel centres at x = 0 (normal incidence) and x = 1.5 (sin a = 3/4) */
	const double xs[2] = {0.0, 1.5};
	for (int k = 0; k < 2; k++) {
		struct ray r;
		struct ray_cone c;
		double px = 80 + xs[k] / w;
		cone_at(&cam, px, 60, &r, &c);
		CHECK_NEAR(r.origin.x, xs[k], 1e-12);
		struct tri_hit th;
		if (!CHECK(shape_prim_intersect(&sh, 0, &r, NULL, &th)))
			continue;
		struct hit h = {.t = th.t};
		struct surface sf;
		shape_surface(&sh, &r, &h, &sf);
		struct vec3 dpx, dpy;
		cone_at_hit(&c, &r, th.t, sf.ng, &dpx, &dpy);
		struct ray_cone rc;
		cone_reflect(&c, r.dir, sf.ns, shape_curvature(&sh), dpx, dpy, &rc);
		double ca = sqrt(1 - (xs[k] / rs) * (xs[k] / rs));
		CHECK_NEAR(v3_len(dpx), w / ca, 1e-12);
		CHECK_NEAR(v3_len(rc.ddx), 2 * w / (rs * ca), 1e-12);
		CHECK_NEAR(v3_len(rc.ddy), 2 * w * ca / rs, 1e-12);
		/* the spread stays across the reflected ray */
		struct vec3 dr = v3_madd(r.dir, sf.ns, -2 * v3_dot(r.dir, sf.ns));
		CHECK_NEAR(v3_dot(rc.ddx, dr), 0, 1e-12);
	}
	shape_release(&sh);
}

static void a_board_seen_in_a_mirror_sphere_has_a_larger_footprint(void)
{
	/* The plain camera's axis ray (width w, no spread), seen directly on
	 * a board 8 x 8 facing it: the footprint is the pixel, w x w. The axis ray reflected back off a sphere of
	 * radius rs at the origin meets a board facing -z at z = L: the
	 * reflected cone starts w wide with spread 2 w / rs, so its width at
	 * distance L - rs is w (1 + 2 (L - rs) / rs). In the board's uv (dp/du
	 * of length 8): half-axes half of each over 8. */
	double rs = 2.0, w = 4.0 / 160, L = 6.0;
	struct camera cam;
	struct srt_camera_desc d = {.kind = SRT_CAMERA_PLAIN, .position = {0, 0, 10},
				    .real_width = 4, .real_height = 3};
	if (!make_camera(&cam, d, 160, 120))
		return;
	struct srt_pivot facing_back = {.translate = {0, 0, L}, .rotate_deg = {-90, 0, 0},
					.scale = 1}; /* normal -z */
	struct shape board;
	struct shape_desc bd = shape_board(8, 8);
	CHECK(shape_place(&bd, &facing_back, &board, NULL));
	struct ray r;
	struct ray_cone c;
	cone_at(&cam, 80, 60, &r, &c); /* on the axis */
	/* directly: the same cone from z = 0 along +z, as the reflected ray
	 * will meet the board */
	struct ray direct = {v3(r.origin.x, r.origin.y, 0), v3(0, 0, 1), 0, INFINITY};
	struct tri_hit th;
	CHECK(shape_prim_intersect(&board, 0, &direct, NULL, &th));
	struct hit h = {.t = th.t};
	struct surface sf;
	shape_surface(&board, &direct, &h, &sf);
	shape_surface_uv(&board, &h, &sf);
	struct vec3 dpx, dpy;
	cone_at_hit(&c, &direct, th.t, sf.ng, &dpx, &dpy);
	struct uv_footprint fp_direct, fp_mirror;
	cone_footprint(&sf, dpx, dpy, &fp_direct);
	CHECK_NEAR(hypot(fp_direct.a[0], fp_direct.a[1]), w / 2 / 8, 1e-12);
	CHECK_NEAR(hypot(fp_direct.b[0], fp_direct.b[1]), w / 2 / 8, 1e-12);
	/* by the mirror */
	struct shape sph;
	struct shape_desc sd = shape_sphere(v3(0, 0, 0), rs);
	CHECK(shape_place(&sd, &identity, &sph, NULL));
	CHECK(shape_prim_intersect(&sph, 0, &r, NULL, &th));
	h = (struct hit){.t = th.t};
	struct surface ss;
	shape_surface(&sph, &r, &h, &ss);
	cone_at_hit(&c, &r, th.t, ss.ng, &dpx, &dpy);
	struct ray_cone rc;
	cone_reflect(&c, r.dir, ss.ns, shape_curvature(&sph), dpx, dpy, &rc);
	struct ray rr = {ss.point, v3_madd(r.dir, ss.ns, -2 * v3_dot(r.dir, ss.ns)), 0, INFINITY};
	CHECK(shape_prim_intersect(&board, 0, &rr, NULL, &th));
	CHECK_NEAR(th.t, L - rs, 1e-9);
	h = (struct hit){.t = th.t};
	shape_surface(&board, &rr, &h, &sf);
	shape_surface_uv(&board, &h, &sf);
	cone_at_hit(&rc, &rr, th.t, sf.ng, &dpx, &dpy);
	cone_footprint(&sf, dpx, dpy, &fp_mirror);
	double grown = w * (1 + 2 * (L - rs) / rs);
	CHECK_NEAR(hypot(fp_mirror.a[0], fp_mirror.a[1]), grown / 2 / 8, 1e-12);
	CHECK_NEAR(hypot(fp_mirror.b[0], fp_mirror.b[1]), grown / 2 / 8, 1e-12);
	CHECK(hypot(fp_mirror.a[0], fp_mirror.a[1]) > 4 * hypot(fp_direct.a[0], fp_direct.a[1]));
	shape_release(&sph);
	shape_release(&board);
}

static void environment_map_is_the_equirectangular_cameras(void)
{
	/* Every pixel centre of an equirectangular camera looking along -z,
	 * up +y, 360 x 180 at W x H maps to the environment uv ((x + 0.5) / W,
	 * 1 - (y + 0.5) / H): the camera sees the image itself. */
	struct camera cam;
	struct srt_camera_desc d = {.kind = SRT_CAMERA_EQUIRECTANGULAR};
	const int W = 72, H = 36;
	if (!make_camera(&cam, d, W, H))
		return;
	struct environment env;
	const struct srt_environment none = {.intensity = 1};
	environment_init(&env, NULL, &none);
	double worst = 0;
	for (int y = 0; y < H; y++)
		for (int x = 0; x < W; x++) {
			struct ray r;
			if (!CHECK(camera_generate(&cam, x + 0.5, y + 0.5, 0.5, 0.5, &r)))
				return;
			double uv[2];
			environment_uv(r.dir, uv);
			worst = fmax(worst, fabs(uv[0] - (x + 0.5) / W));
			worst = fmax(worst, fabs(uv[1] - (1 - (y + 0.5) / H)));
		}
	CHECK(worst < 1e-12);
	/* the seam: straight behind (+z) is u = 1 (atan2(0, -1) = pi), the
	 * camera's right edge px = W */
	double uv[2];
	environment_uv(v3(0, 0, 1), uv);
	CHECK(uv[0] == 1.0);
	CHECK_NEAR(uv[1], 0.5, 0);
	environment_uv(v3(0, 1, 0), uv); /* the zenith: the top row */
	CHECK_NEAR(uv[1], 1.0, 1e-15);
	environment_uv(v3(1, 0, 0), uv); /* east: three quarters across */
	CHECK_NEAR(uv[0], 0.75, 1e-15);
}

static void environment_footprint_widens_towards_the_poles(void)
{
	/* A spread s across the meridians is s / (2 pi cos lat) in u, s / pi
	 * along them; the half-axes are half of that, and bounded by 1/2 (a
	 * whole turn) at the pole. */
	struct environment env;
	const struct srt_environment plain = {.intensity = 1};
	environment_init(&env, NULL, &plain);
	double s = 1e-3;
	for (double lat_deg = 0; lat_deg <= 80; lat_deg += 40) {
		double lat = lat_deg * PI / 180;
		struct vec3 e = v3(0, sin(lat), -cos(lat));
		struct vec3 east = v3_scale(v3(1, 0, 0), s);
		struct vec3 north = v3_scale(v3(0, cos(lat), sin(lat)), s);
		struct uv_footprint fp;
		environment_footprint(&env, e, &east, &north, &fp);
		CHECK_NEAR(fp.uv[1], 0.5 + lat / PI, 1e-12);
		CHECK_NEAR(fp.a[0], s / (2 * PI * cos(lat)) / 2, 1e-15);
		CHECK_NEAR(fp.a[1], 0, 1e-15);
		CHECK_NEAR(fp.b[0], 0, 1e-15);
		CHECK_NEAR(fp.b[1], s / PI / 2, 1e-15);
	}
	/* 1e-5 radians from the pole, a spread of 1e-3: more than a turn,
	 * bounded to the whole width */
	struct vec3 e = v3_norm(v3(0, 1, -1e-5));
	struct vec3 east = v3(s, 0, 0), north = v3(0, 0, s);
	struct uv_footprint fp;
	environment_footprint(&env, e, &east, &north, &fp);
	CHECK_NEAR(fabs(fp.a[0]), 0.5, 0);
	environment_footprint(&env, v3(0, 1, 0), &east, &north, &fp);
	CHECK_NEAR(fabs(fp.a[0]), 0.5, 0);
	CHECK(isfinite(fp.b[0]) && isfinite(fp.b[1]));
	/* no cone: a point */
	environment_footprint(&env, e, NULL, NULL, &fp);
	CHECK(fp.a[0] == 0 && fp.a[1] == 0 && fp.b[0] == 0 && fp.b[1] == 0);
}

static void environment_rotation_turns_the_panorama(void)
{
	/* Rotated 90 degrees about y (as a pivot: R (0, 0, -1) = (-1, 0, 0)),
	 * the image's centre is seen looking along -x: the world direction
	 * d is looked up at R^T d, a quarter turn further east. */
	struct environment env;
	const struct srt_environment rot = {.rotate_deg = {0, 90, 0}, .intensity = 1};
	environment_init(&env, NULL, &rot);
	struct vec3 dirs[3] = {v3(-1, 0, 0), v3(0, 0, -1), v3(0.6, 0.8, 0)};
	for (int k = 0; k < 3; k++) {
		struct vec3 e = v3(env.m[0][0] * dirs[k].x + env.m[0][1] * dirs[k].y +
					   env.m[0][2] * dirs[k].z,
				   env.m[1][0] * dirs[k].x + env.m[1][1] * dirs[k].y +
					   env.m[1][2] * dirs[k].z,
				   env.m[2][0] * dirs[k].x + env.m[2][1] * dirs[k].y +
					   env.m[2][2] * dirs[k].z);
		double uv_rot[2], uv_plain[2];
		environment_uv(e, uv_rot);
		environment_uv(dirs[k], uv_plain);
		CHECK_NEAR(fmod(uv_rot[0] - uv_plain[0] + 1.0, 1.0), 0.25, 1e-12);
		CHECK_NEAR(uv_rot[1], uv_plain[1], 1e-12);
	}
}

static void environment_is_checked(void)
{
	struct srt_scene *s = srt_scene_create(NULL);
	struct srt_environment e = srt_scene_environment(s);
	CHECK(e.texture == 0 && e.intensity == 1.0);
	struct srt_error err = {0};
	e.texture = 1; /* no textures yet */
	CHECK(!srt_scene_set_environment(s, &e, &err));
	CHECK(strcmp(err.field, "texture") == 0);
	e.texture = -1;
	CHECK(!srt_scene_set_environment(s, &e, &err));
	e = (struct srt_environment){.rotate_deg = {0, NAN, 0}, .intensity = 1};
	CHECK(!srt_scene_set_environment(s, &e, &err));
	CHECK(strcmp(err.field, "rotate") == 0);
	e = (struct srt_environment){.intensity = -1};
	CHECK(!srt_scene_set_environment(s, &e, &err));
	CHECK(strcmp(err.field, "intensity") == 0);
	e.intensity = INFINITY;
	CHECK(!srt_scene_set_environment(s, &e, &err));
	e = (struct srt_environment){.rotate_deg = {10, 20, 30}, .intensity = 2};
	CHECK(srt_scene_set_environment(s, &e, &err));
	struct srt_environment back = srt_scene_environment(s);
	CHECK(back.rotate_deg.y == 20 && back.intensity == 2 && back.texture == 0);
	srt_scene_destroy(s);
}

static void refraction_into_a_sphere_bends_the_cone_as_a_lens(void)
{
	/* Parallel rays (spread 0, width w) entering a glass sphere of radius
	 * rs, index n, on its axis: Igehy's dT = eta dD - (mu dn + dmu n) with
	 * D.n = T.n = -1, mu = 1 - eta, dn = dP / rs and d(D.n) = 0 gives
	 * dT = -(1 - 1/n) dP / rs: converging by the paraxial refraction of a
	 * spherical surface, (n - 1) h / (n R) for a ray at height h. */
	double rs = 2.0, n = 1.5, w = 4.0 / 160;
	struct shape sh;
	struct shape_desc sd = shape_sphere(v3(0, 0, 0), rs);
	CHECK(shape_place(&sd, &identity, &sh, NULL));
	struct camera cam;
	struct srt_camera_desc d = {.kind = SRT_CAMERA_PLAIN, .position = {0, 0, 10},
				    .real_width = 4, .real_height = 3};
	if (!make_camera(&cam, d, 160, 120))
		return;
	struct ray r;
	struct ray_cone c;
	cone_at(&cam, 80, 60, &r, &c);
	struct tri_hit th;
	CHECK(shape_prim_intersect(&sh, 0, &r, NULL, &th));
	struct hit h = {.t = th.t};
	struct surface sf;
	shape_surface(&sh, &r, &h, &sf);
	struct vec3 dpx, dpy;
	cone_at_hit(&c, &r, th.t, sf.ng, &dpx, &dpy);
	struct ray_cone rc;
	cone_refract(&c, r.dir, sf.ns, shape_curvature(&sh), 1 / n, r.dir, dpx, dpy, &rc);
	CHECK_VEC(rc.ddx, -(1 - 1 / n) * w / rs, 0, 0, 1e-15);
	CHECK_VEC(rc.ddy, 0, (1 - 1 / n) * w / rs, 0, 1e-15); /* doy points down */
	CHECK_VEC(rc.dox, w, 0, 0, 1e-15);
	shape_release(&sh);
}

/* ---- renders ------------------------------------------------------------ */

static struct srt_render_settings small_settings(int w, int h)
{
	return (struct srt_render_settings){.width = w, .height = h, .max_depth = 1,
					    .background = {0, 0, 0}, .ambient = {1, 1, 1},
					    .threads = 2, .min_weight = 1.0 / 512,
					    .filter = SRT_FILTER_BOX};
}

/* A checker of cols x rows cells over uv [0, 1)^2, filtered by filter. */
static int add_checker(struct srt_scene *s, double cols, double rows,
		       enum srt_texture_filter filter)
{
	struct srt_texture t = srt_texture_default();
	t.pattern = SRT_PATTERN_CHECKER;
	t.filter = filter;
	t.color = (struct srt_color){0.9, 0.8, 0.7};
	t.color2 = (struct srt_color){0.1, 0.2, 0.05};
	t.uv.scale[0] = cols;
	t.uv.scale[1] = rows;
	struct srt_error err = {0};
	int id = srt_scene_add_texture(s, &t, &err);
	if (!CHECK(id >= 1))
		fprintf(stderr, "  texture: %s\n", err.message);
	return id;
}

/* The checker's colour at uv by the pattern's own definition (the cell
 * (floor(cols u), floor(rows v)) is color where the sum is even). */
static struct srt_color checker_at(double u, double v, double cols, double rows)
{
	double i = floor(cols * u), j = floor(rows * v);
	bool even = fmod(i + j, 2.0) == 0;
	return even ? (struct srt_color){0.9f, 0.8f, 0.7f} : (struct srt_color){0.1f, 0.2f, 0.05f};
}

static struct srt_scene *environment_scene(double cols, double rows,
					   enum srt_texture_filter filter, double rot_y)
{
	struct srt_scene *s = srt_scene_create(NULL);
	struct srt_environment env = {.texture = add_checker(s, cols, rows, filter),
				      .rotate_deg = {0, rot_y, 0}, .intensity = 1};
	CHECK(srt_scene_set_environment(s, &env, NULL));
	CHECK(srt_scene_commit(s, NULL));
	return s;
}

static const struct srt_camera_desc equirect_desc = {
	.kind = SRT_CAMERA_EQUIRECTANGULAR, .look_at = {0, 0, -1}, .up = {0, 1, 0}};

static void equirectangular_camera_sees_the_environment_image(void)
{
	/* 360 x 180 pixels, a checker of 36 x 18 cells: 10 x 10 pixels a
	 * cell, pixel centres half a pixel from any edge. NEAREST reads the
	 * point, the texel itself: equal to the last bit of the float. */
	struct srt_scene *s = environment_scene(36, 18, SRT_TEXTURE_NEAREST, 0);
	struct srt_render_settings st = small_settings(360, 180);
	struct srt_image *img = test_render(s, &equirect_desc, &st, NULL, NULL);
	if (!CHECK(img != NULL))
		goto done;
	int wrong = 0;
	for (int y = 0; y < 180; y++)
		for (int x = 0; x < 360; x++) {
			struct srt_color want = checker_at((x + 0.5) / 360, 1 - (y + 0.5) / 180, 36, 18);
			struct srt_color got = srt_image_pixel(img, x, y);
			wrong += got.r != want.r || got.g != want.g || got.b != want.b;
		}
	CHECK(wrong == 0);
	srt_image_destroy(img);
	/* Filtered by the footprint: this camera's pixel spans 1 / W of a
	 * turn of longitude, its spread across the meridians cos(lat) of
	 * that, which the environment's map divides by cos(lat) again: the
	 * footprint is the pixel's own box in uv, 1 / W x 1 / H, inside one
	 * cell at every latitude. The box average of a cell is its colour:
	 * the image again, to rounding (a footprint twice as wide would blend
	 * the cells' edge pixels by a quarter, some 20 dB). */
	srt_scene_destroy(s);
	s = environment_scene(36, 18, SRT_TEXTURE_FOOTPRINT, 0);
	img = test_render(s, &equirect_desc, &st, NULL, NULL);
	if (!CHECK(img != NULL))
		goto done;
	double se = 0;
	for (int y = 0; y < 180; y++)
		for (int x = 0; x < 360; x++) {
			struct srt_color want = checker_at((x + 0.5) / 360, 1 - (y + 0.5) / 180, 36, 18);
			struct srt_color got = srt_image_pixel(img, x, y);
			se += (got.r - want.r) * (got.r - want.r) + (got.g - want.g) * (got.g - want.g) +
			      (got.b - want.b) * (got.b - want.b);
		}
	double psnr = se > 0 ? 10 * log10(1.0 / (se / (3.0 * 360 * 180))) : INFINITY;
	printf("    environment through the footprint filter vs the image: %.1f dB\n", psnr);
	CHECK(psnr >= 100);
	srt_image_destroy(img);
done:
	srt_scene_destroy(s);
}

/* An 8-bit RGB PNG of w x h texels (rows top first), from bytes. */
static bool write_png8(const char *path, int w, int h, const unsigned char *rgb)
{
	FILE *f = fopen(path, "wb");
	if (!f)
		return false;
	png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
	png_infop info = png ? png_create_info_struct(png) : NULL;
	if (!png || !info || setjmp(png_jmpbuf(png))) {
		png_destroy_write_struct(&png, &info);
		fclose(f);
		return false;
	}
	png_init_io(png, f);
	png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, 8, PNG_COLOR_TYPE_RGB,
		     PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
	png_write_info(png, info);
	for (int y = 0; y < h; y++)
		png_write_row(png, rgb + (size_t)y * 3 * (size_t)w);
	png_write_end(png, info);
	png_destroy_write_struct(&png, &info);
	return fclose(f) == 0;
}

static void equirectangular_camera_sees_an_environment_image_file(void)
{
	/* A 360 x 180 PNG, linear (srgb 0: texel = byte / 255): two ramps and
	 * a wave of 24 x 18 texels. An equirectangular camera at its size sees
	 * texel (x, y) at pixel (x, y): NEAREST exactly (to the float of byte
	 * / 255); FOOTPRINT, whose footprint is the texel's own box
	 * (environment_map_is_the_equirectangular_cameras), within the image
	 * filter's reconstruction of it: at least 40 dB (measured 52). (Detail
	 * at the texel's own scale loses more: a box over a bilinear
	 * reconstruction blends neighbours. CLAMP: REPEAT, right across the
	 * seam, would also blend the top row with the bottom one at the
	 * poles, one wrap mode serving both axes.) */
	enum { W = 360, H = 180 };
	unsigned char *px = malloc(3 * W * H);
	if (!CHECK(px != NULL))
		return;
	for (int y = 0; y < H; y++)
		for (int x = 0; x < W; x++) {
			unsigned char *p = px + 3 * (y * W + x);
			p[0] = (unsigned char)(x * 255 / (W - 1));
			p[1] = (unsigned char)(y * 255 / (H - 1));
			p[2] = (unsigned char)(127.5 + 127.4 * sin(2 * PI * (x + 0.5) / 24) *
							   cos(2 * PI * (y + 0.5) / 18));
		}
	char path[512];
	snprintf(path, sizeof path, "%s/footprint-environment.png", test_build_dir());
	CHECK(write_png8(path, W, H, px));
	const enum srt_texture_filter filters[2] = {SRT_TEXTURE_NEAREST, SRT_TEXTURE_FOOTPRINT};
	for (int k = 0; k < 2; k++) {
		struct srt_scene *s = srt_scene_create(NULL);
		struct srt_texture t = srt_texture_default();
		t.path = path;
		t.srgb = 0;
		t.wrap = SRT_WRAP_CLAMP;
		t.filter = filters[k];
		struct srt_error err = {0};
		struct srt_environment env = {.texture = srt_scene_add_texture(s, &t, &err),
					      .intensity = 1};
		if (!CHECK(env.texture == 1))
			fprintf(stderr, "  texture: %s\n", err.message);
		CHECK(srt_scene_set_environment(s, &env, NULL));
		CHECK(srt_scene_commit(s, NULL));
		struct srt_render_settings st = small_settings(W, H);
		struct srt_image *img = test_render(s, &equirect_desc, &st, NULL, NULL);
		if (CHECK(img != NULL)) {
			double worst = 0, se = 0;
			for (int y = 0; y < H; y++)
				for (int x = 0; x < W; x++) {
					const unsigned char *p = px + 3 * (y * W + x);
					struct srt_color c = srt_image_pixel(img, x, y);
					double e[3] = {c.r - p[0] / 255.0, c.g - p[1] / 255.0,
						       c.b - p[2] / 255.0};
					for (int i = 0; i < 3; i++) {
						worst = fmax(worst, fabs(e[i]));
						se += e[i] * e[i];
					}
				}
			double psnr = se > 0 ? 10 * log10(1.0 / (se / (3.0 * W * H))) : INFINITY;
			printf("    environment image, %s: worst %.2g, %.1f dB\n",
			       k ? "footprint" : "nearest", worst, psnr);
			if (k == 0)
				CHECK(worst <= 1e-7); /* the float of byte / 255 */
			else
				CHECK(psnr >= 40);
		}
		srt_image_destroy(img);
		srt_scene_destroy(s);
	}
	remove(path);
	free(px);
}

static void fisheye_360_sees_the_environment_through_its_own_rays(void)
{
	/* The render with NEAREST against the environment remapped in the
	 * test: each pixel centre's ray from the camera, its uv by the
	 * brief's formula written out here, the texture read at that point. */
	struct srt_scene *s = environment_scene(24, 12, SRT_TEXTURE_NEAREST, 0);
	struct srt_camera_desc d = {.kind = SRT_CAMERA_FISHEYE, .law = SRT_FISHEYE_EQUIDISTANT,
				    .fov_deg = 360, .look_at = {0, 0, -1}, .up = {0, 1, 0}};
	const int W = 160, H = 120;
	struct srt_render_settings st = small_settings(W, H);
	struct srt_camera *cam = srt_camera_create(&d, W, H, NULL);
	struct srt_image *img = test_render(s, &d, &st, NULL, NULL);
	if (!CHECK(img != NULL && cam != NULL))
		goto done;
	const struct texture *tx = scene_texture(s, 1);
	double worst = 0;
	int with_ray = 0, mask_wrong = 0;
	for (int y = 0; y < H; y++)
		for (int x = 0; x < W; x++) {
			struct srt_vec3 o, dir;
			bool has = srt_camera_ray(cam, x + 0.5, y + 0.5, 0.5, 0.5, &o, &dir);
			mask_wrong += has != (srt_image_mask(img, x, y) != 0);
			if (!has)
				continue;
			with_ray++;
			struct uv_footprint fp = {
				{0.5 + atan2(dir.x, -dir.z) / (2 * PI), 0.5 + asin(dir.y) / PI},
				{0, 0}, {0, 0}};
			struct rgb want = texture_eval(tx, &fp);
			struct srt_color got = srt_image_pixel(img, x, y);
			worst = fmax(worst, fabs(got.r - want.r));
			worst = fmax(worst, fabs(got.g - want.g));
			worst = fmax(worst, fabs(got.b - want.b));
		}
	CHECK(mask_wrong == 0);
	CHECK(with_ray > 0.75 * PI * 60 * 60); /* the image circle, radius 60 */
	CHECK(worst <= 1e-6);
done:
	srt_image_destroy(img);
	srt_camera_destroy(cam);
	srt_scene_destroy(s);
}

static void rotated_environment_shifts_the_panorama_a_quarter(void)
{
	/* Rotated 90 degrees about y, the image's centre is seen along -x
	 * (R (0, 0, -1) = (-1, 0, 0)): the world's direction at pixel x sees
	 * what the unrotated environment shows at pixel x + 90 (mod 360). */
	struct srt_scene *a = environment_scene(36, 18, SRT_TEXTURE_NEAREST, 0);
	struct srt_scene *b = environment_scene(36, 18, SRT_TEXTURE_NEAREST, 90);
	struct srt_render_settings st = small_settings(360, 180);
	struct srt_image *ia = test_render(a, &equirect_desc, &st, NULL, NULL);
	struct srt_image *ib = test_render(b, &equirect_desc, &st, NULL, NULL);
	if (CHECK(ia && ib)) {
		int wrong = 0, differs = 0;
		for (int y = 0; y < 180; y++)
			for (int x = 0; x < 360; x++) {
				struct srt_color p = srt_image_pixel(ib, x, y);
				struct srt_color q = srt_image_pixel(ia, (x + 90) % 360, y);
				struct srt_color r = srt_image_pixel(ia, x, y);
				wrong += p.r != q.r || p.g != q.g || p.b != q.b;
				differs += p.r != r.r;
			}
		CHECK(wrong == 0);
		CHECK(differs > 180 * 360 / 4); /* the shift is not one of the checker's periods */
	}
	srt_image_destroy(ia);
	srt_image_destroy(ib);
	srt_scene_destroy(a);
	srt_scene_destroy(b);
}

/* A board 10 x 10 on the ground (y = 0) from z = 0 to -10, printed with a
 * checker of 64 x 64 cells (0.156 units), lit from above: seen from
 * (0, 1, 0) towards (0, 0, -4), its cells are many pixels wide nearby
 * and many cells a pixel towards its far edge. */
static struct srt_scene *checker_board_scene_of(enum srt_texture_filter filter,
						const char *image)
{
	struct srt_scene *s = srt_scene_create(NULL);
	struct srt_material m = srt_material_default();
	m.color = (struct srt_color){1, 1, 1};
	m.ambient = 0.2;
	m.diffuse = 0.8;
	m.specular = 0;
	m.reflection = m.transparency = 0;
	if (image) {
		struct srt_texture t = srt_texture_default();
		t.path = image;
		t.srgb = 0;
		t.filter = filter;
		m.texture = srt_scene_add_texture(s, &t, NULL);
		CHECK(m.texture >= 1);
	} else {
		m.texture = add_checker(s, 64, 64, filter);
	}
	int mi = srt_scene_add_material(s, &m, NULL);
	struct srt_pivot p = {.translate = {0, 0, -5}, .scale = 1};
	CHECK(srt_scene_add_board(s, 10, 10, mi, &p, NULL) >= 0);
	struct srt_light l = {.position = {0, 5, -5}, .color = {1, 1, 1}, .intensity = 1};
	CHECK(srt_scene_add_light(s, &l, NULL) >= 0);
	CHECK(srt_scene_commit(s, NULL));
	return s;
}

static struct srt_scene *checker_board_scene(enum srt_texture_filter filter)
{
	return checker_board_scene_of(filter, NULL);
}

static double psnr_of(const struct srt_image *a, const struct srt_image *b, int w, int h)
{
	double se = 0;
	for (int y = 0; y < h; y++)
		for (int x = 0; x < w; x++) {
			struct srt_color p = srt_image_pixel(a, x, y), q = srt_image_pixel(b, x, y);
			se += (p.r - q.r) * (p.r - q.r) + (p.g - q.g) * (p.g - q.g) +
			      (p.b - q.b) * (p.b - q.b);
		}
	return 10 * log10(1.0 / (se / (3.0 * w * h)));
}

/* For each camera, against a 256-samples-a-pixel reference (box filter,
 * the texture point-sampled, which the samples average): one sample a
 * pixel filtered by its cone's footprint must be at least 6 dB closer
 * than one sample point-sampled. image: the checker as a PNG file (NULL:
 * the exact pattern). */
static void closer_for_three_cameras(const char *image, const char *what)
{
	const int W = 160, H = 120;
	const enum srt_camera_kind kinds[3] = {SRT_CAMERA_PINHOLE, SRT_CAMERA_FISHEYE,
					       SRT_CAMERA_EQUIRECTANGULAR};
	const double fovs[3] = {70, 220, 0};
	const char *names[3] = {"pinhole 70", "equidistant fisheye 220", "equirectangular"};
	struct srt_scene *point = checker_board_scene_of(SRT_TEXTURE_NEAREST, image);
	struct srt_scene *filtered = checker_board_scene_of(SRT_TEXTURE_FOOTPRINT, image);
	for (int k = 0; k < 3; k++) {
		struct srt_camera_desc d = {0};
		srt_camera_desc_reset(&d, kinds[k]);
		d.fov_deg = fovs[k];
		d.law = SRT_FISHEYE_EQUIDISTANT;
		d.position = (struct srt_vec3){0, 1, 0};
		d.look_at = (struct srt_vec3){0, 0, -4};
		d.up = (struct srt_vec3){0, 1, 0};
		struct srt_render_settings one = small_settings(W, H), ref = one;
		ref.samples = 256;
		struct srt_image *r = test_render(point, &d, &ref, NULL, NULL);
		struct srt_image *p = test_render(point, &d, &one, NULL, NULL);
		struct srt_image *f = test_render(filtered, &d, &one, NULL, NULL);
		if (CHECK(r && p && f)) {
			double dp = psnr_of(p, r, W, H), df = psnr_of(f, r, W, H);
			printf("    %s, %s: point-sampled %.1f dB, footprint %.1f dB (+%.1f dB)\n",
			       what, names[k], dp, df, df - dp);
			CHECK(df >= dp + 6);
		}
		srt_image_destroy(r);
		srt_image_destroy(p);
		srt_image_destroy(f);
	}
	srt_scene_destroy(point);
	srt_scene_destroy(filtered);
}

static void footprint_filter_is_closer_to_the_reference_for_three_cameras(void)
{
	closer_for_three_cameras(NULL, "checker");
}

static void mip_mapped_image_is_closer_to_the_reference_for_three_cameras(void)
{
	/* the same checker as a 256 x 256 PNG of 4 x 4-texel cells (linear,
	 * repeat): the image filter's mip-maps and anisotropic probes over
	 * the same footprints */
	enum { N = 256 };
	unsigned char *px = malloc(3 * N * N);
	if (!CHECK(px != NULL))
		return;
	for (int y = 0; y < N; y++)
		for (int x = 0; x < N; x++) {
			bool even = ((x / 4) + (y / 4)) % 2 == 0;
			const unsigned char c[3] = {even ? 230 : 25, even ? 204 : 51,
						    even ? 178 : 13};
			memcpy(px + 3 * (y * N + x), c, 3);
		}
	char path[512];
	snprintf(path, sizeof path, "%s/footprint-checker.png", test_build_dir());
	if (CHECK(write_png8(path, N, N, px)))
		closer_for_three_cameras(path, "mip-mapped image");
	remove(path);
	free(px);
}

static void cones_only_for_footprint_textures_and_environments(void)
{
	/* untextured, and point-sampled textures: no cones (no extra camera
	 * rays); a footprint texture on a material, or an environment: cones */
	struct srt_scene *s = srt_scene_create(NULL);
	struct srt_material m = srt_material_default();
	int plain = srt_scene_add_material(s, &m, NULL);
	CHECK(srt_scene_add_sphere(s, (struct srt_vec3){0, 0, 0}, 1, plain, &identity, NULL) >= 0);
	CHECK(!tracer_needs_cones(s));
	m.texture = add_checker(s, 8, 8, SRT_TEXTURE_NEAREST);
	srt_scene_add_material(s, &m, NULL);
	m.texture = add_checker(s, 8, 8, SRT_TEXTURE_BILINEAR);
	srt_scene_add_material(s, &m, NULL);
	CHECK(!tracer_needs_cones(s));
	struct srt_environment env = {.texture = 1, .intensity = 1};
	CHECK(srt_scene_set_environment(s, &env, NULL));
	CHECK(tracer_needs_cones(s));
	env.texture = 0;
	CHECK(srt_scene_set_environment(s, &env, NULL));
	CHECK(!tracer_needs_cones(s));
	m.texture = add_checker(s, 8, 8, SRT_TEXTURE_FOOTPRINT);
	srt_scene_add_material(s, &m, NULL);
	CHECK(tracer_needs_cones(s));
	srt_scene_destroy(s);
}

static void filtered_render_is_the_same_for_any_thread_count(void)
{
	/* cones come from the pixel alone: 1 or 2 threads, the same bits,
	 * with several samples a pixel and with adaptive subsampling */
	struct srt_scene *s = checker_board_scene(SRT_TEXTURE_FOOTPRINT);
	struct srt_camera_desc d = {0};
	srt_camera_desc_reset(&d, SRT_CAMERA_PINHOLE);
	d.position = (struct srt_vec3){0, 1, 0};
	d.look_at = (struct srt_vec3){0, 0, -4};
	d.up = (struct srt_vec3){0, 1, 0};
	for (int mode = 0; mode < 2; mode++) {
		struct srt_render_settings a = small_settings(80, 60), b;
		if (mode == 0)
			a.samples = 4;
		else
			a.adaptive = 0.05;
		a.threads = 1;
		b = a;
		b.threads = 2;
		struct srt_image *ia = test_render(s, &d, &a, NULL, NULL);
		struct srt_image *ib = test_render(s, &d, &b, NULL, NULL);
		if (CHECK(ia && ib)) {
			int differ = 0;
			for (int y = 0; y < 60; y++)
				for (int x = 0; x < 80; x++) {
					struct srt_color p = srt_image_pixel(ia, x, y);
					struct srt_color q = srt_image_pixel(ib, x, y);
					differ += memcmp(&p, &q, sizeof p) != 0;
				}
			CHECK(differ == 0);
		}
		srt_image_destroy(ia);
		srt_image_destroy(ib);
	}
	srt_scene_destroy(s);
}

const struct test_case tests_footprint[] = {
	{"sphere_uv_and_derivatives_at_known_points", sphere_uv_and_derivatives_at_known_points},
	{"rotated_sphere_keeps_its_map_in_its_own_frame",
	 rotated_sphere_keeps_its_map_in_its_own_frame},
	{"board_uv_at_centre_and_corners", board_uv_at_centre_and_corners},
	{"triangle_uv_and_derivatives_by_the_2x2_solve",
	 triangle_uv_and_derivatives_by_the_2x2_solve},
	{"plain_camera_cone_has_the_pixel_width_and_no_spread",
	 plain_camera_cone_has_the_pixel_width_and_no_spread},
	{"equidistant_fisheye_cone_follows_its_law", equidistant_fisheye_cone_follows_its_law},
	{"fisheye_rim_footprint_on_a_facing_plane_is_larger",
	 fisheye_rim_footprint_on_a_facing_plane_is_larger},
	{"reflection_off_a_sphere_widens_the_cone", reflection_off_a_sphere_widens_the_cone},
	{"a_board_seen_in_a_mirror_sphere_has_a_larger_footprint",
	 a_board_seen_in_a_mirror_sphere_has_a_larger_footprint},
	{"environment_map_is_the_equirectangular_cameras",
	 environment_map_is_the_equirectangular_cameras},
	{"environment_footprint_widens_towards_the_poles",
	 environment_footprint_widens_towards_the_poles},
	{"environment_rotation_turns_the_panorama", environment_rotation_turns_the_panorama},
	{"environment_is_checked", environment_is_checked},
	{"equirectangular_camera_sees_the_environment_image",
	 equirectangular_camera_sees_the_environment_image},
	{"equirectangular_camera_sees_an_environment_image_file",
	 equirectangular_camera_sees_an_environment_image_file},
	{"fisheye_360_sees_the_environment_through_its_own_rays",
	 fisheye_360_sees_the_environment_through_its_own_rays},
	{"rotated_environment_shifts_the_panorama_a_quarter",
	 rotated_environment_shifts_the_panorama_a_quarter},
	{"footprint_filter_is_closer_to_the_reference_for_three_cameras",
	 footprint_filter_is_closer_to_the_reference_for_three_cameras},
	{"mip_mapped_image_is_closer_to_the_reference_for_three_cameras",
	 mip_mapped_image_is_closer_to_the_reference_for_three_cameras},
	{"refraction_into_a_sphere_bends_the_cone_as_a_lens",
	 refraction_into_a_sphere_bends_the_cone_as_a_lens},
	{"cones_only_for_footprint_textures_and_environments",
	 cones_only_for_footprint_textures_and_environments},
	{"filtered_render_is_the_same_for_any_thread_count",
	 filtered_render_is_the_same_for_any_thread_count},
	{NULL, NULL},
};
