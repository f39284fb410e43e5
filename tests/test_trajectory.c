/* Trajectories (src/dataset/trajectory.c): TUM and EuRoC files read
 * exactly, stamps kept as written; each malformed line refused at its
 * line and field; the quaternion's norm checked to 1e-6 or normalised on
 * request; the orbit and line generators' poses checked by geometry. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <unistd.h>

#include "sewerrt/sewerrt.h"
#include "test.h"

/* Writes text to a fresh file named name in a fresh folder; the path in
 * path (removed by cleanup). */
static bool write_file(char *path, size_t size, const char *name, const char *text, size_t len)
{
	char dir[] = "/tmp/sewerrt-traj-XXXXXX";
	if (!CHECK(mkdtemp(dir) != NULL))
		return false;
	snprintf(path, size, "%s/%s", dir, name);
	FILE *f = fopen(path, "wb");
	if (!CHECK(f != NULL))
		return false;
	fwrite(text, 1, len, f);
	fclose(f);
	return true;
}

static void cleanup(const char *path)
{
	remove(path);
	char dir[256];
	snprintf(dir, sizeof dir, "%s", path);
	char *slash = strrchr(dir, '/');
	if (slash) {
		*slash = '\0';
		rmdir(dir);
	}
}

static struct srt_trajectory *load_text(const char *name, const char *text, unsigned flags,
					struct srt_error *err)
{
	char path[256];
	if (!write_file(path, sizeof path, name, text, strlen(text)))
		return NULL;
	struct srt_trajectory *t = srt_trajectory_load(path, flags, err);
	cleanup(path);
	return t;
}

static void tum_file_is_read_exactly(void)
{
	const char *text = "# ground truth trajectory\n"
			   "# timestamp tx ty tz qx qy qz qw\n"
			   "\n"
			   "1305031102.175304 1.3405 0.6266 1.6575 0.48 0.6 -0.64 0\n"
			   "   \n"
			   "1305031102.211214\t1.3303 0.6256 1.6464 0 0 0 1\r\n"
			   "# a comment between poses\n"
			   "1305031102.3 -1e-3 2.5E+1 -0 0.5 -0.5 0.5 -0.5\n";
	struct srt_error err;
	struct srt_trajectory *t = load_text("poses.txt", text, 0, &err);
	if (!CHECK(t != NULL)) {
		fprintf(stderr, "  %s\n", err.message);
		return;
	}
	CHECK(srt_trajectory_count(t) == 3);
	double sec;
	const char *stamp;
	struct srt_pose p;
	CHECK(srt_trajectory_pose(t, 0, &sec, &stamp, &p));
	CHECK(!strcmp(stamp, "1305031102.175304"));
	CHECK(sec == 1305031102.175304);
	CHECK(p.t.x == 1.3405 && p.t.y == 0.6266 && p.t.z == 1.6575);
	/* x y z w, as written */
	CHECK(p.q[0] == 0.48 && p.q[1] == 0.6 && p.q[2] == -0.64 && p.q[3] == 0);
	CHECK(srt_trajectory_pose(t, 1, &sec, &stamp, &p));
	CHECK(!strcmp(stamp, "1305031102.211214"));
	CHECK(p.t.z == 1.6464 && p.q[3] == 1);
	CHECK(srt_trajectory_pose(t, 2, &sec, &stamp, &p));
	CHECK(!strcmp(stamp, "1305031102.3") && sec == 1305031102.3);
	CHECK(p.t.x == -1e-3 && p.t.y == 25 && p.q[0] == 0.5 && p.q[3] == -0.5);
	CHECK(!srt_trajectory_pose(t, 3, &sec, &stamp, &p));
	int first = -1;
	CHECK(srt_trajectory_normalised(t, &first) == 0 && first == 0);
	srt_trajectory_destroy(t);
}

static void euroc_csv_is_read_w_first_in_nanoseconds(void)
{
	/* state_groundtruth_estimate0/data.csv: 17 columns */
	const char *gt =
		"#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], "
		"q_RS_y [], q_RS_z [], v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], "
		"b_w_RS_S_x [rad s^-1], b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad s^-1], b_a_RS_S_x "
		"[m s^-2], b_a_RS_S_y [m s^-2], b_a_RS_S_z [m s^-2]\r\n"
		"1403636580838555648,4.688319,-1.786938,0.783338,0.5,-0.5,0.5,-0.5,-0.027876,"
		"0.033207,0.800006,-0.003172,0.021267,0.078502,-0.025266,0.136696,0.075593\r\n"
		"1403636580843555328,4.688177,-1.786770,0.787350,1,0,0,0,-0.027272,0.036012,"
		"0.807756,-0.003172,0.021267,0.078502,-0.025266,0.136696,0.075593\r\n";
	struct srt_error err;
	struct srt_trajectory *t = load_text("data.csv", gt, 0, &err);
	if (!CHECK(t != NULL)) {
		fprintf(stderr, "  %s\n", err.message);
		return;
	}
	CHECK(srt_trajectory_count(t) == 2);
	double sec;
	const char *stamp;
	struct srt_pose p;
	CHECK(srt_trajectory_pose(t, 0, &sec, &stamp, &p));
	CHECK(!strcmp(stamp, "1403636580838555648"));
	/* 1403636580 s and 838555648 ns: a double holds it to 2.4e-7 s */
	CHECK_NEAR(sec, 1403636580.838555648, 2.4e-7);
	CHECK(p.t.x == 4.688319 && p.t.y == -1.786938 && p.t.z == 0.783338);
	/* the file's w x y z = 0.5 -0.5 0.5 -0.5 is x y z w = -0.5 0.5 -0.5 0.5 */
	CHECK(p.q[0] == -0.5 && p.q[1] == 0.5 && p.q[2] == -0.5 && p.q[3] == 0.5);
	CHECK(srt_trajectory_pose(t, 1, &sec, &stamp, &p));
	CHECK(p.q[0] == 0 && p.q[1] == 0 && p.q[2] == 0 && p.q[3] == 1);
	srt_trajectory_destroy(t);

	/* vicon0/data.csv and the like: 8 columns, small stamps exact */
	const char *pose8 = "#timestamp [ns], p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], "
			    "q_RS_w [], q_RS_x [], q_RS_y [], q_RS_z []\n"
			    "1000000001, 1, 2, 3, 0, 1, 0, 0\n"
			    "1000000002, 4, 5, 6, 0, 0, 0, 1\n"
			    "999999999999, 7, 8, 9, 0, 0, 1, 0\n";
	t = load_text("data.csv", pose8, 0, &err);
	if (!CHECK(t != NULL)) {
		fprintf(stderr, "  %s\n", err.message);
		return;
	}
	CHECK(srt_trajectory_count(t) == 3);
	CHECK(srt_trajectory_pose(t, 0, &sec, &stamp, &p));
	CHECK(!strcmp(stamp, "1000000001"));
	CHECK_NEAR(sec, 1.000000001, 1e-15);
	CHECK(p.q[0] == 1 && p.q[3] == 0 && p.t.z == 3);
	CHECK(srt_trajectory_pose(t, 1, &sec, &stamp, &p));
	CHECK_NEAR(sec, 1.000000002, 1e-15);
	/* w x y z = 0 0 0 1: x y z w = 0 0 1 0 */
	CHECK(p.q[0] == 0 && p.q[1] == 0 && p.q[2] == 1 && p.q[3] == 0);
	CHECK(srt_trajectory_pose(t, 2, &sec, &stamp, &p));
	CHECK_NEAR(sec, 999.999999999, 1e-12);
	CHECK(p.q[1] == 1 && p.q[3] == 0);
	srt_trajectory_destroy(t);
}

/* name's text is refused with err.line line and err.field field (""
 * for the line as a whole), the message holding what. */
static void expect_refused(const char *name, const char *text, size_t len, int line,
			   const char *field, const char *what)
{
	char path[256];
	if (!write_file(path, sizeof path, name, text, len))
		return;
	struct srt_error err = {.code = SRT_OK};
	struct srt_trajectory *t = srt_trajectory_load(path, 0, &err);
	CHECK(t == NULL);
	srt_trajectory_destroy(t);
	char prefix[300];
	if (line > 0)
		snprintf(prefix, sizeof prefix, "%s:%d: %s%s", path, line, field, field[0] ? ": " : "");
	else
		snprintf(prefix, sizeof prefix, "%s: ", path);
	bool ok = CHECK(err.code != SRT_OK) && CHECK(err.line == line) &&
		  CHECK(!strcmp(err.field, field)) && CHECK(!strcmp(err.file, path)) &&
		  CHECK(!strncmp(err.message, prefix, strlen(prefix))) &&
		  CHECK(strstr(srt_error_detail(&err), what) != NULL) &&
		  CHECK(!strchr(err.message, '\n'));
	if (!ok)
		fprintf(stderr, "  line %d field \"%s\": %s\n  wanted \"%s\"\n", err.line,
			err.field, err.message, what);
	cleanup(path);
}

#define REFUSED(name, text, line, field, what) \
	expect_refused(name, text, sizeof text - 1, line, field, what)

static void malformed_lines_are_refused_at_their_line(void)
{
	REFUSED("p.txt", "# c\n1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n", 3, "",
		"7 fields, a TUM pose line has 8");
	REFUSED("p.txt", "1 0 0 0 0 0 0 1 9\n", 1, "", "9 fields, a TUM pose line has 8");
	REFUSED("p.txt", "1 0 0 0 0 0 0 1\n\n2 0 x 0 0 0 0 1\n", 3, "ty", "\"x\" is not a number");
	REFUSED("p.txt", "1 0 0 0 0 0 0 nan\n", 1, "qw", "\"nan\" is not a number");
	REFUSED("p.txt", "1 0 0 0 0 0 0 0x1p0\n", 1, "qw", "\"0x1p0\" is not a number");
	REFUSED("p.txt", "1 0 0 1e999 0 0 0 1\n", 1, "tz", "1e999 is not finite");
	REFUSED("p.txt", "-1.5 0 0 0 0 0 0 1\n", 1, "timestamp", "\"-1.5\" is not a time stamp");
	/* a point with no digit on one side would name files "000000_5..png" */
	REFUSED("p.txt", "5. 0 0 0 0 0 0 1\n", 1, "timestamp", "\"5.\" is not a time stamp");
	REFUSED("p.txt", ".5 0 0 0 0 0 0 1\n", 1, "timestamp", "\".5\" is not a time stamp");
	REFUSED("p.txt", "1.2.3 0 0 0 0 0 0 1\n", 1, "timestamp", "\"1.2.3\" is not a time stamp");
	REFUSED("p.txt", "1e5 0 0 0 0 0 0 1\n", 1, "timestamp", "\"1e5\" is not a time stamp");
	REFUSED("p.txt", ". 0 0 0 0 0 0 1\n", 1, "timestamp", "\".\" is not a time stamp");
	REFUSED("p.txt", "1.5 0 0 0 0 0 0 1\n# c\n1.25 0 0 0 0 0 0 1\n", 3, "timestamp",
		"1.25 is not after line 1's 1.5 (time stamps must increase)");
	REFUSED("p.txt", "1.5 0 0 0 0 0 0 1\n01.50 0 0 0 0 0 0 1\n", 2, "timestamp",
		"01.50 is not after line 1's 1.5");
	REFUSED("p.txt", "", 0, "", "no poses");
	REFUSED("p.txt", "# only\n\n   \n# comments\n", 0, "", "no poses");
	REFUSED("p.txt", "1 0 0 0 0 0 0 1\n2 0 0 0 0 0 0 0\n", 2, "quaternion", "zero");
	REFUSED("p.txt", "1 0 0 0 0 0 0 1\n2 0 0\0 0 0 0 0 1\n", 2, "", "NUL byte");
	/* EuRoC */
	REFUSED("d.csv", "1,0,0,0,1,0,0,0\n2,0,0,0,1,0,0\n", 2, "",
		"7 columns, an EuRoC pose line has at least 8");
	REFUSED("d.csv", "1,0,0,0,1,0,0,0,5\n2,0,0,0,1,0,0,0\n", 2, "",
		"8 columns, where the first pose line (line 1) has 9");
	REFUSED("d.csv", "1,0,0,0,1,0,0,0,zz\n", 1, "column 9", "\"zz\" is not a number");
	REFUSED("d.csv", "1,0,0,0,,0,0,0\n", 1, "qw", "\"\" is not a number");
	REFUSED("d.csv", "1.5,0,0,0,1,0,0,0\n", 1, "timestamp", "whole nanoseconds");
	REFUSED("d.csv", "12345678901234567890,0,0,0,1,0,0,0\n", 1, "timestamp",
		"more than 19 digits");
	REFUSED("d.csv", "#timestamp, x, y, z, qx, qy, qz, qw\n1,0,0,0,0,0,0,1\n", 1, "header",
		"column 5 is \"qx\" where EuRoC's layout has the quaternion's w");
	/* a line longer than 4096 bytes */
	static char longline[6000];
	memset(longline, ' ', sizeof longline - 2);
	memcpy(longline, "1 0 0 0 0 0 0 1\n", 16);
	longline[sizeof longline - 2] = '\n';
	expect_refused("p.txt", longline, sizeof longline - 1, 2, "", "longer than 4096 bytes");
	/* a file past 256 MiB (sparse: no disk is written) is refused unread */
	struct srt_error err;
	char big[256];
	if (write_file(big, sizeof big, "big.txt", "", 0)) {
		CHECK(truncate(big, ((off_t)1 << 28) + 1) == 0);
		CHECK(srt_trajectory_load(big, 0, &err) == NULL && err.code == SRT_ERR_IO &&
		      strstr(err.message, "268435457 bytes, over the limit of 268435456"));
		cleanup(big);
	}
	/* not a file */
	CHECK(srt_trajectory_load("/tmp", 0, &err) == NULL && err.code == SRT_ERR_IO);
	CHECK(srt_trajectory_load("/nonexistent/poses.txt", 0, &err) == NULL &&
	      strstr(err.message, "cannot open the trajectory file"));
}

static void quaternion_norm_is_checked_to_1e_6(void)
{
	/* off by 2e-6: refused, saying by how much and that normalising exists */
	REFUSED("p.txt", "1 0 0 0 0 0 0 1\n2 0 0 0 0 0 0 1.000002\n", 2, "quaternion",
		"off 1 by 2e-06 (more than 1e-6); normalising is available");
	/* off by 5e-7: accepted unchanged */
	const char *near = "1 0 0 0 0 0 0 0.9999995\n2 0 0 0 0.6 0 0 0.8000004\n";
	struct srt_error err;
	struct srt_trajectory *t = load_text("p.txt", near, 0, &err);
	if (!CHECK(t != NULL))
		return;
	struct srt_pose p;
	CHECK(srt_trajectory_pose(t, 0, NULL, NULL, &p) && p.q[3] == 0.9999995);
	CHECK(srt_trajectory_pose(t, 1, NULL, NULL, &p) && p.q[3] == 0.8000004 && p.q[0] == 0.6);
	CHECK(srt_trajectory_normalised(t, NULL) == 0);
	srt_trajectory_destroy(t);
	/* with the flag: normalised and counted, with its first line */
	const char *off = "# x\n1 0 0 0 0 0 0 1\n2 0 0 0 0 0 0 2\n3 0 0 0 0 0 0 1\n"
			  "4 0 0 0 0.3 0 0 0.4\n";
	t = load_text("p.txt", off, SRT_TRAJECTORY_NORMALISE, &err);
	if (!CHECK(t != NULL))
		return;
	int first = 0;
	CHECK(srt_trajectory_normalised(t, &first) == 2 && first == 3);
	CHECK(srt_trajectory_pose(t, 1, NULL, NULL, &p) && p.q[3] == 1);
	CHECK(srt_trajectory_pose(t, 3, NULL, NULL, &p));
	CHECK_NEAR(p.q[0], 0.6, 1e-15);
	CHECK_NEAR(p.q[3], 0.8, 1e-15);
	srt_trajectory_destroy(t);
	CHECK(srt_trajectory_load("/tmp/x", 2, &err) == NULL && err.code == SRT_ERR_INVALID);
}

static void check_orbit(struct srt_vec3 c, double radius, double height, struct srt_vec3 up,
			int n, double fps)
{
	struct srt_error err;
	struct srt_trajectory *t = srt_trajectory_orbit(c, radius, height, up, n, fps, &err);
	if (!CHECK(t != NULL)) {
		fprintf(stderr, "  %s\n", err.message);
		return;
	}
	CHECK(srt_trajectory_count(t) == (size_t)n);
	double ul = sqrt(up.x * up.x + up.y * up.y + up.z * up.z);
	struct srt_vec3 u = {up.x / ul, up.y / ul, up.z / ul};
	for (int i = 0; i < n; i++) {
		double sec;
		const char *stamp;
		struct srt_pose p;
		CHECK(srt_trajectory_pose(t, (size_t)i, &sec, &stamp, &p));
		double r[3][3];
		srt_pose_rotation(p, r);
		struct srt_vec3 rel = {p.t.x - c.x, p.t.y - c.y, p.t.z - c.z};
		double h = rel.x * u.x + rel.y * u.y + rel.z * u.z;
		struct srt_vec3 flat = {rel.x - h * u.x, rel.y - h * u.y, rel.z - h * u.z};
		double scale = fmax(1, fmax(radius, fabs(height)));
		CHECK_NEAR(h, height, 1e-14 * scale);
		CHECK_NEAR(sqrt(flat.x * flat.x + flat.y * flat.y + flat.z * flat.z), radius,
			   1e-14 * scale);
		/* the body's z (the camera's forward) points at the centre */
		double d = sqrt(rel.x * rel.x + rel.y * rel.y + rel.z * rel.z);
		CHECK_NEAR(r[0][2], -rel.x / d, 1e-14);
		CHECK_NEAR(r[1][2], -rel.y / d, 1e-14);
		CHECK_NEAR(r[2][2], -rel.z / d, 1e-14);
		/* its y is down: against up */
		CHECK(r[0][1] * u.x + r[1][1] * u.y + r[2][1] * u.z < 0);
		/* its x is level: normal to up */
		CHECK_NEAR(r[0][0] * u.x + r[1][0] * u.y + r[2][0] * u.z, 0, 1e-14);
		char want[64];
		snprintf(want, sizeof want, "%.9f", i / fps);
		CHECK(!strcmp(stamp, want));
		CHECK_NEAR(sec, i / fps, 5e-10);
	}
	srt_trajectory_destroy(t);
}

static void orbit_looks_at_its_centre_from_the_radius_and_height(void)
{
	check_orbit((struct srt_vec3){0, 1, 0}, 8, 3, (struct srt_vec3){0, 1, 0}, 24, 24);
	check_orbit((struct srt_vec3){-2, 5, 1e3}, 0.5, -0.25, (struct srt_vec3){0, 0, 2}, 7, 30);
	check_orbit((struct srt_vec3){1, 2, 3}, 100, 0, (struct srt_vec3){1, -2, 0.5}, 100, 1000);
	/* the first pose is on the world's z from the centre (up y), turning
	 * to x: counter-clockwise seen from above */
	struct srt_trajectory *t =
		srt_trajectory_orbit((struct srt_vec3){0, 0, 0}, 2, 0, (struct srt_vec3){0, 1, 0}, 4,
				     1, NULL);
	struct srt_pose p;
	const char *stamp;
	CHECK(srt_trajectory_pose(t, 0, NULL, &stamp, &p) && !strcmp(stamp, "0.000000000"));
	CHECK_NEAR(p.t.z, 2, 1e-15);
	CHECK_NEAR(p.t.x, 0, 1e-15);
	CHECK(srt_trajectory_pose(t, 1, NULL, &stamp, &p) && !strcmp(stamp, "1.000000000"));
	CHECK_NEAR(p.t.x, 2, 1e-15);
	CHECK_NEAR(p.t.z, 0, 1e-15);
	srt_trajectory_destroy(t);
}

static void line_runs_from_a_to_b_looking_along_it(void)
{
	struct srt_vec3 a = {1, 2, 3}, b = {-3, 2.5, 11};
	struct srt_error err;
	struct srt_trajectory *t = srt_trajectory_line(a, b, (struct srt_vec3){0, 1, 0}, 5, 10,
							&err);
	if (!CHECK(t != NULL))
		return;
	CHECK(srt_trajectory_count(t) == 5);
	struct srt_pose p;
	const char *stamp;
	double sec;
	CHECK(srt_trajectory_pose(t, 0, &sec, &stamp, &p));
	CHECK(p.t.x == 1 && p.t.y == 2 && p.t.z == 3 && sec == 0);
	CHECK(srt_trajectory_pose(t, 4, &sec, &stamp, &p));
	CHECK(p.t.x == -3 && p.t.y == 2.5 && p.t.z == 11);
	CHECK(!strcmp(stamp, "0.400000000"));
	CHECK(srt_trajectory_pose(t, 2, &sec, &stamp, &p));
	CHECK_NEAR(p.t.x, -1, 1e-15);
	CHECK_NEAR(p.t.z, 7, 1e-15);
	double r[3][3], len = sqrt(16 + 0.25 + 64);
	srt_pose_rotation(p, r);
	CHECK_NEAR(r[0][2], -4 / len, 1e-15);
	CHECK_NEAR(r[1][2], 0.5 / len, 1e-15);
	CHECK_NEAR(r[2][2], 8 / len, 1e-15);
	CHECK(r[1][1] < 0); /* y down */
	srt_trajectory_destroy(t);
}

static void generators_refuse_what_cannot_be_posed(void)
{
	struct srt_error err;
	struct srt_vec3 o = {0, 0, 0}, y = {0, 1, 0}, zero = {0, 0, 0};
	CHECK(!srt_trajectory_orbit(o, 1, 0, y, 0, 30, &err) && !strcmp(err.field, "n"));
	CHECK(!srt_trajectory_orbit(o, 1, 0, y, 10, 0, &err) && !strcmp(err.field, "fps"));
	CHECK(!srt_trajectory_orbit(o, 1, 0, y, 10, 2e9, &err) && !strcmp(err.field, "fps"));
	/* a rate so slow that a stamp's "%.9f" would not fit: 9 / 1e-300 s */
	CHECK(!srt_trajectory_orbit(o, 1, 0, y, 10, 1e-300, &err) && !strcmp(err.field, "fps"));
	/* 1e12 s is the last stamp allowed: 9 poses at 9e-12 a second */
	struct srt_trajectory *slow = srt_trajectory_orbit(o, 1, 0, y, 10, 9e-12, &err);
	CHECK(slow && srt_trajectory_count(slow) == 10);
	srt_trajectory_destroy(slow);
	CHECK(!srt_trajectory_orbit(o, 0, 0, y, 10, 30, &err) && !strcmp(err.field, "radius"));
	CHECK(!srt_trajectory_orbit(o, 1e-300, 1, y, 10, 30, &err) && !strcmp(err.field, "radius"));
	CHECK(!srt_trajectory_orbit(o, 1, 0, zero, 10, 30, &err) && !strcmp(err.field, "up"));
	CHECK(!srt_trajectory_orbit(o, 1, NAN, y, 10, 30, &err) && !strcmp(err.field, "height"));
	CHECK(!srt_trajectory_line(o, y, y, 10, 30, &err) && !strcmp(err.field, "up"));
	CHECK(!srt_trajectory_line(o, o, y, 10, 30, &err) && !strcmp(err.field, "b"));
	CHECK(!srt_trajectory_line(o, (struct srt_vec3){1, 0, 0}, y, 1, 30, &err) &&
	      !strcmp(err.field, "n"));
}

static void example_orbit_file_is_the_orbit_generator(void)
{
	/* scenes/orbit.tum says it holds these poses */
	struct srt_error err;
	struct srt_trajectory *file = srt_trajectory_load("scenes/orbit.tum", 0, &err);
	struct srt_trajectory *gen = srt_trajectory_orbit(
		(struct srt_vec3){0, 1, 0}, 12, 5, (struct srt_vec3){0, 1, 0}, 24, 24, NULL);
	if (!CHECK(file != NULL && gen != NULL)) {
		fprintf(stderr, "  %s\n", err.message);
		srt_trajectory_destroy(file);
		srt_trajectory_destroy(gen);
		return;
	}
	CHECK(srt_trajectory_count(file) == 24 && srt_trajectory_count(gen) == 24);
	for (size_t i = 0; i < 24; i++) {
		const char *s1, *s2;
		struct srt_pose a, b;
		double ra[3][3], rb[3][3];
		CHECK(srt_trajectory_pose(file, i, NULL, &s1, &a));
		CHECK(srt_trajectory_pose(gen, i, NULL, &s2, &b));
		CHECK(!strcmp(s1, s2));
		CHECK_NEAR(a.t.x, b.t.x, 1e-9);
		CHECK_NEAR(a.t.y, b.t.y, 1e-9);
		CHECK_NEAR(a.t.z, b.t.z, 1e-9);
		srt_pose_rotation(a, ra);
		srt_pose_rotation(b, rb);
		for (int k = 0; k < 9; k++)
			CHECK_NEAR(ra[k / 3][k % 3], rb[k / 3][k % 3], 1e-9);
	}
	srt_trajectory_destroy(file);
	srt_trajectory_destroy(gen);
}

const struct test_case tests_trajectory[] = {
	{"a TUM file is read exactly", tum_file_is_read_exactly},
	{"an EuRoC CSV is read w first, in nanoseconds", euroc_csv_is_read_w_first_in_nanoseconds},
	{"malformed lines are refused at their line", malformed_lines_are_refused_at_their_line},
	{"the quaternion's norm is checked to 1e-6", quaternion_norm_is_checked_to_1e_6},
	{"the orbit looks at its centre from its radius and height",
	 orbit_looks_at_its_centre_from_the_radius_and_height},
	{"the line runs from a to b looking along it", line_runs_from_a_to_b_looking_along_it},
	{"the generators refuse what cannot be posed", generators_refuse_what_cannot_be_posed},
	{"the example scenes/orbit.tum is the orbit generator's",
	 example_orbit_file_is_the_orbit_generator},
	{NULL, NULL},
};
