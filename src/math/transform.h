/* Affine placement of an object: p' = t + s * R p, with R from Euler angles
 * (degrees, applied about x, then y, then z) and s a uniform scale, so
 * normals transform by R alone. */
#ifndef SRT_MATH_TRANSFORM_H
#define SRT_MATH_TRANSFORM_H

#include "math/vec.h"
#include "sewerrt/sewerrt.h"

struct transform {
	double m[3][3]; /* rotation R */
	struct vec3 t;
	double s;
};

void transform_from_pivot(struct transform *xf, const struct srt_pivot *pivot);

static inline struct vec3 transform_dir(const struct transform *xf, struct vec3 d)
{
	return v3(xf->m[0][0] * d.x + xf->m[0][1] * d.y + xf->m[0][2] * d.z,
		  xf->m[1][0] * d.x + xf->m[1][1] * d.y + xf->m[1][2] * d.z,
		  xf->m[2][0] * d.x + xf->m[2][1] * d.y + xf->m[2][2] * d.z);
}

static inline struct vec3 transform_point(const struct transform *xf, struct vec3 p)
{
	return v3_madd(xf->t, transform_dir(xf, p), xf->s);
}

#endif
