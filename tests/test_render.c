/* Image tests: analytic scenes checked numerically, thread-count
 * independence, and the default scene against a committed reference. */
#include <float.h>
#include <math.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include "image/image_impl.h"
#include "sewerrt/sewerrt.h"
#include "test.h"

static const struct srt_color black = {0, 0, 0};

static struct srt_render_settings settings(int w, int h)
{
	struct srt_render_settings st = {.width = w, .height = h, .max_depth = 5,
					 .background = black, .ambient = black,
					 .bounding_spheres = true, .min_weight = 1.0 / 512};
	return st;
}

static struct srt_camera_desc camera(enum srt_camera_kind kind, struct srt_vec3 pos,
				     struct srt_vec3 at, struct srt_vec3 up, double rw)
{
	struct srt_camera_desc c = {.kind = kind, .position = pos, .look_at = at, .up = up,
				    .real_width = rw};
	return c;
}

static int count_lit(const struct srt_image *img)
{
	int n = 0;
	for (int y = 0; y < srt_image_height(img); y++)
		for (int x = 0; x < srt_image_width(img); x++) {
			struct srt_color c = srt_image_pixel(img, x, y);
			n += c.r + c.g + c.b > 0;
		}
	return n;
}

static struct srt_scene *sphere_scene(void)
{
	struct srt_scene *s = srt_scene_create(NULL);
	struct srt_material m = srt_material_default();
	m.ambient = 1.0;
	int mi = srt_scene_add_material(s, &m, NULL);
	srt_scene_add_sphere(s, (struct srt_vec3){0, 0, 0}, 1.0, mi, NULL, NULL);
	CHECK(srt_scene_commit(s, NULL));
	return s;
}

static void plain_sphere_projected_area(void)
{
	/* Parallel projection of a unit sphere onto a 4 x 4 rectangle seen by
	 * 200 x 200 pixels (0.02 a pixel): a disc of pi / 0.02^2 = 7853.98
	 * pixels, whatever the distance (thesis 5.2). Ambient light only. */
	struct srt_scene *s = sphere_scene();
	struct srt_render_settings st = settings(200, 200);
	st.ambient = (struct srt_color){1, 1, 1};
	struct srt_camera_desc c = camera(SRT_CAMERA_PLAIN, (struct srt_vec3){0, 0, 10},
					  (struct srt_vec3){0, 0, 0},
					  (struct srt_vec3){0, 1, 0}, 4.0);
	struct srt_image *img = test_render(s, &c, &st, NULL, NULL);
	int near_area = count_lit(img);
	srt_image_destroy(img);
	c.position.z = 100; /* moved back: the same image */
	img = test_render(s, &c, &st, NULL, NULL);
	CHECK(count_lit(img) == near_area);
	CHECK_NEAR(near_area, 7853.98, 40);
	srt_image_destroy(img);
	c.real_width = 8.0; /* doubled rectangle: a quarter of the area */
	img = test_render(s, &c, &st, NULL, NULL);
	CHECK_NEAR(count_lit(img), 7853.98 / 4, 20);
	srt_image_destroy(img);
	srt_scene_destroy(s);
}

static void lit_board_exact_values(void)
{
	/* A board under one white light of intensity 100 at height 10 with
	 * inverse-square fall-off, seen straight down by a plain camera.
	 * Diffuse 0.5, no ambient or specular: at (x, 0, z), d^2 = x^2 + z^2
	 * + 100 and cos = 10 / d, so the value is 0.5 * 100 / d^2 * 10 / d
	 * (eq. 2, 19). Centre: 0.5. */
	struct srt_scene *s = srt_scene_create(NULL);
	struct srt_material m = {.color = {1, 1, 1}, .ambient = 0, .diffuse = 0.5, .specular = 0,
		.shininess = 1, .reflection = 0, .transparency = 0, .ior = 1};
	int mi = srt_scene_add_material(s, &m, NULL);
	srt_scene_add_board(s, 40, 40, mi, NULL, NULL);
	struct srt_light l = {.position = {0, 10, 0}, .color = {1, 1, 1}, .intensity = 100,
			      .falloff = SRT_FALLOFF_INVERSE_SQUARE};
	srt_scene_add_light(s, &l, NULL);
	CHECK(srt_scene_commit(s, NULL));
	/* 21 x 21 pixels over 21 x 21 units: pixel (x, y) centre sees
	 * world (x - 10, 0, y - 10) (up = -z, so image rows run along +z) */
	struct srt_render_settings st = settings(21, 21);
	struct srt_camera_desc c = camera(SRT_CAMERA_PLAIN, (struct srt_vec3){0, 5, 0},
					  (struct srt_vec3){0, 0, 0},
					  (struct srt_vec3){0, 0, -1}, 21.0);
	struct srt_image *img = test_render(s, &c, &st, NULL, NULL);
	const int px[][2] = {{10, 10}, {13, 10}, {10, 2}, {0, 20}};
	for (size_t k = 0; k < sizeof px / sizeof px[0]; k++) {
		double x = px[k][0] - 10.0, z = px[k][1] - 10.0;
		double d = sqrt(x * x + z * z + 100.0);
		double want = 0.5 * 100.0 / (d * d) * 10.0 / d;
		struct srt_color got = srt_image_pixel(img, px[k][0], px[k][1]);
		CHECK_NEAR(got.r, want, 1e-6);
		CHECK_NEAR(got.b, want, 1e-6);
	}
	CHECK_NEAR(srt_image_pixel(img, 10, 10).g, 0.5, 1e-6);
	srt_image_destroy(img);
	srt_scene_destroy(s);
}

static void fisheye_mask_is_inscribed_circle(void)
{
	/* 200 x 100: the circle has radius 50 px, area pi 50^2 = 7853.98 */
	struct srt_scene *s = sphere_scene();
	struct srt_render_settings st = settings(200, 100);
	struct srt_camera_desc c = camera(SRT_CAMERA_FISHEYE180, (struct srt_vec3){0, 0, 10},
					  (struct srt_vec3){0, 0, 0},
					  (struct srt_vec3){0, 1, 0}, 1.0);
	struct srt_image *img = test_render(s, &c, &st, NULL, NULL);
	int valid = 0;
	for (int y = 0; y < 100; y++)
		for (int x = 0; x < 200; x++)
			valid += srt_image_mask(img, x, y);
	CHECK_NEAR(valid, 7853.98, 40);
	CHECK(srt_image_mask(img, 100, 50) == 1);
	CHECK(srt_image_mask(img, 0, 0) == 0);
	CHECK(srt_image_mask(img, 40, 50) == 0); /* 60 px left of the centre */
	srt_image_destroy(img);
	srt_scene_destroy(s);
}

static void same_image_for_any_thread_count(void)
{
	struct srt_scene *s = srt_scene_create_default(NULL);
	CHECK(srt_scene_commit(s, NULL));
	struct srt_camera_desc c = srt_scene_camera(s);
	struct srt_render_settings st = srt_scene_settings(s);
	st.width = 96;
	st.height = 72;
	st.threads = 1;
	struct srt_image *a = test_render(s, &c, &st, NULL, NULL);
	st.threads = 3;
	struct srt_image *b = test_render(s, &c, &st, NULL, NULL);
	CHECK(!memcmp(a->rgb, b->rgb, sizeof(float) * 3 * 96 * 72));
	srt_image_destroy(a);
	srt_image_destroy(b);
	/* 65 tiles in a strip, 4 jittered tent samples a pixel: 64 threads
	 * all get tiles (the count is capped at the tiles), and 1, 2 and 64
	 * give the same bytes */
	st.width = 65 * 64;
	st.height = 8;
	st.samples = 4;
	st.filter = SRT_FILTER_TENT;
	size_t bytes = sizeof(float) * 3 * (size_t)st.width * (size_t)st.height;
	st.threads = 1;
	struct srt_render_stats s1, s64;
	a = test_render(s, &c, &st, &s1, NULL);
	const int more[] = {2, 64};
	for (int k = 0; k < 2; k++) {
		st.threads = more[k];
		b = test_render(s, &c, &st, &s64, NULL);
		CHECK(a && b && !memcmp(a->rgb, b->rgb, bytes) && !memcmp(a->mask, b->mask,
			(size_t)st.width * (size_t)st.height));
		CHECK(s64.secondary_rays == s1.secondary_rays && s64.shadow_rays == s1.shadow_rays);
		srt_image_destroy(b);
	}
	srt_image_destroy(a);
	srt_scene_destroy(s);
}

/* Tiles handed out: those of one residue of `step`, in reverse order. */
struct tile_picker {
	int next, step;
	int given[64], ngiven;
};

static int pick_tile(void *ctx)
{
	struct tile_picker *p = ctx;
	if (p->next < 0)
		return -1;
	int t = p->next;
	p->next -= p->step;
	p->given[p->ngiven++] = t;
	return t;
}

/* One image spread over three renders, each tracing every third tile (in
 * reverse order, on 2 threads), its tiles packed and unpacked into one
 * image: the same bytes in every plane as one render of all, with
 * adaptive subsampling and with 4 tent samples a pixel. The tiles by hand;
 * pack and unpack refuse what does not fit. */
static void tiles_spread_over_renders_are_one_render(void)
{
	CHECK(srt_render_tile_count(130, 70) == 6 && srt_render_tile_count(64, 64) == 1 &&
	      srt_render_tile_count(0, 5) == 0);
	struct srt_rect t5 = srt_render_tile(130, 70, 5), t6 = srt_render_tile(130, 70, 6);
	CHECK(t5.x0 == 128 && t5.y0 == 64 && t5.x1 == 130 && t5.y1 == 70);
	CHECK(t6.x0 == 0 && t6.x1 == 0 && t6.y1 == 0);
	struct srt_scene *s = srt_scene_create_default(NULL);
	CHECK(srt_scene_commit(s, NULL));
	struct srt_camera_desc c = srt_scene_camera(s);
	for (int mode = 0; mode < 2; mode++) {
		struct srt_render_settings st = srt_scene_settings(s);
		st.width = 200;
		st.height = 150; /* 4 x 3 tiles, the last row and column partial */
		st.threads = 2;
		st.aovs = SRT_AOV_ALL;
		if (mode == 0) {
			st.adaptive = 0.05;
		} else {
			st.samples = 4;
			st.filter = SRT_FILTER_TENT;
		}
		struct srt_image *all = test_render(s, &c, &st, NULL, NULL);
		struct srt_image *joined = srt_image_create(200, 150, NULL);
		int tiles = srt_render_tile_count(200, 150), traced = 0;
		CHECK(tiles == 12);
		for (int part = 0; part < 3; part++) {
			struct tile_picker pick = {.next = tiles - 1 - part, .step = 3};
			st.next_tile = pick_tile;
			st.tile_ctx = &pick;
			struct srt_render_stats stats;
			struct srt_image *one = test_render(s, &c, &st, &stats, NULL);
			if (!CHECK(one && joined))
				break;
			CHECK(pick.ngiven == 4);
			for (int k = 0; k < pick.ngiven; k++) {
				struct srt_rect r = srt_render_tile(200, 150, pick.given[k]);
				size_t n = srt_image_pack_size(one, r);
				char *buf = malloc(n);
				CHECK(n > 0 && srt_image_pack(one, r, buf, n, NULL) &&
				      srt_image_unpack(joined, buf, n, NULL));
				free(buf);
				traced++;
			}
			/* a tile not traced here is still "no ray" */
			struct srt_rect other = srt_render_tile(200, 150, (tiles - part) % tiles);
			CHECK(srt_image_mask(one, other.x0, other.y0) == 0 &&
			      isnan(srt_image_ground_truth(one, other.x0, other.y0).depth));
			srt_image_destroy(one);
		}
		CHECK(traced == 12);
		struct srt_rect whole = {0, 0, 200, 150};
		size_t n = srt_image_pack_size(all, whole);
		char *a = malloc(n), *b = malloc(n);
		CHECK(n == srt_image_pack_size(joined, whole));
		CHECK(srt_image_pack(all, whole, a, n, NULL) &&
		      srt_image_pack(joined, whole, b, n, NULL));
		if (!CHECK(!memcmp(a, b, n)))
			fprintf(stderr, "  mode %d: the joined image differs\n", mode);
		/* refusals */
		struct srt_error e;
		CHECK(!srt_image_pack(all, (struct srt_rect){0, 0, 201, 10}, a, n, &e) &&
		      strstr(e.message, "outside the 200 x 150 image"));
		CHECK(!srt_image_pack(all, whole, a, n - 1, &e) && e.code == SRT_ERR_INVALID);
		CHECK(!srt_image_unpack(joined, b, n - 1, &e) && strstr(e.message, "bytes"));
		struct srt_image *small = srt_image_create(100, 150, NULL);
		CHECK(!srt_image_unpack(small, b, n, &e) && strstr(e.message, "not of this 100 x 150"));
		b[0] ^= 1;
		CHECK(!srt_image_unpack(joined, b, n, &e) && strstr(e.message, "no packed"));
		/* colour alone into an image holding every ground truth */
		struct srt_image *bare = srt_image_create(200, 150, NULL);
		size_t nb = srt_image_pack_size(bare, whole);
		CHECK(nb < n && srt_image_pack(bare, whole, a, nb, NULL));
		CHECK(!srt_image_unpack(joined, a, nb, &e) && strstr(e.message, "holds ground truth"));
		srt_image_destroy(bare);
		srt_image_destroy(small);
		free(a);
		free(b);
		srt_image_destroy(all);
		srt_image_destroy(joined);
	}
	srt_scene_destroy(s);
}

/* ---- the work's bound and progress ---- */

static struct srt_scene *tree_scene(struct srt_material glass, struct srt_material mirror)
{
	struct srt_scene *s = srt_scene_create(NULL);
	int gi = srt_scene_add_material(s, &glass, NULL);
	int mi = srt_scene_add_material(s, &mirror, NULL);
	srt_scene_add_sphere(s, (struct srt_vec3){0, 0, 0}, 1, gi, NULL, NULL);
	srt_scene_add_sphere(s, (struct srt_vec3){0, 0, 0}, 3, mi, NULL, NULL);
	struct srt_light light = {.position = {0, 2, 0}, .color = {1, 1, 1}, .intensity = 1};
	srt_scene_add_light(s, &light, NULL);
	return s;
}

static void work_bound_by_hand(void)
{
	/* the bound of src/render/estimate.c, N = sum_d min(B^d, S^d / m)
	 * over d <= D, worked by hand */
	struct srt_material half = {.color = {1, 1, 1}, .ambient = 0.1, .diffuse = 0, .specular = 0,
		.shininess = 1, .reflection = 0.5, .transparency = 0.5, .ior = 1.3};
	struct srt_material mirror = {.color = {1, 1, 1}, .ambient = 0.1, .diffuse = 0, .specular = 0,
		.shininess = 1, .reflection = 0.9, .transparency = 0, .ior = 1};
	struct srt_scene *s = tree_scene(half, mirror);
	struct srt_render_settings st = settings(10, 6);
	st.max_depth = 64;
	struct srt_work_estimate e;
	/* B = 2, S = 1, K = 1 (TIR hands 0.5 + 0.5 to one ray): no depth
	 * bound from the weights; levels 0..8 hold 2^d, levels 9..64 at most
	 * 512: 511 + 56 x 512 = 29 183 rays a tree */
	CHECK(srt_render_estimate(s, &st, &e, NULL));
	CHECK(e.rays_per_primary == 29183 && e.depth == 64 && e.branching == 2);
	CHECK(e.primary_rays == 60);
	CHECK(e.ray_tests == 60.0 * 29183 * 2); /* one light */
	/* min_weight 0: 2^65 - 1 rays a tree (as double) */
	st.min_weight = 0;
	CHECK(srt_render_estimate(s, &st, &e, NULL));
	CHECK(e.rays_per_primary == 36893488147419103231.0);
	srt_scene_destroy(s);

	/* a half mirror alone: B = 1, K = S = 1/2, 0.5^9 = 1/512 is the last
	 * level traced: depth 9, 10 rays a tree */
	struct srt_material none = srt_material_default();
	struct srt_material m2 = {.color = {1, 1, 1}, .ambient = 0.1, .diffuse = 0, .specular = 0,
		.shininess = 1, .reflection = 0.5, .transparency = 0, .ior = 1};
	s = tree_scene(none, m2);
	st.min_weight = 1.0 / 512;
	CHECK(srt_render_estimate(s, &st, &e, NULL));
	CHECK(e.depth == 9 && e.rays_per_primary == 10 && e.branching == 1);
	/* 4 samples and the ground truth's centre ray: 60 x 4 + 60 */
	st.samples = 4;
	st.aovs = SRT_AOV_DEPTH;
	CHECK(srt_render_estimate(s, &st, &e, NULL));
	CHECK(e.primary_rays == 300);
	srt_scene_destroy(s);

	/* nothing reflects: the primary ray alone, whatever the depth */
	s = tree_scene(none, none);
	CHECK(srt_render_estimate(s, &st, &e, NULL));
	CHECK(e.depth == 0 && e.rays_per_primary == 1);
	st.min_weight = 2;
	CHECK(!srt_render_estimate(s, &st, &e, NULL));
	srt_scene_destroy(s);
}

static void work_bound_holds(void)
{
	/* the bound is an upper bound: the rays traced (counted by the
	 * render) never exceed it, for cut-offs from none to coarse */
	struct srt_material glass = {.color = {1, 1, 1}, .ambient = 0.1, .diffuse = 0.5, .specular = 0,
		.shininess = 1, .reflection = 0.3, .transparency = 0.6, .ior = 1.5};
	struct srt_material mirror = {.color = {1, 1, 1}, .ambient = 0.1, .diffuse = 0.5, .specular = 0,
		.shininess = 1, .reflection = 0.8, .transparency = 0, .ior = 1};
	struct srt_scene *s = tree_scene(glass, mirror);
	CHECK(srt_scene_commit(s, NULL));
	/* the scene's own pinhole, inside the mirror, looking at the glass */
	struct srt_camera_desc c = srt_scene_camera(s);
	c.position = (struct srt_vec3){0.2, 0.3, 2.5};
	c.look_at = (struct srt_vec3){0, 0, 0};
	const double weights[] = {0, 1.0 / 4096, 1.0 / 512, 0.05};
	for (int k = 0; k < 4; k++) {
		struct srt_render_settings st = settings(16, 12);
		st.max_depth = k == 0 ? 12 : 40;
		st.min_weight = weights[k];
		struct srt_work_estimate e;
		struct srt_render_stats rs;
		CHECK(srt_render_estimate(s, &st, &e, NULL));
		struct srt_image *img = test_render(s, &c, &st, &rs, NULL);
		CHECK(img != NULL);
		double traced = (double)(rs.primary_rays + rs.secondary_rays + rs.shadow_rays);
		CHECK(traced > rs.primary_rays); /* the tree did grow */
		CHECK(traced <= e.ray_tests);
		CHECK((double)(rs.primary_rays + rs.secondary_rays) <=
		      e.primary_rays * e.rays_per_primary);
		srt_image_destroy(img);
	}
	srt_scene_destroy(s);
}

struct progress_log {
	int calls, last_done, tiles, stop_at;
	bool rising;
	uint64_t rays;
	double seconds;
};

static bool log_progress(void *ctx, const struct srt_progress *p)
{
	struct progress_log *l = ctx;
	l->rising = l->rising && p->tiles_done == l->last_done + 1 && p->seconds >= l->seconds &&
		    p->rays >= l->rays;
	l->calls++;
	l->last_done = p->tiles_done;
	l->tiles = p->tiles;
	l->rays = p->rays;
	l->seconds = p->seconds;
	return p->tiles_done != l->stop_at;
}

static void progress_is_reported_per_tile(void)
{
	struct srt_scene *s = srt_scene_create_default(NULL);
	CHECK(srt_scene_commit(s, NULL));
	struct srt_camera_desc c = srt_scene_camera(s);
	struct srt_render_settings st = srt_scene_settings(s);
	/* 200 x 130: 4 x 3 tiles of 64 */
	st.width = 200;
	st.height = 130;
	st.threads = 3;
	struct progress_log log = {.rising = true, .stop_at = -1};
	st.progress = log_progress;
	st.progress_ctx = &log;
	struct srt_render_stats rs;
	struct srt_image *a = test_render(s, &c, &st, &rs, NULL);
	CHECK(a != NULL);
	CHECK(log.calls == 12 && log.tiles == 12 && log.last_done == 12 && log.rising);
	/* every ray is in the reports by the last */
	CHECK(log.rays == rs.primary_rays + rs.secondary_rays + rs.shadow_rays);
	/* the image does not depend on the reports */
	st.progress = NULL;
	struct srt_image *b = test_render(s, &c, &st, NULL, NULL);
	CHECK(a && b && !memcmp(a->rgb, b->rgb, sizeof(float) * 3 * 200 * 130));
	srt_image_destroy(a);
	srt_image_destroy(b);
	/* false from the callback stops the render: no image, said; no call
	 * after it */
	log = (struct progress_log){.rising = true, .stop_at = 2};
	st.progress = log_progress;
	struct srt_error err = {0};
	CHECK(test_render(s, &c, &st, NULL, &err) == NULL);
	CHECK(err.code == SRT_ERR_STATE && strstr(err.message, "cancelled"));
	CHECK(log.calls == 2);
	srt_scene_destroy(s);
}

/* What a progress callback reads of the tiles reported so far: each
 * tile's picture as it is reported, and the first tile read again at each
 * later call (it must not change once reported). */
struct tile_log {
	int w, h, calls, overlap, changed;
	uint8_t *seen;    /* w x h: how many reports covered each pixel */
	uint8_t *picture; /* w x h x 3: each tile's picture at its report */
	int first_x, first_y, first_w, first_h;
	uint8_t first[64 * 64 * 3];
};

static bool log_tiles(void *ctx, const struct srt_progress *p)
{
	struct tile_log *l = ctx;
	uint8_t tile[64 * 64 * 3], again[64 * 64 * 3];
	if (!CHECK(p->image && p->tile_width >= 1 && p->tile_width <= 64 && p->tile_height >= 1 &&
		   p->tile_height <= 64 && p->tile_x % 64 == 0 && p->tile_y % 64 == 0 &&
		   p->tile_x + p->tile_width <= l->w && p->tile_y + p->tile_height <= l->h))
		return false;
	CHECK(srt_image_picture_rect(p->image, SRT_OUTPUT_COLOR, p->tile_x, p->tile_y,
				     p->tile_width, p->tile_height, tile, sizeof tile, NULL));
	for (int y = 0; y < p->tile_height; y++)
		for (int x = 0; x < p->tile_width; x++) {
			size_t k = (size_t)(p->tile_y + y) * l->w + p->tile_x + x;
			l->overlap += l->seen[k]++ != 0;
			memcpy(l->picture + 3 * k, tile + 3 * ((size_t)y * p->tile_width + x), 3);
		}
	if (l->calls++ == 0) {
		l->first_x = p->tile_x;
		l->first_y = p->tile_y;
		l->first_w = p->tile_width;
		l->first_h = p->tile_height;
		memcpy(l->first, tile, sizeof tile);
	} else {
		CHECK(srt_image_picture_rect(p->image, SRT_OUTPUT_COLOR, l->first_x, l->first_y,
					     l->first_w, l->first_h, again, sizeof again, NULL));
		l->changed += memcmp(again, l->first, (size_t)l->first_w * l->first_h * 3) != 0;
	}
	return true;
}

static void finished_tiles_are_reported_with_their_pixels(void)
{
	/* 200 x 130: 4 x 3 tiles, the last column 8 wide and the last row 2
	 * high; three workers, with and without adaptive subsampling. Each
	 * pixel is in one report, its picture then is its final picture, and
	 * a tile once reported never changes (under TSan: and is read without
	 * a race). */
	struct srt_scene *s = srt_scene_create_default(NULL);
	CHECK(srt_scene_commit(s, NULL));
	struct srt_camera_desc c = srt_scene_camera(s);
	for (int adaptive = 0; adaptive < 2; adaptive++) {
		struct srt_render_settings st = srt_scene_settings(s);
		st.width = 200;
		st.height = 130;
		st.threads = 3;
		st.adaptive = adaptive ? 0.03 : 0;
		struct tile_log log = {.w = 200, .h = 130, .seen = calloc(200 * 130, 1),
				       .picture = calloc(200 * 130, 3)};
		st.progress = log_tiles;
		st.progress_ctx = &log;
		struct srt_image *img = test_render(s, &c, &st, NULL, NULL);
		uint8_t *final = malloc(200 * 130 * 3);
		CHECK(img && srt_image_picture(img, SRT_OUTPUT_COLOR, final, 200 * 130 * 3, NULL));
		int uncovered = 0;
		for (int k = 0; k < 200 * 130; k++)
			uncovered += log.seen[k] == 0;
		CHECK(log.calls == 12 && log.overlap == 0 && uncovered == 0 && log.changed == 0);
		CHECK(img && !memcmp(log.picture, final, 200 * 130 * 3));
		srt_image_destroy(img);
		free(final);
		free(log.seen);
		free(log.picture);
	}
	srt_scene_destroy(s);
}

static void far_object_changes_nothing_it_does_not_touch(void)
{
	/* A speck far below the board is never seen; the offsets of the
	 * secondary rays depend on the hit, not on the scene's extent, so the
	 * image stays the same bit for bit. */
	struct srt_scene *s = srt_scene_create_default(NULL);
	CHECK(srt_scene_commit(s, NULL));
	struct srt_camera_desc c = srt_scene_camera(s);
	struct srt_render_settings st = srt_scene_settings(s);
	st.width = 80;
	st.height = 60;
	struct srt_image *a = test_render(s, &c, &st, NULL, NULL);
	CHECK(srt_scene_add_sphere(s, (struct srt_vec3){0, -1e8, 0}, 1e-6, -1, NULL, NULL) > 0);
	CHECK(srt_scene_commit(s, NULL));
	struct srt_image *b = test_render(s, &c, &st, NULL, NULL);
	CHECK(a && b && !memcmp(a->rgb, b->rgb, sizeof(float) * 3 * 80 * 60));
	srt_image_destroy(a);
	srt_image_destroy(b);
	srt_scene_destroy(s);
}

/* ---- the reference image ---- */

#define REF_W 320
#define REF_H 240
#define REF_PATH "tests/ref/default-320x240.png"
#define PIXEL_TOL 3        /* 8-bit levels, per channel */
#define SHARE_TOL 0.002    /* of pixels allowed beyond PIXEL_TOL */

static uint8_t *read_png_rgb(const char *path, int *w, int *h)
{
	png_image pi;
	memset(&pi, 0, sizeof pi);
	pi.version = PNG_IMAGE_VERSION;
	if (!png_image_begin_read_from_file(&pi, path))
		return NULL;
	pi.format = PNG_FORMAT_RGB;
	uint8_t *buf = malloc(PNG_IMAGE_SIZE(pi));
	if (!buf || !png_image_finish_read(&pi, NULL, buf, 0, NULL)) {
		free(buf);
		png_image_free(&pi);
		return NULL;
	}
	*w = (int)pi.width;
	*h = (int)pi.height;
	return buf;
}

static void default_scene_matches_reference(void)
{
	struct srt_scene *s = srt_scene_create_default(NULL);
	CHECK(srt_scene_commit(s, NULL));
	struct srt_camera_desc c = srt_scene_camera(s);
	struct srt_render_settings st = srt_scene_settings(s);
	st.width = REF_W;
	st.height = REF_H;
	struct srt_image *img = test_render(s, &c, &st, NULL, NULL);
	srt_scene_destroy(s);
	if (!CHECK(img != NULL))
		return;
	if (getenv("SEWERRT_UPDATE_REFERENCE")) {
		CHECK(srt_image_write(img, REF_PATH, NULL));
		fprintf(stderr, "  wrote %s\n", REF_PATH);
	}
	int w = 0, h = 0;
	uint8_t *ref = read_png_rgb(REF_PATH, &w, &h);
	if (!CHECK(ref != NULL && w == REF_W && h == REF_H)) {
		free(ref);
		srt_image_destroy(img);
		return;
	}
	/* diff image: the absolute difference, amplified 16x */
	struct srt_image *diff = srt_image_create(REF_W, REF_H, NULL);
	int beyond = 0, worst = 0;
	for (int y = 0; y < REF_H; y++)
		for (int x = 0; x < REF_W; x++) {
			const float *p = img->rgb + 3 * ((size_t)y * REF_W + x);
			const uint8_t *q = ref + 3 * ((size_t)y * REF_W + x);
			int m = 0;
			double dc[3];
			for (int k = 0; k < 3; k++) {
				int d = abs((int)image_srgb8(p[k]) - (int)q[k]);
				m = d > m ? d : m;
				dc[k] = fmin(1.0, d * 16.0 / 255.0);
			}
			worst = m > worst ? m : worst;
			beyond += m > PIXEL_TOL;
			srt_image_set_pixel(diff, x, y, (struct srt_color){dc[0], dc[1], dc[2]});
		}
	double share = (double)beyond / (REF_W * REF_H);
	if (!CHECK(share <= SHARE_TOL)) {
		char path[512];
		snprintf(path, sizeof path, "%s/default-diff.png", test_build_dir());
		srt_image_write(diff, path, NULL);
		snprintf(path, sizeof path, "%s/default-got.png", test_build_dir());
		srt_image_write(img, path, NULL);
		fprintf(stderr, "  %d pixels (%.3f%%) differ by more than %d levels "
			"(worst %d); see %s/default-diff.png and default-got.png; "
			"SEWERRT_UPDATE_REFERENCE=1 regenerates\n",
			beyond, 100 * share, PIXEL_TOL, worst, test_build_dir());
	}
	free(ref);
	srt_image_destroy(diff);
	srt_image_destroy(img);
}

/* ---- writing ---- */

static bool file_holds(const char *path, const char *text)
{
	char buf[64] = "";
	FILE *f = fopen(path, "rb");
	if (!f)
		return false;
	size_t n = fread(buf, 1, sizeof buf - 1, f);
	fclose(f);
	buf[n] = '\0';
	return !strcmp(buf, text);
}

static int files_in(const char *dir)
{
	char cmd[600];
	snprintf(cmd, sizeof cmd, "ls -A '%s' | wc -l", dir);
	FILE *p = popen(cmd, "r");
	int n = -1;
	if (p) {
		if (fscanf(p, "%d", &n) != 1)
			n = -1;
		pclose(p);
	}
	return n;
}

static void outputs_are_all_or_nothing(void)
{
	/* The image writes, the mask cannot (its folder does not exist): the
	 * existing image must survive untouched, and no temporary is left. */
	char dir[512], img_path[600], mask_path[600];
	snprintf(dir, sizeof dir, "%s/out-test", test_build_dir());
	mkdir(dir, 0755);
	snprintf(img_path, sizeof img_path, "%s/keep.png", dir);
	snprintf(mask_path, sizeof mask_path, "%s/no-such-folder/mask.png", dir);
	FILE *f = fopen(img_path, "wb");
	if (!CHECK(f != NULL))
		return;
	fputs("old", f);
	fclose(f);
	struct srt_image *img = srt_image_create(4, 4, NULL);
	struct srt_output outs[2] = {{.kind = SRT_OUTPUT_COLOR, .path = img_path}, {.kind = SRT_OUTPUT_MASK, .path = mask_path}};
	struct srt_error err = {0};
	CHECK(!srt_image_write_outputs(img, outs, 2, &err));
	CHECK(err.code == SRT_ERR_IO && strstr(err.message, "mask.png") != NULL);
	CHECK(file_holds(img_path, "old"));
	CHECK(files_in(dir) == 1);
	/* a folder where the second output goes: refused before the first
	 * replaces its file (the rename would fail only after it) */
	char folder[600];
	snprintf(folder, sizeof folder, "%s/taken.png", dir);
	mkdir(folder, 0755);
	struct srt_output blocked[2] = {{.kind = SRT_OUTPUT_COLOR, .path = img_path}, {.kind = SRT_OUTPUT_MASK, .path = folder}};
	CHECK(!srt_image_write_outputs(img, blocked, 2, &err));
	CHECK(strstr(err.message, "is a folder") != NULL);
	CHECK(file_holds(img_path, "old"));
	rmdir(folder);
	/* two outputs naming one file are refused before anything is written */
	outs[1].path = img_path;
	CHECK(!srt_image_write_outputs(img, outs, 2, &err));
	CHECK(strstr(err.message, "named for two outputs") != NULL);
	CHECK(!srt_image_check_outputs(outs, 2, 4, 4, &err));
	/* "a.png" and "./a.png" in one folder are one file, existing or not */
	char a[600], b[600];
	snprintf(a, sizeof a, "%s/a.png", dir);
	snprintf(b, sizeof b, "%s/./a.png", dir);
	struct srt_output twins[2] = {{.kind = SRT_OUTPUT_COLOR, .path = a}, {.kind = SRT_OUTPUT_MASK, .path = b}};
	CHECK(!srt_image_check_outputs(twins, 2, 4, 4, &err));
	CHECK(strstr(err.message, "named for two outputs") != NULL);
	/* both written: a PNG and a mask PNG */
	snprintf(mask_path, sizeof mask_path, "%s/mask.png", dir);
	outs[1].path = mask_path;
	CHECK(srt_image_write_outputs(img, outs, 2, &err));
	int w = 0, h = 0;
	uint8_t *back = read_png_rgb(mask_path, &w, &h);
	CHECK(back != NULL && w == 4 && h == 4 && back[0] == 0); /* mask 0: no ray */
	free(back);
	CHECK(files_in(dir) == 2);
	unlink(img_path);
	unlink(mask_path);
	rmdir(dir);
	srt_image_destroy(img);
}

/* The bytes of path, n of them; NULL when it cannot be read. */
static uint8_t *file_bytes(const char *path, size_t *n)
{
	FILE *f = fopen(path, "rb");
	uint8_t *buf = NULL;
	if (f && fseek(f, 0, SEEK_END) == 0) {
		long len = ftell(f);
		buf = len > 0 ? malloc((size_t)len) : NULL;
		rewind(f);
		*n = buf ? fread(buf, 1, (size_t)len, f) : 0;
		if (buf && *n != (size_t)len) {
			free(buf);
			buf = NULL;
		}
	}
	if (f)
		fclose(f);
	return buf;
}

static uint32_t be32(const uint8_t *p)
{
	return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

/* The colour's and the mask's PNG of an image large enough for several
 * parts (image/png_writer.c: parts of 1 MiB of filtered rows, each its
 * own deflate stream, joined into one zlib stream): the same bytes on 1,
 * 3 and 8 threads; libpng reads back every pixel as the sRGB encoding of
 * the floats; and the stream's Adler-32 is checked by that reader (a
 * file whose trailer alone is wrong, its chunk's CRC made right, is
 * refused), so the check that the parts join is a real one. */
static void png_parts_join_on_any_threads(void)
{
	enum { W = 700, H = 1500 }; /* rows of 2101 bytes: 499 a part, 4 parts */
	struct srt_image *img = srt_image_create(W, H, NULL);
	if (!CHECK(img != NULL))
		return;
	uint64_t z = 12345;
	for (int y = 0; y < H; y++)
		for (int x = 0; x < W; x++) {
			z = z * 6364136223846793005u + 1442695040888963407u;
			float *p = img->rgb + 3 * ((size_t)y * W + x);
			/* smooth bands (runs) and noise (literals) */
			bool noisy = (x / 50 + y / 70) % 3 == 0;
			for (int k = 0; k < 3; k++)
				p[k] = noisy ? (float)((z >> (16 + 8 * k)) & 0xffff) / 65535.0f
					     : (float)(x + k * y) / (W + 2 * H);
			img->mask[(size_t)y * W + x] = (uint8_t)((z >> 60) != 0);
		}
	char path[3][600], mask[600];
	const int threads[3] = {1, 3, 8};
	uint8_t *bytes[3] = {NULL, NULL, NULL};
	size_t n[3] = {0, 0, 0};
	for (int t = 0; t < 3; t++) {
		snprintf(path[t], sizeof path[t], "%s/parts-%d.png", test_build_dir(), threads[t]);
		img->threads = threads[t];
		CHECK(srt_image_write(img, path[t], NULL));
		bytes[t] = file_bytes(path[t], &n[t]);
		CHECK(bytes[t] != NULL);
	}
	CHECK(bytes[1] && bytes[0] && n[1] == n[0] && !memcmp(bytes[1], bytes[0], n[0]));
	CHECK(bytes[2] && bytes[0] && n[2] == n[0] && !memcmp(bytes[2], bytes[0], n[0]));
	/* the chunks: IHDR, sRGB, four IDAT, IEND */
	int idat = 0;
	size_t last_idat = 0;
	for (size_t at = 8; bytes[0] && at + 12 <= n[0];) {
		uint32_t len = be32(bytes[0] + at);
		if (!memcmp(bytes[0] + at + 4, "IDAT", 4)) {
			idat++;
			last_idat = at;
		}
		at += 12 + (size_t)len;
	}
	CHECK(idat == 4);
	int w = 0, h = 0;
	uint8_t *back = read_png_rgb(path[0], &w, &h);
	if (CHECK(back != NULL && w == W && h == H)) {
		size_t wrong = 0;
		for (size_t k = 0; k < (size_t)3 * W * H; k++)
			wrong += back[k] != image_srgb8(img->rgb[k]);
		CHECK(wrong == 0);
	}
	free(back);
	/* the mask's rows are 701 bytes: 2 parts */
	snprintf(mask, sizeof mask, "%s/parts-mask.png", test_build_dir());
	struct srt_output out = {.kind = SRT_OUTPUT_MASK, .path = mask};
	CHECK(srt_image_write_outputs(img, &out, 1, NULL));
	back = read_png_rgb(mask, &w, &h);
	if (CHECK(back != NULL && w == W && h == H)) {
		size_t wrong = 0;
		for (size_t k = 0; k < (size_t)W * H; k++)
			wrong += back[3 * k] != (img->mask[k] ? 255 : 0);
		CHECK(wrong == 0);
	}
	free(back);
	/* the last IDAT's final byte is the Adler-32's last: change it, and
	 * the chunk's CRC to match, and the reader must refuse the file */
	if (CHECK(last_idat > 0)) {
		uint32_t len = be32(bytes[0] + last_idat);
		uint8_t *data = bytes[0] + last_idat + 8;
		data[len - 1] ^= 0x5a;
		uLong crc = crc32(crc32(0L, Z_NULL, 0), bytes[0] + last_idat + 4, len + 4);
		for (int b = 0; b < 4; b++)
			data[len + b] = (uint8_t)(crc >> (24 - 8 * b));
		FILE *f = fopen(path[1], "wb");
		CHECK(f && fwrite(bytes[0], 1, n[0], f) == n[0]);
		if (f)
			fclose(f);
		back = read_png_rgb(path[1], &w, &h);
		CHECK(back == NULL);
		free(back);
	}
	for (int t = 0; t < 3; t++) {
		free(bytes[t]);
		unlink(path[t]);
	}
	unlink(mask);
	srt_image_destroy(img);
}

static void sizes_beyond_memory_or_png_are_refused(void)
{
	/* 65536^2 pixels at 13 bytes each are 52 GiB: more than any machine
	 * we run on, refused before allocating */
	struct srt_error err = {0};
	double have = (double)sysconf(_SC_PHYS_PAGES) * (double)sysconf(_SC_PAGESIZE);
	if (have < 52.0 * (1 << 30)) {
		CHECK(srt_image_create(65536, 65536, &err) == NULL);
		CHECK(err.code == SRT_ERR_NOMEM &&
		      strstr(err.message, "needs 52.0 GiB") != NULL);
	} else {
		printf("  skip: this machine has %.0f GiB\n", have / (1 << 30));
	}
	/* PNG's one-piece writer takes at most 4 GiB of pixels: 40000^2 RGB
	 * (4.8e9 bytes) is refused, its mask (1.6e9) is not */
	char path[512];
	snprintf(path, sizeof path, "%s/x.png", test_build_dir());
	struct srt_output color = {.kind = SRT_OUTPUT_COLOR, .path = path};
	CHECK(!srt_image_check_outputs(&color, 1, 40000, 40000, &err));
	CHECK(strstr(err.message, "too large for a PNG") != NULL);
	CHECK(srt_image_check_outputs(&color, 1, 4, 4, &err));
}

static void srgb_levels_match_the_transfer_function(void)
{
	/* The table lookup against IEC 61966-2-1 written out: 12.92 c below
	 * 0.0031308, else 1.055 c^(1/2.4) - 0.055, rounded to 8 bits; over
	 * seeded values, dense near black, and the exact ends. */
	struct test_rng r = {2026};
	int bad = 0;
	for (int k = 0; k < 400000; k++) {
		double c = test_rand(&r);
		if (k % 2)
			c = c * c * c;
		double e = c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
		bad += image_srgb8(c) != (int)(e * 255.0 + 0.5);
	}
	CHECK(bad == 0);
	CHECK(image_srgb8(0.0) == 0 && image_srgb8(-1.0) == 0 && image_srgb8(NAN) == 0);
	CHECK(image_srgb8(1.0) == 255 && image_srgb8(7.0) == 255);
	CHECK(image_srgb8(0.5) == 188); /* 1.055 * 0.5^(1/2.4) - 0.055 = 0.7354 */
	CHECK(image_srgb8(0.0031308) == 10); /* 12.92 * 0.0031308 * 255 = 10.3 */
}

/* The frame's encoder reads floats by their bits (image_srgb8_encode):
 * it must give image_srgb8's level for every float. Checked on the 64
 * floats either side of each of the 255 level thresholds (where a wrong
 * rounding of a threshold to float would show), on seeded values, and on
 * the ends: zeros, negatives, NaN, infinities, subnormals, 2^-14 and 1. */
static void srgb_frame_encoder_matches_the_levels(void)
{
	enum { NEAR = 64, RANDOM = 100000 };
	static float in[255 * 2 * NEAR + RANDOM + 16];
	size_t n = 0;
	for (int k = 1; k < 256; k++) {
		/* the threshold: the first double of level k, by bisection */
		double lo = 0.0, hi = 1.0;
		for (int it = 0; it < 64; it++) {
			double mid = 0.5 * (lo + hi);
			if (image_srgb8(mid) >= k)
				hi = mid;
			else
				lo = mid;
		}
		float f = (float)hi;
		for (int j = 0; j < NEAR; j++)
			f = nextafterf(f, 0.0f);
		for (int j = 0; j < 2 * NEAR; j++, f = nextafterf(f, 2.0f))
			in[n++] = f;
	}
	struct test_rng r = {2027};
	for (int k = 0; k < RANDOM; k++) {
		double u = test_rand(&r);
		in[n++] = (float)(k % 2 ? u * u * u * 1.5 : u);
	}
	const float ends[] = {0.0f, -0.0f, -1.0f, NAN, -NAN, INFINITY, -INFINITY, 1e-40f,
			      0x1p-14f, nextafterf(0x1p-14f, 0.0f), 1.0f,
			      nextafterf(1.0f, 0.0f), 7.0f, FLT_MAX, 0.0031308f, 0.5f};
	for (size_t k = 0; k < sizeof ends / sizeof *ends; k++)
		in[n++] = ends[k];
	static uint8_t out[sizeof in / sizeof *in];
	image_srgb8_encode(in, out, n);
	int bad = 0;
	for (size_t k = 0; k < n; k++)
		bad += out[k] != image_srgb8(in[k]);
	CHECK(bad == 0);
	CHECK(out[n - 16] == 0 && out[n - 13] == 0 && out[n - 11] == 255 && out[n - 6] == 255);
	CHECK(out[n - 1] == 188 && out[n - 2] == 10);
}

/* srt_render takes the camera handle, made for the settings' size; the
 * camera writes its own file, in one all-or-nothing set with the image's. */
static void the_camera_renders_and_writes_itself(void)
{
	struct srt_error err = {.code = SRT_OK};
	struct srt_scene *s = srt_scene_create_default(&err);
	if (!CHECK(s != NULL) || !CHECK(srt_scene_commit(s, &err)))
		return;
	struct srt_render_settings st = srt_scene_settings(s);
	struct srt_camera_desc d = srt_scene_camera(s);
	st.width = 32;
	st.height = 24;
	struct srt_camera *wrong = srt_camera_create(&d, 40, 24, &err);
	CHECK(srt_render(s, wrong, &st, NULL, &err) == NULL);
	CHECK(err.code == SRT_ERR_INVALID && strstr(err.message, "40 x 24"));
	srt_camera_destroy(wrong);
	CHECK(srt_render(s, NULL, &st, NULL, &err) == NULL && err.code == SRT_ERR_INVALID);

	struct srt_camera *cam = srt_camera_create(&d, 32, 24, &err);
	struct srt_image *img = srt_render(s, cam, &st, NULL, &err);
	if (!CHECK(img != NULL))
		goto done;
	char dir[] = "/tmp/sewerrt-outset-XXXXXX", png[64], json[64];
	if (!CHECK(mkdtemp(dir) != NULL))
		goto done;
	snprintf(png, sizeof png, "%s/a.png", dir);
	snprintf(json, sizeof json, "%s/a.json", dir);
	const struct srt_output out[] = {{.kind = SRT_OUTPUT_COLOR, .path = png}, {.kind = SRT_OUTPUT_CAMERA, .path = json}};
	/* the image alone cannot write a camera file: nothing is written */
	CHECK(!srt_image_write_outputs(img, out, 2, &err) && err.code == SRT_ERR_STATE);
	CHECK(access(png, F_OK) != 0 && access(json, F_OK) != 0);
	CHECK(srt_write_outputs(img, cam, out, 2, &err));
	FILE *f = fopen(json, "r");
	char text[8192] = "";
	if (CHECK(f != NULL)) {
		text[fread(text, 1, sizeof text - 1, f)] = '\0';
		fclose(f);
	}
	CHECK(strstr(text, "\"model\":\t\"pinhole\"") && strstr(text, "\"image_width\":\t32"));
	CHECK(access(png, F_OK) == 0);
	unlink(png);
	unlink(json);
	rmdir(dir);
done:
	srt_image_destroy(img);
	srt_camera_destroy(cam);
	srt_scene_destroy(s);
}

const struct test_case tests_render[] = {
	{"tiles_spread_over_renders_are_one_render", tiles_spread_over_renders_are_one_render},
	{"the_camera_renders_and_writes_itself", the_camera_renders_and_writes_itself},
	{"srgb_levels_match_the_transfer_function", srgb_levels_match_the_transfer_function},
	{"srgb_frame_encoder_matches_the_levels", srgb_frame_encoder_matches_the_levels},
	{"outputs_are_all_or_nothing", outputs_are_all_or_nothing},
	{"png_parts_join_on_any_threads", png_parts_join_on_any_threads},
	{"sizes_beyond_memory_or_png_are_refused", sizes_beyond_memory_or_png_are_refused},
	{"plain_sphere_projected_area", plain_sphere_projected_area},
	{"lit_board_exact_values", lit_board_exact_values},
	{"fisheye_mask_is_inscribed_circle", fisheye_mask_is_inscribed_circle},
	{"same_image_for_any_thread_count", same_image_for_any_thread_count},
	{"work_bound_by_hand", work_bound_by_hand},
	{"work_bound_holds", work_bound_holds},
	{"progress_is_reported_per_tile", progress_is_reported_per_tile},
	{"finished_tiles_are_reported_with_their_pixels",
	 finished_tiles_are_reported_with_their_pixels},
	{"far_object_changes_nothing_it_does_not_touch",
	 far_object_changes_nothing_it_does_not_touch},
	{"default_scene_matches_reference", default_scene_matches_reference},
	{NULL, NULL},
};
