/* The command line over the scene file's camera and settings. */
#include <math.h>
#include <stdio.h>

#include "options.h"

static unsigned aov_of(enum srt_output_kind kind)
{
	switch (kind) {
	case SRT_OUTPUT_DISTANCE: return SRT_AOV_DISTANCE;
	case SRT_OUTPUT_DEPTH: return SRT_AOV_DEPTH;
	case SRT_OUTPUT_NORMAL: return SRT_AOV_NORMAL;
	case SRT_OUTPUT_OBJECT_ID: return SRT_AOV_OBJECT_ID;
	case SRT_OUTPUT_POSITION: return SRT_AOV_POSITION;
	default: return 0;
	}
}

static void set_if(double *field, double v)
{
	if (!isnan(v))
		*field = v;
}

static bool apply_distortion(const struct cli_camera *k, struct srt_camera_desc *cam)
{
	const double *d = k->distortion;
	if (cam->kind == SRT_CAMERA_PINHOLE) {
		/* OpenCV's order: k1, k2, p1, p2[, k3] */
		cam->k1 = d[0];
		cam->k2 = d[1];
		cam->p1 = d[2];
		cam->p2 = d[3];
		cam->k3 = k->ndistortion == 5 ? d[4] : 0.0;
		return true;
	}
	if (cam->kind == SRT_CAMERA_KANNALA_BRANDT) {
		if (k->ndistortion != 4) {
			fprintf(stderr, "sewerrt: --distortion: kannala-brandt takes 4 "
					"coefficients K1,K2,K3,K4, got %d\n", k->ndistortion);
			return false;
		}
		cam->k1 = d[0];
		cam->k2 = d[1];
		cam->k3 = d[2];
		cam->k4 = d[3];
		return true;
	}
	fprintf(stderr, "sewerrt: --distortion: applies to the pinhole and kannala-brandt "
			"cameras only\n");
	return false;
}

/* A pinhole scene viewed plain: frame what the pinhole frames at the
 * look-at distance, rather than its small sensor. */
static void plain_from_pinhole(struct srt_camera_desc *cam)
{
	double dx = cam->look_at.x - cam->position.x;
	double dy = cam->look_at.y - cam->position.y;
	double dz = cam->look_at.z - cam->position.z;
	double dist = sqrt(dx * dx + dy * dy + dz * dz);
	double tan_half = cam->fov_deg > 0 ? tan(cam->fov_deg * 3.14159265358979323846 / 360)
					   : cam->real_width / 2 / cam->pinhole_distance;
	cam->real_width = 2 * dist * tan_half;
	cam->real_height = 0;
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
		st->aovs |= aov_of(o->outputs[k].kind);

	const struct cli_camera *k = &o->cam;
	enum srt_camera_kind from = cam->kind;
	if (k->kind >= 0 && (enum srt_camera_kind)k->kind != cam->kind) {
		/* a new model starts from its own defaults, keeping the pose */
		struct srt_camera_desc fresh = {
			.kind = (enum srt_camera_kind)k->kind, .position = cam->position,
			.look_at = cam->look_at, .up = cam->up, .real_width = cam->real_width,
			.real_height = cam->real_height,
			.pinhole_distance = cam->pinhole_distance, .fov_deg = cam->fov_deg,
		};
		bool flat = fresh.kind == SRT_CAMERA_PINHOLE || fresh.kind == SRT_CAMERA_PLAIN;
		bool was_flat = cam->kind == SRT_CAMERA_PINHOLE || cam->kind == SRT_CAMERA_PLAIN;
		if (!flat)
			fresh.fov_deg = 0; /* the pinhole's fov is no fisheye's */
		else if (!was_flat) {
			fresh.fov_deg = 60; /* a fisheye's field is no pinhole's */
			fresh.pinhole_distance = 0;
			if (!(fresh.real_width > 0))
				fresh.real_width = 2;
		}
		/* alpha 0 is the pinhole's limit of the sphere models, with no
		 * field beyond 180 degrees: start from a true fisheye */
		if (fresh.kind == SRT_CAMERA_UCM || fresh.kind == SRT_CAMERA_EUCM ||
		    fresh.kind == SRT_CAMERA_DOUBLE_SPHERE)
			fresh.alpha = CLI_SPHERE_ALPHA;
		if (fresh.kind == SRT_CAMERA_EUCM)
			fresh.beta = 1.0;
		*cam = fresh;
	}
	if (k->has_position)
		cam->position = k->position;
	if (k->has_look_at)
		cam->look_at = k->look_at;
	if (k->has_direction)
		srt_camera_set_direction(cam, k->direction); /* non-zero: parsed so */
	if (k->has_up)
		cam->up = k->up;
	if (k->law >= 0)
		cam->law = (enum srt_fisheye_law)k->law;
	if (k->circle >= 0)
		cam->circle = (enum srt_image_circle)k->circle;
	set_if(&cam->fov_deg, k->fov);
	set_if(&cam->vfov_deg, k->vfov);
	if (!isnan(k->pinhole_distance)) {
		cam->pinhole_distance = k->pinhole_distance;
		if (isnan(k->fov))
			cam->fov_deg = 0; /* the distance decides */
	}
	if (k->has_intrinsics) {
		cam->fx = k->intrinsics[0];
		cam->fy = k->intrinsics[1];
		cam->cx = k->intrinsics[2];
		cam->cy = k->intrinsics[3];
	}
	if (k->has_distortion && !apply_distortion(k, cam))
		return false;
	set_if(&cam->xi, k->xi);
	set_if(&cam->alpha, k->alpha);
	set_if(&cam->beta, k->beta);
	set_if(&cam->aperture, k->aperture);
	set_if(&cam->focus_distance, k->focus_distance);
	if (!isnan(k->real_width)) {
		cam->real_width = k->real_width;
		cam->real_height = 0;
	} else if (from == SRT_CAMERA_PINHOLE && cam->kind == SRT_CAMERA_PLAIN &&
		   (cam->fov_deg > 0 || cam->pinhole_distance > 0)) {
		plain_from_pinhole(cam);
	}
	return true;
}
