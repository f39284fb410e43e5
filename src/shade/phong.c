#include "shade/phong.h"

struct rgb phong_ambient(const struct srt_material *m, struct rgb surface,
			 struct rgb ambient_light)
{
	return rgb_scale(rgb_mul(ambient_light, surface), m->ambient); /* eq. 18 */
}

/* x^h. Shininess is nearly always a whole number: binary exponentiation
 * then takes a handful of multiplications where pow takes a log and an
 * exp (it was a tenth of the default scene's render time). */
static double shine(double x, double h)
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

struct rgb phong_light(const struct srt_material *m, struct rgb surface,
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
			out = rgb_madd(out, light, m->specular * shine(vr, m->shininess));
	}
	return out;
}
