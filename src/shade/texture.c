/* Textures: making them, and the look-up every kind shares — the uv
 * transform applied to the footprint's centre and axes, then the kind's
 * own filtering (shade/texture_image.c, shade/texture_pattern.c). */
#include <math.h>
#include <stdlib.h>

#include "core/error.h"
#include "shade/texture_impl.h"

/* cos and sin of deg degrees, exact at the multiples of 90 degrees (a
 * quarter turn must move a texel to a texel, not next to it). */
static void rotation(double deg, double *c, double *s)
{
	double q = deg / 90.0;
	if (q == floor(q) && fabs(q) < 1e15) {
		int k = (int)fmod(q, 4.0);
		k = (k + 4) % 4;
		static const double cs[4][2] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
		*c = cs[k][0];
		*s = cs[k][1];
		return;
	}
	double r = deg * (3.14159265358979323846 / 180.0);
	*c = cos(r);
	*s = sin(r);
}

/* uv' = R(rotate) (S uv) + offset (sewerrt.h): m = R S. */
static void set_transform(struct texture *tx, const struct srt_uv_transform *t)
{
	double c, s;
	rotation(t->rotate_deg, &c, &s);
	tx->m[0][0] = c * t->scale[0];
	tx->m[0][1] = -s * t->scale[1];
	tx->m[1][0] = s * t->scale[0];
	tx->m[1][1] = c * t->scale[1];
	tx->offset[0] = t->offset[0];
	tx->offset[1] = t->offset[1];
}

static struct rgb color_of(struct srt_color c)
{
	return rgb(c.r, c.g, c.b);
}

static struct texture *texture_new(struct srt_error *err)
{
	struct texture *tx = calloc(1, sizeof *tx);
	if (!tx)
		error_fail(err, SRT_ERR_NOMEM, "out of memory for a texture");
	return tx;
}

struct texture *texture_create(const struct srt_texture *desc, const struct texture_pixels *px,
			       struct srt_error *err)
{
	if ((desc->pattern == SRT_PATTERN_IMAGE) != (px != NULL)) {
		error_fail(err, SRT_ERR_STATE, "texture_create: an image needs its pixels");
		return NULL;
	}
	struct texture *tx = texture_new(err);
	if (!tx)
		return NULL;
	tx->kind = desc->pattern == SRT_PATTERN_IMAGE     ? TEXTURE_IMAGE
		   : desc->pattern == SRT_PATTERN_CHECKER ? TEXTURE_CHECKER
							  : TEXTURE_GRID;
	tx->wrap = desc->wrap;
	tx->filter = desc->filter;
	tx->color = color_of(desc->color);
	tx->color2 = color_of(desc->color2);
	tx->line_width = desc->line_width;
	tx->px = px;
	set_transform(tx, &desc->uv);
	return tx;
}

struct texture *texture_create_fallback(const struct srt_texture *desc, struct srt_error *err)
{
	struct texture *tx = texture_new(err);
	if (!tx)
		return NULL;
	tx->kind = TEXTURE_CHECKER;
	tx->wrap = desc->wrap;
	tx->filter = desc->filter;
	tx->color = rgb(1, 0, 1);
	tx->color2 = rgb(0, 0, 0);
	/* 8 cells across the image's square: the cells' uv is 8 times the
	 * image's */
	set_transform(tx, &desc->uv);
	for (int i = 0; i < 2; i++) {
		tx->m[i][0] *= 8;
		tx->m[i][1] *= 8;
		tx->offset[i] *= 8;
	}
	return tx;
}

struct texture *texture_create_target(const struct srt_target *t, struct srt_error *err)
{
	struct texture *tx = texture_new(err);
	if (!tx)
		return NULL;
	tx->kind = TEXTURE_TARGET;
	tx->filter = SRT_TEXTURE_FOOTPRINT;
	tx->color = color_of(t->dark);
	tx->color2 = color_of(t->light);
	tx->rows = t->rows;
	tx->cols = t->cols;
	/* The board is W = cols sq + 2 margin wide in x and D = rows sq + 2
	 * margin deep in z, u = 0.5 + x / W, v = 0.5 - z / D. In square
	 * units from the corner of the squares at local (-x, -z):
	 * X = (x + W/2 - margin) / sq = (W u - margin) / sq and
	 * Z = (z + D/2 - margin) / sq = (D (1 - v) - margin) / sq. */
	double sq = t->square;
	double w = t->cols * sq + 2 * t->margin, d = t->rows * sq + 2 * t->margin;
	tx->m[0][0] = w / sq;
	tx->m[0][1] = 0;
	tx->m[1][0] = 0;
	tx->m[1][1] = -d / sq;
	tx->offset[0] = -t->margin / sq;
	tx->offset[1] = (d - t->margin) / sq;
	return tx;
}

void texture_destroy(struct texture *tx)
{
	free(tx);
}

struct rgb texture_eval(const struct texture *tx, const struct uv_footprint *fp)
{
	double u = fp->uv[0], v = fp->uv[1];
	if (!isfinite(u) || !isfinite(v))
		u = v = 0;
	double c[2] = {
		tx->m[0][0] * u + tx->m[0][1] * v + tx->offset[0],
		tx->m[1][0] * u + tx->m[1][1] * v + tx->offset[1],
	};
	double a[2] = {0, 0}, b[2] = {0, 0};
	if (tx->filter == SRT_TEXTURE_FOOTPRINT && isfinite(fp->a[0]) && isfinite(fp->a[1]) &&
	    isfinite(fp->b[0]) && isfinite(fp->b[1])) {
		/* the axes are differences of uv: the linear part alone */
		a[0] = tx->m[0][0] * fp->a[0] + tx->m[0][1] * fp->a[1];
		a[1] = tx->m[1][0] * fp->a[0] + tx->m[1][1] * fp->a[1];
		b[0] = tx->m[0][0] * fp->b[0] + tx->m[0][1] * fp->b[1];
		b[1] = tx->m[1][0] * fp->b[0] + tx->m[1][1] * fp->b[1];
	}
	if (tx->kind == TEXTURE_IMAGE)
		return rgb_mul(texture_image_eval(tx, c, a, b), tx->color);
	return texture_pattern_eval(tx, c, a, b);
}
