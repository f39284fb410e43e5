/* The BVH queries: per-ray setup, the choice of kernel set, and the scalar
 * pieces both kernel sets share (generic leaves, the shadow filter). */
#include <float.h>
#include <stddef.h>

#include "accel/bvh_kernels.h"
#include "accel/linear.h"
#include "geometry/board.h"
#include "geometry/sphere.h"
#include "scene/surface.h"

/* False when no primitive can be hit: a non-finite origin or direction, a
 * zero direction, or an empty or NaN range (the linear walk misses these
 * too, primitive by primitive). */
/* The watertight test's shear is set up only when the scene has
 * triangles: its divisions were a tenth of a sphere scene's time. */
static bool ray_setup(const struct bvh *b, const struct ray *r, struct bvh_ray *br)
{
	const double o[3] = {r->origin.x, r->origin.y, r->origin.z};
	const double d[3] = {r->dir.x, r->dir.y, r->dir.z};
	/* x - x is NaN exactly for an infinite or NaN x: one test for all six */
	double finite = (o[0] - o[0]) + (o[1] - o[1]) + (o[2] - o[2]) + (d[0] - d[0]) +
			(d[1] - d[1]) + (d[2] - d[2]);
	if (!(finite == 0.0) || (d[0] == 0.0 && d[1] == 0.0 && d[2] == 0.0) ||
	    !(r->tmin <= r->tmax))
		return false;
	if (b->ntriangles > 0 && !wt_ray_setup(r, &br->wt))
		return false;
	br->ray = r;
	br->tmin = r->tmin;
	for (int a = 0; a < 3; a++) {
		double inv = 1.0 / d[a];
		if (!(fabs(inv) <= DBL_MAX)) /* a zero or subnormal component */
			inv = copysign(DBL_MAX, d[a]);
		br->org[a] = o[a];
		br->inv[a] = inv;
		size_t lo = offsetof(struct bvh_node, lo) + (size_t)a * sizeof(float[BVH_WIDTH]);
		size_t hi = offsetof(struct bvh_node, hi) + (size_t)a * sizeof(float[BVH_WIDTH]);
		bool neg = signbit(inv);
		br->near_off[a] = neg ? hi : lo;
		br->far_off[a] = neg ? lo : hi;
	}
	return true;
}

bool bvh_intersect(const struct bvh *b, const struct srt_scene *s, struct ray *r,
		   struct hit *h)
{
	struct bvh_ray br;
	if (b->nnodes == 0 || !ray_setup(b, r, &br))
		return false;
#ifdef BVH_HAVE_AVX2
	if (b->simd)
		return bvh_closest_avx2(b, s, &br, r, h);
#endif
	return bvh_closest_scalar(b, s, &br, r, h);
}

struct rgb bvh_transmittance(const struct bvh *b, const struct srt_scene *s,
			     const struct ray *r, int *blocker)
{
	uint32_t who = UINT32_MAX;
	struct bvh_ray br;
	if (b->nnodes == 0 || !ray_setup(b, r, &br))
		return rgb(1, 1, 1);
	bool overflow = false;
	struct rgb through;
#ifdef BVH_HAVE_AVX2
	if (b->simd)
		through = bvh_transmit_avx2(b, s, &br, &overflow, &who);
	else
#endif
		through = bvh_transmit_scalar(b, s, &br, &overflow, &who);
	/* a segment through more transparent objects than the set holds:
	 * the linear walk has no such limit */
	if (overflow)
		return linear_transmittance(s, r, true);
	if (blocker)
		*blocker = who == UINT32_MAX ? -1 : (int)who;
	return through;
}

bool bvh_prim_intersect(const struct srt_scene *s, const struct bvh_prim *p,
			const struct bvh_ray *br, double tmax, struct tri_hit *out)
{
	const struct object *o = &s->objects[p->object];
	struct ray r = *br->ray;
	r.tmax = tmax;
	out->alpha = out->beta = 0.0;
	switch (o->kind) {
	case SHAPE_SPHERE:
		return sphere_intersect(o->w_center, o->w_radius, &r, &out->t);
	case SHAPE_BOARD:
		return board_intersect(&o->w_board, &r, &out->t, NULL, NULL);
	case SHAPE_MESH: {
		const struct mesh *m = o->w_mesh;
		const uint32_t *v = m->tri[p->prim];
		double a[3] = {m->pos[v[0]].x, m->pos[v[0]].y, m->pos[v[0]].z};
		double b[3] = {m->pos[v[1]].x, m->pos[v[1]].y, m->pos[v[1]].z};
		double c[3] = {m->pos[v[2]].x, m->pos[v[2]].y, m->pos[v[2]].z};
		return wt_intersect3(&br->wt, a, b, c, r.tmin, tmax, out);
	}
	}
	return false;
}

bool shadow_add(struct shadow_set *set, const struct srt_scene *s, uint32_t object,
		uint32_t prim, double t)
{
	const struct object *o = &s->objects[object];
	struct hit h = {.t = t, .object = (int)object, .prim = prim};
	int mat = scene_hit_material(o, &h);
	if (s->materials[mat].transparency <= 0.0)
		return false;
	for (int i = 0; i < set->n; i++) {
		if (set->e[i].object != object)
			continue;
		if (t < set->e[i].t) {
			set->e[i].t = t;
			set->e[i].material = mat;
		}
		return true;
	}
	if (set->n == SHADOW_SET_MAX) {
		set->overflow = true;
		return true;
	}
	set->e[set->n].object = object;
	set->e[set->n].material = mat;
	set->e[set->n].t = t;
	set->n++;
	return true;
}

struct rgb shadow_product(const struct shadow_set *set, const struct srt_scene *s)
{
	struct rgb through = rgb(1, 1, 1);
	for (int i = 0; i < set->n; i++) {
		const struct srt_material *m = &s->materials[set->e[i].material];
		through = rgb_mul(through, rgb_scale(rgb(m->color.r, m->color.g, m->color.b),
						     m->transparency));
	}
	return through;
}
