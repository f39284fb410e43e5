/* Cross-checks against a renderer we did not write: POV-Ray 3.7 renders the
 * same flat-coloured spheres through its perspective, orthographic and
 * fisheye (equidistant) cameras, sewerrt through its pinhole, plain and
 * equidistant fisheye; each sphere's silhouette (found by its colour) must
 * fall in the same place: centroids within a pixel, areas within 2% (plus a
 * few pixels for the rim of small discs).
 *
 * Conventions: POV-Ray is left-handed (x right, y up, z into the screen),
 * sewerrt right-handed, so every POV-Ray z is our z negated (the world is
 * mirrored in the plane z = 0, which mirrors the handedness back: the images
 * agree, not mirrored). POV-Ray's perspective `angle` is the horizontal field
 * over the `right` vector, as our fov over real_width; its rays start at
 * `location`, ours at the pinhole P_s = P_k + d_s s_k, so POV-Ray's location
 * is our pinhole; its `sky` is our up (each camera is tried level and
 * rolled). Its orthographic camera spans |right| x |up| = our
 * real_width x real_height. Its fisheye is the equidistant law with `angle`
 * the full field, and scales the image by |right| and |up|: right = W/min(W,H),
 * up = H/min(W,H) inscribe the circle as ours. POV-Ray 3.7 samples pixel
 * centres (tracepixel.cpp moves to the centre) as we do; the centroid
 * differences below would show a half-pixel offset as 0.5.
 *
 * Soft shadows: POV-Ray's rectangular area light (a grid of point
 * lights, made a cosine emitter of inverse-square falloff) against our
 * rectangle light, image against image (rect_light_matches_povray_area_light
 * states the model and the tolerances). Its circular, oriented area light
 * is no match for our sphere: its grid is squeezed onto a disc
 * (lighting.cpp's square-to-circle map), not uniform in area or solid
 * angle.
 *
 * Skipped, not passed, when povray is not on PATH. */
#include <math.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "sewerrt/sewerrt.h"
#include "silhouette.h"
#include "test.h"

#define NBALLS 6

struct ball {
	struct srt_vec3 c;
	double r;
	struct srt_color color;
};

/* Colours of 0 and 1 only: the same in linear and sRGB 8-bit. */
static const struct srt_color palette[NBALLS] = {
	{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}, {1, 0, 1}, {0, 1, 1},
};

/* Spheres in front of a camera near the origin looking down -z, at several
 * depths and off-axis positions (perspective and orthographic). */
static const struct ball front_balls[NBALLS] = {
	{{0, 0, 0}, 1.0, {1, 0, 0}},      {{2.5, 1.2, -2}, 0.8, {0, 1, 0}},
	{{-2.8, -1, 1}, 0.6, {0, 0, 1}},  {{-1.5, 1.8, -4}, 1.1, {1, 1, 0}},
	{{1.6, -1.7, 2}, 0.5, {1, 0, 1}}, {{0.3, 2.2, 3}, 0.4, {0, 1, 1}},
};

/* Spheres all around a fisheye at the origin looking down -z: on the
 * axis, and at about 25, 45, 65 and 80 degrees off it, in several
 * directions (at least 2 radii away). */
static const struct ball fish_balls[NBALLS] = {
	{{0, 0, -6}, 1.0, {1, 0, 0}},     {{2.3, 0.5, -5}, 0.7, {0, 1, 0}},
	{{-3, 2.5, -4}, 0.8, {0, 0, 1}},  {{-3.5, -3.5, -2.4}, 0.9, {1, 1, 0}},
	{{4.5, -2.0, -0.9}, 0.6, {1, 0, 1}}, {{0.5, 5, -3.2}, 0.7, {0, 1, 1}},
};

static bool have_povray(void)
{
	return system("command -v povray >/dev/null 2>&1") == 0;
}

static struct srt_scene *our_scene(const struct ball *balls)
{
	struct srt_scene *s = srt_scene_create(NULL);
	for (int k = 0; k < NBALLS; k++) {
		struct srt_material m = srt_material_default();
		m.color = balls[k].color;
		m.ambient = 1;
		m.diffuse = 0;
		int mi = srt_scene_add_material(s, &m, NULL);
		srt_scene_add_sphere(s, balls[k].c, balls[k].r, mi, NULL, NULL);
	}
	CHECK(srt_scene_commit(s, NULL));
	return s;
}

static bool our_labels(const struct ball *balls, const struct srt_camera_desc *cam,
		       int w, int h, struct labels *out)
{
	struct srt_scene *s = our_scene(balls);
	struct srt_render_settings st = srt_scene_settings(s);
	st.width = w;
	st.height = h;
	st.max_depth = 0;
	st.background = (struct srt_color){0, 0, 0};
	st.ambient = (struct srt_color){1, 1, 1};
	st.threads = 2;
	struct srt_error err;
	struct srt_image *img = test_render(s, cam, &st, NULL, &err);
	bool ok = CHECK(img != NULL) && labels_from_image(out, img, palette, NBALLS, 1e-6);
	if (!img)
		fprintf(stderr, "  render: %s\n", err.message);
	srt_image_destroy(img);
	srt_scene_destroy(s);
	return ok;
}

/* Writes the scene with camera text `camera` (POV-Ray syntax, z already
 * mirrored), renders it to a PNG in a fresh folder under the build folder
 * and labels it. */
static bool povray_labels(const struct ball *balls, const char *camera, int w, int h,
			  struct labels *out)
{
	char dir[512], pov[600], png[600], cmd[2400];
	snprintf(dir, sizeof dir, "%s/povray-XXXXXX", test_build_dir());
	if (!CHECK(mkdtemp(dir) != NULL))
		return false;
	snprintf(pov, sizeof pov, "%s/scene.pov", dir);
	snprintf(png, sizeof png, "%s/scene.png", dir);
	FILE *f = fopen(pov, "w");
	if (!CHECK(f != NULL))
		return false;
	fprintf(f, "#version 3.7;\n"
		   "global_settings { assumed_gamma 1.0 ambient_light 1 }\n"
		   "background { rgb 0 }\n%s\n", camera);
	for (int k = 0; k < NBALLS; k++)
		fprintf(f, "sphere { <%.17g, %.17g, %.17g>, %.17g pigment { rgb <%g, %g, %g> } "
			   "finish { ambient 1 diffuse 0 specular 0 phong 0 } }\n",
			balls[k].c.x, balls[k].c.y, -balls[k].c.z, balls[k].r,
			balls[k].color.r, balls[k].color.g, balls[k].color.b);
	fclose(f);
	snprintf(cmd, sizeof cmd,
		 "cd '%s' && povray +W%d +H%d -A -D +FN +Oscene.png scene.pov >povray.log 2>&1",
		 dir, w, h);
	bool ok = CHECK(system(cmd) == 0) && CHECK(labels_from_png(out, png, palette, NBALLS));
	if (!ok)
		fprintf(stderr, "  povray failed; see %s/povray.log\n", dir);
	if (ok) {
		char log[600];
		snprintf(log, sizeof log, "%s/povray.log", dir);
		remove(log);
		remove(png);
		remove(pov);
		rmdir(dir);
	}
	return ok;
}

/* Compares each ball's silhouette in the two label images; prints the
 * largest differences. */
static void compare(const char *name, const struct labels *ours, const struct labels *pov)
{
	struct silhouette a[NBALLS], b[NBALLS];
	silhouettes(ours, NBALLS, a);
	silhouettes(pov, NBALLS, b);
	double worst_d = 0, worst_dx = 0, worst_dy = 0, worst_rel = 0, sum_dx = 0, sum_dy = 0;
	int compared = 0;
	for (int k = 0; k < NBALLS; k++) {
		CHECK(a[k].count > 20);
		CHECK(b[k].count > 20);
		if (!a[k].count || !b[k].count)
			continue;
		double dx = a[k].cx - b[k].cx, dy = a[k].cy - b[k].cy;
		double d = hypot(dx, dy);
		sum_dx += dx;
		sum_dy += dy;
		compared++;
		double da = fabs((double)a[k].count - b[k].count);
		double rel = da / b[k].count;
		/* 2% of the area, or a sixth of a pixel along the rim */
		double rim = 2 * 3.14159265358979323846 * silhouette_radius(&b[k]) / 6;
		if (!CHECK(d <= 1.0) || !CHECK(da <= fmax(0.02 * b[k].count, rim)))
			fprintf(stderr, "  %s ball %d: ours %d px at (%.3f, %.3f), "
					"POV-Ray %d px at (%.3f, %.3f)\n",
				name, k, a[k].count, a[k].cx, a[k].cy, b[k].count, b[k].cx,
				b[k].cy);
		if (d > worst_d) {
			worst_d = d;
			worst_dx = dx;
			worst_dy = dy;
		}
		worst_rel = fmax(worst_rel, rel);
	}
	/* a systematic shift, such as sampling pixel corners instead of
	 * centres (half a pixel), moves every centroid the same way */
	if (compared) {
		CHECK(fabs(sum_dx / compared) < 0.25);
		CHECK(fabs(sum_dy / compared) < 0.25);
	}
	int differ = labels_differ(ours, pov);
	printf("     povray %s: largest centroid difference %.3f px (dx %+.3f, dy %+.3f), "
	       "largest area difference %.2f%%, %d of %d pixels labelled differently\n",
	       name, worst_d, worst_dx, worst_dy, 100 * worst_rel, differ,
	       ours->width * ours->height);
}

static struct srt_vec3 vsub(struct srt_vec3 a, struct srt_vec3 b)
{
	return (struct srt_vec3){a.x - b.x, a.y - b.y, a.z - b.z};
}

/* Our pinhole at position looking at look_at with up, fov_deg over a
 * 2-unit rectangle, against POV-Ray's perspective camera at our pinhole
 * with sky = up (z mirrored). */
static void perspective_case(const char *name, struct srt_vec3 position, struct srt_vec3 up,
			     double fov_deg)
{
	const int w = 240, h = 180;
	struct srt_camera_desc cam = {.kind = SRT_CAMERA_PINHOLE, .position = position,
				      .look_at = {0, 0, 0}, .up = up,
				      .real_width = 2, .fov_deg = fov_deg};
	/* the pinhole: P_k + d_s s_k, d_s = (real_width/2) / tan(fov/2) */
	struct srt_vec3 s = vsub(cam.look_at, cam.position);
	double len = sqrt(s.x * s.x + s.y * s.y + s.z * s.z);
	double ds = 1.0 / tan(fov_deg * 3.14159265358979323846 / 360.0);
	struct srt_vec3 ps = {position.x + ds * s.x / len, position.y + ds * s.y / len,
			      position.z + ds * s.z / len};
	char pov[512];
	snprintf(pov, sizeof pov,
		 "camera { perspective location <%.17g, %.17g, %.17g> sky <%.17g, %.17g, %.17g> "
		 "right x*%d/%d up y angle %.17g look_at <0, 0, 0> }",
		 ps.x, ps.y, -ps.z, up.x, up.y, -up.z, w, h, fov_deg);
	struct labels a = {0}, b = {0};
	if (our_labels(front_balls, &cam, w, h, &a) && povray_labels(front_balls, pov, w, h, &b))
		compare(name, &a, &b);
	labels_free(&a);
	labels_free(&b);
}

static void perspective_matches_pinhole(void)
{
	if (!have_povray()) {
		test_skip("povray not installed");
		return;
	}
	perspective_case("perspective", (struct srt_vec3){0.7, 1.5, 10},
			 (struct srt_vec3){0, 1, 0}, 55);
	/* rolled (up tilted towards +x), from the side, wide */
	perspective_case("perspective rolled", (struct srt_vec3){-4, 2, 7},
			 (struct srt_vec3){0.4, 1, 0.2}, 80);
}

static void orthographic_case(const char *name, struct srt_vec3 position, struct srt_vec3 up)
{
	const int w = 240, h = 180;
	struct srt_camera_desc cam = {.kind = SRT_CAMERA_PLAIN, .position = position,
				      .look_at = {0, 0, 0}, .up = up,
				      .real_width = 9, .real_height = 6.75};
	char pov[512];
	snprintf(pov, sizeof pov,
		 "camera { orthographic location <%.17g, %.17g, %.17g> sky <%.17g, %.17g, %.17g> "
		 "right x*9 up y*6.75 look_at <0, 0, 0> }",
		 position.x, position.y, -position.z, up.x, up.y, -up.z);
	struct labels a = {0}, b = {0};
	if (our_labels(front_balls, &cam, w, h, &a) && povray_labels(front_balls, pov, w, h, &b))
		compare(name, &a, &b);
	labels_free(&a);
	labels_free(&b);
}

static void orthographic_matches_plain(void)
{
	if (!have_povray()) {
		test_skip("povray not installed");
		return;
	}
	orthographic_case("orthographic", (struct srt_vec3){1, 3, 10}, (struct srt_vec3){0, 1, 0});
	orthographic_case("orthographic rolled", (struct srt_vec3){6, -2, 8},
			  (struct srt_vec3){-0.3, 1, 0.1});
}

/* Does this build's fisheye follow desc.law? A ball 60 degrees off axis
 * sits at r = sin 60 = 0.87 (orthographic) or 60/90 = 0.67 (equidistant)
 * of the circle's radius: the two images differ unless law is ignored. */
static bool equidistant_law_implemented(void)
{
	static const struct ball probe[NBALLS] = {
		{{0, 5.196, -3}, 0.5, {1, 0, 0}},
	};
	struct srt_camera_desc cam = {.kind = SRT_CAMERA_FISHEYE, .position = {0, 0, 0},
				      .look_at = {0, 0, -1}, .up = {0, 1, 0},
				      .real_width = 2, .fov_deg = 180};
	struct labels o = {0}, e = {0};
	bool differ = false;
	cam.law = SRT_FISHEYE_ORTHOGRAPHIC;
	if (our_labels(probe, &cam, 32, 32, &o)) {
		cam.law = SRT_FISHEYE_EQUIDISTANT;
		if (our_labels(probe, &cam, 32, 32, &e))
			differ = labels_differ(&o, &e) > 0;
	}
	labels_free(&o);
	labels_free(&e);
	return differ;
}

#define FISH_W 240
#define FISH_H 180
#define FISH_POV "camera { fisheye location <0, 0, 0> right x*240/180 up y angle 180 " \
		 "look_at <0, 0, 1> }"

/* The POV-Ray side of the fisheye check on its own, so that a failure
 * after the equidistant law is merged points at our code: POV-Ray's image
 * must put each ball where the equidistant law r = theta / 90 degrees puts
 * its centre (radius 90 pixels, the circle inscribed in 240 x 180). The
 * centroid of a ball's image is not its centre's image; for these small
 * balls the two are within a third of a pixel. */
static void povray_fisheye_is_equidistant(void)
{
	if (!have_povray()) {
		test_skip("povray not installed");
		return;
	}
	struct labels b = {0};
	if (povray_labels(fish_balls, FISH_POV, FISH_W, FISH_H, &b)) {
		struct silhouette sl[NBALLS];
		silhouettes(&b, NBALLS, sl);
		double worst = 0;
		for (int k = 0; k < NBALLS; k++) {
			struct srt_vec3 c = fish_balls[k].c;
			double len = sqrt(c.x * c.x + c.y * c.y + c.z * c.z);
			double lat = hypot(c.x, c.y);
			double r = acos(-c.z / len) / (3.14159265358979323846 / 2) * (FISH_H / 2);
			double ex = FISH_W / 2.0 + (lat > 0 ? r * c.x / lat : 0);
			double ey = FISH_H / 2.0 - (lat > 0 ? r * c.y / lat : 0);
			double d = hypot(sl[k].cx - ex, sl[k].cy - ey);
			CHECK(d < 0.35);
			worst = fmax(worst, d);
		}
		printf("     povray fisheye: every ball within %.3f px of the equidistant law\n",
		       worst);
	}
	labels_free(&b);
}

static void fisheye_matches_equidistant(void)
{
	if (!have_povray()) {
		test_skip("povray not installed");
		return;
	}
	if (!equidistant_law_implemented()) {
		test_skip("equidistant fisheye law not implemented (this build ignores desc.law)");
		return;
	}
	struct srt_camera_desc cam = {.kind = SRT_CAMERA_FISHEYE, .position = {0, 0, 0},
				      .look_at = {0, 0, -1}, .up = {0, 1, 0},
				      .real_width = 2, .fov_deg = 180,
				      .law = SRT_FISHEYE_EQUIDISTANT};
	struct labels a = {0}, b = {0};
	if (our_labels(fish_balls, &cam, FISH_W, FISH_H, &a) &&
	    povray_labels(fish_balls, FISH_POV, FISH_W, FISH_H, &b))
		compare("fisheye", &a, &b);
	labels_free(&a);
	labels_free(&b);
}

/* Soft shadows. POV-Ray's area light is an n x n grid of point lights
 * spanning its axes edge to edge (lighting.cpp: axis * (j / (n - 1) -
 * 0.5)), each of colour / n^2; with area_illumination each grid light
 * shades with its own direction; a spotlight of radius -90, falloff 90,
 * tightness 1 weights each grid light by the cosine between its ray and
 * point_at (pow(cos, tightness), no smoothing below the radius), and
 * fade_power 2 over a fade_distance f attenuates by 2 / (1 + (d / f)^2) =
 * (2 f^2 / d^2)(1 - O(f^2 / d^2)). With f = 1e-3 and colour I / (2 f^2)
 * each grid light gives (I / n^2) cos_light / d^2: our rectangle's
 * samples (falloff inverse square, one-sided cosine emitter), at the
 * centres of its n x n strata when our edges are POV-Ray's times
 * n / (n - 1). Both then estimate the same integral: POV-Ray by the
 * midpoint rule, we with a jitter a stratum. No `adaptive` (POV-Ray then
 * tests every grid light; `adaptive 0` would start from the corners and
 * may skip the rest) and no `jitter` (its jitter is random each run).
 *
 * Reading: 16-bit PNG with File_Gamma 1.0 (gAMA 1.0: linear values). */
static float *povray_render16(const char *scene, int w, int h)
{
	char dir[512], pov[600], png[600], cmd[2400];
	snprintf(dir, sizeof dir, "%s/povray-XXXXXX", test_build_dir());
	if (!CHECK(mkdtemp(dir) != NULL))
		return NULL;
	snprintf(pov, sizeof pov, "%s/scene.pov", dir);
	snprintf(png, sizeof png, "%s/scene.png", dir);
	FILE *f = fopen(pov, "w");
	if (!CHECK(f != NULL))
		return NULL;
	fputs(scene, f);
	fclose(f);
	snprintf(cmd, sizeof cmd,
		 "cd '%s' && povray +W%d +H%d -A -D +FN16 File_Gamma=1.0 +Oscene.png scene.pov "
		 ">povray.log 2>&1", dir, w, h);
	float *out = NULL;
	png_image img = {.version = PNG_IMAGE_VERSION};
	if (CHECK(system(cmd) == 0) && CHECK(png_image_begin_read_from_file(&img, png))) {
		img.format = PNG_FORMAT_LINEAR_RGB;
		uint16_t *buf = malloc(PNG_IMAGE_SIZE(img));
		if (CHECK(buf && img.width == (unsigned)w && img.height == (unsigned)h) &&
		    CHECK(png_image_finish_read(&img, NULL, buf, 0, NULL))) {
			out = malloc(sizeof *out * 3 * w * h);
			for (int k = 0; out && k < 3 * w * h; k++)
				out[k] = buf[k] / 65535.0f;
		}
		png_image_free(&img);
		free(buf);
	}
	if (!out) {
		fprintf(stderr, "  povray failed; see %s/povray.log\n", dir);
		return NULL;
	}
	char log[600];
	snprintf(log, sizeof log, "%s/povray.log", dir);
	remove(log);
	remove(png);
	remove(pov);
	rmdir(dir);
	return out;
}

/* Our half of the cross-check: a white board, a black sphere occluder
 * (with_occluder), the rectangle light at (0, 20, 0) emitting down, seen
 * from above through the plain camera. */
static struct srt_image *area_light_ours(bool with_occluder, double I, double edge, int n,
					 const struct srt_camera_desc *cam, int w, int h)
{
	struct srt_scene *s = srt_scene_create(NULL);
	struct srt_material m = srt_material_default();
	m.color = (struct srt_color){1, 1, 1};
	m.ambient = 0;
	m.diffuse = 1;
	int white = srt_scene_add_material(s, &m, NULL);
	m.diffuse = 0;
	int black = srt_scene_add_material(s, &m, NULL);
	struct srt_pivot pv = srt_pivot_identity();
	srt_scene_add_board(s, 24, 24, white, &pv, NULL);
	if (with_occluder)
		srt_scene_add_sphere(s, (struct srt_vec3){-0.3, 18, 0.2}, 0.35, black, NULL, NULL);
	/* edges x and z: x cross z = -y, emitting down */
	struct srt_light L = {.position = {0, 20, 0}, .color = {1, 1, 1}, .intensity = I,
			      .falloff = SRT_FALLOFF_INVERSE_SQUARE, .shape = SRT_LIGHT_RECT,
			      .edge_u = {edge, 0, 0}, .edge_v = {0, 0, edge}, .samples = n * n};
	CHECK(srt_scene_add_light(s, &L, NULL) == 0);
	CHECK(srt_scene_commit(s, NULL));
	struct srt_render_settings st = srt_scene_settings(s);
	st.width = w;
	st.height = h;
	st.max_depth = 0;
	st.background = (struct srt_color){0, 0, 0};
	st.ambient = (struct srt_color){0, 0, 0};
	st.threads = 2;
	struct srt_image *img = test_render(s, cam, &st, NULL, NULL);
	srt_scene_destroy(s);
	return img;
}

/* A 0.5 x 0.5 light 20 above a board, a sphere of radius 0.35 2 below
 * the light: the light subtends 1.4 degrees, so its integrand
 * g = cos_light cos / d^2 varies by at most 3.5% over it from any board
 * point in view, while the occluder so near the light spreads the
 * penumbra over 4.5 units (54 pixels).
 *
 * Where no sample of either is blocked the two images must agree to
 * 0.2% + 2/65535: a jittered and a midpoint estimate of a smooth
 * integrand (both within 1e-4 here), the 16-bit file's rounding.
 *
 * In the penumbra POV-Ray (measured, and as its code reads) multiplies
 * the unoccluded sum by the share of grid lights unblocked, where we sum
 * the unblocked samples' own weights: with k of N unblocked the two
 * differ by I (k/N)(1 - k/N)(g_max - g_min) <= 3.5% / 4 = 0.9% of the
 * value. And the two sample sets see the occluder's edge differently:
 * its silhouette on the light (a circle of radius 0.39 over the 0.5
 * square) crosses about 30 of the 256 strata, each off by a fraction
 * about uniform in (-1/2, 1/2) of 1/256: sigma = sqrt(30 / 12) / 256 =
 * 0.6% of the value for one image, 0.9% for the difference. We ask: the
 * penumbra's RMS within 2% (2 sigma plus the model's 0.9% at most) and
 * every pixel within 8% of the unoccluded value (measured: RMS 0.7%,
 * largest 3.4%, PSNR 44.5 dB). */
static void rect_light_matches_povray_area_light(void)
{
	if (!have_povray()) {
		test_skip("povray not installed");
		return;
	}
	const int w = 96, h = 96, n = 16;
	const double I = 200, fade = 1e-3;
	struct srt_camera_desc cam = {.kind = SRT_CAMERA_PLAIN, .position = {-3, 25, 0},
				      .look_at = {-3, 0, 0}, .up = {0, 0, -1},
				      .real_width = 12, .real_height = 12};
	/* our strata's centres are POV-Ray's grid: edges 0.5 n / (n - 1) */
	double edge = 0.5 * n / (n - 1.0);
	struct srt_image *ours = area_light_ours(true, I, edge, n, &cam, w, h);
	struct srt_image *open = area_light_ours(false, I, edge, n, &cam, w, h);
	char scene[2048];
	snprintf(scene, sizeof scene,
		 "#version 3.7;\n"
		 "global_settings { assumed_gamma 1.0 ambient_light 0 }\n"
		 "background { rgb 0 }\n"
		 "camera { orthographic location <-3, 25, 0> sky <0, 0, 1> right x*12 up y*12 "
		 "look_at <-3, 0, 0> }\n"
		 "box { <-12, -1, -12>, <12, 0, 12> pigment { rgb 1 } "
		 "finish { ambient 0 diffuse 1 specular 0 phong 0 } }\n"
		 "sphere { <-0.3, 18, -0.2>, 0.35 pigment { rgb 0 } "
		 "finish { ambient 0 diffuse 0 specular 0 phong 0 } }\n"
		 "light_source { <0, 20, 0> color rgb %.17g\n"
		 "  spotlight point_at <0, 19, 0> radius -90 falloff 90 tightness 1\n"
		 "  area_light <0.5, 0, 0>, <0, 0, 0.5>, %d, %d area_illumination on\n"
		 "  fade_distance %g fade_power 2 }\n",
		 I / (2 * fade * fade), n, n, fade);
	float *pov = povray_render16(scene, w, h);
	if (CHECK(ours && open) && pov) {
		const double lsb = 1.0 / 65535;
		double peak = 0, sq = 0, pen_sq = 0, pen_worst = 0, lit_worst = 0;
		int lit = 0, pen = 0, black = 0;
		for (int y = 0; y < h; y++)
			for (int x = 0; x < w; x++) {
				double a = srt_image_pixel(ours, x, y).g;
				double e = srt_image_pixel(open, x, y).g;
				double b = pov[3 * (y * w + x) + 1];
				peak = fmax(peak, a);
				sq += (a - b) * (a - b);
				if (a == 0 && b <= 2 * lsb) { /* the black occluder, the umbra */
					black++;
				} else if (a >= e * (1 - 1e-6) && b >= e * (1 - 2e-3) - 2 * lsb) {
					lit++;
					CHECK(fabs(a - b) <= 2e-3 * e + 2 * lsb);
					lit_worst = fmax(lit_worst, fabs(a - b) / e);
				} else {
					pen++;
					CHECK(fabs(a - b) <= 0.08 * e);
					pen_worst = fmax(pen_worst, fabs(a - b) / e);
					pen_sq += (a - b) * (a - b) / (e * e);
				}
			}
		double pen_rms = pen ? sqrt(pen_sq / pen) : 0;
		CHECK(pen_rms <= 0.02);
		CHECK(lit > 1000 && pen > 1000 && black > 20);
		double psnr = 10 * log10(peak * peak / (sq / (w * h)));
		printf("     povray rect area light %dx%d: PSNR %.1f dB; %d lit pixels within "
		       "%.2g, %d penumbra pixels RMS %.3f, largest %.3f of the unoccluded value, "
		       "%d black in both\n",
		       n, n, psnr, lit, lit_worst, pen, pen_rms, pen_worst, black);
	}
	free(pov);
	srt_image_destroy(ours);
	srt_image_destroy(open);
}

const struct test_case tests_povray[] = {
	{"perspective_matches_pinhole", perspective_matches_pinhole},
	{"orthographic_matches_plain", orthographic_matches_plain},
	{"povray_fisheye_is_equidistant", povray_fisheye_is_equidistant},
	{"fisheye_matches_equidistant", fisheye_matches_equidistant},
	{"rect_light_matches_povray_area_light", rect_light_matches_povray_area_light},
	{NULL, NULL},
};
