/* Camera set-up (the pose here, then the registry's range check and the
 * model's own set-up), the dispatch of rays and projections over the
 * models, and the public srt_camera_* handle. Each model is one file of
 * this folder with its descriptor (model.h); docs/cameras.md states each. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "camera/camera.h"
#include "camera/model.h"
#include "core/error.h"
#include "math/pose.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

static struct vec3 to_vec(struct srt_vec3 a)
{
	return v3(a.x, a.y, a.z);
}

bool camera_init(struct camera *cam, const struct srt_camera_desc *d, int width,
		 int height, struct srt_error *err)
{
	if (width <= 0 || height <= 0 || width > SRT_MAX_IMAGE_SIDE ||
	    height > SRT_MAX_IMAGE_SIDE)
		return camera_fail(err, "width",
				"%d x %d is outside 1..%d", width,
				height, SRT_MAX_IMAGE_SIDE);
	struct vec3 p = to_vec(d->position), at = to_vec(d->look_at), up = to_vec(d->up);
	if (!v3_finite(p) || v3_maxabs(p) > SRT_MAX_COORD)
		return camera_fail(err, "position",
				"must be finite, within +-%g", SRT_MAX_COORD);
	if (!v3_finite(at) || v3_maxabs(at) > SRT_MAX_COORD)
		return camera_fail(err, "look_at",
				"must be finite, within +-%g", SRT_MAX_COORD);
	if (!v3_finite(up))
		return camera_fail(err, "up", "must be finite");
	struct vec3 fwd = v3_sub(at, p);
	if (!v3_finite(fwd))
		return camera_fail(err, "look_at",
				"too far from position (the view direction overflows)");
	if (v3_maxabs(fwd) == 0.0)
		return camera_fail(err, "look_at",
				"equals position (zero-length view direction)");
	/* divide by the largest component first, so that neither squares of
	 * large values nor the reciprocal of a tiny one overflow */
	fwd = v3_norm(v3_div(fwd, v3_maxabs(fwd)));
	double up_max = v3_maxabs(up);
	struct vec3 right = up_max > 0.0 ? v3_cross(fwd, v3_div(up, up_max)) : up;
	/* |fwd x up| = sin(angle) for the scaled up: 1e-9 rad is parallel */
	if (!(v3_len(right) > 1e-9))
		return camera_fail(err, "up",
				"zero or parallel to the view direction");
	right = v3_norm(right);

	*cam = (struct camera){
		.kind = d->kind,
		.position = p,
		.right = right,
		.up = v3_cross(right, fwd),
		.forward = fwd,
		.center = p,
		.width = width,
		.height = height,
		.beta = 1,
		.radius_max = INFINITY,
		.theta_max = PI,
	};
	double shorter = width < height ? width : height;
	cam->aspect_x = width / shorter;
	cam->aspect_y = height / shorter;

	const struct camera_model *m = camera_model_of(d->kind);
	if (!m)
		return camera_fail(err, "type", "unknown camera model %d", (int)d->kind);
	/* the table's ranges, then the model's own rules */
	return camera_check_params(m, d, err) && m->setup(cam, d, err);
}

/* ---- rays and projections ------------------------------------------------ */

void camera_concentric_disc(double u, double v, double *dx, double *dy)
{
	/* Shirley & Chiu 1997, "A low distortion map between disk and square":
	 * the square's concentric squares go to concentric circles */
	double a = 2 * u - 1, b = 2 * v - 1, r, phi;
	if (a == 0 && b == 0) {
		*dx = *dy = 0;
		return;
	}
	if (fabs(a) > fabs(b)) {
		r = a;
		phi = (PI / 4) * (b / a);
	} else {
		r = b;
		phi = PI / 2 - (PI / 4) * (a / b);
	}
	*dx = r * cos(phi);
	*dy = r * sin(phi);
}

/* The plain camera, thesis 4.2.1, eq. 26: every ray starts on the
 * projection rectangle at O(i, j) and runs along the view direction. */
static void plain_ray(const struct camera *cam, double i, double j, struct ray *out)
{
	struct vec3 o = v3_madd(cam->position, cam->right, i * cam->half_width);
	out->origin = v3_madd(o, cam->up, j * cam->half_height);
	out->dir = cam->forward;
}

/* The model's ray, unchecked (camera_generate checks it). */
static bool model_ray(const struct camera *cam, double px, double py, double lens_u,
		      double lens_v, struct ray *out)
{
	double i, j;
	struct vec3 d;
	out->tmin = 0.0;
	out->tmax = INFINITY;
	switch (cam->kind) {
	case SRT_CAMERA_PLAIN:
		camera_pixel_ij(cam, px, py, &i, &j);
		plain_ray(cam, i, j, out);
		return true;
	case SRT_CAMERA_PINHOLE:
		if (cam->thesis_pinhole) {
			camera_pixel_ij(cam, px, py, &i, &j);
			out->dir = camera_pinhole_thesis_dir(cam, i, j);
		} else {
			if (!camera_pinhole_unproject(cam, px, py, &d))
				return false;
			out->dir = v3_norm(camera_to_world_dir(cam, d));
		}
		out->origin = cam->center;
		if (cam->aperture > 0) {
			/* thin lens: the in-focus point of the pinhole ray, seen from
			 * a point of the lens disc (diameter aperture) */
			double lx, ly;
			double t = cam->focus_distance / v3_dot(out->dir, cam->forward);
			struct vec3 focus = v3_madd(cam->center, out->dir, t);
			camera_concentric_disc(lens_u, lens_v, &lx, &ly);
			struct vec3 o = v3_madd(cam->center, cam->right, lx * cam->aperture / 2);
			o = v3_madd(o, cam->up, ly * cam->aperture / 2);
			out->origin = o;
			out->dir = v3_norm(v3_sub(focus, o));
		}
		return true;
	case SRT_CAMERA_FISHEYE:
	case SRT_CAMERA_FISHEYE360:
		if (cam->thesis_fisheye) {
			camera_pixel_ij(cam, px, py, &i, &j);
			out->origin = cam->center;
			return cam->kind == SRT_CAMERA_FISHEYE
				       ? camera_fisheye180_thesis_dir(cam, i, j, &out->dir)
				       : camera_fisheye360_thesis_dir(cam, i, j, &out->dir);
		}
		break;
	default:
		break;
	}
	if (!camera_models[cam->kind]->unproject(cam, px, py, &d))
		return false;
	out->origin = cam->center;
	out->dir = v3_norm(camera_to_world_dir(cam, d));
	return true;
}

bool camera_generate(const struct camera *cam, double px, double py, double lens_u,
		     double lens_v, struct ray *out)
{
	if (!model_ray(cam, px, py, lens_u, lens_v, out))
		return false;
	/* Image points far outside the image (about 1e154 pixels and beyond)
	 * overflow on the way to a ray in each model's own way: v3_norm of a
	 * direction whose square overflows gives 0, the thin lens's focus
	 * point goes to infinity, the plain camera's origin leaves the
	 * doubles. One check here holds every model, present and future, to
	 * a finite origin and a finite unit direction; in-image rays pass it
	 * unchanged. (|d|^2 of a normalised d is 1 to a few ulps; 1e-12
	 * catches a v3_norm that under- or overflowed, never a good one.) */
	struct vec3 d = out->dir;
	return v3_finite(out->origin) && v3_finite(d) && fabs(v3_dot(d, d) - 1.0) <= 1e-12;
}

bool camera_project(const struct camera *cam, struct vec3 p, double *px, double *py)
{
	struct vec3 rel = v3_sub(p, cam->center);
	double x, y;
	if (!v3_finite(rel))
		return false;
	if (cam->kind == SRT_CAMERA_PLAIN) {
		/* invert eq. 26: O(i, j) = P_k + i hw right + j hh up, ahead of it */
		if (!(v3_dot(rel, cam->forward) >= 0))
			return false;
		x = (v3_dot(rel, cam->right) / cam->half_width + 1) * cam->width / 2;
		y = (1 - v3_dot(rel, cam->up) / cam->half_height) * cam->height / 2;
	} else {
		if (v3_maxabs(rel) == 0)
			return false;
		/* scale first: the model maps directions, any length */
		rel = v3_div(rel, v3_maxabs(rel));
		if (!camera_models[cam->kind]->project(cam, camera_to_local_dir(cam, rel), &x, &y))
			return false;
	}
	if (!(x >= 0 && x <= cam->width && y >= 0 && y <= cam->height))
		return false;
	*px = x;
	*py = y;
	return true;
}

double camera_z_depth(const struct camera *cam, struct vec3 p)
{
	return v3_dot(v3_sub(p, cam->center), cam->forward);
}

/* ---- the public handle --------------------------------------------------- */

struct srt_camera {
	struct camera cam;
	struct srt_camera_desc desc;
};

const struct camera *camera_of(const struct srt_camera *c, const struct srt_camera_desc **d)
{
	*d = &c->desc;
	return &c->cam;
}

struct srt_camera *srt_camera_create(const struct srt_camera_desc *desc, int width,
				     int height, struct srt_error *err)
{
	if (!desc) {
		error_fail(err, SRT_ERR_INVALID, "camera: no description given");
		return NULL;
	}
	struct srt_camera *c = malloc(sizeof *c);
	if (!c) {
		error_fail(err, SRT_ERR_NOMEM, "camera: out of memory");
		return NULL;
	}
	if (!camera_init(&c->cam, desc, width, height, err)) {
		error_prefix(err, "camera: ");
		free(c);
		return NULL;
	}
	c->desc = *desc;
	return c;
}

void srt_camera_destroy(struct srt_camera *cam)
{
	free(cam);
}

bool srt_camera_ray(const struct srt_camera *cam, double px, double py, double lens_u,
		    double lens_v, struct srt_vec3 *origin, struct srt_vec3 *dir)
{
	struct ray r;
	/* lens samples outside [0, 1) would leave the lens disc */
	if (!isfinite(px) || !isfinite(py) || !(lens_u >= 0 && lens_u < 1) ||
	    !(lens_v >= 0 && lens_v < 1) ||
	    !camera_generate(&cam->cam, px, py, lens_u, lens_v, &r))
		return false;
	if (origin)
		*origin = (struct srt_vec3){r.origin.x, r.origin.y, r.origin.z};
	if (dir)
		*dir = (struct srt_vec3){r.dir.x, r.dir.y, r.dir.z};
	return true;
}

bool srt_camera_project(const struct srt_camera *cam, struct srt_vec3 point, double *px,
			double *py)
{
	double x, y;
	if (!camera_project(&cam->cam, to_vec(point), &x, &y))
		return false;
	if (px)
		*px = x;
	if (py)
		*py = y;
	return true;
}

size_t srt_camera_rays(const struct srt_camera *cam, size_t n, const double *pixels,
		       double *origins, double *dirs, uint8_t *valid)
{
	size_t good = 0;
	for (size_t i = 0; i < n; i++) {
		struct srt_vec3 o = {NAN, NAN, NAN}, d = {NAN, NAN, NAN};
		bool ok = srt_camera_ray(cam, pixels[2 * i], pixels[2 * i + 1], 0.5, 0.5, &o, &d);
		if (!ok)
			o = d = (struct srt_vec3){NAN, NAN, NAN};
		good += ok;
		if (origins)
			memcpy(origins + 3 * i, (double[3]){o.x, o.y, o.z}, sizeof(double[3]));
		if (dirs)
			memcpy(dirs + 3 * i, (double[3]){d.x, d.y, d.z}, sizeof(double[3]));
		if (valid)
			valid[i] = ok;
	}
	return good;
}

size_t srt_camera_project_points(const struct srt_camera *cam, size_t n, const double *points,
				 double *pixels, uint8_t *valid)
{
	size_t good = 0;
	for (size_t i = 0; i < n; i++) {
		struct srt_vec3 p = {points[3 * i], points[3 * i + 1], points[3 * i + 2]};
		double x = NAN, y = NAN;
		bool ok = srt_camera_project(cam, p, &x, &y);
		if (!ok)
			x = y = NAN;
		good += ok;
		if (pixels) {
			pixels[2 * i] = x;
			pixels[2 * i + 1] = y;
		}
		if (valid)
			valid[i] = ok;
	}
	return good;
}

bool srt_camera_desc_place(struct srt_camera_desc *d, struct srt_pose world_from_camera)
{
	if (!pose_finite(world_from_camera))
		return false;
	double r[3][3];
	srt_pose_rotation(world_from_camera, r);
	/* the camera frame's z is the view direction, its y down (-up) */
	struct srt_vec3 fwd = {r[0][2], r[1][2], r[2][2]};
	d->position = world_from_camera.t;
	d->up = (struct srt_vec3){-r[0][1], -r[1][1], -r[2][1]};
	d->anchor = SRT_ANCHOR_CENTER;
	return srt_camera_set_direction(d, fwd);
}

struct srt_pose srt_camera_pose(const struct srt_camera *c)
{
	const struct camera *cam = &c->cam;
	/* columns: the camera's axes x right, y down, z forward in the world */
	struct vec3 down = v3_neg(cam->up);
	double r[3][3] = {{cam->right.x, down.x, cam->forward.x},
				{cam->right.y, down.y, cam->forward.y},
				{cam->right.z, down.z, cam->forward.z}};
	struct srt_pose p = {.t = {cam->center.x, cam->center.y, cam->center.z}};
	pose_quat_from_rotation(r, p.q);
	return p;
}

int srt_camera_width(const struct srt_camera *c)
{
	return c->cam.width;
}

int srt_camera_height(const struct srt_camera *c)
{
	return c->cam.height;
}

enum srt_camera_kind srt_camera_kind_of(const struct srt_camera *c)
{
	return c->cam.kind;
}

bool srt_camera_set_direction(struct srt_camera_desc *cam, struct srt_vec3 dir)
{
	struct vec3 d = to_vec(dir);
	double big = v3_maxabs(d);
	if (!v3_finite(d) || big == 0.0)
		return false;
	/* unit max-norm, so that position + direction stays finite */
	d = v3_div(d, big);
	cam->look_at = (struct srt_vec3){cam->position.x + d.x, cam->position.y + d.y,
					 cam->position.z + d.z};
	return true;
}
