/* Cameras in use: set-up from a description through the model registry
 * (camera.c), the pixel -> ray and world point -> pixel maps over every
 * model, the public srt_camera handle, and the camera file
 * (camera_json.c). The state they work on is struct camera (state.h). */
#ifndef SRT_CAMERA_CAMERA_H
#define SRT_CAMERA_CAMERA_H

#include <stdio.h>

#include "camera/state.h"

/* Validates desc for a width x height image (finite values, a non-zero
 * direction, up not parallel to it, every parameter in its model's range,
 * a field of view the model allows) and derives the camera. Messages are
 * "field: what". */
bool camera_init(struct camera *cam, const struct srt_camera_desc *desc,
		 int width, int height, struct srt_error *err);

/* The primary ray through image point (px, py) with dir of unit length,
 * tmin = 0 and tmax = inf; lens_u, lens_v in [0, 1) pick the point on a
 * thin lens ((0.5, 0.5) is its centre). false: the model gives this image
 * point no ray (outside the image circle or the valid field), or none
 * with a finite origin and a finite unit direction. */
bool camera_generate(const struct camera *cam, double px, double py, double lens_u,
		     double lens_v, struct ray *out);
/* World point -> image point in the closed image [0, W] x [0, H]; false
 * when not visible (behind the camera, outside its valid field or the
 * image). A thin lens projects through its centre. */
bool camera_project(const struct camera *cam, struct vec3 p, double *px, double *py);
/* z-depth of a world point: its distance along the view axis from the
 * camera's centre of projection (the plain camera: from its rectangle). */
double camera_z_depth(const struct camera *cam, struct vec3 p);

/* The camera inside a public handle, and the description it was made from. */
const struct camera *camera_of(const struct srt_camera *c, const struct srt_camera_desc **d);

/* The camera file's text (docs/cameras.md), malloc'd; NULL when out of
 * memory. d is the description cam was made from. */
char *camera_json_text(const struct camera *cam, const struct srt_camera_desc *d);
/* The same as a cJSON tree, for a document that holds it (cJSON_Delete
 * it, or hand it to its parent); NULL out of memory. */
struct cJSON;
struct cJSON *camera_json_document(const struct camera *cam, const struct srt_camera_desc *d);
/* Writes the camera file of ctx, a const struct srt_camera *, into f (a
 * temp_write_fn, for output sets). */
bool camera_json_write(FILE *f, const char *path, void *ctx, struct srt_error *err);

#endif
