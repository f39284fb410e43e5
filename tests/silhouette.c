#include "silhouette.h"

#include <math.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>

#define PI_ 3.14159265358979323846

static int nearest(struct srt_color c, const struct srt_color *palette, int n, double tol)
{
	for (int k = 0; k < n; k++)
		if (fabs(c.r - palette[k].r) <= tol && fabs(c.g - palette[k].g) <= tol &&
		    fabs(c.b - palette[k].b) <= tol)
			return k;
	return -1;
}

static bool labels_alloc(struct labels *out, int w, int h)
{
	out->width = w;
	out->height = h;
	out->label = malloc((size_t)w * (size_t)h * sizeof *out->label);
	return out->label != NULL;
}

bool labels_from_image(struct labels *out, const struct srt_image *img,
		       const struct srt_color *palette, int n, double tol)
{
	int w = srt_image_width(img), h = srt_image_height(img);
	if (!labels_alloc(out, w, h))
		return false;
	for (int y = 0; y < h; y++)
		for (int x = 0; x < w; x++)
			out->label[(size_t)y * w + x] =
				srt_image_mask(img, x, y)
					? nearest(srt_image_pixel(img, x, y), palette, n, tol)
					: -1;
	return true;
}

bool labels_from_png(struct labels *out, const char *path,
		     const struct srt_color *palette, int n)
{
	png_image png = {.version = PNG_IMAGE_VERSION};
	out->label = NULL;
	if (!png_image_begin_read_from_file(&png, path))
		return false;
	png.format = PNG_FORMAT_RGB;
	size_t stride = PNG_IMAGE_ROW_STRIDE(png);
	unsigned char *buf = malloc(PNG_IMAGE_BUFFER_SIZE(png, stride));
	if (!buf || !png_image_finish_read(&png, NULL, buf, (png_int_32)stride, NULL) ||
	    !labels_alloc(out, (int)png.width, (int)png.height)) {
		png_image_free(&png);
		free(buf);
		return false;
	}
	for (int y = 0; y < out->height; y++)
		for (int x = 0; x < out->width; x++) {
			const unsigned char *p = buf + (size_t)y * stride + 3 * (size_t)x;
			struct srt_color c = {p[0] >= 128, p[1] >= 128, p[2] >= 128};
			out->label[(size_t)y * out->width + x] = nearest(c, palette, n, 0.25);
		}
	free(buf);
	return true;
}

void labels_free(struct labels *l)
{
	free(l->label);
	l->label = NULL;
}

void silhouettes(const struct labels *l, int n, struct silhouette *out)
{
	double *sx = calloc((size_t)n, sizeof *sx), *sy = calloc((size_t)n, sizeof *sy);
	for (int k = 0; k < n; k++)
		out[k] = (struct silhouette){0, NAN, NAN, l->width, l->height, -1, -1};
	for (int y = 0; y < l->height; y++)
		for (int x = 0; x < l->width; x++) {
			int k = l->label[(size_t)y * l->width + x];
			if (k < 0 || k >= n)
				continue;
			struct silhouette *s = &out[k];
			s->count++;
			if (sx && sy) {
				sx[k] += x + 0.5;
				sy[k] += y + 0.5;
			}
			s->x0 = x < s->x0 ? x : s->x0;
			s->x1 = x > s->x1 ? x : s->x1;
			s->y0 = y < s->y0 ? y : s->y0;
			s->y1 = y > s->y1 ? y : s->y1;
		}
	for (int k = 0; k < n && sx && sy; k++)
		if (out[k].count) {
			out[k].cx = sx[k] / out[k].count;
			out[k].cy = sy[k] / out[k].count;
		}
	free(sx);
	free(sy);
}

int labels_differ(const struct labels *a, const struct labels *b)
{
	int d = 0;
	for (size_t k = 0; k < (size_t)a->width * a->height; k++)
		d += a->label[k] != b->label[k];
	return d;
}

double silhouette_radius(const struct silhouette *s)
{
	return sqrt(s->count / PI_);
}
