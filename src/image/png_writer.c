/* PNG through libpng. 8-bit images go through its low-level writer, row
 * by row, with the settings chosen for a renderer's output (below); the
 * 16-bit depth maps through its simplified API. */
#include <math.h>
#include <png.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h> /* Z_RLE: zlib1g-dev comes with libpng-dev */

#include "core/error.h"
#include "image/image_impl.h"

bool image_png_fits(int width, int height, int channels)
{
	return (double)width * height * channels <= (double)0xFFFFFFFFu;
}

/* What png_rows_encode keeps on the heap: libpng's message, and the row
 * being made. On the heap, not in the function's own variables: those
 * that change between setjmp and longjmp are indeterminate after it
 * (C11 7.13.2.1) unless volatile. */
struct png_work {
	char message[200];
	uint8_t row[]; /* width * channels */
};

/* libpng reports through these: an error must not return (libpng's
 * manual, "Error handling"), so it jumps back to png_rows_encode with the
 * message kept; a warning is dropped, as the library never prints. */
static void png_on_error(png_structp png, png_const_charp msg)
{
	struct png_work *wk = png_get_error_ptr(png);
	snprintf(wk->message, sizeof wk->message, "%s", msg ? msg : "libpng error");
	png_longjmp(png, 1);
}

static void png_on_warning(png_structp png, png_const_charp msg)
{
	(void)png;
	(void)msg;
}

/* Where the rows of png_rows_encode come from: row y, made in scratch
 * (width * channels bytes) or pointing into the caller's own buffer. */
typedef const uint8_t *(*png_row_fn)(void *ctx, int y, uint8_t *scratch);

/* Writes an 8-bit grey or RGB PNG, tagged sRGB, its rows given one at a
 * time by row (no whole-image 8-bit copy).
 *
 * The settings: what a user of a fast renderer waits for after the
 * render is the encoder, and for a rendered frame libpng's defaults
 * (zlib level 6, each row's filter chosen by trying all five) cost more
 * than a fast render of it. Measured on the default scene at 1920 x 1080
 * and the textured bench scene (bench/png_choice.c, in make bench): the
 * Sub filter alone (each byte minus the one a pixel to its left; smooth
 * shading makes it mostly small numbers, in runs) with zlib's level 1 and
 * its run-length strategy gives files 12 to 38 % smaller than no filter
 * at level 3 (libpng's "fast" simplified writer, used before) in a fifth
 * to a third less time; libpng's defaults are smaller still but take six
 * times as long. */
static bool png_rows_encode(FILE *f, const char *path, int width, int height, int channels,
			    png_row_fn row, void *ctx, struct srt_error *err)
{
	if (!image_png_fits(width, height, channels))
		return error_fail(err, SRT_ERR_INVALID, "%s: %d x %d is too large for a PNG",
				path, width, height);
	struct png_work *wk = malloc(sizeof *wk + (size_t)width * channels);
	png_structp png = wk ? png_create_write_struct(PNG_LIBPNG_VER_STRING, wk, png_on_error,
						       png_on_warning)
			     : NULL;
	png_infop info = png ? png_create_info_struct(png) : NULL;
	if (!info) {
		png_destroy_write_struct(png ? &png : NULL, NULL);
		free(wk);
		return error_fail(err, SRT_ERR_NOMEM, "%s: out of memory encoding PNG", path);
	}
	wk->message[0] = '\0';
	if (setjmp(png_jmpbuf(png))) {
		png_destroy_write_struct(&png, &info);
		bool ok = error_fail(err, SRT_ERR_IO, "%s: cannot write PNG: %s", path, wk->message);
		free(wk);
		return ok;
	}
	png_init_io(png, f);
	png_set_IHDR(png, info, (png_uint_32)width, (png_uint_32)height, 8,
		     channels == 1 ? PNG_COLOR_TYPE_GRAY : PNG_COLOR_TYPE_RGB,
		     PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
	/* the 8-bit values are sRGB-encoded (or a mask, which any curve leaves
	 * as it is); the sRGB chunk alone, as libpng's simplified writer tags */
	png_set_sRGB(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
	png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
	png_set_compression_level(png, 1);
	png_set_compression_strategy(png, Z_RLE);
	png_write_info(png, info);
	for (int y = 0; y < height; y++)
		png_write_row(png, row(ctx, y, wk->row));
	png_write_end(png, NULL);
	png_destroy_write_struct(&png, &info);
	free(wk);
	return true;
}

struct png_buffer {
	const uint8_t *buf;
	size_t stride;
};

static const uint8_t *buffer_row(void *ctx, int y, uint8_t *scratch)
{
	(void)scratch;
	const struct png_buffer *b = ctx;
	return b->buf + (size_t)y * b->stride;
}

bool image_png_encode(FILE *f, const char *path, int width, int height, int channels,
		      const uint8_t *buf, struct srt_error *err)
{
	struct png_buffer b = {.buf = buf, .stride = (size_t)width * channels};
	return png_rows_encode(f, path, width, height, channels, buffer_row, &b, err);
}

/* A row of the colour, sRGB-encoded, or of the mask as 0 / 255. */
static const uint8_t *colour_row(void *ctx, int y, uint8_t *scratch)
{
	const struct srt_image *img = ctx;
	size_t w = (size_t)img->width;
	image_srgb8_encode(img->rgb + 3 * w * y, scratch, 3 * w);
	return scratch;
}

static const uint8_t *mask_row(void *ctx, int y, uint8_t *scratch)
{
	const struct srt_image *img = ctx;
	size_t w = (size_t)img->width;
	const uint8_t *m = img->mask + w * y;
	for (size_t k = 0; k < w; k++)
		scratch[k] = m[k] ? 255 : 0;
	return scratch;
}

bool image_write_png(const struct srt_image *img, FILE *f, const char *path,
		     struct srt_error *err)
{
	return png_rows_encode(f, path, img->width, img->height, 3, colour_row, (void *)img,
			       err);
}

bool image_write_mask_png(const struct srt_image *img, FILE *f, const char *path,
			  struct srt_error *err)
{
	return png_rows_encode(f, path, img->width, img->height, 1, mask_row, (void *)img,
			       err);
}

/* TUM RGB-D's depth images ("File Formats", TUM RGB-D benchmark): 16-bit
 * grey PNG, depth x 5000 a metre, 0 for no measurement. */
uint16_t image_depth16(double depth, double scale)
{
	double v = round(depth * scale);
	/* NaN (no ray) and +inf (no hit) fail both tests; a point behind the
	 * camera (a fisheye past 180 degrees) is no measurement either */
	return v >= 0 && v <= 65535 ? (uint16_t)v : 0;
}

bool image_write_depth16_png(const struct srt_image *img, double scale, FILE *f,
			     const char *path, struct srt_error *err)
{
	size_t n = (size_t)img->width * img->height;
	if (!image_png_fits(img->width, img->height, 2))
		return error_fail(err, SRT_ERR_INVALID, "%s: %d x %d is too large for a PNG",
				path, img->width, img->height);
	uint16_t *buf = malloc(n * sizeof *buf);
	if (!buf)
		return error_fail(err, SRT_ERR_NOMEM, "%s: out of memory encoding PNG", path);
	for (size_t k = 0; k < n; k++) {
		double v[3];
		image_output_values(img, SRT_OUTPUT_DEPTH16, k, v);
		buf[k] = image_depth16(v[0], scale);
	}
	png_image pi;
	memset(&pi, 0, sizeof pi);
	pi.version = PNG_IMAGE_VERSION;
	pi.width = (png_uint_32)img->width;
	pi.height = (png_uint_32)img->height;
	/* 16-bit grey: the simplified API takes native-endian values and
	 * stores them big-endian, unchanged when there is no alpha. Not sRGB:
	 * without the flag libpng would tag the file with sRGB's primaries
	 * (cHRM); a depth map has none, and the gAMA 1.0 libpng writes says
	 * the values are linear, which depths are. */
	pi.format = PNG_FORMAT_LINEAR_Y;
	pi.flags = PNG_IMAGE_FLAG_FAST | PNG_IMAGE_FLAG_COLORSPACE_NOT_sRGB;
	bool ok = png_image_write_to_stdio(&pi, f, 0, buf, 0, NULL);
	if (!ok)
		error_fail(err, SRT_ERR_IO, "%s: cannot write PNG: %s", path, pi.message);
	png_image_free(&pi);
	free(buf);
	return ok;
}
