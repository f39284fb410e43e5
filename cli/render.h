/* `sewerrt [SCENE] -o FILE`: one image. */
#ifndef SEWERRT_CLI_RENDER_H
#define SEWERRT_CLI_RENDER_H

#include "options.h"
#include "spread.h"

/* The exit status: 0 done, 1 bad input or a failed render or write, 2 bad
 * usage. sp: how the work is spread over processes, NULL for this one. */
int render_main(const struct options *o, struct cli_spread *sp);

/* The scene's warnings (a texture that fell back to its stand-in) on
 * stderr, "sewerrt: warning: ...", even with --quiet: they say the image
 * is not what the scene meant. */
void cli_say_warnings(const struct srt_scene *scene);

#endif
