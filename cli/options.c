/* Command-line parsing: each option checked for its own form here; the
 * library checks how the values fit the camera model and the scene. */
#include "options.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char usage[] =
	"usage: sewerrt [SCENE.json] [options]\n"
	"Renders SCENE (the built-in thesis comparison scene when none is given).\n"
	"\n"
	"Output:\n"
	"  -o, --output FILE        image to write (.png sRGB, .pfm linear; default sewerrt.png)\n"
	"      --mask FILE          the validity mask (255 / 1 where the camera gives a ray)\n"
	"      --aov KIND:FILE      ground truth of each pixel's centre ray, KIND one of\n"
	"                           distance, depth, normal, id, position, mask (.pfm exact, .png preview);\n"
	"                           may be repeated\n"
	"      --camera-file FILE   the camera's intrinsics and extrinsics as JSON\n"
	"Image and sampling:\n"
	"      --width N, --height N  image size in pixels\n"
	"      --samples N          samples a pixel, stratified and jittered (default 1: the centre)\n"
	"      --filter F           box | tent (pixel filter for --samples)\n"
	"      --seed N             jitter seed (the image depends on it, not on --threads)\n"
	"      --adaptive[=T]       adaptive subsampling in 8x8 blocks, colour threshold T\n"
	"                           (default 0.03); prints the share of pixels traced\n"
	"Camera (docs/cameras.md gives every model's formula):\n"
	"      --camera MODEL       plain | pinhole | fisheye (= fisheye180) | fisheye360 |\n"
	"                           kannala-brandt | double-sphere | ucm | eucm |\n"
	"                           (or kannala_brandt, double_sphere, as in scene files)\n"
	"                           equirectangular | cylindrical\n"
	"      --law LAW            fisheye law: orthographic | equidistant | equisolid |\n"
	"                           stereographic\n"
	"      --circle C           fisheye image circle: inscribed | width (= fill_width) |\n"
	"                           diagonal\n"
	"      --fov DEG            field of view (pinhole: horizontal; fisheyes: across the\n"
	"                           image circle; panoramas: horizontal)\n"
	"      --vfov DEG           panoramas' vertical field of view\n"
	"      --position X,Y,Z     camera position P_k\n"
	"      --look-at X,Y,Z      point the camera looks at\n"
	"      --direction X,Y,Z    view direction instead (kept when --position moves)\n"
	"      --up X,Y,Z           camera up vector\n"
	"      --real-width W       projection rectangle width (plain, pinhole)\n"
	"      --pinhole-distance D pinhole distance d_s (instead of --fov)\n"
	"      --intrinsics FX,FY,CX,CY  focal lengths and principal point in pixels\n"
	"      --distortion K1,K2,P1,P2[,K3]  pinhole: OpenCV radial-tangential, in OpenCV's order\n"
	"                 K1,K2,K3,K4        kannala-brandt: the theta polynomial\n"
	"      --xi X, --alpha A, --beta B  double-sphere (xi, alpha), ucm (alpha), eucm (alpha, beta);\n"
	"                           --camera starts these at alpha 0.6 (eucm: beta 1)\n"
	"      --aperture A         thin lens diameter (pinhole; 0 = pinhole)\n"
	"      --focus-distance D   thin lens focus distance along the view axis\n"
	"Tracing:\n"
	"      --depth N            recursion depth limit (0 = primary rays only)\n"
	"      --threads N          worker threads (default: all cores)\n"
	"      --min-weight W       skip secondary rays lighter than W (0..1; 0 = none)\n"
	"      --accel A            bvh (default) | linear (the thesis's walk over the objects)\n"
	"      --no-bounds          linear walk without the bounding-sphere tests\n"
	"  -h, --help               this text\n"
	"      --version            the version\n";

enum {
	OPT_MASK = 256, OPT_AOV, OPT_CAMERA_FILE, OPT_WIDTH, OPT_HEIGHT, OPT_SAMPLES,
	OPT_FILTER, OPT_SEED, OPT_ADAPTIVE, OPT_CAMERA, OPT_LAW, OPT_CIRCLE, OPT_FOV,
	OPT_VFOV, OPT_POSITION, OPT_LOOK_AT, OPT_DIRECTION, OPT_UP, OPT_REAL_WIDTH,
	OPT_PINHOLE_DISTANCE, OPT_INTRINSICS, OPT_DISTORTION, OPT_XI, OPT_ALPHA, OPT_BETA,
	OPT_APERTURE, OPT_FOCUS, OPT_DEPTH, OPT_THREADS, OPT_MIN_WEIGHT, OPT_ACCEL,
	OPT_NO_BOUNDS, OPT_VERSION
};

static const struct option long_options[] = {
	{"output", required_argument, NULL, 'o'},
	{"mask", required_argument, NULL, OPT_MASK},
	{"aov", required_argument, NULL, OPT_AOV},
	{"camera-file", required_argument, NULL, OPT_CAMERA_FILE},
	{"width", required_argument, NULL, OPT_WIDTH},
	{"height", required_argument, NULL, OPT_HEIGHT},
	{"samples", required_argument, NULL, OPT_SAMPLES},
	{"filter", required_argument, NULL, OPT_FILTER},
	{"seed", required_argument, NULL, OPT_SEED},
	{"adaptive", optional_argument, NULL, OPT_ADAPTIVE},
	{"camera", required_argument, NULL, OPT_CAMERA},
	{"law", required_argument, NULL, OPT_LAW},
	{"circle", required_argument, NULL, OPT_CIRCLE},
	{"fov", required_argument, NULL, OPT_FOV},
	{"vfov", required_argument, NULL, OPT_VFOV},
	{"position", required_argument, NULL, OPT_POSITION},
	{"look-at", required_argument, NULL, OPT_LOOK_AT},
	{"direction", required_argument, NULL, OPT_DIRECTION},
	{"up", required_argument, NULL, OPT_UP},
	{"real-width", required_argument, NULL, OPT_REAL_WIDTH},
	{"pinhole-distance", required_argument, NULL, OPT_PINHOLE_DISTANCE},
	{"intrinsics", required_argument, NULL, OPT_INTRINSICS},
	{"distortion", required_argument, NULL, OPT_DISTORTION},
	{"xi", required_argument, NULL, OPT_XI},
	{"alpha", required_argument, NULL, OPT_ALPHA},
	{"beta", required_argument, NULL, OPT_BETA},
	{"aperture", required_argument, NULL, OPT_APERTURE},
	{"focus-distance", required_argument, NULL, OPT_FOCUS},
	{"depth", required_argument, NULL, OPT_DEPTH},
	{"threads", required_argument, NULL, OPT_THREADS},
	{"min-weight", required_argument, NULL, OPT_MIN_WEIGHT},
	{"accel", required_argument, NULL, OPT_ACCEL},
	{"no-bounds", no_argument, NULL, OPT_NO_BOUNDS},
	{"help", no_argument, NULL, 'h'},
	{"version", no_argument, NULL, OPT_VERSION},
	{NULL, 0, NULL, 0},
};

static bool parse_int(const char *opt, const char *s, long lo, long hi, int *out)
{
	char *end;
	errno = 0;
	long v = strtol(s, &end, 10);
	if (errno || end == s || *end || v < lo || v > hi) {
		fprintf(stderr, "sewerrt: %s: '%s' is not a whole number in %ld..%ld\n",
			opt, s, lo, hi);
		return false;
	}
	*out = (int)v;
	return true;
}

static bool parse_double(const char *opt, const char *s, double *out)
{
	char *end;
	errno = 0;
	double v = strtod(s, &end);
	if (errno || end == s || *end || !isfinite(v)) {
		fprintf(stderr, "sewerrt: %s: '%s' is not a number in range\n", opt, s);
		return false;
	}
	*out = v;
	return true;
}

/* A number that must be > 0 (or >= 0 when zero_ok). */
static bool parse_positive(const char *opt, const char *s, bool zero_ok, double *out)
{
	if (!parse_double(opt, s, out))
		return false;
	if (*out > 0 || (zero_ok && *out == 0))
		return true;
	fprintf(stderr, "sewerrt: %s: %s must be %s 0\n", opt, s, zero_ok ? ">=" : ">");
	return false;
}

/* Comma-separated finite numbers: between lo and hi of them. */
static int parse_list(const char *opt, const char *s, double *v, int lo, int hi)
{
	const char *p = s;
	int n = 0;
	for (;;) {
		char *end;
		errno = 0;
		double x = strtod(p, &end);
		if (errno || end == p || (*end != ',' && *end != '\0') || !isfinite(x) ||
		    n == hi)
			break;
		v[n++] = x;
		if (*end == '\0') {
			if (n >= lo)
				return n;
			break;
		}
		p = end + 1;
	}
	if (lo == hi)
		fprintf(stderr, "sewerrt: %s: '%s' is not %d finite numbers separated by commas\n",
			opt, s, lo);
	else
		fprintf(stderr, "sewerrt: %s: '%s' is not %d to %d finite numbers separated "
				"by commas\n", opt, s, lo, hi);
	return -1;
}

static bool parse_vec3(const char *opt, const char *s, struct srt_vec3 *out)
{
	double v[3];
	if (parse_list(opt, s, v, 3, 3) != 3)
		return false;
	*out = (struct srt_vec3){v[0], v[1], v[2]};
	return true;
}

struct name {
	const char *name;
	int value;
};

static int parse_name(const char *opt, const char *s, const struct name *names, size_t n)
{
	for (size_t k = 0; k < n; k++)
		if (!strcmp(s, names[k].name))
			return names[k].value;
	fprintf(stderr, "sewerrt: %s: '%s' is not one of", opt, s);
	for (size_t k = 0; k < n; k++)
		fprintf(stderr, "%s %s", k ? "," : "", names[k].name);
	fputc('\n', stderr);
	return -1;
}

#define NAMES(a) a, sizeof a / sizeof a[0]

static const struct name cameras[] = {
	{"plain", SRT_CAMERA_PLAIN},
	{"pinhole", SRT_CAMERA_PINHOLE},
	{"fisheye", SRT_CAMERA_FISHEYE},
	{"fisheye180", SRT_CAMERA_FISHEYE},
	{"fisheye360", SRT_CAMERA_FISHEYE360},
	{"kannala-brandt", SRT_CAMERA_KANNALA_BRANDT},
	{"kannala_brandt", SRT_CAMERA_KANNALA_BRANDT},
	{"double-sphere", SRT_CAMERA_DOUBLE_SPHERE},
	{"double_sphere", SRT_CAMERA_DOUBLE_SPHERE},
	{"ucm", SRT_CAMERA_UCM},
	{"eucm", SRT_CAMERA_EUCM},
	{"equirectangular", SRT_CAMERA_EQUIRECTANGULAR},
	{"cylindrical", SRT_CAMERA_CYLINDRICAL},
};
static const struct name laws[] = {
	{"orthographic", SRT_FISHEYE_ORTHOGRAPHIC},
	{"equidistant", SRT_FISHEYE_EQUIDISTANT},
	{"equisolid", SRT_FISHEYE_EQUISOLID},
	{"stereographic", SRT_FISHEYE_STEREOGRAPHIC},
};
static const struct name circles[] = {
	{"inscribed", SRT_CIRCLE_INSCRIBED},
	{"width", SRT_CIRCLE_FILL_WIDTH},
	{"fill_width", SRT_CIRCLE_FILL_WIDTH},
	{"diagonal", SRT_CIRCLE_DIAGONAL},
};
static const struct name filters[] = {
	{"box", SRT_FILTER_BOX},
	{"tent", SRT_FILTER_TENT},
};
static const struct name accels[] = {
	{"bvh", SRT_ACCEL_BVH},
	{"linear", SRT_ACCEL_LINEAR},
};
static const struct name aovs[] = {
	{"distance", SRT_OUTPUT_DISTANCE}, {"depth", SRT_OUTPUT_DEPTH},
	{"normal", SRT_OUTPUT_NORMAL},     {"id", SRT_OUTPUT_OBJECT_ID},
	{"position", SRT_OUTPUT_POSITION}, {"mask", SRT_OUTPUT_MASK},
};

static bool add_output(struct options *o, enum srt_output_kind kind, const char *path)
{
	if (o->noutputs == CLI_MAX_OUTPUTS) {
		fprintf(stderr, "sewerrt: at most %d output files\n", CLI_MAX_OUTPUTS);
		return false;
	}
	o->outputs[o->noutputs++] = (struct srt_output){kind, path};
	return true;
}

static bool parse_aov(struct options *o, char *arg)
{
	char *colon = strchr(arg, ':');
	if (!colon || colon == arg || !colon[1]) {
		fprintf(stderr, "sewerrt: --aov: '%s' is not KIND:FILE (e.g. depth:depth.pfm)\n",
			arg);
		return false;
	}
	*colon = '\0';
	int kind = parse_name("--aov", arg, NAMES(aovs));
	*colon = ':';
	return kind >= 0 && add_output(o, (enum srt_output_kind)kind, colon + 1);
}

static bool parse_one(struct options *o, int c, char *arg)
{
	struct cli_camera *k = &o->cam;
	switch (c) {
	case 'o': o->outputs[0].path = arg; return true;
	case OPT_MASK: return add_output(o, SRT_OUTPUT_MASK, arg);
	case OPT_AOV: return parse_aov(o, arg);
	case OPT_CAMERA_FILE: return add_output(o, SRT_OUTPUT_CAMERA, arg);
	case OPT_WIDTH: return parse_int("--width", arg, 1, SRT_MAX_IMAGE_SIDE, &o->width);
	case OPT_HEIGHT: return parse_int("--height", arg, 1, SRT_MAX_IMAGE_SIDE, &o->height);
	case OPT_SAMPLES: return parse_int("--samples", arg, 1, SRT_MAX_SAMPLES, &o->samples);
	case OPT_FILTER: return (o->filter = parse_name("--filter", arg, NAMES(filters))) >= 0;
	case OPT_SEED: {
		char *end;
		errno = 0;
		long long v = strtoll(arg, &end, 10);
		if (errno || end == arg || *end || v < 0) {
			fprintf(stderr, "sewerrt: --seed: '%s' is not a whole number >= 0\n", arg);
			return false;
		}
		o->seed = v;
		return true;
	}
	case OPT_ADAPTIVE:
		if (!arg) {
			o->adaptive = CLI_ADAPTIVE_DEFAULT;
			return true;
		}
		return parse_positive("--adaptive", arg, false, &o->adaptive);
	case OPT_CAMERA: return (k->kind = parse_name("--camera", arg, NAMES(cameras))) >= 0;
	case OPT_LAW: return (k->law = parse_name("--law", arg, NAMES(laws))) >= 0;
	case OPT_CIRCLE: return (k->circle = parse_name("--circle", arg, NAMES(circles))) >= 0;
	case OPT_FOV: return parse_positive("--fov", arg, false, &k->fov);
	case OPT_VFOV: return parse_positive("--vfov", arg, false, &k->vfov);
	case OPT_POSITION: return k->has_position = parse_vec3("--position", arg, &k->position);
	case OPT_LOOK_AT: return k->has_look_at = parse_vec3("--look-at", arg, &k->look_at);
	case OPT_UP: return k->has_up = parse_vec3("--up", arg, &k->up);
	case OPT_DIRECTION:
		if (!(k->has_direction = parse_vec3("--direction", arg, &k->direction)))
			return false;
		if (!k->direction.x && !k->direction.y && !k->direction.z) {
			fprintf(stderr, "sewerrt: --direction: must not be the zero vector\n");
			return false;
		}
		return true;
	case OPT_REAL_WIDTH: return parse_positive("--real-width", arg, false, &k->real_width);
	case OPT_PINHOLE_DISTANCE:
		return parse_positive("--pinhole-distance", arg, false, &k->pinhole_distance);
	case OPT_INTRINSICS:
		return k->has_intrinsics = parse_list("--intrinsics", arg, k->intrinsics, 4, 4) == 4;
	case OPT_DISTORTION:
		k->ndistortion = parse_list("--distortion", arg, k->distortion, 4, 5);
		return k->has_distortion = k->ndistortion > 0;
	case OPT_XI: return parse_double("--xi", arg, &k->xi);
	case OPT_ALPHA: return parse_double("--alpha", arg, &k->alpha);
	case OPT_BETA: return parse_double("--beta", arg, &k->beta);
	case OPT_APERTURE: return parse_positive("--aperture", arg, true, &k->aperture);
	case OPT_FOCUS: return parse_positive("--focus-distance", arg, false, &k->focus_distance);
	case OPT_DEPTH: return parse_int("--depth", arg, 0, SRT_MAX_DEPTH, &o->depth);
	case OPT_THREADS: return parse_int("--threads", arg, 1, 1024, &o->threads);
	case OPT_MIN_WEIGHT:
		if (!parse_double("--min-weight", arg, &o->min_weight))
			return false;
		if (!(o->min_weight >= 0 && o->min_weight <= 1)) {
			fprintf(stderr, "sewerrt: --min-weight: %s is outside 0..1\n", arg);
			return false;
		}
		return true;
	case OPT_ACCEL: return (o->accel = parse_name("--accel", arg, NAMES(accels))) >= 0;
	case OPT_NO_BOUNDS: o->no_bounds = true; return true;
	}
	return false;
}

int options_parse(int argc, char **argv, struct options *o)
{
	*o = (struct options){
		.outputs = {{SRT_OUTPUT_COLOR, "sewerrt.png"}}, .noutputs = 1,
		.width = -1, .height = -1, .depth = -1, .threads = -1, .samples = -1,
		.filter = -1, .accel = -1, .seed = -1, .adaptive = NAN, .min_weight = NAN,
		.cam = {.kind = -1, .law = -1, .circle = -1, .fov = NAN, .vfov = NAN,
			.real_width = NAN, .pinhole_distance = NAN, .xi = NAN, .alpha = NAN,
			.beta = NAN, .aperture = NAN, .focus_distance = NAN},
	};
	int c;
	opterr = 0;
	while ((c = getopt_long(argc, argv, ":o:h", long_options, NULL)) != -1) {
		switch (c) {
		case 'h': fputs(usage, stdout); return 1;
		case OPT_VERSION: printf("sewerrt %s\n", SRT_VERSION_STRING); return 1;
		case ':':
			fprintf(stderr, "sewerrt: %s needs a value (see --help)\n", argv[optind - 1]);
			return 2;
		case '?':
			if (optopt)
				fprintf(stderr, "sewerrt: unknown option '-%c' (see --help)\n", optopt);
			else
				fprintf(stderr, "sewerrt: unknown option '%s' (see --help)\n",
					argv[optind - 1]);
			return 2;
		default:
			if (!parse_one(o, c, optarg))
				return 2;
		}
	}
	if (o->cam.has_look_at && o->cam.has_direction) {
		fprintf(stderr, "sewerrt: give either --look-at or --direction, not both\n");
		return 2;
	}
	for (int k = optind; k < argc; k++) {
		char *end;
		strtod(argv[k], &end);
		if (end != argv[k] && !*end) {
			fprintf(stderr, "sewerrt: '%s' is a number, not a scene file (a value for "
					"--adaptive is written --adaptive=%s)\n", argv[k], argv[k]);
			return 2;
		}
	}
	if (optind < argc)
		o->scene_path = argv[optind++];
	if (optind < argc) {
		fprintf(stderr, "sewerrt: one scene file at most, got '%s' too\n", argv[optind]);
		return 2;
	}
	return 0;
}
