#ifndef SRT_GEOMETRY_MESH_H
#define SRT_GEOMETRY_MESH_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "math/vec.h"

/* A triangle mesh. Vertex attributes are optional (NULL when absent):
 * normals fall back to the flat face normal, colours to white, uvs to 0. */
struct mesh {
	size_t nvert, ntri;
	struct vec3 *pos;      /* nvert */
	struct vec3 *normal;   /* nvert or NULL */
	struct rgb *color;     /* nvert or NULL */
	double (*uv)[2];       /* nvert or NULL */
	uint32_t (*tri)[3];    /* ntri, indices into the vertices */
	int *tri_material;     /* ntri scene material indices, or NULL */
};

struct mesh *mesh_create(size_t nvert, size_t ntri, bool normals, bool colors,
			 bool uvs, bool per_tri_material);
void mesh_destroy(struct mesh *m);

#endif
