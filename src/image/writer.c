/* Image writers by file extension, and the output set: the image's files
 * and the camera's, written all or nothing (core/temp_file). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/error.h"
#include "camera/camera.h"
#include "core/temp_file.h"
#include "image/image_impl.h"

typedef bool (*write_fn)(const struct image_output *, FILE *, const char *,
			 struct srt_error *);

/* TUM's depth: 5000 units a scene unit (TUM RGB-D: 5000 a metre). */
#define DEPTH16_SCALE_DEFAULT 5000.0

static bool write_png(const struct image_output *o, FILE *f, const char *path,
		      struct srt_error *err)
{
	switch (o->out->kind) {
	case SRT_OUTPUT_COLOR: return image_write_png(o->img, f, path, err);
	case SRT_OUTPUT_MASK: return image_write_mask_png(o->img, f, path, err);
	case SRT_OUTPUT_DEPTH16:
		return image_write_depth16_png(o->img, o->out->depth_scale > 0
						       ? o->out->depth_scale
						       : DEPTH16_SCALE_DEFAULT, f, path, err);
	default: return image_write_preview_png(o->img, o->out->kind, f, path, err);
	}
}

static bool write_pfm(const struct image_output *o, FILE *f, const char *path,
		      struct srt_error *err)
{
	return image_write_pfm(o->img, o->out->kind, f, path, err);
}

/* The formats, by extension: every pixel kind can be written as any image
 * format but the TUM depth, a PNG alone (output_valid); the camera, which
 * writes itself, only as JSON. */
static const struct image_writer writers[] = {
	{".png", write_png},
	{".pfm", write_pfm},
	{".exr", image_write_exr},
};

#define LAST_KIND SRT_OUTPUT_DEPTH16

static bool has_extension(const char *path, const char *ext)
{
	const char *dot = strrchr(path, '.');
	const char *slash = strrchr(path, '/');
	return dot && (!slash || dot > slash) && !strcasecmp(dot, ext);
}

static write_fn find_writer(enum srt_output_kind kind, const char *path)
{
	if ((unsigned)kind > LAST_KIND || kind == SRT_OUTPUT_CAMERA)
		return NULL; /* the camera is not an image: is_camera_file */
	for (size_t k = 0; k < sizeof writers / sizeof writers[0]; k++)
		if (has_extension(path, writers[k].extension))
			return writers[k].write;
	return NULL;
}

static bool is_camera_file(enum srt_output_kind kind, const char *path)
{
	return kind == SRT_OUTPUT_CAMERA && has_extension(path, ".json");
}

struct output_ctx {
	struct image_output o;
	write_fn fn;
};

static bool write_output(FILE *f, const char *path, void *ctx, struct srt_error *err)
{
	const struct output_ctx *c = ctx;
	return c->fn(&c->o, f, path, err);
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

/* Output k of out, the targets of those before it resolved in target. */
static bool output_valid(const struct srt_output *out, char **target, size_t k,
			 struct srt_error *err)
{
	const struct srt_output *o = &out[k];
	if (!o->path || !o->path[0])
		return error_fail(err, SRT_ERR_INVALID, "output %zu: no file name", k);
	if ((unsigned)o->kind > LAST_KIND)
		return error_fail(err, SRT_ERR_INVALID, "output %zu: unknown kind %d", k,
				(int)o->kind);
	if (!find_writer(o->kind, o->path) && !is_camera_file(o->kind, o->path))
		return error_fail(err, SRT_ERR_INVALID, o->kind == SRT_OUTPUT_CAMERA
				? "%s: the camera file's name must end in .json"
				: "%s: unknown image format (the name must end in "
				  ".png, .pfm or .exr)", o->path);
	if (o->kind == SRT_OUTPUT_DEPTH16 && !has_extension(o->path, ".png"))
		return error_fail(err, SRT_ERR_INVALID, "%s: the 16-bit TUM depth image "
				"(SRT_OUTPUT_DEPTH16) is a PNG: the name must end in .png",
				o->path);
	if (o->flags & ~SRT_OUTPUT_HALF)
		return error_fail(err, SRT_ERR_INVALID, "%s: unknown output flags 0x%x",
				o->path, o->flags & ~SRT_OUTPUT_HALF);
	if ((o->flags & SRT_OUTPUT_HALF) && !has_extension(o->path, ".exr"))
		return error_fail(err, SRT_ERR_INVALID, "%s: half floats "
				"(SRT_OUTPUT_HALF) are for OpenEXR files (.exr)", o->path);
	if (o->kind == SRT_OUTPUT_DEPTH16 && !(isfinite(o->depth_scale) && o->depth_scale >= 0))
		return error_fail(err, SRT_ERR_INVALID, "%s: depth_scale %g must be finite "
				"and >= 0 (0: TUM's 5000 a unit)", o->path, o->depth_scale);
	if (o->kind != SRT_OUTPUT_DEPTH16 && o->depth_scale != 0)
		return error_fail(err, SRT_ERR_INVALID, "%s: depth_scale is for 16-bit depth "
				"images (SRT_OUTPUT_DEPTH16) alone", o->path);
	/* a folder, device or link loop in the way would fail only
	 * after the outputs before it had replaced their files */
	if (!temp_resolve(out[k].path, &target[k], err))
		return false;
	for (size_t j = 0; j < k; j++)
		if (same_file(target[j], target[k]))
			return error_fail(err, SRT_ERR_INVALID,
					"%s: named for two outputs", out[k].path);
	return true;
}

static bool outputs_valid(const struct srt_output *out, size_t n, struct srt_error *err)
{
	/* the files written, links followed (a link and its target are one) */
	char **target = calloc(n ? n : 1, sizeof *target);
	if (!target)
		return error_fail(err, SRT_ERR_NOMEM, "out of memory checking outputs");
	bool ok = true;
	for (size_t k = 0; ok && k < n; k++)
		ok = output_valid(out, target, k, err);
	for (size_t k = 0; k < n; k++)
		free(target[k]);
	free(target);
	return ok;
}

bool srt_write_outputs(const struct srt_image *img, const struct srt_camera *cam,
		       const struct srt_output *out, size_t n, struct srt_error *err)
{
	return srt_write_outputs_flags(img, cam, out, n, 0, err);
}

bool srt_write_outputs_flags(const struct srt_image *img, const struct srt_camera *cam,
			     const struct srt_output *out, size_t n, unsigned flags,
			     struct srt_error *err)
{
	if (!outputs_valid(out, n, err))
		return false;
	for (size_t k = 0; k < n; k++) {
		if (out[k].kind == SRT_OUTPUT_CAMERA ? !cam : !image_has_output(img, out[k].kind))
			return error_fail(err, SRT_ERR_STATE,
					out[k].kind == SRT_OUTPUT_CAMERA
					? "%s: a camera file needs the camera (srt_write_outputs)"
					: "%s: the render kept no %s (ask for it in the "
					  "settings' aovs)", out[k].path, image_output_name(out[k].kind));
	}
	struct temp_output *files = calloc(n ? n : 1, sizeof *files);
	struct output_ctx *ctx = calloc(n ? n : 1, sizeof *ctx);
	bool ok = files && ctx;
	for (size_t k = 0; ok && k < n; k++) {
		if (out[k].kind == SRT_OUTPUT_CAMERA) {
			/* the camera writes its own file */
			files[k] = (struct temp_output){out[k].path, camera_json_write, (void *)cam};
		} else {
			ctx[k] = (struct output_ctx){{img, cam, &out[k]},
						     find_writer(out[k].kind, out[k].path)};
			files[k] = (struct temp_output){out[k].path, write_output, &ctx[k]};
		}
	}
	ok = ok ? temp_write_all_flags(files, n,
					   (flags & SRT_WRITE_FORCE ? TEMP_FORCE : 0) |
						   (flags & SRT_WRITE_KEEP_STALE ? TEMP_KEEP_STALE : 0),
					   err)
		: error_fail(err, SRT_ERR_NOMEM, "out of memory writing images");
	free(files);
	free(ctx);
	return ok;
}

bool srt_image_write_outputs(const struct srt_image *img, const struct srt_output *out,
			     size_t n, struct srt_error *err)
{
	return srt_write_outputs(img, NULL, out, n, err);
}

bool srt_image_write(const struct srt_image *img, const char *path,
		     struct srt_error *err)
{
	struct srt_output o = {.kind = SRT_OUTPUT_COLOR, .path = path};
	return srt_image_write_outputs(img, &o, 1, err);
}

bool srt_image_write_mask(const struct srt_image *img, const char *path,
			  struct srt_error *err)
{
	struct srt_output o = {.kind = SRT_OUTPUT_MASK, .path = path};
	return srt_image_write_outputs(img, &o, 1, err);
}

bool srt_image_check_outputs(const struct srt_output *out, size_t n, int width,
			     int height, struct srt_error *err)
{
	return srt_image_check_outputs_flags(out, n, width, height, 0, err);
}

bool srt_image_check_outputs_flags(const struct srt_output *out, size_t n, int width,
				   int height, unsigned flags, struct srt_error *err)
{
	if (!outputs_valid(out, n, err))
		return false;
	for (size_t k = 0; k < n; k++) {
		/* bytes a pixel of the PNG */
		int bytes = out[k].kind == SRT_OUTPUT_DEPTH16 ? 2 : image_png_channels(out[k].kind);
		if (out[k].kind != SRT_OUTPUT_CAMERA && has_extension(out[k].path, ".png") &&
		    !image_png_fits(width, height, bytes))
			return error_fail(err, SRT_ERR_INVALID,
					"%s: %d x %d is too large for a PNG written in one "
					"piece (over 4 GiB of pixels)", out[k].path, width,
					height);
		if (!temp_check(out[k].path, flags & SRT_WRITE_FORCE, err))
			return false;
	}
	return true;
}
