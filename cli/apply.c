/* The command line over the scene file's camera and settings. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

#include "options.h"

/* The ground truth an output needs. An .exr of the colour is the whole
 * frame: it keeps every ground truth, so that the file holds all its
 * channels (a ray a pixel more, for the ground truth's centre ray). */
static unsigned aov_of(const struct srt_output *out)
{
	const char *dot = strrchr(out->path, '.');
	if (out->kind == SRT_OUTPUT_COLOR && dot && !strchr(dot, '/') && !strcasecmp(dot, ".exr"))
		return SRT_AOV_ALL;
	switch (out->kind) {
	case SRT_OUTPUT_DISTANCE: return SRT_AOV_DISTANCE;
	case SRT_OUTPUT_DEPTH:
	case SRT_OUTPUT_DEPTH16: return SRT_AOV_DEPTH;
	case SRT_OUTPUT_NORMAL: return SRT_AOV_NORMAL;
	case SRT_OUTPUT_OBJECT_ID: return SRT_AOV_OBJECT_ID;
	case SRT_OUTPUT_POSITION: return SRT_AOV_POSITION;
	default: return 0;
	}
}

/* "--fov, --circle, --intrinsics" that model kind takes. */
static void options_of(enum srt_camera_kind kind, char *buf, size_t size)
{
	size_t len = 0;
	buf[0] = '\0';
	for (int i = 0; i < srt_camera_model_param_count(kind) && len < size; i++) {
		const struct srt_camera_param *p = srt_camera_model_param(kind, i);
		const char *name = p->group ? p->group : p->key;
		bool seen = false;
		for (int j = 0; j < i; j++) {
			const struct srt_camera_param *q = srt_camera_model_param(kind, j);
			seen = seen || !strcmp(q->group ? q->group : q->key, name);
		}
		if (seen)
			continue;
		int n = snprintf(buf + len, size - len, "%s--", len ? ", " : "");
		if (n < 0 || (size_t)n >= size - len)
			break;
		len += (size_t)n;
		for (const char *c = name; *c && len + 1 < size; c++)
			buf[len++] = *c == '_' ? '-' : *c;
		buf[len] = '\0';
	}
}

/* The command-line option --name as the key the registry knows. */
static void key_of(const char *option, char *buf, size_t size)
{
	snprintf(buf, size, "%s", option);
	for (char *c = buf; *c; c++)
		if (*c == '-')
			*c = '_';
}

static bool say(const struct srt_error *e, const char *option)
{
	fprintf(stderr, "sewerrt: --%s: %s\n", option, srt_error_detail(e));
	return false;
}

/* The parameters the command line gives, by key, with the option that
 * gave each. */
struct given {
	const char *key[SRT_CAMERA_MAX_PARAMS];
	const char *option[SRT_CAMERA_MAX_PARAMS];
	size_t n;
};

static void give(struct given *g, const char *key, const char *option)
{
	if (g->n < SRT_CAMERA_MAX_PARAMS) {
		g->key[g->n] = key;
		g->option[g->n++] = option;
	}
}

/* One model option: a group's members from a comma list in table order
 * (optional ones may be left off the end), a choice by name, a number, or
 * a list of numbers. What it gives is added to g. */
static bool apply_param(const struct cli_param *cp, struct srt_camera_desc *cam,
			struct given *g)
{
	char key[48], opt[56], list[256];
	struct srt_error e = {.code = SRT_OK};
	key_of(cp->option, key, sizeof key);
	snprintf(opt, sizeof opt, "--%s", cp->option);
	enum srt_camera_kind kind = cam->kind;
	const struct srt_camera_param *members[SRT_CAMERA_MAX_PARAMS];
	int n = 0, required = 0;
	for (int i = 0; i < srt_camera_model_param_count(kind); i++) {
		const struct srt_camera_param *p = srt_camera_model_param(kind, i);
		if (!strcmp(p->group ? p->group : p->key, key)) {
			members[n++] = p;
			required += !p->optional;
		}
	}
	if (n == 0) {
		options_of(kind, list, sizeof list);
		fprintf(stderr, "sewerrt: %s: the %s camera takes no %s (its options: %s)\n", opt,
			srt_camera_model_name(kind), opt, list[0] ? list : "none");
		return false;
	}
	double v[64];
	if (members[0]->group) {
		int got = cli_parse_list(opt, cp->arg, v, required, n);
		if (got < 0)
			return false;
		for (int i = 0; i < n; i++) {
			/* a list fills every place, so 0 asks for a default here
			 * (--intrinsics 0,0,CX,CY) and gives nothing; left off:
			 * 0 as well */
			double x = i < got ? v[i] : 0;
			if (!srt_camera_desc_set(cam, members[i]->key, &x, 1, &e))
				return say(&e, cp->option);
			if (i < got && !(members[i]->zero_default && x == 0))
				give(g, members[i]->key, cp->option);
		}
		return true;
	}
	const struct srt_camera_param *p = members[0];
	give(g, p->key, cp->option);
	switch (p->type) {
	case SRT_PARAM_CHOICE:
		return srt_camera_desc_set_choice(cam, p->key, cp->arg, &e) || say(&e, cp->option);
	case SRT_PARAM_NUMBER: {
		int got = cli_parse_list(opt, cp->arg, v, 1, 1);
		return got == 1 && ((srt_camera_param_check_explicit(p, v[0], &e) &&
				     srt_camera_desc_set(cam, p->key, v, 1, &e)) ||
				    say(&e, cp->option));
	}
	case SRT_PARAM_LIST: {
		int got = cli_parse_list(opt, cp->arg, v, 1, p->max_count < 64 ? p->max_count : 64);
		return got > 0 && (srt_camera_desc_set(cam, p->key, v, got, &e) || say(&e, cp->option));
	}
	}
	return false;
}

void cli_reset_param(struct srt_camera_desc *cam, const char *key)
{
	struct srt_camera_desc fresh = *cam;
	srt_camera_desc_reset(&fresh, cam->kind);
	for (int i = 0; i < srt_camera_model_param_count(cam->kind); i++) {
		const struct srt_camera_param *p = srt_camera_model_param(cam->kind, i);
		if (strcmp(p->group ? p->group : p->key, key) && strcmp(p->key, key))
			continue;
		double v[64];
		int n = srt_camera_desc_get(&fresh, p->key, v, 64);
		srt_camera_desc_set(cam, p->key, v, n, NULL);
	}
}

/* The pinhole's half field is the angle between its rays through the
 * centre and the middle of the left edge, asked of the model itself. */
void cli_plain_from_pinhole(struct srt_camera_desc *cam, const struct srt_camera_desc *pinhole,
			    int w, int h)
{
	struct srt_camera *c = srt_camera_create(pinhole, w, h, NULL);
	struct srt_vec3 o, mid, edge;
	bool ok = c && srt_camera_ray(c, w / 2.0, h / 2.0, 0.5, 0.5, &o, &mid) &&
		  srt_camera_ray(c, 0, h / 2.0, 0.5, 0.5, &o, &edge);
	srt_camera_destroy(c);
	if (!ok)
		return; /* the pinhole's own error comes when it is made */
	double cos_half = mid.x * edge.x + mid.y * edge.y + mid.z * edge.z;
	double tan_half = sqrt(fmax(0.0, 1 - cos_half * cos_half)) / cos_half;
	double dx = cam->look_at.x - cam->position.x;
	double dy = cam->look_at.y - cam->position.y;
	double dz = cam->look_at.z - cam->position.z;
	cam->real_width = 2 * sqrt(dx * dx + dy * dy + dz * dz) * tan_half;
	cam->real_height = 0;
}

void cli_camera_switch(struct srt_camera_desc *cam, enum srt_camera_kind kind)
{
	if (kind == cam->kind)
		return;
	struct srt_camera_desc fresh = *cam;
	srt_camera_desc_reset(&fresh, kind);
	bool flat = fresh.kind == SRT_CAMERA_PINHOLE || fresh.kind == SRT_CAMERA_PLAIN;
	bool was_flat = cam->kind == SRT_CAMERA_PINHOLE || cam->kind == SRT_CAMERA_PLAIN;
	if (flat && was_flat) {
		fresh.real_width = cam->real_width;
		fresh.real_height = cam->real_height;
		fresh.pinhole_distance = cam->pinhole_distance;
		fresh.fov_deg = cam->fov_deg;
	}
	*cam = fresh;
}

bool options_apply(const struct options *o, struct srt_camera_desc *cam,
		   struct srt_render_settings *st)
{
	if (o->width > 0)
		st->width = o->width;
	if (o->height > 0)
		st->height = o->height;
	if (o->depth >= 0)
		st->max_depth = o->depth;
	if (o->threads > 0)
		st->threads = o->threads;
	if (o->samples > 0)
		st->samples = o->samples;
	if (o->filter >= 0)
		st->filter = (enum srt_filter)o->filter;
	if (o->seed >= 0)
		st->seed = (uint64_t)o->seed;
	if (!isnan(o->adaptive))
		st->adaptive = o->adaptive;
	if (o->accel >= 0)
		st->accel = (enum srt_accel)o->accel;
	if (o->no_bounds)
		st->bounding_spheres = false;
	if (!isnan(o->min_weight))
		st->min_weight = o->min_weight;
	for (size_t k = 0; k < o->noutputs; k++)
		st->aovs |= aov_of(&o->outputs[k]);

	const struct cli_camera *k = &o->cam;
	enum srt_camera_kind from = cam->kind;
	const struct srt_camera_desc from_desc = *cam;
	if (k->kind >= 0)
		cli_camera_switch(cam, (enum srt_camera_kind)k->kind);
	/* --position is the thesis's P_k (a pinhole's projection rectangle),
	 * --center the centre of projection, whatever the scene's said */
	if (k->has_position) {
		cam->position = k->position;
		cam->anchor = SRT_ANCHOR_RECTANGLE;
	}
	if (k->has_center) {
		cam->position = k->center;
		cam->anchor = SRT_ANCHOR_CENTER;
	}
	if (k->has_look_at)
		cam->look_at = k->look_at;
	if (k->has_direction)
		srt_camera_set_direction(cam, k->direction); /* non-zero: parsed so */
	if (k->has_up)
		cam->up = k->up;

	/* the model's own options; the two of an exclusive pair may not both
	 * be given, and one given replaces the scene's other */
	struct given g = {.n = 0};
	for (size_t i = 0; i < k->nparams; i++)
		if (!apply_param(&k->params[i], cam, &g))
			return false;
	struct srt_error e = {.code = SRT_OK};
	if (!srt_camera_check_given(cam->kind, g.key, g.n, &e)) {
		for (size_t i = 0; i < g.n; i++)
			if (!strcmp(g.key[i], e.field))
				return say(&e, g.option[i]);
		return say(&e, e.field);
	}
	for (size_t i = 0; i < g.n; i++) {
		const char *a, *b;
		for (int x = 0; srt_camera_model_exclusive(cam->kind, x, &a, &b); x++) {
			if (!strcmp(a, g.key[i]))
				cli_reset_param(cam, b);
			else if (!strcmp(b, g.key[i]))
				cli_reset_param(cam, a);
		}
	}
	/* a new width keeps square pixels unless a height is given too; the
	 * plain camera from a pinhole scene frames what the pinhole framed */
	bool width = false, height = false;
	for (size_t i = 0; i < g.n; i++) {
		width = width || !strcmp(g.key[i], "real_width");
		height = height || !strcmp(g.key[i], "real_height");
	}
	if (width && !height)
		cam->real_height = 0;
	else if (!width && !height && from == SRT_CAMERA_PINHOLE && cam->kind == SRT_CAMERA_PLAIN)
		cli_plain_from_pinhole(cam, &from_desc, st->width, st->height);
	return true;
}

const char *options_option_for(const struct options *o, enum srt_camera_kind kind,
			       const char *field)
{
	const struct srt_camera_param *p = srt_camera_model_find_param(kind, field);
	if (!p)
		return NULL;
	char key[48];
	for (size_t i = 0; i < o->cam.nparams; i++) {
		key_of(o->cam.params[i].option, key, sizeof key);
		if (!strcmp(key, p->group ? p->group : p->key))
			return o->cam.params[i].option;
	}
	return NULL;
}
