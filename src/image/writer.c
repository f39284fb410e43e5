/* Image writers by file extension, and the write-then-rename step. */
#include <errno.h>
#include <fcntl.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/error.h"
#include "image/image_impl.h"

static const struct image_writer writers[] = {
	{".png", image_write_png},
};

/* Opens a new temporary file beside path. O_EXCL keeps it ours; mode
 * 0666 lets the umask decide the image's permissions as for any file. */
static int open_temp(const char *path, char **tmp_out)
{
	static atomic_uint counter;
	size_t len = strlen(path);
	char *tmp = malloc(len + 48);
	if (!tmp)
		return -1;
	for (int attempt = 0; attempt < 100; attempt++) {
		snprintf(tmp, len + 48, "%s.tmp-%ld-%u", path, (long)getpid(),
			 atomic_fetch_add(&counter, 1));
		int fd = open(tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
		if (fd >= 0 || errno != EEXIST) {
			if (fd >= 0)
				*tmp_out = tmp;
			else
				free(tmp);
			return fd;
		}
	}
	free(tmp);
	errno = EEXIST;
	return -1;
}

bool image_write_atomic(const struct srt_image *img, const char *path,
			bool (*write)(const struct srt_image *, FILE *, const char *,
				      struct srt_error *),
			struct srt_error *err)
{
	char *tmp = NULL;
	int fd = open_temp(path, &tmp);
	if (fd < 0)
		return srt_fail(err, SRT_ERR_IO, "%s: cannot create output file: %s",
				path, strerror(errno));
	FILE *f = fdopen(fd, "wb");
	if (!f) {
		srt_fail(err, SRT_ERR_IO, "%s: cannot open output file: %s", path,
			 strerror(errno));
		close(fd);
		goto fail;
	}
	bool ok = write(img, f, path, err);
	if (fflush(f) != 0 && ok)
		ok = srt_fail(err, SRT_ERR_IO, "%s: write failed: %s", path, strerror(errno));
	if (fclose(f) != 0 && ok)
		ok = srt_fail(err, SRT_ERR_IO, "%s: write failed: %s", path, strerror(errno));
	if (!ok)
		goto fail;
	if (rename(tmp, path) != 0) {
		srt_fail(err, SRT_ERR_IO, "%s: cannot rename output into place: %s", path,
			 strerror(errno));
		goto fail;
	}
	free(tmp);
	return true;
fail:
	unlink(tmp);
	free(tmp);
	return false;
}

bool srt_image_path_check(const char *path, struct srt_error *err)
{
	const char *dot = strrchr(path, '.');
	const char *slash = strrchr(path, '/');
	bool known = false;
	for (size_t k = 0; dot && (!slash || dot > slash) &&
			   k < sizeof writers / sizeof writers[0]; k++)
		known = known || !strcasecmp(dot, writers[k].extension);
	if (!known)
		return srt_fail(err, SRT_ERR_INVALID,
				"%s: unknown image format (the name must end in .png)", path);
	struct stat st;
	if (stat(path, &st) == 0 && S_ISDIR(st.st_mode))
		return srt_fail(err, SRT_ERR_IO, "%s: is a folder, not a file", path);
	char *tmp = NULL;
	int fd = open_temp(path, &tmp);
	if (fd < 0)
		return srt_fail(err, SRT_ERR_IO, "%s: cannot create output file: %s",
				path, strerror(errno));
	close(fd);
	unlink(tmp);
	free(tmp);
	return true;
}

bool srt_image_write(const struct srt_image *img, const char *path,
		     struct srt_error *err)
{
	const char *dot = strrchr(path, '.');
	for (size_t k = 0; dot && k < sizeof writers / sizeof writers[0]; k++)
		if (!strcasecmp(dot, writers[k].extension))
			return image_write_atomic(img, path, writers[k].write, err);
	return srt_fail(err, SRT_ERR_INVALID,
			"%s: unknown image format (the name must end in .png)", path);
}

bool srt_image_write_mask(const struct srt_image *img, const char *path,
			  struct srt_error *err)
{
	const char *dot = strrchr(path, '.');
	if (!dot || strcasecmp(dot, ".png"))
		return srt_fail(err, SRT_ERR_INVALID,
				"%s: the mask is written as PNG (the name must end in .png)",
				path);
	return image_write_atomic(img, path, image_write_mask_png, err);
}
