/* `figures [FOLDER]`: renders the thesis's chapter 5 experiments on the
 * comparison scene and writes them as labelled contact sheets like its
 * figures 5.2-5.8, plus one sheet of the fisheye laws at 180 degrees, to
 * FOLDER (default docs/figures), and the textured world of
 * scenes/textured.json through three camera models (docs/textures.md).
 * `make figures` runs it. The experiments'
 * cameras are in tools/chapter5.h; docs/cameras.md, "Chapter 5 reproduced" explains the sheets. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "chapter5.h"
#include "contact_sheet.h"
#include "sewerrt/sewerrt.h"

enum { TILE_W = 320, TILE_H = 240 };

/* Pixels that get no ray (outside a fisheye's image circle) are shown in
 * this grey, so the circle is seen against the scene's background. */
static const struct srt_color no_ray = {0.45, 0.45, 0.45};

struct tile {
	struct srt_camera_desc cam;
	const char *label;
};

static int failures;

/* The scene through a camera made from desc for the settings' size. */
static struct srt_image *render_desc(const struct srt_scene *scene,
				     const struct srt_camera_desc *desc,
				     const struct srt_render_settings *st, struct srt_error *err)
{
	struct srt_camera *cam = srt_camera_create(desc, st->width, st->height, err);
	struct srt_image *img = cam ? srt_render(scene, cam, st, NULL, err) : NULL;
	srt_camera_destroy(cam);
	return img;
}

static struct srt_image *render(const struct srt_scene *scene, const struct srt_camera_desc *cam)
{
	struct srt_render_settings st = srt_scene_settings(scene);
	st.width = TILE_W;
	st.height = TILE_H;
	struct srt_error err;
	struct srt_image *img = render_desc(scene, cam, &st, &err);
	if (!img) {
		fprintf(stderr, "figures: render: %s\n", err.message);
		failures++;
		return NULL;
	}
	for (int y = 0; y < TILE_H; y++)
		for (int x = 0; x < TILE_W; x++)
			if (!srt_image_mask(img, x, y))
				srt_image_set_pixel(img, x, y, no_ray);
	return img;
}

/* Renders the tiles in one row and writes the sheet FOLDER/NAME. */
static void sheet_row(const char *folder, const char *name, const char *title,
		      const char *note, const struct srt_scene *scene,
		      const struct tile *tiles, int n)
{
	struct srt_error err;
	struct sheet *sh = sheet_create(title, note, n, 1, TILE_W, TILE_H, &err);
	if (!sh) {
		fprintf(stderr, "figures: %s: %s\n", name, err.message);
		failures++;
		return;
	}
	for (int k = 0; k < n; k++) {
		struct srt_image *img = render(scene, &tiles[k].cam);
		if (img && !sheet_put(sh, k, 0, img, tiles[k].label)) {
			fprintf(stderr, "figures: %s: tile %d does not fit\n", name, k);
			failures++;
		}
		srt_image_destroy(img);
	}
	char path[4096];
	snprintf(path, sizeof path, "%s/%s", folder, name);
	if (!sheet_write(sh, path, &err)) {
		fprintf(stderr, "figures: %s\n", err.message);
		failures++;
	} else {
		printf("%s\n", path);
	}
	sheet_destroy(sh);
}

/* The comparison scene with the fisheye drawn as a small blue ball, and
 * three smaller ones along its view direction (figure 5.7, left). */
static struct srt_scene *scene_with_camera_ball(const struct srt_camera_desc *fish)
{
	struct srt_error err;
	struct srt_scene *s = srt_scene_create_default(&err);
	if (!s)
		return NULL;
	struct srt_material blue = srt_material_default();
	blue.color = (struct srt_color){0.1, 0.25, 1.0};
	blue.ambient = 0.6;
	blue.diffuse = 0.6;
	int m = srt_scene_add_material(s, &blue, &err);
	struct srt_vec3 f = ch5_forward(fish);
	bool ok = m >= 0 && srt_scene_add_sphere(s, fish->position, 0.35, m, NULL, &err) >= 0;
	for (int k = 1; k <= 3 && ok; k++)
		ok = srt_scene_add_sphere(s, ch5_add(fish->position, f, 0.3 + 0.35 * k), 0.08, m,
					  NULL, &err) >= 0;
	if (!ok || !srt_scene_commit(s, &err)) {
		fprintf(stderr, "figures: scene: %s\n", err.message);
		srt_scene_destroy(s);
		return NULL;
	}
	return s;
}

/* Do the four laws give four images? Not before the fisheye models that
 * read desc.law are merged; the sheet says so. */
static bool laws_differ(const struct srt_scene *scene)
{
	struct srt_camera_desc a = ch5_fisheye(SRT_CAMERA_FISHEYE), b = a;
	a.fov_deg = b.fov_deg = 180;
	b.law = SRT_FISHEYE_EQUIDISTANT;
	struct srt_render_settings st = srt_scene_settings(scene);
	st.width = st.height = 48;
	struct srt_image *ia = render_desc(scene, &a, &st, NULL);
	struct srt_image *ib = render_desc(scene, &b, &st, NULL);
	bool differ = false;
	for (int y = 0; ia && ib && y < st.height && !differ; y++)
		for (int x = 0; x < st.width && !differ; x++) {
			struct srt_color p = srt_image_pixel(ia, x, y), q = srt_image_pixel(ib, x, y);
			differ = p.r != q.r || p.g != q.g || p.b != q.b;
		}
	srt_image_destroy(ia);
	srt_image_destroy(ib);
	return differ;
}


/* scenes/textured.json (run from the repository's top) from its camera's
 * place, through the pinhole, an equidistant fisheye of 220 degrees and
 * the equirectangular panorama: the same textures, environment and soft
 * shadows, filtered by each model's own footprint. */
static void textured_sheet(const char *folder)
{
	struct srt_error err;
	struct srt_scene *scene = srt_scene_load_file("scenes/textured.json", &err);
	if (!scene || !srt_scene_commit(scene, &err)) {
		fprintf(stderr, "figures: scenes/textured.json: %s\n", err.message);
		failures++;
		srt_scene_destroy(scene);
		return;
	}
	/* the pinhole from the scene's camera; the wide ones among the
	 * objects, looking level at the target, so that they see around */
	struct srt_camera_desc pin = srt_scene_camera(scene);
	struct srt_camera_desc fish = pin, pano = pin;
	srt_camera_desc_reset(&fish, SRT_CAMERA_FISHEYE);
	fish.position = (struct srt_vec3){0, 2, 4.5};
	fish.look_at = (struct srt_vec3){0, 1.2, -4};
	fish.up = pin.up;
	fish.fov_deg = 220;
	fish.law = SRT_FISHEYE_EQUIDISTANT;
	srt_camera_desc_reset(&pano, SRT_CAMERA_EQUIRECTANGULAR);
	pano.position = fish.position;
	pano.look_at = (struct srt_vec3){0, 2, -4};
	pano.up = pin.up;
	const struct tile tiles[] = {
		{pin, "PINHOLE 60\xC2\xB0"},
		{fish, "EQUIDISTANT FISHEYE 220\xC2\xB0"},
		{pano, "EQUIRECTANGULAR 360\xC2\xB0 x 180\xC2\xB0"},
	};
	sheet_row(folder, "textured-world.png", "A TEXTURED WORLD, THREE CAMERAS",
		  "IMAGE AND PATTERN TEXTURES, HDR SKY, AREA LIGHTS; scenes/textured.json",
		  scene, tiles, 3);
	srt_scene_destroy(scene);
}

int main(int argc, char **argv)
{
	const char *folder = argc > 1 ? argv[1] : "docs/figures";
	if (argc > 2 || (argc > 1 && argv[1][0] == '-')) {
		fprintf(stderr, "usage: figures [FOLDER]   (default docs/figures)\n");
		return 2;
	}
	mkdir(folder, 0777);
	struct srt_error err;
	struct srt_scene *scene = srt_scene_create_default(&err);
	if (!scene || !srt_scene_commit(scene, &err)) {
		fprintf(stderr, "figures: scene: %s\n", err.message);
		return 1;
	}

	struct srt_camera_desc plain = ch5_plain(), pin = ch5_pinhole();
	const struct tile plain_pos[] = {
		{plain, "PLAIN: DEFAULT"},
		{ch5_moved(plain, CH5_BACK, 0), "PLAIN: MOVED BACK 8"},
		{ch5_moved(plain, 0, CH5_LEFT), "PLAIN: MOVED LEFT 3"},
	};
	sheet_row(folder, "fig5-2-plain-position.png",
		  "5.2 PLAIN CAMERA: POSITION",
		  "BACK CHANGES NOTHING; LEFT SHIFTS THE IMAGE RIGHT", scene, plain_pos, 3);

	const struct tile plain_rect[] = {
		{plain, "PLAIN: RECTANGLE 14 WIDE"},
		{ch5_plain_doubled(), "PLAIN: DOUBLED (28)"},
	};
	sheet_row(folder, "fig5-3-plain-rectangle.png", "5.3 PLAIN CAMERA: RECTANGLE",
		  "DOUBLED RECTANGLE: HALF-SIZE IMAGE", scene, plain_rect, 2);

	const struct tile pin_pos[] = {
		{pin, "PINHOLE: DEFAULT"},
		{ch5_moved(pin, CH5_BACK, 0), "PINHOLE: MOVED BACK 8"},
		{ch5_moved(pin, 0, CH5_LEFT), "PINHOLE: MOVED LEFT 3"},
	};
	sheet_row(folder, "fig5-4-pinhole-position.png", "5.4 PINHOLE CAMERA: POSITION",
		  "FARTHER IS SMALLER; LEFT CHANGES THE VIEW (PARALLAX)", scene, pin_pos, 3);

	const struct tile pin_fov[] = {
		{ch5_pinhole_fov(22.5), "PINHOLE: FOV 22.5\xC2\xB0"},
		{ch5_pinhole_fov(45), "PINHOLE: FOV 45\xC2\xB0"},
		{ch5_pinhole_fov(90), "PINHOLE: FOV 90\xC2\xB0"},
		{plain, "PLAIN, FOR COMPARISON"},
	};
	sheet_row(folder, "fig5-5-pinhole-fov.png", "5.5 PINHOLE CAMERA: FIELD OF VIEW",
		  "LOOK-AT PLANE FRAMED 14 WIDE; SMALL FOV APPROACHES PLAIN", scene, pin_fov, 4);

	const struct tile pin_rect[] = {
		{pin, "PINHOLE: RECTANGLE 2 WIDE"},
		{ch5_pinhole_doubled(), "PINHOLE: DOUBLED (4)"},
	};
	sheet_row(folder, "fig5-6-pinhole-rectangle.png", "5.6 PINHOLE CAMERA: RECTANGLE",
		  "SAME PINHOLE DISTANCE: HALF-SIZE IMAGE, WIDER FIELD", scene, pin_rect, 2);

	struct srt_camera_desc fish = ch5_fisheye(SRT_CAMERA_FISHEYE);
	struct srt_scene *outside = scene_with_camera_ball(&fish);
	if (outside) {
		struct srt_error e2;
		struct sheet *sh = sheet_create("5.7 SPHERICAL (FISHEYE) CAMERA",
						"BLUE BALL: THE CAMERA; 360: FRONT INSIDE V < 1/2",
						3, 1, TILE_W, TILE_H, &e2);
		struct srt_camera_desc out = ch5_outside();
		struct srt_camera_desc f360 = ch5_fisheye(SRT_CAMERA_FISHEYE360);
		struct srt_image *imgs[3] = {render(outside, &out), render(scene, &fish),
					     render(scene, &f360)};
		const char *labels[3] = {"THE SCENE AND THE CAMERA", "FISHEYE 180\xC2\xB0",
					 "FISHEYE 360\xC2\xB0"};
		for (int k = 0; k < 3; k++) {
			if (sh && imgs[k])
				sheet_put(sh, k, 0, imgs[k], labels[k]);
			srt_image_destroy(imgs[k]);
		}
		char path[4096];
		snprintf(path, sizeof path, "%s/fig5-7-fisheye.png", folder);
		if (!sh || !sheet_write(sh, path, &e2)) {
			fprintf(stderr, "figures: %s\n", e2.message);
			failures++;
		} else {
			printf("%s\n", path);
		}
		sheet_destroy(sh);
		srt_scene_destroy(outside);
	} else {
		failures++;
	}

	const struct tile fish_pos[] = {
		{fish, "FISHEYE 180\xC2\xB0: DEFAULT"},
		{ch5_moved(fish, CH5_FISH_BACK, 0), "FISHEYE: MOVED BACK 3"},
		{ch5_moved(fish, 0, CH5_LEFT), "FISHEYE: MOVED LEFT 3"},
	};
	sheet_row(folder, "fig5-8-fisheye-position.png", "5.8 FISHEYE 180\xC2\xB0: POSITION",
		  "BACK SHRINKS THE SCENE; LEFT MOVES IT ACROSS THE FRAME", scene, fish_pos, 3);

	struct tile laws[4];
	static const char *law_names[4] = {"ORTHOGRAPHIC (THESIS)", "EQUIDISTANT",
					   "EQUISOLID", "STEREOGRAPHIC"};
	static const enum srt_fisheye_law law_of[4] = {
		SRT_FISHEYE_ORTHOGRAPHIC, SRT_FISHEYE_EQUIDISTANT, SRT_FISHEYE_EQUISOLID,
		SRT_FISHEYE_STEREOGRAPHIC};
	for (int k = 0; k < 4; k++) {
		laws[k].cam = fish;
		laws[k].cam.fov_deg = 180;
		laws[k].cam.law = law_of[k];
		laws[k].label = law_names[k];
	}
	sheet_row(folder, "fisheye-laws-180.png", "FISHEYE LAWS AT 180\xC2\xB0",
		  laws_differ(scene) ? "R = F SIN T, F T, 2F SIN(T/2), 2F TAN(T/2); T OFF THE AXIS"
				     : "THIS BUILD IGNORES THE LAW: ALL FOUR ARE ORTHOGRAPHIC",
		  scene, laws, 4);

	srt_scene_destroy(scene);
	textured_sheet(folder);
	return failures ? 1 : 0;
}
