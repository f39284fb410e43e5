/* Calibration targets: a board printed with a checkerboard whose inner
 * corners are known exactly (srt_scene_add_target), the corners' world
 * positions, and what a target was made from (srt_scene_target), for
 * callers that describe it (the program's --corners and --target-yaml):
 * its rows and columns cannot be told from its corners alone when one of
 * them is 2 (a single line of corners). */
#include <math.h>

#include "core/error.h"
#include "math/transform.h"
#include "scene/scene_impl.h"
#include "shade/texture.h"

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
	if (t->rows < 2 || t->rows > SRT_TARGET_MAX_SQUARES)
		return error_fail_field(err, SRT_ERR_INVALID, "rows",
					"must be in [2, %d], got %d", SRT_TARGET_MAX_SQUARES, t->rows);
	if (t->cols < 2 || t->cols > SRT_TARGET_MAX_SQUARES)
		return error_fail_field(err, SRT_ERR_INVALID, "cols",
					"must be in [2, %d], got %d", SRT_TARGET_MAX_SQUARES, t->cols);
	if (!isfinite(t->square) || t->square <= 0 || t->square > SRT_MAX_COORD / 1e6)
		return error_fail_field(err, SRT_ERR_INVALID, "square",
					"must be a finite number > 0, got %g", t->square);
	if (!isfinite(t->margin) || t->margin < 0 || t->margin > SRT_MAX_COORD / 4)
		return error_fail_field(err, SRT_ERR_INVALID, "margin",
					"must be a finite number >= 0, got %g", t->margin);
	if (!scene_color_ok(t->dark))
		return error_fail_field(err, SRT_ERR_INVALID, "dark", "must be finite and >= 0");
	if (!scene_color_ok(t->light))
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
	if (!scene_room_for((void **)&s->targets, &s->cap_targets, s->ntargets, sizeof *s->targets))
		return error_fail(err, SRT_ERR_NOMEM, "out of memory adding a target"), -1;
	/* all or nothing: the texture, the material and the board, or none */
	size_t ntex = s->ntextures, nmat = s->nmaterials;
	int id = scene_append_texture(s, texture_create_target(target, err), err);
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

bool srt_scene_target(const struct srt_scene *s, int object, struct srt_target *target)
{
	for (size_t i = s ? s->ntargets : 0; i-- > 0;) {
		if (s->targets[i].object == object) {
			if (target)
				*target = s->targets[i].target;
			return true;
		}
	}
	return false;
}
