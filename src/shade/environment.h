/* The environment: an equirectangular (latitude-longitude) texture on
 * the sphere at infinity, seen by every ray that leaves the scene.
 *
 * Direction d in the world, e = R^T d in the environment's own frame (R
 * its rotation, made as a pivot's: math/transform.h):
 *     u = 0.5 + atan2(e.x, -e.z) / (2 pi),   v = 0.5 + asin(e.y) / pi,
 * so that the image's centre is seen along -z, u runs east (+x) and the
 * top row (v = 1) is the zenith +y. This is exactly the equirectangular
 * camera's map (camera/equirectangular.c: px = cx + lon W / hfov with
 * lon = atan2(x, z) in the camera frame, which for a camera looking along
 * -z with up +y, right +x, is atan2(e.x, -e.z), and py = cy - lat H / vfov
 * with v = 1 - py / H), seam included: both put the seam straight behind
 * (+z), at u = 0 and 1, px = 0 and W. Such a camera at 360 x 180 degrees
 * and the image's size sees the image itself. */
#ifndef SRT_SHADE_ENVIRONMENT_H
#define SRT_SHADE_ENVIRONMENT_H

#include "math/vec.h"
#include "sewerrt/sewerrt.h"
#include "shade/texture.h"

struct environment {
	const struct texture *tex; /* NULL: none (the background colour) */
	double m[3][3];            /* world -> environment frame: R^T */
	double intensity;
};

/* The environment desc describes, its texture tex (NULL: none). */
void environment_init(struct environment *env, const struct texture *tex,
		      const struct srt_environment *desc);

/* The texture coordinates of e, a unit direction in the environment's
 * frame. */
void environment_uv(struct vec3 e, double uv[2]);

/* The footprint in the texture's uv of a ray leaving along dir with
 * direction derivatives ddx, ddy (NULL: a point), environment_eval's. */
void environment_footprint(const struct environment *env, struct vec3 dir,
			   const struct vec3 *ddx, const struct vec3 *ddy,
			   struct uv_footprint *out);

/* What a ray leaving along the world direction dir (unit) sees, times the
 * intensity: the texture filtered over the footprint of the direction's
 * derivatives ddx, ddy (per pixel, the ray cone's: render/cone.h; NULL,
 * a point look-up). */
struct rgb environment_eval(const struct environment *env, struct vec3 dir,
			    const struct vec3 *ddx, const struct vec3 *ddy);

#endif
