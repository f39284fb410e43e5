/* PNG through libpng. 8-bit images: libpng writes the chunks, their image
 * data compressed here in parts on several threads, with the settings
 * chosen for a renderer's output (below); the 16-bit depth maps through
 * its simplified API. */
#include <math.h>
#include <png.h>
#include <pthread.h>
#include <setjmp.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h> /* the parts' deflate and Adler-32 (deps/build.txt) */

#include "core/error.h"
#include "image/image_impl.h"

bool image_png_fits(int width, int height, int channels)
{
	return (double)width * height * channels <= (double)0xFFFFFFFFu;
}

/* What png_rows_encode keeps on the heap: libpng's message. On the heap,
 * not in the function's own variables: those that change between setjmp
 * and longjmp are indeterminate after it (C11 7.13.2.1) unless volatile. */
struct png_work {
	char message[200];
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

/* The image data (PNG's IDAT) is made in parts of about PNG_PART_BYTES of
 * filtered rows, each part its own deflate stream, the way pigz splits a
 * file: every part but the last ends with a sync flush (an empty stored
 * block, which ends on a byte), so that the parts laid end to end are one
 * zlib stream; each part is raw deflate, the first preceded by zlib's
 * header, and the stream's Adler-32 is combined from the parts' (zlib's
 * adler32_combine). The parts do not depend on the thread count, so
 * neither do the file's bytes: threads only encode several at once, the
 * render's threads (srt_image's threads), so that the encoder no longer
 * runs on one CPU while the others wait. Under the run-length strategy
 * a match reaches one byte back at most, so a part loses nothing of its
 * neighbour's data: the split costs its flush and block headers, a few
 * bytes a part. */
#define PNG_PART_BYTES ((size_t)1 << 20)

struct png_part {
	int y0, y1;   /* its rows */
	uint8_t *out; /* its share of the zlib stream */
	size_t cap;
	size_t n;     /* bytes in out */
	uLong adler;  /* Adler-32 of its filtered rows */
	bool ok;
};

struct png_job {
	int width, channels;
	png_row_fn row;
	void *ctx;
	struct png_part *parts;
	int nparts;
	atomic_int next; /* the next part to take */
};

/* PNG's Sub filter (each byte less the one a pixel, bpp bytes, to its
 * left) of row (len bytes) into out, after the filter's type byte. */
static void filter_sub(const uint8_t *row, size_t len, int bpp, uint8_t *out)
{
	out[0] = PNG_FILTER_VALUE_SUB;
	for (size_t i = 0; i < (size_t)bpp && i < len; i++)
		out[1 + i] = row[i];
	for (size_t i = (size_t)bpp; i < len; i++) /* a loop the compiler vectorises */
		out[1 + i] = (uint8_t)(row[i] - row[i - bpp]);
}

/* Runs deflate on what z holds with flush, growing p's buffer as needed. */
static bool deflate_into(z_stream *z, struct png_part *p, int flush)
{
	for (;;) {
		if (z->avail_out == 0) {
			size_t used = p->cap, cap = 2 * p->cap;
			uint8_t *o = cap <= UINT32_MAX ? realloc(p->out, cap) : NULL;
			if (!o)
				return false;
			p->out = o;
			p->cap = cap;
			z->next_out = o + used;
			z->avail_out = (uInt)(cap - used);
		}
		int rc = deflate(z, flush);
		if (rc == Z_STREAM_ERROR)
			return false;
		if (rc == Z_STREAM_END)
			return true;
		/* all input taken and room left: a flush is then complete
		 * (zlib's manual, deflate); Z_FINISH ends only at Z_STREAM_END */
		if (flush != Z_FINISH && z->avail_in == 0 && z->avail_out > 0)
			return true;
	}
}

/* Part k of j: its rows made, filtered and compressed into p->out by z,
 * a raw deflate stream (reset for each part, so that a thread sets up
 * zlib's state once, not once a part); the first part begins with zlib's
 * two-byte header. scratch and filtered: width * channels and one more
 * byte. */
static bool encode_part(const struct png_job *j, int k, z_stream *z, uint8_t *scratch,
			uint8_t *filtered)
{
	struct png_part *p = &j->parts[k];
	size_t len = (size_t)j->width * j->channels;
	if (deflateReset(z) != Z_OK)
		return false;
	p->cap = deflateBound(z, (uLong)((len + 1) * (size_t)(p->y1 - p->y0))) + 64;
	p->out = malloc(p->cap);
	if (!p->out)
		return false;
	size_t at = 0;
	if (k == 0) {
		/* RFC 1950: CMF 0x78 (deflate, a 32 KiB window: windowBits
		 * 15), FLG 0x01 (no dictionary, the fastest level; 0x7801 is
		 * a multiple of 31), the header zlib writes at level 1 */
		p->out[at++] = 0x78;
		p->out[at++] = 0x01;
	}
	z->next_out = p->out + at;
	z->avail_out = (uInt)(p->cap - at);
	p->adler = adler32(0L, Z_NULL, 0);
	bool ok = true;
	for (int y = p->y0; ok && y < p->y1; y++) {
		filter_sub(j->row(j->ctx, y, scratch), len, j->channels, filtered);
		p->adler = adler32(p->adler, filtered, (uInt)(len + 1));
		z->next_in = filtered;
		z->avail_in = (uInt)(len + 1);
		int flush = y + 1 < p->y1 ? Z_NO_FLUSH : k + 1 < j->nparts ? Z_SYNC_FLUSH : Z_FINISH;
		ok = deflate_into(z, p, flush);
	}
	p->n = ok ? (size_t)(z->next_out - p->out) : 0;
	return ok;
}

static void *encode_parts(void *arg)
{
	struct png_job *j = arg;
	size_t len = (size_t)j->width * j->channels;
	uint8_t *buf = malloc(2 * len + 1);
	z_stream z;
	memset(&z, 0, sizeof z); /* zalloc, zfree, opaque: zlib's own */
	bool ready = buf && deflateInit2(&z, 1, Z_DEFLATED, -15, 8, Z_RLE) == Z_OK;
	for (;;) {
		int k = atomic_fetch_add(&j->next, 1);
		if (k >= j->nparts)
			break;
		j->parts[k].ok = ready && encode_part(j, k, &z, buf, buf + len);
	}
	if (ready)
		deflateEnd(&z);
	free(buf);
	return NULL;
}

/* Every part of j encoded, on up to threads threads; false when one
 * failed (out of memory). The last part then ends with the stream's
 * Adler-32, combined from the parts'. */
static bool encode_all(struct png_job *j, int threads)
{
	int n = threads < j->nparts ? threads : j->nparts;
	pthread_t *t = n > 1 ? malloc((size_t)(n - 1) * sizeof *t) : NULL;
	int started = 0;
	while (t && started < n - 1 && pthread_create(&t[started], NULL, encode_parts, j) == 0)
		started++; /* fewer threads: the others take up the parts */
	encode_parts(j);
	for (int k = 0; k < started; k++)
		pthread_join(t[k], NULL);
	free(t);
	uLong adler = j->parts[0].adler;
	size_t len = (size_t)j->width * j->channels + 1;
	for (int k = 0; k < j->nparts; k++) {
		if (!j->parts[k].ok)
			return false;
		if (k > 0)
			adler = adler32_combine(adler, j->parts[k].adler,
						(z_off_t)(len * (size_t)(j->parts[k].y1 - j->parts[k].y0)));
	}
	struct png_part *last = &j->parts[j->nparts - 1];
	if (last->cap - last->n < 4) {
		uint8_t *o = realloc(last->out, last->n + 4);
		if (!o)
			return false;
		last->out = o;
		last->cap = last->n + 4;
	}
	for (int b = 0; b < 4; b++) /* big-endian (RFC 1950) */
		last->out[last->n++] = (uint8_t)(adler >> (24 - 8 * b));
	return true;
}

static void free_parts(struct png_job *j)
{
	for (int k = 0; j->parts && k < j->nparts; k++)
		free(j->parts[k].out);
	free(j->parts);
}

/* Writes an 8-bit grey or RGB PNG, tagged sRGB, its rows given one at a
 * time by row (no whole-image 8-bit copy), encoded on up to threads
 * threads (above).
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
 * times as long. libpng writes the file's chunks; the image data is
 * compressed here, in parts, and handed to it as IDAT chunks. */
static bool png_rows_encode(FILE *f, const char *path, int width, int height, int channels,
			    int threads, png_row_fn row, void *ctx, struct srt_error *err)
{
	if (!image_png_fits(width, height, channels))
		return error_fail(err, SRT_ERR_INVALID, "%s: %d x %d is too large for a PNG",
				path, width, height);
	size_t len = (size_t)width * channels + 1;
	int rows = len < PNG_PART_BYTES ? (int)(PNG_PART_BYTES / len) : 1;
	struct png_job j = {.width = width, .channels = channels, .row = row, .ctx = ctx,
			    .nparts = (height + rows - 1) / rows};
	atomic_init(&j.next, 0);
	j.parts = calloc((size_t)j.nparts, sizeof *j.parts);
	for (int k = 0; j.parts && k < j.nparts; k++) {
		j.parts[k].y0 = k * rows;
		j.parts[k].y1 = k + 1 < j.nparts ? (k + 1) * rows : height;
	}
	struct png_work *wk = j.parts ? malloc(sizeof *wk) : NULL;
	png_structp png = wk && encode_all(&j, threads)
				  ? png_create_write_struct(PNG_LIBPNG_VER_STRING, wk, png_on_error,
							    png_on_warning)
				  : NULL;
	png_infop info = png ? png_create_info_struct(png) : NULL;
	if (!info) {
		png_destroy_write_struct(png ? &png : NULL, NULL);
		free(wk);
		free_parts(&j);
		return error_fail(err, SRT_ERR_NOMEM, "%s: out of memory encoding PNG", path);
	}
	wk->message[0] = '\0';
	if (setjmp(png_jmpbuf(png))) {
		png_destroy_write_struct(&png, &info);
		bool ok = error_fail(err, SRT_ERR_IO, "%s: cannot write PNG: %s", path, wk->message);
		free(wk);
		free_parts(&j);
		return ok;
	}
	png_init_io(png, f);
	png_set_IHDR(png, info, (png_uint_32)width, (png_uint_32)height, 8,
		     channels == 1 ? PNG_COLOR_TYPE_GRAY : PNG_COLOR_TYPE_RGB,
		     PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
	/* the 8-bit values are sRGB-encoded (or a mask, which any curve leaves
	 * as it is); the sRGB chunk alone, as libpng's simplified writer tags */
	png_set_sRGB(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
	png_write_info(png, info);
	for (int k = 0; k < j.nparts; k++)
		png_write_chunk(png, (png_const_bytep) "IDAT", j.parts[k].out, j.parts[k].n);
	png_write_chunk(png, (png_const_bytep) "IEND", NULL, 0);
	png_destroy_write_struct(&png, &info);
	free(wk);
	free_parts(&j);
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
		      const uint8_t *buf, int threads, struct srt_error *err)
{
	struct png_buffer b = {.buf = buf, .stride = (size_t)width * channels};
	return png_rows_encode(f, path, width, height, channels, threads, buffer_row, &b, err);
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
	return png_rows_encode(f, path, img->width, img->height, 3, img->threads, colour_row,
			       (void *)img,
			       err);
}

bool image_write_mask_png(const struct srt_image *img, FILE *f, const char *path,
			  struct srt_error *err)
{
	return png_rows_encode(f, path, img->width, img->height, 1, img->threads, mask_row,
			       (void *)img,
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
