/* Command-line parsing: each option checked for its own form here; the
 * library checks how the values fit the camera model and the scene. */
#include "options.h"
#include "help.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <ctype.h>

enum {
	OPT_MASK = 256, OPT_AOV, OPT_CAMERA_FILE, OPT_WIDTH, OPT_HEIGHT, OPT_SAMPLES,
	OPT_FILTER, OPT_SEED, OPT_ADAPTIVE, OPT_CAMERA, OPT_POSITION, OPT_CENTER, OPT_LOOK_AT,
	OPT_DIRECTION, OPT_UP, OPT_DEPTH, OPT_THREADS, OPT_MIN_WEIGHT, OPT_ACCEL,
	OPT_NO_BOUNDS, OPT_VERSION, OPT_FORCE, OPT_ALLOW_LONG, OPT_QUIET, OPT_PROGRESS, OPT_DEPTH16,
	OPT_DEPTH_SCALE, OPT_HALF, OPT_PREVIEW, OPT_CORNERS, OPT_TARGET_YAML,
	/* sewerrt dataset alone */
	OPT_TRAJECTORY, OPT_ORBIT, OPT_LINE, OPT_FRAMES, OPT_FPS, OPT_NORMALISE, OPT_FILES,
	OPT_EXPORT, OPT_OVERWRITE, OPT_RESUME,
	OPT_PARAM /* + the index of a camera model option */
};

static const struct option fixed_options[] = {
	{"output", required_argument, NULL, 'o'},
	{"mask", required_argument, NULL, OPT_MASK},
	{"aov", required_argument, NULL, OPT_AOV},
	{"camera-file", required_argument, NULL, OPT_CAMERA_FILE},
	{"depth16", required_argument, NULL, OPT_DEPTH16},
	{"corners", required_argument, NULL, OPT_CORNERS},
	{"target-yaml", required_argument, NULL, OPT_TARGET_YAML},
	{"depth-scale", required_argument, NULL, OPT_DEPTH_SCALE},
	{"half", no_argument, NULL, OPT_HALF},
	{"preview", no_argument, NULL, OPT_PREVIEW},
	{"width", required_argument, NULL, OPT_WIDTH},
	{"height", required_argument, NULL, OPT_HEIGHT},
	{"samples", required_argument, NULL, OPT_SAMPLES},
	{"filter", required_argument, NULL, OPT_FILTER},
	{"seed", required_argument, NULL, OPT_SEED},
	{"adaptive", optional_argument, NULL, OPT_ADAPTIVE},
	{"camera", required_argument, NULL, OPT_CAMERA},
	{"position", required_argument, NULL, OPT_POSITION},
	{"center", required_argument, NULL, OPT_CENTER},
	{"look-at", required_argument, NULL, OPT_LOOK_AT},
	{"direction", required_argument, NULL, OPT_DIRECTION},
	{"up", required_argument, NULL, OPT_UP},
	{"depth", required_argument, NULL, OPT_DEPTH},
	{"threads", required_argument, NULL, OPT_THREADS},
	{"min-weight", required_argument, NULL, OPT_MIN_WEIGHT},
	{"accel", required_argument, NULL, OPT_ACCEL},
	{"no-bounds", no_argument, NULL, OPT_NO_BOUNDS},
	{"force", no_argument, NULL, OPT_FORCE},
	{"allow-long", no_argument, NULL, OPT_ALLOW_LONG},
	{"quiet", no_argument, NULL, OPT_QUIET},
	{"progress", no_argument, NULL, OPT_PROGRESS},
	{"help", no_argument, NULL, 'h'},
	{"version", no_argument, NULL, OPT_VERSION},
	{"trajectory", required_argument, NULL, OPT_TRAJECTORY},
	{"orbit", required_argument, NULL, OPT_ORBIT},
	{"line", required_argument, NULL, OPT_LINE},
	{"frames", required_argument, NULL, OPT_FRAMES},
	{"fps", required_argument, NULL, OPT_FPS},
	{"normalise-quaternions", no_argument, NULL, OPT_NORMALISE},
	{"normalize-quaternions", no_argument, NULL, OPT_NORMALISE},
	{"files", required_argument, NULL, OPT_FILES},
	{"export", required_argument, NULL, OPT_EXPORT},
	{"overwrite", no_argument, NULL, OPT_OVERWRITE},
	{"resume", no_argument, NULL, OPT_RESUME},
};
/* The long name of fixed option c. */
static const char *fixed_name(int c)
{
	for (size_t k = 0; k < sizeof fixed_options / sizeof fixed_options[0]; k++)
		if (fixed_options[k].val == c)
			return fixed_options[k].name;
	return "?";
}

/* The options only `sewerrt dataset` takes, and those it does not. */
static bool dataset_only(int c)
{
	return c >= OPT_TRAJECTORY && c <= OPT_RESUME;
}
static bool image_only(int c)
{
	return c == OPT_MASK || c == OPT_AOV || c == OPT_CAMERA_FILE || c == OPT_DEPTH16 ||
	       c == OPT_CORNERS || c == OPT_TARGET_YAML;
}
/* The options about the files a render writes, which the preview window
 * does not: it saves the views it is asked to, each with its camera. */
static bool file_option(int c)
{
	return image_only(c) || c == OPT_HALF || c == OPT_DEPTH_SCALE || c == OPT_FORCE;
}
#define NFIXED (sizeof fixed_options / sizeof fixed_options[0])

/* The camera models' options, from the registry: a parameter's key, or
 * its group, '_' written '-'; each once. */
static char param_options[CLI_MAX_OPTIONS][48];
static size_t nparam_options;

void cli_option_name(const struct srt_camera_param *p, char *buf, size_t size)
{
	snprintf(buf, size, "%s", p->group ? p->group : p->key);
	for (char *c = buf; *c; c++)
		if (*c == '_')
			*c = '-';
}

static void collect_param_options(void)
{
	nparam_options = 0;
	for (int k = 0; k < SRT_CAMERA_KIND_COUNT; k++) {
		for (int i = 0; i < srt_camera_model_param_count(k); i++) {
			char name[48];
			cli_option_name(srt_camera_model_param(k, i), name, sizeof name);
			size_t j = 0;
			while (j < nparam_options && strcmp(param_options[j], name))
				j++;
			if (j == nparam_options && nparam_options < CLI_MAX_OPTIONS)
				memcpy(param_options[nparam_options++], name, sizeof name);
		}
	}
}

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
int cli_parse_list(const char *opt, const char *s, double *v, int lo, int hi)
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
	if (lo == 1 && hi == 1)
		fprintf(stderr, "sewerrt: %s: '%s' is not a finite number\n", opt, s);
	else if (lo == hi)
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
	if (cli_parse_list(opt, s, v, 3, 3) != 3)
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
	o->outputs[o->noutputs++] = (struct srt_output){.kind = kind, .path = path};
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

static bool is_exr(const char *path)
{
	const char *dot = strrchr(path, '.');
	return dot && !strchr(dot, '/') && !strcasecmp(dot, ".exr");
}

/* --half and --depth-scale, given in any order, onto the outputs they are
 * for; each refused when there is none. */
static bool output_options(struct options *o)
{
	size_t exr = 0, depth16 = 0;
	for (size_t k = 0; k < o->noutputs; k++) {
		struct srt_output *out = &o->outputs[k];
		if (out->kind != SRT_OUTPUT_CAMERA && is_exr(out->path)) {
			exr++;
			if (o->half)
				out->flags |= SRT_OUTPUT_HALF;
		}
		if (out->kind == SRT_OUTPUT_DEPTH16) {
			depth16++;
			if (!isnan(o->depth_scale))
				out->depth_scale = o->depth_scale;
		}
	}
	if (o->half && !exr) {
		fprintf(stderr, "sewerrt: --half: no .exr output to write in half floats\n");
		return false;
	}
	if (!isnan(o->depth_scale) && !depth16) {
		fprintf(stderr, "sewerrt: --depth-scale: no --depth16 output to scale\n");
		return false;
	}
	return true;
}

static const struct name dataset_files[] = {
	{"png", SRT_DATASET_PNG}, {"exr", SRT_DATASET_EXR},
	{"depth16", SRT_DATASET_DEPTH16}, {"mask", SRT_DATASET_MASK},
};

/* "a,b,c": each a name of names (a bit each) into *bits. */
static bool parse_name_list(const char *opt, const char *arg, const struct name *names, size_t n,
			    unsigned *bits)
{
	char buf[256];
	if (snprintf(buf, sizeof buf, "%s", arg) >= (int)sizeof buf || !buf[0]) {
		fprintf(stderr, "sewerrt: %s: '%s' is not a list of names\n", opt, arg);
		return false;
	}
	/* every item a name: "a,,b" and "," are refused, not read as fewer */
	for (char *tok = buf, *next;; tok = next + 1) {
		next = strchr(tok, ',');
		if (next)
			*next = '\0';
		int v = parse_name(opt, tok, names, n);
		if (v < 0)
			return false;
		*bits |= (unsigned)v;
		if (!next)
			return true;
	}
}

static bool parse_files(struct options *o, const char *arg)
{
	o->ds.files = 0;
	return parse_name_list("--files", arg, NAMES(dataset_files), &o->ds.files);
}

static bool parse_exports(struct options *o, const char *arg)
{
	struct name formats[SRT_EXPORT_COUNT + 1];
	for (int f = 0; f < SRT_EXPORT_COUNT; f++)
		formats[f] = (struct name){srt_export_name(f), 1 << f};
	formats[SRT_EXPORT_COUNT] = (struct name){"all", (1 << SRT_EXPORT_COUNT) - 1};
	o->ds.exports = 0;
	o->ds.no_exports = !strcmp(arg, "none");
	return o->ds.no_exports ||
	       parse_name_list("--export", arg, formats, SRT_EXPORT_COUNT + 1, &o->ds.exports);
}

static bool parse_one(struct options *o, int c, char *arg)
{
	struct cli_camera *k = &o->cam;
	switch (c) {
	case 'o': o->outputs[0].path = arg; o->has_output = true; return true;
	case OPT_MASK: return add_output(o, SRT_OUTPUT_MASK, arg);
	case OPT_AOV: return parse_aov(o, arg);
	case OPT_CAMERA_FILE: return add_output(o, SRT_OUTPUT_CAMERA, arg);
	case OPT_DEPTH16: return add_output(o, SRT_OUTPUT_DEPTH16, arg);
	case OPT_CORNERS: o->corners = arg; return true;
	case OPT_TARGET_YAML: o->target_yaml = arg; return true;
	case OPT_DEPTH_SCALE: return parse_positive("--depth-scale", arg, false, &o->depth_scale);
	case OPT_HALF: o->half = true; return true;
	case OPT_PREVIEW: o->preview = true; return true;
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
	case OPT_CAMERA: {
		enum srt_camera_kind kind;
		if (!srt_camera_model_find(arg, &kind)) {
			fprintf(stderr, "sewerrt: --camera: '%s' is not one of", arg);
			for (int m = 0; m < SRT_CAMERA_KIND_COUNT; m++)
				fprintf(stderr, "%s %s", m ? "," : "", srt_camera_model_name(m));
			fputc('\n', stderr);
			return false;
		}
		k->kind = (int)kind;
		return true;
	}
	case OPT_POSITION: return k->has_position = parse_vec3("--position", arg, &k->position);
	case OPT_CENTER: return k->has_center = parse_vec3("--center", arg, &k->center);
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
	case OPT_FORCE: o->force = true; return true;
	case OPT_ALLOW_LONG: o->allow_long = true; return true;
	case OPT_QUIET: o->quiet = true; return true;
	case OPT_PROGRESS: o->progress = true; return true;
	case OPT_TRAJECTORY: o->ds.trajectory = arg; return true;
	case OPT_ORBIT:
		o->ds.has_orbit = (o->ds.norbit = cli_parse_list("--orbit", arg, o->ds.orbit, 4, 5)) > 0;
		if (o->ds.has_orbit && !(o->ds.orbit[3] > 0)) {
			fprintf(stderr, "sewerrt: --orbit: the radius must be > 0, got %g\n",
				o->ds.orbit[3]);
			return false;
		}
		return o->ds.has_orbit;
	case OPT_LINE: return o->ds.has_line = cli_parse_list("--line", arg, o->ds.line, 6, 6) > 0;
	case OPT_FRAMES: return parse_int("--frames", arg, 1, 10000000, &o->ds.frames);
	case OPT_FPS: return parse_positive("--fps", arg, false, &o->ds.fps);
	case OPT_NORMALISE: o->ds.normalise = true; return true;
	case OPT_FILES: return parse_files(o, arg);
	case OPT_EXPORT: return parse_exports(o, arg);
	case OPT_OVERWRITE: o->ds.overwrite = true; return true;
	case OPT_RESUME: o->ds.resume = true; return true;
	}
	if (c >= OPT_PARAM && (size_t)(c - OPT_PARAM) < nparam_options) {
		if (k->nparams == CLI_MAX_CAMERA_OPTIONS) {
			fprintf(stderr, "sewerrt: at most %d camera options\n", CLI_MAX_CAMERA_OPTIONS);
			return false;
		}
		k->params[k->nparams++] = (struct cli_param){param_options[c - OPT_PARAM], arg};
		return true;
	}
	return false;
}

/* The dataset options that do not go together. */
static bool dataset_options_fit(const struct options *o)
{
	const struct cli_dataset *d = &o->ds;
	if (!o->outputs[0].path || !o->outputs[0].path[0]) {
		fprintf(stderr, "sewerrt: dataset: give the folder to write with -o FOLDER\n");
		return false;
	}
	if ((d->trajectory != NULL) + d->has_orbit + d->has_line > 1) {
		fprintf(stderr, "sewerrt: dataset: give one of --trajectory, --orbit, --line\n");
		return false;
	}
	if ((d->frames >= 0 || !isnan(d->fps)) && !d->has_orbit && !d->has_line) {
		fprintf(stderr, "sewerrt: dataset: --frames and --fps are for --orbit and --line "
				"(a trajectory file has its own)\n");
		return false;
	}
	if (d->has_line && d->frames == 1) {
		fprintf(stderr, "sewerrt: dataset: --line needs --frames 2 or more\n");
		return false;
	}
	if (d->normalise && !d->trajectory) {
		fprintf(stderr, "sewerrt: dataset: --normalise-quaternions is for --trajectory\n");
		return false;
	}
	if (d->overwrite && d->resume) {
		fprintf(stderr, "sewerrt: dataset: --overwrite or --resume, not both\n");
		return false;
	}
	return true;
}

int options_parse(int argc, char **argv, struct options *o)
{
	*o = (struct options){
		.ds = {.frames = -1, .fps = NAN},
		.outputs = {{.kind = SRT_OUTPUT_COLOR, .path = "sewerrt.png"}}, .noutputs = 1,
		.width = -1, .height = -1, .depth = -1, .threads = -1, .samples = -1,
		.filter = -1, .accel = -1, .seed = -1, .adaptive = NAN, .min_weight = NAN,
		.depth_scale = NAN, .cam = {.kind = -1},
	};
	/* the fixed options, then every camera model option the registry has */
	static struct option long_options[NFIXED + CLI_MAX_OPTIONS + 1];
	collect_param_options();
	memcpy(long_options, fixed_options, sizeof fixed_options);
	for (size_t j = 0; j < nparam_options; j++)
		long_options[NFIXED + j] = (struct option){param_options[j], required_argument, NULL,
							   OPT_PARAM + (int)j};
	long_options[NFIXED + nparam_options] = (struct option){NULL, 0, NULL, 0};
	/* `sewerrt dataset ...`: the verb, then the same options */
	if (argc > 1 && !strcmp(argv[1], "dataset")) {
		o->dataset = true;
		o->outputs[0].path = NULL;
		argv++;
		argc--;
	} else if (argc > 1 && !strcmp(argv[1], "view")) {
		/* `sewerrt view ...`, the same as --preview */
		o->preview = true;
		argv++;
		argc--;
	}
	int c;
	int file_opt = 0; /* the first option about output files */
	opterr = 0;
	optind = 1;
	while ((c = getopt_long(argc, argv, ":o:h", long_options, NULL)) != -1) {
		switch (c) {
		case 'h': cli_print_help(param_options, nparam_options); return 1;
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
			if (o->dataset && image_only(c)) {
				fprintf(stderr, "sewerrt: --%s: not for `sewerrt dataset`, which writes "
						"the files --files names for each image\n",
					fixed_name(c));
				return 2;
			}
			if (!o->dataset && dataset_only(c)) {
				fprintf(stderr, "sewerrt: --%s: only for `sewerrt dataset` (see --help)\n",
					fixed_name(c));
				return 2;
			}
			if (file_option(c) && !file_opt)
				file_opt = c;
			if (!parse_one(o, c, optarg))
				return 2;
		}
	}
	if (o->dataset && !dataset_options_fit(o))
		return 2;
	if (o->preview && o->dataset) {
		fprintf(stderr, "sewerrt: dataset: --preview shows one view (`sewerrt view`), not a "
				"dataset\n");
		return 2;
	}
	if (o->preview && file_opt) {
		fprintf(stderr, "sewerrt: view: --%s: not for the preview window, which saves the "
				"view it shows, with its camera file, when asked (Ctrl+S; "
				"docs/preview.md)\n", fixed_name(file_opt));
		return 2;
	}
	if (o->cam.has_position && o->cam.has_center) {
		fprintf(stderr, "sewerrt: give either --position or --center, not both\n");
		return 2;
	}
	if (!o->dataset && !o->preview && !output_options(o))
		return 2;
	if (o->quiet && o->progress) {
		fprintf(stderr, "sewerrt: give either --quiet or --progress, not both\n");
		return 2;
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
