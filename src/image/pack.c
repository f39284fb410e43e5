/* A rectangle of every plane as bytes, so that tiles rendered in several
 * processes come together in one image (docs/distributed.md): a header,
 * then each plane's rows of the rectangle as the image stores them. The
 * byte order is the machine's: a cluster of one architecture. */
#include <stdint.h>
#include <string.h>

#include "core/error.h"
#include "image/image_impl.h"

#define PACK_MAGIC 0x50545253u /* "SRTP" read little-endian */

struct pack_header {
	uint32_t magic;
	uint32_t aovs;
	int32_t width, height;
	int32_t x0, y0, x1, y1;
};

/* One plane: where it is and how many bytes a pixel. */
struct plane {
	uint8_t *data;
	size_t bytes;
};

/* The planes img holds for aovs, colour and mask first: the packing
 * order. */
static int planes_of(const struct srt_image *img, struct plane p[7])
{
	int n = 0;
	p[n++] = (struct plane){.data = (uint8_t *)img->rgb, .bytes = 3 * sizeof(float)};
	p[n++] = (struct plane){.data = img->mask, .bytes = 1};
	if (img->aovs & SRT_AOV_DISTANCE)
		p[n++] = (struct plane){.data = (uint8_t *)img->distance, .bytes = sizeof(double)};
	if (img->aovs & SRT_AOV_DEPTH)
		p[n++] = (struct plane){.data = (uint8_t *)img->depth, .bytes = sizeof(double)};
	if (img->aovs & SRT_AOV_NORMAL)
		p[n++] = (struct plane){.data = (uint8_t *)img->normal, .bytes = 3 * sizeof(float)};
	if (img->aovs & SRT_AOV_OBJECT_ID)
		p[n++] = (struct plane){.data = (uint8_t *)img->object_id,
					.bytes = sizeof(int32_t)};
	if (img->aovs & SRT_AOV_POSITION)
		p[n++] = (struct plane){.data = (uint8_t *)img->position,
					.bytes = 3 * sizeof(double)};
	return n;
}

static bool rect_inside(const struct srt_image *img, struct srt_rect r)
{
	return r.x0 >= 0 && r.y0 >= 0 && r.x0 < r.x1 && r.y0 < r.y1 && r.x1 <= img->width &&
	       r.y1 <= img->height;
}

static size_t packed_bytes(unsigned aovs, struct srt_rect r)
{
	size_t pixels = (size_t)(r.x1 - r.x0) * (size_t)(r.y1 - r.y0);
	return sizeof(struct pack_header) + pixels * (3 * sizeof(float) + 1 + image_aov_bytes(aovs));
}

size_t srt_image_pack_size(const struct srt_image *img, struct srt_rect r)
{
	return img && rect_inside(img, r) ? packed_bytes(img->aovs, r) : 0;
}

bool srt_image_pack(const struct srt_image *img, struct srt_rect r, void *buf, size_t n,
		    struct srt_error *err)
{
	size_t need = srt_image_pack_size(img, r);
	if (!need)
		return error_fail(err, SRT_ERR_INVALID,
				  "image: pack: the rectangle %d,%d .. %d,%d is empty or "
				  "outside the %d x %d image", r.x0, r.y0, r.x1, r.y1,
				  img ? img->width : 0, img ? img->height : 0);
	if (!buf || n < need)
		return error_fail(err, SRT_ERR_INVALID,
				  "image: pack: the rectangle needs %zu bytes, given %zu", need, n);
	struct pack_header h = {.magic = PACK_MAGIC, .aovs = img->aovs, .width = img->width,
				.height = img->height, .x0 = r.x0, .y0 = r.y0, .x1 = r.x1,
				.y1 = r.y1};
	uint8_t *out = buf;
	memcpy(out, &h, sizeof h);
	out += sizeof h;
	struct plane p[7];
	int np = planes_of(img, p);
	size_t row = (size_t)(r.x1 - r.x0);
	for (int k = 0; k < np; k++)
		for (int y = r.y0; y < r.y1; y++) {
			size_t at = ((size_t)y * img->width + r.x0) * p[k].bytes;
			memcpy(out, p[k].data + at, row * p[k].bytes);
			out += row * p[k].bytes;
		}
	return true;
}

bool srt_image_unpack(struct srt_image *img, const void *buf, size_t n, struct srt_error *err)
{
	struct pack_header h;
	if (!img || !buf || n < sizeof h)
		return error_fail(err, SRT_ERR_INVALID, "image: unpack: %zu bytes are no packed "
				  "rectangle", n);
	memcpy(&h, buf, sizeof h);
	struct srt_rect r = {h.x0, h.y0, h.x1, h.y1};
	if (h.magic != PACK_MAGIC || (h.aovs & ~(unsigned)SRT_AOV_ALL))
		return error_fail(err, SRT_ERR_INVALID, "image: unpack: the bytes are no packed "
				  "rectangle");
	if (h.width != img->width || h.height != img->height || !rect_inside(img, r))
		return error_fail(err, SRT_ERR_INVALID,
				  "image: unpack: a rectangle %d,%d .. %d,%d of a %d x %d image, "
				  "not of this %d x %d one", r.x0, r.y0, r.x1, r.y1, h.width,
				  h.height, img->width, img->height);
	if (n != packed_bytes(h.aovs, r))
		return error_fail(err, SRT_ERR_INVALID,
				  "image: unpack: %zu bytes, the rectangle's planes take %zu", n,
				  packed_bytes(h.aovs, r));
	if (img->aovs != h.aovs) {
		if (img->aovs)
			return error_fail(err, SRT_ERR_INVALID,
					  "image: unpack: the image holds ground truth 0x%x, the "
					  "bytes 0x%x", img->aovs, h.aovs);
		if (!image_alloc_aovs(img, h.aovs, err))
			return false;
	}
	const uint8_t *in = (const uint8_t *)buf + sizeof h;
	struct plane p[7];
	int np = planes_of(img, p);
	size_t row = (size_t)(r.x1 - r.x0);
	for (int k = 0; k < np; k++)
		for (int y = r.y0; y < r.y1; y++) {
			size_t at = ((size_t)y * img->width + r.x0) * p[k].bytes;
			memcpy(p[k].data + at, in, row * p[k].bytes);
			in += row * p[k].bytes;
		}
	return true;
}
