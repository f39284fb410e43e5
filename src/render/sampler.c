#include "render/sampler.h"

#include <math.h>

double sampler_tent(double u)
{
	return u < 0.5 ? sqrt(2.0 * u) - 1.0 : 1.0 - sqrt(2.0 - 2.0 * u);
}

/* Fills a[0..n) with a random permutation of 0..n-1 (Fisher-Yates). */
static void shuffle(int *a, int n, struct pixel_rng *rng)
{
	for (int k = 0; k < n; k++)
		a[k] = k;
	for (int k = n - 1; k > 0; k--) {
		int j = (int)(pixel_rng_next(rng) * (k + 1));
		int t = a[k];
		a[k] = a[j];
		a[j] = t;
	}
}

/* Stratified points in [0, 1)^2: sample k in cell (cx[k], cy[k]). */
static void strata(int n, struct pixel_rng *rng, int *perm, double *u, double *v)
{
	int m = (int)lround(sqrt((double)n));
	if (m * m == n) {
		for (int k = 0; k < n; k++) {
			u[k] = (k % m + pixel_rng_next(rng)) / m;
			v[k] = (k / m + pixel_rng_next(rng)) / m;
		}
		return;
	}
	shuffle(perm, n, rng);
	for (int k = 0; k < n; k++) {
		u[k] = (k + pixel_rng_next(rng)) / n;
		v[k] = (perm[k] + pixel_rng_next(rng)) / n;
	}
}

void sampler_pixel(int n, enum srt_filter filter, struct pixel_rng *rng,
		   struct pixel_samples *out)
{
	if (n < 1)
		n = 1;
	if (n > SAMPLER_MAX)
		n = SAMPLER_MAX;
	out->n = n;
	if (n == 1) {
		/* one sample: the pixel's centre, through the lens's centre */
		out->dx[0] = out->dy[0] = 0.0;
		out->lu[0] = out->lv[0] = 0.5;
		return;
	}
	int *perm = out->perm;
	strata(n, rng, perm, out->dx, out->dy);
	for (int k = 0; k < n; k++) {
		if (filter == SRT_FILTER_TENT) {
			out->dx[k] = sampler_tent(out->dx[k]);
			out->dy[k] = sampler_tent(out->dy[k]);
		} else {
			out->dx[k] -= 0.5;
			out->dy[k] -= 0.5;
		}
	}
	/* the lens gets its own strata, paired with the pixel's at random */
	double *lu = out->su, *lv = out->sv;
	strata(n, rng, perm, lu, lv);
	shuffle(perm, n, rng);
	for (int k = 0; k < n; k++) {
		out->lu[k] = lu[perm[k]];
		out->lv[k] = lv[perm[k]];
	}
}
