/* The preview's render thread (cli/preview_session.h; cli/preview.c says
 * how it and the window work together): each view the window asks for,
 * coarse passes first, then at full size with the scene's settings, tile
 * by tile, cancelled as soon as the window asks for another. */
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "preview_session.h"
#include "view_camera.h"

const struct preview_show shows[] = {
	{SRT_OUTPUT_COLOR, "colour", true},      {SRT_OUTPUT_DISTANCE, "distance", false},
	{SRT_OUTPUT_DEPTH, "depth", false},      {SRT_OUTPUT_NORMAL, "normal", true},
	{SRT_OUTPUT_OBJECT_ID, "id", true},      {SRT_OUTPUT_POSITION, "position", false},
	{SRT_OUTPUT_MASK, "mask", true},
};
const int NSHOWS = (int)(sizeof shows / sizeof shows[0]);

double now_seconds(void)
{
	struct timespec t;
	clock_gettime(CLOCK_MONOTONIC, &t);
	return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

void news(struct preview *pv, const char *fmt, ...)
{
	if (pv->quiet)
		return;
	va_list ap;
	va_start(ap, fmt);
	size_t room = sizeof pv->news - pv->news_len;
	int n = vsnprintf(pv->news + pv->news_len, room, fmt, ap);
	va_end(ap);
	if (n < 0 || (size_t)n + 1 >= room) {
		pv->news[pv->news_len] = '\0'; /* full: the line is dropped */
		return;
	}
	pv->news_len += (size_t)n;
	pv->news[pv->news_len++] = '\n';
	pv->news[pv->news_len] = '\0';
}


/* ---- the render thread ---- */

/* The camera of a coarse pass: desc for w x h pixels (the image's are
 * full_w x full_h), its intrinsics in pixels scaled to it. NULL when that
 * camera does not see what the full one sees, to a quarter of a coarse
 * pixel (a model with other parameters in pixels, such as Scaramuzza's
 * polynomial given): the pass is then left out. */
static struct srt_camera *coarse_camera(const struct srt_camera *full,
					const struct srt_camera_desc *desc, int full_w,
					int full_h, int w, int h)
{
	struct srt_camera_desc d = *desc;
	double sx = (double)w / full_w, sy = (double)h / full_h;
	d.fx *= sx;
	d.cx *= sx;
	d.fy *= sy;
	d.cy *= sy;
	struct srt_camera *c = srt_camera_create(&d, w, h, NULL);
	if (!c)
		return NULL;
	/* a coarse pixel's size at the centre, one unit along the rays */
	struct srt_vec3 o0, d0, o1, d1;
	bool ok = srt_camera_ray(c, w / 2.0, h / 2.0, 0.5, 0.5, &o0, &d0) &&
		  srt_camera_ray(c, w / 2.0 + 1, h / 2.0, 0.5, 0.5, &o1, &d1);
	double pitch = ok ? v_len(v_sub(v_add(o1, d1), v_add(o0, d0))) : 0;
	double pc[18], pf[18], oc[27], dc[27], of[27], df[27];
	uint8_t vc[9], vf[9];
	for (int k = 0; k < 9; k++) {
		pc[2 * k] = (k % 3 + 1) * w / 4.0;
		pc[2 * k + 1] = (k / 3 + 1) * h / 4.0;
		pf[2 * k] = pc[2 * k] / sx;
		pf[2 * k + 1] = pc[2 * k + 1] / sy;
	}
	srt_camera_rays(c, 9, pc, oc, dc, vc);
	srt_camera_rays(full, 9, pf, of, df, vf);
	for (int k = 0; ok && k < 9; k++) {
		ok = vc[k] == vf[k];
		double gap = 0;
		for (int a = 0; ok && vc[k] && a < 3; a++) {
			double e = oc[3 * k + a] + dc[3 * k + a] - of[3 * k + a] - df[3 * k + a];
			gap += e * e;
		}
		ok = ok && sqrt(gap) <= 0.25 * pitch;
	}
	if (!ok) {
		srt_camera_destroy(c);
		return NULL;
	}
	return c;
}

static int plan_passes(const struct preview *pv, struct pass *p)
{
	int n = 0;
	for (int scale = 8; scale >= 2; scale /= 2) {
		int w = (pv->width + scale / 2) / scale, h = (pv->height + scale / 2) / scale;
		if (w >= 4 && h >= 4)
			p[n++] = (struct pass){.scale = scale, .width = w, .height = h, .samples = 1};
	}
	if (pv->st.samples > 1)
		p[n++] = (struct pass){.scale = 1, .width = pv->width, .height = pv->height,
				       .samples = 1};
	p[n++] = (struct pass){.scale = 1, .width = pv->width, .height = pv->height,
			       .samples = pv->st.samples, .last = true};
	return n;
}

/* While paused the render waits here, at a pass's start and after each
 * tile of a full-size pass, until the window lets it go on by one step,
 * resumes it, or asks for another view. Lock held. false: stop (another
 * view is asked for, or the window closes). */
static bool gate(struct preview *pv, unsigned view, const char *where)
{
	bool said = false;
	while (pv->paused && pv->steps == 0 && pv->view == view && !pv->quit) {
		if (!said)
			news(pv, "preview: paused at view %u, %s", view, where);
		said = pv->waiting = true;
		pthread_cond_wait(&pv->wake, &pv->lock);
	}
	pv->waiting = false;
	if (pv->view != view || pv->quit)
		return false;
	if (pv->paused)
		pv->steps--;
	return true;
}

/* The picture of pv->image as shows[pv->shown] into the frame, scaled up
 * to it nearest-neighbour. Lock held. */
void draw_image(struct preview *pv)
{
	if (!pv->image)
		return;
	int w = srt_image_width(pv->image), h = srt_image_height(pv->image);
	uint8_t *pic = malloc((size_t)w * h * 3);
	struct srt_error err = {0};
	if (!pic || !srt_image_picture(pv->image, shows[pv->shown].kind, pic, (size_t)w * h * 3,
				       &err)) {
		fprintf(stderr, "sewerrt: preview: %s\n", pic ? err.message : "out of memory");
		free(pic);
		return;
	}
	for (int y = 0; y < pv->height; y++) {
		const uint8_t *row = pic + (size_t)(y * h / pv->height) * w * 3;
		uint8_t *out = pv->frame + (size_t)y * pv->width * 3;
		for (int x = 0; x < pv->width; x++)
			memcpy(out + 3 * x, row + (size_t)(x * w / pv->width) * 3, 3);
	}
	free(pic);
	pv->frame_dirty = true;
}

struct pass_run {
	struct preview *pv;
	unsigned view;
	const struct srt_camera_desc *desc; /* the view's */
	const struct pass *pass;
	int index, passes;
	uint8_t tile[TILE * TILE * 3];
};

/* srt_render's report of each finished tile (serialised): the state for
 * the title; in a full-size pass the tile drawn into the frame (the tiles
 * reported so far are final: sewerrt.h, struct srt_progress) and the
 * pause. false cancels the render: another view is asked for. */
static bool tile_done(void *ctx, const struct srt_progress *p)
{
	struct pass_run *run = ctx;
	struct preview *pv = run->pv;
	pthread_mutex_lock(&pv->lock);
	bool go = pv->view == run->view && !pv->quit;
	if (go) {
		pv->tiles_done = p->tiles_done;
		pv->tiles = p->tiles;
		pv->rate = p->seconds > 0 ? (double)p->rays / p->seconds : 0;
	}
	if (go && run->pass->scale == 1 && shows[pv->shown].by_tile &&
	    srt_image_picture_rect(p->image, shows[pv->shown].kind, p->tile_x, p->tile_y,
				   p->tile_width, p->tile_height, run->tile, sizeof run->tile,
				   NULL)) {
		for (int y = 0; y < p->tile_height; y++)
			memcpy(pv->frame + ((size_t)(p->tile_y + y) * pv->width + p->tile_x) * 3,
			       run->tile + (size_t)y * p->tile_width * 3, (size_t)p->tile_width * 3);
		pv->frame_dirty = true;
	}
	if (go && run->pass->scale == 1 && p->tiles_done < p->tiles) {
		char where[96];
		snprintf(where, sizeof where, "pass %d of %d, tile %d of %d", run->index + 1,
			 run->passes, p->tiles_done, p->tiles);
		go = gate(pv, run->view, where);
	}
	pthread_mutex_unlock(&pv->lock);
	return go;
}

/* A pass done: its image becomes the one shown, kept for the pass keys
 * and for saving. Takes img and cam. */
static void publish(struct pass_run *run, struct srt_image *img, struct srt_camera *cam,
		    double t0)
{
	struct preview *pv = run->pv;
	char opts[2048] = "";
	if (run->pass->last) /* made cameras: not under the lock */
		view_options(run->desc, pv->width, pv->height, opts, sizeof opts);
	pthread_mutex_lock(&pv->lock);
	if (pv->view != run->view || pv->quit) {
		pthread_mutex_unlock(&pv->lock);
		srt_image_destroy(img);
		srt_camera_destroy(cam);
		return;
	}
	srt_image_destroy(pv->image);
	srt_camera_destroy(pv->camera);
	pv->image = img;
	pv->camera = cam;
	pv->image_view = run->view;
	pv->image_last = run->pass->last;
	draw_image(pv);
	pv->seconds = now_seconds() - t0;
	news(pv, "preview: view %u: pass %d of %d shown (%d x %d, %d sample%s a pixel)",
	     run->view, run->index + 1, run->passes, run->pass->width, run->pass->height,
	     run->pass->samples > 1 ? run->pass->samples : 1, run->pass->samples > 1 ? "s" : "");
	if (run->pass->last) {
		pv->done = true;
		news(pv, "preview: view %u complete in %.3f s: %s", run->view, pv->seconds, opts);
	}
	pthread_mutex_unlock(&pv->lock);
}

static void render_view(struct preview *pv, unsigned view, const struct srt_camera_desc *desc)
{
	struct srt_error err = {0};
	struct srt_camera *full = srt_camera_create(desc, pv->width, pv->height, &err);
	if (!full) {
		fprintf(stderr, "sewerrt: preview: %s\n", err.message);
		return;
	}
	struct pass passes[MAX_PASSES];
	int n = plan_passes(pv, passes);
	double t0 = now_seconds();
	struct pass_run *run = malloc(sizeof *run);
	for (int k = 0; run && k < n; k++) {
		const struct pass *ps = &passes[k];
		char where[64];
		snprintf(where, sizeof where, "pass %d of %d", k + 1, n);
		pthread_mutex_lock(&pv->lock);
		bool go = gate(pv, view, where);
		if (go) {
			pv->pass = k + 1;
			pv->passes = n;
			pv->tiles_done = 0;
			pv->tiles = ((ps->width + TILE - 1) / TILE) * ((ps->height + TILE - 1) / TILE);
		}
		pthread_mutex_unlock(&pv->lock);
		if (!go)
			break;
		struct srt_camera *cam =
			ps->scale > 1 ? coarse_camera(full, desc, pv->width, pv->height, ps->width,
						      ps->height)
				      : srt_camera_create(desc, pv->width, pv->height, &err);
		if (!cam)
			continue; /* a coarse pass this model cannot make */
		*run = (struct pass_run){.pv = pv, .view = view, .desc = desc, .pass = ps,
					 .index = k, .passes = n};
		struct srt_render_settings st = pv->st;
		st.width = ps->width;
		st.height = ps->height;
		st.samples = ps->samples;
		st.aovs = SRT_AOV_ALL; /* so that the pass keys need no new render */
		st.progress = tile_done;
		st.progress_ctx = run;
		struct srt_image *img = srt_render(pv->scene, cam, &st, NULL, &err);
		if (!img) {
			srt_camera_destroy(cam);
			pthread_mutex_lock(&pv->lock);
			bool cancelled = pv->view != view || pv->quit;
			pthread_mutex_unlock(&pv->lock);
			if (!cancelled)
				fprintf(stderr, "sewerrt: preview: %s\n", err.message);
			break;
		}
		publish(run, img, cam, t0);
	}
	free(run);
	srt_camera_destroy(full);
}

void *render_thread(void *arg)
{
	struct preview *pv = arg;
	pthread_mutex_lock(&pv->lock);
	for (;;) {
		while (!pv->quit && pv->rendered == pv->view)
			pthread_cond_wait(&pv->wake, &pv->lock);
		if (pv->quit)
			break;
		unsigned view = pv->view;
		struct srt_camera_desc desc = pv->desc;
		pv->done = false;
		pthread_mutex_unlock(&pv->lock);
		render_view(pv, view, &desc);
		pthread_mutex_lock(&pv->lock);
		if (pv->view == view)
			pv->rendered = view; /* done, or given up: wait for the next */
	}
	pthread_mutex_unlock(&pv->lock);
	return NULL;
}

