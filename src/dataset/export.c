/* The calibration and pose exports (srt_export_*, sewerrt.h): the formats
 * by name, the rig resolved into each camera's calibration through its
 * model's hook (camera/calibration.h), and the dispatch over the formats,
 * one file each (export_format.h; what they share is export_format.c). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "camera/camera.h"
#include "camera/model.h"
#include "core/error.h"
#include "dataset/export_format.h"
#include "math/pose.h"

static const char *const format_names[SRT_EXPORT_COUNT] = {
	[SRT_EXPORT_OPENCV] = "opencv",
	[SRT_EXPORT_KALIBR] = "kalibr",
	[SRT_EXPORT_BASALT] = "basalt",
	[SRT_EXPORT_COLMAP] = "colmap",
	[SRT_EXPORT_NERFSTUDIO] = "nerfstudio",
	[SRT_EXPORT_TUM] = "tum",
};

const char *srt_export_name(enum srt_export_format format)
{
	if ((int)format < 0 || (int)format >= SRT_EXPORT_COUNT)
		return NULL;
	return format_names[format];
}

bool srt_export_find(const char *name, enum srt_export_format *format)
{
	for (int k = 0; name && k < SRT_EXPORT_COUNT; k++)
		if (!strcmp(name, format_names[k])) {
			if (format)
				*format = (enum srt_export_format)k;
			return true;
		}
	return false;
}

/* ---- the rig ------------------------------------------------------------------- */

/* [A-Za-z0-9_-]+ and shorter than SRT_RIG_NAME_MAX: the names become file
 * names and YAML keys. */
static bool name_ok(const char *s)
{
	size_t n = 0;
	for (; s && s[n]; n++) {
		char c = s[n];
		if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
		      c == '_' || c == '-'))
			return false;
	}
	return n > 0 && n < SRT_RIG_NAME_MAX;
}

static bool accept(enum srt_export_format format, struct export_cam *c, const char **why)
{
	switch (format) {
	case SRT_EXPORT_OPENCV: return export_opencv_accept(c, why);
	case SRT_EXPORT_KALIBR: return export_kalibr_accept(c, why);
	case SRT_EXPORT_BASALT: return export_basalt_accept(c, why);
	case SRT_EXPORT_COLMAP: return export_colmap_accept(c, why);
	case SRT_EXPORT_NERFSTUDIO: return export_nerfstudio_accept(c, why);
	case SRT_EXPORT_TUM: return true; /* poses only: any camera has one */
	}
	*why = "is refused by an unknown format";
	return false;
}

/* Resolves the rig for format into out[0 .. n-1]: names, poses, each
 * camera's calibration as the format writes it. */
static bool resolve(enum srt_export_format format, const struct srt_export_camera *cameras,
		    size_t n, struct export_cam *out, struct srt_error *err)
{
	const char *fname = srt_export_name(format);
	if (!fname)
		return error_fail(err, SRT_ERR_INVALID, "export: unknown format %d", (int)format);
	if (n == 0 || !cameras)
		return error_fail(err, SRT_ERR_INVALID, "%s export: no cameras given", fname);
	for (size_t k = 0; k < n; k++) {
		const struct srt_export_camera *e = &cameras[k];
		if (!name_ok(e->name))
			return error_fail(err, SRT_ERR_INVALID,
					  "%s export: camera %zu: the name \"%s\" is not 1 to %d "
					  "characters of A-Z, a-z, 0-9, _ and -",
					  fname, k, e->name ? e->name : "", SRT_RIG_NAME_MAX - 1);
		for (size_t j = 0; j < k; j++)
			if (!strcmp(e->name, cameras[j].name))
				return error_fail(err, SRT_ERR_INVALID,
						  "%s export: two cameras are named %s", fname,
						  e->name);
		if (!e->cam)
			return error_fail(err, SRT_ERR_INVALID, "%s export: camera %s: no camera",
					  fname, e->name);
		if (!pose_finite(e->body_from_camera))
			return error_fail(err, SRT_ERR_INVALID,
					  "%s export: camera %s: body_from_camera is not finite "
					  "(or its quaternion is 0)",
					  fname, e->name);
		const struct srt_camera_desc *d;
		const struct camera *cam = camera_of(e->cam, &d);
		const struct camera_model *m = camera_model_of(cam->kind);
		struct export_cam *c = &out[k];
		*c = (struct export_cam){
			.name = e->name,
			.cam = cam,
			.model = m->name,
			.body_from_camera = e->body_from_camera,
			.why_not = "has no vision calibration form",
		};
		c->has_form = m->calibration && m->calibration(cam, &c->calib, &c->why_not);
		if (c->has_form)
			c->theta_image = export_image_theta(cam);
		const char *why = c->why_not;
		if (format != SRT_EXPORT_TUM && (!c->has_form || !accept(format, c, &why)))
			return error_fail(err, SRT_ERR_INVALID, "%s export: camera %s (%s model) %s",
					  fname, c->name, c->model, why);
	}
	if (format == SRT_EXPORT_NERFSTUDIO) {
		size_t culprit = 0;
		const char *why = "";
		if (!export_nerfstudio_rig(out, n, &culprit, &why))
			return error_fail(err, SRT_ERR_INVALID,
					  "nerfstudio export: camera %s (%s model): %s", out[culprit].name,
					  out[culprit].model, why);
	}
	return true;
}

bool srt_export_check(enum srt_export_format format, const struct srt_export_camera *cameras,
		      size_t ncameras, struct srt_error *err)
{
	struct export_cam *cams = calloc(ncameras ? ncameras : 1, sizeof *cams);
	if (!cams)
		return error_fail(err, SRT_ERR_NOMEM, "export: out of memory");
	bool ok = resolve(format, cameras, ncameras, cams, err);
	free(cams);
	return ok;
}

bool srt_export_write(enum srt_export_format format, const char *dir,
		      const struct srt_export_camera *cameras, size_t ncameras,
		      const struct srt_export_frame *frames, size_t nframes,
		      struct srt_error *err)
{
	struct stat st;
	if (!dir || !dir[0])
		return error_fail(err, SRT_ERR_INVALID, "export: no folder given");
	if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode))
		return error_fail(err, SRT_ERR_IO, "%s: is not a folder (the dataset's folder must "
				  "exist)", dir);
	if (nframes && !frames)
		return error_fail(err, SRT_ERR_INVALID, "export: %zu frames but none given", nframes);
	for (size_t f = 0; f < nframes; f++)
		if (!pose_finite(frames[f].world_from_body))
			return error_fail(err, SRT_ERR_INVALID,
					  "export: frame %zu: world_from_body is not finite (or its "
					  "quaternion is 0)",
					  f);
	struct export_cam *cams = calloc(ncameras ? ncameras : 1, sizeof *cams);
	if (!cams)
		return error_fail(err, SRT_ERR_NOMEM, "export: out of memory");
	bool ok = resolve(format, cameras, ncameras, cams, err);
	const struct export_job job = {
		.dir = dir, .cams = cams, .ncams = ncameras, .frames = frames, .nframes = nframes};
	if (ok) {
		switch (format) {
		case SRT_EXPORT_OPENCV: ok = export_opencv_write(&job, err); break;
		case SRT_EXPORT_KALIBR: ok = export_kalibr_write(&job, err); break;
		case SRT_EXPORT_BASALT: ok = export_basalt_write(&job, err); break;
		case SRT_EXPORT_COLMAP: ok = export_colmap_write(&job, err); break;
		case SRT_EXPORT_NERFSTUDIO: ok = export_nerfstudio_write(&job, err); break;
		case SRT_EXPORT_TUM: ok = export_tum_write(&job, err); break;
		}
	}
	free(cams);
	return ok;
}
