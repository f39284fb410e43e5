/* The preview window (docs/preview.md), as POV-Ray's +D display and a 3-D
 * program's viewport: the image fills in coarse first (1/8, 1/4, 1/2 of
 * the size, each pass shown scaled up as soon as it is done), then at full
 * size with the scene's settings, tile by tile; the mouse and keys move the
 * camera, switch its model and law, its field of view and the pass shown,
 * and save the view with its camera file.
 *
 * Threads: the window's events on the main thread (SDL wants its video
 * calls there; this file); srt_render on one render thread, with its own
 * workers (cli/preview_render.c).
 * They share struct preview under its lock: the window asks for a view
 * (a camera description and a number that rises with each change); the
 * render thread gives back the frame to show and what to say about it. A
 * progress callback that finds the number changed returns false, which
 * cancels the render in flight; the next view starts from the coarse pass.
 *
 * The public API alone (include/sewerrt/sewerrt.h), as all of cli/. */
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
#include "preview_session.h"
#include "sdl_api.h"
#include "view_camera.h"

/* SDL2, loaded when the first window opens (cli/sdl_api.h) */
static const struct sdl_api *sdl;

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
		sdl->SetWindowTitle(w->win, title);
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
		sdl->UpdateTexture(w->tex, NULL, w->frame, pv->width * 3);
	if (dirty || force) {
		sdl->RenderClear(w->ren);
		sdl->RenderCopy(w->ren, w->tex, NULL, NULL);
		sdl->RenderPresent(w->ren);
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
	char why[512];
	if (!(sdl = sdl_api_load(why, sizeof why))) {
		fprintf(stderr, "sewerrt: view: cannot open a window: %s\n", why);
		return false;
	}
	sdl->SetHint(SDL_HINT_RENDER_SCALE_QUALITY, "0"); /* nearest: 1:1 is exact */
	/* Where no display can be reached SDL falls back on its offscreen
	 * driver, whose windows nobody sees. Unless SDL_VIDEODRIVER asks for
	 * a driver, only those that show a window are tried (Wayland only when
	 * WAYLAND_DISPLAY is set, or libwayland prints a complaint of its own). */
	if (!getenv("SDL_VIDEODRIVER"))
		sdl->SetHint(SDL_HINT_VIDEODRIVER,
			    getenv("WAYLAND_DISPLAY") ? "x11,wayland,kmsdrm" : "x11,kmsdrm");
	if (sdl->Init(SDL_INIT_VIDEO) != 0) {
		bool none = !getenv("DISPLAY") && !getenv("WAYLAND_DISPLAY");
		fprintf(stderr, "sewerrt: view: cannot open a window: %s%s\n", sdl->GetError(),
			none ? " (no display: DISPLAY and WAYLAND_DISPLAY are not set)" : "");
		return false;
	}
	int share = 1;
	SDL_Rect screen;
	if (sdl->GetDisplayUsableBounds(0, &screen) == 0)
		while (width / share > screen.w || height / share > screen.h)
			share++;
	w->win = sdl->CreateWindow("sewerrt", SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED,
				  width / share, height / share, 0);
	/* The window shows an image and nothing more: SDL's software renderer
	 * copies it in, exact at 1:1, onto the window's own framebuffer (X11's
	 * shared memory), with no GPU driver and its threads (Mesa's under a
	 * virtual display); SDL_RENDER_DRIVER and SDL_FRAMEBUFFER_ACCELERATION
	 * still choose otherwise. */
	sdl->SetHintWithPriority(SDL_HINT_FRAMEBUFFER_ACCELERATION, "0", SDL_HINT_DEFAULT);
	if (w->win)
		w->ren = sdl->CreateRenderer(w->win, -1, SDL_RENDERER_SOFTWARE);
	if (w->ren)
		w->tex = sdl->CreateTexture(w->ren, SDL_PIXELFORMAT_RGB24,
					   SDL_TEXTUREACCESS_STREAMING, width, height);
	if (!w->tex) {
		fprintf(stderr, "sewerrt: view: cannot open a window: %s\n", sdl->GetError());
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
		bool got = sdl->PollEvent(&ev);
		if (!got) {
			sdl->Delay(10);
			got = sdl->PollEvent(&ev);
		}
		bool expose = false;
		while (got && running) {
			running = handle(&w, &ev);
			expose = expose || ev.type == SDL_WINDOWEVENT;
			got = sdl->PollEvent(&ev);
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
		sdl->DestroyTexture(w.tex);
	if (w.ren)
		sdl->DestroyRenderer(w.ren);
	if (w.win)
		sdl->DestroyWindow(w.win);
	if (sdl)
		sdl->Quit();
	srt_image_destroy(pv->image);
	srt_camera_destroy(pv->camera);
free_pv:
	if (pv)
		free(pv->frame);
	free(w.frame);
	free(pv);
	return rc;
}
