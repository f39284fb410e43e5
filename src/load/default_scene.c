/* The thesis's comparison scene (figure 5.1), built in. scenes/thesis.json
 * describes the same scene; a test checks that both render alike. */
#include "core/error.h"
#include "scene/scene_impl.h"

struct sphere_spec {
	double x, z;
	struct srt_material m;
};

#define MAT(r, g, b, amb, dif, spec, shin, refl, transp, eta) \
	{.color = {r, g, b}, .ambient = amb, .diffuse = dif, .specular = spec, .shininess = shin, \
	 .reflection = refl, .transparency = transp, .ior = eta}

struct srt_scene *srt_scene_create_default(struct srt_error *err)
{
	/* 3 x 3 spheres of radius 1 resting on the board, 3 units apart:
	 * back row matte and plastic, middle row with the mirror and the
	 * glass sphere, front row shiny. */
	static const struct sphere_spec spheres[9] = {
		{-3, -3, MAT(0.9, 0.2, 0.2, 0.1, 0.9, 0.0, 1, 0.0, 0.0, 1.0)},
		{0, -3, MAT(0.2, 0.9, 0.2, 0.1, 0.8, 0.5, 40, 0.0, 0.0, 1.0)},
		{3, -3, MAT(0.2, 0.3, 0.9, 0.1, 0.7, 0.8, 120, 0.2, 0.0, 1.0)},
		{-3, 0, MAT(0.9, 0.8, 0.2, 0.1, 0.9, 0.2, 10, 0.0, 0.0, 1.0)},
		{0, 0, MAT(0.95, 0.95, 0.95, 0.0, 0.05, 0.9, 200, 0.9, 0.0, 1.0)}, /* mirror */
		{3, 0, MAT(0.95, 0.97, 1.0, 0.0, 0.05, 0.9, 200, 0.1, 0.85, 1.5)}, /* glass */
		{-3, 3, MAT(0.9, 0.9, 0.9, 0.1, 0.8, 0.6, 60, 0.0, 0.0, 1.0)},
		{0, 3, MAT(0.8, 0.2, 0.8, 0.1, 0.8, 0.6, 80, 0.1, 0.0, 1.0)},
		{3, 3, MAT(0.2, 0.8, 0.8, 0.1, 0.6, 0.8, 150, 0.4, 0.0, 1.0)},
	};
	static const struct srt_material board =
		MAT(0.85, 0.85, 0.8, 0.1, 0.9, 0.1, 8, 0.0, 0.0, 1.0);
	/* red, green, blue, white on a square grid above the spheres */
	static const struct srt_light lights[4] = {
		{.position = {-4, 7, -4}, .color = {1, 0, 0}, .intensity = 35,
		 .falloff = SRT_FALLOFF_INVERSE_SQUARE},
		{.position = {4, 7, -4}, .color = {0, 1, 0}, .intensity = 35,
		 .falloff = SRT_FALLOFF_INVERSE_SQUARE},
		{.position = {-4, 7, 4}, .color = {0, 0, 1}, .intensity = 35,
		 .falloff = SRT_FALLOFF_INVERSE_SQUARE},
		{.position = {4, 7, 4}, .color = {1, 1, 1}, .intensity = 35,
		 .falloff = SRT_FALLOFF_INVERSE_SQUARE},
	};

	struct srt_scene *s = srt_scene_create(err);
	if (!s)
		return NULL;
	int mb = srt_scene_add_material(s, &board, err);
	if (mb < 0 || srt_scene_add_board(s, 12, 12, mb, NULL, err) < 0)
		goto fail;
	for (int k = 0; k < 9; k++) {
		int m = srt_scene_add_material(s, &spheres[k].m, err);
		struct srt_vec3 c = {spheres[k].x, 1.0, spheres[k].z};
		if (m < 0 || srt_scene_add_sphere(s, c, 1.0, m, NULL, err) < 0)
			goto fail;
	}
	for (int k = 0; k < 4; k++)
		if (srt_scene_add_light(s, &lights[k], err) < 0)
			goto fail;
	s->camera = (struct srt_camera_desc){
		.position = {0, 7, 16},
		.look_at = {0, 0, 1},
		.up = {0, 1, 0},
	};
	srt_camera_desc_reset(&s->camera, SRT_CAMERA_PINHOLE);
	s->camera.fov_deg = 48.0; /* the thesis's field (figure 5.1) */
	s->settings = scene_default_settings();
	s->settings.background = (struct srt_color){0.08, 0.08, 0.12};
	s->settings.ambient = (struct srt_color){1, 1, 1};
	return s;
fail:
	srt_scene_destroy(s);
	return NULL;
}
