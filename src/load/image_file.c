/* Image decoding in a child process. stb_image reads headers and pixels
 * of files we do not trust; a malformed file that corrupts its memory ends
 * the child, not the program. The child sends a head (the size and the
 * kind of samples), the samples, and a tail; the parent believes none of
 * it unchecked (sizes within the limits, a known kind, every float finite
 * and >= 0) and only then turns the samples into linear RGB.
 *
 * The size is read with stbi_info before anything is decoded, so that a
 * header claiming 100000 x 100000 texels is refused before stb_image
 * allocates for it. Samples: 16-bit PNGs (stbi_is_16_bit) as 16 bits,
 * Radiance HDR (stbi_is_hdr) as floats, the rest as 8 bits; always 3
 * channels, which stb_image makes by repeating grey and dropping alpha.
 * stb_image ignores a PNG's gAMA, cHRM and iCCP chunks: an 8- or 16-bit
 * file is taken as sRGB unless the texture says otherwise. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <stb_image.h>

#include "core/error.h"
#include "load/file_check.h"
#include "load/image_file.h"
#include "math/srgb.h"

#define IMAGE_MAGIC 0x474d4953u /* "SIMG" */
#define IMAGE_TAIL 0x21474d49u

enum sample_kind { SAMPLES_8 = 1, SAMPLES_16 = 2, SAMPLES_FLOAT = 3 };

struct image_head {
	uint32_t magic;
	int32_t ok; /* 1: samples follow; 0: a struct srt_error */
	int32_t w, h;
	int32_t kind;
	int32_t channels; /* in the file, for nothing but plausibility */
};

static size_t sample_bytes(int kind)
{
	return kind == SAMPLES_8 ? 1 : kind == SAMPLES_16 ? 2 : 4;
}


struct child_arg {
	const char *name;
	const char *path; /* read in the child; NULL: bytes */
	const void *bytes;
	size_t n;
};

/* The whole file, in the child (checked to be a regular file of at most
 * MAX_IMAGE_FILE_BYTES by the parent). */
static unsigned char *read_all(const char *path, size_t *n, struct srt_error *err)
{
	FILE *f = fopen(path, "rb");
	if (!f) {
		error_fail(err, SRT_ERR_IO, "%s: cannot open the image", path);
		return NULL;
	}
	unsigned char *buf = NULL;
	size_t len = 0, cap = 0;
	for (;;) {
		if (len == cap) {
			cap = cap ? cap * 2 : 1 << 16;
			unsigned char *p = cap <= MAX_IMAGE_FILE_BYTES + 1 ? realloc(buf, cap) : NULL;
			if (!p) {
				free(buf);
				fclose(f);
				error_fail(err, SRT_ERR_IO, "%s: cannot read the image", path);
				return NULL;
			}
			buf = p;
		}
		size_t got = fread(buf + len, 1, cap - len, f);
		len += got;
		if (got == 0)
			break;
	}
	bool bad = ferror(f) || len > MAX_IMAGE_FILE_BYTES;
	fclose(f);
	if (bad) {
		free(buf);
		error_fail(err, SRT_ERR_IO, "%s: cannot read the image", path);
		return NULL;
	}
	*n = len;
	return buf;
}

/* A PNG's size from its IHDR chunk (always the first: bytes 16 to 23),
 * read here since stb_image's own header check refuses a PNG of more
 * than 2^30 samples without saying its size. */
static bool png_size(const unsigned char *b, size_t n, long long *w, long long *h)
{
	static const unsigned char sig[8] = {137, 80, 78, 71, 13, 10, 26, 10};
	if (n < 24 || memcmp(b, sig, 8) != 0 || memcmp(b + 12, "IHDR", 4) != 0)
		return false;
	*w = (long long)b[16] << 24 | b[17] << 16 | b[18] << 8 | b[19];
	*h = (long long)b[20] << 24 | b[21] << 16 | b[22] << 8 | b[23];
	return true;
}

static bool size_ok(long long w, long long h)
{
	return w >= 1 && h >= 1 && w <= SRT_MAX_TEXTURE_SIDE && h <= SRT_MAX_TEXTURE_SIDE &&
	       w * h <= SRT_MAX_TEXTURE_PIXELS;
}

static void size_error(struct srt_error *err, const char *name, long long w, long long h)
{
	error_fail(err, SRT_ERR_INVALID,
		   "%s: the image is %lld x %lld texels, over the limit of %d a side and %lld "
		   "in all", name, w, h, SRT_MAX_TEXTURE_SIDE, (long long)SRT_MAX_TEXTURE_PIXELS);
}

/* ---- files stb_image 2.27 mis-decodes --------------------------------
 * stb_image reads a binary PNM's texels and a flat Radiance HDR's with a
 * bulk read whose failure it ignores, so a truncated file decodes to
 * whatever the heap or stack held (a different image every run); and its
 * HDR run-length decoder loops for ever on a count of 0, which is also
 * what it reads past the end. An uncompressed TGA's rows are read as the
 * PNM's. These walk such a file as stb_image does, over the same bytes,
 * and refuse it before it is decoded. */

/* A cursor reading as stb_image's memory reader does: 0 past the end. */
struct cursor {
	const unsigned char *b;
	size_t n, pos;
	bool past_end;
};

static int get8(struct cursor *c)
{
	if (c->pos < c->n)
		return c->b[c->pos++];
	c->past_end = true;
	return 0;
}

static bool at_end(const struct cursor *c)
{
	return c->pos >= c->n;
}

static bool pnm_space(int ch)
{
	return ch == ' ' || ch == '\t' || ch == '\n' || ch == '\v' || ch == '\f' || ch == '\r';
}

/* stb_image's PNM header walk (stbi__pnm_info): blanks and # comments,
 * then an integer, with ch the character read ahead. */
static long long pnm_integer(struct cursor *c, int *ch)
{
	for (;;) {
		while (!at_end(c) && pnm_space(*ch))
			*ch = get8(c);
		if (at_end(c) || *ch != '#')
			break;
		while (!at_end(c) && *ch != '\n' && *ch != '\r')
			*ch = get8(c);
	}
	long long v = 0;
	while (!at_end(c) && *ch >= '0' && *ch <= '9') {
		if (v < 1000000000)
			v = v * 10 + (*ch - '0');
		*ch = get8(c);
	}
	return v;
}

/* A binary PNM (P5, P6) shorter than its header says. */
static bool pnm_truncated(const unsigned char *b, size_t n)
{
	if (n < 2 || b[0] != 'P' || (b[1] != '5' && b[1] != '6'))
		return false;
	struct cursor c = {.b = b, .n = n, .pos = 2};
	int ch = get8(&c);
	long long w = pnm_integer(&c, &ch), h = pnm_integer(&c, &ch);
	long long maxv = pnm_integer(&c, &ch);
	long long need = w * h * (b[1] == '6' ? 3 : 1) * (maxv > 255 ? 2 : 1);
	return c.past_end || (long long)(n - c.pos) < need;
}

/* An uncompressed true-colour or grey TGA (colour-map type 0, image
 * type 2 or 3, read by rows) of w x h texels shorter than its header
 * says. Every other format stb_image reads has a signature whose second
 * byte is not 0, so the test does not take one for a TGA; 15- and 16-bit
 * colour and run-length coded TGAs are read a texel at a time (zeros past
 * the end, as the cursor above), which is merely dark. */
static bool tga_truncated(const unsigned char *b, size_t n, int w, int h)
{
	if (n < 18 || b[1] != 0 || (b[2] != 2 && b[2] != 3))
		return false;
	int bits = b[16];
	if (!(bits == 8 || bits == 24 || bits == 32 || (bits == 16 && b[2] == 3)))
		return false;
	size_t start = 18 + (size_t)b[0];
	return n < start || n - start < (size_t)w * (size_t)h * (size_t)(bits / 8);
}

static uint32_t be32(const unsigned char *b)
{
	return (uint32_t)b[0] << 24 | (uint32_t)b[1] << 16 | (uint32_t)b[2] << 8 | b[3];
}

static void put_be32(unsigned char *b, uint32_t v)
{
	for (int k = 0; k < 4; k++)
		b[k] = (unsigned char)(v >> (24 - 8 * k));
}

/* The CRC-32 of a PNG chunk's type and data (PNG spec, annex D). */
static uint32_t png_crc(const unsigned char *b, size_t n)
{
	uint32_t crc = 0xffffffffu;
	for (size_t i = 0; i < n; i++) {
		crc ^= b[i];
		for (int k = 0; k < 8; k++)
			crc = crc & 1 ? 0xedb88320u ^ (crc >> 1) : crc >> 1;
	}
	return crc ^ 0xffffffffu;
}

/* stb_image expands a palette PNG's index beyond its PLTE from the
 * uninitialised rest of a stack array (a different image every run). A
 * copy of such a file (colour type 3) whose PLTE has fewer than 2^depth
 * entries, the PLTE padded with black to 2^depth, so that every index
 * reads a colour the file or the padding gave (the PNG spec calls such an
 * index an error; black is what it shows); NULL when the file needs none
 * (or is not one stb_image reads). */
static unsigned char *png_padded_palette(const unsigned char *b, size_t n, size_t *out_n)
{
	static const unsigned char sig[8] = {137, 80, 78, 71, 13, 10, 26, 10};
	if (n < 33 || memcmp(b, sig, 8) != 0 || memcmp(b + 12, "IHDR", 4) != 0 || b[25] != 3)
		return NULL;
	int depth = b[24];
	if (depth != 1 && depth != 2 && depth != 4 && depth != 8)
		return NULL;
	size_t want = (size_t)3 << depth;
	for (size_t pos = 8; n - pos >= 12;) {
		size_t len = be32(b + pos);
		if (len > n - pos - 12 || !memcmp(b + pos + 4, "IDAT", 4))
			return NULL;
		if (memcmp(b + pos + 4, "PLTE", 4) != 0) {
			pos += 12 + len;
			continue;
		}
		if (len % 3 != 0 || len >= want)
			return NULL;
		unsigned char *c = malloc(n + want - len);
		if (!c)
			return NULL;
		memcpy(c, b, pos + 8 + len);
		memset(c + pos + 8 + len, 0, want - len);
		put_be32(c + pos, (uint32_t)want);
		put_be32(c + pos + 8 + want, png_crc(c + pos + 4, 4 + want));
		memcpy(c + pos + 12 + want, b + pos + 12 + len, n - pos - 12 - len);
		*out_n = n + want - len;
		return c;
	}
	return NULL;
}

/* stb_image's HDR header line (stbi__hdr_gettoken): up to a newline,
 * 1023 characters kept; true when it is empty. */
static bool hdr_line_empty(struct cursor *c)
{
	int len = 0, ch = get8(c);
	while (!at_end(c) && ch != '\n') {
		if (++len == 1023) {
			while (!at_end(c) && get8(c) != '\n')
				;
			break;
		}
		ch = get8(c);
	}
	return len == 0;
}

/* A Radiance HDR of w x h texels (stbi_info's) whose texels end early or
 * whose run-length data has a count of 0; NULL when stb_image reads it
 * whole (or refuses it itself), else what is wrong. */
static const char *hdr_unreadable(const unsigned char *b, size_t n, int w, int h)
{
	struct cursor c = {.b = b, .n = n};
	hdr_line_empty(&c); /* #?RADIANCE */
	while (!hdr_line_empty(&c) && !c.past_end)
		;
	hdr_line_empty(&c); /* -Y h +X w */
	size_t texels = (size_t)w * (size_t)h;
	if (w < 8 || w >= 32768)
		return n - c.pos < 4 * texels || c.past_end ? "its texels end early" : NULL;
	for (int j = 0; j < h; j++) {
		int c1 = get8(&c), c2 = get8(&c), len = get8(&c);
		if (c1 != 2 || c2 != 2 || (len & 0x80)) {
			/* not run-length encoded: stb_image reads the whole
			 * image flat from its first texel (these four bytes
			 * and one more) */
			get8(&c);
			if (c.past_end || n - c.pos < 4 * (texels - 1))
				return "its texels end early";
			return NULL;
		}
		if ((len << 8 | get8(&c)) != w)
			return NULL; /* stb_image says "corrupt HDR" */
		for (int k = 0; k < 4; k++)
			for (int i = 0; i < w;) {
				int count = get8(&c);
				if (count > 128) {
					get8(&c);
					count -= 128;
				} else if (count == 0) {
					return c.past_end ? "its texels end early"
							  : "a run-length count is 0";
				} else {
					c.pos += (size_t)count <= c.n - c.pos ? (size_t)count
									   : c.n - c.pos + 1;
				}
				if (count > w - i)
					return NULL; /* stb_image says "corrupt" */
				if (c.pos > c.n || c.past_end)
					return "its texels end early";
				i += count;
			}
	}
	return NULL;
}

/* In the child: decode, then send. Nothing is freed: the child's end
 * returns it all. */
static void decode_child(int fd, void *argp)
{
	const struct child_arg *a = argp;
	struct srt_error err = {0};
	struct image_head h = {.magic = IMAGE_MAGIC};
	const unsigned char *buf = a->bytes;
	size_t n = a->n;
	void *pixels = NULL;
	if (a->path)
		buf = read_all(a->path, &n, &err);
	int w = 0, hh = 0, comp = 0;
	long long pw, ph;
	const char *why;
	if (!buf) {
		/* err says why */
	} else if (n == 0) {
		error_fail(&err, SRT_ERR_PARSE, "%s: the image file is empty", a->name);
	} else if (png_size(buf, n, &pw, &ph) && !size_ok(pw, ph)) {
		size_error(&err, a->name, pw, ph);
	} else if (!stbi_info_from_memory(buf, (int)n, &w, &hh, &comp)) {
		error_fail(&err, SRT_ERR_PARSE, "%s: not an image stb_image can read (%s)",
			   a->name, stbi_failure_reason() ? stbi_failure_reason() : "unknown");
	} else if (!size_ok(w, hh)) {
		size_error(&err, a->name, w, hh);
	} else if (pnm_truncated(buf, n) || tga_truncated(buf, n, w, hh)) {
		error_fail(&err, SRT_ERR_PARSE, "%s: the image file is truncated (its texels "
			   "end early)", a->name);
	} else if (stbi_is_hdr_from_memory(buf, (int)n) &&
		   (why = hdr_unreadable(buf, n, w, hh)) != NULL) {
		error_fail(&err, SRT_ERR_PARSE, "%s: a Radiance HDR image stb_image cannot read "
			   "(%s)", a->name, why);
	} else {
		int dw, dh, dc;
		size_t padded_n;
		unsigned char *padded = png_padded_palette(buf, n, &padded_n);
		if (padded) {
			buf = padded;
			n = padded_n;
		}
		/* stb keeps its last failure in one global, and the sniffing
		 * calls below set it for files of other formats ("bad png sig"
		 * for any file that is no PNG): a reason counts only when the
		 * decoding call itself set a new one */
		const char *before;
		if (stbi_is_hdr_from_memory(buf, (int)n)) {
			h.kind = SAMPLES_FLOAT;
			before = stbi_failure_reason();
			pixels = stbi_loadf_from_memory(buf, (int)n, &dw, &dh, &dc, 3);
		} else if (stbi_is_16_bit_from_memory(buf, (int)n)) {
			h.kind = SAMPLES_16;
			before = stbi_failure_reason();
			pixels = stbi_load_16_from_memory(buf, (int)n, &dw, &dh, &dc, 3);
		} else {
			h.kind = SAMPLES_8;
			before = stbi_failure_reason();
			pixels = stbi_load_from_memory(buf, (int)n, &dw, &dh, &dc, 3);
		}
		const char *reason = stbi_failure_reason();
		if (!pixels && reason && reason != before && reason[0])
			error_fail(&err, SRT_ERR_PARSE, "%s: cannot decode the image (stb_image: %s)",
				   a->name, reason);
		else if (!pixels)
			error_fail(&err, SRT_ERR_PARSE,
				   "%s: cannot decode the image (its data is truncated or corrupt)",
				   a->name);
		else if (dw != w || dh != hh) {
			pixels = NULL;
			error_fail(&err, SRT_ERR_PARSE, "%s: the image's size changed while "
				   "decoding", a->name);
		}
		h.w = w;
		h.h = hh;
		h.channels = comp;
	}
	h.ok = pixels != NULL;
	const uint32_t tail = IMAGE_TAIL;
	size_t bytes = pixels ? (size_t)w * (size_t)hh * 3 * sample_bytes(h.kind) : 0;
	if (isolate_write_all(fd, &h, sizeof h) &&
	    (pixels ? isolate_send_frozen(fd, pixels, bytes)
		    : isolate_write_all(fd, &err, sizeof err)))
		isolate_write_all(fd, &tail, sizeof tail);
}

static bool bad(struct isolate *iso, struct srt_error *err, const char *what)
{
	isolate_abandon(iso);
	return error_fail(err, SRT_ERR_PARSE, "%s: the image decoder's result is invalid: %s",
			  iso->path, what);
}

/* The samples as linear RGB floats (srgb as image_decode_file says);
 * NULL when a float sample is not finite and >= 0. */
static float *to_linear(const void *samples, size_t count, int kind, int srgb)
{
	float *out = malloc(count * sizeof *out);
	if (!out)
		return NULL;
	bool encoded = srgb == 1 || (srgb == -1 && kind != SAMPLES_FLOAT);
	if (kind == SAMPLES_8) {
		/* 256 values: a table, made here (no shared state to guard) */
		float table[256];
		for (int i = 0; i < 256; i++)
			table[i] = (float)(encoded ? srgb_decode(i / 255.0) : i / 255.0);
		const unsigned char *s = samples;
		for (size_t i = 0; i < count; i++)
			out[i] = table[s[i]];
	} else if (kind == SAMPLES_16) {
		const uint16_t *s = samples;
		for (size_t i = 0; i < count; i++) {
			double c = s[i] / 65535.0;
			out[i] = (float)(encoded ? srgb_decode(c) : c);
		}
	} else {
		const float *s = samples;
		for (size_t i = 0; i < count; i++) {
			if (!(isfinite(s[i]) && s[i] >= 0)) {
				free(out);
				return NULL;
			}
			out[i] = encoded ? (float)srgb_decode(s[i]) : s[i];
		}
	}
	return out;
}

static bool receive(struct isolate *iso, int srgb, struct image_rgb *out, struct srt_error *err)
{
	struct image_head h;
	uint32_t tail;
	if (!isolate_read(iso, &h, sizeof h, err))
		return false;
	if (h.magic != IMAGE_MAGIC || (h.ok != 0 && h.ok != 1))
		return bad(iso, err, "no header");
	if (!h.ok)
		return isolate_receive_failure(iso, IMAGE_TAIL, "the image decoder", err);
	if (h.w < 1 || h.h < 1 || h.w > SRT_MAX_TEXTURE_SIDE || h.h > SRT_MAX_TEXTURE_SIDE ||
	    (long long)h.w * h.h > SRT_MAX_TEXTURE_PIXELS ||
	    (h.kind != SAMPLES_8 && h.kind != SAMPLES_16 && h.kind != SAMPLES_FLOAT))
		return bad(iso, err, "an impossible size or kind");
	size_t count = (size_t)h.w * (size_t)h.h * 3;
	void *samples = malloc(count * sample_bytes(h.kind));
	if (!samples) {
		isolate_abandon(iso);
		return error_fail(err, SRT_ERR_NOMEM, "%s: out of memory for %d x %d texels",
				  iso->path, h.w, h.h);
	}
	if (!isolate_read(iso, samples, count * sample_bytes(h.kind), err) ||
	    !isolate_read(iso, &tail, sizeof tail, err)) {
		free(samples);
		return false;
	}
	if (tail != IMAGE_TAIL) {
		free(samples);
		return bad(iso, err, "no end");
	}
	if (!isolate_finish(iso, err)) {
		free(samples);
		return false;
	}
	float *rgb = to_linear(samples, count, h.kind, srgb);
	free(samples);
	if (!rgb)
		return error_fail(err, h.kind == SAMPLES_FLOAT ? SRT_ERR_PARSE : SRT_ERR_NOMEM,
				  h.kind == SAMPLES_FLOAT
					  ? "%s: a texel is not a finite number >= 0"
					  : "%s: out of memory converting the image",
				  iso->path);
	*out = (struct image_rgb){.rgb = rgb, .w = h.w, .h = h.h};
	return true;
}

bool image_decode_limited(const char *path, const void *bytes, size_t n, int srgb,
			  const struct isolate_limits *lim, struct image_rgb *out,
			  struct srt_error *err)
{
	*out = (struct image_rgb){0};
	const char *name = path;
	if (!bytes) {
		if (!path)
			return error_fail(err, SRT_ERR_INVALID, "image: no file name");
		if (!file_check_regular(path, "the image", MAX_IMAGE_FILE_BYTES, &n, err))
			return false;
	} else if (n > MAX_IMAGE_FILE_BYTES) {
		return error_fail(err, SRT_ERR_INVALID, "%s: %zu bytes, over the limit of %llu",
				  name, n, MAX_IMAGE_FILE_BYTES);
	}
	struct isolate_limits defaults;
	if (!lim) {
		if (!isolate_default_limits(n, &defaults, err))
			return false;
		lim = &defaults;
	}
	struct child_arg arg = {
		.name = name, .path = bytes ? NULL : path, .bytes = bytes, .n = n,
	};
	struct isolate iso;
	if (!isolate_start(&iso, name, lim, decode_child, &arg, err))
		return false;
	return receive(&iso, srgb, out, err);
}

bool image_decode_file(const char *path, int srgb, struct image_rgb *out,
		       struct srt_error *err)
{
	return image_decode_limited(path, NULL, 0, srgb, NULL, out, err);
}

bool image_decode_memory(const void *bytes, size_t n, const char *name, int srgb,
			 struct image_rgb *out, struct srt_error *err)
{
	return image_decode_limited(name ? name : "(image in memory)", bytes ? bytes : "", n,
				    srgb, NULL, out, err);
}
