/* The tracer's loop over an area light's shadow rays (docs/lights.md). */
#ifndef SRT_RENDER_AREA_LIGHT_H
#define SRT_RENDER_AREA_LIGHT_H

#include <stdint.h>

#include "render/shadow_cache.h"
#include "scene/surface.h"

/* Diffuse and specular from area light k at the surface point sf (n the
 * shading and ng the geometric normal on the viewer's side, v towards the
 * viewer, eps the point's offset): a shadow ray to each of its samples
 * (counted in q->shadow_rays, the cache q->blocker serving them)
 * — shade/light.h places them — each unblocked one a point light of the sample's
 * weight for Phong. Sets k's bit (bit 63 for k >= 63) in lit when a
 * sample got through, and in partial when some did and some did not. */
struct rgb shade_area_light(const struct shadow_query *q, size_t k, const struct surface *sf,
			    const struct srt_material *m, struct rgb surface, struct vec3 n,
			    struct vec3 ng, struct vec3 v, double eps, uint64_t *lit,
			    uint64_t *partial);

#endif
