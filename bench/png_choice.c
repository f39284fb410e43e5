/* `png_choice IMAGE.png REPEAT`: the PNG encoder's settings measured on a
 * rendered frame (make bench's PNG rows, bench/run.sh): the frame is read
 * once, then encoded to memory REPEAT times with each of libpng's
 * settings below, and each prints "NAME_what=its description",
 * "NAME_s=median seconds" and "NAME_bytes=size". The settings are the
 * table in main: libpng's simplified writer with PNG_IMAGE_FLAG_FAST
 * (what sewerrt used before issue 11), libpng's defaults, the filters
 * and zlib settings around sewerrt's, and sewerrt's own encoder
 * (src/image/png_writer.c: the same settings in parts, on 1 and 2
 * threads).
 *
 * Every encoding is decoded again and compared with the frame, so a row
 * is never a setting that lost pixels. */
#define _POSIX_C_SOURCE 200809L
#include <png.h>
#include <setjmp.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <zlib.h>

#include "image/image_impl.h"

static double now(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

struct sink {
	unsigned char *buf;
	size_t n, cap;
};

static void sink_write(png_structp png, png_bytep data, png_size_t len)
{
	struct sink *s = png_get_io_ptr(png);
	if (s->n + len > s->cap) {
		size_t cap = 2 * (s->n + len);
		unsigned char *p = realloc(s->buf, cap);
		if (!p)
			png_error(png, "out of memory");
		s->buf = p;
		s->cap = cap;
	}
	memcpy(s->buf + s->n, data, len);
	s->n += len;
}

static void sink_flush(png_structp png)
{
	(void)png;
}

/* One encoding by libpng's low-level writer; false on failure. */
static bool encode(const unsigned char *rgb, int w, int h, int filter, int level, int strategy,
		   struct sink *out)
{
	out->n = 0;
	png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
	png_infop info = png ? png_create_info_struct(png) : NULL;
	if (!info) {
		png_destroy_write_struct(&png, NULL);
		return false;
	}
	if (setjmp(png_jmpbuf(png))) {
		png_destroy_write_struct(&png, &info);
		return false;
	}
	png_set_write_fn(png, out, sink_write, sink_flush);
	png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, 8, PNG_COLOR_TYPE_RGB,
		     PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
	png_set_sRGB(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
	if (filter >= 0)
		png_set_filter(png, PNG_FILTER_TYPE_BASE, filter);
	if (level >= 0)
		png_set_compression_level(png, level);
	if (strategy >= 0)
		png_set_compression_strategy(png, strategy);
	png_write_info(png, info);
	for (int y = 0; y < h; y++)
		png_write_row(png, rgb + (size_t)y * w * 3);
	png_write_end(png, NULL);
	png_destroy_write_struct(&png, &info);
	return true;
}

static bool encode_fast(const unsigned char *rgb, int w, int h, struct sink *out)
{
	png_image pi;
	memset(&pi, 0, sizeof pi);
	pi.version = PNG_IMAGE_VERSION;
	pi.width = (png_uint_32)w;
	pi.height = (png_uint_32)h;
	pi.format = PNG_FORMAT_RGB;
	pi.flags = PNG_IMAGE_FLAG_FAST;
	png_alloc_size_t size = out->cap;
	if (!png_image_write_to_memory(&pi, out->buf, &size, 0, rgb, 0, NULL)) {
		png_image_free(&pi);
		return false;
	}
	out->n = size;
	return true;
}

/* sewerrt's own encoder (image_png_encode) on threads threads, into the
 * sink through a memory stream. */
static bool encode_ours(const unsigned char *rgb, int w, int h, int threads, struct sink *out)
{
	char *mem = NULL;
	size_t n = 0;
	FILE *f = open_memstream(&mem, &n);
	if (!f)
		return false;
	bool ok = image_png_encode(f, "frame", w, h, 3, rgb, threads, NULL);
	ok = fclose(f) == 0 && ok && n <= out->cap;
	if (ok) {
		memcpy(out->buf, mem, n);
		out->n = n;
	}
	free(mem);
	return ok;
}

/* Does the encoding decode to the frame? */
static bool same(const struct sink *s, const unsigned char *rgb, int w, int h)
{
	png_image pi;
	memset(&pi, 0, sizeof pi);
	pi.version = PNG_IMAGE_VERSION;
	if (!png_image_begin_read_from_memory(&pi, s->buf, s->n))
		return false;
	pi.format = PNG_FORMAT_RGB;
	size_t n = (size_t)w * h * 3;
	unsigned char *back = malloc(n);
	bool ok = back && (int)pi.width == w && (int)pi.height == h &&
		  png_image_finish_read(&pi, NULL, back, 0, NULL) && memcmp(back, rgb, n) == 0;
	png_image_free(&pi);
	free(back);
	return ok;
}

static int cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

int main(int argc, char **argv)
{
	if (argc != 3) {
		fprintf(stderr, "usage: png_choice IMAGE.png REPEAT\n");
		return 2;
	}
	int repeat = atoi(argv[2]);
	if (repeat < 1 || repeat > 100)
		repeat = 3;
	png_image pi;
	memset(&pi, 0, sizeof pi);
	pi.version = PNG_IMAGE_VERSION;
	if (!png_image_begin_read_from_file(&pi, argv[1])) {
		fprintf(stderr, "png_choice: %s: %s\n", argv[1], pi.message);
		return 1;
	}
	pi.format = PNG_FORMAT_RGB;
	int w = (int)pi.width, h = (int)pi.height;
	unsigned char *rgb = malloc((size_t)w * h * 3);
	if (!rgb || !png_image_finish_read(&pi, NULL, rgb, 0, NULL)) {
		fprintf(stderr, "png_choice: %s: %s\n", argv[1], pi.message);
		return 1;
	}
	/* the settings, and what the bench's rows call them (bench/run.sh
	 * reads both from the output: this table is their one list) */
	static const struct {
		const char *name, *what;
		int filter, level, strategy; /* -1: libpng's default */
	} set[] = {
		{"fast", "libpng's fast writer (no filter, zlib 3: sewerrt's before)", 0, 0, 0},
		{"default", "libpng's defaults (adaptive filter, zlib 6)", -1, -1, -1},
		{"none_1", "no filter, zlib 1", PNG_FILTER_NONE, 1, -1},
		{"sub_rle", "Sub filter, zlib 1, run-length (sewerrt's, before its own encoder)",
		 PNG_FILTER_SUB, 1, Z_RLE},
		{"up_1", "Up filter, zlib 1", PNG_FILTER_UP, 1, -1},
		{"up_rle", "Up filter, zlib 1, run-length", PNG_FILTER_UP, 1, Z_RLE},
		/* filter -2: sewerrt's own encoder (image/png_writer.c), the
		 * same settings in parts of 1 MiB, on level (1 or 2) threads */
		{"parts_1", "sewerrt's encoder: Sub, zlib 1, run-length in parts, 1 thread", -2, 1, 0},
		{"parts_2", "sewerrt's encoder, 2 threads", -2, 2, 0},
	};
	struct sink s = {.cap = (size_t)w * h * 3 + 65536};
	s.buf = malloc(s.cap);
	double *t = malloc((size_t)repeat * sizeof *t);
	if (!s.buf || !t)
		return 1;
	for (size_t k = 0; k < sizeof set / sizeof *set; k++) {
		for (int r = 0; r < repeat; r++) {
			double t0 = now();
			bool ok = k == 0 ? encode_fast(rgb, w, h, &s)
				  : set[k].filter == -2 ? encode_ours(rgb, w, h, set[k].level, &s)
							: encode(rgb, w, h, set[k].filter, set[k].level,
								 set[k].strategy, &s);
			t[r] = now() - t0;
			if (!ok) {
				fprintf(stderr, "png_choice: %s: the encoder failed\n", set[k].name);
				return 1;
			}
		}
		if (!same(&s, rgb, w, h)) {
			fprintf(stderr, "png_choice: %s: the file does not decode to the frame\n",
				set[k].name);
			return 1;
		}
		qsort(t, (size_t)repeat, sizeof *t, cmp_double);
		printf("%s_what=%s\n%s_s=%.6f\n%s_bytes=%zu\n", set[k].name, set[k].what,
		       set[k].name, t[repeat / 2], set[k].name, s.n);
	}
	free(t);
	free(s.buf);
	free(rgb);
	return 0;
}
