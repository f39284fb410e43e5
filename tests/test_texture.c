/* Textures: patterns and their exact filtering, images (decoding, sRGB,
 * wrap modes, mip-maps, anisotropic footprints), the cache, bad images,
 * calibration targets. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scene/scene_impl.h"
#include "shade/texture.h"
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

const struct test_case tests_texture[] = {
	{"checker_point_values", checker_point_values},
	{"grid_point_values", grid_point_values},
	{"checker_box_is_exact", checker_box_is_exact},
	{"grid_box_is_exact", grid_box_is_exact},
	{"texture_fields_checked", texture_fields_checked},
	{NULL, NULL},
};
