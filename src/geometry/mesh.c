#include <stdlib.h>

#include "core/big_alloc.h"
#include "geometry/mesh.h"

struct mesh *mesh_create(size_t nvert, size_t ntri, bool normals, bool colors,
			 bool uvs, bool per_tri_material)
{
	if (nvert == 0 || nvert > UINT32_MAX || ntri > SIZE_MAX / sizeof(uint32_t[3]))
		return NULL;
	struct mesh *m = calloc(1, sizeof *m);
	if (!m)
		return NULL;
	m->nvert = nvert;
	m->ntri = ntri;
	/* big_alloc: a million-triangle mesh's arrays in huge pages (the
	 * dragon's world copy at commit faulted 5 000 small pages, a fifth of
	 * the commit) */
	m->pos = big_alloc(nvert * sizeof *m->pos);
	m->tri = big_alloc((ntri ? ntri : 1) * sizeof *m->tri);
	bool ok = m->pos && m->tri;
	if (normals)
		ok = ok && (m->normal = big_alloc(nvert * sizeof *m->normal));
	if (colors)
		ok = ok && (m->color = malloc(nvert * sizeof *m->color));
	if (uvs)
		ok = ok && (m->uv = malloc(nvert * sizeof *m->uv));
	if (per_tri_material)
		ok = ok && (m->tri_material = malloc((ntri ? ntri : 1) * sizeof *m->tri_material));
	if (!ok) {
		mesh_destroy(m);
		return NULL;
	}
	return m;
}

void mesh_destroy(struct mesh *m)
{
	if (!m)
		return;
	free(m->pos);
	free(m->normal);
	free(m->color);
	free(m->uv);
	free(m->tri);
	free(m->tri_material);
	free(m);
}
