/* The BVH build's references (accel/bvh_sah.h's struct bref): one a
 * primitive, its box rounded outwards to floats, its triangle marked when
 * its corners are floats exactly, and the bounds of their boxes and
 * centroids; the array filled in parts on the build's threads, the same
 * references whichever thread fills a part. */

#include "accel/bvh.h"
#include "accel/bvh_sah.h"

#if defined(__x86_64__) && defined(__GNUC__)
#include <emmintrin.h>
#endif
#if (defined(__x86_64__) || defined(__i386__)) && defined(__GNUC__)
#define BVH_FILL_AVX2 1 /* bvh_sah.h's float_down_avx2 and float_up_avx2 */
#endif

struct fill {
	const struct shape *shapes;
	size_t nshapes;
	struct bref *refs;
	size_t begin, end;
	struct box box, cbox;
	bool simd;
};

#ifdef BVH_FILL_AVX2
/* A vertex as the lanes x, y, z, 0. */
__attribute__((target("avx2"))) static inline __m256d vertex_avx2(const struct vec3 *v)
{
	return _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(&v->x)),
				    _mm_load_sd(&v->z), 1);
}

/* The references of triangles first .. last - 1 of mesh shape object,
 * at refs + at: fill_run's loop with the corners four lanes at a time.
 * The same references: the box is shape_prim_bounds' (min and max from
 * +-inf, the corner first, as its grow), rounded by float_down_avx2 and
 * float_up_avx2; the mark is triangle_exact's round trip; the bounds
 * grown as fill_run grows them. */
__attribute__((target("avx2"))) static void fill_mesh_avx2(struct fill *f, uint32_t object,
							  size_t first, size_t last,
							  size_t at)
{
	const struct mesh *m = f->shapes[object].w.mesh;
	__m256d inf = _mm256_set1_pd(INFINITY), ninf = _mm256_set1_pd(-INFINITY);
	__m256d half = _mm256_set1_pd(0.5);
	__m256d blo = _mm256_load_pd(f->box.lo), bhi = _mm256_load_pd(f->box.hi);
	__m256d clo = _mm256_load_pd(f->cbox.lo), chi = _mm256_load_pd(f->cbox.hi);
	__m128 objf = _mm_castsi128_ps(_mm_set1_epi32((int)object));
	for (size_t p = first; p < last; p++) {
		const uint32_t *t = m->tri[p];
		__m256d v0 = vertex_avx2(&m->pos[t[0]]), v1 = vertex_avx2(&m->pos[t[1]]),
			v2 = vertex_avx2(&m->pos[t[2]]);
		__m256d lo = _mm256_min_pd(v2, _mm256_min_pd(v1, _mm256_min_pd(v0, inf)));
		__m256d hi = _mm256_max_pd(v2, _mm256_max_pd(v1, _mm256_max_pd(v0, ninf)));
		__m256d same = _mm256_and_pd(
			_mm256_and_pd(_mm256_cmp_pd(_mm256_cvtps_pd(_mm256_cvtpd_ps(v0)), v0, _CMP_EQ_OQ),
				      _mm256_cmp_pd(_mm256_cvtps_pd(_mm256_cvtpd_ps(v1)), v1, _CMP_EQ_OQ)),
			_mm256_cmp_pd(_mm256_cvtps_pd(_mm256_cvtpd_ps(v2)), v2, _CMP_EQ_OQ));
		uint32_t prim = (uint32_t)p | (_mm256_movemask_pd(same) == 15 ? REF_EXACT : 0);
		/* lane 3 of each corner: object and prim (bvh_sah.h) */
		__m128 flo = _mm_blend_ps(float_down_avx2(lo), objf, 8);
		__m128 fhi = _mm_blend_ps(float_up_avx2(hi),
					 _mm_castsi128_ps(_mm_set1_epi32((int)prim)), 8);
		struct bref *r = &f->refs[at++];
		_mm_store_ps(r->lo, flo);
		_mm_store_ps(r->hi, fhi);
		__m256d dlo = _mm256_cvtps_pd(flo), dhi = _mm256_cvtps_pd(fhi);
		blo = _mm256_min_pd(dlo, blo);
		bhi = _mm256_max_pd(dhi, bhi);
		__m256d c = _mm256_add_pd(_mm256_mul_pd(half, dlo), _mm256_mul_pd(half, dhi));
		clo = _mm256_min_pd(c, clo);
		chi = _mm256_max_pd(c, chi);
	}
	_mm256_store_pd(f->box.lo, blo);
	_mm256_store_pd(f->box.hi, bhi);
	/* box_grow_point leaves the centroids' fourth lane alone */
	_mm256_store_pd(f->cbox.lo, _mm256_blend_pd(clo, _mm256_load_pd(f->cbox.lo), 8));
	_mm256_store_pd(f->cbox.hi, _mm256_blend_pd(chi, _mm256_load_pd(f->cbox.hi), 8));
}
#endif

/* Are the nine coordinates of triangle prim floats exactly? What
 * leaf_corners finds of each triangle of a leaf. On x86-64 by the round
 * trip through float in SSE2 registers, two coordinates at a time (the
 * same answer as bvh_float_exact's bits, NaN not equal to itself; a
 * fifth of the cost; bvh.h says why not written as plain casts). */
static bool triangle_exact(const struct shape *sh, uint32_t prim)
{
	struct vec3 p[3];
	shape_triangle(sh, prim, p);
#if defined(__x86_64__) && defined(__GNUC__)
	__m128d a = _mm_setr_pd(p[0].x, p[0].y), b = _mm_setr_pd(p[0].z, p[1].x),
		c = _mm_setr_pd(p[1].y, p[1].z), d = _mm_setr_pd(p[2].x, p[2].y),
		e = _mm_set1_pd(p[2].z);
	__m128d same = _mm_cmpeq_pd(_mm_cvtps_pd(_mm_cvtpd_ps(a)), a);
	same = _mm_and_pd(same, _mm_cmpeq_pd(_mm_cvtps_pd(_mm_cvtpd_ps(b)), b));
	same = _mm_and_pd(same, _mm_cmpeq_pd(_mm_cvtps_pd(_mm_cvtpd_ps(c)), c));
	same = _mm_and_pd(same, _mm_cmpeq_pd(_mm_cvtps_pd(_mm_cvtpd_ps(d)), d));
	same = _mm_and_pd(same, _mm_cmpeq_pd(_mm_cvtps_pd(_mm_cvtpd_ps(e)), e));
	return _mm_movemask_pd(same) == 3;
#else
	bool exact = true;
	for (int k = 0; k < 3; k++)
		exact &= bvh_float_exact(p[k].x) & bvh_float_exact(p[k].y) &
			 bvh_float_exact(p[k].z);
	return exact;
#endif
}

static void *fill_run(void *arg)
{
	struct fill *f = arg;
	/* the shape and primitive of refs[begin] */
	size_t i = 0, first = 0;
	while (i < f->nshapes && first + shape_prim_count(&f->shapes[i]) <= f->begin)
		first += shape_prim_count(&f->shapes[i++]);
	double c[3];
	for (size_t at = f->begin; at < f->end; i++, first = at) {
		size_t k = shape_prim_count(&f->shapes[i]);
		bool tri = shape_has_triangles(&f->shapes[i]);
#ifdef BVH_FILL_AVX2
		if (f->simd && f->shapes[i].kind == SHAPE_MESH) {
			size_t p = at - first, last = k < p + (f->end - at) ? k : p + (f->end - at);
			fill_mesh_avx2(f, (uint32_t)i, p, last, at);
			at += last - p;
			continue;
		}
#endif
		for (size_t p = at - first; p < k && at < f->end; p++) {
			struct bref *r = &f->refs[at++];
			double lo[3], hi[3];
			shape_prim_bounds(&f->shapes[i], (uint32_t)p, lo, hi);
			ref_set(r, lo, hi, (uint32_t)i, (uint32_t)p);
			if (tri && triangle_exact(&f->shapes[i], (uint32_t)p))
				ref_mark_exact(r);
			struct box b = ref_box(r);
			centroid(&b, c);
			box_grow_box(&f->box, &b);
			box_grow_point(&f->cbox, c);
		}
	}
	return NULL;
}

void bvh_refs_fill(const struct shape *shapes, size_t nshapes, struct bref *refs, size_t n,
		   int parts, int threads, bool simd, struct range *all)
{
	struct fill fill[BVH_THREADS_MAX];
	if (parts < 1)
		parts = 1;
	if (parts > BVH_THREADS_MAX)
		parts = BVH_THREADS_MAX;
	for (int k = 0; k < parts; k++)
		fill[k] = (struct fill){.shapes = shapes,
					.nshapes = nshapes,
					.refs = refs,
					.begin = n * (size_t)k / (size_t)parts,
					.end = n * (size_t)(k + 1) / (size_t)parts,
					.box = box_empty(),
					.cbox = box_empty(),
					.simd = simd};
	bvh_run_all(fill_run, fill, sizeof *fill, parts, threads);
	for (int k = 0; k < parts; k++) {
		box_grow_box(&all->box, &fill[k].box);
		box_grow_box(&all->cbox, &fill[k].cbox);
	}
}
