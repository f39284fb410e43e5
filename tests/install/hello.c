/* A program of sewerrt's users, built by tests/install_test.sh against the
 * installed header and library through pkg-config (shared, then static):
 * the built-in scene, committed and rendered at 32 x 24, written to the
 * PFM named by argv[1]. Prints the header's version, the scene's counts
 * and the top-left pixel, which sees only the sky: the scene's background
 * (0.08, 0.08, 0.12), src/load/default_scene.c. */
#include <stdio.h>

#include <sewerrt/sewerrt.h>

int main(int argc, char **argv)
{
	if (argc != 2) {
		fprintf(stderr, "usage: hello OUT.pfm\n");
		return 2;
	}
	struct srt_error err = {0};
	struct srt_camera *cam = NULL;
	struct srt_image *img = NULL;
	int rc = 1;
	struct srt_scene *scene = srt_scene_create_default(&err);
	if (!scene || !srt_scene_commit(scene, &err))
		goto fail;
	struct srt_render_settings settings = srt_scene_settings(scene);
	settings.width = 32;
	settings.height = 24;
	struct srt_camera_desc desc = srt_scene_camera(scene);
	cam = srt_camera_create(&desc, settings.width, settings.height, &err);
	if (!cam)
		goto fail;
	img = srt_render(scene, cam, &settings, NULL, &err);
	if (!img || !srt_image_write(img, argv[1], &err))
		goto fail;
	struct srt_color sky = srt_image_pixel(img, 0, 0);
	printf("sewerrt %s\n", SRT_VERSION_STRING);
	printf("%zu objects, %zu lights\n", srt_scene_object_count(scene),
	       srt_scene_light_count(scene));
	printf("top-left %g %g %g\n", sky.r, sky.g, sky.b);
	rc = 0;
	goto done;
fail:
	fprintf(stderr, "hello: %s\n", err.message);
done:
	srt_image_destroy(img);
	srt_camera_destroy(cam);
	srt_scene_destroy(scene);
	return rc;
}
