/* The scene file's cameras, read through the camera-model registry
 * (src/camera/model.h): the pose, then the model's own keys, groups,
 * choices and lists from its parameter table; another model's key is
 * refused by name, and an error of the model's set-up is pointed at the
 * key it names. The scene's camera is placed by position (the thesis's:
 * for the pinhole, its projection rectangle) or center (its centre of
 * projection), a rig camera by its pose in the body frame; each refuses
 * the other's keys. docs/scene-format.md, "camera" and "rig". */
#include <cJSON.h>
#include <stdio.h>
#include <string.h>

#include "camera/camera.h"
#include "camera/model.h"
#include "load/json_internal.h"
#include "scene/scene_impl.h"

/* Every camera has its placement (the scene camera's pose keys, a rig
 * camera's name, size and pose; "model", a likely slip for "type", is
 * known so that it is answered); the rest are its model's parameters
 * (src/camera/model.h), a key of its own or a group object of keys. */
enum { C_TYPE, C_POSITION, C_CENTER, C_LOOK_AT, C_UP, C_DIRECTION, C_NAME, C_WIDTH,
       C_HEIGHT, C_POSE, C_MODEL, C_NPOSE };
#define C_MAX_KEYS CAMERA_MAX_KEYS

/* The placement keys and every model's top-level keys (a parameter's own,
 * or its group), each once: any of them is a known word, so that a key of
 * another model is told apart from a typo. */
static size_t camera_keys(const char **keys)
{
	static const char *const pose[C_NPOSE] = {"type", "position", "center", "look_at",
						  "up", "direction", "name", "width",
						  "height", "pose", "model"};
	size_t n = 0;
	for (; n < C_NPOSE; n++)
		keys[n] = pose[n];
	for (int k = 0; k < SRT_CAMERA_KIND_COUNT; k++) {
		const struct camera_model *mo = camera_models[k];
		for (int i = 0; i < mo->nparams; i++) {
			const char *top = mo->params[i].group ? mo->params[i].group
							      : mo->params[i].key;
			size_t j = 0;
			while (j < n && strcmp(keys[j], top))
				j++;
			if (j == n && n == C_MAX_KEYS)
				return 0; /* more than the loader holds: said by the caller */
			if (j == n)
				keys[n++] = top;
		}
	}
	return n;
}

/* Every model's names and aliases, for "camera type" hints. */
static size_t camera_type_names(const char **names, const struct camera_model **models)
{
	size_t n = 0;
	for (int k = 0; k < SRT_CAMERA_KIND_COUNT; k++) {
		const struct camera_model *mo = camera_models[k];
		if (n == C_MAX_KEYS)
			return n; /* CAMERA_MAX_KEYS holds them all (the registry suite checks) */
		models[n] = mo;
		names[n++] = mo->name;
		for (const char *const *al = mo->aliases; al && *al && n < C_MAX_KEYS; al++) {
			models[n] = mo;
			names[n++] = *al;
		}
	}
	return n;
}

static bool model_has_key(const struct camera_model *mo, const char *top)
{
	for (int i = 0; i < mo->nparams; i++)
		if (!strcmp(mo->params[i].group ? mo->params[i].group : mo->params[i].key, top))
			return true;
	return false;
}

/* "fov, circle, intrinsics" for messages. */
static void model_keys_text(const struct camera_model *mo, char *buf, size_t size)
{
	const char *seen[C_MAX_KEYS];
	size_t n = 0, len = 0;
	buf[0] = '\0';
	for (int i = 0; i < mo->nparams && len < size; i++) {
		const char *top = mo->params[i].group ? mo->params[i].group : mo->params[i].key;
		size_t j = 0;
		while (j < n && strcmp(seen[j], top))
			j++;
		if (j < n)
			continue;
		seen[n++] = top;
		len += (size_t)snprintf(buf + len, size - len, "%s%s", n > 1 ? ", " : "", top);
	}
}

/* One parameter's value at the current path into cam, by its table. */
static bool read_camera_param(struct loader *ld, const struct srt_camera_param *p,
			      const cJSON *node, struct srt_camera_desc *cam)
{
	double v[64];
	int n = 0;
	switch (p->type) {
	case SRT_PARAM_NUMBER:
		if (!loader_read_number(ld, node, &v[0]))
			return false;
		n = 1;
		break;
	case SRT_PARAM_CHOICE: {
		/* a name or one of its aliases, as the registry knows them */
		if (cJSON_IsString(node) &&
		    srt_camera_desc_set_choice(cam, p->key, node->valuestring, NULL))
			return true;
		int c;
		if (!loader_read_choice(ld, node, p->key, p->choices, (size_t)p->nchoices, &c))
			return false;
		v[0] = c;
		n = 1;
		break;
	}
	case SRT_PARAM_LIST: {
		if (!cJSON_IsArray(node))
			return loader_fail_type(ld, node, "an array of numbers");
		if (cJSON_GetArraySize(node) > p->max_count || cJSON_GetArraySize(node) > 64)
			return loader_fail(ld, false, SRT_ERR_INVALID,
					   "holds at most %d values, got %d", p->max_count,
					   cJSON_GetArraySize(node));
		for (const cJSON *c = node->child; c; c = c->next, n++) {
			loader_push_index(ld, (size_t)n);
			if (!loader_read_number(ld, c, &v[n]))
				return false;
			loader_pop(ld);
		}
		break;
	}
	}
	struct srt_error e;
	if (p->type == SRT_PARAM_NUMBER && !srt_camera_param_check_explicit(p, v[0], &e))
		return loader_fail(ld, false, e.code, "%s", srt_error_detail(&e));
	if (!srt_camera_desc_set(cam, p->key, v, n, &e))
		return loader_fail(ld, false, e.code, "%s", e.message);
	return true;
}

/* Where each of the model's parameters stands in the file. */
struct camera_members {
	struct member top[C_MAX_KEYS];   /* pose keys and top-level keys */
	struct member param[C_MAX_KEYS]; /* by parameter index; a group's members */
	const char *keys[C_MAX_KEYS];
	size_t nkeys;
};

static int top_index(const struct camera_members *cm, const char *top)
{
	for (size_t k = 0; k < cm->nkeys; k++)
		if (!strcmp(cm->keys[k], top))
			return (int)k;
	return -1;
}

/* The model's parameters from the camera object: each group's object read
 * with its members' keys, each value stored through the registry. */
static bool read_camera_params(struct loader *ld, const struct camera_model *mo,
			       struct camera_members *cm, struct srt_camera_desc *cam)
{
	for (int i = 0; i < mo->nparams; i++)
		cm->param[i] = (struct member){.key = mo->params[i].key};
	for (int i = 0; i < mo->nparams; i++) {
		const struct srt_camera_param *p = &mo->params[i];
		int t = top_index(cm, p->group ? p->group : p->key);
		if (t < 0 || !cm->top[t].node)
			continue;
		if (!p->group) {
			cm->param[i] = cm->top[t];
			continue;
		}
		bool first = true; /* the group is read at its first member */
		for (int j = 0; j < i; j++)
			first = first && !(mo->params[j].group && !strcmp(mo->params[j].group, p->group));
		if (!first)
			continue;
		const char *gkeys[C_MAX_KEYS];
		int gidx[C_MAX_KEYS];
		size_t gn = 0;
		for (int j = i; j < mo->nparams; j++) {
			if (mo->params[j].group && !strcmp(mo->params[j].group, p->group)) {
				gidx[gn] = j;
				gkeys[gn++] = mo->params[j].key;
			}
		}
		struct member gm[C_MAX_KEYS];
		char what[160], list[128] = "";
		for (size_t j = 0, len = 0; j < gn; j++)
			len += (size_t)snprintf(list + len, sizeof list - len, "%s%s", j ? ", " : "",
						gkeys[j]);
		snprintf(what, sizeof what, "the %s's %s, which takes %s", mo->title, p->group,
			 list);
		loader_push_member(ld, &cm->top[t]);
		if (!loader_read_members(ld, cm->top[t].node, what, gkeys, gn, gm))
			return false;
		loader_pop(ld);
		for (size_t j = 0; j < gn; j++)
			cm->param[gidx[j]] = gm[j];
	}
	for (int i = 0; i < mo->nparams; i++) {
		const struct srt_camera_param *p = &mo->params[i];
		if (!cm->param[i].node)
			continue;
		int t = p->group ? top_index(cm, p->group) : -1;
		if (t >= 0)
			loader_push_member(ld, &cm->top[t]);
		loader_push_member(ld, &cm->param[i]);
		if (!read_camera_param(ld, p, cm->param[i].node, cam))
			return false;
		loader_pop(ld);
		if (t >= 0)
			loader_pop(ld);
	}
	return true;
}

/* Points at the member the camera's set-up names (e->field), a group's
 * member inside its group. */
static bool fail_at_camera_field(struct loader *ld, const struct srt_error *e,
				 const struct camera_model *mo, struct camera_members *cm)
{
	const struct srt_camera_param *p = camera_model_param(mo, e->field);
	if (p && p->group) {
		int t = top_index(cm, p->group);
		int i = (int)(p - mo->params);
		if (t >= 0 && cm->top[t].node) {
			loader_push_member(ld, &cm->top[t]);
			return loader_fail_at_field(ld, e, &cm->param[i], 1);
		}
	}
	return loader_fail_at_field(ld, e, cm->top, cm->nkeys);
}

/* The keys of the other kind of camera, each refused with what to write
 * instead. */
static bool refuse_placement_keys(struct loader *ld, struct camera_members *c, bool rig)
{
	for (int k = C_POSITION; k < C_NPOSE; k++) {
		if (!c->top[k].node)
			continue;
		bool rig_key = k == C_NAME || k == C_WIDTH || k == C_HEIGHT || k == C_POSE;
		const char *why = NULL;
		if (k == C_MODEL)
			why = "the camera's model is its \"type\"";
		else if (rig && !rig_key)
			why = "a rig camera is placed by its \"pose\" in the rig's body frame "
			      "(body_from_camera), not by position, center, look_at, up or "
			      "direction";
		else if (!rig && (k == C_WIDTH || k == C_HEIGHT))
			why = "the image's size is render.width and render.height (a rig camera "
			      "may give its own)";
		else if (!rig && rig_key)
			why = "a camera of a \"rig\" has a name and a pose; this camera is "
			      "placed by position (or center), look_at and up";
		if (why) {
			loader_push_member(ld, &c->top[k]);
			return loader_fail(ld, true, SRT_ERR_INVALID, "%s", why);
		}
	}
	return true;
}

/* A rig camera's name, size and pose. */
static bool read_rig_keys(struct loader *ld, struct camera_members *c,
			  struct loader_rig_camera *rig)
{
	struct srt_rig_camera *rc = &rig->cam;
	/* an absent name is located at its camera, its path naming it */
	loader_push_member(ld, &c->top[C_NAME]);
	const cJSON *name = c->top[C_NAME].node;
	if (!name)
		return loader_fail(ld, false, SRT_ERR_INVALID,
				   "missing: a rig camera needs a name (letters, digits, '_' "
				   "and '-': its folder's)");
	if (!cJSON_IsString(name))
		return loader_fail_type(ld, name, "a string");
	if (strlen(name->valuestring) >= SRT_RIG_NAME_MAX)
		return loader_fail(ld, false, SRT_ERR_INVALID, "is longer than %d characters",
				   SRT_RIG_NAME_MAX - 1);
	snprintf(rc->name, sizeof rc->name, "%s", name->valuestring);
	rig->name_ordinal = c->top[C_NAME].ordinal;
	loader_pop(ld);
	return loader_get_int(ld, &c->top[C_WIDTH], 1, SRT_MAX_IMAGE_SIDE, &rc->width) &&
	       loader_get_int(ld, &c->top[C_HEIGHT], 1, SRT_MAX_IMAGE_SIDE, &rc->height) &&
	       loader_get_pose(ld, &c->top[C_POSE], "a pose (body_from_camera)",
			       &rc->body_from_camera);
}

bool loader_read_camera(struct loader *ld, const cJSON *node,
			const struct srt_render_settings *st,
			struct srt_camera_desc *cam, struct loader_rig_camera *rig)
{
	struct camera_members *c = &(struct camera_members){.nkeys = 0};
	c->nkeys = camera_keys(c->keys);
	if (c->nkeys == 0)
		return loader_fail(ld, false, SRT_ERR_STATE,
				   "the camera models have more keys than the loader holds (%d)",
				   C_MAX_KEYS);
	struct srt_vec3 dir = {0, 0, 0};
	if (!loader_read_members(ld, node, rig ? "a rig camera" : "the camera", c->keys,
				 c->nkeys, c->top) ||
	    !refuse_placement_keys(ld, c, rig != NULL))
		return false;
	if (c->top[C_TYPE].node) {
		const char *names[C_MAX_KEYS];
		const struct camera_model *models[C_MAX_KEYS];
		size_t n = camera_type_names(names, models);
		int type = -1;
		if (!loader_get_choice(ld, &c->top[C_TYPE], "camera type", names, n, &type))
			return false;
		cam->kind = models[type]->kind;
	}
	/* a camera object describes its model from that model's defaults */
	srt_camera_desc_reset(cam, cam->kind);
	const struct camera_model *mo = camera_model_of(cam->kind);
	char list[256];
	for (size_t k = C_NPOSE; k < c->nkeys; k++) {
		if (c->top[k].node && !model_has_key(mo, c->keys[k])) {
			model_keys_text(mo, list, sizeof list);
			loader_push_member(ld, &c->top[k]);
			return loader_fail(ld, true, SRT_ERR_INVALID,
					   "\"%s\" is not a parameter of the %s camera (its "
					   "parameters: %s; docs/cameras.md lists each model's)",
					   c->keys[k], mo->name, list[0] ? list : "none");
		}
	}
	if (c->top[C_CENTER].node && c->top[C_POSITION].node) {
		loader_push_member(ld, &c->top[C_CENTER]);
		return loader_fail(ld, true, SRT_ERR_INVALID,
				   "give either position (the thesis's: a pinhole's projection "
				   "rectangle) or center (the centre of projection), not both");
	}
	if (c->top[C_CENTER].node)
		cam->anchor = SRT_ANCHOR_CENTER;
	else if (c->top[C_POSITION].node)
		cam->anchor = SRT_ANCHOR_RECTANGLE;
	if (!loader_get_vec3(ld, &c->top[C_POSITION], &cam->position) ||
	    !loader_get_vec3(ld, &c->top[C_CENTER], &cam->position) ||
	    !loader_get_vec3(ld, &c->top[C_LOOK_AT], &cam->look_at) ||
	    !loader_get_vec3(ld, &c->top[C_UP], &cam->up) ||
	    !loader_get_vec3(ld, &c->top[C_DIRECTION], &dir) || !read_camera_params(ld, mo, c, cam))
		return false;
	if (rig) {
		rig->cam = (struct srt_rig_camera){.body_from_camera = srt_pose_identity()};
		if (!read_rig_keys(ld, c, rig))
			return false;
	}
	if (c->top[C_DIRECTION].node) {
		/* the view direction s_k itself, instead of a point to look at */
		loader_push_member(ld, &c->top[C_DIRECTION]);
		if (c->top[C_LOOK_AT].node)
			return loader_fail(ld, false, SRT_ERR_INVALID,
					   "give either look_at or direction, not both");
		if (!srt_camera_set_direction(cam, dir))
			return loader_fail(ld, false, SRT_ERR_INVALID,
					   "must not be the zero vector");
		loader_pop(ld);
	}
	/* the parameters the file gives, a group's by their own keys */
	const char *given[C_MAX_KEYS];
	size_t ngiven = 0;
	for (int i = 0; i < mo->nparams; i++)
		if (c->param[i].node)
			given[ngiven++] = mo->params[i].key;
	struct srt_error e;
	if (!srt_camera_check_given(cam->kind, given, ngiven, &e))
		return fail_at_camera_field(ld, &e, mo, c);
	if (rig) {
		/* the library's checks of a rig camera, its model's set-up among
		 * them, pointed at the key they name */
		rig->cam.desc = *cam;
		if (rig_camera_valid(&rig->cam, st, &e))
			return true;
		if (!strcmp(e.field, "body_from_camera"))
			snprintf(e.field, sizeof e.field, "pose");
		return fail_at_camera_field(ld, &e, mo, c);
	}
	/* the camera's set-up owns every check of the values (ranges, the
	 * zero-length direction, up parallel to it); run it now to point at
	 * the line */
	struct camera probe;
	if (!camera_init(&probe, cam, st->width, st->height, &e)) {
		/* position == look_at: blame look_at, or the position if only it
		 * is given */
		const struct member *at = c->top[C_CENTER].node ? &c->top[C_CENTER]
								 : &c->top[C_POSITION];
		if (!strcmp(e.field, "look_at") && !c->top[C_LOOK_AT].node && at->node) {
			loader_push_member(ld, at);
			return loader_fail(ld, false, e.code,
					   "equals look_at (zero-length view direction)");
		}
		if (!strcmp(e.field, "position") && c->top[C_CENTER].node)
			snprintf(e.field, sizeof e.field, "center");
		return fail_at_camera_field(ld, &e, mo, c);
	}
	return true;
}
