/* Area lights (docs/lights.md): the sampling kernel's irradiance against
 * closed forms (a sphere's cap, Lambert's polygon formula for a
 * rectangle), its convergence where the light crosses the horizon, a
 * penumbra's umbra and lit regions against their geometry, byte-identical
 * images for any thread count and tile order, a tiny sphere against a
 * point light, adaptive subsampling at a penumbra, and the validation.
 *
 * The kernel's estimate at p with normal n is sum_i weight_i max(0,
 * dir_i . n): the irradiance E that Phong's diffuse term multiplies
 * (phong_light takes l . n itself). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "math/vec.h"
#include "render/adaptive.h"
#include "sewerrt/sewerrt.h"
#include "shade/light.h"
#include "test.h"

static double estimate(const struct srt_light *L, size_t k, struct vec3 p, struct vec3 n)
{
	struct light_sampler ls;
	if (!light_sampler_init(&ls, L, k, p))
		return 0.0;
	double e = 0.0;
	for (int i = 0; i < ls.n; i++) {
		struct light_sample s;
		if (light_sample(&ls, i, &s))
			e += s.weight * fmax(0.0, v3_dot(s.dir, n));
	}
	return e;
}

static struct srt_light sphere_light(struct vec3 c, double r, double intensity, int samples)
{
	return (struct srt_light){.position = {c.x, c.y, c.z}, .color = {1, 1, 1},
				  .intensity = intensity,
				  .falloff = SRT_FALLOFF_INVERSE_SQUARE,
				  .shape = SRT_LIGHT_SPHERE, .radius = r, .samples = samples};
}

static struct srt_light rect_light(struct vec3 c, struct vec3 u, struct vec3 v, double intensity,
				   int samples)
{
	return (struct srt_light){.position = {c.x, c.y, c.z}, .color = {1, 1, 1},
				  .intensity = intensity,
				  .falloff = SRT_FALLOFF_INVERSE_SQUARE, .shape = SRT_LIGHT_RECT,
				  .edge_u = {u.x, u.y, u.z}, .edge_v = {v.x, v.y, v.z},
				  .samples = samples};
}

/* ---- the sphere ------------------------------------------------------ */

/* A sphere of radiance L seen from p: with q = 1 - cos theta (theta from
 * the centre's direction w) and phi about w, d omega = dq dphi, and the
 * receiver's cosine is A(q) + B(q) cos(phi - phi0), A = (1 - q)(w . n),
 * B = sqrt(q (2 - q)) |n - (w . n) w|. Over phi, the positive part of
 * A + B cos integrates to 2 pi A (A >= B), 0 (A <= -B), else
 * 2 (A psi + B sin psi), psi = acos(-A / B). Over q in [0, 1 - cos alpha]:
 * composite Simpson, 2 x 10^5 intervals (the integrand is C^1; the error
 * is far below 1e-9 of E). */
static double sphere_irradiance(struct vec3 p, struct vec3 n, struct vec3 c, double r,
				double radiance)
{
	struct vec3 to = v3_sub(c, p);
	double d = v3_len(to);
	struct vec3 w = v3_scale(to, 1.0 / d);
	double wn = v3_dot(w, n);
	double bt = v3_len(v3_sub(n, v3_scale(w, wn)));
	double s = r / d, qmax = s * s / (1.0 + sqrt(1.0 - s * s));
	const int N = 200000;
	double h = qmax / N, sum = 0.0;
	for (int k = 0; k <= N; k++) {
		double q = k * h;
		double A = (1.0 - q) * wn, B = sqrt(fmax(0.0, q * (2.0 - q))) * bt, g;
		if (A >= B)
			g = 2.0 * PI * A;
		else if (A <= -B)
			g = 0.0;
		else {
			double psi = acos(-A / B);
			g = 2.0 * (A * psi + B * sin(psi));
		}
		sum += g * (k == 0 || k == N ? 1.0 : k % 2 ? 4.0 : 2.0);
	}
	return radiance * sum * h / 3.0;
}

static struct vec3 tilt(double deg)
{
	/* the receiver's normal tilted from +y towards +x */
	double a = deg * PI / 180.0;
	return v3(sin(a), cos(a), 0.0);
}

/* Every sample lies on the sphere's near side, inside its cone. */
static void sphere_samples_lie_on_the_light(void)
{
	struct vec3 c = v3(0.3, 4.0, -0.7);
	struct srt_light L = sphere_light(c, 0.8, 1.0, 64);
	struct vec3 p = v3(0.1, 0.2, 0.3);
	struct light_sampler ls;
	CHECK(light_sampler_init(&ls, &L, 2, p));
	CHECK(ls.n == 64 && ls.n_a == 8 && ls.n_b == 8);
	double d = v3_len(v3_sub(c, p)), worst = 0.0;
	for (int i = 0; i < ls.n; i++) {
		struct light_sample s;
		if (!CHECK(light_sample(&ls, i, &s)))
			continue;
		struct vec3 q = v3_madd(p, s.dir, s.dist);
		worst = fmax(worst, fabs(v3_len(v3_sub(q, c)) - 0.8));
		CHECK_NEAR(v3_len(s.dir), 1.0, 1e-15);
		/* the near side: not farther than the tangent points */
		CHECK(s.dist <= sqrt(d * d - 0.64) * (1 + 1e-12));
	}
	CHECK(worst < 1e-14);
}

/* Cap wholly above the horizon: E = pi L sin^2(alpha) cos(theta) =
 * I cos(theta) / d^2. The receiver's cosine is linear in (1 - cos theta)
 * and in cos phi, sin phi over the cap, and the strata's jitters are tied
 * so that such a function's estimate is exact (src/shade/light.c,
 * stratum_point) for an even number of rows: the tolerance is rounding,
 * 1e-13 relative. Falloff NONE: each sample is I / n with no distance,
 * the estimate I cos(theta) (1 + cos alpha) / 2 (the mean cosine), exact
 * as well. */
static void sphere_cap_above_horizon_is_exact(void)
{
	const struct { double x, y, z, r, tilt_deg; int n; } cases[] = {
		{0, 5, 0, 0.5, 0, 64},    {0, 5, 0, 0.5, 30, 64}, {1, 3, -2, 1.2, -20, 16},
		{0, 2, 0, 1.9, 5, 4},     {0.5, 8, 0.25, 0.01, 60, 256}, {3, 1e4, 0, 20, 45, 8},
	};
	double worst = 0.0;
	for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
		struct vec3 c = v3(cases[k].x, cases[k].y, cases[k].z);
		struct vec3 p = v3(0.01 * k, 0, 0.02);
		struct vec3 n = tilt(cases[k].tilt_deg);
		struct vec3 to = v3_sub(c, p);
		double d = v3_len(to), alpha = asin(cases[k].r / d);
		double theta = v3_angle(to, n);
		CHECK(theta + alpha < PI / 2); /* the case is what it claims */
		struct srt_light L = sphere_light(c, cases[k].r, 7.0, cases[k].n);
		double want = 7.0 * cos(theta) / (d * d);
		double got = estimate(&L, k, p, n);
		CHECK_NEAR(got / want, 1.0, 1e-13);
		worst = fmax(worst, fabs(got / want - 1.0));
		/* the numerical integral agrees with the closed form */
		CHECK_NEAR(sphere_irradiance(p, n, c, cases[k].r, 7.0 / (PI * cases[k].r *
									    cases[k].r)) / want,
			   1.0, 1e-9);
		L.falloff = SRT_FALLOFF_NONE;
		CHECK_NEAR(estimate(&L, k, p, n) / (7.0 * cos(theta) * (1 + cos(alpha)) / 2), 1.0,
			   1e-13);
	}
	printf("     sphere, cap above the horizon: largest relative error %.2g\n", worst);
}

/* Part of the cap below the horizon: the estimate is no longer exact but
 * unbiased and stratified; over 32 shading points (the jitter differs
 * with the point's bits) the RMS relative error against the numerical
 * integral falls with n: stratified sampling of an integrand with a
 * discontinuity along a curve (the horizon) has an error of order
 * n^-3/4, so 16 -> 256 divides it by about 8; we ask for 4. */
static void sphere_below_horizon_converges(void)
{
	struct vec3 c0 = v3(2.0, 0.5, 0.5);
	double r = 0.9;
	struct vec3 n = v3(0, 1, 0);
	double rms[3] = {0}, bias[3] = {0};
	const int counts[3] = {16, 64, 256};
	const int M = 32;
	for (int m = 0; m < M; m++) {
		struct vec3 p = v3(0.37 * m, 0.0, -0.11 * m);
		struct vec3 c = v3_add(c0, p);
		double want = sphere_irradiance(p, n, c, r, 3.0 / (PI * r * r));
		/* the cap crosses the horizon: neither 0 nor the full value */
		double full = 3.0 * v3_dot(v3_norm(v3_sub(c, p)), n) / v3_dot(v3_sub(c, p), v3_sub(c, p));
		CHECK(want > 1.01 * full);
		for (int j = 0; j < 3; j++) {
			struct srt_light L = sphere_light(c, r, 3.0, counts[j]);
			double e = estimate(&L, 0, p, n) / want - 1.0;
			rms[j] += e * e / M;
			bias[j] += e / M;
		}
	}
	for (int j = 0; j < 3; j++)
		rms[j] = sqrt(rms[j]);
	CHECK(rms[2] < rms[0] / 4);
	CHECK(rms[1] < rms[0]);
	CHECK(rms[2] < 2e-3);
	/* unbiased: the mean error is within a few RMS / sqrt(M) */
	for (int j = 0; j < 3; j++)
		CHECK(fabs(bias[j]) < 4 * rms[j] / sqrt(M) + 1e-12);
	printf("     sphere across the horizon: RMS relative error %.2g (16), %.2g (64), "
	       "%.2g (256 samples)\n", rms[0], rms[1], rms[2]);
}

/* From inside the light every direction meets it: E = pi L = I / r^2
 * whatever the normal (docs/lights.md). The receiver's horizon cuts the
 * sphere of directions, and a sphere's rows share one cos theta each, so
 * the error falls as n^-3/4 only (measured 13%, 1.7% and 0.6% at 16,
 * 1024 and 4096 samples): 1% at 4096. */
static void sphere_from_inside_gives_pi_l(void)
{
	struct vec3 c = v3(0, 0, 0);
	struct srt_light L = sphere_light(c, 2.0, 4.0, 4096);
	const struct vec3 pts[] = {v3(0, 0, 0), v3(0.5, -1.0, 0.3), v3(1.9, 0, 0)};
	for (size_t k = 0; k < 3; k++) {
		double e = estimate(&L, 0, pts[k], v3_norm(v3(0.3, 1, -0.2)));
		CHECK_NEAR(e / (4.0 / 4.0), 1.0, 1e-2);
	}
}

/* ---- the rectangle --------------------------------------------------- */

/* Lambert's formula for a polygon of radiance L above the horizon of a
 * receiver at p with normal n: E = L/2 sum_i Theta_i (n . g_i), g_i the
 * unit normal of the plane through p, v_i, v_{i+1} and Theta_i the angle
 * the edge subtends at p (Cohen and Wallace, "Radiosity and Realistic
 * Image Synthesis", 1993, eq. 4.22). A polygon partly below the horizon
 * is first clipped to the half space (x - p) . n >= 0 (Sutherland and
 * Hodgman). */
static double polygon_irradiance(struct vec3 p, struct vec3 n, const struct vec3 *poly, int nv,
				 double radiance)
{
	struct vec3 clip[16];
	int nc = 0;
	for (int i = 0; i < nv; i++) {
		struct vec3 a = poly[i], b = poly[(i + 1) % nv];
		double da = v3_dot(v3_sub(a, p), n), db = v3_dot(v3_sub(b, p), n);
		if (da >= 0)
			clip[nc++] = a;
		if ((da >= 0) != (db >= 0))
			clip[nc++] = v3_add(a, v3_scale(v3_sub(b, a), da / (da - db)));
	}
	double sum = 0.0;
	for (int i = 0; i < nc; i++) {
		struct vec3 a = v3_sub(clip[i], p), b = v3_sub(clip[(i + 1) % nc], p);
		struct vec3 g = v3_cross(a, b);
		double len = v3_len(g);
		if (len > 0)
			sum += v3_angle(a, b) * v3_dot(n, g) / len;
	}
	return radiance * fabs(sum) / 2.0;
}

/* The classic form factor from a differential area on the normal through
 * a corner of an X x Y rectangle (in units of the distance), parallel to
 * it: F = 1/(2 pi) [X / sqrt(1 + X^2) atan(Y / sqrt(1 + X^2)) +
 * Y / sqrt(1 + Y^2) atan(X / sqrt(1 + Y^2))] (Howell's catalogue, B-3). */
static double corner_form_factor(double X, double Y)
{
	double a = sqrt(1 + X * X), b = sqrt(1 + Y * Y);
	return (X / a * atan(Y / a) + Y / b * atan(X / b)) / (2 * PI);
}

/* The strata's bounds for a receiver parallel to the light at height h
 * below its centre, integrand g = L h^2 / d^4 over the area A: each
 * sample lies in its own stratum s, so |estimate - E| <= (A / n) sum_s
 * osc_s (osc_s: max - min of g on s), whatever the jitter; the jitters
 * are independent, each sample's variance at most osc_s^2 / 4 (a value
 * confined to an interval of that width), so the RMS error is at most
 * sigma = (A / n) sqrt(sum_s osc_s^2) / 2. g falls with the distance
 * from the centre: its extremes on a stratum are at the stratum's
 * nearest point and its farthest corner. */
static double rect_strata_bounds(double half_u, double half_v, double h, int nu, int nv,
				 double radiance, double *sigma)
{
	double sum = 0.0, sum2 = 0.0;
	for (int i = 0; i < nu; i++)
		for (int j = 0; j < nv; j++) {
			double x0 = -half_u + 2 * half_u * i / nu, x1 = -half_u + 2 * half_u * (i + 1) / nu;
			double y0 = -half_v + 2 * half_v * j / nv, y1 = -half_v + 2 * half_v * (j + 1) / nv;
			double nx = x0 > 0 ? x0 : x1 < 0 ? x1 : 0, ny = y0 > 0 ? y0 : y1 < 0 ? y1 : 0;
			double fxm = fmax(fabs(x0), fabs(x1)), fym = fmax(fabs(y0), fabs(y1));
			double dmin = h * h + nx * nx + ny * ny, dmax = h * h + fxm * fxm + fym * fym;
			double osc = radiance * h * h * (1 / (dmin * dmin) - 1 / (dmax * dmax));
			sum += osc;
			sum2 += osc * osc;
		}
	double scale = 4 * half_u * half_v / (nu * nv);
	*sigma = scale * sqrt(sum2) / 2;
	return scale * sum;
}

/* A 1 x 1 square 2 above p, facing it: E = pi L 4 F(1/4, 1/4) (four
 * corner rectangles) = Lambert's polygon formula. Over 32 points (the
 * jitter changes with the point's bits) every estimate lies within the
 * strata's first-order bound and the RMS error within sigma. */
static void rect_on_axis_matches_closed_form(void)
{
	const double I = 5.0, h = 2.0;
	struct vec3 u = v3(1, 0, 0), v = v3(0, 0, 1); /* u x v = -y: emits down */
	double L = I / 1.0;
	double worst[3] = {0}, rms[3] = {0}, sig[3] = {0};
	const int counts[3] = {16, 64, 256};
	const int M = 32;
	double want = PI * L * 4 * corner_form_factor(0.25, 0.25);
	for (int m = 0; m < M; m++) {
		struct vec3 p = v3(0.13 * m, 0.0, 0.29 * m);
		struct vec3 c = v3_add(p, v3(0, h, 0));
		struct vec3 poly[4] = {v3_add(c, v3(-0.5, 0, -0.5)), v3_add(c, v3(0.5, 0, -0.5)),
				       v3_add(c, v3(0.5, 0, 0.5)), v3_add(c, v3(-0.5, 0, 0.5))};
		CHECK_NEAR(polygon_irradiance(p, v3(0, 1, 0), poly, 4, L) / want, 1.0, 1e-13);
		for (int j = 0; j < 3; j++) {
			struct srt_light Lt = rect_light(c, u, v, I, counts[j]);
			double got = estimate(&Lt, 1, p, v3(0, 1, 0));
			int nu = (int)sqrt(counts[j]);
			double first = rect_strata_bounds(0.5, 0.5, h, nu, nu, L, &sig[j]);
			CHECK(fabs(got - want) <= first);
			worst[j] = fmax(worst[j], fabs(got / want - 1));
			rms[j] += (got - want) * (got - want) / M;
		}
	}
	for (int j = 0; j < 3; j++) {
		rms[j] = sqrt(rms[j]);
		CHECK(rms[j] <= sig[j]);
	}
	CHECK(worst[2] < worst[0] / 8);
	printf("     rect on its axis: RMS relative error over 32 points %.2g (16), %.2g (64), "
	       "%.2g (256 samples), bound sigma %.2g, %.2g, %.2g; largest %.2g at 64\n",
	       rms[0] / want, rms[1] / want, rms[2] / want, sig[0] / want, sig[1] / want,
	       sig[2] / want, worst[1]);
}

/* A long rectangle, tilted receiver, partly below its horizon: against
 * the clipped polygon's closed form, converging with n; and nothing from
 * the back side. */
static void rect_below_horizon_converges(void)
{
	struct vec3 u = v3(3, 0, 0), v = v3(0, 0.4, 1); /* u x v = (0, -3, 1.2) */
	struct vec3 n = tilt(50);
	const int counts[3] = {16, 64, 256};
	double rms[3] = {0};
	const int M = 32;
	for (int m = 0; m < M; m++) {
		struct vec3 p = v3(0.21 * m, 0.0, 0.17 * m);
		struct vec3 c = v3_add(p, v3(-0.5, 1.5, 0.3));
		struct vec3 q0 = v3_sub(c, v3_scale(v3_add(u, v), 0.5));
		struct vec3 poly[4] = {q0, v3_add(q0, u), v3_add(v3_add(q0, u), v), v3_add(q0, v)};
		double area = v3_len(v3_cross(u, v));
		double want = polygon_irradiance(p, n, poly, 4, 2.0 / area);
		/* the horizon cuts it: the unclipped formula differs */
		double d0 = v3_dot(v3_sub(poly[0], p), n);
		CHECK(d0 < 0 && v3_dot(v3_sub(poly[2], p), n) > 0);
		for (int j = 0; j < 3; j++) {
			struct srt_light L = rect_light(c, u, v, 2.0, counts[j]);
			double e = estimate(&L, 3, p, n) / want - 1.0;
			rms[j] += e * e / M;
			/* the back side gives nothing */
			struct srt_light B = rect_light(c, v, u, 2.0, counts[j]);
			CHECK(estimate(&B, 3, p, n) == 0.0);
		}
	}
	for (int j = 0; j < 3; j++)
		rms[j] = sqrt(rms[j]);
	CHECK(rms[2] < rms[0] / 4);
	CHECK(rms[2] < 5e-3);
	printf("     rect across the horizon: RMS relative error %.2g (16), %.2g (64), "
	       "%.2g (256 samples)\n", rms[0], rms[1], rms[2]);
}

/* The same point, light and sample give the same jitter; another point
 * (one ulp away) or another light index gives another. */
static void jitter_is_a_function_of_point_light_and_sample(void)
{
	struct srt_light L = sphere_light(v3(0, 3, 0), 1, 1, 16);
	struct vec3 p = v3(0.25, 0, 0.5), p2 = v3(nextafter(0.25, 1), 0, 0.5);
	struct light_sampler a, b, c, d;
	light_sampler_init(&a, &L, 0, p);
	light_sampler_init(&b, &L, 0, p);
	light_sampler_init(&c, &L, 0, p2);
	light_sampler_init(&d, &L, 1, p);
	int same_c = 0, same_d = 0;
	for (int i = 0; i < 16; i++) {
		struct light_sample sa, sb, sc, sd;
		light_sample(&a, i, &sa);
		light_sample(&b, i, &sb);
		light_sample(&c, i, &sc);
		light_sample(&d, i, &sd);
		CHECK(memcmp(&sa, &sb, sizeof sa) == 0);
		same_c += v3_angle(sa.dir, sc.dir) < 1e-9;
		same_d += v3_angle(sa.dir, sd.dir) < 1e-9;
	}
	CHECK(same_c == 0 && same_d == 0);
}

/* ---- through the renderer ------------------------------------------- */

static struct srt_render_settings settings(int w, int h)
{
	struct srt_render_settings st = {.width = w, .height = h, .max_depth = 2,
					 .background = {0, 0, 0}, .ambient = {0, 0, 0},
					 .bounding_spheres = true, .threads = 1,
					 .min_weight = 1.0 / 512};
	return st;
}

static int white_material(struct srt_scene *s)
{
	struct srt_material m = srt_material_default();
	m.color = (struct srt_color){1, 1, 1};
	m.ambient = 0;
	m.diffuse = 1;
	return srt_scene_add_material(s, &m, NULL);
}

/* A board 16 x 16 at y = 0, a sphere light of radius R at (-6, 10, 0), an
 * occluding sphere of radius rho at (-3, 5, 0): seen from above the
 * shadow falls around x = 0, clear of the occluder's own image. */
#define PEN_R 1.0
#define PEN_RHO 1.2
static const struct vec3 pen_light = {-6, 10, 0}, pen_occ = {-3, 5, 0};

static struct srt_scene *penumbra_scene(int samples)
{
	struct srt_scene *s = srt_scene_create(NULL);
	int mi = white_material(s);
	struct srt_pivot pv = srt_pivot_identity();
	srt_scene_add_board(s, 16, 16, mi, &pv, NULL);
	srt_scene_add_sphere(s, (struct srt_vec3){pen_occ.x, pen_occ.y, pen_occ.z}, PEN_RHO, mi,
			     NULL, NULL);
	struct srt_light L = sphere_light(pen_light, PEN_R, 100.0, samples);
	CHECK(srt_scene_add_light(s, &L, NULL) == 0);
	CHECK(srt_scene_commit(s, NULL));
	return s;
}

static const struct srt_camera_desc top_view = {
	.kind = SRT_CAMERA_PLAIN, .position = {0, 20, 0}, .look_at = {0, 0, 0},
	.up = {0, 0, -1}, .real_width = 12, .real_height = 12};

/* Each board pixel's hit (the position AOV) classified by the cones: the
 * light subtends alpha_L = asin(R / d_L) about its centre's direction, the
 * occluder alpha_O; with beta the angle between the two directions the
 * point is in the umbra when beta + alpha_L <= alpha_O, fully lit when
 * beta >= alpha_L + alpha_O, in the penumbra between. Well inside the
 * umbra (by 0.2 alpha_L) the light gives exactly 0; well outside, the
 * unoccluded I cos(theta) / d^2 (the estimate is exact there, the image
 * float: 1e-6); where the occluder's edge crosses the light's middle half
 * (|beta - alpha_O| < alpha_L / 2) strictly between. */
static void penumbra_matches_its_geometry(void)
{
	struct srt_scene *s = penumbra_scene(64);
	struct srt_render_settings st = settings(96, 96);
	st.aovs = SRT_AOV_POSITION | SRT_AOV_OBJECT_ID;
	struct srt_image *img = test_render(s, &top_view, &st, NULL, NULL);
	int umbra = 0, lit = 0, between = 0, board = 0;
	double worst_lit = 0;
	if (CHECK(img != NULL))
		for (int y = 0; y < 96; y++)
			for (int x = 0; x < 96; x++) {
				struct srt_ground_truth g = srt_image_ground_truth(img, x, y);
				if (g.object_id != 0)
					continue;
				board++;
				struct vec3 p = v3(g.position.x, g.position.y, g.position.z);
				struct vec3 tl = v3_sub(pen_light, p), to = v3_sub(pen_occ, p);
				double aL = asin(PEN_R / v3_len(tl)), aO = asin(PEN_RHO / v3_len(to));
				double beta = v3_angle(tl, to);
				double full = 100.0 * tl.y / pow(v3_len(tl), 3);
				double got = srt_image_pixel(img, x, y).r;
				if (beta + aL <= aO - 0.2 * aL) {
					umbra++;
					CHECK(got == 0.0);
				} else if (beta >= aL + aO + 0.2 * aL) {
					lit++;
					worst_lit = fmax(worst_lit, fabs(got / full - 1));
				} else if (fabs(beta - aO) < aL / 2) {
					between++;
					CHECK(got > 0.0 && got < full);
				}
			}
	CHECK(worst_lit < 1e-6);
	/* the regions are all there */
	CHECK(umbra > 50 && lit > 2000 && between > 50 && board > 5000);
	printf("     penumbra: %d umbra pixels 0, %d lit within %.2g of E, %d in between\n", umbra,
	       lit, worst_lit, between);
	srt_image_destroy(img);
	srt_scene_destroy(s);
}

struct reverse_tiles {
	int next;
};

static int reverse_tile(void *ctx)
{
	struct reverse_tiles *r = ctx;
	return r->next >= 0 ? r->next-- : -1;
}

static bool same_image(const struct srt_image *a, const struct srt_image *b, int w, int h)
{
	for (int y = 0; y < h; y++)
		for (int x = 0; x < w; x++) {
			struct srt_color p = srt_image_pixel(a, x, y), q = srt_image_pixel(b, x, y);
			if (memcmp(&p, &q, sizeof p) != 0)
				return false;
		}
	return true;
}

/* A sphere and a rectangle light, a mirror, an occluder: 1 and 2 threads
 * and the tiles in reverse order give the same bytes (with adaptive
 * subsampling too). */
static void images_do_not_depend_on_threads_or_tile_order(void)
{
	struct srt_scene *s = penumbra_scene(16);
	struct srt_material mirror = srt_material_default();
	mirror.reflection = 0.5;
	mirror.specular = 0.5;
	mirror.shininess = 20;
	int mm = srt_scene_add_material(s, &mirror, NULL);
	srt_scene_add_sphere(s, (struct srt_vec3){2, 1, 2}, 1.0, mm, NULL, NULL);
	struct srt_light R = rect_light(v3(3, 6, -2), v3(2, 0, 0), v3(0, 0.5, 1.5), 60, 9);
	CHECK(srt_scene_add_light(s, &R, NULL) == 1);
	CHECK(srt_scene_commit(s, NULL));
	const int w = 150, h = 130;
	for (int adaptive = 0; adaptive < 2; adaptive++) {
		struct srt_render_settings st = settings(w, h);
		st.adaptive = adaptive ? 0.02 : 0;
		struct srt_image *one = test_render(s, &top_view, &st, NULL, NULL);
		st.threads = 2;
		struct srt_image *two = test_render(s, &top_view, &st, NULL, NULL);
		struct reverse_tiles rt = {srt_render_tile_count(w, h) - 1};
		st.next_tile = reverse_tile;
		st.tile_ctx = &rt;
		struct srt_image *rev = test_render(s, &top_view, &st, NULL, NULL);
		if (CHECK(one && two && rev)) {
			CHECK(same_image(one, two, w, h));
			CHECK(same_image(one, rev, w, h));
		}
		srt_image_destroy(one);
		srt_image_destroy(two);
		srt_image_destroy(rev);
	}
	srt_scene_destroy(s);
}

/* A sphere light of radius 1e-4 is a point light to ~1e-6: its
 * irradiance is I cos(theta) / d^2 exactly (cap above the horizon), the
 * specular highlight moves by the sampled directions' spread (1e-5 rad).
 * The shadow's penumbra is about 1e-4 wide, a thousandth of a pixel's
 * footprint: of the ~100 pixels on the shadow's edge, one may have its
 * centre in it (measured: one, lit by 12 of the 16 samples) — such a
 * pixel may differ, darker than the point light's lit value or brighter
 * than its shadow, and at most 3 of them. */
static void tiny_sphere_is_a_point_light(void)
{
	struct srt_image *img[2] = {NULL, NULL};
	struct srt_render_stats stats[2];
	for (int k = 0; k < 2; k++) {
		struct srt_scene *s = srt_scene_create(NULL);
		struct srt_material m = srt_material_default();
		m.specular = 0.6;
		m.shininess = 8;
		m.ambient = 0;
		int mi = srt_scene_add_material(s, &m, NULL);
		struct srt_pivot pv = srt_pivot_identity();
		srt_scene_add_board(s, 16, 16, mi, &pv, NULL);
		srt_scene_add_sphere(s, (struct srt_vec3){0.5, 1.5, 0.2}, 1.0, mi, NULL, NULL);
		struct srt_light L = {.position = {-2, 7, 1}, .color = {1, 0.9, 0.8},
				      .intensity = 50, .falloff = SRT_FALLOFF_INVERSE_SQUARE};
		if (k) {
			L.shape = SRT_LIGHT_SPHERE;
			L.radius = 1e-4;
			L.samples = 16;
		}
		srt_scene_add_light(s, &L, NULL);
		srt_scene_commit(s, NULL);
		struct srt_camera_desc cam = {.kind = SRT_CAMERA_PINHOLE, .position = {3, 6, 9},
					      .look_at = {0, 0, 0}, .up = {0, 1, 0},
					      .real_width = 2, .fov_deg = 50};
		struct srt_render_settings st = settings(120, 90);
		img[k] = test_render(s, &cam, &st, &stats[k], NULL);
		srt_scene_destroy(s);
	}
	double worst = 0;
	int edge = 0;
	if (CHECK(img[0] && img[1])) {
		for (int y = 0; y < 90; y++)
			for (int x = 0; x < 120; x++) {
				struct srt_color a = srt_image_pixel(img[0], x, y),
						 b = srt_image_pixel(img[1], x, y);
				double e = fmax(fabs(a.r - b.r) / fmax(a.r, 1e-3),
						fabs(a.b - b.b) / fmax(a.b, 1e-3));
				if (e > 1e-6) {
					edge++;
					/* in a penumbra: between shadow and light */
					CHECK(b.r != a.r && b.r > 0 && (a.r == 0 || b.r < a.r));
				} else
					worst = fmax(worst, e);
			}
		CHECK(worst < 1e-6);
		CHECK(edge <= 3);
		/* 16 shadow rays where the point light took one, but for hits
		 * whose horizon passes through the tiny cone */
		CHECK_NEAR((double)stats[1].shadow_rays / stats[0].shadow_rays, 16.0, 1e-3);
	}
	printf("     tiny sphere against a point light: largest relative difference %.2g, "
	       "%d pixel(s) in the 1e-4 penumbra\n", worst, edge);
	srt_image_destroy(img[0]);
	srt_image_destroy(img[1]);
}

/* Adaptive subsampling: four corners of one object and the same lights,
 * colours within any threshold, but two of them in a penumbra: the block
 * splits, so no pixel gets a blend of a lit and a penumbra corner. */
struct halves {
	int split;
	bool mark; /* false: the penumbra's corners not marked partial */
};

static struct adaptive_sample halves_trace(void *ctx, int x, int y)
{
	(void)y;
	const struct halves *h = ctx;
	bool pen = x >= h->split;
	return (struct adaptive_sample){.color = {pen ? 0.5 : 1.0, 0, 0}, .object = 0,
					.lights = 1, .valid = true, .partial = pen && h->mark};
}

static bool halves_has_ray(void *ctx, int x, int y)
{
	(void)ctx;
	(void)x;
	(void)y;
	return true;
}

static void adaptive_splits_at_a_penumbra(void)
{
	float rgb[16 * 16 * 3];
	uint8_t mask[16 * 16];
	struct adaptive_tile *t = adaptive_tile_create();
	if (!CHECK(t != NULL))
		return;
	int blended[2] = {0, 0};
	for (int mark = 0; mark < 2; mark++) {
		struct halves hv = {.split = 5, .mark = mark};
		struct adaptive_source src = {.ctx = &hv, .trace = halves_trace,
					      .has_ray = halves_has_ray, .width = 16,
					      .height = 16, .threshold = 1e9};
		adaptive_render(t, &src, 0, 0, 16, rgb, mask);
		for (int k = 0; k < 16 * 16; k++)
			blended[mark] += rgb[3 * k] != 1.0f && rgb[3 * k] != 0.5f;
	}
	CHECK(blended[1] == 0);
	/* unmarked, the same corners blend: the mark is what splits them */
	CHECK(blended[0] > 0);
	adaptive_tile_destroy(t);
}

/* ---- validation ------------------------------------------------------ */

static void check_refused(const struct srt_light *L, const char *field)
{
	struct srt_scene *s = srt_scene_create(NULL);
	struct srt_error err = {0};
	CHECK(srt_scene_add_light(s, L, &err) == -1);
	if (!CHECK(strcmp(err.field, field) == 0))
		fprintf(stderr, "  want field %s, got %s (%s)\n", field, err.field, err.message);
	CHECK(srt_scene_light_count(s) == 0);
	srt_scene_destroy(s);
}

static void area_lights_are_validated(void)
{
	struct srt_light sp = sphere_light(v3(0, 1, 0), 0.5, 1, 0);
	struct srt_light rc = rect_light(v3(0, 1, 0), v3(1, 0, 0), v3(0, 0, 1), 1, 0);
	struct srt_light bad = sp;
	bad.shape = (enum srt_light_shape)3;
	check_refused(&bad, "shape");
	const double radii[] = {0, -1, NAN, INFINITY, 2e150};
	for (size_t k = 0; k < 5; k++) {
		bad = sp;
		bad.radius = radii[k];
		check_refused(&bad, "radius");
	}
	const int counts[] = {-1, 4097, -100000};
	for (size_t k = 0; k < 3; k++) {
		bad = sp;
		bad.samples = counts[k];
		check_refused(&bad, "samples");
		bad = rc;
		bad.samples = counts[k];
		check_refused(&bad, "samples");
	}
	bad = rc;
	bad.edge_u = (struct srt_vec3){0, 0, 0};
	check_refused(&bad, "edge_u");
	bad = rc;
	bad.edge_u.y = NAN;
	check_refused(&bad, "edge_u");
	bad = rc;
	bad.edge_v = (struct srt_vec3){0, 0, 2e150};
	check_refused(&bad, "edge_v");
	bad = rc;
	bad.edge_v = (struct srt_vec3){-2, 0, 0}; /* parallel to edge_u */
	check_refused(&bad, "edge_v");
	bad = rc;
	bad.edge_v = (struct srt_vec3){1, 0, 1e-12}; /* nearly: sin 1e-12 */
	check_refused(&bad, "edge_v");
	/* accepted: the limits, and a point light ignores the area fields */
	struct srt_scene *s = srt_scene_create(NULL);
	struct srt_light ok = sp;
	ok.samples = 4096;
	CHECK(srt_scene_add_light(s, &ok, NULL) == 0);
	ok = rc;
	ok.samples = 1;
	ok.edge_v = (struct srt_vec3){1, 0, 1e-6};
	CHECK(srt_scene_add_light(s, &ok, NULL) == 1);
	struct srt_light pt = {.position = {0, 1, 0}, .color = {1, 1, 1}, .intensity = 1,
			       .radius = NAN, .samples = -7, .edge_u = {NAN, 0, 0}};
	CHECK(srt_scene_add_light(s, &pt, NULL) == 2);
	CHECK(light_sample_count(&pt) == 1);
	CHECK(light_sample_count(&sp) == 16); /* samples 0 gives 16 */
	srt_scene_destroy(s);
}

/* A rectangle's size does not change what it gives a point at a height
 * in proportion (falloff none: the mean of cos_light cos_receiver): edges
 * of 1e100 or 1e-100 (accepted: perpendicular, within SRT_MAX_COORD)
 * give what edges of 1 give, where |u x v|^2 overflowing to infinity
 * made the normal zero and the light dark, and underflowing to 0 refused
 * the light as "parallel". */
static void rect_of_any_size_lights(void)
{
	const double scales[3] = {1.0, 1e100, 1e-100};
	double e[3];
	for (int j = 0; j < 3; j++) {
		double s = scales[j];
		struct srt_light L = rect_light(v3(0, 2 * s, 0), v3(s, 0, 0), v3(0, 0, s), 3.0, 16);
		L.falloff = SRT_FALLOFF_NONE;
		struct srt_scene *sc = srt_scene_create(NULL);
		struct srt_error err = {0};
		CHECK(srt_scene_add_light(sc, &L, &err) == 0);
		srt_scene_destroy(sc);
		e[j] = estimate(&L, 0, v3(0, 0, 0), v3(0, 1, 0));
	}
	/* over the square, h^2 / d^2 lies in [4 / 4.5, 1]: so does the mean */
	CHECK(e[0] >= 3.0 * 4 / 4.5 && e[0] <= 3.0);
	CHECK_NEAR(e[1] / e[0], 1.0, 0.02);
	CHECK_NEAR(e[2] / e[0], 1.0, 0.02);
}

/* samples 0 takes 16 shadow rays a hit; the work estimate counts them. */
static void default_samples_are_sixteen_shadow_rays(void)
{
	struct srt_scene *s = srt_scene_create(NULL);
	int mi = white_material(s);
	struct srt_pivot pv = srt_pivot_identity();
	srt_scene_add_board(s, 4, 4, mi, &pv, NULL);
	struct srt_light L = sphere_light(v3(0, 3, 0), 0.5, 1, 0);
	srt_scene_add_light(s, &L, NULL);
	srt_scene_add_light(s, &(struct srt_light){.position = {0, 2, 0}, .color = {1, 1, 1},
						   .intensity = 1}, NULL);
	CHECK(srt_scene_commit(s, NULL));
	struct srt_render_settings st = settings(1, 1);
	struct srt_camera_desc cam = {.kind = SRT_CAMERA_PLAIN, .position = {0, 5, 0},
				      .look_at = {0, 0, 0}, .up = {0, 0, -1},
				      .real_width = 1e-3};
	struct srt_render_stats stats;
	struct srt_image *img = test_render(s, &cam, &st, &stats, NULL);
	CHECK(img && stats.shadow_rays == 17);
	struct srt_work_estimate est;
	CHECK(srt_render_estimate(s, &st, &est, NULL));
	CHECK(est.ray_tests == est.primary_rays * est.rays_per_primary * 18);
	srt_image_destroy(img);
	srt_scene_destroy(s);
}

const struct test_case tests_area_light[] = {
	{"sphere_samples_lie_on_the_light", sphere_samples_lie_on_the_light},
	{"sphere_cap_above_horizon_is_exact", sphere_cap_above_horizon_is_exact},
	{"sphere_below_horizon_converges", sphere_below_horizon_converges},
	{"sphere_from_inside_gives_pi_l", sphere_from_inside_gives_pi_l},
	{"rect_on_axis_matches_closed_form", rect_on_axis_matches_closed_form},
	{"rect_below_horizon_converges", rect_below_horizon_converges},
	{"jitter_is_a_function_of_point_light_and_sample",
	 jitter_is_a_function_of_point_light_and_sample},
	{"penumbra_matches_its_geometry", penumbra_matches_its_geometry},
	{"images_do_not_depend_on_threads_or_tile_order",
	 images_do_not_depend_on_threads_or_tile_order},
	{"tiny_sphere_is_a_point_light", tiny_sphere_is_a_point_light},
	{"adaptive_splits_at_a_penumbra", adaptive_splits_at_a_penumbra},
	{"area_lights_are_validated", area_lights_are_validated},
	{"rect_of_any_size_lights", rect_of_any_size_lights},
	{"default_samples_are_sixteen_shadow_rays", default_samples_are_sixteen_shadow_rays},
	{NULL, NULL},
};
