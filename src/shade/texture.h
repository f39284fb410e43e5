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
 * at its centre (BILINEAR, NEAREST), times its tint. A non-finite centre
 * reads as uv (0, 0), non-finite axes as a point. */
struct rgb texture_eval(const struct texture *tx, const struct uv_footprint *fp);

/* How the texture filters (its srt_texture's filter): the renderer makes
 * ray cones only for scenes that have a FOOTPRINT texture. */
enum srt_texture_filter texture_filter(const struct texture *tx);

/* ---- making textures (the scene does; src/scene/scene_texture.c) ---- */

/* A decoded image and its mip-map pyramid (shade/texture_image.c): linear
 * RGB floats, 3 a texel, row 0 the image's top (v near 1). Level 0 is the
 * image; each next level halves each side rounding up, down to 1 x 1. */
struct texture_pixels;

/* Takes rgb (w x h texels, from malloc; freed on failure too) as level 0
 * and builds the levels above it. NULL with err set when out of memory. */
struct texture_pixels *texture_pixels_create(float *rgb, int w, int h, struct srt_error *err);
void texture_pixels_destroy(struct texture_pixels *px);
int texture_pixels_levels(const struct texture_pixels *px);
/* Level l's size and texels (l in [0, levels)). */
const float *texture_pixels_level(const struct texture_pixels *px, int l, int *w, int *h);

/* A texture as desc describes it (checked by the caller: the scene's
 * srt_scene_add_texture): an IMAGE over px (which must outlive it; the
 * cache keeps it), a CHECKER or GRID with px NULL. NULL when out of
 * memory. */
struct texture *texture_create(const struct srt_texture *desc, const struct texture_pixels *px,
			       struct srt_error *err);
/* What stands in for an image that cannot be read: a magenta and black
 * checker of 8 x 8 cells over the image's [0, 1) square, under desc's
 * transform and filter. */
struct texture *texture_create_fallback(const struct srt_texture *desc, struct srt_error *err);
/* A calibration target's print (checked by the caller), on its board's
 * uv: rows x cols squares, dark at the corner u near 0, v near 1 (local
 * -x, -z), in a light margin; filtered exactly like the checker. */
struct texture *texture_create_target(const struct srt_target *target, struct srt_error *err);
void texture_destroy(struct texture *tx);

#endif
