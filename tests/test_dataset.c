/* srt_dataset_write: each image is the render of its camera at its pose
 * (the same bytes as a render made by hand), a run cancelled midway leaves
 * only whole images and a resume finishes it into the bytes of one whole
 * run, the progress counts every image once, and a folder or export that
 * cannot be written is refused before anything is. */
#define _DEFAULT_SOURCE /* mkdtemp */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "exr_read.h"
#include "sewerrt/sewerrt.h"
#include "test.h"

#define W 40
#define H 30

static char *slurp(const char *path, size_t *len)
{
	FILE *f = fopen(path, "rb");
	if (!f)
		return NULL;
	fseek(f, 0, SEEK_END);
	long n = ftell(f);
	fseek(f, 0, SEEK_SET);
	char *buf = n >= 0 ? malloc((size_t)n + 1) : NULL;
	if (buf && fread(buf, 1, (size_t)n, f) != (size_t)n) {
		free(buf);
		buf = NULL;
	}
	fclose(f);
	if (buf)
		buf[n] = '\0';
	*len = (size_t)n;
	return buf;
}

static bool same_bytes(const char *a, const char *b)
{
	size_t na = 0, nb = 0;
	char *x = slurp(a, &na), *y = slurp(b, &nb);
	bool same = x && y && na == nb && !memcmp(x, y, na);
	free(x);
	free(y);
	return same;
}

static void remove_tree(const char *path)
{
	char cmd[4200];
	snprintf(cmd, sizeof cmd, "rm -rf '%s'", path);
	if (system(cmd) != 0)
		fprintf(stderr, "  could not remove %s\n", path);
}

/* The default scene with a two-camera rig: a pinhole with intrinsics at
 * the body's origin and a Kannala-Brandt camera 0.3 to its right, turned
 * 20 degrees about the body's y axis. */
static struct srt_scene *rig_scene(void)
{
	struct srt_scene *scene = srt_scene_create_default(NULL);
	if (!scene)
		return NULL;
	struct srt_rig_camera rig[2] = {{.name = "front"}, {.name = "side"}};
	srt_camera_desc_reset(&rig[0].desc, SRT_CAMERA_PINHOLE);
	rig[0].desc.fx = rig[0].desc.fy = 30;
	rig[0].body_from_camera = srt_pose_identity();
	srt_camera_desc_reset(&rig[1].desc, SRT_CAMERA_KANNALA_BRANDT);
	rig[1].desc.k1 = 0.05;
	double half = 10 * PI / 180;
	rig[1].body_from_camera = (struct srt_pose){.t = {0.3, 0, 0},
						    .q = {0, sin(half), 0, cos(half)}};
	struct srt_error err = {0};
	bool ok = srt_scene_set_rig(scene, rig, 2, srt_pose_identity(), &err) &&
		  srt_scene_commit(scene, &err);
	if (!CHECK(ok))
		fprintf(stderr, "  %s\n", err.message);
	return scene;
}

static struct srt_render_settings small_settings(const struct srt_scene *scene)
{
	struct srt_render_settings st = srt_scene_settings(scene);
	st.width = W;
	st.height = H;
	st.threads = 2;
	return st;
}

static struct srt_trajectory *orbit(int n)
{
	return srt_trajectory_orbit((struct srt_vec3){0, 0, 0}, 7, 3, (struct srt_vec3){0, 1, 0}, n,
				    10, NULL);
}

static bool write_dataset(const struct srt_scene *scene, const struct srt_trajectory *traj,
			  const char *dir, unsigned flags, struct srt_dataset_stats *stats,
			  struct srt_error *err,
			  bool (*progress)(void *, const struct srt_dataset_progress *), void *ctx)
{
	struct srt_render_settings st = small_settings(scene);
	struct srt_dataset_settings ds = {
		.dir = dir,
		.files = SRT_DATASET_PNG | SRT_DATASET_DEPTH16 | SRT_DATASET_MASK,
		.exports = 0,
		.flags = flags,
		.source = "test",
		.progress = progress,
		.progress_ctx = ctx,
	};
	return srt_dataset_write(scene, traj, &st, &ds, stats, err);
}

/* The file of camera name, frame i, of a trajectory at 10 frames/s. */
static void frame_file(char *out, size_t size, const char *dir, const char *cam,
		       const char *folder, int i)
{
	snprintf(out, size, "%s/%s/%s/%06d_%.9f.png", dir, cam, folder, i, i / 10.0);
}

static void images_are_their_renders(void)
{
	char dir[] = "/tmp/sewerrt-dataset-XXXXXX";
	if (!CHECK(mkdtemp(dir) != NULL))
		return;
	char root[64];
	snprintf(root, sizeof root, "%s/set", dir);
	struct srt_scene *scene = rig_scene();
	struct srt_trajectory *traj = orbit(3);
	struct srt_dataset_stats stats;
	struct srt_error err = {0};
	if (!CHECK(scene && traj && write_dataset(scene, traj, root, 0, &stats, &err, NULL, NULL)))
		fprintf(stderr, "  %s\n", err.message);
	CHECK(stats.frames == 3 && stats.cameras == 2 && stats.images == 6);
	CHECK(stats.images_rendered == 6 && stats.images_kept == 0);
	CHECK(stats.rays >= 6ull * W * H);
	/* frame 2 of camera "side", rendered by hand at world_from_body *
	 * body_from_camera, written as one output set: the same bytes */
	double secs;
	const char *stamp;
	struct srt_pose body;
	CHECK(srt_trajectory_pose(traj, 2, &secs, &stamp, &body));
	struct srt_camera_desc desc;
	int w = 0, h = 0;
	CHECK(srt_scene_rig_camera_at(scene, 1, body, &desc, &w, &h, &err));
	struct srt_render_settings st = small_settings(scene);
	st.aovs = SRT_AOV_DEPTH;
	struct srt_camera *cam = srt_camera_create(&desc, W, H, &err);
	struct srt_image *img = cam ? srt_render(scene, cam, &st, NULL, &err) : NULL;
	char color[128], depth[128], mask[128];
	snprintf(color, sizeof color, "%s/color.png", dir);
	snprintf(depth, sizeof depth, "%s/depth.png", dir);
	snprintf(mask, sizeof mask, "%s/mask.png", dir);
	struct srt_output outs[3] = {{.kind = SRT_OUTPUT_COLOR, .path = color},
				     {.kind = SRT_OUTPUT_DEPTH16, .path = depth},
				     {.kind = SRT_OUTPUT_MASK, .path = mask}};
	CHECK(img && srt_write_outputs(img, cam, outs, 3, &err));
	char got[256];
	frame_file(got, sizeof got, root, "side", "color", 2);
	CHECK(same_bytes(color, got));
	frame_file(got, sizeof got, root, "side", "depth", 2);
	CHECK(same_bytes(depth, got));
	frame_file(got, sizeof got, root, "side", "mask", 2);
	CHECK(same_bytes(mask, got));
	/* and the other camera's frame differs: the rig moved it */
	frame_file(got, sizeof got, root, "front", "color", 2);
	CHECK(!same_bytes(color, got));
	/* the camera's centre is where the two poses put it */
	struct srt_pose p = srt_camera_pose(cam);
	struct srt_vec3 want = srt_pose_apply(body, (struct srt_vec3){0.3, 0, 0});
	CHECK_NEAR(p.t.x, want.x, 1e-12);
	CHECK_NEAR(p.t.y, want.y, 1e-12);
	CHECK_NEAR(p.t.z, want.z, 1e-12);
	srt_image_destroy(img);
	srt_camera_destroy(cam);
	srt_trajectory_destroy(traj);
	srt_scene_destroy(scene);
	remove_tree(dir);
}

struct stop_after {
	size_t images;
	size_t calls_at_image_end, last_done;
	bool monotone;
};

static bool stop_after(void *ctx, const struct srt_dataset_progress *p)
{
	struct stop_after *s = ctx;
	s->monotone = s->monotone && p->images_done >= s->last_done && p->images == 8;
	s->last_done = p->images_done;
	return p->images_done < s->images;
}

/* Every file of the whole run's folder, byte for byte in the other. */
static void check_same_tree(const char *a, const char *b, const char *const *cams,
			    const char *const *folders, int frames)
{
	for (int c = 0; cams[c]; c++)
		for (int f = 0; folders[f]; f++)
			for (int i = 0; i < frames; i++) {
				char x[256], y[256];
				frame_file(x, sizeof x, a, cams[c], folders[f], i);
				frame_file(y, sizeof y, b, cams[c], folders[f], i);
				if (!CHECK(same_bytes(x, y)))
					fprintf(stderr, "  differs: %s\n", y);
			}
	char x[256], y[256];
	snprintf(x, sizeof x, "%s/dataset.json", a);
	snprintf(y, sizeof y, "%s/dataset.json", b);
	CHECK(same_bytes(x, y));
}

static int count_files(const char *dir)
{
	DIR *d = opendir(dir);
	int n = 0;
	struct dirent *e;
	while (d && (e = readdir(d)))
		n += e->d_name[0] != '.';
	if (d)
		closedir(d);
	return n;
}

static void cancelled_then_resumed(void)
{
	char dir[] = "/tmp/sewerrt-dataset-XXXXXX";
	if (!CHECK(mkdtemp(dir) != NULL))
		return;
	char whole[64], part[64];
	snprintf(whole, sizeof whole, "%s/whole", dir);
	snprintf(part, sizeof part, "%s/part", dir);
	struct srt_scene *scene = rig_scene();
	struct srt_trajectory *traj = orbit(4);
	struct srt_dataset_stats stats;
	struct srt_error err = {0};
	CHECK(write_dataset(scene, traj, whole, 0, &stats, &err, NULL, NULL));

	/* stopped by its progress call after 3 of the 8 images */
	struct stop_after stop = {.images = 3, .monotone = true};
	CHECK(!write_dataset(scene, traj, part, 0, &stats, &err, stop_after, &stop));
	CHECK(err.code == SRT_ERR_STATE && strstr(err.message, "cancelled") != NULL);
	CHECK(stop.monotone);
	char folder[128];
	/* images 0..2: front@0, side@0, front@1 — whole, each with its depth
	 * and mask, and nothing of the others */
	snprintf(folder, sizeof folder, "%s/front/color", part);
	CHECK(count_files(folder) == 2);
	snprintf(folder, sizeof folder, "%s/side/color", part);
	CHECK(count_files(folder) == 1);
	snprintf(folder, sizeof folder, "%s/side/depth", part);
	CHECK(count_files(folder) == 1);
	snprintf(folder, sizeof folder, "%s/front/mask", part);
	CHECK(count_files(folder) == 2);

	/* a resume of another dataset is refused, naming it */
	struct srt_trajectory *other = orbit(5);
	CHECK(!write_dataset(scene, other, part, SRT_DATASET_RESUME, &stats, &err, NULL, NULL));
	CHECK(strstr(err.message, "holds a different dataset") != NULL);
	srt_trajectory_destroy(other);

	/* the resume renders the five missing and keeps the three */
	if (!CHECK(write_dataset(scene, traj, part, SRT_DATASET_RESUME, &stats, &err, NULL, NULL)))
		fprintf(stderr, "  %s\n", err.message);
	CHECK(stats.images_kept == 3 && stats.images_rendered == 5);
	static const char *const cams[] = {"front", "side", NULL};
	static const char *const folders[] = {"color", "depth", "mask", NULL};
	check_same_tree(whole, part, cams, folders, 4);

	/* without a flag a dataset is not written over */
	CHECK(!write_dataset(scene, traj, part, 0, &stats, &err, NULL, NULL));
	CHECK(strstr(err.message, "already holds a dataset") != NULL);
	srt_trajectory_destroy(traj);
	srt_scene_destroy(scene);
	remove_tree(dir);
}

static void refused_before_writing(void)
{
	char dir[] = "/tmp/sewerrt-dataset-XXXXXX";
	if (!CHECK(mkdtemp(dir) != NULL))
		return;
	char root[64];
	snprintf(root, sizeof root, "%s/set", dir);
	struct srt_scene *scene = srt_scene_create_default(NULL);
	struct srt_camera_desc cam = srt_scene_camera(scene);
	srt_camera_desc_reset(&cam, SRT_CAMERA_EQUIRECTANGULAR);
	srt_scene_set_camera(scene, &cam);
	struct srt_error err = {0};
	CHECK(srt_scene_commit(scene, &err));
	struct srt_render_settings st = small_settings(scene);
	/* OpenCV has no equirectangular model: refused, naming both */
	struct srt_dataset_settings ds = {.dir = root, .exports = 1u << SRT_EXPORT_OPENCV};
	CHECK(!srt_dataset_write(scene, NULL, &st, &ds, NULL, &err));
	CHECK(strstr(err.message, "equirectangular") && strstr(err.message, "opencv"));
	struct stat s;
	CHECK(stat(root, &s) != 0);
	/* automatic exports leave it out and say why in dataset.json */
	ds.exports = SRT_DATASET_EXPORTS_AUTO;
	struct srt_dataset_stats stats;
	CHECK(srt_dataset_write(scene, NULL, &st, &ds, &stats, &err));
	CHECK(!(stats.exports & (1u << SRT_EXPORT_OPENCV)));
	CHECK(stats.exports & (1u << SRT_EXPORT_NERFSTUDIO));
	char path[128];
	snprintf(path, sizeof path, "%s/dataset.json", root);
	size_t len;
	char *manifest = slurp(path, &len);
	CHECK(manifest && strstr(manifest, "\"left_out\"") && strstr(manifest, "\"opencv\""));
	free(manifest);
	/* one frame without a trajectory, at stamp 0 */
	snprintf(path, sizeof path, "%s/cam0/color/000000_0.000000000.png", root);
	CHECK(stat(path, &s) == 0);
	/* a resume of a folder with no dataset, and resume with overwrite */
	char empty[64];
	snprintf(empty, sizeof empty, "%s/empty", dir);
	ds = (struct srt_dataset_settings){.dir = empty, .flags = SRT_DATASET_RESUME};
	CHECK(!srt_dataset_write(scene, NULL, &st, &ds, NULL, &err));
	CHECK(strstr(err.message, "holds no dataset") != NULL);
	ds.flags = SRT_DATASET_RESUME | SRT_DATASET_OVERWRITE;
	CHECK(!srt_dataset_write(scene, NULL, &st, &ds, NULL, &err));
	srt_scene_destroy(scene);
	remove_tree(dir);
}

/* The whole chain: `sewerrt dataset`'s own files read by the real tools.
 * The ground-truth hit position of every pixel (the EXR's P channels,
 * read by OpenEXR's library) is projected by OpenCV (cv2.projectPoints,
 * cv2.fisheye) with the calibration and poses the dataset wrote, and by
 * COLMAP's model after `colmap model_converter` read the text model back;
 * each must land on its pixel's centre within 1e-3 px
 * (tests/export_opencv.py, tests/export_colmap.py). */
static void vision_tools_read_the_dataset_back(void)
{
	char dir[] = "/tmp/sewerrt-dataset-XXXXXX";
	if (!CHECK(mkdtemp(dir) != NULL))
		return;
	struct srt_scene *scene = srt_scene_create_default(NULL);
	struct srt_rig_camera rig[2] = {{.name = "front"}, {.name = "side"}};
	srt_camera_desc_reset(&rig[0].desc, SRT_CAMERA_PINHOLE);
	rig[0].desc.fx = 34;
	rig[0].desc.fy = 33;
	rig[0].desc.cx = 19.25;
	rig[0].desc.k1 = -0.12;
	rig[0].desc.k2 = 0.03;
	rig[0].desc.p1 = 0.001;
	rig[0].body_from_camera = srt_pose_identity();
	srt_camera_desc_reset(&rig[1].desc, SRT_CAMERA_KANNALA_BRANDT);
	rig[1].desc.fov_deg = 150;
	rig[1].desc.k1 = 0.04;
	rig[1].desc.k3 = -0.002;
	double half = 15 * PI / 180;
	rig[1].body_from_camera = (struct srt_pose){.t = {0.25, -0.05, 0.1},
						    .q = {0, sin(half), 0, cos(half)}};
	struct srt_error err = {0};
	CHECK(srt_scene_set_rig(scene, rig, 2, srt_pose_identity(), &err));
	CHECK(srt_scene_commit(scene, &err));
	struct srt_trajectory *traj = orbit(2);
	struct srt_render_settings st = small_settings(scene);
	struct srt_dataset_settings ds = {
		.dir = dir,
		.files = SRT_DATASET_PNG | SRT_DATASET_EXR,
		.exports = (1u << SRT_EXPORT_OPENCV) | (1u << SRT_EXPORT_COLMAP) |
			   (1u << SRT_EXPORT_TUM),
		.flags = SRT_DATASET_OVERWRITE, /* mkdtemp made it */
	};
	if (!CHECK(srt_dataset_write(scene, traj, &st, &ds, NULL, &err)))
		fprintf(stderr, "  %s\n", err.message);

	/* points.txt, as tests/export_common.py reads it */
	char path[256];
	snprintf(path, sizeof path, "%s/points.txt", dir);
	FILE *pts = fopen(path, "w");
	if (!CHECK(pts != NULL))
		return;
	size_t npoints = 0;
	for (int i = 0; i < 2; i++) {
		double secs;
		const char *stamp;
		struct srt_pose b;
		CHECK(srt_trajectory_pose(traj, (size_t)i, &secs, &stamp, &b));
		fprintf(pts, "body %d %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", i, b.t.x, b.t.y,
			b.t.z, b.q[0], b.q[1], b.q[2], b.q[3]);
		for (int c = 0; c < 2; c++) {
			char exr[256], image[128];
			static const char *const names[2] = {"front", "side"};
			snprintf(exr, sizeof exr, "%s/%s/exr/%06d_%.9f.exr", dir, names[c], i,
				 i / 10.0);
			snprintf(image, sizeof image, "%s/color/%06d_%.9f.png", names[c], i,
				 i / 10.0);
			struct exr_file f;
			if (!CHECK(exr_read(exr, &f, NULL)))
				continue;
			int px = exr_channel(&f, "P.x"), py = exr_channel(&f, "P.y"),
			    pz = exr_channel(&f, "P.z");
			CHECK(px >= 0 && py >= 0 && pz >= 0 && f.type[px] == EXR_PIXEL_FLOAT);
			for (int y = 0; px >= 0 && y < f.height; y++)
				for (int x = 0; x < f.width; x++) {
					size_t k = (size_t)y * f.width + x;
					float X = ((float *)f.data[px])[k], Y = ((float *)f.data[py])[k],
					      Z = ((float *)f.data[pz])[k];
					if (!isfinite(X) || !isfinite(Y) || !isfinite(Z))
						continue; /* no ray, or no hit */
					fprintf(pts, "point %d %s %s %.9g %.9g %.9g %.17g %.17g\n", i,
						names[c], image, X, Y, Z, x + 0.5, y + 0.5);
					npoints++;
				}
			exr_file_free(&f);
		}
	}
	fclose(pts);
	/* a third of the pixels at least see the board or a sphere (the
	 * fisheye's image circle and the sky take the rest): 2308 of 4800 */
	CHECK(npoints > 2 * 2 * W * H / 3);
	char cmd[512];
	snprintf(cmd, sizeof cmd, "/usr/bin/python3 tests/export_opencv.py %s >&2", dir);
	CHECK(system(cmd) == 0);
	snprintf(cmd, sizeof cmd, "/usr/bin/python3 tests/export_colmap.py %s >&2", dir);
	CHECK(system(cmd) == 0);
	srt_trajectory_destroy(traj);
	srt_scene_destroy(scene);
	remove_tree(dir);
}

/* The images handed out: every second one from `first`, as a worker of
 * a spread run would be given them. */
struct hand_out {
	long next, step, total;
	int calls;
};

static long hand_out_next(void *ctx)
{
	struct hand_out *h = ctx;
	h->calls++;
	if (h->next >= h->total)
		return -1;
	long k = h->next;
	h->next += h->step;
	return k;
}

/* A run spread over processes, as the MPI driver makes it: one call lays
 * the folder out (dataset.json, the exports) and renders nothing, two
 * more render the even and the odd images alone (SRT_DATASET_IMAGES_ONLY),
 * in any order. The folder is the one-process run's, byte for byte; images
 * alone are refused in a folder holding no dataset or another one. */
static void spread_over_callers_is_one_run(void)
{
	char dir[] = "/tmp/sewerrt-dataset-XXXXXX";
	if (!CHECK(mkdtemp(dir) != NULL))
		return;
	char whole[64], spread[64], empty[64];
	snprintf(whole, sizeof whole, "%s/whole", dir);
	snprintf(spread, sizeof spread, "%s/spread", dir);
	snprintf(empty, sizeof empty, "%s/empty", dir);
	struct srt_scene *scene = rig_scene();
	struct srt_trajectory *traj = orbit(3);
	struct srt_render_settings st = small_settings(scene);
	struct srt_dataset_settings ds = {
		.dir = whole,
		.files = SRT_DATASET_PNG | SRT_DATASET_DEPTH16 | SRT_DATASET_MASK,
		.exports = 1u << SRT_EXPORT_TUM,
		.source = "test",
	};
	struct srt_dataset_stats stats;
	struct srt_error err = {0};
	CHECK(srt_dataset_write(scene, traj, &st, &ds, &stats, &err));

	/* images alone where there is no dataset yet */
	struct hand_out none = {.next = 0, .step = 1, .total = 0};
	ds.dir = empty;
	ds.flags = SRT_DATASET_IMAGES_ONLY;
	ds.next_image = hand_out_next;
	ds.image_ctx = &none;
	CHECK(!srt_dataset_write(scene, traj, &st, &ds, &stats, &err) &&
	      strstr(err.message, "holds no dataset") != NULL);
	ds.flags = SRT_DATASET_IMAGES_ONLY | SRT_DATASET_OVERWRITE;
	CHECK(!srt_dataset_write(scene, traj, &st, &ds, &stats, &err));

	/* the coordinator's call: the layout, no image */
	ds.dir = spread;
	ds.flags = 0;
	CHECK(srt_dataset_write(scene, traj, &st, &ds, &stats, &err));
	CHECK(none.calls == 1 && stats.images_rendered == 0 && stats.images == 6 &&
	      stats.exports == 1u << SRT_EXPORT_TUM);
	/* the odd images, then the even, as two workers */
	struct hand_out odd = {.next = 1, .step = 2, .total = 6};
	struct hand_out even = {.next = 0, .step = 2, .total = 6};
	ds.flags = SRT_DATASET_IMAGES_ONLY;
	ds.image_ctx = &odd;
	CHECK(srt_dataset_write(scene, traj, &st, &ds, &stats, &err));
	CHECK(stats.images_rendered == 3 && stats.exports == 0 && odd.calls == 4);
	ds.image_ctx = &even;
	CHECK(srt_dataset_write(scene, traj, &st, &ds, &stats, &err));
	CHECK(stats.images_rendered == 3 && stats.images_kept == 0);
	static const char *const cams[] = {"front", "side", NULL};
	static const char *const folders[] = {"color", "depth", "mask", NULL};
	check_same_tree(whole, spread, cams, folders, 3);
	char x[128], y[128];
	snprintf(x, sizeof x, "%s/poses/side.txt", whole); /* the TUM export's */
	snprintf(y, sizeof y, "%s/poses/side.txt", spread);
	CHECK(same_bytes(x, y));
	/* a resumed worker keeps what is there */
	even = (struct hand_out){.next = 0, .step = 2, .total = 6};
	CHECK(srt_dataset_write(scene, traj, &st, &ds, &stats, &err));
	CHECK(stats.images_rendered == 0 && stats.images_kept == 3);
	srt_trajectory_destroy(traj);
	srt_scene_destroy(scene);
	remove_tree(dir);
}

const struct test_case tests_dataset[] = {
	{"spread_over_callers_is_one_run", spread_over_callers_is_one_run},
	{"vision_tools_read_the_dataset_back", vision_tools_read_the_dataset_back},
	{"images_are_their_renders", images_are_their_renders},
	{"cancelled_then_resumed", cancelled_then_resumed},
	{"refused_before_writing", refused_before_writing},
	{NULL, NULL},
};
