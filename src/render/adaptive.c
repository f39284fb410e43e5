#include "render/adaptive.h"

#include <math.h>
#include <stdlib.h>

/* Traced pixel centres of one tile, (size + 1)^2 of them: corners on the
 * tile's right and bottom edges belong to the next tile but are needed
 * here, and are traced again there (the same value: a trace is a pure
 * function of the pixel). */

struct adaptive_tile {
	const struct adaptive_source *src;
	int x0, y0;
	float *rgb;
	uint8_t *mask;
	struct adaptive_sample s[(ADAPTIVE_TILE + 1) * (ADAPTIVE_TILE + 1)];
	bool have[(ADAPTIVE_TILE + 1) * (ADAPTIVE_TILE + 1)];
	uint64_t traced; /* pixels written with their own traced value */
};

static const struct adaptive_sample *corner(struct adaptive_tile *t, int x, int y)
{
	int k = (y - t->y0) * (ADAPTIVE_TILE + 1) + (x - t->x0);
	if (!t->have[k]) {
		t->s[k] = t->src->trace(t->src->ctx, x, y);
		t->have[k] = true;
	}
	return &t->s[k];
}

/* traced: the value is the pixel's own trace (it is a corner of its
 * block), not an interpolation. */
static void put(struct adaptive_tile *t, int x, int y, struct rgb c, bool valid,
		bool traced)
{
	t->traced += traced && valid;
	size_t k = (size_t)y * t->src->width + x;
	t->rgb[3 * k] = (float)c.r;
	t->rgb[3 * k + 1] = (float)c.g;
	t->rgb[3 * k + 2] = (float)c.b;
	t->mask[k] = valid;
}

static double max_diff(struct rgb a, struct rgb b)
{
	return fmax(fabs(a.r - b.r), fmax(fabs(a.g - b.g), fabs(a.b - b.b)));
}

static bool similar(struct adaptive_tile *t, const struct adaptive_sample *c[4], int bx, int by,
		    int ox1, int oy1)
{
	double worst = 0.0;
	for (int k = 1; k < 4; k++) {
		if (c[k]->object != c[0]->object || c[k]->lights != c[0]->lights ||
		    c[k]->partial != c[0]->partial || c[k]->valid != c[0]->valid)
			return false;
		for (int j = 0; j < k; j++)
			worst = fmax(worst, max_diff(c[k]->color, c[j]->color));
	}
	if (!(worst <= t->src->threshold))
		return false;
	/* the edge of a fisheye's image circle may cross the block between
	 * its corners: asking the camera is cheap, and no pixel may get a
	 * colour it has no ray for */
	for (int y = by; y < oy1; y++)
		for (int x = bx; x < ox1; x++)
			if (t->src->has_ray(t->src->ctx, x, y) != c[0]->valid)
				return false;
	return true;
}

static void block(struct adaptive_tile *t, int bx, int by, int size)
{
	const struct adaptive_source *src = t->src;
	int ox1 = bx + size < src->width ? bx + size : src->width;
	int oy1 = by + size < src->height ? by + size : src->height;
	if (bx >= ox1 || by >= oy1)
		return;
	if (size == 1) {
		const struct adaptive_sample *c = corner(t, bx, by);
		put(t, bx, by, c->color, c->valid, true);
		return;
	}
	/* the far corners, clamped to the last row and column */
	int xr = bx + size < src->width ? bx + size : src->width - 1;
	int yb = by + size < src->height ? by + size : src->height - 1;
	const struct adaptive_sample *c[4] = {corner(t, bx, by), corner(t, xr, by),
					      corner(t, bx, yb), corner(t, xr, yb)};
	if (!similar(t, c, bx, by, ox1, oy1)) {
		int h = size / 2;
		block(t, bx, by, h);
		block(t, bx + h, by, h);
		block(t, bx, by + h, h);
		block(t, bx + h, by + h, h);
		return;
	}
	for (int y = by; y < oy1; y++) {
		double fy = yb > by ? (double)(y - by) / (yb - by) : 0.0;
		for (int x = bx; x < ox1; x++) {
			double fx = xr > bx ? (double)(x - bx) / (xr - bx) : 0.0;
			struct rgb top = rgb_add(rgb_scale(c[0]->color, 1.0 - fx),
						 rgb_scale(c[1]->color, fx));
			struct rgb bot = rgb_add(rgb_scale(c[2]->color, 1.0 - fx),
						 rgb_scale(c[3]->color, fx));
			bool at_corner = (x == bx || x == xr) && (y == by || y == yb);
			put(t, x, y, rgb_add(rgb_scale(top, 1.0 - fy), rgb_scale(bot, fy)),
			    c[0]->valid, at_corner);
		}
	}
}

struct adaptive_tile *adaptive_tile_create(void)
{
	return malloc(sizeof(struct adaptive_tile));
}

void adaptive_tile_destroy(struct adaptive_tile *t)
{
	free(t);
}

uint64_t adaptive_render(struct adaptive_tile *at, const struct adaptive_source *src,
			 int x0, int y0, int size, float *rgb, uint8_t *mask)
{
	struct adaptive_tile *t = at;
	t->src = src;
	t->x0 = x0;
	t->y0 = y0;
	t->rgb = rgb;
	t->mask = mask;
	t->traced = 0;
	for (int k = 0; k < (ADAPTIVE_TILE + 1) * (ADAPTIVE_TILE + 1); k++)
		t->have[k] = false;
	for (int by = y0; by < y0 + size; by += ADAPTIVE_BLOCK)
		for (int bx = x0; bx < x0 + size; bx += ADAPTIVE_BLOCK)
			block(t, bx, by, ADAPTIVE_BLOCK);
	return t->traced;
}
