/* sewerrt-mpi: the program spread over the ranks of an MPI job
 * (docs/distributed.md). `mpirun -np N build/sewerrt-mpi [options]` takes
 * the options of `sewerrt`, plus --broadcast-scene. Every rank loads the
 * scene and renders with all its threads; the work is handed out as it is
 * asked for, from one counter in rank 0's memory that every rank takes the
 * next index from (MPI-3 one-sided MPI_Fetch_and_op, so rank 0 needs no
 * thread to answer): the tiles of one image (srt_render_settings.next_tile)
 * or the images of a dataset (srt_dataset_settings.next_image). Rank 0
 * joins the tiles and writes the image; a dataset's ranks write their
 * images into the shared folder rank 0 laid out. Only the MPI standard's
 * calls: Open MPI and MPICH both build it. */
#define _GNU_SOURCE /* sched_getaffinity, CPU_COUNT */
#include <limits.h>
#include <mpi.h>
#include <pthread.h>
#include <sched.h>
#include <stdatomic.h>
#include <time.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dataset.h"
#include "options.h"
#include "render.h"
#include "spread.h"
#include "sewerrt/sewerrt.h"

#define TAG_TILE 1
#define TAG_MESSAGE 2

/* The counters in rank 0's window: the next tile, the next image. */
enum { NEXT_TILE, NEXT_IMAGE, COUNTERS };

/* What rank 0's signal handler reads (on_stop): its counters, the
 * tiles or images in all, and which. */
static long *stop_counters;
static volatile long stop_total;
static int stop_dataset;

struct mpi_run {
	MPI_Win win;
	long *counters;   /* rank 0's window memory, COUNTERS longs */
	/* the program's progress line, shown by rank 0 for the whole image */
	bool (*progress)(void *ctx, const struct srt_progress *p);
	void *progress_ctx;
	long handed;      /* the tiles handed out, as the last take saw */
	int tiles;        /* of the image being rendered */
	int *taken;       /* the tiles this rank traced, in order */
	int ntaken;
	bool broadcast;   /* --broadcast-scene */
	bool quiet;
	/* Rank 0 answers hand-outs while it renders (answer_loop). Every MPI
	 * call made while that thread runs is under this lock, so that no two
	 * threads call MPI at once (MPI_THREAD_SERIALIZED). */
	pthread_mutex_t lock;
	pthread_t answerer;
	bool answering;
	atomic_bool stop_answering;
};

static struct mpi_run *run_of(struct cli_spread *sp)
{
	return sp->ctx;
}

/* The next index of counter k, from whichever rank asks, inside the
 * passive epoch every rank opened on the window at the start
 * (MPI_Win_lock_all): one atomic and one flush a hand-out. */
static long take(struct mpi_run *m, int k)
{
	long one = 1, got = -1;
	pthread_mutex_lock(&m->lock);
	MPI_Fetch_and_op(&one, &got, MPI_LONG, 0, k, MPI_SUM, m->win);
	MPI_Win_flush(0, m->win);
	pthread_mutex_unlock(&m->lock);
	return got;
}

/* Only where the MPI library does a remote atomic itself (Open MPI's
 * shared-memory window, RDMA adapters) is a hand-out truly passive; MPICH,
 * and Open MPI over TCP or UCX, answer it only when rank 0 calls into MPI,
 * which its rendering threads do once a tile, and a dataset's main thread
 * once an image: the others would wait on rank 0's renders (measured:
 * with Open MPI's ucx window, 3 ranks took 80, 0 and 0 of 80 tiles).
 * So while rank 0 renders, a thread of its own enters MPI every
 * millisecond (MPI_Iprobe drives the progress engine) under the lock its
 * takes use: a hand-out waits a millisecond at most, beside tiles of tens
 * of milliseconds, and the wake-ups cost rank 0 nothing measurable (2
 * ranks, 1920 x 1080 at 8 samples, 5 interleaved runs: median 2.49 s
 * with it, 2.48 s without). */
static void *answer_loop(void *arg)
{
	struct mpi_run *m = arg;
	const struct timespec pause = {.tv_nsec = 1000000};
	while (!atomic_load(&m->stop_answering)) {
		int flag;
		pthread_mutex_lock(&m->lock);
		MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, MPI_STATUS_IGNORE);
		pthread_mutex_unlock(&m->lock);
		nanosleep(&pause, NULL);
	}
	return NULL;
}

/* Rank 0 of a job of more than one rank starts answering before its
 * render and stops after it, before the calls of the join. */
static void answer_start(struct cli_spread *sp)
{
	struct mpi_run *m = run_of(sp);
	if (sp->rank != 0 || sp->size < 2 || m->answering)
		return;
	atomic_store(&m->stop_answering, false);
	m->answering = pthread_create(&m->answerer, NULL, answer_loop, m) == 0;
}

static void answer_stop(struct cli_spread *sp)
{
	struct mpi_run *m = run_of(sp);
	if (!m->answering)
		return;
	atomic_store(&m->stop_answering, true);
	pthread_join(m->answerer, NULL);
	m->answering = false;
}

/* ---- agreeing, and saying the first failure once ---- */

static bool mpi_agree(struct cli_spread *sp, bool ok, bool said, struct srt_error *err)
{
	int mine = ok ? sp->size : sp->rank, first;
	MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
	if (first == sp->size)
		return true;
	if (first == 0)
		return false; /* rank 0's own failure: it says it */
	char text[sizeof err->message];
	if (sp->rank == first) {
		snprintf(text, sizeof text, "%s", said ? "failed (bad usage)" : err->message);
		MPI_Send(text, (int)sizeof text, MPI_CHAR, 0, TAG_MESSAGE, MPI_COMM_WORLD);
	} else if (sp->rank == 0) {
		MPI_Recv(text, (int)sizeof text, MPI_CHAR, first, TAG_MESSAGE, MPI_COMM_WORLD,
			 MPI_STATUS_IGNORE);
		text[sizeof text - 1] = '\0';
		*err = (struct srt_error){.code = SRT_ERR_STATE};
		snprintf(err->message, sizeof err->message, "rank %d: %.900s", first, text);
	}
	return false;
}

static bool mpi_same(struct cli_spread *sp, uint64_t print, struct srt_error *err)
{
	uint64_t lo, hi;
	MPI_Allreduce(&print, &lo, 1, MPI_UINT64_T, MPI_MIN, MPI_COMM_WORLD);
	MPI_Allreduce(&print, &hi, 1, MPI_UINT64_T, MPI_MAX, MPI_COMM_WORLD);
	if (lo == hi)
		return true;
	if (sp->rank != 0)
		return false; /* rank 0 says it */
	*err = (struct srt_error){.code = SRT_ERR_INVALID};
	snprintf(err->message, sizeof err->message,
		 "the ranks would render different images (their settings, cameras or scenes "
		 "differ): give every rank the same scene and options");
	return false;
}

/* ---- the scene ---- */

/* Rank 0 reads the scene file and sends its bytes; every rank parses
 * them, with the file's folder for the paths it names (its meshes must
 * still be there for each rank). */
static struct srt_scene *mpi_load_scene(struct cli_spread *sp, const char *path,
					struct srt_error *err)
{
	if (!run_of(sp)->broadcast)
		return srt_scene_load_file(path, err);
	long len = -1;
	char *text = NULL;
	if (sp->rank == 0) {
		FILE *f = fopen(path, "rb");
		/* the loader's own limit refuses what is too large; this one
		 * keeps the length an int for MPI_Bcast */
		if (f && fseek(f, 0, SEEK_END) == 0 && (len = ftell(f)) >= 0 && len < INT_MAX &&
		    fseek(f, 0, SEEK_SET) == 0 && (text = malloc((size_t)len + 1)) &&
		    fread(text, 1, (size_t)len, f) == (size_t)len) {
			text[len] = '\0';
		} else {
			free(text);
			text = NULL;
			len = -1;
		}
		if (f)
			fclose(f);
	}
	MPI_Bcast(&len, 1, MPI_LONG, 0, MPI_COMM_WORLD);
	if (len < 0) {
		/* rank 0 says why in the loader's words (it fails as the read
		 * did); the others, that it could not */
		struct srt_scene *s = sp->rank == 0 ? srt_scene_load_file(path, err) : NULL;
		if (s || sp->rank != 0) {
			srt_scene_destroy(s);
			*err = (struct srt_error){.code = SRT_ERR_IO};
			snprintf(err->message, sizeof err->message, "%s: rank 0 could not read it "
				 "to send", path);
		}
		return NULL;
	}
	if (sp->rank != 0)
		text = malloc((size_t)len + 1);
	/* the bytes go out only when every rank has room for them */
	int room = text != NULL, all;
	MPI_Allreduce(&room, &all, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
	if (!all) {
		free(text);
		*err = (struct srt_error){.code = SRT_ERR_NOMEM};
		snprintf(err->message, sizeof err->message, "%s: out of memory for its %ld bytes%s",
			 path, len, room ? " on another rank" : "");
		return NULL;
	}
	MPI_Bcast(text, (int)len, MPI_CHAR, 0, MPI_COMM_WORLD);
	text[len] = '\0';
	char dir[4096];
	snprintf(dir, sizeof dir, "%s", path);
	char *slash = strrchr(dir, '/');
	if (slash)
		*slash = '\0';
	else
		snprintf(dir, sizeof dir, ".");
	struct srt_scene *scene = srt_scene_load_json(text, (size_t)len, path, dir, err);
	free(text);
	return scene;
}

/* Rank 0's description of what the dataset is made of, for every rank
 * that was sent the scene: the others may not read its file, which
 * dataset.json names with its checksum. */
static void mpi_share_source(struct cli_spread *sp, char *text, size_t size)
{
	char *sent = malloc(size);
	int room = sent != NULL, all;
	MPI_Allreduce(&room, &all, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
	if (all) {
		if (sp->rank == 0)
			memcpy(sent, text, size);
		MPI_Bcast(sent, (int)size, MPI_CHAR, 0, MPI_COMM_WORLD);
		if (run_of(sp)->broadcast) {
			memcpy(text, sent, size);
			text[size - 1] = '\0';
		}
	}
	free(sent);
}

/* ---- one image: tiles ---- */

static int next_tile(void *ctx)
{
	struct cli_spread *sp = ctx;
	struct mpi_run *m = run_of(sp);
	long t = take(m, NEXT_TILE);
	m->handed = t + 1;
	if (t < 0 || t >= m->tiles)
		return -1;
	m->taken[m->ntaken++] = (int)t;
	return (int)t;
}

/* Rank 0's line for the whole job: the tiles handed out (which run ahead
 * of those finished by a tile a rendering thread), rank 0's rays. */
static bool whole_progress(void *ctx, const struct srt_progress *p)
{
	struct mpi_run *m = run_of(ctx);
	struct srt_progress all = *p;
	long handed = m->handed < m->tiles ? m->handed : m->tiles;
	if (p->tiles_done < p->tiles)
		all.tiles_done = handed < m->tiles ? (int)handed : m->tiles - 1;
	return m->progress(m->progress_ctx, &all);
}

static void mpi_tiles(struct cli_spread *sp, struct srt_render_settings *st)
{
	struct mpi_run *m = run_of(sp);
	m->tiles = srt_render_tile_count(st->width, st->height);
	stop_total = m->tiles;
	m->taken = calloc((size_t)m->tiles + 1, sizeof *m->taken);
	m->ntaken = 0;
	/* without its list a rank traces every tile, and the join fails it */
	st->next_tile = m->taken ? next_tile : NULL;
	st->tile_ctx = sp;
	if (st->progress) {
		m->progress = st->progress;
		m->progress_ctx = st->progress_ctx;
		st->progress = whole_progress;
		st->progress_ctx = sp;
	}
	answer_start(sp); /* the join stops it */
}

/* Sums, and the slowest rank's seconds. */
static void sum_stats(struct srt_render_stats *s)
{
	uint64_t v[5] = {s->primary_rays, s->secondary_rays, s->shadow_rays, s->pixels_traced,
			 s->pixels_with_ray};
	uint64_t sum[5];
	double secs;
	MPI_Allreduce(v, sum, 5, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
	MPI_Allreduce(&s->seconds, &secs, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
	*s = (struct srt_render_stats){.primary_rays = sum[0], .secondary_rays = sum[1],
				       .shadow_rays = sum[2], .pixels_traced = sum[3],
				       .pixels_with_ray = sum[4], .seconds = secs};
}

/* How the work went round: each rank's count, on stdout. */
static void say_shares(struct cli_spread *sp, long mine, const char *what)
{
	long *all = sp->rank == 0 ? calloc((size_t)sp->size, sizeof *all) : NULL;
	MPI_Gather(&mine, 1, MPI_LONG, all, 1, MPI_LONG, 0, MPI_COMM_WORLD);
	if (all && !run_of(sp)->quiet) {
		printf("sewerrt-mpi: %d ranks, %s each:", sp->size, what);
		for (int r = 0; r < sp->size; r++)
			printf(" %ld", all[r]);
		printf("\n");
	}
	free(all);
}

/* Rank 0 learns how many tiles each rank sends, and receives every one
 * of them even after a failure, so that no rank is left blocked in a send
 * while rank 0 waits in the agreement after it. */
static bool exchange_tiles(struct cli_spread *sp, struct srt_image *img, struct srt_error *err)
{
	struct mpi_run *m = run_of(sp);
	int w = srt_image_width(img), h = srt_image_height(img);
	/* the ranks' images must match for their tiles to fit (mpirun's
	 * "A : B" form can give ranks other options) */
	long shape[3] = {w, h, (long)srt_image_aovs(img)}, lo[3], hi[3];
	MPI_Allreduce(shape, lo, 3, MPI_LONG, MPI_MIN, MPI_COMM_WORLD);
	MPI_Allreduce(shape, hi, 3, MPI_LONG, MPI_MAX, MPI_COMM_WORLD);
	if (memcmp(lo, hi, sizeof lo)) {
		*err = (struct srt_error){.code = SRT_ERR_INVALID};
		snprintf(err->message, sizeof err->message, "the ranks rendered different images "
			 "(size or ground truth): give every rank the same options");
		return false;
	}
	/* tile 0 is the largest: one buffer holds any tile */
	size_t most = srt_image_pack_size(img, srt_render_tile(w, h, 0));
	void *buf = malloc(most);
	if (!mpi_agree(sp, buf != NULL, false, err)) {
		free(buf);
		return false;
	}
	long mine = m->ntaken, *counts = sp->rank == 0 ? calloc((size_t)sp->size, sizeof *counts)
						       : NULL;
	bool ok = sp->rank != 0 || counts;
	MPI_Gather(&mine, 1, MPI_LONG, counts, 1, MPI_LONG, 0, MPI_COMM_WORLD);
	if (sp->rank != 0) {
		/* a tile that cannot be packed goes as an empty message, which
		 * fails the join but keeps rank 0's count */
		for (int k = 0; k < m->ntaken; k++) {
			struct srt_rect r = srt_render_tile(w, h, m->taken[k]);
			size_t n = srt_image_pack_size(img, r);
			bool packed = ok && srt_image_pack(img, r, buf, most, err);
			ok = ok && packed;
			MPI_Send(buf, packed ? (int)n : 0, MPI_BYTE, 0, TAG_TILE, MPI_COMM_WORLD);
		}
	} else if (counts) {
		long total = 0;
		for (int r = 0; r < sp->size; r++)
			total += counts[r];
		if (total != m->tiles) {
			*err = (struct srt_error){.code = SRT_ERR_STATE};
			snprintf(err->message, sizeof err->message, "rank 0: %ld tiles traced in "
				 "all, of the image's %d", total, m->tiles);
			ok = false;
		}
		for (long k = counts[0]; k < total; k++) {
			MPI_Status status;
			int n = 0;
			MPI_Recv(buf, (int)most, MPI_BYTE, MPI_ANY_SOURCE, TAG_TILE, MPI_COMM_WORLD,
				 &status);
			MPI_Get_count(&status, MPI_BYTE, &n);
			if (ok && n == 0) {
				*err = (struct srt_error){.code = SRT_ERR_STATE};
				snprintf(err->message, sizeof err->message, "rank %d could not pack "
					 "a tile", status.MPI_SOURCE);
				ok = false;
			}
			ok = ok && srt_image_unpack(img, buf, (size_t)n, err);
		}
	}
	free(counts);
	free(buf);
	return ok;
}

static bool mpi_join(struct cli_spread *sp, struct srt_image *img, bool rendered,
		     struct srt_render_stats *stats, struct srt_error *err)
{
	struct mpi_run *m = run_of(sp);
	answer_stop(sp);
	bool ok = mpi_agree(sp, rendered && m->taken, false, err);
	if (ok) {
		sum_stats(stats);
		ok = exchange_tiles(sp, img, err);
		/* a rank that could not send, or rank 0 that could not take a
		 * tile, fails them all */
		ok = mpi_agree(sp, ok, false, err);
		/* the last call, which rank 0's own tiles did not make: it
		 * clears the line for the summary */
		if (m->progress)
			m->progress(m->progress_ctx, &(struct srt_progress){
				.tiles_done = m->tiles, .tiles = m->tiles,
				.rays = stats->primary_rays + stats->secondary_rays +
					stats->shadow_rays, .seconds = stats->seconds});
		say_shares(sp, m->ntaken, "tiles");
	}
	free(m->taken);
	m->taken = NULL;
	return ok;
}

/* ---- a dataset: images ---- */

static long next_image(void *ctx)
{
	struct cli_spread *sp = ctx;
	stop_total = (long)sp->images;
	answer_start(sp); /* the first take starts it; the join stops it */
	long k = take(run_of(ctx), NEXT_IMAGE);
	sp->handed = k + 1;
	return k;
}

static bool mpi_join_dataset(struct cli_spread *sp, bool ok, struct srt_dataset_stats *s,
			     struct srt_error *err)
{
	answer_stop(sp);
	if (!mpi_agree(sp, ok, false, err))
		return false;
	long mine = (long)(s->images_rendered + s->images_kept);
	unsigned long long v[3] = {s->images_rendered, s->images_kept,
				   (unsigned long long)s->rays};
	unsigned long long sum[3];
	double t[3] = {s->seconds, s->render_seconds, s->write_seconds}, tmax[3];
	MPI_Allreduce(v, sum, 3, MPI_UNSIGNED_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
	MPI_Allreduce(t, tmax, 3, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
	s->images_rendered = sum[0];
	s->images_kept = sum[1];
	s->rays = sum[2];
	s->seconds = tmax[0];
	s->render_seconds = tmax[1];
	s->write_seconds = tmax[2];
	say_shares(sp, mine, "images");
	return true;
}

/* ---- a rank that ends ---- */

/* When a rank dies, mpirun names it and stops the others (SIGTERM, then
 * SIGKILL). Rank 0 then says what is lost from what its counters hold:
 * nothing is written of an image whose tiles are not all joined, and a
 * dataset's images written are complete (each is renamed into place whole)
 * while those in flight are not. Only async-signal-safe calls here. */

static size_t put(char *at, const char *s)
{
	size_t n = strlen(s);
	memcpy(at, s, n);
	return n;
}

static size_t put_long(char *at, long v)
{
	char digits[24];
	int n = 0;
	do
		digits[n++] = (char)('0' + v % 10);
	while ((v /= 10) > 0 && n < 23);
	for (int k = 0; k < n; k++)
		at[k] = digits[n - 1 - k];
	return (size_t)n;
}

static void on_stop(int sig)
{
	char msg[512];
	size_t n = put(msg, "sewerrt-mpi: rank 0: the job was stopped (mpirun names the rank "
			    "that ended): ");
	long handed = stop_counters ? stop_counters[stop_dataset ? NEXT_IMAGE : NEXT_TILE] : 0;
	if (handed > stop_total)
		handed = stop_total;
	if (stop_dataset) {
		n += put(msg + n, "of ");
		n += put_long(msg + n, stop_total);
		n += put(msg + n, " images ");
		n += put_long(msg + n, handed);
		n += put(msg + n, " were handed out; each image written is complete, those in "
				  "flight are lost; run again with --resume for them and the rest\n");
	} else {
		n += put(msg + n, "the image is not written (");
		n += put_long(msg + n, handed);
		n += put(msg + n, " of its ");
		n += put_long(msg + n, stop_total);
		n += put(msg + n, " tiles handed out, not joined)\n");
	}
	if (write(STDERR_FILENO, msg, n) < 0) {
		/* nothing more to be done */
	}
	/* mpirun forwards a rank's output from a pipe while it ends the job:
	 * staying a moment (it sends SIGKILL a second after SIGTERM) lets
	 * it read the line before the pipe closes */
	const struct timespec moment = {.tv_nsec = 300000000};
	nanosleep(&moment, NULL);
	_exit(128 + sig);
}

/* ---- the program ---- */

/* Takes --broadcast-scene out of argv (the one option of its own). */
static bool take_broadcast(int *argc, char **argv)
{
	bool found = false;
	int k = 1, out = 1;
	for (; k < *argc && strcmp(argv[k], "--"); k++) {
		if (!strcmp(argv[k], "--broadcast-scene"))
			found = true;
		else
			argv[out++] = argv[k];
	}
	/* "--" and what follows it (a scene path that starts with '-') */
	for (; k < *argc; k++)
		argv[out++] = argv[k];
	for (k = out; k < *argc; k++)
		argv[k] = NULL;
	*argc = out;
	return found;
}

int main(int argc, char **argv)
{
	int provided = 0;
	/* the render's worker threads take tiles one at a time, under the
	 * render's lock, while the main thread waits in srt_render */
	if (MPI_Init_thread(&argc, &argv, MPI_THREAD_SERIALIZED, &provided) != MPI_SUCCESS) {
		fprintf(stderr, "sewerrt-mpi: MPI_Init_thread failed\n");
		return 1;
	}
	struct cli_spread sp = {0};
	MPI_Comm_rank(MPI_COMM_WORLD, &sp.rank);
	MPI_Comm_size(MPI_COMM_WORLD, &sp.size);
	if (provided < MPI_THREAD_SERIALIZED) {
		if (sp.rank == 0)
			fprintf(stderr, "sewerrt-mpi: this MPI library offers no "
					"MPI_THREAD_SERIALIZED, which the threaded ranks need\n");
		MPI_Finalize();
		return 1;
	}
	struct mpi_run m = {.broadcast = take_broadcast(&argc, argv)};
	/* rank 0's choice for all: the scene's collectives must match */
	int broadcast = m.broadcast;
	MPI_Bcast(&broadcast, 1, MPI_INT, 0, MPI_COMM_WORLD);
	m.broadcast = broadcast;
	/* every rank parses the same arguments: rank 0 alone speaks */
	if (sp.rank != 0) {
		if (!freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr))
			return 1;
	}
	struct options o;
	int rc = options_parse(argc, argv, &o), worst;
	if (!rc && o.preview) {
		fprintf(stderr, "sewerrt-mpi: the preview window is for one process: "
				"`sewerrt view`\n");
		rc = 2;
	}
	/* the ranks' arguments may differ (mpirun's "A : B" form): all go on,
	 * or none, before the first collective that needs them all */
	MPI_Allreduce(&rc, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
	if (worst) {
		if (sp.rank == 0 && !rc)
			fprintf(stderr, "sewerrt-mpi: another rank's arguments were refused "
					"(give every rank the same options)\n");
		MPI_Finalize();
		return worst == 1 ? 0 : 2;
	}
	/* all the cores this rank is given, not the machine's: a rank bound
	 * to some cores (mpirun's --map-by, Slurm's --cpus-per-task) would
	 * otherwise crowd its threads onto them */
	cpu_set_t cpus;
	if (o.threads < 0 && sched_getaffinity(0, sizeof cpus, &cpus) == 0 && CPU_COUNT(&cpus) > 0)
		o.threads = CPU_COUNT(&cpus);
	MPI_Aint bytes = sp.rank == 0 ? (MPI_Aint)(COUNTERS * sizeof(long)) : 0;
	MPI_Win_allocate(bytes, sizeof(long), MPI_INFO_NULL, MPI_COMM_WORLD, &m.counters, &m.win);
	if (sp.rank == 0) {
		MPI_Win_lock(MPI_LOCK_EXCLUSIVE, 0, 0, m.win);
		for (int k = 0; k < COUNTERS; k++)
			m.counters[k] = 0;
		MPI_Win_unlock(0, m.win);
	}
	MPI_Barrier(MPI_COMM_WORLD);
	/* one shared epoch for the whole run: a hand-out is then an atomic
	 * and a flush, not a lock and an unlock (MPI-3, section 11.5.3) */
	MPI_Win_lock_all(MPI_MODE_NOCHECK, m.win);
	pthread_mutex_init(&m.lock, NULL);
	sp = (struct cli_spread){
		.rank = sp.rank,
		.size = sp.size,
		.load_scene = mpi_load_scene,
		.agree = mpi_agree,
		.same = mpi_same,
		.tiles = mpi_tiles,
		.join = mpi_join,
		.next_image = next_image,
		.join_dataset = mpi_join_dataset,
		.share_source = mpi_share_source,
		.ctx = &m,
	};
	m.quiet = o.quiet;
	struct sigaction sa = {.sa_handler = on_stop};
	sigemptyset(&sa.sa_mask);
	stop_counters = sp.rank == 0 ? m.counters : NULL;
	stop_dataset = o.dataset;
	sigaction(SIGINT, &sa, NULL);
	sigaction(SIGTERM, &sa, NULL);
	sigaction(SIGHUP, &sa, NULL);
	rc = o.dataset ? dataset_main(&o, &sp) : render_main(&o, &sp);
	/* one status for the job: the worst */
	MPI_Allreduce(&rc, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
	/* the job's outcome is known: mpirun stopping this rank now (another
	 * exited non-zero first) must not find on_stop reading a freed window
	 * or saying that work was lost */
	sa.sa_handler = SIG_DFL;
	sigaction(SIGINT, &sa, NULL);
	sigaction(SIGTERM, &sa, NULL);
	sigaction(SIGHUP, &sa, NULL);
	stop_counters = NULL;
	answer_stop(&sp); /* a run that failed before its join */
	MPI_Win_unlock_all(m.win);
	MPI_Win_free(&m.win);
	pthread_mutex_destroy(&m.lock);
	MPI_Finalize();
	return worst;
}
