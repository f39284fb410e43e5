/* PNG previews of the ground truth, for people (the exact values go to
 * PFM). Distance and depth: grey, nearest white fading to dark grey at
 * the farthest hit; normals: (n + 1) / 2 as RGB; object ids: a distinct
 * colour each; positions: each axis scaled over the hits' range. No ray
 * and no hit are black. */
#include <math.h>
#include <stdlib.h>

#include "core/error.h"
#include "image/image_impl.h"

static uint8_t to8(double v)
{
	if (!(v > 0.0))
		return 0;
	return v >= 1.0 ? 255 : (uint8_t)(v * 255.0 + 0.5);
}

/* A well-spread colour for id (Knuth's multiplicative hash), never black. */
static void id_color(int32_t id, uint8_t *px)
{
	uint32_t h = (uint32_t)id * 2654435761u;
	px[0] = (uint8_t)(64 + (h >> 24) % 192);
	px[1] = (uint8_t)(64 + (h >> 16) % 192);
	px[2] = (uint8_t)(64 + (h >> 8) % 192);
}

/* The preview of plane kind over the rectangle [x0, x0 + w) x [y0, y0 + h)
 * of img into buf, ch bytes a pixel, row-major: the PNG's channels
 * (image_png_channels), or 3 for a picture on a screen (a grey value then
 * fills all three). The scaled planes take their range from the rectangle:
 * the whole image for the PNG. */
static void preview_fill(const struct srt_image *img, enum srt_output_kind kind, int x0, int y0,
			 int w, int h, uint8_t *buf, int ch)
{
	/* range of the finite values, per channel */
	double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
	for (int y = y0; y < y0 + h; y++)
		for (int x = x0; x < x0 + w; x++) {
			double v[3];
			image_output_values(img, kind, (size_t)y * img->width + x, v);
			for (int c = 0; c < image_output_channels(kind); c++)
				if (isfinite(v[c])) {
					lo[c] = fmin(lo[c], v[c]);
					hi[c] = fmax(hi[c], v[c]);
				}
		}
	for (int y = y0; y < y0 + h; y++)
		for (int x = x0; x < x0 + w; x++) {
			double v[3];
			uint8_t *px = buf + ((size_t)(y - y0) * w + (x - x0)) * ch;
			image_output_values(img, kind, (size_t)y * img->width + x, v);
			switch (kind) {
			case SRT_OUTPUT_OBJECT_ID:
				if (v[0] >= 0)
					id_color((int32_t)v[0], px);
				else
					px[0] = px[1] = px[2] = 0;
				break;
			case SRT_OUTPUT_NORMAL:
				for (int c = 0; c < 3; c++)
					px[c] = isfinite(v[c]) && (v[0] || v[1] || v[2])
							? to8((v[c] + 1.0) / 2.0) : 0;
				break;
			case SRT_OUTPUT_MASK:
				/* as the mask's PNG (image_write_mask_png): a ray
				 * white, none black, not scaled over a range */
				px[0] = v[0] > 0 ? 255 : 0;
				break;
			case SRT_OUTPUT_DISTANCE:
			case SRT_OUTPUT_DEPTH: {
				double span = hi[0] > lo[0] ? hi[0] - lo[0] : 1.0;
				px[0] = isfinite(v[0]) ? to8(1.0 - 0.85 * (v[0] - lo[0]) / span) : 0;
				break;
			}
			default:
				for (int c = 0; c < ch; c++) {
					double span = hi[c] > lo[c] ? hi[c] - lo[c] : 1.0;
					px[c] = isfinite(v[c]) ? to8(0.1 + 0.9 * (v[c] - lo[c]) / span)
							       : 0;
				}
				break;
			}
			/* a grey plane shown in colour */
			if (ch == 3 && image_png_channels(kind) == 1)
				px[1] = px[2] = px[0];
		}
}

bool image_write_preview_png(const struct srt_image *img, enum srt_output_kind kind,
			     FILE *f, const char *path, struct srt_error *err)
{
	size_t n = (size_t)img->width * img->height;
	int ch = image_png_channels(kind);
	uint8_t *buf = malloc(n * ch);
	if (!buf)
		return error_fail(err, SRT_ERR_NOMEM, "%s: out of memory encoding PNG", path);
	preview_fill(img, kind, 0, 0, img->width, img->height, buf, ch);
	bool ok = image_png_encode(f, path, img->width, img->height, ch, buf, img->threads, err);
	free(buf);
	return ok;
}

bool srt_image_picture_rect(const struct srt_image *img, enum srt_output_kind kind, int x, int y,
			    int w, int h, uint8_t *dst, size_t n, struct srt_error *err)
{
	if (srt_image_channels(kind) == 0 || !image_has_output(img, kind))
		return error_fail(err, SRT_ERR_INVALID, "image: no %s plane in this render",
				  image_output_name(kind));
	if (w <= 0 || h <= 0 || x < 0 || y < 0 || x > img->width - w || y > img->height - h)
		return error_fail(err, SRT_ERR_INVALID,
				  "image: the rectangle %d x %d at (%d, %d) is not inside the "
				  "%d x %d image", w, h, x, y, img->width, img->height);
	size_t pixels = (size_t)w * h;
	if (!dst || n < 3 * pixels)
		return error_fail(err, SRT_ERR_INVALID,
				  "image: a %d x %d picture needs %zu bytes, given %zu", w, h,
				  3 * pixels, n);
	if (kind != SRT_OUTPUT_COLOR) {
		preview_fill(img, kind, x, y, w, h, dst, 3);
		return true;
	}
	for (int row = 0; row < h; row++)
		image_srgb8_encode(img->rgb + 3 * ((size_t)(y + row) * img->width + x),
				   dst + 3 * (size_t)row * w, 3 * (size_t)w);
	return true;
}

bool srt_image_picture(const struct srt_image *img, enum srt_output_kind kind, uint8_t *dst,
		       size_t n, struct srt_error *err)
{
	return srt_image_picture_rect(img, kind, 0, 0, img->width, img->height, dst, n, err);
}
