#ifndef SRT_IMAGE_IMPL_H
#define SRT_IMAGE_IMPL_H

#include <stdint.h>
#include <stdio.h>

#include "sewerrt/sewerrt.h"

/* Linear RGB, 3 floats a pixel, rows top to bottom; mask 1 where the
 * camera gave the pixel a ray. */
struct srt_image {
	int width, height;
	float *rgb;
	uint8_t *mask;
};

/* sRGB transfer function (IEC 61966-2-1) of a linear value, to 0..255. */
uint8_t image_srgb8(double linear);

/* An image writer: encodes img to the open file f. */
struct image_writer {
	const char *extension; /* ".png" */
	bool (*write)(const struct srt_image *img, FILE *f, const char *path,
		      struct srt_error *err);
};

bool image_write_png(const struct srt_image *img, FILE *f, const char *path,
		     struct srt_error *err);
/* The mask as an 8-bit grey PNG, 255 = valid. */
bool image_write_mask_png(const struct srt_image *img, FILE *f, const char *path,
			  struct srt_error *err);

/* Does a width x height image of channels bytes a pixel fit libpng's
 * one-piece writer (at most 4 GiB of pixel data)? */
bool image_png_fits(int width, int height, int channels);

#endif
