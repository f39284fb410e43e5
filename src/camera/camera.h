/* Cameras: one "pixel -> ray" interface over a closed set of models
 * (thesis chapter 4), dispatched by kind.
 *
 * Parametric pixel coordinates (i, j) lie in [-1, 1]: i grows to the right,
 * j upwards, (0, 0) is the image centre. Image coordinates (px, py) are
 * continuous, py = 0 the top edge: pixel (x, y) spans [x, x + 1) x [y, y + 1)
 * and its centre (x + 0.5, y + 0.5) has i = 2 (x + 0.5) / W - 1,
 * j = 1 - 2 (y + 0.5) / H. */
#ifndef SRT_CAMERA_CAMERA_H
#define SRT_CAMERA_CAMERA_H

#include "math/ray.h"
#include "sewerrt/sewerrt.h"

struct camera {
	enum srt_camera_kind kind;
	struct vec3 position;          /* P_k */
	struct vec3 right, up, forward; /* orthonormal; forward = s_k */
	double half_width, half_height; /* of the projection rectangle */
	double pinhole_distance;        /* d_s */
	/* Fisheye: the image circle is inscribed in the frame, so
	 * (x, y) = (i * aspect_x, j * aspect_y) has |(x, y)| = 1 on the
	 * circle, with aspect = side / shorter side. */
	double aspect_x, aspect_y;
	int width, height;
};

/* Validates desc (finite values, non-zero direction, up not parallel to
 * it, positive sizes, fov in (0, 180)) and derives the camera. */
bool camera_init(struct camera *cam, const struct srt_camera_desc *desc,
		 int width, int height, struct srt_error *err);

/* The primary ray for (i, j), with dir of unit length, tmin = 0 and
 * tmax = inf. false: the model gives this pixel no ray (outside a
 * fisheye's image circle). */
bool camera_ray(const struct camera *cam, double i, double j, struct ray *out);

/* The interface the renderer uses (continuous image coordinates px, py
 * as in the public srt_camera_ray; lens_u, lens_v in [0, 1) for a thin
 * lens). */
bool camera_generate(const struct camera *cam, double px, double py, double lens_u,
		     double lens_v, struct ray *out);
/* World point -> image point; false when not visible. */
bool camera_project(const struct camera *cam, struct vec3 p, double *px, double *py);
/* z-depth of a world point: its distance along the view axis from the
 * camera's centre of projection (the plain camera: from its rectangle). */
double camera_z_depth(const struct camera *cam, struct vec3 p);

static inline void camera_pixel_ij(const struct camera *cam, double px, double py,
				   double *i, double *j)
{
	*i = 2.0 * px / cam->width - 1.0;
	*j = 1.0 - 2.0 * py / cam->height;
}

/* Per-model functions, called by camera_ray's switch. */
bool camera_plain_ray(const struct camera *cam, double i, double j, struct ray *out);
bool camera_pinhole_ray(const struct camera *cam, double i, double j, struct ray *out);
bool camera_fisheye180_ray(const struct camera *cam, double i, double j, struct ray *out);
bool camera_fisheye360_ray(const struct camera *cam, double i, double j, struct ray *out);

/* The fisheye 360 law: the angle from the view axis at radius v (0..1).
 * theta = asin(2v) on [0, 1/2], pi - asin(2 (1 - v)) on (1/2, 1]. */
double camera_fisheye360_theta(double v);

#endif
