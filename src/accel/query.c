/* The scene queries by mode: the BVH built by commit, or the linear walk
 * (also when a scene has no BVH). */
#include "accel/bvh.h"
#include "accel/linear.h"

bool scene_intersect(const struct srt_scene *s, struct ray *r, struct hit *h,
		     enum query_mode mode)
{
	if (mode == QUERY_BVH && s->bvh)
		return bvh_intersect(s->bvh, s, r, h);
	return linear_intersect(s, r, h, mode != QUERY_LINEAR);
}

struct rgb scene_shadow(const struct srt_scene *s, const struct ray *r,
			enum query_mode mode, int *blocker)
{
	if (blocker)
		*blocker = -1;
	if (mode == QUERY_BVH && s->bvh)
		return bvh_transmittance(s->bvh, s, r, blocker);
	return linear_transmittance(s, r, mode != QUERY_LINEAR);
}

struct rgb scene_transmittance(const struct srt_scene *s, const struct ray *r,
			       enum query_mode mode)
{
	return scene_shadow(s, r, mode, NULL);
}
