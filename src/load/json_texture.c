/* The scene file's textures and environment (docs/scene-format.md,
 * "textures", "environment"): named textures, a material's or the
 * environment's reference to one (a name, or a texture written in place),
 * each added through srt_scene_add_texture, which owns the value checks
 * and the decoding. Image paths are relative to the scene file's folder
 * (the loader's base_dir). */
#include <cJSON.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "load/json_internal.h"

static const char *const patterns[] = {
	[SRT_PATTERN_IMAGE] = "image", [SRT_PATTERN_CHECKER] = "checker",
	[SRT_PATTERN_GRID] = "grid",
};
static const char *const wraps[] = {
	[SRT_WRAP_REPEAT] = "repeat", [SRT_WRAP_CLAMP] = "clamp", [SRT_WRAP_MIRROR] = "mirror",
};
static const char *const texture_filters[] = {
	[SRT_TEXTURE_FOOTPRINT] = "footprint", [SRT_TEXTURE_BILINEAR] = "bilinear",
	[SRT_TEXTURE_NEAREST] = "nearest",
};

/* A pair [a, b] of finite numbers, or (scalar_ok) one number for both. */
static bool get_pair(struct loader *ld, const struct member *m, bool scalar_ok, double v[2])
{
	if (!m->node)
		return true;
	loader_push_member(ld, m);
	if (scalar_ok && cJSON_IsNumber(m->node)) {
		if (!loader_read_number(ld, m->node, &v[0]))
			return false;
		v[1] = v[0];
		loader_pop(ld);
		return true;
	}
	if (!cJSON_IsArray(m->node) || cJSON_GetArraySize(m->node) != 2)
		return loader_fail_type(ld, m->node, scalar_ok ? "a number or an array of 2 numbers"
							       : "an array of 2 numbers");
	size_t k = 0;
	for (const cJSON *e = m->node->child; e; e = e->next, k++) {
		loader_push_index(ld, k);
		if (!loader_read_number(ld, e, &v[k]))
			return false;
		loader_pop(ld);
	}
	loader_pop(ld);
	return true;
}

/* "uv": {"scale": [su, sv] or s, "rotate": degrees, "offset": [ou, ov]} */
static bool get_uv(struct loader *ld, const struct member *um, struct srt_uv_transform *uv)
{
	static const char *const keys[] = {"scale", "rotate", "offset"};
	enum { SCALE, ROTATE, OFFSET, NKEYS };
	struct member m[NKEYS];
	if (!um->node)
		return true;
	loader_push_member(ld, um);
	if (!loader_read_members(ld, um->node, "a uv transform", keys, NKEYS, m) ||
	    !get_pair(ld, &m[SCALE], true, uv->scale) ||
	    !loader_get_number(ld, &m[ROTATE], &uv->rotate_deg) ||
	    !get_pair(ld, &m[OFFSET], false, uv->offset))
		return false;
	loader_pop(ld);
	return true;
}

/* "dir/file" for a relative file and a base directory, else file. */
char *loader_resolve_path(const char *base_dir, const char *file)
{
	bool join = base_dir && base_dir[0] && file[0] != '/';
	size_t nb = join ? strlen(base_dir) : 0, nf = strlen(file);
	char *p = malloc(nb + nf + 2);
	if (!p)
		return NULL;
	if (join) {
		memcpy(p, base_dir, nb);
		if (p[nb - 1] != '/')
			p[nb++] = '/';
	}
	memcpy(p + nb, file, nf + 1);
	return p;
}

/* A texture object at the current path, added to the scene: its id. */
static bool read_texture(struct loader *ld, const cJSON *node, int *id)
{
	static const char *const keys[] = {"image", "pattern", "srgb", "wrap", "filter",
					   "color", "color2", "line_width", "uv", "fallback"};
	enum { IMAGE, PATTERN, SRGB, WRAP, FILTER, COLOR, COLOR2, LINE_WIDTH, UV, FALLBACK,
	       NKEYS };
	struct member m[NKEYS];
	struct srt_texture tex = srt_texture_default();
	int pattern = SRT_PATTERN_IMAGE, wrap = (int)tex.wrap, filter = (int)tex.filter;
	bool srgb = false;
	if (!loader_read_members(ld, node, "a texture", keys, NKEYS, m))
		return false;
	if (m[IMAGE].node && m[PATTERN].node) {
		loader_push_member(ld, &m[PATTERN]);
		return loader_fail(ld, true, SRT_ERR_INVALID,
				   "give either \"image\" (a file) or \"pattern\", not both");
	}
	if (!m[IMAGE].node && !m[PATTERN].node)
		return loader_fail(ld, false, SRT_ERR_INVALID,
				   "missing \"image\" (a file) or \"pattern\" (checker, grid), "
				   "which a texture needs");
	/* the pattern's names without "image", which is a key of its own */
	if (!loader_get_choice(ld, &m[PATTERN], "pattern", patterns + 1, 2, &pattern) ||
	    !loader_get_bool(ld, &m[SRGB], &srgb) ||
	    !loader_get_choice(ld, &m[WRAP], "wrap mode", wraps, 3, &wrap) ||
	    !loader_get_choice(ld, &m[FILTER], "texture filter", texture_filters, 3, &filter) ||
	    !loader_get_color(ld, &m[COLOR], &tex.color) ||
	    !loader_get_color(ld, &m[COLOR2], &tex.color2) ||
	    !loader_get_number(ld, &m[LINE_WIDTH], &tex.line_width) ||
	    !get_uv(ld, &m[UV], &tex.uv) || !loader_get_bool(ld, &m[FALLBACK], &tex.fallback))
		return false;
	tex.pattern = m[PATTERN].node ? (enum srt_pattern)(pattern + 1) : SRT_PATTERN_IMAGE;
	tex.srgb = m[SRGB].node ? srgb : -1;
	tex.wrap = (enum srt_wrap)wrap;
	tex.filter = (enum srt_texture_filter)filter;
	/* keys that mean nothing for what the texture is: refused, as a key
	 * of another object type is */
	static const int image_only[] = {SRGB, FALLBACK}, pattern_only[] = {COLOR2, LINE_WIDTH};
	const int *wrong = m[IMAGE].node ? pattern_only : image_only;
	for (int k = 0; k < 2; k++) {
		if (m[wrong[k]].node) {
			loader_push_member(ld, &m[wrong[k]]);
			return loader_fail(ld, true, SRT_ERR_INVALID, "is for %s, not %s",
					   m[IMAGE].node ? "a pattern" : "an image",
					   m[IMAGE].node ? "an image" : "a pattern");
		}
	}
	if (tex.pattern != SRT_PATTERN_GRID && m[LINE_WIDTH].node) {
		loader_push_member(ld, &m[LINE_WIDTH]);
		return loader_fail(ld, true, SRT_ERR_INVALID, "is for the grid pattern alone");
	}
	char *path = NULL;
	if (m[IMAGE].node) {
		loader_push_member(ld, &m[IMAGE]);
		if (!cJSON_IsString(m[IMAGE].node) || !m[IMAGE].node->valuestring[0])
			return loader_fail_type(ld, m[IMAGE].node, "a file name");
		path = loader_resolve_path(ld->base_dir, m[IMAGE].node->valuestring);
		if (!path)
			return loader_fail(ld, false, SRT_ERR_NOMEM, "out of memory");
		loader_pop(ld);
		tex.path = path;
	}
	struct srt_error e;
	*id = srt_scene_add_texture(ld->scene, &tex, &e);
	free(path);
	if (*id >= 0)
		return true;
	/* the library names its own fields (path, line_width, uv, ...);
	 * ours differ in name only for the file */
	if (!strcmp(e.field, "path") && m[IMAGE].node) {
		loader_push_member(ld, &m[IMAGE]);
		return loader_fail(ld, false, e.code, "%s", srt_error_detail(&e));
	}
	/* "uv_scale": uv.scale, located at it where the file gives it */
	if (!strncmp(e.field, "uv_", 3) && m[UV].node) {
		loader_push_member(ld, &m[UV]);
		const cJSON *sub = cJSON_GetObjectItemCaseSensitive(m[UV].node, e.field + 3);
		if (sub)
			loader_push_key(ld, e.field + 3, JSON_BY_KEY);
		return loader_fail(ld, false, e.code, "%s", srt_error_detail(&e));
	}
	return loader_fail_at_field(ld, &e, m, NKEYS);
}

bool loader_read_textures(struct loader *ld, const cJSON *node)
{
	if (!cJSON_IsObject(node))
		return loader_fail_type(ld, node, "an object of named textures");
	size_t n = (size_t)cJSON_GetArraySize(node), ord = 0;
	ld->textures = calloc(n ? n : 1, sizeof *ld->textures);
	if (!ld->textures)
		return loader_fail(ld, false, SRT_ERR_NOMEM, "out of memory");
	for (const cJSON *c = node->child; c; c = c->next, ord++) {
		for (size_t k = 0; k < ld->ntextures; k++) {
			if (!strcmp(ld->textures[k].name, c->string)) {
				int first = loader_line_of_member(ld, c->string, k);
				loader_push_key(ld, c->string, ord);
				return loader_fail(ld, true, SRT_ERR_INVALID,
						   "repeated texture name (first defined on line %d)",
						   first);
			}
		}
		loader_push_key(ld, c->string, ord);
		if (!c->string[0])
			return loader_fail(ld, true, SRT_ERR_INVALID,
					   "a texture name must not be empty");
		int id;
		if (!read_texture(ld, c, &id))
			return false;
		ld->textures[ld->ntextures++] = (struct named_material){c->string, id};
		loader_pop(ld);
	}
	return true;
}

bool loader_find_name(struct loader *ld, const cJSON *node, const struct named_material *list,
		      size_t n, const char *what, const char *section, int *index)
{
	const char *name = node->valuestring, *best = NULL;
	size_t best_d = SIZE_MAX, k;
	for (k = 0; k < n; k++) {
		if (!strcmp(list[k].name, name)) {
			*index = list[k].index;
			return true;
		}
		loader_consider(name, list[k].name, &best, &best_d);
	}
	char got[48], h[128] = "";
	if (best) {
		char shown[64];
		loader_quote_source(best, strlen(best), shown, sizeof shown);
		snprintf(h, sizeof h, " (did you mean \"%s\"?)", shown);
	} else if (!n) {
		snprintf(h, sizeof h, " (\"%s\" defines none)", section);
	}
	return loader_fail(ld, false, SRT_ERR_INVALID, "unknown %s %s%s", what,
			   loader_describe(ld, node, got, sizeof got), h);
}

bool loader_get_texture_ref(struct loader *ld, const struct member *m, int *id)
{
	if (!m->node)
		return true;
	loader_push_member(ld, m);
	if (cJSON_IsObject(m->node)) {
		if (!read_texture(ld, m->node, id))
			return false;
	} else if (cJSON_IsString(m->node)) {
		if (!loader_find_name(ld, m->node, ld->textures, ld->ntextures, "texture",
				      "textures", id))
			return false;
	} else {
		return loader_fail_type(ld, m->node, "a texture name or a texture object");
	}
	loader_pop(ld);
	return true;
}

bool loader_read_environment(struct loader *ld, const cJSON *node)
{
	static const char *const keys[] = {"texture", "rotate", "intensity"};
	enum { TEXTURE, ROTATE, INTENSITY, NKEYS };
	struct member m[NKEYS];
	struct srt_environment env = {.texture = 0, .intensity = 1};
	if (!loader_read_members(ld, node, "the environment", keys, NKEYS, m) ||
	    !loader_require(ld, &m[TEXTURE], "the environment") ||
	    !loader_get_texture_ref(ld, &m[TEXTURE], &env.texture) ||
	    !loader_get_vec3(ld, &m[ROTATE], &env.rotate_deg) ||
	    !loader_get_range(ld, &m[INTENSITY], 0, false, INFINITY, false, &env.intensity))
		return false;
	struct srt_error e;
	if (!srt_scene_set_environment(ld->scene, &env, &e))
		return loader_fail_at_field(ld, &e, m, NKEYS);
	return true;
}
