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
 * (packet_keep drops rays by it). A group of eight rays is loaded once
 * (float_rays_load) for the children of a node (float_child_hits). */
struct float_rays {
	__m256 nox, noy, noz, fox, foy, foz, ix, iy, iz, tmin, tmax;
};

BVH_TARGET static inline __attribute__((always_inline)) struct float_rays
float_rays_load(const struct bvh_packet_state *ps, int g)
{
	return (struct float_rays){
		.nox = _mm256_load_ps(ps->fo_near[0] + 8 * g),
		.noy = _mm256_load_ps(ps->fo_near[1] + 8 * g),
		.noz = _mm256_load_ps(ps->fo_near[2] + 8 * g),
		.fox = _mm256_load_ps(ps->fo_far[0] + 8 * g),
		.foy = _mm256_load_ps(ps->fo_far[1] + 8 * g),
		.foz = _mm256_load_ps(ps->fo_far[2] + 8 * g),
		.ix = _mm256_load_ps(ps->finv[0] + 8 * g),
		.iy = _mm256_load_ps(ps->finv[1] + 8 * g),
		.iz = _mm256_load_ps(ps->finv[2] + 8 * g),
		.tmin = _mm256_load_ps(ps->ftmin + 8 * g),
		.tmax = _mm256_load_ps(ps->ftmax + 8 * g)};
}

/* Child k of the node whose near and far planes start at np and fp:
 * the 8 bits of the rays that may hit it, and their entry bounds in *t0. */
BVH_TARGET static inline __attribute__((always_inline)) unsigned
float_child_hits(const float *const np[3], const float *const fp[3], int k,
		 const struct float_rays *fr, __m256 *t0out)
{
	const __m256 down = _mm256_set1_ps(1.0f - 0x1p-20f), up = _mm256_set1_ps(1.0f + 0x1p-20f),
		     tiny = _mm256_set1_ps(0x1p-124f);
	__m256 t0 = _mm256_max_ps(
		_mm256_max_ps(_mm256_mul_ps(_mm256_sub_ps(_mm256_broadcast_ss(np[0] + k), fr->nox),
					    fr->ix),
			      _mm256_mul_ps(_mm256_sub_ps(_mm256_broadcast_ss(np[1] + k), fr->noy),
					    fr->iy)),
		_mm256_mul_ps(_mm256_sub_ps(_mm256_broadcast_ss(np[2] + k), fr->noz), fr->iz));
	__m256 t1 = _mm256_min_ps(
		_mm256_min_ps(_mm256_mul_ps(_mm256_sub_ps(_mm256_broadcast_ss(fp[0] + k), fr->fox),
					    fr->ix),
			      _mm256_mul_ps(_mm256_sub_ps(_mm256_broadcast_ss(fp[1] + k), fr->foy),
					    fr->iy)),
		_mm256_mul_ps(_mm256_sub_ps(_mm256_broadcast_ss(fp[2] + k), fr->foz), fr->iz));
	t0 = _mm256_max_ps(_mm256_min_ps(_mm256_mul_ps(t0, down), _mm256_mul_ps(t0, up)),
			   fr->tmin);
	t1 = _mm256_min_ps(
		_mm256_add_ps(_mm256_max_ps(_mm256_mul_ps(t1, down), _mm256_mul_ps(t1, up)), tiny),
		fr->tmax);
	*t0out = t0;
	return (unsigned)_mm256_movemask_ps(_mm256_cmp_ps(t0, t1, _CMP_LE_OQ));
}

/* The planes of node n at the byte offsets off[3] (near or far). */
static inline void node_planes(const struct bvh_node *n, const size_t off[3], const float *p[3])
{
	for (int a = 0; a < 3; a++)
		p[a] = (const float *)((const char *)n + off[a]);
}

/* The box test of the whole packet at once, by interval arithmetic
 * (Boulos et al., "Geometric and Arithmetic Culling Methods for Entire
 * Ray Packets", technical report, University of Utah, 2006), on the
 * float rays of float_child_hits: four children in one vector.
 * Conservative: it passes every child that test passes for some ray, so
 * (by the argument above) every child the double test passes. Why, for
 * a near plane N of an axis with 1/direction > 0 (the far planes mirror
 * it, and 1/direction < 0 takes the least origin instead): ray i's float
 * test computes f_i = fl(fl(N - o_i) fl(inv_i)), o_i its fo_near; here
 * o = max o_i (iv_onear), so N - o <= N - o_i and, rounding being
 * monotonic, D = fl(N - o) <= fl(N - o_i), with the sign of N - o; the
 * least over [D, ...] x [min fl(inv), max fl(inv)] of a product is at D
 * times iv_imin when D >= 0, iv_imax when not, and it is at most
 * fl(N - o_i) fl(inv_i), so its rounding is at most f_i. The widening
 * (margin: 2^-20 in the kernel) is increasing, and so are the max and
 * min over the axes, so the packet's entry bound T0 is at most every
 * ray's t0, its exit bound T1 (tmax the packet's greatest) at least every
 * ray's t1: T0 > T1 means every ray misses. The entry bounds go to
 * t0out[k], below every t0 of the rays. The margin is a parameter for
 * the tests (tests/test_packet.c: without it the test is caught culling
 * a box a ray hits). */
BVH_TARGET static inline __attribute__((always_inline)) unsigned
packet_interval_hits(const struct bvh_node *n, const size_t near_off[3],
		     const size_t far_off[3], const struct bvh_packet_state *ps, float margin,
		     __m128 *t0out)
{
	const __m128 zero = _mm_setzero_ps(), down = _mm_set1_ps(1.0f - margin),
		     up = _mm_set1_ps(1.0f + margin), tiny = _mm_set1_ps(0x1p-124f);
	/* axis a's near and far distances of the four children: (plane -
	 * origin bound) times the 1/direction bound that makes the product
	 * least (near) or greatest (far); written out axis by axis to stay
	 * in registers */
#define INTERVAL_SLABS(a, tn, tf)                                                            \
	__m128 tn, tf;                                                                       \
	{                                                                                    \
		__m128 imin = _mm_set1_ps(ps->iv_imin[a]), imax = _mm_set1_ps(ps->iv_imax[a]); \
		__m128 d = _mm_sub_ps(                                                       \
			_mm_load_ps((const float *)((const char *)n + near_off[a])),         \
			_mm_set1_ps(ps->iv_onear[a]));                                       \
		tn = _mm_mul_ps(d, _mm_blendv_ps(imin, imax, _mm_cmplt_ps(d, zero)));        \
		__m128 e = _mm_sub_ps(                                                       \
			_mm_load_ps((const float *)((const char *)n + far_off[a])),          \
			_mm_set1_ps(ps->iv_ofar[a]));                                        \
		tf = _mm_mul_ps(e, _mm_blendv_ps(imax, imin, _mm_cmplt_ps(e, zero)));        \
	}
	INTERVAL_SLABS(0, tn0, tf0)
	INTERVAL_SLABS(1, tn1, tf1)
	INTERVAL_SLABS(2, tn2, tf2)
#undef INTERVAL_SLABS
	__m128 t0 = _mm_max_ps(_mm_max_ps(tn0, tn1), tn2);
	__m128 t1 = _mm_min_ps(_mm_min_ps(tf0, tf1), tf2);
	/* the packet's greatest tmax, which its hits bring down */
	__m256 tm8 = _mm256_max_ps(_mm256_load_ps(ps->ftmax), _mm256_load_ps(ps->ftmax + 8));
	__m128 tm = _mm_max_ps(_mm256_castps256_ps128(tm8), _mm256_extractf128_ps(tm8, 1));
	tm = _mm_max_ps(tm, _mm_shuffle_ps(tm, tm, _MM_SHUFFLE(1, 0, 3, 2)));
	tm = _mm_max_ps(tm, _mm_shuffle_ps(tm, tm, _MM_SHUFFLE(2, 3, 0, 1)));
	t0 = _mm_max_ps(_mm_min_ps(_mm_mul_ps(t0, down), _mm_mul_ps(t0, up)),
			_mm_set1_ps(ps->iv_tmin));
	t1 = _mm_min_ps(_mm_add_ps(_mm_max_ps(_mm_mul_ps(t1, down), _mm_mul_ps(t1, up)), tiny), tm);
	*t0out = t0;
	return (unsigned)_mm_movemask_ps(_mm_cmple_ps(t0, t1));
}

/* packet_interval_hits for the tests (tests/test_packet.c), with a
 * margin of their choosing: the children of n it passes (ps->float_ok). */
BVH_TARGET unsigned bvh_packet_interval_avx2(const struct bvh_node *n,
					     const struct bvh_packet_state *ps, float margin)
{
	__m128 t0;
	return packet_interval_hits(n, ps->near_off, ps->far_off, ps, margin, &t0);
}

/* cm[k]: the rays of m that hit child k; order: entry distances for the
 * visiting order; t0[k]: lower bounds of the rays' entry distances, for
 * packet_keep. With the float rays, the whole packet's interval test
 * (packet_interval_hits) first: a child it culls no ray enters. An inner
 * child it passes goes with all of m (its own children's boxes decide
 * next); a leaf it passes gets the rays' own float test, since each ray
 * of its mask pays a triangle test. Else the double test of four rays
 * at once, the group of the first ray first, for its distances. */
BVH_TARGET static inline __attribute__((always_inline)) void
packet_node_simd(const struct bvh_node *n, const struct bvh_ray *br,
		 const struct bvh_packet_state *ps, unsigned m, unsigned cm[BVH_WIDTH],
		 double order[BVH_WIDTH], float t0[BVH_WIDTH][BVH_PACKET_MAX])
{
	int f = __builtin_ctz(m), fg = f / 4;
	const struct bvh_ray *r = &br[f];
	if (ps->float_ok) {
		__m128 tv;
		unsigned pass = packet_interval_hits(n, ps->near_off, ps->far_off, ps, 0x1p-20f, &tv);
		_Alignas(16) float tk[BVH_WIDTH];
		_mm_store_ps(tk, tv);
		_mm256_storeu_pd(order, _mm256_cvtps_pd(tv));
		_mm_storeu_si128((__m128i *)cm, _mm_setzero_si128());
		for (; pass; pass &= pass - 1) {
			int k = __builtin_ctz(pass);
			if (!(n->child[k] & BVH_LEAF)) {
				cm[k] = m;
				__m256 b = _mm256_set1_ps(tk[k]);
				_mm256_storeu_ps(t0[k], b);
				_mm256_storeu_ps(t0[k] + 8, b);
				continue;
			}
			const float *np[3], *fp[3];
			node_planes(n, ps->near_off, np);
			node_planes(n, ps->far_off, fp);
			for (int g = 0; g < BVH_PACKET_MAX / 8; g++) {
				unsigned gm = m >> (8 * g) & 255u;
				if (!gm) { /* no ray of the group: nothing to drop later */
					_mm256_storeu_ps(t0[k] + 8 * g, _mm256_set1_ps(-INFINITY));
					continue;
				}
				struct float_rays fr = float_rays_load(ps, g);
				__m256 tg;
				cm[k] |= (float_child_hits(np, fp, k, &fr, &tg) & gm) << (8 * g);
				_mm256_storeu_ps(t0[k] + 8 * g, tg);
			}
		}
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
 * t0 (a child's, from float_child_hits or packet_interval_hits): t0 <=
 * tmax, rounded up. */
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

/* The least and the greatest of eight floats (no NaN). */
BVH_TARGET static inline float hmin8(__m256 v)
{
	__m128 m = _mm_min_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
	m = _mm_min_ps(m, _mm_shuffle_ps(m, m, _MM_SHUFFLE(1, 0, 3, 2)));
	return _mm_cvtss_f32(_mm_min_ps(m, _mm_shuffle_ps(m, m, _MM_SHUFFLE(2, 3, 0, 1))));
}

BVH_TARGET static inline float hmax8(__m256 v)
{
	__m128 m = _mm_max_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
	m = _mm_max_ps(m, _mm_shuffle_ps(m, m, _MM_SHUFFLE(1, 0, 3, 2)));
	return _mm_cvtss_f32(_mm_max_ps(m, _mm_shuffle_ps(m, m, _MM_SHUFFLE(2, 3, 0, 1))));
}

/* The single-precision rays of float_child_hits from the double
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
	if (!ok)
		return;
	/* the packet's intervals (packet_interval_hits) over its active rays:
	 * the inactive lanes take the first ray's values, which change no
	 * minimum or maximum */
	const __m256i bit = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
	__m256 on[2];
	for (int h = 0; h < 2; h++) {
		__m256i b = _mm256_set1_epi32((int)(active >> (8 * h) & 255u));
		on[h] = _mm256_castsi256_ps(_mm256_cmpeq_epi32(_mm256_and_si256(b, bit), bit));
	}
	bool two = lanes > 8;
#define MASKED(arr, h) \
	_mm256_blendv_ps(_mm256_set1_ps((arr)[first]), _mm256_load_ps((arr) + 8 * (h)), on[h])
#define LEAST(arr) hmin8(two ? _mm256_min_ps(MASKED(arr, 0), MASKED(arr, 1)) : MASKED(arr, 0))
#define GREATEST(arr) hmax8(two ? _mm256_max_ps(MASKED(arr, 0), MASKED(arr, 1)) : MASKED(arr, 0))
	for (int a = 0; a < 3; a++) {
		if (!signbit(ps->inv[a][first])) {
			ps->iv_onear[a] = GREATEST(ps->fo_near[a]);
			ps->iv_ofar[a] = LEAST(ps->fo_far[a]);
		} else {
			ps->iv_onear[a] = LEAST(ps->fo_near[a]);
			ps->iv_ofar[a] = GREATEST(ps->fo_far[a]);
		}
		ps->iv_imin[a] = LEAST(ps->finv[a]);
		ps->iv_imax[a] = GREATEST(ps->finv[a]);
	}
	ps->iv_tmin = LEAST(ps->ftmin);
#undef GREATEST
#undef LEAST
#undef MASKED
}

/* Ray i's struct bvh_ray from the packet's arrays (bvh_packet_setup_avx2):
 * what the leaves' tests take (the ray, tmin, the shear), and, whole,
 * what a box test of one ray takes too. */
BVH_TARGET static inline void packet_ray_fill(const struct bvh_packet_state *ps,
					      struct bvh_ray *q, int i, bool whole)
{
	/* (kx, ky, kz) of wt_ray_setup by kz and the sign of d[kz] */
	static const int axes[3][2][3] = {
		{{1, 2, 0}, {2, 1, 0}}, {{2, 0, 1}, {0, 2, 1}}, {{0, 1, 2}, {1, 0, 2}}};
	q->ray = &ps->rays[i];
	q->tmin = ps->tmin[i];
	for (int a = 0; a < 3 && whole; a++) {
		size_t lo = offsetof(struct bvh_node, lo) + (size_t)a * sizeof(float[BVH_WIDTH]);
		size_t hi = offsetof(struct bvh_node, hi) + (size_t)a * sizeof(float[BVH_WIDTH]);
		bool neg = ps->sign[a] >> i & 1u;
		q->org[a] = ps->org[a][i];
		q->inv[a] = ps->inv[a][i];
		q->near_off[a] = neg ? hi : lo;
		q->far_off[a] = neg ? lo : hi;
	}
	if (!ps->sheared)
		return;
	const int *k = axes[ps->by_z >> i & 1u ? 2 : ps->by_y >> i & 1u][ps->flip >> i & 1u];
	q->wt = (struct wt_ray){.kx = k[0], .ky = k[1], .kz = k[2], .sx = ps->shear[0][i],
				.sy = ps->shear[1][i], .sz = ps->shear[2][i],
				.org = {ps->org[0][i], ps->org[1][i], ps->org[2][i]}};
}

/* Ray i's struct bvh_ray for a leaf of the packet traversal, filled the
 * first time. */
BVH_TARGET static inline const struct bvh_ray *packet_ray(struct bvh_ray *br,
							  struct bvh_packet_state *ps, int i)
{
	if (ps->lazy >> i & 1u) {
		packet_ray_fill(ps, &br[i], i, false);
		ps->lazy &= ~(1u << i);
	}
	return &br[i];
}
#define BVH_PACKET_RAY packet_ray

/* packet_ray for the tests. */
BVH_TARGET const struct bvh_ray *bvh_packet_ray_avx2(struct bvh_ray *br,
						     struct bvh_packet_state *ps, int i)
{
	return packet_ray(br, ps, i);
}

/* The packet's set-up (bvh_packet_setup) four rays at once: the very
 * values of bvh_ray_setup for each ray (the divisions and the shear are
 * IEEE operations lane by lane, correctly rounded as the scalar ones,
 * so bit for bit the same; the kernel's choice of kz, the largest |d|
 * with ties to the lower axis, and the swap of kx and ky by d[kz]'s sign
 * are made with blends), then the single-precision rays. */
BVH_TARGET unsigned bvh_packet_setup_avx2(const struct bvh *b, struct ray *r, int n,
					  struct bvh_ray *br, struct bvh_packet_state *ps)
{
	int lanes = n < BVH_PACKET_MAX - 7 ? (n + 7) & ~7 : BVH_PACKET_MAX;
	unsigned active = 0, sign[3] = {0, 0, 0}, by1 = 0, by2 = 0, flip = 0;
	const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0);
	const __m256d abs = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7fffffffffffffffLL));
	const __m256d big = _mm256_set1_pd(DBL_MAX);
	for (int g = 0; g < lanes / 4; g++) {
		/* rows (ox oy oz dx) and (dy dz tmin tmax) of four rays, then
		 * transposed: struct ray is eight doubles */
		__m256d lo[4], hi[4];
		for (int j = 0; j < 4; j++) {
			int i = 4 * g + j;
			lo[j] = i < n ? _mm256_loadu_pd(&r[i].origin.x) : zero;
			hi[j] = i < n ? _mm256_loadu_pd(&r[i].dir.y) : zero;
		}
		__m256d a0 = _mm256_unpacklo_pd(lo[0], lo[1]), a1 = _mm256_unpackhi_pd(lo[0], lo[1]),
			a2 = _mm256_unpacklo_pd(lo[2], lo[3]), a3 = _mm256_unpackhi_pd(lo[2], lo[3]);
		__m256d ox = _mm256_permute2f128_pd(a0, a2, 0x20), oy = _mm256_permute2f128_pd(a1, a3, 0x20),
			oz = _mm256_permute2f128_pd(a0, a2, 0x31), dx = _mm256_permute2f128_pd(a1, a3, 0x31);
		a0 = _mm256_unpacklo_pd(hi[0], hi[1]), a1 = _mm256_unpackhi_pd(hi[0], hi[1]);
		a2 = _mm256_unpacklo_pd(hi[2], hi[3]), a3 = _mm256_unpackhi_pd(hi[2], hi[3]);
		__m256d dy = _mm256_permute2f128_pd(a0, a2, 0x20), dz = _mm256_permute2f128_pd(a1, a3, 0x20),
			tmin = _mm256_permute2f128_pd(a0, a2, 0x31),
			tmax = _mm256_permute2f128_pd(a1, a3, 0x31);
		/* bvh_ray_setup's tests: x - x is NaN exactly for a non-finite x */
		__m256d fin = _mm256_add_pd(
			_mm256_add_pd(_mm256_add_pd(_mm256_sub_pd(ox, ox), _mm256_sub_pd(oy, oy)),
				      _mm256_add_pd(_mm256_sub_pd(oz, oz), _mm256_sub_pd(dx, dx))),
			_mm256_add_pd(_mm256_sub_pd(dy, dy), _mm256_sub_pd(dz, dz)));
		__m256d allzero = _mm256_and_pd(_mm256_and_pd(_mm256_cmp_pd(dx, zero, _CMP_EQ_OQ),
							      _mm256_cmp_pd(dy, zero, _CMP_EQ_OQ)),
						_mm256_cmp_pd(dz, zero, _CMP_EQ_OQ));
		__m256d ok = _mm256_andnot_pd(allzero,
					      _mm256_and_pd(_mm256_cmp_pd(fin, zero, _CMP_EQ_OQ),
							    _mm256_cmp_pd(tmin, tmax, _CMP_LE_OQ)));
		unsigned gm = (unsigned)_mm256_movemask_pd(ok);
		active |= gm << (4 * g);
		__m256d d[3] = {dx, dy, dz}, o[3] = {ox, oy, oz};
		for (int a = 0; a < 3; a++) {
			/* 1 / d, a zero or subnormal component as +-DBL_MAX */
			__m256d inv = _mm256_div_pd(one, d[a]);
			__m256d huge = _mm256_cmp_pd(_mm256_and_pd(inv, abs), big, _CMP_NLE_UQ);
			inv = _mm256_blendv_pd(inv, _mm256_or_pd(_mm256_andnot_pd(abs, d[a]), big), huge);
			/* the lanes of no ray: zero */
			_mm256_store_pd(ps->org[a] + 4 * g, _mm256_and_pd(o[a], ok));
			_mm256_store_pd(ps->inv[a] + 4 * g, _mm256_and_pd(inv, ok));
			sign[a] |= (unsigned)_mm256_movemask_pd(inv) << (4 * g);
		}
		_mm256_store_pd(ps->tmin + 4 * g, _mm256_and_pd(tmin, ok));
		_mm256_store_pd(ps->tmax + 4 * g, _mm256_and_pd(tmax, ok));
		if (b->ntriangles == 0)
			continue;
		/* wt_ray_setup: kz the largest |d| (y over x, then z over that,
		 * when strictly larger), kx and ky the next axes cyclically,
		 * swapped when d[kz] < 0 */
		__m256d ax = _mm256_and_pd(dx, abs), ay = _mm256_and_pd(dy, abs),
			az = _mm256_and_pd(dz, abs);
		__m256d m1 = _mm256_cmp_pd(ay, ax, _CMP_GT_OQ);
		__m256d m2 = _mm256_cmp_pd(az, _mm256_blendv_pd(ax, ay, m1), _CMP_GT_OQ);
		__m256d dkz = _mm256_blendv_pd(_mm256_blendv_pd(dx, dy, m1), dz, m2);
		__m256d dkx = _mm256_blendv_pd(_mm256_blendv_pd(dy, dz, m1), dx, m2);
		__m256d dky = _mm256_blendv_pd(_mm256_blendv_pd(dz, dx, m1), dy, m2);
		__m256d neg = _mm256_cmp_pd(dkz, zero, _CMP_LT_OQ);
		__m256d ex = _mm256_blendv_pd(dkx, dky, neg), ey = _mm256_blendv_pd(dky, dkx, neg);
		_mm256_store_pd(ps->shear[0] + 4 * g, _mm256_div_pd(ex, dkz));
		_mm256_store_pd(ps->shear[1] + 4 * g, _mm256_div_pd(ey, dkz));
		_mm256_store_pd(ps->shear[2] + 4 * g, _mm256_div_pd(one, dkz));
		by1 |= (unsigned)_mm256_movemask_pd(m1) << (4 * g);
		by2 |= (unsigned)_mm256_movemask_pd(m2) << (4 * g);
		flip |= (unsigned)_mm256_movemask_pd(neg) << (4 * g);
	}
	ps->same_signs = true;
	ps->float_ok = false;
	ps->found = 0;
	ps->tie = 0;
	if (!active)
		return 0;
	int first = __builtin_ctz(active);
	for (int a = 0; a < 3; a++) {
		unsigned s = sign[a] & active;
		if (s != 0 && s != active)
			ps->same_signs = false;
	}
	bvh_packet_float_setup_avx2(ps, active, first, lanes);
	/* The planes of the packet's box tests: the first ray's (with
	 * same_signs, every ray's). */
	for (int a = 0; a < 3; a++) {
		size_t lo = offsetof(struct bvh_node, lo) + (size_t)a * sizeof(float[BVH_WIDTH]);
		size_t hi = offsetof(struct bvh_node, hi) + (size_t)a * sizeof(float[BVH_WIDTH]);
		bool neg = sign[a] >> first & 1u;
		ps->near_off[a] = neg ? hi : lo;
		ps->far_off[a] = neg ? lo : hi;
	}
	ps->rays = r;
	for (int a = 0; a < 3; a++)
		ps->sign[a] = sign[a];
	ps->by_y = by1;
	ps->by_z = by2;
	ps->flip = flip;
	ps->sheared = b->ntriangles > 0;
	/* each ray's struct bvh_ray when a leaf first takes it (packet_ray),
	 * which most rays of a packet that misses never do; now, whole, when
	 * the box tests are each ray's own (without float_ok) */
	ps->lazy = 0;
	if (ps->float_ok)
		ps->lazy = active;
	else
		for (unsigned mm = active; mm; mm &= mm - 1)
			packet_ray_fill(ps, &br[__builtin_ctz(mm)], __builtin_ctz(mm), true);
	return active;
}

#define BVH_FN(name) name##_avx2
#include "accel/bvh_traverse.h"
#include "accel/bvh_packet_traverse.h"

#else
/* ISO C wants something in a translation unit */
typedef int bvh_kernels_avx2_empty;
#endif
