/* The light buffer (accel/light_buffer.h). A cube face f looks along
 * axis m = f / 2, towards + for even f and - for odd; its face
 * coordinates are u = q_a / |q_m|, v = q_b / |q_m| in [-1, 1], with a, b
 * the two other axes in cyclic order, for q a direction from the light.
 * Cell (i, j) of a face holds u in [-1 + 2i/S, -1 + 2(i+1)/S] and v
 * likewise: a pyramid with its apex at the light, bounded by four planes
 * through it. */
#include "accel/light_buffer.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define S LIGHT_BUFFER_SIDE
#define CELLS LIGHT_BUFFER_CELLS
#define ASK LIGHT_BUFFER_ASK
#define BLOCK 8 /* cells a side of the build's first level */

static double comp(struct vec3 q, int axis)
{
	return axis == 0 ? q.x : axis == 1 ? q.y : q.z;
}

/* A shape's bounds as the cells see them: a ball and, for boards, their
 * box, both widened by the light's w, relative to the light. */
struct bounds {
	struct vec3 c; /* the ball's centre - light */
	double r;
	bool has_box;
	double lo[3], hi[3]; /* the box - light */
	bool listable;       /* a sphere or a board (one primitive) */
	float near;          /* light_buffer_entry's */
};

/* The pyramid of directions of face f with u in [u0, u1] and v in
 * [v0, v1], widened by the margin: q_a >= u0 sg q_m, q_a <= u1 sg q_m and
 * so for v (the four together also give sg q_m >= 0), as the planes
 * through the light n . q >= 0. */
struct pyramid {
	double n[4][3];
	double len[4]; /* |n| */
};

static void pyramid_of(int f, double u0, double u1, double v0, double v1, struct pyramid *p)
{
	int m = f / 2, a = (m + 1) % 3, b = (m + 2) % 3;
	double sg = f % 2 ? -1.0 : 1.0;
	u0 -= LIGHT_BUFFER_MARGIN, v0 -= LIGHT_BUFFER_MARGIN;
	u1 += LIGHT_BUFFER_MARGIN, v1 += LIGHT_BUFFER_MARGIN;
	memset(p, 0, sizeof *p);
	p->n[0][a] = 1.0, p->n[0][m] = -u0 * sg;
	p->n[1][a] = -1.0, p->n[1][m] = u1 * sg;
	p->n[2][b] = 1.0, p->n[2][m] = -v0 * sg;
	p->n[3][b] = -1.0, p->n[3][m] = v1 * sg;
	for (int k = 0; k < 4; k++)
		p->len[k] = sqrt(p->n[k][0] * p->n[k][0] + p->n[k][1] * p->n[k][1] +
				 p->n[k][2] * p->n[k][2]);
}

/* May the shape meet the pyramid? Not when it lies wholly on the negative
 * side of one of its planes: its ball farther than its radius, or every
 * corner of its box. */
static bool meets(const struct bounds *b, const struct pyramid *p)
{
	for (int k = 0; k < 4; k++) {
		const double *n = p->n[k];
		double g = n[0] * b->c.x + n[1] * b->c.y + n[2] * b->c.z;
		if (g < -b->r * p->len[k])
			return false;
		if (b->has_box) {
			/* the largest value of n . q over the box's corners */
			double gmax = 0.0;
			for (int i = 0; i < 3; i++)
				gmax += n[i] >= 0.0 ? n[i] * b->hi[i] : n[i] * b->lo[i];
			if (gmax < 0.0)
				return false;
		}
	}
	return true;
}

static bool push(struct light_buffer *lb, uint32_t v, float near)
{
	if (lb->nlist == lb->cap_list) {
		size_t cap = lb->cap_list ? 2 * lb->cap_list : 256;
		struct light_buffer_entry *p = realloc(lb->list, cap * sizeof *p);
		if (!p)
			return false;
		lb->list = p;
		lb->cap_list = cap;
	}
	lb->list[lb->nlist++] = (struct light_buffer_entry){.shape = v, .near = near};
	return true;
}

static void bounds_of(const struct shape *sh, struct vec3 light, double w, struct bounds *b)
{
	b->c = v3_sub(sh->bound.center, light);
	b->r = sh->bound.radius + w;
	b->listable = sh->kind == SHAPE_SPHERE || sh->kind == SHAPE_BOARD;
	b->has_box = sh->kind == SHAPE_BOARD;
	if (sh->kind == SHAPE_SPHERE) { /* its own ball is tighter than its bound */
		b->c = v3_sub(sh->w.sphere.center, light);
		b->r = sh->w.sphere.radius + w;
	}
	/* the nearest point's distance: of the ball, or the box's if larger */
	double near = v3_len(b->c) - b->r;
	if (b->has_box) {
		double lo[3], hi[3], gap2 = 0.0;
		shape_prim_bounds(sh, 0, lo, hi);
		for (int k = 0; k < 3; k++) {
			b->lo[k] = lo[k] - comp(light, k) - w;
			b->hi[k] = hi[k] - comp(light, k) + w;
			double gap = b->lo[k] > 0.0 ? b->lo[k] : b->hi[k] < 0.0 ? -b->hi[k] : 0.0;
			gap2 += gap * gap;
		}
		near = fmax(near, sqrt(gap2));
	}
	/* less w again (the segment's end may stray w from the light) and
	 * a relative 1e-12 for the rounding here, then down to a float */
	near = (near - w) * (1.0 - 1e-12);
	float f = (float)near;
	if ((double)f > near)
		f = nextafterf(f, -INFINITY);
	b->near = near > 0.0 ? f : 0.0f;
}

/* Face coordinate of cell boundary i (0 .. S). */
static double face_at(int i)
{
	return -1.0 + 2.0 * i / S;
}

/* Lists in cell (i, j) of face f those of the block's nnear shapes near[]
 * that may meet it, or marks it ASK. False when out of memory. */
static bool fill_cell(struct light_buffer *lb, struct light_buffer_cell *cl, int f, int i, int j,
		      const struct bounds *bs, const uint32_t *near, size_t nnear)
{
	struct pyramid p;
	pyramid_of(f, face_at(i), face_at(i + 1), face_at(j), face_at(j + 1), &p);
	cl->first = (uint32_t)lb->nlist;
	cl->count = 0;
	for (size_t k = 0; k < nnear; k++) {
		const struct bounds *b = &bs[near[k]];
		if (!meets(b, &p))
			continue;
		if (!b->listable || cl->count == LIGHT_BUFFER_MAX_LIST) {
			cl->count = ASK;
			lb->nlist = cl->first; /* drop what it had */
			return true;
		}
		if (!push(lb, near[k], b->near))
			return false;
		cl->count++;
	}
	return true;
}

bool light_buffer_build(const struct shape *shapes, size_t nshapes, const struct vec3 *pos,
			const double *reach, size_t nlights, struct light_buffer **out,
			struct srt_error *err)
{
	*out = NULL;
	if (nlights == 0 || nshapes == 0 || nshapes > LIGHT_BUFFER_MAX_SHAPES ||
	    nlights > LIGHT_BUFFER_MAX_LIGHTS)
		return true;
	/* eta: a millionth of the scene's extent, against shadow rays' ends
	 * that miss their light by SRT_OFFSET_REL (1e-9) of their scale */
	double extent = 1.0;
	for (size_t i = 0; i < nshapes; i++)
		extent = fmax(extent, v3_maxabs(shapes[i].bound.center) + shapes[i].bound.radius);
	for (size_t k = 0; k < nlights; k++)
		extent = fmax(extent, v3_maxabs(pos[k]) + reach[k]);
	if (!(extent <= 1e150))
		return true; /* no finite widening to speak of */
	struct light_buffer *lb = calloc(1, sizeof *lb);
	struct bounds *bs = malloc(nshapes * sizeof *bs);
	if (lb) {
		lb->nlights = nlights;
		lb->eta = 1e-6 * extent;
		lb->pos = malloc(nlights * sizeof *lb->pos);
		lb->widen = malloc(nlights * sizeof *lb->widen);
		lb->cells = malloc(nlights * CELLS * sizeof *lb->cells);
		/* allocated even if no cell lists a shape (a scene of meshes):
		 * an empty cell's list is then still a pointer, not NULL, which
		 * light_buffer_cell returns for "ask the hierarchy" */
		lb->cap_list = 256;
		lb->list = malloc(lb->cap_list * sizeof *lb->list);
	}
	uint32_t *near = malloc(nshapes * sizeof *near);
	bool ok = lb && bs && near && lb->pos && lb->widen && lb->cells && lb->list;
	for (size_t k = 0; ok && k < nlights; k++) {
		lb->pos[k] = pos[k];
		/* w of light_buffer.h; 1 + 1e-9 against the rounding of the
		 * sample points on the light's surface */
		lb->widen[k] = (reach[k] * (1.0 + 1e-9) + lb->eta) / 0.9;
		for (size_t i = 0; i < nshapes; i++)
			bounds_of(&shapes[i], pos[k], lb->widen[k], &bs[i]);
		/* blocks of BLOCK x BLOCK cells first: a cell's shapes are among
		 * its block's, and most shapes meet few blocks */
		for (int blk = 0; ok && blk < 6 * (S / BLOCK) * (S / BLOCK); blk++) {
			int f = blk / ((S / BLOCK) * (S / BLOCK));
			int bi = blk / (S / BLOCK) % (S / BLOCK) * BLOCK, bj = blk % (S / BLOCK) * BLOCK;
			struct pyramid p;
			pyramid_of(f, face_at(bi), face_at(bi + BLOCK), face_at(bj), face_at(bj + BLOCK),
				   &p);
			size_t nnear = 0;
			for (size_t i = 0; i < nshapes; i++)
				if (meets(&bs[i], &p))
					near[nnear++] = (uint32_t)i;
			for (int i = bi; ok && i < bi + BLOCK; i++)
				for (int j = bj; ok && j < bj + BLOCK; j++)
					ok = fill_cell(lb, &lb->cells[k * CELLS + (size_t)((f * S + i) * S + j)],
						       f, i, j, bs, near, nnear);
		}
		ok = ok && lb->nlist < UINT32_MAX;
	}
	free(near);
	free(bs);
	if (!ok) {
		light_buffer_destroy(lb);
		return error_fail(err, SRT_ERR_NOMEM, "out of memory building the light buffer");
	}
	*out = lb;
	return true;
}

void light_buffer_destroy(struct light_buffer *lb)
{
	if (!lb)
		return;
	free(lb->pos);
	free(lb->widen);
	free(lb->cells);
	free(lb->list);
	free(lb);
}
