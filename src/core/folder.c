/* Folders (folder.h). */
#include <dirent.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "core/error.h"
#include "core/folder.h"

bool folder_make(const char *path, struct srt_error *err)
{
	char *buf = strdup(path);
	if (!buf)
		return error_fail(err, SRT_ERR_NOMEM, "%s: out of memory", path);
	bool ok = true;
	/* each prefix in turn: a, a/b, a/b/c (a leading '/' is the root's) */
	for (char *p = buf + (buf[0] == '/'); ok; p++) {
		if (*p != '/' && *p != '\0')
			continue;
		char c = *p;
		*p = '\0';
		struct stat st;
		if (buf[0] && mkdir(buf, 0777) != 0 && errno != EEXIST)
			ok = error_fail(err, SRT_ERR_IO, "%s: cannot make the folder: %s", buf,
					strerror(errno));
		else if (buf[0] && (stat(buf, &st) != 0 || !S_ISDIR(st.st_mode)))
			ok = error_fail(err, SRT_ERR_IO, "%s: is not a folder", buf);
		*p = c;
		if (c == '\0')
			break;
	}
	free(buf);
	return ok;
}

bool folder_empty(const char *dir)
{
	DIR *d = opendir(dir);
	if (!d)
		return true;
	struct dirent *e;
	bool empty = true;
	while (empty && (e = readdir(d)))
		empty = !strcmp(e->d_name, ".") || !strcmp(e->d_name, "..");
	closedir(d);
	return empty;
}
