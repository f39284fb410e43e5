/* Scene queries used by the tracer: the closest hit, and the shadow
 * (any-hit) query that may stop at the first opaque occluder. */
#ifndef SRT_ACCEL_QUERY_H
#define SRT_ACCEL_QUERY_H

#include "scene/scene_impl.h"

/* How a query walks the scene: the thesis's linear walk over the objects
 * (with or without their bounding spheres), or the BVH built by commit. */
enum query_mode { QUERY_LINEAR = 0, QUERY_LINEAR_BOUNDS = 1, QUERY_BVH = 2 };

static inline enum query_mode query_mode_of(const struct srt_render_settings *st)
{
	if (st->accel == SRT_ACCEL_BVH)
		return QUERY_BVH;
	return st->bounding_spheres ? QUERY_LINEAR_BOUNDS : QUERY_LINEAR;
}

struct hit {
	double t;
	int object;
	uint32_t prim;       /* triangle index for meshes */
	double alpha, beta;  /* barycentrics of V2, V3 (meshes) */
};

/* Closest hit in [r->tmin, r->tmax]; on a hit r->tmax shrinks to its t. */
bool scene_intersect(const struct srt_scene *s, struct ray *r, struct hit *h,
		     enum query_mode mode);

/* What a shadow ray from its origin over [tmin, tmax] lets through:
 * 0 behind an opaque object; a transparent object filters by its
 * transparency times its colour (no refraction of the shadow ray). */
struct rgb scene_transmittance(const struct srt_scene *s, const struct ray *r,
			       enum query_mode mode);

/* scene_transmittance that also names, in *blocker, an opaque object that
 * stopped the ray (-1: none named; the linear walk names none). */
struct rgb scene_shadow(const struct srt_scene *s, const struct ray *r,
			enum query_mode mode, int *blocker);

#endif
