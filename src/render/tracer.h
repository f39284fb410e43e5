/* Whitted's recursive tracer (thesis chapter 3, steps 1-6). */
#ifndef SRT_RENDER_TRACER_H
#define SRT_RENDER_TRACER_H

#include <stdint.h>

#include "accel/query.h"
#include "math/ray.h"
#include "scene/scene_impl.h"

struct tracer {
	const struct srt_scene *scene;
	const struct srt_render_settings *settings;
	enum query_mode mode;
	/* counters of this tracer (one per thread) */
	uint64_t secondary_rays, shadow_rays;
};

/* The colour seen along r (unit direction) at recursion depth depth, for
 * a ray that carries weight of the pixel's colour (1 for primary rays). */
struct rgb trace_ray(struct tracer *t, struct ray *r, int depth, double weight);

#endif
