/* One image: load or build the scene, apply the command line, render,
 * write the outputs, on one process or spread over an MPI job's ranks
 * (spread.h). */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "corners.h"
#include "preview.h"
#include "render.h"
#include "sewerrt/sewerrt.h"

/* The progress line (docs/rendering.md, "Progress"): nothing for the
 * first second, so short renders stay silent (--progress: from the start); then on a terminal one line
 * redrawn at most 4 times a second, elsewhere (a log, a pipe) a plain line
 * every 10 s. The library serialises the calls, so no lock is needed. */
struct progress_line {
	bool tty, shown;
	double next; /* seconds into the render of the next line */
};

static bool show_progress(void *ctx, const struct srt_progress *p)
{
	struct progress_line *pl = ctx;
	bool last = p->tiles_done == p->tiles;
	if (last) {
		if (pl->shown && pl->tty)
			fputs("\r\033[K", stderr); /* the summary replaces the line */
		return true;
	}
	if (p->seconds < pl->next)
		return true;
	double share = (double)p->tiles_done / p->tiles;
	double left = p->seconds * (1.0 - share) / share;
	double rate = p->seconds > 0 ? (double)p->rays / p->seconds : 0;
	fprintf(stderr, pl->tty ? "\rsewerrt: %3.0f%%, %.3g rays/s, %.0f s left\033[K"
				: "sewerrt: %3.0f%% done, %.3g rays/s, %.0f s left\n",
		100.0 * share, rate, left);
	fflush(stderr);
	pl->shown = true;
	pl->next = p->seconds + (pl->tty ? 0.25 : 10.0);
	return true;
}

/* Refuses a render whose bound is past SRT_WORK_LIMIT unless allowed;
 * says the bound when going on past it. */
static bool work_allowed(const struct options *o, const struct srt_scene *scene,
			 const struct srt_render_settings *st, struct srt_error *err)
{
	struct srt_work_estimate e;
	if (!srt_render_estimate(scene, st, &e, err))
		return false;
	if (e.ray_tests <= SRT_WORK_LIMIT)
		return true;
	char why[160] = "";
	if (e.branching >= 2 && st->min_weight == 0)
		snprintf(why, sizeof why, "; reflection and transparency double the ray tree at "
			 "each of %d levels with min_weight 0", e.depth);
	if (!o->allow_long) {
		fprintf(stderr, "sewerrt: this render may take up to %.3g ray tests (%.3g primary "
				"rays, up to %.3g rays a ray tree, %d levels deep%s), beyond the "
				"%.0e allowed without --allow-long\n", e.ray_tests,
			e.primary_rays, e.rays_per_primary, e.depth, why, SRT_WORK_LIMIT);
		return false;
	}
	if (!o->quiet)
		fprintf(stderr, "sewerrt: this render may take up to %.3g ray tests (%.3g primary "
				"rays, up to %.3g rays a ray tree%s); going on (--allow-long)\n",
			e.ray_tests, e.primary_rays, e.rays_per_primary, why);
	return true;
}

/* The summary of a finished render, on stdout. */
static void summary(const struct options *o, const struct srt_scene *scene,
		    const struct srt_render_settings *st, const struct srt_render_stats *stats)
{
	size_t zero = 0, repeated = 0;
	if (srt_scene_dropped_triangles(scene, &zero, &repeated))
		printf("dropped %zu mesh triangles no ray can see (%zu of zero area, %zu repeated)\n",
		       zero + repeated, zero, repeated);
	if (st->adaptive > 0)
		printf("adaptive subsampling (threshold %g): %.1f%% of pixels traced\n",
		       st->adaptive, stats->pixels_with_ray ? 100.0 * (double)stats->pixels_traced /
							      (double)stats->pixels_with_ray
							    : 0.0);
	printf("%s: %dx%d, %llu rays (%llu primary, %llu secondary, %llu shadow), %.3f s\n",
	       o->outputs[0].path, st->width, st->height,
	       (unsigned long long)(stats->primary_rays + stats->secondary_rays +
				    stats->shadow_rays),
	       (unsigned long long)stats->primary_rays,
	       (unsigned long long)stats->secondary_rays,
	       (unsigned long long)stats->shadow_rays, stats->seconds);
}

/* What the render needs, made ready: 0, or the exit status with the
 * reason said (*said) or in err. */
struct ready {
	struct srt_scene *scene;
	struct srt_camera_desc desc;
	struct srt_camera *camera;
	struct srt_render_settings st;
	unsigned flags;
	struct corner_files corners; /* --corners, --target-yaml */
};

static int prepare(const struct options *o, struct cli_spread *sp, struct ready *r, bool *said,
		   struct srt_error *err)
{
	*said = false;
	if (!o->scene_path)
		r->scene = srt_scene_create_default(err);
	else if (sp && sp->load_scene)
		r->scene = sp->load_scene(sp, o->scene_path, err);
	else
		r->scene = srt_scene_load_file(o->scene_path, err);
	if (!r->scene)
		return 1;
	r->desc = srt_scene_camera(r->scene);
	r->st = srt_scene_settings(r->scene);
	if (!options_apply(o, &r->desc, &r->st)) {
		*said = true;
		return 2;
	}
	r->camera = srt_camera_create(&r->desc, r->st.width, r->st.height, err);
	if (!r->camera) {
		/* a value the command line gave: name its option, bad usage */
		const char *opt = options_option_for(o, r->desc.kind, err->field);
		if (!opt)
			return 1;
		fprintf(stderr, "sewerrt: --%s: %s\n", opt, srt_error_detail(err));
		*said = true;
		return 2;
	}
	/* a render beyond all reason is refused before anything is built */
	if (!work_allowed(o, r->scene, &r->st, err)) {
		*said = err->code == SRT_OK;
		return 1;
	}
	if (o->preview)
		return 0; /* the window commits and renders itself */
	/* refuse an unwritable output now, not after a long render; only
	 * rank 0 writes */
	r->flags = o->force ? SRT_WRITE_FORCE : 0;
	if ((!sp || sp->rank == 0) &&
	    !srt_image_check_outputs_flags(o->outputs, o->noutputs, r->st.width, r->st.height,
					   r->flags, err))
		return 1;
	if (!srt_scene_commit(r->scene, err))
		return 1;
	/* the targets' corners, known before the render */
	if ((!sp || sp->rank == 0) && !corners_prepare(o, r->scene, r->camera, &r->corners)) {
		*said = true;
		return 1;
	}
	return 0;
}

void cli_say_warnings(const struct srt_scene *scene)
{
	size_t n = scene ? srt_scene_warning_count(scene) : 0;
	for (size_t i = 0; i < n; i++)
		fprintf(stderr, "sewerrt: warning: %s\n", srt_scene_warning(scene, i));
}

/* FNV-1a, 64 bits (Fowler, Noll and Vo), over n bytes from h. */
static uint64_t fnv1a(uint64_t h, const void *p, size_t n)
{
	const unsigned char *b = p;
	for (size_t k = 0; k < n; k++)
		h = (h ^ b[k]) * 1099511628211ull;
	return h;
}

/* What the image depends on, as one number, so that ranks given other
 * options (mpirun's "A : B" form) are refused instead of joined into a
 * patchwork: the settings that change pixels (not the thread count), the
 * camera by the rays of its corners and centre, the scene by its counts. */
static uint64_t image_print(const struct ready *r)
{
	const struct srt_render_settings *s = &r->st;
	const double v[] = {
		s->width, s->height, s->max_depth, s->samples, s->filter, (double)s->seed,
		s->adaptive, s->min_weight, s->accel, s->aovs, s->bounding_spheres,
		s->background.r, s->background.g, s->background.b,
		s->ambient.r, s->ambient.g, s->ambient.b,
		(double)srt_scene_object_count(r->scene), (double)srt_scene_light_count(r->scene),
	};
	uint64_t h = fnv1a(14695981039346656037ull, v, sizeof v);
	double w = s->width, ht = s->height;
	const double px[10] = {0.5, 0.5, w - 0.5, 0.5, 0.5, ht - 0.5, w - 0.5, ht - 0.5,
			       w / 2, ht / 2};
	double origins[15], dirs[15];
	uint8_t valid[5];
	srt_camera_rays(r->camera, 5, px, origins, dirs, valid);
	h = fnv1a(h, origins, sizeof origins);
	h = fnv1a(h, dirs, sizeof dirs);
	return fnv1a(h, valid, sizeof valid);
}

int render_main(const struct options *o, struct cli_spread *sp)
{
	/* past a file-size limit, fail the write (EFBIG, temporaries removed)
	 * rather than die with a temporary file left behind */
	signal(SIGXFSZ, SIG_IGN);
	struct srt_error err = {0};
	struct ready r = {0};
	struct srt_image *img = NULL;
	bool said;
	int rc = prepare(o, sp, &r, &said, &err);
	/* every rank ready, or none goes on: the first failure is said once */
	if (sp && !sp->agree(sp, rc == 0, said, &err)) {
		if (rc == 0) { /* another rank's failure: rank 0's err says it */
			rc = 1;
			said = false;
		}
		if (sp->rank != 0)
			said = true; /* rank 0 speaks for all */
	}
	if (rc)
		goto fail;
	if (!sp || sp->rank == 0)
		cli_say_warnings(r.scene);
	if (sp && !o->preview && !sp->same(sp, image_print(&r), &err)) {
		rc = 1;
		said = sp->rank != 0;
		goto fail;
	}
	if (o->preview) {
		rc = preview_main(o, r.scene, &r.desc, &r.st);
		goto done;
	}
	struct progress_line progress = {.tty = isatty(STDERR_FILENO),
					 .next = o->progress ? 0.0 : 1.0};
	if (!o->quiet && (!sp || sp->rank == 0)) {
		r.st.progress = show_progress;
		r.st.progress_ctx = &progress;
	}
	if (sp)
		sp->tiles(sp, &r.st);
	struct srt_render_stats stats;
	img = srt_render(r.scene, r.camera, &r.st, &stats, &err);
	if (sp && !sp->join(sp, img, img != NULL, &stats, &err)) {
		rc = 1;
		said = sp->rank != 0;
		goto fail;
	}
	if (!img) {
		rc = 1;
		goto fail;
	}
	if (sp && sp->rank != 0)
		goto done; /* rank 0 writes */
	/* An interrupt waits until the files are written or removed, so it
	 * leaves no temporary file behind. */
	sigset_t stop, old;
	sigemptyset(&stop);
	sigaddset(&stop, SIGINT);
	sigaddset(&stop, SIGTERM);
	sigaddset(&stop, SIGHUP);
	sigprocmask(SIG_BLOCK, &stop, &old);
	/* the corner files beside the image's, all or nothing with them */
	if (!corners_write_temps(&r.corners)) {
		corners_discard(&r.corners);
		sigprocmask(SIG_SETMASK, &old, NULL);
		rc = 1;
		said = true;
		goto fail;
	}
	bool written = srt_write_outputs_flags(img, r.camera, o->outputs, o->noutputs, r.flags,
					       &err);
	if (!written)
		corners_discard(&r.corners);
	else if (!corners_commit(&r.corners))
		written = false, said = true, err.code = SRT_ERR_IO;
	sigprocmask(SIG_SETMASK, &old, NULL);
	if (!written) {
		rc = 1;
		goto fail;
	}
	if (!o->quiet)
		summary(o, r.scene, &r.st, &stats);
	goto done;
fail:
	if (!said)
		fprintf(stderr, "sewerrt: %s\n", err.message);
done:
	corners_discard(&r.corners);
	srt_image_destroy(img);
	srt_camera_destroy(r.camera);
	srt_scene_destroy(r.scene);
	return rc;
}
