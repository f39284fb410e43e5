/* The texture cache (shade/texture_cache.h): a short list, searched
 * linearly (a scene holds a handful of images, and the search happens
 * once a texture, never while rendering). */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "shade/texture.h"
#include "shade/texture_cache.h"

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

const struct texture_pixels *texture_cache_find(const struct texture_cache *c, const char *key,
						bool memory, int srgb)
{
	for (size_t i = 0; i < c->n; i++)
		if (c->entries[i].memory == memory && c->entries[i].srgb == srgb &&
		    !strcmp(c->entries[i].key, key))
			return c->entries[i].px;
	return NULL;
}

bool texture_cache_keep(struct texture_cache *c, const char *key, bool memory, int srgb,
			struct texture_pixels *px, const char *label, struct srt_error *err)
{
	c->decodes++;
	if (c->n == c->cap) {
		size_t nc = c->cap ? c->cap * 2 : 8;
		struct cache_entry *e = nc < SIZE_MAX / sizeof *e
						? realloc(c->entries, nc * sizeof *e)
						: NULL;
		if (!e) {
			texture_pixels_destroy(px);
			return error_fail(err, SRT_ERR_NOMEM,
					  "%s: out of memory for the texture cache", label);
		}
		c->entries = e;
		c->cap = nc;
	}
	char *k = strdup(key);
	if (!k) {
		texture_pixels_destroy(px);
		return error_fail(err, SRT_ERR_NOMEM, "%s: out of memory", label);
	}
	c->entries[c->n++] = (struct cache_entry){.key = k, .memory = memory, .srgb = srgb,
						  .px = px};
	return true;
}

size_t texture_cache_decodes(const struct texture_cache *c)
{
	return c ? c->decodes : 0;
}
