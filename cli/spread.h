/* How the program's work is spread over processes (docs/distributed.md):
 * the single-process program passes NULL; the MPI driver (mpi.c) fills
 * this in for its ranks. Every rank runs the same steps in the same order,
 * so each hook is called by every rank at the same point. */
#ifndef SEWERRT_CLI_SPREAD_H
#define SEWERRT_CLI_SPREAD_H

#include <stdbool.h>
#include <stdint.h>

#include "sewerrt/sewerrt.h"

struct cli_spread {
	int rank, size;
	/* The scene file: read by every rank from its path, or read by rank 0
	 * and sent to the others (--broadcast-scene). */
	struct srt_scene *(*load_scene)(struct cli_spread *sp, const char *path,
					struct srt_error *err);
	/* Every rank says whether it is ready, and all learn whether all
	 * are: false on every rank when any is not, rank 0's *err then
	 * naming the first rank that failed and its message (said = true
	 * when a rank's failure was printed, not in err). */
	bool (*agree)(struct cli_spread *sp, bool ok, bool said, struct srt_error *err);
	/* Every rank renders the same image: false on every rank when the
	 * ranks' prints (of their settings, camera and scene) differ, rank
	 * 0's *err saying so. */
	bool (*same)(struct cli_spread *sp, uint64_t print, struct srt_error *err);
	/* Sets the render's tile hand-out (srt_render_settings.next_tile). */
	void (*tiles)(struct cli_spread *sp, struct srt_render_settings *st);
	/* After the render: rank 0's img receives every other rank's tiles,
	 * stats become the sums over the ranks. Every rank returns whether
	 * all rendered and joined. */
	bool (*join)(struct cli_spread *sp, struct srt_image *img, bool rendered,
		     struct srt_render_stats *stats, struct srt_error *err);
	/* Datasets: the image hand-out (srt_dataset_settings.next_image) and
	 * the stats summed at the end, like join. */
	long (*next_image)(void *sp);
	bool (*join_dataset)(struct cli_spread *sp, bool ok, struct srt_dataset_stats *stats,
			     struct srt_error *err);
	/* Datasets: rank 0's text of what the dataset is made of (the
	 * scene's checksum) replaces this rank's when the scene was sent
	 * to it (a rank that cannot read the file would describe another
	 * dataset). */
	void (*share_source)(struct cli_spread *sp, char *text, size_t size);
	size_t images; /* a dataset's images in all, once rank 0 laid it out */
	long handed;   /* images handed out, as this rank's last hand-out saw */
	void *ctx;     /* the driver's own */
};

#endif
