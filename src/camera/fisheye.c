/* The spherical (fisheye) cameras, thesis 4.2.3. All rays start at P_k.
 * The image circle is inscribed in the frame: (x, y) scales (i, j) by the
 * aspect so that v = |(x, y)| = 1 on the circle; v > 1 gets no ray. */
#include "camera/camera.h"

static double fisheye_xy(const struct camera *cam, double i, double j, double *x,
			 double *y)
{
	*x = i * cam->aspect_x;
	*y = j * cam->aspect_y;
	return sqrt(*x * *x + *y * *y);
}

static void fisheye_out(const struct camera *cam, struct vec3 d, struct ray *out)
{
	out->origin = cam->position;
	out->dir = v3_norm(d);
	out->tmin = 0.0;
	out->tmax = INFINITY;
}

/* eq. 30: X = O(i, j) + d_k s_k with d_k = sqrt(1 - v^2): the orthographic
 * fisheye, r = sin(theta), 180 degrees across the circle. */
bool camera_fisheye180_ray(const struct camera *cam, double i, double j, struct ray *out)
{
	double x, y, v = fisheye_xy(cam, i, j, &x, &y);
	if (!(v <= 1.0))
		return false;
	struct vec3 d = v3_scale(cam->forward, sqrt(fmax(0.0, 1.0 - v * v)));
	d = v3_madd(d, cam->right, x);
	d = v3_madd(d, cam->up, y);
	fisheye_out(cam, d, out);
	return true;
}

/* The thesis's eq. 31 keeps the lateral part at length v, so it is not
 * monotonic and tops out at 135 degrees. We keep its intent — an
 * orthographic fisheye per hemisphere, front disc v <= 1/2, back ring —
 * by letting the lateral part be sin(theta): 2v on the disc (d_k =
 * sqrt(1 - 4v^2), as eq. 31) and 2(1 - v) on the ring (d_k negative).
 * theta is continuous and monotonic, 90 degrees at v = 1/2 and 180 at 1. */
double camera_fisheye360_theta(double v)
{
	if (v <= 0.5)
		return asin(fmin(1.0, 2.0 * v));
	return 3.14159265358979323846 - asin(fmin(1.0, 2.0 * (1.0 - v)));
}

bool camera_fisheye360_ray(const struct camera *cam, double i, double j, struct ray *out)
{
	double x, y, v = fisheye_xy(cam, i, j, &x, &y);
	if (!(v <= 1.0))
		return false;
	double theta = camera_fisheye360_theta(v);
	struct vec3 d = v3_scale(cam->forward, cos(theta));
	if (v > 0.0) {
		double s = sin(theta) / v;
		d = v3_madd(d, cam->right, x * s);
		d = v3_madd(d, cam->up, y * s);
	}
	fisheye_out(cam, d, out);
	return true;
}
