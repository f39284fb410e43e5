/* Scaramuzza's polynomial omnidirectional camera model: D. Scaramuzza,
 * A. Martinelli, R. Siegwart, "A Toolbox for Easily Calibrating
 * Omnidirectional Cameras" (IROS 2006), the model of the OCamCalib
 * toolbox, for fisheye and central catadioptric cameras alike.
 *
 * OCamCalib's own terms. An image point (row, col) (its first coordinate
 * is the ROW; the C convention of calib_results.txt counts from 0 at the
 * centre of the first pixel) is taken to the sensor plane by the inverse
 * of the affine stretch about the centre (xc, yc):
 *     [row - xc; col - yc] = [c d; e 1] [x'; y'],   rho = |(x', y')|,
 * and lifted to the ray (x', y', f(rho)),
 *     f(rho) = a0 + a1 rho + a2 rho^2 + ... + aN rho^N    (pixels),
 * OCamCalib's "pol" (it fixes a1 = 0; sewerrt allows a1). Its world2cam
 * maps a ray (x, y, z) back with a second, fitted polynomial "invpol" in
 * the elevation t = atan(z / |(x, y)|): rho = invpol(t), which is only an
 * approximation of the inverse of f.
 *
 * The frames. OCamCalib's x' runs along the rows (down the image), y'
 * along the columns (right), and a0 < 0: the view axis is its -z. Its
 * frame (down, right, back) is right-handed, and in sewerrt's camera
 * frame (OpenCV: X right, Y down, Z forward)
 *     (x, y, z)_OCamCalib = (Y, X, -Z),
 * a rotation (determinant +1), not a mirror. Pixels: sewerrt's continuous
 * coordinates put the top-left corner at (0, 0) and a pixel centre at
 * +0.5, so
 *     px = col + 0.5,  py = row + 0.5,  cx = yc + 0.5,  cy = xc + 0.5
 * (MATLAB's ocam_model.xc, yc count from 1: cx = yc_matlab - 0.5).
 *
 * In sewerrt's terms. With the sensor vector (ux, uy) = (y', x') (pixels,
 * x right, y down), rho = |(ux, uy)|:
 *     px = cx + ux + e uy,   py = cy + d ux + c uy,
 *     unproject: (ux, uy) = ([c -e; -d 1] (px - cx, py - cy)) / (c - d e),
 *                direction (ux, uy, -f(rho)).
 * The ray at sensor radius rho is theta(rho) = atan2(rho, -f(rho)) off
 * the view axis, and
 *     theta'(rho) = h(rho) / (rho^2 + f^2),  h = rho f' - f
 *                 = -a0 + a2 rho^2 + 2 a3 rho^3 + ... + (N - 1) aN rho^N
 * (a1 cancels). The valid field is where theta grows: rho up to the first
 * root of h (found exactly, by the roots of its derivatives), and no
 * farther than the image reaches (the farthest corner's sensor radius:
 * OCamCalib's polynomial is fitted inside the image); `fov` may narrow it.
 *
 * Exact forward map (direction -> image point). OCamCalib's invpol is not
 * f's inverse, so project solves theta(rho) = theta of the direction
 * itself: Newton's method on q(rho) = theta(rho) - theta, computed as the
 * angle atan2(rho cos(theta) + f sin(theta), rho sin(theta) - f cos(theta))
 * between the two rays, q' = theta', inside a shrinking bracket on
 * [0, rho_max] where q is increasing; a step that leaves the bracket
 * bisects it instead. The inverse map is closed form. invpol (given, or
 * fitted by the set-up when not given) is only exported, with its
 * measured largest error, for OCamCalib's world2cam. */
#include <cJSON.h>
#include <float.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "camera/scaramuzza.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

const double scaramuzza_default_lens[5] = {-0.637, 0, 0.559, -0.122, 0.2};

double scaramuzza_poly(const double *a, int n, double x)
{
	double p = 0;
	for (int i = n - 1; i >= 0; i--)
		p = p * x + a[i];
	return p;
}

/* h(rho) = rho f'(rho) - f(rho) = sum (i - 1) a_i rho^i. */
static double h_of(const double *a, int n, double rho)
{
	double h = 0;
	for (int i = n - 1; i >= 0; i--)
		h = h * rho + (i - 1) * a[i];
	return h;
}

static double theta_of_rho(const double *a, int n, double rho)
{
	return atan2(rho, -scaramuzza_poly(a, n, rho));
}

/* The rho in [0, rho_hi] whose ray is theta = atan2(st, ct) off the axis,
 * theta(rho) increasing there; theta_hi = theta(rho_hi) seeds the first
 * step (theta(rho) is nearly linear for a fisheye). */
static double rho_solve(const double *a, int n, double rho_hi, double theta_hi, double st,
			double ct, double theta)
{
	double lo = 0, hi = rho_hi;
	double rho = theta_hi > 0 ? fmin(rho_hi, rho_hi * theta / theta_hi) : 0;
	for (int it = 0; it < 200; it++) {
		double f = scaramuzza_poly(a, n, rho);
		/* the signed angle from the wanted ray to this one, in (-pi, pi) */
		double q = atan2(rho * ct + f * st, rho * st - f * ct);
		if (q == 0)
			return rho;
		if (q > 0)
			hi = rho;
		else
			lo = rho;
		double dq = h_of(a, n, rho) / (rho * rho + f * f);
		double next = rho - q / dq;
		if (!(dq > 0) || !(next > lo && next < hi))
			next = 0.5 * (lo + hi);
		if (fabs(next - rho) <= 1e-15 * (1 + rho) || hi - lo <= 1e-15 * (1 + hi))
			return next;
		rho = next;
	}
	return rho;
}

/* ---- the maps -------------------------------------------------------------- */

/* The edge of the field, theta_max and rho_max, with an allowance for
 * rounding: the image point project gives at theta_max recomputes to a
 * rho a few ulps beyond rho_max, and its ray to a theta ~1e-14 rad beyond
 * theta_max; both must stay inside, so that the edge round-trips. */
#define EDGE_RHO 1e-12
#define EDGE_THETA 1e-11

static bool scaramuzza_project(const struct camera *cam, struct vec3 d, double *px,
			       double *py)
{
	const double *x = cam->extra;
	double r = hypot(d.x, d.y), len = hypot(r, d.z);
	if (!(len > 0) || !isfinite(len))
		return false;
	double theta = atan2(r, d.z);
	if (!(theta <= cam->theta_max + EDGE_THETA))
		return false;
	double ux = 0, uy = 0;
	if (r > 0) {
		double rho = rho_solve(x + SCARA_POL, (int)x[SCARA_NPOL], x[SCARA_RHO_MAX],
				       cam->theta_max, r / len, d.z / len, theta);
		ux = rho * (d.x / r);
		uy = rho * (d.y / r);
	}
	*px = cam->cx + ux + x[SCARA_E] * uy;
	*py = cam->cy + x[SCARA_D] * ux + x[SCARA_C] * uy;
	return isfinite(*px) && isfinite(*py);
}

static bool scaramuzza_unproject(const struct camera *cam, double px, double py,
				 struct vec3 *dir)
{
	const double *x = cam->extra;
	double dx = px - cam->cx, dy = py - cam->cy;
	double ux = (x[SCARA_C] * dx - x[SCARA_E] * dy) / x[SCARA_DET];
	double uy = (dy - x[SCARA_D] * dx) / x[SCARA_DET];
	double rho = hypot(ux, uy);
	if (!(rho <= x[SCARA_RHO_MAX] * (1 + EDGE_RHO)))
		return false;
	double z = -scaramuzza_poly(x + SCARA_POL, (int)x[SCARA_NPOL], rho);
	/* the same field as project */
	if (!(atan2(rho, z) <= cam->theta_max + EDGE_THETA))
		return false;
	*dir = v3(ux, uy, z);
	return true;
}

/* ---- set-up helpers -------------------------------------------------------- */

/* The real roots of c[0] + ... + c[n-1] x^(n-1) in (lo, hi], ascending:
 * between consecutive roots of the derivative (found the same way) the
 * polynomial is monotone, so each sign change there is bisected. Exact
 * zeros at those points count, so a root where it only touches zero is
 * found too. */
static int poly_roots(const double *c, int n, double lo, double hi, double *out)
{
	while (n > 0 && c[n - 1] == 0)
		n--;
	if (n <= 1)
		return 0;
	if (n == 2) {
		double r = -c[0] / c[1];
		if (r > lo && r <= hi) {
			out[0] = r;
			return 1;
		}
		return 0;
	}
	double dc[SCARA_MAX_POL], pts[SCARA_MAX_POL + 1];
	for (int i = 1; i < n; i++)
		dc[i - 1] = i * c[i];
	int np = 0;
	pts[np++] = lo;
	np += poly_roots(dc, n - 1, lo, hi, pts + 1);
	if (pts[np - 1] < hi)
		pts[np++] = hi;
	int nr = 0;
	for (int k = 1; k < np; k++) {
		double a = pts[k - 1], b = pts[k];
		double pa = scaramuzza_poly(c, n, a), pb = scaramuzza_poly(c, n, b);
		if (pb == 0) {
			out[nr++] = b;
			continue;
		}
		if (!((pa < 0 && pb > 0) || (pa > 0 && pb < 0)))
			continue;
		for (int it = 0; it < 200; it++) {
			double m = 0.5 * (a + b);
			if (m <= a || m >= b)
				break;
			double pm = scaramuzza_poly(c, n, m);
			if (pm == 0) {
				a = b = m;
				break;
			}
			if ((pm < 0) == (pa < 0))
				a = m;
			else
				b = m;
		}
		out[nr++] = b;
	}
	return nr;
}

/* The sensor radius of image point (px, py). */
static double sensor_radius(const struct camera *cam, double px, double py)
{
	const double *x = cam->extra;
	double dx = px - cam->cx, dy = py - cam->cy;
	return hypot((x[SCARA_C] * dx - x[SCARA_E] * dy) / x[SCARA_DET],
		     (dy - x[SCARA_D] * dx) / x[SCARA_DET]);
}

/* Householder least squares: A (m x n, row-major) x ~ b; A and b are
 * overwritten. false: rank-deficient. */
static bool least_squares(double *A, int m, int n, double *b, double *x)
{
	double diag[SCARA_MAX_INV];
	for (int j = 0; j < n; j++) {
		double norm = 0;
		for (int i = j; i < m; i++)
			norm = hypot(norm, A[i * n + j]);
		if (!(norm > 0))
			return false;
		double alpha = A[j * n + j] > 0 ? -norm : norm;
		A[j * n + j] -= alpha; /* v = column - alpha e_j, stored in place */
		double vv = 0;
		for (int i = j; i < m; i++)
			vv += A[i * n + j] * A[i * n + j];
		for (int k = j + 1; k < n; k++) {
			double s = 0;
			for (int i = j; i < m; i++)
				s += A[i * n + j] * A[i * n + k];
			s *= 2 / vv;
			for (int i = j; i < m; i++)
				A[i * n + k] -= s * A[i * n + j];
		}
		double s = 0;
		for (int i = j; i < m; i++)
			s += A[i * n + j] * b[i];
		s *= 2 / vv;
		for (int i = j; i < m; i++)
			b[i] -= s * A[i * n + j];
		diag[j] = alpha;
	}
	for (int j = n - 1; j >= 0; j--) {
		double s = b[j];
		for (int k = j + 1; k < n; k++)
			s -= A[j * n + k] * x[k];
		x[j] = s / diag[j];
	}
	return true;
}

#define FIT_SAMPLES 200
#define CHECK_SAMPLES 1001

/* The exact rho at t = theta - pi/2 (OCamCalib's elevation). */
static double rho_at_elevation(const struct camera *cam, double t)
{
	const double *x = cam->extra;
	double theta = fmin(fmax(t + PI / 2, 0.0), cam->theta_max);
	return rho_solve(x + SCARA_POL, (int)x[SCARA_NPOL], x[SCARA_RHO_MAX], cam->theta_max,
			 sin(theta), cos(theta), theta);
}

double scaramuzza_invpol_error(const struct camera *cam, const double *p, int n)
{
	double worst = 0;
	for (int k = 0; k < CHECK_SAMPLES; k++) {
		double theta = cam->theta_max * k / (CHECK_SAMPLES - 1);
		double t = theta - PI / 2;
		double e = fabs(scaramuzza_poly(p, n, t) - rho_at_elevation(cam, t));
		if (!(e <= worst))
			worst = e; /* NaN sticks */
	}
	return worst;
}

/* OCamCalib's invpol for the exact map: least squares in t = theta - pi/2
 * over the valid field, scaled by T = pi/2 for conditioning, of the lowest
 * degree whose largest error is at most 1e-3 pixel (else the best of
 * degrees 1..19). Writes the coefficients in powers of t. */
static void fit_invpol(struct camera *cam)
{
	double *x = cam->extra;
	const double T = PI / 2;
	double ts[FIT_SAMPLES], rhos[FIT_SAMPLES];
	for (int k = 0; k < FIT_SAMPLES; k++) {
		ts[k] = cam->theta_max * k / (FIT_SAMPLES - 1) - PI / 2;
		rhos[k] = rho_at_elevation(cam, ts[k]);
	}
	double best_err = INFINITY, best[SCARA_MAX_INV] = {0};
	int best_n = 0;
	double A[FIT_SAMPLES * SCARA_MAX_INV]; /* 32 kB */
	for (int n = 2; n <= SCARA_MAX_INV; n++) {
		double b[FIT_SAMPLES], c[SCARA_MAX_INV];
		for (int k = 0; k < FIT_SAMPLES; k++) {
			double s = ts[k] / T, pw = 1;
			for (int j = 0; j < n; j++, pw *= s)
				A[k * n + j] = pw;
			b[k] = rhos[k];
		}
		if (!least_squares(A, FIT_SAMPLES, n, b, c))
			continue;
		double scale = 1;
		for (int j = 0; j < n; j++, scale *= T)
			c[j] /= scale;
		double err = scaramuzza_invpol_error(cam, c, n);
		if (err < best_err) {
			best_err = err;
			best_n = n;
			memcpy(best, c, sizeof best);
		}
		if (best_err <= 1e-3)
			break;
	}
	x[SCARA_NINV] = best_n;
	memcpy(x + SCARA_INV, best, sizeof best);
	x[SCARA_INV_ERR] = best_err;
	x[SCARA_INV_FITTED] = 1;
}

/* A LIST's count at desc.params[at]: an integer 0..max. */
/* A LIST's count, checked (with its values) by the registry before set-up. */
static int list_count(const struct srt_camera_desc *d, int at)
{
	return (int)d->params[at];
}

static bool scaramuzza_setup(struct camera *cam, const struct srt_camera_desc *d,
			     struct srt_error *err)
{
	double *x = cam->extra;
	static const char *const model = "Scaramuzza model";
	if (!isfinite(d->cx))
		return camera_fail(err, "cx", "must be a finite number, got %g", d->cx);
	if (!isfinite(d->cy))
		return camera_fail(err, "cy", "must be a finite number, got %g", d->cy);
	cam->cx = d->cx != 0 ? d->cx : cam->width / 2.0;
	cam->cy = d->cy != 0 ? d->cy : cam->height / 2.0;

	double c = d->params[SCARA_P_C], dd = d->params[SCARA_P_D], e = d->params[SCARA_P_E];
	if (!isfinite(c) || c < 0)
		return camera_fail(err, "c", "must be a finite number > 0 (0: 1), got %g", c);
	if (!isfinite(dd))
		return camera_fail(err, "d", "must be a finite number, got %g", dd);
	if (!isfinite(e))
		return camera_fail(err, "e", "must be a finite number, got %g", e);
	if (c == 0)
		c = 1;
	/* [c d; e 1] must keep the image's orientation to be a stretch */
	if (!(c - dd * e > 0))
		return camera_fail(err, "c",
				   "c - d e must be > 0 (the affine [c d; e 1] may not mirror "
				   "the image), got %g", c - dd * e);
	x[SCARA_C] = c;
	x[SCARA_D] = dd;
	x[SCARA_E] = e;
	x[SCARA_DET] = c - dd * e;

	if (d->circle != SRT_CIRCLE_INSCRIBED && d->circle != SRT_CIRCLE_FILL_WIDTH &&
	    d->circle != SRT_CIRCLE_DIAGONAL)
		return camera_fail(err, "circle", "unknown image circle %d", (int)d->circle);
	cam->circle = d->circle;

	int npol, ninv;
	npol = list_count(d, SCARA_P_POLY);
	ninv = list_count(d, SCARA_P_INV);
	bool derive = npol == 0;
	double *a = x + SCARA_POL;
	if (derive) {
		/* the default lens, its fov/2 (default 90 degrees) on the image
		 * circle R: with theta_1(s) = fov/2, f(rho) = k f_1(rho / k),
		 * k = R / s, so a_i = base_i k^(1 - i) */
		if (!camera_read_fov(cam, d, true, 360, true, model, " with the default lens", err))
			return false;
		const double *b = scaramuzza_default_lens;
		double s_hi = 1;
		for (int it = 0; it < 60 && theta_of_rho(b, 5, s_hi) < cam->theta_max; it++)
			s_hi *= 2;
		double th_hi = theta_of_rho(b, 5, s_hi);
		if (!(th_hi >= cam->theta_max))
			return camera_fail(err, "fov",
					   "%g degrees is beyond the default lens; give a smaller fov",
					   2 * cam->theta_max / DEG);
		double s = rho_solve(b, 5, s_hi, th_hi, sin(cam->theta_max), cos(cam->theta_max),
				     cam->theta_max);
		double k = camera_circle_radius(cam) / s;
		npol = 5;
		for (int i = 0; i < npol; i++)
			a[i] = b[i] * pow(k, 1 - i);
	} else {
		for (int i = 0; i < npol; i++)
			a[i] = d->params[SCARA_P_POLY + 1 + i];
		if (!(a[0] < 0))
			return camera_fail(err, "poly",
					   "a0 must be negative (OCamCalib's convention: the camera "
					   "looks along -z of its frame), got %g", a[0]);
	}
	for (int i = npol; i < SCARA_MAX_POL; i++)
		a[i] = 0;
	x[SCARA_NPOL] = npol;
	x[SCARA_DERIVED] = derive;

	/* the image's reach: the largest sensor radius of its corners (the
	 * sensor radius is a norm of the pixel offset, largest at a corner) */
	double edge = 0;
	for (int k = 0; k < 4; k++)
		edge = fmax(edge, sensor_radius(cam, (k & 1) * cam->width, (k >> 1) * cam->height));
	/* where theta(rho) stops growing: the first root of h */
	double h[SCARA_MAX_POL], roots[SCARA_MAX_POL];
	for (int i = 0; i < npol; i++)
		h[i] = (i - 1) * a[i];
	int nr = poly_roots(h, npol, 0, edge, roots);
	double rho_all = nr > 0 ? fmin(roots[0], edge) : edge;
	double theta_all = theta_of_rho(a, npol, rho_all);
	if (!(rho_all > 0) || !isfinite(theta_all))
		return camera_fail(err, "poly", "theta(rho) = atan2(rho, -f(rho)) does not grow from "
				   "the centre");
	x[SCARA_RHO_MAX] = rho_all;
	if (derive) {
		if (!(cam->theta_max <= theta_all))
			return camera_fail(err, "fov",
					   "%g degrees: the image reaches only %.9g degrees with the "
					   "default lens", 2 * cam->theta_max / DEG, 2 * theta_all / DEG);
	} else {
		char why[96];
		snprintf(why, sizeof why, ", where theta(rho) grows%s",
			 nr > 0 && roots[0] < edge ? "" : " inside the image");
		if (!camera_read_fov(cam, d, false, 2 * theta_all / DEG, false, model, why, err))
			return false;
		if (d->fov_deg == 0)
			cam->theta_max = theta_all;
		cam->theta_max = fmin(cam->theta_max, theta_all);
	}
	if (cam->theta_max < theta_all)
		x[SCARA_RHO_MAX] = rho_solve(a, npol, rho_all, theta_all, sin(cam->theta_max),
					     cos(cam->theta_max), cam->theta_max);
	cam->radius_max = x[SCARA_RHO_MAX];
	/* the paraxial focal length: tan(theta) ~ rho / -a0 near the centre */
	cam->fx = cam->fy = -a[0];

	if (ninv > 0) {
		for (int i = 0; i < SCARA_MAX_INV; i++)
			x[SCARA_INV + i] = i < ninv ? d->params[SCARA_P_INV + 1 + i] : 0;
		x[SCARA_NINV] = ninv;
		x[SCARA_INV_FITTED] = 0;
		x[SCARA_INV_ERR] = scaramuzza_invpol_error(cam, x + SCARA_INV, ninv);
	} else {
		fit_invpol(cam);
	}
	return true;
}

/* ---- the camera file ------------------------------------------------------- */

/* calib_results.txt as OCamCalib writes it (its C reader skips two lines
 * before each block); full precision. */
static char *calib_results_text(const struct camera *cam)
{
	const double *x = cam->extra;
	size_t cap = 4096, len = 0;
	char *s = malloc(cap);
	if (!s)
		return NULL;
#define PUT(...) (len += len < cap ? (size_t)snprintf(s + len, cap - len, __VA_ARGS__) : 0)
	PUT("#polynomial coefficients for the DIRECT mapping function (ocam_model.ss in MATLAB). "
	    "These are used by cam2world\n\n%d", (int)x[SCARA_NPOL]);
	for (int i = 0; i < (int)x[SCARA_NPOL]; i++)
		PUT(" %.17g", x[SCARA_POL + i]);
	PUT("\n\n#polynomial coefficients for the inverse mapping function (ocam_model.invpol in "
	    "MATLAB). These are used by world2cam\n\n%d", (int)x[SCARA_NINV]);
	for (int i = 0; i < (int)x[SCARA_NINV]; i++)
		PUT(" %.17g", x[SCARA_INV + i]);
	PUT("\n\n#center: \"row\" and \"column\", starting from 0 (C convention)\n\n%.17g %.17g\n\n",
	    cam->cy - 0.5, cam->cx - 0.5);
	PUT("#affine parameters \"c\", \"d\", \"e\"\n\n%.17g %.17g %.17g\n\n", x[SCARA_C],
	    x[SCARA_D], x[SCARA_E]);
	PUT("#image size: \"height\" and \"width\"\n\n%d %d\n", cam->height, cam->width);
#undef PUT
	return s; /* at most ~2.1 kB: 28 numbers of 25 characters and the headers */
}

static void scaramuzza_export(const struct camera *cam, const struct srt_camera_desc *d,
			      cJSON *root, cJSON *sewerrt)
{
	(void)d;
	const double *x = cam->extra;
	int npol = (int)x[SCARA_NPOL], ninv = (int)x[SCARA_NINV];
	/* the paraxial pinhole: exact at the centre only */
	camera_json_intrinsics(root, cam->fx, cam->fy * x[SCARA_C], cam->cx, cam->cy);
	cJSON_AddStringToObject(root, "projection",
				"Scaramuzza (OCamCalib): sensor (ux, uy) = [c -e; -d 1] (px - cx, "
				"py - cy) / (c - d e), rho = |(ux, uy)|, ray (ux, uy, -f(rho)) in "
				"the OpenCV frame, f(rho) = poly[0] + poly[1] rho + ...");
	cJSON_AddItemToObject(root, "poly", cJSON_CreateDoubleArray(x + SCARA_POL, npol));
	cJSON *af = cJSON_AddObjectToObject(root, "affine");
	cJSON_AddNumberToObject(af, "c", x[SCARA_C]);
	cJSON_AddNumberToObject(af, "d", x[SCARA_D]);
	cJSON_AddNumberToObject(af, "e", x[SCARA_E]);
	cJSON_AddNumberToObject(root, "fov_deg", 2 * cam->theta_max / DEG);
	cJSON_AddNumberToObject(root, "max_sensor_radius_px", x[SCARA_RHO_MAX]);

	cJSON *o = cJSON_AddObjectToObject(root, "ocamcalib");
	cJSON_AddItemToObject(o, "pol", cJSON_CreateDoubleArray(x + SCARA_POL, npol));
	cJSON_AddItemToObject(o, "invpol", cJSON_CreateDoubleArray(x + SCARA_INV, ninv));
	cJSON_AddBoolToObject(o, "invpol_fitted", x[SCARA_INV_FITTED] != 0);
	cJSON_AddNumberToObject(o, "invpol_max_error_px", x[SCARA_INV_ERR]);
	cJSON_AddNumberToObject(o, "xc", cam->cy - 0.5);
	cJSON_AddNumberToObject(o, "yc", cam->cx - 0.5);
	cJSON_AddNumberToObject(o, "c", x[SCARA_C]);
	cJSON_AddNumberToObject(o, "d", x[SCARA_D]);
	cJSON_AddNumberToObject(o, "e", x[SCARA_E]);
	cJSON_AddNumberToObject(o, "width", cam->width);
	cJSON_AddNumberToObject(o, "height", cam->height);
	cJSON_AddStringToObject(o, "conventions",
				"xc is the row and yc the column of the centre, from 0 at the centre "
				"of the first pixel (calib_results.txt's C convention; MATLAB's "
				"ocam_model adds 1); OCamCalib's frame (x, y, z) = OpenCV's (Y, X, -Z): "
				"x down the rows, y along the columns, the camera looking along -z");
	char *txt = calib_results_text(cam);
	if (txt) {
		cJSON_AddStringToObject(o, "calib_results_txt", txt);
		free(txt);
	}
	cJSON_AddBoolToObject(sewerrt, "default_lens", x[SCARA_DERIVED] != 0);
}

/* ---- the descriptor -------------------------------------------------------- */

static const char *const aliases[] = {"ocamcalib", "omni_poly", NULL};

#define PARAM(i) CAMERA_DESC_AT(params[i])

static const struct srt_camera_param params[] = {
	{.key = "poly", .type = SRT_PARAM_LIST, .offset = PARAM(SCARA_P_POLY),
	 .min = -INFINITY, .max = INFINITY, .min_open = true, .max_open = true, .def = 0,
	 .def_doc = "a 180-degree lens on the image circle R: f(rho) = -0.637 R + 0.559 rho^2/R "
		    "- 0.122 rho^3/R^2 + 0.2 rho^4/R^3",
	 .max_count = SCARA_MAX_POL,
	 .doc = "OCamCalib's pol a0, a1, .., aN (N <= 7; pixels): the ray of sensor radius rho "
		"is (u, -f(rho)), f(rho) = a0 + a1 rho + ..., a0 < 0"},
	{.key = "inverse_poly", .type = SRT_PARAM_LIST, .offset = PARAM(SCARA_P_INV),
	 .min = -INFINITY, .max = INFINITY, .min_open = true, .max_open = true, .def = 0,
	 .def_doc = "fitted to the exact map (largest error 1e-3 pixel where degree 19 allows)",
	 .max_count = SCARA_MAX_INV,
	 .doc = "OCamCalib's invpol p0, p1, .. (up to 20): rho = p(atan(z / hypot(x, y))); only "
		"written to the camera file, the projection is exact"},
	{.key = "c", .group = "affine", .type = SRT_PARAM_NUMBER, .offset = PARAM(SCARA_P_C),
	 .min = 0, .max = INFINITY, .max_open = true, .def = 1, .def_doc = "1 (0 also means 1)",
	 .doc = "affine [c d; e 1]: row stretch (OCamCalib's c)"},
	{.key = "d", .group = "affine", .type = SRT_PARAM_NUMBER, .offset = PARAM(SCARA_P_D),
	 .min = -INFINITY, .max = INFINITY, .min_open = true, .max_open = true, .def = 0,
	 .doc = "affine [c d; e 1]: the row's share of the column offset (OCamCalib's d)"},
	{.key = "e", .group = "affine", .type = SRT_PARAM_NUMBER, .offset = PARAM(SCARA_P_E),
	 .min = -INFINITY, .max = INFINITY, .min_open = true, .max_open = true, .def = 0,
	 .doc = "affine [c d; e 1]: the column's share of the row offset (OCamCalib's e)"},
	{.key = "cx", .group = "intrinsics", .type = SRT_PARAM_NUMBER,
	 .offset = CAMERA_DESC_AT(cx), .min = -INFINITY, .max = INFINITY,
	 .min_open = true, .max_open = true, .def = 0, .def_doc = "0: the image centre", .zero_default = true,
	 .doc = "centre x, pixels from the left edge (OCamCalib's column yc + 0.5)"},
	{.key = "cy", .group = "intrinsics", .type = SRT_PARAM_NUMBER,
	 .offset = CAMERA_DESC_AT(cy), .min = -INFINITY, .max = INFINITY,
	 .min_open = true, .max_open = true, .def = 0, .def_doc = "0: the image centre", .zero_default = true,
	 .doc = "centre y, pixels from the top edge (OCamCalib's row xc + 0.5)"},
	{.key = "fov", .type = SRT_PARAM_NUMBER, .offset = CAMERA_DESC_AT(fov_deg),
	 .min = 0, .max = 360, .max_open = true, .def = 0,
	 .def_doc = "0: 180 for the default lens; with poly, its whole field inside the image", .zero_default = true,
	 .doc = "field of view, degrees: the default lens's across its image circle, else a "
		"limit on poly's"},
	{.key = "circle", .type = SRT_PARAM_CHOICE, .offset = CAMERA_DESC_AT(circle),
	 .def = SRT_CIRCLE_INSCRIBED, .choices = camera_circle_names, .nchoices = 3,
	 .doc = "the default lens's image circle"},
};

static bool scaramuzza_calibration(const struct camera *cam, struct camera_calibration *out,
				   const char **why_not)
{
	(void)cam;
	(void)out;
	*why_not = "is OCamCalib's polynomial model, which none of the exported formats "
		   "reads";
	return false;
}

const struct camera_model camera_model_scaramuzza = {
	.kind = SRT_CAMERA_SCARAMUZZA,
	.name = "scaramuzza",
	.aliases = aliases,
	.title = "Scaramuzza model",
	.doc = "Scaramuzza's omnidirectional model (OCamCalib): the ray (u, -f(rho)), rho = hypot(u), f a "
	       "polynomial in the sensor radius",
	.params = params,
	.nparams = (int)(sizeof params / sizeof params[0]),
	.setup = scaramuzza_setup,
	.unproject = scaramuzza_unproject,
	.project = scaramuzza_project,
	.export_json = scaramuzza_export,
	.calibration = scaramuzza_calibration,
};
