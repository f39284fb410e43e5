/* The scene's textures: checking a texture's description, adding it (an
 * image through the scene's texture cache, decoded once a file), the
 * fallbacks' warnings, and calibration targets (a board printed with a
 * checkerboard whose inner corners are known exactly). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "load/texture_cache.h"
#include "math/transform.h"
#include "scene/scene_impl.h"
#include "shade/texture.h"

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

/* Grows *arr (of elements of size elem) to hold n + 1. */
static bool room_for(void **arr, size_t *cap, size_t n, size_t elem)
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

static bool color_ok(struct srt_color c)
{
	return isfinite(c.r) && isfinite(c.g) && isfinite(c.b) && c.r >= 0 && c.g >= 0 &&
	       c.b >= 0;
}

static bool texture_desc_valid(const struct srt_texture *t, struct srt_error *err)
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
	if (!color_ok(t->color))
		return error_fail_field(err, SRT_ERR_INVALID, "color", "must be finite and >= 0");
	if (!color_ok(t->color2))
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

/* Appends tx (taking it; destroyed on failure) as the next id. */
static int append_texture(struct srt_scene *s, struct texture *tx, struct srt_error *err)
{
	if (!tx)
		return -1;
	if (!room_for((void **)&s->textures, &s->cap_textures, s->ntextures,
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
static bool add_warning(struct srt_scene *s, const char *path, const struct srt_error *why,
			struct srt_error *err)
{
	const char *reason = why->message;
	size_t n = strlen(path);
	if (!strncmp(reason, path, n) && reason[n] == ':' && reason[n + 1] == ' ')
		reason += n + 2;
	const char *fmt = "%s: cannot read the image (%s); a magenta and black checker stands in";
	int len = snprintf(NULL, 0, fmt, path, reason);
	char *w = len >= 0 ? malloc((size_t)len + 1) : NULL;
	if (!w || !room_for((void **)&s->warnings, &s->cap_warnings, s->nwarnings,
			    sizeof *s->warnings)) {
		free(w);
		return error_fail(err, SRT_ERR_NOMEM, "out of memory for a warning");
	}
	snprintf(w, (size_t)len + 1, fmt, path, reason);
	s->warnings[s->nwarnings++] = w;
	return true;
}

static struct texture_cache *cache_of(struct srt_scene *s, struct srt_error *err)
{
	if (!s->texture_cache)
		s->texture_cache = texture_cache_create(err);
	return s->texture_cache;
}

/* An image texture: the pixels from the cache (bytes NULL: the file
 * tex->path; else the n bytes, known by name), or the fallback. */
static int add_image(struct srt_scene *s, const struct srt_texture *tex, const void *bytes,
		     size_t n, const char *name, struct srt_error *err)
{
	struct texture_cache *cache = cache_of(s, err);
	if (!cache)
		return -1;
	struct srt_error why = {0};
	const struct texture_pixels *px =
		bytes ? texture_cache_memory(cache, bytes, n, name, tex->srgb, &why)
		      : texture_cache_file(cache, tex->path, tex->srgb, &why);
	if (px)
		return append_texture(s, texture_create(tex, px, err), err);
	if (!tex->fallback || why.code == SRT_ERR_NOMEM) {
		if (err)
			*err = why;
		return -1;
	}
	if (!add_warning(s, name, &why, err))
		return -1;
	return append_texture(s, texture_create_fallback(tex, err), err);
}

int srt_scene_add_texture(struct srt_scene *s, const struct srt_texture *tex,
			  struct srt_error *err)
{
	if (!texture_desc_valid(tex, err))
		return -1;
	if (tex->pattern == SRT_PATTERN_IMAGE)
		return add_image(s, tex, NULL, 0, tex->path, err);
	return append_texture(s, texture_create(tex, NULL, err), err);
}

int scene_add_texture_memory(struct srt_scene *s, const struct srt_texture *tex,
			     const void *bytes, size_t n, const char *name,
			     struct srt_error *err)
{
	struct srt_texture t = *tex;
	t.pattern = SRT_PATTERN_IMAGE;
	t.path = name && name[0] ? name : "(image in memory)";
	if (!texture_desc_valid(&t, err))
		return -1;
	if (!bytes)
		n = 0;
	return add_image(s, &t, bytes ? bytes : "", n, t.path, err);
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

/* ---- calibration targets -------------------------------------------- */

static double target_width(const struct srt_target *t)
{
	return t->cols * t->square + 2 * t->margin;
}

static double target_depth(const struct srt_target *t)
{
	return t->rows * t->square + 2 * t->margin;
}

static bool target_valid(const struct srt_scene *s, const struct srt_target *t,
			 struct srt_error *err)
{
	if (t->rows < 2 || t->rows > 100000)
		return error_fail_field(err, SRT_ERR_INVALID, "rows",
					"must be in [2, 100000], got %d", t->rows);
	if (t->cols < 2 || t->cols > 100000)
		return error_fail_field(err, SRT_ERR_INVALID, "cols",
					"must be in [2, 100000], got %d", t->cols);
	if (!isfinite(t->square) || t->square <= 0 || t->square > SRT_MAX_COORD / 1e6)
		return error_fail_field(err, SRT_ERR_INVALID, "square",
					"must be a finite number > 0, got %g", t->square);
	if (!isfinite(t->margin) || t->margin < 0 || t->margin > SRT_MAX_COORD / 4)
		return error_fail_field(err, SRT_ERR_INVALID, "margin",
					"must be a finite number >= 0, got %g", t->margin);
	if (!color_ok(t->dark))
		return error_fail_field(err, SRT_ERR_INVALID, "dark", "must be finite and >= 0");
	if (!color_ok(t->light))
		return error_fail_field(err, SRT_ERR_INVALID, "light", "must be finite and >= 0");
	if (t->material < -1 || (t->material >= 0 && (size_t)t->material >= s->nmaterials))
		return error_fail_field(err, SRT_ERR_INVALID, "material",
					"index %d does not exist", t->material);
	return true;
}

int srt_scene_add_target(struct srt_scene *s, const struct srt_target *target,
			 const struct srt_pivot *pivot, struct srt_error *err)
{
	if (!target_valid(s, target, err))
		return -1;
	struct srt_pivot pv = pivot ? *pivot : srt_pivot_identity();
	if (!pivot_valid(&pv, err))
		return -1;
	if (!room_for((void **)&s->targets, &s->cap_targets, s->ntargets, sizeof *s->targets))
		return error_fail(err, SRT_ERR_NOMEM, "out of memory adding a target"), -1;
	/* all or nothing: the texture, the material and the board, or none */
	size_t ntex = s->ntextures, nmat = s->nmaterials;
	int id = append_texture(s, texture_create_target(target, err), err);
	if (id < 0)
		return -1;
	struct srt_material m = target->material >= 0 ? s->materials[target->material]
						      : srt_material_default();
	if (target->material < 0) {
		m.ambient = 0.1;
		m.diffuse = 0.9;
		m.specular = 0;
	}
	/* the print's colours are the texture's, the material's white */
	m.color = (struct srt_color){1, 1, 1};
	m.texture = id;
	int mat = srt_scene_add_material(s, &m, err);
	int obj = mat < 0 ? -1
			  : srt_scene_add_board(s, target_width(target), target_depth(target),
						mat, &pv, err);
	if (obj < 0) {
		s->nmaterials = nmat;
		while (s->ntextures > ntex)
			texture_destroy(s->textures[--s->ntextures]);
		return -1;
	}
	s->targets[s->ntargets++] = (struct scene_target){.object = obj, .target = *target};
	return obj;
}

size_t srt_scene_target_corners(const struct srt_scene *s, int object,
				struct srt_vec3 *corners, size_t max)
{
	const struct scene_target *st = NULL;
	for (size_t i = 0; i < s->ntargets; i++)
		if (s->targets[i].object == object)
			st = &s->targets[i];
	if (!st || object < 0 || (size_t)object >= s->nobjects)
		return 0;
	const struct srt_target *t = &st->target;
	struct transform xf;
	transform_from_pivot(&xf, &s->objects[object].pivot);
	double w = target_width(t), d = target_depth(t);
	size_t count = (size_t)(t->rows - 1) * (size_t)(t->cols - 1), k = 0;
	/* corner (i, j): i squares along +z, j along +x from the squares'
	 * corner at local (-x, -z), row by row */
	for (int i = 1; i < t->rows && corners; i++)
		for (int j = 1; j < t->cols; j++, k++) {
			if (k >= max)
				return count;
			struct vec3 p = v3(-w / 2 + t->margin + j * t->square, 0,
					   -d / 2 + t->margin + i * t->square);
			struct vec3 q = transform_point(&xf, p);
			corners[k] = (struct srt_vec3){q.x, q.y, q.z};
		}
	return count;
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
