/* A bounding volume hierarchy over every primitive of a list of placed
 * shapes (geometry/shape.h: each sphere, each board, each triangle of each
 * mesh): four children a
 * node (a BVH4, as in Embree), built by a binned surface-area heuristic
 * (Wald, "On fast construction of SAH-based bounding volume hierarchies",
 * IRT 2007). A node holds its four children's boxes structure-of-arrays
 * (single precision, rounded outwards), widened to double so that one
 * AVX2 register holds one plane of all four; leaves hold up to four
 * triangles the same way in double, tested four at once by the watertight
 * test (geometry/triangle_wt.h); a block whose vertex coordinates are all
 * floats exactly (every mesh read from a file as float and placed without
 * a transform, or with an exactly representable one) is kept in single
 * precision and widened back on load, the same doubles at 55% of the
 * bytes. Spheres and boards sit in small generic
 * leaves tested by their own kernels. The build runs the root's subtrees
 * on threads of their own for big scenes. */
#ifndef SRT_ACCEL_BVH_H
#define SRT_ACCEL_BVH_H

#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "accel/view.h"

#define BVH_WIDTH 4
#define BVH_LEAF_MAX 4 /* primitives a leaf, one triangle block */

/* A child reference: an inner node's index, or a leaf. A triangle leaf is
 * LEAF | block index into tris, or LEAF | FLOAT | block index into trisf;
 * a generic leaf is LEAF | GENERIC | first << 2 | (count - 1) into the
 * generic primitive list (its bit 29 is first's, FLOAT is read only
 * without GENERIC). */
#define BVH_LEAF 0x80000000u
#define BVH_GENERIC 0x40000000u
#define BVH_FLOAT 0x20000000u
#define BVH_INDEX_MAX 0x0fffffffu

/* 128 bytes, two cache lines: the children's boxes as lo[axis][child],
 * hi[axis][child], in single precision rounded outwards (a coordinate
 * beyond float's range becomes an infinite bound, which the slab test
 * takes without NaN). The kernels widen them to double before the slab
 * test, so the ray stays in double precision; half the node of double
 * boxes means half the memory traffic of a traversal. */
struct bvh_node {
	_Alignas(64) float lo[3][BVH_WIDTH];
	float hi[3][BVH_WIDTH];
	uint32_t child[BVH_WIDTH];
	uint32_t nchild; /* children fill lanes 0 .. nchild - 1; the boxes of
			    the lanes after are lo = +inf, hi = -inf, which the
			    slab test misses whatever the direction's signs */
	uint32_t pad_[3];
};

/* Four triangles as v[vertex][axis][lane]; unused lanes hold NaN
 * vertices, which no ray hits. 320 bytes, double precision: the
 * watertight test runs on the mesh's own vertices. */
struct bvh_tri4 {
	_Alignas(64) double v[3][3][BVH_WIDTH];
	uint32_t object[BVH_WIDTH];
	uint32_t prim[BVH_WIDTH];
};

/* struct bvh_tri4 in single precision, for vertices that are floats
 * exactly ((double)(float)x == x for every coordinate; NaN padding
 * counts): the kernels widen them to double on load, exactly, and test
 * the same doubles as a bvh_tri4 of them would. 176 bytes, 16-byte
 * aligned (a lane row is one SSE load), no padding to a cache line. */
struct bvh_tri4f {
	_Alignas(16) float v[3][3][BVH_WIDTH];
	uint32_t object[BVH_WIDTH];
	uint32_t prim[BVH_WIDTH];
};

/* Is x a float exactly ((double)(float)x == x, infinities included, NaN
 * not)? Read from x's bits: a float has 24 significant bits and
 * exponents -126 .. 127, its subnormals down to 2^-149. Not written as
 * the round trip: GCC 12.2 at -O2 drops a (double)(float) pair from the
 * lanes its SLP vectorizer packs together (a loop storing the round trip
 * of each vertex's x, y and z rounded z alone), and the build must not
 * depend on that not reaching a comparison. */
static inline bool bvh_float_exact(double x)
{
	uint64_t u;
	memcpy(&u, &x, sizeof u);
	int biased = (int)(u >> 52 & 0x7ff);
	uint64_t mant = u & (((uint64_t)1 << 52) - 1);
	if (biased == 0x7ff)
		return mant == 0; /* infinite: a float; NaN: no */
	if (biased == 0)
		return mant == 0; /* zero; a double's subnormals are below float's */
	int e = biased - 1023;
	if (e > 127 || e < -149)
		return false;
	/* the low bits below float's last place must be zero: 29 of them
	 * for a normal float, more for a subnormal (last place 2^-149) */
	int low = e >= -126 ? 29 : -97 - e;
	return (mant & (((uint64_t)1 << low) - 1)) == 0;
}

/* A primitive of a generic leaf: a shape and, for meshes, a triangle. */
struct bvh_prim {
	uint32_t object, prim;
};

struct bvh {
	struct bvh_node *nodes; /* nodes[0] is the root */
	size_t nnodes, cap_nodes;
	struct bvh_tri4 *tris;  /* blocks of doubles */
	size_t ntris4, cap_tris4;
	struct bvh_tri4f *trisf; /* blocks of floats (BVH_FLOAT) */
	size_t ntris4f, cap_tris4f;
	struct bvh_prim *prims;
	size_t nprims, cap_prims;
	size_t ntriangles;      /* triangles over all meshes */
	size_t nprimitives;     /* all primitives, triangles included */
	bool simd;              /* use the AVX2 kernels (machine has them and
				   SEWERRT_NO_SIMD is unset at commit) */
};

/* Builds the hierarchy over n placed shapes (shape_place), which the
 * queries are then given again. NULL with err set when out of memory. */
struct bvh *bvh_build(const struct shape *shapes, size_t n, struct srt_error *err);
/* bvh_build on at most threads threads (bvh_build takes the processors,
 * up to 16): the same tree, byte for byte, for any number. */
struct bvh *bvh_build_threads(const struct shape *shapes, size_t n, int threads,
			      struct srt_error *err);
void bvh_destroy(struct bvh *b);

/* Bytes the hierarchy holds (nodes, both kinds of triangle blocks,
 * generic leaves). */
size_t bvh_memory_bytes(const struct bvh *b);

/* Does this machine have the vector kernels? */
bool bvh_simd_available(void);

/* The queries of accel/query.h through the hierarchy. */
bool bvh_intersect(const struct bvh *b, const struct shape *shapes, struct ray *r,
		   struct hit *h);
/* The closest hits of n <= BVH_PACKET_MAX coherent rays (a block of
 * pixels' primary rays), the tree walked once for all of them
 * (accel/bvh_packet.c): ray by ray the very answer of bvh_intersect (t,
 * object, prim, alpha, beta bit for bit; r[i].tmax shrinks on a hit).
 * Returns the bit mask of the rays that hit. */
#define BVH_PACKET_MAX 16
unsigned bvh_intersect_packet(const struct bvh *b, const struct shape *shapes,
			      struct ray *r, struct hit *h, int n);
/* blocker (may be NULL): the shape whose crossing filter accepted. */
bool bvh_occluded(const struct bvh *b, const struct shape *shapes, const struct ray *r,
		  hit_filter filter, void *ctx, int *blocker);

#endif
