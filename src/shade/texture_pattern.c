/* The patterns, and their exact box filter.
 *
 * A footprint ellipse (centre c, half-axes a, b in the transformed uv) is
 * replaced by its bounding box [c - h, c + h], h_x = hypot(a_x, b_x),
 * h_y = hypot(a_y, b_y), and each pattern is averaged over that box in
 * closed form. Both patterns are separable sums of products of
 * one-dimensional waves, so the box average is built from the averages of
 * those waves over the box's two intervals:
 *
 * Checker. Let s(x) = +1 where floor(x) is even, -1 where odd (a square
 * wave of period 2). Cell (i, j) has colour color where i + j is even,
 * i.e. where s(u) s(v) = +1, so checker(u, v) = (color + color2) / 2 +
 * (color - color2) / 2 * s(u) s(v), and over a box the product averages
 * to avg(s over [u0, u1]) * avg(s over [v0, v1]) (Fubini).
 * The integral of s over [x0, x1], with k0 = floor(x0), k1 = floor(x1):
 * within one cell (k0 = k1) it is s(k0) (x1 - x0); otherwise the two
 * partial cells give s(k0) (k0 + 1 - x0) + s(k1) (x1 - k1), and the
 * n = k1 - k0 - 1 whole cells between alternate in sign starting with
 * s(k0 + 1), summing to s(k0 + 1) when n is odd and to 0 when even. (The
 * same as the difference of the triangle wave S(x) = 1 - |1 - (x mod 2)|,
 * the antiderivative of s, but without its cancellation for narrow boxes
 * far from the origin.)
 *
 * Grid. Let l(x) = 1 within w/2 of an integer (a line), else 0. A point is
 * off the lines where it is off both, so grid(u, v) = color + (color2 -
 * color) (1 - (1 - l(u)) (1 - l(v))), and the box average of the product
 * (1 - l(u)) (1 - l(v)) is again the product of the 1-D averages. The
 * integral of l over [k, k + f] (0 <= f < 1) is L(f) = min(f, w/2) +
 * max(0, f - (1 - w/2)), and a whole cell holds w, so the integral over
 * [x0, x1] is (k1 - k0) w + L(x1 - k1) - L(x0 - k0).
 *
 * Target (the calibration board's print, in square units X, Z: the
 * squares fill [0, cols] x [0, rows], dark where s(X) s(Z) = +1, light
 * elsewhere and in the margin). The dark indicator is in(X) in(Z) (1 +
 * s(X) s(Z)) / 2 with in() that of the squares' interval, so its box
 * average is (I_X I_Z + T_X T_Z) / 2 with I the average of in() and T
 * the average of s in(), the integral of s over the box's interval
 * clipped to the squares, over the unclipped width.
 *
 * A box of zero width in an axis reads that axis's value at the point:
 * the look-up of NEAREST and BILINEAR, the unfiltered baseline.
 *
 * The patterns fill the whole plane, so the wrap modes (which bring an
 * image's [0, 1) square back) leave them as they are. */
#include <math.h>

#include "shade/texture_impl.h"

/* s(k) for an integer-valued k */
static double sign_of_cell(double k)
{
	return fmod(k, 2.0) == 0 ? 1.0 : -1.0;
}

static double square_wave(double x)
{
	return sign_of_cell(floor(x));
}

/* The integral of s over [x0, x1], x0 <= x1 (derivation above). */
static double square_integral(double x0, double x1)
{
	double k0 = floor(x0), k1 = floor(x1);
	if (k0 == k1)
		return sign_of_cell(k0) * (x1 - x0);
	double sum = sign_of_cell(k0) * (k0 + 1 - x0) + sign_of_cell(k1) * (x1 - k1);
	double n = k1 - k0 - 1;
	if (fmod(n, 2.0) != 0)
		sum += sign_of_cell(k0 + 1);
	return sum;
}

/* The average of s over [x - h, x + h]; s(x) for h = 0. */
static double square_average(double x, double h)
{
	if (!(h > 0))
		return square_wave(x);
	return square_integral(x - h, x + h) / (2 * h);
}

/* L(f) above: the line measure in [k, k + f] */
static double line_part(double f, double w)
{
	double half = w / 2;
	return fmin(f, half) + fmax(0.0, f - (1 - half));
}

/* The average of l over [x - h, x + h]; l(x) for h = 0. */
static double line_average(double x, double h, double w)
{
	if (!(h > 0)) {
		double f = x - floor(x);
		return f < w / 2 || f >= 1 - w / 2 ? 1.0 : 0.0;
	}
	double x0 = x - h, x1 = x + h;
	double k0 = floor(x0), k1 = floor(x1);
	return ((k1 - k0) * w + line_part(x1 - k1, w) - line_part(x0 - k0, w)) / (2 * h);
}

/* I and T of the target (above) over [x - h, x + h] against the squares'
 * interval [0, n]. */
static void target_axis(double x, double h, double n, double *in, double *signed_in)
{
	if (!(h > 0)) {
		bool inside = x >= 0 && x < n;
		*in = inside;
		*signed_in = inside ? square_wave(x) : 0;
		return;
	}
	double lo = fmax(x - h, 0.0), hi = fmin(x + h, n);
	if (hi <= lo) {
		*in = *signed_in = 0;
		return;
	}
	*in = (hi - lo) / (2 * h);
	*signed_in = square_integral(lo, hi) / (2 * h);
}

static struct rgb mix(struct rgb c1, struct rgb c2, double t)
{
	return rgb(c1.r + (c2.r - c1.r) * t, c1.g + (c2.g - c1.g) * t,
		   c1.b + (c2.b - c1.b) * t);
}

struct rgb texture_pattern_eval(const struct texture *tx, const double c[2], const double a[2],
				const double b[2])
{
	double hu = hypot(a[0], b[0]), hv = hypot(a[1], b[1]);
	double u = isfinite(c[0]) ? c[0] : 0, v = isfinite(c[1]) ? c[1] : 0;
	if (!isfinite(hu) || !isfinite(hv))
		hu = hv = 0;
	switch (tx->kind) {
	case TEXTURE_CHECKER: {
		double p = square_average(u, hu) * square_average(v, hv);
		/* color where p = +1, color2 where p = -1 */
		return mix(tx->color2, tx->color, (1 + p) / 2);
	}
	case TEXTURE_GRID: {
		double w = tx->line_width;
		double off = (1 - line_average(u, hu, w)) * (1 - line_average(v, hv, w));
		return mix(tx->color2, tx->color, off);
	}
	case TEXTURE_TARGET: {
		double ix, tx_, iz, tz;
		target_axis(u, hu, tx->cols, &ix, &tx_);
		target_axis(v, hv, tx->rows, &iz, &tz);
		double dark = (ix * iz + tx_ * tz) / 2;
		return mix(tx->color2, tx->color, dark);
	}
	case TEXTURE_IMAGE:
		break;
	}
	return rgb(0, 0, 0);
}
