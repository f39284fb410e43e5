/* A mesh file's materials and their colour textures, read from assimp's
 * scene (load/mesh_material.c), for the import (load/mesh_import.c). */
#ifndef SRT_LOAD_MESH_MATERIAL_H
#define SRT_LOAD_MESH_MATERIAL_H

#include <stdbool.h>
#include <stddef.h>

#include <assimp/mesh.h>
#include <assimp/scene.h>

#include "geometry/mesh.h"
#include "load/mesh_texture.h"

/* The triangles of an assimp mesh (after triangulation: its faces of 3
 * corners; none when it holds no triangles at all). */
static inline size_t mesh_ai_triangles(const struct aiMesh *am)
{
	size_t n = 0;
	if (!(am->mPrimitiveTypes & aiPrimitiveType_TRIANGLE))
		return 0;
	for (unsigned f = 0; f < am->mNumFaces; f++)
		n += am->mFaces[f].mNumIndices == 3;
	return n;
}

/* A mesh whose material has a texture needs texture coordinates: false
 * with err naming the mesh and the material when one has none. */
bool mesh_material_uvs_present(const struct aiScene *ai, const char *path,
			       struct srt_error *err);

/* Turns the file material indices in m->tri_material into indices of the
 * list out->materials (and out->textures, their colour textures), which
 * gets each used file material once, in the order of first use. The
 * list's arrays are the caller's to free, on failure too. */
bool mesh_material_map(struct mesh_materials *out, const struct aiScene *ai, struct mesh *m,
		       const char *path, struct srt_error *err);

#endif
