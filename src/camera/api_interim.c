/* Interim public camera calls until the camera models land. */
#include <stdlib.h>

#include "camera/camera.h"
#include "core/error.h"

struct srt_camera {
	struct camera c;
};

struct srt_camera *srt_camera_create(const struct srt_camera_desc *desc, int width,
				     int height, struct srt_error *err)
{
	struct srt_camera *cam = malloc(sizeof *cam);
	if (!cam) {
		srt_fail(err, SRT_ERR_NOMEM, "out of memory");
		return NULL;
	}
	if (!camera_init(&cam->c, desc, width, height, err)) {
		free(cam);
		return NULL;
	}
	return cam;
}

void srt_camera_destroy(struct srt_camera *cam)
{
	free(cam);
}

bool srt_camera_write_json(const struct srt_camera *cam, const char *path,
			   struct srt_error *err)
{
	(void)cam;
	return srt_fail(err, SRT_ERR_STATE, "%s: camera files are not written yet", path);
}
