/* `breakdown W H DEPTH THREADS FOLDER`: where a whole `sewerrt` run of the
 * default scene spends its time, phase by phase, through the public API
 * as the program calls it (make bench's breakdown rows, bench/run.sh):
 *
 *   scene     srt_scene_create_default + srt_scene_commit (the BVH)
 *   camera    srt_camera_create
 *   render    srt_render's wall time, and within it the render's own
 *             time (stats.seconds: the tiles) and the rest (allocating and
 *             first touching the image's planes, starting the threads),
 *             with the minor page faults the call took
 *   srgb      srt_image_picture of the colour: the sRGB encoding alone
 *   png       srt_write_outputs of FOLDER/breakdown.png: its own sRGB
 *             encoding, the PNG encoder and the file
 *
 * Prints one "name=seconds" line a phase (and faults=N) for one run: the
 * first in its process, so that the image's pages are fresh as in a
 * user's run (the driver takes the medians over several processes); the
 * process's start-up is the driver's too (an empty run). */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <time.h>

#include "sewerrt/sewerrt.h"

enum { PHASES = 7 };

static double now(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static long minor_faults(void)
{
	struct rusage ru;
	getrusage(RUSAGE_SELF, &ru);
	return ru.ru_minflt;
}

static int fail(const char *what, const struct srt_error *err)
{
	fprintf(stderr, "breakdown: %s: %s\n", what, err->message);
	return 1;
}

int main(int argc, char **argv)
{
	if (argc != 6) {
		fprintf(stderr, "usage: breakdown WIDTH HEIGHT DEPTH THREADS FOLDER\n");
		return 2;
	}
	int w = atoi(argv[1]), h = atoi(argv[2]), depth = atoi(argv[3]), threads = atoi(argv[4]);
	char png[4096];
	snprintf(png, sizeof png, "%s/breakdown.png", argv[5]);
	static const char *const names[PHASES] = {"scene", "camera", "render", "render_tiles",
						  "render_rest", "srgb", "png"};
	double t[PHASES];
	size_t n = (size_t)w * (size_t)h * 3;
	unsigned char *rgb = malloc(n);
	if (!rgb)
		return 1;
	struct srt_error err;
	double t0 = now();
	struct srt_scene *scene = srt_scene_create_default(&err);
	if (!scene || !srt_scene_commit(scene, &err))
		return fail("scene", &err);
	double t1 = now();
	struct srt_camera_desc desc = srt_scene_camera(scene);
	struct srt_camera *cam = srt_camera_create(&desc, w, h, &err);
	if (!cam)
		return fail("camera", &err);
	double t2 = now();
	struct srt_render_settings st = srt_scene_settings(scene);
	st.width = w;
	st.height = h;
	st.max_depth = depth;
	st.threads = threads;
	struct srt_render_stats stats;
	long f0 = minor_faults();
	struct srt_image *img = srt_render(scene, cam, &st, &stats, &err);
	long f1 = minor_faults();
	if (!img)
		return fail("render", &err);
	double t3 = now();
	if (!srt_image_picture(img, SRT_OUTPUT_COLOR, rgb, n, &err))
		return fail("srgb", &err);
	double t4 = now();
	struct srt_output out = {.kind = SRT_OUTPUT_COLOR, .path = png};
	if (!srt_write_outputs(img, cam, &out, 1, &err))
		return fail("png", &err);
	double t5 = now();
	t[0] = t1 - t0;
	t[1] = t2 - t1;
	t[2] = t3 - t2;
	t[3] = stats.seconds;
	t[4] = (t3 - t2) - stats.seconds;
	t[5] = t4 - t3;
	t[6] = t5 - t4;
	srt_image_destroy(img);
	srt_camera_destroy(cam);
	srt_scene_destroy(scene);
	free(rgb);
	for (int p = 0; p < PHASES; p++)
		printf("%s=%.6f\n", names[p], t[p]);
	printf("faults=%ld\n", f1 - f0);
	return 0;
}
