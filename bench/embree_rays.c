/* embree_rays: Embree 3 tracing the rays sewerrt's bench/rays traced, for
 * make bench.
 *
 *   embree_rays MESH.ply RAYFILE [--side N] [--repeat N] [--build-repeat N] [--threads N]
 *
 * RAYFILE is what bench/rays wrote for the same mesh and --side: its
 * hit-or-miss answers and its shadow rays. The same primary rays
 * (bench/rays_common.h) go through rtcIntersect1, the same shadow rays
 * through rtcOccluded1, on 1 thread and on --threads; the answers are
 * compared with sewerrt's. The primary rays go again as packets of 16,
 * through rtcIntersect16 (the 4 x 4 pixel blocks of bench_block_ray, with
 * the coherent-rays flag of the intersect context that Embree's manual
 * gives for camera rays), their hits checked against rtcIntersect1's. The build is rtcCommitScene at
 * RTC_BUILD_QUALITY_MEDIUM (Embree's default), timed on a device with one
 * build thread and on one with --threads; its memory is what Embree's
 * memory monitor reports the commit to keep. Prints key=value lines. */
/* pthread_setaffinity_np, for the 1-thread runs (rays_common.h) */
#define _GNU_SOURCE
#include <sys/types.h>

#include <embree3/rtcore.h>

#include "rays_common.h"

static atomic_llong monitor_bytes;

static bool monitor(void *ptr, ssize_t bytes, bool post)
{
	(void)ptr;
	(void)post;
	atomic_fetch_add(&monitor_bytes, (long long)bytes);
	return true;
}

static void on_error(void *ptr, enum RTCError code, const char *str)
{
	(void)ptr;
	fprintf(stderr, "embree_rays: Embree error %d: %s\n", (int)code, str ? str : "");
}

static RTCDevice new_device(int threads)
{
	char config[64];
	snprintf(config, sizeof config, "threads=%d", threads);
	RTCDevice d = rtcNewDevice(config);
	if (!d) {
		fprintf(stderr, "embree_rays: rtcNewDevice(\"%s\") failed\n", config);
		return NULL;
	}
	rtcSetDeviceErrorFunction(d, on_error, NULL);
	rtcSetDeviceMemoryMonitorFunction(d, monitor, NULL);
	return d;
}

/* The mesh as one triangle geometry; *commit_s the time of rtcCommitScene,
 * *commit_bytes the memory the commit kept. */
static RTCScene build(RTCDevice dev, const struct bench_mesh *m, double *commit_s,
		      long long *commit_bytes)
{
	RTCScene scene = rtcNewScene(dev);
	RTCGeometry g = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
	float *vb = rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
					    3 * sizeof(float), m->nvert);
	unsigned *ib = rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
					       3 * sizeof(unsigned), m->ntri);
	if (!scene || !g || !vb || !ib) {
		if (g)
			rtcReleaseGeometry(g);
		if (scene)
			rtcReleaseScene(scene);
		return NULL;
	}
	memcpy(vb, m->pos, (size_t)m->nvert * 3 * sizeof(float));
	memcpy(ib, m->tri, (size_t)m->ntri * 3 * sizeof(unsigned));
	rtcCommitGeometry(g);
	rtcAttachGeometry(scene, g);
	rtcReleaseGeometry(g);
	rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_MEDIUM);
	long long before = atomic_load(&monitor_bytes);
	double t0 = bench_now();
	rtcCommitScene(scene);
	*commit_s = bench_now() - t0;
	*commit_bytes = atomic_load(&monitor_bytes) - before;
	if (rtcGetDeviceError(dev) != RTC_ERROR_NONE) {
		rtcReleaseScene(scene);
		return NULL;
	}
	return scene;
}

/* Median commit time of n builds; keeps the last scene in *keep (when not
 * NULL) and its memory in *bytes. */
static int build_median(RTCDevice dev, const struct bench_mesh *m, int n, double *median,
			long long *bytes, RTCScene *keep)
{
	double *t = malloc((size_t)n * sizeof *t);
	if (!t)
		return -1;
	for (int k = 0; k < n; k++) {
		RTCScene s = build(dev, m, &t[k], bytes);
		if (!s) {
			free(t);
			return -1;
		}
		if (keep && k == n - 1)
			*keep = s;
		else
			rtcReleaseScene(s);
	}
	*median = bench_median(t, n);
	free(t);
	return 0;
}

struct trace_job {
	RTCScene scene;
	const struct bench_ray *rays; /* primary: NULL, made from the view */
	const struct bench_view *view;
	uint8_t *answer;
};

static void set_ray(struct RTCRay *r, const struct bench_ray *b)
{
	r->org_x = (float)b->o[0];
	r->org_y = (float)b->o[1];
	r->org_z = (float)b->o[2];
	r->dir_x = (float)b->d[0];
	r->dir_y = (float)b->d[1];
	r->dir_z = (float)b->d[2];
	r->tnear = (float)b->tmin;
	r->tfar = (float)b->tmax;
	r->time = 0.0f;
	r->mask = 0xffffffffu;
	r->id = 0;
	r->flags = 0;
}

static void trace_primary(void *ctx, size_t b, size_t e)
{
	struct trace_job *j = ctx;
	struct RTCIntersectContext ic;
	rtcInitIntersectContext(&ic);
	for (size_t k = b; k < e; k++) {
		struct RTCRayHit rh;
		set_ray(&rh.ray, &j->rays[k]);
		rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
		rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
		rtcIntersect1(j->scene, &ic, &rh);
		j->answer[k] = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
	}
}

/* The same primary rays, a tile's 64 as four packets of 16 (4 x 4 pixel
 * blocks); the chunks of bench_parallel are whole tiles. */
static void trace_packets(void *ctx, size_t b, size_t e)
{
	struct trace_job *j = ctx;
	struct RTCIntersectContext ic;
	rtcInitIntersectContext(&ic);
	ic.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
	_Alignas(64) int valid[16];
	for (int i = 0; i < 16; i++)
		valid[i] = -1;
	for (size_t tile = b; tile < e; tile += 64)
		for (int blk = 0; blk < 4; blk++) {
			_Alignas(64) struct RTCRayHit16 rh;
			for (int i = 0; i < 16; i++) {
				const struct bench_ray *r =
					&j->rays[bench_block_ray(tile, blk, i, 4)];
				rh.ray.org_x[i] = (float)r->o[0];
				rh.ray.org_y[i] = (float)r->o[1];
				rh.ray.org_z[i] = (float)r->o[2];
				rh.ray.dir_x[i] = (float)r->d[0];
				rh.ray.dir_y[i] = (float)r->d[1];
				rh.ray.dir_z[i] = (float)r->d[2];
				rh.ray.tnear[i] = (float)r->tmin;
				rh.ray.tfar[i] = (float)r->tmax;
				rh.ray.time[i] = 0.0f;
				rh.ray.mask[i] = 0xffffffffu;
				rh.ray.id[i] = 0;
				rh.ray.flags[i] = 0;
				rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
				rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
			}
			rtcIntersect16(valid, j->scene, &ic, &rh);
			for (int i = 0; i < 16; i++)
				j->answer[bench_block_ray(tile, blk, i, 4)] =
					rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
		}
}

static void trace_shadow(void *ctx, size_t b, size_t e)
{
	struct trace_job *j = ctx;
	struct RTCIntersectContext ic;
	rtcInitIntersectContext(&ic);
	for (size_t k = b; k < e; k++) {
		struct RTCRay r;
		set_ray(&r, &j->rays[k]);
		rtcOccluded1(j->scene, &ic, &r);
		j->answer[k] = r.tfar < 0.0f; /* -inf when occluded */
	}
}

/* Embree alone: the shadow rays from its own hits (bench_shadow_ray). */
static int make_shadow(RTCScene scene, const struct bench_view *v,
		       const struct bench_ray *primary, size_t np, struct bench_rayfile *rf)
{
	rf->shadow = malloc((np + 1) * sizeof *rf->shadow);
	if (!rf->shadow) {
		fprintf(stderr, "embree_rays: out of memory for %zu rays\n", np);
		return -1;
	}
	struct RTCIntersectContext ic;
	rtcInitIntersectContext(&ic);
	for (size_t k = 0; k < np; k++) {
		struct RTCRayHit rh;
		set_ray(&rh.ray, &primary[k]);
		rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
		rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
		rtcIntersect1(scene, &ic, &rh);
		if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID)
			continue;
		double p[3], ng[3] = {rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z};
		for (int c = 0; c < 3; c++)
			p[c] = primary[k].o[c] + (double)rh.ray.tfar * primary[k].d[c];
		if (bench_shadow_ray(v, p, ng, primary[k].d, &rf->shadow[rf->nshadow]))
			rf->nshadow++;
	}
	return 0;
}


/* Answers equal to sewerrt's; prints the counts. */
static void agreement(const char *what, const uint8_t *ours, const uint8_t *theirs,
		      size_t n)
{
	size_t same = 0, set = 0;
	for (size_t k = 0; k < n; k++) {
		same += ours[k] == theirs[k];
		set += theirs[k];
	}
	printf("%s_set=%zu\n%s_agree=%zu\n%s_agree_share=%.6f\n", what, set, what, same,
	       what, n ? (double)same / (double)n : 1.0);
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
	size_t np = bench_primary_count(&view);
	int alone = strcmp(o.rayfile, "-") == 0;
	struct bench_rayfile rf = {0};
	if (alone) {
		rf.nprimary = np;
	} else if (bench_rayfile_read(o.rayfile, &rf) != 0) {
		bench_mesh_free(&mesh);
		return 1;
	}
	int status = 1;
	struct bench_ray *primary = NULL;
	uint8_t *answer = NULL, *single = NULL;
	RTCDevice d1 = NULL, dn = NULL;
	RTCScene scene = NULL;
	if (rf.nprimary != np) {
		fprintf(stderr, "embree_rays: %s holds %llu primary rays, --side %d makes %zu\n",
			o.rayfile, (unsigned long long)rf.nprimary, o.side, np);
		goto done;
	}
	printf("impl=embree%d.%d.%d\nmesh=%s\ntriangles=%u\nthreads=%d\n", RTC_VERSION_MAJOR,
	       RTC_VERSION_MINOR, RTC_VERSION_PATCH, o.mesh, mesh.ntri, o.threads);

	d1 = new_device(1);
	dn = new_device(o.threads);
	double b1, bn;
	long long bytes1, bytes;
	if (!d1 || !dn || build_median(d1, &mesh, o.build_repeat, &b1, &bytes1, NULL) != 0 ||
	    build_median(dn, &mesh, o.build_repeat, &bn, &bytes, &scene) != 0) {
		fprintf(stderr, "embree_rays: the build failed\n");
		goto done;
	}
	rtcReleaseDevice(d1);
	d1 = NULL;
	/* Embree's build threads spin a little before they sleep; let them
	 * settle so they do not take cores from the timed tracing. */
	struct timespec settle = {0, 300000000};
	nanosleep(&settle, NULL);
	printf("build_s_1=%.4g\nbuild_s=%.4g\naccel_bytes_per_tri=%.2f\n", b1, bn,
	       (double)bytes / mesh.ntri);

	primary = malloc(np * sizeof *primary);
	answer = malloc(np);
	if (!primary || !answer) {
		fprintf(stderr, "embree_rays: out of memory for %zu rays\n", np);
		goto done;
	}
	for (size_t k = 0; k < np; k++)
		bench_primary_ray(&view, k, &primary[k]);
	struct trace_job job = {scene, primary, &view, answer};
	double p1 = bench_throughput(1, o.repeat, np, trace_primary, &job, o.pin);
	double pn = bench_throughput(o.threads, o.repeat, np, trace_primary, &job, o.pin);
	printf("primary_rays=%zu\nprimary_mrays_1=%.4g\nprimary_mrays_n=%.4g\n", np, p1, pn);
	if (!alone)
		agreement("primary", rf.primary_hit, answer, np);
	/* the packets, checked against rtcIntersect1's answers just made */
	single = malloc(np);
	if (!single) {
		fprintf(stderr, "embree_rays: out of memory for %zu rays\n", np);
		goto done;
	}
	memcpy(single, answer, np);
	double q1 = bench_throughput(1, o.repeat, np, trace_packets, &job, o.pin);
	double qn = bench_throughput(o.threads, o.repeat, np, trace_packets, &job, o.pin);
	printf("packet16_mrays_1=%.4g\npacket16_mrays_n=%.4g\n", q1, qn);
	agreement("packet16", single, answer, np);
	if (alone && make_shadow(scene, &view, primary, np, &rf) != 0)
		goto done;

	job.rays = rf.shadow;
	double s1 = bench_throughput(1, o.repeat, rf.nshadow, trace_shadow, &job, o.pin);
	double sn = bench_throughput(o.threads, o.repeat, rf.nshadow, trace_shadow, &job, o.pin);
	printf("shadow_rays=%zu\nshadow_mrays_1=%.4g\nshadow_mrays_n=%.4g\n",
	       (size_t)rf.nshadow, s1, sn);
	if (!alone)
		agreement("shadow", rf.occluded, answer, rf.nshadow);
	status = 0;
done:
	if (scene)
		rtcReleaseScene(scene);
	if (d1)
		rtcReleaseDevice(d1);
	if (dn)
		rtcReleaseDevice(dn);
	free(primary);
	free(answer);
	free(single);
	bench_rayfile_free(&rf);
	bench_mesh_free(&mesh);
	return status;
}
