/* --corners and --target-yaml (cli/corners.c). */
#ifndef SEWERRT_CLI_CORNERS_H
#define SEWERRT_CLI_CORNERS_H

#include <stdbool.h>
#include <stddef.h>

#include "options.h"
#include "sewerrt/sewerrt.h"

#define CORNER_MAX_FILES 65

struct corner_file {
	char *path, *tmp; /* tmp: the temporary written, until renamed */
	char *text;
	size_t len;
};

struct corner_files {
	struct corner_file files[CORNER_MAX_FILES];
	size_t n;
};

/* The texts of the files o asks for, from the committed scene and the
 * image's camera; false (said) when there is no target to write. */
bool corners_prepare(const struct options *o, const struct srt_scene *scene,
		     const struct srt_camera *cam, struct corner_files *cf);
/* Each into a new temporary beside its file; false (said) on failure. */
bool corners_write_temps(struct corner_files *cf);
/* Renames the temporaries into place and frees all. */
bool corners_commit(struct corner_files *cf);
/* Removes the temporaries and frees all. */
void corners_discard(struct corner_files *cf);

#endif
