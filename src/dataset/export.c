/* The calibration and pose exports (srt_export_*, sewerrt.h): the formats
 * by name, the rig resolved into each camera's calibration through its
 * model's hook (camera/calibration.h), the conversions between families
 * (here only, for every format), and the dispatch over the formats, one
 * file each (export_format.h). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "camera/camera.h"
#include "camera/model.h"
#include "core/error.h"
#include "core/temp_file.h"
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

/* ---- conversions between families ----------------------------------------- */

bool export_ucm_as_omni(struct camera_calibration *c, const char **why)
{
	if (c->family == CALIB_EUCM && c->beta == 1) {
		c->family = CALIB_UCM;
		c->beta = 0;
	}
	if (c->family != CALIB_UCM) {
		*why = "is not a unified model";
		return false;
	}
	if (!(c->alpha < 1)) {
		*why = "is the unified model at alpha = 1 (an orthographic fisheye), whose Mei "
		       "form would have xi = alpha / (1 - alpha) infinite";
		return false;
	}
	double s = 1 - c->alpha;
	c->family = CALIB_OMNI_RADTAN;
	c->xi = c->alpha / s;
	c->fx /= s;
	c->fy /= s;
	c->alpha = 0;
	c->k1 = c->k2 = c->p1 = c->p2 = 0;
	c->radius_max = INFINITY;
	return true;
}

bool export_omni_as_ucm(struct camera_calibration *c, const char **why)
{
	if (c->family != CALIB_OMNI_RADTAN) {
		*why = "is not Mei's model";
		return false;
	}
	if (c->k1 != 0 || c->k2 != 0 || c->p1 != 0 || c->p2 != 0) {
		*why = "has Mei's radial-tangential distortion (k1, k2, p1, p2 not all 0), which the "
		       "unified model it would become has not";
		return false;
	}
	double s = 1 + c->xi; /* xi >= 0: alpha in [0, 1) */
	c->family = CALIB_UCM;
	c->alpha = c->xi / s;
	c->fx /= s;
	c->fy /= s;
	c->xi = 0;
	c->radius_max = INFINITY;
	return true;
}

bool export_ucm_as_eucm(struct camera_calibration *c)
{
	if (c->family != CALIB_UCM)
		return false;
	c->family = CALIB_EUCM;
	c->beta = 1;
	return true;
}

/* ---- poses, numbers, files ---------------------------------------------------- */

struct srt_pose export_world_from_camera(const struct export_job *job, size_t f, size_t c)
{
	return srt_pose_compose(job->frames[f].world_from_body, job->cams[c].body_from_camera);
}

void export_camera_from_body(const struct export_cam *c, double r[3][3], double t[3])
{
	struct srt_pose p = srt_pose_inverse(c->body_from_camera);
	srt_pose_rotation(p, r);
	t[0] = p.t.x;
	t[1] = p.t.y;
	t[2] = p.t.z;
}

const char *export_num(char buf[EXPORT_NUM], double v)
{
	if (v == 0)
		v = 0; /* -0 as 0 */
	for (int digits = 15; digits <= 17; digits++) {
		snprintf(buf, EXPORT_NUM, "%.*g", digits, v);
		if (strtod(buf, NULL) == v || digits == 17)
			break;
	}
	return buf;
}

const char *export_yaml_num(char buf[EXPORT_NUM], double v)
{
	export_num(buf, v);
	if (!strchr(buf, '.') && isfinite(v)) {
		/* "1e-05" -> "1.0e-05", "500" -> "500.0" */
		char *e = strchr(buf, 'e');
		size_t at = e ? (size_t)(e - buf) : strlen(buf);
		memmove(buf + at + 2, buf + at, strlen(buf + at) + 1);
		buf[at] = '.';
		buf[at + 1] = '0';
	}
	return buf;
}

char *export_path(const char *dir, const char *rel, struct srt_error *err)
{
	size_t n = strlen(dir), len = n + strlen(rel) + 2;
	char *p = malloc(len);
	if (!p) {
		error_fail(err, SRT_ERR_NOMEM, "%s: out of memory", dir);
		return NULL;
	}
	snprintf(p, len, "%s%s%s", dir, n && dir[n - 1] == '/' ? "" : "/", rel);
	return p;
}

bool export_make_folders(const char *dir, const char *rel, struct srt_error *err)
{
	char *path = export_path(dir, rel, err);
	if (!path)
		return false;
	bool ok = true;
	/* each prefix of rel in turn: dir/a, dir/a/b, ... */
	for (char *s = path + strlen(path) - strlen(rel); ok; s++) {
		if (*s != '/' && *s != '\0')
			continue;
		char c = *s;
		*s = '\0';
		struct stat st;
		if (mkdir(path, 0777) != 0 && errno != EEXIST)
			ok = error_fail(err, SRT_ERR_IO, "%s: cannot create the folder: %s", path,
					strerror(errno));
		else if (stat(path, &st) != 0 || !S_ISDIR(st.st_mode))
			ok = error_fail(err, SRT_ERR_IO, "%s: is not a folder", path);
		*s = c;
		if (!c)
			break;
	}
	free(path);
	return ok;
}

char **export_camera_paths(const struct export_job *job, const char *prefix,
			   const char *suffix, struct srt_error *err)
{
	char **paths = calloc(job->ncams ? job->ncams : 1, sizeof *paths);
	for (size_t k = 0; paths && k < job->ncams; k++) {
		size_t len = strlen(prefix) + strlen(job->cams[k].name) + strlen(suffix) + 1;
		if (!(paths[k] = malloc(len))) {
			export_free_paths(paths, k);
			paths = NULL;
			break;
		}
		snprintf(paths[k], len, "%s%s%s", prefix, job->cams[k].name, suffix);
	}
	if (!paths)
		error_fail(err, SRT_ERR_NOMEM, "%s: out of memory", job->dir);
	return paths;
}

void export_free_paths(char **paths, size_t n)
{
	for (size_t k = 0; paths && k < n; k++)
		free(paths[k]);
	free(paths);
}

struct write_ctx {
	const struct export_job *job;
	size_t index;
	export_write_fn fn;
};

static bool write_one(FILE *f, const char *path, void *ctx, struct srt_error *err)
{
	const struct write_ctx *w = ctx;
	if (!w->fn(f, path, w->job, w->index, err))
		return false;
	return !ferror(f) ||
	       error_fail(err, SRT_ERR_IO, "%s: write failed: %s", path, strerror(errno));
}

bool export_write_files(const struct export_job *job, const char *const *paths, size_t n,
			export_write_fn fn, struct srt_error *err)
{
	struct temp_output *files = calloc(n ? n : 1, sizeof *files);
	struct write_ctx *ctx = calloc(n ? n : 1, sizeof *ctx);
	bool ok = files && ctx;
	if (!ok)
		error_fail(err, SRT_ERR_NOMEM, "%s: out of memory", job->dir);
	for (size_t k = 0; ok && k < n; k++) {
		ctx[k] = (struct write_ctx){.job = job, .index = k, .fn = fn};
		files[k] = (struct temp_output){.path = export_path(job->dir, paths[k], err),
						.fn = write_one,
						.ctx = &ctx[k]};
		ok = files[k].path != NULL;
	}
	ok = ok && temp_write_all(files, n, err);
	for (size_t k = 0; files && k < n; k++)
		free((char *)files[k].path);
	free(files);
	free(ctx);
	return ok;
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

/* The largest angle from the axis of a ray the image holds: the ray of a
 * corner (the radial families' angle grows with the normalised radius,
 * largest over the image rectangle at a corner), or theta_max where a
 * corner lies past the valid field and the image holds the whole of it. */
static double image_theta(const struct camera *cam, const struct camera_model *m)
{
	double worst = 0;
	for (int k = 0; k < 4; k++) {
		double px = k & 1 ? cam->width : 0, py = k & 2 ? cam->height : 0;
		struct vec3 d;
		if (m->unproject && m->unproject(cam, px, py, &d))
			worst = fmax(worst, camera_theta_of(d));
		else
			worst = cam->theta_max;
	}
	return fmin(worst, cam->theta_max);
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
			c->theta_image = image_theta(cam, m);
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
