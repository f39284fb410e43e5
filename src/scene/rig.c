/* The scene's rig of named cameras (docs/datasets.md, "Rigs"): each of
 * any model, placed in the body frame by body_from_camera at its centre
 * of projection, the body placed in the world by world_from_body. A scene
 * without a rig has the one-camera rig of its own camera, "cam0", whose
 * camera frame is the body frame and whose body sits where that camera
 * is: at its centre of projection, which for the thesis's pinhole is the
 * pinhole, pinhole_distance ahead of its position (the projection
 * rectangle's centre), not the position itself. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "camera/camera.h"
#include "camera/model.h"
#include "core/error.h"
#include "math/pose.h"
#include "scene/scene_impl.h"

/* Names become folder and file names (cam0/000001.png): letters, digits,
 * '_' and '-' only, so that no name is a path, hidden, or needs quoting. */
static bool name_char(unsigned char c)
{
	return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
	       c == '_' || c == '-';
}

static bool name_valid(const char *name, struct srt_error *err)
{
	size_t n = strnlen(name, SRT_RIG_NAME_MAX);
	if (n == 0)
		return error_fail_field(err, SRT_ERR_INVALID, "name", "must not be empty");
	if (n == SRT_RIG_NAME_MAX)
		return error_fail_field(err, SRT_ERR_INVALID, "name",
					"is longer than %d characters", SRT_RIG_NAME_MAX - 1);
	for (size_t k = 0; k < n; k++) {
		unsigned char c = (unsigned char)name[k];
		if (name_char(c))
			continue;
		if (c > 32 && c < 127)
			return error_fail_field(err, SRT_ERR_INVALID, "name",
						"\"%s\": '%c' is not a letter, digit, '_' or '-' "
						"(a camera's name names its folder)",
						name, c);
		return error_fail_field(err, SRT_ERR_INVALID, "name",
					"character %zu (byte 0x%02x) is not a letter, digit, '_' "
					"or '-' (a camera's name names its folder)",
					k + 1, c);
	}
	return true;
}

bool rig_pose_valid(struct srt_pose p, const char *field, struct srt_error *err)
{
	if (!pose_finite(p))
		return error_fail_field(err, SRT_ERR_INVALID, field,
					"must be finite, with a non-zero quaternion");
	if (fabs(p.t.x) > SRT_MAX_COORD || fabs(p.t.y) > SRT_MAX_COORD ||
	    fabs(p.t.z) > SRT_MAX_COORD)
		return error_fail_field(err, SRT_ERR_INVALID, field,
					"its translation must be within +-%g", SRT_MAX_COORD);
	double norm = sqrt(p.q[0] * p.q[0] + p.q[1] * p.q[1] + p.q[2] * p.q[2] + p.q[3] * p.q[3]);
	if (fabs(norm - 1) > 1e-6)
		return error_fail_field(err, SRT_ERR_INVALID, field,
					"its quaternion's norm is %.9g, off 1 by %.3g (more "
					"than 1e-6)",
					norm, fabs(norm - 1));
	return true;
}

bool rig_camera_valid(const struct srt_rig_camera *c, const struct srt_render_settings *st,
		      struct srt_error *err)
{
	if (!name_valid(c->name, err))
		return false;
	if (c->width < 0 || c->width > SRT_MAX_IMAGE_SIDE)
		return error_fail_field(err, SRT_ERR_INVALID, "width",
					"must be 0 (the scene's) or from 1 to %d, got %d",
					SRT_MAX_IMAGE_SIDE, c->width);
	if (c->height < 0 || c->height > SRT_MAX_IMAGE_SIDE)
		return error_fail_field(err, SRT_ERR_INVALID, "height",
					"must be 0 (the scene's) or from 1 to %d, got %d",
					SRT_MAX_IMAGE_SIDE, c->height);
	if (!rig_pose_valid(c->body_from_camera, "body_from_camera", err))
		return false;
	if (!camera_model_of(c->desc.kind))
		return error_fail_field(err, SRT_ERR_INVALID, "type", "unknown camera model %d",
					(int)c->desc.kind);
	/* a lens focused on look_at has nothing to focus on: a rig camera's
	 * look_at is only a point on its axis */
	if (c->desc.kind == SRT_CAMERA_PINHOLE && c->desc.aperture > 0 &&
	    c->desc.focus_distance == 0)
		return error_fail_field(err, SRT_ERR_INVALID, "aperture",
					"a rig camera with an aperture needs a focus_distance "
					"(it has no look_at to focus on)");
	/* the model's own checks, wherever the pose puts it */
	struct srt_camera_desc d = c->desc;
	srt_camera_desc_place(&d, c->body_from_camera);
	struct camera probe;
	return camera_init(&probe, &d, c->width ? c->width : st->width,
			   c->height ? c->height : st->height, err);
}

/* The one-camera rig of the scene's camera. A thin lens that focuses on
 * look_at keeps that distance: placed by its pose, its look_at moves. */
static void own_camera(const struct srt_scene *s, struct srt_rig_camera *out)
{
	*out = (struct srt_rig_camera){.name = "cam0", .desc = s->camera,
				       .body_from_camera = srt_pose_identity()};
	if (s->camera.kind == SRT_CAMERA_PINHOLE && s->camera.aperture > 0 &&
	    s->camera.focus_distance == 0) {
		struct srt_camera *c = srt_camera_create(&s->camera, s->settings.width,
							 s->settings.height, NULL);
		const struct srt_camera_desc *d;
		if (c)
			out->desc.focus_distance = camera_of(c, &d)->focus_distance;
		srt_camera_destroy(c);
	}
}

int srt_scene_rig_count(const struct srt_scene *s)
{
	return s->nrig ? s->nrig : 1;
}

bool srt_scene_has_rig(const struct srt_scene *s)
{
	return s->nrig > 0;
}

bool srt_scene_rig_camera(const struct srt_scene *s, int index, struct srt_rig_camera *out)
{
	if (index < 0 || index >= srt_scene_rig_count(s))
		return false;
	if (s->nrig)
		*out = s->rig[index];
	else
		own_camera(s, out);
	return true;
}

struct srt_pose srt_scene_rig_body(const struct srt_scene *s)
{
	if (s->nrig)
		return s->rig_body;
	/* the camera made, so that its centre of projection is where its
	 * model puts it (the thesis's pinhole: ahead of position) */
	struct srt_camera *c = srt_camera_create(&s->camera, s->settings.width,
						 s->settings.height, NULL);
	struct srt_pose body = {.t = s->camera.position, .q = {0, 0, 0, 1}};
	if (c)
		body = srt_camera_pose(c);
	srt_camera_destroy(c);
	return body;
}

bool srt_scene_set_rig(struct srt_scene *s, const struct srt_rig_camera *cameras, int n,
		       struct srt_pose world_from_body, struct srt_error *err)
{
	if (n < 0 || n > SRT_RIG_MAX_CAMERAS)
		return error_fail_field(err, SRT_ERR_INVALID, "cameras",
					"a rig holds 1 to %d cameras, got %d", SRT_RIG_MAX_CAMERAS,
					n);
	if (n > 0 && !rig_pose_valid(world_from_body, "world_from_body", err))
		return false;
	for (int i = 0; i < n; i++) {
		if (!rig_camera_valid(&cameras[i], &s->settings, err)) {
			error_prefix(err, "rig camera %d: ", i);
			return false;
		}
		for (int j = 0; j < i; j++)
			if (!strcmp(cameras[j].name, cameras[i].name))
				return error_fail_field(err, SRT_ERR_INVALID, "name",
							"cameras %d and %d are both named \"%s\"",
							j, i, cameras[i].name);
	}
	for (int i = 0; i < n; i++)
		s->rig[i] = cameras[i];
	s->nrig = n;
	s->rig_body = n ? world_from_body : srt_pose_identity();
	return true;
}

bool srt_scene_rig_camera_at(const struct srt_scene *s, int index,
			     struct srt_pose world_from_body, struct srt_camera_desc *desc,
			     int *width, int *height, struct srt_error *err)
{
	struct srt_rig_camera rc;
	if (!srt_scene_rig_camera(s, index, &rc))
		return error_fail(err, SRT_ERR_INVALID, "rig camera %d: the rig has %d cameras",
				  index, srt_scene_rig_count(s));
	if (!rig_pose_valid(world_from_body, "world_from_body", err))
		return false;
	/* world_from_camera = world_from_body * body_from_camera */
	struct srt_pose world_from_camera = srt_pose_compose(world_from_body, rc.body_from_camera);
	struct srt_camera_desc d = rc.desc;
	if (!srt_camera_desc_place(&d, world_from_camera))
		return error_fail_field(err, SRT_ERR_INVALID, "world_from_body",
					"places rig camera \"%s\" at a non-finite pose", rc.name);
	*desc = d;
	if (width)
		*width = rc.width ? rc.width : s->settings.width;
	if (height)
		*height = rc.height ? rc.height : s->settings.height;
	return true;
}
