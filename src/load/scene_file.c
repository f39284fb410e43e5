/* Scene files on disk: srt_scene_load_file reads the whole file and hands
 * it to srt_scene_load_json, with the file's folder as the base for
 * relative mesh paths. */
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "load/file_check.h"

/* a scene file is text; far beyond this it is a mistake, not a scene */
#define MAX_FILE_BYTES ((size_t)1 << 30)

struct srt_scene *srt_scene_load_file(const char *path, struct srt_error *err)
{
	error_clear(err);
	if (!path || !path[0]) {
		error_fail(err, SRT_ERR_INVALID, "no scene file name given");
		return NULL;
	}
	size_t len;
	char *text = file_read_text(path, "the scene file", MAX_FILE_BYTES, &len, err);
	if (!text)
		return NULL;
	/* mesh paths are relative to the scene file's folder */
	char *dir = NULL;
	const char *slash = strrchr(path, '/');
	if (slash) {
		size_t n = slash == path ? 1 : (size_t)(slash - path);
		dir = malloc(n + 1);
		if (!dir) {
			free(text);
			error_fail(err, SRT_ERR_NOMEM, "out of memory");
			return NULL;
		}
		memcpy(dir, path, n);
		dir[n] = '\0';
	}
	struct srt_scene *s = srt_scene_load_json(text, len, path, dir, err);
	free(dir);
	free(text);
	return s;
}
