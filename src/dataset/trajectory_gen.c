/* The trajectory generators: an orbit about a point and a line between
 * two, each pose a camera-frame body looking at the point or along the
 * line, one every 1 / fps seconds (the stamps "%.9f" of that). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "core/error.h"
#include "dataset/trajectory.h"
#include "math/pose.h"
#include "math/vec.h"

#define PI 3.14159265358979323846
#define MAX_POSES TRAJECTORY_MAX_POSES
#define MAX_STAMP TRAJECTORY_MAX_STAMP

static struct vec3 to_vec(struct srt_vec3 a)
{
	return v3(a.x, a.y, a.z);
}

/* a / |a|, scaled first so that no square overflows; a must be non-zero */
static struct vec3 unit(struct vec3 a)
{
	return v3_norm(v3_div(a, v3_maxabs(a)));
}

/* The camera-frame orientation looking along fwd with up up (both unit,
 * not parallel): x right = fwd x up, y down = fwd x right, z = fwd, as
 * the camera's own set-up makes them. */
static void look_rotation(struct vec3 fwd, struct vec3 up, double q[4])
{
	struct vec3 right = unit(v3_cross(fwd, up)), down = v3_cross(fwd, right);
	double r[3][3] = {{right.x, down.x, fwd.x}, {right.y, down.y, fwd.y},
			  {right.z, down.z, fwd.z}};
	pose_quat_from_rotation(r, q);
}

/* The common checks of a generator's n, fps and up. */
static bool generator_valid(int n, int min_n, double fps, struct srt_vec3 up,
			    struct srt_error *err)
{
	if (n < min_n || n > MAX_POSES)
		return error_fail_field(err, SRT_ERR_INVALID, "n",
					"must be from %d to %d poses, got %d", min_n, MAX_POSES, n);
	/* stamps are written with 9 decimals: a frame at least 1 ns apart */
	if (!isfinite(fps) || !(fps > 0) || fps > 1e9)
		return error_fail_field(err, SRT_ERR_INVALID, "fps",
					"must be a finite number > 0 and at most 1e9, got %g", fps);
	/* the last stamp at most 1e12 s, so that every stamp's "%.9f" fits
	 * MAX_STAMP characters */
	if ((n - 1) / fps > 1e12)
		return error_fail_field(err, SRT_ERR_INVALID, "fps",
					"%g puts pose %d at %g s, past 1e12 s", fps, n - 1,
					(n - 1) / fps);
	if (!v3_finite(to_vec(up)) || v3_maxabs(to_vec(up)) == 0)
		return error_fail_field(err, SRT_ERR_INVALID, "up",
					"must be finite and not the zero vector");
	return true;
}

/* Appends pose i at time i / fps, its stamp "%.9f" of that, and seconds
 * read back from the stamp, so that time and text agree. */
static bool append_generated(struct srt_trajectory *t, int i, double fps, struct srt_pose p,
			     struct srt_error *err)
{
	char stamp[64];
	int len = snprintf(stamp, sizeof stamp, "%.9f", i / fps);
	if (len < 0 || len > MAX_STAMP) /* generator_valid bounds i / fps */
		return error_fail_field(err, SRT_ERR_INVALID, "fps",
					"pose %d's stamp would pass %d characters", i, MAX_STAMP);
	if (!trajectory_append(t, strtod(stamp, NULL), stamp, (size_t)len, p, 0))
		return error_fail(err, SRT_ERR_NOMEM, "out of memory for a trajectory");
	return true;
}

static bool coord_ok(struct srt_vec3 a)
{
	return v3_finite(to_vec(a)) && v3_maxabs(to_vec(a)) <= SRT_MAX_COORD;
}

struct srt_trajectory *srt_trajectory_orbit(struct srt_vec3 center, double radius,
					    double height, struct srt_vec3 up, int n,
					    double fps, struct srt_error *err)
{
	error_clear(err);
	if (!generator_valid(n, 1, fps, up, err))
		return NULL;
	if (!coord_ok(center)) {
		error_fail_field(err, SRT_ERR_INVALID, "center", "must be finite, within +-%g",
				 SRT_MAX_COORD);
		return NULL;
	}
	if (!isfinite(radius) || !(radius > 0) || radius > SRT_MAX_COORD) {
		error_fail_field(err, SRT_ERR_INVALID, "radius",
				 "must be a finite number > 0 and at most %g, got %g",
				 SRT_MAX_COORD, radius);
		return NULL;
	}
	if (!isfinite(height) || fabs(height) > SRT_MAX_COORD) {
		error_fail_field(err, SRT_ERR_INVALID, "height", "must be finite, within +-%g",
				 SRT_MAX_COORD);
		return NULL;
	}
	struct srt_trajectory *t = trajectory_new(err);
	if (!t)
		return NULL;
	/* the circle's plane: e1 the world's z (x when up is near z) made
	 * normal to up, e2 = up x e1, so the orbit starts on e1 and turns
	 * counter-clockwise seen from up's side (right-handed about up) */
	struct vec3 u = unit(to_vec(up)), c0 = to_vec(center);
	struct vec3 a = fabs(u.z) > 0.9 ? v3(1, 0, 0) : v3(0, 0, 1);
	struct vec3 e1 = unit(v3_madd(a, u, -v3_dot(a, u)));
	struct vec3 e2 = v3_cross(u, e1);
	for (int i = 0; i < n; i++) {
		double phi = 2 * PI * i / n, c = cos(phi), s = sin(phi);
		struct vec3 at = v3_add(c0, v3_add(v3_scale(v3_add(v3_scale(e1, c), v3_scale(e2, s)),
							      radius),
						  v3_scale(u, height)));
		struct srt_pose p = {.t = {at.x, at.y, at.z}};
		struct vec3 fwd = v3_sub(c0, at);
		struct vec3 side = v3_finite(fwd) && v3_maxabs(fwd) > 0 ? v3_cross(unit(fwd), u)
									: v3(0, 0, 0);
		/* looking along up (a radius lost beside the height) has no
		 * "right": 1e-9 rad is parallel, as the camera's set-up says */
		if (!v3_finite(at) || !(v3_len(side) > 1e-9)) {
			error_fail_field(err, SRT_ERR_INVALID, "radius",
					 "%g beside height %g puts pose %d looking along up", radius,
					 height, i);
			srt_trajectory_destroy(t);
			return NULL;
		}
		look_rotation(unit(fwd), u, p.q);
		if (!append_generated(t, i, fps, p, err)) {
			srt_trajectory_destroy(t);
			return NULL;
		}
	}
	return t;
}

struct srt_trajectory *srt_trajectory_line(struct srt_vec3 a, struct srt_vec3 b,
					   struct srt_vec3 up, int n, double fps,
					   struct srt_error *err)
{
	error_clear(err);
	if (!generator_valid(n, 2, fps, up, err))
		return NULL;
	if (!coord_ok(a) || !coord_ok(b)) {
		error_fail_field(err, SRT_ERR_INVALID, coord_ok(a) ? "b" : "a",
				 "must be finite, within +-%g", SRT_MAX_COORD);
		return NULL;
	}
	struct vec3 d = v3_sub(to_vec(b), to_vec(a));
	if (!v3_finite(d) || v3_maxabs(d) == 0) {
		error_fail_field(err, SRT_ERR_INVALID, "b",
				 "must differ from a (the line's direction is b - a)");
		return NULL;
	}
	struct vec3 fwd = unit(d), u = unit(to_vec(up));
	/* |fwd x up| = sin(angle): 1e-9 rad is parallel, as the camera says */
	if (!(v3_len(v3_cross(fwd, u)) > 1e-9)) {
		error_fail_field(err, SRT_ERR_INVALID, "up", "is parallel to the line b - a");
		return NULL;
	}
	struct srt_trajectory *t = trajectory_new(err);
	if (!t)
		return NULL;
	struct srt_pose p;
	look_rotation(fwd, u, p.q);
	for (int i = 0; i < n; i++) {
		/* (1 - s) a + s b: a and b exactly at the ends */
		double s = (double)i / (n - 1);
		p.t = (struct srt_vec3){(1 - s) * a.x + s * b.x, (1 - s) * a.y + s * b.y,
					(1 - s) * a.z + s * b.z};
		if (!append_generated(t, i, fps, p, err)) {
			srt_trajectory_destroy(t);
			return NULL;
		}
	}
	return t;
}
