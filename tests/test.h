/* The test runner's checks. A test is a void function; it fails when any
 * CHECK in it fails. Suites are tables ending in {NULL, NULL}, listed in
 * tests/main.c. */
#ifndef SRT_TEST_H
#define SRT_TEST_H

#include <math.h>
#include <stdbool.h>

struct test_case {
	const char *name;
	void (*fn)(void);
};

bool test_check(bool ok, const char *expr, const char *file, int line);
bool test_check_near(double got, double want, double tol, const char *expr,
		     const char *file, int line);
/* Marks the running test as skipped (not passed), with the reason printed;
 * the test should return after it. Checks that failed before still fail it. */
void test_skip(const char *why);

#define CHECK(cond) test_check((cond), #cond, __FILE__, __LINE__)
/* |got - want| <= tol; NaN always fails. */
#define CHECK_NEAR(got, want, tol) \
	test_check_near((got), (want), (tol), #got, __FILE__, __LINE__)

/* A struct vec3 against (wx, wy, wz), component by component. */
#define CHECK_VEC(got, wx, wy, wz, tol)        \
	do {                                   \
		struct vec3 g_ = (got);        \
		CHECK_NEAR(g_.x, (wx), (tol)); \
		CHECK_NEAR(g_.y, (wy), (tol)); \
		CHECK_NEAR(g_.z, (wz), (tol)); \
	} while (0)

#define PI 3.14159265358979323846

struct srt_scene;
struct srt_camera_desc;
struct srt_render_settings;
struct srt_render_stats;
struct srt_error;
struct srt_image;
/* srt_render through a camera made from desc for the settings' size. */
struct srt_image *test_render(const struct srt_scene *scene, const struct srt_camera_desc *desc,
			      const struct srt_render_settings *st, struct srt_render_stats *stats,
			      struct srt_error *err);

struct srt_pose;
/* a and b are one pose to tol: translations, and quaternions up to sign. */
void test_check_same_pose(struct srt_pose a, struct srt_pose b, double tol);

/* Path of the built program and folder (SEWERRT_BIN, SEWERRT_BUILD). */
const char *test_bin(void);
const char *test_build_dir(void);

/* A deterministic generator for property tests (splitmix64). */
struct test_rng {
	unsigned long long s;
};
double test_rand(struct test_rng *r); /* uniform in [0, 1) */

#endif
