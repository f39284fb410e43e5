/* Inside the texture unit (shade/texture*.c): the texture's own data and
 * the look-ups each kind implements. Nobody outside shade/ includes it. */
#ifndef SRT_SHADE_TEXTURE_IMPL_H
#define SRT_SHADE_TEXTURE_IMPL_H

#include "shade/texture.h"

/* The kinds a texture can be: the public patterns, and the calibration
 * target's print, which is the scene's own (srt_scene_add_target). */
enum texture_kind { TEXTURE_IMAGE, TEXTURE_CHECKER, TEXTURE_GRID, TEXTURE_TARGET };

/* A 32768-texel side has 16 levels (2^15 -> 1). */
#define TEXTURE_MAX_LEVELS 17

struct mip_level {
	int w, h;
	const float *rgb; /* w * h * 3, row 0 the top */
};

struct texture_pixels {
	int nlevels;
	struct mip_level level[TEXTURE_MAX_LEVELS];
	float *store; /* all levels, one block */
};

struct texture {
	enum texture_kind kind;
	enum srt_wrap wrap;
	enum srt_texture_filter filter;
	struct rgb color, color2; /* IMAGE: color is the tint */
	double line_width;        /* GRID */
	/* the uv transform as uv' = m uv + offset (the target's maps the
	 * board's uv to square units) */
	double m[2][2], offset[2];
	const struct texture_pixels *px; /* IMAGE */
	int rows, cols;                  /* TARGET */
};

/* The look-ups, in transformed uv: the centre c and the footprint's axes
 * a, b (both zero: a point). */
struct rgb texture_image_eval(const struct texture *tx, const double c[2], const double a[2],
			      const double b[2]);
struct rgb texture_pattern_eval(const struct texture *tx, const double c[2], const double a[2],
				const double b[2]);

#endif
