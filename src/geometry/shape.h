/* The shapes in one place: each shape's placement (a pivot applied to its
 * own description), bounds, intersection and surface at a hit. The BVH,
 * the linear walk, the commit and the tracer ask this unit and never
 * switch on shape kinds themselves. The per-primitive intersection is
 * inline: it runs in the BVH's generic leaves and the tracer's shadow
 * cache, and its kernels (sphere.h, board.h, triangle_wt.h) are pure
 * inline functions that must stay inlined there. */
#ifndef SRT_GEOMETRY_SHAPE_H
#define SRT_GEOMETRY_SHAPE_H

#include <stddef.h>
#include <stdint.h>

#include "geometry/board.h"
#include "geometry/bsphere.h"
#include "geometry/mesh.h"
#include "geometry/sphere.h"
#include "geometry/triangle.h"
#include "geometry/triangle_wt.h"
#include "sewerrt/sewerrt.h"

/* A closed set of shapes: a sphere, a board (a finite rectangle in the
 * local x-z plane) and a triangle mesh, whose triangles are its
 * primitives (a sphere or a board is one primitive). */
enum shape_kind { SHAPE_SPHERE, SHAPE_BOARD, SHAPE_MESH };

/* A shape as given, in its own frame. */
struct shape_desc {
	enum shape_kind kind;
	union {
		struct { struct vec3 center; double radius; } sphere;
		struct { double width, depth; } board;
	} local;
	struct mesh *mesh; /* SHAPE_MESH: local vertices, owned */
};

static inline struct shape_desc shape_sphere(struct vec3 center, double radius)
{
	return (struct shape_desc){.kind = SHAPE_SPHERE,
				   .local.sphere = {.center = center, .radius = radius}};
}

static inline struct shape_desc shape_board(double width, double depth)
{
	return (struct shape_desc){.kind = SHAPE_BOARD,
				   .local.board = {.width = width, .depth = depth}};
}

/* A mesh shape, which takes ownership of mesh. */
static inline struct shape_desc shape_mesh(struct mesh *mesh)
{
	return (struct shape_desc){.kind = SHAPE_MESH, .mesh = mesh};
}

/* A shape placed in the world (shape_place), as the queries see it. */
struct shape {
	enum shape_kind kind;
	union {
		/* ax, ay: the sphere's local x and y axes in the world (unit;
		 * local z is ax x ay), which its texture coordinates need */
		struct { struct vec3 center; double radius; struct vec3 ax, ay; } sphere;
		struct board_geom board;
		struct mesh *mesh; /* transformed copy, owned */
	} w;
	struct bsphere bound; /* of the whole shape (thesis 3.4.2) */
};

/* A ray's hit: distance, the shape (its index among the shapes queried),
 * the primitive (a mesh's triangle, else 0) and the barycentric weights of
 * V2 and V3 (meshes). */
struct hit {
	double t;
	int object;
	uint32_t prim;
	double alpha, beta;
};

/* Surface data at a hit. Normals point out of the surface as modelled
 * (sphere outward, board +y, mesh by winding or vertex normals). */
struct surface {
	struct vec3 point;
	struct vec3 ng;      /* geometric normal, unit */
	struct vec3 ns;      /* shading normal, unit */
	struct rgb vcolor;   /* interpolated vertex colour (white when none) */
	/* Texture coordinates (a mesh's own by shape_surface; every shape's
	 * by shape_surface_uv) and, set by shape_surface_uv only (unset
	 * before: untextured hits never pay for them), their derivatives:
	 * the world vectors dp/du and dp/dv, tangent to the surface (both
	 * zero where the mapping has none: a triangle whose uvs are
	 * collinear, a sphere's poles). */
	double uv[2];
	struct vec3 dpdu, dpdv;
	int material;        /* the scene's material (not set by shape_surface) */
	bool thin;           /* a sheet with no inside (a board): no bending */
};

/* Places d by pivot into *out: world-space geometry and bounding sphere.
 * False with err set when the placed shape overflows or memory runs out;
 * *out may then hold memory for shape_release. */
bool shape_place(const struct shape_desc *d, const struct srt_pivot *pivot,
		 struct shape *out, struct srt_error *err);

/* Frees what a placed shape owns (a mesh's world copy). */
void shape_release(struct shape *sh);

/* The box of primitive prim: the min and max of its corners. */
void shape_prim_bounds(const struct shape *sh, uint32_t prim, double lo[3], double hi[3]);

/* The surface at h (a hit on sh by r): all of *out but the material. */
void shape_surface(const struct shape *sh, const struct ray *r, const struct hit *h,
		   struct surface *out);

/* The texture coordinates of the surface *out (which shape_surface filled
 * for the hit h on sh) and their derivatives dp/du, dp/dv. Only textured
 * materials ask, so untextured hits pay nothing. The mappings:
 * - sphere, in its local frame (before the pivot's rotation), d = (p -
 *   centre) / r: u = 0.5 + atan2(d.x, d.z) / (2 pi), v = 0.5 + asin(d.y) / pi;
 * - board (local x-z, width x depth): u = 0.5 + x / width, v = 0.5 - z / depth;
 * - mesh: the file's uv, barycentrically interpolated (zero without). */
void shape_surface_uv(const struct shape *sh, const struct hit *h, struct surface *out);

/* The curvature of the surface at a hit along its modelled normal (the
 * derivative of the unit normal is curvature times that of the point): a
 * sphere's 1 / r; 0 for the flat board and triangles (a mesh's
 * interpolated normals are not counted: flat, for ray cones). */
static inline double shape_curvature(const struct shape *sh)
{
	return sh->kind == SHAPE_SPHERE ? 1.0 / sh->w.sphere.radius : 0.0;
}

/* How many primitives the shape has. */
static inline size_t shape_prim_count(const struct shape *sh)
{
	return sh->kind == SHAPE_MESH ? sh->w.mesh->ntri : 1;
}

/* Are the shape's primitives triangles (which a BVH may pack in blocks of
 * its own, shape_triangle giving their corners)? */
static inline bool shape_has_triangles(const struct shape *sh)
{
	return sh->kind == SHAPE_MESH;
}

/* The corners of triangle prim of a shape with triangles. */
static inline void shape_triangle(const struct shape *sh, uint32_t prim, struct vec3 v[3])
{
	const struct mesh *m = sh->w.mesh;
	for (int k = 0; k < 3; k++)
		v[k] = m->pos[m->tri[prim][k]];
}

/* The material at a hit on primitive prim: the mesh's own per triangle,
 * or material, the shape's. */
static inline int shape_prim_material(const struct shape *sh, uint32_t prim, int material)
{
	if (sh->kind == SHAPE_MESH && sh->w.mesh->tri_material)
		return sh->w.mesh->tri_material[prim];
	return material;
}

/* The hit of primitive prim over (r->tmin, r->tmax): its distance and, for
 * a triangle, its barycentrics (0 otherwise). Triangles take the
 * watertight test with wt, the ray's set-up (triangle_wt.h), or the
 * thesis's test (triangle.h) when wt is NULL. */
static inline bool shape_prim_intersect(const struct shape *sh, uint32_t prim,
					const struct ray *r, const struct wt_ray *wt,
					struct tri_hit *out)
{
	out->alpha = out->beta = 0.0;
	switch (sh->kind) {
	case SHAPE_SPHERE:
		return sphere_intersect(sh->w.sphere.center, sh->w.sphere.radius, r, &out->t);
	case SHAPE_BOARD:
		return board_intersect(&sh->w.board, r, &out->t, NULL, NULL);
	case SHAPE_MESH: {
		const struct mesh *m = sh->w.mesh;
		const uint32_t *v = m->tri[prim];
		if (!wt)
			return triangle_intersect(m->pos[v[0]], m->pos[v[1]], m->pos[v[2]], r, out);
		double a[3] = {m->pos[v[0]].x, m->pos[v[0]].y, m->pos[v[0]].z};
		double b[3] = {m->pos[v[1]].x, m->pos[v[1]].y, m->pos[v[1]].z};
		double c[3] = {m->pos[v[2]].x, m->pos[v[2]].y, m->pos[v[2]].z};
		return wt_intersect3(wt, a, b, c, r->tmin, r->tmax, out);
	}
	}
	return false;
}

#endif
