/* The preview window's camera, as the command line states it: the
 * vector arithmetic its moves need (the public header has the type, not
 * the arithmetic), its field of view asked of the model through the
 * registry, its label, and the sewerrt options that render it. */
#ifndef SEWERRT_CLI_VIEW_CAMERA_H
#define SEWERRT_CLI_VIEW_CAMERA_H

#include <math.h>
#include <stdbool.h>
#include <stddef.h>

#include "sewerrt/sewerrt.h"

/* cli/ sees the public header only, which has no pi */
#define DEG (3.14159265358979323846 / 180.0)

static inline struct srt_vec3 v_add(struct srt_vec3 a, struct srt_vec3 b)
{
	return (struct srt_vec3){a.x + b.x, a.y + b.y, a.z + b.z};
}

static inline struct srt_vec3 v_sub(struct srt_vec3 a, struct srt_vec3 b)
{
	return (struct srt_vec3){a.x - b.x, a.y - b.y, a.z - b.z};
}

static inline struct srt_vec3 v_scale(struct srt_vec3 a, double s)
{
	return (struct srt_vec3){a.x * s, a.y * s, a.z * s};
}

static inline double v_dot(struct srt_vec3 a, struct srt_vec3 b)
{
	return a.x * b.x + a.y * b.y + a.z * b.z;
}

static inline struct srt_vec3 v_cross(struct srt_vec3 a, struct srt_vec3 b)
{
	return (struct srt_vec3){a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z,
				 a.x * b.y - a.y * b.x};
}

static inline double v_len(struct srt_vec3 a)
{
	return sqrt(v_dot(a, a));
}

static inline struct srt_vec3 v_unit(struct srt_vec3 a)
{
	return v_scale(a, 1.0 / v_len(a));
}

/* v turned by angle (radians) about the unit axis k, right-handed
 * (Rodrigues' formula). */
static inline struct srt_vec3 v_rotate(struct srt_vec3 v, struct srt_vec3 k, double angle)
{
	double c = cos(angle), s = sin(angle);
	return v_add(v_add(v_scale(v, c), v_scale(v_cross(k, v), s)),
		     v_scale(k, v_dot(k, v) * (1 - c)));
}

static inline double v_angle_deg(struct srt_vec3 a, struct srt_vec3 b)
{
	return atan2(v_len(v_cross(a, b)), v_dot(a, b)) / DEG;
}

/* Do cameras a and b (both w x h) give the same rays? At the centre and
 * the four quarter points: the same validity, and the points one unit
 * along the rays within rel of each other (relative to the origins). */
bool same_rays(const struct srt_camera *a, const struct srt_camera *b, int w, int h,
		      double rel);

/* d's fov set to fov, and the other of each pair it may not be given
 * with (the pinhole's pinhole distance, its intrinsics) reset to its
 * default, as --fov does. */
void give_fov(struct srt_camera_desc *d, double fov);

/* The field of view d gives, in degrees, for the keys that change it: its
 * fov when it gives one; when 0, the field its model derives (the
 * pinhole's from its pinhole distance, a fisheye's whole 180 degrees),
 * found among the fields its image's edges show: twice the angle from the
 * view axis to the middle of the left edge, of the top edge, or to a
 * corner, whichever makes the same camera when given as fov. NAN: the
 * model has no fov, or none of them does. */
double current_fov(const struct srt_camera_desc *d, int w, int h);

/* "fisheye equidistant, fov 185" */
void camera_label(const struct srt_camera_desc *d, int w, int h, char *buf, size_t size);

/* The program's options that give the view d (w x h) with the same scene
 * file (`sewerrt SCENE OPTIONS` renders it): the model, the pose, and every
 * parameter of the model the command line can write out. A 0 that stands
 * for a default the model derives cannot be written: the field of view is
 * written as the one derived (current_fov), the others are left out
 * (docs/preview.md). */
void view_options(const struct srt_camera_desc *d, int w, int h, char *buf, size_t size);

#endif
