/* The unit, property and image test runner: `run_tests [SUITE|TEST ...]`
 * runs the named suites or tests (all by default) and ends with the line
 * "N passed, N failed" (", N skipped" when a test skipped itself: a
 * skipped test is neither passed nor failed). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sewerrt/sewerrt.h"
#include "test.h"

#define SUITES(X) \
	X(geometry)   \
	X(optics)     \
	X(camera)     \
	X(camera_models) \
	X(scene)      \
	X(mesh)       \
	X(bvh)        \
	X(packet)     \
	X(light_buffer) \
	X(json)       \
	X(tracer)     \
	X(area_light) \
	X(render)     \
	X(sampling)   \
	X(truth)      \
	X(findings)   \
	X(povray)     \
	X(model_refs) \
	X(registry)   \
	X(pinhole_fov)   \
	X(scaramuzza)   \
	X(mei)        \
	X(pose)       \
	X(rig)        \
	X(trajectory) \
	X(exr)        \
	X(export)     \
	X(dataset)    \
	X(texture)    \
	X(scene_textures) \
	X(footprint)

#define DECLARE(name) extern const struct test_case tests_##name[];
SUITES(DECLARE)
#undef DECLARE

static const struct {
	const char *name;
	const struct test_case *cases;
} suites[] = {
#define ENTRY(name) {#name, tests_##name},
	SUITES(ENTRY)
#undef ENTRY
};

static int failures_in_test;
static const char *skip_reason;

void test_skip(const char *why)
{
	skip_reason = why;
}

bool test_check(bool ok, const char *expr, const char *file, int line)
{
	if (!ok) {
		failures_in_test++;
		fprintf(stderr, "  %s:%d: CHECK failed: %s\n", file, line, expr);
	}
	return ok;
}

bool test_check_near(double got, double want, double tol, const char *expr,
		     const char *file, int line)
{
	bool ok = fabs(got - want) <= tol;
	if (!ok) {
		failures_in_test++;
		fprintf(stderr, "  %s:%d: %s = %.17g, want %.17g +- %g\n", file, line,
			expr, got, want, tol);
	}
	return ok;
}

const char *test_bin(void)
{
	const char *b = getenv("SEWERRT_BIN");
	return b ? b : "build/sewerrt";
}

const char *test_build_dir(void)
{
	const char *b = getenv("SEWERRT_BUILD");
	return b ? b : "build";
}

double test_rand(struct test_rng *r)
{
	uint64_t z = (r->s += 0x9e3779b97f4a7c15ull);
	z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
	z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
	z ^= z >> 31;
	return (double)(z >> 11) * 0x1p-53;
}

static bool selected(int argc, char **argv, const char *suite, const char *test)
{
	if (argc < 2)
		return true;
	for (int i = 1; i < argc; i++)
		if (!strcmp(argv[i], suite) || !strcmp(argv[i], test))
			return true;
	return false;
}

int main(int argc, char **argv)
{
	int passed = 0, failed = 0, skipped = 0;
	for (size_t s = 0; s < sizeof suites / sizeof suites[0]; s++) {
		for (const struct test_case *t = suites[s].cases; t->name; t++) {
			if (!selected(argc, argv, suites[s].name, t->name))
				continue;
			failures_in_test = 0;
			skip_reason = NULL;
			t->fn();
			if (failures_in_test) {
				failed++;
				fprintf(stderr, "FAIL %s/%s\n", suites[s].name, t->name);
			} else if (skip_reason) {
				skipped++;
				printf("skip %s/%s: skipped: %s\n", suites[s].name, t->name,
				       skip_reason);
			} else {
				passed++;
				printf("ok   %s/%s\n", suites[s].name, t->name);
			}
		}
	}
	if (skipped)
		printf("%d passed, %d failed, %d skipped\n", passed, failed, skipped);
	else
		printf("%d passed, %d failed\n", passed, failed);
	return failed ? 1 : 0;
}

void test_check_same_pose(struct srt_pose a, struct srt_pose b, double tol)
{
	/* q and -q are one rotation */
	double s = a.q[0] * b.q[0] + a.q[1] * b.q[1] + a.q[2] * b.q[2] + a.q[3] * b.q[3] < 0 ? -1
											 : 1;
	for (int k = 0; k < 4; k++)
		CHECK_NEAR(a.q[k], s * b.q[k], tol);
	CHECK_NEAR(a.t.x, b.t.x, tol);
	CHECK_NEAR(a.t.y, b.t.y, tol);
	CHECK_NEAR(a.t.z, b.t.z, tol);
}

struct srt_image *test_render(const struct srt_scene *scene, const struct srt_camera_desc *desc,
			      const struct srt_render_settings *st, struct srt_render_stats *stats,
			      struct srt_error *err)
{
	struct srt_camera *cam = srt_camera_create(desc, st->width, st->height, err);
	if (!cam)
		return NULL;
	struct srt_image *img = srt_render(scene, cam, st, stats, err);
	srt_camera_destroy(cam);
	return img;
}
