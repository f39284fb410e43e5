/* Scene queries by a linear walk over the objects, each guarded by its
 * bounding sphere (thesis 3.4.2). Meshes test every triangle. */
#include "accel/linear.h"
#include "scene/surface.h"
#include "geometry/sphere.h"
#include "geometry/triangle.h"

static bool object_intersect(const struct object *o, struct ray *r, struct hit *h)
{
	double t;
	switch (o->kind) {
	case SHAPE_SPHERE:
		if (!sphere_intersect(o->w_center, o->w_radius, r, &t))
			return false;
		r->tmax = t;
		h->t = t;
		h->prim = 0;
		return true;
	case SHAPE_BOARD:
		if (!board_intersect(&o->w_board, r, &t, NULL, NULL))
			return false;
		r->tmax = t;
		h->t = t;
		h->prim = 0;
		return true;
	case SHAPE_MESH: {
		const struct mesh *m = o->w_mesh;
		bool any = false;
		for (size_t i = 0; i < m->ntri; i++) {
			const uint32_t *v = m->tri[i];
			struct tri_hit th;
			if (triangle_intersect(m->pos[v[0]], m->pos[v[1]], m->pos[v[2]], r, &th)) {
				r->tmax = th.t;
				h->t = th.t;
				h->prim = (uint32_t)i;
				h->alpha = th.alpha;
				h->beta = th.beta;
				any = true;
			}
		}
		return any;
	}
	}
	return false;
}

bool linear_intersect(const struct srt_scene *s, struct ray *r, struct hit *h,
		      bool use_bounds)
{
	bool any = false;
	for (size_t i = 0; i < s->nobjects; i++) {
		const struct object *o = &s->objects[i];
		if (use_bounds && !bsphere_hit(&o->bound, r))
			continue;
		if (object_intersect(o, r, h)) {
			h->object = (int)i;
			any = true;
		}
	}
	return any;
}

struct rgb linear_transmittance(const struct srt_scene *s, const struct ray *r,
				bool use_bounds)
{
	struct rgb through = rgb(1, 1, 1);
	for (size_t i = 0; i < s->nobjects; i++) {
		const struct object *o = &s->objects[i];
		if (use_bounds && !bsphere_hit(&o->bound, r))
			continue;
		struct ray probe = *r;
		struct hit h;
		if (!object_intersect(o, &probe, &h))
			continue;
		/* Each transparent object filters once, however many of its
		 * surfaces the segment crosses. */
		const struct srt_material *m = &s->materials[scene_hit_material(o, &h)];
		if (m->transparency <= 0.0)
			return rgb(0, 0, 0);
		through = rgb_mul(through, rgb_scale(rgb(m->color.r, m->color.g, m->color.b),
						     m->transparency));
		if (o->kind == SHAPE_MESH && o->w_mesh->tri_material) {
			/* another triangle of this mesh may be opaque */
			const struct mesh *ms = o->w_mesh;
			for (size_t k = 0; k < ms->ntri; k++) {
				const uint32_t *v = ms->tri[k];
				struct tri_hit th;
				if (s->materials[ms->tri_material[k]].transparency <= 0.0 &&
				    triangle_intersect(ms->pos[v[0]], ms->pos[v[1]],
						       ms->pos[v[2]], r, &th))
					return rgb(0, 0, 0);
			}
		}
	}
	return through;
}
