/* The packet query: the rays' set-up, the choice of kernel set (as
 * bvh_intersect makes it), and the rays whose closest t two primitives
 * share, which go alone (accel/bvh_packet_traverse.h says why). */
#include "accel/bvh_kernels.h"

/* The packet's rays in both precisions. The single-precision rays of the
 * conservative box test (bvh_kernels_avx2.c's packet_group_hits_float
 * argues its bounds) need float_ok: every active ray with the first's
 * signs, tmin >= 0, origin and 1/direction within 2^100 in magnitude and
 * 1/direction above 2^-100; else the box test stays in double. */
unsigned bvh_packet_setup(const struct bvh *b, struct ray *r, int n, struct bvh_ray *br,
			  struct bvh_packet_state *ps)
{
	unsigned active = 0;
	int first = -1;
	bool up[3] = {false, false, false};
	ps->same_signs = ps->float_ok = true;
	for (int i = 0; i < BVH_PACKET_MAX; i++) {
		if (i >= n || !bvh_ray_setup(b, &r[i], &br[i])) {
			/* lanes no ray uses: any finite values, masked out */
			for (int a = 0; a < 3; a++) {
				ps->org[a][i] = ps->inv[a][i] = 0.0;
				ps->fo_near[a][i] = ps->fo_far[a][i] = ps->finv[a][i] = 0.0f;
			}
			ps->tmin[i] = ps->tmax[i] = 0.0;
			ps->ftmin[i] = ps->ftmax[i] = 0.0f;
			continue;
		}
		active |= 1u << i;
		if (first < 0) {
			first = i;
			for (int a = 0; a < 3; a++)
				up[a] = !signbit(br[i].inv[a]);
		}
		for (int a = 0; a < 3; a++) {
			double o = br[i].org[a], inv = br[i].inv[a];
			ps->org[a][i] = o;
			ps->inv[a][i] = inv;
			if (br[i].near_off[a] != br[first].near_off[a])
				ps->same_signs = false;
			if (!(fabs(o) <= 0x1p100 && fabs(inv) <= 0x1p100 && fabs(inv) >= 0x1p-100))
				ps->float_ok = false;
			/* the origin towards the box for its near planes, away for
			 * its far (inv >= 0: near = lo, the origin rounded up) */
			float o_up = bvh_float_above(o), o_down = bvh_float_below(o);
			ps->fo_near[a][i] = up[a] ? o_up : o_down;
			ps->fo_far[a][i] = up[a] ? o_down : o_up;
			ps->finv[a][i] = (float)inv;
		}
		ps->tmin[i] = br[i].tmin;
		ps->tmax[i] = r[i].tmax;
		if (!(ps->tmin[i] >= 0.0))
			ps->float_ok = false;
		ps->ftmin[i] = bvh_float_below(ps->tmin[i]);
		ps->ftmax[i] = bvh_float_above(ps->tmax[i]);
	}
	ps->float_ok = ps->float_ok && ps->same_signs;
	ps->found = 0;
	ps->tie = 0;
	return active;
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
