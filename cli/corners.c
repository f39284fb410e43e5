/* --corners and --target-yaml: where the scene's calibration targets'
 * inner corners are, in the world and in the image, and each target as
 * Kalibr's target YAML (docs/scene-format.md, "Calibration targets"). The
 * texts are made before the render; written with the image, all or
 * nothing: each into a temporary beside its file, renamed once the
 * image's outputs are written. */
#include <errno.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "corners.h"

/* A growing text. */
struct text {
	char *s;
	size_t n, cap;
	bool failed;
};

static void put(struct text *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void put(struct text *t, const char *fmt, ...)
{
	if (t->failed)
		return;
	for (;;) {
		va_list ap;
		va_start(ap, fmt);
		int w = vsnprintf(t->s ? t->s + t->n : NULL, t->s ? t->cap - t->n : 0, fmt, ap);
		va_end(ap);
		if (w < 0) {
			t->failed = true;
			return;
		}
		if (t->s && t->n + (size_t)w < t->cap) {
			t->n += (size_t)w;
			return;
		}
		size_t cap = (t->cap ? t->cap : 4096);
		while (cap <= t->n + (size_t)w)
			cap *= 2;
		char *p = realloc(t->s, cap);
		if (!p) {
			t->failed = true;
			return;
		}
		t->s = p;
		t->cap = cap;
	}
}

/* s as a JSON string's content: quotes, backslashes and control
 * characters escaped. */
static void put_string(struct text *t, const char *s)
{
	for (; *s; s++) {
		unsigned char c = (unsigned char)*s;
		if (c == '"' || c == '\\')
			put(t, "\\%c", c);
		else if (c < 32)
			put(t, "\\u%04x", c);
		else
			put(t, "%c", c);
	}
}

/* "dir/name.yaml" -> "dir/name-K.yaml" for target K of several. */
static char *numbered(const char *path, size_t k, size_t n)
{
	size_t len = strlen(path) + 24;
	char *p = malloc(len);
	if (!p)
		return NULL;
	if (n == 1) {
		snprintf(p, len, "%s", path);
		return p;
	}
	const char *slash = strrchr(path, '/'), *dot = strrchr(path, '.');
	if (!dot || (slash && dot < slash) || dot == (slash ? slash + 1 : path))
		dot = path + strlen(path);
	snprintf(p, len, "%.*s-%zu%s", (int)(dot - path), path, k, dot);
	return p;
}

static bool add_file(struct corner_files *cf, char *path, struct text *t)
{
	if (t->failed || !path || cf->n == CORNER_MAX_FILES) {
		free(path);
		free(t->s);
		fprintf(stderr, "sewerrt: %s\n", cf->n == CORNER_MAX_FILES
							? "--target-yaml: too many targets"
							: "out of memory");
		return false;
	}
	cf->files[cf->n++] = (struct corner_file){.path = path, .text = t->s, .len = t->n};
	return true;
}

/* Can path be written (a regular file or none yet, in a folder we may
 * write in; a read-only one only with --force)? Said when not, so that a
 * long render does not end in "cannot write". */
static bool writable(const char *path, bool force)
{
	struct stat st;
	if (stat(path, &st) == 0) {
		if (!S_ISREG(st.st_mode)) {
			fprintf(stderr, "sewerrt: %s: cannot write: %s\n", path,
				S_ISDIR(st.st_mode) ? "it is a folder" : "not a regular file");
			return false;
		}
		if (!force && access(path, W_OK) != 0) {
			fprintf(stderr, "sewerrt: %s: cannot write: the file is read-only (--force "
					"replaces it)\n", path);
			return false;
		}
	}
	const char *slash = strrchr(path, '/');
	char dir[4096];
	snprintf(dir, sizeof dir, "%.*s", slash ? (int)(slash - path) + (slash == path) : 1,
		 slash ? path : ".");
	if (access(dir, W_OK | X_OK) != 0) {
		fprintf(stderr, "sewerrt: %s: cannot write in %s: %s\n", path, dir, strerror(errno));
		return false;
	}
	return true;
}

bool corners_prepare(const struct options *o, const struct srt_scene *scene,
		     const struct srt_camera *cam, struct corner_files *cf)
{
	*cf = (struct corner_files){0};
	if (!o->corners && !o->target_yaml)
		return true;
	size_t nobj = srt_scene_object_count(scene), ntargets = 0;
	for (size_t i = 0; i < nobj; i++)
		ntargets += srt_scene_target_corners(scene, (int)i, NULL, 0) > 0;
	if (!ntargets) {
		fprintf(stderr, "sewerrt: --%s: the scene has no calibration target (an object of "
				"type \"target\")\n", o->corners ? "corners" : "target-yaml");
		return false;
	}
	struct text json = {0};
	put(&json, "{\n  \"image\": \"");
	put_string(&json, o->outputs[0].path);
	put(&json, "\",\n  \"width\": %d,\n  \"height\": %d,\n"
		   "  \"camera\": \"%s\",\n"
		   "  \"pixels\": \"continuous: (0, 0) is the top-left corner of the image, "
		   "pixel (x, y) spans [x, x+1) x [y, y+1); OpenCV's coordinates are these - 0.5\",\n"
		   "  \"targets\": [",
	    srt_camera_width(cam), srt_camera_height(cam),
	    srt_camera_model_name(srt_camera_kind_of(cam)));
	size_t t = 0;
	for (size_t i = 0; i < nobj; i++) {
		size_t n = srt_scene_target_corners(scene, (int)i, NULL, 0);
		if (!n)
			continue;
		struct srt_vec3 *c = malloc(n * sizeof *c);
		double *pts = malloc(n * 3 * sizeof *pts), *px = malloc(n * 2 * sizeof *px);
		uint8_t *valid = malloc(n);
		if (!c || !pts || !px || !valid) {
			free(c), free(pts), free(px), free(valid), free(json.s);
			fprintf(stderr, "sewerrt: out of memory\n");
			corners_discard(cf);
			return false;
		}
		srt_scene_target_corners(scene, (int)i, c, n);
		for (size_t k = 0; k < n; k++)
			pts[3 * k] = c[k].x, pts[3 * k + 1] = c[k].y, pts[3 * k + 2] = c[k].z;
		size_t nvisible = srt_camera_project_points(cam, n, pts, px, valid);
		struct srt_target tg;
		srt_scene_target(scene, (int)i, &tg);
		size_t cols = (size_t)tg.cols - 1, rows = (size_t)tg.rows - 1;
		double square = tg.square;
		put(&json, "%s\n    {\"object\": %zu, \"inner_rows\": %zu, \"inner_cols\": %zu, "
			   "\"square\": %.17g, \"visible\": %zu,\n     \"corners\": [",
		    t ? "," : "", i, rows, cols, square, nvisible);
		for (size_t k = 0; k < n; k++) {
			put(&json, "%s\n      {\"row\": %zu, \"col\": %zu, \"world\": [%.17g, %.17g, "
				   "%.17g], ",
			    k ? "," : "", k / cols, k % cols, c[k].x, c[k].y, c[k].z);
			if (valid[k])
				put(&json, "\"pixel\": [%.17g, %.17g], \"visible\": true}", px[2 * k],
				    px[2 * k + 1]);
			else
				put(&json, "\"pixel\": null, \"visible\": false}");
		}
		put(&json, "]}");
		if (o->target_yaml) {
			/* Kalibr's checkerboard target: inner corners, spacing
			 * in metres (a scene unit taken as a metre) */
			struct text y = {0};
			put(&y, "# sewerrt: calibration target, object %zu of the scene\n"
				"target_type: 'checkerboard'\n"
				"targetCols: %zu\ntargetRows: %zu\n"
				"rowSpacingMeters: %.17g\ncolSpacingMeters: %.17g\n",
			    i, cols, rows, square, square);
			if (!add_file(cf, numbered(o->target_yaml, t, ntargets), &y)) {
				free(c), free(pts), free(px), free(valid), free(json.s);
				corners_discard(cf);
				return false;
			}
		}
		free(c), free(pts), free(px), free(valid);
		t++;
	}
	put(&json, "\n  ]\n}\n");
	if (o->corners) {
		char *path = strdup(o->corners);
		if (!add_file(cf, path, &json)) {
			corners_discard(cf);
			return false;
		}
	} else {
		free(json.s);
	}
	/* as the image's outputs: refuse now what could not be written later */
	for (size_t k = 0; k < cf->n; k++) {
		if (!writable(cf->files[k].path, o->force)) {
			corners_discard(cf);
			return false;
		}
		/* --corners and a one-target --target-yaml may name one file */
		for (size_t j = 0; j < k; j++) {
			if (!strcmp(cf->files[k].path, cf->files[j].path)) {
				fprintf(stderr, "sewerrt: %s: named for two outputs\n",
					cf->files[k].path);
				corners_discard(cf);
				return false;
			}
		}
		for (size_t j = 0; j < o->noutputs; j++) {
			if (!strcmp(cf->files[k].path, o->outputs[j].path)) {
				fprintf(stderr, "sewerrt: %s: named for two outputs\n",
					cf->files[k].path);
				corners_discard(cf);
				return false;
			}
		}
	}
	return true;
}

bool corners_write_temps(struct corner_files *cf)
{
	for (size_t k = 0; k < cf->n; k++) {
		struct corner_file *f = &cf->files[k];
		size_t len = strlen(f->path) + 40;
		f->tmp = malloc(len);
		if (!f->tmp) {
			fprintf(stderr, "sewerrt: out of memory\n");
			return false;
		}
		snprintf(f->tmp, len, "%s.tmp-%ld", f->path, (long)getpid());
		FILE *fp = fopen(f->tmp, "wx");
		if (!fp) {
			fprintf(stderr, "sewerrt: %s: cannot write: %s\n", f->path, strerror(errno));
			free(f->tmp);
			f->tmp = NULL;
			return false;
		}
		bool ok = fwrite(f->text, 1, f->len, fp) == f->len;
		ok = (fclose(fp) == 0) && ok;
		if (!ok) {
			fprintf(stderr, "sewerrt: %s: cannot write: %s\n", f->path, strerror(errno));
			return false;
		}
	}
	return true;
}

bool corners_commit(struct corner_files *cf)
{
	bool ok = true;
	for (size_t k = 0; k < cf->n; k++) {
		struct corner_file *f = &cf->files[k];
		if (f->tmp && rename(f->tmp, f->path) != 0) {
			fprintf(stderr, "sewerrt: %s: cannot write: %s\n", f->path, strerror(errno));
			ok = false;
		} else {
			free(f->tmp);
			f->tmp = NULL;
		}
	}
	corners_discard(cf);
	return ok;
}

void corners_discard(struct corner_files *cf)
{
	for (size_t k = 0; k < cf->n; k++) {
		struct corner_file *f = &cf->files[k];
		if (f->tmp)
			unlink(f->tmp);
		free(f->tmp);
		free(f->path);
		free(f->text);
	}
	*cf = (struct corner_files){0};
}
