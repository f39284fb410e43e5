/* imgcmp: compares two 8-bit PNG images of the same size, for make bench.
 *
 *   imgcmp A.png B.png [DIFF.png]
 *
 * Prints one line of key=value pairs:
 *   psnr=DB within8=SHARE maxdiff=LEVELS pixels=N
 * psnr over the R, G and B samples (peak 255; "inf" for equal images),
 * within8 the share of pixels whose three channels all differ by at most 8
 * levels, maxdiff the largest channel difference. DIFF.png, when given,
 * is the absolute difference scaled by 4 (clamped), to look at.
 * Exit status: 0 compared, 1 unreadable or mismatched images, 2 usage. */
#include <math.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct rgb8_image {
	png_uint_32 width, height;
	unsigned char *rgb; /* width * height * 3 */
};

static int read_png(const char *path, struct rgb8_image *img)
{
	png_image pi;
	memset(&pi, 0, sizeof pi);
	pi.version = PNG_IMAGE_VERSION;
	if (!png_image_begin_read_from_file(&pi, path)) {
		fprintf(stderr, "imgcmp: %s: %s\n", path, pi.message);
		return -1;
	}
	pi.format = PNG_FORMAT_RGB;
	img->width = pi.width;
	img->height = pi.height;
	img->rgb = malloc(PNG_IMAGE_SIZE(pi));
	if (!img->rgb) {
		png_image_free(&pi);
		fprintf(stderr, "imgcmp: %s: out of memory\n", path);
		return -1;
	}
	/* No colour-space conversion: both files hold sRGB-encoded values and
	 * are compared as stored. */
	if (!png_image_finish_read(&pi, NULL, img->rgb, 0, NULL)) {
		fprintf(stderr, "imgcmp: %s: %s\n", path, pi.message);
		free(img->rgb);
		img->rgb = NULL;
		return -1;
	}
	return 0;
}

static int write_diff(const char *path, const struct rgb8_image *a,
		      const struct rgb8_image *b)
{
	size_t n = (size_t)a->width * a->height * 3;
	unsigned char *d = malloc(n);
	if (!d)
		return -1;
	for (size_t k = 0; k < n; k++) {
		int v = 4 * abs((int)a->rgb[k] - (int)b->rgb[k]);
		d[k] = (unsigned char)(v > 255 ? 255 : v);
	}
	png_image pi;
	memset(&pi, 0, sizeof pi);
	pi.version = PNG_IMAGE_VERSION;
	pi.width = a->width;
	pi.height = a->height;
	pi.format = PNG_FORMAT_RGB;
	int ok = png_image_write_to_file(&pi, path, 0, d, 0, NULL);
	free(d);
	if (!ok) {
		fprintf(stderr, "imgcmp: %s: %s\n", path, pi.message);
		return -1;
	}
	return 0;
}

int main(int argc, char **argv)
{
	if (argc < 3 || argc > 4) {
		fprintf(stderr, "usage: imgcmp A.png B.png [DIFF.png]\n");
		return 2;
	}
	struct rgb8_image a = {0}, b = {0};
	int status = 1;
	if (read_png(argv[1], &a) != 0 || read_png(argv[2], &b) != 0)
		goto free_images;
	if (a.width != b.width || a.height != b.height) {
		fprintf(stderr, "imgcmp: %s is %ux%u, %s is %ux%u\n", argv[1],
			(unsigned)a.width, (unsigned)a.height, argv[2],
			(unsigned)b.width, (unsigned)b.height);
		goto free_images;
	}
	size_t pixels = (size_t)a.width * a.height;
	double sq = 0.0;
	size_t within8 = 0;
	int maxdiff = 0;
	for (size_t p = 0; p < pixels; p++) {
		int worst = 0;
		for (int c = 0; c < 3; c++) {
			int d = abs((int)a.rgb[3 * p + c] - (int)b.rgb[3 * p + c]);
			sq += (double)d * d;
			if (d > worst)
				worst = d;
		}
		if (worst <= 8)
			within8++;
		if (worst > maxdiff)
			maxdiff = worst;
	}
	double mse = sq / (3.0 * (double)pixels);
	if (mse > 0.0)
		printf("psnr=%.2f", 10.0 * log10(255.0 * 255.0 / mse));
	else
		printf("psnr=inf");
	printf(" within8=%.4f maxdiff=%d pixels=%zu\n", (double)within8 / (double)pixels,
	       maxdiff, pixels);
	status = 0;
	if (argc == 4 && write_diff(argv[3], &a, &b) != 0)
		status = 1;
free_images:
	free(a.rgb);
	free(b.rgb);
	return status;
}
