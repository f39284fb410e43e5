/* The sRGB transfer function (IEC 61966-2-1:1999, sections 5.2 and 5.3):
 * the one home of the curve, for the writers' encoding (image/image.c)
 * and the texture decoder's (load/image_file.c). Values in [0, 1]. */
#ifndef SRT_MATH_SRGB_H
#define SRT_MATH_SRGB_H

#include <math.h>

/* Linear -> encoded. */
static inline double srgb_encode(double c)
{
	return c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
}

/* Encoded -> linear, the inverse. */
static inline double srgb_decode(double c)
{
	return c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4);
}

#endif
