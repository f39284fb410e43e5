/* OpenEXR frames and TUM 16-bit depth PNGs, read back by the libraries
 * that read them elsewhere: OpenEXR's C API (and its exrheader tool) for
 * the frames, libpng for the depth. Every channel is compared bit for bit
 * with the image's own values (the public per-pixel calls). */
#include <dirent.h>
#include <openexr.h>
#include <png.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "exr_read.h"
#include "image/image_impl.h"
#include "sewerrt/sewerrt.h"
#include "test.h"

/* ---- half floats, by hand ------------------------------------------------ */

/* IEEE 754 binary16 of a float, rounding to nearest, ties to even, derived
 * in double (where every step is exact): the quantum of |f|'s binade (2^-24
 * below the smallest normal 2^-14), the nearest multiple of it by rint
 * (ties to even in the default rounding mode), then the fields. NaN gives
 * 0x7E00; the test compares NaN-ness for those. */
static uint16_t half_bits(float f)
{
	uint16_t sign = signbit(f) ? 0x8000 : 0;
	double a = fabs((double)f);
	if (isnan(f))
		return 0x7E00;
	if (a >= 65520.0) /* half of the step past 65504 and more: infinity */
		return sign | 0x7C00;
	int e;
	frexp(a, &e); /* a = m 2^e, m in [0.5, 1) */
	double q = a < 0x1p-14 ? 0x1p-24 : ldexp(1.0, e - 11);
	double n = rint(a / q);
	double v = n * q;
	if (v < 0x1p-14)
		return sign | (uint16_t)n; /* subnormal (or zero): n quanta */
	frexp(v, &e);
	int biased = e - 1 + 15;
	uint16_t mantissa = (uint16_t)(ldexp(v, 11 - e) - 1024.0);
	return sign | (uint16_t)(biased << 10) | mantissa;
}

static bool half_is_nan(uint16_t h)
{
	return (h & 0x7C00) == 0x7C00 && (h & 0x03FF) != 0;
}

static void half_conversion_by_hand(void)
{
	/* values from the binary16 layout: sign, 5 exponent bits (bias 15),
	 * 10 mantissa bits */
	CHECK(half_bits(1.0f) == 0x3C00);
	CHECK(half_bits(-2.0f) == 0xC000);
	CHECK(half_bits(0.5f) == 0x3800);
	/* 0.1 = 1.6 x 2^-4: mantissa 0.6 x 1024 = 614.4 -> 614 = 0x266 */
	CHECK(half_bits(0.1f) == 0x2E66);
	CHECK(half_bits(65504.0f) == 0x7BFF);  /* the largest half */
	CHECK(half_bits(65519.0f) == 0x7BFF);  /* below the midpoint to 65536 */
	CHECK(half_bits(65520.0f) == 0x7C00);  /* the midpoint: to even, infinity */
	CHECK(half_bits(INFINITY) == 0x7C00);
	CHECK(half_bits(-INFINITY) == 0xFC00);
	CHECK(half_bits(0x1p-24f) == 0x0001);  /* the smallest subnormal */
	CHECK(half_bits(0x1p-25f) == 0x0000);  /* half of it: ties to even, 0 */
	CHECK(half_bits(0x3p-25f) == 0x0002);  /* 1.5 quanta: to even, 2 */
	CHECK(half_bits(0x1p-14f) == 0x0400);  /* the smallest normal */
	/* 1 + 2^-11 is the midpoint of 1 and 1 + 2^-10: to even, 1 */
	CHECK(half_bits(1.0f + 0x1p-11f) == 0x3C00);
	CHECK(half_bits(1.0f + 0x3p-11f) == 0x3C02);
	CHECK(half_is_nan(half_bits(NAN)));
}

/* ---- the scenes ---------------------------------------------------------- */

/* A unit sphere at the origin (and a small one up and to the right), lit. */
static struct srt_scene *sphere_scene(void)
{
	struct srt_scene *s = srt_scene_create(NULL);
	struct srt_material m = srt_material_default();
	int mi = srt_scene_add_material(s, &m, NULL);
	srt_scene_add_sphere(s, (struct srt_vec3){5, 5, -40}, 0.5, mi, NULL, NULL);
	srt_scene_add_sphere(s, (struct srt_vec3){0, 0, 0}, 1.0, mi, NULL, NULL);
	struct srt_light l = {.position = {3, 4, 8}, .color = {1, 0.9, 0.8}, .intensity = 1};
	srt_scene_add_light(s, &l, NULL);
	CHECK(srt_scene_commit(s, NULL));
	return s;
}

/* The fisheye on its inscribed circle: corners without a ray, a ring of
 * rays past the sphere, the sphere in the middle. */
static struct srt_camera_desc fisheye(void)
{
	return (struct srt_camera_desc){.kind = SRT_CAMERA_FISHEYE, .position = {0, 0, 3},
					.look_at = {0, 0, 0}, .up = {0, 1, 0}};
}

static struct srt_image *render(const struct srt_camera *cam, int w, int h, unsigned aovs)
{
	struct srt_scene *s = sphere_scene();
	struct srt_render_settings st = {.width = w, .height = h, .max_depth = 2, .threads = 2,
					 .aovs = aovs};
	struct srt_image *img = srt_render(s, cam, &st, NULL, NULL);
	srt_scene_destroy(s);
	CHECK(img != NULL);
	return img;
}

/* What the frame's channel name holds at (x, y), from the public calls. */
static float expected(const struct srt_image *img, const char *name, int x, int y)
{
	struct srt_color c = srt_image_pixel(img, x, y);
	struct srt_ground_truth g = srt_image_ground_truth(img, x, y);
	const struct {
		const char *name;
		double v;
	} values[] = {
		{"R", c.r}, {"G", c.g}, {"B", c.b}, {"mask", srt_image_mask(img, x, y)},
		{"Z", g.depth}, {"distance", g.distance},
		{"N.x", g.normal.x}, {"N.y", g.normal.y}, {"N.z", g.normal.z},
		{"P.x", g.position.x}, {"P.y", g.position.y}, {"P.z", g.position.z},
		{"id", g.object_id},
	};
	for (size_t k = 0; k < sizeof values / sizeof values[0]; k++)
		if (!strcmp(values[k].name, name))
			return (float)values[k].v;
	CHECK(!"a channel the test does not know");
	return 0;
}

/* Pixels of channel c of f that differ from the image's values: bit for
 * bit as floats, or against the hand-rounded half (NaN as NaN). */
static size_t channel_mismatches(const struct exr_file *f, int c, const struct srt_image *img)
{
	size_t bad = 0;
	for (int y = 0; y < f->height; y++)
		for (int x = 0; x < f->width; x++) {
			float want = expected(img, f->name[c], x, y);
			size_t k = (size_t)y * f->width + x;
			if (f->type[c] == EXR_PIXEL_HALF) {
				uint16_t got = ((const uint16_t *)f->data[c])[k];
				bad += isnan(want) ? !half_is_nan(got) : got != half_bits(want);
			} else {
				bad += memcmp(&((const float *)f->data[c])[k], &want, sizeof want) != 0;
			}
		}
	return bad;
}

static void path_in_build(char *buf, size_t size, const char *name)
{
	snprintf(buf, size, "%s/%s", test_build_dir(), name);
}

/* The sorted channel list of a whole frame. */
static const char *const frame_channels[] = {"B", "G", "N.x", "N.y", "N.z", "P.x", "P.y",
					     "P.z", "R", "Z", "distance", "id", "mask"};
#define FRAME_NCH (int)(sizeof frame_channels / sizeof frame_channels[0])

static bool half_channel(const char *name)
{
	return !strcmp(name, "R") || !strcmp(name, "G") || !strcmp(name, "B") ||
	       !strcmp(name, "mask") || name[0] == 'N';
}

/* The frame, written with flags, read back: channels, types, layout, and
 * every value. */
static void check_frame(unsigned flags)
{
	struct srt_camera_desc d = fisheye();
	/* 40 lines: two ZIP blocks of 16 and a last one of 8 */
	struct srt_camera *cam = srt_camera_create(&d, 64, 40, NULL);
	if (!CHECK(cam != NULL))
		return;
	struct srt_image *img = render(cam, 64, 40, SRT_AOV_ALL);
	char path[512];
	path_in_build(path, sizeof path, flags ? "exr-frame-half.exr" : "exr-frame.exr");
	struct srt_output out = {.kind = SRT_OUTPUT_COLOR, .path = path, .flags = flags};
	struct {
		int no_ray, no_hit, hit;
	} seen = {0};
	struct exr_file f;
	if (img && CHECK(srt_write_outputs(img, cam, &out, 1, NULL)) && exr_read(path, &f, NULL)) {
		CHECK(f.width == 64 && f.height == 40 && f.windows_are_the_image);
		CHECK(f.compression == EXR_COMPRESSION_ZIP);
		CHECK(f.lineorder == EXR_LINEORDER_INCREASING_Y);
		CHECK(f.storage == EXR_STORAGE_SCANLINE);
		CHECK(f.nch == FRAME_NCH);
		for (int c = 0; c < f.nch && c < FRAME_NCH; c++) {
			CHECK(!strcmp(f.name[c], frame_channels[c]));
			bool half = (flags & SRT_OUTPUT_HALF) && half_channel(f.name[c]);
			CHECK(f.type[c] == (half ? EXR_PIXEL_HALF : EXR_PIXEL_FLOAT));
			size_t bad = channel_mismatches(&f, c, img);
			if (!CHECK(bad == 0))
				fprintf(stderr, "  channel %s: %zu pixels differ\n", f.name[c], bad);
		}
		/* the frame has all three cases the values tell apart */
		int z = exr_channel(&f, "Z");
		for (int k = 0; z >= 0 && k < 64 * 40; k++) {
			float v = ((const float *)f.data[z])[k];
			seen.no_ray += isnan(v);
			seen.no_hit += isinf(v) && v > 0;
			seen.hit += isfinite(v);
		}
		CHECK(seen.no_ray > 0 && seen.no_hit > 0 && seen.hit > 0);
		exr_file_free(&f);
	}
	unlink(path);
	srt_image_destroy(img);
	srt_camera_destroy(cam);
}

static void frame_holds_every_channel_bit_exact(void)
{
	check_frame(0);
}

static void half_frame_rounds_colour_and_normals_alone(void)
{
	check_frame(SRT_OUTPUT_HALF);
}

/* ---- the camera in the header ------------------------------------------- */

/* worldToCamera applied to a world point, as Imath does: a row vector on
 * the left, the last row the translation. */
static void apply_m44(const exr_attr_m44f_t *m, double x, double y, double z, double out[3])
{
	for (int j = 0; j < 3; j++)
		out[j] = x * m->m[j] + y * m->m[4 + j] + z * m->m[8 + j] + m->m[12 + j];
}

static void header_holds_the_camera(void)
{
	/* the centre of projection at (1, 2, 3) looking along (3, 0, 4) / 5:
	 * right = forward x up = (-0.8, 0, 0.6) (OpenCV's x right, y down, z
	 * forward being right-handed), up (0, 1, 0) */
	struct srt_camera_desc d = {.kind = SRT_CAMERA_PINHOLE, .anchor = SRT_ANCHOR_CENTER,
				    .position = {1, 2, 3}, .look_at = {4, 2, 7}, .up = {0, 1, 0},
				    .real_width = 1, .fov_deg = 40};
	struct srt_camera *cam = srt_camera_create(&d, 64, 48, NULL);
	if (!CHECK(cam != NULL))
		return;
	struct srt_image *img = render(cam, 64, 48, SRT_AOV_DEPTH);
	char path[512], json[512];
	path_in_build(path, sizeof path, "exr-camera.exr");
	path_in_build(json, sizeof json, "exr-camera.json");
	struct srt_output out = {.kind = SRT_OUTPUT_DEPTH, .path = path};
	struct exr_file f;
	exr_context_t ctx;
	if (img && CHECK(srt_write_outputs(img, cam, &out, 1, NULL)) &&
	    CHECK(srt_camera_write_json(cam, json, NULL)) && exr_read(path, &f, &ctx)) {
		exr_attr_m44f_t m;
		if (CHECK(exr_attr_get_m44f(ctx, 0, "worldToCamera", &m) == EXR_ERR_SUCCESS)) {
			double p[3];
			apply_m44(&m, 1, 2, 3, p); /* the camera: the origin */
			CHECK_NEAR(p[0], 0, 1e-6);
			CHECK_NEAR(p[1], 0, 1e-6);
			CHECK_NEAR(p[2], 0, 1e-6);
			apply_m44(&m, 1 + 6, 2, 3 + 8, p); /* 10 ahead: +z */
			CHECK_NEAR(p[0], 0, 1e-5);
			CHECK_NEAR(p[1], 0, 1e-5);
			CHECK_NEAR(p[2], 10, 1e-5);
			apply_m44(&m, 1 - 0.8, 2, 3 + 0.6, p); /* right: +x */
			CHECK_NEAR(p[0], 1, 1e-6);
			CHECK_NEAR(p[1], 0, 1e-6);
			CHECK_NEAR(p[2], 0, 1e-6);
			apply_m44(&m, 1, 3, 3, p); /* up: +y */
			CHECK_NEAR(p[0], 0, 1e-6);
			CHECK_NEAR(p[1], 1, 1e-6);
			CHECK_NEAR(p[2], 0, 1e-6);
			CHECK(m.m[3] == 0 && m.m[7] == 0 && m.m[11] == 0 && m.m[15] == 1);
		}
		const char *s = NULL;
		int32_t len = 0;
		CHECK(exr_attr_get_string(ctx, 0, "sewerrt/model", &len, &s) == EXR_ERR_SUCCESS &&
		      !strcmp(s, "pinhole"));
		/* fx = d_s W / real_width, d_s = 0.5 / tan(20 deg); fy the same
		 * (square pixels); cx = 32 - 0.5, cy = 24 - 0.5 (OpenCV's) */
		double fx = 0.5 / tan(20 * PI / 180) * 64, v = NAN;
		CHECK(exr_attr_get_double(ctx, 0, "sewerrt/fx", &v) == EXR_ERR_SUCCESS);
		CHECK_NEAR(v, fx, 1e-9);
		CHECK(exr_attr_get_double(ctx, 0, "sewerrt/fy", &v) == EXR_ERR_SUCCESS);
		CHECK_NEAR(v, fx, 1e-9);
		CHECK(exr_attr_get_double(ctx, 0, "sewerrt/cx", &v) == EXR_ERR_SUCCESS);
		CHECK_NEAR(v, 31.5, 1e-12);
		CHECK(exr_attr_get_double(ctx, 0, "sewerrt/cy", &v) == EXR_ERR_SUCCESS);
		CHECK_NEAR(v, 23.5, 1e-12);
		CHECK(exr_attr_get_string(ctx, 0, "sewerrt/pixel_convention", &len, &s) ==
		      EXR_ERR_SUCCESS && strstr(s, "OpenCV") && strstr(s, "(0, 0)"));
		/* the camera file, as srt_camera_write_json writes it (less its
		 * final newline) */
		FILE *jf = fopen(json, "rb");
		char text[65536];
		size_t n = jf ? fread(text, 1, sizeof text - 1, jf) : 0;
		if (jf)
			fclose(jf);
		text[n] = '\0';
		if (n && text[n - 1] == '\n')
			text[--n] = '\0';
		CHECK(n > 100 && exr_attr_get_string(ctx, 0, "sewerrt/camera", &len, &s) ==
				     EXR_ERR_SUCCESS && (size_t)len == n && !strcmp(s, text));
		exr_finish(&ctx);
		exr_file_free(&f);
	}
	/* without a camera: the frame alone */
	if (img && CHECK(srt_image_write_outputs(img, &out, 1, NULL)) && exr_read(path, &f, &ctx)) {
		const exr_attribute_t *a;
		const char *names[] = {"worldToCamera", "sewerrt/model", "sewerrt/camera",
				       "sewerrt/fx", "sewerrt/pixel_convention"};
		for (size_t k = 0; k < sizeof names / sizeof names[0]; k++)
			CHECK(exr_get_attribute_by_name(ctx, 0, names[k], &a) ==
			      EXR_ERR_NO_ATTR_BY_NAME);
		CHECK(f.nch == 1 && !strcmp(f.name[0], "Z"));
		exr_finish(&ctx);
		exr_file_free(&f);
	}
	unlink(path);
	unlink(json);
	srt_image_destroy(img);
	srt_camera_destroy(cam);
}

/* ---- one ground truth a file --------------------------------------------- */

static void one_ground_truth_holds_its_channels_alone(void)
{
	struct srt_camera_desc d = fisheye();
	struct srt_camera *cam = srt_camera_create(&d, 40, 30, NULL);
	if (!CHECK(cam != NULL))
		return;
	struct srt_image *img = render(cam, 40, 30, SRT_AOV_ALL);
	const struct {
		enum srt_output_kind kind;
		const char *file;
		int nch;
		const char *names[3];
		bool half; /* under SRT_OUTPUT_HALF */
	} cases[] = {
		{SRT_OUTPUT_DEPTH, "exr-z.exr", 1, {"Z"}, false},
		{SRT_OUTPUT_DISTANCE, "exr-distance.exr", 1, {"distance"}, false},
		{SRT_OUTPUT_NORMAL, "exr-n.exr", 3, {"N.x", "N.y", "N.z"}, true},
		{SRT_OUTPUT_POSITION, "exr-p.exr", 3, {"P.x", "P.y", "P.z"}, false},
		{SRT_OUTPUT_OBJECT_ID, "exr-id.exr", 1, {"id"}, false},
		{SRT_OUTPUT_MASK, "exr-mask.exr", 1, {"mask"}, true},
	};
	for (size_t k = 0; img && k < sizeof cases / sizeof cases[0]; k++) {
		char path[512];
		path_in_build(path, sizeof path, cases[k].file);
		/* every case in half: only normals and the mask change type */
		struct srt_output out = {.kind = cases[k].kind, .path = path,
					 .flags = SRT_OUTPUT_HALF};
		struct exr_file f;
		if (CHECK(srt_write_outputs(img, cam, &out, 1, NULL)) && exr_read(path, &f, NULL)) {
			if (!CHECK(f.nch == cases[k].nch))
				fprintf(stderr, "  %s: %d channels\n", cases[k].file, f.nch);
			for (int c = 0; c < f.nch && c < cases[k].nch; c++) {
				CHECK(!strcmp(f.name[c], cases[k].names[c]));
				CHECK(f.type[c] == (cases[k].half ? EXR_PIXEL_HALF : EXR_PIXEL_FLOAT));
				size_t bad = channel_mismatches(&f, c, img);
				if (!CHECK(bad == 0))
					fprintf(stderr, "  %s %s: %zu differ\n", cases[k].file, f.name[c], bad);
			}
			exr_file_free(&f);
		}
		unlink(path);
	}
	srt_image_destroy(img);
	srt_camera_destroy(cam);
}

/* ---- exrheader, OpenEXR's own tool --------------------------------------- */

static void exrheader_reads_the_frame(void)
{
	if (system("command -v exrheader >/dev/null 2>&1") != 0) {
		test_skip("exrheader (Debian's openexr) is not installed");
		return;
	}
	struct srt_camera_desc d = fisheye();
	struct srt_camera *cam = srt_camera_create(&d, 32, 24, NULL);
	if (!CHECK(cam != NULL))
		return;
	struct srt_image *img = render(cam, 32, 24, SRT_AOV_ALL);
	char path[512], cmd[600];
	path_in_build(path, sizeof path, "exr-header.exr");
	struct srt_output out = {.kind = SRT_OUTPUT_COLOR, .path = path, .flags = SRT_OUTPUT_HALF};
	static char text[1 << 16];
	size_t n = 0;
	if (img && CHECK(srt_write_outputs(img, cam, &out, 1, NULL))) {
		snprintf(cmd, sizeof cmd, "exrheader '%s' 2>&1", path);
		FILE *p = popen(cmd, "r");
		if (CHECK(p != NULL)) {
			n = fread(text, 1, sizeof text - 1, p);
			CHECK(pclose(p) == 0);
		}
	}
	text[n] = '\0';
	for (int c = 0; c < FRAME_NCH; c++) {
		char line[96];
		snprintf(line, sizeof line, "\n    %s, %s-bit floating-point, sampling 1 1",
			 frame_channels[c], half_channel(frame_channels[c]) ? "16" : "32");
		if (!CHECK(strstr(text, line)))
			fprintf(stderr, "  exrheader lacks:%s\n", line);
	}
	CHECK(strstr(text, "compression (type compression): zip, multi-scanline blocks"));
	CHECK(strstr(text, "dataWindow (type box2i): (0 0) - (31 23)"));
	CHECK(strstr(text, "lineOrder (type lineOrder): increasing y"));
	CHECK(strstr(text, "sewerrt/model (type string): \"fisheye\""));
	CHECK(strstr(text, "worldToCamera (type m44f):"));
	CHECK(strstr(text, "sewerrt/camera (type string): \"{"));
	unlink(path);
	srt_image_destroy(img);
	srt_camera_destroy(cam);
}

/* ---- OpenEXR 3.1's equal-size ZIP block ---------------------------------- */

static void equal_size_zip_block_reads_back(void)
{
	/* Block 2 (lines 16..31) of these depths is noise that zlib (Debian's
	 * 1.2.13, the level OpenEXR 3.1 uses) compresses, after OpenEXR's
	 * byte split and predictor, to exactly its raw 40960 bytes: the case
	 * the library stores wrongly (exr_writer.c, exr_compress). Were zlib
	 * to change, find such data again: a 640 x 16 block of test_rand
	 * values, seeds 1, 2, ... until the block's compressed size equals
	 * its raw size (about one seed in twenty). */
	struct srt_image *img = srt_image_create(640, 32, NULL);
	if (!CHECK(img != NULL))
		return;
	if (CHECK(image_alloc_aovs(img, SRT_AOV_DEPTH, NULL))) {
		struct test_rng r = {8};
		for (size_t k = 0; k < 640 * 32; k++)
			img->depth[k] = k < 640 * 16 ? 1.0 : test_rand(&r);
		char path[512];
		path_in_build(path, sizeof path, "exr-equal-block.exr");
		struct srt_output out = {.kind = SRT_OUTPUT_DEPTH, .path = path};
		struct exr_file f;
		if (CHECK(srt_image_write_outputs(img, &out, 1, NULL)) && exr_read(path, &f, NULL)) {
			CHECK(f.nch == 1 && f.type[0] == EXR_PIXEL_FLOAT);
			size_t bad = 0;
			for (size_t k = 0; k < 640 * 32; k++)
				bad += ((const float *)f.data[0])[k] != (float)img->depth[k];
			if (!CHECK(bad == 0))
				fprintf(stderr, "  %zu depths differ\n", bad);
			/* block 1 (ones) compresses; block 2 is stored raw */
			CHECK(f.raw_chunks == 1);
			exr_file_free(&f);
		}
		unlink(path);
	}
	srt_image_destroy(img);
}

/* ---- TUM depth PNGs ------------------------------------------------------ */

struct png16 {
	png_uint_32 width, height;
	int bit_depth, color_type, interlace;
	uint16_t *v; /* width x height, from the big-endian bytes */
};

/* Reads path with libpng's own reader, no transformations: the bytes as
 * stored. */
static bool png16_read(const char *path, struct png16 *p)
{
	memset(p, 0, sizeof *p);
	FILE *f = fopen(path, "rb");
	if (!CHECK(f != NULL))
		return false;
	png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
	png_infop info = png ? png_create_info_struct(png) : NULL;
	uint8_t *row = NULL;
	bool ok = false;
	if (!CHECK(png && info))
		goto done;
	if (setjmp(png_jmpbuf(png))) {
		CHECK(!"libpng could not read the file");
		goto done;
	}
	png_init_io(png, f);
	png_read_info(png, info);
	png_get_IHDR(png, info, &p->width, &p->height, &p->bit_depth, &p->color_type,
		     &p->interlace, NULL, NULL);
	if (!CHECK(p->bit_depth == 16 && p->color_type == PNG_COLOR_TYPE_GRAY &&
		   p->interlace == PNG_INTERLACE_NONE))
		goto done;
	row = malloc(2 * (size_t)p->width);
	p->v = malloc(sizeof *p->v * p->width * p->height);
	if (!CHECK(row && p->v))
		goto done;
	for (png_uint_32 y = 0; y < p->height; y++) {
		png_read_row(png, row, NULL);
		for (png_uint_32 x = 0; x < p->width; x++)
			p->v[y * p->width + x] = (uint16_t)(row[2 * x] << 8 | row[2 * x + 1]);
	}
	png_read_end(png, NULL);
	ok = true;
done:
	png_destroy_read_struct(&png, &info, NULL);
	free(row);
	fclose(f);
	if (!ok) {
		free(p->v);
		p->v = NULL;
	}
	return ok;
}

static void depth16_values_by_hand(void)
{
	/* depths and what TUM's 16 bits hold of them at 5000 and at 1000 a
	 * unit: round(d x s), 0 for no ray (NaN), no hit (+inf), behind the
	 * camera (< 0) and past 65535 */
	const struct {
		double depth;
		uint16_t at5000, at1000;
	} cases[] = {
		{1.23456, 6173, 1235},  /* 6172.8, 1234.56 */
		{NAN, 0, 0},
		{INFINITY, 0, 0},
		{-0.5, 0, 0},
		{13.107, 65535, 13107}, /* 65535 exactly: the largest kept */
		{13.1072, 0, 13107},    /* 65536: past; 13107.2 */
		{0.00009, 0, 0},        /* 0.45, 0.09 */
		{0.00011, 1, 0},        /* 0.55, 0.11 */
		{65.6, 0, 0},           /* 328000, 65600: both past */
		{3.0, 15000, 3000},
	};
	const int n = (int)(sizeof cases / sizeof cases[0]);
	struct srt_image *img = srt_image_create(n, 1, NULL);
	if (!CHECK(img != NULL) || !CHECK(image_alloc_aovs(img, SRT_AOV_DEPTH, NULL))) {
		srt_image_destroy(img);
		return;
	}
	for (int k = 0; k < n; k++)
		img->depth[k] = cases[k].depth;
	char a[512], b[512];
	path_in_build(a, sizeof a, "exr-depth16-5000.png");
	path_in_build(b, sizeof b, "exr-depth16-1000.png");
	struct srt_output out[2] = {{.kind = SRT_OUTPUT_DEPTH16, .path = a},
				    {.kind = SRT_OUTPUT_DEPTH16, .path = b, .depth_scale = 1000}};
	struct png16 p, q;
	if (CHECK(srt_image_write_outputs(img, out, 2, NULL)) && png16_read(a, &p)) {
		if (png16_read(b, &q)) {
			CHECK(p.width == (png_uint_32)n && p.height == 1);
			for (int k = 0; k < n; k++) {
				if (!CHECK(p.v[k] == cases[k].at5000 && q.v[k] == cases[k].at1000))
					fprintf(stderr, "  depth %g: %u and %u\n", cases[k].depth,
						p.v[k], q.v[k]);
			}
			free(q.v);
		}
		free(p.v);
	}
	unlink(a);
	unlink(b);
	srt_image_destroy(img);
}

static void depth16_of_a_board_at_a_known_depth(void)
{
	/* a 1 x 1 board in the x-z plane seen from 2.34567 straight above: its
	 * depth along the view axis is 2.34567 everywhere, round(11728.35) =
	 * 11728 at TUM's 5000, round(2345.67) = 2346 at 1000; the view's
	 * corners (2.34567 tan 30 = 1.35 to each side) miss it: 0 */
	struct srt_scene *s = srt_scene_create(NULL);
	struct srt_material m = srt_material_default();
	int mi = srt_scene_add_material(s, &m, NULL);
	int board = srt_scene_add_board(s, 1, 1, mi, NULL, NULL);
	CHECK(board >= 0 && srt_scene_commit(s, NULL));
	struct srt_camera_desc d = {.kind = SRT_CAMERA_PINHOLE, .anchor = SRT_ANCHOR_CENTER,
				    .position = {0, 2.34567, 0}, .look_at = {0, 0, 0},
				    .up = {0, 0, -1}, .real_width = 1, .fov_deg = 60};
	struct srt_render_settings st = {.width = 32, .height = 24, .max_depth = 1,
					 .threads = 2, .aovs = SRT_AOV_DEPTH | SRT_AOV_OBJECT_ID};
	struct srt_image *img = test_render(s, &d, &st, NULL, NULL);
	srt_scene_destroy(s);
	if (!CHECK(img != NULL))
		return;
	char a[512], b[512];
	path_in_build(a, sizeof a, "exr-board-5000.png");
	path_in_build(b, sizeof b, "exr-board-1000.png");
	struct srt_output out[2] = {{.kind = SRT_OUTPUT_DEPTH16, .path = a},
				    {.kind = SRT_OUTPUT_DEPTH16, .path = b, .depth_scale = 1000}};
	struct png16 p, q;
	if (CHECK(srt_image_write_outputs(img, out, 2, NULL)) && png16_read(a, &p)) {
		if (png16_read(b, &q)) {
			CHECK(p.width == 32 && p.height == 24 && q.width == 32 && q.height == 24);
			int on = 0, off = 0;
			for (int y = 0; y < 24; y++)
				for (int x = 0; x < 32; x++) {
					bool hit = srt_image_ground_truth(img, x, y).object_id == board;
					uint16_t v = p.v[y * 32 + x], w = q.v[y * 32 + x];
					CHECK(hit ? v == 11728 && w == 2346 : v == 0 && w == 0);
					on += hit;
					off += !hit;
				}
			CHECK(p.v[12 * 32 + 16] == 11728);
			CHECK(p.v[0] == 0 && q.v[0] == 0);
			CHECK(on > 50 && off > 50);
			free(q.v);
		}
		free(p.v);
	}
	unlink(a);
	unlink(b);
	srt_image_destroy(img);
}

/* ---- refusals ------------------------------------------------------------ */

static bool folder_is_empty(const char *dir)
{
	DIR *d = opendir(dir);
	if (!d)
		return false;
	bool empty = true;
	for (struct dirent *e; (e = readdir(d));)
		if (strcmp(e->d_name, ".") && strcmp(e->d_name, ".."))
			empty = false;
	closedir(d);
	return empty;
}

static void refused_outputs_name_the_file(void)
{
	struct srt_camera_desc d = fisheye();
	struct srt_camera *cam = srt_camera_create(&d, 16, 12, NULL);
	if (!CHECK(cam != NULL))
		return;
	struct srt_image *img = render(cam, 16, 12, SRT_AOV_NORMAL);
	char dir[512], a[600], b[600], png[600];
	path_in_build(dir, sizeof dir, "exr-refusals");
	mkdir(dir, 0777);
	snprintf(a, sizeof a, "%s/a.exr", dir);
	snprintf(png, sizeof png, "%s/d.png", dir);
	struct srt_error e;
	const struct {
		struct srt_output out;
		enum srt_status code;
		const char *says;
	} cases[] = {
		{{.kind = SRT_OUTPUT_DEPTH16, .path = "x/d.pfm"}, SRT_ERR_INVALID, "must end in .png"},
		{{.kind = SRT_OUTPUT_DEPTH16, .path = "x/d.exr"}, SRT_ERR_INVALID, "must end in .png"},
		{{.kind = SRT_OUTPUT_DEPTH16, .path = "x/d.png", .depth_scale = -1}, SRT_ERR_INVALID,
		 "depth_scale -1 must be finite"},
		{{.kind = SRT_OUTPUT_DEPTH16, .path = "x/d.png", .depth_scale = NAN}, SRT_ERR_INVALID,
		 "depth_scale nan must be finite"},
		{{.kind = SRT_OUTPUT_DEPTH16, .path = "x/d.png", .depth_scale = INFINITY},
		 SRT_ERR_INVALID, "must be finite"},
		{{.kind = SRT_OUTPUT_DEPTH, .path = "x/d.pfm", .depth_scale = 5000}, SRT_ERR_INVALID,
		 "depth_scale is for 16-bit depth"},
		{{.kind = SRT_OUTPUT_COLOR, .path = "x/c.png", .flags = SRT_OUTPUT_HALF},
		 SRT_ERR_INVALID, "are for OpenEXR files"},
		{{.kind = SRT_OUTPUT_COLOR, .path = "x/c.exr", .flags = 2}, SRT_ERR_INVALID,
		 "unknown output flags 0x2"},
		{{.kind = SRT_OUTPUT_COLOR, .path = "x/c.tif"}, SRT_ERR_INVALID, ".png, .pfm or .exr"},
		/* the render kept normals alone */
		{{.kind = SRT_OUTPUT_DEPTH16, .path = png}, SRT_ERR_STATE, "the render kept no depth"},
		{{.kind = SRT_OUTPUT_DEPTH, .path = a}, SRT_ERR_STATE, "the render kept no depth"},
	};
	for (size_t k = 0; img && k < sizeof cases / sizeof cases[0]; k++) {
		bool ok = srt_write_outputs(img, cam, &cases[k].out, 1, &e);
		if (!CHECK(!ok && e.code == cases[k].code && strstr(e.message, cases[k].out.path) &&
			   strstr(e.message, cases[k].says)))
			fprintf(stderr, "  case %zu: %s\n", k, ok ? "written" : e.message);
		/* the check before a render refuses the names alike */
		if (cases[k].code == SRT_ERR_INVALID)
			CHECK(!srt_image_check_outputs(&cases[k].out, 1, 16, 12, &e) &&
			      strstr(e.message, cases[k].says));
	}
	/* an .exr into a missing folder: refused, and the set's other file
	 * (written first) is not left behind */
	snprintf(b, sizeof b, "%s/missing/b.exr", dir);
	struct srt_output set[2] = {{.kind = SRT_OUTPUT_COLOR, .path = a},
				    {.kind = SRT_OUTPUT_NORMAL, .path = b}};
	CHECK(img && !srt_write_outputs(img, cam, set, 2, &e) && strstr(e.message, b));
	CHECK(folder_is_empty(dir));
	/* and the check accepts an .exr where it can go */
	CHECK(srt_image_check_outputs(set, 1, 16, 12, NULL));
	rmdir(dir);
	srt_image_destroy(img);
	srt_camera_destroy(cam);
}

static void ids_past_two_to_24_are_refused(void)
{
	/* a float holds every integer up to 2^24 = 16777216; 16777217 would
	 * read back as 16777216 */
	struct srt_image *img = srt_image_create(3, 2, NULL);
	if (!CHECK(img != NULL) || !CHECK(image_alloc_aovs(img, SRT_AOV_OBJECT_ID, NULL))) {
		srt_image_destroy(img);
		return;
	}
	char path[512];
	path_in_build(path, sizeof path, "exr-ids.exr");
	img->object_id[4] = 16777216;
	struct srt_output out = {.kind = SRT_OUTPUT_OBJECT_ID, .path = path};
	struct exr_file f;
	if (CHECK(srt_image_write_outputs(img, &out, 1, NULL)) && exr_read(path, &f, NULL)) {
		CHECK(((const float *)f.data[0])[4] == 16777216.0f);
		CHECK(((const float *)f.data[0])[0] == -1.0f);
		exr_file_free(&f);
	}
	unlink(path);
	img->object_id[5] = 16777217;
	struct srt_error e;
	CHECK(!srt_image_write_outputs(img, &out, 1, &e) && strstr(e.message, path) &&
	      strstr(e.message, "object id 16777217 is past 2^24"));
	CHECK(access(path, F_OK) != 0);
	srt_image_destroy(img);
}

const struct test_case tests_exr[] = {
	{"half_conversion_by_hand", half_conversion_by_hand},
	{"frame_holds_every_channel_bit_exact", frame_holds_every_channel_bit_exact},
	{"half_frame_rounds_colour_and_normals_alone", half_frame_rounds_colour_and_normals_alone},
	{"header_holds_the_camera", header_holds_the_camera},
	{"one_ground_truth_holds_its_channels_alone", one_ground_truth_holds_its_channels_alone},
	{"exrheader_reads_the_frame", exrheader_reads_the_frame},
	{"equal_size_zip_block_reads_back", equal_size_zip_block_reads_back},
	{"depth16_values_by_hand", depth16_values_by_hand},
	{"depth16_of_a_board_at_a_known_depth", depth16_of_a_board_at_a_known_depth},
	{"refused_outputs_name_the_file", refused_outputs_name_the_file},
	{"ids_past_two_to_24_are_refused", ids_past_two_to_24_are_refused},
	{NULL, NULL},
};
