/* Adaptive subsampling (thesis 3.4.1): the image is cut into 8 x 8
 * blocks on a grid fixed to the image; a block's corner pixels are
 * traced, and when they are similar — the same object, the same lights
 * visible (each light lit, unlit, or for an area light partly lit: a
 * penumbra's corner never blends with a lit or an umbra's one as if it
 * were either), colours within a threshold, and the camera giving all or none
 * of the block's pixels a ray — the block's pixels are interpolated
 * bilinearly from them; otherwise the block splits into four and each is
 * tried again, down to single pixels. A block owns its pixels up to, not
 * including, its right and bottom corners (those belong to the next
 * block), so each pixel is decided by one block whatever the tiling, and
 * the image is the same for any thread count. */
#ifndef SRT_RENDER_ADAPTIVE_H
#define SRT_RENDER_ADAPTIVE_H

#include <stdbool.h>
#include <stdint.h>

#include "math/vec.h"

#define ADAPTIVE_BLOCK 8

/* One traced pixel centre. */
struct adaptive_sample {
	struct rgb color;
	int object;      /* -1: no hit */
	uint64_t lights; /* bit per light that lit the hit */
	bool valid;      /* the camera gave it a ray */
	/* bit per area light that lit the hit in part (its penumbra): a
	 * corner in a penumbra is neither lit nor unlit by that light */
	uint64_t partial;
};

/* How the caller traces a pixel's centre, and asks whether it has a ray. */
struct adaptive_source {
	void *ctx;
	struct adaptive_sample (*trace)(void *ctx, int x, int y);
	bool (*has_ray)(void *ctx, int x, int y);
	int width, height;
	double threshold; /* largest channel difference between corners */
};

#define ADAPTIVE_TILE 64

/* A worker's scratch space for one tile at a time. */
struct adaptive_tile;
struct adaptive_tile *adaptive_tile_create(void);
void adaptive_tile_destroy(struct adaptive_tile *t);

/* Renders the pixels [x0, x0 + size) x [y0, y0 + size) clipped to the
 * image (x0, y0 and size multiples of ADAPTIVE_BLOCK, size at most
 * ADAPTIVE_TILE), writing rgb (3 floats) and mask (0/1) at row stride
 * width. Returns how many of these pixels were traced. */
uint64_t adaptive_render(struct adaptive_tile *t, const struct adaptive_source *src,
			 int x0, int y0, int size, float *rgb, uint8_t *mask);

#endif
