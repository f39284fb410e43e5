/* PNG through libpng's simplified API (no setjmp in our code). */
#include <math.h>
#include <png.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "image/image_impl.h"

bool image_png_fits(int width, int height, int channels)
{
	return (double)width * height * channels <= (double)0xFFFFFFFFu;
}

bool image_png_encode(FILE *f, const char *path, int width, int height, int channels,
		      const uint8_t *buf, struct srt_error *err)
{
	if (!image_png_fits(width, height, channels))
		return error_fail(err, SRT_ERR_INVALID, "%s: %d x %d is too large for a PNG",
				path, width, height);
	png_image pi;
	memset(&pi, 0, sizeof pi);
	pi.version = PNG_IMAGE_VERSION;
	pi.width = (png_uint_32)width;
	pi.height = (png_uint_32)height;
	pi.format = channels == 1 ? PNG_FORMAT_GRAY : PNG_FORMAT_RGB;
	/* faster compression for slightly larger files: rendered images are
	 * written once, and zlib at its default level is a large share of a
	 * fast render */
	pi.flags = PNG_IMAGE_FLAG_FAST;
	/* the 8-bit values are already encoded; libpng tags the file sRGB */
	if (!png_image_write_to_stdio(&pi, f, 0, buf, 0, NULL)) {
		error_fail(err, SRT_ERR_IO, "%s: cannot write PNG: %s", path, pi.message);
		png_image_free(&pi);
		return false;
	}
	return true;
}

static bool write_gray_or_rgb(const struct srt_image *img, FILE *f, const char *path,
			      bool mask, struct srt_error *err)
{
	size_t n = (size_t)img->width * img->height;
	int channels = mask ? 1 : 3;
	if (!image_png_fits(img->width, img->height, channels))
		return error_fail(err, SRT_ERR_INVALID, "%s: %d x %d is too large for a PNG",
				path, img->width, img->height);
	uint8_t *buf = malloc(n * channels);
	if (!buf)
		return error_fail(err, SRT_ERR_NOMEM, "%s: out of memory encoding PNG", path);
	if (mask)
		for (size_t k = 0; k < n; k++)
			buf[k] = img->mask[k] ? 255 : 0;
	else
		image_srgb8_encode(img->rgb, buf, 3 * n);
	bool ok = image_png_encode(f, path, img->width, img->height, channels, buf, err);
	free(buf);
	return ok;
}

bool image_write_png(const struct srt_image *img, FILE *f, const char *path,
		     struct srt_error *err)
{
	return write_gray_or_rgb(img, f, path, false, err);
}

bool image_write_mask_png(const struct srt_image *img, FILE *f, const char *path,
			  struct srt_error *err)
{
	return write_gray_or_rgb(img, f, path, true, err);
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
