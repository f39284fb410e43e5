/* Mesh import through assimp (load/mesh_import.c): a file's triangles as
 * one mesh, and its materials as a list of their own, read in a child
 * process (load/mesh_isolated.c). The import knows nothing of scenes;
 * srt_scene_add_mesh_file (load/mesh_file.c) hands both to the scene. */
#ifndef SRT_LOAD_MESH_IMPORT_H
#define SRT_LOAD_MESH_IMPORT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "geometry/mesh.h"
#include "load/mesh_texture.h"
#include "sewerrt/sewerrt.h"

struct mesh_import {
	struct mesh *mesh;              /* the file's triangles, owned */
	struct srt_material *materials; /* when asked: the file's materials in
					   order of first use, owned */
	/* beside each material, its texture (materials[i].texture is 0: the
	 * scene makes the texture and sets it), owned */
	struct mesh_texture_ref *textures;
	size_t nmaterials;
	/* mesh->tri_material, when not NULL, indexes materials */
	size_t zero_area, duplicates; /* triangles dropped (load/mesh_clean.h) */
};

struct isolate_limits;

/* Polygons with more corners are refused (load/mesh_import.c says why). */
#define MESH_MAX_POLYGON 1024u

/* Reads path into *out; with use_file_materials, the materials the
 * triangles use (none when every one is assimp's stand-in, and then
 * mesh->tri_material is NULL). assimp runs in a child process under the
 * limits of isolate_default_limits (load/isolate.h): its crash, hang or
 * runaway allocation is an error naming the file. False with err set,
 * *out empty. */
bool mesh_import_file(const char *path, bool use_file_materials, struct mesh_import *out,
		      struct srt_error *err);

/* The same under the limits lim (NULL: the defaults). */
bool mesh_import_file_limited(const char *path, bool use_file_materials,
			      const struct isolate_limits *lim, struct mesh_import *out,
			      struct srt_error *err);

/* The same in the calling process, for comparisons in the tests: a
 * crash of assimp is the caller's crash. */
bool mesh_import_direct(const char *path, bool use_file_materials, struct mesh_import *out,
			struct srt_error *err);

/* The checks before any import: a regular file of sane size whose header
 * is plausible (load/file_check.h); *size gets its size. */
bool mesh_import_checks(const char *path, size_t *size, struct srt_error *err);

/* assimp's part alone, no checks; in_child: in a single-threaded child,
 * where the import lock is not taken. */
bool mesh_import_assimp(const char *path, bool use_file_materials, bool in_child,
			struct mesh_import *out, struct srt_error *err);

/* Asks for huge pages under m's arrays before they are first written
 * (load/mesh_import.c says why); a hint, which may do nothing. */
void mesh_want_huge_pages(struct mesh *m);

/* Frees what *im still owns and empties it. */
void mesh_import_release(struct mesh_import *im);

#endif
