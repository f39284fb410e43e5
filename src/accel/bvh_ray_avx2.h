/* The AVX2 tests of one ray: the four children's boxes of a node in one
 * slab test, the four triangles of a leaf in one watertight test, double
 * precision. Compiled for AVX2 function by function (the build has no
 * -march); bvh_build.c picks them at run time when the processor has
 * AVX2. Every operation mirrors accel/bvh_ray_scalar.h /
 * geometry/triangle_wt.h: no fused multiply-add, which would round
 * differently.
 *
 * A header of static inline functions so that every traversal over one
 * ray or over rays one by one (bvh_kernels_avx2.c; a packet traversal's
 * leaves) calls the same code: node_hits for a node, tri_leaf_hits for
 * a triangle leaf of either block kind. Include it only where
 * BVH_HAVE_AVX2 is defined (accel/bvh_kernels.h). */
#ifndef SRT_ACCEL_BVH_RAY_AVX2_H
#define SRT_ACCEL_BVH_RAY_AVX2_H

#include <immintrin.h>

#include "accel/bvh_kernels.h"

#define BVH_TARGET __attribute__((target("avx2")))

BVH_TARGET static inline __m256d load_plane(const struct bvh_node *n, size_t off)
{
	return _mm256_cvtps_pd(_mm_load_ps((const float *)((const char *)n + off)));
}

/* The slab distances of axis a: (plane - origin) / direction. */
#define SLAB(plane, a)                                                  \
	_mm256_mul_pd(_mm256_sub_pd(load_plane(n, r->plane[a]),          \
				    _mm256_set1_pd(r->org[a])),          \
		      _mm256_set1_pd(r->inv[a]))

/* Written out axis by axis: a loop over arrays of vectors is kept in
 * memory by the compiler at -O2, and the node test is the inner loop. */
BVH_TARGET static inline unsigned node_hits(const struct bvh_node *n,
					    const struct bvh_ray *r, double tmax,
					    double tn[BVH_WIDTH])
{
	__m256d nx = SLAB(near_off, 0), ny = SLAB(near_off, 1), nz = SLAB(near_off, 2);
	__m256d fx = SLAB(far_off, 0), fy = SLAB(far_off, 1), fz = SLAB(far_off, 2);
	__m256d t0 = _mm256_max_pd(_mm256_max_pd(nx, ny),
				   _mm256_max_pd(nz, _mm256_set1_pd(r->tmin)));
	__m256d t1 = _mm256_min_pd(_mm256_min_pd(fx, fy), fz);
	t1 = _mm256_min_pd(_mm256_mul_pd(t1, _mm256_set1_pd(BVH_TFAR_SCALE)),
			   _mm256_set1_pd(tmax));
	_mm256_storeu_pd(tn, t0);
	unsigned mask = (unsigned)_mm256_movemask_pd(_mm256_cmp_pd(t0, t1, _CMP_LE_OQ));
	return mask; /* empty lanes never hit (bvh.h) */
}

/* One coordinate row of a block's four triangles as doubles: a float
 * block's widened, exactly (bvh.h). */
BVH_TARGET static inline __m256d tri_row(const void *q, bool single, int vi, int k)
{
	if (single)
		return _mm256_cvtps_pd(_mm_load_ps(((const struct bvh_tri4f *)q)->v[vi][k]));
	return _mm256_load_pd(((const struct bvh_tri4 *)q)->v[vi][k]);
}

/* One vertex of the four triangles, translated and sheared (wt_intersect3). */
#define SHEAR(vi, X, Y, Z)                                                          \
	__m256d Z = _mm256_sub_pd(tri_row(q, single, vi, kz), oz);                  \
	__m256d X = _mm256_sub_pd(_mm256_sub_pd(tri_row(q, single, vi, kx), ox),    \
				  _mm256_mul_pd(sx, Z));                           \
	__m256d Y = _mm256_sub_pd(_mm256_sub_pd(tri_row(q, single, vi, ky), oy),    \
				  _mm256_mul_pd(sy, Z))

/* The block q (a struct bvh_tri4f when single, else a bvh_tri4); single
 * is a constant at each call, so the loads are chosen at compile time. */
BVH_TARGET static inline __attribute__((always_inline)) unsigned
tri4_test(const void *q, bool single, const struct bvh_ray *r, double tmax,
	  double t[BVH_WIDTH], double al[BVH_WIDTH], double be[BVH_WIDTH])
{
	const struct wt_ray *w = &r->wt;
	int kx = w->kx, ky = w->ky, kz = w->kz;
	__m256d ox = _mm256_set1_pd(w->org[kx]), oy = _mm256_set1_pd(w->org[ky]),
		oz = _mm256_set1_pd(w->org[kz]);
	__m256d sx = _mm256_set1_pd(w->sx), sy = _mm256_set1_pd(w->sy),
		sz = _mm256_set1_pd(w->sz);
	SHEAR(0, ax, ay, az);
	SHEAR(1, bx, by, bz);
	SHEAR(2, cx, cy, cz);
	__m256d u = _mm256_sub_pd(_mm256_mul_pd(cx, by), _mm256_mul_pd(cy, bx));
	__m256d v = _mm256_sub_pd(_mm256_mul_pd(ax, cy), _mm256_mul_pd(ay, cx));
	__m256d ww = _mm256_sub_pd(_mm256_mul_pd(bx, ay), _mm256_mul_pd(by, ax));
	__m256d zero = _mm256_setzero_pd();
	__m256d neg = _mm256_or_pd(_mm256_or_pd(_mm256_cmp_pd(u, zero, _CMP_LT_OQ),
						_mm256_cmp_pd(v, zero, _CMP_LT_OQ)),
				   _mm256_cmp_pd(ww, zero, _CMP_LT_OQ));
	__m256d pos = _mm256_or_pd(_mm256_or_pd(_mm256_cmp_pd(u, zero, _CMP_GT_OQ),
						_mm256_cmp_pd(v, zero, _CMP_GT_OQ)),
				   _mm256_cmp_pd(ww, zero, _CMP_GT_OQ));
	__m256d det = _mm256_add_pd(_mm256_add_pd(u, v), ww);
	/* lanes that fail the edge test (or are NaN padding) end here */
	__m256d ok = _mm256_andnot_pd(_mm256_and_pd(neg, pos),
				      _mm256_cmp_pd(det, zero, _CMP_NEQ_OQ));
	if (!_mm256_movemask_pd(ok))
		return 0;
	__m256d inv = _mm256_div_pd(_mm256_set1_pd(1.0), det);
	__m256d b0 = _mm256_mul_pd(u, inv), b1 = _mm256_mul_pd(v, inv),
		b2 = _mm256_mul_pd(ww, inv);
	__m256d tt = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(b0, _mm256_mul_pd(sz, az)),
						 _mm256_mul_pd(b1, _mm256_mul_pd(sz, bz))),
				   _mm256_mul_pd(b2, _mm256_mul_pd(sz, cz)));
	ok = _mm256_and_pd(ok, _mm256_and_pd(_mm256_cmp_pd(tt, _mm256_set1_pd(r->tmin),
							   _CMP_GT_OQ),
					     _mm256_cmp_pd(tt, _mm256_set1_pd(tmax), _CMP_LT_OQ)));
	unsigned mask = (unsigned)_mm256_movemask_pd(ok);
	if (mask) {
		_mm256_storeu_pd(t, tt);
		_mm256_storeu_pd(al, b1);
		_mm256_storeu_pd(be, b2);
	}
	return mask;
}

#undef SHEAR
#undef SLAB

/* The triangle leaf ref (BVH_LEAF without BVH_GENERIC) against one ray
 * over (tmin, tmax): the mask of the lanes hit, their t and barycentrics
 * in t, al, be, and the block's object and prim arrays in *object, *prim. */
BVH_TARGET static inline __attribute__((always_inline)) unsigned
tri_leaf_hits(const struct bvh *b, uint32_t ref, const struct bvh_ray *r, double tmax,
	      double t[BVH_WIDTH], double al[BVH_WIDTH], double be[BVH_WIDTH],
	      const uint32_t **object, const uint32_t **prim)
{
	if (ref & BVH_FLOAT) {
		const struct bvh_tri4f *q = &b->trisf[ref & BVH_INDEX_MAX];
		*object = q->object;
		*prim = q->prim;
		return tri4_test(q, true, r, tmax, t, al, be);
	}
	const struct bvh_tri4 *q = &b->tris[ref & BVH_INDEX_MAX];
	*object = q->object;
	*prim = q->prim;
	return tri4_test(q, false, r, tmax, t, al, be);
}

#endif
