/* The BVH4 traversals, written once for both kernel sets: a file that
 * includes this defines BVH_FN(name) (the name with its suffix),
 * BVH_TARGET (its function attribute) and, before the include, the tests
 * of one ray (accel/bvh_ray_scalar.h or accel/bvh_ray_avx2.h)
 *   unsigned node_hits(const struct bvh_node *, const struct bvh_ray *,
 *                      double tmax, double tnear[4])
 *   unsigned tri_leaf_hits(const struct bvh *, uint32_t ref,
 *                          const struct bvh_ray *, double tmax, double t[4],
 *                          double alpha[4], double beta[4],
 *                          const uint32_t **object, const uint32_t **prim)
 * each returning a bit mask of the lanes hit. Not a header of its own:
 * included only by accel/bvh_kernels_*.c. */

/* Closest hit: children visited near first (by box entry distance), and
 * boxes entered beyond the best hit so far skipped when popped. */
BVH_TARGET bool BVH_FN(bvh_closest)(const struct bvh *b, const struct shape *shapes,
				    const struct bvh_ray *br, struct ray *r, struct hit *h)
{
	struct {
		uint32_t ref;
		double t;
	} stack[BVH_STACK];
	int sp = 0;
	uint32_t cur = 0; /* the root node */
	double tmax = r->tmax;
	bool found = false;
	uint32_t best_obj = 0, best_prim = 0;
	double best_a = 0.0, best_b = 0.0;
	for (;;) {
		if (!(cur & BVH_LEAF)) {
			const struct bvh_node *n = &b->nodes[cur];
			double tn[BVH_WIDTH];
			unsigned mask = node_hits(n, br, tmax, tn);
			if (mask) {
				/* one or two children hit are the common cases */
				int k0 = __builtin_ctz(mask);
				mask &= mask - 1;
				if (!mask) {
					cur = n->child[k0];
					continue;
				}
				int k1 = __builtin_ctz(mask);
				mask &= mask - 1;
				if (!mask) {
					if (tn[k1] < tn[k0]) { /* ties keep lane order */
						int t = k0;
						k0 = k1;
						k1 = t;
					}
					stack[sp].ref = n->child[k1];
					stack[sp].t = tn[k1];
					sp++;
					cur = n->child[k0];
					continue;
				}
				int lane[BVH_WIDTH] = {k0, k1}, m = 2;
				while (mask) {
					lane[m++] = __builtin_ctz(mask);
					mask &= mask - 1;
				}
				/* insertion sort by entry distance; ties keep lane order */
				for (int i = 1; i < m; i++)
					for (int j = i; j > 0 && tn[lane[j]] < tn[lane[j - 1]]; j--) {
						int t = lane[j];
						lane[j] = lane[j - 1];
						lane[j - 1] = t;
					}
				for (int i = m - 1; i > 0; i--) {
					stack[sp].ref = n->child[lane[i]];
					stack[sp].t = tn[lane[i]];
					sp++;
				}
				cur = n->child[lane[0]];
				continue;
			}
		} else if (cur & BVH_GENERIC) {
			uint32_t first = (cur & ~(BVH_LEAF | BVH_GENERIC)) >> 2;
			uint32_t cnt = (cur & 3u) + 1;
			for (uint32_t i = first; i < first + cnt; i++) {
				struct tri_hit th;
				if (bvh_prim_intersect(shapes, &b->prims[i], br, tmax, &th)) {
					tmax = th.t;
					found = true;
					best_obj = b->prims[i].object;
					best_prim = b->prims[i].prim;
					best_a = th.alpha;
					best_b = th.beta;
				}
			}
		} else {
			double t[BVH_WIDTH], al[BVH_WIDTH], be[BVH_WIDTH];
			const uint32_t *obj, *prim;
			unsigned mask = tri_leaf_hits(b, cur, br, tmax, t, al, be, &obj, &prim);
			if (mask) {
				int k = -1;
				for (int l = 0; l < BVH_WIDTH; l++)
					if ((mask >> l & 1u) && (k < 0 || t[l] < t[k]))
						k = l;
				tmax = t[k];
				found = true;
				best_obj = obj[k];
				best_prim = prim[k];
				best_a = al[k];
				best_b = be[k];
			}
		}
		/* pop the next box the ray may still meet before tmax */
		for (;;) {
			if (sp == 0)
				goto done;
			sp--;
			if (stack[sp].t <= tmax) {
				cur = stack[sp].ref;
				break;
			}
		}
	}
done:
	if (!found)
		return false;
	r->tmax = tmax;
	h->t = tmax;
	h->object = (int)best_obj;
	h->prim = best_prim; /* 0 for a sphere or board (bvh_build) */
	h->alpha = best_a;
	h->beta = best_b;
	return true;
}

/* Any hit (shadow rays): every box over [tmin, tmax] in no particular
 * order, each crossing given to the filter, out at the first it accepts. */
BVH_TARGET bool BVH_FN(bvh_anyhit)(const struct bvh *b, const struct shape *shapes,
				   const struct bvh_ray *br, hit_filter filter, void *ctx,
				   uint32_t *blocker)
{
	uint32_t stack[BVH_STACK];
	int sp = 0;
	uint32_t cur = 0;
	double tmax = br->ray->tmax;
	for (;;) {
		if (!(cur & BVH_LEAF)) {
			const struct bvh_node *n = &b->nodes[cur];
			double tn[BVH_WIDTH];
			unsigned mask = node_hits(n, br, tmax, tn);
			if (mask) {
				cur = n->child[__builtin_ctz(mask)];
				mask &= mask - 1;
				while (mask) {
					stack[sp++] = n->child[__builtin_ctz(mask)];
					mask &= mask - 1;
				}
				continue;
			}
		} else if (cur & BVH_GENERIC) {
			uint32_t first = (cur & ~(BVH_LEAF | BVH_GENERIC)) >> 2;
			uint32_t cnt = (cur & 3u) + 1;
			for (uint32_t i = first; i < first + cnt; i++) {
				struct tri_hit th;
				if (!bvh_prim_intersect(shapes, &b->prims[i], br, tmax, &th))
					continue;
				struct hit h = {.t = th.t, .object = (int)b->prims[i].object,
						.prim = b->prims[i].prim, .alpha = th.alpha,
						.beta = th.beta};
				if (filter(ctx, &h)) {
					*blocker = b->prims[i].object;
					return true;
				}
			}
		} else {
			double t[BVH_WIDTH], al[BVH_WIDTH], be[BVH_WIDTH];
			const uint32_t *obj, *prim;
			unsigned mask = tri_leaf_hits(b, cur, br, tmax, t, al, be, &obj, &prim);
			for (int l = 0; l < BVH_WIDTH; l++) {
				if (!(mask >> l & 1u))
					continue;
				struct hit h = {.t = t[l], .object = (int)obj[l], .prim = prim[l],
						.alpha = al[l], .beta = be[l]};
				if (filter(ctx, &h)) {
					*blocker = obj[l];
					return true;
				}
			}
		}
		if (sp == 0)
			break;
		cur = stack[--sp];
	}
	return false;
}
