#include "shade/optics.h"

bool optics_refract(struct vec3 d, struct vec3 n, double eta, struct vec3 *out)
{
	double cos_i = -v3_dot(d, n);
	double sin2_t = eta * eta * (1.0 - cos_i * cos_i); /* Snell, eq. 5 squared */
	if (!(sin2_t < 1.0))
		return false; /* total internal reflection */
	double cos_t = sqrt(1.0 - sin2_t);
	/* tangential part scaled by eta, normal part set to -cos_t */
	*out = v3_norm(v3_madd(v3_scale(d, eta), n, eta * cos_i - cos_t));
	return true;
}
