/* What the shader needs at a hit: point, normals, interpolated vertex
 * attributes (barycentric weights, thesis 3.1) and the material. */
#include "scene/surface.h"

int scene_hit_material(const struct object *o, const struct hit *h)
{
	if (o->kind == SHAPE_MESH && o->w_mesh->tri_material)
		return o->w_mesh->tri_material[h->prim];
	return o->material;
}

void scene_surface(const struct srt_scene *s, const struct ray *r,
		   const struct hit *h, struct surface *out)
{
	const struct object *o = &s->objects[h->object];
	out->point = ray_at(r, h->t);
	out->vcolor = rgb(1, 1, 1);
	out->uv[0] = out->uv[1] = 0.0;
	out->material = scene_hit_material(o, h);
	out->thin = o->kind == SHAPE_BOARD;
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
