/* Reflection and refraction directions (thesis 2.3, 2.4). All vectors unit. */
#ifndef SRT_SHADE_OPTICS_H
#define SRT_SHADE_OPTICS_H

#include "math/vec.h"

/* Mirror d about n (eq. 3): d - 2 (d.n) n. Works for either side of n. */
static inline struct vec3 optics_reflect(struct vec3 d, struct vec3 n)
{
	return v3_madd(d, n, -2.0 * v3_dot(d, n));
}

/* Refract unit d through a surface with unit normal n facing the incident
 * side (d.n <= 0), eta = n1 / n2 (Snell, eq. 4-5: n1 sin a = n2 sin b).
 * Returns false on total internal reflection (sin b >= 1), else the unit
 * refracted direction in *out, on the far side of the surface. */
bool optics_refract(struct vec3 d, struct vec3 n, double eta, struct vec3 *out);

#endif
