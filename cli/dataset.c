/* `sewerrt dataset SCENE -o FOLDER`: the scene loaded and committed once,
 * then every frame of every rig camera through srt_dataset_write. Here:
 * the trajectory from the options, the progress line, and Ctrl-C, which
 * stops after the image being written so that every image on disk is
 * complete and --resume goes on from there. */
#include <math.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dataset.h"
#include "render.h"

static volatile sig_atomic_t stop_asked;

static void ask_stop(int sig)
{
	(void)sig;
	stop_asked = 1;
}

struct progress_line {
	bool tty, quiet, shown;
	double next; /* seconds into the run of the next line */
	const struct cli_spread *sp; /* spread over ranks: the job's share */
};

/* On a terminal one line redrawn at most 4 times a second; elsewhere a
 * plain line every 10 s; nothing for the first second. */
static bool show_progress(void *ctx, const struct srt_dataset_progress *p)
{
	struct progress_line *pl = ctx;
	if (stop_asked)
		return false;
	/* over ranks, rank 0's line is the job's: the images handed out,
	 * which run ahead of those finished by the ones in flight */
	struct srt_dataset_progress job;
	if (pl->sp && pl->sp->handed > 0) {
		job = *p;
		job.images_done = (size_t)pl->sp->handed < p->images ? (size_t)pl->sp->handed
								     : p->images - 1;
		job.images_kept = 0;
		job.image_share = 0;
		p = &job;
	}
	if (pl->quiet || p->seconds < pl->next || p->images_done == p->images)
		return true; /* the summary follows the last */
	size_t rendered = p->images_done - p->images_kept;
	double done = (double)rendered + p->image_share;
	double left_images = (double)(p->images - p->images_done) - p->image_share;
	double left = done > 0 ? p->seconds * left_images / done : 0;
	double rate = p->seconds > 0 ? (double)p->rays / p->seconds : 0;
	if (pl->tty) {
		/* a bar of 24 cells, the image being rendered in it too */
		char bar[25];
		int full = p->images ? (int)(24.0 * ((double)p->images_done + p->image_share) /
					   (double)p->images)
				     : 24;
		for (int k = 0; k < 24; k++)
			bar[k] = k < full ? '#' : ' ';
		bar[24] = '\0';
		fprintf(stderr, "\rsewerrt: [%s] %zu/%zu images, %.3g rays/s, %.0f s left\033[K", bar,
			p->images_done, p->images, rate, left);
	} else {
		fprintf(stderr, "sewerrt: %zu of %zu images done, %.3g rays/s, %.0f s left\n",
			p->images_done, p->images, rate, left);
	}
	fflush(stderr);
	pl->shown = true;
	pl->next = p->seconds + (pl->tty ? 0.25 : 10.0);
	return true;
}

/* FNV-1a, 64 bits, of a file's bytes: what tells one scene or trajectory
 * from another in dataset.json (a resume must find the same). */
static bool file_checksum(const char *path, uint64_t *sum)
{
	FILE *f = fopen(path, "rb");
	if (!f)
		return false;
	uint64_t h = 14695981039346656037ull; /* the 64-bit offset basis */
	unsigned char buf[65536];
	size_t n;
	while ((n = fread(buf, 1, sizeof buf, f)) > 0)
		for (size_t k = 0; k < n; k++)
			h = (h ^ buf[k]) * 1099511628211ull;
	bool ok = !ferror(f);
	fclose(f);
	*sum = h;
	return ok;
}

/* The file's name without its folder: a resume may spell the path another
 * way (./scene.json, an absolute path); the checksum tells the content. */
static const char *base_name(const char *path)
{
	const char *slash = strrchr(path, '/');
	return slash && slash[1] ? slash + 1 : path;
}

static void describe_source(const struct options *o, char *buf, size_t size)
{
	uint64_t sum = 0;
	size_t len = 0;
	if (o->scene_path && file_checksum(o->scene_path, &sum))
		len += (size_t)snprintf(buf, size, "scene %s (fnv1a64 %016llx)", base_name(o->scene_path),
					(unsigned long long)sum);
	else
		len += (size_t)snprintf(buf, size, "the built-in scene");
	const struct cli_dataset *d = &o->ds;
	if (len >= size)
		return;
	if (d->trajectory && file_checksum(d->trajectory, &sum))
		snprintf(buf + len, size - len, "; trajectory %s (fnv1a64 %016llx)%s",
			 base_name(d->trajectory),
			 (unsigned long long)sum, d->normalise ? ", normalised" : "");
	else if (d->has_orbit)
		snprintf(buf + len, size - len, "; orbit %.17g,%.17g,%.17g r %.17g h %.17g",
			 d->orbit[0], d->orbit[1], d->orbit[2], d->orbit[3],
			 d->norbit > 4 ? d->orbit[4] : 0.0);
	else if (d->has_line)
		snprintf(buf + len, size - len, "; line %.17g,%.17g,%.17g to %.17g,%.17g,%.17g",
			 d->line[0], d->line[1], d->line[2], d->line[3], d->line[4], d->line[5]);
	else
		snprintf(buf + len, size - len, "; one frame, no trajectory");
}

/* The body poses the options ask for; NULL with *none true for none. */
static struct srt_trajectory *make_trajectory(const struct options *o,
					      const struct srt_scene *scene, struct srt_error *err)
{
	const struct cli_dataset *d = &o->ds;
	int n = d->frames > 0 ? d->frames : 24;
	double fps = isnan(d->fps) ? 30 : d->fps;
	/* the generators' up: the scene camera's */
	struct srt_vec3 up = srt_scene_camera(scene).up;
	if (d->trajectory)
		return srt_trajectory_load(d->trajectory, d->normalise ? SRT_TRAJECTORY_NORMALISE : 0,
					   err);
	if (d->has_orbit)
		return srt_trajectory_orbit((struct srt_vec3){d->orbit[0], d->orbit[1], d->orbit[2]},
					    d->orbit[3], d->norbit > 4 ? d->orbit[4] : 0, up, n, fps,
					    err);
	return srt_trajectory_line((struct srt_vec3){d->line[0], d->line[1], d->line[2]},
				   (struct srt_vec3){d->line[3], d->line[4], d->line[5]}, up, n, fps,
				   err);
}

/* A scene with a rig of its own takes no camera options: they would not
 * say which camera they change. */
static bool camera_options_given(const struct options *o)
{
	const struct cli_camera *k = &o->cam;
	return k->kind >= 0 || k->has_position || k->has_look_at || k->has_direction || k->has_up ||
	       k->nparams > 0;
}

/* The images a layout-only run renders: none. */
static long no_image(void *ctx)
{
	(void)ctx;
	return -1;
}

int dataset_main(const struct options *o, struct cli_spread *sp)
{
	signal(SIGXFSZ, SIG_IGN);
	struct srt_error err = {0};
	struct srt_scene *scene = !o->scene_path ? srt_scene_create_default(&err)
				  : sp && sp->load_scene ? sp->load_scene(sp, o->scene_path, &err)
							 : srt_scene_load_file(o->scene_path, &err);
	struct srt_trajectory *traj = NULL;
	int rc = 1;
	bool told = false; /* the failure is said, not in err */
	if (!scene)
		goto ready;
	if (!sp || sp->rank == 0)
		cli_say_warnings(scene);
	bool own_rig = srt_scene_has_rig(scene);
	struct srt_camera_desc cam = srt_scene_camera(scene);
	struct srt_render_settings st = srt_scene_settings(scene);
	if (own_rig && camera_options_given(o)) {
		fprintf(stderr, "sewerrt: dataset: %s has a rig of its own; the camera options "
				"are for a scene with one camera (change the rig in the scene)\n",
			o->scene_path ? o->scene_path : "the scene");
		rc = 2;
		told = true;
		goto ready;
	}
	if (!options_apply(o, &cam, &st)) {
		rc = 2;
		told = true;
		goto ready;
	}
	if (!own_rig)
		srt_scene_set_camera(scene, &cam);
	if (o->ds.trajectory || o->ds.has_orbit || o->ds.has_line) {
		if (!(traj = make_trajectory(o, scene, &err))) {
			if (o->ds.trajectory)
				goto ready;
			/* a generator's value: bad usage, named by its option */
			const char *gen = o->ds.has_orbit ? "--orbit" : "--line";
			const char *opt = !strcmp(err.field, "fps")   ? "--fps"
					  : !strcmp(err.field, "n")   ? "--frames"
					  : !strcmp(err.field, "up")  ? gen
								      : gen;
			if (!strcmp(err.field, "up"))
				fprintf(stderr, "sewerrt: %s: the scene camera's up %s\n", opt,
					srt_error_detail(&err));
			else
				fprintf(stderr, "sewerrt: %s: %s%s%s\n", opt,
					strcmp(opt, gen) ? "" : err.field,
					strcmp(opt, gen) ? "" : ": ", srt_error_detail(&err));
			rc = 2;
			told = true;
			goto ready;
		}
		int line = 0;
		size_t fixed = srt_trajectory_normalised(traj, &line);
		if (fixed && !o->quiet)
			fprintf(stderr, "sewerrt: %s: normalised %zu quaternions off unit length by "
					"more than 1e-6, the first on line %d\n",
				o->ds.trajectory, fixed, line);
	}
	if (!srt_scene_commit(scene, &err))
		goto ready;
	rc = 0;
ready:
	/* every rank ready, or none goes on: the first failure is said once
	 * (rc != 0: this rank's, said when told, else in err) */
	if (sp && !sp->agree(sp, rc == 0, told, &err)) {
		if (rc == 0) { /* another rank's failure: rank 0's err says it */
			rc = 1;
			told = false;
		}
		if (sp->rank != 0)
			told = true; /* rank 0 speaks for all */
	}
	if (rc) {
		if (told)
			goto done;
		goto fail;
	}
	rc = 1;

	char source[1024];
	describe_source(o, source, sizeof source);
	if (sp && sp->share_source)
		sp->share_source(sp, source, sizeof source);
	struct progress_line progress = {.tty = isatty(STDERR_FILENO), .quiet = o->quiet,
					 .next = o->progress ? 0.0 : 1.0, .sp = sp};
	unsigned exports = o->ds.no_exports ? 0
			   : o->ds.exports ? o->ds.exports
					   : SRT_DATASET_EXPORTS_AUTO;
	struct srt_dataset_settings ds = {
		.dir = o->outputs[0].path,
		.files = o->ds.files,
		.exports = exports,
		.flags = (o->ds.overwrite ? SRT_DATASET_OVERWRITE : 0) |
			 (o->ds.resume ? SRT_DATASET_RESUME : 0) | (o->half ? SRT_DATASET_HALF : 0),
		.depth_scale = isnan(o->depth_scale) ? 0 : o->depth_scale,
		.source = source,
		.progress = show_progress,
		.progress_ctx = &progress,
	};
	/* Ctrl-C, a hang-up or a kill stop the run after the image being
	 * written: the library's writes are all or nothing, and the progress
	 * call says stop */
	struct sigaction sa = {.sa_handler = ask_stop};
	sigemptyset(&sa.sa_mask);
	/* spread over processes, the driver answers signals: a rank waiting
	 * on one that died cannot finish its image */
	if (!sp) {
		sigaction(SIGINT, &sa, NULL);
		sigaction(SIGTERM, &sa, NULL);
		sigaction(SIGHUP, &sa, NULL);
	}
	struct srt_dataset_stats stats;
	bool ok;
	if (!sp) {
		ok = srt_dataset_write(scene, traj, &st, &ds, &stats, &err);
	} else {
		/* rank 0 lays the folder out (dataset.json and the exports;
		 * an overwrite clears it, a resume checks it), then every rank
		 * renders the images it is handed, into that folder */
		unsigned written = 0;
		ok = true;
		if (sp->rank == 0) {
			struct srt_dataset_settings layout = ds;
			layout.next_image = no_image;
			layout.progress = NULL;
			ok = srt_dataset_write(scene, traj, &st, &layout, &stats, &err);
			written = stats.exports;
			sp->images = stats.images;
		}
		if (!sp->agree(sp, ok, false, &err)) {
			if (sp->rank != 0)
				goto done; /* rank 0 speaks for all */
			goto fail;
		}
		ds.flags = SRT_DATASET_IMAGES_ONLY | (o->half ? SRT_DATASET_HALF : 0);
		/* every rank finds that dataset in the folder before any
		 * renders: a rank that sees another folder (no shared file
		 * system, another -o) fails the run now, not after the others
		 * have rendered it all */
		struct srt_dataset_settings check = ds;
		check.next_image = no_image;
		check.progress = NULL;
		ok = srt_dataset_write(scene, traj, &st, &check, &stats, &err);
		if (!sp->agree(sp, ok, false, &err)) {
			if (sp->rank != 0)
				goto done;
			goto fail;
		}
		ds.next_image = sp->next_image;
		ds.image_ctx = sp;
		ok = srt_dataset_write(scene, traj, &st, &ds, &stats, &err);
		ok = sp->join_dataset(sp, ok, &stats, &err);
		stats.exports = written;
		if (!ok && sp->rank != 0)
			goto done;
	}
	if (progress.shown && progress.tty)
		fputs("\r\033[K", stderr);
	if (!ok && stop_asked) {
		fprintf(stderr, "sewerrt: %s: stopped after %zu of %zu images, each complete; "
				"--resume goes on\n", ds.dir, stats.images_rendered + stats.images_kept,
			stats.images);
		rc = 130;
		goto done;
	}
	if (!ok)
		goto fail;
	rc = 0;
	if (o->quiet)
		goto done;
	char names[160] = "";
	size_t len = 0;
	for (int f = 0; f < SRT_EXPORT_COUNT; f++)
		if (stats.exports & (1u << f))
			len += (size_t)snprintf(names + len, sizeof names - len, "%s%s",
						len ? ", " : "", srt_export_name(f));
	printf("%s: %zu frames x %zu cameras: %zu images rendered", ds.dir, stats.frames,
	       stats.cameras, stats.images_rendered);
	if (stats.images_kept)
		printf(", %zu kept", stats.images_kept);
	printf("; exports: %s; %llu rays, %.3f s (render %.3f s, writing %.3f s)\n",
	       len ? names : "none", (unsigned long long)stats.rays, stats.seconds,
	       stats.render_seconds, stats.write_seconds);
	goto done;
fail:
	fprintf(stderr, "sewerrt: %s\n", err.message);
done:
	srt_trajectory_destroy(traj);
	srt_scene_destroy(scene);
	return rc;
}
