/* An upper bound on a render's work, said before it starts, from the
 * settings and the scene's materials and lights (nothing is traced).
 *
 * The ray tree (render/tracer.c). A ray that hits a surface of material
 * (r, t) spawns, below max_depth: a refracted ray of weight factor t and a
 * reflected one of factor r; under total internal reflection a single
 * reflected ray of factor r + t. A child of weight w * k is traced only
 * when w * k >= min_weight = m. Over the scene's materials let
 *   B = the most children of one hit (2 when some material has r, t > 0),
 *   S = max (r + t): the factors of one hit's children sum to at most S,
 *   K = the largest factor of one child (r + t under TIR, else r or t).
 * Level d (the primary ray is level 0) then holds
 *   (a) at most B^d rays;
 *   (b) rays whose weights sum to at most S^d (by induction: the children
 *       of a ray of weight w weigh at most w S together); every traced ray
 *       weighs at least m, so for m > 0 at most S^d / m of them (Markov's
 *       inequality on the weights);
 *   (c) none when K^d < m: a branch weighs at most K^d, so for m > 0 and
 *       K < 1 the depth is at most D = floor(ln m / ln K) (the tracer's
 *       weight_cut_off test: K = 1/2, m = 1/512 stop at depth 9).
 * So one primary ray leads to at most
 *   N = sum_{d=0}^{D'} min(B^d, S^d / m),  D' = min(max_depth, D)
 * rays (m = 0: the min is B^d, and with B = 2 the tree doubles each level,
 * N = 2^(D'+1) - 1: 3.7e19 at depth 64), and each ray that hits sends at
 * most one shadow ray a point light and samples an area light: the ray
 * tests are at most
 *   primaries * N * (1 + shadow rays a hit).
 * The bound is the worst case: it assumes every ray hits the scene's most
 * branching material. On the thesis scene it is about 90 times the rays
 * actually traced (docs/rendering.md). */
#include <math.h>

#include "core/error.h"
#include "scene/scene_impl.h"
#include "shade/light.h"

bool srt_render_estimate(const struct srt_scene *scene, const struct srt_render_settings *st,
			 struct srt_work_estimate *out, struct srt_error *err)
{
	if (!scene || !st || !out)
		return error_fail(err, SRT_ERR_INVALID,
				"render estimate: no scene, settings or result given");
	if (st->width < 1 || st->height < 1 || st->max_depth < 0 || st->samples < 0 ||
	    !(st->min_weight >= 0.0 && st->min_weight <= 1.0))
		return error_fail(err, SRT_ERR_INVALID,
				"render estimate: settings out of range (size %d x %d, "
				"max_depth %d, samples %d, min_weight %g)", st->width,
				st->height, st->max_depth, st->samples, st->min_weight);
	double branching = 0.0, sum = 0.0, largest = 0.0;
	for (size_t k = 0; k < scene->nmaterials; k++) {
		double r = scene->materials[k].reflection, t = scene->materials[k].transparency;
		double children = (r > 0.0) + (t > 0.0);
		double one = t > 0.0 ? r + t : r; /* TIR hands t to the reflection */
		branching = fmax(branching, children);
		sum = fmax(sum, r + t);
		largest = fmax(largest, one);
	}
	double m = st->min_weight;
	int depth = st->max_depth;
	if (branching == 0.0)
		depth = 0; /* no material spawns a ray */
	else if (m > 0.0 && largest < 1.0) {
		/* K^d >= m  <=>  d <= ln m / ln K; the slack keeps a level that
		 * the rounding of the logarithms would lose (0.5^9 = 1/512) */
		double d = floor(log(m) / log(largest) + 1e-9);
		if (d < depth)
			depth = (int)d;
	}
	double rays = 0.0, level = 1.0, weight = 1.0;
	for (int d = 0; d <= depth; d++) {
		double n = level;
		if (d > 0 && m > 0.0 && weight / m < n)
			n = weight / m;
		rays += floor(n); /* a count of rays is whole */
		level *= branching;
		weight *= sum;
	}
	/* a hit sends one shadow ray a point light, samples an area light */
	double shadow = 0.0;
	for (size_t k = 0; k < scene->nlights; k++)
		shadow += light_sample_count(&scene->lights[k]);
	int samples = st->adaptive > 0.0 || st->samples < 1 ? 1 : st->samples;
	double pixels = (double)st->width * (double)st->height;
	/* the ground truth traces one more ray through each pixel's centre */
	double primary = pixels * samples + (st->aovs ? pixels : 0.0);
	*out = (struct srt_work_estimate){
		.primary_rays = primary,
		.rays_per_primary = rays,
		.depth = depth,
		.branching = branching,
		.ray_tests = primary * rays * (1.0 + shadow),
	};
	return true;
}
