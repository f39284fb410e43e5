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
 * finite. The same bounds make t0 lie below the exact entry distance
 * (the double's 1/d is within 2^-53 of the real one), so below the t of
 * every hit inside the box, whose own rounding is far under 2^-20
 * (packet_keep drops rays by it). Returns 8 bits a child; t0out (may be
 * NULL) the entry bounds. */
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
					       unsigned cm[BVH_WIDTH], double order[BVH_WIDTH],
					       float t0[BVH_WIDTH][BVH_PACKET_MAX])
{
	int f = __builtin_ctz(m), fg = f / 4;
	const struct bvh_ray *r = &br[f];
	if (ps->float_ok) {
		for (int k = 0; k < BVH_WIDTH; k++)
			cm[k] = 0;
		for (int g = 0; g < BVH_PACKET_MAX / 8; g++) {
			unsigned gm = m >> (8 * g) & 255u;
			float tg[BVH_WIDTH][8];
			if (!gm) { /* no ray of the group: nothing to drop later */
				for (int k = 0; k < BVH_WIDTH; k++)
					_mm256_storeu_ps(t0[k] + 8 * g, _mm256_set1_ps(-INFINITY));
				continue;
			}
			unsigned h = packet_group_hits_float(n, r->near_off, r->far_off, ps, g, tg) &
				     (0x01010101u * gm);
			for (int k = 0; k < BVH_WIDTH; k++) {
				cm[k] |= (h >> (8 * k) & 255u) << (8 * g);
				_mm256_storeu_ps(t0[k] + 8 * g, _mm256_loadu_ps(tg[k]));
			}
		}
		for (int k = 0; k < BVH_WIDTH; k++)
			order[k] = t0[k][f];
		return;
	}
	(void)t0;
	_Alignas(32) double nearp[3][BVH_WIDTH], farp[3][BVH_WIDTH];
	for (int a = 0; a < 3; a++) {
		_mm256_store_pd(nearp[a], load_plane(n, r->near_off[a]));
		_mm256_store_pd(farp[a], load_plane(n, r->far_off[a]));
	}
	double tn[BVH_WIDTH][4];
	unsigned h = packet_group_hits(nearp, farp, ps, fg, tn) & (0x1111u * (m >> (4 * fg) & 15u));
	for (int k = 0; k < BVH_WIDTH; k++) {
		order[k] = tn[k][f % 4];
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

/* The rays whose bound still admits a hit at or beyond the lower bounds
 * t0 (a child's, from packet_group_hits_float): t0 <= tmax, rounded up. */
BVH_TARGET static inline unsigned packet_keep(const float t0[BVH_PACKET_MAX],
					      const struct bvh_packet_state *ps)
{
	unsigned lo = (unsigned)_mm256_movemask_ps(_mm256_cmp_ps(
		_mm256_loadu_ps(t0), _mm256_load_ps(ps->ftmax), _CMP_LE_OQ));
	unsigned hi = (unsigned)_mm256_movemask_ps(_mm256_cmp_ps(
		_mm256_loadu_ps(t0 + 8), _mm256_load_ps(ps->ftmax + 8), _CMP_LE_OQ));
	return lo | hi << 8;
}
#define BVH_PACKET_KEEP packet_keep

/* The single-precision rays of packet_group_hits_float from the double
 * ones, four lanes at a time: the origin moved out by |o| 2^-23 + 2^-140
 * (more than half a float's ulp at o) and rounded to nearest, so at or
 * above o (or below), towards each plane as the bounds there need; 1/d
 * to nearest; tmin down and tmax up the same way. float_ok as
 * bvh_packet_setup says: every active lane's origin and 1/d within 2^100,
 * 1/d above 2^-100, tmin >= 0 (rays must share signs too). */
BVH_TARGET void bvh_packet_float_setup_avx2(struct bvh_packet_state *ps, unsigned active,
					    int first, int lanes)
{
	const __m256d abs = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7fffffffffffffffLL));
	const __m256d ulp = _mm256_set1_pd(0x1p-23), floor_ = _mm256_set1_pd(0x1p-140);
	const __m256d big = _mm256_set1_pd(0x1p100), small = _mm256_set1_pd(0x1p-100);
	bool ok = ps->same_signs;
	for (int g = 0; g < lanes / 4; g++) {
		unsigned gm = active >> (4 * g) & 15u;
		__m256d good = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
		for (int a = 0; a < 3; a++) {
			__m256d o = _mm256_load_pd(ps->org[a] + 4 * g);
			__m256d inv = _mm256_load_pd(ps->inv[a] + 4 * g);
			__m256d ao = _mm256_and_pd(o, abs), ai = _mm256_and_pd(inv, abs);
			__m256d off = _mm256_add_pd(_mm256_mul_pd(ao, ulp), floor_);
			__m128 above = _mm256_cvtpd_ps(_mm256_add_pd(o, off));
			__m128 below = _mm256_cvtpd_ps(_mm256_sub_pd(o, off));
			/* inv >= 0: the near planes are the lo ones, the origin goes up */
			bool up = !signbit(ps->inv[a][first]);
			_mm_store_ps(ps->fo_near[a] + 4 * g, up ? above : below);
			_mm_store_ps(ps->fo_far[a] + 4 * g, up ? below : above);
			_mm_store_ps(ps->finv[a] + 4 * g, _mm256_cvtpd_ps(inv));
			good = _mm256_and_pd(good, _mm256_cmp_pd(ao, big, _CMP_LE_OQ));
			good = _mm256_and_pd(good, _mm256_cmp_pd(ai, big, _CMP_LE_OQ));
			good = _mm256_and_pd(good, _mm256_cmp_pd(ai, small, _CMP_GE_OQ));
		}
		__m256d tmin = _mm256_load_pd(ps->tmin + 4 * g), tmax = _mm256_load_pd(ps->tmax + 4 * g);
		good = _mm256_and_pd(good, _mm256_cmp_pd(tmin, _mm256_setzero_pd(), _CMP_GE_OQ));
		_mm_store_ps(ps->ftmin + 4 * g,
			     _mm256_cvtpd_ps(_mm256_sub_pd(
				     tmin, _mm256_add_pd(_mm256_mul_pd(_mm256_and_pd(tmin, abs), ulp),
							 floor_))));
		_mm_store_ps(ps->ftmax + 4 * g,
			     _mm256_cvtpd_ps(_mm256_add_pd(
				     tmax, _mm256_add_pd(_mm256_mul_pd(_mm256_and_pd(tmax, abs), ulp),
							 floor_))));
		if (((unsigned)_mm256_movemask_pd(good) & gm) != gm)
			ok = false;
	}
	for (int i = lanes; i < BVH_PACKET_MAX; i++) /* read by packet_keep, masked */
		ps->ftmax[i] = 0.0f;
	ps->float_ok = ok;
}

#define BVH_FN(name) name##_avx2
#include "accel/bvh_traverse.h"
#include "accel/bvh_packet_traverse.h"

#else
/* ISO C wants something in a translation unit */
typedef int bvh_kernels_avx2_empty;
#endif
