/* The packet query: the rays' set-up, the choice of kernel set (as
 * bvh_intersect makes it), and the rays whose closest t two primitives
 * share, which go alone (accel/bvh_packet_traverse.h says why). */
#include "accel/bvh_kernels.h"

/* The packet's rays: each ray's own set-up (bvh_ray_setup, which the
 * leaves' exact tests take), and structure-of-arrays copies for the box
 * tests of several rays at once. With the AVX2 kernels
 * bvh_packet_setup_avx2 makes the same four rays at a time, and the rays
 * in single precision for the conservative box tests too
 * (bvh_packet_float_setup_avx2: float_ok when they may run). */
unsigned bvh_packet_setup_scalar(const struct bvh *b, struct ray *r, int n, struct bvh_ray *br,
				 struct bvh_packet_state *ps)
{
	unsigned active = 0;
	int first = -1;
	ps->same_signs = true;
	ps->float_ok = false;
	/* the box tests read whole groups of 8 lanes (4 in double) */
	int lanes = n < BVH_PACKET_MAX - 7 ? (n + 7) & ~7 : BVH_PACKET_MAX;
	for (int i = 0; i < lanes; i++) {
		if (i >= n || !bvh_ray_setup(b, &r[i], &br[i])) {
			/* lanes no ray uses: any finite values, masked out */
			for (int a = 0; a < 3; a++)
				ps->org[a][i] = ps->inv[a][i] = 0.0;
			ps->tmin[i] = ps->tmax[i] = 0.0;
			continue;
		}
		active |= 1u << i;
		if (first < 0)
			first = i;
		for (int a = 0; a < 3; a++) {
			ps->org[a][i] = br[i].org[a];
			ps->inv[a][i] = br[i].inv[a];
			if (br[i].near_off[a] != br[first].near_off[a])
				ps->same_signs = false;
		}
		ps->tmin[i] = br[i].tmin;
		ps->tmax[i] = r[i].tmax;
	}
	ps->found = 0;
	ps->tie = 0;
	return active;
}

unsigned bvh_packet_setup(const struct bvh *b, struct ray *r, int n, struct bvh_ray *br,
			  struct bvh_packet_state *ps)
{
#ifdef BVH_HAVE_AVX2
	if (b->simd)
		return bvh_packet_setup_avx2(b, r, n, br, ps);
#endif
	return bvh_packet_setup_scalar(b, r, n, br, ps);
}

unsigned bvh_intersect_packet(const struct bvh *b, const struct shape *shapes,
			      struct ray *r, struct hit *h, int n)
{
	struct bvh_ray br[BVH_PACKET_MAX];
	struct bvh_packet_state ps;
	if (b->nnodes == 0)
		return 0;
	unsigned active = bvh_packet_setup(b, r, n, br, &ps);
	if (!active)
		return 0;
#ifdef BVH_HAVE_AVX2
	if (b->simd)
		bvh_closest_packet_avx2(b, shapes, br, active, &ps);
	else
#endif
		bvh_closest_packet_scalar(b, shapes, br, active, &ps);
	unsigned hits = 0;
	for (unsigned mm = active; mm; mm &= mm - 1) {
		int i = __builtin_ctz(mm);
		unsigned bit = 1u << i;
		if (ps.tie & bit) {
			if (bvh_intersect(b, shapes, &r[i], &h[i]))
				hits |= bit;
			continue;
		}
		if (!(ps.found & bit))
			continue;
		r[i].tmax = ps.t[i];
		h[i] = (struct hit){.t = ps.t[i], .object = (int)ps.object[i],
				    .prim = ps.prim[i], .alpha = ps.alpha[i],
				    .beta = ps.beta[i]};
		hits |= bit;
	}
	return hits;
}
