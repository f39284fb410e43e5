/* The preview window (docs/preview.md), as POV-Ray's +D display and a 3-D
 * program's viewport: the image fills in coarse first (1/8, 1/4, 1/2 of
 * the size, each pass shown scaled up as soon as it is done), then at full
 * size with the scene's settings, tile by tile; the mouse and keys move the
 * camera, switch its model and law, its field of view and the pass shown,
 * and save the view with its camera file.
 *
 * Threads: the window's events on the main thread (SDL wants its video
 * calls there); srt_render on one render thread, with its own workers.
 * They share struct preview under its lock: the window asks for a view
 * (a camera description and a number that rises with each change); the
 * render thread gives back the frame to show and what to say about it. A
 * progress callback that finds the number changed returns false, which
 * cancels the render in flight; the next view starts from the coarse pass.
 *
 * The public API alone (include/sewerrt/sewerrt.h), as all of cli/. */
#include <SDL.h>
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "preview.h"
#include "view_camera.h"

/* The passes P cycles through, in the order --aov names them. */
static const struct {
	enum srt_output_kind kind;
	const char *name;
	/* its picture is pixel by pixel (not scaled over the image's range),
	 * so a tile can be shown as soon as it is done */
	bool by_tile;
} shows[] = {
	{SRT_OUTPUT_COLOR, "colour", true},      {SRT_OUTPUT_DISTANCE, "distance", false},
	{SRT_OUTPUT_DEPTH, "depth", false},      {SRT_OUTPUT_NORMAL, "normal", true},
	{SRT_OUTPUT_OBJECT_ID, "id", true},      {SRT_OUTPUT_POSITION, "position", false},
	{SRT_OUTPUT_MASK, "mask", true},
};
#define NSHOWS ((int)(sizeof shows / sizeof shows[0]))

/* One render of a view: coarse passes at 1/scale of the size, one sample a
 * pixel; at full size with the scene's settings last (after a full-size
 * pass of one sample when the scene takes more). */
struct pass {
	int scale, width, height, samples;
	bool last;
};
#define MAX_PASSES 5
#define TILE 64 /* srt_render's tiles */

struct preview {
	/* fixed for the run */
	const struct srt_scene *scene;
	struct srt_render_settings st; /* the last pass's */
	int width, height;             /* the image's */
	bool quiet;
	const char *folder;            /* for saved views */

	pthread_mutex_t lock;
	pthread_cond_t wake; /* a new view, pause or step, quit */
	/* the window's asks, under lock */
	struct srt_camera_desc desc;
	unsigned view;       /* the view asked for: 1, 2, ... */
	bool quit, paused;
	int steps;           /* paused: passes or tiles to go on by */
	int shown;           /* index in shows[] */
	unsigned save_view;  /* save this view once its last pass is done; 0: none */
	int next_save;       /* the number of the next saved view's files */
	/* the render thread's, under lock */
	unsigned rendered;   /* the last view it finished with */
	uint8_t *frame;      /* width x height x 3: what the window shows */
	bool frame_dirty;
	struct srt_image *image;   /* the last pass done, of view image_view */
	struct srt_camera *camera; /* its camera */
	unsigned image_view;
	bool image_last;           /* the view's last pass */
	int pass, passes, tiles_done, tiles;
	double rate;               /* rays a second of the pass in flight */
	double seconds;            /* of the view so far, or in all when done */
	bool done, waiting;        /* the view's last pass shown; paused */
	/* lines for the terminal, printed once the frame they speak of is on
	 * the screen (a test waits for them before its screenshot) */
	char news[4096];
	size_t news_len;
};

static double now_seconds(void)
{
	struct timespec t;
	clock_gettime(CLOCK_MONOTONIC, &t);
	return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* A line for the terminal (lock held). */
static void news(struct preview *pv, const char *fmt, ...)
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
static void draw_image(struct preview *pv)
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

static void *render_thread(void *arg)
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

/* ---- the window's side ---- */

struct window {
	struct preview *pv;
	SDL_Window *win;
	SDL_Renderer *ren;
	SDL_Texture *tex;
	struct srt_camera_desc desc;  /* the view asked for last */
	struct srt_camera_desc scene; /* the scene's, for R */
	char label[160];              /* desc for the title: camera_label */
	uint8_t *frame; /* the render thread's frame, copied under the lock */
	char title[512];
	double title_at;
	/* the mouse and keys of one round of events, applied at once */
	double yaw, pitch, pan_x, pan_y, forward, zoom;
};

/* Asks for view d (what names the change in a message): made first, so a
 * camera the model refuses (a law's largest field) keeps the view as it
 * is, with the reason said. */
static bool ask_view(struct window *w, const struct srt_camera_desc *d, const char *what)
{
	struct preview *pv = w->pv;
	struct srt_error err = {0};
	struct srt_camera *c = srt_camera_create(d, pv->width, pv->height, &err);
	if (!c) {
		fprintf(stderr, "sewerrt: preview: %s: %s\n", what, srt_error_detail(&err));
		return false;
	}
	srt_camera_destroy(c);
	w->desc = *d;
	camera_label(d, pv->width, pv->height, w->label, sizeof w->label);
	pthread_mutex_lock(&pv->lock);
	pv->desc = *d;
	pv->view++;
	pv->done = false;
	pthread_cond_broadcast(&pv->wake);
	pthread_mutex_unlock(&pv->lock);
	return true;
}

/* The mouse and keys of one round: orbit (yaw about the up vector, pitch
 * over the look-at point, degrees), pan (along the camera's right and up
 * axes), forward (both points along the view), zoom (the distance to the
 * look-at point times zoom), all in one new view. */
static void apply_motion(struct window *w)
{
	if (!w->yaw && !w->pitch && !w->pan_x && !w->pan_y && !w->forward && w->zoom == 1)
		return;
	struct srt_camera_desc d = w->desc;
	struct srt_vec3 up = v_unit(d.up);
	struct srt_vec3 off = v_sub(d.position, d.look_at);
	double dist = v_len(off);
	struct srt_vec3 fwd = v_scale(off, -1 / dist);
	struct srt_vec3 right = v_unit(v_cross(fwd, up));
	struct srt_vec3 cam_up = v_cross(right, fwd);
	/* orbit: turning about up by a positive angle takes the camera to
	 * its right; about right, down. Keep it off the poles of up. */
	off = v_rotate(off, up, w->yaw * DEG);
	right = v_rotate(right, up, w->yaw * DEG);
	double polar = v_angle_deg(off, up); /* 0: straight above */
	double pitch = w->pitch;
	if (polar - pitch < 1)
		pitch = polar - 1;
	if (polar - pitch > 179)
		pitch = polar - 179;
	off = v_rotate(off, right, -pitch * DEG);
	off = v_scale(off, w->zoom);
	struct srt_vec3 move = v_add(v_scale(right, w->pan_x * dist), v_scale(cam_up, w->pan_y * dist));
	move = v_add(move, v_scale(fwd, w->forward * dist));
	d.look_at = v_add(d.look_at, move);
	d.position = v_add(d.look_at, off);
	w->yaw = w->pitch = w->pan_x = w->pan_y = w->forward = 0;
	w->zoom = 1;
	if (!(v_len(off) > 1e-9 * (1 + v_len(d.look_at)))) {
		fprintf(stderr, "sewerrt: preview: the camera is at the look-at point already\n");
		return;
	}
	ask_view(w, &d, "move");
}

static void next_model(struct window *w, int dir)
{
	const struct srt_camera_desc *from = &w->desc;
	for (int step = 1; step < SRT_CAMERA_KIND_COUNT; step++) {
		int k = ((int)from->kind + dir * step % SRT_CAMERA_KIND_COUNT + SRT_CAMERA_KIND_COUNT) %
			SRT_CAMERA_KIND_COUNT;
		struct srt_camera_desc d = *from;
		cli_camera_switch(&d, (enum srt_camera_kind)k);
		if (from->kind == SRT_CAMERA_PINHOLE && d.kind == SRT_CAMERA_PLAIN)
			cli_plain_from_pinhole(&d, from, w->pv->width, w->pv->height);
		if (ask_view(w, &d, srt_camera_model_name(k)))
			return;
	}
}

/* The next law of the model's "law" choices, from the registry; a law
 * that cannot reach the field of view is passed over, said. */
static void next_law(struct window *w, int dir)
{
	const struct srt_camera_param *p = srt_camera_model_find_param(w->desc.kind, "law");
	double v;
	if (!p || p->type != SRT_PARAM_CHOICE || srt_camera_desc_get(&w->desc, "law", &v, 1) != 1) {
		fprintf(stderr, "sewerrt: preview: the %s camera has no projection law to change\n",
			srt_camera_model_name(w->desc.kind));
		return;
	}
	for (int step = 1; step < p->nchoices; step++) {
		double next = ((int)v + dir * step % p->nchoices + p->nchoices) % p->nchoices;
		struct srt_camera_desc d = w->desc;
		char what[64];
		snprintf(what, sizeof what, "law %s", p->choices[(int)next]);
		if (srt_camera_desc_set(&d, "law", &next, 1, NULL) && ask_view(w, &d, what))
			return;
	}
}

/* [ and ]: the field of view 5 degrees narrower or wider (1 below 10),
 * the other of an exclusive pair (the pinhole's pinhole distance, its
 * intrinsics) reset as --fov does; the plain camera, which has no field
 * of view, its rectangle 10% smaller or larger. */
static void change_fov(struct window *w, int dir)
{
	struct srt_camera_desc d = w->desc;
	struct preview *pv = w->pv;
	double fov = current_fov(&d, pv->width, pv->height);
	const struct srt_camera_param *p = srt_camera_model_find_param(d.kind, "fov");
	char what[64];
	if (p && !isnan(fov)) {
		double step = fov > 10 || (fov == 10 && dir > 0) ? 5 : 1;
		double next = fov + dir * step;
		if (next > p->max)
			next = p->max;
		if (!(next > p->min) || next == fov) {
			fprintf(stderr, "sewerrt: preview: fov %.4g: at the end of its range [%g, %g]\n",
				fov, p->min, p->max);
			return;
		}
		give_fov(&d, next);
		snprintf(what, sizeof what, "fov %.4g", next);
		ask_view(w, &d, what);
		return;
	}
	double width;
	if (!p && srt_camera_desc_get(&d, "real_width", &width, 1) == 1) {
		double f = dir > 0 ? 1.1 : 1 / 1.1, v = width * f;
		srt_camera_desc_set(&d, "real_width", &v, 1, NULL);
		if (srt_camera_desc_get(&d, "real_height", &v, 1) == 1 && v > 0) {
			v *= f;
			srt_camera_desc_set(&d, "real_height", &v, 1, NULL);
		}
		snprintf(what, sizeof what, "width %.4g", width * f);
		ask_view(w, &d, what);
		return;
	}
	fprintf(stderr, "sewerrt: preview: the %s camera has no field of view to change\n",
		srt_camera_model_name(d.kind));
}

/* Writes the view's last pass: the pass shown as PNG and the camera file,
 * together (srt_write_outputs: all or nothing), under the next free
 * number. Lock held, the image the view's last pass. */
static void save_now(struct preview *pv)
{
	char png[4096], json[4096];
	const char *suffix = shows[pv->shown].kind == SRT_OUTPUT_COLOR ? "" : shows[pv->shown].name;
	for (;; pv->next_save++) {
		snprintf(png, sizeof png, "%s/sewerrt-view-%04d%s%s.png", pv->folder, pv->next_save,
			 suffix[0] ? "-" : "", suffix);
		snprintf(json, sizeof json, "%s/sewerrt-view-%04d.json", pv->folder, pv->next_save);
		if (access(png, F_OK) != 0 && errno == ENOENT && access(json, F_OK) != 0 &&
		    errno == ENOENT)
			break;
	}
	pv->next_save++;
	struct srt_output out[2] = {
		{.kind = shows[pv->shown].kind, .path = png},
		{.kind = SRT_OUTPUT_CAMERA, .path = json},
	};
	struct srt_error err = {0};
	if (srt_write_outputs(pv->image, pv->camera, out, 2, &err))
		news(pv, "preview: saved %s and %s", png, json);
	else
		fprintf(stderr, "sewerrt: preview: %s\n", err.message);
}

/* Ctrl+S, F12: now when the view's last pass is done, else once it is. */
static void ask_save(struct preview *pv)
{
	pthread_mutex_lock(&pv->lock);
	if (pv->image && pv->image_last && pv->image_view == pv->view) {
		save_now(pv);
	} else {
		pv->save_view = pv->view;
		news(pv, "preview: view %u is saved when its render is done", pv->view);
	}
	pthread_mutex_unlock(&pv->lock);
}

static void pending_save(struct preview *pv)
{
	if (!pv->save_view)
		return;
	if (pv->save_view != pv->view) {
		news(pv, "preview: view %u changed before its render was done: not saved",
		     pv->save_view);
		pv->save_view = 0;
	} else if (pv->image && pv->image_last && pv->image_view == pv->view) {
		save_now(pv);
		pv->save_view = 0;
	}
}

static const char controls[] =
	"preview controls (docs/preview.md):\n"
	"  left drag, arrow keys      orbit around the look-at point (5 degrees a key)\n"
	"  right drag, A D, Q E       move left/right, down/up (the look-at point too)\n"
	"  W S                        move forward/back along the view (the look-at point too)\n"
	"  wheel, + -, middle drag    zoom: nearer to/farther from the look-at point\n"
	"  [ ]                        field of view 5 degrees narrower/wider (the plain\n"
	"                             camera: its rectangle 10% smaller/larger)\n"
	"  M, Shift+M                 next/previous camera model\n"
	"  L, Shift+L                 next/previous projection law (models with one)\n"
	"  P, Shift+P                 next/previous pass shown: colour, distance, depth,\n"
	"                             normal, id, position, mask\n"
	"  R                          back to the scene's camera\n"
	"  Space                      pause/resume the render; . (period) goes on by one\n"
	"                             pass, or one tile of a full-size pass\n"
	"  Ctrl+S, F12                save the view: PNG of the pass shown and the camera\n"
	"                             file (.json), sewerrt-view-NNNN in the -o folder\n"
	"  H, F1                      this list\n"
	"  Esc, Ctrl+Q                quit (or close the window)\n";

static void set_show(struct window *w, int dir)
{
	struct preview *pv = w->pv;
	pthread_mutex_lock(&pv->lock);
	pv->shown = (pv->shown + dir + NSHOWS) % NSHOWS;
	draw_image(pv);
	news(pv, "preview: showing %s", shows[pv->shown].name);
	pthread_mutex_unlock(&pv->lock);
}

static void pause_render(struct preview *pv, bool step)
{
	pthread_mutex_lock(&pv->lock);
	if (step) {
		pv->paused = true;
		pv->steps++;
	} else {
		pv->paused = !pv->paused;
		pv->steps = 0;
		if (!pv->paused)
			news(pv, "preview: resumed");
	}
	pthread_cond_broadcast(&pv->wake);
	pthread_mutex_unlock(&pv->lock);
}

/* One event; false: quit. */
static bool handle(struct window *w, const SDL_Event *ev)
{
	switch (ev->type) {
	case SDL_QUIT:
		return false;
	case SDL_MOUSEMOTION:
		if (ev->motion.state & SDL_BUTTON_LMASK) {
			w->yaw -= 0.3 * ev->motion.xrel; /* the scene follows the mouse */
			w->pitch -= 0.3 * ev->motion.yrel;
		} else if (ev->motion.state & SDL_BUTTON_RMASK) {
			w->pan_x -= 2.0 * ev->motion.xrel / w->pv->height;
			w->pan_y += 2.0 * ev->motion.yrel / w->pv->height;
		} else if (ev->motion.state & SDL_BUTTON_MMASK) {
			w->zoom *= exp(0.01 * ev->motion.yrel);
		}
		return true;
	case SDL_MOUSEWHEEL:
		w->zoom *= pow(0.9, ev->wheel.y); /* away from the user: nearer */
		return true;
	case SDL_KEYDOWN:
		break;
	default:
		return true;
	}
	SDL_Keycode key = ev->key.keysym.sym;
	bool shift = ev->key.keysym.mod & KMOD_SHIFT, ctrl = ev->key.keysym.mod & KMOD_CTRL;
	int dir = shift ? -1 : 1;
	if (ctrl) {
		if (key == SDLK_q)
			return false;
		if (key == SDLK_s)
			ask_save(w->pv);
		return true;
	}
	switch (key) {
	case SDLK_ESCAPE: return false;
	case SDLK_LEFT: w->yaw -= 5; break;
	case SDLK_RIGHT: w->yaw += 5; break;
	case SDLK_UP: w->pitch += 5; break;
	case SDLK_DOWN: w->pitch -= 5; break;
	case SDLK_a: w->pan_x -= 0.05; break;
	case SDLK_d: w->pan_x += 0.05; break;
	case SDLK_q: w->pan_y -= 0.05; break;
	case SDLK_e: w->pan_y += 0.05; break;
	case SDLK_w: w->forward += 0.1; break;
	case SDLK_s: w->forward -= 0.1; break;
	case SDLK_PLUS: case SDLK_EQUALS: case SDLK_KP_PLUS: w->zoom *= 0.9; break;
	case SDLK_MINUS: case SDLK_KP_MINUS: w->zoom /= 0.9; break;
	case SDLK_LEFTBRACKET: change_fov(w, -1); break;
	case SDLK_RIGHTBRACKET: change_fov(w, 1); break;
	case SDLK_m: next_model(w, dir); break;
	case SDLK_l: next_law(w, dir); break;
	case SDLK_p: set_show(w, dir); break;
	case SDLK_r: ask_view(w, &w->scene, "the scene's camera"); break;
	case SDLK_SPACE: pause_render(w->pv, false); break;
	case SDLK_PERIOD: pause_render(w->pv, true); break;
	case SDLK_F12: ask_save(w->pv); break;
	case SDLK_h: case SDLK_F1: fputs(controls, stdout); fflush(stdout); break;
	}
	return true;
}

/* The title: the camera, the pass shown, how far the render is. */
static void set_title(struct window *w, bool force)
{
	struct preview *pv = w->pv;
	double t = now_seconds();
	if (!force && t < w->title_at)
		return;
	char state[160];
	pthread_mutex_lock(&pv->lock);
	const char *show = shows[pv->shown].name;
	if (pv->waiting)
		snprintf(state, sizeof state, "paused at pass %d of %d (Space resumes)", pv->pass,
			 pv->passes);
	else if (pv->done)
		snprintf(state, sizeof state, "done in %.2f s", pv->seconds);
	else
		snprintf(state, sizeof state, "pass %d of %d, %d%%, %.3g rays/s", pv->pass,
			 pv->passes, pv->tiles ? 100 * pv->tiles_done / pv->tiles : 0, pv->rate);
	pthread_mutex_unlock(&pv->lock);
	char title[512];
	snprintf(title, sizeof title, "sewerrt: %s | %s | %s | H: controls", w->label, show, state);
	if (strcmp(title, w->title)) {
		SDL_SetWindowTitle(w->win, title);
		snprintf(w->title, sizeof w->title, "%s", title);
	}
	w->title_at = t + 0.25;
}

/* Shows the frame when it changed, then says what it shows. */
static void present(struct window *w, bool force)
{
	struct preview *pv = w->pv;
	char said[sizeof pv->news];
	pthread_mutex_lock(&pv->lock);
	pending_save(pv);
	bool dirty = pv->frame_dirty;
	if (dirty)
		memcpy(w->frame, pv->frame, (size_t)pv->width * pv->height * 3);
	pv->frame_dirty = false;
	memcpy(said, pv->news, pv->news_len + 1);
	pv->news_len = 0;
	pv->news[0] = '\0';
	pthread_mutex_unlock(&pv->lock);
	if (dirty)
		SDL_UpdateTexture(w->tex, NULL, w->frame, pv->width * 3);
	if (dirty || force) {
		SDL_RenderClear(w->ren);
		SDL_RenderCopy(w->ren, w->tex, NULL, NULL);
		SDL_RenderPresent(w->ren);
	}
	set_title(w, dirty || said[0]);
	if (said[0]) {
		fputs(said, stdout);
		fflush(stdout);
	}
}

/* The window: the image's size, or an integer share of it that fits the
 * screen. */
static bool open_window(struct window *w, int width, int height)
{
	SDL_SetHint(SDL_HINT_RENDER_SCALE_QUALITY, "0"); /* nearest: 1:1 is exact */
	/* Where no display can be reached SDL falls back on its offscreen
	 * driver, whose windows nobody sees. Unless SDL_VIDEODRIVER asks for
	 * a driver, only those that show a window are tried (Wayland only when
	 * WAYLAND_DISPLAY is set, or libwayland prints a complaint of its own). */
	if (!getenv("SDL_VIDEODRIVER"))
		SDL_SetHint(SDL_HINT_VIDEODRIVER,
			    getenv("WAYLAND_DISPLAY") ? "x11,wayland,kmsdrm" : "x11,kmsdrm");
	if (SDL_Init(SDL_INIT_VIDEO) != 0) {
		bool none = !getenv("DISPLAY") && !getenv("WAYLAND_DISPLAY");
		fprintf(stderr, "sewerrt: view: cannot open a window: %s%s\n", SDL_GetError(),
			none ? " (no display: DISPLAY and WAYLAND_DISPLAY are not set)" : "");
		return false;
	}
	int share = 1;
	SDL_Rect screen;
	if (SDL_GetDisplayUsableBounds(0, &screen) == 0)
		while (width / share > screen.w || height / share > screen.h)
			share++;
	w->win = SDL_CreateWindow("sewerrt", SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED,
				  width / share, height / share, 0);
	/* The window shows an image and nothing more: SDL's software renderer
	 * copies it in, exact at 1:1, onto the window's own framebuffer (X11's
	 * shared memory), with no GPU driver and its threads (Mesa's under a
	 * virtual display); SDL_RENDER_DRIVER and SDL_FRAMEBUFFER_ACCELERATION
	 * still choose otherwise. */
	SDL_SetHintWithPriority(SDL_HINT_FRAMEBUFFER_ACCELERATION, "0", SDL_HINT_DEFAULT);
	if (w->win)
		w->ren = SDL_CreateRenderer(w->win, -1, SDL_RENDERER_SOFTWARE);
	if (w->ren)
		w->tex = SDL_CreateTexture(w->ren, SDL_PIXELFORMAT_RGB24,
					   SDL_TEXTUREACCESS_STREAMING, width, height);
	if (!w->tex) {
		fprintf(stderr, "sewerrt: view: cannot open a window: %s\n", SDL_GetError());
		return false;
	}
	if (share > 1)
		fprintf(stderr, "sewerrt: view: the window shows the %d x %d image at 1/%d, to fit "
				"the screen\n", width, height, share);
	return true;
}

int preview_main(const struct options *o, struct srt_scene *scene,
		 const struct srt_camera_desc *cam, const struct srt_render_settings *st)
{
	const char *folder = o->has_output ? o->outputs[0].path : ".";
	struct stat sb;
	if (stat(folder, &sb) != 0 || !S_ISDIR(sb.st_mode)) {
		fprintf(stderr, "sewerrt: view: --output: '%s' is not a folder (the views saved "
				"go there)\n", folder);
		return 1;
	}
	struct srt_error err = {0};
	if (!srt_scene_commit(scene, &err)) {
		fprintf(stderr, "sewerrt: %s\n", err.message);
		return 1;
	}
	struct preview *pv = calloc(1, sizeof *pv);
	struct window w = {.pv = pv, .desc = *cam, .scene = *cam, .zoom = 1};
	int rc = 1;
	if (!pv || !(pv->frame = calloc((size_t)st->width * st->height, 3)) ||
	    !(w.frame = calloc((size_t)st->width * st->height, 3))) {
		fprintf(stderr, "sewerrt: view: out of memory\n");
		goto free_pv;
	}
	pv->scene = scene;
	pv->st = *st;
	pv->width = st->width;
	pv->height = st->height;
	pv->quiet = o->quiet;
	pv->folder = folder;
	pv->desc = *cam;
	pv->view = 1;
	pv->next_save = 1;
	if (!open_window(&w, st->width, st->height))
		goto close;
	pthread_mutex_init(&pv->lock, NULL);
	pthread_cond_init(&pv->wake, NULL);
	pthread_t thread;
	if (pthread_create(&thread, NULL, render_thread, pv) != 0) {
		fprintf(stderr, "sewerrt: view: cannot start the render thread\n");
		goto destroy;
	}
	if (!o->quiet)
		printf("preview: %d x %d; H or F1 in the window lists the controls\n", pv->width,
		       pv->height);
	camera_label(cam, pv->width, pv->height, w.label, sizeof w.label);
	present(&w, true);
	for (bool running = true; running;) {
		SDL_Event ev;
		/* polled, 100 times a second, for events and the frame the
		 * render thread draws. Not SDL_WaitEventTimeout: SDL 2.26 then
		 * wakes the waiting thread with an X event sent to the window,
		 * and one sent as the window closes fails (BadWindow on
		 * X_SendEvent), and Xlib's default handler ends the process
		 * with status 1 (seen under ASan, 1 run in 4 under load) */
		bool got = SDL_PollEvent(&ev);
		if (!got) {
			SDL_Delay(10);
			got = SDL_PollEvent(&ev);
		}
		bool expose = false;
		while (got && running) {
			running = handle(&w, &ev);
			expose = expose || ev.type == SDL_WINDOWEVENT;
			got = SDL_PollEvent(&ev);
		}
		if (running)
			apply_motion(&w);
		present(&w, expose);
	}
	pthread_mutex_lock(&pv->lock);
	pv->quit = true;
	pthread_cond_broadcast(&pv->wake);
	pthread_mutex_unlock(&pv->lock);
	pthread_join(thread, NULL);
	rc = 0;
destroy:
	pthread_cond_destroy(&pv->wake);
	pthread_mutex_destroy(&pv->lock);
close:
	if (w.tex)
		SDL_DestroyTexture(w.tex);
	if (w.ren)
		SDL_DestroyRenderer(w.ren);
	if (w.win)
		SDL_DestroyWindow(w.win);
	SDL_Quit();
	srt_image_destroy(pv->image);
	srt_camera_destroy(pv->camera);
free_pv:
	if (pv)
		free(pv->frame);
	free(w.frame);
	free(pv);
	return rc;
}
