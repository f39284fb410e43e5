/* The scene file's values, each read at the current path with its
 * located error: numbers, ranges, integers, vectors, colours, choices,
 * booleans, seeds, rigid poses; the get_* read an optional member
 * (absent: *out keeps its default). Shared by the schema walk
 * (scene_json.c) and the camera (json_camera.c). */
#include <cJSON.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "load/json_internal.h"

bool loader_read_number(struct loader *ld, const cJSON *node, double *out)
{
	char got[48];
	if (!cJSON_IsNumber(node))
		return loader_fail_type(ld, node, "a number");
	if (!isfinite(node->valuedouble))
		return loader_fail(ld, false, SRT_ERR_INVALID, "must be a finite number, got %s",
				   loader_describe(ld, node, got, sizeof got));
	*out = node->valuedouble;
	return true;
}

bool loader_read_int(struct loader *ld, const cJSON *node, int lo, int hi, int *out)
{
	char got[48];
	double v;
	if (!cJSON_IsNumber(node))
		return loader_fail_type(ld, node, "an integer");
	v = node->valuedouble;
	if (!(v >= lo && v <= hi && v == floor(v)))
		return loader_fail(ld, false, SRT_ERR_INVALID,
				   "must be an integer from %d to %d, got %s", lo, hi,
				   loader_describe(ld, node, got, sizeof got));
	*out = (int)v;
	return true;
}

/* lo < v (lo_open) or lo <= v, and v < hi (hi_open) or v <= hi. */
bool loader_read_range(struct loader *ld, const cJSON *node, double lo, bool lo_open,
		       double hi, bool hi_open, double *out)
{
	char got[48], range[64];
	double v;
	if (!loader_read_number(ld, node, &v))
		return false;
	if ((lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi)) {
		*out = v;
		return true;
	}
	int w = snprintf(range, sizeof range, "%s %g", lo_open ? ">" : ">=", lo);
	if (!isinf(hi) && w > 0 && (size_t)w < sizeof range)
		snprintf(range + w, sizeof range - (size_t)w, " and %s %g",
			 hi_open ? "<" : "<=", hi);
	return loader_fail(ld, false, SRT_ERR_INVALID, "must be a finite number %s, got %s",
			   range, loader_describe(ld, node, got, sizeof got));
}

bool loader_read_triple(struct loader *ld, const cJSON *node, double v[3],
			const char *expected, bool non_negative)
{
	if (!cJSON_IsArray(node) || cJSON_GetArraySize(node) != 3)
		return loader_fail_type(ld, node, expected);
	size_t k = 0;
	for (const cJSON *e = node->child; e; e = e->next, k++) {
		loader_push_index(ld, k);
		bool ok = non_negative ? loader_read_range(ld, e, 0, false, INFINITY, false, &v[k])
				       : loader_read_number(ld, e, &v[k]);
		if (!ok)
			return false;
		loader_pop(ld);
	}
	return true;
}

bool loader_read_vec3(struct loader *ld, const cJSON *node, struct srt_vec3 *out)
{
	double v[3];
	if (!loader_read_triple(ld, node, v, "an array of 3 numbers [x, y, z]", false))
		return false;
	*out = (struct srt_vec3){v[0], v[1], v[2]};
	return true;
}

bool loader_read_color(struct loader *ld, const cJSON *node, struct srt_color *out)
{
	double v[3];
	if (!loader_read_triple(ld, node, v, "an array of 3 numbers [r, g, b]", true))
		return false;
	*out = (struct srt_color){v[0], v[1], v[2]};
	return true;
}

/* A string that must be one of names; *out gets its index. */
bool loader_read_choice(struct loader *ld, const cJSON *node, const char *what,
			const char *const *names, size_t n, int *out)
{
	char got[48], h[1024];
	if (!cJSON_IsString(node))
		return loader_fail_type(ld, node, "a string");
	for (size_t k = 0; k < n; k++) {
		if (!strcmp(node->valuestring, names[k])) {
			*out = (int)k;
			return true;
		}
	}
	loader_hint(node->valuestring, names, n, h, sizeof h);
	return loader_fail(ld, false, SRT_ERR_INVALID, "unknown %s %s%s", what,
			   loader_describe(ld, node, got, sizeof got), h);
}

/* The get_* read an optional member; absent, *out keeps its default. */
bool loader_get_number(struct loader *ld, const struct member *m, double *out)
{
	if (!m->node)
		return true;
	loader_push_member(ld, m);
	if (!loader_read_number(ld, m->node, out))
		return false;
	loader_pop(ld);
	return true;
}

bool loader_get_range(struct loader *ld, const struct member *m, double lo,
		      bool lo_open, double hi, bool hi_open, double *out)
{
	if (!m->node)
		return true;
	loader_push_member(ld, m);
	if (!loader_read_range(ld, m->node, lo, lo_open, hi, hi_open, out))
		return false;
	loader_pop(ld);
	return true;
}

bool loader_get_int(struct loader *ld, const struct member *m, int lo, int hi, int *out)
{
	if (!m->node)
		return true;
	loader_push_member(ld, m);
	if (!loader_read_int(ld, m->node, lo, hi, out))
		return false;
	loader_pop(ld);
	return true;
}

bool loader_get_vec3(struct loader *ld, const struct member *m, struct srt_vec3 *out)
{
	if (!m->node)
		return true;
	loader_push_member(ld, m);
	if (!loader_read_vec3(ld, m->node, out))
		return false;
	loader_pop(ld);
	return true;
}

bool loader_get_color(struct loader *ld, const struct member *m, struct srt_color *out)
{
	if (!m->node)
		return true;
	loader_push_member(ld, m);
	if (!loader_read_color(ld, m->node, out))
		return false;
	loader_pop(ld);
	return true;
}

bool loader_get_bool(struct loader *ld, const struct member *m, bool *out)
{
	if (!m->node)
		return true;
	loader_push_member(ld, m);
	if (!cJSON_IsBool(m->node))
		return loader_fail_type(ld, m->node, "true or false");
	*out = cJSON_IsTrue(m->node);
	loader_pop(ld);
	return true;
}

bool loader_get_choice(struct loader *ld, const struct member *m, const char *what,
		       const char *const *names, size_t n, int *out)
{
	if (!m->node)
		return true;
	loader_push_member(ld, m);
	if (!loader_read_choice(ld, m->node, what, names, n, out))
		return false;
	loader_pop(ld);
	return true;
}

/* Reports e, a message "field: what" from srt_scene_add_* or a validator,
 * at the member named field of the current object (members m), or at the
 * object when field is none of them. */
bool loader_fail_at_field(struct loader *ld, const struct srt_error *e,
			  const struct member *m, size_t n)
{
	/* the library names the field as data, and where its detail starts */
	size_t flen = strlen(e->field);
	const char *what = srt_error_detail(e);
	for (size_t k = 0; flen && k < n; k++) {
		if (!strcmp(m[k].key, e->field)) {
			/* an absent member is located at its object */
			loader_push_member(ld, &m[k]);
			return loader_fail(ld, false, e->code, "%s", what);
		}
	}
	return loader_fail(ld, false, e->code, "%s", e->message);
}

/* ---- sections ------------------------------------------------------------ */

/* A whole number from 0 to 2^53, the integers a JSON number holds exactly. */
bool loader_get_u64(struct loader *ld, const struct member *m, uint64_t *out)
{
	char got[48];
	if (!m->node)
		return true;
	loader_push_member(ld, m);
	if (!cJSON_IsNumber(m->node))
		return loader_fail_type(ld, m->node, "an integer");
	double v = m->node->valuedouble;
	if (!(v >= 0 && v <= 9007199254740992.0 && v == floor(v)))
		return loader_fail(ld, false, SRT_ERR_INVALID,
				   "must be an integer from 0 to 2^53, got %s",
				   loader_describe(ld, m->node, got, sizeof got));
	*out = (uint64_t)v;
	loader_pop(ld);
	return true;
}

/* ---- poses --------------------------------------------------------------- */

/* The rotation's quaternion, x y z w (TUM's and Eigen's order), of norm
 * 1 to 1e-6: a quaternion written with fewer digits than that is refused
 * rather than silently normalised, since its rotation is then not the one
 * meant to 1e-6. */
static bool read_rotation(struct loader *ld, const struct member *m, double q[4])
{
	loader_push_member(ld, m);
	if (!cJSON_IsArray(m->node) || cJSON_GetArraySize(m->node) != 4)
		return loader_fail_type(ld, m->node, "an array of 4 numbers [qx, qy, qz, qw]");
	size_t k = 0;
	for (const cJSON *e = m->node->child; e; e = e->next, k++) {
		loader_push_index(ld, k);
		if (!loader_read_number(ld, e, &q[k]))
			return false;
		loader_pop(ld);
	}
	double norm = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
	if (fabs(norm - 1) > 1e-6)
		return loader_fail(ld, false, SRT_ERR_INVALID,
				   "the quaternion [qx, qy, qz, qw] has norm %.9g, off 1 by %.3g "
				   "(more than 1e-6); write it normalised",
				   norm, fabs(norm - 1));
	loader_pop(ld);
	return true;
}

static bool read_matrix(struct loader *ld, const struct member *m, struct srt_pose *out)
{
	static const char rows_text[] = "an array of 4 rows of 4 numbers ([R t; 0 0 0 1])";
	double v[16];
	loader_push_member(ld, m);
	if (!cJSON_IsArray(m->node) || cJSON_GetArraySize(m->node) != 4)
		return loader_fail_type(ld, m->node, rows_text);
	size_t i = 0;
	for (const cJSON *row = m->node->child; row; row = row->next, i++) {
		loader_push_index(ld, i);
		if (!cJSON_IsArray(row) || cJSON_GetArraySize(row) != 4)
			return loader_fail_type(ld, row, "a row of 4 numbers");
		size_t j = 0;
		for (const cJSON *e = row->child; e; e = e->next, j++) {
			loader_push_index(ld, j);
			if (!loader_read_number(ld, e, &v[4 * i + j]))
				return false;
			loader_pop(ld);
		}
		loader_pop(ld);
	}
	struct srt_error e;
	if (!srt_pose_from_matrix(v, out, &e)) {
		/* the path says it is the matrix */
		const char *what = e.message, prefix[] = "pose matrix: ";
		if (!strncmp(what, prefix, sizeof prefix - 1))
			what += sizeof prefix - 1;
		return loader_fail(ld, false, e.code, "%s", what);
	}
	loader_pop(ld);
	return true;
}

bool loader_read_pose(struct loader *ld, const cJSON *node, const char *what,
		      struct srt_pose *out)
{
	static const char *const keys[] = {"translation", "rotation", "matrix"};
	enum { TRANSLATION, ROTATION, MATRIX, NKEYS };
	struct member m[NKEYS];
	if (!loader_read_members(ld, node, what, keys, NKEYS, m))
		return false;
	struct srt_pose p = srt_pose_identity();
	if (m[MATRIX].node) {
		if (m[TRANSLATION].node || m[ROTATION].node) {
			loader_push_member(ld, &m[MATRIX]);
			return loader_fail(ld, true, SRT_ERR_INVALID,
					   "give either a matrix or translation and rotation, "
					   "not both");
		}
		if (!read_matrix(ld, &m[MATRIX], &p))
			return false;
	} else {
		if (!loader_get_vec3(ld, &m[TRANSLATION], &p.t) ||
		    (m[ROTATION].node && !read_rotation(ld, &m[ROTATION], p.q)))
			return false;
	}
	if (fabs(p.t.x) > SRT_MAX_COORD || fabs(p.t.y) > SRT_MAX_COORD ||
	    fabs(p.t.z) > SRT_MAX_COORD) {
		loader_push_member(ld, m[MATRIX].node ? &m[MATRIX] : &m[TRANSLATION]);
		return loader_fail(ld, false, SRT_ERR_INVALID,
				   "the translation must be within +-%g", SRT_MAX_COORD);
	}
	*out = p;
	return true;
}

bool loader_get_pose(struct loader *ld, const struct member *m, const char *what,
		     struct srt_pose *out)
{
	if (!m->node)
		return true;
	loader_push_member(ld, m);
	if (!loader_read_pose(ld, m->node, what, out))
		return false;
	loader_pop(ld);
	return true;
}
