/* Ground truth beside the colour: each pixel centre's first hit, exact
 * whatever sampling did, "no ray" and "no hit" told apart; PFM files. */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "image/image_impl.h"
#include "sewerrt/sewerrt.h"
#include "reproject.h"
#include "test.h"

/* A unit sphere at the origin; the pinhole 10 away sees it in the middle. */
static struct srt_scene *sphere_scene(int *id)
{
	struct srt_scene *s = srt_scene_create(NULL);
	struct srt_material m = srt_material_default();
	int mi = srt_scene_add_material(s, &m, NULL);
	srt_scene_add_sphere(s, (struct srt_vec3){5, 5, -40}, 0.5, mi, NULL, NULL);
	*id = srt_scene_add_sphere(s, (struct srt_vec3){0, 0, 0}, 1.0, mi, NULL, NULL);
	CHECK(srt_scene_commit(s, NULL));
	return s;
}

static struct srt_camera_desc pinhole(void)
{
	/* real_width 1, fov 40: d_s = 0.5 / tan 20 deg = 1.37373871; the
	 * pinhole is at z = 10 - d_s */
	return (struct srt_camera_desc){.kind = SRT_CAMERA_PINHOLE, .position = {0, 0, 10},
					.look_at = {0, 0, 0}, .up = {0, 1, 0},
					.real_width = 1.0, .fov_deg = 40};
}

static struct srt_render_settings settings(int w, int h)
{
	return (struct srt_render_settings){.width = w, .height = h, .max_depth = 2,
					    .threads = 2, .aovs = SRT_AOV_ALL};
}

/* The sphere scene through the pinhole at w x h with every buffer kept
 * (aovs: which); *id is the unit sphere's object id. */
static struct srt_image *render_spheres(int w, int h, unsigned aovs, int *id)
{
	struct srt_scene *s = sphere_scene(id);
	struct srt_camera_desc c = pinhole();
	struct srt_render_settings st = settings(w, h);
	st.aovs = aovs;
	struct srt_image *img = test_render(s, &c, &st, NULL, NULL);
	srt_scene_destroy(s);
	CHECK(img != NULL);
	return img;
}

static void centre_pixel_hits_the_sphere_front(void)
{
	int id;
	struct srt_image *img = render_spheres(101, 101, SRT_AOV_ALL, &id);
	if (!img)
		return;
	CHECK(srt_image_aovs(img) == SRT_AOV_ALL);
	/* pixel 50's centre is the image centre: the ray down the axis */
	struct srt_ground_truth g = srt_image_ground_truth(img, 50, 50);
	double ds = 0.5 / tan(20 * PI / 180);
	CHECK_NEAR(g.distance, 10 - ds - 1, 1e-12);
	CHECK_NEAR(g.depth, 10 - ds - 1, 1e-12);
	CHECK_NEAR(g.position.x, 0, 1e-12);
	CHECK_NEAR(g.position.z, 1, 1e-12);
	CHECK_NEAR(g.normal.z, 1, 1e-6);
	CHECK(g.object_id == id);
	/* a corner looks past the sphere: a ray, no hit */
	g = srt_image_ground_truth(img, 0, 0);
	CHECK(srt_image_mask(img, 0, 0) == 1);
	CHECK(isinf(g.distance) && g.distance > 0 && isinf(g.depth));
	CHECK(g.object_id == -1);
	CHECK(g.normal.x == 0 && g.normal.y == 0 && g.normal.z == 0);
	srt_image_destroy(img);
}

static void depth_is_along_the_axis_distance_along_the_ray(void)
{
	/* Off-centre: distance = depth / cos(angle to the axis), the angle
	 * of the ray through the pixel centre. */
	int id;
	struct srt_image *img = render_spheres(101, 101, SRT_AOV_ALL, &id);
	if (!img)
		return;
	double ds = 0.5 / tan(20 * PI / 180);
	int checked = 0;
	for (int y = 0; y < 101; y += 2)
		for (int x = 0; x < 101; x += 2) {
			struct srt_ground_truth g = srt_image_ground_truth(img, x, y);
			if (g.object_id != id)
				continue;
			/* the rectangle point of this pixel and the ray to it */
			double px = ((x + 0.5) / 101 * 2 - 1) * 0.5;
			double py = (1 - (y + 0.5) / 101 * 2) * 0.5;
			double cosang = ds / sqrt(ds * ds + px * px + py * py);
			CHECK_NEAR(g.depth, g.distance * cosang, 1e-9);
			/* the hit lies on the unit sphere, the normal is its radius */
			double r = sqrt(g.position.x * g.position.x + g.position.y * g.position.y +
					g.position.z * g.position.z);
			CHECK_NEAR(r, 1.0, 1e-9);
			CHECK_NEAR(g.normal.x, g.position.x, 1e-6);
			checked++;
		}
	CHECK(checked > 150); /* about pi 15.4^2 / 4 = 186 */
	srt_image_destroy(img);
}

static void no_ray_is_nan_not_a_fake_depth(void)
{
	int id;
	struct srt_scene *s = sphere_scene(&id);
	struct srt_camera_desc c = pinhole();
	c.kind = SRT_CAMERA_FISHEYE;
	c.fov_deg = 0;
	struct srt_render_settings st = settings(64, 48);
	struct srt_image *img = test_render(s, &c, &st, NULL, NULL);
	if (!CHECK(img != NULL))
		return;
	struct srt_ground_truth g = srt_image_ground_truth(img, 0, 0);
	CHECK(srt_image_mask(img, 0, 0) == 0);
	CHECK(isnan(g.distance) && isnan(g.depth) && isnan(g.position.x) && isnan(g.normal.x));
	CHECK(g.object_id == -1);
	g = srt_image_ground_truth(img, 32, 24); /* the centre sees the sphere */
	CHECK(g.object_id == id && g.distance > 0);
	srt_image_destroy(img);
	srt_scene_destroy(s);
}

static void truth_ignores_samples_and_adaptive(void)
{
	struct srt_scene *s = srt_scene_create_default(NULL);
	CHECK(srt_scene_commit(s, NULL));
	struct srt_camera_desc c = srt_scene_camera(s);
	struct srt_render_settings st = srt_scene_settings(s);
	st.width = 80;
	st.height = 60;
	st.aovs = SRT_AOV_DEPTH | SRT_AOV_OBJECT_ID;
	struct srt_image *a = test_render(s, &c, &st, NULL, NULL);
	st.samples = 9;
	struct srt_image *b = test_render(s, &c, &st, NULL, NULL);
	st.samples = 1;
	st.adaptive = 0.5;
	struct srt_image *d = test_render(s, &c, &st, NULL, NULL);
	size_t n = 80 * 60;
	CHECK(a && b && d);
	if (a && b && d) {
		CHECK(!memcmp(a->depth, b->depth, n * sizeof(double)));
		CHECK(!memcmp(a->depth, d->depth, n * sizeof(double)));
		CHECK(!memcmp(a->object_id, d->object_id, n * sizeof(int32_t)));
		CHECK(a->normal == NULL && a->position == NULL);
	}
	srt_image_destroy(a);
	srt_image_destroy(b);
	srt_image_destroy(d);
	srt_scene_destroy(s);
}

static void pfm_holds_the_values_bottom_row_first(void)
{
	int id;
	struct srt_image *img = render_spheres(101, 101, SRT_AOV_ALL, &id);
	if (!img)
		return;
	char dpath[512], npath[512];
	snprintf(dpath, sizeof dpath, "%s/truth-depth.pfm", test_build_dir());
	snprintf(npath, sizeof npath, "%s/truth-normal.pfm", test_build_dir());
	struct srt_output out[2] = {{.kind = SRT_OUTPUT_DEPTH, .path = dpath}, {.kind = SRT_OUTPUT_NORMAL, .path = npath}};
	CHECK(srt_image_write_outputs(img, out, 2, NULL));
	FILE *f = fopen(dpath, "rb");
	if (CHECK(f != NULL)) {
		char magic[3] = "";
		int w = 0, h = 0;
		double scale = 0;
		CHECK(fscanf(f, "%2s %d %d %lf", magic, &w, &h, &scale) == 4);
		fgetc(f); /* the one whitespace after the scale */
		CHECK(!strcmp(magic, "Pf") && w == 101 && h == 101 && scale == -1.0);
		float *v = malloc(101 * 101 * sizeof *v);
		CHECK(fread(v, sizeof *v, 101 * 101, f) == 101 * 101);
		/* file row 0 is image row 100. The small sphere up and to the
		 * right breaks the image's up-down symmetry: find a pixel whose
		 * mirror across the middle row holds another depth, and check
		 * both land in their own rows. */
		int found = 0;
		for (int y = 0; y < 50 && !found; y++)
			for (int x = 0; x < 101 && !found; x++) {
				double up = srt_image_ground_truth(img, x, y).depth;
				double down = srt_image_ground_truth(img, x, 100 - y).depth;
				if (isfinite(up) && up != down) {
					CHECK(v[(100 - y) * 101 + x] == (float)up);
					CHECK(v[y * 101 + x] == (float)down);
					found = 1;
				}
			}
		CHECK(found);
		CHECK(isinf(v[0])); /* corner: no hit */
		free(v);
		fclose(f);
	}
	f = fopen(npath, "rb");
	if (CHECK(f != NULL)) {
		char magic[3] = "";
		CHECK(fscanf(f, "%2s", magic) == 1 && !strcmp(magic, "PF"));
		fseek(f, 0, SEEK_END);
		CHECK(ftell(f) == (long)strlen("PF\n101 101\n-1.0\n") + 101 * 101 * 12);
		fclose(f);
	}
	unlink(dpath);
	unlink(npath);
	srt_image_destroy(img);
}

static void truth_not_kept_is_not_written(void)
{
	int id;
	struct srt_scene *s = sphere_scene(&id);
	struct srt_camera_desc c = pinhole();
	struct srt_render_settings st = settings(16, 16);
	st.aovs = SRT_AOV_DEPTH;
	struct srt_image *img = test_render(s, &c, &st, NULL, NULL);
	srt_scene_destroy(s);
	if (!CHECK(img != NULL))
		return;
	char cpath[512], ipath[512];
	snprintf(cpath, sizeof cpath, "%s/truth-colour.png", test_build_dir());
	snprintf(ipath, sizeof ipath, "%s/truth-id.pfm", test_build_dir());
	unlink(cpath);
	struct srt_output out[2] = {{.kind = SRT_OUTPUT_COLOR, .path = cpath}, {.kind = SRT_OUTPUT_OBJECT_ID, .path = ipath}};
	struct srt_error e;
	CHECK(!srt_image_write_outputs(img, out, 2, &e));
	CHECK(e.code == SRT_ERR_STATE && strstr(e.message, "truth-id.pfm") &&
	      strstr(e.message, "object id"));
	CHECK(access(cpath, F_OK) != 0 && access(ipath, F_OK) != 0);
	st.aovs = 64; /* no such buffer */
	s = sphere_scene(&id);
	CHECK(!test_render(s, &c, &st, NULL, &e) && strstr(e.message, "aovs"));
	srt_scene_destroy(s);
	srt_image_destroy(img);
}

/* Every model: each pixel centre's hit, projected back through the
 * camera's forward model, lands on that pixel centre (within 1e-4 px). */
static void hits_reproject_onto_their_pixel_centres(void)
{
	struct srt_scene *s = srt_scene_create_default(NULL);
	CHECK(srt_scene_commit(s, NULL));
	const struct srt_vec3 eye = {0, 2.5, 7}, at = {0, 1, 0}, up = {0, 1, 0};
	struct srt_camera_desc d[] = {
		{.kind = SRT_CAMERA_PLAIN, .real_width = 14},
		{.kind = SRT_CAMERA_PINHOLE, .real_width = 2, .fov_deg = 70},
		{.kind = SRT_CAMERA_PINHOLE, .real_width = 2, .fov_deg = 80, .k1 = -0.25,
		 .k2 = 0.06, .k3 = -0.004, .p1 = 0.001, .p2 = -0.0015},
		{.kind = SRT_CAMERA_PINHOLE, .real_width = 2, .fov_deg = 50, .aperture = 0.2,
		 .focus_distance = 6},
		{.kind = SRT_CAMERA_FISHEYE},
		{.kind = SRT_CAMERA_FISHEYE, .law = SRT_FISHEYE_EQUIDISTANT, .fov_deg = 300},
		{.kind = SRT_CAMERA_FISHEYE, .law = SRT_FISHEYE_EQUISOLID, .fov_deg = 250,
		 .circle = SRT_CIRCLE_DIAGONAL},
		{.kind = SRT_CAMERA_FISHEYE, .law = SRT_FISHEYE_STEREOGRAPHIC, .fov_deg = 220,
		 .circle = SRT_CIRCLE_FILL_WIDTH},
		{.kind = SRT_CAMERA_FISHEYE360},
		{.kind = SRT_CAMERA_KANNALA_BRANDT, .fov_deg = 210, .k1 = 0.03, .k2 = -0.01,
		 .k3 = 0.002, .k4 = -0.0002},
		{.kind = SRT_CAMERA_DOUBLE_SPHERE, .fov_deg = 195, .xi = -0.2, .alpha = 0.6},
		{.kind = SRT_CAMERA_UCM, .fov_deg = 190, .alpha = 0.65},
		{.kind = SRT_CAMERA_EUCM, .fov_deg = 190, .alpha = 0.6, .beta = 1.2},
		{.kind = SRT_CAMERA_EQUIRECTANGULAR},
		{.kind = SRT_CAMERA_CYLINDRICAL, .fov_deg = 300},
	};
	for (size_t m = 0; m < sizeof d / sizeof d[0]; m++) {
		d[m].position = eye;
		d[m].look_at = at;
		d[m].up = up;
		struct reprojection r;
		if (test_reprojection(s, &d[m], 64, 48, &r) &&
		    !CHECK(r.hits > 100 && r.worst <= 1e-4))
			fprintf(stderr, "  model %zu: %d hits, worst %.3g px\n", m, r.hits, r.worst);
	}
	srt_scene_destroy(s);
}

/* srt_image_copy gives each plane as the per-pixel calls do, and refuses
 * what the render did not keep or a short buffer; srt_image_picture is
 * the sRGB of the colour and the grey preview of depth (nearest hit 255,
 * farthest 0.15 of it, no hit black). */
static void planes_copy_as_the_pixel_calls_give(void)
{
	int id;
	struct srt_image *img = render_spheres(33, 21, SRT_AOV_ALL, &id);
	if (!img)
		return;
	size_t n = 33 * 21;
	double *rgb = malloc(n * 3 * sizeof *rgb), *pos = malloc(n * 3 * sizeof *pos);
	double *dep = malloc(n * sizeof *dep), *ids = malloc(n * sizeof *ids);
	uint8_t *pic = malloc(n * 3);
	struct srt_error e;
	CHECK(srt_image_channels(SRT_OUTPUT_COLOR) == 3 && srt_image_channels(SRT_OUTPUT_DEPTH) == 1 &&
	      srt_image_channels(SRT_OUTPUT_CAMERA) == 0 && srt_image_channels(SRT_OUTPUT_DEPTH16) == 0);
	CHECK(srt_image_copy(img, SRT_OUTPUT_COLOR, rgb, n * 3, NULL));
	CHECK(srt_image_copy(img, SRT_OUTPUT_POSITION, pos, n * 3, NULL));
	CHECK(srt_image_copy(img, SRT_OUTPUT_DEPTH, dep, n, NULL));
	CHECK(srt_image_copy(img, SRT_OUTPUT_OBJECT_ID, ids, n, NULL));
	int bad = 0, hits = 0;
	double nearest = INFINITY, farthest = 0;
	for (int y = 0; y < 21; y++)
		for (int x = 0; x < 33; x++) {
			size_t k = (size_t)y * 33 + x;
			struct srt_color c = srt_image_pixel(img, x, y);
			struct srt_ground_truth g = srt_image_ground_truth(img, x, y);
			bad += rgb[3 * k] != c.r || rgb[3 * k + 1] != c.g || rgb[3 * k + 2] != c.b;
			bad += pos[3 * k] != g.position.x && !(isinf(pos[3 * k]) && isinf(g.position.x));
			bad += dep[k] != g.depth && !(isinf(dep[k]) && isinf(g.depth));
			bad += ids[k] != g.object_id;
			if (isfinite(dep[k])) {
				hits++;
				nearest = fmin(nearest, dep[k]);
				farthest = fmax(farthest, dep[k]);
			}
		}
	CHECK(bad == 0 && hits > 50);
	CHECK(srt_image_picture(img, SRT_OUTPUT_COLOR, pic, n * 3, NULL));
	bad = 0;
	for (size_t k = 0; k < n * 3; k++)
		bad += pic[k] != image_srgb8(rgb[k]);
	CHECK(bad == 0);
	CHECK(srt_image_picture(img, SRT_OUTPUT_DEPTH, pic, n * 3, NULL));
	int grey = 0, top = 0, low = 0, black = 0;
	for (size_t k = 0; k < n; k++) {
		grey += pic[3 * k] == pic[3 * k + 1] && pic[3 * k] == pic[3 * k + 2];
		top += dep[k] == nearest && pic[3 * k] == 255;
		low += dep[k] == farthest && pic[3 * k] == (uint8_t)(0.15 * 255 + 0.5);
		black += isinf(dep[k]) && pic[3 * k] == 0;
	}
	CHECK(grey == (int)n && top >= 1 && low >= 1 && black == (int)n - hits);
	/* a rectangle's picture: the colour's bytes are the whole picture's
	 * there; depth is scaled over the rectangle's own range, nearest 255
	 * and farthest 0.15 of it */
	uint8_t *whole = malloc(n * 3), rect[10 * 7 * 3];
	CHECK(srt_image_picture(img, SRT_OUTPUT_COLOR, whole, n * 3, NULL));
	CHECK(srt_image_picture_rect(img, SRT_OUTPUT_COLOR, 12, 8, 10, 7, rect, sizeof rect, NULL));
	bad = 0;
	for (int y = 0; y < 7; y++)
		bad += memcmp(rect + 3 * 10 * y, whole + 3 * ((size_t)(8 + y) * 33 + 12), 30) != 0;
	CHECK(bad == 0);
	CHECK(srt_image_picture_rect(img, SRT_OUTPUT_DEPTH, 12, 8, 10, 7, rect, sizeof rect, NULL));
	double near_r = INFINITY, far_r = 0;
	for (int y = 8; y < 15; y++)
		for (int x = 12; x < 22; x++)
			if (isfinite(dep[y * 33 + x])) {
				near_r = fmin(near_r, dep[y * 33 + x]);
				far_r = fmax(far_r, dep[y * 33 + x]);
			}
	top = low = 0;
	for (int y = 0; y < 7; y++)
		for (int x = 0; x < 10; x++) {
			double d = dep[(8 + y) * 33 + 12 + x];
			top += d == near_r && rect[3 * (y * 10 + x)] == 255;
			low += d == far_r && rect[3 * (y * 10 + x)] == (uint8_t)(0.15 * 255 + 0.5);
		}
	CHECK(near_r < far_r && top >= 1 && low >= 1);
	/* the mask's picture is its PNG's: 255 a ray, 0 none (every pixel
	 * here has one), not scaled over a range */
	CHECK(srt_image_picture(img, SRT_OUTPUT_MASK, whole, n * 3, NULL));
	bad = 0;
	for (size_t k = 0; k < n * 3; k++)
		bad += whole[k] != 255;
	CHECK(bad == 0);
	/* a rectangle not inside the image, or empty */
	CHECK(!srt_image_picture_rect(img, SRT_OUTPUT_COLOR, 30, 0, 4, 1, rect, sizeof rect, &e) &&
	      strstr(e.message, "not inside the 33 x 21 image"));
	CHECK(!srt_image_picture_rect(img, SRT_OUTPUT_COLOR, 0, 0, 0, 1, rect, sizeof rect, &e));
	CHECK(!srt_image_picture_rect(img, SRT_OUTPUT_COLOR, -1, 0, 2, 2, rect, sizeof rect, &e));
	CHECK(!srt_image_picture_rect(img, SRT_OUTPUT_COLOR, 0, 0, 10, 7, rect, 10 * 7 * 3 - 1, &e) &&
	      strstr(e.message, "needs 210 bytes"));
	free(whole);
	/* refusals: a kind that is no plane, a short buffer, a plane not kept */
	CHECK(!srt_image_copy(img, SRT_OUTPUT_CAMERA, rgb, n * 3, &e) && e.code == SRT_ERR_INVALID);
	CHECK(!srt_image_copy(img, SRT_OUTPUT_COLOR, rgb, n * 3 - 1, &e) &&
	      strstr(e.message, "2079 doubles"));
	CHECK(!srt_image_picture(img, SRT_OUTPUT_NORMAL, pic, n * 3 - 1, &e) &&
	      e.code == SRT_ERR_INVALID);
	srt_image_destroy(img);
	img = render_spheres(8, 8, SRT_AOV_DEPTH, &id);
	if (img) {
		CHECK(!srt_image_copy(img, SRT_OUTPUT_NORMAL, rgb, n * 3, &e) &&
		      strstr(e.message, "no normal plane"));
		CHECK(srt_image_copy(img, SRT_OUTPUT_MASK, dep, n, NULL) && dep[0] == 1.0);
		srt_image_destroy(img);
	}
	free(rgb);
	free(pos);
	free(dep);
	free(ids);
	free(pic);
}

/* The mask's picture is its PNG's: 255 where the camera gives a ray, 0
 * where it gives none, even when every pixel is one or the other (a
 * preview stretched over the plane's range made both a dark grey, 26). */
static void mask_picture_is_the_mask_png(void)
{
	int id;
	struct srt_image *img = render_spheres(9, 7, 0, &id);
	struct srt_image *none = srt_image_create(5, 3, NULL);
	uint8_t pic[9 * 7 * 3];
	if (!img || !none) {
		CHECK(false);
	} else {
		int full = 0, empty = 0;
		CHECK(srt_image_mask(img, 4, 3) == 1 && srt_image_mask(none, 2, 1) == 0);
		CHECK(srt_image_picture(img, SRT_OUTPUT_MASK, pic, sizeof pic, NULL));
		for (size_t k = 0; k < sizeof pic; k++)
			full += pic[k] == 255;
		CHECK(full == 9 * 7 * 3);
		CHECK(srt_image_picture(none, SRT_OUTPUT_MASK, pic, 5 * 3 * 3, NULL));
		for (size_t k = 0; k < 5 * 3 * 3; k++)
			empty += pic[k] == 0;
		CHECK(empty == 5 * 3 * 3);
	}
	srt_image_destroy(img);
	srt_image_destroy(none);
}

const struct test_case tests_truth[] = {
	{"mask_picture_is_the_mask_png", mask_picture_is_the_mask_png},
	{"planes_copy_as_the_pixel_calls_give", planes_copy_as_the_pixel_calls_give},
	{"hits_reproject_onto_their_pixel_centres", hits_reproject_onto_their_pixel_centres},
	{"centre_pixel_hits_the_sphere_front", centre_pixel_hits_the_sphere_front},
	{"depth_is_along_the_axis_distance_along_the_ray",
	 depth_is_along_the_axis_distance_along_the_ray},
	{"no_ray_is_nan_not_a_fake_depth", no_ray_is_nan_not_a_fake_depth},
	{"truth_ignores_samples_and_adaptive", truth_ignores_samples_and_adaptive},
	{"pfm_holds_the_values_bottom_row_first", pfm_holds_the_values_bottom_row_first},
	{"truth_not_kept_is_not_written", truth_not_kept_is_not_written},
	{NULL, NULL},
};
