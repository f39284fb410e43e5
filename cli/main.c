/* sewerrt, the program: parse arguments, load or build the scene, render,
 * write the image. Exit status 0 on success, 1 on bad input or a failed
 * render or write, 2 on bad usage. */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sewerrt/sewerrt.h"

static const char usage[] =
	"usage: sewerrt [SCENE.json] [options]\n"
	"Renders SCENE (the built-in thesis comparison scene when none is given).\n"
	"\n"
	"  -o, --output FILE      image to write (.png; default sewerrt.png)\n"
	"      --mask FILE        also write the validity mask (.png, 255 = ray)\n"
	"      --width N          image width in pixels\n"
	"      --height N         image height in pixels\n"
	"      --camera MODEL     plain | pinhole | fisheye180 | fisheye360\n"
	"      --position X,Y,Z   camera position P_k\n"
	"      --look-at X,Y,Z    point the camera looks at\n"
	"      --direction X,Y,Z  view direction instead (kept when --position moves)\n"
	"      --up X,Y,Z         camera up vector\n"
	"      --fov DEG          pinhole horizontal field of view, (0, 180)\n"
	"      --real-width W     projection rectangle width (plain, pinhole)\n"
	"      --depth N          recursion depth limit (0 = primary rays only)\n"
	"      --threads N        worker threads (default: all cores)\n"
	"      --min-weight W     skip secondary rays lighter than W (0..1; 0 = none)\n"
	"      --no-bounds        skip the bounding-sphere tests\n"
	"  -h, --help             this text\n"
	"      --version          the version\n";

enum {
	OPT_MASK = 256, OPT_WIDTH, OPT_HEIGHT, OPT_CAMERA, OPT_POSITION, OPT_LOOK_AT,
	OPT_UP, OPT_FOV, OPT_REAL_WIDTH, OPT_DEPTH, OPT_THREADS, OPT_NO_BOUNDS,
	OPT_MIN_WEIGHT, OPT_DIRECTION,
	OPT_VERSION
};

static const struct option long_options[] = {
	{"output", required_argument, NULL, 'o'},
	{"mask", required_argument, NULL, OPT_MASK},
	{"width", required_argument, NULL, OPT_WIDTH},
	{"height", required_argument, NULL, OPT_HEIGHT},
	{"camera", required_argument, NULL, OPT_CAMERA},
	{"position", required_argument, NULL, OPT_POSITION},
	{"look-at", required_argument, NULL, OPT_LOOK_AT},
	{"direction", required_argument, NULL, OPT_DIRECTION},
	{"up", required_argument, NULL, OPT_UP},
	{"fov", required_argument, NULL, OPT_FOV},
	{"real-width", required_argument, NULL, OPT_REAL_WIDTH},
	{"depth", required_argument, NULL, OPT_DEPTH},
	{"threads", required_argument, NULL, OPT_THREADS},
	{"no-bounds", no_argument, NULL, OPT_NO_BOUNDS},
	{"min-weight", required_argument, NULL, OPT_MIN_WEIGHT},
	{"help", no_argument, NULL, 'h'},
	{"version", no_argument, NULL, OPT_VERSION},
	{NULL, 0, NULL, 0},
};

struct options {
	const char *scene_path, *output, *mask;
	int width, height, depth, threads; /* -1: not given */
	int camera;                        /* -1: not given */
	bool has_position, has_look_at, has_direction, has_up, no_bounds;
	struct srt_vec3 position, look_at, direction, up;
	double fov, real_width, min_weight; /* < 0: not given */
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

static bool parse_vec3(const char *opt, const char *s, struct srt_vec3 *out)
{
	double v[3];
	const char *p = s;
	for (int k = 0; k < 3; k++) {
		char *end;
		errno = 0;
		v[k] = strtod(p, &end);
		bool sep_ok = k < 2 ? *end == ',' : *end == '\0';
		if (errno || end == p || !sep_ok || !isfinite(v[k])) {
			fprintf(stderr, "sewerrt: %s: '%s' is not three finite numbers X,Y,Z\n",
				opt, s);
			return false;
		}
		p = end + 1;
	}
	*out = (struct srt_vec3){v[0], v[1], v[2]};
	return true;
}

static int parse_camera(const char *s)
{
	static const char *names[] = {"plain", "pinhole", "fisheye180", "fisheye360"};
	static const enum srt_camera_kind kinds[] = {SRT_CAMERA_PLAIN, SRT_CAMERA_PINHOLE,
						     SRT_CAMERA_FISHEYE180,
						     SRT_CAMERA_FISHEYE360};
	for (int k = 0; k < 4; k++)
		if (!strcmp(s, names[k]))
			return (int)kinds[k];
	fprintf(stderr, "sewerrt: --camera: '%s' is not one of plain, pinhole, "
			"fisheye180, fisheye360\n", s);
	return -1;
}

/* 0: parsed; 1: --help/--version done; 2: usage error. */
static int parse_args(int argc, char **argv, struct options *o)
{
	*o = (struct options){.output = "sewerrt.png", .width = -1, .height = -1,
			      .depth = -1, .threads = -1, .camera = -1, .fov = -1,
			      .real_width = -1, .min_weight = -1};
	int c;
	opterr = 0;
	while ((c = getopt_long(argc, argv, ":o:h", long_options, NULL)) != -1) {
		bool ok = true;
		switch (c) {
		case 'o': o->output = optarg; break;
		case OPT_MASK: o->mask = optarg; break;
		case OPT_WIDTH: ok = parse_int("--width", optarg, 1, SRT_MAX_IMAGE_SIDE, &o->width); break;
		case OPT_HEIGHT: ok = parse_int("--height", optarg, 1, SRT_MAX_IMAGE_SIDE, &o->height); break;
		case OPT_DEPTH: ok = parse_int("--depth", optarg, 0, SRT_MAX_DEPTH, &o->depth); break;
		case OPT_THREADS: ok = parse_int("--threads", optarg, 1, 1024, &o->threads); break;
		case OPT_CAMERA: ok = (o->camera = parse_camera(optarg)) >= 0; break;
		case OPT_POSITION: ok = o->has_position = parse_vec3("--position", optarg, &o->position); break;
		case OPT_LOOK_AT: ok = o->has_look_at = parse_vec3("--look-at", optarg, &o->look_at); break;
		case OPT_UP: ok = o->has_up = parse_vec3("--up", optarg, &o->up); break;
		case OPT_DIRECTION:
			ok = o->has_direction = parse_vec3("--direction", optarg, &o->direction);
			if (ok && !o->direction.x && !o->direction.y && !o->direction.z) {
				fprintf(stderr, "sewerrt: --direction: must not be the zero vector\n");
				ok = false;
			}
			break;
		case OPT_FOV:
			ok = parse_double("--fov", optarg, &o->fov);
			if (ok && !(o->fov > 0 && o->fov < 180)) {
				fprintf(stderr, "sewerrt: --fov: %s is outside (0, 180) degrees\n", optarg);
				ok = false;
			}
			break;
		case OPT_REAL_WIDTH:
			ok = parse_double("--real-width", optarg, &o->real_width);
			if (ok && !(o->real_width > 0)) {
				fprintf(stderr, "sewerrt: --real-width: %s must be > 0\n", optarg);
				ok = false;
			}
			break;
		case OPT_NO_BOUNDS: o->no_bounds = true; break;
		case OPT_MIN_WEIGHT:
			ok = parse_double("--min-weight", optarg, &o->min_weight);
			if (ok && !(o->min_weight >= 0 && o->min_weight <= 1)) {
				fprintf(stderr, "sewerrt: --min-weight: %s is outside 0..1\n", optarg);
				ok = false;
			}
			break;
		case 'h': fputs(usage, stdout); return 1;
		case OPT_VERSION: printf("sewerrt %s\n", SRT_VERSION_STRING); return 1;
		case ':':
			fprintf(stderr, "sewerrt: %s needs a value (see --help)\n", argv[optind - 1]);
			return 2;
		default:
			fprintf(stderr, "sewerrt: unknown option '%s' (see --help)\n", argv[optind - 1]);
			return 2;
		}
		if (!ok)
			return 2;
	}
	if (o->has_look_at && o->has_direction) {
		fprintf(stderr, "sewerrt: give either --look-at or --direction, not both\n");
		return 2;
	}
	if (optind < argc)
		o->scene_path = argv[optind++];
	if (optind < argc) {
		fprintf(stderr, "sewerrt: one scene file at most, got '%s' too\n", argv[optind]);
		return 2;
	}
	return 0;
}

/* Applies the command line's camera and settings over the scene's own. */
static bool apply_overrides(const struct options *o, struct srt_camera_desc *cam,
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
	if (o->no_bounds)
		st->bounding_spheres = false;
	if (o->min_weight >= 0)
		st->min_weight = o->min_weight;
	enum srt_camera_kind from = cam->kind;
	if (o->camera >= 0)
		cam->kind = (enum srt_camera_kind)o->camera;
	if (o->has_position)
		cam->position = o->position;
	if (o->has_look_at)
		cam->look_at = o->look_at;
	if (o->has_direction)
		srt_camera_set_direction(cam, o->direction); /* non-zero: parsed so */
	if (o->has_up)
		cam->up = o->up;
	if (o->fov > 0) {
		if (cam->kind != SRT_CAMERA_PINHOLE) {
			fprintf(stderr, "sewerrt: --fov: applies to the pinhole camera only\n");
			return false;
		}
		cam->fov_deg = o->fov;
	}
	if (o->real_width > 0) {
		cam->real_width = o->real_width;
		cam->real_height = 0;
	} else if (from == SRT_CAMERA_PINHOLE && cam->kind == SRT_CAMERA_PLAIN &&
		   (cam->fov_deg > 0 || cam->pinhole_distance > 0)) {
		/* A pinhole scene viewed plain: frame what the pinhole frames at
		 * the look-at distance, rather than its small sensor. */
		double dx = cam->look_at.x - cam->position.x;
		double dy = cam->look_at.y - cam->position.y;
		double dz = cam->look_at.z - cam->position.z;
		double dist = sqrt(dx * dx + dy * dy + dz * dz);
		double tan_half = cam->fov_deg > 0
			? tan(cam->fov_deg * 3.14159265358979323846 / 360)
			: cam->real_width / 2 / cam->pinhole_distance;
		cam->real_width = 2 * dist * tan_half;
		cam->real_height = 0;
	}
	return true;
}

int main(int argc, char **argv)
{
	struct options o;
	int rc = parse_args(argc, argv, &o);
	if (rc)
		return rc == 1 ? 0 : 2;

	/* past a file-size limit, fail the write (EFBIG, temporaries removed)
	 * rather than die with a temporary file left behind */
	signal(SIGXFSZ, SIG_IGN);
	struct srt_error err = {0};
	struct srt_scene *scene = o.scene_path ? srt_scene_load_file(o.scene_path, &err)
					       : srt_scene_create_default(&err);
	struct srt_image *img = NULL;
	rc = 1;
	if (!scene)
		goto fail;
	struct srt_camera_desc cam = srt_scene_camera(scene);
	struct srt_render_settings st = srt_scene_settings(scene);
	if (!apply_overrides(&o, &cam, &st))
		goto done;
	struct srt_output outputs[2] = {{SRT_OUTPUT_COLOR, o.output},
					{SRT_OUTPUT_MASK, o.mask}};
	size_t noutputs = o.mask ? 2 : 1;
	/* refuse an unwritable output now, not after a long render */
	if (!srt_image_check_outputs(outputs, noutputs, st.width, st.height, &err))
		goto fail;
	if (!srt_scene_commit(scene, &err))
		goto fail;
	struct srt_render_stats stats;
	img = srt_render(scene, &cam, &st, &stats, &err);
	if (!img)
		goto fail;
	/* An interrupt waits until the files are written or removed, so it
	 * leaves no temporary file behind. */
	sigset_t stop, old;
	sigemptyset(&stop);
	sigaddset(&stop, SIGINT);
	sigaddset(&stop, SIGTERM);
	sigaddset(&stop, SIGHUP);
	sigprocmask(SIG_BLOCK, &stop, &old);
	bool written = srt_image_write_outputs(img, outputs, noutputs, &err);
	sigprocmask(SIG_SETMASK, &old, NULL);
	if (!written)
		goto fail;
	printf("%s: %dx%d, %llu rays (%llu primary, %llu secondary, %llu shadow), %.3f s\n",
	       o.output, st.width, st.height,
	       (unsigned long long)(stats.primary_rays + stats.secondary_rays + stats.shadow_rays),
	       (unsigned long long)stats.primary_rays,
	       (unsigned long long)stats.secondary_rays,
	       (unsigned long long)stats.shadow_rays, stats.seconds);
	rc = 0;
	goto done;
fail:
	fprintf(stderr, "sewerrt: %s\n", err.message);
done:
	srt_image_destroy(img);
	srt_scene_destroy(scene);
	return rc;
}
