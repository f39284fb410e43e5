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

/* The preview of plane kind into buf, ch bytes a pixel: the PNG's
 * channels (image_png_channels), or 3 for a picture on a screen (a grey
 * value then fills all three). */
static void preview_fill(const struct srt_image *img, enum srt_output_kind kind, uint8_t *buf,
			 int ch)
{
	size_t n = (size_t)img->width * img->height;
	/* range of the finite values, per channel */
	double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
	for (size_t k = 0; k < n; k++) {
		double v[3];
		image_output_values(img, kind, k, v);
		for (int c = 0; c < image_output_channels(kind); c++)
			if (isfinite(v[c])) {
				lo[c] = fmin(lo[c], v[c]);
				hi[c] = fmax(hi[c], v[c]);
			}
	}
	for (size_t k = 0; k < n; k++) {
		double v[3];
		uint8_t *px = buf + k * ch;
		image_output_values(img, kind, k, v);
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
		case SRT_OUTPUT_DISTANCE:
		case SRT_OUTPUT_DEPTH: {
			double span = hi[0] > lo[0] ? hi[0] - lo[0] : 1.0;
			px[0] = isfinite(v[0]) ? to8(1.0 - 0.85 * (v[0] - lo[0]) / span) : 0;
			break;
		}
		default:
			for (int c = 0; c < ch; c++) {
				double span = hi[c] > lo[c] ? hi[c] - lo[c] : 1.0;
				px[c] = isfinite(v[c]) ? to8(0.1 + 0.9 * (v[c] - lo[c]) / span) : 0;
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
	preview_fill(img, kind, buf, ch);
	bool ok = image_png_encode(f, path, img->width, img->height, ch, buf, err);
	free(buf);
	return ok;
}

bool srt_image_picture(const struct srt_image *img, enum srt_output_kind kind, uint8_t *dst,
		       size_t n, struct srt_error *err)
{
	size_t pixels = (size_t)img->width * img->height;
	if (srt_image_channels(kind) == 0 || !image_has_output(img, kind))
		return error_fail(err, SRT_ERR_INVALID, "image: no %s plane in this render",
				  image_output_name(kind));
	if (!dst || n < 3 * pixels)
		return error_fail(err, SRT_ERR_INVALID,
				  "image: a %d x %d picture needs %zu bytes, given %zu",
				  img->width, img->height, 3 * pixels, n);
	if (kind == SRT_OUTPUT_COLOR) {
		image_srgb8_encode(img->rgb, dst, 3 * pixels);
	} else if (kind == SRT_OUTPUT_MASK) {
		/* as the mask's PNG (image_write_mask_png), not a preview
		 * stretched over its range */
		for (size_t k = 0; k < pixels; k++)
			dst[3 * k] = dst[3 * k + 1] = dst[3 * k + 2] = img->mask[k] ? 255 : 0;
	} else {
		preview_fill(img, kind, dst, 3);
	}
	return true;
}
