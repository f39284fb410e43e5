/* The scene's textures as the scene model keeps them: checking a
 * texture's description, the list of textures by id, the fallbacks'
 * warnings, and freeing it all with the cache. Textures are made from
 * files by the loader (load/texture_file.c) and calibration targets by
 * scene/target.c; neither is called from here. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "scene/scene_impl.h"
#include "shade/texture.h"
#include "shade/texture_cache.h"

struct srt_texture srt_texture_default(void)
{
	return (struct srt_texture){
		.pattern = SRT_PATTERN_IMAGE,
		.path = NULL,
		.srgb = -1,
		.wrap = SRT_WRAP_REPEAT,
		.filter = SRT_TEXTURE_FOOTPRINT,
		.color = {1, 1, 1},
		.color2 = {0, 0, 0},
		.line_width = 0.05,
		.uv = {.scale = {1, 1}, .rotate_deg = 0, .offset = {0, 0}},
		.fallback = false,
	};
}

bool scene_room_for(void **arr, size_t *cap, size_t n, size_t elem)
{
	if (n < *cap)
		return true;
	size_t nc = *cap ? *cap * 2 : 8;
	if (nc > SIZE_MAX / elem || n >= INT32_MAX)
		return false;
	void *p = realloc(*arr, nc * elem);
	if (!p)
		return false;
	*arr = p;
	*cap = nc;
	return true;
}

bool scene_color_ok(struct srt_color c)
{
	return isfinite(c.r) && isfinite(c.g) && isfinite(c.b) && c.r >= 0 && c.g >= 0 &&
	       c.b >= 0;
}

bool scene_texture_desc_valid(const struct srt_texture *t, struct srt_error *err)
{
	if (t->pattern != SRT_PATTERN_IMAGE && t->pattern != SRT_PATTERN_CHECKER &&
	    t->pattern != SRT_PATTERN_GRID)
		return error_fail_field(err, SRT_ERR_INVALID, "pattern", "unknown value %d",
					(int)t->pattern);
	if (t->pattern == SRT_PATTERN_IMAGE && (!t->path || !t->path[0]))
		return error_fail_field(err, SRT_ERR_INVALID, "path",
					"an image texture needs a file");
	if (t->srgb < -1 || t->srgb > 1)
		return error_fail_field(err, SRT_ERR_INVALID, "srgb",
					"must be -1 (by the file), 0 or 1, got %d", t->srgb);
	if (t->wrap != SRT_WRAP_REPEAT && t->wrap != SRT_WRAP_CLAMP && t->wrap != SRT_WRAP_MIRROR)
		return error_fail_field(err, SRT_ERR_INVALID, "wrap", "unknown value %d",
					(int)t->wrap);
	if (t->filter != SRT_TEXTURE_FOOTPRINT && t->filter != SRT_TEXTURE_BILINEAR &&
	    t->filter != SRT_TEXTURE_NEAREST)
		return error_fail_field(err, SRT_ERR_INVALID, "filter", "unknown value %d",
					(int)t->filter);
	if (!scene_color_ok(t->color))
		return error_fail_field(err, SRT_ERR_INVALID, "color", "must be finite and >= 0");
	if (!scene_color_ok(t->color2))
		return error_fail_field(err, SRT_ERR_INVALID, "color2", "must be finite and >= 0");
	if (!(t->line_width > 0 && t->line_width < 1))
		return error_fail_field(err, SRT_ERR_INVALID, "line_width",
					"must be in (0, 1), got %g", t->line_width);
	const struct srt_uv_transform *x = &t->uv;
	if (!isfinite(x->scale[0]) || !isfinite(x->scale[1]) || x->scale[0] == 0 ||
	    x->scale[1] == 0 || fabs(x->scale[0]) > SRT_MAX_COORD ||
	    fabs(x->scale[1]) > SRT_MAX_COORD)
		return error_fail_field(err, SRT_ERR_INVALID, "uv_scale",
					"must be finite and non-zero (the transform must be "
					"invertible), got [%g, %g]", x->scale[0], x->scale[1]);
	if (!isfinite(x->rotate_deg))
		return error_fail_field(err, SRT_ERR_INVALID, "uv_rotate", "must be finite");
	if (!isfinite(x->offset[0]) || !isfinite(x->offset[1]) ||
	    fabs(x->offset[0]) > SRT_MAX_COORD || fabs(x->offset[1]) > SRT_MAX_COORD)
		return error_fail_field(err, SRT_ERR_INVALID, "uv_offset",
					"must be finite, within +-%g", SRT_MAX_COORD);
	return true;
}

int scene_append_texture(struct srt_scene *s, struct texture *tx, struct srt_error *err)
{
	if (!tx)
		return -1;
	if (!scene_room_for((void **)&s->textures, &s->cap_textures, s->ntextures,
		      sizeof *s->textures)) {
		texture_destroy(tx);
		error_fail(err, SRT_ERR_NOMEM, "out of memory adding a texture");
		return -1;
	}
	s->textures[s->ntextures++] = tx;
	s->committed = false;
	return (int)s->ntextures;
}

/* "PATH: cannot read the image (REASON); a magenta and black checker
 * stands in", REASON the loader's message without its leading "PATH: ". */
bool scene_add_image_warning(struct srt_scene *s, const char *path, const struct srt_error *why,
			struct srt_error *err)
{
	const char *reason = why->message;
	size_t n = strlen(path);
	if (!strncmp(reason, path, n) && reason[n] == ':' && reason[n + 1] == ' ')
		reason += n + 2;
	const char *fmt = "%s: cannot read the image (%s); a magenta and black checker stands in";
	int len = snprintf(NULL, 0, fmt, path, reason);
	char *w = len >= 0 ? malloc((size_t)len + 1) : NULL;
	if (!w || !scene_room_for((void **)&s->warnings, &s->cap_warnings, s->nwarnings,
			    sizeof *s->warnings)) {
		free(w);
		return error_fail(err, SRT_ERR_NOMEM, "out of memory for a warning");
	}
	snprintf(w, (size_t)len + 1, fmt, path, reason);
	s->warnings[s->nwarnings++] = w;
	return true;
}

size_t srt_scene_texture_count(const struct srt_scene *s)
{
	return s->ntextures;
}

size_t srt_scene_warning_count(const struct srt_scene *s)
{
	return s->nwarnings;
}

const char *srt_scene_warning(const struct srt_scene *s, size_t i)
{
	return i < s->nwarnings ? s->warnings[i] : NULL;
}

void scene_textures_free(struct srt_scene *s)
{
	for (size_t i = 0; i < s->ntextures; i++)
		texture_destroy(s->textures[i]);
	free(s->textures);
	texture_cache_destroy(s->texture_cache);
	for (size_t i = 0; i < s->nwarnings; i++)
		free(s->warnings[i]);
	free(s->warnings);
	free(s->targets);
}
