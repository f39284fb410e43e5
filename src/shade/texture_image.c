/* Image textures: the mip-map pyramid and the filtered look-ups.
 *
 * Pyramid. Each level halves each side rounding up ((n + 1) / 2, down to
 * 1), and each of its texels is the exact area average of the level below
 * over the texel's own cell of uv: level l+1's texel i covers
 * [i n / n', (i + 1) n / n') of level l's texels, so for an even n the
 * weights are the 2 x 2 box (1/2, 1/2 an axis) and for an odd n = 2k + 1
 * they are three taps of overlap lengths over n / n' (for n = 3, n' = 2:
 * 2/3, 1/3 | 1/3, 2/3). Rounding up and weighting this way keeps every
 * level over the same [0, 1) square of uv with the same mean as the image
 * (each texel's area is handed on whole), where rounding down drops the
 * last row or column and shifts the image by up to half a texel. Weights
 * are ratios of integers (in units of 1 / n' texel), summed in double.
 *
 * Look-ups. NEAREST: the level-0 texel under the point. BILINEAR: the four
 * level-0 texels around it. FOOTPRINT: the footprint ellipse in level-0
 * texels, its semi-axes sigma1 >= sigma2 (the singular values of the 2x2
 * matrix of its two conjugate half-axes); N = ceil(sigma1 / sigma2)
 * trilinear probes (at most TEXTURE_MAX_PROBES; a more eccentric ellipse
 * has its minor axis widened to sigma1 / N) spaced evenly along the major
 * diameter, at the level where a texel is the minor diameter 2 sigma2
 * wide: log2(2 sigma2), clamped to the pyramid. This is the "footprint
 * assembly" of Schilling, Knittel and Strasser (Texram, IEEE CG&A 1996)
 * and of the EXT_texture_filter_anisotropic hardware, with box weights. A
 * footprint of zero is a bilinear look-up at level 0.
 *
 * Wrapping is done on texel indices at each level, so that every level
 * tiles (or clamps, or mirrors) the same way. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "core/error.h"
#include "shade/texture_impl.h"

#define TEXTURE_MAX_PROBES 16

/* ---- the pyramid ---------------------------------------------------- */

struct taps {
	int first, count;
	double w[3];
};

/* The taps of each of the n' = (n + 1) / 2 texels from n (above). */
static void axis_taps(int n, int n2, struct taps *t)
{
	for (int i = 0; i < n2; i++) {
		/* in units of 1 / n2 of a source texel, source texel j spans
		 * [j n2, (j + 1) n2) and the new texel [i n, (i + 1) n) */
		long long lo = (long long)i * n, hi = (long long)(i + 1) * n;
		int j0 = (int)(lo / n2);
		t[i].first = j0;
		t[i].count = 0;
		for (int j = j0; j < n && (long long)j * n2 < hi && t[i].count < 3; j++) {
			long long a = (long long)j * n2 > lo ? (long long)j * n2 : lo;
			long long b = (long long)(j + 1) * n2 < hi ? (long long)(j + 1) * n2 : hi;
			t[i].w[t[i].count++] = (double)(b - a) / (double)n;
		}
	}
}

static void reduce(const struct mip_level *src, struct mip_level *dst, float *out,
		   const struct taps *tx, const struct taps *ty)
{
	for (int y = 0; y < dst->h; y++)
		for (int x = 0; x < dst->w; x++) {
			double acc[3] = {0, 0, 0};
			for (int q = 0; q < ty[y].count; q++)
				for (int p = 0; p < tx[x].count; p++) {
					double wgt = ty[y].w[q] * tx[x].w[p];
					const float *s =
						src->rgb + ((size_t)(ty[y].first + q) * (size_t)src->w +
							    (size_t)(tx[x].first + p)) * 3;
					acc[0] += wgt * s[0];
					acc[1] += wgt * s[1];
					acc[2] += wgt * s[2];
				}
			float *o = out + ((size_t)y * (size_t)dst->w + (size_t)x) * 3;
			o[0] = (float)acc[0];
			o[1] = (float)acc[1];
			o[2] = (float)acc[2];
		}
}

struct texture_pixels *texture_pixels_create(float *rgb, int w, int h, struct srt_error *err)
{
	if (w < 1 || h < 1 || w > SRT_MAX_TEXTURE_SIDE || h > SRT_MAX_TEXTURE_SIDE) {
		free(rgb);
		error_fail(err, SRT_ERR_INVALID, "an image of %d x %d texels", w, h);
		return NULL;
	}
	struct texture_pixels *px = calloc(1, sizeof *px);
	if (!px) {
		free(rgb);
		error_fail(err, SRT_ERR_NOMEM, "out of memory for an image of %d x %d texels", w, h);
		return NULL;
	}
	/* the sizes, and the texels above level 0 */
	size_t above = 0;
	int lw = w, lh = h, n = 1;
	px->level[0] = (struct mip_level){.w = w, .h = h};
	while ((lw > 1 || lh > 1) && n < TEXTURE_MAX_LEVELS) {
		lw = (lw + 1) / 2;
		lh = (lh + 1) / 2;
		px->level[n++] = (struct mip_level){.w = lw, .h = lh};
		above += (size_t)lw * (size_t)lh;
	}
	float *store = above ? malloc(above * 3 * sizeof *store) : NULL;
	int side = w > h ? w : h;
	struct taps *tx = malloc((size_t)side * sizeof *tx), *ty = malloc((size_t)side * sizeof *ty);
	if ((above && !store) || !tx || !ty) {
		free(px);
		free(rgb);
		free(store);
		free(tx);
		free(ty);
		error_fail(err, SRT_ERR_NOMEM, "out of memory for an image of %d x %d texels", w, h);
		return NULL;
	}
	px->nlevels = n;
	px->store = store;
	px->level[0].rgb = rgb;
	float *at = store;
	for (int l = 1; l < n; l++) {
		struct mip_level *src = &px->level[l - 1], *dst = &px->level[l];
		axis_taps(src->w, dst->w, tx);
		axis_taps(src->h, dst->h, ty);
		reduce(src, dst, at, tx, ty);
		dst->rgb = at;
		at += (size_t)dst->w * (size_t)dst->h * 3;
	}
	free(tx);
	free(ty);
	return px;
}

void texture_pixels_destroy(struct texture_pixels *px)
{
	if (!px)
		return;
	free((void *)px->level[0].rgb);
	free(px->store);
	free(px);
}

int texture_pixels_levels(const struct texture_pixels *px)
{
	return px->nlevels;
}

const float *texture_pixels_level(const struct texture_pixels *px, int l, int *w, int *h)
{
	*w = px->level[l].w;
	*h = px->level[l].h;
	return px->level[l].rgb;
}

/* ---- look-ups -------------------------------------------------------- */

/* A texel index (integer-valued i) brought into [0, n) by the wrap mode,
 * in double so that no coordinate overflows an int. */
static int wrap_index(double i, int n, enum srt_wrap mode)
{
	double r;
	switch (mode) {
	case SRT_WRAP_CLAMP:
		r = i < 0 ? 0 : i > n - 1 ? n - 1 : i;
		break;
	case SRT_WRAP_MIRROR:
		r = i - 2.0 * n * floor(i / (2.0 * n));
		if (r >= n)
			r = 2.0 * n - 1 - r;
		break;
	case SRT_WRAP_REPEAT:
	default:
		r = i - (double)n * floor(i / n);
		break;
	}
	/* rounding of i / n far from the origin */
	if (!(r >= 0))
		r = 0;
	if (r > n - 1)
		r = n - 1;
	return (int)r;
}

static const float *texel(const struct mip_level *lv, int x, int y)
{
	return lv->rgb + ((size_t)y * (size_t)lv->w + (size_t)x) * 3;
}

/* The level's texel under (u, v): row 0 at the top, v up */
static struct rgb nearest(const struct mip_level *lv, enum srt_wrap wrap, double u, double v)
{
	int x = wrap_index(floor(u * lv->w), lv->w, wrap);
	int y = wrap_index(floor((1 - v) * lv->h), lv->h, wrap);
	const float *t = texel(lv, x, y);
	return rgb(t[0], t[1], t[2]);
}

/* Bilinear between the four texel centres around (u, v); texel (x, y)'s
 * centre is at u = (x + 0.5) / w, v = 1 - (y + 0.5) / h. */
static struct rgb bilinear(const struct mip_level *lv, enum srt_wrap wrap, double u, double v)
{
	double fx = u * lv->w - 0.5, fy = (1 - v) * lv->h - 0.5;
	double x0 = floor(fx), y0 = floor(fy);
	double tx = fx - x0, ty = fy - y0;
	int xa = wrap_index(x0, lv->w, wrap), xb = wrap_index(x0 + 1, lv->w, wrap);
	int ya = wrap_index(y0, lv->h, wrap), yb = wrap_index(y0 + 1, lv->h, wrap);
	const float *p00 = texel(lv, xa, ya), *p10 = texel(lv, xb, ya);
	const float *p01 = texel(lv, xa, yb), *p11 = texel(lv, xb, yb);
	double w00 = (1 - tx) * (1 - ty), w10 = tx * (1 - ty), w01 = (1 - tx) * ty, w11 = tx * ty;
	return rgb(w00 * p00[0] + w10 * p10[0] + w01 * p01[0] + w11 * p11[0],
		   w00 * p00[1] + w10 * p10[1] + w01 * p01[1] + w11 * p11[1],
		   w00 * p00[2] + w10 * p10[2] + w01 * p01[2] + w11 * p11[2]);
}

static struct rgb trilinear(const struct texture_pixels *px, enum srt_wrap wrap, double u,
			    double v, double lod)
{
	int l = (int)lod;
	double t = lod - l;
	struct rgb c = bilinear(&px->level[l], wrap, u, v);
	if (t > 0 && l + 1 < px->nlevels)
		c = rgb_add(rgb_scale(c, 1 - t),
			    rgb_scale(bilinear(&px->level[l + 1], wrap, u, v), t));
	return c;
}

static struct rgb footprint(const struct texture_pixels *px, enum srt_wrap wrap,
			    const double c[2], const double a[2], const double b[2])
{
	const struct mip_level *l0 = &px->level[0];
	/* the half-axes in level-0 texels (a texel is square) */
	double ax = a[0] * l0->w, ay = a[1] * l0->h, bx = b[0] * l0->w, by = b[1] * l0->h;
	/* J = [a b]; J J^T = [[p, q], [q, r]] has eigenvalues sigma^2 */
	double p = ax * ax + bx * bx, q = ax * ay + bx * by, r = ay * ay + by * by;
	double mean = (p + r) / 2, dev = hypot((p - r) / 2, q);
	double lambda1 = mean + dev;
	if (!(lambda1 > 0) || !isfinite(lambda1))
		return bilinear(l0, wrap, c[0], c[1]);
	double sigma1 = sqrt(lambda1);
	/* sigma1 sigma2 = |det J|, without the cancellation of mean - dev */
	double sigma2 = fabs(ax * by - ay * bx) / sigma1;
	/* the major axis: J J^T's eigenvector of lambda1 */
	double ex, ey;
	if (q != 0) {
		if (fabs(lambda1 - r) >= fabs(lambda1 - p)) {
			ex = lambda1 - r;
			ey = q;
		} else {
			ex = q;
			ey = lambda1 - p;
		}
	} else if (p >= r) {
		ex = 1;
		ey = 0;
	} else {
		ex = 0;
		ey = 1;
	}
	double el = hypot(ex, ey);
	ex *= sigma1 / el;
	ey *= sigma1 / el;
	int n = 1;
	if (sigma2 * TEXTURE_MAX_PROBES < sigma1) {
		n = TEXTURE_MAX_PROBES;
		sigma2 = sigma1 / TEXTURE_MAX_PROBES;
	} else {
		n = (int)ceil(sigma1 / sigma2 - 1e-9);
		if (n < 1)
			n = 1;
	}
	double lod = log2(2 * sigma2);
	if (!(lod > 0))
		lod = 0;
	if (lod > px->nlevels - 1)
		lod = px->nlevels - 1;
	/* back to uv: the major semi-axis, and the probes along it */
	double mu = ex / l0->w, mv = ey / l0->h;
	struct rgb sum = rgb(0, 0, 0);
	for (int k = 0; k < n; k++) {
		double t = (2.0 * k + 1) / n - 1;
		sum = rgb_add(sum, trilinear(px, wrap, c[0] + t * mu, c[1] + t * mv, lod));
	}
	return rgb_scale(sum, 1.0 / n);
}

struct rgb texture_image_eval(const struct texture *tx, const double c[2], const double a[2],
			      const double b[2])
{
	const struct texture_pixels *px = tx->px;
	double u = isfinite(c[0]) ? c[0] : 0, v = isfinite(c[1]) ? c[1] : 0;
	switch (tx->filter) {
	case SRT_TEXTURE_NEAREST:
		return nearest(&px->level[0], tx->wrap, u, v);
	case SRT_TEXTURE_BILINEAR:
		return bilinear(&px->level[0], tx->wrap, u, v);
	case SRT_TEXTURE_FOOTPRINT:
	default: {
		double cc[2] = {u, v};
		return footprint(px, tx->wrap, cc, a, b);
	}
	}
}
