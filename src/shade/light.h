/* Area lights: where a shading point's shadow rays go, and what each
 * brings (docs/lights.md states the model). A pure kernel over the
 * public struct srt_light; the tracer casts the rays.
 *
 * For a shading point p, light k and sample i of n, light_sample gives a
 * point on the light (as the unit direction from p and its distance) and
 * the weight I_L of its contribution: Phong's diffuse and specular are
 * then phong_light(..., dir, weight * colour), so that the sum over the n
 * samples of weight * (dir . n) is an unbiased, stratified estimate of the
 * irradiance E = integral of L cos(theta) d omega over the light:
 *  - a sphere of radius r, radiance L = I / (pi r^2): directions uniform
 *    in the solid angle Omega of the cone the sphere subtends from p,
 *    stratified in (cos theta, phi), weight Omega L / n
 *    = 2 I / (n d^2 (1 + cos alpha)), sin alpha = r / d (d = |c - p|);
 *    from inside (d <= r) every direction meets the light: the whole
 *    sphere of directions, weight 4 pi L / n = 4 I / (n r^2);
 *  - a rectangle of area A, radiance L = I / A, one-sided cosine emitter:
 *    points uniform in its area, stratified, weight
 *    (A / n) L cos_light / d^2 = (I / n) cos_light / d^2, and nothing on
 *    its back side.
 * Falloff NONE: each sample is a point light of intensity I / n with no
 * distance term (a rectangle keeps its emitter's cosine), so that far
 * away the light gives I as a point light of falloff NONE does.
 *
 * The jitter within each stratum is a hash of p's coordinate bits, k and
 * i (a sphere's: of its row, light.c's stratum_point): a pure function of
 * what is shaded, so images do not depend on the thread count, the tile
 * order or the MPI split. A sphere's estimate is exact, not only
 * unbiased, wherever its cap is wholly above the receiver's horizon. */
#ifndef SRT_SHADE_LIGHT_H
#define SRT_SHADE_LIGHT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "math/vec.h"
#include "sewerrt/sewerrt.h"

#define LIGHT_DEFAULT_SAMPLES 16
#define LIGHT_MAX_SAMPLES 4096
/* Edges closer to parallel than this (|u x v| / (|u| |v|)) are refused:
 * the normal u x v then carries a relative rounding error above
 * 2^-52 / 1e-9 = 2e-7. */
#define LIGHT_MIN_EDGE_SIN 1e-9

/* The unit normal u x v / |u x v| of a rectangle with edges u and v
 * (non-zero, finite) and the sine of the angle between them, |u x v| /
 * (|u| |v|): both from the edges scaled to a largest component of 1,
 * since for edges beyond 1e77 or below 1e-77 |u x v|^2 overflows or
 * underflows. */
static inline struct vec3 light_rect_normal_sin(struct vec3 u, struct vec3 v, double *sin_uv)
{
	double mu = v3_maxabs(u), mv = v3_maxabs(v);
	struct vec3 a = v3(u.x / mu, u.y / mu, u.z / mu), b = v3(v.x / mv, v.y / mv, v.z / mv);
	struct vec3 c = v3_cross(a, b);
	double len = v3_len(c);
	if (sin_uv)
		*sin_uv = len / (v3_len(a) * v3_len(b));
	return len > 0.0 ? v3_scale(c, 1.0 / len) : v3(0, 0, 0);
}

static inline struct vec3 light_rect_normal(struct vec3 u, struct vec3 v)
{
	return light_rect_normal_sin(u, v, NULL);
}

/* How far from its centre (position) a light's samples may lie: a
 * sphere's radius; for a rectangle, half its two edges' lengths, which
 * bound the distance of any point of it from its centre; 0 for a point.
 * The light buffer widens the light's cells by it (accel/light_buffer.h). */
static inline double light_reach(const struct srt_light *L)
{
	struct vec3 eu = v3(L->edge_u.x, L->edge_u.y, L->edge_u.z);
	struct vec3 ev = v3(L->edge_v.x, L->edge_v.y, L->edge_v.z);
	return L->shape == SRT_LIGHT_SPHERE ? L->radius
	       : L->shape == SRT_LIGHT_RECT ? 0.5 * (v3_len(eu) + v3_len(ev))
					    : 0.0;
}

/* What one light gives one shading point, set up once for its samples. */
struct light_sampler {
	enum srt_light_shape shape;
	int n;        /* samples */
	int n_a, n_b; /* the n_a x n_b strata (n_a * n_b = n) */
	uint64_t seed;
	struct vec3 p;
	double weight; /* SPHERE: every sample's; RECT: (I / n) before the geometry */
	bool inverse_square;
	/* SPHERE: the cone around w (the centre's direction) with
	 * 1 - cos alpha = one_minus_cos_max, or all directions (inside) */
	struct vec3 centre, u, v, w;
	double radius, dist, one_minus_cos_max;
	bool inside;
	/* RECT: the corner and edges along a (n_a strata) and b (n_b), and
	 * p's height above the light's plane (> 0: in front) */
	struct vec3 corner, edge_a, edge_b;
	double height;
};

struct light_sample {
	struct vec3 dir; /* unit, from p towards the point on the light */
	double dist;     /* from p to that point */
	double weight;   /* I_L of this sample, before the receiver's cosine */
};

/* The shadow rays the light takes a shading point (a point light: 1). */
int light_sample_count(const struct srt_light *L);

/* Sets up light number index (of the scene's) at shading point p; false
 * when it can give p nothing (p behind a rectangle or in its plane). L
 * must be an area light that srt_scene_add_light accepted. */
bool light_sampler_init(struct light_sampler *ls, const struct srt_light *L, size_t index,
			struct vec3 p);

/* Sample i in [0, ls->n); false when it brings nothing. */
bool light_sample(const struct light_sampler *ls, int i, struct light_sample *out);

#endif
