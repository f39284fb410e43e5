/* sewerrt, the program: parse arguments, load or build the scene, render,
 * write the image. Exit status 0 on success, 1 on bad input or a failed
 * render or write, 2 on bad usage. */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dataset.h"
#include "options.h"
#include "preview.h"
#include "sewerrt/sewerrt.h"

/* The progress line (docs/rendering.md, "Progress"): nothing for the
 * first second, so short renders stay silent; then on a terminal one line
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

int main(int argc, char **argv)
{
	struct options o;
	int rc = options_parse(argc, argv, &o);
	if (rc)
		return rc == 1 ? 0 : 2;
	if (o.dataset)
		return dataset_main(&o);

	/* past a file-size limit, fail the write (EFBIG, temporaries removed)
	 * rather than die with a temporary file left behind */
	signal(SIGXFSZ, SIG_IGN);
	struct srt_error err = {0};
	struct srt_scene *scene = o.scene_path ? srt_scene_load_file(o.scene_path, &err)
					       : srt_scene_create_default(&err);
	struct srt_image *img = NULL;
	struct srt_camera *camera = NULL;
	rc = 1;
	if (!scene)
		goto fail;
	struct srt_camera_desc cam = srt_scene_camera(scene);
	struct srt_render_settings st = srt_scene_settings(scene);
	if (!options_apply(&o, &cam, &st)) {
		rc = 2; /* bad usage: said */
		goto done;
	}
	camera = srt_camera_create(&cam, st.width, st.height, &err);
	if (!camera) {
		/* a value the command line gave: name its option, bad usage */
		const char *opt = options_option_for(&o, cam.kind, err.field);
		if (!opt)
			goto fail;
		fprintf(stderr, "sewerrt: --%s: %s\n", opt, srt_error_detail(&err));
		rc = 2;
		goto done;
	}
	/* a render beyond all reason is refused before anything is built */
	if (!work_allowed(&o, scene, &st, &err)) {
		if (err.code != SRT_OK)
			goto fail;
		goto done; /* said */
	}
	if (o.preview) {
		rc = preview_main(&o, scene, &cam, &st);
		goto done;
	}
	/* refuse an unwritable output now, not after a long render */
	unsigned flags = o.force ? SRT_WRITE_FORCE : 0;
	if (!srt_image_check_outputs_flags(o.outputs, o.noutputs, st.width, st.height, flags,
					   &err))
		goto fail;
	if (!srt_scene_commit(scene, &err))
		goto fail;
	struct progress_line progress = {.tty = isatty(STDERR_FILENO), .next = 1.0};
	if (!o.quiet) {
		st.progress = show_progress;
		st.progress_ctx = &progress;
	}
	struct srt_render_stats stats;
	img = srt_render(scene, camera, &st, &stats, &err);
	if (!img)
		goto fail;
	/* An interrupt waits until the files are written or removed, so it
	 * leaves no temporary file behind. */
	sigset_t stop, old;
	sigemptyset(&stop);
	sigaddset(&stop, SIGINT);
	sigaddset(&stop, SIGTERM);
	sigaddset(&stop, SIGHUP);
	sigprocmask(SIG_BLOCK, &stop, &old);
	bool written = srt_write_outputs_flags(img, camera, o.outputs, o.noutputs, flags, &err);
	sigprocmask(SIG_SETMASK, &old, NULL);
	if (!written)
		goto fail;
	rc = 0;
	if (o.quiet)
		goto done;
	size_t zero = 0, repeated = 0;
	if (srt_scene_dropped_triangles(scene, &zero, &repeated))
		printf("dropped %zu mesh triangles no ray can see (%zu of zero area, %zu repeated)\n",
		       zero + repeated, zero, repeated);
	if (st.adaptive > 0)
		printf("adaptive subsampling (threshold %g): %.1f%% of pixels traced\n",
		       st.adaptive, stats.pixels_with_ray ? 100.0 * (double)stats.pixels_traced /
							     (double)stats.pixels_with_ray
							   : 0.0);
	printf("%s: %dx%d, %llu rays (%llu primary, %llu secondary, %llu shadow), %.3f s\n",
	       o.outputs[0].path, st.width, st.height,
	       (unsigned long long)(stats.primary_rays + stats.secondary_rays + stats.shadow_rays),
	       (unsigned long long)stats.primary_rays,
	       (unsigned long long)stats.secondary_rays,
	       (unsigned long long)stats.shadow_rays, stats.seconds);
	rc = 0;
	goto done;
fail:
	fprintf(stderr, "sewerrt: %s\n", err.message);
done:
	srt_image_destroy(img);
	srt_camera_destroy(camera);
	srt_scene_destroy(scene);
	return rc;
}
