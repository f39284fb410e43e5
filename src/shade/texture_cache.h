/* The scene's texture cache: a file's (or an embedded image's) decoded
 * pixels and mip-maps, kept once however many textures use them. Files
 * are known by their canonical path and the sRGB choice asked for, images
 * in memory by their name and that choice. The cache only keeps what it
 * is given: decoding is the loader's (load/texture_file.c), so that the
 * scene, which owns the cache, never calls up into the readers. */
#ifndef SRT_SHADE_TEXTURE_CACHE_H
#define SRT_SHADE_TEXTURE_CACHE_H

#include <stdbool.h>
#include <stddef.h>

#include "sewerrt/sewerrt.h"

struct texture_cache;
struct texture_pixels;

struct texture_cache *texture_cache_create(struct srt_error *err);
/* Frees the cache and every pyramid it keeps. */
void texture_cache_destroy(struct texture_cache *cache);

/* The pixels kept under key (a canonical path, or with memory the name
 * of an image in memory) for srgb (-1 by the file, 0 linear, 1 sRGB);
 * NULL when there are none. */
const struct texture_pixels *texture_cache_find(const struct texture_cache *cache,
						const char *key, bool memory, int srgb);
/* Keeps px (taking it: destroyed on failure too) under key. False with
 * err set (naming label) when out of memory. */
bool texture_cache_keep(struct texture_cache *cache, const char *key, bool memory, int srgb,
			struct texture_pixels *px, const char *label, struct srt_error *err);

/* How many images the cache has been given (decoded), for the tests. */
size_t texture_cache_decodes(const struct texture_cache *cache);

#endif
