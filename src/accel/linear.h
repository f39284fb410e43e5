/* The thesis's linear walk over the objects (accel/linear.c), each
 * behind its bounding sphere when bounds (thesis 3.4.2). */
#ifndef SRT_ACCEL_LINEAR_H
#define SRT_ACCEL_LINEAR_H

#include "accel/query.h"

bool linear_intersect(const struct srt_scene *s, struct ray *r, struct hit *h,
		      bool bounds);
struct rgb linear_transmittance(const struct srt_scene *s, const struct ray *r,
				bool bounds);

#endif
