/* Image files for textures, decoded by stb_image in a child process
 * (load/isolate.h) into linear RGB floats. */
#ifndef SRT_LOAD_IMAGE_FILE_H
#define SRT_LOAD_IMAGE_FILE_H

#include <stdbool.h>
#include <stddef.h>

#include "load/isolate.h"
#include "sewerrt/sewerrt.h"

/* The largest image file read (stb_image takes an int length). */
#define MAX_IMAGE_FILE_BYTES 0x7fffffffull

/* A decoded image: w x h texels of linear RGB, 3 floats each, row 0 the
 * image's top, from malloc. */
struct image_rgb {
	float *rgb;
	int w, h;
};

/* Decodes the image file path (PNG 8 and 16 bits, JPEG, Radiance HDR,
 * BMP, TGA, GIF's first frame, PSD, PNM; grey and grey + alpha are
 * expanded to RGB, alpha is ignored). srgb -1: by the file (8- and 16-bit
 * images sRGB-encoded, HDR linear), 0: the values as they are, 1:
 * sRGB-encoded. The file is checked first (a regular file within
 * MAX_IMAGE_FILE_BYTES), and its size read from its header before any
 * pixel is decoded: more than SRT_MAX_TEXTURE_SIDE a side or
 * SRT_MAX_TEXTURE_PIXELS in all is refused. Every message names the file. */
bool image_decode_file(const char *path, int srgb, struct image_rgb *out,
		       struct srt_error *err);

/* The same for the n bytes of an encoded image; name labels messages. */
bool image_decode_memory(const void *bytes, size_t n, const char *name, int srgb,
			 struct image_rgb *out, struct srt_error *err);

/* With the child's limits given (NULL: isolate_default_limits), for the
 * tests. */
bool image_decode_limited(const char *path, const void *bytes, size_t n, int srgb,
			  const struct isolate_limits *lim, struct image_rgb *out,
			  struct srt_error *err);


#endif
