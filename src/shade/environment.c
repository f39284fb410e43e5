/* The environment's look-up (shade/environment.h). */
#include "shade/environment.h"

#include "math/transform.h"

#define PI 3.14159265358979323846

void environment_init(struct environment *env, const struct texture *tex,
		      const struct srt_environment *desc)
{
	struct srt_pivot p = {.rotate_deg = desc->rotate_deg, .scale = 1.0};
	struct transform xf;
	transform_from_pivot(&xf, &p);
	*env = (struct environment){.tex = tex, .intensity = desc->intensity};
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			env->m[i][j] = xf.m[j][i]; /* R^T undoes the rotation */
}

static struct vec3 to_env(const struct environment *env, struct vec3 d)
{
	const double (*m)[3] = env->m;
	return v3(m[0][0] * d.x + m[0][1] * d.y + m[0][2] * d.z,
		  m[1][0] * d.x + m[1][1] * d.y + m[1][2] * d.z,
		  m[2][0] * d.x + m[2][1] * d.y + m[2][2] * d.z);
}

void environment_uv(struct vec3 e, double uv[2])
{
	uv[0] = 0.5 + atan2(e.x, -e.z) / (2 * PI);
	uv[1] = 0.5 + asin(fmax(-1.0, fmin(1.0, e.y))) / PI;
}

/* A direction's derivative de in uv: u = 0.5 + atan2(x, -z) / (2 pi)
 * gives du = (x dz - z dx) / (2 pi rho^2), and v = 0.5 + asin(y) / pi
 * gives dv = dy / (pi rho), rho = hypot(x, z) = cos(latitude): a spread
 * s across the meridians is s / (2 pi cos lat) in u, s / pi in v. Halved
 * (the ellipse inscribed in the pixel's parallelogram, render/cone.h),
 * and bounded where the poles make it unbounded: no half-axis longer
 * than half the image, so at a pole the look-up averages over every
 * longitude. */
static void uv_axis(struct vec3 e, double rho2, struct vec3 de, double out[2])
{
	double rho = sqrt(rho2);
	double du = rho2 > 0.0 ? (e.x * de.z - e.z * de.x) / (2 * PI * rho2) / 2 : 0.5;
	double dv = rho > 0.0 ? de.y / (PI * rho) / 2 : 0.0;
	out[0] = fmax(-0.5, fmin(0.5, du));
	out[1] = fmax(-0.5, fmin(0.5, dv));
}

void environment_footprint(const struct environment *env, struct vec3 dir,
			   const struct vec3 *ddx, const struct vec3 *ddy,
			   struct uv_footprint *out)
{
	struct vec3 e = to_env(env, dir);
	*out = (struct uv_footprint){{0, 0}, {0, 0}, {0, 0}};
	environment_uv(e, out->uv);
	if (ddx && ddy) {
		double rho2 = e.x * e.x + e.z * e.z;
		uv_axis(e, rho2, to_env(env, *ddx), out->a);
		uv_axis(e, rho2, to_env(env, *ddy), out->b);
	}
}

struct rgb environment_eval(const struct environment *env, struct vec3 dir,
			    const struct vec3 *ddx, const struct vec3 *ddy)
{
	struct uv_footprint fp;
	environment_footprint(env, dir, ddx, ddy, &fp);
	return rgb_scale(texture_eval(env->tex, &fp), env->intensity);
}
