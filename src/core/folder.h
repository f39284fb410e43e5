/* Folders: made with their parents (mkdir -p), and told empty. */
#ifndef SRT_CORE_FOLDER_H
#define SRT_CORE_FOLDER_H

#include <stdbool.h>

#include "sewerrt/sewerrt.h"

/* Makes path and each missing folder above it; an existing folder is
 * fine, an existing file in the way is refused, naming it. */
bool folder_make(const char *path, struct srt_error *err);
/* dir holds nothing but "." and ".." (or does not exist). */
bool folder_empty(const char *dir);

#endif
