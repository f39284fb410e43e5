/* The texture cache (load/texture_cache.h): a short list, searched
 * linearly (a scene holds a handful of images, and the search happens
 * once a texture, never while rendering). */
#define _XOPEN_SOURCE 700 /* realpath (X/Open, not base POSIX) */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "load/image_file.h"
#include "load/texture_cache.h"
#include "shade/texture.h"

struct cache_entry {
	char *key;   /* the canonical path, or the name of bytes in memory */
	bool memory;
	int srgb;    /* as asked for */
	struct texture_pixels *px;
};

struct texture_cache {
	struct cache_entry *entries;
	size_t n, cap;
	size_t decodes;
};

struct texture_cache *texture_cache_create(struct srt_error *err)
{
	struct texture_cache *c = calloc(1, sizeof *c);
	if (!c)
		error_fail(err, SRT_ERR_NOMEM, "out of memory for the texture cache");
	return c;
}

void texture_cache_destroy(struct texture_cache *c)
{
	if (!c)
		return;
	for (size_t i = 0; i < c->n; i++) {
		free(c->entries[i].key);
		texture_pixels_destroy(c->entries[i].px);
	}
	free(c->entries);
	free(c);
}

static const struct texture_pixels *find(const struct texture_cache *c, const char *key,
					 bool memory, int srgb)
{
	for (size_t i = 0; i < c->n; i++)
		if (c->entries[i].memory == memory && c->entries[i].srgb == srgb &&
		    !strcmp(c->entries[i].key, key))
			return c->entries[i].px;
	return NULL;
}

/* Decodes (bytes NULL: the file path), builds the pyramid and keeps it
 * under key. */
static const struct texture_pixels *decode(struct texture_cache *c, const char *path,
					   const void *bytes, size_t n, const char *key,
					   bool memory, int srgb, struct srt_error *err)
{
	if (c->n == c->cap) {
		size_t nc = c->cap ? c->cap * 2 : 8;
		struct cache_entry *e = nc < SIZE_MAX / sizeof *e
						? realloc(c->entries, nc * sizeof *e)
						: NULL;
		if (!e) {
			error_fail(err, SRT_ERR_NOMEM, "%s: out of memory for the texture cache",
				   path);
			return NULL;
		}
		c->entries = e;
		c->cap = nc;
	}
	char *k = strdup(key);
	if (!k) {
		error_fail(err, SRT_ERR_NOMEM, "%s: out of memory", path);
		return NULL;
	}
	struct image_rgb im;
	c->decodes++;
	bool ok = bytes ? image_decode_memory(bytes, n, path, srgb, &im, err)
			: image_decode_file(path, srgb, &im, err);
	struct texture_pixels *px = ok ? texture_pixels_create(im.rgb, im.w, im.h, err) : NULL;
	if (!px) {
		if (ok)
			error_prefix(err, "%s: ", path);
		free(k);
		return NULL;
	}
	c->entries[c->n++] = (struct cache_entry){.key = k, .memory = memory, .srgb = srgb,
						  .px = px};
	return px;
}

const struct texture_pixels *texture_cache_file(struct texture_cache *c, const char *path,
						int srgb, struct srt_error *err)
{
	/* the same file by any name: its canonical path. A path that has
	 * none (a missing file) is decoded under its own, to fail there
	 * with the file checks' message. */
	char *canon = realpath(path, NULL);
	const char *key = canon ? canon : path;
	const struct texture_pixels *px = find(c, key, false, srgb);
	if (!px)
		px = decode(c, path, NULL, 0, key, false, srgb, err);
	free(canon);
	return px;
}

const struct texture_pixels *texture_cache_memory(struct texture_cache *c, const void *bytes,
						  size_t n, const char *name, int srgb,
						  struct srt_error *err)
{
	const struct texture_pixels *px = find(c, name, true, srgb);
	return px ? px : decode(c, name, bytes, n, name, true, srgb, err);
}

size_t texture_cache_decodes(const struct texture_cache *c)
{
	return c ? c->decodes : 0;
}
