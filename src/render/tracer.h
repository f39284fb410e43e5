/* Whitted's recursive tracer (thesis chapter 3, steps 1-6). */
#ifndef SRT_RENDER_TRACER_H
#define SRT_RENDER_TRACER_H

#include <stdint.h>

#include "math/ray.h"
#include "scene/scene_impl.h"

/* A secondary ray whose weight in the pixel (the product of the
 * reflection and transparency weights above it) falls below this is not
 * traced: with colours nominally in 0..1 it cannot move an 8-bit output
 * by half a level. Without it a surface that both reflects and refracts
 * doubles the rays at every level up to the depth limit. */
#define SRT_MIN_RAY_WEIGHT (1.0 / 512.0)

struct tracer {
	const struct srt_scene *scene;
	const struct srt_render_settings *settings;
	/* counters of this tracer (one per thread) */
	uint64_t secondary_rays, shadow_rays;
};

/* The colour seen along r (unit direction) at recursion depth depth, for
 * a ray that carries weight of the pixel's colour (1 for primary rays). */
struct rgb trace_ray(struct tracer *t, struct ray *r, int depth, double weight);

#endif
