/* Image textures from bytes in memory, beside srt_scene_add_texture's
 * files (load/texture_file.c). */
#ifndef SRT_LOAD_TEXTURE_FILE_H
#define SRT_LOAD_TEXTURE_FILE_H

#include <stddef.h>

#include "sewerrt/sewerrt.h"

/* An image texture decoded from bytes in memory (a glTF file's embedded
 * image): as srt_scene_add_texture with tex->path replaced by the bytes;
 * name labels messages and identifies the image in the texture cache
 * (the same name, the same pixels: "model.glb#image0"). */
int scene_add_texture_memory(struct srt_scene *scene, const struct srt_texture *tex,
			     const void *bytes, size_t n, const char *name,
			     struct srt_error *err);

#endif
