/* The dataset's writer thread (writer.h): one job at a time, each image's
 * files one output set of srt_write_outputs, all or nothing. */
#include <signal.h>
#include <string.h>
#include <time.h>

#include "core/clock.h"
#include "core/error.h"
#include "dataset/writer.h"
#include "image/image_impl.h"

void pending_clear(struct pending *p)
{
	srt_image_destroy(p->img);
	srt_camera_destroy(p->cam);
	p->img = NULL;
	p->cam = NULL;
}

static void *writer_main(void *arg)
{
	struct writer *w = arg;
	pthread_mutex_lock(&w->lock);
	for (;;) {
		while (!w->job && !w->quit)
			pthread_cond_wait(&w->changed, &w->lock);
		if (!w->job)
			break;
		struct pending *p = w->job;
		bool skip = w->failed; /* after a failure, nothing more */
		pthread_mutex_unlock(&w->lock);
		/* written beside the next frame's render, which has the CPUs:
		 * the PNG encoder on this thread alone (image/png_writer.c) */
		p->img->threads = 1;
		struct srt_error e = {0};
		double t0 = clock_seconds();
		/* the run removed the folders' stale temporaries once, at its start:
		 * a scan of a folder of 10^5 frames a write would make the run
		 * quadratic */
		bool ok = skip || srt_write_outputs_flags(p->img, p->cam, p->out, p->n,
							  SRT_WRITE_KEEP_STALE, &e);
		double dt = clock_seconds() - t0;
		pending_clear(p);
		pthread_mutex_lock(&w->lock);
		w->seconds += dt;
		if (!ok && !w->failed) {
			w->failed = true;
			w->err = e;
		}
		w->job = NULL;
		pthread_cond_broadcast(&w->changed);
	}
	pthread_mutex_unlock(&w->lock);
	return NULL;
}

bool writer_wait(struct writer *w, struct srt_error *err)
{
	pthread_mutex_lock(&w->lock);
	while (w->job)
		pthread_cond_wait(&w->changed, &w->lock);
	bool ok = !w->failed;
	if (!ok && err)
		*err = w->err;
	pthread_mutex_unlock(&w->lock);
	return ok;
}

bool writer_submit(struct writer *w, struct pending *p, struct srt_error *err)
{
	if (!writer_wait(w, err)) {
		pending_clear(p);
		return false;
	}
	pthread_mutex_lock(&w->lock);
	w->job = p;
	pthread_cond_broadcast(&w->changed);
	pthread_mutex_unlock(&w->lock);
	return true;
}

bool writer_start(struct writer *w, struct srt_error *err)
{
	*w = (struct writer){0};
	pthread_mutex_init(&w->lock, NULL);
	pthread_cond_init(&w->changed, NULL);
	/* the thread takes no signal: they go to the caller's threads, and a
	 * write is never interrupted halfway (EINTR) on their account */
	sigset_t all, old;
	sigfillset(&all);
	pthread_sigmask(SIG_BLOCK, &all, &old);
	int failed = pthread_create(&w->thread, NULL, writer_main, w);
	pthread_sigmask(SIG_SETMASK, &old, NULL);
	if (failed) {
		pthread_mutex_destroy(&w->lock);
		pthread_cond_destroy(&w->changed);
		return error_fail(err, SRT_ERR_NOMEM, "dataset: cannot start the writer thread");
	}
	return true;
}

bool writer_stop(struct writer *w, struct srt_error *err)
{
	bool ok = writer_wait(w, err);
	pthread_mutex_lock(&w->lock);
	w->quit = true;
	pthread_cond_broadcast(&w->changed);
	pthread_mutex_unlock(&w->lock);
	pthread_join(w->thread, NULL);
	pthread_mutex_destroy(&w->lock);
	pthread_cond_destroy(&w->changed);
	return ok;
}

