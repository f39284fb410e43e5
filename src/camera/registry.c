/* The camera-model registry: the table built from SRT_CAMERA_MODEL_LIST,
 * look-ups by name and key, the parameter ranges checked for every model,
 * and the public srt_camera_model_* and srt_camera_desc_* calls. Nothing
 * here knows a particular model: each describes itself in its own file. */
#include <stdio.h>
#include <string.h>

#include "camera/model.h"
#include "core/error.h"

#define DECLARE_MODEL(id, name) extern const struct camera_model camera_model_##name;
SRT_CAMERA_MODEL_LIST(DECLARE_MODEL)
#undef DECLARE_MODEL

const struct camera_model *const camera_models[SRT_CAMERA_KIND_COUNT] = {
#define MODEL_ENTRY(id, name) [SRT_CAMERA_##id] = &camera_model_##name,
	SRT_CAMERA_MODEL_LIST(MODEL_ENTRY)
#undef MODEL_ENTRY
};

const struct camera_model *camera_model_of(enum srt_camera_kind kind)
{
	if ((int)kind < 0 || (int)kind >= SRT_CAMERA_KIND_COUNT)
		return NULL;
	return camera_models[kind];
}

/* Names compare with '-' and '_' alike: "kannala-brandt" on the command
 * line is "kannala_brandt" in a scene file. */
static bool same_name(const char *a, const char *b)
{
	for (;; a++, b++) {
		char x = *a == '-' ? '_' : *a, y = *b == '-' ? '_' : *b;
		if (x != y)
			return false;
		if (!x)
			return true;
	}
}

const struct camera_model *camera_model_find(const char *name)
{
	if (!name)
		return NULL;
	for (int k = 0; k < SRT_CAMERA_KIND_COUNT; k++) {
		const struct camera_model *m = camera_models[k];
		if (same_name(name, m->name))
			return m;
		for (const char *const *a = m->aliases; a && *a; a++)
			if (same_name(name, *a))
				return m;
	}
	return NULL;
}

const struct srt_camera_param *camera_model_param(const struct camera_model *m,
						  const char *key)
{
	if (!m || !key)
		return NULL;
	const char *dot = strchr(key, '.');
	for (int k = 0; k < m->nparams; k++) {
		const struct srt_camera_param *p = &m->params[k];
		if (dot) {
			size_t g = (size_t)(dot - key);
			if (p->group && strlen(p->group) == g && !strncmp(p->group, key, g) &&
			    same_name(dot + 1, p->key))
				return p;
		} else if (same_name(key, p->key)) {
			return p;
		}
	}
	return NULL;
}

static double *slot(struct srt_camera_desc *d, const struct srt_camera_param *p)
{
	return (double *)(void *)((char *)d + p->offset);
}

static const double *cslot(const struct srt_camera_desc *d, const struct srt_camera_param *p)
{
	return (const double *)(const void *)((const char *)d + p->offset);
}

double camera_param_get(const struct srt_camera_desc *d, const struct srt_camera_param *p)
{
	if (p->type == SRT_PARAM_CHOICE) {
		int v;
		memcpy(&v, (const char *)d + p->offset, sizeof v);
		return v;
	}
	return *cslot(d, p);
}

const double *camera_param_list(const struct srt_camera_desc *d,
				const struct srt_camera_param *p, int *count)
{
	const double *s = cslot(d, p);
	/* a count that is no whole number in range reads as -1 (refused) */
	*count = s[0] >= 0 && s[0] <= p->max_count && s[0] == (int)s[0] ? (int)s[0] : -1;
	return s + 1;
}

/* "[0, 1]", "(0, 180)", "> 0", "any finite number". */
static void format_range(const struct srt_camera_param *p, char *buf, size_t n)
{
	bool lo = isfinite(p->min), hi = isfinite(p->max);
	if (lo && hi)
		snprintf(buf, n, "%c%.9g, %.9g%c", p->min_open ? '(' : '[', p->min, p->max,
			 p->max_open ? ')' : ']');
	else if (lo)
		snprintf(buf, n, "%s %.9g", p->min_open ? ">" : ">=", p->min);
	else if (hi)
		snprintf(buf, n, "%s %.9g", p->max_open ? "<" : "<=", p->max);
	else
		snprintf(buf, n, "(any)");
}

static bool in_range(const struct srt_camera_param *p, double v)
{
	if (!isfinite(v))
		return false;
	if (p->min_open ? !(v > p->min) : !(v >= p->min))
		return false;
	if (p->max_open ? !(v < p->max) : !(v <= p->max))
		return false;
	return true;
}

/* The range check every model's set-up starts with (camera_init): each
 * parameter of d's model within its table's range. */
bool camera_check_params(const struct camera_model *m, const struct srt_camera_desc *d,
			 struct srt_error *err)
{
	char range[96];
	for (int k = 0; k < m->nparams; k++) {
		const struct srt_camera_param *p = &m->params[k];
		switch (p->type) {
		case SRT_PARAM_NUMBER: {
			double v = *cslot(d, p);
			if (!in_range(p, v)) {
				format_range(p, range, sizeof range);
				bool bounded = isfinite(p->min) && isfinite(p->max);
				return camera_fail(err, p->key, "must be %s%s%s, got %g",
						   isfinite(v) ? "" : "a finite number ",
						   bounded ? "in " : "", range, v);
			}
			break;
		}
		case SRT_PARAM_CHOICE: {
			double v = camera_param_get(d, p);
			if (!(v >= 0 && v < p->nchoices))
				return camera_fail(err, p->key, "unknown %s %g", p->key, v);
			break;
		}
		case SRT_PARAM_LIST: {
			int n;
			const double *v = camera_param_list(d, p, &n);
			if (n < 0)
				return camera_fail(err, p->key, "holds at most %d values",
						   p->max_count);
			for (int i = 0; i < n; i++) {
				if (!in_range(p, v[i])) {
					format_range(p, range, sizeof range);
					return camera_fail(err, p->key,
							   "value %d must be %s, got %g", i + 1,
							   range, v[i]);
				}
			}
			break;
		}
		}
	}
	return true;
}

/* ---- the public registry ------------------------------------------------ */

const char *srt_camera_model_name(enum srt_camera_kind kind)
{
	const struct camera_model *m = camera_model_of(kind);
	return m ? m->name : NULL;
}

const char *srt_camera_model_title(enum srt_camera_kind kind)
{
	const struct camera_model *m = camera_model_of(kind);
	return m ? m->title : NULL;
}

const char *srt_camera_model_doc(enum srt_camera_kind kind)
{
	const struct camera_model *m = camera_model_of(kind);
	return m ? m->doc : NULL;
}

const char *const *srt_camera_model_aliases(enum srt_camera_kind kind)
{
	static const char *const none[] = {NULL};
	const struct camera_model *m = camera_model_of(kind);
	if (!m)
		return NULL;
	return m->aliases ? m->aliases : none;
}

bool srt_camera_model_find(const char *name, enum srt_camera_kind *kind)
{
	const struct camera_model *m = camera_model_find(name);
	if (m && kind)
		*kind = m->kind;
	return m != NULL;
}

int srt_camera_model_param_count(enum srt_camera_kind kind)
{
	const struct camera_model *m = camera_model_of(kind);
	return m ? m->nparams : 0;
}

const struct srt_camera_param *srt_camera_model_param(enum srt_camera_kind kind, int index)
{
	const struct camera_model *m = camera_model_of(kind);
	if (!m || index < 0 || index >= m->nparams)
		return NULL;
	return &m->params[index];
}

const struct srt_camera_param *srt_camera_model_find_param(enum srt_camera_kind kind,
							   const char *key)
{
	return camera_model_param(camera_model_of(kind), key);
}

bool srt_camera_model_exclusive(enum srt_camera_kind kind, int index, const char **a,
				const char **b)
{
	const struct camera_model *m = camera_model_of(kind);
	if (!m || index < 0 || index >= m->nexclusive)
		return false;
	*a = m->exclusive[index][0];
	*b = m->exclusive[index][1];
	return true;
}

bool srt_camera_param_check_explicit(const struct srt_camera_param *p, double v,
				     struct srt_error *err)
{
	if (p && p->type == SRT_PARAM_NUMBER && p->zero_default && v == 0) {
		const char *means = p->def_doc && !strncmp(p->def_doc, "0: ", 3) ? p->def_doc + 3
										  : "the default";
		return camera_fail(err, p->key,
				   "must be %s 0, got 0 (0 means %s: leave %s out for that)",
				   p->min == 0 ? ">" : "other than", means, p->key);
	}
	return true;
}

void srt_camera_desc_reset(struct srt_camera_desc *d, enum srt_camera_kind kind)
{
	*d = (struct srt_camera_desc){
		.kind = kind, .position = d->position, .look_at = d->look_at, .up = d->up,
		.anchor = d->anchor, /* what position means is part of the pose */
	};
	const struct camera_model *m = camera_model_of(kind);
	for (int k = 0; m && k < m->nparams; k++) {
		const struct srt_camera_param *p = &m->params[k];
		switch (p->type) {
		case SRT_PARAM_NUMBER: *slot(d, p) = p->def; break;
		case SRT_PARAM_CHOICE: {
			int v = (int)p->def;
			memcpy((char *)d + p->offset, &v, sizeof v);
			break;
		}
		case SRT_PARAM_LIST: slot(d, p)[0] = 0; break;
		}
	}
}

static const struct srt_camera_param *desc_param(const struct srt_camera_desc *d,
						 const char *key, struct srt_error *err)
{
	const struct camera_model *m = camera_model_of(d->kind);
	if (!m) {
		error_fail(err, SRT_ERR_INVALID, "camera: unknown camera model %d", (int)d->kind);
		return NULL;
	}
	const struct srt_camera_param *p = camera_model_param(m, key);
	if (!p) {
		camera_fail(err, key ? key : "", "is not a parameter of the %s camera", m->name);
	}
	return p;
}

bool srt_camera_desc_set(struct srt_camera_desc *d, const char *key, const double *values,
			 int n, struct srt_error *err)
{
	const struct srt_camera_param *p = desc_param(d, key, err);
	if (!p)
		return false;
	switch (p->type) {
	case SRT_PARAM_NUMBER:
		if (n != 1)
			return camera_fail(err, p->key, "takes one number, got %d", n);
		*slot(d, p) = values[0];
		return true;
	case SRT_PARAM_CHOICE:
		if (n != 1 || !(values[0] >= 0 && values[0] < p->nchoices) ||
		    values[0] != (int)values[0])
			return camera_fail(err, p->key, "takes one of %d choices", p->nchoices);
		int v = (int)values[0];
		memcpy((char *)d + p->offset, &v, sizeof v);
		return true;
	case SRT_PARAM_LIST:
		if (n < 0 || n > p->max_count)
			return camera_fail(err, p->key, "takes at most %d values, got %d",
					   p->max_count, n);
		slot(d, p)[0] = n;
		for (int k = 0; k < n; k++)
			slot(d, p)[1 + k] = values[k];
		return true;
	}
	return false;
}

bool srt_camera_desc_set_choice(struct srt_camera_desc *d, const char *key, const char *name,
				struct srt_error *err)
{
	const struct srt_camera_param *p = desc_param(d, key, err);
	if (!p)
		return false;
	if (p->type != SRT_PARAM_CHOICE)
		return camera_fail(err, p->key, "takes a number, not a name");
	for (const char *const *a = p->choice_aliases; name && a && a[0] && a[1]; a += 2)
		if (same_name(name, a[0]))
			name = a[1];
	for (int k = 0; k < p->nchoices; k++) {
		if (name && same_name(name, p->choices[k])) {
			double v = k;
			return srt_camera_desc_set(d, key, &v, 1, err);
		}
	}
	char list[256] = "";
	for (int k = 0; k < p->nchoices; k++) {
		size_t len = strlen(list);
		snprintf(list + len, sizeof list - len, "%s%s", k ? ", " : "", p->choices[k]);
	}
	return camera_fail(err, p->key, "'%s' is not one of %s", name ? name : "", list);
}

int srt_camera_desc_get(const struct srt_camera_desc *d, const char *key, double *values,
			int max)
{
	const struct srt_camera_param *p = camera_model_param(camera_model_of(d->kind), key);
	if (!p)
		return -1;
	if (p->type != SRT_PARAM_LIST) {
		if (max > 0)
			values[0] = camera_param_get(d, p);
		return 1;
	}
	int n;
	const double *v = camera_param_list(d, p, &n);
	for (int k = 0; k < n && k < max; k++)
		values[k] = v[k];
	return n;
}

/* Whether a given key stands for name: the same word, or a member of the
 * group name ("fx" for "intrinsics"). */
static bool stands_for(const struct camera_model *m, const char *key, const char *name)
{
	if (same_name(key, name))
		return true;
	const struct srt_camera_param *p = camera_model_param(m, key);
	return p && p->group && same_name(p->group, name);
}

bool srt_camera_check_given(enum srt_camera_kind kind, const char *const *keys, size_t n,
			    struct srt_error *err)
{
	const struct camera_model *m = camera_model_of(kind);
	if (!m)
		return error_fail(err, SRT_ERR_INVALID, "camera: unknown camera model %d",
				(int)kind);
	for (int x = 0; x < m->nexclusive; x++) {
		size_t ia = n, ib = n;
		for (size_t k = 0; k < n; k++) {
			if (ia == n && stands_for(m, keys[k], m->exclusive[x][0]))
				ia = k;
			if (ib == n && stands_for(m, keys[k], m->exclusive[x][1]))
				ib = k;
		}
		if (ia < n && ib < n)
			return camera_fail(err, keys[ia > ib ? ia : ib],
					   "give either %s or %s for the %s, not both",
					   keys[ia < ib ? ia : ib], keys[ia > ib ? ia : ib],
					   m->title);
	}
	return true;
}
