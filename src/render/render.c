/* The render loop: rows handed out from an atomic counter to one worker a
 * core. Each pixel depends only on its own rays, so the image is the same
 * for any thread count. */
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <time.h>
#include <unistd.h>

#include "camera/camera.h"
#include "core/error.h"
#include "image/image_impl.h"
#include "render/tracer.h"

struct job {
	const struct srt_scene *scene;
	const struct srt_render_settings *settings;
	const struct camera *cam;
	struct srt_image *img;
	atomic_int next_row;
};

struct worker {
	struct job *job;
	pthread_t thread;
	uint64_t primary, secondary, shadow;
};

static void *render_rows(void *arg)
{
	struct worker *w = arg;
	struct job *job = w->job;
	const struct camera *cam = job->cam;
	struct tracer t = {job->scene, job->settings, query_mode_of(job->settings), 0, 0};
	const struct srt_color bg = job->settings->background;
	int y;
	while ((y = atomic_fetch_add(&job->next_row, 1)) < cam->height) {
		for (int x = 0; x < cam->width; x++) {
			struct ray r;
			size_t k = (size_t)y * cam->width + x;
			float *px = job->img->rgb + 3 * k;
			if (!camera_generate(cam, x + 0.5, y + 0.5, 0.5, 0.5, &r)) {
				px[0] = (float)bg.r;
				px[1] = (float)bg.g;
				px[2] = (float)bg.b;
				job->img->mask[k] = 0;
				continue;
			}
			w->primary++;
			struct rgb c = trace_ray(&t, &r, 0, 1.0);
			px[0] = (float)c.r;
			px[1] = (float)c.g;
			px[2] = (float)c.b;
			job->img->mask[k] = 1;
		}
	}
	w->secondary = t.secondary_rays;
	w->shadow = t.shadow_rays;
	return NULL;
}

static double now_seconds(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec + ts.tv_nsec * 1e-9;
}

static bool settings_valid(const struct srt_render_settings *st, struct srt_error *err)
{
	if (st->threads < 0)
		return srt_fail(err, SRT_ERR_INVALID, "threads: must be >= 0, got %d",
				st->threads);
	if (!(st->min_weight >= 0.0 && st->min_weight <= 1.0))
		return srt_fail(err, SRT_ERR_INVALID, "min_weight: must be in 0..1, got %g",
				st->min_weight);
	if (st->max_depth < 0 || st->max_depth > SRT_MAX_DEPTH)
		return srt_fail(err, SRT_ERR_INVALID, "max_depth: %d is outside 0..%d",
				st->max_depth, SRT_MAX_DEPTH);
	const struct srt_color c[2] = {st->background, st->ambient};
	for (int k = 0; k < 2; k++)
		if (!isfinite(c[k].r) || !isfinite(c[k].g) || !isfinite(c[k].b) ||
		    c[k].r < 0 || c[k].g < 0 || c[k].b < 0)
			return srt_fail(err, SRT_ERR_INVALID, "%s: must be finite and >= 0",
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

struct srt_image *srt_render(const struct srt_scene *scene,
			     const struct srt_camera_desc *desc,
			     const struct srt_render_settings *st,
			     struct srt_render_stats *stats, struct srt_error *err)
{
	if (!scene->committed) {
		srt_fail(err, SRT_ERR_STATE, "render: the scene is not committed");
		return NULL;
	}
	struct camera cam;
	if (!settings_valid(st, err))
		return NULL;
	if (!camera_init(&cam, desc, st->width, st->height, err)) {
		srt_error_prefix(err, "camera: ");
		return NULL;
	}
	struct srt_image *img = srt_image_create(st->width, st->height, err);
	if (!img)
		return NULL;

	double t0 = now_seconds();
	struct job job = {scene, st, &cam, img, 0};
	int n = thread_count(st);
	if (n > st->height)
		n = st->height;
	struct worker *w = calloc((size_t)n, sizeof *w);
	if (!w) {
		srt_image_destroy(img);
		srt_fail(err, SRT_ERR_NOMEM, "render: out of memory");
		return NULL;
	}
	int started = 0;
	for (int k = 0; k < n; k++) {
		w[k].job = &job;
		if (k > 0 && pthread_create(&w[k].thread, NULL, render_rows, &w[k]) != 0)
			break; /* fewer threads: the others take up the rows */
		started++;
	}
	render_rows(&w[0]);
	for (int k = 1; k < started; k++)
		pthread_join(w[k].thread, NULL);

	if (stats) {
		*stats = (struct srt_render_stats){0};
		for (int k = 0; k < started; k++) {
			stats->primary_rays += w[k].primary;
			stats->secondary_rays += w[k].secondary;
			stats->shadow_rays += w[k].shadow;
		}
		stats->seconds = now_seconds() - t0;
	}
	free(w);
	return img;
}
