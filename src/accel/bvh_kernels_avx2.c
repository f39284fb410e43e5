/* The AVX2 traversals: accel/bvh_traverse.h over the tests of
 * accel/bvh_ray_avx2.h. */
#include "accel/bvh_kernels.h"

#ifdef BVH_HAVE_AVX2
#include "accel/bvh_ray_avx2.h"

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

/* The box test in single precision, eight rays at once, conservative:
 * it passes every box the double test (node_hits) passes, so the packet
 * meets every primitive it would, and the exact leaf tests decide as
 * before (bvh_packet_traverse.h). Why, for a near plane N of an axis
 * with 1/direction inv > 0 (the other cases mirror it):
 *  - the double test's d = fl(fl(N - o) inv) is R (1 + e), |e| <= 2^-52,
 *    R = (N - o) inv exactly;
 *  - here the origin is o' >= o (rounded up: fo_near), so R' = (N - o')
 *    inv <= R, and R - R' >= 0 gives d >= R' - |R'| 2^-52 whatever the
 *    signs;
 *  - f = fl(fl(N - o') fl(inv)) is R' (1 + r), |r| <= (1 + 2^-24)^3 - 1
 *    (three roundings to nearest in the normal range, which the ranges
 *    of float_ok keep the operands in), so R' >= f - |f| 2^-22.3 and
 *    d >= f - |f| 2^-22.2;
 *  - lower(f) = min(f (1 - 2^-20), f (1 + 2^-20)), rounded, is below
 *    that, and is increasing in f, so it commutes with the max over the
 *    axes: the entry bound t0 <= the double's t0 (tmin rounded down).
 * The far planes the same way upwards, with the double's factor
 * BVH_TFAR_SCALE (1 + 2^-49) inside the margin, 2^-124 added for results
 * in float's subnormal range (absolute error 2^-150 a product), and tmax
 * rounded up: t1 >= the double's t1. So t0 <= t1 whenever the double's
 * t0 <= t1. Infinite planes (empty lanes, huge boxes) give infinities of
 * the same signs as the double test's, never NaN: the operands are
 * finite. Returns 8 bits a child; t0out (may be NULL) the entry bounds. */
BVH_TARGET static inline __attribute__((always_inline)) unsigned
packet_group_hits_float(const struct bvh_node *n, const size_t near_off[3],
			const size_t far_off[3], const struct bvh_packet_state *ps, int g,
			float t0out[BVH_WIDTH][8])
{
	const float *np0 = (const float *)((const char *)n + near_off[0]),
		    *np1 = (const float *)((const char *)n + near_off[1]),
		    *np2 = (const float *)((const char *)n + near_off[2]);
	const float *fp0 = (const float *)((const char *)n + far_off[0]),
		    *fp1 = (const float *)((const char *)n + far_off[1]),
		    *fp2 = (const float *)((const char *)n + far_off[2]);
	__m256 nox = _mm256_load_ps(ps->fo_near[0] + 8 * g),
	       noy = _mm256_load_ps(ps->fo_near[1] + 8 * g),
	       noz = _mm256_load_ps(ps->fo_near[2] + 8 * g);
	__m256 fox = _mm256_load_ps(ps->fo_far[0] + 8 * g),
	       foy = _mm256_load_ps(ps->fo_far[1] + 8 * g),
	       foz = _mm256_load_ps(ps->fo_far[2] + 8 * g);
	__m256 ix = _mm256_load_ps(ps->finv[0] + 8 * g), iy = _mm256_load_ps(ps->finv[1] + 8 * g),
	       iz = _mm256_load_ps(ps->finv[2] + 8 * g);
	__m256 tmin = _mm256_load_ps(ps->ftmin + 8 * g), tmax = _mm256_load_ps(ps->ftmax + 8 * g);
	const __m256 down = _mm256_set1_ps(1.0f - 0x1p-20f), up = _mm256_set1_ps(1.0f + 0x1p-20f),
		     tiny = _mm256_set1_ps(0x1p-124f);
	unsigned out = 0;
	for (int k = 0; k < BVH_WIDTH; k++) {
		__m256 t0 = _mm256_max_ps(
			_mm256_max_ps(_mm256_mul_ps(_mm256_sub_ps(_mm256_broadcast_ss(np0 + k), nox), ix),
				      _mm256_mul_ps(_mm256_sub_ps(_mm256_broadcast_ss(np1 + k), noy), iy)),
			_mm256_mul_ps(_mm256_sub_ps(_mm256_broadcast_ss(np2 + k), noz), iz));
		__m256 t1 = _mm256_min_ps(
			_mm256_min_ps(_mm256_mul_ps(_mm256_sub_ps(_mm256_broadcast_ss(fp0 + k), fox), ix),
				      _mm256_mul_ps(_mm256_sub_ps(_mm256_broadcast_ss(fp1 + k), foy), iy)),
			_mm256_mul_ps(_mm256_sub_ps(_mm256_broadcast_ss(fp2 + k), foz), iz));
		t0 = _mm256_max_ps(_mm256_min_ps(_mm256_mul_ps(t0, down), _mm256_mul_ps(t0, up)), tmin);
		t1 = _mm256_min_ps(
			_mm256_add_ps(_mm256_max_ps(_mm256_mul_ps(t1, down), _mm256_mul_ps(t1, up)), tiny),
			tmax);
		out |= (unsigned)_mm256_movemask_ps(_mm256_cmp_ps(t0, t1, _CMP_LE_OQ)) << (8 * k);
		if (t0out)
			_mm256_storeu_ps(t0out[k], t0);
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
	if (ps->float_ok) {
		float t0f[BVH_WIDTH][8];
		int f8 = f / 8;
		unsigned h = packet_group_hits_float(n, r->near_off, r->far_off, ps, f8, t0f) &
			     (0x01010101u * (m >> (8 * f8) & 255u));
		for (int k = 0; k < BVH_WIDTH; k++) {
			order[k] = t0f[k][f % 8];
			cm[k] = (h >> (8 * k) & 255u) << (8 * f8);
		}
		for (int g = f8 + 1; g < BVH_PACKET_MAX / 8; g++) {
			unsigned gm = m >> (8 * g) & 255u;
			if (!gm)
				continue;
			h = packet_group_hits_float(n, r->near_off, r->far_off, ps, g, NULL) &
			    (0x01010101u * gm);
			for (int k = 0; k < BVH_WIDTH; k++)
				cm[k] |= (h >> (8 * k) & 255u) << (8 * g);
		}
		return;
	}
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
