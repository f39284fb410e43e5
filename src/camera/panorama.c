/* The panoramas, camera frame x right, y down, z forward; longitude
 * lambda = atan2(x, z) (0 straight ahead, +-pi straight behind), so every
 * direction around the camera has one.
 *
 * Equirectangular (plate carree): latitude phi = atan2(-y, |(x, z)|),
 *     px = cx + lambda W / hfov,  py = cy - phi H / vfov.
 * Cylindrical (a pinhole bent round the vertical axis): height on the
 * cylinder h = -y / |(x, z)| = tan(phi),
 *     px = cx + lambda W / hfov,  py = cy - f_v h,
 * f_v = W / hfov (square pixels) unless vfov gives (H/2) = f_v tan(vfov/2). */
#include "camera/camera.h"

bool camera_equirect_unproject(const struct camera *cam, double px, double py,
			       struct vec3 *d)
{
	double lon = (px - cam->cx) / cam->fx, lat = (cam->cy - py) / cam->fy;
	if (!(fabs(lon) <= cam->hfov / 2) || !(fabs(lat) <= cam->vfov / 2))
		return false;
	*d = v3(cos(lat) * sin(lon), -sin(lat), cos(lat) * cos(lon));
	return true;
}

bool camera_equirect_project(const struct camera *cam, struct vec3 d, double *px,
			     double *py)
{
	double lon = atan2(d.x, d.z), lat = atan2(-d.y, hypot(d.x, d.z));
	if (!(fabs(lon) <= cam->hfov / 2) || !(fabs(lat) <= cam->vfov / 2))
		return false;
	*px = cam->cx + cam->fx * lon;
	*py = cam->cy - cam->fy * lat;
	return true;
}

bool camera_cylindrical_unproject(const struct camera *cam, double px, double py,
				  struct vec3 *d)
{
	double lon = (px - cam->cx) / cam->fx, h = (cam->cy - py) / cam->f_vertical;
	if (!(fabs(lon) <= cam->hfov / 2) || !isfinite(h))
		return false;
	*d = v3(sin(lon), -h, cos(lon));
	return true;
}

bool camera_cylindrical_project(const struct camera *cam, struct vec3 d, double *px,
				double *py)
{
	double rho = hypot(d.x, d.z), lon = atan2(d.x, d.z);
	if (!(rho > 0) || !(fabs(lon) <= cam->hfov / 2))
		return false; /* straight up or down has no height on the cylinder */
	*px = cam->cx + cam->fx * lon;
	*py = cam->cy + cam->f_vertical * d.y / rho;
	return isfinite(*py);
}
