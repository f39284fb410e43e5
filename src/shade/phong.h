/* Phong's local illumination (thesis 3.3, eq. 18-22). */
#ifndef SRT_SHADE_PHONG_H
#define SRT_SHADE_PHONG_H

#include <math.h>

#include "math/vec.h"
#include "sewerrt/sewerrt.h"

/* Ambient term I_a = I_A * r_a (eq. 18) times the surface colour. */
struct rgb phong_ambient(const struct srt_material *m, struct rgb surface,
			 struct rgb ambient_light);

/* x^h. Shininess is nearly always a whole number: binary exponentiation
 * then takes a handful of multiplications where pow takes a log and an
 * exp (it was a tenth of the default scene's render time). */
static inline double phong_shine(double x, double h)
{
	if (h >= 0.0 && h <= 4096.0 && h == (double)(unsigned)h) {
		unsigned e = (unsigned)h;
		double r = 1.0;
		while (e) {
			if (e & 1u)
				r *= x;
			x *= x;
			e >>= 1;
		}
		return r;
	}
	return pow(x, h);
}

/* Diffuse + specular from one light (eq. 19-21):
 *   I_d = I_L r_d (l.n) * surface, I_z = I_L r_z (v.r)^h, r = 2 (l.n) n - l,
 * with n the unit normal on the viewer's side, l the unit vector to the
 * light, v the unit vector to the viewer, light = I_L per channel (colour
 * times intensity, after fall-off). Negative dot products give 0; a light
 * behind the surface (l.n <= 0) gives nothing. Inline: it runs for
 * every lit light of every hit, and its arguments (fifteen doubles) cost
 * as much to pass as it takes to compute. */
static inline struct rgb phong_light(const struct srt_material *m, struct rgb surface,
				     struct vec3 n, struct vec3 l, struct vec3 v, struct rgb light)
{
	double ln = v3_dot(l, n);
	if (!(ln > 0.0))
		return rgb(0, 0, 0); /* light behind the surface */
	struct rgb out = rgb_scale(rgb_mul(light, surface), m->diffuse * ln); /* eq. 19 */
	if (m->specular > 0.0) {
		struct vec3 r = v3_sub(v3_scale(n, 2.0 * ln), l); /* eq. 21 */
		double vr = v3_dot(v, r);
		if (vr > 0.0) /* eq. 20: the highlight takes the light's colour */
			out = rgb_madd(out, light, m->specular * phong_shine(vr, m->shininess));
	}
	return out;
}

#endif
