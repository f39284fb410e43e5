/* Whitted's recursive tracer (thesis chapter 3, steps 1-6). */
#ifndef SRT_RENDER_TRACER_H
#define SRT_RENDER_TRACER_H

#include <stdint.h>

#include "math/ray.h"
#include "render/cone.h"
#include "render/query.h"
#include "render/shadow_cache.h"
#include "shade/environment.h"

#define TRACER_SHADOW_CACHE SHADOW_CACHE_LIGHTS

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
	/* what rays that leave the scene see (env.tex NULL: the background) */
	struct environment env;
};

void tracer_init(struct tracer *t, const struct srt_scene *s,
		 const struct srt_render_settings *st);

/* Does rendering s need ray cones (render/cone.h)? Only a texture that
 * filters by footprint or an environment does; without, no ray carries
 * one and the camera makes no extra rays. */
bool tracer_needs_cones(const struct srt_scene *s);

/* The colour seen along r (unit direction) at recursion depth depth, for
 * a ray that carries weight of the pixel's colour (1 for primary rays).
 * cone: the ray's cone (per pixel), which the texture and environment
 * look-ups filter by and reflection and refraction carry on; NULL: point
 * look-ups (and none carried on). */
struct rgb trace_ray(struct tracer *t, struct ray *r, const struct ray_cone *cone, int depth,
		     double weight);

/* trace_ray once r's closest hit is known: hit is the hit of
 * scene_intersect (or of scene_intersect_packet, which is the same) with
 * r->tmax shrunk to it, NULL when r missed. */
struct rgb trace_ray_from_hit(struct tracer *t, struct ray *r, const struct hit *hit,
			      const struct ray_cone *cone, int depth, double weight);

#endif
