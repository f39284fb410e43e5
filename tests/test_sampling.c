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
	struct srt_image *img = srt_render(s, &c, &st, NULL, NULL);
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
	struct srt_image *img = srt_render(s, &c, &st, stats, NULL);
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
	/* Nothing to see: every 8 x 8 block's corners agree, so each block
	 * traces just the pixel it owns at its top-left corner: for 64 x 44
	 * that is 8 x 6 = 48 of 2816 pixels; the rest are interpolated
	 * background. */
	struct srt_scene *s = srt_scene_create(NULL);
	CHECK(srt_scene_commit(s, NULL));
	struct srt_camera_desc c = srt_scene_camera(s);
	struct srt_render_settings st = srt_scene_settings(s);
	st.width = 64;
	st.height = 44;
	st.background = (struct srt_color){0.2, 0.3, 0.4};
	st.adaptive = 0.01;
	struct srt_render_stats stats;
	struct srt_image *img = srt_render(s, &c, &st, &stats, NULL);
	if (CHECK(img != NULL)) {
		CHECK(stats.pixels_traced == 48);
		CHECK(stats.primary_rays == 9 * 7); /* 9 x 7 block corners */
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
	CHECK(!srt_render(s, &c, &st, NULL, &e) && strstr(e.message, "adaptive"));
	st.samples = 1;
	st.adaptive = NAN;
	CHECK(!srt_render(s, &c, &st, NULL, &e) && strstr(e.message, "adaptive"));
	st.adaptive = -1;
	CHECK(!srt_render(s, &c, &st, NULL, &e) && strstr(e.message, "adaptive"));
	st.adaptive = 0;
	st.samples = 4097;
	CHECK(!srt_render(s, &c, &st, NULL, &e) && strstr(e.message, "samples"));
	st.samples = 1;
	st.filter = (enum srt_filter)7;
	CHECK(!srt_render(s, &c, &st, NULL, &e) && strstr(e.message, "filter"));
	srt_scene_destroy(s);
}

const struct test_case tests_sampling[] = {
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
