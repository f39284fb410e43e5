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
/* The same with the temporary beside target (path's resolved file);
 * errors still name path. */
bool temp_write_to(const char *path, const char *target, temp_write_fn fn, void *ctx,
		   char **tmp_out, struct srt_error *err);

/* One file of a set written all or nothing: its path and the function
 * that writes its content. */
struct temp_output {
	const char *path;
	temp_write_fn fn;
	void *ctx;
};

/* The file that writing path replaces, as cp sees it: path with its
 * symbolic links followed (a relative link from the link's folder, at
 * most 40 of them), which may not exist yet; malloc'd into *target.
 * Refuses (naming path) a loop of links, a folder, and anything but a
 * regular file: a device, FIFO or socket would be replaced by the rename
 * (a write through it is not all or nothing), so an output is a file. */
bool temp_resolve(const char *path, char **target, struct srt_error *err);

/* Could path be written by temp_write_all? Resolves it, refuses a
 * read-only file unless force, removes stale temporaries beside it, and
 * checks that a file can be created in its folder without creating a
 * named one: an O_TMPFILE file (unnamed: nothing to leave behind, whatever
 * signal comes) where the system has them, else access(W_OK | X_OK) on
 * the folder. */
bool temp_check(const char *path, bool force, struct srt_error *err);

/* Removes the temporaries TARGET.tmp-PID-N of processes that no longer
 * run (kill(PID, 0) gives ESRCH) from target's folder: what SIGKILL or a
 * power cut left mid-write. Temporaries of live processes, this one's
 * among them, and other names are left alone. The count removed. */
size_t temp_remove_stale(const char *target);
/* The same for every name in folder dir: for a caller that writes many
 * files there (a dataset), once, instead of a scan of the folder a file. */
size_t temp_remove_stale_in(const char *dir);

/* Writes each of the n files to a temporary beside it (beside the target
 * of a symbolic link; temp_resolve), and only when all are written renames
 * them into place, keeping the permission bits of a file replaced: a failed write leaves no partial
 * file and replaces none. (A rename that fails after an earlier one
 * succeeded, which takes a change to the folders meanwhile, leaves the
 * earlier files in place.) The one write-then-rename step of the
 * library: images, ground truth and camera files go through it. */
bool temp_write_all(const struct temp_output *files, size_t n, struct srt_error *err);
/* The same; force: replace read-only files too (temp_check). */
/* flags of temp_write_all_flags */
#define TEMP_FORCE 1u      /* replace read-only files too */
#define TEMP_KEEP_STALE 2u /* no scan for stale temporaries (the caller made it) */
bool temp_write_all_flags(const struct temp_output *files, size_t n, unsigned flags,
			  struct srt_error *err);

#endif
