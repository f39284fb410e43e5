/* The scene's texture cache: a file's (or an embedded image's) decoded
 * pixels and mip-maps, kept once however many textures use them. Files
 * are known by their canonical path (realpath) and the sRGB choice asked
 * for, images in memory by their name and that choice. The image is
 * decoded in a child process (load/image_file.h). */
#ifndef SRT_LOAD_TEXTURE_CACHE_H
#define SRT_LOAD_TEXTURE_CACHE_H

#include <stddef.h>

#include "sewerrt/sewerrt.h"

struct texture_cache;
struct texture_pixels;

struct texture_cache *texture_cache_create(struct srt_error *err);
void texture_cache_destroy(struct texture_cache *cache);

/* The pixels of the image file path, decoded on first use (srgb: -1 by
 * the file, 0 linear, 1 sRGB); NULL with err naming the file. They live
 * as long as the cache. */
const struct texture_pixels *texture_cache_file(struct texture_cache *cache, const char *path,
						int srgb, struct srt_error *err);
/* The same for n bytes of an encoded image in memory, known by name. */
const struct texture_pixels *texture_cache_memory(struct texture_cache *cache,
						  const void *bytes, size_t n, const char *name,
						  int srgb, struct srt_error *err);

/* How many images the cache has decoded (for the tests). */
size_t texture_cache_decodes(const struct texture_cache *cache);

#endif
