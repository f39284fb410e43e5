/* The command line: what each option sets, parsed before anything runs. */
#ifndef SEWERRT_CLI_OPTIONS_H
#define SEWERRT_CLI_OPTIONS_H

#include "sewerrt/sewerrt.h"

#define CLI_MAX_OUTPUTS 8

/* A camera field the command line sets; "has" tells it was given. */
struct cli_camera {
	int kind, law, circle;            /* -1: not given */
	bool has_position, has_look_at, has_direction, has_up;
	struct srt_vec3 position, look_at, direction, up;
	double fov, vfov, real_width, pinhole_distance; /* NAN: not given */
	bool has_intrinsics, has_distortion;
	double intrinsics[4];             /* fx, fy, cx, cy */
	double distortion[5];
	int ndistortion;
	double xi, alpha, beta, aperture, focus_distance; /* NAN: not given */
};

struct options {
	const char *scene_path;
	struct srt_output outputs[CLI_MAX_OUTPUTS];
	size_t noutputs;
	int width, height, depth, threads, samples; /* -1: not given */
	int filter, accel;                /* -1: not given */
	long long seed;                   /* -1: not given */
	double adaptive;                  /* NAN: not given */
	double min_weight;                /* NAN: not given */
	bool no_bounds;
	struct cli_camera cam;
};

/* 0: parsed; 1: --help or --version answered; 2: a usage error, said. */
int options_parse(int argc, char **argv, struct options *o);

/* Applies the command line over the scene's camera and settings; false
 * (said) when they do not fit together. */
bool options_apply(const struct options *o, struct srt_camera_desc *cam,
		   struct srt_render_settings *st);

/* The alpha that --camera ucm, eucm or double-sphere starts from. */
#define CLI_SPHERE_ALPHA 0.6

/* The adaptive threshold --adaptive takes without a value. */
#define CLI_ADAPTIVE_DEFAULT 0.03

#endif
