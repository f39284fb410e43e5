/* Each camera's trajectory in the TUM RGB-D benchmark's format
 * ("timestamp tx ty tz qx qy qz qw", one pose a line, '#' comments; Sturm
 * et al., "A Benchmark for the Evaluation of RGB-D SLAM Systems", IROS
 * 2012, and the benchmark's file formats page): poses/<camera>.txt, the
 * camera's world_from_camera at each frame, at its centre of projection,
 * camera frame x right, y down, z forward, q a Hamilton unit quaternion in
 * x y z w order. Any camera has a pose, so every model is written. */
#include <stdlib.h>
#include <string.h>

#include "dataset/export_format.h"

/* The frame's time as TUM writes it, in seconds: the trajectory's own
 * text when it is in seconds (a TUM trajectory's), the decimal point put
 * into its integer nanoseconds (EuRoC's; exact, where the double's
 * seconds would round to a fraction of a microsecond), else the seconds
 * as a number that reads back exactly. */
static const char *stamp_text(const struct srt_export_frame *fr, char *buf, size_t n)
{
	const char *s = fr->stamp;
	char *end = NULL;
	double v = s && s[0] ? strtod(s, &end) : NAN;
	bool number = end && *end == '\0' && !strpbrk(s, " \t\n");
	double tol = 1e-9 * fmax(1.0, fabs(fr->seconds));
	if (number && fabs(v - fr->seconds) <= tol) {
		snprintf(buf, n, "%s", s);
		return buf;
	}
	size_t len = s ? strlen(s) : 0, digits = strspn(s ? s : "", "0123456789");
	if (number && len > 0 && digits == len && len < n - 12 &&
	    fabs(v * 1e-9 - fr->seconds) <= 1e-6 * fmax(1.0, fabs(fr->seconds))) {
		/* nanoseconds: "1403636579763555584" -> "1403636579.763555584" */
		if (len > 9) {
			snprintf(buf, n, "%.*s.%s", (int)(len - 9), s, s + len - 9);
		} else {
			/* "5" -> "0.000000005" */
			size_t zeros = 9 - len;
			memcpy(buf, "0.", 2);
			memset(buf + 2, '0', zeros);
			memcpy(buf + 2 + zeros, s, len + 1);
		}
		return buf;
	}
	char b[EXPORT_NUM];
	snprintf(buf, n, "%s", export_num(b, fr->seconds));
	return buf;
}

static bool write_camera(FILE *f, const char *path, const struct export_job *job, size_t c,
			 struct srt_error *err)
{
	(void)path;
	(void)err;
	fprintf(f, "# sewerrt: camera %s's trajectory (%s model), TUM RGB-D format\n"
		   "# timestamp tx ty tz qx qy qz qw\n"
		   "# world_from_camera: p_world = R(q) p_camera + t at the camera's centre of "
		   "projection;\n"
		   "# camera frame x right, y down, z forward (OpenCV's); q a Hamilton unit "
		   "quaternion\n",
		job->cams[c].name, job->cams[c].model);
	for (size_t k = 0; k < job->nframes; k++) {
		struct srt_pose p = export_world_from_camera(job, k, c);
		char t[64], b[7][EXPORT_NUM];
		const double v[7] = {p.t.x, p.t.y, p.t.z, p.q[0], p.q[1], p.q[2], p.q[3]};
		fprintf(f, "%s", stamp_text(&job->frames[k], t, sizeof t));
		for (int i = 0; i < 7; i++)
			fprintf(f, " %s", export_num(b[i], v[i]));
		fputc('\n', f);
	}
	return true;
}

bool export_tum_write(const struct export_job *job, struct srt_error *err)
{
	if (!export_make_folders(job->dir, "poses", err))
		return false;
	char **paths = export_camera_paths(job, "poses/", ".txt", err);
	bool ok = paths && export_write_files(job, (const char *const *)paths, job->ncams,
					      write_camera, err);
	export_free_paths(paths, job->ncams);
	return ok;
}
