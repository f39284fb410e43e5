/* Whitted's recursive tracer (thesis chapter 3, steps 1-6). */
#ifndef SRT_RENDER_TRACER_H
#define SRT_RENDER_TRACER_H

#include <stdint.h>

#include "math/ray.h"
#include "render/query.h"

#define TRACER_SHADOW_CACHE 16 /* lights with a remembered blocker */

struct tracer {
	const struct srt_scene *scene;
	const struct srt_render_settings *settings;
	enum query_mode mode;
	/* counters of this tracer (one per thread) */
	uint64_t secondary_rays, shadow_rays;
	/* What the last primary ray (depth 0) met, for adaptive subsampling's
	 * "same object, same lights" test: the object id (-1: none) and a
	 * bit per light that lit the hit (lights past 64 share bit 63), and
	 * a bit per area light that lit it in part (some shadow rays
	 * blocked, some not: the hit is in its penumbra). */
	int first_object;
	uint64_t first_lights, first_partial;
	/* per light, the opaque sphere or board that last stopped a shadow
	 * ray to it (-1: none); starts all -1 (tracer_init) */
	int blocker[TRACER_SHADOW_CACHE];
};

void tracer_init(struct tracer *t, const struct srt_scene *s,
		 const struct srt_render_settings *st);

/* The colour seen along r (unit direction) at recursion depth depth, for
 * a ray that carries weight of the pixel's colour (1 for primary rays). */
struct rgb trace_ray(struct tracer *t, struct ray *r, int depth, double weight);

#endif
