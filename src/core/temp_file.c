/* O_TMPFILE (Linux 3.11) is a GNU extension of <fcntl.h>; without it the
 * probe falls back to access(). */
#define _GNU_SOURCE
#include "core/temp_file.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/error.h"

/* Links followed before giving up (Linux's own limit, MAXSYMLINKS). */
#define MAX_LINKS 40

/* The folder part of path ("." when it has none), malloc'd. */
static char *folder_of(const char *path)
{
	const char *slash = strrchr(path, '/');
	if (!slash)
		return strdup(".");
	return strndup(path, slash == path ? 1 : (size_t)(slash - path));
}

bool temp_resolve(const char *path, char **target, struct srt_error *err)
{
	char *p = strdup(path);
	if (!p)
		return error_fail(err, SRT_ERR_NOMEM, "%s: out of memory", path);
	for (int hops = 0;; hops++) {
		struct stat st;
		if (lstat(p, &st) != 0) {
			if (errno == ENOENT) /* a new file (a dangling link's target) */
				break;
			int e = errno;
			free(p);
			return error_fail(err, SRT_ERR_IO, "%s: cannot write output: %s", path,
					strerror(e));
		}
		if (S_ISREG(st.st_mode))
			break;
		const char *what = S_ISDIR(st.st_mode) ? "is a folder, not a file"
				   : S_ISFIFO(st.st_mode) ? "is a FIFO: images go to regular files only"
				   : S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode)
					   ? "is a device: images go to regular files only"
				   : S_ISSOCK(st.st_mode) ? "is a socket: images go to regular files only"
				   : NULL;
		if (what) {
			free(p);
			return error_fail(err, SRT_ERR_IO, "%s: %s", path, what);
		}
		/* a symbolic link: on to what it names, from the link's folder */
		if (hops == MAX_LINKS) {
			free(p);
			return error_fail(err, SRT_ERR_IO, "%s: cannot write output: %s", path,
					strerror(ELOOP));
		}
		char link[PATH_MAX];
		ssize_t n = readlink(p, link, sizeof link - 1);
		if (n <= 0) {
			int e = n < 0 ? errno : ENOENT;
			free(p);
			return error_fail(err, SRT_ERR_IO, "%s: cannot read the link: %s", path,
					strerror(e));
		}
		link[n] = '\0';
		char *next;
		if (link[0] == '/' || !strchr(p, '/')) {
			next = strdup(link);
		} else {
			char *dir = folder_of(p);
			size_t len = (dir ? strlen(dir) : 0) + strlen(link) + 2;
			next = dir ? malloc(len) : NULL;
			if (next)
				snprintf(next, len, "%s/%s", dir, link);
			free(dir);
		}
		free(p);
		if (!next)
			return error_fail(err, SRT_ERR_NOMEM, "%s: out of memory", path);
		p = next;
	}
	*target = p;
	return true;
}

/* Does target exist without write permission? By the mode bits (of the
 * owner, group or others as they apply to us), so that root, whom
 * access() lets write anything, is held to the file's mode as well. */
static bool is_read_only(const char *target, struct stat *st)
{
	if (stat(target, st) != 0)
		return false;
	if (!(st->st_mode & (S_IWUSR | S_IWGRP | S_IWOTH)))
		return true;
	return access(target, W_OK) != 0 && errno == EACCES;
}

static bool check_replace(const char *path, const char *target, bool force,
			  struct srt_error *err)
{
	struct stat st;
	if (!force && is_read_only(target, &st))
		return error_fail(err, SRT_ERR_IO,
				"%s: the file is read-only; not replaced unless forced "
				"(--force)", path);
	return true;
}

/* The temporaries NAME.tmp-PID-N in folder dir whose process is gone;
 * NAME must be name, or any when name is NULL. */
static size_t remove_stale(const char *dir, const char *name)
{
	size_t len = name ? strlen(name) : 0, removed = 0;
	DIR *d = dir ? opendir(dir) : NULL;
	struct dirent *e;
	while (d && (e = readdir(d)) != NULL) {
		/* NAME.tmp-PID-N, exactly as temp_open makes them */
		const char *s = e->d_name;
		const char *tmp = name ? s + len : strstr(s, ".tmp-");
		if (name && strncmp(s, name, len))
			continue;
		/* any name: the last ".tmp-" (a name may hold the word itself) */
		for (const char *t = tmp; !name && t && (t = strstr(t + 1, ".tmp-"));)
			tmp = t;
		if (!tmp || tmp == s || strncmp(tmp, ".tmp-", 5))
			continue;
		char *end;
		errno = 0;
		long pid = strtol(tmp + 5, &end, 10);
		if (errno || end == tmp + 5 || *end != '-' || pid <= 0 || pid > INT_MAX)
			continue;
		const char *num = end + 1;
		strtoul(num, &end, 10);
		if (end == num || *end || *num == '-' || *num == '+')
			continue;
		/* EPERM: alive, another user's; PID reuse errs on the safe side */
		if (kill((pid_t)pid, 0) == 0 || errno != ESRCH)
			continue;
		size_t plen = strlen(dir) + strlen(s) + 2;
		char *p = malloc(plen);
		struct stat st;
		if (p) {
			snprintf(p, plen, "%s/%s", dir, s);
			if (lstat(p, &st) == 0 && S_ISREG(st.st_mode) && unlink(p) == 0)
				removed++;
		}
		free(p);
	}
	if (d)
		closedir(d);
	return removed;
}

size_t temp_remove_stale(const char *target)
{
	char *dir = folder_of(target);
	const char *slash = strrchr(target, '/');
	size_t removed = remove_stale(dir, slash ? slash + 1 : target);
	free(dir);
	return removed;
}

size_t temp_remove_stale_in(const char *dir)
{
	return remove_stale(dir, NULL);
}

bool temp_check(const char *path, bool force, struct srt_error *err)
{
	char *target = NULL;
	if (!temp_resolve(path, &target, err))
		return false;
	bool ok = check_replace(path, target, force, err);
	char *dir = ok ? folder_of(target) : NULL;
	if (ok && !dir)
		ok = error_fail(err, SRT_ERR_NOMEM, "%s: out of memory", path);
	if (ok) {
		temp_remove_stale(target);
		int fd = -1;
		errno = EOPNOTSUPP;
#ifdef O_TMPFILE
		fd = open(dir, O_TMPFILE | O_WRONLY | O_CLOEXEC, 0600);
#endif
		if (fd >= 0) {
			close(fd); /* unnamed: gone with its descriptor */
		} else if (errno == EOPNOTSUPP || errno == EISDIR || errno == EINVAL) {
			/* no O_TMPFILE here: ask, creating nothing */
			if (access(dir, W_OK | X_OK) != 0)
				ok = error_fail(err, SRT_ERR_IO, "%s: cannot create output file: %s",
					      path, strerror(errno));
		} else {
			ok = error_fail(err, SRT_ERR_IO, "%s: cannot create output file: %s", path,
				      strerror(errno));
		}
	}
	free(dir);
	free(target);
	return ok;
}

int temp_open(const char *path, char **tmp_out)
{
	/* the counter keeps writers in other threads apart */
	static atomic_uint counter;
	size_t len = strlen(path) + 48;
	char *tmp = malloc(len);
	if (!tmp)
		return -1;
	for (int attempt = 0; attempt < 100; attempt++) {
		snprintf(tmp, len, "%s.tmp-%ld-%u", path, (long)getpid(),
			 atomic_fetch_add(&counter, 1));
		int fd = open(tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
		if (fd >= 0) {
			*tmp_out = tmp;
			return fd;
		}
		if (errno != EEXIST)
			break;
	}
	int saved = errno;
	free(tmp);
	errno = saved;
	return -1;
}

bool temp_write(const char *path, temp_write_fn fn, void *ctx, char **tmp_out,
		struct srt_error *err)
{
	return temp_write_to(path, path, fn, ctx, tmp_out, err);
}

bool temp_write_to(const char *path, const char *target, temp_write_fn fn, void *ctx,
		   char **tmp_out, struct srt_error *err)
{
	char *tmp = NULL;
	int fd = temp_open(target, &tmp);
	if (fd < 0)
		return error_fail(err, SRT_ERR_IO, "%s: cannot create output file: %s",
				path, strerror(errno));
	FILE *f = fdopen(fd, "wb");
	bool ok;
	if (!f) {
		ok = error_fail(err, SRT_ERR_IO, "%s: cannot open output file: %s", path,
			      strerror(errno));
		close(fd);
	} else {
		ok = fn(f, path, ctx, err);
		/* fflush and fclose report a full disk that fwrite buffered */
		if (fflush(f) != 0 && ok)
			ok = error_fail(err, SRT_ERR_IO, "%s: write failed: %s", path,
				      strerror(errno));
		if (fclose(f) != 0 && ok)
			ok = error_fail(err, SRT_ERR_IO, "%s: write failed: %s", path,
				      strerror(errno));
	}
	if (!ok) {
		unlink(tmp);
		free(tmp);
		return false;
	}
	*tmp_out = tmp;
	return true;
}

/* temp_write for path, its temporary beside target, which it replaces
 * with the mode of the file there. */
static bool write_beside(const struct temp_output *file, const char *target, char **tmp,
			 struct srt_error *err)
{
	if (!temp_write_to(file->path, target, file->fn, file->ctx, tmp, err))
		return false;
	struct stat st;
	if (stat(target, &st) == 0 && chmod(*tmp, st.st_mode & 07777) != 0) {
		int e = errno;
		unlink(*tmp);
		free(*tmp);
		*tmp = NULL;
		return error_fail(err, SRT_ERR_IO, "%s: cannot keep the file's mode: %s",
				file->path, strerror(e));
	}
	return true;
}

bool temp_write_all(const struct temp_output *files, size_t n, struct srt_error *err)
{
	return temp_write_all_flags(files, n, 0, err);
}

bool temp_write_all_flags(const struct temp_output *files, size_t n, unsigned flags,
			  struct srt_error *err)
{
	char **tmp = calloc(n ? n : 1, sizeof *tmp);
	char **target = calloc(n ? n : 1, sizeof *target);
	bool ok = tmp && target;
	if (!ok)
		error_fail(err, SRT_ERR_NOMEM, "out of memory writing files");
	for (size_t k = 0; ok && k < n; k++) {
		ok = temp_resolve(files[k].path, &target[k], err) &&
		     check_replace(files[k].path, target[k], flags & TEMP_FORCE, err);
		if (ok && !(flags & TEMP_KEEP_STALE))
			temp_remove_stale(target[k]);
	}
	/* every file is written before any is renamed into place */
	for (size_t k = 0; ok && k < n; k++)
		ok = write_beside(&files[k], target[k], &tmp[k], err);
	for (size_t k = 0; ok && k < n; k++) {
		if (rename(tmp[k], target[k]) != 0) {
			ok = error_fail(err, SRT_ERR_IO, "%s: cannot rename output into place: %s",
				      files[k].path, strerror(errno));
		} else {
			free(tmp[k]);
			tmp[k] = NULL;
		}
	}
	for (size_t k = 0; tmp && target && k < n; k++) {
		if (tmp[k])
			unlink(tmp[k]);
		free(tmp[k]);
		free(target[k]);
	}
	free(tmp);
	free(target);
	return ok;
}
