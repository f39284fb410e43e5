/* The shapes' placement, bounds and surfaces (geometry/shape.h). */
#include <math.h>
#include <string.h>

#include "core/error.h"
#include "geometry/shape.h"
#include "math/transform.h"

#define PI 3.14159265358979323846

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

bool shape_place(const struct shape_desc *d, const struct srt_pivot *pivot,
		 struct shape *out, struct srt_error *err)
{
	struct transform xf;
	transform_from_pivot(&xf, pivot);
	*out = (struct shape){.kind = d->kind};
	switch (d->kind) {
	case SHAPE_SPHERE: {
		struct vec3 *c = &out->w.sphere.center;
		double *r = &out->w.sphere.radius;
		*c = transform_point(&xf, d->local.sphere.center);
		*r = xf.s * d->local.sphere.radius;
		out->w.sphere.ax = transform_dir(&xf, v3(1, 0, 0));
		out->w.sphere.ay = transform_dir(&xf, v3(0, 1, 0));
		if (!v3_finite(*c) || !isfinite(*r * *r))
			return error_fail(err, SRT_ERR_INVALID,
					"sphere: centre or radius overflows once placed "
					"(pivot scale %g)", xf.s);
		/* the bound is the sphere itself, widened as bsphere_of_points
		 * does: the two tests round differently */
		out->bound = bsphere_of_points(c, 1);
		out->bound.radius += *r * (1.0 + 1e-12);
		break;
	}
	case SHAPE_BOARD: {
		struct board_geom *b = &out->w.board;
		b->c = xf.t;
		b->u = v3_scale(transform_dir(&xf, v3(1, 0, 0)), xf.s * d->local.board.width / 2);
		b->w = v3_scale(transform_dir(&xf, v3(0, 0, 1)), xf.s * d->local.board.depth / 2);
		b->n = v3_norm(v3_cross(b->w, b->u));
		if (!v3_finite(b->c) || !isfinite(v3_dot(b->u, b->u)) ||
		    !isfinite(v3_dot(b->w, b->w)) || !v3_finite(b->n))
			return error_fail(err, SRT_ERR_INVALID,
					"board: size overflows once placed (pivot scale %g)",
					xf.s);
		struct vec3 corners[4] = {
			v3_add(v3_add(b->c, b->u), b->w), v3_sub(v3_add(b->c, b->u), b->w),
			v3_add(v3_sub(b->c, b->u), b->w), v3_sub(v3_sub(b->c, b->u), b->w),
		};
		out->bound = bsphere_of_points(corners, 4);
		break;
	}
	case SHAPE_MESH: {
		struct mesh *w = mesh_to_world(d->mesh, &xf);
		out->w.mesh = w;
		if (!w)
			return error_fail(err, SRT_ERR_NOMEM, "out of memory committing a mesh");
		out->bound = bsphere_of_points(w->pos, w->nvert);
		if (!v3_finite(out->bound.center) || !isfinite(out->bound.radius))
			return error_fail(err, SRT_ERR_INVALID,
					"mesh: vertices overflow once placed (pivot scale %g)",
					xf.s);
		break;
	}
	}
	return true;
}

void shape_release(struct shape *sh)
{
	if (sh->kind == SHAPE_MESH) {
		mesh_destroy(sh->w.mesh);
		sh->w.mesh = NULL;
	}
}

/* Grows [lo, hi] by p, a coordinate at a time (p < lo ? p : lo keeps the
 * first of equal values, so the corners' order is part of the answer). */
static void grow(double lo[3], double hi[3], struct vec3 v)
{
	double p[3] = {v.x, v.y, v.z};
	for (int k = 0; k < 3; k++) {
		lo[k] = p[k] < lo[k] ? p[k] : lo[k];
		hi[k] = p[k] > hi[k] ? p[k] : hi[k];
	}
}

void shape_prim_bounds(const struct shape *sh, uint32_t prim, double lo[3], double hi[3])
{
	for (int k = 0; k < 3; k++) {
		lo[k] = INFINITY;
		hi[k] = -INFINITY;
	}
	switch (sh->kind) {
	case SHAPE_SPHERE: {
		double r = sh->w.sphere.radius;
		struct vec3 rv = v3(r, r, r);
		grow(lo, hi, v3_sub(sh->w.sphere.center, rv));
		grow(lo, hi, v3_add(sh->w.sphere.center, rv));
		break;
	}
	case SHAPE_BOARD: {
		const struct board_geom *g = &sh->w.board;
		grow(lo, hi, v3_add(v3_add(g->c, g->u), g->w));
		grow(lo, hi, v3_sub(v3_add(g->c, g->u), g->w));
		grow(lo, hi, v3_add(v3_sub(g->c, g->u), g->w));
		grow(lo, hi, v3_sub(v3_sub(g->c, g->u), g->w));
		break;
	}
	case SHAPE_MESH: {
		const struct mesh *m = sh->w.mesh;
		for (int k = 0; k < 3; k++)
			grow(lo, hi, m->pos[m->tri[prim][k]]);
		break;
	}
	}
}

/* What the shader needs at a hit: point, normals, interpolated vertex
 * attributes (barycentric weights, thesis 3.1). */
void shape_surface(const struct shape *sh, const struct ray *r, const struct hit *h,
		   struct surface *out)
{
	out->point = ray_at(r, h->t);
	out->vcolor = rgb(1, 1, 1);
	out->uv[0] = out->uv[1] = 0.0;
	out->thin = sh->kind == SHAPE_BOARD;
	switch (sh->kind) {
	case SHAPE_SPHERE:
		out->ng = v3_scale(v3_sub(out->point, sh->w.sphere.center),
				   1.0 / sh->w.sphere.radius);
		out->ng = v3_norm(out->ng);
		out->ns = out->ng;
		break;
	case SHAPE_BOARD:
		out->ng = out->ns = sh->w.board.n;
		break;
	case SHAPE_MESH: {
		const struct mesh *m = sh->w.mesh;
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



/* The sphere's longitude-latitude map in its local frame (shape.h): with
 * lon = 2 pi (u - 1/2) and lat = pi (v - 1/2), d = (cos lat sin lon,
 * sin lat, cos lat cos lon), so (local, times r)
 *     dp/du = 2 pi r (d.z, 0, -d.x),
 *     dp/dv = pi r (-d.y d.x / cos lat, cos lat, -d.y d.z / cos lat).
 * At the poles (cos lat = 0) u has no derivative: both are zero there. */
static void sphere_uv(const struct shape *sh, struct surface *out)
{
	struct vec3 ax = sh->w.sphere.ax, ay = sh->w.sphere.ay, az = v3_cross(ax, ay);
	double r = sh->w.sphere.radius;
	struct vec3 q = v3_scale(v3_sub(out->point, sh->w.sphere.center), 1.0 / r);
	struct vec3 d = v3(v3_dot(q, ax), v3_dot(q, ay), v3_dot(q, az));
	double y = fmax(-1.0, fmin(1.0, d.y)); /* |d| is 1 to rounding */
	out->uv[0] = 0.5 + atan2(d.x, d.z) / (2 * PI);
	out->uv[1] = 0.5 + asin(y) / PI;
	double c = hypot(d.x, d.z); /* cos lat */
	if (!(c > 0.0))
		return; /* a pole: dpdu = dpdv = 0 (shape_surface) */
	/* local vectors back to the world: x ax + y ay + z az */
	struct vec3 du = v3_scale(v3_madd(v3_scale(ax, d.z), az, -d.x), (2 * PI) * r);
	struct vec3 dv = v3_madd(v3_madd(v3_scale(ax, -d.y * d.x / c), ay, c), az, -d.y * d.z / c);
	out->dpdu = du;
	out->dpdv = v3_scale(dv, PI * r);
}

/* The board's planar map: the hit is c + a u + b w (u, w its world
 * half-edges), a = 2 x / width and b = 2 z / depth, so u = 0.5 + a / 2,
 * v = 0.5 - b / 2, dp/du = 2 u and dp/dv = -2 w. */
static void board_uv(const struct shape *sh, struct surface *out)
{
	const struct board_geom *g = &sh->w.board;
	struct vec3 d = v3_sub(out->point, g->c);
	double a = v3_dot(d, g->u) / v3_dot(g->u, g->u);
	double b = v3_dot(d, g->w) / v3_dot(g->w, g->w);
	out->uv[0] = 0.5 + a / 2;
	out->uv[1] = 0.5 - b / 2;
	out->dpdu = v3_scale(g->u, 2.0);
	out->dpdv = v3_scale(g->w, -2.0);
}

/* A triangle's uvs, and dp/du, dp/dv from p = p0 + (u - u0) dp/du + (v -
 * v0) dp/dv at its corners: [e1 e2] = [dp/du dp/dv] [du1 du2; dv1 dv2],
 * inverted (the 2 x 2 solve). Collinear uvs (det 0) have no derivatives:
 * zero, which a look-up takes as a point. */
static void mesh_uv(const struct shape *sh, const struct hit *h, struct surface *out)
{
	const struct mesh *m = sh->w.mesh;
	if (!m->uv)
		return;
	const uint32_t *v = m->tri[h->prim];
	double a = h->alpha, b = h->beta, w0 = 1.0 - a - b;
	const double *t0 = m->uv[v[0]], *t1 = m->uv[v[1]], *t2 = m->uv[v[2]];
	out->uv[0] = w0 * t0[0] + a * t1[0] + b * t2[0];
	out->uv[1] = w0 * t0[1] + a * t1[1] + b * t2[1];
	double du1 = t1[0] - t0[0], dv1 = t1[1] - t0[1];
	double du2 = t2[0] - t0[0], dv2 = t2[1] - t0[1];
	double det = du1 * dv2 - dv1 * du2;
	if (det == 0.0 || !isfinite(1.0 / det))
		return;
	struct vec3 e1 = v3_sub(m->pos[v[1]], m->pos[v[0]]);
	struct vec3 e2 = v3_sub(m->pos[v[2]], m->pos[v[0]]);
	out->dpdu = v3_scale(v3_sub(v3_scale(e1, dv2), v3_scale(e2, dv1)), 1.0 / det);
	out->dpdv = v3_scale(v3_sub(v3_scale(e2, du1), v3_scale(e1, du2)), 1.0 / det);
}

void shape_surface_uv(const struct shape *sh, const struct hit *h, struct surface *out)
{
	out->dpdu = out->dpdv = v3(0, 0, 0);
	switch (sh->kind) {
	case SHAPE_SPHERE:
		sphere_uv(sh, out);
		break;
	case SHAPE_BOARD:
		board_uv(sh, out);
		break;
	case SHAPE_MESH:
		mesh_uv(sh, h, out);
		break;
	}
}
