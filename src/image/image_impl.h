#ifndef SRT_IMAGE_IMPL_H
#define SRT_IMAGE_IMPL_H

#include <stdint.h>
#include <stdio.h>

#include "sewerrt/sewerrt.h"

/* Linear RGB, 3 floats a pixel, rows top to bottom; mask 1 where the
 * camera gave the pixel a ray. The ground-truth buffers (NULL unless the
 * render kept them) hold the pixel centre's primary hit: distance and
 * position in double, so that re-projecting a hit stays exact to well
 * under a thousandth of a pixel; NaN where there is no ray, +inf (id -1)
 * where the ray hits nothing. */
struct srt_image {
	int width, height;
	float *rgb;
	uint8_t *mask;
	unsigned aovs;
	double *distance, *depth; /* 1 a pixel */
	float *normal;            /* 3 a pixel */
	int32_t *object_id;       /* 1 a pixel */
	double *position;         /* 3 a pixel */
	/* threads its writers may use: the render's, 1 for an image made
	 * otherwise (the PNG's bytes do not depend on it, png_writer.c) */
	int threads;
};

/* A zeroed buffer for pixels (huge pages when large); free() frees it. */
void *image_buffer(size_t bytes);

/* Bytes a pixel the buffers of aovs take. */
size_t image_aov_bytes(unsigned aovs);
/* Allocates the buffers of aovs, filled with "no ray". */
bool image_alloc_aovs(struct srt_image *img, unsigned aovs, struct srt_error *err);
/* The values an output of kind holds at pixel index k (1 or 3 used). */
void image_output_values(const struct srt_image *img, enum srt_output_kind kind,
			 size_t k, double v[3]);
/* The name of kind in messages ("distance"). */
const char *image_output_name(enum srt_output_kind kind);
/* Does img hold what an output of kind needs? */
bool image_has_output(const struct srt_image *img, enum srt_output_kind kind);

/* Encodes 8-bit rows (channels 1 or 3, already sRGB or linear as meant)
 * as PNG to f, on up to threads threads (the bytes do not depend on it). */
bool image_png_encode(FILE *f, const char *path, int width, int height, int channels,
		      const uint8_t *buf, int threads, struct srt_error *err);

/* sRGB transfer function (IEC 61966-2-1) of a linear value, to 0..255. */
uint8_t image_srgb8(double linear);
/* The same for n values at once (a whole image). */
void image_srgb8_encode(const float *in, uint8_t *out, size_t n);

/* One output of a set as its writer sees it: the image, the camera (NULL
 * when the set was written without one) and the output asked for (kind,
 * path, flags, depth_scale). */
struct image_output {
	const struct srt_image *img;
	const struct srt_camera *cam;
	const struct srt_output *out;
};

/* An image writer: encodes the output o to the open file f. */
struct image_writer {
	const char *extension; /* ".png" */
	bool (*write)(const struct image_output *o, FILE *f, const char *path,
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
/* Channels of an output kind (1 or 3), and of its PNG. */
int image_output_channels(enum srt_output_kind kind);
int image_png_channels(enum srt_output_kind kind);

/* Writers of the ground truth and the HDR colour. */
bool image_write_pfm(const struct srt_image *img, enum srt_output_kind kind, FILE *f,
		     const char *path, struct srt_error *err);
bool image_write_preview_png(const struct srt_image *img, enum srt_output_kind kind,
			     FILE *f, const char *path, struct srt_error *err);

/* TUM RGB-D depth (SRT_OUTPUT_DEPTH16): the 16-bit value of a depth,
 * round(depth x scale), 0 (TUM's "no measurement") for no ray, no hit,
 * a negative or non-finite depth, and one past 65535; and the PNG of them
 * (16-bit grey, big-endian as PNG stores it). */
uint16_t image_depth16(double depth, double scale);
bool image_write_depth16_png(const struct srt_image *img, double scale, FILE *f,
			     const char *path, struct srt_error *err);

/* OpenEXR (exr_writer.c): the whole frame for SRT_OUTPUT_COLOR, one
 * ground truth's channels for the others, the camera in the header when
 * o->cam is given. */
bool image_write_exr(const struct image_output *o, FILE *f, const char *path,
		     struct srt_error *err);

#endif
