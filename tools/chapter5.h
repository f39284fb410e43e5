/* The thesis's chapter 5 experiments (figures 5.2-5.8) as camera
 * descriptions, shared by the figure generator (tools/figures.c) and the
 * tests that check each finding (tests/test_findings.c).
 *
 * The thesis gives no numbers for its moves, so these are ours, chosen so
 * that every effect is plain to see:
 * - the default camera is scenes/thesis.json's: P_k = (0, 7, 16) looking at
 *   (0, 0, 1); the pinhole has fov 48 on a 2-unit rectangle; the plain
 *   camera a 14-unit rectangle (it frames the board as the pinhole does);
 * - "back" moves the camera 8 units against its view direction s_k and
 *   "left" 3 units (the spacing of the spheres) against its right vector,
 *   both keeping the direction (thesis footnote 5: moves are relative to
 *   the default view direction);
 * - "doubled" doubles the projection rectangle; the pinhole keeps its
 *   pinhole distance d_s, so its field of view widens (48 -> 83.4 degrees);
 * - the fields of view 22.5, 45 and 90 degrees are shown with the pinhole
 *   moved along the view axis so that the plane through the look-at point
 *   is framed 14 units wide, as by the plain camera: only the perspective
 *   differs, which is what the thesis compares;
 * - the fisheye stands among the spheres, at (0, 3, 1.2) looking along
 *   (0, -0.25, -1): six spheres in front of it, the back row behind it.
 */
#ifndef SRT_CHAPTER5_H
#define SRT_CHAPTER5_H

#include <math.h>

#include "sewerrt/sewerrt.h"

#define CH5_PI 3.14159265358979323846
#define CH5_BACK 8.0        /* scene units against s_k */
#define CH5_LEFT 3.0        /* scene units against right */
#define CH5_PLAIN_WIDTH 14.0
#define CH5_FISH_BACK 3.0   /* the fisheye's move back */

static inline struct srt_vec3 ch5_vec(double x, double y, double z)
{
	struct srt_vec3 v = {x, y, z};
	return v;
}

static inline struct srt_vec3 ch5_add(struct srt_vec3 a, struct srt_vec3 b, double t)
{
	return ch5_vec(a.x + t * b.x, a.y + t * b.y, a.z + t * b.z);
}

static inline struct srt_vec3 ch5_unit(struct srt_vec3 a)
{
	double l = sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
	return ch5_vec(a.x / l, a.y / l, a.z / l);
}

/* s_k and the right vector norm(s_k x up), as the library builds them. */
static inline struct srt_vec3 ch5_forward(const struct srt_camera_desc *c)
{
	return ch5_unit(ch5_add(c->look_at, c->position, -1));
}

static inline struct srt_vec3 ch5_right(const struct srt_camera_desc *c)
{
	struct srt_vec3 f = ch5_forward(c), u = c->up;
	return ch5_unit(ch5_vec(f.y * u.z - f.z * u.y, f.z * u.x - f.x * u.z,
				f.x * u.y - f.y * u.x));
}

/* Moves the camera (and its look-at point, so its direction stays) back
 * along -s_k and left along -right. */
static inline struct srt_camera_desc ch5_moved(struct srt_camera_desc c, double back,
					       double left)
{
	struct srt_vec3 d = ch5_add(ch5_vec(0, 0, 0), ch5_forward(&c), -back);
	d = ch5_add(d, ch5_right(&c), -left);
	c.position = ch5_add(c.position, d, 1);
	c.look_at = ch5_add(c.look_at, d, 1);
	return c;
}

/* The default pinhole: the thesis scene's own camera. */
static inline struct srt_camera_desc ch5_pinhole(void)
{
	struct srt_camera_desc c = {0};
	c.kind = SRT_CAMERA_PINHOLE;
	c.position = ch5_vec(0, 7, 16);
	c.look_at = ch5_vec(0, 0, 1);
	c.up = ch5_vec(0, 1, 0);
	c.real_width = 2;
	c.fov_deg = 48;
	return c;
}

static inline struct srt_camera_desc ch5_plain(void)
{
	struct srt_camera_desc c = ch5_pinhole();
	c.kind = SRT_CAMERA_PLAIN;
	c.real_width = CH5_PLAIN_WIDTH;
	c.fov_deg = 0;
	return c;
}

static inline struct srt_camera_desc ch5_plain_doubled(void)
{
	struct srt_camera_desc c = ch5_plain();
	c.real_width *= 2;
	return c;
}

/* d_s of the default pinhole: (real_width / 2) / tan(fov / 2). */
static inline double ch5_pinhole_distance(void)
{
	return 1.0 / tan(48.0 * CH5_PI / 360.0);
}

static inline struct srt_camera_desc ch5_pinhole_doubled(void)
{
	struct srt_camera_desc c = ch5_pinhole();
	c.pinhole_distance = ch5_pinhole_distance();
	c.fov_deg = 0;
	c.real_width *= 2;
	return c;
}

/* A pinhole of field fov whose pinhole is 7 / tan(fov/2) from the look-at
 * point, so that plane is framed CH5_PLAIN_WIDTH wide; P_k is d_s behind
 * the pinhole. */
static inline struct srt_camera_desc ch5_pinhole_fov(double fov_deg)
{
	struct srt_camera_desc c = ch5_pinhole();
	double t = tan(fov_deg * CH5_PI / 360.0);
	double from_look_at = (CH5_PLAIN_WIDTH / 2) / t + (c.real_width / 2) / t;
	c.position = ch5_add(c.look_at, ch5_forward(&c), -from_look_at);
	c.fov_deg = fov_deg;
	return c;
}

/* The fisheye of figures 5.7 and 5.8; kind SRT_CAMERA_FISHEYE (180,
 * the thesis's orthographic law) or SRT_CAMERA_FISHEYE360. */
static inline struct srt_camera_desc ch5_fisheye(enum srt_camera_kind kind)
{
	struct srt_camera_desc c = {0};
	c.kind = kind;
	c.position = ch5_vec(0, 3, 1.2);
	c.look_at = ch5_vec(0, 2.75, 0.2);
	c.up = ch5_vec(0, 1, 0);
	c.real_width = 2;
	return c;
}

/* The camera that shows the scene from outside, with the fisheye drawn as
 * a small blue ball (figure 5.7, left). */
static inline struct srt_camera_desc ch5_outside(void)
{
	struct srt_camera_desc c = ch5_pinhole();
	c.position = ch5_vec(6, 15, 12);
	c.look_at = ch5_vec(0, 0.5, 0.5);
	c.fov_deg = 50;
	return c;
}

/* The comparison scene's spheres (figure 5.1): centre (x, 1, z) for x, z in
 * {-3, 0, 3}, radius 1; index 3 * row + column, row 0 the far row (z = -3),
 * column 0 the left one (x = -3), as in scenes/thesis.json. */
static inline struct srt_vec3 ch5_sphere_center(int k)
{
	return ch5_vec(-3.0 + 3.0 * (k % 3), 1.0, -3.0 + 3.0 * (k / 3));
}

#endif
