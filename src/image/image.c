#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "core/big_alloc.h"
#include "core/error.h"
#include "image/image_impl.h"
#include "math/srgb.h"

void *image_buffer(size_t bytes)
{
	/* zeroed; its pages first touched by the workers that fill them, in
	 * parallel (a memset here was a serial twentieth of a 1080p render) */
	return big_calloc(bytes);
}

struct srt_image *srt_image_create(int width, int height, struct srt_error *err)
{
	if (width <= 0 || height <= 0 || width > SRT_MAX_IMAGE_SIDE ||
	    height > SRT_MAX_IMAGE_SIDE) {
		error_fail(err, SRT_ERR_INVALID, "width/height: %d x %d is outside 1..%d",
			 width, height, SRT_MAX_IMAGE_SIDE);
		return NULL;
	}
	size_t n = (size_t)width * (size_t)height;
	/* refuse what cannot fit in memory rather than let the system thrash
	 * or kill the process half-way */
	double need = (double)n * (3 * sizeof(float) + 1);
	double have = (double)sysconf(_SC_PHYS_PAGES) * (double)sysconf(_SC_PAGESIZE);
	if (have > 0 && need > have) {
		error_fail(err, SRT_ERR_NOMEM,
			 "width/height: a %d x %d image needs %.1f GiB, more than the "
			 "machine's %.1f GiB", width, height, need / (1 << 30),
			 have / (1 << 30));
		return NULL;
	}
	struct srt_image *img = calloc(1, sizeof *img);
	if (img) {
		img->width = width;
		img->height = height;
		img->threads = 1;
		img->rgb = image_buffer(n * 3 * sizeof *img->rgb);
		img->mask = image_buffer(n);
	}
	if (!img || !img->rgb || !img->mask) {
		srt_image_destroy(img);
		error_fail(err, SRT_ERR_NOMEM, "out of memory for a %d x %d image", width, height);
		return NULL;
	}
	return img;
}

void srt_image_destroy(struct srt_image *img)
{
	if (!img)
		return;
	free(img->rgb);
	free(img->mask);
	free(img->distance);
	free(img->depth);
	free(img->normal);
	free(img->object_id);
	free(img->position);
	free(img);
}

int srt_image_width(const struct srt_image *img) { return img->width; }
int srt_image_height(const struct srt_image *img) { return img->height; }

struct srt_color srt_image_pixel(const struct srt_image *img, int x, int y)
{
	const float *p = img->rgb + 3 * ((size_t)y * img->width + x);
	return (struct srt_color){p[0], p[1], p[2]};
}

void srt_image_set_pixel(struct srt_image *img, int x, int y, struct srt_color c)
{
	float *p = img->rgb + 3 * ((size_t)y * img->width + x);
	p[0] = (float)c.r;
	p[1] = (float)c.g;
	p[2] = (float)c.b;
}

uint8_t srt_image_mask(const struct srt_image *img, int x, int y)
{
	return img->mask[(size_t)y * img->width + x];
}

/* The encoded level k starts where the transfer function reaches
 * (k - 1/2) / 255: 255 thresholds in linear light, found once by
 * bisecting the formula itself (so the levels are exactly the formula's).
 * A value is then looked up by its exponent and top 8 mantissa bits:
 * each such bucket (0.4 % wide) holds at most one threshold, since
 * neighbouring thresholds are at least 0.9 % apart, so the bucket's first
 * level and that threshold decide. This replaced a pow per channel, a
 * twentieth of a render's time. */
#define SRGB_MIN_EXP (-14) /* below 2^-14 < the first threshold: level 0 */
#define SRGB_BUCKETS ((-SRGB_MIN_EXP) * 256)
static double srgb_threshold[256];
static struct {
	double next;  /* the threshold inside the bucket, or +inf */
	uint8_t level; /* the level at the bucket's start */
} srgb_bucket[SRGB_BUCKETS];
/* The same buckets for single-precision values (the image's own), split
 * into a byte and a float array (17 KB, where the doubles' table is 57 KB:
 * it stays in the first-level cache while a frame is encoded). A float c
 * is at least a double threshold t exactly when it is at least the
 * smallest float not below t, which srgb_next_f holds. */
static uint8_t srgb_level_f[SRGB_BUCKETS];
static float srgb_next_f[SRGB_BUCKETS];
static pthread_once_t srgb_once = PTHREAD_ONCE_INIT;


/* The level of c by the thresholds: the last k with threshold[k] <= c. */
static int srgb_search(double c)
{
	int k = 0;
	for (int step = 128; step > 0; step >>= 1)
		if (k + step < 256 && c >= srgb_threshold[k + step])
			k += step;
	return k;
}

static int srgb_index(double c)
{
	uint64_t bits;
	memcpy(&bits, &c, sizeof bits);
	int e = (int)(bits >> 52) - 1023; /* c in [2^e, 2^(e+1)) */
	return (e - SRGB_MIN_EXP) * 256 + (int)(bits >> 44 & 0xff);
}

static void srgb_init(void)
{
	for (int k = 1; k < 256; k++) {
		double lo = 0.0, hi = 1.0;
		for (int it = 0; it < 64; it++) {
			double mid = 0.5 * (lo + hi);
			if ((int)(srgb_encode(mid) * 255.0 + 0.5) >= k)
				hi = mid;
			else
				lo = mid;
		}
		srgb_threshold[k] = hi;
	}
	for (int b = 0; b < SRGB_BUCKETS; b++) {
		int e = b / 256 + SRGB_MIN_EXP, m = b % 256;
		double start = ldexp(1.0 + m / 256.0, e), end = ldexp(1.0 + (m + 1) / 256.0, e);
		int level = srgb_search(start);
		srgb_bucket[b].level = (uint8_t)level;
		srgb_bucket[b].next = level < 255 && srgb_threshold[level + 1] < end
					      ? srgb_threshold[level + 1] : INFINITY;
		double next = srgb_bucket[b].next;
		float up = (float)next;
		if ((double)up < next)
			up = nextafterf(up, INFINITY);
		srgb_level_f[b] = (uint8_t)level;
		srgb_next_f[b] = up;
	}
}

static inline uint8_t srgb_lookup(double c)
{
	if (!(c >= 0x1p-14))
		return 0; /* also NaN and negatives */
	if (c >= 1.0)
		return 255;
	int b = srgb_index(c);
	return (uint8_t)(srgb_bucket[b].level + (c >= srgb_bucket[b].next));
}

uint8_t image_srgb8(double c)
{
	pthread_once(&srgb_once, srgb_init);
	return srgb_lookup(c);
}

/* srgb_lookup for a float, from its bits: [2^-14, 1) is the bit range
 * [0x38800000, 0x3f800000), where bits >> 15 are the exponent and the top
 * 8 mantissa bits, srgb_index's bucket; +inf and [1, inf) give 255, and
 * what is left (below 2^-14, negatives, NaN) 0. */
static inline uint8_t srgb_lookup_f(float c)
{
	uint32_t bits;
	memcpy(&bits, &c, sizeof bits);
	if (bits - 0x38800000u < 0x3f800000u - 0x38800000u) {
		uint32_t b = (bits >> 15) - (0x38800000u >> 15);
		return (uint8_t)(srgb_level_f[b] + (c >= srgb_next_f[b]));
	}
	return bits >= 0x3f800000u && bits <= 0x7f800000u ? 255 : 0;
}

void image_srgb8_encode(const float *in, uint8_t *out, size_t n)
{
	pthread_once(&srgb_once, srgb_init);
	for (size_t k = 0; k < n; k++)
		out[k] = srgb_lookup_f(in[k]);
}
