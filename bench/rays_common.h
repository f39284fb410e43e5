/* What the two ray-throughput harnesses share (bench/rays.c for sewerrt,
 * bench/embree_rays.c for Embree 3), so both trace the very same rays:
 *
 * - the mesh, read from the binary PLY that bench/npm2ply.js writes;
 * - the primary rays: a pinhole camera framing the mesh's bounding sphere,
 *   side x side pixels, one ray through each pixel centre, in 8 x 8 tiles;
 * - the light the shadow rays go to;
 * - the ray file: sewerrt's harness writes its hit-or-miss answers and the
 *   shadow rays it made from its hits; Embree's harness reads the file,
 *   traces the same shadow rays and counts the answers that agree;
 * - timing, medians and a small thread pool (rays split in chunks taken
 *   from an atomic counter).
 *
 * Header-only: each harness is one C file plus this. */
#ifndef BENCH_RAYS_COMMON_H
#define BENCH_RAYS_COMMON_H

#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <sched.h>
#include <stdbool.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

/* A ray o + t d over [tmin, tmax], d of unit length. */
struct bench_ray {
	double o[3], d[3];
	double tmin, tmax;
};

struct bench_mesh {
	uint32_t nvert, ntri;
	float *pos;    /* 3 * nvert */
	uint32_t *tri; /* 3 * ntri */
};

static inline double bench_now(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static inline int bench_cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

/* The median of n values (sorts them). */
static inline double bench_median(double *v, int n)
{
	qsort(v, (size_t)n, sizeof *v, bench_cmp_double);
	return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static inline int bench_online_cpus(void)
{
	long n = sysconf(_SC_NPROCESSORS_ONLN);
	return n < 1 ? 1 : (int)n;
}

/* ---- the mesh ------------------------------------------------------------ */

/* Reads the exact layout npm2ply.js writes: binary_little_endian 1.0,
 * vertex x y z float, face "list uchar int". Returns 0, or -1 with a
 * message on stderr. */
static inline int bench_mesh_load(const char *path, struct bench_mesh *m)
{
	memset(m, 0, sizeof *m);
	FILE *f = fopen(path, "rb");
	if (!f) {
		fprintf(stderr, "%s: %s\n", path, strerror(errno));
		return -1;
	}
	char line[256];
	long nv = -1, nf = -1;
	int binary_le = 0, ended = 0;
	while (fgets(line, sizeof line, f)) {
		if (strncmp(line, "format binary_little_endian 1.0", 31) == 0)
			binary_le = 1;
		else if (sscanf(line, "element vertex %ld", &nv) == 1 ||
			 sscanf(line, "element face %ld", &nf) == 1)
			continue;
		else if (strncmp(line, "end_header", 10) == 0) {
			ended = 1;
			break;
		}
	}
	if (!binary_le || !ended || nv <= 0 || nf <= 0 || nv > UINT32_MAX / 3 ||
	    nf > UINT32_MAX / 3) {
		fprintf(stderr, "%s: not a binary PLY as bench/npm2ply.js writes\n", path);
		fclose(f);
		return -1;
	}
	m->nvert = (uint32_t)nv;
	m->ntri = (uint32_t)nf;
	m->pos = malloc((size_t)nv * 3 * sizeof *m->pos);
	m->tri = malloc((size_t)nf * 3 * sizeof *m->tri);
	if (!m->pos || !m->tri)
		goto fail;
	for (long k = 0; k < 3 * nv; k++) {
		unsigned char b[4];
		if (fread(b, 1, 4, f) != 4)
			goto fail;
		uint32_t u = (uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 |
			     (uint32_t)b[3] << 24;
		memcpy(&m->pos[k], &u, 4);
	}
	for (long t = 0; t < nf; t++) {
		unsigned char b[13];
		if (fread(b, 1, 13, f) != 13 || b[0] != 3)
			goto fail;
		for (int c = 0; c < 3; c++) {
			const unsigned char *p = b + 1 + 4 * c;
			uint32_t u = (uint32_t)p[0] | (uint32_t)p[1] << 8 |
				     (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
			if (u >= m->nvert)
				goto fail;
			m->tri[3 * t + c] = u;
		}
	}
	fclose(f);
	return 0;
fail:
	fprintf(stderr, "%s: truncated or malformed PLY body\n", path);
	fclose(f);
	free(m->pos);
	free(m->tri);
	memset(m, 0, sizeof *m);
	return -1;
}

static inline void bench_mesh_free(struct bench_mesh *m)
{
	free(m->pos);
	free(m->tri);
}

/* ---- the view and the light ---------------------------------------------- */

struct bench_view {
	double center[3], radius;     /* the bounding box's centre, half diagonal */
	double eye[3];
	double forward[3], right[3], up[3];
	double tan_half;              /* of the field of view */
	double light[3];
	int side;                     /* image side, a multiple of 8 */
};

static inline void bench_norm(double v[3])
{
	double l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
	v[0] /= l;
	v[1] /= l;
	v[2] /= l;
}

static inline void bench_cross(const double a[3], const double b[3], double out[3])
{
	out[0] = a[1] * b[2] - a[2] * b[1];
	out[1] = a[2] * b[0] - a[0] * b[2];
	out[2] = a[0] * b[1] - a[1] * b[0];
}

/* A 40 degree camera looking at the mesh from the front, a little from the
 * right and above (y is up in both meshes), far enough back that the
 * bounding sphere fills the view; the light up and to the left, so that
 * the mesh shadows itself. */
static inline void bench_view_init(struct bench_view *v, const struct bench_mesh *m,
				   int side)
{
	double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
	for (uint32_t k = 0; k < m->nvert; k++)
		for (int c = 0; c < 3; c++) {
			double x = m->pos[3 * k + c];
			lo[c] = x < lo[c] ? x : lo[c];
			hi[c] = x > hi[c] ? x : hi[c];
		}
	memset(v, 0, sizeof *v);
	double r2 = 0.0;
	for (int c = 0; c < 3; c++) {
		v->center[c] = 0.5 * (lo[c] + hi[c]);
		r2 += 0.25 * (hi[c] - lo[c]) * (hi[c] - lo[c]);
	}
	v->radius = sqrt(r2);
	v->side = side;
	v->tan_half = tan(20.0 * 3.14159265358979323846 / 180.0);
	double back[3] = {0.35, 0.25, 1.0}; /* from the centre to the eye */
	bench_norm(back);
	/* 0.8: the mesh fills less of the view than its bounding sphere */
	double dist = 0.8 * v->radius / sin(20.0 * 3.14159265358979323846 / 180.0);
	const double world_up[3] = {0, 1, 0};
	for (int c = 0; c < 3; c++) {
		v->eye[c] = v->center[c] + dist * back[c];
		v->forward[c] = -back[c];
	}
	bench_cross(v->forward, world_up, v->right);
	bench_norm(v->right);
	bench_cross(v->right, v->forward, v->up);
	const double to_light[3] = {-1.5, 3.0, 1.0};
	for (int c = 0; c < 3; c++)
		v->light[c] = v->center[c] + v->radius * to_light[c];
}

static inline size_t bench_primary_count(const struct bench_view *v)
{
	return (size_t)v->side * (size_t)v->side;
}

/* The packets of the packet rows: a tile's 64 rays as 4 x BENCH_BLOCK_H
 * pixel blocks (4 x 4: 16 rays, the width of rtcIntersect16), block by
 * block in rows of two. The index of ray j (row-major in the block) of
 * block blk of the tile whose first ray is tile_first. */
#define BENCH_BLOCK_H 4
#define BENCH_BLOCK_RAYS (4 * BENCH_BLOCK_H)
static inline size_t bench_block_ray(size_t tile_first, int blk, int j, int h)
{
	int bx = blk % 2, by = blk / 2;
	return tile_first + (size_t)((by * h + j / 4) * 8 + bx * 4 + j % 4);
}

/* Primary ray k: pixels in 8 x 8 tiles, the tiles in rows, so that
 * neighbouring rays (and the chunks the threads take) are coherent. */
static inline void bench_primary_ray(const struct bench_view *v, size_t k,
				     struct bench_ray *r)
{
	size_t tiles_x = (size_t)v->side / 8, tile = k / 64, in = k % 64;
	size_t x = (tile % tiles_x) * 8 + in % 8, y = (tile / tiles_x) * 8 + in / 8;
	double i = (2.0 * ((double)x + 0.5) / v->side - 1.0) * v->tan_half;
	double j = (1.0 - 2.0 * ((double)y + 0.5) / v->side) * v->tan_half;
	for (int c = 0; c < 3; c++) {
		r->o[c] = v->eye[c];
		r->d[c] = v->forward[c] + i * v->right[c] + j * v->up[c];
	}
	bench_norm(r->d);
	r->tmin = 0.0;
	r->tmax = INFINITY;
}

/* Shadow rays leave a hit point this far along its geometric normal, on
 * the light's side. Embree intersects in single precision, whose hit
 * points are good to a few 2^-24 of the mesh's size; 1e-5 of the radius
 * is a hundred times that, and far below a pixel of the view. */
#define BENCH_SHADOW_OFFSET_REL 1e-5

/* The shadow ray from hit point p (geometric normal ng, any length and
 * side) of a ray along dir: off the surface on the viewer's side, to the
 * light. false when the light is behind that side (the surface shadows
 * itself; no ray). */
static inline int bench_shadow_ray(const struct bench_view *v, const double p[3],
				   const double ng[3], const double dir[3],
				   struct bench_ray *out)
{
	double n[3] = {ng[0], ng[1], ng[2]}, l[3];
	bench_norm(n);
	double side = n[0] * dir[0] + n[1] * dir[1] + n[2] * dir[2] < 0.0 ? 1.0 : -1.0;
	for (int c = 0; c < 3; c++) {
		n[c] *= side;
		l[c] = v->light[c] - p[c];
	}
	double dist = sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
	bench_norm(l);
	if (!(l[0] * n[0] + l[1] * n[1] + l[2] * n[2] > 0.0))
		return 0;
	double eps = BENCH_SHADOW_OFFSET_REL * v->radius;
	for (int c = 0; c < 3; c++) {
		out->o[c] = p[c] + eps * n[c];
		out->d[c] = l[c];
	}
	out->tmin = 0.0;
	out->tmax = dist - eps;
	return 1;
}

/* ---- the ray file (sewerrt's answers and shadow rays) -------------------- */

#define BENCH_RAYFILE_MAGIC "srtrays1"

/* Layout: magic[8], uint64 nprimary, uint8 hit[nprimary], uint64 nshadow,
 * struct bench_ray shadow[nshadow], uint8 occluded[nshadow]; native byte
 * order (the file never leaves the machine that wrote it). */
struct bench_rayfile {
	uint64_t nprimary, nshadow;
	uint8_t *primary_hit;
	struct bench_ray *shadow;
	uint8_t *occluded;
};

static inline int bench_rayfile_write(const char *path, const struct bench_rayfile *rf)
{
	FILE *f = fopen(path, "wb");
	if (!f) {
		fprintf(stderr, "%s: %s\n", path, strerror(errno));
		return -1;
	}
	int ok = fwrite(BENCH_RAYFILE_MAGIC, 1, 8, f) == 8 &&
		 fwrite(&rf->nprimary, sizeof rf->nprimary, 1, f) == 1 &&
		 fwrite(rf->primary_hit, 1, rf->nprimary, f) == rf->nprimary &&
		 fwrite(&rf->nshadow, sizeof rf->nshadow, 1, f) == 1 &&
		 fwrite(rf->shadow, sizeof *rf->shadow, rf->nshadow, f) == rf->nshadow &&
		 fwrite(rf->occluded, 1, rf->nshadow, f) == rf->nshadow;
	if (fclose(f) != 0)
		ok = 0;
	if (!ok)
		fprintf(stderr, "%s: write failed\n", path);
	return ok ? 0 : -1;
}

static inline int bench_rayfile_read(const char *path, struct bench_rayfile *rf)
{
	memset(rf, 0, sizeof *rf);
	FILE *f = fopen(path, "rb");
	if (!f) {
		fprintf(stderr, "%s: %s\n", path, strerror(errno));
		return -1;
	}
	char magic[8];
	int ok = fread(magic, 1, 8, f) == 8 && memcmp(magic, BENCH_RAYFILE_MAGIC, 8) == 0 &&
		 fread(&rf->nprimary, sizeof rf->nprimary, 1, f) == 1 &&
		 rf->nprimary < (1u << 30) &&
		 (rf->primary_hit = malloc(rf->nprimary + 1)) != NULL &&
		 fread(rf->primary_hit, 1, rf->nprimary, f) == rf->nprimary &&
		 fread(&rf->nshadow, sizeof rf->nshadow, 1, f) == 1 &&
		 rf->nshadow <= rf->nprimary &&
		 (rf->shadow = malloc((rf->nshadow + 1) * sizeof *rf->shadow)) != NULL &&
		 (rf->occluded = malloc(rf->nshadow + 1)) != NULL &&
		 fread(rf->shadow, sizeof *rf->shadow, rf->nshadow, f) == rf->nshadow &&
		 fread(rf->occluded, 1, rf->nshadow, f) == rf->nshadow;
	fclose(f);
	if (!ok) {
		fprintf(stderr, "%s: not a complete ray file\n", path);
		free(rf->primary_hit);
		free(rf->shadow);
		free(rf->occluded);
		memset(rf, 0, sizeof *rf);
		return -1;
	}
	return 0;
}

static inline void bench_rayfile_free(struct bench_rayfile *rf)
{
	free(rf->primary_hit);
	free(rf->shadow);
	free(rf->occluded);
}

/* ---- threads ---------------------------------------------------------------- */

/* Calls fn(ctx, begin, end) over [0, n) in chunks of BENCH_CHUNK rays,
 * taken from an atomic counter by nthreads threads (the caller is one of
 * them). Returns the wall time. */
#define BENCH_CHUNK 1024

typedef void (*bench_range_fn)(void *ctx, size_t begin, size_t end);

struct bench_pool {
	bench_range_fn fn;
	void *ctx;
	size_t n;
	atomic_size_t next;
};

static inline void *bench_pool_worker(void *arg)
{
	struct bench_pool *p = arg;
	size_t b;
	while ((b = atomic_fetch_add(&p->next, BENCH_CHUNK)) < p->n) {
		size_t e = b + BENCH_CHUNK < p->n ? b + BENCH_CHUNK : p->n;
		p->fn(p->ctx, b, e);
	}
	return NULL;
}

static inline double bench_parallel(int nthreads, size_t n, bench_range_fn fn, void *ctx)
{
	struct bench_pool p = {fn, ctx, n, 0};
	pthread_t th[256];
	if (nthreads > 256)
		nthreads = 256;
	double t0 = bench_now();
	int started = 0;
	for (int k = 1; k < nthreads; k++) {
		if (pthread_create(&th[started], NULL, bench_pool_worker, &p) != 0)
			break;
		started++;
	}
	bench_pool_worker(&p);
	for (int k = 0; k < started; k++)
		pthread_join(th[k], NULL);
	return bench_now() - t0;
}

/* ---- options ---------------------------------------------------------------- */

struct bench_options {
	const char *mesh, *rayfile;
	int side, repeat, build_repeat, threads;
	int pin; /* the CPU of the 1-thread runs, 0-based; -1: any */
};

/* MESH.ply RAYFILE [--side N] [--repeat N] [--build-repeat N] [--threads N]
 * [--pin CPU] */
static inline int bench_parse(int argc, char **argv, struct bench_options *o)
{
	*o = (struct bench_options){NULL, NULL, 1024, 5, 3, bench_online_cpus(), -1};
	int pos = 0;
	for (int k = 1; k < argc; k++) {
		int *slot = NULL;
		if (strcmp(argv[k], "--side") == 0)
			slot = &o->side;
		else if (strcmp(argv[k], "--repeat") == 0)
			slot = &o->repeat;
		else if (strcmp(argv[k], "--build-repeat") == 0)
			slot = &o->build_repeat;
		else if (strcmp(argv[k], "--threads") == 0)
			slot = &o->threads;
		else if (strcmp(argv[k], "--pin") == 0)
			slot = &o->pin;
		if (slot) {
			char *end;
			long lo = slot == &o->pin ? 0 : 1; /* CPUs count from 0 */
			long v = k + 1 < argc ? strtol(argv[k + 1], &end, 10) : 0;
			if (k + 1 >= argc || *end || v < lo || v > 65536) {
				fprintf(stderr, "%s: %s needs a whole number in %ld..65536\n",
					argv[0], argv[k], lo);
				return -1;
			}
			*slot = (int)v;
			k++;
		} else if ((argv[k][0] == '-' && argv[k][1] != '\0') || pos == 2) {
			fprintf(stderr, "usage: %s MESH.ply RAYFILE [--side N] [--repeat N] "
				"[--build-repeat N] [--threads N] [--pin CPU]\n", argv[0]);
			return -1;
		} else if (pos++ == 0) {
			o->mesh = argv[k];
		} else {
			o->rayfile = argv[k];
		}
	}
	if (pos != 2) {
		fprintf(stderr, "usage: %s MESH.ply RAYFILE [--side N] [--repeat N] "
			"[--build-repeat N] [--threads N] [--pin CPU]\n", argv[0]);
		return -1;
	}
	o->side = (o->side + 7) / 8 * 8;
	return 0;
}

/* Median Mrays/s of repeat runs of fn over n rays on nthreads. A 1-thread
 * run with pin >= 0 runs on that CPU alone (the calling thread pinned for
 * it, then let go): this machine's CPUs differ by up to half in speed, and
 * both harnesses (sewerrt's and Embree's) are given the same one, as
 * bench/run.sh gives its other 1-thread runs. */
static inline double bench_throughput(int nthreads, int repeat, size_t n,
				      bench_range_fn fn, void *ctx, int pin)
{
	double *mr = malloc((size_t)repeat * sizeof *mr);
	if (!mr)
		return 0.0;
	cpu_set_t was, one;
	bool pinned = false;
	if (nthreads == 1 && pin >= 0 && pin < CPU_SETSIZE &&
	    pthread_getaffinity_np(pthread_self(), sizeof was, &was) == 0) {
		CPU_ZERO(&one);
		CPU_SET(pin, &one);
		pinned = pthread_setaffinity_np(pthread_self(), sizeof one, &one) == 0;
	}
	for (int k = 0; k < repeat; k++)
		mr[k] = (double)n / bench_parallel(nthreads, n, fn, ctx) * 1e-6;
	if (pinned)
		pthread_setaffinity_np(pthread_self(), sizeof was, &was);
	double m = bench_median(mr, repeat);
	free(mr);
	return m;
}

#endif
