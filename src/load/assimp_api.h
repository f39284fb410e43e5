/* assimp opened at run time, by the first mesh import (load/mesh_import.c,
 * load/mesh_material.c), never linked.
 *
 * Linked in, assimp and what it needs (libstdc++, draco, minizip) were
 * mapped and relocated at every start of the program and of every program
 * that links libsewerrt: 9 ms of CPU and 13 ms of waiting in a process
 * whose whole default render takes half a second (docs/benchmarks.md,
 * "The whole process"), for meshes most runs never read. assimp's headers
 * still give every function's type (__typeof__ below), so the calls are
 * checked as before. */
#ifndef SRT_LOAD_ASSIMP_API_H
#define SRT_LOAD_ASSIMP_API_H

#include <assimp/cimport.h>
#include <assimp/material.h>
#include <assimp/scene.h>
#include <stdbool.h>

#include "sewerrt/sewerrt.h"

/* The functions the import calls, by assimp's names less "ai". */
#define ASSIMP_FUNCTIONS(X)                                                  \
	X(ImportFileExWithProperties)                                        \
	X(ApplyPostProcessing)                                               \
	X(GetErrorString)                                                    \
	X(ReleaseImport)                                                     \
	X(CreatePropertyStore)                                               \
	X(ReleasePropertyStore)                                              \
	X(SetImportPropertyInteger)                                          \
	X(GetMaterialColor)                                                  \
	X(GetMaterialFloatArray)                                             \
	X(GetMaterialIntegerArray)                                           \
	X(GetMaterialString)                                                 \
	X(GetMaterialTexture)                                                \
	X(GetMaterialTextureCount)

struct assimp_api {
#define ASSIMP_MEMBER(name) __typeof__(ai##name) *name;
	ASSIMP_FUNCTIONS(ASSIMP_MEMBER)
#undef ASSIMP_MEMBER
};

/* assimp's functions, loaded once for the process (thread-safe); NULL
 * with err set (naming path, the file being read) when the library or a
 * function of it is missing. */
const struct assimp_api *assimp_api_load(const char *path, struct srt_error *err);

/* The functions, once assimp_api_load has succeeded (the material reader,
 * load/mesh_material.c, runs inside an import that loaded them). */
const struct assimp_api *assimp_api_loaded(void);

#endif
