/* The command line: what each option sets, parsed before anything runs. */
#ifndef SEWERRT_CLI_OPTIONS_H
#define SEWERRT_CLI_OPTIONS_H

#include "sewerrt/sewerrt.h"

#define CLI_MAX_OUTPUTS 8

#define CLI_MAX_CAMERA_OPTIONS 32
/* distinct camera model options across the registry */
#define CLI_MAX_OPTIONS 64

/* The camera as the command line gives it: the model and pose, and each
 * model option (--fov, --intrinsics, ...: whatever the registry lists) as
 * given, applied once the model is known. */
struct cli_camera {
	int kind;                         /* -1: not given */
	bool has_position, has_center, has_look_at, has_direction, has_up;
	struct srt_vec3 position, center, look_at, direction, up;
	size_t nparams;
	struct cli_param {
		const char *option;       /* "fov", "intrinsics", "focus-distance" */
		const char *arg;
	} params[CLI_MAX_CAMERA_OPTIONS];
};

/* `sewerrt dataset`: where the body goes and what is written. */
struct cli_dataset {
	const char *trajectory;           /* --trajectory FILE */
	bool has_orbit, has_line;
	double orbit[5];                  /* --orbit CX,CY,CZ,R[,H] */
	int norbit;
	double line[6];                   /* --line X0,Y0,Z0,X1,Y1,Z1 */
	int frames;                       /* --frames N; -1: not given */
	double fps;                       /* --fps F; NAN: not given */
	bool normalise;                   /* --normalise-quaternions */
	unsigned files;                   /* --files LIST; 0: not given */
	unsigned exports;                 /* --export LIST; 0: not given */
	bool no_exports;                  /* --export none */
	bool overwrite, resume;
};

struct options {
	bool dataset;                     /* `sewerrt dataset SCENE -o DIR` */
	bool preview;                     /* `sewerrt view` or --preview: the window */
	bool has_output;                  /* -o given (the preview: its folder) */
	struct cli_dataset ds;
	const char *scene_path;
	struct srt_output outputs[CLI_MAX_OUTPUTS];
	size_t noutputs;
	int width, height, depth, threads, samples; /* -1: not given */
	int filter, accel;                /* -1: not given */
	long long seed;                   /* -1: not given */
	double adaptive;                  /* NAN: not given */
	double min_weight;                /* NAN: not given */
	bool no_bounds;
	bool force;                       /* --force: replace read-only outputs */
	bool allow_long;                  /* --allow-long: past SRT_WORK_LIMIT */
	bool quiet;                       /* --quiet: errors only */
	bool progress;                    /* --progress: from the start, however short */
	bool half;                        /* --half: .exr outputs in half floats */
	double depth_scale;               /* --depth-scale; NAN: not given */
	const char *corners;              /* --corners FILE: targets' corners, JSON */
	const char *target_yaml;          /* --target-yaml FILE: Kalibr's target YAML */
	struct cli_camera cam;
};

/* 0: parsed; 1: --help or --version answered; 2: a usage error, said. */
int options_parse(int argc, char **argv, struct options *o);

/* Comma-separated finite numbers into v: between lo and hi of them; their
 * count, or -1 (said, naming opt). */
int cli_parse_list(const char *opt, const char *s, double *v, int lo, int hi);

/* Applies the command line over the scene's camera and settings; false
 * (said) when they do not fit together, an option the camera model does
 * not take among them. */
bool options_apply(const struct options *o, struct srt_camera_desc *cam,
		   struct srt_render_settings *st);

/* The command-line option that gave field (a parameter of model kind, or
 * a member of its group), or NULL when the field came from elsewhere. */
const char *options_option_for(const struct options *o, enum srt_camera_kind kind,
			       const char *field);

/* The command-line option of a camera parameter: its group's or its own
 * key, '_' written '-' ("focus_distance": focus-distance). */
void cli_option_name(const struct srt_camera_param *p, char *buf, size_t size);

/* Makes cam's model kind as --camera does: the new model starts from its
 * own defaults, keeping the pose; the plain and pinhole cameras also keep
 * the projection rectangle. Nothing when cam is of model kind already. */
void cli_camera_switch(struct srt_camera_desc *cam, enum srt_camera_kind kind);

/* A pinhole scene viewed plain (cam, of the plain model): frame what the
 * pinhole frames at the look-at distance, rather than its small sensor. */
void cli_plain_from_pinhole(struct srt_camera_desc *cam, const struct srt_camera_desc *pinhole,
			    int w, int h);

/* Resets parameter or group key of cam's model to its default (the other
 * of an exclusive pair, when one is given). */
void cli_reset_param(struct srt_camera_desc *cam, const char *key);

/* The adaptive threshold --adaptive takes without a value. */
#define CLI_ADAPTIVE_DEFAULT 0.03

#endif
