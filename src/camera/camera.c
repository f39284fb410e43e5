#include "camera/camera.h"
#include "core/error.h"

static struct vec3 to_vec(struct srt_vec3 a)
{
	return v3(a.x, a.y, a.z);
}

bool camera_init(struct camera *cam, const struct srt_camera_desc *d, int width,
		 int height, struct srt_error *err)
{
	if (width <= 0 || height <= 0 || width > SRT_MAX_IMAGE_SIDE ||
	    height > SRT_MAX_IMAGE_SIDE)
		return srt_fail(err, SRT_ERR_INVALID,
				"width/height: %d x %d is outside 1..%d", width,
				height, SRT_MAX_IMAGE_SIDE);
	struct vec3 p = to_vec(d->position), at = to_vec(d->look_at), up = to_vec(d->up);
	if (!v3_finite(p) || v3_maxabs(p) > SRT_MAX_COORD)
		return srt_fail(err, SRT_ERR_INVALID,
				"position: must be finite, within +-%g", SRT_MAX_COORD);
	if (!v3_finite(at) || v3_maxabs(at) > SRT_MAX_COORD)
		return srt_fail(err, SRT_ERR_INVALID,
				"look_at: must be finite, within +-%g", SRT_MAX_COORD);
	if (!v3_finite(up))
		return srt_fail(err, SRT_ERR_INVALID, "up: must be finite");
	struct vec3 fwd = v3_sub(at, p);
	if (!v3_finite(fwd))
		return srt_fail(err, SRT_ERR_INVALID,
				"look_at: too far from position (the view direction overflows)");
	if (v3_maxabs(fwd) == 0.0)
		return srt_fail(err, SRT_ERR_INVALID,
				"look_at: equals position (zero-length view direction)");
	/* divide by the largest component first, so that neither squares of
	 * large values nor the reciprocal of a tiny one overflow */
	fwd = v3_norm(v3_div(fwd, v3_maxabs(fwd)));
	double up_max = v3_maxabs(up);
	struct vec3 right = up_max > 0.0 ? v3_cross(fwd, v3_div(up, up_max)) : up;
	/* |fwd x up| = sin(angle) for the scaled up: 1e-9 rad is parallel */
	if (!(v3_len(right) > 1e-9))
		return srt_fail(err, SRT_ERR_INVALID,
				"up: zero or parallel to the view direction");
	right = v3_norm(right);

	*cam = (struct camera){
		.kind = d->kind,
		.position = p,
		.right = right,
		.up = v3_cross(right, fwd),
		.forward = fwd,
		.width = width,
		.height = height,
	};
	double shorter = width < height ? width : height;
	cam->aspect_x = width / shorter;
	cam->aspect_y = height / shorter;

	switch (d->kind) {
	case SRT_CAMERA_PLAIN:
	case SRT_CAMERA_PINHOLE: {
		if (!isfinite(d->real_width) || d->real_width <= 0)
			return srt_fail(err, SRT_ERR_INVALID,
					"real_width: must be a finite number > 0, got %g",
					d->real_width);
		if (!isfinite(d->real_height) || d->real_height < 0)
			return srt_fail(err, SRT_ERR_INVALID,
					"real_height: must be finite and >= 0 (0: from the aspect), got %g",
					d->real_height);
		double rh = d->real_height > 0 ? d->real_height
					       : d->real_width * height / width;
		cam->half_width = d->real_width / 2;
		cam->half_height = rh / 2;
		if (d->kind == SRT_CAMERA_PLAIN)
			break;
		if (!isfinite(d->fov_deg) || d->fov_deg < 0 || d->fov_deg >= 180)
			return srt_fail(err, SRT_ERR_INVALID,
					"fov: must be in (0, 180) degrees (0: use pinhole_distance), got %g", d->fov_deg);
		if (d->fov_deg > 0) {
			/* tan(fov/2) = (real_width/2) / d_s (thesis 4.2.2) */
			double half = d->fov_deg * (3.14159265358979323846 / 360.0);
			cam->pinhole_distance = cam->half_width / tan(half);
		} else {
			if (!isfinite(d->pinhole_distance) || d->pinhole_distance <= 0)
				return srt_fail(err, SRT_ERR_INVALID,
						"pinhole_distance: must be a finite number > 0 "
						"(or give fov), got %g", d->pinhole_distance);
			cam->pinhole_distance = d->pinhole_distance;
		}
		break;
	}
	case SRT_CAMERA_FISHEYE180:
	case SRT_CAMERA_FISHEYE360:
		break;
	default:
		return srt_fail(err, SRT_ERR_INVALID, "type: unknown camera model %d",
				(int)d->kind);
	}
	return true;
}

bool camera_ray(const struct camera *cam, double i, double j, struct ray *out)
{
	switch (cam->kind) {
	case SRT_CAMERA_PLAIN:
		return camera_plain_ray(cam, i, j, out);
	case SRT_CAMERA_PINHOLE:
		return camera_pinhole_ray(cam, i, j, out);
	case SRT_CAMERA_FISHEYE180:
		return camera_fisheye180_ray(cam, i, j, out);
	case SRT_CAMERA_FISHEYE360:
		return camera_fisheye360_ray(cam, i, j, out);
	}
	return false;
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

/* Interim: the thesis's models through (i, j); the full set replaces it. */
bool camera_generate(const struct camera *cam, double px, double py, double lens_u,
		     double lens_v, struct ray *out)
{
	(void)lens_u;
	(void)lens_v;
	double i, j;
	camera_pixel_ij(cam, px, py, &i, &j);
	return camera_ray(cam, i, j, out);
}

double camera_z_depth(const struct camera *cam, struct vec3 p)
{
	struct vec3 o = cam->position;
	if (cam->kind == SRT_CAMERA_PINHOLE)
		o = v3_madd(o, cam->forward, cam->pinhole_distance);
	return v3_dot(v3_sub(p, o), cam->forward);
}
