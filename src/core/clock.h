/* Seconds on the monotonic clock: for durations and deadlines, which a
 * change of the wall clock must not move. */
#ifndef SRT_CORE_CLOCK_H
#define SRT_CORE_CLOCK_H

#include <time.h>

static inline double clock_seconds(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

#endif
