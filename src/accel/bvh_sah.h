/* The pieces the BVH build shares between its files: primitive boxes,
 * the ranges of the reference array a node covers, the binned-SAH split
 * of a range and the build's threads (accel/bvh_sah.c), and the fill of
 * the references (accel/bvh_refs.c). */
#ifndef SRT_ACCEL_BVH_SAH_H
#define SRT_ACCEL_BVH_SAH_H

#include <float.h>
#include <math.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

/* Four lanes, the last unused, so that one AVX2 register holds a corner. */
struct box {
	_Alignas(32) double lo[4], hi[4];
};

/* A primitive while building: its box in single precision, rounded
 * outwards from the primitive's own bounds, and who it is in the spare
 * lanes (object's bits in lo[3], prim's in hi[3]: below 2^28, so as floats
 * small positive numbers, never NaN). 32 bytes, two SSE loads widened to
 * double: half the memory the binning and partition of double boxes
 * stream through (they were 35% of the dragon's build). The boxes of
 * ranges and nodes are unions of these, so they stay conservative; and a
 * node's box is rounded to float anyway (bvh.h). The alignment is the
 * first member's alone: written on the declaration of both arrays it
 * put hi 32 bytes after lo and made the reference 64 bytes, half of
 * them padding. */
struct bref {
	_Alignas(32) float lo[4];
	float hi[4];
};

_Static_assert(sizeof(struct bref) == 32, "a reference is one AVX register");

static inline uint32_t ref_object(const struct bref *r)
{
	uint32_t u;
	memcpy(&u, &r->lo[3], sizeof u);
	return u;
}

/* Bit 31 of the prim lane: a triangle whose nine coordinates are all
 * floats exactly (bvh_float_exact), so that a leaf's kind of block is
 * known before its vertices are read again. It only turns the lane's
 * small float negative, still not NaN. */
#define REF_EXACT 0x80000000u

static inline uint32_t ref_prim(const struct bref *r)
{
	uint32_t u;
	memcpy(&u, &r->hi[3], sizeof u);
	return u & ~REF_EXACT;
}

static inline bool ref_exact(const struct bref *r)
{
	uint32_t u;
	memcpy(&u, &r->hi[3], sizeof u);
	return u & REF_EXACT;
}

static inline void ref_mark_exact(struct bref *r)
{
	uint32_t u;
	memcpy(&u, &r->hi[3], sizeof u);
	u |= REF_EXACT;
	memcpy(&r->hi[3], &u, sizeof u);
}

/* The float next to a finite f towards -inf (f > -FLT_MAX) or +inf
 * (f < FLT_MAX): nextafterf by the bits (IEEE 754 orders a sign's
 * floats as their bit patterns), inline. */
static inline float float_prev(float f)
{
	if (f == 0.0f)
		return -FLT_TRUE_MIN;
	uint32_t u;
	memcpy(&u, &f, sizeof u);
	u = f > 0.0f ? u - 1 : u + 1;
	memcpy(&f, &u, sizeof f);
	return f;
}

static inline float float_next(float f)
{
	return -float_prev(-f);
}

/* The float at or below x (-inf below float's range), and at or above. */
static inline float float_down(double x)
{
	if (!(x >= -FLT_MAX))
		return -INFINITY;
	if (x >= FLT_MAX)
		return FLT_MAX;
	float f = (float)x;
	return (double)f > x ? float_prev(f) : f;
}

static inline float float_up(double x)
{
	if (!(x <= FLT_MAX))
		return INFINITY;
	if (x <= -FLT_MAX)
		return -FLT_MAX;
	float f = (float)x;
	return (double)f < x ? float_next(f) : f;
}

#if (defined(__x86_64__) || defined(__i386__)) && defined(__GNUC__)
#include <immintrin.h>

/* float_down of each of four lanes, by the same steps: the nearest float
 * (of x clamped to float's finite range), one float lower where it came
 * out above x (one unit off the bits, towards -inf; a zero goes to
 * -FLT_TRUE_MIN), -inf below -FLT_MAX and for NaN. */
__attribute__((target("avx2"))) static inline __m128 float_down_avx2(__m256d x)
{
	__m256d top = _mm256_set1_pd(FLT_MAX), bottom = _mm256_set1_pd(-FLT_MAX);
	__m256d xc = _mm256_min_pd(_mm256_max_pd(x, bottom), top);
	__m128 f = _mm256_cvtpd_ps(xc);
	/* the 64-bit masks' low halves, as four 32-bit ones */
	__m256i odd = _mm256_setr_epi32(0, 2, 4, 6, 1, 3, 5, 7);
	__m128i above = _mm256_castsi256_si128(_mm256_permutevar8x32_epi32(
		_mm256_castpd_si256(_mm256_cmp_pd(_mm256_cvtps_pd(f), xc, _CMP_GT_OQ)), odd));
	__m128i below = _mm256_castsi256_si128(_mm256_permutevar8x32_epi32(
		_mm256_castpd_si256(_mm256_cmp_pd(x, bottom, _CMP_NGE_UQ)), odd));
	__m128i u = _mm_castps_si128(f);
	/* towards -inf: the bits less one for a positive float, more one
	 * for a negative */
	__m128i step = _mm_sub_epi32(_mm_and_si128(_mm_srai_epi32(u, 31), _mm_set1_epi32(2)),
				     _mm_set1_epi32(1));
	__m128i prev = _mm_add_epi32(u, step);
	__m128i zero = _mm_castps_si128(_mm_cmpeq_ps(f, _mm_setzero_ps()));
	prev = _mm_blendv_epi8(prev, _mm_set1_epi32((int)0x80000001u), zero); /* -FLT_TRUE_MIN */
	u = _mm_blendv_epi8(u, prev, above);
	u = _mm_blendv_epi8(u, _mm_castps_si128(_mm_set1_ps(-INFINITY)), below);
	return _mm_castsi128_ps(u);
}

/* float_up of each lane: -float_down(-x), as float_up is. */
__attribute__((target("avx2"))) static inline __m128 float_up_avx2(__m256d x)
{
	__m256d flip = _mm256_set1_pd(-0.0);
	return _mm_xor_ps(float_down_avx2(_mm256_xor_pd(x, flip)), _mm_set1_ps(-0.0f));
}
#endif

/* The reference of primitive prim of object, its box b rounded outwards. */
static inline void ref_set(struct bref *r, const double lo[3], const double hi[3],
			   uint32_t object, uint32_t prim)
{
	for (int k = 0; k < 3; k++) {
		r->lo[k] = float_down(lo[k]);
		r->hi[k] = float_up(hi[k]);
	}
	memcpy(&r->lo[3], &object, sizeof object);
	memcpy(&r->hi[3], &prim, sizeof prim);
}

struct range {
	size_t begin, end;
	struct box box;  /* of the primitives */
	struct box cbox; /* of their centroids */
	int depth;
};

static inline struct box box_empty(void)
{
	return (struct box){{INFINITY, INFINITY, INFINITY, INFINITY},
			    {-INFINITY, -INFINITY, -INFINITY, -INFINITY}};
}

static inline void box_grow_point(struct box *b, const double p[3])
{
	for (int k = 0; k < 3; k++) {
		b->lo[k] = p[k] < b->lo[k] ? p[k] : b->lo[k];
		b->hi[k] = p[k] > b->hi[k] ? p[k] : b->hi[k];
	}
}

static inline void box_grow_box(struct box *b, const struct box *o)
{
	for (int k = 0; k < 4; k++) { /* four lanes: the compiler may pair them */
		b->lo[k] = o->lo[k] < b->lo[k] ? o->lo[k] : b->lo[k];
		b->hi[k] = o->hi[k] > b->hi[k] ? o->hi[k] : b->hi[k];
	}
}

/* A reference's box in double (exactly; the fourth lanes meaningless). */
static inline struct box ref_box(const struct bref *r)
{
	struct box b;
	for (int k = 0; k < 4; k++) {
		b.lo[k] = r->lo[k];
		b.hi[k] = r->hi[k];
	}
	return b;
}

static inline void centroid(const struct box *b, double c[3])
{
	for (int k = 0; k < 3; k++)
		c[k] = 0.5 * b->lo[k] + 0.5 * b->hi[k]; /* no overflow near 1e150 */
}

/* Half the surface area, extents scaled by s (so that the SAH sums stay
 * finite for boxes near SRT_MAX_COORD). */
static inline double half_area(const struct box *b, double s)
{
	double dx = (b->hi[0] - b->lo[0]) * s, dy = (b->hi[1] - b->lo[1]) * s,
	       dz = (b->hi[2] - b->lo[2]) * s;
	if (!(dx >= 0.0)) /* an empty box */
		return 0.0;
	return dx * dy + dy * dz + dz * dx;
}

/* Splits in (more than one primitive) into two non-empty ranges l and r,
 * reordering refs[in->begin .. in->end); simd picks the AVX2 binning and
 * partition, which give the same split as the portable code, and use
 * codes[0 .. in->end - in->begin) as scratch (the bins of each
 * reference); a big range is binned on up to threads threads, the same
 * split. */
void sah_split(struct bref *refs, uint32_t *codes, bool simd, int threads,
	       const struct range *in, struct range *l, struct range *r);

/* Threads a build runs at most at once: the root's subtrees, and the
 * fill of the references over the processors. */
#define BVH_THREADS_MAX 16

/* Runs fn on each of the n items (elem bytes apart from items), on up to
 * threads threads, this one among them, each taking the next item not yet
 * taken; returns when all are done. Which thread runs an item never
 * changes what it makes. */
void bvh_run_all(void *(*fn)(void *), void *items, size_t elem, int n, int threads);

struct shape;
/* The references of the n primitives of shapes[0 .. nshapes) into refs,
 * in parts (at most BVH_THREADS_MAX) on up to threads threads (accel/bvh_refs.c),
 * all->box and all->cbox grown by their boxes and centroids; simd: the
 * AVX2 fill of meshes, the same references. */
void bvh_refs_fill(const struct shape *shapes, size_t nshapes, struct bref *refs, size_t n,
		   int parts, int threads, bool simd, struct range *all);

#endif
