/* The pinhole camera, thesis 4.2.2, eq. 27: the ray from the rectangle
 * point O through the pinhole P_s = P_k + d_s s_k. Pixel (i, j) uses
 * O(-i, -j), so the image arrives upright rather than inverted as on a
 * real camera's sensor. The ray starts at the pinhole: nothing between the
 * rectangle and the pinhole is seen, as in a real camera. */
#include "camera/camera.h"

bool camera_pinhole_ray(const struct camera *cam, double i, double j, struct ray *out)
{
	struct vec3 d = v3_scale(cam->forward, cam->pinhole_distance);
	d = v3_madd(d, cam->right, i * cam->half_width);
	d = v3_madd(d, cam->up, j * cam->half_height);
	out->origin = v3_madd(cam->position, cam->forward, cam->pinhole_distance);
	out->dir = v3_norm(d);
	out->tmin = 0.0;
	out->tmax = INFINITY;
	return true;
}
