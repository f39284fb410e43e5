/* What the import reads of a mesh file's materials' colour textures, and
 * the materials' list it hands back (load/mesh_import.h's result, built by
 * load/mesh_material.c, sent across the isolated child by
 * load/mesh_isolated.c). Types only. */
#ifndef SRT_LOAD_MESH_TEXTURE_H
#define SRT_LOAD_MESH_TEXTURE_H

#include <stddef.h>
#include <stdint.h>

#include "sewerrt/sewerrt.h"

/* What a file's material says of its colour texture (OBJ/MTL map_Kd,
 * glTF's baseColorTexture): nothing, a file, or an image the file holds
 * (a glTF .glb's or data URI's, assimp's "*N"). */
enum mesh_texture_kind {
	MESH_TEXTURE_NONE = 0,
	MESH_TEXTURE_FILE,
	MESH_TEXTURE_EMBEDDED
};

#define MESH_NAME_MAX 128          /* a material's name, cut for messages */
#define MESH_TEXTURE_PATH_MAX 1024 /* assimp's aiString holds at most this */
/* An embedded image's bytes, compressed (PNG, JPEG): far beyond any
 * texture SRT_MAX_TEXTURE_SIDE allows that a mesh file would carry */
#define MESH_EMBEDDED_MAX ((uint64_t)1 << 30)

struct mesh_texture_ref {
	uint32_t kind;                    /* enum mesh_texture_kind */
	uint32_t wrap;                    /* enum srt_wrap, from the file (else repeat) */
	char material[MESH_NAME_MAX];     /* the material's name, "" for none */
	char file[MESH_TEXTURE_PATH_MAX]; /* FILE: the path as the file writes it
					     ('\' made '/'), relative to its folder;
					     EMBEDDED: assimp's name ("*0") */
	char hint[16];                    /* EMBEDDED: assimp's achFormatHint ("png") */
	uint64_t size;                    /* EMBEDDED: bytes of data */
	unsigned char *data;              /* EMBEDDED: the image file's bytes, owned */
};

/* A file's materials in order of first use, each with its texture. */
struct mesh_materials {
	struct srt_material *materials;
	struct mesh_texture_ref *textures;
	size_t nmaterials;
};

#endif
