/* The renderer's scene queries: the closest hit, and the shadow query,
 * whose transparent-shadow filtering is the renderer's filter given to
 * the any-hit query of accel/query.h. */
#ifndef SRT_RENDER_QUERY_H
#define SRT_RENDER_QUERY_H

#include "accel/query.h"
#include "scene/scene_impl.h"

/* Closest hit in [r->tmin, r->tmax]; on a hit r->tmax shrinks to its t. */
bool scene_intersect(const struct srt_scene *s, struct ray *r, struct hit *h,
		     enum query_mode mode);

/* The closest hits of n <= ACCEL_PACKET_MAX rays (a block of primary
 * rays), each as scene_intersect gives it; the bit mask of those hit. */
unsigned scene_intersect_packet(const struct srt_scene *s, struct ray *r, struct hit *h,
				int n, enum query_mode mode);

/* What a shadow ray from its origin over [tmin, tmax] lets through:
 * 0 behind an opaque object; a transparent object filters by its
 * transparency times its colour (no refraction of the shadow ray). */
struct rgb scene_transmittance(const struct srt_scene *s, const struct ray *r,
			       enum query_mode mode);

/* scene_shadow for a shadow ray r to the scene's light light (r->tmax its
 * distance to the light, or to the point of an area light sampled): the
 * same answer, from the light's light buffer when it has one that vouches
 * for r (accel/light_buffer.h). */
struct rgb scene_shadow_light(const struct srt_scene *s, size_t light, const struct ray *r,
			      enum query_mode mode, int *blocker);

/* scene_transmittance that also names, in *blocker, an opaque object that
 * stopped the ray (-1: none named; the linear walk names none). */
struct rgb scene_shadow(const struct srt_scene *s, const struct ray *r,
			enum query_mode mode, int *blocker);

#endif
