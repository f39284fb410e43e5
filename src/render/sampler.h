/* Pixel samples: where in (or around) a pixel each of its N samples
 * falls, and where on the lens. Every pixel seeds its own generator from
 * (seed, x, y), so a pixel's samples do not depend on which thread
 * renders it or in what order. */
#ifndef SRT_RENDER_SAMPLER_H
#define SRT_RENDER_SAMPLER_H

#include <stdint.h>

#include "sewerrt/sewerrt.h"

/* SplitMix64's finaliser (Steele, Lea, Flood 2014): a strong 64-bit mix. */
static inline uint64_t sampler_mix(uint64_t z)
{
	z += 0x9e3779b97f4a7c15u;
	z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
	z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
	return z ^ (z >> 31);
}

struct pixel_rng {
	uint64_t state;
};

static inline struct pixel_rng pixel_rng_make(uint64_t seed, int x, int y)
{
	uint64_t s = sampler_mix(seed ^ sampler_mix(((uint64_t)(uint32_t)y << 32) |
						    (uint32_t)x));
	return (struct pixel_rng){s};
}

/* Uniform in [0, 1), 53 random bits. */
static inline double pixel_rng_next(struct pixel_rng *r)
{
	r->state += 0x9e3779b97f4a7c15u;
	return (double)(sampler_mix(r->state) >> 11) * 0x1.0p-53;
}

#define SAMPLER_MAX SRT_MAX_SAMPLES

/* The N samples of one pixel: image offsets (dx, dy) from the pixel's
 * centre, in pixels, and lens points (lu, lv) in [0, 1)^2. A perfect
 * square N is an m x m jittered grid; any other N is N-rooks (one sample
 * in each of N columns and in each of N rows). The box filter keeps the
 * offsets in the pixel; the tent filter warps them through the tent's
 * inverse distribution over two pixels' width, so that equal weights
 * give the tent-weighted average (filter importance sampling). */
struct pixel_samples {
	int n;
	double dx[SAMPLER_MAX], dy[SAMPLER_MAX], lu[SAMPLER_MAX], lv[SAMPLER_MAX];
	/* scratch space, kept here (on the heap) rather than on a worker's
	 * stack */
	double su[SAMPLER_MAX], sv[SAMPLER_MAX];
	int perm[SAMPLER_MAX];
};

void sampler_pixel(int n, enum srt_filter filter, struct pixel_rng *rng,
		   struct pixel_samples *out);

/* The tent's inverse distribution: u in [0, 1) to an offset in (-1, 1)
 * with density 1 - |t|. */
double sampler_tent(double u);

#endif
