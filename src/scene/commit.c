/* Commit: pivots applied (each object's shape placed, geometry/shape.c)
 * and the BVH built over the placed shapes. */
#include <stdlib.h>

#include "accel/bvh.h"
#include "accel/light_buffer.h"
#include "core/error.h"
#include "scene/scene_impl.h"
#include "shade/light.h"

/* Frees the placed shapes and the hierarchy of an earlier commit. */
static void uncommit(struct srt_scene *s)
{
	bvh_destroy(s->bvh);
	s->bvh = NULL;
	light_buffer_destroy(s->light_buffer);
	s->light_buffer = NULL;
	for (size_t i = 0; i < s->nshapes; i++)
		shape_release(&s->shapes[i]);
	free(s->shapes);
	s->shapes = NULL;
	s->nshapes = 0;
	s->committed = false;
}

bool srt_scene_commit(struct srt_scene *s, struct srt_error *err)
{
	/* Objects without a material get the default one, appended once. */
	int fallback = -1;
	for (size_t i = 0; i < s->nobjects; i++) {
		if (s->objects[i].material >= 0)
			continue;
		if (fallback < 0) {
			struct srt_material def = srt_material_default();
			fallback = srt_scene_add_material(s, &def, err);
			if (fallback < 0)
				return false;
		}
		s->objects[i].material = fallback;
	}
	/* the old shapes and hierarchy go first: a big scene need not hold two */
	uncommit(s);
	s->shapes = calloc(s->nobjects ? s->nobjects : 1, sizeof *s->shapes);
	if (!s->shapes)
		return error_fail(err, SRT_ERR_NOMEM, "out of memory committing the scene");
	for (size_t i = 0; i < s->nobjects; i++) {
		const struct object *o = &s->objects[i];
		s->nshapes = i + 1; /* released by the next commit or destroy */
		if (!shape_place(&o->shape, &o->pivot, &s->shapes[i], err)) {
			error_prefix(err, "object %zu: ", i);
			return false;
		}
	}
	s->bvh = bvh_build(s->shapes, s->nshapes, err);
	if (!s->bvh)
		return false;
	/* every light's centre, and how far from it its samples may lie */
	size_t nl = s->nlights ? s->nlights : 1;
	struct vec3 *pos = malloc(nl * sizeof *pos);
	double *reach = malloc(nl * sizeof *reach);
	if (!pos || !reach) {
		free(pos);
		free(reach);
		return error_fail(err, SRT_ERR_NOMEM, "out of memory committing the scene");
	}
	for (size_t k = 0; k < s->nlights; k++) {
		const struct srt_light *L = &s->lights[k];
		pos[k] = v3(L->position.x, L->position.y, L->position.z);
		reach[k] = light_reach(L);
	}
	bool ok = light_buffer_build(s->shapes, s->nshapes, pos, reach, s->nlights,
				     &s->light_buffer, err);
	free(pos);
	free(reach);
	if (!ok)
		return false;
	s->committed = true;
	return true;
}
