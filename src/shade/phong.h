/* Phong's local illumination (thesis 3.3, eq. 18-22). */
#ifndef SRT_SHADE_PHONG_H
#define SRT_SHADE_PHONG_H

#include "math/vec.h"
#include "sewerrt/sewerrt.h"

/* Ambient term I_a = I_A * r_a (eq. 18) times the surface colour. */
struct rgb phong_ambient(const struct srt_material *m, struct rgb surface,
			 struct rgb ambient_light);

/* Diffuse + specular from one light (eq. 19-21):
 *   I_d = I_L r_d (l.n) * surface, I_z = I_L r_z (v.r)^h, r = 2 (l.n) n - l,
 * with n the unit normal on the viewer's side, l the unit vector to the
 * light, v the unit vector to the viewer, light = I_L per channel (colour
 * times intensity, after fall-off). Negative dot products give 0; a light
 * behind the surface (l.n <= 0) gives nothing. */
struct rgb phong_light(const struct srt_material *m, struct rgb surface,
		       struct vec3 n, struct vec3 l, struct vec3 v, struct rgb light);

#endif
