/* The fisheye cameras: the four classical projection laws (the thesis's
 * orthographic one among them, 4.2.3, eq. 30), the thesis's 360 degree
 * double hemisphere (eq. 31, corrected) and Kannala and Brandt's
 * polynomial model ("A generic camera model and calibration method for
 * conventional, wide-angle, and fish-eye lenses", PAMI 2006; OpenCV's
 * cv::fisheye). All rays start at P_k.
 *
 * In the camera frame (x right, y down, z forward) a direction d at angle
 * theta = atan2(|(dx, dy)|, dz) from the axis, azimuth phi = atan2(dy, dx),
 * lands at radius r(theta) from (cx, cy):
 *     px = cx + fx r(theta) cos(phi), py = cy + fy r(theta) sin(phi).
 * atan2 keeps directions behind the camera (theta > 90 degrees) exact. */
#include "camera/camera.h"

#define PI 3.14159265358979323846

double camera_fisheye_law(enum srt_fisheye_law law, double theta)
{
	switch (law) {
	case SRT_FISHEYE_ORTHOGRAPHIC: return sin(theta);           /* r = f sin(theta) */
	case SRT_FISHEYE_EQUIDISTANT: return theta;                 /* r = f theta */
	case SRT_FISHEYE_EQUISOLID: return 2 * sin(theta / 2);      /* r = 2 f sin(theta/2) */
	case SRT_FISHEYE_STEREOGRAPHIC: return 2 * tan(theta / 2);  /* r = 2 f tan(theta/2) */
	}
	return NAN;
}

double camera_fisheye_law_inverse(enum srt_fisheye_law law, double r)
{
	switch (law) {
	case SRT_FISHEYE_ORTHOGRAPHIC: return asin(fmin(1.0, r));
	case SRT_FISHEYE_EQUIDISTANT: return r;
	case SRT_FISHEYE_EQUISOLID: return 2 * asin(fmin(1.0, r / 2));
	case SRT_FISHEYE_STEREOGRAPHIC: return 2 * atan(r / 2);
	}
	return NAN;
}

double camera_fisheye_law_limit(enum srt_fisheye_law law)
{
	return law == SRT_FISHEYE_ORTHOGRAPHIC ? PI / 2 : PI;
}

/* (mx, my) in units of f and its radius. */
static double normalised(const struct camera *cam, double px, double py, double *mx,
			 double *my)
{
	*mx = (px - cam->cx) / cam->fx;
	*my = (py - cam->cy) / cam->fy;
	return hypot(*mx, *my);
}

/* theta and the azimuth's unit vector of a camera-frame direction. */
static double polar(struct vec3 d, double *c, double *s)
{
	double rho = hypot(d.x, d.y);
	*c = rho > 0 ? d.x / rho : 1;
	*s = rho > 0 ? d.y / rho : 0;
	return atan2(rho, d.z);
}

/* A direction at theta along (mx, my) / r. */
static struct vec3 at_theta(double theta, double mx, double my, double r)
{
	if (!(r > 0))
		return v3(0, 0, 1);
	double s = sin(theta) / r;
	return v3(mx * s, my * s, cos(theta));
}

bool camera_fisheye_unproject(const struct camera *cam, double px, double py,
			      struct vec3 *d)
{
	double mx, my, r = normalised(cam, px, py, &mx, &my);
	if (!(r <= cam->radius_max))
		return false; /* outside the image circle */
	if (cam->law == SRT_FISHEYE_ORTHOGRAPHIC) {
		/* eq. 30: d = (x, y, d_k), d_k = sqrt(1 - v^2), already unit */
		*d = v3(mx, my, sqrt(fmax(0.0, 1.0 - r * r)));
		return true;
	}
	*d = at_theta(camera_fisheye_law_inverse(cam->law, r), mx, my, r);
	return true;
}

bool camera_fisheye_project(const struct camera *cam, struct vec3 d, double *px,
			    double *py)
{
	double c, s, theta = polar(d, &c, &s);
	if (!(theta <= cam->theta_max))
		return false;
	double r = camera_fisheye_law(cam->law, theta);
	*px = cam->cx + cam->fx * r * c;
	*py = cam->cy + cam->fy * r * s;
	return isfinite(*px) && isfinite(*py);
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
	return PI - asin(fmin(1.0, 2.0 * (1.0 - v)));
}

double camera_fisheye360_radius(double theta)
{
	return theta <= PI / 2 ? sin(theta) / 2 : 1 - sin(theta) / 2;
}

bool camera_fisheye360_unproject(const struct camera *cam, double px, double py,
				 struct vec3 *d)
{
	double mx, my, v = normalised(cam, px, py, &mx, &my);
	if (!(v <= 1.0))
		return false;
	*d = at_theta(camera_fisheye360_theta(v), mx, my, v);
	return true;
}

bool camera_fisheye360_project(const struct camera *cam, struct vec3 d, double *px,
			       double *py)
{
	double c, s, theta = polar(d, &c, &s);
	if (!(theta <= PI))
		return false;
	double v = camera_fisheye360_radius(theta);
	*px = cam->cx + cam->fx * v * c;
	*py = cam->cy + cam->fy * v * s;
	return isfinite(*px) && isfinite(*py);
}

/* ---- the thesis's formulas, in (i, j) --------------------------------------- */

/* The inscribed circle: (x, y) = (i a_x, j a_y), a = side / shorter side,
 * so that v = |(x, y)| = 1 on the circle. */
static double thesis_xy(const struct camera *cam, double i, double j, double *x,
			double *y)
{
	*x = i * cam->aspect_x;
	*y = j * cam->aspect_y;
	return sqrt(*x * *x + *y * *y);
}

/* eq. 30: X = O(i, j) + d_k s_k with d_k = sqrt(1 - v^2). */
bool camera_fisheye180_thesis_dir(const struct camera *cam, double i, double j,
				  struct vec3 *dir)
{
	double x, y, v = thesis_xy(cam, i, j, &x, &y);
	if (!(v <= 1.0))
		return false;
	struct vec3 d = v3_scale(cam->forward, sqrt(fmax(0.0, 1.0 - v * v)));
	d = v3_madd(d, cam->right, x);
	d = v3_madd(d, cam->up, y);
	*dir = v3_norm(d);
	return true;
}

/* eq. 31 corrected: the lateral part of length sin(theta(v)). */
bool camera_fisheye360_thesis_dir(const struct camera *cam, double i, double j,
				  struct vec3 *dir)
{
	double x, y, v = thesis_xy(cam, i, j, &x, &y);
	if (!(v <= 1.0))
		return false;
	double theta = camera_fisheye360_theta(v);
	struct vec3 d = v3_scale(cam->forward, cos(theta));
	if (v > 0.0) {
		double s = sin(theta) / v;
		d = v3_madd(d, cam->right, x * s);
		d = v3_madd(d, cam->up, y * s);
	}
	*dir = v3_norm(d);
	return true;
}

/* ---- Kannala-Brandt ------------------------------------------------------ */

double camera_kb_theta_d(const double k[4], double t)
{
	double t2 = t * t;
	return t * (1 + t2 * (k[0] + t2 * (k[1] + t2 * (k[2] + t2 * k[3]))));
}

double camera_kb_theta_d_deriv(const double k[4], double t)
{
	double t2 = t * t;
	return 1 + t2 * (3 * k[0] + t2 * (5 * k[1] + t2 * (7 * k[2] + t2 * 9 * k[3])));
}

bool camera_kb_unproject(const struct camera *cam, double px, double py, struct vec3 *d)
{
	double mx, my, td = normalised(cam, px, py, &mx, &my);
	if (!(td <= cam->radius_max))
		return false;
	/* theta_d(theta) = td on [0, theta_max], where theta_d grows: Newton's
	 * method inside a shrinking bracket */
	double lo = 0, hi = cam->theta_max, t = fmin(td, hi);
	for (int it = 0; it < 100; it++) {
		double g = camera_kb_theta_d(cam->k, t) - td;
		double dg = camera_kb_theta_d_deriv(cam->k, t);
		if (g > 0)
			hi = t;
		else
			lo = t;
		double next = dg > 0 ? t - g / dg : 0.5 * (lo + hi);
		if (!(next >= lo && next <= hi))
			next = 0.5 * (lo + hi);
		if (fabs(next - t) <= 1e-17 * (1 + t)) {
			t = next;
			break;
		}
		t = next;
	}
	*d = at_theta(t, mx, my, td);
	return true;
}

bool camera_kb_project(const struct camera *cam, struct vec3 d, double *px, double *py)
{
	double c, s, theta = polar(d, &c, &s);
	if (!(theta <= cam->theta_max))
		return false;
	double td = camera_kb_theta_d(cam->k, theta);
	*px = cam->cx + cam->fx * td * c;
	*py = cam->cy + cam->fy * td * s;
	return isfinite(*px) && isfinite(*py);
}
