#include "shade/phong.h"

struct rgb phong_ambient(const struct srt_material *m, struct rgb surface,
			 struct rgb ambient_light)
{
	return rgb_scale(rgb_mul(ambient_light, surface), m->ambient); /* eq. 18 */
}

