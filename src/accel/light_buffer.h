/* The light buffer of Haines and Greenberg ("The Light Buffer: A
 * Shadow-Testing Accelerator", IEEE CG&A 6(9), 1986): for each light, a
 * cube of directions around its centre, each face cut into cells, each
 * cell listing the shapes that can cross a segment whose direction from
 * the light lies in the cell. A shadow ray towards the light (to a point
 * light, or to a sample of an area light) then tests its cell's few
 * shapes, most often none, instead of walking the hierarchy; in scenes of
 * few objects and point lights (the thesis's) that walk was a quarter of
 * the render.
 *
 * Exact: a cell lists every shape whose bounds, widened by w (below),
 * meet the cell's pyramid of directions widened by LIGHT_BUFFER_MARGIN, so
 * a shape missing from the list cannot cross the segment; the listed ones
 * get the same primitive test the hierarchy's leaves do. Only spheres and
 * boards are listed: a cell that a mesh may cross, or that would list
 * more than LIGHT_BUFFER_MAX_LIST shapes, answers "ask the hierarchy".
 *
 * The segment. A shadow ray starts off the surface (ray_offset_origin) and
 * runs its distance to the light, so its end e is near the light L but
 * not on it. Every point of the segment from o to e lies within |e - L|
 * of the ray from L through o (q - L = (1 - s)(o - L) + s (e - L)), so
 * with bounds widened by w >= |e - L| the cell of o - L is the one to
 * ask; light_buffer_cell checks |e - L| <= 0.9 w for each ray and answers
 * "ask the hierarchy" for a ray it cannot vouch for. For a point light w
 * is eta, a millionth of the scene's size, far above the offsets; an area
 * light's samples end on its surface, within its reach r of its centre
 * (a sphere's radius, half a rectangle's two edges), and its w is
 * (r + eta) / 0.9: the same argument, with cells that list more. */
#ifndef SRT_ACCEL_LIGHT_BUFFER_H
#define SRT_ACCEL_LIGHT_BUFFER_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>

#include "core/error.h"
#include "geometry/shape.h"

#define LIGHT_BUFFER_SIDE 32     /* cells along a cube face's side */
#define LIGHT_BUFFER_MAX_LIST 16 /* longer lists: the hierarchy is faster */
/* A build takes about 0.3 ms a light and 2 us more a shape (10 to 170
 * spheres: 0.29 to 0.59 ms); a scene beyond these has no light buffer,
 * and its shadow rays walk the hierarchy, which a scene of more shapes
 * needs anyway. */
#define LIGHT_BUFFER_MAX_SHAPES 256
#define LIGHT_BUFFER_MAX_LIGHTS 64
/* widening of a cell's bounds in face coordinates (of extent 2), far above
 * the rounding of a direction's cell (a few ulps) */
#define LIGHT_BUFFER_MARGIN 1e-9

#define LIGHT_BUFFER_CELLS (6 * LIGHT_BUFFER_SIDE * LIGHT_BUFFER_SIDE) /* a light */
#define LIGHT_BUFFER_ASK UINT32_MAX /* a cell's count: ask the hierarchy */

/* Its inside, here for the inline look-up below (built by
 * accel/light_buffer.c alone). */
struct light_buffer_cell {
	uint32_t first, count; /* in list */
};

/* A listed shape, and a lower bound of the distance from the light to
 * any point of it less 2 eta (rounded down): a shadow ray shorter than it
 * cannot reach the shape, wherever its direction points (a shape beneath
 * the point being shaded, such as the floor under a sphere). */
struct light_buffer_entry {
	uint32_t shape;
	float near;
};

struct light_buffer {
	size_t nlights;
	double eta;    /* a millionth of the scene's extent */
	struct vec3 *pos;
	double *widen; /* a light's w (above) */
	struct light_buffer_cell *cells; /* LIGHT_BUFFER_CELLS a light */
	struct light_buffer_entry *list;
	size_t nlist, cap_list;
};

/* Builds the buffers of the n lights at pos, of reach reach[] (0: a
 * point), over the placed shapes.
 * *out is NULL (and the call true) when the scene is beyond
 * LIGHT_BUFFER_MAX_SHAPES or _LIGHTS or has no light; false with err set when out of
 * memory. */
bool light_buffer_build(const struct shape *shapes, size_t nshapes, const struct vec3 *pos,
			const double *reach, size_t nlights, struct light_buffer **out,
			struct srt_error *err);
void light_buffer_destroy(struct light_buffer *lb);

/* The shapes a shadow ray r (from near a surface to light light, its end
 * r->origin + r->tmax r->dir at the light's centre or at a point of its
 * surface) may cross: *n of them, in increasing order of shape; the
 * caller skips those whose near exceeds the segment's length r->tmax
 * |r->dir| (render/query.c); NULL
 * when the hierarchy must answer (see above). Inline: it runs for every
 * shadow ray. */
static inline const struct light_buffer_entry *light_buffer_cell(const struct light_buffer *lb, size_t light,
						const struct ray *r, uint32_t *n)
{
	if (!lb || light >= lb->nlights || !(r->tmin >= 0.0))
		return NULL;
	struct vec3 L = lb->pos[light], o = r->origin, d = r->dir;
	double t = r->tmax;
	/* the segment's end e against the light: |e - L| <= 0.9 w, with
	 * room for the rounding of e itself: a few ulps of |o| and of |t d|,
	 * which is within w of |L - o|; the second test keeps |o| (and t)
	 * under 1e12 eta, and |L| is under 1e6 eta. NaN fails both. */
	double ex = o.x + t * d.x - L.x, ey = o.y + t * d.y - L.y, ez = o.z + t * d.z - L.z;
	double lim = 0.9 * lb->widen[light];
	if (!(ex * ex + ey * ey + ez * ez <= lim * lim &&
	      fabs(o.x) + fabs(o.y) + fabs(o.z) + t <= 1e12 * lb->eta))
		return NULL;
	/* the cell of q = o - L: its face by the largest component, (qm),
	 * the next two in cyclic order (qa, qb) its coordinates */
	double qx = o.x - L.x, qy = o.y - L.y, qz = o.z - L.z;
	double ax = fabs(qx), ay = fabs(qy), az = fabs(qz);
	double qm, qa, qb;
	int f;
	if (ax >= ay && ax >= az)
		qm = qx, qa = qy, qb = qz, f = 0;
	else if (ay >= az)
		qm = qy, qa = qz, qb = qx, f = 2;
	else
		qm = qz, qa = qx, qb = qy, f = 4;
	/* an origin within 2^-1000 of the light (or on it, or NaN) asks the
	 * hierarchy: below 2^-1020, S / 2 / big would be +inf and the cell's
	 * index the conversion of inf or NaN to int, undefined behaviour */
	double big = fabs(qm);
	if (!(big >= 0x1p-1000))
		return NULL;
	f += qm < 0.0;
	double k = 0.5 * LIGHT_BUFFER_SIDE / big; /* u in [-1, 1] to [0, S] */
	int i = (int)(qa * k + 0.5 * LIGHT_BUFFER_SIDE);
	int j = (int)(qb * k + 0.5 * LIGHT_BUFFER_SIDE);
	i = i < 0 ? 0 : i >= LIGHT_BUFFER_SIDE ? LIGHT_BUFFER_SIDE - 1 : i;
	j = j < 0 ? 0 : j >= LIGHT_BUFFER_SIDE ? LIGHT_BUFFER_SIDE - 1 : j;
	const struct light_buffer_cell *cl =
		&lb->cells[light * LIGHT_BUFFER_CELLS +
			   (size_t)((f * LIGHT_BUFFER_SIDE + i) * LIGHT_BUFFER_SIDE + j)];
	if (cl->count == LIGHT_BUFFER_ASK)
		return NULL;
	*n = cl->count;
	return lb->list + cl->first;
}

#endif
