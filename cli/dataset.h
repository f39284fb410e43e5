/* `sewerrt dataset`: a rig along a trajectory into one folder. */
#ifndef SEWERRT_CLI_DATASET_H
#define SEWERRT_CLI_DATASET_H

#include "options.h"
#include "spread.h"

/* The exit status: 0 done, 1 bad input or a failed write, 2 bad usage,
 * 130 stopped by a signal (every image written is complete). sp: how the
 * work is spread over processes, NULL for this one. */
int dataset_main(const struct options *o, struct cli_spread *sp);

#endif
