/* The packet query: the rays' set-up, the choice of kernel set (as
 * bvh_intersect makes it), and the rays whose closest t two primitives
 * share, which go alone (accel/bvh_packet_traverse.h says why). */
#include "accel/bvh_kernels.h"

unsigned bvh_intersect_packet(const struct bvh *b, const struct shape *shapes,
			      struct ray *r, struct hit *h, int n)
{
	struct bvh_ray br[BVH_PACKET_MAX];
	struct bvh_packet_state ps;
	unsigned active = 0;
	if (b->nnodes == 0)
		return 0;
	int first = -1;
	ps.same_signs = true;
	for (int i = 0; i < BVH_PACKET_MAX; i++) {
		for (int a = 0; a < 3; a++)
			ps.org[a][i] = ps.inv[a][i] = 0.0;
		ps.tmin[i] = ps.tmax[i] = 0.0;
		if (i >= n || !bvh_ray_setup(b, &r[i], &br[i]))
			continue;
		active |= 1u << i;
		for (int a = 0; a < 3; a++) {
			ps.org[a][i] = br[i].org[a];
			ps.inv[a][i] = br[i].inv[a];
			if (first >= 0 && br[i].near_off[a] != br[first].near_off[a])
				ps.same_signs = false;
		}
		ps.tmin[i] = br[i].tmin;
		ps.tmax[i] = r[i].tmax;
		if (first < 0)
			first = i;
	}
	if (!active)
		return 0;
	ps.found = 0;
	ps.tie = 0;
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
