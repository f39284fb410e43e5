#ifndef SRT_SCENE_SURFACE_H
#define SRT_SCENE_SURFACE_H

#include "accel/query.h"

/* Surface data at a hit. Normals point out of the surface as modelled
 * (sphere outward, board +y, mesh by winding or vertex normals). */
struct surface {
	struct vec3 point;
	struct vec3 ng;      /* geometric normal, unit */
	struct vec3 ns;      /* shading normal, unit */
	struct rgb vcolor;   /* interpolated vertex colour (white when none) */
	double uv[2];
	int material;
	bool thin;           /* a sheet with no inside (a board): no bending */
};

/* The material index at a hit (per triangle for multi-material meshes). */
int scene_hit_material(const struct object *o, const struct hit *h);

void scene_surface(const struct srt_scene *s, const struct ray *r,
		   const struct hit *h, struct surface *out);

#endif
