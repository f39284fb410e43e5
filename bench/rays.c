/* rays: sewerrt's primary-ray and shadow-ray throughput on a mesh, and its
 * build (commit) time and memory, for make bench.
 *
 *   rays MESH.ply RAYFILE [--side N] [--repeat N] [--build-repeat N] [--threads N]
 *
 * Traces the primary rays of bench/rays_common.h with scene_intersect
 * (closest hit) and, from their hits, one shadow ray each towards the
 * light with scene_transmittance (any hit), both through QUERY_BVH; on 1
 * thread and on --threads (default: all cores). Writes the hit-or-miss
 * answers and the shadow rays to RAYFILE for bench/embree_rays.c. Prints
 * key=value lines; the medians are over --repeat runs. Exit status 3 (and
 * a too_slow= line) when the rays would take longer than BENCH_RAY_BUDGET
 * seconds (default 600). */
/* pthread_setaffinity_np, for the 1-thread runs (rays_common.h) */
#define _GNU_SOURCE
#include "alloc_count.h"
#include "rays_common.h"

#include "render/query.h"
#include "scene/surface.h"
#include "sewerrt/sewerrt.h"

/* What the committed world copy of a mesh takes (the commit makes it
 * before any acceleration structure). */
static size_t world_mesh_bytes(const struct mesh *m)
{
	size_t b = sizeof *m + m->nvert * sizeof *m->pos + m->ntri * sizeof *m->tri;
	if (m->normal)
		b += m->nvert * sizeof *m->normal;
	if (m->color)
		b += m->nvert * sizeof *m->color;
	if (m->uv)
		b += m->nvert * sizeof *m->uv;
	if (m->tri_material)
		b += m->ntri * sizeof *m->tri_material;
	return b;
}

static struct ray to_ray(const struct bench_ray *b)
{
	return (struct ray){v3(b->o[0], b->o[1], b->o[2]), v3(b->d[0], b->d[1], b->d[2]),
			    b->tmin, b->tmax};
}

struct trace_job {
	const struct srt_scene *scene;
	const struct bench_ray *rays;
	uint8_t *answer;            /* per ray: 1 hit / occluded, 0 not */
	const struct bench_view *view;
	struct bench_ray *shadow;   /* make_shadow: one slot a primary ray */
	struct hit *hits;           /* when set, the primary hits (t_check) */
	int block_h;                /* trace_packets: 4 x block_h pixel blocks */
};

static void trace_primary(void *ctx, size_t b, size_t e)
{
	struct trace_job *j = ctx;
	for (size_t k = b; k < e; k++) {
		struct ray r = to_ray(&j->rays[k]);
		struct hit h;
		j->answer[k] = scene_intersect(j->scene, &r, &h, QUERY_BVH);
		if (j->hits)
			j->hits[k] = j->answer[k] ? h : (struct hit){.t = -1.0};
	}
}

/* The same primary rays as packets, a tile's rays in 4 x block_h blocks
 * (bench_block_ray): the chunks of bench_parallel are whole tiles. */
static void trace_packets(void *ctx, size_t b, size_t e)
{
	struct trace_job *j = ctx;
	int h = j->block_h, nblk = 8 / h * 2, n = 4 * h;
	for (size_t tile = b; tile < e; tile += 64)
		for (int blk = 0; blk < nblk; blk++) {
			struct ray r[ACCEL_PACKET_MAX];
			struct hit hit[ACCEL_PACKET_MAX];
			for (int i = 0; i < n; i++)
				r[i] = to_ray(&j->rays[bench_block_ray(tile, blk, i, h)]);
			unsigned m = scene_intersect_packet(j->scene, r, hit, n, QUERY_BVH);
			for (int i = 0; i < n; i++) {
				size_t k = bench_block_ray(tile, blk, i, h);
				j->answer[k] = m >> i & 1u;
				if (j->hits)
					j->hits[k] = j->answer[k] ? hit[i] : (struct hit){.t = -1.0};
			}
		}
}

/* Rays whose packet answer is not the single-ray one, bit for bit. */
static size_t packet_mismatches(const struct hit *a, const struct hit *b, size_t n)
{
	size_t bad = 0;
	for (size_t k = 0; k < n; k++)
		bad += a[k].t != b[k].t || (a[k].t >= 0.0 && (a[k].object != b[k].object ||
							      a[k].prim != b[k].prim ||
							      a[k].alpha != b[k].alpha ||
							      a[k].beta != b[k].beta));
	return bad;
}

static void trace_shadow(void *ctx, size_t b, size_t e)
{
	struct trace_job *j = ctx;
	for (size_t k = b; k < e; k++) {
		struct ray r = to_ray(&j->rays[k]);
		struct rgb pass = scene_transmittance(j->scene, &r, QUERY_BVH);
		j->answer[k] = pass.r <= 0.0 && pass.g <= 0.0 && pass.b <= 0.0;
	}
}

/* For each primary hit, the shadow ray of bench_shadow_ray; slots with
 * none get tmax = -1. */
static void make_shadow(void *ctx, size_t b, size_t e)
{
	struct trace_job *j = ctx;
	for (size_t k = b; k < e; k++) {
		struct bench_ray *out = &j->shadow[k];
		out->tmax = -1.0;
		struct ray r = to_ray(&j->rays[k]);
		struct hit h;
		if (!scene_intersect(j->scene, &r, &h, QUERY_BVH))
			continue;
		struct surface sf;
		scene_surface(j->scene, &r, &h, &sf);
		const double p[3] = {sf.point.x, sf.point.y, sf.point.z};
		const double ng[3] = {sf.ng.x, sf.ng.y, sf.ng.z};
		if (!bench_shadow_ray(j->view, p, ng, j->rays[k].d, out))
			out->tmax = -1.0;
	}
}


static size_t count_set(const uint8_t *a, size_t n)
{
	size_t c = 0;
	for (size_t k = 0; k < n; k++)
		c += a[k];
	return c;
}

int main(int argc, char **argv)
{
	struct bench_options o;
	if (bench_parse(argc, argv, &o) != 0)
		return 2;
	struct bench_mesh mesh;
	if (bench_mesh_load(o.mesh, &mesh) != 0)
		return 1;
	struct bench_view view;
	bench_view_init(&view, &mesh, o.side);
	printf("impl=sewerrt\nmesh=%s\ntriangles=%u\nthreads=%d\n", o.mesh, mesh.ntri,
	       o.threads);

	/* Build: load the file (not timed), then commit (timed): the commit
	 * makes the world copy of the mesh and the acceleration structure. */
	struct srt_scene *scene = NULL;
	double *build_s = calloc((size_t)o.build_repeat, sizeof *build_s);
	double *load_s = calloc((size_t)o.build_repeat, sizeof *load_s);
	long long commit_bytes = 0;
	size_t world_bytes = 0;
	struct srt_error err = {0};
	int status = 1;
	if (!build_s || !load_s)
		goto done;
	for (int b = 0; b < o.build_repeat; b++) {
		srt_scene_destroy(scene);
		scene = srt_scene_create(&err);
		if (!scene)
			goto fail;
		struct srt_material mat = srt_material_default();
		int mi = srt_scene_add_material(scene, &mat, &err);
		double t0 = bench_now();
		if (mi < 0 || srt_scene_add_mesh_file(scene, o.mesh, mi, NULL, &err) < 0)
			goto fail;
		double t1 = bench_now();
		long long before = alloc_count_bytes();
		if (!srt_scene_commit(scene, &err))
			goto fail;
		double t2 = bench_now();
		commit_bytes = alloc_count_bytes() - before;
		load_s[b] = t1 - t0;
		build_s[b] = t2 - t1;
	}
	/* the import drops zero-area and repeated triangles (no ray sees
	 * them): the rest must be the PLY's */
	size_t dropped = srt_scene_dropped_triangles(scene, NULL, NULL);
	if (scene->nobjects != 1 || !scene->shapes[0].w.mesh ||
	    scene->shapes[0].w.mesh->ntri + dropped != mesh.ntri) {
		fprintf(stderr, "rays: %s: sewerrt loaded %zu triangles and dropped %zu, "
			"the PLY has %u\n",
			o.mesh, scene->nobjects == 1 && scene->shapes[0].w.mesh
				? scene->shapes[0].w.mesh->ntri : 0, dropped, mesh.ntri);
		goto done;
	}
	world_bytes = world_mesh_bytes(scene->shapes[0].w.mesh);
	printf("load_s=%.4g\nbuild_s=%.4g\n", bench_median(load_s, o.build_repeat),
	       bench_median(build_s, o.build_repeat));
	/* Heap kept by the commit (bench/alloc_count.c), whole and less the
	 * world copy of the mesh: the rest is the acceleration structure (and
	 * the bounding sphere). */
	double accel = (double)commit_bytes - (double)world_bytes;
	printf("commit_bytes_per_tri=%.2f\nworld_mesh_bytes_per_tri=%.2f\n"
	       "accel_bytes_per_tri=%.2f\n",
	       (double)commit_bytes / mesh.ntri, (double)world_bytes / mesh.ntri,
	       (accel > 0.0 ? accel : 0.0) / mesh.ntri);

	size_t np = bench_primary_count(&view);
	struct bench_rayfile rf = {0};
	struct bench_ray *primary = malloc(np * sizeof *primary);
	struct bench_ray *slots = malloc(np * sizeof *slots);
	rf.primary_hit = malloc(np);
	rf.shadow = malloc(np * sizeof *rf.shadow);
	rf.occluded = malloc(np);
	if (!primary || !slots || !rf.primary_hit || !rf.shadow || !rf.occluded) {
		fprintf(stderr, "rays: out of memory for %zu rays\n", np);
		goto free_rays;
	}
	for (size_t k = 0; k < np; k++)
		bench_primary_ray(&view, k, &primary[k]);
	rf.nprimary = np;

	struct trace_job job = {scene, primary, rf.primary_hit, &view, slots, NULL, 4};
	/* A sample of the rays first (a warm-up too): a build without an
	 * acceleration structure can take hours over a big mesh, so when the
	 * whole run would exceed the budget (BENCH_RAY_BUDGET seconds, default
	 * 600) say so and stop. */
	{
		size_t stride = np > 2048 ? np / 2048 : 1, sampled = 0;
		double t0 = bench_now();
		/* a second is enough to tell */
		for (size_t k = 0; k < np && (sampled < 16 || bench_now() - t0 < 1.0);
		     k += stride, sampled++)
			trace_primary(&job, k, k + 1);
		double per_ray = (bench_now() - t0) / (double)sampled;
		/* primary and shadow batches on 1 thread and on all, the shadow
		 * rays' making: about (2 repeats + 1) passes of each kind */
		double estimate = per_ray * (double)np * (2.0 * o.repeat + 1.0) *
				  (1.0 + 1.0 / o.threads) * 1.5;
		const char *b = getenv("BENCH_RAY_BUDGET");
		double budget = b && atof(b) > 0 ? atof(b) : 600.0;
		if (estimate > budget) {
			printf("too_slow=%.0f s estimated for %zu rays (%.3g ms a ray), "
			       "over the %.0f s budget (BENCH_RAY_BUDGET)\n",
			       estimate, np, per_ray * 1e3, budget);
			status = 3;
			goto free_rays;
		}
	}
	double p1 = bench_throughput(1, o.repeat, np, trace_primary, &job, o.pin);
	double pn = bench_throughput(o.threads, o.repeat, np, trace_primary, &job, o.pin);
	printf("primary_rays=%zu\nprimary_hits=%zu\nprimary_mrays_1=%.4g\nprimary_mrays_n=%.4g\n",
	       np, count_set(rf.primary_hit, np), p1, pn);

	/* Packets: 4 x 4 blocks (as rtcIntersect16 in bench/embree_rays.c)
	 * and 4 x 2, each checked against the single rays bit for bit. */
	{
		uint8_t *answer = malloc(np);
		struct hit *single = malloc(np * sizeof *single), *packet = malloc(np * sizeof *packet);
		if (!answer || !single || !packet) {
			fprintf(stderr, "rays: out of memory for %zu rays\n", np);
			free(answer);
			free(single);
			free(packet);
			goto free_rays;
		}
		struct trace_job pj = job;
		pj.answer = answer;
		pj.hits = single;
		trace_primary(&pj, 0, np);
		for (int h = 4; h >= 2; h -= 2) {
			pj.block_h = h;
			pj.hits = NULL;
			double q1 = bench_throughput(1, o.repeat, np, trace_packets, &pj, o.pin);
			double qn = bench_throughput(o.threads, o.repeat, np, trace_packets, &pj, o.pin);
			pj.hits = packet;
			trace_packets(&pj, 0, np);
			printf("packet%d_mrays_1=%.4g\npacket%d_mrays_n=%.4g\npacket%d_mismatch=%zu\n",
			       4 * h, q1, 4 * h, qn, 4 * h, packet_mismatches(single, packet, np));
		}
		free(answer);
		free(single);
		free(packet);
	}

	bench_parallel(o.threads, np, make_shadow, &job);
	for (size_t k = 0; k < np; k++)
		if (slots[k].tmax >= 0.0)
			rf.shadow[rf.nshadow++] = slots[k];
	job.rays = rf.shadow;
	job.answer = rf.occluded;
	double s1 = bench_throughput(1, o.repeat, rf.nshadow, trace_shadow, &job, o.pin);
	double sn = bench_throughput(o.threads, o.repeat, rf.nshadow, trace_shadow, &job, o.pin);
	printf("shadow_rays=%zu\nshadow_occluded=%zu\nshadow_mrays_1=%.4g\nshadow_mrays_n=%.4g\n",
	       (size_t)rf.nshadow, count_set(rf.occluded, rf.nshadow), s1, sn);
	if (bench_rayfile_write(o.rayfile, &rf) == 0)
		status = 0;
free_rays:
	free(primary);
	free(slots);
	bench_rayfile_free(&rf);
	goto done;
fail:
	fprintf(stderr, "rays: %s\n", err.message);
done:
	srt_scene_destroy(scene);
	free(build_s);
	free(load_s);
	bench_mesh_free(&mesh);
	return status;
}
