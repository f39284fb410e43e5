/* Checks on input files before they are read: that a path names a regular
 * file (a FIFO would block, a device never end) of sane size, and that a
 * mesh file's header does not promise more data than the file holds
 * (assimp allocates what a header claims before it reads); and reading
 * a whole text file once checked (scene, rig and trajectory files). */
#ifndef SRT_LOAD_FILE_CHECK_H
#define SRT_LOAD_FILE_CHECK_H

#include <stddef.h>

#include "sewerrt/sewerrt.h"

/* path must be an existing regular file of at most max_bytes; *size gets
 * its size. Messages read "PATH: cannot open WHAT: REASON". */
bool file_check_regular(const char *path, const char *what, unsigned long long max_bytes,
			size_t *size, struct srt_error *err);

/* Reads the whole regular file path of at most max_bytes into a new
 * buffer, NUL-terminated; *len its length. Messages read "PATH: cannot
 * open WHAT: REASON" (what: "the scene file"). */
char *file_read_text(const char *path, const char *what, size_t max_bytes, size_t *len,
		     struct srt_error *err);

/* For PLY, OFF and binary STL: the element counts in the header fit in
 * size bytes. Other formats pass. */
bool mesh_header_plausible(const char *path, size_t size, struct srt_error *err);

#endif
