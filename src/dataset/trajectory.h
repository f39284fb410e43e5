/* What the trajectory's reader (trajectory.c) and its generators
 * (trajectory_gen.c) share: the opaque struct srt_trajectory is
 * trajectory.c's; a new one, and appending a pose to it. */
#ifndef SRT_DATASET_TRAJECTORY_H
#define SRT_DATASET_TRAJECTORY_H

#include <stdbool.h>
#include <stddef.h>

#include "sewerrt/sewerrt.h"

/* what a generator makes, and a file holds */
#define TRAJECTORY_MAX_POSES 10000000
/* a time stamp's text: TUM's "1305031102.175304", EuRoC's 19 digits */
#define TRAJECTORY_MAX_STAMP 40

struct srt_trajectory *trajectory_new(struct srt_error *err);
/* Appends a pose at seconds, its stamp the stamp_len bytes of stamp, read
 * from line (0: generated); false when out of memory. */
bool trajectory_append(struct srt_trajectory *t, double seconds, const char *stamp,
		       size_t stamp_len, struct srt_pose pose, int line);

#endif
