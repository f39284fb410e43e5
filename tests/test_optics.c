/* Reflection, refraction (Snell, eq. 3-5) and Phong (eq. 18-22). Refraction
 * is checked against Snell itself: the sines of the angles are measured
 * from the input and output directions, not from the implementation's
 * formula. */
#include <stddef.h>

#include "shade/optics.h"
#include "shade/phong.h"
#include "test.h"

#define TOL 1e-12
#define DEG (PI / 180.0)

/* ---- reflection -------------------------------------------------------- */

static void reflect_basic(void)
{
	double s = 1.0 / sqrt(2.0);
	/* 45 deg onto the floor: d = (1,-1,0)/sqrt2, d.n = -s, d - 2(-s)(0,1,0) */
	CHECK_VEC(optics_reflect(v3(s, -s, 0), v3(0, 1, 0)), s, s, 0, TOL);
	/* normal incidence bounces straight back */
	CHECK_VEC(optics_reflect(v3(0, 0, -1), v3(0, 0, 1)), 0, 0, 1, TOL);
	/* (0.6,-0.8,0): the normal component flips, the tangent one stays */
	CHECK_VEC(optics_reflect(v3(0.6, -0.8, 0), v3(0, 1, 0)), 0.6, 0.8, 0, TOL);
	/* the normal's side does not matter: n -> -n gives the same */
	CHECK_VEC(optics_reflect(v3(0.6, -0.8, 0), v3(0, -1, 0)), 0.6, 0.8, 0, TOL);
	/* tilted n = (1,1,0)/sqrt2, d = -y: d.n = -s, d + 2s n = (0,-1,0) + (1,1,0) */
	CHECK_VEC(optics_reflect(v3(0, -1, 0), v3(s, s, 0)), 1, 0, 0, TOL);
	/* grazing (d.n = 0) is unchanged */
	CHECK_VEC(optics_reflect(v3(1, 0, 0), v3(0, 1, 0)), 1, 0, 0, TOL);
}

/* ---- refraction -------------------------------------------------------- */

static double sin_to_normal(struct vec3 d, struct vec3 n)
{
	return v3_len(v3_cross(d, n));
}

/* Refract d = (sin a, 0, -cos a) through n = +z with eta and check Snell
 * from the measured sines, unit length, far side and plane of incidence. */
static void check_snell_z(double a_deg, double eta)
{
	double a = a_deg * DEG;
	struct vec3 d = v3(sin(a), 0, -cos(a)), n = v3(0, 0, 1), out;
	CHECK(optics_refract(d, n, eta, &out));
	double sb = eta * sin(a); /* n1 sin a = n2 sin b */
	CHECK_NEAR(v3_len(out), 1.0, TOL);
	CHECK_NEAR(sin_to_normal(out, n), sb, TOL);
	CHECK_NEAR(out.x, sb, TOL); /* same tangent direction as d */
	CHECK_NEAR(out.y, 0.0, TOL); /* stays in the plane of incidence */
	CHECK_NEAR(out.z, -sqrt(1 - sb * sb), 1e-11);
	CHECK(out.z < 0); /* far side */
}

static void refract_entering_glass(void)
{
	/* eta = 1/1.5, 30 deg: sin b = 0.5 / 1.5 = 1/3, cos b = sqrt(8)/3 */
	struct vec3 out;
	double a = 30 * DEG;
	CHECK(optics_refract(v3(sin(a), 0, -cos(a)), v3(0, 0, 1), 1 / 1.5, &out));
	CHECK_NEAR(out.x, 1.0 / 3, TOL);
	CHECK_NEAR(out.y, 0.0, TOL);
	CHECK_NEAR(out.z, -sqrt(8.0) / 3, TOL);
	check_snell_z(10, 1 / 1.5);
	check_snell_z(60, 1 / 1.5);
	check_snell_z(89.99, 1 / 1.5); /* grazing still enters, sin b ~ 2/3 */
}

static void refract_leaving_glass(void)
{
	/* eta = 1.5, 30 deg: sin b = 0.75, cos b = sqrt(1 - 0.5625) = sqrt(0.4375) */
	struct vec3 out;
	double a = 30 * DEG;
	CHECK(optics_refract(v3(sin(a), 0, -cos(a)), v3(0, 0, 1), 1.5, &out));
	CHECK_NEAR(out.x, 0.75, TOL);
	CHECK_NEAR(out.y, 0.0, TOL);
	CHECK_NEAR(out.z, -sqrt(0.4375), TOL);
	check_snell_z(10, 1.5);
	check_snell_z(40, 1.5);
}

static void refract_normal_incidence(void)
{
	struct vec3 out;
	CHECK(optics_refract(v3(0, 0, -1), v3(0, 0, 1), 1 / 1.5, &out));
	CHECK_VEC(out, 0, 0, -1, TOL);
	CHECK(optics_refract(v3(0, 0, -1), v3(0, 0, 1), 1.5, &out));
	CHECK_VEC(out, 0, 0, -1, TOL);
	/* eta = 1 passes any ray unbent */
	double s = 1.0 / sqrt(2.0);
	CHECK(optics_refract(v3(s, 0, -s), v3(0, 0, 1), 1.0, &out));
	CHECK_VEC(out, s, 0, -s, TOL);
}

/* Critical angle for glass -> air: asin(1/1.5) = 41.810314895778596 deg
 * (python3). 0.01 deg below: sin b = 1.5 sin(a) = 0.9998048510275908,
 * cos b = 0.019754995866794075 (python3); 0.01 deg above: 1.5 sin a =
 * 1.0001951185106672 > 1, total internal reflection. */
static void refract_critical_angle(void)
{
	double ac = asin(1 / 1.5) / DEG;
	CHECK_NEAR(ac, 41.810314895778596, 1e-12);
	struct vec3 n = v3(0, 0, 1), out = {7, 7, 7};
	double a = (ac - 0.01) * DEG;
	CHECK(optics_refract(v3(sin(a), 0, -cos(a)), n, 1.5, &out));
	CHECK_NEAR(out.x, 0.9998048510275908, 1e-12);
	CHECK_NEAR(out.z, -0.019754995866794075, 1e-11);
	CHECK_NEAR(v3_len(out), 1.0, TOL);
	check_snell_z(ac - 0.01, 1.5);
	a = (ac + 0.01) * DEG;
	CHECK(!optics_refract(v3(sin(a), 0, -cos(a)), n, 1.5, &out));
	/* well past it, and grazing */
	a = 60 * DEG;
	CHECK(!optics_refract(v3(sin(a), 0, -cos(a)), n, 1.5, &out));
	a = 89.9 * DEG;
	CHECK(!optics_refract(v3(sin(a), 0, -cos(a)), n, 1.5, &out));
	/* entering glass there is no critical angle */
	a = (ac + 0.01) * DEG;
	CHECK(optics_refract(v3(sin(a), 0, -cos(a)), n, 1 / 1.5, &out));
}

/* A general 3-D case: n = (1,2,2)/3, d = (0,-1,-2)/sqrt5, nowhere axis-
 * aligned. Snell from |d x n| and |out x n|; out is coplanar with d, n. */
static void refract_oblique_3d(void)
{
	struct vec3 n = v3(1.0 / 3, 2.0 / 3, 2.0 / 3);
	struct vec3 d = v3_norm(v3(0, -1, -2)); /* d.n = -6 / (3 sqrt5) = -2/sqrt5 */
	double etas[] = {1 / 1.5, 1.5, 1 / 1.33, 1.33};
	for (int k = 0; k < 4; k++) {
		struct vec3 out;
		double sa = sin_to_normal(d, n), eta = etas[k];
		/* cos a = 2/sqrt5, sin a = 1/sqrt5 ~ 0.447: even eta = 1.5 gives
		 * sin b ~ 0.671 < 1, no TIR */
		CHECK(optics_refract(d, n, eta, &out));
		CHECK_NEAR(v3_len(out), 1.0, TOL);
		CHECK_NEAR(sa, 1 / sqrt(5.0), TOL);
		CHECK_NEAR(sin_to_normal(out, n), eta * sa, TOL);
		CHECK_NEAR(v3_dot(out, v3_cross(d, n)), 0.0, TOL); /* coplanar */
		CHECK(v3_dot(out, n) < 0);                          /* far side */
		/* tangent parts point the same way */
		struct vec3 dt = v3_madd(d, n, -v3_dot(d, n));
		struct vec3 ot = v3_madd(out, n, -v3_dot(out, n));
		CHECK(v3_dot(dt, ot) > 0);
	}
}

/* Property: random unit d, n (d.n < 0), eta from a few media. TIR exactly
 * when eta sin a > 1, else Snell, unit length, far side, coplanar. */
static void refract_random_snell(void)
{
	struct test_rng rng = {99};
	double etas[] = {1 / 1.5, 1.5, 1 / 1.33, 1.33, 1 / 2.42, 2.42, 1.0};
	int bad = 0, tir = 0, pass = 0;
	for (int k = 0; k < 50000; k++) {
		struct vec3 n, d;
		do
			n = v3(test_rand(&rng) * 2 - 1, test_rand(&rng) * 2 - 1,
			       test_rand(&rng) * 2 - 1);
		while (v3_len(n) < 0.1 || v3_len(n) > 1);
		do
			d = v3(test_rand(&rng) * 2 - 1, test_rand(&rng) * 2 - 1,
			       test_rand(&rng) * 2 - 1);
		while (v3_len(d) < 0.1 || v3_len(d) > 1);
		n = v3_norm(n);
		d = v3_norm(d);
		if (v3_dot(d, n) > 0)
			d = v3_neg(d);
		if (v3_dot(d, n) > -1e-6)
			continue; /* too grazing to be meaningful */
		double eta = etas[k % 7], sb = eta * sin_to_normal(d, n);
		if (fabs(sb - 1) < 1e-9)
			continue; /* too close to call */
		struct vec3 out;
		bool ok = optics_refract(d, n, eta, &out);
		if (sb > 1) {
			tir++;
			bad += ok;
			continue;
		}
		pass++;
		if (!ok || fabs(v3_len(out) - 1) > 1e-12 ||
		    fabs(sin_to_normal(out, n) - sb) > 1e-12 || !(v3_dot(out, n) < 0) ||
		    fabs(v3_dot(out, v3_cross(d, n))) > 1e-12)
			bad++;
	}
	CHECK(tir > 1000 && pass > 1000);
	CHECK(bad == 0);
}

/* ---- Phong ------------------------------------------------------------- */

/* colour deliberately odd: the surface argument, not m->color, must count */
static struct srt_material mat(double ka, double kd, double ks, double h)
{
	struct srt_material m = {.color = {9, 9, 9}, .ambient = ka, .diffuse = kd, .specular = ks,
		.shininess = h, .reflection = 0, .transparency = 0, .ior = 1};
	return m;
}

static void phong_ambient_term(void)
{
	struct srt_material m = mat(0.2, 0.6, 0.5, 2);
	/* I_A r_a surface: (1*0.2*0.5, 0.5*0.2*0.25, 0.25*0.2*1) */
	struct rgb c = phong_ambient(&m, rgb(0.5, 0.25, 1), rgb(1, 0.5, 0.25));
	CHECK_NEAR(c.r, 0.1, 1e-15);
	CHECK_NEAR(c.g, 0.025, 1e-15);
	CHECK_NEAR(c.b, 0.05, 1e-15);
}

/* n = +z, l at 60 deg from n: l = (sin60, 0, cos60), l.n = 1/2,
 * r = 2 (l.n) n - l = (-sqrt3/2, 0, 1/2), i.e. 60 deg on the other side;
 * v at 30 deg from n on r's side: v = (-1/2, 0, sqrt3/2), v.r = sqrt3/2,
 * (v.r)^2 = 3/4, (v.r)^10 = (3/4)^5 = 243/1024.
 * kd = 0.6, ks = 0.5, light (1, 0.5, 2), surface (0.5, 0.2, 0.25):
 * diffuse = light * 0.6 * 0.5 * surface = (0.15, 0.03, 0.15);
 * spec(h=2)  = light * 0.5 * 0.75      = (0.375, 0.1875, 0.75);
 * spec(h=10) = light * 0.5 * 243/1024  = (0.11865234375, 0.059326171875,
 *                                          0.2373046875). */
static void phong_light_worked(void)
{
	double h3 = sqrt(3.0) / 2;
	struct vec3 n = v3(0, 0, 1), l = v3(h3, 0, 0.5), v = v3(-0.5, 0, h3);
	struct rgb light = rgb(1, 0.5, 2), surf = rgb(0.5, 0.2, 0.25);
	struct srt_material m = mat(0.2, 0.6, 0.5, 2);
	struct rgb c = phong_light(&m, surf, n, l, v, light);
	CHECK_NEAR(c.r, 0.15 + 0.375, TOL);
	CHECK_NEAR(c.g, 0.03 + 0.1875, TOL);
	CHECK_NEAR(c.b, 0.15 + 0.75, TOL);
	m = mat(0.2, 0.6, 0.5, 10);
	c = phong_light(&m, surf, n, l, v, light);
	CHECK_NEAR(c.r, 0.15 + 0.11865234375, TOL);
	CHECK_NEAR(c.g, 0.03 + 0.059326171875, TOL);
	CHECK_NEAR(c.b, 0.15 + 0.2373046875, TOL);
	/* no specular weight: diffuse alone */
	m = mat(0.2, 0.6, 0.0, 10);
	c = phong_light(&m, surf, n, l, v, light);
	CHECK_NEAR(c.r, 0.15, TOL);
	CHECK_NEAR(c.g, 0.03, TOL);
	CHECK_NEAR(c.b, 0.15, TOL);
	/* v exactly along r: (v.r)^h = 1, spec = light * 0.5 */
	m = mat(0.2, 0.6, 0.5, 10);
	c = phong_light(&m, surf, n, l, v3(-h3, 0, 0.5), light);
	CHECK_NEAR(c.r, 0.15 + 0.5, TOL);
	CHECK_NEAR(c.g, 0.03 + 0.25, TOL);
	CHECK_NEAR(c.b, 0.15 + 1.0, TOL);
}

static void phong_light_clamps(void)
{
	double h3 = sqrt(3.0) / 2;
	struct vec3 n = v3(0, 0, 1), l = v3(h3, 0, 0.5);
	struct rgb light = rgb(1, 0.5, 2), surf = rgb(0.5, 0.2, 0.25);
	struct srt_material m = mat(0.2, 0.6, 0.5, 2);
	/* v = l: v.r = -3/4 + 1/4 = -1/2 < 0, so no specular -- an unclamped
	 * (v.r)^2 would add 0.25 * 0.5 * light */
	struct rgb c = phong_light(&m, surf, n, l, l, light);
	CHECK_NEAR(c.r, 0.15, TOL);
	CHECK_NEAR(c.g, 0.03, TOL);
	CHECK_NEAR(c.b, 0.15, TOL);
	/* light behind the surface (l.n = -1/2): nothing at all. Unclamped,
	 * r = 2(-1/2)n - l = (-sqrt3/2, 0, -1/2): v = +z gives (v.r)^2 = 1/4,
	 * v = r gives 1 */
	struct vec3 lb = v3(h3, 0, -0.5);
	c = phong_light(&m, surf, n, lb, v3(0, 0, 1), light);
	CHECK(c.r == 0 && c.g == 0 && c.b == 0);
	c = phong_light(&m, surf, n, lb, v3(-h3, 0, -0.5), light);
	CHECK(c.r == 0 && c.g == 0 && c.b == 0);
	/* light in the tangent plane (l.n = 0): nothing */
	c = phong_light(&m, surf, n, v3(1, 0, 0), v3(-1, 0, 0), light);
	CHECK(c.r == 0 && c.g == 0 && c.b == 0);
}

/* l = n = v: l.n = 1, r = n, v.r = 1; result = light (kd surface + ks). */
static void phong_light_head_on(void)
{
	struct vec3 n = v3_norm(v3(1, 2, 2));
	struct srt_material m = mat(0, 0.8, 0.25, 50);
	struct rgb c = phong_light(&m, rgb(1, 0.5, 0), n, n, n, rgb(2, 2, 2));
	CHECK_NEAR(c.r, 2 * (0.8 * 1 + 0.25), TOL);
	CHECK_NEAR(c.g, 2 * (0.8 * 0.5 + 0.25), TOL);
	CHECK_NEAR(c.b, 2 * (0.0 + 0.25), TOL); /* black surface keeps its highlight */
}

const struct test_case tests_optics[] = {
	{"reflect_basic", reflect_basic},
	{"refract_entering_glass", refract_entering_glass},
	{"refract_leaving_glass", refract_leaving_glass},
	{"refract_normal_incidence", refract_normal_incidence},
	{"refract_critical_angle", refract_critical_angle},
	{"refract_oblique_3d", refract_oblique_3d},
	{"refract_random_snell", refract_random_snell},
	{"phong_ambient_term", phong_ambient_term},
	{"phong_light_worked", phong_light_worked},
	{"phong_light_clamps", phong_light_clamps},
	{"phong_light_head_on", phong_light_head_on},
	{NULL, NULL},
};
