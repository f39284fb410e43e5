/* BVH4 construction: a node of four children is made as Embree does,
 * split the set by the SAH (accel/bvh_sah.c), then split the child with
 * the largest surface again, until there are four. Leaves of up to four
 * triangles, or one sphere or board; big scenes build the root's subtrees
 * on threads. */
#include <stdlib.h>
#include <string.h>
#include <float.h>
#include <unistd.h>

#include "accel/bvh.h"
#include "accel/bvh_sah.h"
#include "core/big_alloc.h"
#include "core/error.h"

/* The triangle leaves of a subtree whose blocks are written once the
 * whole tree's sizes are known (build_root_parallel), in the order they
 * were made, so that the kind says which block of its part's is next: a
 * word each, the first reference (below 2^28) times 16, the count and
 * the kind. */
#define JOB_COUNT 7u /* the references, 1 .. BVH_LEAF_MAX */
#define JOB_EXACT 8u /* a float block (else double) */

/* One build (or one subtree of a parallel build): the shapes, the shared
 * reference array, the arrays it fills. With defer, the triangle leaves
 * are only counted and listed in jobs, their blocks written later. */
struct builder {
	const struct shape *shapes;
	struct bref *refs;
	uint32_t *codes; /* sah_split's scratch, one a reference */
	size_t end; /* the end of this build's share of refs */
	struct bvh *bvh;
	int threads; /* at most at once, 1 .. BVH_THREADS_MAX */
	bool ok;
	bool defer;
	bool nodes_borrowed; /* bvh->nodes is a window of a shared block */
	uint32_t *jobs; /* room for one a reference */
	size_t njobs;
};



/* Grows a 32-byte aligned array to exactly cap elements. */
static bool resize(void **arr, size_t n, size_t *cap, size_t want, size_t elem)
{
	if (want <= *cap)
		return true;
	void *p = big_alloc(want * elem);
	if (!p)
		return false;
	if (*arr)
		memcpy(p, *arr, n * elem);
	free(*arr);
	*arr = p;
	*cap = want;
	return true;
}

/* Room for one more element of size elem (a multiple of 32) in a 32-byte
 * aligned array; the vector kernels load the boxes aligned. */
static bool grow_aligned(void **arr, size_t *cap, size_t n, size_t elem)
{
	if (n < *cap)
		return true;
	size_t nc = *cap + *cap / 2 + 16;
	return nc <= SIZE_MAX / elem && resize(arr, n, cap, nc, elem);
}

/* Room up front for the usual counts of n primitives, tris of them
 * triangles: about tris / 3 blocks (most in float, the meshes read from
 * files), n / 6 nodes; fit trims what is left over. */
static void presize(struct bvh *b, size_t n, size_t tris)
{
	b->cap_tris4f = tris / 3 + 1;
	b->cap_tris4 = tris / 24 + 1;
	b->cap_nodes = n / 6 + 1;
	b->trisf = big_alloc(b->cap_tris4f * sizeof *b->trisf);
	b->tris = big_alloc(b->cap_tris4 * sizeof *b->tris);
	b->nodes = big_alloc(b->cap_nodes * sizeof *b->nodes);
}

/* Shrinks an array to n elements when it holds more than an eighth
 * spare: the guesses of presize would otherwise stay held. */
static bool shrink(void **arr, size_t n, size_t *cap, size_t elem)
{
	if (*cap - n <= *cap / 8)
		return true;
	void *p = big_alloc((n ? n : 1) * elem);
	if (!p)
		return false;
	memcpy(p, *arr, n * elem);
	free(*arr);
	*arr = p;
	*cap = n ? n : 1;
	return true;
}

static bool fit(struct bvh *b)
{
	return shrink((void **)&b->nodes, b->nnodes, &b->cap_nodes, sizeof *b->nodes) &&
	       shrink((void **)&b->tris, b->ntris4, &b->cap_tris4, sizeof *b->tris) &&
	       shrink((void **)&b->trisf, b->ntris4f, &b->cap_tris4f, sizeof *b->trisf);
}

static size_t count(const struct range *r)
{
	return r->end - r->begin;
}

/* A leaf holds up to four triangles, tested together in one block, but
 * one sphere or board: those are tested one by one, so four of them cost
 * four times what a node's four boxes do (and in the thesis's scene every
 * shadow ray met the board's leaf and its neighbours). */
static bool is_leaf(const struct builder *bd, const struct range *r)
{
	if (count(r) <= 1)
		return true;
	if (count(r) > BVH_LEAF_MAX)
		return false;
	for (size_t i = r->begin; i < r->end; i++)
		if (!shape_has_triangles(&bd->shapes[ref_object(&bd->refs[i])]))
			return false;
	return true;
}

/* The corners of the triangles of refs[begin .. end) (at most four),
 * lane by lane as v[vertex][axis][lane], NaN in the lanes after, and who
 * they are; true when every coordinate is a float exactly. The index rows
 * of refs[end .. prefetch_end) are fetched meanwhile. */
static bool leaf_corners(const struct shape *shapes, const struct bref *refs, size_t begin,
			 size_t end, size_t prefetch_end, double v[3][3][BVH_WIDTH],
			 uint32_t object[BVH_WIDTH], uint32_t prim[BVH_WIDTH])
{
	/* Leaves come depth first, over consecutive ranges of refs: the
	 * index rows of the next few references' triangles are fetched now,
	 * for the leaves after this one. The mesh's rows and vertices are in
	 * file order, the references in space: these loads missed the cache
	 * (three quarters of make_leaf's time, one after the other). */
	for (size_t i = end; i < prefetch_end; i++) {
		const struct shape *sh = &shapes[ref_object(&refs[i])];
		if (shape_has_triangles(sh))
			__builtin_prefetch(sh->w.mesh->tri[ref_prim(&refs[i])]);
	}
	bool exact = true;
	struct vec3 p[BVH_WIDTH][3];
	/* all four triangles' corners fetched before any is used, so that
	 * their loads overlap */
	for (int lane = 0; lane < BVH_WIDTH; lane++) {
		size_t i = begin + (size_t)lane;
		if (i >= end)
			continue;
		object[lane] = ref_object(&refs[i]);
		prim[lane] = ref_prim(&refs[i]);
		shape_triangle(&shapes[object[lane]], prim[lane], p[lane]);
	}
	for (int lane = 0; lane < BVH_WIDTH; lane++) {
		size_t i = begin + (size_t)lane;
		if (i >= end) {
			for (int k = 0; k < 3; k++)
				v[0][k][lane] = v[1][k][lane] = v[2][k][lane] = NAN;
			object[lane] = prim[lane] = UINT32_MAX;
			continue;
		}
		for (int k = 0; k < 3; k++) {
			struct vec3 *pk = &p[lane][k];
			v[k][0][lane] = pk->x;
			v[k][1][lane] = pk->y;
			v[k][2][lane] = pk->z;
			for (int a = 0; a < 3; a++)
				exact &= bvh_float_exact(v[k][a][lane]);
		}
	}
	return exact;
}

static void store_block_float(struct bvh_tri4f *q, double v[3][3][BVH_WIDTH],
			      const uint32_t object[BVH_WIDTH], const uint32_t prim[BVH_WIDTH])
{
	for (int k = 0; k < 3; k++)
		for (int a = 0; a < 3; a++)
			for (int lane = 0; lane < BVH_WIDTH; lane++)
				q->v[k][a][lane] = (float)v[k][a][lane];
	memcpy(q->object, object, sizeof q->object);
	memcpy(q->prim, prim, sizeof q->prim);
}

static void store_block(struct bvh_tri4 *q, double v[3][3][BVH_WIDTH],
			const uint32_t object[BVH_WIDTH], const uint32_t prim[BVH_WIDTH])
{
	memcpy(q->v, v, sizeof q->v);
	memcpy(q->object, object, sizeof q->object);
	memcpy(q->prim, prim, sizeof q->prim);
}

/* A leaf of triangles counted and listed, its block written later: its
 * kind from the references' marks, which say what leaf_corners will. */
static uint32_t defer_leaf(struct builder *bd, const struct range *r)
{
	bool exact = true;
	for (size_t i = r->begin; i < r->end; i++)
		exact &= ref_exact(&bd->refs[i]);
	struct bvh *b = bd->bvh;
	uint32_t index = (uint32_t)(exact ? b->ntris4f++ : b->ntris4++);
	bd->jobs[bd->njobs++] =
		(uint32_t)r->begin << 4 | (uint32_t)count(r) | (exact ? JOB_EXACT : 0);
	return BVH_LEAF | (exact ? BVH_FLOAT : 0) | index;
}

static uint32_t make_leaf(struct builder *bd, const struct range *r)
{
	struct bvh *b = bd->bvh;
	const struct shape *shapes = bd->shapes;
	/* is_leaf made it four triangles at most, or one sphere or board */
	bool all_tri = count(r) == 0 ||
		       shape_has_triangles(&shapes[ref_object(&bd->refs[r->begin])]);
	if (!all_tri) {
		size_t first = b->nprims;
		for (size_t i = r->begin; i < r->end; i++) {
			if (b->nprims == b->cap_prims) {
				size_t nc = b->cap_prims * 2 + 16;
				void *p = realloc(b->prims, nc * sizeof *b->prims);
				if (!p) {
					bd->ok = false;
					return 0;
				}
				b->prims = p;
				b->cap_prims = nc;
			}
			b->prims[b->nprims++] = (struct bvh_prim){ref_object(&bd->refs[i]),
								  ref_prim(&bd->refs[i])};
		}
		return BVH_LEAF | BVH_GENERIC | (uint32_t)first << 2 |
		       (uint32_t)(count(r) - 1);
	}
	if (bd->defer && count(r) > 0)
		return defer_leaf(bd, r);
	/* the block in double first; kept in float when that is exact */
	double v[3][3][BVH_WIDTH];
	uint32_t object[BVH_WIDTH], prim[BVH_WIDTH];
	size_t ahead = r->end + 2 * BVH_WIDTH < bd->end ? r->end + 2 * BVH_WIDTH : bd->end;
	bool exact = leaf_corners(shapes, bd->refs, r->begin, r->end, ahead, v, object, prim);
	if (exact) {
		if (!grow_aligned((void **)&b->trisf, &b->cap_tris4f, b->ntris4f,
				  sizeof *b->trisf)) {
			bd->ok = false;
			return 0;
		}
		store_block_float(&b->trisf[b->ntris4f], v, object, prim);
		return BVH_LEAF | BVH_FLOAT | (uint32_t)b->ntris4f++;
	}
	if (!grow_aligned((void **)&b->tris, &b->cap_tris4, b->ntris4, sizeof *b->tris)) {
		bd->ok = false;
		return 0;
	}
	store_block(&b->tris[b->ntris4], v, object, prim);
	return BVH_LEAF | (uint32_t)b->ntris4++;
}

/* A child's box in lane k, widened by 2^-40 of its largest coordinate
 * (thousands of ulps, so that a hit a primitive's own test finds, with
 * its own rounding, lies inside every box above it), then rounded
 * outwards to float. The slab test's rounding is covered separately
 * (bvh_kernels.h). */
static void set_child_box(struct bvh_node *n, int k, const struct box *b)
{
	double m = 0.0; /* the largest magnitude (the bounds are not NaN) */
	for (int a = 0; a < 3; a++) {
		double l = fabs(b->lo[a]), h = fabs(b->hi[a]);
		m = l > m ? l : m;
		m = h > m ? h : m;
	}
	double pad = m * 0x1p-40;
	for (int a = 0; a < 3; a++) {
		n->lo[a][k] = float_down(b->lo[a] - pad);
		n->hi[a][k] = float_up(b->hi[a] + pad);
	}
}

/* A node without children: zeros, and boxes no ray meets. */
static void node_clear(struct bvh_node *n)
{
	memset(n, 0, sizeof *n);
	for (int a = 0; a < 3; a++)
		for (int k = 0; k < BVH_WIDTH; k++) {
			n->lo[a][k] = INFINITY;
			n->hi[a][k] = -INFINITY;
		}
}

static bool alloc_node(struct builder *bd, size_t *idx)
{
	struct bvh *b = bd->bvh;
	if (bd->nodes_borrowed && b->nnodes == b->cap_nodes) {
		/* the window is full: an array of the part's own from here */
		size_t nc = b->cap_nodes + b->cap_nodes / 2 + 16;
		void *p = big_alloc(nc * sizeof *b->nodes);
		if (!p) {
			bd->ok = false;
			return false;
		}
		memcpy(p, b->nodes, b->nnodes * sizeof *b->nodes);
		b->nodes = p;
		b->cap_nodes = nc;
		bd->nodes_borrowed = false;
	}
	if (!grow_aligned((void **)&b->nodes, &b->cap_nodes, b->nnodes, sizeof *b->nodes)) {
		bd->ok = false;
		return false;
	}
	*idx = b->nnodes++;
	node_clear(&b->nodes[*idx]);
	return true;
}

/* Splits r into up to four ranges c (those of more than a leaf's worth
 * split again, largest surface first); returns how many. */
static int split_children(struct builder *bd, const struct range *r,
			  struct range c[BVH_WIDTH])
{
	int n = 1;
	c[0] = *r;
	while (n < BVH_WIDTH) {
		int best = -1;
		double area = -1.0;
		for (int k = 0; k < n; k++) {
			double a = half_area(&c[k].box, 1.0);
			if (!is_leaf(bd, &c[k]) && (best < 0 || a > area)) {
				best = k;
				area = a;
			}
		}
		if (best < 0)
			break;
		struct range l, rr;
		sah_split(bd->refs, bd->codes + c[best].begin, bd->bvh->simd, 1, &c[best], &l,
			  &rr);
		c[best] = l;
		c[n++] = rr;
	}
	return n;
}

static uint32_t build_node(struct builder *bd, const struct range *r)
{
	struct range c[BVH_WIDTH];
	int n = split_children(bd, r, c);
	size_t idx;
	if (!alloc_node(bd, &idx))
		return 0;
	struct bvh_node *node = &bd->bvh->nodes[idx];
	node->nchild = (uint32_t)n;
	for (int k = 0; k < n; k++)
		set_child_box(node, k, &c[k].box);
	for (int k = 0; k < n; k++) {
		uint32_t ref = is_leaf(bd, &c[k]) ? make_leaf(bd, &c[k]) : build_node(bd, &c[k]);
		if (!bd->ok)
			return 0;
		bd->bvh->nodes[idx].child[k] = ref; /* nodes may have moved */
	}
	return (uint32_t)idx;
}

/* ---- the root's subtrees on threads of their own (bvh_run_all) */

struct subtree {
	struct builder bd; /* its own node array and leaf list (bd.bvh) */
	struct bvh part;
	struct range r;
	uint32_t ref;
	bool used;
	/* for merge_run: the whole tree, the offsets of the part in it, and
	 * which child of which node the part is */
	struct bvh *into;
	size_t node_off, tri_off, trif_off, prim_off;
	size_t parent;
	int child;
};

static void *subtree_run(void *arg)
{
	struct subtree *st = arg;
	if (!st->used)
		return NULL;
	/* the nodes in their window (build_root_parallel); a leaf has a
	 * reference at least */
	st->bd.jobs = malloc(count(&st->r) * sizeof *st->bd.jobs);
	if (!st->bd.jobs)
		st->bd.ok = false;
	else if (is_leaf(&st->bd, &st->r))
		st->ref = make_leaf(&st->bd, &st->r);
	else
		st->ref = build_node(&st->bd, &st->r);
	return NULL;
}

static void *subtree_run_at(void *arg)
{
	return subtree_run(*(struct subtree **)arg);
}

/* The offsets of a part's arrays in b. */
struct offsets {
	size_t node, tri, trif, prim;
};

/* A child reference of a part moved by the offsets of its arrays in b. */
static uint32_t relocate(uint32_t ref, const struct offsets *o)
{
	if (!(ref & BVH_LEAF))
		return ref + (uint32_t)o->node;
	if (!(ref & BVH_GENERIC))
		return ref + (uint32_t)(ref & BVH_FLOAT ? o->trif : o->tri);
	size_t prim_off = o->prim;
	uint32_t first = (ref & ~(BVH_LEAF | BVH_GENERIC)) >> 2;
	return BVH_LEAF | BVH_GENERIC | (first + (uint32_t)prim_off) << 2 | (ref & 3u);
}


/* Copies one part's nodes into the whole tree at its offsets, its
 * references moved, and writes its listed leaves' blocks in their places
 * there: each block is written once, into the memory it stays in (the
 * copy of blocks built apart, and the fresh pages it took, were a fifth
 * of the dragon's build). The parts run side by side. */
static void *merge_run(void *arg)
{
	struct subtree *st = arg;
	if (!st->used)
		return NULL;
	const struct bvh *p = &st->part;
	struct bvh *b = st->into;
	struct offsets o = {st->node_off, st->tri_off, st->trif_off, st->prim_off};
	const struct builder *bd = &st->bd;
	size_t trif = o.trif, tri = o.tri;
	for (size_t j = 0; j < bd->njobs; j++) {
		uint32_t job = bd->jobs[j];
		size_t at = job >> 4, end = at + (job & JOB_COUNT);
		/* the corners of the next leaf's triangles fetched ahead (their
		 * rows were, for the leaf before this one) */
		if (j + 1 < bd->njobs) {
			uint32_t next = bd->jobs[j + 1];
			for (size_t i = next >> 4; i < (next >> 4) + (next & JOB_COUNT); i++) {
				const struct mesh *m = bd->shapes[ref_object(&bd->refs[i])].w.mesh;
				const uint32_t *t = m->tri[ref_prim(&bd->refs[i])];
				for (int k = 0; k < 3; k++)
					__builtin_prefetch(&m->pos[t[k]]);
			}
		}
		/* as make_leaf: the rows of the next eight references fetched
		 * ahead */
		size_t ahead = end + 2 * BVH_WIDTH < bd->end ? end + 2 * BVH_WIDTH : bd->end;
		double v[3][3][BVH_WIDTH];
		uint32_t object[BVH_WIDTH], prim[BVH_WIDTH];
		leaf_corners(bd->shapes, bd->refs, at, end, ahead, v, object, prim);
		if (job & JOB_EXACT)
			store_block_float(&b->trisf[trif++], v, object, prim);
		else
			store_block(&b->tris[tri++], v, object, prim);
	}
	memcpy(b->nodes + o.node, p->nodes, p->nnodes * sizeof *p->nodes);
	if (p->nprims)
		memcpy(b->prims + o.prim, p->prims, p->nprims * sizeof *p->prims);
	for (size_t i = o.node; i < o.node + p->nnodes; i++)
		for (uint32_t j = 0; j < b->nodes[i].nchild; j++)
			b->nodes[i].child[j] = relocate(b->nodes[i].child[j], &o);
	b->nodes[st->parent].child[st->child] = relocate(st->ref, &o);
	return NULL;
}

/* The root's children split once more (build_node's first step), side
 * by side: the grandchildren are the parts then built apart. */
struct middle {
	struct builder *bd;
	struct range r;
	struct range g[BVH_WIDTH];
	int n; /* 0: the root's child is a leaf */
};

static void *middle_run(void *arg)
{
	struct middle *m = arg;
	if (m->n)
		m->n = split_children(m->bd, &m->r, m->g);
	return NULL;
}

/* Lays the parts out in b as build_node would have made them, depth
 * first: each middle node (a root's child that is no leaf) followed by
 * its parts in order, each part's nodes and blocks in one piece; writes
 * the middle nodes, then copies the parts in, their references moved. */
static bool merge(struct builder *bd, struct middle mid[BVH_WIDTH], int nmid,
		  struct subtree *st, int npart)
{
	struct bvh *b = bd->bvh;
	size_t nodes = b->nnodes, tris = b->ntris4, trisf = b->ntris4f, prims = b->nprims;
	size_t middle_node[BVH_WIDTH];
	int p = 0;
	for (int k = 0; k < nmid; k++) {
		if (!mid[k].n)
			continue;
		middle_node[k] = nodes++;
		for (int g = 0; g < mid[k].n; g++, p++) {
			if (!st[p].bd.ok)
				return false;
			st[p].into = b;
			st[p].parent = middle_node[k];
			st[p].child = g;
			st[p].node_off = nodes;
			st[p].tri_off = tris;
			st[p].trif_off = trisf;
			st[p].prim_off = prims;
			nodes += st[p].part.nnodes;
			tris += st[p].part.ntris4;
			trisf += st[p].part.ntris4f;
			prims += st[p].part.nprims;
		}
	}
	if (!resize((void **)&b->nodes, b->nnodes, &b->cap_nodes, nodes, sizeof *b->nodes) ||
	    !resize((void **)&b->tris, b->ntris4, &b->cap_tris4, tris, sizeof *b->tris) ||
	    !resize((void **)&b->trisf, b->ntris4f, &b->cap_tris4f, trisf, sizeof *b->trisf))
		return false;
	if (prims > b->cap_prims) {
		void *q = realloc(b->prims, prims * sizeof *b->prims);
		if (!q)
			return false;
		b->prims = q;
		b->cap_prims = prims;
	}
	for (int k = 0; k < nmid; k++) {
		if (!mid[k].n)
			continue;
		struct bvh_node *m = &b->nodes[middle_node[k]];
		node_clear(m);
		m->nchild = (uint32_t)mid[k].n;
		for (int g = 0; g < mid[k].n; g++)
			set_child_box(m, g, &mid[k].g[g].box);
		b->nodes[0].child[k] = (uint32_t)middle_node[k];
	}
	bvh_run_all(merge_run, st, sizeof *st, npart, bd->threads);
	b->nnodes = nodes;
	b->ntris4 = tris;
	b->ntris4f = trisf;
	b->nprims = prims;
	return true;
}

/* One half of the root's first split, split again (unless a leaf). */
struct half {
	struct builder *bd;
	struct range r, c[2];
	int n;
};

static void *half_run(void *arg)
{
	struct half *h = arg;
	h->n = 1;
	h->c[0] = h->r;
	if (!is_leaf(h->bd, &h->r)) {
		sah_split(h->bd->refs, h->bd->codes + h->r.begin, h->bd->bvh->simd, 1, &h->r,
			  &h->c[0], &h->c[1]);
		h->n = 2;
	}
	return NULL;
}

/* The root made here: the whole split in two, each half split in two
 * again side by side (each touches only its own part of refs), the four
 * subtrees built in parallel, then appended to b, laid out subtree by
 * subtree. (build_node would split the larger of the halves' halves
 * last; splitting both halves lets the second level run in parallel.) */
static void build_root_parallel(struct builder *bd, const struct range *all)
{
	struct bvh *b = bd->bvh;
	struct half h[2] = {{.bd = bd}, {.bd = bd}};
	/* the root's binning shared by the threads (the halves' run side by
	 * side already) */
	sah_split(bd->refs, bd->codes + all->begin, b->simd, bd->threads, all, &h[0].r,
		  &h[1].r);
	bvh_run_all(half_run, h, sizeof *h, 2, bd->threads);
	struct range c[BVH_WIDTH];
	int n = 0;
	for (int k = 0; k < 2; k++)
		for (int j = 0; j < h[k].n; j++)
			c[n++] = h[k].c[j];
	size_t idx;
	if (!alloc_node(bd, &idx))
		return;
	b->nodes[0].nchild = (uint32_t)n;
	for (int k = 0; k < n; k++)
		set_child_box(&b->nodes[0], k, &c[k].box);
	struct middle mid[BVH_WIDTH];
	for (int k = 0; k < n && bd->ok; k++) {
		mid[k] = (struct middle){.bd = bd, .r = c[k], .n = 1};
		if (is_leaf(bd, &c[k])) {
			b->nodes[0].child[k] = make_leaf(bd, &c[k]);
			mid[k].n = 0;
		}
	}
	if (!bd->ok)
		return;
	bvh_run_all(middle_run, mid, sizeof *mid, n, bd->threads);
	/* the parts: every grandchild, leaf or not, in order */
	struct subtree st[BVH_WIDTH * BVH_WIDTH];
	memset(st, 0, sizeof st);
	int np = 0;
	for (int k = 0; k < n; k++)
		for (int g = 0; g < mid[k].n; g++, np++) {
			st[np].used = true;
			st[np].part.simd = b->simd;
			st[np].bd = (struct builder){.shapes = bd->shapes,
						     .refs = bd->refs,
						     .codes = bd->codes,
						     .end = mid[k].g[g].end,
						     .bvh = &st[np].part,
						     .threads = bd->threads,
						     .ok = true,
						     .defer = true};
			st[np].r = mid[k].g[g];
		}
	/* the parts' nodes in windows of one block (in huge pages: arrays of
	 * their own, a megabyte or two each, faulted 3 700 small pages on the
	 * dragon), room for the usual one node per six references; a part
	 * that needs more moves to an array of its own. The blocks are
	 * written straight into the whole tree's arrays (merge_run). */
	size_t window = 0;
	for (int k = 0; k < np; k++)
		window += count(&st[k].r) / 6 + 1;
	struct bvh_node *block = big_alloc(window * sizeof *block);
	if (!block) {
		bd->ok = false;
		return;
	}
	window = 0;
	for (int k = 0; k < np; k++) {
		st[k].part.nodes = block + window;
		st[k].part.cap_nodes = count(&st[k].r) / 6 + 1;
		st[k].bd.nodes_borrowed = true;
		window += st[k].part.cap_nodes;
	}
	/* the biggest first, so that the threads finish together */
	struct subtree *order[BVH_WIDTH * BVH_WIDTH];
	for (int k = 0; k < np; k++) {
		int at = k;
		while (at > 0 && count(&order[at - 1]->r) < count(&st[k].r)) {
			order[at] = order[at - 1];
			at--;
		}
		order[at] = &st[k];
	}
	bvh_run_all(subtree_run_at, order, sizeof *order, np, bd->threads);
	if (!merge(bd, mid, n, st, np))
		bd->ok = false;
	for (int k = 0; k < np; k++) {
		if (!st[k].bd.nodes_borrowed)
			free(st[k].part.nodes);
		free(st[k].part.tris);
		free(st[k].part.trisf);
		free(st[k].part.prims);
		free(st[k].bd.jobs);
	}
	free(block);
}

/* The root split four ways first, its subtrees built apart (on threads
 * when there are processors for them): only for big scenes, where the
 * build takes long enough to pay for the threads. Decided by the size
 * alone, so that the tree is the same for any number of threads. */
#define PARALLEL_MIN 65536

/* A share of the reference array to fill: refs[begin .. end), and the
 * bounds of its boxes and centroids. */
/* The threads of a build: the processors, up to BVH_THREADS_MAX. */
static int build_threads(void)
{
	long n = sysconf(_SC_NPROCESSORS_ONLN);
	return n < 1 ? 1 : n > BVH_THREADS_MAX ? BVH_THREADS_MAX : (int)n;
}

bool bvh_simd_available(void)
{
#if (defined(__x86_64__) || defined(__i386__)) && defined(__GNUC__)
	__builtin_cpu_init();
	return __builtin_cpu_supports("avx2");
#else
	return false;
#endif
}

struct bvh *bvh_build(const struct shape *shapes, size_t nshapes, struct srt_error *err)
{
	return bvh_build_threads(shapes, nshapes, build_threads(), err);
}

struct bvh *bvh_build_threads(const struct shape *shapes, size_t nshapes, int threads,
			      struct srt_error *err)
{
	struct bvh *b = calloc(1, sizeof *b);
	threads = threads < 1 ? 1 : threads > BVH_THREADS_MAX ? BVH_THREADS_MAX : threads;
	struct builder bd = {.shapes = shapes, .bvh = b, .threads = threads, .ok = true};
	if (!b)
		goto nomem;
	const char *no_simd = getenv("SEWERRT_NO_SIMD");
	b->simd = bvh_simd_available() && !(no_simd && *no_simd && strcmp(no_simd, "0"));

	size_t n = 0;
	for (size_t i = 0; i < nshapes; i++) {
		size_t k = shape_prim_count(&shapes[i]);
		if (shape_has_triangles(&shapes[i]))
			b->ntriangles += k;
		n += k;
		if (n > BVH_INDEX_MAX) {
			bvh_destroy(b);
			error_fail(err, SRT_ERR_INVALID,
				 "scene: more than %u primitives", BVH_INDEX_MAX);
			return NULL;
		}
	}
	b->nprimitives = n;
	bd.end = n;
	if (n == 0)
		return b;
	/* the codes after the references, in the same huge pages: alone,
	 * below big_alloc's 4 MB, they faulted 850 small pages */
	bd.refs = big_alloc(n * (sizeof *bd.refs + sizeof *bd.codes));
	if (!bd.refs)
		goto nomem;
	bd.codes = (uint32_t *)(bd.refs + n);
	bool parallel = n >= PARALLEL_MIN;
	/* the root alone here when the subtrees come in parts */
	if (parallel)
		presize(b, 1, 1);
	else
		presize(b, n, b->ntriangles);
	if (!b->tris || !b->trisf || !b->nodes)
		goto nomem;

	struct range all = {0, n, box_empty(), box_empty(), 0};
	bvh_refs_fill(shapes, nshapes, bd.refs, n, parallel ? threads : 1, threads, b->simd, &all);
	if (is_leaf(&bd, &all)) { /* the root is always a node */
		size_t idx;
		if (alloc_node(&bd, &idx)) {
			b->nodes[0].nchild = 1;
			set_child_box(&b->nodes[0], 0, &all.box);
			uint32_t leaf = make_leaf(&bd, &all);
			b->nodes[0].child[0] = leaf;
		}
	} else if (parallel) {
		build_root_parallel(&bd, &all);
	} else {
		build_node(&bd, &all);
	}
	if (!bd.ok || !fit(b))
		goto nomem;
	free(bd.refs);
	return b;
nomem:
	free(bd.refs);
	bvh_destroy(b);
	error_fail(err, SRT_ERR_NOMEM, "out of memory building the BVH");
	return NULL;
}

void bvh_destroy(struct bvh *b)
{
	if (!b)
		return;
	free(b->nodes);
	free(b->tris);
	free(b->trisf);
	free(b->prims);
	free(b);
}

size_t bvh_memory_bytes(const struct bvh *b)
{
	if (!b)
		return 0;
	return sizeof *b + b->cap_nodes * sizeof *b->nodes + b->cap_tris4 * sizeof *b->tris +
	       b->cap_tris4f * sizeof *b->trisf + b->cap_prims * sizeof *b->prims;
}
