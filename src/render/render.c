/* The render loop: 64 x 64 tiles handed out from an atomic counter to one
 * worker a core. Each pixel depends only on its own samples (seeded from
 * the pixel) and adaptive blocks lie on a grid fixed to the image, so the
 * image is the same bit for bit for any thread count. */
#include <pthread.h>
#include <sched.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "core/clock.h"
#include "camera/camera.h"
#include "core/error.h"
#include "image/image_impl.h"
#include "render/adaptive.h"
#include "render/ground_truth.h"
#include "render/query.h"
#include "render/sampler.h"
#include "render/tracer.h"

#define TILE ADAPTIVE_TILE

struct job {
	const struct srt_scene *scene;
	const struct srt_render_settings *settings;
	const struct camera *cam;
	struct srt_image *img;
	int tiles_x, tiles;
	atomic_int next_tile;
	/* progress reports (settings->progress): one at a time, under lock */
	pthread_mutex_t lock;
	int tiles_done;
	uint64_t rays;
	double t0;
	atomic_bool cancelled;
	bool cones; /* rays carry cones (tracer_needs_cones) */
	bool packets; /* primary rays in blocks (render_block; packets_pay) */
	/* the image's colour and mask planes first touched in 2 MB chunks
	 * (touch_planes): handed out, and counted when done */
	atomic_size_t touch_next, touch_done;
	size_t touch_chunks;
};

/* The image's planes are fresh zero pages (image/image.c), which the
 * kernel clears where they are first written. Written by the tiles, both
 * workers fault the same 2 MB huge page at once (a page holds 89 rows of a
 * 1080p image, a band of tiles) and one waits while the other's page is
 * cleared: that cost 15 ms on one thread and 17 ms on two
 * (docs/benchmarks.md). So, before any tile, the workers first touch the
 * planes chunk by chunk, each chunk a different page, and wait until every
 * chunk is done; a worker that never started leaves its chunks to the
 * others. The store is a zero into zero memory: the image is unchanged.
 * Only for a whole render in the default tile order: a render of some
 * tiles (next_tile: MPI ranks, previews) touches only what it draws. */
#define TOUCH_CHUNK ((size_t)2 << 20)
#define TOUCH_PAGE 4096

static void touch_planes(struct job *job)
{
	size_t rgb = (size_t)job->img->width * job->img->height * 3 * sizeof *job->img->rgb;
	size_t rgb_chunks = (rgb + TOUCH_CHUNK - 1) / TOUCH_CHUNK;
	for (;;) {
		size_t c = atomic_fetch_add(&job->touch_next, 1);
		if (c >= job->touch_chunks)
			break;
		volatile unsigned char *base = (unsigned char *)job->img->rgb;
		size_t size = rgb;
		if (c >= rgb_chunks) {
			base = job->img->mask;
			size = (size_t)job->img->width * job->img->height;
			c -= rgb_chunks;
		}
		size_t end = (c + 1) * TOUCH_CHUNK < size ? (c + 1) * TOUCH_CHUNK : size;
		for (size_t off = c * TOUCH_CHUNK; off < end; off += TOUCH_PAGE)
			base[off] = 0;
		atomic_fetch_add(&job->touch_done, 1);
	}
	while (atomic_load(&job->touch_done) < job->touch_chunks)
		sched_yield();
}

/* Each worker on cache lines of its own: its counters change on every
 * ray, and sharing a line with another worker's made two threads barely
 * faster than one. */
struct worker {
	_Alignas(64) struct job *job;
	pthread_t thread;
	struct tracer tracer;
	struct pixel_samples *samples;
	struct adaptive_tile *adaptive;
	uint64_t primary, traced, with_ray;
	uint64_t reported; /* of its rays, those already in a progress report */
	bool failed; /* out of memory for its scratch space */
};

static struct rgb background(const struct job *job)
{
	struct srt_color b = job->settings->background;
	return rgb(b.r, b.g, b.b);
}

/* Whether the primary rays go as packets (render_block): one sample a
 * pixel without adaptive subsampling (the default), through the BVH, and
 * SEWERRT_NO_PACKETS unset or 0 (the switch the image tests compare
 * against: the images are the same bit for bit either way). */
static bool packets_pay(const struct srt_scene *scene, const struct srt_render_settings *st)
{
	if (st->samples > 1 || st->adaptive > 0.0 || query_mode_of(st) != QUERY_BVH ||
	    !scene->bvh)
		return false;
	const char *off = getenv("SEWERRT_NO_PACKETS");
	return !(off && *off && strcmp(off, "0"));
}

/* A tent sample may fall up to a pixel beyond the image's edge, where
 * panoramas and distorted lenses have no ray: it is mirrored back in,
 * which keeps the filter's weights and the edge pixels' brightness. */
static double reflect(double p, int size)
{
	if (p < 0.0)
		return -p;
	if (p > size)
		return 2.0 * size - p;
	return p;
}

/* The pixel's cone (render/cone.h), from its centre's ray, which every
 * sample of the pixel keeps; NULL when the centre has no ray (a pixel
 * cut by a fisheye's image circle: its samples look up points). */
static const struct ray_cone *pixel_cone(const struct camera *cam, int x, int y,
					 struct ray_cone *cone)
{
	struct ray centre;
	if (!camera_generate(cam, x + 0.5, y + 0.5, 0.5, 0.5, &centre))
		return NULL;
	cone_primary(cam, x + 0.5, y + 0.5, 0.5, 0.5, &centre, cone);
	return cone;
}

/* A pixel's colour and whether its centre has a ray, into the image. */
static void store_pixel(struct worker *w, int x, int y, struct rgb c, bool valid)
{
	const struct job *job = w->job;
	size_t k = (size_t)y * job->cam->width + x;
	float *px = job->img->rgb + 3 * k;
	px[0] = (float)c.r;
	px[1] = (float)c.g;
	px[2] = (float)c.b;
	job->img->mask[k] = valid;
	w->traced += valid;
	w->with_ray += valid;
}

/* One pixel from settings.samples samples, averaged (the tent's weights
 * are in where the samples fall). A sample that the camera gives no ray
 * sees the background; the mask tells whether the centre has a ray. */
static void render_pixel(struct worker *w, int x, int y)
{
	const struct job *job = w->job;
	const struct camera *cam = job->cam;
	const struct srt_render_settings *st = job->settings;
	struct pixel_rng rng = pixel_rng_make(st->seed, x, y);
	struct pixel_samples *ps = w->samples;
	sampler_pixel(st->samples, st->filter, &rng, ps);
	struct ray_cone cone;
	const struct ray_cone *cp = job->cones ? pixel_cone(cam, x, y, &cone) : NULL;
	struct rgb sum = rgb(0, 0, 0);
	bool centre_valid = false;
	for (int k = 0; k < ps->n; k++) {
		struct ray r;
		bool valid = camera_generate(cam, reflect(x + 0.5 + ps->dx[k], cam->width),
					     reflect(y + 0.5 + ps->dy[k], cam->height),
					     ps->lu[k], ps->lv[k], &r);
		centre_valid |= valid; /* one sample is the centre */
		if (!valid) {
			sum = rgb_add(sum, background(job));
			continue;
		}
		w->primary++;
		sum = rgb_add(sum, trace_ray(&w->tracer, &r, cp, 0, 1.0));
	}
	struct ray centre;
	if (ps->n > 1)
		centre_valid = camera_generate(cam, x + 0.5, y + 0.5, 0.5, 0.5, &centre);
	store_pixel(w, x, y, rgb_scale(sum, 1.0 / ps->n), centre_valid);
}

/* One sample a pixel and no adaptive subsampling: the primary rays of a
 * block of pixels (PACKET_W x PACKET_H, clipped to the tile) traced as one
 * packet (scene_intersect_packet, whose hits are scene_intersect's), each
 * then shaded from its hit as render_pixel shades it. A pixel the camera
 * gives no ray stays out of the packet. The one sample is sampler_pixel's:
 * the pixel's centre (offsets 0) through the lens's centre; the sums
 * render_pixel makes (x + 0.5 + 0, 0 + colour, colour / 1) are kept, so
 * that the bits are its bits. */
#define PACKET_W 4
#define PACKET_H 4
static void render_block(struct worker *w, int bx, int by, int x1, int y1)
{
	const struct job *job = w->job;
	const struct camera *cam = job->cam;
	struct ray r[PACKET_W * PACKET_H];
	struct hit h[PACKET_W * PACKET_H];
	struct ray_cone cone[PACKET_W * PACKET_H];
	const struct ray_cone *cp[PACKET_W * PACKET_H];
	int slot[PACKET_W * PACKET_H]; /* pixel -> its ray, -1: none */
	int n = 0, np = 0;
	for (int y = by; y < by + PACKET_H && y < y1; y++)
		for (int x = bx; x < bx + PACKET_W && x < x1; x++, np++) {
			slot[np] = -1;
			if (!camera_generate(cam, reflect(x + 0.5 + 0.0, cam->width),
					     reflect(y + 0.5 + 0.0, cam->height), 0.5, 0.5, &r[n]))
				continue;
			cp[n] = job->cones ? pixel_cone(cam, x, y, &cone[n]) : NULL;
			slot[np] = n++;
		}
	unsigned hits = scene_intersect_packet(job->scene, r, h, n, w->tracer.mode);
	np = 0;
	for (int y = by; y < by + PACKET_H && y < y1; y++)
		for (int x = bx; x < bx + PACKET_W && x < x1; x++, np++) {
			int i = slot[np];
			struct rgb sum = rgb(0, 0, 0);
			if (i < 0) {
				sum = rgb_add(sum, background(job));
			} else {
				w->primary++;
				sum = rgb_add(sum, trace_ray_from_hit(&w->tracer, &r[i],
								      hits >> i & 1u ? &h[i] : NULL,
								      cp[i], 0, 1.0));
			}
			store_pixel(w, x, y, rgb_scale(sum, 1.0 / 1), i >= 0);
		}
}

static struct adaptive_sample adaptive_trace(void *ctx, int x, int y)
{
	struct worker *w = ctx;
	struct adaptive_sample s = {.color = background(w->job), .object = -1};
	struct ray r;
	if (!camera_generate(w->job->cam, x + 0.5, y + 0.5, 0.5, 0.5, &r))
		return s;
	w->primary++;
	struct ray_cone cone;
	const struct ray_cone *cp = NULL;
	if (w->job->cones) {
		cone_primary(w->job->cam, x + 0.5, y + 0.5, 0.5, 0.5, &r, &cone);
		cp = &cone;
	}
	s.color = trace_ray(&w->tracer, &r, cp, 0, 1.0);
	s.object = w->tracer.first_object;
	s.lights = w->tracer.first_lights;
	s.partial = w->tracer.first_partial;
	s.valid = true;
	return s;
}

static bool adaptive_has_ray(void *ctx, int x, int y)
{
	struct worker *w = ctx;
	const struct camera *cam = w->job->cam;
	/* a model whose set-up says so gives every image point a ray: no
	 * need to build one to ask */
	if (cam->full_frame)
		return true;
	struct ray r;
	return camera_generate(cam, x + 0.5, y + 0.5, 0.5, 0.5, &r);
}

static void render_tile(struct worker *w, int tile)
{
	struct job *job = w->job;
	const struct camera *cam = job->cam;
	int x0 = tile % job->tiles_x * TILE, y0 = tile / job->tiles_x * TILE;
	int x1 = x0 + TILE < cam->width ? x0 + TILE : cam->width;
	int y1 = y0 + TILE < cam->height ? y0 + TILE : cam->height;
	if (job->settings->adaptive > 0.0) {
		struct adaptive_source src = {w, adaptive_trace, adaptive_has_ray,
					      cam->width, cam->height,
					      job->settings->adaptive};
		w->traced += adaptive_render(w->adaptive, &src, x0, y0, TILE, job->img->rgb,
					     job->img->mask);
		for (int y = y0; y < y1; y++)
			for (int x = x0; x < x1; x++)
				w->with_ray += job->img->mask[(size_t)y * cam->width + x];
	} else if (job->packets) {
		for (int y = y0; y < y1; y += PACKET_H)
			for (int x = x0; x < x1; x += PACKET_W)
				render_block(w, x, y, x1, y1);
	} else {
		for (int y = y0; y < y1; y++)
			for (int x = x0; x < x1; x++)
				render_pixel(w, x, y);
	}
	if (job->img->aovs)
		for (int y = y0; y < y1; y++)
			for (int x = x0; x < x1; x++)
				ground_truth_pixel(job->scene, cam, w->tracer.mode, job->img, x, y);
}

/* A tile done: one report, serialised, with this worker's rays since its
 * last. A lock a tile (4096 pixels) costs nothing measurable. */
static void report_tile(struct worker *w, int tile)
{
	struct job *job = w->job;
	const struct srt_render_settings *st = job->settings;
	uint64_t mine = w->primary + w->tracer.secondary_rays + w->tracer.shadow_rays;
	int x0 = tile % job->tiles_x * TILE, y0 = tile / job->tiles_x * TILE;
	pthread_mutex_lock(&job->lock);
	job->tiles_done++;
	job->rays += mine - w->reported;
	w->reported = mine;
	/* The lock orders this call after the writes of every tile reported
	 * before, so the callback may read those pixels too. */
	struct srt_progress p = {
		.tiles_done = job->tiles_done,
		.tiles = job->tiles,
		.rays = job->rays,
		.seconds = clock_seconds() - job->t0,
		.tile_x = x0,
		.tile_y = y0,
		.tile_width = x0 + TILE < job->img->width ? TILE : job->img->width - x0,
		.tile_height = y0 + TILE < job->img->height ? TILE : job->img->height - y0,
		.image = job->img,
	};
	if (!atomic_load(&job->cancelled) && !st->progress(st->progress_ctx, &p))
		atomic_store(&job->cancelled, true);
	pthread_mutex_unlock(&job->lock);
}

/* The next tile to trace, -1 for none: from the counter, or from the
 * caller's next_tile under the lock its progress calls take. */
static int take_tile(struct job *job)
{
	const struct srt_render_settings *st = job->settings;
	if (!st->next_tile) {
		int t = atomic_fetch_add(&job->next_tile, 1);
		return t < job->tiles ? t : -1;
	}
	pthread_mutex_lock(&job->lock);
	int t = atomic_load(&job->cancelled) ? -1 : st->next_tile(st->tile_ctx);
	pthread_mutex_unlock(&job->lock);
	return t >= 0 && t < job->tiles ? t : -1;
}

static void *render_tiles(void *arg)
{
	struct worker *w = arg;
	struct job *job = w->job;
	int tile;
	touch_planes(job);
	while (!atomic_load(&job->cancelled) && (tile = take_tile(job)) >= 0) {
		render_tile(w, tile);
		if (job->settings->progress)
			report_tile(w, tile);
	}
	return NULL;
}

int srt_render_tile_count(int width, int height)
{
	if (width <= 0 || height <= 0 || width > SRT_MAX_IMAGE_SIDE || height > SRT_MAX_IMAGE_SIDE)
		return 0;
	return ((width + TILE - 1) / TILE) * ((height + TILE - 1) / TILE);
}

struct srt_rect srt_render_tile(int width, int height, int tile)
{
	if (tile < 0 || tile >= srt_render_tile_count(width, height))
		return (struct srt_rect){0};
	int tiles_x = (width + TILE - 1) / TILE;
	int x0 = tile % tiles_x * TILE, y0 = tile / tiles_x * TILE;
	return (struct srt_rect){.x0 = x0, .y0 = y0,
				 .x1 = x0 + TILE < width ? x0 + TILE : width,
				 .y1 = y0 + TILE < height ? y0 + TILE : height};
}

static bool settings_valid(const struct srt_render_settings *st, struct srt_error *err)
{
	if (st->threads < 0)
		return error_fail(err, SRT_ERR_INVALID, "threads: must be >= 0, got %d",
				st->threads);
	if (!(st->min_weight >= 0.0 && st->min_weight <= 1.0))
		return error_fail(err, SRT_ERR_INVALID, "min_weight: must be in 0..1, got %g",
				st->min_weight);
	if (st->max_depth < 0 || st->max_depth > SRT_MAX_DEPTH)
		return error_fail(err, SRT_ERR_INVALID, "max_depth: %d is outside 0..%d",
				st->max_depth, SRT_MAX_DEPTH);
	if (st->samples < 0 || st->samples > SAMPLER_MAX)
		return error_fail(err, SRT_ERR_INVALID, "samples: %d is outside 0..%d",
				st->samples, SAMPLER_MAX);
	if (st->filter != SRT_FILTER_BOX && st->filter != SRT_FILTER_TENT)
		return error_fail(err, SRT_ERR_INVALID, "filter: unknown filter %d",
				(int)st->filter);
	if (st->accel != SRT_ACCEL_BVH && st->accel != SRT_ACCEL_LINEAR)
		return error_fail(err, SRT_ERR_INVALID, "accel: unknown method %d",
				(int)st->accel);
	if (!(st->adaptive >= 0.0 && isfinite(st->adaptive)))
		return error_fail(err, SRT_ERR_INVALID,
				"adaptive: the threshold must be a finite number >= 0 "
				"(0: off), got %g", st->adaptive);
	if (st->adaptive > 0.0 && st->samples > 1)
		return error_fail(err, SRT_ERR_INVALID,
				"adaptive: subsampling traces one sample a pixel; it cannot "
				"be combined with samples = %d", st->samples);
	if (st->aovs & ~(unsigned)SRT_AOV_ALL)
		return error_fail(err, SRT_ERR_INVALID, "aovs: unknown bits 0x%x",
				st->aovs & ~(unsigned)SRT_AOV_ALL);
	const struct srt_color c[2] = {st->background, st->ambient};
	for (int k = 0; k < 2; k++)
		if (!isfinite(c[k].r) || !isfinite(c[k].g) || !isfinite(c[k].b) ||
		    c[k].r < 0 || c[k].g < 0 || c[k].b < 0)
			return error_fail(err, SRT_ERR_INVALID, "%s: must be finite and >= 0",
					k ? "ambient" : "background");
	return true;
}

static int thread_count(const struct srt_render_settings *st)
{
	long n = st->threads > 0 ? st->threads : sysconf(_SC_NPROCESSORS_ONLN);
	if (n < 1)
		n = 1;
	if (n > 1024)
		n = 1024;
	return (int)n;
}

static bool worker_init(struct worker *w, struct job *job)
{
	w->job = job;
	tracer_init(&w->tracer, job->scene, job->settings);
	w->samples = malloc(sizeof *w->samples);
	w->adaptive = job->settings->adaptive > 0.0 ? adaptive_tile_create() : NULL;
	return w->samples && (w->adaptive || !(job->settings->adaptive > 0.0));
}

static void worker_free(struct worker *w)
{
	free(w->samples);
	adaptive_tile_destroy(w->adaptive);
}

struct srt_image *srt_render(const struct srt_scene *scene, const struct srt_camera *camera,
			     const struct srt_render_settings *st,
			     struct srt_render_stats *stats, struct srt_error *err)
{
	if (!scene || !camera || !st) {
		error_fail(err, SRT_ERR_INVALID, "render: no scene, camera or settings given");
		return NULL;
	}
	if (!scene->committed) {
		error_fail(err, SRT_ERR_STATE, "render: the scene is not committed");
		return NULL;
	}
	if (!settings_valid(st, err))
		return NULL;
	const struct srt_camera_desc *desc;
	const struct camera *cam_of = camera_of(camera, &desc);
	if (cam_of->width != st->width || cam_of->height != st->height) {
		error_fail(err, SRT_ERR_INVALID,
			 "render: the camera was made for %d x %d pixels, the settings ask "
			 "for %d x %d", cam_of->width, cam_of->height, st->width, st->height);
		return NULL;
	}
	const struct camera cam = *cam_of;
	struct srt_image *img = srt_image_create(st->width, st->height, err);
	if (!img)
		return NULL;
	if (st->aovs && !image_alloc_aovs(img, st->aovs, err)) {
		srt_image_destroy(img);
		return NULL;
	}

	double t0 = clock_seconds();
	struct job job = {.scene = scene, .settings = st, .cam = &cam, .img = img, .t0 = t0,
			  .cones = tracer_needs_cones(scene),
			  .packets = packets_pay(scene, st)};
	pthread_mutex_init(&job.lock, NULL);
	if (!st->next_tile) {
		size_t n = (size_t)st->width * st->height;
		job.touch_chunks = (n * 3 * sizeof *img->rgb + TOUCH_CHUNK - 1) / TOUCH_CHUNK +
				   (n + TOUCH_CHUNK - 1) / TOUCH_CHUNK;
	}
	job.tiles_x = (st->width + TILE - 1) / TILE;
	job.tiles = job.tiles_x * ((st->height + TILE - 1) / TILE);
	int n = thread_count(st);
	img->threads = n; /* the PNG encoder's too (image/png_writer.c) */
	if (n > job.tiles)
		n = job.tiles;
	struct worker *w = aligned_alloc(_Alignof(struct worker), (size_t)n * sizeof *w);
	if (w)
		memset(w, 0, (size_t)n * sizeof *w);
	bool ok = w != NULL;
	for (int k = 0; ok && k < n; k++)
		ok = worker_init(&w[k], &job);
	if (!ok) {
		for (int k = 0; w && k < n; k++)
			worker_free(&w[k]);
		free(w);
		srt_image_destroy(img);
		pthread_mutex_destroy(&job.lock);
		error_fail(err, SRT_ERR_NOMEM, "render: out of memory");
		return NULL;
	}
	int started = 1;
	for (int k = 1; k < n; k++) {
		if (pthread_create(&w[k].thread, NULL, render_tiles, &w[k]) != 0)
			break; /* fewer threads: the others take up the tiles */
		started++;
	}
	render_tiles(&w[0]);
	for (int k = 1; k < started; k++)
		pthread_join(w[k].thread, NULL);

	if (stats) {
		*stats = (struct srt_render_stats){0};
		for (int k = 0; k < started; k++) {
			stats->primary_rays += w[k].primary;
			stats->secondary_rays += w[k].tracer.secondary_rays;
			stats->shadow_rays += w[k].tracer.shadow_rays;
			stats->pixels_traced += w[k].traced;
			stats->pixels_with_ray += w[k].with_ray;
		}
		stats->seconds = clock_seconds() - t0;
	}
	for (int k = 0; k < n; k++)
		worker_free(&w[k]);
	free(w);
	pthread_mutex_destroy(&job.lock);
	if (atomic_load(&job.cancelled)) {
		srt_image_destroy(img);
		error_fail(err, SRT_ERR_STATE, "render: cancelled by the progress callback");
		return NULL;
	}
	return img;
}
