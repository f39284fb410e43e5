/* Textures: images and exact patterns, filtered by a footprint in uv.
 *
 * A texture is made once (texture_create, through srt_scene_add_texture)
 * and then only read, by every rendering thread at once: texture_eval is a
 * pure function of the texture and the look-up. Image files are decoded
 * in a child process (load/isolate.h); the decoded pixels are kept once a
 * file however many textures use it (the scene's texture cache), as linear
 * RGB with their mip-map pyramid.
 *
 * Conventions every other unit relies on:
 * - uv (0, 0) is the image's bottom-left corner and (1, 1) its top-right
 *   (OpenGL's, which assimp gives for OBJ and glTF alike): v runs up the
 *   image, so row 0 of a file (its top) is v near 1.
 * - The texture's own srt_uv_transform is applied inside texture_eval, to
 *   the centre and to the footprint's axes (its linear part).
 * - A footprint is the ellipse centre + s * a + t * b, s^2 + t^2 <= 1, in
 *   the uv the surface gives (before the transform): a and b are its two
 *   half-axes (any two conjugate half-diameters will do). Both zero: a
 *   point look-up. */
#ifndef SRT_SHADE_TEXTURE_H
#define SRT_SHADE_TEXTURE_H

#include <stdbool.h>
#include <stddef.h>

#include "math/vec.h"
#include "sewerrt/sewerrt.h"

struct texture;
struct texture_cache;

struct uv_footprint {
	double uv[2];
	double a[2], b[2];
};

/* The texture's linear RGB over the footprint (SRT_TEXTURE_FOOTPRINT), or
 * at its centre (BILINEAR, NEAREST), times its tint. */
struct rgb texture_eval(const struct texture *tx, const struct uv_footprint *fp);

#endif
