/* Intersections: sphere (eq. 15-17), triangle (eq. 6-14), board, bounding
 * spheres (eq. 23). Expected values are worked by hand from the formulas;
 * most configurations are chosen so the answer is exact in binary. */
#include <float.h>
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "geometry/board.h"
#include "geometry/bsphere.h"
#include "geometry/sphere.h"
#include "geometry/triangle.h"
#include "test.h"

#define TOL 1e-12

static struct ray mkray(struct vec3 o, struct vec3 d, double tmin, double tmax)
{
	return (struct ray){o, d, tmin, tmax};
}

static struct ray mkray0(struct vec3 o, struct vec3 d)
{
	return mkray(o, d, 0.0, INFINITY);
}

/* ---- sphere ------------------------------------------------------------ */

static void sphere_from_outside(void)
{
	double t = -1;
	/* unit sphere at 0, from z = 5 straight down: near surface z = 1, t = 4 */
	struct ray r = mkray0(v3(0, 0, 5), v3(0, 0, -1));
	CHECK(sphere_intersect(v3(0, 0, 0), 1.0, &r, &t));
	CHECK_NEAR(t, 4.0, TOL);
	/* off-axis at x = 0.6: surface z = sqrt(1 - 0.36) = 0.8, t = 5 - 0.8 */
	r = mkray0(v3(0.6, 0, 5), v3(0, 0, -1));
	CHECK(sphere_intersect(v3(0, 0, 0), 1.0, &r, &t));
	CHECK_NEAR(t, 4.2, TOL);
}

/* C = (1,2,3), r = 2, unit d = (2,1,2)/3, offset p = 1.2 (2,-2,-1)/3 (p.d = 0):
 * O = C - 5d + p passes 1.2 from C, so the chord half-length is
 * sqrt(4 - 1.44) = 1.6 and the near hit is t = 5 - 1.6 = 3.4. */
static void sphere_general_position(void)
{
	struct vec3 c = v3(1, 2, 3);
	struct vec3 d = v3(2.0 / 3, 1.0 / 3, 2.0 / 3);
	struct vec3 p = v3(0.8, -0.8, -0.4);
	struct ray r = mkray0(v3_add(v3_madd(c, d, -5.0), p), d);
	double t = -1;
	CHECK(sphere_intersect(c, 2.0, &r, &t));
	CHECK_NEAR(t, 3.4, 1e-12);
	/* from C + p (inside), the far root is the half-chord 1.6 */
	r = mkray0(v3_add(c, p), d);
	CHECK(sphere_intersect(c, 2.0, &r, &t));
	CHECK_NEAR(t, 1.6, 1e-12);
}

static void sphere_from_inside(void)
{
	double t = -1;
	/* from the centre: roots -2 and 2, only the far one is ahead */
	struct ray r = mkray0(v3(0, 0, 0), v3(1, 0, 0));
	CHECK(sphere_intersect(v3(0, 0, 0), 2.0, &r, &t));
	CHECK_NEAR(t, 2.0, TOL);
	/* from x = 0.5 in the unit sphere towards +x: exit at x = 1, t = 0.5 */
	r = mkray0(v3(0.5, 0, 0), v3(1, 0, 0));
	CHECK(sphere_intersect(v3(0, 0, 0), 1.0, &r, &t));
	CHECK_NEAR(t, 0.5, TOL);
	/* towards -x from x = 0.5: exit at x = -1, t = 1.5 */
	r = mkray0(v3(0.5, 0, 0), v3(-1, 0, 0));
	CHECK(sphere_intersect(v3(0, 0, 0), 1.0, &r, &t));
	CHECK_NEAR(t, 1.5, TOL);
}

static void sphere_tangent(void)
{
	double t = -1;
	/* x = 1 grazes the unit sphere at (1,0,0): oc = (1,0,5), b/2 = -5,
	 * c = 25, D/4 = 25 - 25 = 0 exactly, double root t = 5 */
	struct ray r = mkray0(v3(1, 0, 5), v3(0, 0, -1));
	CHECK(sphere_intersect(v3(0, 0, 0), 1.0, &r, &t));
	CHECK_NEAR(t, 5.0, TOL);
}

static void sphere_miss(void)
{
	double t = -1;
	/* x = 1.5 passes 1.5 from the centre of a unit sphere: D < 0 */
	struct ray r = mkray0(v3(1.5, 0, 5), v3(0, 0, -1));
	CHECK(!sphere_intersect(v3(0, 0, 0), 1.0, &r, &t));
	/* aimed away, sideways */
	r = mkray0(v3(0, 0, 5), v3(1, 0, 0));
	CHECK(!sphere_intersect(v3(0, 0, 0), 1.0, &r, &t));
}

static void sphere_behind(void)
{
	double t = -1;
	/* from z = 5 going +z: roots -4 and -6, both behind */
	struct ray r = mkray0(v3(0, 0, 5), v3(0, 0, 1));
	CHECK(!sphere_intersect(v3(0, 0, 0), 1.0, &r, &t));
}

static void sphere_nonunit_dir(void)
{
	double t = -1;
	/* X = P + t s with |s| = 2: the 4 units to z = 1 take t = 2 */
	struct ray r = mkray0(v3(0, 0, 5), v3(0, 0, -2));
	CHECK(sphere_intersect(v3(0, 0, 0), 1.0, &r, &t));
	CHECK_NEAR(t, 2.0, TOL);
	/* |s| = 0.5: t = 8 */
	r = mkray0(v3(0, 0, 5), v3(0, 0, -0.5));
	CHECK(sphere_intersect(v3(0, 0, 0), 1.0, &r, &t));
	CHECK_NEAR(t, 8.0, TOL);
	/* a = s.s = 9 from inside: exit of a radius-3 sphere at t = 3/3 = 1 */
	r = mkray0(v3(0, 0, 0), v3(0, 3, 0));
	CHECK(sphere_intersect(v3(0, 0, 0), 3.0, &r, &t));
	CHECK_NEAR(t, 1.0, TOL);
}

/* Roots 4 and 6 for the ray from z = 5 down through the unit sphere. */
static void sphere_interval(void)
{
	double t = -1;
	struct vec3 o = v3(0, 0, 5), d = v3(0, 0, -1), c = v3(0, 0, 0);
	struct ray r = mkray(o, d, 0.0, 3.9); /* both roots beyond tmax */
	CHECK(!sphere_intersect(c, 1.0, &r, &t));
	r = mkray(o, d, 0.0, 4.1);
	CHECK(sphere_intersect(c, 1.0, &r, &t));
	CHECK_NEAR(t, 4.0, TOL);
	r = mkray(o, d, 0.0, 4.0); /* strict: t = tmax does not count */
	CHECK(!sphere_intersect(c, 1.0, &r, &t));
	r = mkray(o, d, 4.0, INFINITY); /* strict: t = tmin skipped, far root 6 */
	CHECK(sphere_intersect(c, 1.0, &r, &t));
	CHECK_NEAR(t, 6.0, TOL);
	r = mkray(o, d, 4.5, 5.5); /* roots 4 and 6 both outside */
	CHECK(!sphere_intersect(c, 1.0, &r, &t));
	r = mkray(o, d, 4.5, 6.5);
	CHECK(sphere_intersect(c, 1.0, &r, &t));
	CHECK_NEAR(t, 6.0, TOL);
	/* from the centre at -0 with the interval reaching back: the
	 * smallest root in (tmin, tmax) is -1 (h = -0 must count as h < 0) */
	r = mkray(v3(-0.0, -0.0, -0.0), v3(0, 0, 1), -10.0, INFINITY);
	CHECK(sphere_intersect(c, 1.0, &r, &t));
	CHECK_NEAR(t, -1.0, TOL);
	r = mkray(v3(0.0, 0.0, 0.0), v3(0, 0, 1), -10.0, INFINITY);
	CHECK(sphere_intersect(c, 1.0, &r, &t));
	CHECK_NEAR(t, -1.0, TOL);
}

static void sphere_nan_ray(void)
{
	double t = -1;
	struct ray r = mkray0(v3(NAN, 0, 5), v3(0, 0, -1));
	CHECK(!sphere_intersect(v3(0, 0, 0), 1.0, &r, &t));
	r = mkray0(v3(0, 0, 5), v3(0, NAN, -1));
	CHECK(!sphere_intersect(v3(0, 0, 0), 1.0, &r, &t));
}

/* Far from the sphere the textbook D / 4 = h^2 - a c cancels: from 1e20
 * away along x, h^2 = a c = 1e40 in double whatever the offset y, so a
 * ray passing 1.0000001 from the unit sphere's centre "hit" it (D = 0)
 * and one passing 0.6 from it could miss. With the discriminant from
 * the centre's offset to the line (Haines et al. 2019) both are exact:
 * l = (0, y, 0). The hit is at 1e20 - sqrt(1 - y^2) = 1e20 in double. */
static void sphere_far_origin(void)
{
	double t = -1;
	struct vec3 c = v3(0, 0, 0);
	struct ray r = mkray0(v3(-1e20, 1.0000001, 0), v3(1, 0, 0));
	CHECK(!sphere_intersect(c, 1.0, &r, &t));
	r = mkray0(v3(-1e20, 0.9999999, 0), v3(1, 0, 0));
	CHECK(sphere_intersect(c, 1.0, &r, &t) && t == 1e20);
	r = mkray0(v3(-1e20, 0.6, 0), v3(0.5, 0, 0)); /* |s| = 0.5: t = 2e20 */
	CHECK(sphere_intersect(c, 1.0, &r, &t) && t == 2e20);
	/* unit d = (0.6, 0.8, 0) from 1e12 back along it, offset p = rho (0.8,
	 * -0.6, 0) across it: the chord's half-length is sqrt(1 - rho^2), the
	 * hit at 1e12 - sqrt(0.75) for rho = 0.5 (the origin's coordinates
	 * round by 6e-5); rho = 1.01 misses */
	struct vec3 d = v3(0.6, 0.8, 0), across = v3(0.8, -0.6, 0);
	r = mkray0(v3_madd(v3_scale(d, -1e12), across, 0.5), d);
	CHECK(sphere_intersect(c, 1.0, &r, &t));
	CHECK_NEAR(t, 1e12 - sqrt(0.75), 1e-3);
	r = mkray0(v3_madd(v3_scale(d, -1e12), across, 1.01), d);
	CHECK(!sphere_intersect(c, 1.0, &r, &t));
	/* a direction of length 1e150 at a sphere of radius 1e150 3e150 away:
	 * h^2 overflows, a e = 1e300 * 1e300 would too; the near root is 2
	 * (z from 3e150 to 1e150) */
	r = mkray0(v3(0, 0, 3e150), v3(0, 0, -1e150));
	CHECK(sphere_intersect(c, 1e150, &r, &t));
	CHECK_NEAR(t, 2.0, 1e-15);
	/* a direction whose square overflows is no direction */
	r = mkray0(v3(0, 0, 5), v3(0, 0, -1e200));
	CHECK(!sphere_intersect(c, 1.0, &r, &t));
}

/* ---- triangle ---------------------------------------------------------- */

/* The unit right triangle in z = 0: V1 = 0, V2 = x, V3 = y, so a point
 * (x, y, 0) has alpha = x, beta = y exactly. */
static const struct vec3 T1 = {0, 0, 0}, T2 = {1, 0, 0}, T3 = {0, 1, 0};

static bool tri_down(double x, double y, struct tri_hit *h)
{
	struct ray r = mkray0(v3(x, y, 2), v3(0, 0, -1));
	return triangle_intersect(T1, T2, T3, &r, h);
}

static void triangle_inside(void)
{
	struct tri_hit h = {-1, -1, -1};
	/* (0.25, 0.5) from z = 2: t = 2, alpha = 0.25, beta = 0.5 */
	CHECK(tri_down(0.25, 0.5, &h));
	CHECK_NEAR(h.t, 2.0, TOL);
	CHECK_NEAR(h.alpha, 0.25, TOL);
	CHECK_NEAR(h.beta, 0.5, TOL);
}

/* V1 = (1,0,0), V2 = (0,2,0), V3 = (0,0,3); alpha = 0.2, beta = 0.3 gives
 * X = 0.5 V1 + 0.2 V2 + 0.3 V3 = (0.5, 0.4, 0.9). Shoot at X from
 * X + 2 s, s = (1,1,1)/sqrt3, dir -s: t = 2. */
static void triangle_general(void)
{
	struct vec3 v1 = v3(1, 0, 0), v2 = v3(0, 2, 0), v3v = v3(0, 0, 3);
	struct vec3 s = v3_scale(v3(1, 1, 1), 1.0 / sqrt(3.0));
	struct ray r = mkray0(v3_madd(v3(0.5, 0.4, 0.9), s, 2.0), v3_neg(s));
	struct tri_hit h = {-1, -1, -1};
	CHECK(triangle_intersect(v1, v2, v3v, &r, &h));
	CHECK_NEAR(h.t, 2.0, TOL);
	CHECK_NEAR(h.alpha, 0.2, TOL);
	CHECK_NEAR(h.beta, 0.3, TOL);
	/* the winding must not matter: swapping V2, V3 swaps alpha, beta */
	CHECK(triangle_intersect(v1, v3v, v2, &r, &h));
	CHECK_NEAR(h.t, 2.0, TOL);
	CHECK_NEAR(h.alpha, 0.3, TOL);
	CHECK_NEAR(h.beta, 0.2, TOL);
}

/* Edges and vertices count (eq. 12 is inclusive); all values are dyadic so
 * alpha, beta come out exact. */
static void triangle_edges(void)
{
	struct tri_hit h = {-1, -1, -1};
	CHECK(tri_down(0.5, 0.5, &h)); /* hypotenuse: alpha + beta = 1 */
	CHECK(h.alpha == 0.5 && h.beta == 0.5);
	CHECK(tri_down(0.0, 0.25, &h)); /* edge V1V3: alpha = 0 */
	CHECK(h.alpha == 0.0 && h.beta == 0.25);
	CHECK(tri_down(0.75, 0.0, &h)); /* edge V1V2: beta = 0 */
	CHECK(h.alpha == 0.75 && h.beta == 0.0);
	CHECK(tri_down(0.0, 0.0, &h)); /* vertex V1 */
	CHECK(h.alpha == 0.0 && h.beta == 0.0);
	CHECK(tri_down(1.0, 0.0, &h)); /* vertex V2 */
	CHECK(h.alpha == 1.0 && h.beta == 0.0);
	CHECK(tri_down(0.0, 1.0, &h)); /* vertex V3 */
	CHECK(h.alpha == 0.0 && h.beta == 1.0);
}

static void triangle_outside(void)
{
	struct tri_hit h;
	CHECK(!tri_down(0.75, 0.75, &h));                 /* alpha + beta = 1.5 */
	CHECK(!tri_down(0.5, 0.5 + 0x1p-20, &h));         /* just past the hypotenuse */
	CHECK(!tri_down(-0x1p-20, 0.5, &h));              /* alpha < 0 */
	CHECK(!tri_down(0.5, -0x1p-20, &h));              /* beta < 0 */
	CHECK(!tri_down(2.0, 2.0, &h));
	CHECK(!tri_down(-0.25, -0.25, &h));
}

static void triangle_parallel(void)
{
	struct tri_hit h;
	/* n = (0,0,1), s = (1,0,0): n.s = 0 */
	struct ray r = mkray0(v3(-1, 0.25, 1), v3(1, 0, 0));
	CHECK(!triangle_intersect(T1, T2, T3, &r, &h));
	/* in the plane itself, crossing the triangle: still parallel */
	r = mkray0(v3(-1, 0.25, 0), v3(1, 0, 0));
	CHECK(!triangle_intersect(T1, T2, T3, &r, &h));
}

static void triangle_behind(void)
{
	struct tri_hit h;
	/* from z = 1 going +z: the plane is at t = -1 */
	struct ray r = mkray0(v3(0.25, 0.25, 1), v3(0, 0, 1));
	CHECK(!triangle_intersect(T1, T2, T3, &r, &h));
	/* the hit t = 2 is culled by tmax = 1.5, and t = tmax exactly too */
	r = mkray(v3(0.25, 0.25, 2), v3(0, 0, -1), 0.0, 1.5);
	CHECK(!triangle_intersect(T1, T2, T3, &r, &h));
	r.tmax = 2.0;
	CHECK(!triangle_intersect(T1, T2, T3, &r, &h));
	r.tmax = 2.5;
	CHECK(triangle_intersect(T1, T2, T3, &r, &h));
	r.tmin = 2.0; /* t = tmin is not strictly inside */
	CHECK(!triangle_intersect(T1, T2, T3, &r, &h));
}

/* k1 = 0: k = V2 - V1 has no u-component in the projection that drops the
 * normal's dominant axis. One triangle per dropped axis. */
static void triangle_k1_zero(void)
{
	struct tri_hit h = {-1, -1, -1};
	/* V1 = 0, V2 = (0,0,1), V3 = (0,1,0): n = k x l = (-1,0,0), drop x,
	 * (u,v) = (y,z), k1 = k.y = 0. Hit (x=0, y=0.25, z=0.5) from x = 3:
	 * t = 3, X = 0.5 V2 + 0.25 V3 -> alpha = 0.5, beta = 0.25. */
	struct ray r = mkray0(v3(3, 0.25, 0.5), v3(-1, 0, 0));
	CHECK(triangle_intersect(v3(0, 0, 0), v3(0, 0, 1), v3(0, 1, 0), &r, &h));
	CHECK_NEAR(h.t, 3.0, TOL);
	CHECK_NEAR(h.alpha, 0.5, TOL);
	CHECK_NEAR(h.beta, 0.25, TOL);

	/* V2 = (1,0,0), V3 = (0,0,1): n = (0,-1,0), drop y, (u,v) = (z,x),
	 * k1 = k.z = 0. Hit (0.25, 0, 0.5) from y = 3: alpha = 0.25, beta = 0.5. */
	r = mkray0(v3(0.25, 3, 0.5), v3(0, -1, 0));
	CHECK(triangle_intersect(v3(0, 0, 0), v3(1, 0, 0), v3(0, 0, 1), &r, &h));
	CHECK_NEAR(h.t, 3.0, TOL);
	CHECK_NEAR(h.alpha, 0.25, TOL);
	CHECK_NEAR(h.beta, 0.5, TOL);

	/* V2 = (0,1,0), V3 = (1,0,0): n = (0,0,-1), drop z, (u,v) = (x,y),
	 * k1 = k.x = 0. Hit (0.5, 0.25, 0) from z = 3: alpha = 0.25, beta = 0.5. */
	r = mkray0(v3(0.5, 0.25, 3), v3(0, 0, -1));
	CHECK(triangle_intersect(v3(0, 0, 0), v3(0, 1, 0), v3(1, 0, 0), &r, &h));
	CHECK_NEAR(h.t, 3.0, TOL);
	CHECK_NEAR(h.alpha, 0.25, TOL);
	CHECK_NEAR(h.beta, 0.5, TOL);

	/* tilted: V1 = 0, V2 = (0.5,0,2), V3 = (0.25,2,0); n = k x l =
	 * (0*0 - 2*2, 2*0.25 - 0.5*0, 0.5*2 - 0*0.25) = (-4, 0.5, 1): drop x,
	 * k1 = k.y = 0. X = 0.25 V2 + 0.5 V3 = (0.25, 1, 0.5); from (3.25,1,0.5)
	 * along -x: t = n.(V1 - O) / n.s = (13 - 0.5 - 0.5) / 4 = 3. */
	r = mkray0(v3(3.25, 1, 0.5), v3(-1, 0, 0));
	CHECK(triangle_intersect(v3(0, 0, 0), v3(0.5, 0, 2), v3(0.25, 2, 0), &r, &h));
	CHECK_NEAR(h.t, 3.0, TOL);
	CHECK_NEAR(h.alpha, 0.25, TOL);
	CHECK_NEAR(h.beta, 0.5, TOL);
	/* and just outside it: X = 0.6 V2 + 0.5 V3 has alpha + beta = 1.1;
	 * X = (0.3 + 0.125, 1, 1.2) */
	r = mkray0(v3(3.425, 1, 1.2), v3(-1, 0, 0));
	CHECK(!triangle_intersect(v3(0, 0, 0), v3(0.5, 0, 2), v3(0.25, 2, 0), &r, &h));
}

static void triangle_degenerate(void)
{
	struct tri_hit h = {-1, -1, -1};
	struct ray r = mkray0(v3(0.5, 0.5, 5), v3(0, 0, -1));
	/* collinear vertices: n = 0 */
	CHECK(!triangle_intersect(v3(0, 0, 0), v3(1, 1, 0), v3(2, 2, 0), &r, &h));
	/* a repeated vertex */
	CHECK(!triangle_intersect(v3(0, 0, 0), v3(0, 0, 0), v3(1, 1, 0), &r, &h));
	/* all three equal, on the ray */
	r = mkray0(v3(0, 0, 5), v3(0, 0, -1));
	CHECK(!triangle_intersect(v3(0, 0, 0), v3(0, 0, 0), v3(0, 0, 0), &r, &h));
	/* a miss leaves no NaN behind in what we passed */
	CHECK(!isnan(h.t) && !isnan(h.alpha) && !isnan(h.beta));
}

static void triangle_nan_ray(void)
{
	struct tri_hit h = {-1, -1, -1};
	struct ray r = mkray0(v3(NAN, 0.25, 2), v3(0, 0, -1));
	CHECK(!triangle_intersect(T1, T2, T3, &r, &h));
	r = mkray0(v3(0.25, 0.25, 2), v3(NAN, 0, -1));
	CHECK(!triangle_intersect(T1, T2, T3, &r, &h));
	r = mkray0(v3(0.25, 0.25, 2), v3(0, 0, NAN));
	CHECK(!triangle_intersect(T1, T2, T3, &r, &h));
	r = mkray(v3(0.25, 0.25, 2), v3(0, 0, -1), NAN, NAN);
	CHECK(!triangle_intersect(T1, T2, T3, &r, &h));
	/* a vertex NaN */
	r = mkray0(v3(0.25, 0.25, 2), v3(0, 0, -1));
	CHECK(!triangle_intersect(v3(NAN, 0, 0), T2, T3, &r, &h));
}

/* Property: a ray aimed at (1-a-b) V1 + a V2 + b V3 from a random point
 * recovers t, a and b, for random triangles of every orientation. */
static void triangle_random_roundtrip(void)
{
	struct test_rng rng = {12345};
	int bad = 0;
	for (int n = 0; n < 20000; n++) {
		struct vec3 p[3];
		for (int k = 0; k < 3; k++)
			p[k] = v3(test_rand(&rng) * 4 - 2, test_rand(&rng) * 4 - 2,
				  test_rand(&rng) * 4 - 2);
		struct vec3 nn = v3_cross(v3_sub(p[1], p[0]), v3_sub(p[2], p[0]));
		if (v3_len(nn) < 0.1) /* skip slivers: ill-conditioned by nature */
			continue;
		double a = test_rand(&rng), b = test_rand(&rng);
		if (a + b > 1) { /* fold the unit square onto the triangle */
			a = 1 - a;
			b = 1 - b;
		}
		/* keep off the edges so rounding cannot flip inside/outside */
		if (a < 0.01 || b < 0.01 || a + b > 0.99)
			continue;
		struct vec3 x = v3_add(v3_add(v3_scale(p[0], 1 - a - b), v3_scale(p[1], a)),
				       v3_scale(p[2], b));
		struct vec3 o = v3(test_rand(&rng) * 20 - 10, test_rand(&rng) * 20 - 10,
				   test_rand(&rng) * 20 - 10);
		struct vec3 d = v3_sub(x, o);
		double len = v3_len(d);
		/* need a ray not too oblique to the plane */
		if (fabs(v3_dot(v3_norm(nn), d)) < 0.05 * len)
			continue;
		struct ray r = mkray0(o, v3_scale(d, 1.0 / len));
		struct tri_hit h;
		if (!triangle_intersect(p[0], p[1], p[2], &r, &h) ||
		    fabs(h.t - len) > 1e-9 || fabs(h.alpha - a) > 1e-9 ||
		    fabs(h.beta - b) > 1e-9)
			bad++;
	}
	CHECK(bad == 0);
}

/* ---- board ------------------------------------------------------------- */

/* c = 0, u = (2,0,0), w = (0,0,1): n = norm(w x u) = norm(0,2,0) = +y. */
static const struct board_geom B0 = {{0, 0, 0}, {2, 0, 0}, {0, 0, 1}, {0, 1, 0}};

static void board_hit_centre_and_inside(void)
{
	double t = -1, a = -9, b = -9;
	/* from (1,3,0.5) down: t = 3, a = 1/2, b = 0.5/1 */
	struct ray r = mkray0(v3(1, 3, 0.5), v3(0, -1, 0));
	CHECK(board_intersect(&B0, &r, &t, &a, &b));
	CHECK_NEAR(t, 3.0, TOL);
	CHECK_NEAR(a, 0.5, TOL);
	CHECK_NEAR(b, 0.5, TOL);
	/* from below works too (either side of the plane) */
	r = mkray0(v3(-1, -2, -0.25), v3(0, 1, 0));
	CHECK(board_intersect(&B0, &r, &t, &a, &b));
	CHECK_NEAR(t, 2.0, TOL);
	CHECK_NEAR(a, -0.5, TOL);
	CHECK_NEAR(b, -0.25, TOL);
	/* a and b may be NULL */
	CHECK(board_intersect(&B0, &r, &t, NULL, NULL));
	CHECK_NEAR(t, 2.0, TOL);
}

static void board_edges_and_outside(void)
{
	double t, a, b;
	/* the corner c + u - w is exactly (2, 0, -1): |a| = |b| = 1 counts */
	struct ray r = mkray0(v3(2, 3, -1), v3(0, -1, 0));
	CHECK(board_intersect(&B0, &r, &t, &a, &b));
	CHECK(a == 1.0 && b == -1.0);
	r = mkray0(v3(2.5, 3, 0), v3(0, -1, 0)); /* a = 1.25 */
	CHECK(!board_intersect(&B0, &r, &t, &a, &b));
	r = mkray0(v3(0, 3, 1.5), v3(0, -1, 0)); /* b = 1.5 */
	CHECK(!board_intersect(&B0, &r, &t, &a, &b));
	r = mkray0(v3(-2 - 0x1p-20, 3, 0), v3(0, -1, 0)); /* just past a = -1 */
	CHECK(!board_intersect(&B0, &r, &t, &a, &b));
}

static void board_parallel_behind_interval(void)
{
	double t;
	struct ray r = mkray0(v3(0, 3, 0), v3(0, 1, 0)); /* plane at t = -3 */
	CHECK(!board_intersect(&B0, &r, &t, NULL, NULL));
	r = mkray0(v3(-5, 1, 0), v3(1, 0, 0)); /* parallel above */
	CHECK(!board_intersect(&B0, &r, &t, NULL, NULL));
	r = mkray0(v3(-5, 0, 0), v3(1, 0, 0)); /* parallel, in the plane */
	CHECK(!board_intersect(&B0, &r, &t, NULL, NULL));
	r = mkray(v3(0, 3, 0), v3(0, -1, 0), 0.0, 3.0); /* t = 3 = tmax */
	CHECK(!board_intersect(&B0, &r, &t, NULL, NULL));
	r.tmax = 3.5;
	CHECK(board_intersect(&B0, &r, &t, NULL, NULL));
	r = mkray0(v3(NAN, 3, 0), v3(0, -1, 0));
	CHECK(!board_intersect(&B0, &r, &t, NULL, NULL));
}

/* A tilted board: c = (1,2,3), u = (1,1,0), w = (0,0,2) (u.w = 0),
 * n = norm(w x u) = norm(-2,2,0) = (-1,1,0)/sqrt2. Target a = 0.5, b = -0.25:
 * X = c + (0.5,0.5,0) + (0,0,-0.5) = (1.5, 2.5, 2.5); shoot from X + 4n
 * along -n (t = 4), and obliquely from X + (1,2,3) along -(1,2,3)/|.|. */
static void board_tilted(void)
{
	double s = 1.0 / sqrt(2.0);
	struct board_geom bg = {{1, 2, 3}, {1, 1, 0}, {0, 0, 2}, {-s, s, 0}};
	struct vec3 x = v3(1.5, 2.5, 2.5);
	double t = -1, a = -9, b = -9;
	struct ray r = mkray0(v3_madd(x, bg.n, 4.0), v3_neg(bg.n));
	CHECK(board_intersect(&bg, &r, &t, &a, &b));
	CHECK_NEAR(t, 4.0, TOL);
	CHECK_NEAR(a, 0.5, TOL);
	CHECK_NEAR(b, -0.25, TOL);
	struct vec3 d = v3(1, 2, 3);
	r = mkray0(v3_add(x, d), v3_scale(d, -1.0 / sqrt(14.0)));
	CHECK(board_intersect(&bg, &r, &t, &a, &b));
	CHECK_NEAR(t, sqrt(14.0), TOL);
	CHECK_NEAR(a, 0.5, TOL);
	CHECK_NEAR(b, -0.25, TOL);
}

/* ---- bounding spheres -------------------------------------------------- */

/* Mean of (0,0,0), (2,0,0), (0,4,0), (2,4,6) = (1, 2, 1.5); squared
 * distances 1+4+2.25 = 7.25 (first three) and 1+4+20.25 = 25.25 (last). */
static void bsphere_mean_and_radius(void)
{
	struct vec3 p[] = {{0, 0, 0}, {2, 0, 0}, {0, 4, 0}, {2, 4, 6}};
	struct bsphere b = bsphere_of_points(p, 4);
	CHECK_NEAR(b.center.x, 1.0, TOL);
	CHECK_NEAR(b.center.y, 2.0, TOL);
	CHECK_NEAR(b.center.z, 1.5, TOL);
	double r = sqrt(25.25);
	CHECK(b.radius >= r);
	CHECK(b.radius <= r * (1 + 2e-9)); /* widened by ~1e-9 relative at most */
}

static void bsphere_single_and_symmetric(void)
{
	struct vec3 one = {3, -4, 5};
	struct bsphere b = bsphere_of_points(&one, 1);
	CHECK(b.center.x == 3 && b.center.y == -4 && b.center.z == 5);
	CHECK(b.radius >= 0 && b.radius <= 1e-8); /* a point: radius ~0 */
	/* the octahedron +-e_i: mean 0, radius 1 */
	struct vec3 oct[] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0},
			     {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
	b = bsphere_of_points(oct, 6);
	CHECK_NEAR(v3_len(b.center), 0.0, TOL);
	CHECK(b.radius >= 1.0 && b.radius <= 1.0 + 2e-9);
}

/* Property: every input point lies inside the sphere as computed in
 * floating point, also far from the origin where the mean rounds. */
static void bsphere_contains_points(void)
{
	struct test_rng rng = {777};
	int bad = 0;
	double offs[] = {0.0, 1e3, 1e6};
	for (int trial = 0; trial < 300; trial++) {
		struct vec3 p[37];
		size_t n = 1 + (size_t)(test_rand(&rng) * 36);
		double off = offs[trial % 3];
		for (size_t k = 0; k < n; k++)
			p[k] = v3(off + test_rand(&rng) * 2 - 1, -off + test_rand(&rng),
				  off * 0.5 + test_rand(&rng) * 3);
		struct bsphere b = bsphere_of_points(p, n);
		double maxd = 0;
		for (size_t k = 0; k < n; k++) {
			struct vec3 d = v3_sub(p[k], b.center);
			if (v3_dot(d, d) > b.radius * b.radius)
				bad++;
			maxd = fmax(maxd, v3_len(d));
		}
		/* and it is not wildly too big: slack ~1e-9 of the coordinates */
		if (b.radius > maxd + 1e-8 * (1 + off))
			bad++;
	}
	CHECK(bad == 0);
}

static void bsphere_hit_segments(void)
{
	struct bsphere b = {{0, 0, 0}, 1.0};
	struct vec3 o = v3(0, 0, 5), d = v3(0, 0, -1);
	struct ray r = mkray0(o, d);
	CHECK(bsphere_hit(&b, &r));
	r = mkray(o, d, 0.0, 3.5); /* ends at z = 1.5: short of the ball */
	CHECK(!bsphere_hit(&b, &r));
	r = mkray(o, d, 0.0, 4.5); /* ends at z = 0.5: inside */
	CHECK(bsphere_hit(&b, &r));
	r = mkray(o, d, 7.0, INFINITY); /* starts at z = -2: past it */
	CHECK(!bsphere_hit(&b, &r));
	r = mkray(o, d, 5.5, INFINITY); /* starts inside, z = -0.5 */
	CHECK(bsphere_hit(&b, &r));
	r = mkray0(o, v3(0, 0, 1)); /* aimed away */
	CHECK(!bsphere_hit(&b, &r));
	r = mkray0(v3(1.5, 0, 5), d); /* passes 1.5 from the centre */
	CHECK(!bsphere_hit(&b, &r));
	r = mkray0(v3(0.999, 0, 5), d); /* passes 0.999 from it */
	CHECK(bsphere_hit(&b, &r));
	r = mkray0(v3(0.2, 0.3, 0.1), v3(1, 0, 0)); /* origin inside */
	CHECK(bsphere_hit(&b, &r));
	/* |s| = 2: tmax 1.9 reaches z = 1.2 (miss), 2.1 reaches z = 0.8 (hit) */
	r = mkray(o, v3(0, 0, -2), 0.0, 1.9);
	CHECK(!bsphere_hit(&b, &r));
	r.tmax = 2.1;
	CHECK(bsphere_hit(&b, &r));
}

/* Property: whatever sphere_intersect hits, the bounding test must pass
 * (conservative), with the ball itself as its bound. */
static void bsphere_conservative(void)
{
	struct test_rng rng = {4242};
	int bad = 0, hits = 0;
	for (int n = 0; n < 20000; n++) {
		struct vec3 c = v3(test_rand(&rng) * 4 - 2, test_rand(&rng) * 4 - 2,
				   test_rand(&rng) * 4 - 2);
		double rad = 0.1 + test_rand(&rng);
		struct vec3 o = v3(test_rand(&rng) * 10 - 5, test_rand(&rng) * 10 - 5,
				   test_rand(&rng) * 10 - 5);
		struct vec3 d = v3_norm(v3(test_rand(&rng) - 0.5, test_rand(&rng) - 0.5,
					   test_rand(&rng) - 0.5));
		struct ray r = mkray(o, d, test_rand(&rng) * 2, 2 + test_rand(&rng) * 8);
		struct bsphere b = {c, rad};
		double t;
		if (sphere_intersect(c, rad, &r, &t)) {
			hits++;
			if (!bsphere_hit(&b, &r))
				bad++;
		}
	}
	CHECK(hits > 100);
	CHECK(bad == 0);
}

/* max_num and min_num (math/vec.h) stand in for fmax and fmin in the hot
 * paths: the same value, to the bit, on every pair of special values
 * (zeros of both signs differ only where C leaves fmax's choice open). */
static void max_num_and_min_num_are_fmax_and_fmin(void)
{
	const double v[] = {0.0, -0.0, 1.0, -1.0, 0x1p-1074, -0x1p-1074, DBL_MAX, -DBL_MAX,
			    INFINITY, -INFINITY, NAN, -NAN, 3.5, 2.25};
	int n = (int)(sizeof v / sizeof *v), bad = 0;
	for (int i = 0; i < n; i++)
		for (int j = 0; j < n; j++) {
			double a = v[i], b = v[j];
			if (a == 0.0 && b == 0.0)
				continue;
			double mx = max_num(a, b), fx = fmax(a, b);
			double mn = min_num(a, b), fn = fmin(a, b);
			bad += !(memcmp(&mx, &fx, sizeof mx) == 0 || (mx != mx && fx != fx));
			bad += !(memcmp(&mn, &fn, sizeof mn) == 0 || (mn != mn && fn != fn));
		}
	CHECK(bad == 0);
	CHECK(max_num(NAN, 2.0) == 2.0 && max_num(2.0, NAN) == 2.0 && min_num(NAN, 3.0) == 3.0);
	CHECK(v3_maxabs(v3(-7.0, NAN, 2.0)) == 7.0);
}

const struct test_case tests_geometry[] = {
	{"max_num_and_min_num_are_fmax_and_fmin", max_num_and_min_num_are_fmax_and_fmin},
	{"sphere_from_outside", sphere_from_outside},
	{"sphere_general_position", sphere_general_position},
	{"sphere_from_inside", sphere_from_inside},
	{"sphere_tangent", sphere_tangent},
	{"sphere_miss", sphere_miss},
	{"sphere_behind", sphere_behind},
	{"sphere_nonunit_dir", sphere_nonunit_dir},
	{"sphere_interval", sphere_interval},
	{"sphere_nan_ray", sphere_nan_ray},
	{"sphere_far_origin", sphere_far_origin},
	{"triangle_inside", triangle_inside},
	{"triangle_general", triangle_general},
	{"triangle_edges", triangle_edges},
	{"triangle_outside", triangle_outside},
	{"triangle_parallel", triangle_parallel},
	{"triangle_behind", triangle_behind},
	{"triangle_k1_zero", triangle_k1_zero},
	{"triangle_degenerate", triangle_degenerate},
	{"triangle_nan_ray", triangle_nan_ray},
	{"triangle_random_roundtrip", triangle_random_roundtrip},
	{"board_hit_centre_and_inside", board_hit_centre_and_inside},
	{"board_edges_and_outside", board_edges_and_outside},
	{"board_parallel_behind_interval", board_parallel_behind_interval},
	{"board_tilted", board_tilted},
	{"bsphere_mean_and_radius", bsphere_mean_and_radius},
	{"bsphere_single_and_symmetric", bsphere_single_and_symmetric},
	{"bsphere_contains_points", bsphere_contains_points},
	{"bsphere_hit_segments", bsphere_hit_segments},
	{"bsphere_conservative", bsphere_conservative},
	{NULL, NULL},
};
