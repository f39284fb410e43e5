/* Textures: patterns and their exact filtering, images (decoding, sRGB,
 * wrap modes, mip-maps, anisotropic footprints), the cache, bad images,
 * calibration targets. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <png.h>
#include <sys/stat.h>
#include <unistd.h>

#include "load/image_file.h"
#include "load/texture_file.h"
#include "shade/texture_cache.h"
#include "scene/scene_impl.h"
#include "shade/texture.h"
#include "shade/texture_impl.h"
#include "test.h"

static struct uv_footprint point(double u, double v)
{
	return (struct uv_footprint){.uv = {u, v}};
}

static struct uv_footprint box(double u, double v, double hu, double hv)
{
	return (struct uv_footprint){.uv = {u, v}, .a = {hu, 0}, .b = {0, hv}};
}

/* A pattern texture added to a new scene; *s gets the scene. */
static const struct texture *pattern(struct srt_scene **s, enum srt_pattern p,
				     const struct srt_uv_transform *uv,
				     enum srt_texture_filter filter)
{
	*s = srt_scene_create(NULL);
	struct srt_texture t = srt_texture_default();
	t.pattern = p;
	t.color = (struct srt_color){1, 0.5, 0.25};
	t.color2 = (struct srt_color){0, 0.1, 0.2};
	t.line_width = 0.125; /* dyadic: the lines' edges fall on the brute force's cell edges */
	t.filter = filter;
	if (uv)
		t.uv = *uv;
	struct srt_error err = {0};
	int id = srt_scene_add_texture(*s, &t, &err);
	CHECK(id == 1);
	return scene_texture(*s, id);
}

static void checker_point_values(void)
{
	struct srt_scene *s;
	const struct texture *tx = pattern(&s, SRT_PATTERN_CHECKER, NULL, SRT_TEXTURE_NEAREST);
	/* cell (0, 0) even: color; (1, 0), (0, -1) odd: color2; (-1, -1) even */
	struct uv_footprint p = point(0.5, 0.5);
	CHECK_NEAR(texture_eval(tx, &p).g, 0.5, 0);
	p = point(1.5, 0.5);
	CHECK_NEAR(texture_eval(tx, &p).g, 0.1, 0);
	p = point(0.5, -0.5);
	CHECK_NEAR(texture_eval(tx, &p).b, 0.2, 0);
	p = point(-0.5, -0.5);
	CHECK_NEAR(texture_eval(tx, &p).r, 1, 0);
	/* a footprint is ignored by the point-sampled filters */
	struct uv_footprint f = box(0.5, 0.5, 3.3, 2.7);
	CHECK_NEAR(texture_eval(tx, &f).r, 1, 0);
	CHECK(scene_texture(s, 0) == NULL);
	CHECK(scene_texture(s, 2) == NULL);
	CHECK(srt_scene_texture_count(s) == 1);
	srt_scene_destroy(s);
}

/* The brute-force average of the texture over the box [u +- hu] x
 * [v +- hv]: the mean of n x n point samples at the centres of an n x n
 * grid of cells. */
static struct rgb brute_box(const struct texture *pt, double u, double v, double hu, double hv,
			    int n)
{
	double acc[3] = {0, 0, 0};
	for (int j = 0; j < n; j++)
		for (int i = 0; i < n; i++) {
			struct uv_footprint p = point(u - hu + (i + 0.5) * 2 * hu / n,
						      v - hv + (j + 0.5) * 2 * hv / n);
			struct rgb c = texture_eval(pt, &p);
			acc[0] += c.r;
			acc[1] += c.g;
			acc[2] += c.b;
		}
	return rgb(acc[0] / ((double)n * n), acc[1] / ((double)n * n), acc[2] / ((double)n * n));
}

/* Boxes with dyadic centres and half-widths (k / 64, 2^r / 64) put every
 * cell edge of the checker and every line edge of a grid 1/8 wide on an
 * edge of the 512 x 512 brute-force cells, so that the brute force is the
 * exact average too, and the two must agree to rounding. */
static void pattern_box_against_brute_force(enum srt_pattern p)
{
	struct srt_scene *s;
	const struct texture *tx = pattern(&s, p, NULL, SRT_TEXTURE_FOOTPRINT);
	struct srt_scene *s2;
	const struct texture *pt = pattern(&s2, p, NULL, SRT_TEXTURE_NEAREST);
	struct test_rng g = {p == SRT_PATTERN_CHECKER ? 11u : 12u};
	double worst = 0, spread = 0;
	for (int k = 0; k < 6; k++) {
		double u = floor(test_rand(&g) * 512 - 256) / 64;
		double v = floor(test_rand(&g) * 512 - 256) / 64;
		double hu = ldexp(1, (int)(test_rand(&g) * 8)) / 64;
		double hv = ldexp(1, (int)(test_rand(&g) * 8)) / 64;
		struct uv_footprint f = box(u, v, hu, hv);
		struct rgb got = texture_eval(tx, &f);
		struct rgb want = brute_box(pt, u, v, hu, hv, 512);
		worst = fmax(worst, fabs(got.r - want.r));
		worst = fmax(worst, fabs(got.g - want.g));
		worst = fmax(worst, fabs(got.b - want.b));
		spread = fmax(spread, fabs(got.r - texture_eval(pt, &f).r));
	}
	CHECK(worst <= 1e-9);
	/* and the boxes did average something: some differ from the point */
	CHECK(spread > 0.05);
	srt_scene_destroy(s);
	srt_scene_destroy(s2);
}

static void checker_box_is_exact(void)
{
	pattern_box_against_brute_force(SRT_PATTERN_CHECKER);
}

static void grid_box_is_exact(void)
{
	pattern_box_against_brute_force(SRT_PATTERN_GRID);
}

static void grid_point_values(void)
{
	struct srt_scene *s;
	const struct texture *tx = pattern(&s, SRT_PATTERN_GRID, NULL, SRT_TEXTURE_NEAREST);
	/* lines 1/8 wide on the integers: within 1/16 of one is color2 */
	struct uv_footprint p = point(0.5, 0.5);
	CHECK_NEAR(texture_eval(tx, &p).r, 1, 0);
	p = point(2.03, 0.5);
	CHECK_NEAR(texture_eval(tx, &p).r, 0, 0);
	p = point(0.5, -0.97);
	CHECK_NEAR(texture_eval(tx, &p).g, 0.1, 0);
	p = point(0.95, 0.5);
	CHECK_NEAR(texture_eval(tx, &p).r, 0, 0);
	p = point(0.92, 0.07);
	CHECK_NEAR(texture_eval(tx, &p).r, 1, 0);
	srt_scene_destroy(s);
}

static void texture_fields_checked(void)
{
	struct srt_scene *s = srt_scene_create(NULL);
	struct srt_error err = {0};
	struct {
		struct srt_texture t;
		const char *field;
	} bad[12];
	for (int i = 0; i < 12; i++) {
		bad[i].t = srt_texture_default();
		bad[i].t.pattern = SRT_PATTERN_CHECKER;
	}
	bad[0].t.pattern = (enum srt_pattern)7, bad[0].field = "pattern";
	bad[1].t.pattern = SRT_PATTERN_IMAGE, bad[1].field = "path";
	bad[2].t.srgb = 2, bad[2].field = "srgb";
	bad[3].t.wrap = (enum srt_wrap)3, bad[3].field = "wrap";
	bad[4].t.filter = (enum srt_texture_filter)-1, bad[4].field = "filter";
	bad[5].t.color.g = NAN, bad[5].field = "color";
	bad[6].t.color2.b = -1, bad[6].field = "color2";
	bad[7].t.line_width = 1, bad[7].field = "line_width";
	bad[8].t.uv.scale[1] = 0, bad[8].field = "uv_scale";
	bad[9].t.uv.rotate_deg = INFINITY, bad[9].field = "uv_rotate";
	bad[10].t.uv.offset[0] = NAN, bad[10].field = "uv_offset";
	bad[11].t.line_width = 0, bad[11].field = "line_width";
	for (int i = 0; i < 12; i++) {
		CHECK(srt_scene_add_texture(s, &bad[i].t, &err) == -1);
		CHECK(!strcmp(err.field, bad[i].field));
	}
	CHECK(srt_scene_texture_count(s) == 0);
	/* a material may only name a texture the scene has */
	struct srt_material m = srt_material_default();
	m.texture = 1;
	CHECK(srt_scene_add_material(s, &m, &err) == -1);
	CHECK(!strcmp(err.field, "texture"));
	m.texture = -2;
	CHECK(srt_scene_add_material(s, &m, &err) == -1);
	CHECK(!strcmp(err.field, "texture"));
	struct srt_texture ok = srt_texture_default();
	ok.pattern = SRT_PATTERN_GRID;
	CHECK(srt_scene_add_texture(s, &ok, &err) == 1);
	CHECK(srt_scene_add_texture(s, &ok, &err) == 2);
	m.texture = 2;
	CHECK(srt_scene_add_material(s, &m, &err) == 0);
	srt_scene_destroy(s);
}


/* ---- images ------------------------------------------------------------ */

/* path in the build folder, into buf */
static const char *tmp_path(char *buf, size_t n, const char *name)
{
	snprintf(buf, n, "%s/texture-%s", test_build_dir(), name);
	return buf;
}

/* A PNG of w x h texels, bit depth 8 or 16, colour type PNG_COLOR_TYPE_*
 * (grey, grey + alpha, RGB, RGBA), from rows of samples as the file holds
 * them (16-bit ones big-endian). */
static bool write_png(const char *path, int w, int h, int depth, int color_type,
		      const unsigned char *data)
{
	FILE *f = fopen(path, "wb");
	if (!f)
		return false;
	png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
	png_infop info = png ? png_create_info_struct(png) : NULL;
	if (!png || !info || setjmp(png_jmpbuf(png))) {
		png_destroy_write_struct(&png, &info);
		fclose(f);
		return false;
	}
	png_init_io(png, f);
	png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, depth, color_type,
		     PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
	png_write_info(png, info);
	int channels = color_type == PNG_COLOR_TYPE_GRAY ? 1
		       : color_type == PNG_COLOR_TYPE_GRAY_ALPHA ? 2
		       : color_type == PNG_COLOR_TYPE_RGB ? 3 : 4;
	size_t row = (size_t)w * (size_t)channels * (size_t)(depth / 8);
	for (int y = 0; y < h; y++)
		png_write_row(png, data + (size_t)y * row);
	png_write_end(png, info);
	png_destroy_write_struct(&png, &info);
	return fclose(f) == 0;
}

static bool write_bytes(const char *path, const void *bytes, size_t n)
{
	FILE *f = fopen(path, "wb");
	if (!f)
		return false;
	bool ok = fwrite(bytes, 1, n, f) == n;
	return fclose(f) == 0 && ok;
}

/* The 4 x 2 sRGB image of the tests, row 0 (the top) first. */
static const unsigned char srgb_4x2[2][4][3] = {
	{{0, 0, 0}, {255, 255, 255}, {10, 128, 200}, {1, 2, 3}},
	{{60, 90, 128}, {200, 10, 1}, {3, 2, 1}, {128, 128, 128}},
};

/* srgb_decode(k / 255) by the IEC 61966-2-1 curve, worked out apart
 * (c / 12.92 up to 0.04045, ((c + 0.055) / 1.055)^2.4 above) */
#define L0 0.0
#define L1 0.0003035269835488375
#define L2 0.000607053967097675
#define L3 0.0009105809506465125
#define L10 0.003035269835488375
#define L60 0.04518620438567554
#define L90 0.10224173308810132
#define L128 0.21586050011389926
#define L200 0.5775804404296506

static const double linear_4x2[2][4][3] = {
	{{L0, L0, L0}, {1, 1, 1}, {L10, L128, L200}, {L1, L2, L3}},
	{{L60, L90, L128}, {L200, L10, L1}, {L3, L2, L1}, {L128, L128, L128}},
};

static struct srt_texture image_desc(const char *path, enum srt_texture_filter filter,
				     enum srt_wrap wrap)
{
	struct srt_texture t = srt_texture_default();
	t.path = path;
	t.filter = filter;
	t.wrap = wrap;
	return t;
}

/* float precision: the texels are floats */
#define FTOL 1e-7

static void png_texels_are_linear(void)
{
	char path[512];
	tmp_path(path, sizeof path, "srgb-4x2.png");
	CHECK(write_png(path, 4, 2, 8, PNG_COLOR_TYPE_RGB, &srgb_4x2[0][0][0]));
	struct srt_scene *s = srt_scene_create(NULL);
	struct srt_error err = {0};
	struct srt_texture t = image_desc(path, SRT_TEXTURE_NEAREST, SRT_WRAP_REPEAT);
	int id = srt_scene_add_texture(s, &t, &err);
	CHECK(id == 1);
	const struct texture *tx = scene_texture(s, id);
	if (!tx) {
		srt_scene_destroy(s);
		return;
	}
	/* texel (i, j) (row j from the top) at u = (i + 0.5) / 4, v = 1 -
	 * (j + 0.5) / 2: row 0 is v = 0.75 */
	for (int j = 0; j < 2; j++)
		for (int i = 0; i < 4; i++) {
			struct uv_footprint p = point((i + 0.5) / 4, 1 - (j + 0.5) / 2);
			struct rgb c = texture_eval(tx, &p);
			CHECK_NEAR(c.r, linear_4x2[j][i][0], FTOL);
			CHECK_NEAR(c.g, linear_4x2[j][i][1], FTOL);
			CHECK_NEAR(c.b, linear_4x2[j][i][2], FTOL);
		}
	/* bilinear half-way between texels (1, 0) and (2, 0) */
	struct srt_texture tb = image_desc(path, SRT_TEXTURE_BILINEAR, SRT_WRAP_REPEAT);
	tb.color = (struct srt_color){2, 1, 1}; /* a tint */
	const struct texture *bl = scene_texture(s, srt_scene_add_texture(s, &tb, &err));
	struct uv_footprint p = point(0.5, 0.75);
	CHECK_NEAR(texture_eval(bl, &p).r, 2 * (1 + L10) / 2, FTOL);
	CHECK_NEAR(texture_eval(bl, &p).g, (1 + L128) / 2, FTOL);
	/* srgb 0: the values as they are */
	struct srt_texture tl = image_desc(path, SRT_TEXTURE_NEAREST, SRT_WRAP_REPEAT);
	tl.srgb = 0;
	const struct texture *lin = scene_texture(s, srt_scene_add_texture(s, &tl, &err));
	p = point(0.625, 0.75);
	CHECK_NEAR(texture_eval(lin, &p).g, 128 / 255.0, FTOL);
	srt_scene_destroy(s);
}

static void grey_and_alpha_are_expanded(void)
{
	char path[512];
	tmp_path(path, sizeof path, "grey-alpha.png");
	/* 2 x 1 grey + alpha: (128, alpha 0), (10, alpha 255) */
	const unsigned char ga[4] = {128, 0, 10, 255};
	CHECK(write_png(path, 2, 1, 8, PNG_COLOR_TYPE_GRAY_ALPHA, ga));
	struct srt_scene *s = srt_scene_create(NULL);
	struct srt_texture t = image_desc(path, SRT_TEXTURE_NEAREST, SRT_WRAP_REPEAT);
	const struct texture *tx = scene_texture(s, srt_scene_add_texture(s, &t, NULL));
	CHECK(tx != NULL);
	if (tx) {
		struct uv_footprint p = point(0.25, 0.5);
		struct rgb c = texture_eval(tx, &p);
		CHECK_NEAR(c.r, L128, FTOL);
		CHECK_NEAR(c.b, L128, FTOL); /* alpha 0 ignored */
		p = point(0.75, 0.5);
		CHECK_NEAR(texture_eval(tx, &p).g, L10, FTOL);
	}
	srt_scene_destroy(s);
}

static void wrap_modes(void)
{
	char path[512];
	tmp_path(path, sizeof path, "srgb-4x2.png");
	CHECK(write_png(path, 4, 2, 8, PNG_COLOR_TYPE_RGB, &srgb_4x2[0][0][0]));
	struct srt_scene *s = srt_scene_create(NULL);
	const struct texture *tx[3];
	for (int m = 0; m < 3; m++) {
		struct srt_texture t = image_desc(path, SRT_TEXTURE_BILINEAR, (enum srt_wrap)m);
		tx[m] = scene_texture(s, srt_scene_add_texture(s, &t, NULL));
		CHECK(tx[m] != NULL);
		if (!tx[m]) {
			srt_scene_destroy(s);
			return;
		}
	}
	/* v = 0.75 is row 0's centre. u = -0.25 is x = 4 u - 0.5 = -1.5:
	 * half-way between texels -2 and -1, which are 2 and 3 repeated, 0
	 * clamped, 1 and 0 mirrored. u = 1.25 is x = 4.5: texels 4 and 5,
	 * i.e. 0 and 1 repeated, 3 clamped, 3 and 2 mirrored. (g channel) */
	struct uv_footprint lo = point(-0.25, 0.75), hi = point(1.25, 0.75);
	CHECK_NEAR(texture_eval(tx[SRT_WRAP_REPEAT], &lo).g, (L128 + L2) / 2, FTOL);
	CHECK_NEAR(texture_eval(tx[SRT_WRAP_CLAMP], &lo).g, L0, FTOL);
	CHECK_NEAR(texture_eval(tx[SRT_WRAP_MIRROR], &lo).g, (1 + L0) / 2, FTOL);
	CHECK_NEAR(texture_eval(tx[SRT_WRAP_REPEAT], &hi).g, (L0 + 1) / 2, FTOL);
	CHECK_NEAR(texture_eval(tx[SRT_WRAP_CLAMP], &hi).g, L2, FTOL);
	CHECK_NEAR(texture_eval(tx[SRT_WRAP_MIRROR], &hi).g, (L2 + L128) / 2, FTOL);
	/* in v: v = -0.25 is y = (1 - v) 2 - 0.5 = 2: row 2, i.e. row 0
	 * repeated, row 1 clamped, row 1 mirrored (texel column 0, r) */
	struct uv_footprint dn = point(0.125, -0.25);
	CHECK_NEAR(texture_eval(tx[SRT_WRAP_REPEAT], &dn).r, L0, FTOL);
	CHECK_NEAR(texture_eval(tx[SRT_WRAP_CLAMP], &dn).r, L60, FTOL);
	CHECK_NEAR(texture_eval(tx[SRT_WRAP_MIRROR], &dn).r, L60, FTOL);
	srt_scene_destroy(s);
}

/* level 0 from a function of the texel */
static struct texture_pixels *pixels_of(int w, int h, double (*f)(int x, int y, int c))
{
	float *rgb = malloc((size_t)w * (size_t)h * 3 * sizeof *rgb);
	for (int y = 0; y < h; y++)
		for (int x = 0; x < w; x++)
			for (int c = 0; c < 3; c++)
				rgb[((size_t)y * (size_t)w + (size_t)x) * 3 + (size_t)c] =
					(float)f(x, y, c);
	return texture_pixels_create(rgb, w, h, NULL);
}

static double index_4(int x, int y, int c)
{
	return (y * 4 + x) * (c + 1);
}

static void mip_levels_by_hand(void)
{
	struct texture_pixels *px = pixels_of(4, 4, index_4);
	CHECK(texture_pixels_levels(px) == 3);
	int w, h;
	const float *l1 = texture_pixels_level(px, 1, &w, &h);
	CHECK(w == 2 && h == 2);
	/* texel (0, 0) of level 1 is the mean of 0, 1, 4, 5; (1, 0) of 2, 3,
	 * 6, 7; (0, 1) of 8, 9, 12, 13; (1, 1) of 10, 11, 14, 15 */
	CHECK_NEAR(l1[0], 2.5, 0);
	CHECK_NEAR(l1[3], 4.5, 0);
	CHECK_NEAR(l1[6], 10.5, 0);
	CHECK_NEAR(l1[9], 12.5, 0);
	CHECK_NEAR(l1[10], 25, 0); /* green: twice */
	const float *l2 = texture_pixels_level(px, 2, &w, &h);
	CHECK(w == 1 && h == 1);
	CHECK_NEAR(l2[0], 7.5, 0);
	texture_pixels_destroy(px);
}

static double ramp_3(int x, int y, int c)
{
	(void)y;
	(void)c;
	return 3.0 * x;
}

static void odd_level_weights_by_hand(void)
{
	/* 3 x 1 texels 0, 3, 6 -> 2 x 1: each new texel is 1.5 old ones
	 * wide: (2/3) 0 + (1/3) 3 = 1 and (1/3) 3 + (2/3) 6 = 5; then 1 x 1:
	 * 3, the mean. */
	struct texture_pixels *px = pixels_of(3, 1, ramp_3);
	int w, h;
	const float *l1 = texture_pixels_level(px, 1, &w, &h);
	CHECK(w == 2 && h == 1);
	CHECK_NEAR(l1[0], 1, 1e-6);
	CHECK_NEAR(l1[3], 5, 1e-6);
	const float *l2 = texture_pixels_level(px, 2, &w, &h);
	CHECK(w == 1 && h == 1);
	CHECK_NEAR(l2[0], 3, 1e-6);
	texture_pixels_destroy(px);
}

static struct test_rng noise_rng;
static double noise(int x, int y, int c)
{
	(void)x;
	(void)y;
	(void)c;
	return test_rand(&noise_rng);
}

static void odd_pyramids_keep_the_mean(void)
{
	const int sizes[][2] = {{37, 23}, {5, 1}, {1, 9}, {64, 33}};
	for (size_t k = 0; k < sizeof sizes / sizeof sizes[0]; k++) {
		noise_rng.s = 1234 + k;
		struct texture_pixels *px = pixels_of(sizes[k][0], sizes[k][1], noise);
		double mean0 = 0;
		int n = texture_pixels_levels(px);
		double worst = 0;
		for (int l = 0; l < n; l++) {
			int w, h;
			const float *t = texture_pixels_level(px, l, &w, &h);
			double m = 0;
			for (size_t i = 0; i < (size_t)w * (size_t)h; i++)
				m += t[i * 3 + 1];
			m /= (double)w * h;
			if (l == 0)
				mean0 = m;
			worst = fmax(worst, fabs(m - mean0));
			if (l == n - 1)
				CHECK(w == 1 && h == 1);
		}
		CHECK(worst <= 1e-6);
		texture_pixels_destroy(px);
	}
}

static double checker_8(int x, int y, int c)
{
	(void)c;
	return (x + y) % 2;
}

/* An IMAGE texture straight over px */
static struct texture *over(const struct texture_pixels *px, enum srt_texture_filter filter)
{
	struct srt_texture t = image_desc("(test)", filter, SRT_WRAP_REPEAT);
	return texture_create(&t, px, NULL);
}

static void large_footprint_gives_the_mean(void)
{
	struct texture_pixels *px = pixels_of(8, 8, checker_8);
	struct texture *tx = over(px, SRT_TEXTURE_FOOTPRINT);
	struct uv_footprint f = {.uv = {0.3, 0.7}, .a = {2, 0}, .b = {0, 2}};
	CHECK_NEAR(texture_eval(tx, &f).r, 0.5, 1e-7);
	/* a zero footprint is a bilinear look-up at level 0: texel (2, 1) */
	struct uv_footprint z = point(2.5 / 8, 1 - 1.5 / 8);
	CHECK_NEAR(texture_eval(tx, &z).r, 1, 0);
	/* a footprint of one texel across (half-axes of half a texel) at a
	 * texel centre reads level 0 there */
	struct uv_footprint one = {.uv = {2.5 / 8, 1 - 1.5 / 8}, .a = {0.5 / 8, 0},
				   .b = {0, 0.5 / 8}};
	CHECK_NEAR(texture_eval(tx, &one).r, 1, 1e-7);
	texture_destroy(tx);
	texture_pixels_destroy(px);
}

static double stripes_u(int x, int y, int c)
{
	(void)y;
	(void)c;
	return (x / 8) % 2 == 0;
}

static void anisotropic_probes(void)
{
	/* 64 x 64 texels of stripes 8 texels wide along u (1, 0, 1, ...) */
	struct texture_pixels *px = pixels_of(64, 64, stripes_u);
	struct texture *tx = over(px, SRT_TEXTURE_FOOTPRINT);
	/* long along u (a whole period of the image), one texel along v: the
	 * mean of the stripes, 0.5 */
	struct uv_footprint along_u = {.uv = {0.3, 0.4}, .a = {0.5, 0}, .b = {0, 0.5 / 64}};
	CHECK_NEAR(texture_eval(tx, &along_u).r, 0.5, 1e-6);
	/* the same ellipse along v, at the middle of the first stripe
	 * (u = 4 / 64): it stays inside the stripe, 1; an isotropic filter
	 * of the same major axis would have read 0.5 */
	struct uv_footprint along_v = {.uv = {4.0 / 64, 0.4}, .a = {0, 0.5}, .b = {0.5 / 64, 0}};
	CHECK_NEAR(texture_eval(tx, &along_v).r, 1, 1e-6);
	/* and the middle of the second stripe, 0 */
	along_v.uv[0] = 12.0 / 64;
	CHECK_NEAR(texture_eval(tx, &along_v).r, 0, 1e-6);
	/* the axes as any two conjugate half-diameters: a and b sheared
	 * along v keep it the same ellipse's major direction (v) */
	struct uv_footprint sheared = {.uv = {4.0 / 64, 0.4}, .a = {0.5 / 64, 0.3},
				       .b = {-0.5 / 64, 0.3}};
	CHECK_NEAR(texture_eval(tx, &sheared).r, 1, 1e-6);
	texture_destroy(tx);
	texture_pixels_destroy(px);
}

static void transform_moves_a_texel(void)
{
	struct texture_pixels *px = pixels_of(4, 4, index_4);
	/* uv' = R(90) (S uv) + offset with S = (0.5, 0.25): at the surface's
	 * (0.5, 0.25), S uv = (0.25, 0.0625), a quarter turn makes it
	 * (-0.0625, 0.25), and the offset (0.6875, 0.375) brings it to
	 * (0.625, 0.625): texel (2, 1)'s centre, of index 6 */
	struct srt_texture t = image_desc("(test)", SRT_TEXTURE_NEAREST, SRT_WRAP_REPEAT);
	t.uv = (struct srt_uv_transform){.scale = {0.5, 0.25}, .rotate_deg = 90,
					 .offset = {0.6875, 0.375}};
	struct texture *tx = texture_create(&t, px, NULL);
	struct uv_footprint p = point(0.5, 0.25);
	CHECK_NEAR(texture_eval(tx, &p).r, 6, 0);
	/* a step of 1/4 in surface v is -1/16 in u': texel (2, 1) still
	 * (its cell spans [0.5, 0.75)); a step of 1/2 in surface u is +1/4
	 * in v': one row up, texel (2, 0), index 2 */
	p = point(0.5, 0.5);
	CHECK_NEAR(texture_eval(tx, &p).r, 6, 0);
	p = point(1.0, 0.25);
	CHECK_NEAR(texture_eval(tx, &p).r, 2, 0);
	texture_destroy(tx);
	texture_pixels_destroy(px);
}


static size_t decodes(const struct srt_scene *s)
{
	return texture_cache_decodes(s->texture_cache);
}

static void cache_decodes_a_file_once(void)
{
	char path[512], other[600];
	tmp_path(path, sizeof path, "srgb-4x2.png");
	CHECK(write_png(path, 4, 2, 8, PNG_COLOR_TYPE_RGB, &srgb_4x2[0][0][0]));
	/* the same file by another name */
	snprintf(other, sizeof other, "%s/./texture-srgb-4x2.png", test_build_dir());
	struct srt_scene *s = srt_scene_create(NULL);
	struct srt_texture a = image_desc(path, SRT_TEXTURE_NEAREST, SRT_WRAP_REPEAT);
	struct srt_texture b = image_desc(other, SRT_TEXTURE_BILINEAR, SRT_WRAP_CLAMP);
	b.color = (struct srt_color){0.5, 0.5, 0.5};
	int ia = srt_scene_add_texture(s, &a, NULL), ib = srt_scene_add_texture(s, &b, NULL);
	CHECK(ia == 1 && ib == 2);
	CHECK(decodes(s) == 1);
	const struct texture *ta = scene_texture(s, ia), *tb = scene_texture(s, ib);
	CHECK(ta && tb && ta->px == tb->px);
	/* each keeps its own filter, wrap and tint over the shared pixels */
	struct uv_footprint p = point(0.375, 0.75);
	CHECK_NEAR(texture_eval(ta, &p).r, 1, FTOL);
	CHECK_NEAR(texture_eval(tb, &p).r, 0.5, FTOL);
	/* another sRGB choice is another decode */
	a.srgb = 0;
	CHECK(srt_scene_add_texture(s, &a, NULL) == 3);
	CHECK(decodes(s) == 2);
	CHECK(scene_texture(s, 3)->px != ta->px);
	srt_scene_destroy(s);
}

static void memory_images_decode_and_share(void)
{
	char path[512];
	tmp_path(path, sizeof path, "srgb-4x2.png");
	CHECK(write_png(path, 4, 2, 8, PNG_COLOR_TYPE_RGB, &srgb_4x2[0][0][0]));
	FILE *f = fopen(path, "rb");
	unsigned char bytes[4096];
	size_t n = f ? fread(bytes, 1, sizeof bytes, f) : 0;
	if (f)
		fclose(f);
	CHECK(n > 0 && n < sizeof bytes);
	struct srt_scene *s = srt_scene_create(NULL);
	struct srt_texture t = image_desc(NULL, SRT_TEXTURE_NEAREST, SRT_WRAP_REPEAT);
	struct srt_error err = {0};
	int id = scene_add_texture_memory(s, &t, bytes, n, "model.glb#image0", &err);
	CHECK(id == 1);
	CHECK(scene_add_texture_memory(s, &t, bytes, n, "model.glb#image0", &err) == 2);
	CHECK(decodes(s) == 1);
	const struct texture *tx = scene_texture(s, id);
	if (tx) {
		struct uv_footprint p = point(0.625, 0.25);
		CHECK_NEAR(texture_eval(tx, &p).r, L3, FTOL);
	}
	/* bad bytes: the message names the image */
	CHECK(scene_add_texture_memory(s, &t, "not an image", 12, "model.glb#image1", &err) == -1);
	CHECK(strstr(err.message, "model.glb#image1") != NULL);
	srt_scene_destroy(s);
}

static void sixteen_bit_png(void)
{
	char path[512];
	tmp_path(path, sizeof path, "rgb16.png");
	/* 2 x 1, big-endian: (0, 65535, 32768), (1000, 50000, 0) */
	const unsigned char px[12] = {0x00, 0x00, 0xff, 0xff, 0x80, 0x00,
				      0x03, 0xe8, 0xc3, 0x50, 0x00, 0x00};
	CHECK(write_png(path, 2, 1, 16, PNG_COLOR_TYPE_RGB, px));
	struct srt_scene *s = srt_scene_create(NULL);
	struct srt_texture t = image_desc(path, SRT_TEXTURE_NEAREST, SRT_WRAP_REPEAT);
	const struct texture *tx = scene_texture(s, srt_scene_add_texture(s, &t, NULL));
	CHECK(tx != NULL);
	if (tx) {
		/* the sRGB curve at k / 65535 (32768 is not 128 * 257: 16 bits
		 * were kept) */
		struct uv_footprint p = point(0.25, 0.5);
		struct rgb c = texture_eval(tx, &p);
		CHECK_NEAR(c.r, 0, FTOL);
		CHECK_NEAR(c.g, 1, FTOL);
		CHECK_NEAR(c.b, 0.2140482022981852, FTOL);
		p = point(0.75, 0.5);
		c = texture_eval(tx, &p);
		CHECK_NEAR(c.r, 0.001181038846493531, FTOL);
		CHECK_NEAR(c.g, 0.5429248352061989, FTOL);
	}
	srt_scene_destroy(s);
}

static void radiance_hdr_is_linear(void)
{
	char path[512];
	tmp_path(path, sizeof path, "two.hdr");
	/* a flat (not run-length coded) Radiance RGBE file of 2 x 1 texels:
	 * a texel is m * 2^(e - 136) (stb_image's reading, with no half
	 * step): (128, 64, 32; 129) = (1, 0.5, 0.25), (200, 100, 0; 130) =
	 * (3.125, 1.5625, 0) */
	const char head[] = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 1 +X 2\n";
	unsigned char file[64];
	size_t hn = strlen(head);
	memcpy(file, head, hn);
	const unsigned char texels[8] = {128, 64, 32, 129, 200, 100, 0, 130};
	memcpy(file + hn, texels, sizeof texels);
	CHECK(write_bytes(path, file, hn + sizeof texels));
	struct srt_scene *s = srt_scene_create(NULL);
	struct srt_texture t = image_desc(path, SRT_TEXTURE_NEAREST, SRT_WRAP_REPEAT);
	struct srt_error err = {0};
	const struct texture *tx = scene_texture(s, srt_scene_add_texture(s, &t, &err));
	CHECK(tx != NULL);
	if (tx) {
		struct uv_footprint p = point(0.25, 0.5);
		struct rgb c = texture_eval(tx, &p);
		CHECK_NEAR(c.r, 1, 0);
		CHECK_NEAR(c.g, 0.5, 0);
		CHECK_NEAR(c.b, 0.25, 0);
		p = point(0.75, 0.5);
		c = texture_eval(tx, &p);
		CHECK_NEAR(c.r, 3.125, 0);
		CHECK_NEAR(c.g, 1.5625, 0);
		CHECK_NEAR(c.b, 0, 0);
	}
	srt_scene_destroy(s);
}

/* A PNG of a signature and an IHDR chunk alone, claiming w x h. */
static size_t png_header_only(unsigned char *b, unsigned w, unsigned h)
{
	static const unsigned char head[16] = {137, 80, 78, 71, 13, 10, 26, 10,
					       0, 0, 0, 13, 'I', 'H', 'D', 'R'};
	memcpy(b, head, 16);
	const unsigned v[2] = {w, h};
	for (int i = 0; i < 2; i++)
		for (int k = 0; k < 4; k++)
			b[16 + 4 * i + k] = (unsigned char)(v[i] >> (24 - 8 * k));
	const unsigned char rest[5] = {8, 2, 0, 0, 0};
	memcpy(b + 24, rest, 5);
	/* the CRC-32 of the chunk's type and data (PNG spec, annex D) */
	unsigned long crc = 0xffffffffUL;
	for (size_t i = 12; i < 29; i++) {
		crc ^= b[i];
		for (int k = 0; k < 8; k++)
			crc = crc & 1 ? 0xedb88320UL ^ (crc >> 1) : crc >> 1;
	}
	crc ^= 0xffffffffUL;
	for (int k = 0; k < 4; k++)
		b[29 + k] = (unsigned char)(crc >> (24 - 8 * k));
	return 33;
}

/* path must fail with a message naming it and holding want; with
 * fallback, it must become the magenta checker with one warning. */
static void refused(const char *path, const char *want)
{
	struct srt_scene *s = srt_scene_create(NULL);
	struct srt_texture t = image_desc(path, SRT_TEXTURE_NEAREST, SRT_WRAP_REPEAT);
	struct srt_error err = {0};
	CHECK(srt_scene_add_texture(s, &t, &err) == -1);
	CHECK(strstr(err.message, path) == err.message);
	CHECK(strstr(err.message, want) != NULL);
	if (!strstr(err.message, want))
		fprintf(stderr, "  message: %s\n", err.message);
	CHECK(srt_scene_texture_count(s) == 0);
	CHECK(srt_scene_warning_count(s) == 0);
	t.fallback = true;
	int id = srt_scene_add_texture(s, &t, &err);
	CHECK(id == 1);
	CHECK(srt_scene_warning_count(s) == 1);
	const char *w = srt_scene_warning(s, 0);
	CHECK(w && strstr(w, path) == w);
	CHECK(w && strstr(w, want) != NULL);
	CHECK(w && strstr(w, "a magenta and black checker stands in") != NULL);
	CHECK(srt_scene_warning(s, 1) == NULL);
	const struct texture *tx = scene_texture(s, id);
	if (tx) {
		/* 8 x 8 cells: (0, 0) magenta, (1, 0) black */
		struct uv_footprint p = point(1.0 / 16, 1.0 / 16);
		struct rgb c = texture_eval(tx, &p);
		CHECK(c.r == 1 && c.g == 0 && c.b == 1);
		p = point(3.0 / 16, 1.0 / 16);
		c = texture_eval(tx, &p);
		CHECK(c.r == 0 && c.g == 0 && c.b == 0);
	}
	srt_scene_destroy(s);
}

static void bad_images_are_refused(void)
{
	char path[512];
	static char buf[1 << 16];
	/* a PNG cut in half */
	unsigned char big[64 * 64 * 3];
	struct test_rng g = {77};
	for (size_t i = 0; i < sizeof big; i++)
		big[i] = (unsigned char)(test_rand(&g) * 256);
	tmp_path(path, sizeof path, "whole.png");
	CHECK(write_png(path, 64, 64, 8, PNG_COLOR_TYPE_RGB, big));
	FILE *f = fopen(path, "rb");
	size_t n = f ? fread(buf, 1, sizeof buf, f) : 0;
	if (f)
		fclose(f);
	CHECK(n > 1000 && n < sizeof buf);
	tmp_path(path, sizeof path, "truncated.png");
	CHECK(write_bytes(path, buf, n / 2));
	refused(path, "cannot decode the image (stb_image: ");
	/* a JPEG cut short (assimp's spider texture, 15750 bytes, at 7875 and
	 * 3000): the message gives the JPEG decoder's own reason, not one
	 * the sniffing for HDR and 16-bit PNG files left in stb's global */
	f = fopen("/usr/share/assimp/models/OBJ/SpiderTex.jpg", "rb");
	n = f ? fread(buf, 1, sizeof buf, f) : 0;
	if (f)
		fclose(f);
	CHECK(n == 15750);
	for (size_t cut = 0; cut < 2; cut++) {
		tmp_path(path, sizeof path, "cut.jpg");
		CHECK(write_bytes(path, buf, cut ? 3000 : n / 2));
		refused(path, "cannot decode the image (");
		struct srt_error err = {0};
		struct srt_scene *s = srt_scene_create(NULL);
		struct srt_texture t = image_desc(path, SRT_TEXTURE_NEAREST, SRT_WRAP_REPEAT);
		CHECK(srt_scene_add_texture(s, &t, &err) == -1 && !strstr(err.message, "png"));
		srt_scene_destroy(s);
	}
	/* random bytes named .png */
	for (size_t i = 0; i < 3000; i++)
		buf[i] = (char)(test_rand(&g) * 256);
	tmp_path(path, sizeof path, "random.png");
	CHECK(write_bytes(path, buf, 3000));
	refused(path, "not an image stb_image can read (");
	/* a header claiming 100000 x 100000 texels: refused before decoding */
	unsigned char hdr[64];
	size_t hn = png_header_only(hdr, 100000, 100000);
	tmp_path(path, sizeof path, "huge.png");
	CHECK(write_bytes(path, hdr, hn));
	refused(path, "100000 x 100000 texels, over the limit");
	/* within the side limit, over the pixel limit */
	hn = png_header_only(hdr, 32768, 16385);
	tmp_path(path, sizeof path, "many.png");
	CHECK(write_bytes(path, hdr, hn));
	refused(path, "32768 x 16385 texels, over the limit");
	/* empty, a directory, missing */
	tmp_path(path, sizeof path, "empty.png");
	CHECK(write_bytes(path, "", 0));
	refused(path, "empty");
	tmp_path(path, sizeof path, "folder.png");
	mkdir(path, 0755);
	refused(path, "Is a directory");
	tmp_path(path, sizeof path, "missing.png");
	unlink(path);
	refused(path, "No such file");
}

/* Files stb_image 2.27 decodes from memory it never wrote (a binary PNM,
 * an uncompressed TGA or a flat HDR cut short: a different image every run) or never
 * finishes (an HDR run-length count of 0, which is also what it reads
 * past the end: 30 s until the child is killed) are refused from their
 * bytes; whole ones of the same kinds still decode, to the texels by
 * hand. */
static void files_stb_misreads_are_refused(void)
{
	char path[512];
	unsigned char b[256];
	const char hdr_head[] = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n";
	size_t hn = strlen(hdr_head);
	/* P6 of 2 x 2 with the texels of 1 */
	const char pnm[] = "P6\n# a comment\n2 2\n255\n\x80\x80\x80";
	tmp_path(path, sizeof path, "short.ppm");
	CHECK(write_bytes(path, pnm, sizeof pnm - 1));
	refused(path, "truncated");
	/* an uncompressed 24-bit TGA of 2 x 2 (its 18-byte header: no id,
	 * no colour map, type 2, width and height little-endian) with the
	 * texels of 1 */
	const unsigned char tga[18 + 3] = {0, 0, 2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 2, 0, 2, 0, 24, 0,
					   9, 9, 9};
	tmp_path(path, sizeof path, "short.tga");
	CHECK(write_bytes(path, tga, sizeof tga));
	refused(path, "truncated");
	/* a flat HDR (width 4 < 8) of 4 x 1 with 3 texels and a byte */
	memcpy(b, hdr_head, hn);
	size_t n = hn + (size_t)sprintf((char *)b + hn, "-Y 1 +X 4\n");
	memset(b + n, 129, 13);
	tmp_path(path, sizeof path, "short-flat.hdr");
	CHECK(write_bytes(path, b, n + 13));
	refused(path, "its texels end early");
	/* run-length coded, 8 x 1: scanline head 2 2 0 8, then per channel
	 * a run of 8 (136) of one value; channel r's count 0 instead */
	n = hn + (size_t)sprintf((char *)b + hn, "-Y 1 +X 8\n");
	const unsigned char zero[] = {2, 2, 0, 8, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
	memcpy(b + hn + 10, zero, sizeof zero);
	tmp_path(path, sizeof path, "zero-run.hdr");
	CHECK(write_bytes(path, b, n + sizeof zero));
	refused(path, "a run-length count is 0");
	/* the same cut after channel g: the rest reads as counts of 0 */
	const unsigned char runs[] = {2, 2, 0, 8, 136, 100, 136, 50, 136, 25, 136, 129};
	memcpy(b + n, runs, sizeof runs);
	tmp_path(path, sizeof path, "short-runs.hdr");
	CHECK(write_bytes(path, b, n + 8));
	refused(path, "its texels end early");
	/* whole: every texel (100, 50, 25) * 2^(129 - 136) */
	tmp_path(path, sizeof path, "runs.hdr");
	CHECK(write_bytes(path, b, n + sizeof runs));
	struct srt_scene *s = srt_scene_create(NULL);
	struct srt_texture t = image_desc(path, SRT_TEXTURE_NEAREST, SRT_WRAP_REPEAT);
	struct srt_error err = {0};
	const struct texture *tx = scene_texture(s, srt_scene_add_texture(s, &t, &err));
	CHECK(tx != NULL);
	if (tx) {
		struct uv_footprint p = point(0.9, 0.5);
		struct rgb c = texture_eval(tx, &p);
		CHECK_NEAR(c.r, 100.0 / 128, 0);
		CHECK_NEAR(c.g, 50.0 / 128, 0);
		CHECK_NEAR(c.b, 25.0 / 128, 0);
	}
	/* a whole P6 (maxval 255, linear): 2 x 1 texels */
	const char ppm[] = "P6 2 1 255\n\xff\x00\x33\x00\xff\x66";
	tmp_path(path, sizeof path, "whole.ppm");
	CHECK(write_bytes(path, ppm, sizeof ppm - 1));
	t = image_desc(path, SRT_TEXTURE_NEAREST, SRT_WRAP_REPEAT);
	t.srgb = 0;
	tx = scene_texture(s, srt_scene_add_texture(s, &t, &err));
	CHECK(tx != NULL);
	if (tx) {
		struct uv_footprint p = point(0.75, 0.5);
		struct rgb c = texture_eval(tx, &p);
		CHECK_NEAR(c.r, 0, 0);
		CHECK_NEAR(c.g, 1, 0);
		CHECK_NEAR(c.b, 0x66 / 255.0, 1e-7);
	}
	srt_scene_destroy(s);
}

/* A chunk of type (4 letters) and n bytes of data at b, CRC and all. */
static size_t png_chunk(unsigned char *b, const char *type, const unsigned char *data, size_t n)
{
	for (int k = 0; k < 4; k++)
		b[k] = (unsigned char)(n >> (24 - 8 * k));
	memcpy(b + 4, type, 4);
	memcpy(b + 8, data, n);
	unsigned long crc = 0xffffffffUL;
	for (size_t i = 4; i < 8 + n; i++) {
		crc ^= b[i];
		for (int k = 0; k < 8; k++)
			crc = crc & 1 ? 0xedb88320UL ^ (crc >> 1) : crc >> 1;
	}
	crc ^= 0xffffffffUL;
	for (int k = 0; k < 4; k++)
		b[8 + n + k] = (unsigned char)(crc >> (24 - 8 * k));
	return 12 + n;
}

/* A palette PNG of 256 x 1 texels, indices 0 to 255, whose PLTE holds
 * one colour (red): stb_image 2.27 gives indices beyond the palette the
 * uninitialised rest of a stack array (a different image every run); the
 * palette is now padded with black, so texel 0 is red, every other black.
 * (The image data is a stored, uncompressed zlib stream: RFC 1950, 1951.) */
static void palette_index_beyond_plte_is_black(void)
{
	static unsigned char file[1024];
	static const unsigned char sig[8] = {137, 80, 78, 71, 13, 10, 26, 10};
	memcpy(file, sig, 8);
	size_t n = 8;
	const unsigned char ihdr[13] = {0, 0, 1, 0, 0, 0, 0, 1, 8, 3, 0, 0, 0};
	n += png_chunk(file + n, "IHDR", ihdr, sizeof ihdr);
	const unsigned char red[3] = {255, 0, 0};
	n += png_chunk(file + n, "PLTE", red, 3);
	unsigned char z[2 + 5 + 257 + 4];
	unsigned char *raw = z + 7;
	raw[0] = 0; /* filter: none */
	for (int i = 0; i < 256; i++)
		raw[1 + i] = (unsigned char)i;
	const unsigned char head[7] = {0x78, 0x01, 0x01, 257 & 0xff, 257 >> 8,
				       (unsigned char)~(257 & 0xff), (unsigned char)~(257 >> 8)};
	memcpy(z, head, 7);
	unsigned long a = 1, bsum = 0;
	for (int i = 0; i < 257; i++) {
		a = (a + raw[i]) % 65521;
		bsum = (bsum + a) % 65521;
	}
	unsigned long adler = bsum << 16 | a;
	for (int k = 0; k < 4; k++)
		z[7 + 257 + k] = (unsigned char)(adler >> (24 - 8 * k));
	n += png_chunk(file + n, "IDAT", z, sizeof z);
	n += png_chunk(file + n, "IEND", (const unsigned char *)"", 0);
	char path[512];
	tmp_path(path, sizeof path, "short-palette.png");
	CHECK(write_bytes(path, file, n));
	struct srt_scene *s = srt_scene_create(NULL);
	struct srt_texture t = image_desc(path, SRT_TEXTURE_NEAREST, SRT_WRAP_REPEAT);
	struct srt_error err = {0};
	const struct texture *tx = scene_texture(s, srt_scene_add_texture(s, &t, &err));
	CHECK(tx != NULL);
	if (!tx)
		fprintf(stderr, "  message: %s\n", err.message);
	int wrong = 0;
	for (int i = 0; tx && i < 256; i++) {
		struct uv_footprint p = point((i + 0.5) / 256, 0.5);
		struct rgb c = texture_eval(tx, &p);
		wrong += i == 0 ? !(c.r == 1 && c.g == 0 && c.b == 0)
				: !(c.r == 0 && c.g == 0 && c.b == 0);
	}
	CHECK(wrong == 0);
	srt_scene_destroy(s);
}

/* ---- calibration targets -------------------------------------------- */

static void target_corners_and_print(void)
{
	struct srt_scene *s = srt_scene_create(NULL);
	struct srt_target t = {
		.rows = 3, .cols = 4, .square = 0.1, .margin = 0.05,
		.dark = {0.02, 0.02, 0.02}, .light = {0.9, 0.9, 0.9}, .material = -1,
	};
	/* rotated 90 degrees about y, then moved by (1, 2, 3) */
	struct srt_pivot pv = {.translate = {1, 2, 3}, .rotate_deg = {0, 90, 0}, .scale = 1};
	struct srt_error err = {0};
	int obj = srt_scene_add_target(s, &t, &pv, &err);
	CHECK(obj == 0);
	CHECK(srt_scene_texture_count(s) == 1);
	CHECK(s->nmaterials == 1 && s->materials[0].texture == 1);
	CHECK(s->materials[0].color.r == 1 && s->materials[0].diffuse == 0.9);
	/* the board: 4 * 0.1 + 2 * 0.05 = 0.5 wide, 3 * 0.1 + 0.1 = 0.4 deep */
	CHECK_NEAR(s->objects[0].shape.local.board.width, 0.5, 1e-15);
	CHECK_NEAR(s->objects[0].shape.local.board.depth, 0.4, 1e-15);
	struct srt_vec3 c[6];
	CHECK(srt_scene_target_corners(s, obj, c, 6) == 6);
	/* corner (i, j) at local x = -0.25 + 0.05 + 0.1 j, z = -0.2 + 0.05 +
	 * 0.1 i; R_y(90) takes (x, y, z) to (z, y, -x) */
	for (int i = 1; i <= 2; i++)
		for (int j = 1; j <= 3; j++) {
			double x = -0.2 + 0.1 * j, z = -0.15 + 0.1 * i;
			const struct srt_vec3 *q = &c[(i - 1) * 3 + (j - 1)];
			CHECK_NEAR(q->x, 1 + z, 1e-12);
			CHECK_NEAR(q->y, 2, 1e-12);
			CHECK_NEAR(q->z, 3 - x, 1e-12);
		}
	/* corner (1, 1) by hand: local (-0.1, 0, -0.05) -> (0.95, 2, 3.1) */
	CHECK_NEAR(c[0].x, 0.95, 1e-12);
	CHECK_NEAR(c[0].z, 3.1, 1e-12);
	/* room for fewer: the count all the same, only max written */
	struct srt_vec3 few[2] = {{7, 7, 7}, {7, 7, 7}};
	CHECK(srt_scene_target_corners(s, obj, few, 1) == 6);
	CHECK(few[1].x == 7);
	CHECK(srt_scene_target_corners(s, 5, c, 6) == 0);
	/* the print around corner (i, j) = (1, 2), at u = 0.5 + x / 0.5, v =
	 * 0.5 - z / 0.4: the square (col, row) is dark where col + row is
	 * even; at +x, +z of the corner is (2, 1), light; at -x, +z (1, 1),
	 * dark; at -x, -z (1, 0), light; at +x, -z (2, 0), dark (+z is -v) */
	const struct texture *tx = scene_texture(s, 1);
	double x = -0.2 + 0.1 * 2, z = -0.15 + 0.1 * 1;
	double u = 0.5 + x / 0.5, v = 0.5 - z / 0.4, e = 1e-3;
	struct uv_footprint p = point(u + e, v - e); /* +x, +z */
	CHECK_NEAR(texture_eval(tx, &p).r, 0.9, 1e-12);
	p = point(u - e, v - e);
	CHECK_NEAR(texture_eval(tx, &p).r, 0.02, 1e-12);
	p = point(u - e, v + e);
	CHECK_NEAR(texture_eval(tx, &p).r, 0.9, 1e-12);
	p = point(u + e, v + e);
	CHECK_NEAR(texture_eval(tx, &p).r, 0.02, 1e-12);
	/* the first square, at local (-x, -z): u near 0, v near 1, dark; the
	 * margin light */
	p = point(0.1 + 0.05 / 0.5, 0.9 - 0.05 / 0.4);
	CHECK_NEAR(texture_eval(tx, &p).r, 0.02, 1e-12);
	p = point(0.05, 0.5);
	CHECK_NEAR(texture_eval(tx, &p).r, 0.9, 1e-12);
	/* a footprint over the four squares at a corner averages them */
	struct uv_footprint f = box(u, v, 0.05 / 0.5, 0.05 / 0.4);
	CHECK_NEAR(texture_eval(tx, &f).r, (0.9 + 0.02) / 2, 1e-12);
	/* rows and cols at least 2 */
	t.rows = 1;
	CHECK(srt_scene_add_target(s, &t, NULL, &err) == -1);
	CHECK(!strcmp(err.field, "rows"));
	/* and at most SRT_TARGET_MAX_SQUARES (1000) */
	t.rows = 3;
	t.cols = 1001;
	CHECK(srt_scene_add_target(s, &t, NULL, &err) == -1);
	CHECK(!strcmp(err.field, "cols") && strstr(err.message, "[2, 1000]"));
	t.cols = 4;
	t.square = 0;
	CHECK(srt_scene_add_target(s, &t, NULL, &err) == -1);
	CHECK(!strcmp(err.field, "square"));
	t.square = 0.1;
	t.material = 4;
	CHECK(srt_scene_add_target(s, &t, NULL, &err) == -1);
	CHECK(!strcmp(err.field, "material"));
	CHECK(srt_scene_object_count(s) == 1 && srt_scene_texture_count(s) == 1);
	srt_scene_destroy(s);
}

/* A brute-force check of the target's exact box filter, as for the
 * patterns: squares of 1/4 in a margin of 1/2 on a 4 x 4 target (a 2 x 2
 * board) put every edge at a multiple of 1/8 in uv. */
static void target_box_is_exact(void)
{
	struct srt_target t = {
		.rows = 4, .cols = 4, .square = 0.25, .margin = 0.5,
		.dark = {0, 0, 0}, .light = {1, 1, 1}, .material = -1,
	};
	struct texture *tx = texture_create_target(&t, NULL);
	struct test_rng g = {99};
	double worst = 0;
	for (int k = 0; k < 6; k++) {
		double u = floor(test_rand(&g) * 64) / 64, v = floor(test_rand(&g) * 64) / 64;
		double hu = ldexp(1, (int)(test_rand(&g) * 5)) / 64;
		double hv = ldexp(1, (int)(test_rand(&g) * 5)) / 64;
		struct uv_footprint f = box(u, v, hu, hv);
		struct rgb want = brute_box(tx, u, v, hu, hv, 512);
		worst = fmax(worst, fabs(texture_eval(tx, &f).r - want.r));
	}
	CHECK(worst <= 1e-9);
	texture_destroy(tx);
}


static bool finite_rgb_of(struct rgb c)
{
	return isfinite(c.r) && isfinite(c.g) && isfinite(c.b);
}

/* NaN, infinite and huge look-ups give a finite colour of the texture,
 * for every kind, wrap mode and filter (and no undefined conversion:
 * UBSan runs this too) */
static void odd_lookups_stay_finite(void)
{
	struct texture_pixels *px = pixels_of(5, 3, checker_8);
	struct srt_target tg = {.rows = 2, .cols = 3, .square = 1, .margin = 0.5,
				.dark = {0, 0, 0}, .light = {1, 1, 1}, .material = -1};
	const double vals[] = {NAN, INFINITY, -INFINITY, 1e300, -1e300, 1e17, 0.5, -3.25};
	size_t nv = sizeof vals / sizeof vals[0];
	int bad = 0;
	for (int kind = 0; kind < 4; kind++)
		for (int wrap = 0; wrap < 3; wrap++)
			for (int filter = 0; filter < 3; filter++) {
				struct srt_texture d = image_desc("(test)",
								  (enum srt_texture_filter)filter,
								  (enum srt_wrap)wrap);
				d.pattern = kind == 0 ? SRT_PATTERN_IMAGE
					    : kind == 1 ? SRT_PATTERN_CHECKER : SRT_PATTERN_GRID;
				d.uv.scale[0] = 1e10;
				struct texture *tx = kind == 0 ? texture_create(&d, px, NULL)
						     : kind == 3 ? texture_create_target(&tg, NULL)
								 : texture_create(&d, NULL, NULL);
				for (size_t i = 0; i < nv; i++)
					for (size_t j = 0; j < nv; j++) {
						struct uv_footprint f = {
							.uv = {vals[i], vals[j]},
							.a = {vals[j], 0.01},
							.b = {vals[(i + j) % nv], vals[i]},
						};
						bad += !finite_rgb_of(texture_eval(tx, &f));
					}
				texture_destroy(tx);
			}
	CHECK(bad == 0);
	texture_pixels_destroy(px);
}

const struct test_case tests_texture[] = {
	{"checker_point_values", checker_point_values},
	{"grid_point_values", grid_point_values},
	{"checker_box_is_exact", checker_box_is_exact},
	{"grid_box_is_exact", grid_box_is_exact},
	{"texture_fields_checked", texture_fields_checked},
	{"png_texels_are_linear", png_texels_are_linear},
	{"grey_and_alpha_are_expanded", grey_and_alpha_are_expanded},
	{"wrap_modes", wrap_modes},
	{"mip_levels_by_hand", mip_levels_by_hand},
	{"odd_level_weights_by_hand", odd_level_weights_by_hand},
	{"odd_pyramids_keep_the_mean", odd_pyramids_keep_the_mean},
	{"large_footprint_gives_the_mean", large_footprint_gives_the_mean},
	{"anisotropic_probes", anisotropic_probes},
	{"transform_moves_a_texel", transform_moves_a_texel},
	{"cache_decodes_a_file_once", cache_decodes_a_file_once},
	{"memory_images_decode_and_share", memory_images_decode_and_share},
	{"sixteen_bit_png", sixteen_bit_png},
	{"radiance_hdr_is_linear", radiance_hdr_is_linear},
	{"bad_images_are_refused", bad_images_are_refused},
	{"files_stb_misreads_are_refused", files_stb_misreads_are_refused},
	{"palette_index_beyond_plte_is_black", palette_index_beyond_plte_is_black},
	{"target_corners_and_print", target_corners_and_print},
	{"target_box_is_exact", target_box_is_exact},
	{"odd_lookups_stay_finite", odd_lookups_stay_finite},
	{NULL, NULL},
};
