/* The plain (parallel) camera, thesis 4.2.1, eq. 26: every ray starts on
 * the projection rectangle at O(i, j) and runs along the view direction. */
#include "camera/camera.h"

bool camera_plain_ray(const struct camera *cam, double i, double j, struct ray *out)
{
	struct vec3 o = v3_madd(cam->position, cam->right, i * cam->half_width);
	out->origin = v3_madd(o, cam->up, j * cam->half_height);
	out->dir = cam->forward;
	out->tmin = 0.0;
	out->tmax = INFINITY;
	return true;
}
