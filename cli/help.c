/* --help: the fixed text of each part, then the camera models and their
 * options as the registry describes them. */
#include <ctype.h>
#include <stdio.h>
#include <string.h>

#include "help.h"
#include "options.h"

static const char usage_head[] =
	"usage: sewerrt [SCENE.json] [options]\n"
	"Renders SCENE (the built-in thesis comparison scene when none is given).\n"
	"\n"
	"Output:\n"
	"  -o, --output FILE        image to write (.png sRGB, .pfm linear; default sewerrt.png);\n"
	"                           .exr: the whole frame (linear colour, mask and every ground\n"
	"                           truth, the camera in the header; docs/exr.md)\n"
	"      --mask FILE          the validity mask (255 / 1 where the camera gives a ray)\n"
	"      --aov KIND:FILE      ground truth of each pixel's centre ray, KIND one of\n"
	"                           distance, depth, normal, id, position, mask (.pfm and .exr\n"
	"                           exact, .png preview); may be repeated\n"
	"      --depth16 FILE       depth as TUM RGB-D stores it: 16-bit grey PNG of\n"
	"                           round(depth x 5000), 0 for no ray, no hit or past 65535\n"
	"      --depth-scale S      units a scene unit for --depth16 (default 5000)\n"
	"      --half               .exr colour, mask and normals as 16-bit half floats\n"
	"                           (depth, distance, position and id stay 32-bit)\n"
	"      --camera-file FILE   the camera's intrinsics and extrinsics as JSON\n"
	"      --corners FILE       the inner corners of the scene's calibration targets:\n"
	"                           world positions and pixels through the camera, JSON\n"
	"      --target-yaml FILE   each target as Kalibr's checkerboard YAML (several:\n"
	"                           NAME-0.yaml, NAME-1.yaml, ... for FILE NAME.yaml)\n"
	"      --force              replace read-only output files too\n"
	"                           (a symbolic link is written through to its target;\n"
	"                           devices and FIFOs are refused)\n"
	"Image and sampling:\n"
	"      --width N, --height N  image size in pixels\n"
	"      --samples N          samples a pixel, stratified and jittered (default 1: the centre)\n"
	"      --filter F           box | tent (pixel filter for --samples)\n"
	"      --seed N             jitter seed (the image depends on it, not on --threads)\n"
	"      --adaptive[=T]       adaptive subsampling in 8x8 blocks, colour threshold T\n"
	"                           (default 0.03); prints the share of pixels traced\n"
	"Camera (docs/cameras.md gives every model's formula):\n"
	"      --camera MODEL       the camera model (below; '-' and '_' alike)\n"
	"      --position X,Y,Z     camera position P_k (the pinhole's: its projection rectangle)\n"
	"      --center X,Y,Z       camera placed by its centre of projection instead\n"
	"      --look-at X,Y,Z      point the camera looks at\n"
	"      --direction X,Y,Z    view direction instead (kept when --position moves)\n"
	"      --up X,Y,Z           camera up vector\n";

static const char usage_dataset[] =
	"\n"
	"usage: sewerrt dataset [SCENE.json] -o FOLDER [options]\n"
	"Renders every frame of a trajectory through every camera of SCENE's rig (its\n"
	"camera, when it has no rig) into FOLDER, with the calibration and poses vision\n"
	"tools read (docs/datasets.md). The options above, but --output names the\n"
	"folder and the image options (--mask, --aov, --camera-file) are not taken;\n"
	"the camera options apply to a scene without a rig. Without a trajectory: one\n"
	"frame, the body where the scene puts it.\n"
	"      --trajectory FILE    body poses: TUM (stamp tx ty tz qx qy qz qw) or EuRoC CSV\n"
	"      --normalise-quaternions  normalise a pose's quaternion off unit length by\n"
	"                           more than 1e-6 (with a warning) instead of refusing it\n"
	"      --orbit CX,CY,CZ,R[,H]  --frames poses circling (CX,CY,CZ) at radius R,\n"
	"                           height H above it, looking at it\n"
	"      --line X0,Y0,Z0,X1,Y1,Z1  --frames poses from one point to the other\n"
	"      --frames N           poses of --orbit and --line (default 24)\n"
	"      --fps F              their rate, for the timestamps (default 30)\n"
	"      --files LIST         what each image writes: png, exr, depth16, mask\n"
	"                           (default png,exr,depth16)\n"
	"      --export LIST        opencv, kalibr, basalt, colmap, nerfstudio, tum, all or none\n"
	"                           (default: every format that expresses every camera;\n"
	"                           one asked for that cannot is refused)\n"
	"      --half               OpenEXR colour and normals as half floats\n"
	"      --depth-scale S      depth16 units a scene unit (default 5000, TUM's)\n"
	"      --overwrite          replace the dataset FOLDER holds\n"
	"      --resume             go on with it: render the images it lacks\n";

static const char usage_mpi[] =
	"\nAcross a cluster (docs/distributed.md):\n"
	"  mpirun -np N sewerrt-mpi [the options above]   the same bytes, on N ranks (make mpi)\n"
	"      --broadcast-scene    rank 0 reads the scene file and sends it to the others\n";

static const char usage_view[] =
	"\n"
	"usage: sewerrt view [SCENE.json] [options]   (or: sewerrt [SCENE.json] --preview ...)\n"
	"Shows SCENE in a window as it renders: passes at 1/8, 1/4 and 1/2 of the size,\n"
	"then the full image with the scene's settings, tile by tile; the mouse and\n"
	"keys move the camera, switch its model, law, field of view and the pass\n"
	"shown, and save the view (docs/preview.md; H in the window lists the keys).\n"
	"The options above, but -o names the folder the saved views go into (default\n"
	"the current one) and the output-file options are not taken. Each finished\n"
	"view prints the options that render it: `sewerrt SCENE OPTIONS`.\n";

static const char usage_tracing[] =
	"Tracing:\n"
	"      --depth N            recursion depth limit (0 = primary rays only)\n"
	"      --threads N          worker threads (default: all cores)\n"
	"      --min-weight W       skip secondary rays lighter than W (0..1; 0 = none)\n"
	"      --accel A            bvh (default) | linear (the thesis's walk over the objects)\n"
	"      --no-bounds          linear walk without the bounding-sphere tests\n"
	"      --allow-long         render even when the work's bound is beyond 10^12 ray tests\n"
	"      --quiet              no progress line, no summary (errors only)\n"
	"      --progress           the progress line from the start (else after 1 s)\n"
	"  -h, --help               this text\n"
	"      --version            the version\n";

/* --help: the fixed text, then the camera models and their options as the
 * registry describes them. */
void cli_print_help(char (*param_options)[48], size_t nparam_options)
{
	fputs(usage_head, stdout);
	printf("  Models:\n");
	for (int k = 0; k < SRT_CAMERA_KIND_COUNT; k++) {
		char names[128];
		size_t len = (size_t)snprintf(names, sizeof names, "%s", srt_camera_model_name(k));
		for (const char *const *al = srt_camera_model_aliases(k); *al; al++)
			len += (size_t)snprintf(names + len, sizeof names - len, "%s%s",
						al == srt_camera_model_aliases(k) ? " (= " : ", ", *al);
		if (*srt_camera_model_aliases(k))
			snprintf(names + len, sizeof names - len, ")");
		if (strlen(names) > 28) /* a long name: its line to itself */
			printf("    %s\n    %-28s %s\n", names, "", srt_camera_model_doc(k));
		else
			printf("    %-28s %s\n", names, srt_camera_model_doc(k));
	}
	printf("  Model options (each refused for a model that does not take it):\n");
	for (size_t j = 0; j < nparam_options; j++) {
		/* one line for each distinct form, with the models that take it */
		char forms[SRT_CAMERA_KIND_COUNT][160], models[SRT_CAMERA_KIND_COUNT][256];
		const char *docs[SRT_CAMERA_KIND_COUNT];
		/* a group's line says what the list holds: kept for the whole
		 * loop, as docs points into it */
		char group_doc[SRT_CAMERA_KIND_COUNT][96];
		int nforms = 0;
		for (int k = 0; k < SRT_CAMERA_KIND_COUNT; k++) {
			char form[160] = "";
			const struct srt_camera_param *first = NULL;
			size_t n = 0;
			for (int i = 0; i < srt_camera_model_param_count(k); i++) {
				const struct srt_camera_param *p = srt_camera_model_param(k, i);
				char opt[48];
				cli_option_name(p, opt, sizeof opt);
				if (strcmp(opt, param_options[j]))
					continue;
				if (!first)
					first = p;
				if (!p->group) {
					snprintf(form, sizeof form, "%s",
						 p->type == SRT_PARAM_CHOICE ? "NAME"
						 : p->type == SRT_PARAM_LIST ? "A0,A1,..."
									     : "X");
					break;
				}
				n += (size_t)snprintf(form + n, sizeof form - n, "%s%s%s",
						      n ? (p->optional ? "[," : ",") : "", p->key,
						      p->optional ? "]" : "");
			}
			if (!first)
				continue;
			for (char *c = form; *c; c++)
				*c = (char)toupper((unsigned char)*c);
			snprintf(group_doc[k], sizeof group_doc[k], "the %.40s, in this order", first->group ? first->group : "");
			const char *doc = first->group ? group_doc[k] : first->doc;
			int f = 0;
			while (f < nforms && (strcmp(forms[f], form) || strcmp(docs[f], doc)))
				f++;
			if (f == nforms) {
				snprintf(forms[f], sizeof forms[f], "%s", form);
				models[f][0] = '\0';
				docs[f] = doc;
				nforms++;
			}
			size_t len = strlen(models[f]);
			snprintf(models[f] + len, sizeof models[f] - len, "%s%s", len ? ", " : "",
				 srt_camera_model_name(k));
		}
		for (int f = 0; f < nforms; f++) {
			char head[256];
			snprintf(head, sizeof head, "--%.40s %.160s", param_options[j], forms[f]);
			printf("      %-26s %s\n", head, docs[f]);
			printf("      %-26s   (%s)\n", "", models[f]);
		}
	}
	fputs(usage_tracing, stdout);
	fputs(usage_view, stdout);
	fputs(usage_dataset, stdout);
	fputs(usage_mpi, stdout);
}
