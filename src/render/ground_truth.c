#include "render/ground_truth.h"

#include "image/image_impl.h"
#include "scene/surface.h"

void ground_truth_pixel(const struct srt_scene *s, const struct camera *cam,
			enum query_mode mode, struct srt_image *img, int x, int y)
{
	size_t k = (size_t)y * img->width + x;
	struct ray r;
	if (!camera_generate(cam, x + 0.5, y + 0.5, 0.5, 0.5, &r))
		return; /* no ray: the buffers keep NaN and id -1 */
	struct hit h;
	double dist = INFINITY, depth = INFINITY;
	struct vec3 p = v3(INFINITY, INFINITY, INFINITY), n = v3(0, 0, 0);
	int id = -1;
	if (scene_intersect(s, &r, &h, mode)) {
		struct surface sf;
		scene_surface(s, &r, &h, &sf);
		dist = h.t; /* dir is of unit length */
		p = v3_madd(r.origin, r.dir, h.t);
		depth = camera_z_depth(cam, p);
		n = v3_dot(r.dir, sf.ns) < 0.0 ? sf.ns : v3_neg(sf.ns);
		id = h.object;
	}
	if (img->distance)
		img->distance[k] = dist;
	if (img->depth)
		img->depth[k] = depth;
	if (img->object_id)
		img->object_id[k] = id;
	if (img->normal) {
		img->normal[3 * k] = (float)n.x;
		img->normal[3 * k + 1] = (float)n.y;
		img->normal[3 * k + 2] = (float)n.z;
	}
	if (img->position) {
		img->position[3 * k] = p.x;
		img->position[3 * k + 1] = p.y;
		img->position[3 * k + 2] = p.z;
	}
}
