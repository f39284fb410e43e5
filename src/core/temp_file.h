/* Writing a file whole or not at all: into a new temporary file beside
 * it, renamed over it only once complete. */
#ifndef SRT_CORE_TEMP_FILE_H
#define SRT_CORE_TEMP_FILE_H

#include <stdio.h>

#include "sewerrt/sewerrt.h"

/* Opens a new temporary file beside path (O_EXCL: ours alone; mode 0666
 * under the umask, as any file). Its descriptor, with its malloc'd name in
 * *tmp_out; -1 with errno set on failure. */
int temp_open(const char *path, char **tmp_out);

/* Writes the content of path into a new temporary file with fn; on
 * success its name is in *tmp_out (to rename into place or unlink), on
 * failure nothing is left behind. Errors name path. */
typedef bool (*temp_write_fn)(FILE *f, const char *path, void *ctx, struct srt_error *err);
bool temp_write(const char *path, temp_write_fn fn, void *ctx, char **tmp_out,
		struct srt_error *err);

#endif
