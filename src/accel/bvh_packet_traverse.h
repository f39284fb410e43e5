/* The packet traversal of the BVH4, written once for both kernel sets as
 * accel/bvh_traverse.h is (and included after it, with the same
 * node_hits, tri_leaf_hits, BVH_FN and BVH_TARGET; and, where a kernel set
 * has one, BVH_PACKET_NODE_SIMD, its box test of several rays at once):
 * up to BVH_PACKET_MAX coherent rays walk the tree together, in the
 * manner of Wald et al., "Interactive Rendering with Coherent Ray
 * Tracing", Eurographics 2001, over a four-wide tree. A node is entered
 * with the mask of the rays that hit its box; each of them tests the four
 * children, and a child is visited with the mask of the rays that pass
 * its box. The test is each ray's single-ray box test (ray by ray, or
 * four rays at once by the same operations), or, in the AVX2 set when the
 * rays allow it, single-precision tests that pass every box the double
 * one passes (bvh_kernels_avx2.c argues it): the whole packet's interval
 * test at every node, each ray's own test only for the leaves it passes.
 * Children go near first by the entry distances of the packet's first ray
 * (of the whole packet's interval, there). At a leaf, each ray of the
 * mask runs the single-ray leaf test.
 *
 * Why the answers are the single-ray ones: the box tests are conservative
 * (bvh_kernels.h), so whatever the order, every ray tests every primitive
 * it could hit before its best t (and perhaps more: the exact leaf tests
 * keep what they keep); the closest hit is the minimum over them, which
 * does not depend on order, and within a triangle block the lowest lane
 * among equal t wins, as in bvh_closest. What depends on the order is a
 * tie between leaves, and a near one: the single ray skips a box whose
 * entry distance (rounded) lies beyond its best so far, and a hit inside
 * the box may come out a few ulps nearer than that entry (rounding again:
 * a hit on a box face), which the single ray then never sees while the
 * packet may. Both mean two hits within a few ulps of each other. So a
 * ray's bound is its best t widened by BVH_NEAR_TIE (struct
 * bvh_packet_state): a second hit that near, on either side, is seen, the
 * ray is marked in tie, leaves the packet, and accel/bvh_packet.c traces
 * it alone. (The few ulps hold while a triangle is not some 2^28 times
 * larger than its distance from the ray's origin, where the rounding of
 * its t could outgrow BVH_NEAR_TIE.) */

/* One ray's candidate hit t of a leaf: a new best, or a near tie with the
 * best (within BVH_NEAR_TIE of it, either side: the ray goes alone), or
 * (never: the bound admits nothing further) worse. */
static inline bool BVH_FN(packet_take)(struct bvh_packet_state *ps, int i, double t)
{
	unsigned bit = 1u << i;
	if (ps->found & bit) {
		double best = ps->t[i];
		if (fabs(t - best) <= fabs(best) * BVH_NEAR_TIE) {
			ps->tie |= bit;
			return false;
		}
		if (!(t < best))
			return false;
	}
	ps->found |= bit;
	ps->t[i] = t;
	ps->tmax[i] = bvh_next_up(t + fabs(t) * BVH_NEAR_TIE);
	ps->ftmax[i] = bvh_float_above(ps->tmax[i]);
	return true;
}

/* The mask of the rays of m that hit each child of n (cm[k]) by each
 * ray's own single-ray box test, and the first ray's entry distances
 * (order). Returns the union of the masks. */
static inline unsigned BVH_FN(packet_node_by_ray)(const struct bvh_node *n,
						  const struct bvh_ray *br,
						  const struct bvh_packet_state *ps, unsigned m,
						  unsigned cm[BVH_WIDTH], double order[BVH_WIDTH])
{
	unsigned any = 0;
	bool first = true;
	for (int k = 0; k < BVH_WIDTH; k++)
		cm[k] = 0;
	for (unsigned mm = m; mm; mm &= mm - 1) {
		int i = __builtin_ctz(mm);
		double tn[BVH_WIDTH];
		unsigned hits = node_hits(n, &br[i], ps->tmax[i], tn);
		if (first) {
			for (int k = 0; k < BVH_WIDTH; k++)
				order[k] = tn[k];
			first = false;
		}
		any |= hits;
		for (; hits; hits &= hits - 1)
			cm[__builtin_ctz(hits)] |= 1u << i;
	}
	return any;
}

/* The box test the traversal makes: the kernel set's own for rays that
 * share their signs, where it has one, else ray by ray. */
/* With the single-precision test (ps->float_ok), t0[k][i] is also a lower
 * bound of every hit of ray i in child k (bvh_kernels_avx2.c), kept with
 * the child on the stack to drop the rays whose best hit is nearer by
 * the time it is popped, as the single ray skips such boxes. */
BVH_TARGET static inline __attribute__((always_inline)) void
BVH_FN(packet_node)(const struct bvh_node *n, const struct bvh_ray *br,
		    const struct bvh_packet_state *ps, unsigned m, unsigned cm[BVH_WIDTH],
		    double order[BVH_WIDTH], float t0[BVH_WIDTH][BVH_PACKET_MAX])
{
#ifdef BVH_PACKET_NODE_SIMD
	if (ps->same_signs) {
		BVH_PACKET_NODE_SIMD(n, br, ps, m, cm, order, t0);
		return;
	}
#else
	(void)t0;
#endif
	BVH_FN(packet_node_by_ray)(n, br, ps, m, cm, order);
}

BVH_TARGET void BVH_FN(bvh_packet_node)(const struct bvh_node *n, const struct bvh_ray *br,
					const struct bvh_packet_state *ps, unsigned m,
					unsigned cm[BVH_WIDTH])
{
	double order[BVH_WIDTH];
	float t0[BVH_WIDTH][BVH_PACKET_MAX];
	BVH_FN(packet_node)(n, br, ps, m, cm, order, t0);
}

/* A ray's struct bvh_ray for a leaf: the kernel set's, where it fills
 * them late (BVH_PACKET_RAY), else br[i]. */
#ifdef BVH_PACKET_RAY
#define PACKET_RAY(i) BVH_PACKET_RAY(br, ps, i)
#else
#define PACKET_RAY(i) (&br[i])
#endif

BVH_TARGET void BVH_FN(bvh_closest_packet)(const struct bvh *b, const struct shape *shapes,
					   struct bvh_ray *br, unsigned active,
					   struct bvh_packet_state *ps)
{
	struct {
		uint32_t ref;
		unsigned mask;
		float t0[BVH_PACKET_MAX]; /* with ps->float_ok: packet_node */
	} stack[BVH_STACK];
	int sp = 0;
	uint32_t cur = 0; /* the root node */
	unsigned m = active;
	for (;;) {
		if (!(cur & BVH_LEAF)) {
			const struct bvh_node *n = &b->nodes[cur];
			unsigned cm[BVH_WIDTH];
			double order[BVH_WIDTH];
			float t0[BVH_WIDTH][BVH_PACKET_MAX];
			BVH_FN(packet_node)(n, br, ps, m, cm, order, t0);
			int lane[BVH_WIDTH], nl = 0;
			unsigned some = 0; /* the children some ray enters */
			for (int k = 0; k < BVH_WIDTH; k++)
				some |= (unsigned)(cm[k] != 0) << k;
			for (; some; some &= some - 1)
				lane[nl++] = __builtin_ctz(some);
			if (nl == 1) {
				cur = n->child[lane[0]];
				m = cm[lane[0]];
				continue;
			}
			if (nl > 0) {
				/* insertion sort by entry distance; ties keep lane order */
				for (int i = 1; i < nl; i++)
					for (int j = i; j > 0 && order[lane[j]] < order[lane[j - 1]];
					     j--) {
						int t = lane[j];
						lane[j] = lane[j - 1];
						lane[j - 1] = t;
					}
				for (int i = nl - 1; i > 0; i--) {
					stack[sp].ref = n->child[lane[i]];
					stack[sp].mask = cm[lane[i]];
					if (ps->float_ok)
						memcpy(stack[sp].t0, t0[lane[i]], sizeof stack[sp].t0);
					sp++;
				}
				cur = n->child[lane[0]];
				m = cm[lane[0]];
				continue;
			}
		} else if (cur & BVH_GENERIC) {
			uint32_t first = (cur & ~(BVH_LEAF | BVH_GENERIC)) >> 2;
			uint32_t cnt = (cur & 3u) + 1;
			for (unsigned mm = m; mm; mm &= mm - 1) {
				int i = __builtin_ctz(mm);
				for (uint32_t p = first; p < first + cnt; p++) {
					struct tri_hit th;
					if (!bvh_prim_intersect(shapes, &b->prims[p], PACKET_RAY(i),
								ps->tmax[i], &th) ||
					    !BVH_FN(packet_take)(ps, i, th.t))
						continue;
					ps->object[i] = b->prims[p].object;
					ps->prim[i] = b->prims[p].prim;
					ps->alpha[i] = th.alpha;
					ps->beta[i] = th.beta;
				}
			}
		} else {
			for (unsigned mm = m; mm; mm &= mm - 1) {
				int i = __builtin_ctz(mm);
				double t[BVH_WIDTH], al[BVH_WIDTH], be[BVH_WIDTH];
				const uint32_t *obj, *prim;
				unsigned hits = tri_leaf_hits(b, cur, PACKET_RAY(i), ps->tmax[i], t, al,
							      be, &obj, &prim);
				if (!hits)
					continue;
				int k = -1;
				for (int l = 0; l < BVH_WIDTH; l++)
					if ((hits >> l & 1u) && (k < 0 || t[l] < t[k]))
						k = l;
				if (!BVH_FN(packet_take)(ps, i, t[k]))
					continue;
				ps->object[i] = obj[k];
				ps->prim[i] = prim[k];
				ps->alpha[i] = al[k];
				ps->beta[i] = be[k];
			}
		}
		/* pop the next subtree some ray not yet in a tie still enters */
		for (;;) {
			if (sp == 0)
				return;
			sp--;
			m = stack[sp].mask & ~ps->tie;
#ifdef BVH_PACKET_NODE_SIMD
			if (ps->float_ok)
				m &= BVH_PACKET_KEEP(stack[sp].t0, ps);
#endif
			if (m) {
				cur = stack[sp].ref;
				break;
			}
		}
	}
}

#undef PACKET_RAY
