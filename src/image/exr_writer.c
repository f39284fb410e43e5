/* OpenEXR files through the library's C API (OpenEXRCore, never the C++
 * one): one scanline part, rows in increasing y, data window = display
 * window = the image.
 *
 * Channels (exr_channels below is the one list; docs/exr.md gives it to
 * readers): R G B linear radiance (not sRGB); mask 1 where the camera gave
 * the pixel a ray, 0 where not; Z depth along the view axis; distance
 * along the ray; N.x N.y N.z the world-space normal; P.x P.y P.z the
 * world-space hit point; id the object's id. An .exr of SRT_OUTPUT_COLOR
 * is the whole frame: colour, mask and every ground truth the render kept;
 * an .exr of one ground truth (or the mask) holds its channels alone. The
 * values are image_output_values's, as the PFM holds them: NaN where there
 * is no ray, +inf where the ray hits nothing (Z, distance, P), normal 0
 * and id -1 there.
 *
 * Types: 32-bit float. With SRT_OUTPUT_HALF the colour, mask and normals
 * are half floats (the library converts, rounding to nearest even); Z,
 * distance, P and id stay 32-bit float, since half's 11 significant bits
 * would step positions and depths by 1/1024 of their size and skip ids
 * past 2048. A float holds every id up to 2^24 exactly; a larger one is
 * refused.
 *
 * Compression: ZIP (zlib over blocks of 16 lines, the file layout's
 * ZIP_COMPRESSION). It is lossless, so every float comes back bit for bit
 * (PXR24, B44 and DWA are lossy), and every OpenEXR reader has it (OpenCV's
 * and tinyexr among them). PIZ is smaller and faster on a rendered frame
 * (docs/exr.md has the figures) but needs a wavelet decoder that small
 * readers lack; ZIPS's single lines compress a little worse.
 *
 * The camera, when the output set has one (srt_write_outputs): the
 * standard attribute worldToCamera, and sewerrt's own (see
 * exr_add_camera). */
#include <cJSON.h>
#include <errno.h>
#include <math.h>
#include <openexr.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>

#include "camera/camera.h"
#include "core/error.h"
#include "image/image_impl.h"

struct exr_channel {
	const char *name;
	enum srt_output_kind kind; /* what image_output_values gives it */
	int component;             /* which of its values */
	bool half_allowed;         /* SRT_OUTPUT_HALF makes it half */
};

static const struct exr_channel exr_channels[] = {
	{"R", SRT_OUTPUT_COLOR, 0, true},
	{"G", SRT_OUTPUT_COLOR, 1, true},
	{"B", SRT_OUTPUT_COLOR, 2, true},
	{"mask", SRT_OUTPUT_MASK, 0, true},
	{"Z", SRT_OUTPUT_DEPTH, 0, false},
	{"distance", SRT_OUTPUT_DISTANCE, 0, false},
	{"N.x", SRT_OUTPUT_NORMAL, 0, true},
	{"N.y", SRT_OUTPUT_NORMAL, 1, true},
	{"N.z", SRT_OUTPUT_NORMAL, 2, true},
	{"P.x", SRT_OUTPUT_POSITION, 0, false},
	{"P.y", SRT_OUTPUT_POSITION, 1, false},
	{"P.z", SRT_OUTPUT_POSITION, 2, false},
	{"id", SRT_OUTPUT_OBJECT_ID, 0, false},
};
#define EXR_NCHANNELS (sizeof exr_channels / sizeof exr_channels[0])

/* A chunk's size is a 32-bit count in the file layout; the widest image
 * sewerrt renders keeps a ZIP block of 16 lines of every channel (the
 * writer's only buffer, tens of MB at most) far inside it. */
_Static_assert((long long)SRT_MAX_IMAGE_SIDE * 16 * EXR_NCHANNELS * sizeof(float) <= INT32_MAX,
	       "a 16-line block of the widest frame fits an OpenEXR chunk");

/* The largest integer every smaller one of which a float holds exactly. */
#define EXR_FLOAT_EXACT 16777216.0 /* 2^24 */

/* What the library's callbacks report into: the file, and how it failed. */
struct exr_job {
	FILE *f;
	int write_errno;  /* of a failed write, else 0 */
	char message[256]; /* the library's first error message */
	exr_result_t (*compress)(exr_encode_pipeline_t *p); /* the library's own */
};

/* The library writes through the FILE* of the output set's temporary
 * (exr_context_initializer_t.write_fn), so the all-or-nothing rename stays
 * the output set's: pwrite's semantics, as the library asks, by a seek and
 * a write (one thread writes). */
static int64_t exr_stream_write(exr_const_context_t ctxt, void *user, const void *buf,
				uint64_t size, uint64_t offset,
				exr_stream_error_func_ptr_t error_cb)
{
	(void)ctxt;
	(void)error_cb;
	struct exr_job *job = user;
	errno = 0;
	if (offset > (uint64_t)INT64_MAX || fseeko(job->f, (off_t)offset, SEEK_SET) != 0 ||
	    fwrite(buf, 1, size, job->f) != size) {
		job->write_errno = errno ? errno : EIO;
		return -1;
	}
	return (int64_t)size;
}

/* The library's messages, which it would otherwise print: kept for ours. */
static void exr_note_error(exr_const_context_t ctxt, exr_result_t code, const char *msg)
{
	void *user = NULL;
	if (exr_get_user_data(ctxt, &user) != EXR_ERR_SUCCESS || !user)
		return;
	struct exr_job *job = user;
	if (!job->message[0])
		snprintf(job->message, sizeof job->message, "%s",
			 msg ? msg : exr_get_default_error_message(code));
}

static bool exr_fail(const struct exr_job *job, exr_result_t rv, const char *path,
		     struct srt_error *err)
{
	if (job->write_errno)
		return error_fail(err, SRT_ERR_IO, "%s: write failed: %s", path,
				strerror(job->write_errno));
	return error_fail(err, rv == EXR_ERR_OUT_OF_MEMORY ? SRT_ERR_NOMEM : SRT_ERR_IO,
			"%s: cannot write OpenEXR: %s", path,
			job->message[0] ? job->message : exr_get_default_error_message(rv));
}

/* OpenEXR 3.1's ZIP encoder keeps zlib's output when it is exactly as long
 * as the raw block, while readers take a block as long as its raw size to
 * be raw (the file layout stores a block that does not shrink
 * uncompressed): that block reads back as garbage. Noisy floats meet it
 * (one 16-line block of a 640 x 480 frame of random depths; the test
 * exr/equal_size_zip_block_reads_back keeps such a block). Upstream fixed
 * it later (OpenEXR issue #2306); here the pipeline's compress hook stores
 * such a block raw. */
static exr_result_t exr_compress(exr_encode_pipeline_t *p)
{
	const struct exr_job *job = p->encoding_user_data;
	exr_result_t rv = job->compress(p);
	if (rv == EXR_ERR_SUCCESS && p->compressed_bytes == p->packed_bytes &&
	    p->compressed_buffer != p->packed_buffer)
		memcpy(p->compressed_buffer, p->packed_buffer, p->packed_bytes);
	return rv;
}

/* The channels an output of kind holds, as indices into exr_channels. */
static size_t exr_select(const struct srt_image *img, enum srt_output_kind kind,
			 size_t *chans)
{
	size_t n = 0;
	for (size_t c = 0; c < EXR_NCHANNELS; c++) {
		enum srt_output_kind k = exr_channels[c].kind;
		if (kind == SRT_OUTPUT_COLOR ? image_has_output(img, k) : k == kind)
			chans[n++] = c;
	}
	return n;
}

/* Lines y0 .. y0 + lines - 1 of the n channels chans, into planes span
 * floats apart (a whole block's, though the last block may be shorter). */
static bool exr_fill(const struct srt_image *img, const size_t *chans, size_t n, int y0,
		     int lines, float *plane, size_t span, const char *path,
		     struct srt_error *err)
{
	size_t w = (size_t)img->width;
	for (size_t at = 0; at < (size_t)lines * w; at++) {
		size_t k = (size_t)y0 * w + at;
		double v[3];
		int kind = -1;
		for (size_t j = 0; j < n; j++) {
			const struct exr_channel *c = &exr_channels[chans[j]];
			if ((int)c->kind != kind) {
				kind = (int)c->kind;
				image_output_values(img, c->kind, k, v);
				if (c->kind == SRT_OUTPUT_OBJECT_ID && fabs(v[0]) > EXR_FLOAT_EXACT)
					return error_fail(err, SRT_ERR_INVALID,
							"%s: object id %.0f is past 2^24, which "
							"the float channel id cannot hold exactly",
							path, v[0]);
			}
			plane[j * span + at] = (float)v[c->component];
		}
	}
	return true;
}

/* The camera in the header.
 *
 * worldToCamera (m44f), as OpenEXR's "Standard Attributes" define it: it
 * takes world points to the renderer's camera space, whose origin is the
 * camera, x right and y up in the image, z the viewing direction (points
 * ahead have z > 0): left-handed, RenderMan's. Imath multiplies a row
 * vector from the left, so the matrix's columns are the camera's axes and
 * its last row the translation: for a world point X,
 *   x = X . right - C . right,  y = X . up - C . up,  z = X . forward - C . forward
 * with C the centre of projection (the lens centre; the plain camera's
 * rectangle centre), i.e. m[4 r + j] = axis_j[r] for r < 3 and
 * m[12 + j] = -C . axis_j. OpenCV's camera frame is this one with y
 * negated. A float matrix: the camera file in sewerrt/camera has the
 * exact (double) pose.
 *
 * sewerrt/model (string): the model's name; sewerrt/camera (string): the
 * camera file as srt_camera_write_json writes it; sewerrt/fx, fy, cx, cy
 * (double): its "intrinsics" (models without a camera matrix, the
 * panoramas, have none), in OpenCV's pixel convention, which
 * sewerrt/pixel_convention (string) states as the camera file does. */
static exr_result_t exr_add_camera(exr_context_t ctx, int part, const struct srt_camera *c)
{
	const struct srt_camera_desc *d;
	const struct camera *cam = camera_of(c, &d);
	const struct vec3 axis[3] = {cam->right, cam->up, cam->forward};
	exr_attr_m44f_t m = {.m = {0}};
	for (int j = 0; j < 3; j++) {
		m.m[0 + j] = (float)axis[j].x;
		m.m[4 + j] = (float)axis[j].y;
		m.m[8 + j] = (float)axis[j].z;
		m.m[12 + j] = (float)-v3_dot(axis[j], cam->center);
	}
	m.m[15] = 1;
	exr_result_t rv = exr_attr_set_m44f(ctx, part, "worldToCamera", &m);
	if (rv == EXR_ERR_SUCCESS)
		rv = exr_attr_set_string(ctx, part, "sewerrt/model",
					 srt_camera_model_name(srt_camera_kind_of(c)));
	/* the camera file's tree: its text for sewerrt/camera, its intrinsics
	 * for the doubles */
	cJSON *doc = rv == EXR_ERR_SUCCESS ? camera_json_document(cam, d) : NULL;
	char *text = doc ? cJSON_Print(doc) : NULL;
	if (rv == EXR_ERR_SUCCESS && !text)
		rv = EXR_ERR_OUT_OF_MEMORY; /* the document is ours: only memory fails */
	if (rv == EXR_ERR_SUCCESS)
		rv = exr_attr_set_string(ctx, part, "sewerrt/camera", text);
	const cJSON *in = cJSON_GetObjectItemCaseSensitive(doc, "intrinsics");
	static const char *const keys[][2] = {{"fx", "sewerrt/fx"}, {"fy", "sewerrt/fy"},
					      {"cx", "sewerrt/cx"}, {"cy", "sewerrt/cy"}};
	for (size_t k = 0; rv == EXR_ERR_SUCCESS && in && k < 4; k++) {
		const cJSON *v = cJSON_GetObjectItemCaseSensitive(in, keys[k][0]);
		if (cJSON_IsNumber(v))
			rv = exr_attr_set_double(ctx, part, keys[k][1], v->valuedouble);
	}
	const cJSON *conv = cJSON_GetObjectItemCaseSensitive(doc, "conventions");
	const cJSON *pixels = cJSON_GetObjectItemCaseSensitive(conv, "pixels");
	if (rv == EXR_ERR_SUCCESS && cJSON_IsString(pixels))
		rv = exr_attr_set_string(ctx, part, "sewerrt/pixel_convention",
					 pixels->valuestring);
	cJSON_Delete(doc);
	free(text);
	return rv;
}

/* The encoder's channel c reads plane j of the block (the library keeps
 * the channels sorted by name, so they are matched by name). */
static void exr_point_channels(exr_encode_pipeline_t *enc, const size_t *chans, size_t n,
			       const float *plane, size_t span, size_t width)
{
	for (int c = 0; c < enc->channel_count; c++) {
		exr_coding_channel_info_t *ch = &enc->channels[c];
		size_t j = 0;
		while (j + 1 < n && strcmp(exr_channels[chans[j]].name, ch->channel_name))
			j++;
		/* floats in; the library converts those of half channels */
		ch->user_data_type = EXR_PIXEL_FLOAT;
		ch->user_bytes_per_element = sizeof(float);
		ch->user_pixel_stride = sizeof(float);
		ch->user_line_stride = (int32_t)(width * sizeof(float));
		ch->encode_from_ptr = (const uint8_t *)(plane + j * span);
	}
}

/* The pixels, one chunk (a ZIP block of lines) at a time. */
static exr_result_t exr_write_pixels(exr_context_t ctx, int part, const struct image_output *o,
				     const size_t *chans, size_t n, struct exr_job *job,
				     const char *path, struct srt_error *err, bool *filled)
{
	const struct srt_image *img = o->img;
	int32_t lines = 0;
	exr_result_t rv = exr_get_scanlines_per_chunk(ctx, part, &lines);
	if (rv != EXR_ERR_SUCCESS)
		return rv;
	size_t w = (size_t)img->width, span = (size_t)lines * w;
	float *plane = malloc(n * span * sizeof *plane);
	if (!plane)
		return EXR_ERR_OUT_OF_MEMORY;
	exr_encode_pipeline_t enc = {0};
	bool started = false;
	*filled = true;
	for (int y = 0; rv == EXR_ERR_SUCCESS && y < img->height; y += lines) {
		exr_chunk_info_t ci;
		rv = exr_write_scanline_chunk_info(ctx, part, y, &ci);
		if (rv != EXR_ERR_SUCCESS)
			break;
		if (!exr_fill(img, chans, n, y, ci.height, plane, span, path, err)) {
			*filled = false;
			break;
		}
		rv = started ? exr_encoding_update(ctx, part, &ci, &enc)
			     : exr_encoding_initialize(ctx, part, &ci, &enc);
		if (rv != EXR_ERR_SUCCESS)
			break;
		exr_point_channels(&enc, chans, n, plane, span, w);
		if (!started) {
			started = true;
			rv = exr_encoding_choose_default_routines(ctx, part, &enc);
		}
		/* the compress hook, set again should an update reset it */
		if (rv == EXR_ERR_SUCCESS && enc.compress_fn && enc.compress_fn != exr_compress) {
			job->compress = enc.compress_fn;
			enc.compress_fn = exr_compress;
		}
		enc.encoding_user_data = job;
		if (rv == EXR_ERR_SUCCESS)
			rv = exr_encoding_run(ctx, part, &enc);
	}
	if (started)
		exr_encoding_destroy(ctx, &enc);
	free(plane);
	return rv;
}

bool image_write_exr(const struct image_output *o, FILE *f, const char *path,
		     struct srt_error *err)
{
	const struct srt_image *img = o->img;
	bool half = o->out->flags & SRT_OUTPUT_HALF;
	size_t chans[EXR_NCHANNELS];
	size_t n = exr_select(img, o->out->kind, chans);
	struct exr_job job = {.f = f};
	const exr_context_initializer_t init = {
		.size = sizeof init,
		.error_handler_fn = exr_note_error,
		.user_data = &job,
		.write_fn = exr_stream_write,
		.zip_level = -2,     /* the library's default level */
		.dwa_quality = -1.f, /* (unused: not DWA) */
	};
	exr_context_t ctx = NULL;
	int part = 0;
	/* with a write function the name only labels the library's messages */
	exr_result_t rv = exr_start_write(&ctx, path, EXR_WRITE_FILE_DIRECTLY, &init);
	if (rv == EXR_ERR_SUCCESS)
		rv = exr_add_part(ctx, NULL, EXR_STORAGE_SCANLINE, &part);
	/* display window = data window = (0, 0) - (width - 1, height - 1),
	 * increasing y, pixel aspect 1 */
	if (rv == EXR_ERR_SUCCESS)
		rv = exr_initialize_required_attr_simple(ctx, part, img->width, img->height,
							 EXR_COMPRESSION_ZIP);
	for (size_t j = 0; rv == EXR_ERR_SUCCESS && j < n; j++) {
		const struct exr_channel *c = &exr_channels[chans[j]];
		/* the perceptual hint steers lossy compressions alone */
		rv = exr_add_channel(ctx, part, c->name,
				     half && c->half_allowed ? EXR_PIXEL_HALF : EXR_PIXEL_FLOAT,
				     EXR_PERCEPTUALLY_LOGARITHMIC, 1, 1);
	}
	if (rv == EXR_ERR_SUCCESS && o->cam)
		rv = exr_add_camera(ctx, part, o->cam);
	if (rv == EXR_ERR_SUCCESS)
		rv = exr_write_header(ctx);
	bool filled = true;
	if (rv == EXR_ERR_SUCCESS)
		rv = exr_write_pixels(ctx, part, o, chans, n, &job, path, err, &filled);
	/* finish writes the chunk offsets and frees the context, also after
	 * a failure (the temporary is removed then) */
	exr_result_t done = ctx ? exr_finish(&ctx) : EXR_ERR_SUCCESS;
	if (!filled)
		return false; /* said */
	if (rv == EXR_ERR_SUCCESS)
		rv = done;
	return rv == EXR_ERR_SUCCESS || exr_fail(&job, rv, path, err);
}
