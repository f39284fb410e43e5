/* The scene queries of the renderer (render/query.h). A shadow ray asks
 * the any-hit query with a filter of ours: an opaque crossing stops it;
 * each transparent object it crosses filters once, by the material at its
 * nearest crossing. */
#include "render/query.h"

#include "accel/light_buffer.h"
#include "scene/surface.h"

bool scene_intersect(const struct srt_scene *s, struct ray *r, struct hit *h,
		     enum query_mode mode)
{
	struct accel_view v = scene_view(s);
	return accel_intersect(&v, r, h, mode);
}

unsigned scene_intersect_packet(const struct srt_scene *s, struct ray *r, struct hit *h,
				int n, enum query_mode mode)
{
	struct accel_view v = scene_view(s);
	return accel_intersect_packet(&v, r, h, n, mode);
}

static struct rgb filter_of(const struct srt_material *m)
{
	return rgb_scale(rgb(m->color.r, m->color.g, m->color.b), m->transparency);
}

/* The BVH's crossings come in any order: the transparent objects met so
 * far, each with the material at its nearest crossing. */
#define SHADOW_SET_MAX 32
struct shadow_set {
	const struct srt_scene *s;
	int n;
	bool overflow; /* more objects than fit: walk linearly instead */
	struct shadow_entry {
		int object;
		int material;
		double t;
	} e[SHADOW_SET_MAX];
};

static bool shadow_set_filter(void *ctx, const struct hit *h)
{
	struct shadow_set *set = ctx;
	int mat = scene_hit_material(set->s, h);
	if (set->s->materials[mat].transparency <= 0.0)
		return true;
	for (int i = 0; i < set->n; i++) {
		if (set->e[i].object != h->object)
			continue;
		if (h->t < set->e[i].t) {
			set->e[i].t = h->t;
			set->e[i].material = mat;
		}
		return false;
	}
	if (set->n == SHADOW_SET_MAX) {
		set->overflow = true;
		return false;
	}
	set->e[set->n].object = h->object;
	set->e[set->n].material = mat;
	set->e[set->n].t = h->t;
	set->n++;
	return false;
}

/* The linear walk's crossings come object by object: one object open at a
 * time, folded into the product when the next begins, so any number of
 * objects filter in the walk's order. */
struct shadow_fold {
	const struct srt_scene *s;
	struct rgb through;
	int object; /* the open one, -1: none */
	int material;
	double t;
};

static void fold_close(struct shadow_fold *f)
{
	if (f->object >= 0)
		f->through = rgb_mul(f->through, filter_of(&f->s->materials[f->material]));
	f->object = -1;
}

static bool shadow_fold_filter(void *ctx, const struct hit *h)
{
	struct shadow_fold *f = ctx;
	int mat = scene_hit_material(f->s, h);
	if (f->s->materials[mat].transparency <= 0.0)
		return true;
	if (h->object != f->object) {
		fold_close(f);
		f->object = h->object;
		f->material = mat;
		f->t = h->t;
	} else if (h->t < f->t) {
		f->material = mat;
		f->t = h->t;
	}
	return false;
}

static struct rgb linear_shadow(const struct accel_view *v, const struct srt_scene *s,
				const struct ray *r, enum query_mode mode)
{
	struct shadow_fold f = {.s = s, .through = rgb(1, 1, 1), .object = -1};
	if (accel_occluded(v, r, mode, shadow_fold_filter, &f, NULL))
		return rgb(0, 0, 0);
	fold_close(&f);
	return f.through;
}

/* The product of the set's filters, in the order of the objects' indices
 * (the linear walk's): the same bits whatever order the crossings were
 * found in, by the hierarchy or by a light buffer. */
static struct rgb shadow_set_through(struct shadow_set *set)
{
	for (int i = 1; i < set->n; i++)
		for (int j = i; j > 0 && set->e[j].object < set->e[j - 1].object; j--) {
			struct shadow_entry tmp = set->e[j];
			set->e[j] = set->e[j - 1];
			set->e[j - 1] = tmp;
		}
	struct rgb through = rgb(1, 1, 1);
	for (int i = 0; i < set->n; i++)
		through = rgb_mul(through, filter_of(&set->s->materials[set->e[i].material]));
	return through;
}

struct rgb scene_shadow(const struct srt_scene *s, const struct ray *r,
			enum query_mode mode, int *blocker)
{
	if (blocker)
		*blocker = -1;
	struct accel_view v = scene_view(s);
	if (mode != QUERY_BVH || !v.bvh)
		return linear_shadow(&v, s, r, mode);
	struct shadow_set set;
	set.s = s;
	set.n = 0;
	set.overflow = false;
	if (accel_occluded(&v, r, mode, shadow_set_filter, &set, blocker))
		return rgb(0, 0, 0);
	/* a segment through more transparent objects than the set holds:
	 * the linear walk has no such limit */
	if (set.overflow)
		return linear_shadow(&v, s, r, QUERY_LINEAR_BOUNDS);
	return shadow_set_through(&set);
}

struct rgb scene_shadow_light(const struct srt_scene *s, size_t light, const struct ray *r,
			      enum query_mode mode, int *blocker)
{
	uint32_t n;
	const struct light_buffer_entry *list =
		mode == QUERY_BVH ? light_buffer_cell(s->light_buffer, light, r, &n) : NULL;
	if (!list)
		return scene_shadow(s, r, mode, blocker);
	if (blocker)
		*blocker = -1;
	/* the cell's shapes, each by the test the hierarchy's leaves give it
	 * (bvh_prim_intersect), through the same filter; a list holds at
	 * most LIGHT_BUFFER_MAX_LIST < SHADOW_SET_MAX shapes */
	struct shadow_set set;
	set.s = s;
	set.n = 0;
	set.overflow = false;
	/* How far from the light the segment reaches (light_buffer_entry's
	 * near): at most its length t |d|, which is at most t max(1, |d|^2)
	 * for a direction of any length (no square root), widened for the
	 * rounding of both. Only a shape beyond t (1 + 2^-40), the unit
	 * direction's reach, asks for the length. */
	double reach = r->tmax * (1.0 + 0x1p-40);
	for (uint32_t i = 0; i < n; i++) {
		struct tri_hit th;
		if (list[i].near > reach) {
			double len2 = v3_dot(r->dir, r->dir);
			if (list[i].near > reach * (len2 > 1.0 ? len2 : 1.0))
				continue;
		}
		if (!shape_prim_intersect(&s->shapes[list[i].shape], 0, r, NULL, &th))
			continue;
		struct hit h = {.t = th.t, .object = (int)list[i].shape, .prim = 0,
				.alpha = th.alpha, .beta = th.beta};
		if (shadow_set_filter(&set, &h)) {
			if (blocker)
				*blocker = (int)list[i].shape;
			return rgb(0, 0, 0);
		}
	}
	return shadow_set_through(&set);
}

struct rgb scene_transmittance(const struct srt_scene *s, const struct ray *r,
			       enum query_mode mode)
{
	return scene_shadow(s, r, mode, NULL);
}
