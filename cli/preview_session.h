/* The preview's two sides and what they share (cli/preview.c says how
 * they work together): the window on the main thread (cli/preview.c) and
 * the progressive renders on the render thread (cli/preview_render.c),
 * which share struct preview under its lock. */
#ifndef SRT_CLI_PREVIEW_SESSION_H
#define SRT_CLI_PREVIEW_SESSION_H

#include <pthread.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "sewerrt/sewerrt.h"

/* The passes P cycles through, in the order --aov names them. */
struct preview_show {
	enum srt_output_kind kind;
	const char *name;
	/* its picture is pixel by pixel (not scaled over the image's range),
	 * so a tile can be shown as soon as it is done */
	bool by_tile;
};
extern const struct preview_show shows[];
extern const int NSHOWS;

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

double now_seconds(void);
/* A line for the terminal (lock held). */
void news(struct preview *pv, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Draws the last pass done into the frame the window shows, as the pass
 * chosen (lock held). */
void draw_image(struct preview *pv);
/* The render thread's body: renders each view the window asks for until
 * it asks to quit; arg is the struct preview. */
void *render_thread(void *arg);

#endif
