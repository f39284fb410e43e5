/* Commit: pivots applied, world-space geometry, bounding spheres and the
 * BVH built. */
#include <string.h>

#include "accel/bvh.h"
#include "core/error.h"
#include "scene/scene_impl.h"

static struct mesh *mesh_to_world(const struct mesh *m, const struct transform *xf)
{
	struct mesh *w = mesh_create(m->nvert, m->ntri, m->normal != NULL,
				     m->color != NULL, m->uv != NULL,
				     m->tri_material != NULL);
	if (!w)
		return NULL;
	for (size_t i = 0; i < m->nvert; i++) {
		w->pos[i] = transform_point(xf, m->pos[i]);
		if (m->normal)
			w->normal[i] = v3_norm(transform_dir(xf, m->normal[i]));
	}
	if (m->color)
		memcpy(w->color, m->color, m->nvert * sizeof *m->color);
	if (m->uv)
		memcpy(w->uv, m->uv, m->nvert * sizeof *m->uv);
	memcpy(w->tri, m->tri, m->ntri * sizeof *m->tri);
	if (m->tri_material)
		memcpy(w->tri_material, m->tri_material, m->ntri * sizeof *m->tri_material);
	return w;
}

static bool commit_object(struct object *o, struct srt_error *err)
{
	struct transform xf;
	transform_from_pivot(&xf, &o->pivot);
	switch (o->kind) {
	case SHAPE_SPHERE:
		o->w_center = transform_point(&xf, o->local.sphere.center);
		o->w_radius = xf.s * o->local.sphere.radius;
		if (!v3_finite(o->w_center) || !isfinite(o->w_radius * o->w_radius))
			return srt_fail(err, SRT_ERR_INVALID,
					"sphere: centre or radius overflows once placed "
					"(pivot scale %g)", xf.s);
		/* the bound is the sphere itself, widened as bsphere_of_points
		 * does: the two tests round differently */
		o->bound = bsphere_of_points(&o->w_center, 1);
		o->bound.radius += o->w_radius * (1.0 + 1e-12);
		break;
	case SHAPE_BOARD: {
		struct board_geom *b = &o->w_board;
		b->c = xf.t;
		b->u = v3_scale(transform_dir(&xf, v3(1, 0, 0)), xf.s * o->local.board.width / 2);
		b->w = v3_scale(transform_dir(&xf, v3(0, 0, 1)), xf.s * o->local.board.depth / 2);
		b->n = v3_norm(v3_cross(b->w, b->u));
		if (!v3_finite(b->c) || !isfinite(v3_dot(b->u, b->u)) ||
		    !isfinite(v3_dot(b->w, b->w)) || !v3_finite(b->n))
			return srt_fail(err, SRT_ERR_INVALID,
					"board: size overflows once placed (pivot scale %g)",
					xf.s);
		struct vec3 corners[4] = {
			v3_add(v3_add(b->c, b->u), b->w), v3_sub(v3_add(b->c, b->u), b->w),
			v3_add(v3_sub(b->c, b->u), b->w), v3_sub(v3_sub(b->c, b->u), b->w),
		};
		o->bound = bsphere_of_points(corners, 4);
		break;
	}
	case SHAPE_MESH:
		mesh_destroy(o->w_mesh);
		o->w_mesh = mesh_to_world(o->mesh, &xf);
		if (!o->w_mesh)
			return srt_fail(err, SRT_ERR_NOMEM, "out of memory committing a mesh");
		o->bound = bsphere_of_points(o->w_mesh->pos, o->w_mesh->nvert);
		if (!v3_finite(o->bound.center) || !isfinite(o->bound.radius))
			return srt_fail(err, SRT_ERR_INVALID,
					"mesh: vertices overflow once placed (pivot scale %g)",
					xf.s);
		break;
	}
	return true;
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
	for (size_t i = 0; i < s->nobjects; i++) {
		if (!commit_object(&s->objects[i], err)) {
			srt_error_prefix(err, "object %zu: ", i);
			return false;
		}
	}
	/* the old hierarchy goes first: a big scene need not hold two */
	bvh_destroy(s->bvh);
	s->bvh = bvh_build(s, err);
	if (!s->bvh)
		return false;
	s->committed = true;
	return true;
}
