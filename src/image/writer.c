/* Image writers by file extension, and the write-then-rename step that
 * keeps a failed write from leaving a partial file, or replacing a good
 * one. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/error.h"
#include "core/temp_file.h"
#include "image/image_impl.h"

typedef bool (*write_fn)(const struct srt_image *, enum srt_output_kind, FILE *,
			 const char *, struct srt_error *);

static bool write_png(const struct srt_image *img, enum srt_output_kind kind, FILE *f,
		      const char *path, struct srt_error *err)
{
	if (kind == SRT_OUTPUT_COLOR)
		return image_write_png(img, f, path, err);
	if (kind == SRT_OUTPUT_MASK)
		return image_write_mask_png(img, f, path, err);
	return image_write_preview_png(img, kind, f, path, err);
}

static bool write_camera(const struct srt_image *img, enum srt_output_kind kind,
			 FILE *f, const char *path, struct srt_error *err)
{
	(void)kind;
	if (fputs(img->camera_json, f) < 0 || fputc('\n', f) == EOF)
		return srt_fail(err, SRT_ERR_IO, "%s: write failed: %s", path,
				strerror(errno));
	return true;
}

/* The formats, by extension: every pixel kind can be written as either
 * image format; the camera only as JSON. */
static const struct image_writer writers[] = {
	{".png", write_png},
	{".pfm", image_write_pfm},
};
static const struct image_writer camera_writer = {".json", write_camera};

static const char *const kind_names[] = {
	[SRT_OUTPUT_COLOR] = "colour", [SRT_OUTPUT_MASK] = "mask",
	[SRT_OUTPUT_DISTANCE] = "distance", [SRT_OUTPUT_DEPTH] = "depth",
	[SRT_OUTPUT_NORMAL] = "normal", [SRT_OUTPUT_OBJECT_ID] = "object id",
	[SRT_OUTPUT_POSITION] = "position", [SRT_OUTPUT_CAMERA] = "camera",
};

static write_fn find_writer(enum srt_output_kind kind, const char *path)
{
	const char *dot = strrchr(path, '.');
	const char *slash = strrchr(path, '/');
	if ((unsigned)kind > SRT_OUTPUT_CAMERA || !dot || (slash && dot < slash))
		return NULL;
	if (kind == SRT_OUTPUT_CAMERA)
		return strcasecmp(dot, camera_writer.extension) ? NULL : camera_writer.write;
	for (size_t k = 0; k < sizeof writers / sizeof writers[0]; k++)
		if (!strcasecmp(dot, writers[k].extension))
			return writers[k].write;
	return NULL;
}

static bool is_pfm(const char *path)
{
	const char *dot = strrchr(path, '.');
	return dot && !strcasecmp(dot, ".pfm");
}

struct output_ctx {
	const struct srt_image *img;
	enum srt_output_kind kind;
	write_fn fn;
};

static bool write_output(FILE *f, const char *path, void *ctx, struct srt_error *err)
{
	const struct output_ctx *o = ctx;
	return o->fn(o->img, o->kind, f, path, err);
}

/* The folder (device and inode) and the last name of path; false when
 * the folder does not exist. */
static bool file_identity(const char *path, struct stat *dir, const char **name)
{
	const char *slash = strrchr(path, '/');
	*name = slash ? slash + 1 : path;
	if (!slash)
		return stat(".", dir) == 0;
	size_t n = slash == path ? 1 : (size_t)(slash - path);
	char *d = strndup(path, n);
	bool ok = d && stat(d, dir) == 0;
	free(d);
	return ok;
}

/* Do a and b name one file, existing or not ("x.png" and "./x.png")? */
static bool same_file(const char *a, const char *b)
{
	struct stat sa, sb, da, db;
	const char *na, *nb;
	if (!strcmp(a, b))
		return true;
	if (stat(a, &sa) == 0 && stat(b, &sb) == 0)
		return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
	return file_identity(a, &da, &na) && file_identity(b, &db, &nb) &&
	       da.st_dev == db.st_dev && da.st_ino == db.st_ino && !strcmp(na, nb);
}

static bool outputs_valid(const struct srt_output *out, size_t n, struct srt_error *err)
{
	for (size_t k = 0; k < n; k++) {
		if (!out[k].path || !out[k].path[0])
			return srt_fail(err, SRT_ERR_INVALID, "output %zu: no file name", k);
		if ((unsigned)out[k].kind > SRT_OUTPUT_CAMERA)
			return srt_fail(err, SRT_ERR_INVALID, "output %zu: unknown kind %d", k,
					(int)out[k].kind);
		if (!find_writer(out[k].kind, out[k].path))
			return srt_fail(err, SRT_ERR_INVALID, out[k].kind == SRT_OUTPUT_CAMERA
					? "%s: the camera file's name must end in .json"
					: "%s: unknown image format (the name must end in "
					  ".png or .pfm)", out[k].path);
		for (size_t j = 0; j < k; j++)
			if (same_file(out[j].path, out[k].path))
				return srt_fail(err, SRT_ERR_INVALID,
						"%s: named for two outputs", out[k].path);
		/* a folder in the way would fail its rename only after the
		 * outputs before it had replaced their files */
		struct stat st;
		if (stat(out[k].path, &st) == 0 && S_ISDIR(st.st_mode))
			return srt_fail(err, SRT_ERR_IO, "%s: is a folder, not a file",
					out[k].path);
	}
	return true;
}

bool srt_image_write_outputs(const struct srt_image *img, const struct srt_output *out,
			     size_t n, struct srt_error *err)
{
	if (!outputs_valid(out, n, err))
		return false;
	for (size_t k = 0; k < n; k++)
		if (!image_has_output(img, out[k].kind))
			return srt_fail(err, SRT_ERR_STATE,
					out[k].kind == SRT_OUTPUT_CAMERA
					? "%s: the image holds no %s (it was not rendered)"
					: "%s: the render kept no %s (ask for it in the "
					  "settings' aovs)", out[k].path, kind_names[out[k].kind]);
	char **tmp = calloc(n ? n : 1, sizeof *tmp);
	if (!tmp)
		return srt_fail(err, SRT_ERR_NOMEM, "out of memory writing images");
	bool ok = true;
	/* every file is written before any is renamed into place */
	for (size_t k = 0; ok && k < n; k++)
		ok = temp_write(out[k].path, write_output,
				&(struct output_ctx){img, out[k].kind,
						     find_writer(out[k].kind, out[k].path)},
				&tmp[k], err);
	for (size_t k = 0; ok && k < n; k++) {
		if (rename(tmp[k], out[k].path) != 0)
			ok = srt_fail(err, SRT_ERR_IO, "%s: cannot rename output into place: %s",
				      out[k].path, strerror(errno));
		else {
			free(tmp[k]);
			tmp[k] = NULL;
		}
	}
	for (size_t k = 0; k < n; k++) {
		if (tmp[k])
			unlink(tmp[k]);
		free(tmp[k]);
	}
	free(tmp);
	return ok;
}

bool srt_image_write(const struct srt_image *img, const char *path,
		     struct srt_error *err)
{
	struct srt_output o = {SRT_OUTPUT_COLOR, path};
	return srt_image_write_outputs(img, &o, 1, err);
}

bool srt_image_write_mask(const struct srt_image *img, const char *path,
			  struct srt_error *err)
{
	struct srt_output o = {SRT_OUTPUT_MASK, path};
	return srt_image_write_outputs(img, &o, 1, err);
}

bool srt_image_check_outputs(const struct srt_output *out, size_t n, int width,
			     int height, struct srt_error *err)
{
	if (!outputs_valid(out, n, err))
		return false;
	for (size_t k = 0; k < n; k++) {
		if (out[k].kind != SRT_OUTPUT_CAMERA && !is_pfm(out[k].path) &&
		    !image_png_fits(width, height, image_png_channels(out[k].kind)))
			return srt_fail(err, SRT_ERR_INVALID,
					"%s: %d x %d is too large for a PNG written in one "
					"piece (over 4 GiB of pixels)", out[k].path, width,
					height);
		char *tmp = NULL;
		int fd = temp_open(out[k].path, &tmp);
		if (fd < 0)
			return srt_fail(err, SRT_ERR_IO, "%s: cannot create output file: %s",
					out[k].path, strerror(errno));
		close(fd);
		unlink(tmp);
		free(tmp);
	}
	return true;
}
