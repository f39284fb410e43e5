/* The AVX2 kernels: the four children's boxes in one slab test, the four
 * triangles of a leaf in one watertight test, double precision. Compiled
 * for AVX2 function by function (the build has no -march); bvh_build.c
 * picks them at run time when the processor has AVX2. Every operation
 * mirrors bvh_kernels_scalar.c / geometry/triangle_wt.h: no fused
 * multiply-add, which would round differently. */
#include "accel/bvh_kernels.h"

#ifdef BVH_HAVE_AVX2
#include <immintrin.h>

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

/* One vertex of the four triangles, translated and sheared (wt_intersect3). */
#define SHEAR(vi, X, Y, Z)                                                          \
	__m256d Z = _mm256_sub_pd(_mm256_load_pd(q->v[vi][kz]), oz);                \
	__m256d X = _mm256_sub_pd(_mm256_sub_pd(_mm256_load_pd(q->v[vi][kx]), ox),  \
				  _mm256_mul_pd(sx, Z));                           \
	__m256d Y = _mm256_sub_pd(_mm256_sub_pd(_mm256_load_pd(q->v[vi][ky]), oy),  \
				  _mm256_mul_pd(sy, Z))

BVH_TARGET static inline unsigned tri4_hits(const struct bvh_tri4 *q,
					    const struct bvh_ray *r, double tmax,
					    double t[BVH_WIDTH], double al[BVH_WIDTH],
					    double be[BVH_WIDTH])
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

/* The packet's box test (accel/bvh_packet_traverse.h) when all its rays
 * share their directions' signs: four rays at once against each child,
 * lane by lane the operations of node_hits above, so the masks are the
 * single-ray test's. One group of four rays: the bit masks of its rays
 * that hit each child, in 4 bits a child; t0 the entry distances. */
BVH_TARGET static inline __attribute__((always_inline)) unsigned
packet_group_hits(double nearp[3][BVH_WIDTH], double farp[3][BVH_WIDTH],
		  const struct bvh_packet_state *ps, int g, double t0out[BVH_WIDTH][4])
{
	__m256d ox = _mm256_load_pd(ps->org[0] + 4 * g), oy = _mm256_load_pd(ps->org[1] + 4 * g),
		oz = _mm256_load_pd(ps->org[2] + 4 * g);
	__m256d ix = _mm256_load_pd(ps->inv[0] + 4 * g), iy = _mm256_load_pd(ps->inv[1] + 4 * g),
		iz = _mm256_load_pd(ps->inv[2] + 4 * g);
	__m256d tmin = _mm256_load_pd(ps->tmin + 4 * g), tmax = _mm256_load_pd(ps->tmax + 4 * g);
	const __m256d scale = _mm256_set1_pd(BVH_TFAR_SCALE);
	unsigned out = 0;
	for (int k = 0; k < BVH_WIDTH; k++) {
		__m256d t0 = _mm256_max_pd(
			_mm256_max_pd(
				_mm256_mul_pd(_mm256_sub_pd(_mm256_broadcast_sd(&nearp[0][k]), ox), ix),
				_mm256_mul_pd(_mm256_sub_pd(_mm256_broadcast_sd(&nearp[1][k]), oy), iy)),
			_mm256_max_pd(
				_mm256_mul_pd(_mm256_sub_pd(_mm256_broadcast_sd(&nearp[2][k]), oz), iz),
				tmin));
		__m256d t1 = _mm256_min_pd(
			_mm256_min_pd(
				_mm256_mul_pd(_mm256_sub_pd(_mm256_broadcast_sd(&farp[0][k]), ox), ix),
				_mm256_mul_pd(_mm256_sub_pd(_mm256_broadcast_sd(&farp[1][k]), oy), iy)),
			_mm256_mul_pd(_mm256_sub_pd(_mm256_broadcast_sd(&farp[2][k]), oz), iz));
		t1 = _mm256_min_pd(_mm256_mul_pd(t1, scale), tmax);
		out |= (unsigned)_mm256_movemask_pd(_mm256_cmp_pd(t0, t1, _CMP_LE_OQ)) << (4 * k);
		if (t0out)
			_mm256_storeu_pd(t0out[k], t0);
	}
	return out;
}

/* cm[k]: the rays of m that hit child k; order: the first ray's entry
 * distances. The group of the first ray first, for its distances. */
BVH_TARGET static inline void packet_node_simd(const struct bvh_node *n,
					       const struct bvh_ray *br,
					       const struct bvh_packet_state *ps, unsigned m,
					       unsigned cm[BVH_WIDTH], double order[BVH_WIDTH])
{
	int f = __builtin_ctz(m), fg = f / 4;
	const struct bvh_ray *r = &br[f];
	_Alignas(32) double nearp[3][BVH_WIDTH], farp[3][BVH_WIDTH];
	for (int a = 0; a < 3; a++) {
		_mm256_store_pd(nearp[a], load_plane(n, r->near_off[a]));
		_mm256_store_pd(farp[a], load_plane(n, r->far_off[a]));
	}
	double t0[BVH_WIDTH][4];
	unsigned h = packet_group_hits(nearp, farp, ps, fg, t0) & (0x1111u * (m >> (4 * fg) & 15u));
	for (int k = 0; k < BVH_WIDTH; k++) {
		order[k] = t0[k][f % 4];
		cm[k] = (h >> (4 * k) & 15u) << (4 * fg);
	}
	for (int g = fg + 1; g < BVH_PACKET_MAX / 4; g++) {
		unsigned gm = m >> (4 * g) & 15u;
		if (!gm)
			continue;
		h = packet_group_hits(nearp, farp, ps, g, NULL) & (0x1111u * gm);
		for (int k = 0; k < BVH_WIDTH; k++)
			cm[k] |= (h >> (4 * k) & 15u) << (4 * g);
	}
}
#define BVH_PACKET_NODE_SIMD packet_node_simd

#define BVH_FN(name) name##_avx2
#include "accel/bvh_traverse.h"
#include "accel/bvh_packet_traverse.h"

#else
/* ISO C wants something in a translation unit */
typedef int bvh_kernels_avx2_empty;
#endif
