/* A dataset's images written on a thread of their own (dataset.c): the
 * render of image i + 1 goes on while image i is encoded. */
#ifndef SRT_DATASET_WRITER_H
#define SRT_DATASET_WRITER_H

#include <pthread.h>
#include <stdbool.h>
#include <stddef.h>

#include "sewerrt/sewerrt.h"

#define WRITER_MAX_FILES 4
#define PATH_SIZE 4096

/* One image's files, handed to the writer: the render of image i + 1
 * goes on while image i is encoded (PNG, OpenEXR's ZIP), so the encoders
 * cost the run little beyond the render. Two slots alternate: one being
 * written, one being filled. Each image's files are one output set, all
 * or nothing. */
struct pending {
	struct srt_image *img;
	struct srt_camera *cam;
	struct srt_output out[WRITER_MAX_FILES];
	char paths[WRITER_MAX_FILES][PATH_SIZE];
	size_t n;
};

struct writer {
	pthread_t thread;
	pthread_mutex_t lock;
	pthread_cond_t changed;
	struct pending *job; /* being written, or NULL */
	bool quit, failed;
	struct srt_error err;
	double seconds;
};

/* Frees p's image and camera. */
void pending_clear(struct pending *p);
bool writer_start(struct writer *w, struct srt_error *err);
/* Waits until the writer is idle; false (with its error) once a write failed. */
bool writer_wait(struct writer *w, struct srt_error *err);
/* Hands p over, once the write before it is done; p is the writer's until
 * the next wait returns (its image and camera freed by then). */
bool writer_submit(struct writer *w, struct pending *p, struct srt_error *err);
/* Finishes the write under way and stops the thread. */
bool writer_stop(struct writer *w, struct srt_error *err);

#endif
