/* Trajectories: timed body poses world_from_body, read from the two
 * ground-truth formats vision tools share, or generated.
 *
 * - TUM RGB-D (Sturm et al., "A benchmark for the evaluation of RGB-D
 *   SLAM systems", IROS 2012; the benchmark's file-format page): one pose
 *   a line, "timestamp tx ty tz qx qy qz qw", separated by spaces, the
 *   time in seconds, the quaternion x y z w; '#' starts a comment line.
 * - EuRoC MAV (Burri et al., "The EuRoC micro aerial vehicle datasets",
 *   IJRR 2016; the ASL dataset format): comma-separated, "#timestamp,
 *   p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [],
 *   q_RS_y [], q_RS_z []" and in state_groundtruth_estimate0/data.csv
 *   nine more columns (velocity, gyroscope and accelerometer biases),
 *   the time in integer nanoseconds, the quaternion w first.
 *
 * Told apart by content: a pose line holding a comma is EuRoC's. Every
 * line is checked (count of numbers, each a finite number, the stamp's
 * form, the quaternion's norm, increasing stamps) and a failure names the
 * file, the line and the column: "poses.txt:12: qw: ...". The generators
 * are in trajectory_gen.c. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "dataset/trajectory.h"
#include "load/file_check.h"
#include "math/pose.h"

/* a trajectory is text, tens of bytes a pose: 256 MiB is millions of
 * poses, beyond any dataset's ground truth (EuRoC's longest is ~20 MB) */
#define MAX_FILE_BYTES ((size_t)1 << 28)
/* a pose line is under 100 bytes; EuRoC's 17 columns under 300 */
#define MAX_LINE_BYTES 4096
/* what a generator makes, and a file holds */
#define MAX_POSES TRAJECTORY_MAX_POSES
/* EuRoC's CSV may carry more columns after the pose; this many at most */
#define MAX_COLUMNS 64
/* a time stamp's text: TUM's "1305031102.175304", EuRoC's 19 digits */
#define MAX_STAMP TRAJECTORY_MAX_STAMP
/* the norm a unit quaternion may be off by, as written */
#define NORM_TOLERANCE 1e-6

struct srt_trajectory {
	size_t n, cap;
	double *seconds;
	struct srt_pose *poses;
	size_t *stamp_at; /* each stamp's offset in stamps */
	int *lines;       /* each pose's line in its file (0: generated) */
	char *stamps;
	size_t stamps_len, stamps_cap;
	size_t nnormalised;
	int first_normalised;
};

enum format { FORMAT_UNKNOWN, FORMAT_TUM, FORMAT_EUROC };

struct srt_trajectory *trajectory_new(struct srt_error *err)
{
	struct srt_trajectory *t = calloc(1, sizeof *t);
	if (!t)
		error_fail(err, SRT_ERR_NOMEM, "out of memory for a trajectory");
	return t;
}

void srt_trajectory_destroy(struct srt_trajectory *t)
{
	if (!t)
		return;
	free(t->seconds);
	free(t->poses);
	free(t->stamp_at);
	free(t->lines);
	free(t->stamps);
	free(t);
}

static bool grow(void **p, size_t cap, size_t elem)
{
	void *q = realloc(*p, cap * elem);
	if (!q)
		return false;
	*p = q;
	return true;
}

bool trajectory_append(struct srt_trajectory *t, double seconds, const char *stamp,
		       size_t stamp_len, struct srt_pose pose, int line)
{
	if (t->n == t->cap) {
		size_t nc = t->cap ? t->cap * 2 : 256;
		if (!grow((void **)&t->seconds, nc, sizeof *t->seconds) ||
		    !grow((void **)&t->poses, nc, sizeof *t->poses) ||
		    !grow((void **)&t->stamp_at, nc, sizeof *t->stamp_at) ||
		    !grow((void **)&t->lines, nc, sizeof *t->lines))
			return false;
		t->cap = nc;
	}
	if (t->stamps_cap - t->stamps_len < stamp_len + 1) {
		size_t nc = t->stamps_cap ? t->stamps_cap * 2 : 4096;
		while (nc - t->stamps_len < stamp_len + 1)
			nc *= 2;
		if (!grow((void **)&t->stamps, nc, 1))
			return false;
		t->stamps_cap = nc;
	}
	memcpy(t->stamps + t->stamps_len, stamp, stamp_len);
	t->stamps[t->stamps_len + stamp_len] = '\0';
	t->stamp_at[t->n] = t->stamps_len;
	t->stamps_len += stamp_len + 1;
	t->seconds[t->n] = seconds;
	t->poses[t->n] = pose;
	t->lines[t->n] = line;
	t->n++;
	return true;
}

size_t srt_trajectory_count(const struct srt_trajectory *t)
{
	return t ? t->n : 0;
}

bool srt_trajectory_pose(const struct srt_trajectory *t, size_t i, double *seconds,
			 const char **stamp, struct srt_pose *world_from_body)
{
	if (!t || i >= t->n)
		return false;
	if (seconds)
		*seconds = t->seconds[i];
	if (stamp)
		*stamp = t->stamps + t->stamp_at[i];
	if (world_from_body)
		*world_from_body = t->poses[i];
	return true;
}

size_t srt_trajectory_normalised(const struct srt_trajectory *t, int *first_line)
{
	if (first_line)
		*first_line = t ? t->first_normalised : 0;
	return t ? t->nnormalised : 0;
}

/* ---- reading --------------------------------------------------------------- */

/* "path:line: field: what" (line 0: "path: ..."), the place as data. */
static bool SRT_PRINTF(5, 6) fail_at(struct srt_error *err, const char *path, int line,
				     const char *field, const char *fmt, ...)
{
	if (!err)
		return false;
	char what[sizeof err->message], place[400];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(what, sizeof what, fmt, ap);
	va_end(ap);
	int n = line > 0 ? snprintf(place, sizeof place, "%.255s:%d: ", path, line)
			 : snprintf(place, sizeof place, "%.255s: ", path);
	if (field[0])
		snprintf(place + n, sizeof place - (size_t)n, "%.63s: ", field);
	error_fail(err, SRT_ERR_PARSE, "%s%s", place, what);
	snprintf(err->file, sizeof err->file, "%.255s", path);
	snprintf(err->field, sizeof err->field, "%.63s", field);
	err->line = line;
	err->detail = (int)strnlen(place, sizeof err->message - 1);
	return false;
}

/* A field's text for a message, control bytes shown as '?', long ones cut. */
static const char *shown(const char *s, size_t n, char *buf, size_t size)
{
	size_t k, max = size - 4;
	for (k = 0; k < n && k < max; k++)
		buf[k] = (unsigned char)s[k] < 32 || (unsigned char)s[k] == 127 ? '?' : s[k];
	if (k < n)
		memcpy(buf + k, "...", 3), k += 3;
	buf[k] = '\0';
	return buf;
}

/* One field of a line. */
struct field {
	const char *s;
	size_t n;
};

static bool is_blank(char c)
{
	return c == ' ' || c == '\t';
}

/* Splits a line into fields: TUM by runs of blanks, EuRoC by commas (each
 * field trimmed of blanks). Returns the count, up to max + 1 (more than
 * max: too many, not all stored). */
static int split(const char *s, size_t n, enum format fmt, struct field *out, int max)
{
	int count = 0;
	size_t k = 0;
	if (fmt == FORMAT_TUM) {
		while (k < n) {
			while (k < n && is_blank(s[k]))
				k++;
			if (k == n)
				break;
			size_t start = k;
			while (k < n && !is_blank(s[k]))
				k++;
			if (count < max)
				out[count] = (struct field){s + start, k - start};
			if (++count > max)
				return count;
		}
		return count;
	}
	for (;;) {
		size_t start = k;
		while (k < n && s[k] != ',')
			k++;
		size_t a = start, b = k;
		while (a < b && is_blank(s[a]))
			a++;
		while (b > a && is_blank(s[b - 1]))
			b--;
		if (count < max)
			out[count] = (struct field){s + a, b - a};
		if (++count > max || k == n)
			return count;
		k++; /* past the comma */
	}
}

/* A number as a vision tool writes one: optional sign, digits, a point,
 * an exponent; no hexadecimal, "nan" or "inf" (strtod reads those). */
static bool read_number(struct field f, double *out)
{
	char buf[80];
	if (f.n == 0 || f.n >= sizeof buf)
		return false;
	for (size_t k = 0; k < f.n; k++) {
		char c = f.s[k];
		if (!((c >= '0' && c <= '9') || c == '.' || c == 'e' || c == 'E' || c == '+' ||
		      c == '-'))
			return false;
	}
	memcpy(buf, f.s, f.n);
	buf[f.n] = '\0';
	char *end;
	*out = strtod(buf, &end);
	return end == buf + f.n;
}

/* A time stamp: digits with at most one '.', with digits on both sides of
 * it (TUM's seconds; "5." and ".5" would name files "000000_5..png" and
 * "000000_.5.png"), digits only (EuRoC's nanoseconds); no sign, no
 * exponent. */
static bool stamp_valid(struct field f, bool integer)
{
	size_t digits = 0, points = 0;
	if (f.n == 0 || f.n > MAX_STAMP)
		return false;
	for (size_t k = 0; k < f.n; k++) {
		if (f.s[k] >= '0' && f.s[k] <= '9')
			digits++;
		else if (f.s[k] == '.' && !integer)
			points++;
		else
			return false;
	}
	if (points == 1 && (f.s[0] == '.' || f.s[f.n - 1] == '.'))
		return false;
	return digits > 0 && points <= 1;
}

/* Compares two valid stamps as the decimal numbers they are, exactly
 * (doubles would merge stamps a nanosecond apart at 10^9 seconds). */
static int stamp_cmp(const char *a, const char *b)
{
	while (*a == '0')
		a++;
	while (*b == '0')
		b++;
	size_t ia = strcspn(a, "."), ib = strcspn(b, ".");
	if (ia != ib)
		return ia < ib ? -1 : 1;
	int c = memcmp(a, b, ia);
	if (c)
		return c < 0 ? -1 : 1;
	a += ia + (a[ia] == '.');
	b += ib + (b[ib] == '.');
	while (*a || *b) {
		char da = *a ? *a++ : '0', db = *b ? *b++ : '0';
		if (da != db)
			return da < db ? -1 : 1;
	}
	return 0;
}

/* EuRoC's integer nanoseconds as seconds: whole seconds and the rest
 * apart, so that no 19-digit integer is rounded before the division. */
static double euroc_seconds(const char *s, size_t n)
{
	double whole = 0, ns = 0;
	size_t split_at = n > 9 ? n - 9 : 0;
	for (size_t k = 0; k < split_at; k++)
		whole = whole * 10 + (s[k] - '0');
	for (size_t k = split_at; k < n; k++)
		ns = ns * 10 + (s[k] - '0');
	return whole + ns * 1e-9;
}

static const char *const tum_fields[8] = {"timestamp", "tx", "ty", "tz",
					  "qx", "qy", "qz", "qw"};
/* EuRoC's columns, in its order: the quaternion w first */
static const char *const euroc_fields[8] = {"timestamp", "tx", "ty", "tz",
					    "qw", "qx", "qy", "qz"};

/* A field's name for messages: the pose's own, or "column N". */
static const char *field_name(enum format fmt, int k, char *buf, size_t size)
{
	if (k < 8)
		return fmt == FORMAT_TUM ? tum_fields[k] : euroc_fields[k];
	snprintf(buf, size, "column %d", k + 1);
	return buf;
}

/* An EuRoC header ("#timestamp, p_RS_R_x [m], ..., q_RS_w [], ...") names
 * its columns: when it has them, the quaternion's must be w x y z, or the
 * file is some other CSV whose order this reader would misread. */
static bool euroc_header_fits(const char *path, int line, const char *s, size_t n,
			      struct srt_error *err)
{
	struct field f[MAX_COLUMNS];
	int count = split(s, n, FORMAT_EUROC, f, MAX_COLUMNS);
	if (count < 8 || count > MAX_COLUMNS)
		return true; /* not a header of a pose file: a comment */
	static const char axes[4] = {'w', 'x', 'y', 'z'};
	for (int k = 4; k < 8; k++) {
		/* the name without its unit: "q_RS_w []" -> "q_RS_w" */
		size_t len = 0;
		while (len < f[k].n && f[k].s[len] != '[')
			len++;
		while (len > 0 && is_blank(f[k].s[len - 1]))
			len--;
		char last = len ? f[k].s[len - 1] : '\0';
		if (last != axes[k - 4] && last != axes[k - 4] - 'a' + 'A') {
			char name[48];
			return fail_at(err, path, line, "header",
				       "column %d is \"%s\" where EuRoC's layout has the "
				       "quaternion's %c (timestamp, p x y z, q w x y z): not "
				       "an EuRoC pose file",
				       k + 1, shown(f[k].s, len, name, sizeof name), axes[k - 4]);
		}
	}
	return true;
}

/* The reader's state across lines. */
struct reader {
	const char *path;
	unsigned flags;
	struct srt_error *err;
	struct srt_trajectory *t;
	enum format fmt;
	int columns;      /* EuRoC: the first pose line's count */
	int prev_line;    /* the last pose's line */
	const char *header; /* the last comment line before the first pose */
	size_t header_n;
	int header_line;
};

static bool read_pose_line(struct reader *r, int line, const char *s, size_t n)
{
	if (r->fmt == FORMAT_UNKNOWN) {
		r->fmt = memchr(s, ',', n) ? FORMAT_EUROC : FORMAT_TUM;
		if (r->fmt == FORMAT_EUROC && r->header &&
		    !euroc_header_fits(r->path, r->header_line, r->header, r->header_n, r->err))
			return false;
	}
	struct field f[MAX_COLUMNS];
	char nbuf[24], text[64];
	int count = split(s, n, r->fmt, f, MAX_COLUMNS);
	if (r->fmt == FORMAT_TUM && count != 8)
		return fail_at(r->err, r->path, line, "",
			       "%s%d field%s, a TUM pose line has 8: timestamp tx ty tz qx qy qz qw",
			       count > MAX_COLUMNS ? "over " : "",
			       count > MAX_COLUMNS ? MAX_COLUMNS : count, count == 1 ? "" : "s");
	if (r->fmt == FORMAT_EUROC) {
		if (count > MAX_COLUMNS)
			return fail_at(r->err, r->path, line, "", "over %d columns", MAX_COLUMNS);
		if (count < 8)
			return fail_at(r->err, r->path, line, "",
				       "%d columns, an EuRoC pose line has at least 8: "
				       "timestamp [ns], p x y z, q w x y z",
				       count);
		if (r->columns && count != r->columns)
			return fail_at(r->err, r->path, line, "",
				       "%d columns, where the first pose line (line %d) has %d",
				       count, r->t->lines[0], r->columns);
		r->columns = count;
	}
	/* the stamp, kept as written */
	bool euroc = r->fmt == FORMAT_EUROC;
	if (!stamp_valid(f[0], euroc))
		return fail_at(r->err, r->path, line, "timestamp",
			       "\"%s\" is not a time stamp: %s", shown(f[0].s, f[0].n, text, sizeof text),
			       euroc ? "EuRoC's is whole nanoseconds, digits only (at most "
				       "40)"
				     : "seconds, digits with at most one '.' (no sign or "
				       "exponent, at most 40 characters)");
	if (euroc && f[0].n > 19)
		return fail_at(r->err, r->path, line, "timestamp",
			       "%s nanoseconds has more than 19 digits",
			       shown(f[0].s, f[0].n, text, sizeof text));
	char stamp[MAX_STAMP + 1];
	memcpy(stamp, f[0].s, f[0].n);
	stamp[f[0].n] = '\0';
	double seconds;
	if (euroc) {
		seconds = euroc_seconds(stamp, f[0].n);
	} else {
		seconds = strtod(stamp, NULL);
		if (!isfinite(seconds))
			return fail_at(r->err, r->path, line, "timestamp", "%s is not finite", stamp);
	}
	if (r->t->n) {
		const char *prev = r->t->stamps + r->t->stamp_at[r->t->n - 1];
		if (stamp_cmp(stamp, prev) <= 0)
			return fail_at(r->err, r->path, line, "timestamp",
				       "%s is not after line %d's %s (time stamps must increase)",
				       stamp, r->prev_line, prev);
	}
	/* every other column a finite number, the pose's and any after it */
	double v[MAX_COLUMNS];
	for (int k = 1; k < count; k++) {
		const char *name = field_name(r->fmt, k, nbuf, sizeof nbuf);
		if (!read_number(f[k], &v[k]))
			return fail_at(r->err, r->path, line, name, "\"%s\" is not a number",
				       shown(f[k].s, f[k].n, text, sizeof text));
		if (!isfinite(v[k]))
			return fail_at(r->err, r->path, line, name, "%s is not finite",
				       shown(f[k].s, f[k].n, text, sizeof text));
	}
	struct srt_pose p = {.t = {v[1], v[2], v[3]}};
	if (euroc) {
		p.q[0] = v[5], p.q[1] = v[6], p.q[2] = v[7], p.q[3] = v[4];
	} else {
		p.q[0] = v[4], p.q[1] = v[5], p.q[2] = v[6], p.q[3] = v[7];
	}
	if (fabs(p.t.x) > SRT_MAX_COORD || fabs(p.t.y) > SRT_MAX_COORD ||
	    fabs(p.t.z) > SRT_MAX_COORD)
		return fail_at(r->err, r->path, line, "translation", "must be within +-%g",
			       SRT_MAX_COORD);
	double norm = sqrt(p.q[0] * p.q[0] + p.q[1] * p.q[1] + p.q[2] * p.q[2] + p.q[3] * p.q[3]);
	if (!(norm > 0) || !isfinite(norm))
		return fail_at(r->err, r->path, line, "quaternion",
			       "is %s: it is no rotation", norm > 0 ? "too large" : "zero");
	if (fabs(norm - 1) > NORM_TOLERANCE) {
		if (!(r->flags & SRT_TRAJECTORY_NORMALISE))
			return fail_at(r->err, r->path, line, "quaternion",
				       "its norm is %.9g, off 1 by %.3g (more than 1e-6); "
				       "normalising is available (--normalise-quaternions, "
				       "SRT_TRAJECTORY_NORMALISE)",
				       norm, fabs(norm - 1));
		for (int k = 0; k < 4; k++)
			p.q[k] /= norm;
		if (!r->t->nnormalised++)
			r->t->first_normalised = line;
	}
	if (r->t->n == MAX_POSES)
		return fail_at(r->err, r->path, line, "", "over %d poses", MAX_POSES);
	if (!trajectory_append(r->t, seconds, stamp, f[0].n, p, line))
		return error_fail(r->err, SRT_ERR_NOMEM, "%s: out of memory", r->path);
	r->prev_line = line;
	return true;
}

struct srt_trajectory *srt_trajectory_load(const char *path, unsigned flags,
					   struct srt_error *err)
{
	error_clear(err);
	if (!path || !path[0]) {
		error_fail(err, SRT_ERR_INVALID, "no trajectory file name given");
		return NULL;
	}
	if (flags & ~SRT_TRAJECTORY_NORMALISE) {
		error_fail(err, SRT_ERR_INVALID, "%s: unknown trajectory flags 0x%x", path, flags);
		return NULL;
	}
	size_t len;
	char *text = file_read_text(path, "the trajectory file", MAX_FILE_BYTES, &len, err);
	if (!text)
		return NULL;
	struct reader r = {.path = path, .flags = flags, .err = err, .t = trajectory_new(err)};
	bool ok = r.t != NULL;
	if (ok && memchr(text, '\0', len)) {
		size_t at = (size_t)((const char *)memchr(text, '\0', len) - text);
		int line = 1;
		for (size_t k = 0; k < at; k++)
			line += text[k] == '\n';
		ok = fail_at(err, path, line, "", "holds a NUL byte: not a text file");
	}
	int line = 0;
	for (size_t at = 0; ok && at < len;) {
		const char *s = text + at, *nl = memchr(s, '\n', len - at);
		size_t n = nl ? (size_t)(nl - s) : len - at;
		at += n + 1;
		line++;
		if (n > MAX_LINE_BYTES) {
			ok = fail_at(err, path, line, "", "longer than %d bytes", MAX_LINE_BYTES);
			break;
		}
		if (n && s[n - 1] == '\r')
			n--; /* CRLF line ends */
		while (n && is_blank(*s))
			s++, n--;
		while (n && is_blank(s[n - 1]))
			n--;
		if (n == 0)
			continue;
		if (s[0] == '#') {
			if (r.fmt == FORMAT_UNKNOWN) {
				r.header = s + 1;
				r.header_n = n - 1;
				r.header_line = line;
			}
			continue;
		}
		ok = read_pose_line(&r, line, s, n);
	}
	if (ok && r.t->n == 0)
		ok = fail_at(err, path, 0, "",
			     "no poses (every line is blank or a '#' comment)");
	free(text);
	if (!ok) {
		srt_trajectory_destroy(r.t);
		return NULL;
	}
	return r.t;
}
