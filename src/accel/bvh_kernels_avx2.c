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
