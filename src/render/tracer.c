#include "render/tracer.h"

#include <float.h>

#include "render/area_light.h"
#include "render/query.h"
#include "render/shadow_cache.h"
#include "scene/surface.h"
#include "shade/optics.h"
#include "shade/phong.h"
#include "shade/texture.h"

static struct rgb to_rgb(struct srt_color c)
{
	return rgb(c.r, c.g, c.b);
}

/* Steps 3-4: one shadow ray per point light, Phong from the unoccluded
 * ones; area lights through shade_area_light (render/area_light.c: its
 * own unit, so that its loop does not change how this one inlines). */
static struct rgb shade_lights(struct tracer *t, const struct surface *sf,
			       const struct srt_material *m, struct rgb surface,
			       struct vec3 n, struct vec3 ng, struct vec3 v, double eps,
			       uint64_t *lit, uint64_t *partial)
{
	const struct srt_scene *s = t->scene;
	struct rgb sum = rgb(0, 0, 0);
	for (size_t k = 0; k < s->nlights; k++) {
		const struct srt_light *L = &s->lights[k];
		if (L->shape != SRT_LIGHT_POINT) {
			struct shadow_query q = {s, t->mode, t->blocker, &t->shadow_rays};
			sum = rgb_add(sum, shade_area_light(&q, k, sf, m, surface, n, ng, v, eps,
							    lit, partial));
			continue;
		}
		struct vec3 to = v3_sub(v3(L->position.x, L->position.y, L->position.z),
					sf->point);
		double dist = v3_len(to);
		if (!(dist > eps))
			continue; /* a light on the surface has no direction */
		struct vec3 l = v3_scale(to, 1.0 / dist);
		if (v3_dot(l, n) <= 0.0 || v3_dot(l, ng) <= 0.0)
			continue; /* light behind the surface: no shadow ray needed */
		/* the segment ends at the light: occluders beyond it do not count */
		struct ray sr = {ray_offset_origin(sf->point, ng, l, eps), l, 0.0, dist};
		t->shadow_rays++;
		if (shadow_cache_stops(s, t->blocker, k, &sr))
			continue;
		int blocker;
		struct rgb pass = scene_shadow_light(s, k, &sr, t->mode, &blocker);
		if (pass.r <= 0.0 && pass.g <= 0.0 && pass.b <= 0.0) {
			shadow_cache_keep(s, t->blocker, k, blocker);
			continue;
		}
		*lit |= (uint64_t)1 << (k < 63 ? k : 63);
		double k_int = L->intensity;
		if (L->falloff == SRT_FALLOFF_INVERSE_SQUARE)
			k_int /= dist * dist; /* eq. 2 */
		struct rgb light = rgb_mul(rgb_scale(to_rgb(L->color), k_int), pass);
		sum = rgb_add(sum, phong_light(m, surface, n, l, v, light));
	}
	return sum;
}

/* The refracted direction, or false on total internal reflection. An
 * interpolated normal can bend the ray back to the incident side of the
 * true surface; the geometric normal decides then. Boards are thin sheets:
 * they have no inside to bend into, so light passes straight through. */
static bool refracted_dir(const struct ray *r, const struct surface *sf,
			  const struct srt_material *m, bool entering,
			  struct vec3 n, struct vec3 ng, struct vec3 *dt, bool *by_ng)
{
	*by_ng = false;
	if (sf->thin) {
		*dt = r->dir;
		return true;
	}
	/* Snell with air outside every object (media are not nested). */
	double eta = entering ? 1.0 / m->ior : m->ior;
	if (optics_refract(r->dir, n, eta, dt) && v3_dot(*dt, ng) < 0.0)
		return true;
	*by_ng = true;
	return optics_refract(r->dir, ng, eta, dt);
}

/* Radiance saturates at the image's largest value (it stores float): a
 * scene of finite but huge colours and intensities (colour^3 through two
 * glasses and a mirror overflows double) gives white, never +inf, and no
 * infinity meets a zero weight to make NaN further up the tree. min_num (fmin) also
 * takes NaN to FLT_MAX. Finite images are unchanged to the bit. */
static struct rgb saturate(struct rgb c)
{
	return rgb(min_num(c.r, FLT_MAX), min_num(c.g, FLT_MAX), min_num(c.b, FLT_MAX));
}

/* What a ray that leaves the scene sees: the environment, filtered by the
 * ray's spread, or the background colour. */
static struct rgb miss(const struct tracer *t, const struct ray *r, const struct ray_cone *cone)
{
	if (!t->env.tex)
		return to_rgb(t->settings->background); /* step 2 */
	return saturate(environment_eval(&t->env, r->dir, cone ? &cone->ddx : NULL,
					 cone ? &cone->ddy : NULL));
}

/* The material's texture at the hit, filtered over the cone's footprint
 * there (dpx, dpy: its cross-section), or at the point with no cone. */
static struct rgb texture_at(const struct srt_scene *s, const struct texture *tx,
			     const struct hit *h, struct surface *sf, const struct ray_cone *cone,
			     struct vec3 dpx, struct vec3 dpy)
{
	shape_surface_uv(&s->shapes[h->object], h, sf);
	struct uv_footprint fp = {{sf->uv[0], sf->uv[1]}, {0, 0}, {0, 0}};
	if (cone)
		cone_footprint(sf, dpx, dpy, &fp);
	return texture_eval(tx, &fp);
}

struct rgb trace_ray(struct tracer *t, struct ray *r, const struct ray_cone *cone, int depth,
		     double weight)
{
	struct hit h;
	bool hit = scene_intersect(t->scene, r, &h, t->mode);
	return trace_ray_from_hit(t, r, hit ? &h : NULL, cone, depth, weight);
}

struct rgb trace_ray_from_hit(struct tracer *t, struct ray *r, const struct hit *hit,
			      const struct ray_cone *cone, int depth, double weight)
{
	const struct srt_scene *s = t->scene;
	if (depth == 0) {
		t->first_object = -1;
		t->first_lights = 0;
		t->first_partial = 0;
	}
	if (!hit)
		return miss(t, r, cone);
	if (depth == 0)
		t->first_object = hit->object;

	struct surface sf;
	scene_surface(s, r, hit, &sf);
	const struct srt_material *m = &s->materials[sf.material];
	struct rgb surface = rgb_mul(to_rgb(m->color), sf.vcolor);
	double eps = ray_offset_eps(sf.point, r->origin);
	/* the cone's cross-section on the surface's plane at the hit */
	struct vec3 dpx = v3(0, 0, 0), dpy = dpx;
	if (cone)
		cone_at_hit(cone, r, hit->t, sf.ng, &dpx, &dpy);
	const struct texture *tx = m->texture ? scene_texture(s, m->texture) : NULL;
	if (tx)
		surface = rgb_mul(surface, texture_at(s, tx, hit, &sf, cone, dpx, dpy));

	/* Shade with normals on the viewer's side; the side the ray came from
	 * tells entering from leaving. */
	bool entering = v3_dot(r->dir, sf.ng) < 0.0;
	struct vec3 ng = entering ? sf.ng : v3_neg(sf.ng);
	struct vec3 n = v3_dot(r->dir, sf.ns) < 0.0 ? sf.ns : v3_neg(sf.ns);
	struct vec3 v = v3_neg(r->dir);
	/* the curvature along n, for the cones of reflection and refraction:
	 * n is the modelled normal or its opposite */
	double curv = 0.0;
	if (cone) {
		curv = shape_curvature(&s->shapes[hit->object]);
		curv = v3_dot(n, sf.ns) >= 0.0 ? curv : -curv;
	}

	struct rgb color = phong_ambient(m, surface, to_rgb(t->settings->ambient));
	uint64_t lit = 0, partial = 0;
	color = rgb_add(color, shade_lights(t, &sf, m, surface, n, ng, v, eps, &lit, &partial));
	if (depth == 0) {
		t->first_lights = lit;
		t->first_partial = partial;
	}

	if (depth >= t->settings->max_depth) /* step 5 */
		return saturate(color);
	double k_reflect = m->reflection;
	if (m->transparency > 0.0) {
		struct vec3 dt;
		bool by_ng;
		if (!refracted_dir(r, &sf, m, entering, n, ng, &dt, &by_ng)) {
			k_reflect += m->transparency; /* total internal reflection */
		} else if (weight * m->transparency >= t->settings->min_weight) {
			struct ray rr = {ray_offset_origin(sf.point, ng, dt, eps), dt, 0.0,
					 INFINITY};
			t->secondary_rays++;
			struct ray_cone rc, *rcp = NULL;
			if (cone && sf.thin) { /* a sheet: the cone goes on straight */
				rc = (struct ray_cone){dpx, cone->ddx, dpy, cone->ddy};
				rcp = &rc;
			} else if (cone) {
				double eta = entering ? 1.0 / m->ior : m->ior;
				cone_refract(cone, r->dir, by_ng ? ng : n, by_ng ? 0.0 : curv, eta,
					     dt, dpx, dpy, &rc);
				rcp = &rc;
			}
			/* Coloured glass filters what is seen through it once a
			 * passage (on the way in), as it filters a shadow once. */
			struct rgb seen = trace_ray(t, &rr, rcp, depth + 1, weight * m->transparency);
			if (entering || sf.thin)
				seen = rgb_mul(seen, to_rgb(m->color));
			color = rgb_madd(color, seen, m->transparency);
		}
	}
	if (k_reflect > 0.0 && weight * k_reflect >= t->settings->min_weight) {
		struct vec3 dr = optics_reflect(r->dir, n), nr = n;
		if (v3_dot(dr, ng) <= 0.0) { /* below the true surface */
			dr = optics_reflect(r->dir, ng);
			nr = ng;
		}
		struct ray rr = {ray_offset_origin(sf.point, ng, dr, eps), dr, 0.0, INFINITY};
		t->secondary_rays++;
		struct ray_cone rc;
		if (cone)
			cone_reflect(cone, r->dir, nr, curv, dpx, dpy, &rc);
		color = rgb_madd(color, trace_ray(t, &rr, cone ? &rc : NULL, depth + 1,
						  weight * k_reflect),
				 k_reflect);
	}
	return saturate(color);
}

void tracer_init(struct tracer *t, const struct srt_scene *s,
		 const struct srt_render_settings *st)
{
	*t = (struct tracer){.scene = s, .settings = st, .mode = query_mode_of(st),
			     .first_object = -1};
	for (int k = 0; k < TRACER_SHADOW_CACHE; k++)
		t->blocker[k] = -1;
	environment_init(&t->env, scene_texture(s, s->environment.texture), &s->environment);
}

bool tracer_needs_cones(const struct srt_scene *s)
{
	if (scene_texture(s, s->environment.texture))
		return true;
	for (size_t k = 0; k < s->nmaterials; k++) {
		const struct texture *tx = scene_texture(s, s->materials[k].texture);
		if (tx && texture_filter(tx) == SRT_TEXTURE_FOOTPRINT)
			return true;
	}
	return false;
}
