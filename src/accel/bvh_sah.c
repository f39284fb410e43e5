/* The binned surface-area heuristic (Wald, "On fast construction of
 * SAH-based bounding volume hierarchies", IRT 2007): the primitives'
 * boxes are binned by centroid into up to NBINS slabs along each axis of
 * the range's centroid bounds, and the cheapest of the planes between
 * bins is taken, by the cost A_left N_left + A_right N_right (MacDonald
 * and Booth 1990), N counted in leaf blocks of four. */
#include <pthread.h>
#include <stdatomic.h>

#include "accel/bvh.h"
#include "accel/bvh_sah.h"

#define NBINS 32
/* Small sets get fewer bins: the bins' fixed cost would dominate them. */
static int bins_for(size_t n)
{
	return n >= 2 * NBINS ? NBINS : n < 16 ? 8 : (int)(n / 2);
}

/* Below this many binary splits on a path the SAH decides; deeper, plain
 * halving does, so the depth stays below 40 + 28 levels whatever the input
 * (the traversal stack in bvh_traverse.h relies on it). */
#define SAH_DEPTH_MAX 40

static double blocks(size_t n)
{
	return (double)((n + BVH_LEAF_MAX - 1) / BVH_LEAF_MAX);
}

static size_t bin_of(double c, double lo, double scale, int nb)
{
	double f = (c - lo) * scale;
	if (!(f > 0.0))
		return 0;
	if (f >= nb - 1)
		return (size_t)nb - 1;
	return (size_t)f;
}

#if (defined(__x86_64__) || defined(__i386__)) && defined(__GNUC__)
#include <immintrin.h>
#define BVH_BUILD_AVX2 1

/* partition along an axis without a branch on the side: every step
 * stores both the reference at i and the one at j - 1, the swap or not
 * chosen by a mask, so that the order is the portable partition's (a
 * right-hand reference at i is swapped with the one at j - 1, which is
 * looked at next) but no side is guessed (the guesses failed about one
 * time in two: a fifth of the dragon's build). The side is the bin the
 * binning stored for the reference's position in the range before any
 * move (codes, a byte an axis): the reference at i is the one first at
 * i after a left one, and after a right one the one first at j (the
 * swapped-in one: the slots between i and j hold their first
 * references). The centroid bounds are gathered here (by min and max,
 * exactly those of the portable code); the boxes come from the bins. */
__attribute__((target("avx2"))) static void
partition_avx2(struct bref *refs, const uint32_t *codes, const struct range *in, int axis,
	       size_t split, struct range *l, struct range *r)
{
	size_t begin = in->begin, i = begin, j = in->end;
	/* side[4 k]: the bin along axis of the reference first at k */
	const uint8_t *side = (const uint8_t *)(codes - begin) + axis;
	size_t after_right = 0; /* all ones after a right-hand reference */
	__m256d half = _mm256_set1_pd(0.5);
	__m256d inf = _mm256_set1_pd(INFINITY), ninf = _mm256_set1_pd(-INFINITY);
	__m256d lclo = inf, lchi = ninf, rclo = inf, rchi = ninf;
	while (i < j) {
		size_t first = (j & after_right) | (i & ~after_right);
		size_t right = side[4 * first] >= split;
		__m256 a = _mm256_load_ps(refs[i].lo), b = _mm256_load_ps(refs[j - 1].lo);
		__m256 m = _mm256_castsi256_ps(_mm256_set1_epi32(-(int)right));
		_mm256_store_ps(refs[j - 1].lo, _mm256_blendv_ps(b, a, m));
		_mm256_store_ps(refs[i].lo, _mm256_blendv_ps(a, b, m));
		__m256d lo = _mm256_cvtps_pd(_mm256_castps256_ps128(a)),
			hi = _mm256_cvtps_pd(_mm256_extractf128_ps(a, 1));
		__m256d c = _mm256_add_pd(_mm256_mul_pd(half, lo), _mm256_mul_pd(half, hi));
		__m256d md = _mm256_castsi256_pd(_mm256_set1_epi64x(-(long long)right));
		lclo = _mm256_min_pd(_mm256_blendv_pd(c, inf, md), lclo);
		lchi = _mm256_max_pd(_mm256_blendv_pd(c, ninf, md), lchi);
		rclo = _mm256_min_pd(_mm256_blendv_pd(inf, c, md), rclo);
		rchi = _mm256_max_pd(_mm256_blendv_pd(ninf, c, md), rchi);
		i += 1 - right;
		j -= right;
		after_right = -right;
	}
	_mm256_store_pd(l->cbox.lo, lclo);
	_mm256_store_pd(l->cbox.hi, lchi);
	_mm256_store_pd(r->cbox.lo, rclo);
	_mm256_store_pd(r->cbox.hi, rchi);
	l->begin = begin;
	l->end = r->begin = i;
	r->end = in->end;
	l->depth = r->depth = in->depth + 1;
}
#endif

/* Moves the primitives of in with bin < split along axis to the front,
 * or halves in by index when axis < 0; fills both sides' bounds. */
static void partition(struct bref *refs, const struct range *in, int axis, size_t split,
		      double lo, double scale, int nb, struct range *l, struct range *r)
{
	size_t mid = in->begin + (in->end - in->begin) / 2;
	size_t i = in->begin, j = in->end;
	l->box = r->box = l->cbox = r->cbox = box_empty();
	double c[3];
	while (i < j) {
		struct box b = ref_box(&refs[i]);
		centroid(&b, c);
		bool left = axis >= 0 ? bin_of(c[axis], lo, scale, nb) < split : i < mid;
		if (left) {
			box_grow_box(&l->box, &b);
			box_grow_point(&l->cbox, c);
			i++;
		} else {
			j--;
			struct bref t = refs[i];
			refs[i] = refs[j];
			refs[j] = t;
			box_grow_box(&r->box, &b);
			box_grow_point(&r->cbox, c);
		}
	}
	l->begin = in->begin;
	l->end = r->begin = i;
	r->end = in->end;
	l->depth = r->depth = in->depth + 1;
}

/* The bins of the three axes: each bin's box as a reference's, floats
 * (the union of references' float boxes is exact in float, and widens to
 * the very doubles a union taken in double gives), and its count. Half
 * the bytes of double boxes to clear, load and store. */
struct bins {
	struct bref b[3][NBINS]; /* lanes 3 unused */
	uint32_t n[3][NBINS];
};

static void bins_clear(struct bins *bins, int nb)
{
	/* one empty bin, copied: a store of 32 bytes each */
	struct bref empty = {{INFINITY, INFINITY, INFINITY, INFINITY},
			     {-INFINITY, -INFINITY, -INFINITY, -INFINITY}};
	for (int k = 0; k < 3; k++) {
		for (int i = 0; i < nb; i++)
			bins->b[k][i] = empty;
		memset(bins->n[k], 0, (size_t)nb * sizeof bins->n[k][0]);
	}
}

static void bref_grow(struct bref *b, const struct bref *r)
{
	for (int k = 0; k < 3; k++) {
		b->lo[k] = r->lo[k] < b->lo[k] ? r->lo[k] : b->lo[k];
		b->hi[k] = r->hi[k] > b->hi[k] ? r->hi[k] : b->hi[k];
	}
}

/* Bins the centroids of in along the axes in use. */
static void bin_refs(const struct bref *refs, const struct range *in, const double scale[3],
		     const bool use[3], int nb, struct bins *bins)
{
	double c[3];
	for (size_t i = in->begin; i < in->end; i++) {
		struct box b = ref_box(&refs[i]);
		centroid(&b, c);
		for (int k = 0; k < 3; k++) {
			if (!use[k])
				continue;
			size_t at = bin_of(c[k], in->cbox.lo[k], scale[k], nb);
			bref_grow(&bins->b[k][at], &refs[i]);
			bins->n[k][at]++;
		}
	}
}

#ifdef BVH_BUILD_AVX2
/* One reference into the bins: its bin along each axis by the operations
 * of bin_of, in double (clamped as bin_of does: max(f, 0) is 0 for NaN,
 * the second operand), then its float box merged into those bins, lo by
 * min and hi by max in one register. */
__attribute__((target("avx2"))) static inline void
bin_one_avx2(const struct bref *r, __m256d cmin, __m256d sc, __m256d top, struct bins *bins,
	     uint32_t *code)
{
	__m256d half = _mm256_set1_pd(0.5), zero = _mm256_setzero_pd();
	__m256 box = _mm256_load_ps(r->lo);
	__m256d lo = _mm256_cvtps_pd(_mm256_castps256_ps128(box)),
		hi = _mm256_cvtps_pd(_mm256_extractf128_ps(box, 1));
	__m256d c = _mm256_add_pd(_mm256_mul_pd(half, lo), _mm256_mul_pd(half, hi));
	__m256d f = _mm256_mul_pd(_mm256_sub_pd(c, cmin), sc);
	f = _mm256_min_pd(_mm256_max_pd(f, zero), top);
	__m128i idx = _mm256_cvttpd_epi32(f);
	/* the three bins (below 32) as bytes, for partition_avx2 */
	*code = (uint32_t)_mm_cvtsi128_si32(
		_mm_shuffle_epi8(idx, _mm_setr_epi8(0, 4, 8, 12, -1, -1, -1, -1, -1, -1, -1, -1,
						    -1, -1, -1, -1)));
	int i0 = _mm_cvtsi128_si32(idx), i1 = _mm_extract_epi32(idx, 1),
	    i2 = _mm_extract_epi32(idx, 2);
	float *b0 = bins->b[0][i0].lo, *b1 = bins->b[1][i1].lo, *b2 = bins->b[2][i2].lo;
	__m256 v0 = _mm256_load_ps(b0), v1 = _mm256_load_ps(b1), v2 = _mm256_load_ps(b2);
	_mm256_store_ps(b0, _mm256_blend_ps(_mm256_min_ps(box, v0), _mm256_max_ps(box, v0), 0xf0));
	bins->n[0][i0]++;
	_mm256_store_ps(b1, _mm256_blend_ps(_mm256_min_ps(box, v1), _mm256_max_ps(box, v1), 0xf0));
	bins->n[1][i1]++;
	_mm256_store_ps(b2, _mm256_blend_ps(_mm256_min_ps(box, v2), _mm256_max_ps(box, v2), 0xf0));
	bins->n[2][i2]++;
}

/* Past this many references a second set of bins takes every other one:
 * neighbours in the array are neighbours in space and fall in the same
 * bins, and each bin's load, min and store waited for the last. */
#define BIN_TWO_SETS 256

/* bin_refs with the box corners and centroids four lanes at a time; the
 * same bins come out (min and max are exact and do not depend on the
 * order, the bin index is computed by the same operations and clamped as
 * bin_of does). Each reference's bins go to codes[i - in->begin]. */
__attribute__((target("avx2"))) static void bin_refs_avx2(const struct bref *refs,
							 const struct range *in,
							 const double scale[3],
							 const bool use[3], int nb,
							 struct bins *bins, uint32_t *codes)
{
	__m256d cmin = _mm256_loadu_pd(in->cbox.lo);
	__m256d sc = _mm256_setr_pd(use[0] ? scale[0] : 0.0, use[1] ? scale[1] : 0.0,
				    use[2] ? scale[2] : 0.0, 0.0);
	__m256d top = _mm256_set1_pd(nb - 1);
	/* an axis out of use has scale 0 and fills its bin 0, which the
	 * sweep never reads: no test of use in the loop */
	size_t i = in->begin;
	if (in->end - in->begin >= BIN_TWO_SETS) {
		struct bins other;
		bins_clear(&other, nb);
		for (; i + 1 < in->end; i += 2) {
			bin_one_avx2(&refs[i], cmin, sc, top, bins, &codes[i - in->begin]);
			bin_one_avx2(&refs[i + 1], cmin, sc, top, &other,
				     &codes[i + 1 - in->begin]);
		}
		for (int k = 0; k < 3; k++)
			for (int j = 0; j < nb; j++) {
				float *p = bins->b[k][j].lo;
				__m256 a = _mm256_load_ps(p), b = _mm256_load_ps(other.b[k][j].lo);
				_mm256_store_ps(p, _mm256_blend_ps(_mm256_min_ps(a, b),
								   _mm256_max_ps(a, b), 0xf0));
				bins->n[k][j] += other.n[k][j];
			}
	}
	for (; i < in->end; i++)
		bin_one_avx2(&refs[i], cmin, sc, top, bins, &codes[i - in->begin]);
}
#endif

/* The SAH cost of splitting the bins b, n of an axis before bin i, for
 * i = 1 .. nb - 1 in cost[i] (INFINITY where a side is empty): area times
 * leaf blocks on each side, the areas scaled by as. */
static void sweep(const struct bref *b, const uint32_t *nbin, int nb, double as,
		  double cost[NBINS])
{
	/* right[i]: cost share of bins i .. nb - 1 */
	double right_cost[NBINS];
	struct box acc = box_empty();
	size_t n = 0;
	for (int i = nb - 1; i > 0; i--) {
		struct box bi = ref_box(&b[i]);
		box_grow_box(&acc, &bi);
		n += nbin[i];
		right_cost[i] = n ? half_area(&acc, as) * blocks(n) : -1.0;
	}
	acc = box_empty();
	n = 0;
	for (int i = 1; i < nb; i++) {
		struct box bi = ref_box(&b[i - 1]);
		box_grow_box(&acc, &bi);
		n += nbin[i - 1];
		cost[i] = !n || right_cost[i] < 0.0
				  ? INFINITY
				  : half_area(&acc, as) * blocks(n) + right_cost[i];
	}
}

#ifdef BVH_BUILD_AVX2
/* half_area of the box lo, hi (lanes x, y, z; the fourth ignored) in
 * registers: the same operations in the same order. */
__attribute__((target("avx2"))) static inline double half_area_avx2(__m256d lo, __m256d hi,
								  __m256d s)
{
	__m256d d = _mm256_mul_pd(_mm256_sub_pd(hi, lo), s);
	double dx = _mm256_cvtsd_f64(d);
	if (!(dx >= 0.0)) /* an empty box */
		return 0.0;
	/* (dx dy, dy dz, dz dx, 0), then (dx dy + dy dz) + dz dx */
	__m256d e = _mm256_mul_pd(d, _mm256_permute4x64_pd(d, _MM_SHUFFLE(3, 0, 2, 1)));
	__m128d e01 = _mm256_castpd256_pd128(e), e2 = _mm256_extractf128_pd(e, 1);
	return _mm_cvtsd_f64(_mm_add_sd(_mm_add_sd(e01, _mm_unpackhi_pd(e01, e01)), e2));
}

/* sweep with the growing boxes in registers (the portable one keeps them
 * in memory); the same costs bit for bit. */
__attribute__((target("avx2"))) static void sweep_avx2(const struct bref *b,
						      const uint32_t *nbin, int nb, double as,
						      double cost[NBINS])
{
	double right_cost[NBINS];
	__m256d s = _mm256_set1_pd(as);
	__m256d inf = _mm256_set1_pd(INFINITY), ninf = _mm256_set1_pd(-INFINITY);
	__m256d lo = inf, hi = ninf;
	size_t n = 0;
	for (int i = nb - 1; i > 0; i--) {
		lo = _mm256_min_pd(_mm256_cvtps_pd(_mm_load_ps(b[i].lo)), lo);
		hi = _mm256_max_pd(_mm256_cvtps_pd(_mm_load_ps(b[i].hi)), hi);
		n += nbin[i];
		right_cost[i] = n ? half_area_avx2(lo, hi, s) * blocks(n) : -1.0;
	}
	lo = inf;
	hi = ninf;
	n = 0;
	for (int i = 1; i < nb; i++) {
		lo = _mm256_min_pd(_mm256_cvtps_pd(_mm_load_ps(b[i - 1].lo)), lo);
		hi = _mm256_max_pd(_mm256_cvtps_pd(_mm_load_ps(b[i - 1].hi)), hi);
		n += nbin[i - 1];
		cost[i] = !n || right_cost[i] < 0.0
				  ? INFINITY
				  : half_area_avx2(lo, hi, s) * blocks(n) + right_cost[i];
	}
}
#endif

#ifdef BVH_BUILD_AVX2
/* The union of bins b[from .. to) in double into u (exact: the union of
 * floats, widened). */
__attribute__((target("avx2"))) static void bins_union_avx2(const struct bref *b, int from,
							   int to, struct box *u)
{
	__m256 acc = _mm256_load_ps(b[from].lo);
	for (int i = from + 1; i < to; i++) {
		__m256 bi = _mm256_load_ps(b[i].lo);
		acc = _mm256_blend_ps(_mm256_min_ps(acc, bi), _mm256_max_ps(acc, bi), 0xf0);
	}
	_mm256_store_pd(u->lo, _mm256_cvtps_pd(_mm256_castps256_ps128(acc)));
	_mm256_store_pd(u->hi, _mm256_cvtps_pd(_mm256_extractf128_ps(acc, 1)));
}
#endif

#ifdef BVH_BUILD_AVX2
struct run_queue {
	void *(*fn)(void *);
	char *items;
	size_t elem;
	int n;
	atomic_int next; /* the next item to take */
};

static void *run_queue_worker(void *arg)
{
	struct run_queue *q = arg;
	for (int k; (k = atomic_fetch_add(&q->next, 1)) < q->n;)
		q->fn(q->items + (size_t)k * q->elem);
	return NULL;
}

/* Runs fn on each of the n items (elem bytes apart from items), on up
 * to threads threads, this one among them, each taking the next item
 * not yet taken (so that two threads share four subtrees of unequal
 * sizes as they come); returns when all are done. Which thread runs an
 * item never changes what it makes. */
void bvh_run_all(void *(*fn)(void *), void *items, size_t elem, int n, int threads)
{
	struct run_queue q = {fn, items, elem, n, 0};
	pthread_t th[BVH_THREADS_MAX];
	bool threaded[BVH_THREADS_MAX] = {false};
	for (int k = 1; k < n && k < threads && k < BVH_THREADS_MAX; k++)
		threaded[k] = pthread_create(&th[k], NULL, run_queue_worker, &q) == 0;
	run_queue_worker(&q);
	for (int k = 1; k < n && k < threads && k < BVH_THREADS_MAX; k++)
		if (threaded[k])
			pthread_join(th[k], NULL);
}

/* A share of a big range's binning, on a thread of its own. */
struct bin_share {
	const struct bref *refs;
	struct range part; /* the share's begin and end, the range's cbox */
	const double *scale;
	const bool *use;
	int nb;
	struct bins bins;
	uint32_t *codes;
};

static void *bin_share_run(void *arg)
{
	struct bin_share *sh = arg;
	bins_clear(&sh->bins, sh->nb);
	bin_refs_avx2(sh->refs, &sh->part, sh->scale, sh->use, sh->nb, &sh->bins, sh->codes);
	return NULL;
}

/* Ranges from this size are binned by up to BIN_SHARES threads (the
 * root's split ran on one while the others waited). */
#define BIN_SHARED_MIN 65536
#define BIN_SHARES 4

/* bin_refs_avx2 of in over threads threads, each binning a share of the
 * references into bins of its own, then the bins merged: min and max
 * exact, the counts added, so the very bins of one pass. */
__attribute__((target("avx2"))) static void bin_refs_shared(const struct bref *refs,
							   const struct range *in,
							   const double scale[3],
							   const bool use[3], int nb,
							   struct bins *bins, uint32_t *codes,
							   int threads)
{
	struct bin_share sh[BIN_SHARES];
	int n = threads < BIN_SHARES ? threads : BIN_SHARES;
	size_t count = in->end - in->begin;
	for (int k = 0; k < n; k++) {
		sh[k] = (struct bin_share){.refs = refs,
					   .part = *in,
					   .scale = scale,
					   .use = use,
					   .nb = nb};
		sh[k].part.begin = in->begin + count * (size_t)k / (size_t)n;
		sh[k].part.end = in->begin + count * (size_t)(k + 1) / (size_t)n;
		sh[k].codes = codes + (sh[k].part.begin - in->begin);
	}
	bvh_run_all(bin_share_run, sh, sizeof *sh, n, n);
	for (int a = 0; a < 3; a++)
		for (int i = 0; i < nb; i++) {
			__m256 acc = _mm256_load_ps(sh[0].bins.b[a][i].lo);
			uint32_t total = sh[0].bins.n[a][i];
			for (int k = 1; k < n; k++) {
				__m256 o = _mm256_load_ps(sh[k].bins.b[a][i].lo);
				acc = _mm256_blend_ps(_mm256_min_ps(acc, o), _mm256_max_ps(acc, o), 0xf0);
				total += sh[k].bins.n[a][i];
			}
			_mm256_store_ps(bins->b[a][i].lo, acc);
			bins->n[a][i] = total;
		}
}
#endif

void sah_split(struct bref *refs, uint32_t *codes, bool simd, int threads,
	       const struct range *in, struct range *l, struct range *r)
{
	struct bins bins;
	int nb = bins_for(in->end - in->begin);
	double scale[3];
	bool use[3];
	for (int k = 0; k < 3; k++) {
		double ext = in->cbox.hi[k] - in->cbox.lo[k];
		/* the factor keeps the largest centroid inside the last bin */
		scale[k] = nb * (1.0 - 0x1p-20) / ext;
		use[k] = ext > 0.0 && isfinite(scale[k]) && in->depth < SAH_DEPTH_MAX;
	}
	bins_clear(&bins, nb);
#ifdef BVH_BUILD_AVX2
	if (simd && threads > 1 && in->end - in->begin >= BIN_SHARED_MIN)
		bin_refs_shared(refs, in, scale, use, nb, &bins, codes, threads);
	else if (simd)
		bin_refs_avx2(refs, in, scale, use, nb, &bins, codes);
	else
#endif
		bin_refs(refs, in, scale, use, nb, &bins);

	double ext = 0.0;
	for (int k = 0; k < 3; k++)
		ext = fmax(ext, in->box.hi[k] - in->box.lo[k]);
	double as = ext > 0.0 && isfinite(1.0 / ext) ? 1.0 / ext : 1.0;
	int best_axis = -1;
	size_t best_split = 0;
	double best_cost = INFINITY;
	for (int k = 0; k < 3; k++) {
		if (!use[k])
			continue;
		double costs[NBINS];
#ifdef BVH_BUILD_AVX2
		if (simd)
			sweep_avx2(bins.b[k], bins.n[k], nb, as, costs);
		else
#endif
			sweep(bins.b[k], bins.n[k], nb, as, costs);
		for (int i = 1; i < nb; i++) {
			double cost = costs[i];
			if (cost < best_cost) {
				best_cost = cost;
				best_axis = k;
				best_split = (size_t)i;
			}
		}
	}
	if (best_axis < 0) { /* centroids all equal, or too deep: halve */
		partition(refs, in, -1, 0, 0.0, 0.0, nb, l, r);
		return;
	}
#ifdef BVH_BUILD_AVX2
	if (simd) {
		/* the sides' boxes are the unions of their bins' (the same
		 * references, min and max exact) */
		bins_union_avx2(bins.b[best_axis], 0, (int)best_split, &l->box);
		bins_union_avx2(bins.b[best_axis], (int)best_split, nb, &r->box);
		partition_avx2(refs, codes, in, best_axis, best_split, l, r);
		return;
	}
#endif
	partition(refs, in, best_axis, best_split, in->cbox.lo[best_axis], scale[best_axis], nb,
		  l, r);
}

