/* Image textures from files and from bytes in memory (srt_scene_add_texture,
 * scene_add_texture_memory): the pixels from the scene's cache, decoded
 * (load/image_file.h, in a child process) only the first time a file or
 * image is named; an image that cannot be read fails, or with the
 * texture's fallback becomes the visible stand-in and a warning. The
 * scene model keeps the result (scene/scene_texture.c). */
#define _XOPEN_SOURCE 700 /* realpath (X/Open, not base POSIX) */
#include <stdlib.h>

#include "core/error.h"
#include "load/image_file.h"
#include "load/texture_file.h"
#include "scene/scene_impl.h"
#include "shade/texture.h"
#include "shade/texture_cache.h"

static struct texture_cache *cache_of(struct srt_scene *s, struct srt_error *err)
{
	if (!s->texture_cache)
		s->texture_cache = texture_cache_create(err);
	return s->texture_cache;
}

/* Decodes (bytes NULL: the file path), builds the pyramid and keeps it in
 * the cache under key. */
static const struct texture_pixels *decode(struct texture_cache *c, const char *path,
					   const void *bytes, size_t n, const char *key,
					   bool memory, int srgb, struct srt_error *err)
{
	struct image_rgb im;
	bool ok = bytes ? image_decode_memory(bytes, n, path, srgb, &im, err)
			: image_decode_file(path, srgb, &im, err);
	struct texture_pixels *px = ok ? texture_pixels_create(im.rgb, im.w, im.h, err) : NULL;
	if (!px) {
		if (ok)
			error_prefix(err, "%s: ", path);
		return NULL;
	}
	return texture_cache_keep(c, key, memory, srgb, px, path, err) ? px : NULL;
}

/* The pixels of the image file path: the same file by any name is known
 * by its canonical path. A path that has none (a missing file) is decoded
 * under its own, to fail there with the file checks' message. */
static const struct texture_pixels *file_pixels(struct texture_cache *c, const char *path,
						int srgb, struct srt_error *err)
{
	char *canon = realpath(path, NULL);
	const char *key = canon ? canon : path;
	const struct texture_pixels *px = texture_cache_find(c, key, false, srgb);
	if (!px)
		px = decode(c, path, NULL, 0, key, false, srgb, err);
	free(canon);
	return px;
}

/* An image texture: the pixels (bytes NULL: the file tex->path; else the
 * n bytes, known by name), or the fallback. */
static int add_image(struct srt_scene *s, const struct srt_texture *tex, const void *bytes,
		     size_t n, const char *name, struct srt_error *err)
{
	struct texture_cache *cache = cache_of(s, err);
	if (!cache)
		return -1;
	struct srt_error why = {0};
	const struct texture_pixels *px;
	if (!bytes)
		px = file_pixels(cache, tex->path, tex->srgb, &why);
	else if (!(px = texture_cache_find(cache, name, true, tex->srgb)))
		px = decode(cache, name, bytes, n, name, true, tex->srgb, &why);
	if (px)
		return scene_append_texture(s, texture_create(tex, px, err), err);
	if (!tex->fallback || why.code == SRT_ERR_NOMEM) {
		if (err)
			*err = why;
		return -1;
	}
	if (!scene_add_image_warning(s, name, &why, err))
		return -1;
	return scene_append_texture(s, texture_create_fallback(tex, err), err);
}

int srt_scene_add_texture(struct srt_scene *s, const struct srt_texture *tex,
			  struct srt_error *err)
{
	if (!scene_texture_desc_valid(tex, err))
		return -1;
	if (tex->pattern == SRT_PATTERN_IMAGE)
		return add_image(s, tex, NULL, 0, tex->path, err);
	return scene_append_texture(s, texture_create(tex, NULL, err), err);
}

int scene_add_texture_memory(struct srt_scene *s, const struct srt_texture *tex,
			     const void *bytes, size_t n, const char *name,
			     struct srt_error *err)
{
	struct srt_texture t = *tex;
	t.pattern = SRT_PATTERN_IMAGE;
	t.path = name && name[0] ? name : "(image in memory)";
	if (!scene_texture_desc_valid(&t, err))
		return -1;
	if (!bytes)
		n = 0;
	return add_image(s, &t, bytes ? bytes : "", n, t.path, err);
}
