/* Shadow rays and the shadow cache: per light, the opaque sphere or board
 * that last stopped a shadow ray to it, shared by the point lights' loop
 * (render/tracer.c) and the area lights' (render/area_light.c). */
#ifndef SRT_RENDER_SHADOW_CACHE_H
#define SRT_RENDER_SHADOW_CACHE_H

#include <stdint.h>

#include "render/query.h"
#include "scene/scene_impl.h"

#define SHADOW_CACHE_LIGHTS 16 /* lights with a remembered blocker */

/* What a loop over shadow rays needs of its tracer. */
struct shadow_query {
	const struct srt_scene *scene;
	enum query_mode mode;
	int *blocker;          /* SHADOW_CACHE_LIGHTS of them, -1: none */
	uint64_t *shadow_rays; /* the tracer's count */
};

/* Does the opaque sphere or board that last stopped a shadow ray to this
 * light stop this one too? Neighbouring points are mostly shadowed by the
 * same object, and one exact test then replaces a walk of the hierarchy.
 * The answer is the hierarchy's own (any opaque crossing gives 0), so the
 * image does not depend on what the cache held. */
static inline bool shadow_cache_stops(const struct srt_scene *s, const int *blocker,
				      size_t light, const struct ray *sr)
{
	if (light >= SHADOW_CACHE_LIGHTS || blocker[light] < 0)
		return false;
	struct tri_hit th;
	return shape_prim_intersect(&s->shapes[blocker[light]], 0, sr, NULL, &th);
}

/* Remembers an opaque sphere or board that stopped a shadow ray. */
static inline void shadow_cache_keep(const struct srt_scene *s, int *blocker, size_t light,
				     int object)
{
	if (light >= SHADOW_CACHE_LIGHTS)
		return;
	/* a single primitive: the cache tests it alone (primitive 0) */
	blocker[light] = object >= 0 && !shape_has_triangles(&s->shapes[object]) &&
			 s->materials[s->objects[object].material].transparency <= 0.0
			 ? object : -1;
}

#endif
