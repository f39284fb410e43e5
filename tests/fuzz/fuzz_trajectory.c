/* libFuzzer harness: trajectory files (srt_trajectory_load), TUM and
 * EuRoC told apart by their content as the loader does. The input is the
 * file's bytes, written to a temporary file; its first byte's low bit
 * picks SRT_TRAJECTORY_NORMALISE, so both the refusal and the
 * normalisation of quaternions off unit length are reached. A file that
 * does not load must say why and name the file (fuzz_check_error); one
 * that loads must hold at least one pose, each with a finite time, a
 * timestamp of digits and at most one '.' with digits on both sides (what
 * the dataset's file names are made of), a finite translation and a
 * quaternion of unit length to 1e-6, the times strictly increasing. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "fuzz_common.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static char dir[4096], path[4200];

static void remove_dir(void)
{
	unlink(path);
	rmdir(dir);
}

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
	(void)argc;
	(void)argv;
	const char *tmp = getenv("TMPDIR");
	snprintf(dir, sizeof dir, "%s/srt-fuzz-trajectory-XXXXXX", tmp && *tmp ? tmp : "/tmp");
	if (!mkdtemp(dir)) {
		perror("fuzz: mkdtemp");
		abort();
	}
	snprintf(path, sizeof path, "%s/poses.txt", dir);
	atexit(remove_dir);
	return 0;
}

static bool stamp_ok(const char *s)
{
	size_t n = strlen(s), digits = strspn(s, "0123456789");
	if (digits == n)
		return n > 0;
	return digits > 0 && s[digits] == '.' && digits + 1 < n &&
	       strspn(s + digits + 1, "0123456789") == n - digits - 1;
}

static void fail(const char *what, size_t i)
{
	fprintf(stderr, "fuzz: pose %zu: %s\n", i, what);
	abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	FILE *f = fopen(path, "wb");
	if (!f || fwrite(data, 1, size, f) != size || fclose(f) != 0) {
		perror("fuzz: writing the input");
		abort();
	}
	unsigned flags = size && (data[0] & 1) ? SRT_TRAJECTORY_NORMALISE : 0;
	struct srt_error err = {0};
	struct srt_trajectory *t = srt_trajectory_load(path, flags, &err);
	if (!t) {
		fuzz_check_error(&err, "srt_trajectory_load");
		if (!strstr(err.message, "poses.txt")) {
			fprintf(stderr, "fuzz: the message does not name the file: \"%s\"\n",
				err.message);
			abort();
		}
		return 0;
	}
	size_t n = srt_trajectory_count(t);
	if (n == 0)
		fail("a loaded trajectory holds no pose", 0);
	double last = -INFINITY;
	for (size_t i = 0; i < n; i++) {
		double secs;
		const char *stamp;
		struct srt_pose p;
		if (!srt_trajectory_pose(t, i, &secs, &stamp, &p))
			fail("missing", i);
		if (!stamp || !stamp_ok(stamp))
			fail("a timestamp a file name cannot be made of", i);
		if (!isfinite(secs) || !(secs >= last))
			fail("a time not finite or going back", i);
		last = secs;
		double q = 0;
		for (int k = 0; k < 4; k++)
			q += p.q[k] * p.q[k];
		if (!isfinite(p.t.x) || !isfinite(p.t.y) || !isfinite(p.t.z) ||
		    !(fabs(sqrt(q) - 1) <= 1e-6))
			fail("a pose not finite, or its quaternion off unit length", i);
	}
	int line = 0;
	size_t fixed = srt_trajectory_normalised(t, &line);
	if (fixed && !(flags & SRT_TRAJECTORY_NORMALISE))
		fail("normalised without being asked", 0);
	if (fixed && line <= 0)
		fail("normalised, with no line for the first", 0);
	srt_trajectory_destroy(t);
	return 0;
}
