/* Pixel sampling and adaptive subsampling: where samples fall, what an
 * edge averages to, that images depend on the seed and never on the
 * thread count, and what adaptive subsampling traces and costs. */
#include <stdlib.h>
#include <string.h>

#include "image/image_impl.h"
#include "render/adaptive.h"
#include "render/sampler.h"
#include "sewerrt/sewerrt.h"
#include "test.h"

static void grid_samples_fill_every_stratum_once(void)
{
	/* 16 samples: a 4 x 4 jittered grid, one in each cell of the pixel */
	static struct pixel_samples ps;
	struct pixel_rng rng = pixel_rng_make(7, 3, 5);
	sampler_pixel(16, SRT_FILTER_BOX, &rng, &ps);
	int cells[16] = {0};
	for (int k = 0; k < 16; k++) {
		CHECK(ps.dx[k] >= -0.5 && ps.dx[k] < 0.5 && ps.dy[k] >= -0.5 && ps.dy[k] < 0.5);
		int cx = (int)((ps.dx[k] + 0.5) * 4), cy = (int)((ps.dy[k] + 0.5) * 4);
		cells[cy * 4 + cx]++;
		int lx = (int)(ps.lu[k] * 4), ly = (int)(ps.lv[k] * 4);
		CHECK(lx >= 0 && lx < 4 && ly >= 0 && ly < 4);
	}
	for (int k = 0; k < 16; k++)
		CHECK(cells[k] == 1);
}

static void rooks_samples_fill_every_row_and_column(void)
{
	/* 7 samples (not a square): one in each of 7 columns and 7 rows */
	static struct pixel_samples ps;
	struct pixel_rng rng = pixel_rng_make(1, 0, 0);
	sampler_pixel(7, SRT_FILTER_BOX, &rng, &ps);
	int col[7] = {0}, row[7] = {0};
	for (int k = 0; k < 7; k++) {
		col[(int)((ps.dx[k] + 0.5) * 7)]++;
		row[(int)((ps.dy[k] + 0.5) * 7)]++;
	}
	for (int k = 0; k < 7; k++)
		CHECK(col[k] == 1 && row[k] == 1);
}

static void one_sample_is_the_centre(void)
{
	static struct pixel_samples ps;
	struct pixel_rng rng = pixel_rng_make(99, 12, 34);
	sampler_pixel(1, SRT_FILTER_TENT, &rng, &ps);
	CHECK(ps.n == 1 && ps.dx[0] == 0.0 && ps.dy[0] == 0.0);
	CHECK(ps.lu[0] == 0.5 && ps.lv[0] == 0.5);
}

static void tent_warp_has_the_tent_distribution(void)
{
	/* The tent 1 - |t| on (-1, 1): mean 0, variance 1/6, and
	 * P(|t| < 1/2) = 3/4. The inverse distribution at u = 1/8 is
	 * sqrt(1/4) - 1 = -1/2, at 1/2 it is 0. */
	CHECK_NEAR(sampler_tent(0.125), -0.5, 1e-15);
	CHECK_NEAR(sampler_tent(0.5), 0.0, 1e-15);
	CHECK_NEAR(sampler_tent(0.875), 0.5, 1e-15);
	struct test_rng r = {42};
	double sum = 0, sq = 0;
	int inner = 0, n = 200000;
	for (int k = 0; k < n; k++) {
		double t = sampler_tent(test_rand(&r));
		CHECK(t > -1.0 && t < 1.0);
		sum += t;
		sq += t * t;
		inner += fabs(t) < 0.5;
	}
	CHECK_NEAR(sum / n, 0.0, 0.005);
	CHECK_NEAR(sq / n, 1.0 / 6.0, 0.003);
	CHECK_NEAR((double)inner / n, 0.75, 0.005);
}

/* A white board filling x < 0 seen straight down by a plain camera:
 * one pixel of side 1 whose centre is on the board's edge. */
static struct srt_scene *edge_scene(void)
{
	struct srt_scene *s = srt_scene_create(NULL);
	struct srt_material m = srt_material_default();
	m.color = (struct srt_color){1, 1, 1};
	m.ambient = 1.0;
	m.diffuse = m.specular = 0.0;
	int mi = srt_scene_add_material(s, &m, NULL);
	struct srt_pivot p = srt_pivot_identity();
	p.translate.x = -50.0; /* a 100 x 100 board, its right edge at x = 0 */
	srt_scene_add_board(s, 100, 100, mi, &p, NULL);
	CHECK(srt_scene_commit(s, NULL));
	return s;
}

static double edge_pixel(struct srt_scene *s, int samples, enum srt_filter f,
			 uint64_t seed)
{
	struct srt_camera_desc c = {.kind = SRT_CAMERA_PLAIN, .position = {0, 5, 0},
				    .look_at = {0, 0, 0}, .up = {0, 0, -1},
				    .real_width = 1.0};
	struct srt_render_settings st = {.width = 1, .height = 1, .ambient = {1, 1, 1},
					 .threads = 1, .samples = samples, .filter = f,
					 .seed = seed};
	struct srt_image *img = test_render(s, &c, &st, NULL, NULL);
	double v = img ? srt_image_pixel(img, 0, 0).r : -1;
	srt_image_destroy(img);
	return v;
}

static void an_edge_through_the_centre_averages_to_one_half(void)
{
	/* A 4 x 4 grid puts two columns of samples on each side of an edge
	 * through the pixel's centre, jitter or not: exactly 8 of 16. The
	 * tent's warp keeps u < 1/2 left of the centre: exactly 1/2 too.
	 * One sample at the centre sits on the edge and sees (numerically)
	 * one side: 0 or 1. */
	struct srt_scene *s = edge_scene();
	for (uint64_t seed = 0; seed < 5; seed++) {
		CHECK_NEAR(edge_pixel(s, 16, SRT_FILTER_BOX, seed), 0.5, 1e-6);
		CHECK_NEAR(edge_pixel(s, 64, SRT_FILTER_TENT, seed), 0.5, 1e-6);
	}
	double one = edge_pixel(s, 1, SRT_FILTER_BOX, 0);
	CHECK(one == 0.0 || one == 1.0);
	srt_scene_destroy(s);
}

static struct srt_image *render_default(int w, int h, int threads, int samples,
					enum srt_filter f, uint64_t seed, double adaptive,
					struct srt_render_stats *stats)
{
	struct srt_scene *s = srt_scene_create_default(NULL);
	CHECK(srt_scene_commit(s, NULL));
	struct srt_camera_desc c = srt_scene_camera(s);
	struct srt_render_settings st = srt_scene_settings(s);
	st.width = w;
	st.height = h;
	st.threads = threads;
	st.samples = samples;
	st.filter = f;
	st.seed = seed;
	st.adaptive = adaptive;
	struct srt_image *img = test_render(s, &c, &st, stats, NULL);
	srt_scene_destroy(s);
	CHECK(img != NULL);
	return img;
}

static bool same_pixels(const struct srt_image *a, const struct srt_image *b)
{
	size_t n = (size_t)a->width * a->height;
	return a->width == b->width && a->height == b->height &&
	       !memcmp(a->rgb, b->rgb, 3 * n * sizeof(float)) &&
	       !memcmp(a->mask, b->mask, n);
}

static void samples_depend_on_the_seed_not_the_threads(void)
{
	/* 100 x 70: tiles cut at 64, so threads share rows and columns */
	struct srt_image *a = render_default(100, 70, 1, 4, SRT_FILTER_TENT, 3, 0, NULL);
	struct srt_image *b = render_default(100, 70, 2, 4, SRT_FILTER_TENT, 3, 0, NULL);
	struct srt_image *c = render_default(100, 70, 5, 4, SRT_FILTER_TENT, 3, 0, NULL);
	struct srt_image *d = render_default(100, 70, 2, 4, SRT_FILTER_TENT, 4, 0, NULL);
	CHECK(same_pixels(a, b));
	CHECK(same_pixels(a, c));
	CHECK(!same_pixels(a, d)); /* another seed, other jitter */
	srt_image_destroy(a);
	srt_image_destroy(b);
	srt_image_destroy(c);
	srt_image_destroy(d);
}

static void adaptive_is_the_same_for_any_thread_count(void)
{
	struct srt_render_stats s1, s3;
	struct srt_image *a = render_default(150, 110, 1, 1, 0, 0, 0.03, &s1);
	struct srt_image *b = render_default(150, 110, 3, 1, 0, 0, 0.03, &s3);
	CHECK(same_pixels(a, b));
	CHECK(s1.pixels_traced == s3.pixels_traced);
	srt_image_destroy(a);
	srt_image_destroy(b);
}

static void adaptive_traces_only_block_corners_of_an_empty_scene(void)
{
	/* Nothing to see: every 8 x 8 block's corners agree, so only the
	 * corners are traced: columns 0, 8, ..., 56 and the last, 63; rows 0,
	 * 8, ..., 40 and the last, 43: 9 x 7 = 63 of 2816 pixels (each keeps
	 * its traced value), the rest interpolated background. */
	struct srt_scene *s = srt_scene_create(NULL);
	CHECK(srt_scene_commit(s, NULL));
	struct srt_camera_desc c = srt_scene_camera(s);
	struct srt_render_settings st = srt_scene_settings(s);
	st.width = 64;
	st.height = 44;
	st.background = (struct srt_color){0.2, 0.3, 0.4};
	st.adaptive = 0.01;
	struct srt_render_stats stats;
	struct srt_image *img = test_render(s, &c, &st, &stats, NULL);
	if (CHECK(img != NULL)) {
		CHECK(stats.pixels_traced == 63);
		CHECK(stats.primary_rays == 63);
		struct srt_color p = srt_image_pixel(img, 13, 29);
		CHECK_NEAR(p.r, 0.2, 1e-6);
		CHECK_NEAR(p.b, 0.4, 1e-6);
	}
	srt_image_destroy(img);
	srt_scene_destroy(s);
}

/* PSNR of two images' 8-bit sRGB values, as they are seen. */
static double psnr(const struct srt_image *a, const struct srt_image *b)
{
	size_t n = (size_t)a->width * a->height * 3;
	double se = 0;
	for (size_t k = 0; k < n; k++) {
		double d = (double)image_srgb8(a->rgb[k]) - image_srgb8(b->rgb[k]);
		se += d * d;
	}
	return se == 0 ? INFINITY : 10 * log10(255.0 * 255.0 / (se / n));
}

static void adaptive_default_scene_share_and_psnr(void)
{
	/* The floor of issue 4: at most 40 % of the pixels traced, at least
	 * 38 dB against tracing every pixel, on the thesis's scene. */
	struct srt_render_stats st;
	struct srt_image *full = render_default(640, 480, 0, 1, 0, 0, 0, NULL);
	struct srt_image *ad = render_default(640, 480, 0, 1, 0, 0, 0.03, &st);
	double share = (double)st.pixels_traced / (640.0 * 480.0);
	double p = psnr(full, ad);
	fprintf(stderr, "  adaptive 0.03 at 640x480: %.1f%% traced, PSNR %.2f dB\n",
		100 * share, p);
	CHECK(share <= 0.40);
	CHECK(p >= 38.0);
	srt_image_destroy(full);
	srt_image_destroy(ad);
}

static void adaptive_refuses_samples_and_bad_thresholds(void)
{
	struct srt_scene *s = srt_scene_create_default(NULL);
	CHECK(srt_scene_commit(s, NULL));
	struct srt_camera_desc c = srt_scene_camera(s);
	struct srt_render_settings st = srt_scene_settings(s);
	st.width = st.height = 8;
	struct srt_error e;
	st.adaptive = 0.1;
	st.samples = 4;
	CHECK(!test_render(s, &c, &st, NULL, &e) && strstr(e.message, "adaptive"));
	st.samples = 1;
	st.adaptive = NAN;
	CHECK(!test_render(s, &c, &st, NULL, &e) && strstr(e.message, "adaptive"));
	st.adaptive = -1;
	CHECK(!test_render(s, &c, &st, NULL, &e) && strstr(e.message, "adaptive"));
	st.adaptive = 0;
	st.samples = 4097;
	CHECK(!test_render(s, &c, &st, NULL, &e) && strstr(e.message, "samples"));
	st.samples = 1;
	st.filter = (enum srt_filter)7;
	CHECK(!test_render(s, &c, &st, NULL, &e) && strstr(e.message, "filter"));
	srt_scene_destroy(s);
}

/* Inside a uniformly lit sphere every ray sees the same colour, 1. */
static struct srt_scene *dome_scene(void)
{
	struct srt_scene *s = srt_scene_create(NULL);
	struct srt_material m = srt_material_default();
	m.color = (struct srt_color){1, 1, 1};
	m.ambient = 1.0;
	m.diffuse = m.specular = 0.0;
	int mi = srt_scene_add_material(s, &m, NULL);
	srt_scene_add_sphere(s, (struct srt_vec3){0, 0, 0}, 100, mi, NULL, NULL);
	CHECK(srt_scene_commit(s, NULL));
	return s;
}

static void tent_samples_beyond_the_edge_stay_in_the_image(void)
{
	/* A tent sample can fall a pixel outside the image, where the
	 * equirectangular camera has no ray; mirrored back in, the edge
	 * pixels stay as bright as the rest (1, not 1 - the share outside). */
	struct srt_scene *s = dome_scene();
	struct srt_camera_desc c = {.kind = SRT_CAMERA_EQUIRECTANGULAR, .look_at = {0, 0, -1},
				    .up = {0, 1, 0}};
	struct srt_render_settings st = {.width = 32, .height = 16, .ambient = {1, 1, 1},
					 .samples = 16, .filter = SRT_FILTER_TENT, .threads = 2};
	struct srt_image *img = test_render(s, &c, &st, NULL, NULL);
	if (CHECK(img != NULL)) {
		double lo = 1, hi = 1;
		for (int y = 0; y < 16; y++)
			for (int x = 0; x < 32; x++) {
				double v = srt_image_pixel(img, x, y).r;
				lo = fmin(lo, v);
				hi = fmax(hi, v);
			}
		CHECK_NEAR(lo, 1.0, 1e-6);
		CHECK_NEAR(hi, 1.0, 1e-6);
	}
	srt_image_destroy(img);
	srt_scene_destroy(s);
}

static void adaptive_masks_equal_the_full_masks(void)
{
	/* A fisheye's circle can cross a block whose four corners all lie
	 * outside it (9 x 9: the corners of the one block are the image's):
	 * the pixels inside still get their rays and their mask. */
	struct srt_scene *s = srt_scene_create_default(NULL);
	CHECK(srt_scene_commit(s, NULL));
	struct srt_camera_desc c = srt_scene_camera(s);
	c.kind = SRT_CAMERA_FISHEYE;
	c.fov_deg = 0;
	const int sizes[][2] = {{9, 9}, {7, 3}, {65, 129}, {40, 24}};
	for (int k = 0; k < 4; k++) {
		struct srt_render_settings st = srt_scene_settings(s);
		st.width = sizes[k][0];
		st.height = sizes[k][1];
		struct srt_image *full = test_render(s, &c, &st, NULL, NULL);
		st.adaptive = 1e9; /* colours never differ enough */
		struct srt_image *ad = test_render(s, &c, &st, NULL, NULL);
		if (CHECK(full && ad))
			CHECK(!memcmp(full->mask, ad->mask, (size_t)st.width * st.height));
		srt_image_destroy(full);
		srt_image_destroy(ad);
	}
	srt_scene_destroy(s);
}

static void adaptive_splits_where_the_lights_differ(void)
{
	/* One board under one light; a small sphere above it casts a shadow.
	 * With an infinite colour threshold only "the same object" and "the
	 * same lights" can split a block: without the sphere's shadow every
	 * block is interpolated (9 x 9 = 81 corners of a 64 x 64 image);
	 * with it, the blocks across the shadow's edge split, and a pixel in
	 * the shadow's core is as dark as when fully traced. The sphere is
	 * hidden from the camera's direct view (no other object appears). */
	struct srt_scene *s = srt_scene_create(NULL);
	struct srt_material m = srt_material_default();
	int mi = srt_scene_add_material(s, &m, NULL);
	srt_scene_add_board(s, 20, 20, mi, NULL, NULL);
	struct srt_light L = {{0, 10, 0}, {1, 1, 1}, 1.0, SRT_FALLOFF_NONE};
	srt_scene_add_light(s, &L, NULL);
	CHECK(srt_scene_commit(s, NULL));
	struct srt_camera_desc c = {.kind = SRT_CAMERA_PLAIN, .position = {0, 5, 0},
				    .look_at = {0, 0, 0}, .up = {0, 0, -1}, .real_width = 8};
	struct srt_render_settings st = {.width = 64, .height = 64, .threads = 1,
					 .adaptive = 1e9};
	struct srt_render_stats lit, shadowed;
	struct srt_image *a = test_render(s, &c, &st, &lit, NULL);
	CHECK(lit.pixels_traced == 81);
	srt_image_destroy(a);
	/* the occluder sits above the camera's rectangle (y = 7 > 5): the
	 * plain camera's rays start at y = 5 going down, so it never sees
	 * it, but it shades the board below */
	srt_scene_add_sphere(s, (struct srt_vec3){0.3, 7, 0.2}, 0.9, mi, NULL, NULL);
	CHECK(srt_scene_commit(s, NULL));
	a = test_render(s, &c, &st, &shadowed, NULL);
	st.adaptive = 0;
	struct srt_image *full = test_render(s, &c, &st, NULL, NULL);
	CHECK(shadowed.pixels_traced > 81 + 16);
	if (CHECK(a && full)) {
		/* below the sphere's centre: the board in full shadow */
		int x = 32 + (int)(0.3 / 8 * 64), y = 32 + (int)(0.2 / 8 * 64);
		CHECK(srt_image_pixel(full, x, y).r < srt_image_pixel(full, 2, 2).r);
		CHECK(srt_image_pixel(a, x, y).r == srt_image_pixel(full, x, y).r);
	}
	srt_image_destroy(a);
	srt_image_destroy(full);
	srt_scene_destroy(s);
}

/* A synthetic source: a colour ramp, two objects split by a diagonal, a
 * disc of valid pixels. */
struct ramp {
	int w, h;
};

static struct adaptive_sample ramp_trace(void *ctx, int x, int y)
{
	struct ramp *r = ctx;
	struct adaptive_sample s = {.color = {x * 0.01, y * 0.02, 0.5},
				    .object = x + 2 * y > r->w ? 1 : 0, .lights = 1,
				    .valid = true};
	double dx = x + 0.5 - r->w / 2.0, dy = y + 0.5 - r->h / 2.0;
	s.valid = dx * dx + dy * dy <= 0.2 * r->w * r->w;
	if (!s.valid)
		s.object = -1;
	return s;
}

static bool ramp_has_ray(void *ctx, int x, int y)
{
	return ramp_trace(ctx, x, y).valid;
}

static void adaptive_result_does_not_depend_on_the_tiling(void)
{
	/* The same 150 x 70 image rendered in tiles of 8, 32 and 64: blocks
	 * lie on a grid fixed to the image, so every pixel comes out the
	 * same, and so does the count of traced pixels. */
	struct ramp r = {150, 70};
	struct adaptive_source src = {&r, ramp_trace, ramp_has_ray, 150, 70, 0.05};
	size_t n = 150 * 70;
	float *rgb[3];
	uint8_t *mask[3];
	uint64_t traced[3] = {0};
	const int sizes[3] = {8, 32, 64};
	struct adaptive_tile *t = adaptive_tile_create();
	for (int k = 0; k < 3; k++) {
		rgb[k] = calloc(3 * n, sizeof(float));
		mask[k] = calloc(n, 1);
		for (int y0 = 0; y0 < 70; y0 += sizes[k])
			for (int x0 = 0; x0 < 150; x0 += sizes[k])
				traced[k] += adaptive_render(t, &src, x0, y0, sizes[k], rgb[k],
							     mask[k]);
	}
	CHECK(!memcmp(rgb[0], rgb[1], 3 * n * sizeof(float)));
	CHECK(!memcmp(rgb[0], rgb[2], 3 * n * sizeof(float)));
	CHECK(!memcmp(mask[0], mask[2], n));
	CHECK(traced[0] == traced[1] && traced[0] == traced[2]);
	CHECK(traced[0] > 0 && traced[0] < n / 2);
	for (int k = 0; k < 3; k++) {
		free(rgb[k]);
		free(mask[k]);
	}
	adaptive_tile_destroy(t);
}

const struct test_case tests_sampling[] = {
	{"tent_samples_beyond_the_edge_stay_in_the_image",
	 tent_samples_beyond_the_edge_stay_in_the_image},
	{"adaptive_masks_equal_the_full_masks", adaptive_masks_equal_the_full_masks},
	{"adaptive_splits_where_the_lights_differ", adaptive_splits_where_the_lights_differ},
	{"adaptive_result_does_not_depend_on_the_tiling",
	 adaptive_result_does_not_depend_on_the_tiling},
	{"grid_samples_fill_every_stratum_once", grid_samples_fill_every_stratum_once},
	{"rooks_samples_fill_every_row_and_column", rooks_samples_fill_every_row_and_column},
	{"one_sample_is_the_centre", one_sample_is_the_centre},
	{"tent_warp_has_the_tent_distribution", tent_warp_has_the_tent_distribution},
	{"an_edge_through_the_centre_averages_to_one_half",
	 an_edge_through_the_centre_averages_to_one_half},
	{"samples_depend_on_the_seed_not_the_threads",
	 samples_depend_on_the_seed_not_the_threads},
	{"adaptive_is_the_same_for_any_thread_count", adaptive_is_the_same_for_any_thread_count},
	{"adaptive_traces_only_block_corners_of_an_empty_scene",
	 adaptive_traces_only_block_corners_of_an_empty_scene},
	{"adaptive_default_scene_share_and_psnr", adaptive_default_scene_share_and_psnr},
	{"adaptive_refuses_samples_and_bad_thresholds",
	 adaptive_refuses_samples_and_bad_thresholds},
	{NULL, NULL},
};
