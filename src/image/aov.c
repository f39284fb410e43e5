/* Ground-truth buffers (AOVs) beside the colour: allocation, "no ray"
 * filling and per-pixel reads. */
#include <math.h>
#include <stdlib.h>
#include <unistd.h>

#include "core/error.h"
#include "image/image_impl.h"

size_t image_aov_bytes(unsigned aovs)
{
	size_t b = 0;
	if (aovs & SRT_AOV_DISTANCE)
		b += sizeof(double);
	if (aovs & SRT_AOV_DEPTH)
		b += sizeof(double);
	if (aovs & SRT_AOV_NORMAL)
		b += 3 * sizeof(float);
	if (aovs & SRT_AOV_OBJECT_ID)
		b += sizeof(int32_t);
	if (aovs & SRT_AOV_POSITION)
		b += 3 * sizeof(double);
	return b;
}

bool image_alloc_aovs(struct srt_image *img, unsigned aovs, struct srt_error *err)
{
	if (aovs & ~(unsigned)SRT_AOV_ALL)
		return error_fail(err, SRT_ERR_INVALID, "aovs: unknown bits 0x%x",
				aovs & ~(unsigned)SRT_AOV_ALL);
	size_t n = (size_t)img->width * img->height;
	double need = (double)n * (double)(image_aov_bytes(aovs) + 3 * sizeof(float) + 1);
	double have = (double)sysconf(_SC_PHYS_PAGES) * (double)sysconf(_SC_PAGESIZE);
	if (have > 0 && need > have)
		return error_fail(err, SRT_ERR_NOMEM,
				"width/height: a %d x %d image with its ground truth needs "
				"%.1f GiB, more than the machine's %.1f GiB", img->width,
				img->height, need / (1 << 30), have / (1 << 30));
	bool ok = true;
	if (aovs & SRT_AOV_DISTANCE)
		ok &= (img->distance = image_buffer(n * sizeof(double))) != NULL;
	if (aovs & SRT_AOV_DEPTH)
		ok &= (img->depth = image_buffer(n * sizeof(double))) != NULL;
	if (aovs & SRT_AOV_NORMAL)
		ok &= (img->normal = image_buffer(3 * n * sizeof(float))) != NULL;
	if (aovs & SRT_AOV_OBJECT_ID)
		ok &= (img->object_id = image_buffer(n * sizeof(int32_t))) != NULL;
	if (aovs & SRT_AOV_POSITION)
		ok &= (img->position = image_buffer(3 * n * sizeof(double))) != NULL;
	if (!ok)
		return error_fail(err, SRT_ERR_NOMEM, "out of memory for the ground truth of a "
				"%d x %d image", img->width, img->height);
	img->aovs = aovs;
	for (size_t k = 0; k < n; k++) {
		if (img->distance)
			img->distance[k] = NAN;
		if (img->depth)
			img->depth[k] = NAN;
		if (img->object_id)
			img->object_id[k] = -1;
		for (int c = 0; c < 3; c++) {
			if (img->normal)
				img->normal[3 * k + c] = NAN;
			if (img->position)
				img->position[3 * k + c] = NAN;
		}
	}
	return true;
}

unsigned srt_image_aovs(const struct srt_image *img)
{
	return img->aovs;
}

bool image_has_output(const struct srt_image *img, enum srt_output_kind kind)
{
	switch (kind) {
	case SRT_OUTPUT_COLOR:
	case SRT_OUTPUT_MASK:
		return true;
	case SRT_OUTPUT_DISTANCE:
		return img->distance != NULL;
	case SRT_OUTPUT_DEPTH:
	case SRT_OUTPUT_DEPTH16:
		return img->depth != NULL;
	case SRT_OUTPUT_NORMAL:
		return img->normal != NULL;
	case SRT_OUTPUT_OBJECT_ID:
		return img->object_id != NULL;
	case SRT_OUTPUT_POSITION:
		return img->position != NULL;
	case SRT_OUTPUT_CAMERA:
		return false; /* the camera's, not the image's */
	}
	return false;
}

int image_output_channels(enum srt_output_kind kind)
{
	return kind == SRT_OUTPUT_COLOR || kind == SRT_OUTPUT_NORMAL ||
	       kind == SRT_OUTPUT_POSITION ? 3 : 1;
}

int image_png_channels(enum srt_output_kind kind)
{
	/* previews of ids are in colour */
	return kind == SRT_OUTPUT_OBJECT_ID ? 3 : image_output_channels(kind);
}

static const char *const kind_names[] = {
	[SRT_OUTPUT_COLOR] = "colour", [SRT_OUTPUT_MASK] = "mask",
	[SRT_OUTPUT_DISTANCE] = "distance", [SRT_OUTPUT_DEPTH] = "depth",
	[SRT_OUTPUT_NORMAL] = "normal", [SRT_OUTPUT_OBJECT_ID] = "object id",
	[SRT_OUTPUT_POSITION] = "position", [SRT_OUTPUT_CAMERA] = "camera",
	[SRT_OUTPUT_DEPTH16] = "depth",
};
const char *image_output_name(enum srt_output_kind kind)
{
	return (unsigned)kind < sizeof kind_names / sizeof kind_names[0] && kind_names[kind]
		       ? kind_names[kind] : "unknown";
}

int srt_image_channels(enum srt_output_kind kind)
{
	switch (kind) {
	case SRT_OUTPUT_COLOR:
	case SRT_OUTPUT_NORMAL:
	case SRT_OUTPUT_POSITION:
		return 3;
	case SRT_OUTPUT_MASK:
	case SRT_OUTPUT_DISTANCE:
	case SRT_OUTPUT_DEPTH:
	case SRT_OUTPUT_OBJECT_ID:
		return 1;
	case SRT_OUTPUT_CAMERA:
	case SRT_OUTPUT_DEPTH16:
		break; /* a file, not a plane */
	}
	return 0;
}

bool srt_image_copy(const struct srt_image *img, enum srt_output_kind kind, double *dst,
		    size_t n, struct srt_error *err)
{
	int ch = srt_image_channels(kind);
	size_t pixels = (size_t)img->width * img->height;
	if (ch == 0 || !image_has_output(img, kind))
		return error_fail(err, SRT_ERR_INVALID, "image: no %s plane in this render",
				  image_output_name(kind));
	if (!dst || n < pixels * ch)
		return error_fail(err, SRT_ERR_INVALID,
				  "image: a %d x %d %s plane needs %zu doubles, given %zu",
				  img->width, img->height, image_output_name(kind),
				  pixels * ch, n);
	for (size_t k = 0; k < pixels; k++) {
		double v[3];
		image_output_values(img, kind, k, v);
		for (int c = 0; c < ch; c++)
			dst[k * ch + c] = v[c];
	}
	return true;
}

struct srt_ground_truth srt_image_ground_truth(const struct srt_image *img, int x, int y)
{
	size_t k = (size_t)y * img->width + x;
	struct srt_ground_truth g = {NAN, NAN, {NAN, NAN, NAN}, {NAN, NAN, NAN}, -1};
	if (img->distance)
		g.distance = img->distance[k];
	if (img->depth)
		g.depth = img->depth[k];
	if (img->normal)
		g.normal = (struct srt_vec3){img->normal[3 * k], img->normal[3 * k + 1],
					     img->normal[3 * k + 2]};
	if (img->position)
		g.position = (struct srt_vec3){img->position[3 * k], img->position[3 * k + 1],
					       img->position[3 * k + 2]};
	if (img->object_id)
		g.object_id = img->object_id[k];
	return g;
}

void image_output_values(const struct srt_image *img, enum srt_output_kind kind,
			 size_t k, double v[3])
{
	v[0] = v[1] = v[2] = 0.0;
	switch (kind) {
	case SRT_OUTPUT_COLOR:
		for (int c = 0; c < 3; c++)
			v[c] = img->rgb[3 * k + c];
		break;
	case SRT_OUTPUT_MASK:
		v[0] = img->mask[k] ? 1.0 : 0.0;
		break;
	case SRT_OUTPUT_DISTANCE:
		v[0] = img->distance[k];
		break;
	case SRT_OUTPUT_DEPTH:
	case SRT_OUTPUT_DEPTH16:
		v[0] = img->depth[k];
		break;
	case SRT_OUTPUT_NORMAL:
		for (int c = 0; c < 3; c++)
			v[c] = img->normal[3 * k + c];
		break;
	case SRT_OUTPUT_OBJECT_ID:
		v[0] = img->object_id[k];
		break;
	case SRT_OUTPUT_POSITION:
		for (int c = 0; c < 3; c++)
			v[c] = img->position[3 * k + c];
		break;
	case SRT_OUTPUT_CAMERA:
		break; /* not pixels */
	}
}
