#include <math.h>
#include <stdlib.h>
#include <unistd.h>

#include "core/error.h"
#include "image/image_impl.h"

struct srt_image *srt_image_create(int width, int height, struct srt_error *err)
{
	if (width <= 0 || height <= 0 || width > SRT_MAX_IMAGE_SIDE ||
	    height > SRT_MAX_IMAGE_SIDE) {
		srt_fail(err, SRT_ERR_INVALID, "width/height: %d x %d is outside 1..%d",
			 width, height, SRT_MAX_IMAGE_SIDE);
		return NULL;
	}
	size_t n = (size_t)width * (size_t)height;
	/* refuse what cannot fit in memory rather than let the system thrash
	 * or kill the process half-way */
	double need = (double)n * (3 * sizeof(float) + 1);
	double have = (double)sysconf(_SC_PHYS_PAGES) * (double)sysconf(_SC_PAGESIZE);
	if (have > 0 && need > have) {
		srt_fail(err, SRT_ERR_NOMEM,
			 "width/height: a %d x %d image needs %.1f GiB, more than the "
			 "machine's %.1f GiB", width, height, need / (1 << 30),
			 have / (1 << 30));
		return NULL;
	}
	struct srt_image *img = calloc(1, sizeof *img);
	if (img) {
		img->width = width;
		img->height = height;
		img->rgb = calloc(n * 3, sizeof *img->rgb);
		img->mask = calloc(n, 1);
	}
	if (!img || !img->rgb || !img->mask) {
		srt_image_destroy(img);
		srt_fail(err, SRT_ERR_NOMEM, "out of memory for a %d x %d image", width, height);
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

uint8_t image_srgb8(double c)
{
	if (!(c > 0.0))
		return 0; /* also NaN */
	if (c >= 1.0)
		return 255;
	double e = c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
	return (uint8_t)(e * 255.0 + 0.5);
}
