#include <stdlib.h>

#include "core/error.h"
#include "load/texture_cache.h"

struct texture_cache {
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
	free(c);
}

const struct texture_pixels *texture_cache_file(struct texture_cache *c, const char *path,
						int srgb, struct srt_error *err)
{
	(void)c;
	(void)srgb;
	error_fail(err, SRT_ERR_IO, "%s: image files come in the next increment", path);
	return NULL;
}

const struct texture_pixels *texture_cache_memory(struct texture_cache *c, const void *bytes,
						  size_t n, const char *name, int srgb,
						  struct srt_error *err)
{
	(void)c;
	(void)bytes;
	(void)n;
	(void)srgb;
	error_fail(err, SRT_ERR_IO, "%s: image files come in the next increment", name);
	return NULL;
}

size_t texture_cache_decodes(const struct texture_cache *c)
{
	return c ? c->decodes : 0;
}
