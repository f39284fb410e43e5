#include "shade/light.h"

#include <string.h>

#define PI 3.14159265358979323846

int light_sample_count(const struct srt_light *L)
{
	if (L->shape == SRT_LIGHT_POINT)
		return 1;
	return L->samples > 0 ? L->samples : LIGHT_DEFAULT_SAMPLES;
}

/* splitmix64's finaliser (Steele, Lea and Flood 2014): every input bit
 * reaches every output bit. */
static uint64_t mix64(uint64_t z)
{
	z += 0x9e3779b97f4a7c15u;
	z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
	z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
	return z ^ (z >> 31);
}

static uint64_t bits_of(double x)
{
	uint64_t b;
	memcpy(&b, &x, sizeof b);
	return b;
}

/* The strata: n_a x n_b = n with n_a the largest divisor of n at most
 * sqrt(n) (a square grid when n is a square; a prime n gives 1 x n). */
static void strata(int n, int *n_a, int *n_b)
{
	int a = 1;
	for (int d = 1; d * d <= n; d++)
		if (n % d == 0)
			a = d;
	*n_a = a;
	*n_b = n / a;
}

/* Two unit vectors completing the unit w to an orthonormal basis,
 * continuous everywhere but at w.z = -1 exactly (Duff, Burgess,
 * Christensen et al., "Building an Orthonormal Basis, Revisited", JCGT
 * 2017, listing 3). */
static void basis(struct vec3 w, struct vec3 *u, struct vec3 *v)
{
	double sign = copysign(1.0, w.z);
	double a = -1.0 / (sign + w.z);
	double b = w.x * w.y * a;
	*u = v3(1.0 + sign * w.x * w.x * a, sign * b, -sign * w.x);
	*v = v3(b, sign + w.y * w.y * a, -w.y);
}

bool light_sampler_init(struct light_sampler *ls, const struct srt_light *L, size_t index,
			struct vec3 p)
{
	int n = light_sample_count(L);
	*ls = (struct light_sampler){
		.shape = L->shape,
		.n = n,
		.p = p,
		.inverse_square = L->falloff == SRT_FALLOFF_INVERSE_SQUARE,
		.seed = mix64(mix64(mix64(mix64(bits_of(p.x)) ^ bits_of(p.y)) ^ bits_of(p.z)) ^
			      (uint64_t)index),
	};
	strata(n, &ls->n_a, &ls->n_b);
	struct vec3 c = v3(L->position.x, L->position.y, L->position.z);
	if (L->shape == SRT_LIGHT_SPHERE) {
		struct vec3 to = v3_sub(c, p);
		double d = v3_len(to), r = L->radius;
		ls->centre = c;
		ls->radius = r;
		ls->dist = d;
		if (!(d > r)) {
			/* inside (or on) the light: light from everywhere, the
			 * limit of the cone as p reaches the surface for a
			 * receiver facing the centre (E = pi L = I / r^2) */
			ls->inside = true;
			ls->w = v3(0, 1, 0);
			ls->u = v3(0, 0, 1);
			ls->v = v3(1, 0, 0);
			ls->weight = ls->inverse_square ? 4.0 * L->intensity / (n * r * r)
							: L->intensity / n;
			return true;
		}
		ls->w = v3_scale(to, 1.0 / d);
		basis(ls->w, &ls->u, &ls->v);
		/* 1 - cos alpha = sin^2 / (1 + cos) keeps its digits for a
		 * small sphere, where 1 - sqrt(1 - s^2) cancels; (d - r)(d + r)
		 * does the same for cos alpha near the surface */
		double s = r / d;
		double cos_max = sqrt((d - r) * (d + r)) / d;
		ls->one_minus_cos_max = s * s / (1.0 + cos_max);
		/* Omega L / n, Omega = 2 pi (1 - cos alpha), L = I / (pi r^2) */
		ls->weight = ls->inverse_square ? 2.0 * L->intensity / (n * d * d * (1.0 + cos_max))
						: L->intensity / n;
		return true;
	}
	struct vec3 eu = v3(L->edge_u.x, L->edge_u.y, L->edge_u.z);
	struct vec3 ev = v3(L->edge_v.x, L->edge_v.y, L->edge_v.z);
	struct vec3 normal = light_rect_normal(eu, ev);
	/* (p - q) . normal is the same for every point q of the plane */
	ls->height = v3_dot(v3_sub(p, c), normal);
	if (!(ls->height > 0.0))
		return false; /* behind the emitting side, or in its plane */
	ls->corner = v3_sub(c, v3_scale(v3_add(eu, ev), 0.5));
	/* the longer edge takes the more strata */
	bool u_longer = v3_dot(eu, eu) >= v3_dot(ev, ev);
	ls->edge_a = u_longer ? ev : eu;
	ls->edge_b = u_longer ? eu : ev;
	ls->weight = L->intensity / n;
	return true;
}

/* Where sample i falls in the unit square [0, 1]^2 of the light's two
 * parameters (a, b): in row i / n_b, column i % n_b of the n_a x n_b
 * strata, uniform in its stratum (so the estimate is unbiased).
 *
 * A sphere (a = (1 - cos theta) / (1 - cos alpha), b = phi / 2 pi) ties
 * the jitters so that the estimate is exact for any function linear in
 * a and in cos, sin of 2 pi b — the receiver's cosine wherever the whole
 * cap is above its horizon, so that unshadowed points are noise-free:
 *  - a: one jitter a row, rows r and n_a - 1 - r taking j and 1 - j, so
 *    that the a of each pair average to 1/2 (an odd n_a's middle row has
 *    its own jitter: exactness needs an even n_a, n = 4, 8, 16, 64, ...);
 *  - b: one shift a row, the row's n_b samples evenly spaced by 1 / n_b
 *    (a rotated grid, apt for the periodic phi), so that their cos and
 *    sin of 2 pi b sum to 0 for n_b >= 2.
 * A rectangle's integrand (cos cos / d^2) is smooth but not periodic: an
 * independent jitter a stratum (the classic stratified estimate, error of
 * order n^-1 for a smooth integrand in two dimensions). */
static void stratum_point(const struct light_sampler *ls, int i, double *xa, double *xb)
{
	int row = i / ls->n_b, col = i % ls->n_b;
	double ja, jb;
	if (ls->shape == SRT_LIGHT_SPHERE) {
		int mirror = ls->n_a - 1 - row;
		int pair = row < mirror ? row : mirror;
		uint64_t ha = mix64(ls->seed ^ mix64((uint64_t)pair));
		uint64_t hb = mix64(ls->seed ^ mix64((uint64_t)row + 0x8000000000000000u));
		ja = (double)(ha >> 11) * 0x1p-53;
		if (row > mirror)
			ja = 1.0 - ja;
		jb = (double)(hb >> 11) * 0x1p-53;
	} else {
		uint64_t h = mix64(ls->seed ^ mix64((uint64_t)i));
		ja = (double)(h >> 32) * 0x1p-32;
		jb = (double)(h & 0xffffffffu) * 0x1p-32;
	}
	*xa = ((double)row + ja) / ls->n_a;
	*xb = ((double)col + jb) / ls->n_b;
}

bool light_sample(const struct light_sampler *ls, int i, struct light_sample *out)
{
	double xa, xb;
	stratum_point(ls, i, &xa, &xb);
	if (ls->shape == SRT_LIGHT_SPHERE) {
		/* uniform in solid angle: 1 - cos theta uniform in
		 * [0, 1 - cos alpha] (or [0, 2] from inside), phi in [0, 2 pi) */
		double q = xa * (ls->inside ? 2.0 : ls->one_minus_cos_max);
		double cos_t = 1.0 - q;
		double sin_t = sqrt(fmax(0.0, q * (2.0 - q)));
		double phi = 2.0 * PI * xb;
		struct vec3 dir = v3_add(v3_scale(ls->w, cos_t),
					 v3_scale(v3_add(v3_scale(ls->u, cos(phi)),
							 v3_scale(ls->v, sin(phi))),
						  sin_t));
		/* the ray p + t dir meets the sphere where
		 * t^2 - 2 t (dir . (c - p)) + |c - p|^2 - r^2 = 0; outside, dir .
		 * (c - p) = d cos theta exactly, and the near root
		 * d cos theta - sqrt((r - d sin theta)(r + d sin theta)) keeps
		 * its digits where |c - p|^2 - (dir . (c - p))^2 would cancel */
		double t;
		if (ls->inside) {
			/* where the direction leaves the light */
			struct vec3 oc = v3_sub(ls->centre, ls->p);
			double b = v3_dot(dir, oc);
			double disc = ls->radius * ls->radius - (v3_dot(oc, oc) - b * b);
			t = b + sqrt(fmax(0.0, disc));
		} else {
			double ds = ls->dist * sin_t;
			t = ls->dist * cos_t - sqrt(fmax(0.0, (ls->radius - ds) * (ls->radius + ds)));
		}
		if (!(t > 0.0))
			return false;
		*out = (struct light_sample){.dir = dir, .dist = t, .weight = ls->weight};
		return true;
	}
	struct vec3 q = v3_add(ls->corner,
			       v3_add(v3_scale(ls->edge_a, xa), v3_scale(ls->edge_b, xb)));
	struct vec3 to = v3_sub(q, ls->p);
	double d = v3_len(to);
	if (!(d > 0.0))
		return false;
	/* cos_light = height / d: the light's normal against the direction
	 * back to p */
	double cos_light = ls->height / d;
	double w = ls->weight * cos_light;
	if (ls->inverse_square)
		w /= d * d;
	*out = (struct light_sample){.dir = v3_scale(to, 1.0 / d), .dist = d, .weight = w};
	return true;
}
