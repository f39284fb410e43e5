/* Scene queries by a linear walk over the objects, each guarded by its
 * bounding sphere (thesis 3.4.2). Meshes test every triangle. */
#include "accel/query.h"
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

bool scene_intersect(const struct srt_scene *s, struct ray *r, struct hit *h,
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

static int hit_material(const struct object *o, const struct hit *h)
{
	if (o->kind == SHAPE_MESH && o->w_mesh->tri_material)
		return o->w_mesh->tri_material[h->prim];
	return o->material;
}

struct rgb scene_transmittance(const struct srt_scene *s, const struct ray *r,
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
		const struct srt_material *m = &s->materials[hit_material(o, &h)];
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

void scene_surface(const struct srt_scene *s, const struct ray *r,
		   const struct hit *h, struct surface *out)
{
	const struct object *o = &s->objects[h->object];
	out->point = ray_at(r, h->t);
	out->vcolor = rgb(1, 1, 1);
	out->uv[0] = out->uv[1] = 0.0;
	out->material = hit_material(o, h);
	switch (o->kind) {
	case SHAPE_SPHERE:
		out->ng = v3_scale(v3_sub(out->point, o->w_center), 1.0 / o->w_radius);
		out->ng = v3_norm(out->ng);
		out->ns = out->ng;
		break;
	case SHAPE_BOARD:
		out->ng = out->ns = o->w_board.n;
		break;
	case SHAPE_MESH: {
		const struct mesh *m = o->w_mesh;
		const uint32_t *v = m->tri[h->prim];
		double a = h->alpha, b = h->beta, w0 = 1.0 - a - b;
		out->ng = v3_norm(v3_cross(v3_sub(m->pos[v[1]], m->pos[v[0]]),
					   v3_sub(m->pos[v[2]], m->pos[v[0]])));
		out->ns = out->ng;
		if (m->normal) {
			struct vec3 n = v3_add(v3_add(v3_scale(m->normal[v[0]], w0),
						      v3_scale(m->normal[v[1]], a)),
					       v3_scale(m->normal[v[2]], b));
			if (v3_dot(n, n) > 0.0)
				out->ns = v3_norm(n);
		}
		if (m->color)
			out->vcolor = rgb_add(rgb_add(rgb_scale(m->color[v[0]], w0),
						      rgb_scale(m->color[v[1]], a)),
					      rgb_scale(m->color[v[2]], b));
		if (m->uv) {
			out->uv[0] = w0 * m->uv[v[0]][0] + a * m->uv[v[1]][0] + b * m->uv[v[2]][0];
			out->uv[1] = w0 * m->uv[v[0]][1] + a * m->uv[v[1]][1] + b * m->uv[v[2]][1];
		}
		break;
	}
	}
}
