/* What the exports' formats share (export_format.h): the conversions
 * between calibration families (here only, for every format), the poses,
 * numbers written so that they read back exactly, and the files, written
 * all or nothing under the dataset's folder. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "camera/model.h"
#include "core/error.h"
#include "core/folder.h"
#include "core/temp_file.h"
#include "dataset/export_format.h"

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
	bool ok = path && folder_make(path, err);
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

/* The largest angle from the axis of a ray the image holds: the ray of a
 * corner (the radial families' angle grows with the normalised radius,
 * largest over the image rectangle at a corner), or theta_max where a
 * corner lies past the valid field and the image holds the whole of it. */
double export_image_theta(const struct camera *cam)
{
	const struct camera_model *m = camera_model_of(cam->kind);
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
