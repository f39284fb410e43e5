/* A dataset: every frame of a trajectory through every camera of a rig,
 * rendered in one process (the scene loaded and committed once), with the
 * calibration and poses vision tools read. docs/datasets.md gives the
 * folder's layout and the conventions; the public header states the
 * rules (srt_dataset_write).
 *
 * What makes a stopped run safe to go on with: dataset.json, written
 * first, is a pure function of what the dataset is made of (no clock, no
 * host), so a resume compares it byte for byte to tell the same dataset
 * from another; each image's files are one output set of
 * srt_write_outputs, renamed into place only once all are written; and
 * a render depends on the seed alone, not on threads or timing, so the
 * images a resume renders are the bytes an uninterrupted run writes. */
#include <cJSON.h>
#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "core/clock.h"
#include "camera/camera.h"
#include "core/error.h"
#include "core/folder.h"
#include "core/temp_file.h"
#include "dataset/writer.h"
#include "load/file_check.h"

#define MANIFEST "dataset.json"

/* The per-image files: the folder each goes to (under the camera's), its
 * extension and what it holds. One table, read by the layout, the
 * manifest, the resume and the overwrite. */
static const struct image_file {
	unsigned flag;
	const char *folder, *ext;
	enum srt_output_kind kind;
	unsigned aovs; /* the ground truth it needs */
	const char *doc;
} image_files[] = {
	{SRT_DATASET_PNG, "color", "png", SRT_OUTPUT_COLOR, 0, "colour, 8-bit sRGB PNG"},
	{SRT_DATASET_EXR, "exr", "exr", SRT_OUTPUT_COLOR, SRT_AOV_ALL,
	 "OpenEXR: R G B mask Z distance N.x N.y N.z P.x P.y P.z id, the camera in the header"},
	{SRT_DATASET_DEPTH16, "depth", "png", SRT_OUTPUT_DEPTH16, SRT_AOV_DEPTH,
	 "depth along the view axis, 16-bit PNG, depth_scale units a scene unit, 0: none"},
	{SRT_DATASET_MASK, "mask", "png", SRT_OUTPUT_MASK, 0, "255 where the camera gives a ray"},
};
#define NFILES (sizeof image_files / sizeof image_files[0])
_Static_assert(NFILES <= WRITER_MAX_FILES, "an image's files fit a writer's slot");

struct frame {
	const char *stamp;
	double seconds;
	struct srt_pose body; /* world_from_body */
};

struct run {
	const struct srt_scene *scene;
	const struct srt_dataset_settings *ds;
	unsigned files;
	int ncams;
	struct srt_rig_camera rig[SRT_RIG_MAX_CAMERAS];
	struct srt_camera *intrinsic[SRT_RIG_MAX_CAMERAS]; /* at the body's origin */
	int width[SRT_RIG_MAX_CAMERAS], height[SRT_RIG_MAX_CAMERAS];
	struct frame *frames;
	size_t nframes;
	unsigned exports;
	char skipped[SRT_EXPORT_COUNT][1024]; /* why an automatic export was left out */
	/* progress */
	struct srt_dataset_progress progress;
	uint64_t rays_before; /* of the images finished */
	double start;
	bool cancelled;
};

static bool join(char *out, const char *a, const char *b, struct srt_error *err)
{
	int n = snprintf(out, PATH_SIZE, "%s/%s", a, b);
	return (n > 0 && n < PATH_SIZE) ||
	       error_fail(err, SRT_ERR_INVALID, "%s: the path %s/%s is too long", a, a, b);
}

/* INDEX_STAMP, the name of frame i's files. */
static bool image_path(const struct run *r, int cam, size_t i, const struct image_file *f,
		       char *out, struct srt_error *err)
{
	int n = snprintf(out, PATH_SIZE, "%s/%s/%06zu_%s.%s", r->rig[cam].name, f->folder, i,
			 r->frames[i].stamp, f->ext);
	return (n > 0 && n < PATH_SIZE) ||
	       error_fail(err, SRT_ERR_INVALID, "%s: frame %zu's path is too long", r->ds->dir, i);
}

static bool full_path(const struct run *r, const char *rel, char *out, struct srt_error *err)
{
	return join(out, r->ds->dir, rel, err);
}

static bool exists(const char *path)
{
	struct stat s;
	return stat(path, &s) == 0 && S_ISREG(s.st_mode);
}

/* ---- the manifest ------------------------------------------------------- */

static cJSON *pose_json(struct srt_pose p)
{
	cJSON *o = cJSON_CreateObject();
	const double t[3] = {p.t.x, p.t.y, p.t.z};
	cJSON_AddItemToObject(o, "translation", cJSON_CreateDoubleArray(t, 3));
	cJSON_AddItemToObject(o, "rotation", cJSON_CreateDoubleArray(p.q, 4));
	return o;
}

/* What the dataset is, deterministically: a resume compares it byte for
 * byte. */
static char *manifest_text(const struct run *r, const struct srt_render_settings *st)
{
	cJSON *root = cJSON_CreateObject();
	if (!root)
		return NULL;
	cJSON_AddStringToObject(root, "format", "sewerrt dataset");
	cJSON_AddNumberToObject(root, "version", 1);
	cJSON_AddStringToObject(root, "sewerrt", SRT_VERSION_STRING);
	cJSON_AddStringToObject(root, "source", r->ds->source ? r->ds->source : "");
	cJSON *conv = cJSON_AddObjectToObject(root, "conventions");
	cJSON_AddStringToObject(conv, "poses",
				"a_from_b maps coordinates in frame b to frame a: p_a = R(q) p_b + t");
	cJSON_AddStringToObject(conv, "quaternion", "x, y, z, w (Hamilton, unit)");
	cJSON_AddStringToObject(conv, "camera_frame",
				"OpenCV: x right, y down, z forward, origin the centre of projection");
	cJSON_AddStringToObject(conv, "body", "frames[].world_from_body; "
				"cameras[].body_from_camera");
	cJSON_AddStringToObject(conv, "pixels", "continuous: (0, 0) the top-left corner of the "
				"image, the centre of pixel (x, y) at (x + 0.5, y + 0.5)");
	cJSON_AddStringToObject(conv, "files", "CAMERA/FOLDER/INDEX_STAMP.EXT, INDEX from 000000");

	cJSON *files = cJSON_AddArrayToObject(root, "files");
	for (size_t f = 0; f < NFILES; f++) {
		if (!(r->files & image_files[f].flag))
			continue;
		cJSON *o = cJSON_CreateObject();
		cJSON_AddStringToObject(o, "folder", image_files[f].folder);
		cJSON_AddStringToObject(o, "extension", image_files[f].ext);
		cJSON_AddStringToObject(o, "holds", image_files[f].doc);
		if (image_files[f].flag == SRT_DATASET_DEPTH16)
			cJSON_AddNumberToObject(o, "depth_scale",
						r->ds->depth_scale > 0 ? r->ds->depth_scale : 5000);
		if (image_files[f].flag == SRT_DATASET_EXR)
			cJSON_AddStringToObject(o, "precision",
						r->ds->flags & SRT_DATASET_HALF ? "half" : "float");
		cJSON_AddItemToArray(files, o);
	}

	cJSON *render = cJSON_AddObjectToObject(root, "render");
	cJSON_AddNumberToObject(render, "max_depth", st->max_depth);
	cJSON_AddNumberToObject(render, "samples", st->samples > 1 ? st->samples : 1);
	cJSON_AddNumberToObject(render, "seed", (double)st->seed);
	cJSON_AddNumberToObject(render, "adaptive", st->adaptive);
	cJSON_AddNumberToObject(render, "min_weight", st->min_weight);

	cJSON *cams = cJSON_AddArrayToObject(root, "cameras");
	for (int c = 0; c < r->ncams; c++) {
		cJSON *o = cJSON_CreateObject();
		cJSON_AddStringToObject(o, "name", r->rig[c].name);
		cJSON_AddStringToObject(o, "model",
					srt_camera_model_name(srt_camera_kind_of(r->intrinsic[c])));
		cJSON_AddNumberToObject(o, "width", r->width[c]);
		cJSON_AddNumberToObject(o, "height", r->height[c]);
		cJSON_AddItemToObject(o, "body_from_camera", pose_json(r->rig[c].body_from_camera));
		const struct srt_camera_desc *d;
		const struct camera *made = camera_of(r->intrinsic[c], &d);
		cJSON *camfile = camera_json_document(made, d);
		if (camfile)
			cJSON_AddItemToObject(o, "camera_at_body_origin", camfile);
		cJSON_AddItemToArray(cams, o);
	}

	cJSON *ex = cJSON_AddObjectToObject(root, "exports");
	cJSON *written = cJSON_AddArrayToObject(ex, "written");
	cJSON *skipped = cJSON_AddArrayToObject(ex, "left_out");
	for (int f = 0; f < SRT_EXPORT_COUNT; f++) {
		if (r->exports & (1u << f)) {
			cJSON_AddItemToArray(written, cJSON_CreateString(srt_export_name(f)));
		} else if (r->skipped[f][0]) {
			cJSON *o = cJSON_CreateObject();
			cJSON_AddStringToObject(o, "format", srt_export_name(f));
			cJSON_AddStringToObject(o, "why", r->skipped[f]);
			cJSON_AddItemToArray(skipped, o);
		}
	}

	cJSON *frames = cJSON_AddArrayToObject(root, "frames");
	for (size_t i = 0; i < r->nframes; i++) {
		cJSON *o = cJSON_CreateObject();
		cJSON_AddNumberToObject(o, "index", (double)i);
		cJSON_AddStringToObject(o, "stamp", r->frames[i].stamp);
		cJSON_AddNumberToObject(o, "seconds", r->frames[i].seconds);
		cJSON_AddItemToObject(o, "world_from_body", pose_json(r->frames[i].body));
		cJSON_AddItemToArray(frames, o);
	}
	char *text = cJSON_Print(root);
	cJSON_Delete(root);
	return text;
}

static bool write_text(FILE *f, const char *path, void *ctx, struct srt_error *err)
{
	const char *text = ctx;
	return (fputs(text, f) >= 0 && fputc('\n', f) != EOF) ||
	       error_fail(err, SRT_ERR_IO, "%s: write failed: %s", path, strerror(errno));
}

/* ---- the folder --------------------------------------------------------- */

/* A frame file's name: six or more digits, '_', a stamp, .png or .exr. */
static bool frame_file_name(const char *name)
{
	size_t digits = strspn(name, "0123456789");
	if (digits < 6 || name[digits] != '_')
		return false;
	const char *dot = strrchr(name, '.');
	return dot && (!strcmp(dot, ".png") || !strcmp(dot, ".exr"));
}

/* --overwrite: the frames of the dataset the folder held go, so that none
 * of them outlives it (a shorter trajectory would leave the old tail);
 * only names the layout writes, in the folders its manifest lists. */
static bool remove_old(const char *dir, const char *old_text, struct srt_error *err)
{
	cJSON *old = cJSON_Parse(old_text);
	cJSON *cams = cJSON_GetObjectItemCaseSensitive(old, "cameras");
	const cJSON *c;
	bool ok = true;
	cJSON_ArrayForEach(c, cams) {
		const char *name = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(c, "name"));
		if (!name || !name[0] || strchr(name, '/') || !strcmp(name, "..") || !strcmp(name, "."))
			continue;
		for (size_t f = 0; f < NFILES && ok; f++) {
			char folder[PATH_SIZE];
			if (snprintf(folder, sizeof folder, "%s/%s/%s", dir, name,
				     image_files[f].folder) >= (int)sizeof folder)
				continue;
			DIR *d = opendir(folder);
			if (!d)
				continue;
			struct dirent *e;
			while (ok && (e = readdir(d))) {
				char path[PATH_SIZE];
				if (!frame_file_name(e->d_name) ||
				    snprintf(path, sizeof path, "%s/%s", folder, e->d_name) >=
					    (int)sizeof path)
					continue;
				if (unlink(path) != 0 && errno != ENOENT)
					ok = error_fail(err, SRT_ERR_IO,
							"%s: cannot remove the old frame: %s", path,
							strerror(errno));
			}
			closedir(d);
			rmdir(folder); /* when empty; else it holds the user's files */
		}
	}
	cJSON_Delete(old);
	return ok;
}

/* The folder's state against this run's flags; writes nothing. *old_text
 * holds the dataset.json the folder has, if any. */
static bool check_folder(const struct run *r, const char *manifest, char **old_text,
			 struct srt_error *err)
{
	const char *dir = r->ds->dir;
	char path[PATH_SIZE];
	if (!join(path, dir, MANIFEST, err))
		return false;
	struct stat s;
	if (stat(dir, &s) == 0 && !S_ISDIR(s.st_mode))
		return error_fail(err, SRT_ERR_INVALID, "%s: is not a folder", dir);
	/* images alone go on with the dataset another process laid out */
	bool resume = r->ds->flags & (SRT_DATASET_RESUME | SRT_DATASET_IMAGES_ONLY);
	bool overwrite = r->ds->flags & SRT_DATASET_OVERWRITE;
	size_t old_len;
	/* one that cannot be read holds no dataset, as one that is not there */
	*old_text = exists(path) ? file_read_text(path, "the dataset's description", 1u << 30,
						   &old_len, NULL)
				 : NULL;
	if (*old_text) {
		/* the file is the text and a newline (write_text) */
		size_t len = strlen(manifest);
		if (resume && !strncmp(*old_text, manifest, len) && !strcmp(*old_text + len, "\n"))
			return true;
		if (resume)
			return error_fail(err, SRT_ERR_INVALID,
					  "%s: holds a different dataset (its %s differs from this "
					  "run's: another scene, trajectory, rig or settings); "
					  "--overwrite replaces it", dir, MANIFEST);
		if (overwrite)
			return true;
		return error_fail(err, SRT_ERR_INVALID,
				  "%s: already holds a dataset; --resume goes on with it, "
				  "--overwrite replaces it", dir);
	}
	if (resume)
		return error_fail(err, SRT_ERR_INVALID, "%s: holds no dataset (%s) to resume", dir,
				  MANIFEST);
	if (!overwrite && !folder_empty(dir))
		return error_fail(err, SRT_ERR_INVALID,
				  "%s: is not empty and holds no dataset; give an empty or new "
				  "folder (or --overwrite to write into it)", dir);
	return true;
}

/* ---- rendering ---------------------------------------------------------- */

static bool tile_done(void *ctx, const struct srt_progress *p)
{
	struct run *r = ctx;
	if (!r->ds->progress)
		return true;
	r->progress.image_share = p->tiles ? (double)p->tiles_done / p->tiles : 1.0;
	r->progress.rays = r->rays_before + p->rays;
	r->progress.seconds = clock_seconds() - r->start;
	if (!r->ds->progress(r->ds->progress_ctx, &r->progress))
		r->cancelled = true;
	return !r->cancelled;
}

static bool report(struct run *r)
{
	r->progress.image_share = 0;
	r->progress.rays = r->rays_before;
	r->progress.seconds = clock_seconds() - r->start;
	if (r->ds->progress && !r->ds->progress(r->ds->progress_ctx, &r->progress))
		r->cancelled = true;
	return !r->cancelled;
}

/* The image of camera c at frame i rendered into slot p and handed to
 * the writer. */
static bool render_image(struct run *r, const struct srt_render_settings *base, int c,
			 size_t i, struct pending *p, struct writer *w,
			 struct srt_dataset_stats *stats, struct srt_error *err)
{
	struct srt_camera_desc desc;
	if (!srt_scene_rig_camera_at(r->scene, c, r->frames[i].body, &desc, NULL, NULL, err))
		return false;
	struct srt_render_settings st = *base;
	st.width = r->width[c];
	st.height = r->height[c];
	st.progress = tile_done;
	st.progress_ctx = r;
	st.next_tile = NULL; /* the dataset spreads images, not tiles */
	st.tile_ctx = NULL;
	p->n = 0;
	for (size_t f = 0; f < NFILES; f++) {
		if (!(r->files & image_files[f].flag))
			continue;
		char rel[PATH_SIZE];
		if (!image_path(r, c, i, &image_files[f], rel, err) ||
		    !full_path(r, rel, p->paths[p->n], err))
			return false;
		st.aovs |= image_files[f].aovs;
		p->out[p->n] = (struct srt_output){
			.kind = image_files[f].kind,
			.path = p->paths[p->n],
			.flags = image_files[f].flag == SRT_DATASET_EXR &&
					 (r->ds->flags & SRT_DATASET_HALF)
				 ? SRT_OUTPUT_HALF
				 : 0,
			.depth_scale = r->ds->depth_scale,
		};
		p->n++;
	}
	struct srt_error e = {0};
	p->cam = srt_camera_create(&desc, st.width, st.height, &e);
	if (!p->cam)
		return error_fail(err, e.code, "camera %s at frame %zu (%s): %s", r->rig[c].name, i,
				  r->frames[i].stamp, e.message);
	struct srt_render_stats rs;
	p->img = srt_render(r->scene, p->cam, &st, &rs, err);
	if (!p->img) {
		pending_clear(p);
		if (r->cancelled)
			error_fail(err, SRT_ERR_STATE, "%s: cancelled after %zu of %zu images",
				   r->ds->dir, r->progress.images_done, r->progress.images);
		return false;
	}
	stats->render_seconds += rs.seconds;
	uint64_t rays = rs.primary_rays + rs.secondary_rays + rs.shadow_rays;
	stats->rays += rays;
	r->rays_before += rays;
	return writer_submit(w, p, err);
}

static bool image_complete(const struct run *r, int c, size_t i)
{
	for (size_t f = 0; f < NFILES; f++) {
		char rel[PATH_SIZE], path[PATH_SIZE];
		if (!(r->files & image_files[f].flag))
			continue;
		if (!image_path(r, c, i, &image_files[f], rel, NULL) ||
		    !full_path(r, rel, path, NULL) || !exists(path))
			return false;
	}
	return true;
}

/* ---- set-up ------------------------------------------------------------- */

static bool load_frames(struct run *r, const struct srt_trajectory *traj, struct srt_error *err)
{
	r->nframes = traj ? srt_trajectory_count(traj) : 1;
	if (r->nframes == 0)
		return error_fail(err, SRT_ERR_INVALID, "the trajectory has no poses");
	if (r->nframes > SRT_DATASET_MAX_FRAMES)
		return error_fail(err, SRT_ERR_INVALID,
				  "%s: the trajectory has %zu poses; a dataset holds at most %d "
				  "frames (split the trajectory)", r->ds->dir, r->nframes,
				  SRT_DATASET_MAX_FRAMES);
	r->frames = calloc(r->nframes, sizeof *r->frames);
	if (!r->frames)
		return error_fail(err, SRT_ERR_NOMEM, "out of memory for %zu frames", r->nframes);
	if (!traj) {
		r->frames[0] = (struct frame){.stamp = "0.000000000",
					      .body = srt_scene_rig_body(r->scene)};
		return true;
	}
	for (size_t i = 0; i < r->nframes; i++)
		if (!srt_trajectory_pose(traj, i, &r->frames[i].seconds, &r->frames[i].stamp,
					 &r->frames[i].body))
			return error_fail(err, SRT_ERR_STATE, "the trajectory's pose %zu is missing", i);
	return true;
}

static bool make_cameras(struct run *r, const struct srt_render_settings *st,
			 struct srt_error *err)
{
	r->ncams = srt_scene_rig_count(r->scene);
	if (r->ncams < 1 || r->ncams > SRT_RIG_MAX_CAMERAS)
		return error_fail(err, SRT_ERR_INVALID, "the rig has %d cameras (1..%d)", r->ncams,
				  SRT_RIG_MAX_CAMERAS);
	for (int c = 0; c < r->ncams; c++) {
		if (!srt_scene_rig_camera(r->scene, c, &r->rig[c]))
			return error_fail(err, SRT_ERR_STATE, "rig camera %d is missing", c);
		struct srt_camera_desc d;
		if (!srt_scene_rig_camera_at(r->scene, c, srt_pose_identity(), &d, NULL, NULL, err))
			return false;
		/* the camera's own size, else the settings' */
		r->width[c] = r->rig[c].width > 0 ? r->rig[c].width : st->width;
		r->height[c] = r->rig[c].height > 0 ? r->rig[c].height : st->height;
		struct srt_error e = {0};
		r->intrinsic[c] = srt_camera_create(&d, r->width[c], r->height[c], &e);
		if (!r->intrinsic[c])
			return error_fail(err, e.code, "camera %s: %s", r->rig[c].name, e.message);
	}
	return true;
}

static bool choose_exports(struct run *r, struct srt_error *err)
{
	struct srt_export_camera ec[SRT_RIG_MAX_CAMERAS];
	for (int c = 0; c < r->ncams; c++)
		ec[c] = (struct srt_export_camera){.name = r->rig[c].name, .cam = r->intrinsic[c],
						   .body_from_camera = r->rig[c].body_from_camera};
	unsigned asked = r->ds->exports;
	bool automatic = asked & SRT_DATASET_EXPORTS_AUTO;
	/* COLMAP's images.txt and nerfstudio's frames name each frame's image */
	bool images = false;
	for (size_t f = 0; f < NFILES; f++)
		images = images || ((r->files & image_files[f].flag) &&
				    image_files[f].kind == SRT_OUTPUT_COLOR);
	for (int f = 0; f < SRT_EXPORT_COUNT; f++) {
		if (!automatic && !(asked & (1u << f)))
			continue;
		struct srt_error why = {0};
		if ((f == SRT_EXPORT_COLMAP || f == SRT_EXPORT_NERFSTUDIO) && !images) {
			error_fail(&why, SRT_ERR_INVALID,
				   "%s export: names each frame's image, and the dataset writes "
				   "none (its files have neither png nor exr)", srt_export_name(f));
		} else if (srt_export_check(f, ec, (size_t)r->ncams, &why)) {
			r->exports |= 1u << f;
			continue;
		}
		if (automatic) {
			snprintf(r->skipped[f], sizeof r->skipped[f], "%s", why.message);
		} else {
			if (err)
				*err = why;
			return false;
		}
	}
	return true;
}

static bool write_exports(struct run *r, struct srt_error *err)
{
	struct srt_export_camera ec[SRT_RIG_MAX_CAMERAS];
	for (int c = 0; c < r->ncams; c++)
		ec[c] = (struct srt_export_camera){.name = r->rig[c].name, .cam = r->intrinsic[c],
						   .body_from_camera = r->rig[c].body_from_camera};
	/* each frame names the colour image where there is one, else the
	 * EXR: the image a reconstruction reads */
	const struct image_file *shown = NULL;
	for (size_t f = 0; f < NFILES && !shown; f++)
		if ((r->files & image_files[f].flag) && image_files[f].kind == SRT_OUTPUT_COLOR)
			shown = &image_files[f];
	size_t ncams = (size_t)r->ncams;
	struct srt_export_frame *frames = calloc(r->nframes, sizeof *frames);
	char **names = calloc(r->nframes * ncams, sizeof *names);
	const char **images = calloc(r->nframes * ncams, sizeof *images);
	bool ok = frames && names && images;
	if (!ok)
		error_fail(err, SRT_ERR_NOMEM, "out of memory for the exports");
	for (size_t i = 0; ok && i < r->nframes; i++) {
		for (size_t c = 0; c < ncams && shown; c++) {
			char rel[PATH_SIZE];
			ok = image_path(r, (int)c, i, shown, rel, err);
			if (ok && !(names[i * ncams + c] = strdup(rel)))
				ok = error_fail(err, SRT_ERR_NOMEM, "out of memory for the exports");
			images[i * ncams + c] = names[i * ncams + c];
		}
		frames[i] = (struct srt_export_frame){.stamp = r->frames[i].stamp,
						      .seconds = r->frames[i].seconds,
						      .world_from_body = r->frames[i].body,
						      .images = images + i * ncams};
	}
	for (int f = 0; ok && f < SRT_EXPORT_COUNT; f++)
		if (r->exports & (1u << f))
			ok = srt_export_write(f, r->ds->dir, ec, ncams, frames, r->nframes, err);
	if (names)
		for (size_t k = 0; k < r->nframes * ncams; k++)
			free(names[k]);
	free(names);
	free(images);
	free(frames);
	return ok;
}

static bool run_dataset(struct run *r, const struct srt_trajectory *traj,
			const struct srt_render_settings *st, struct srt_dataset_stats *stats,
			struct srt_error *err)
{
	const struct srt_dataset_settings *ds = r->ds;
	if (!ds->dir || !ds->dir[0])
		return error_fail(err, SRT_ERR_INVALID, "dataset: no folder given");
	if (r->files & ~(unsigned)(SRT_DATASET_PNG | SRT_DATASET_EXR | SRT_DATASET_DEPTH16 |
				    SRT_DATASET_MASK))
		return error_fail(err, SRT_ERR_INVALID, "%s: unknown file kinds 0x%x", ds->dir,
				  r->files);
	if ((ds->flags & (SRT_DATASET_RESUME | SRT_DATASET_IMAGES_ONLY)) &&
	    (ds->flags & SRT_DATASET_OVERWRITE))
		return error_fail(err, SRT_ERR_INVALID, "%s: resume or overwrite, not both", ds->dir);
	bool images_only = ds->flags & SRT_DATASET_IMAGES_ONLY;
	if (!(ds->depth_scale >= 0) || !isfinite(ds->depth_scale))
		return error_fail(err, SRT_ERR_INVALID, "%s: depth_scale must be finite and >= 0",
				  ds->dir);
	if (!load_frames(r, traj, err) || !make_cameras(r, st, err))
		return false;
	if (r->nframes * (size_t)r->ncams > SRT_DATASET_MAX_IMAGES)
		return error_fail(err, SRT_ERR_INVALID,
				  "%s: %zu frames x %d cameras is past the %d images a dataset holds",
				  ds->dir, r->nframes, r->ncams, SRT_DATASET_MAX_IMAGES);
	if (!choose_exports(r, err))
		return false;
	char *manifest = manifest_text(r, st);
	if (!manifest)
		return error_fail(err, SRT_ERR_NOMEM, "out of memory for %s", MANIFEST);
	char *old = NULL;
	bool ok = check_folder(r, manifest, &old, err);
	bool resume = ok && old && (ds->flags & (SRT_DATASET_RESUME | SRT_DATASET_IMAGES_ONLY));
	ok = ok && folder_make(ds->dir, err);
	if (ok && old && !resume)
		ok = remove_old(ds->dir, old, err);
	free(old);
	for (int c = 0; ok && c < r->ncams; c++)
		for (size_t f = 0; ok && f < NFILES; f++) {
			char rel[PATH_SIZE], path[PATH_SIZE];
			if (!(r->files & image_files[f].flag))
				continue;
			snprintf(rel, sizeof rel, "%s/%s", r->rig[c].name, image_files[f].folder);
			ok = full_path(r, rel, path, err) && folder_make(path, err);
			/* what a killed run left mid-write, once for the folder
			 * (the writes themselves skip the scan); not by the
			 * workers of a spread run, which would take another
			 * machine's live temporaries for a dead process's */
			if (ok && !images_only)
				temp_remove_stale_in(path);
		}
	char path[PATH_SIZE];
	if (ok && !resume) {
		/* what the folder holds, before anything it describes */
		ok = join(path, ds->dir, MANIFEST, err);
		struct temp_output file = {path, write_text, manifest};
		ok = ok && temp_write_all(&file, 1, err);
	}
	/* the exports are a function of dataset.json's content, written all
	 * or nothing: a resume writes them again, the same bytes, so that one
	 * a stopped run did not finish is there at the end */
	ok = ok && (images_only || write_exports(r, err));
	free(manifest);

	stats->frames = r->nframes;
	stats->cameras = (size_t)r->ncams;
	stats->images = r->nframes * (size_t)r->ncams;
	stats->exports = images_only ? 0 : r->exports;
	r->progress.images = stats->images;
	struct writer w;
	if (!ok || !writer_start(&w, err))
		return false;
	struct pending *slots = calloc(2, sizeof *slots);
	if (!slots)
		ok = error_fail(err, SRT_ERR_NOMEM, "dataset: out of memory");
	size_t next = 0;
	/* the images in order, or those the caller hands out */
	size_t total = r->nframes * (size_t)r->ncams;
	for (size_t k = 0; ok;) {
		if (ds->next_image) {
			long given = ds->next_image(ds->image_ctx);
			if (given < 0 || (size_t)given >= total)
				break;
			k = (size_t)given;
		} else if (k >= total) {
			break;
		}
		size_t i = k / (size_t)r->ncams;
		int c = (int)(k % (size_t)r->ncams);
		k++;
		if (resume && image_complete(r, c, i)) {
			r->progress.images_kept++;
			stats->images_kept++;
		} else {
			ok = render_image(r, st, c, i, &slots[next], &w, stats, err);
			next ^= 1;
			stats->images_rendered += ok;
		}
		r->progress.images_done += ok;
		if (ok && !report(r))
			ok = error_fail(err, SRT_ERR_STATE,
					"%s: cancelled after %zu of %zu images", ds->dir,
					r->progress.images_done, r->progress.images);
	}
	/* the last image's write, or the one under way when stopped */
	struct srt_error werr = {0};
	if (!writer_stop(&w, &werr) && ok) {
		ok = false;
		if (err)
			*err = werr;
	}
	stats->write_seconds = w.seconds;
	/* an image that failed or stopped before its hand-over */
	if (slots) {
		pending_clear(&slots[0]);
		pending_clear(&slots[1]);
	}
	free(slots);
	return ok;
}

bool srt_dataset_write(const struct srt_scene *scene, const struct srt_trajectory *traj,
		       const struct srt_render_settings *st, const struct srt_dataset_settings *ds,
		       struct srt_dataset_stats *stats, struct srt_error *err)
{
	struct srt_dataset_stats local;
	if (!stats)
		stats = &local;
	*stats = (struct srt_dataset_stats){0};
	if (!scene || !st || !ds)
		return error_fail(err, SRT_ERR_INVALID, "dataset: no scene, settings or dataset given");
	double start = clock_seconds();
	/* on the heap: the rig's descriptions make it large */
	struct run *r = calloc(1, sizeof *r);
	if (!r)
		return error_fail(err, SRT_ERR_NOMEM, "dataset: out of memory");
	*r = (struct run){
		.scene = scene,
		.ds = ds,
		.files = ds->files ? ds->files : SRT_DATASET_FILES_DEFAULT,
		.start = start,
	};
	bool ok = run_dataset(r, traj, st, stats, err);
	for (int c = 0; c < r->ncams; c++)
		srt_camera_destroy(r->intrinsic[c]);
	free(r->frames);
	free(r);
	stats->seconds = clock_seconds() - start;
	return ok;
}
