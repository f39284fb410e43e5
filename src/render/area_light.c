#include "render/area_light.h"

#include "shade/light.h"
#include "shade/phong.h"

/* Does the segment sr reach light k? The shadow cache first, then the
 * light's light buffer or the hierarchy; pass is what comes through
 * (coloured glass filters it). */
static bool shadow_passes(const struct shadow_query *q, size_t k, const struct ray *sr,
			  struct rgb *pass)
{
	(*q->shadow_rays)++;
	if (shadow_cache_stops(q->scene, q->blocker, k, sr))
		return false;
	int blocker;
	*pass = scene_shadow_light(q->scene, k, sr, q->mode, &blocker);
	if (pass->r <= 0.0 && pass->g <= 0.0 && pass->b <= 0.0) {
		shadow_cache_keep(q->scene, q->blocker, k, blocker);
		return false;
	}
	return true;
}

/* Each sample's segment stops just short of the light's surface, so that
 * a surface the light lies on (a panel on a ceiling) does not shadow it.
 * A light some of whose samples were blocked and some not is marked
 * partial: adaptive subsampling must not take a penumbra's corner for a
 * lit or an unlit one. */
struct rgb shade_area_light(const struct shadow_query *q, size_t k, const struct surface *sf,
			    const struct srt_material *m, struct rgb surface, struct vec3 n,
			    struct vec3 ng, struct vec3 v, double eps, uint64_t *lit,
			    uint64_t *partial)
{
	const struct srt_light *L = &q->scene->lights[k];
	struct rgb sum = rgb(0, 0, 0);
	struct light_sampler ls;
	if (!light_sampler_init(&ls, L, k, sf->point))
		return sum;
	struct rgb color = rgb(L->color.r, L->color.g, L->color.b);
	int passed = 0, blocked = 0;
	for (int i = 0; i < ls.n; i++) {
		struct light_sample smp;
		if (!light_sample(&ls, i, &smp) || !(smp.dist > eps))
			continue;
		struct vec3 l = smp.dir;
		if (v3_dot(l, n) <= 0.0 || v3_dot(l, ng) <= 0.0)
			continue; /* this part of the light is below the horizon */
		struct vec3 origin = ray_offset_origin(sf->point, ng, l, eps);
		struct vec3 end = v3_madd(sf->point, l, smp.dist);
		double tmax = smp.dist - ray_offset_eps(end, origin);
		struct ray sr = {origin, l, 0.0, tmax};
		struct rgb pass;
		if (!shadow_passes(q, k, &sr, &pass)) {
			blocked++;
			continue;
		}
		passed++;
		struct rgb light = rgb_mul(rgb_scale(color, smp.weight), pass);
		sum = rgb_add(sum, phong_light(m, surface, n, l, v, light));
	}
	uint64_t bit = (uint64_t)1 << (k < 63 ? k : 63);
	if (passed)
		*lit |= bit;
	if (passed && blocked)
		*partial |= bit;
	return sum;
}
