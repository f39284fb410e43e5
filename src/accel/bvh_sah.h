/* The pieces the BVH build shares between its files: primitive boxes,
 * the ranges of the reference array a node covers, and the binned-SAH
 * split of a range (accel/bvh_sah.c). */
#ifndef SRT_ACCEL_BVH_SAH_H
#define SRT_ACCEL_BVH_SAH_H

#include <math.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* Four lanes, the last unused, so that one AVX2 register holds a corner. */
struct box {
	_Alignas(32) double lo[4], hi[4];
};

/* A primitive while building: its box, and who it is in the spare lanes
 * (object in lo[3], prim in hi[3]; integers below 2^32 are exact doubles),
 * which keeps a reference at two vector loads. */
struct bref {
	struct box b;
};

static inline uint32_t ref_object(const struct bref *r)
{
	return (uint32_t)r->b.lo[3];
}

static inline uint32_t ref_prim(const struct bref *r)
{
	return (uint32_t)r->b.hi[3];
}

struct range {
	size_t begin, end;
	struct box box;  /* of the primitives */
	struct box cbox; /* of their centroids */
	int depth;
};

static inline struct box box_empty(void)
{
	return (struct box){{INFINITY, INFINITY, INFINITY, INFINITY},
			    {-INFINITY, -INFINITY, -INFINITY, -INFINITY}};
}

static inline void box_grow_point(struct box *b, const double p[3])
{
	for (int k = 0; k < 3; k++) {
		b->lo[k] = p[k] < b->lo[k] ? p[k] : b->lo[k];
		b->hi[k] = p[k] > b->hi[k] ? p[k] : b->hi[k];
	}
}

static inline void box_grow_box(struct box *b, const struct box *o)
{
	for (int k = 0; k < 4; k++) { /* four lanes: the compiler may pair them */
		b->lo[k] = o->lo[k] < b->lo[k] ? o->lo[k] : b->lo[k];
		b->hi[k] = o->hi[k] > b->hi[k] ? o->hi[k] : b->hi[k];
	}
}

static inline void centroid(const struct box *b, double c[3])
{
	for (int k = 0; k < 3; k++)
		c[k] = 0.5 * b->lo[k] + 0.5 * b->hi[k]; /* no overflow near 1e150 */
}

/* Half the surface area, extents scaled by s (so that the SAH sums stay
 * finite for boxes near SRT_MAX_COORD). */
static inline double half_area(const struct box *b, double s)
{
	double dx = (b->hi[0] - b->lo[0]) * s, dy = (b->hi[1] - b->lo[1]) * s,
	       dz = (b->hi[2] - b->lo[2]) * s;
	if (!(dx >= 0.0)) /* an empty box */
		return 0.0;
	return dx * dy + dy * dz + dz * dx;
}

/* Splits in (more than one primitive) into two non-empty ranges l and r,
 * reordering refs[in->begin .. in->end); simd picks the AVX2 binning and
 * partition, which give the same split as the portable code. */
void sah_split(struct bref *refs, bool simd, const struct range *in, struct range *l,
	       struct range *r);

#endif
