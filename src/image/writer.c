/* Image writers by file extension, and the write-then-rename step. */
#include <errno.h>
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

bool image_write_atomic(const struct srt_image *img, const char *path,
			bool (*write)(const struct srt_image *, FILE *, const char *,
				      struct srt_error *),
			struct srt_error *err)
{
	size_t len = strlen(path);
	char *tmp = malloc(len + 16);
	if (!tmp)
		return srt_fail(err, SRT_ERR_NOMEM, "%s: out of memory", path);
	memcpy(tmp, path, len);
	memcpy(tmp + len, ".tmp-XXXXXX", 12);
	int fd = mkstemp(tmp);
	if (fd < 0) {
		srt_fail(err, SRT_ERR_IO, "%s: cannot create output file: %s", path,
			 strerror(errno));
		free(tmp);
		return false;
	}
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
	/* mkstemp makes the file 0600; an image is for everyone to read */
	(void)chmod(tmp, 0644);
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
