/* Reading an OpenEXR file back (tests/exr_read.c). */
#ifndef SRT_TESTS_EXR_READ_H
#define SRT_TESTS_EXR_READ_H

#include <openexr.h>
#include <stdbool.h>

#define MAX_CHANNELS 16

struct exr_file {
	int width, height;
	exr_compression_t compression;
	exr_lineorder_t lineorder;
	exr_storage_t storage;
	bool windows_are_the_image; /* data window = display window = (0,0)-(w-1,h-1) */
	int nch;
	char name[MAX_CHANNELS][32];
	exr_pixel_type_t type[MAX_CHANNELS];
	void *data[MAX_CHANNELS];      /* width x height floats, or halves' bits */
	int raw_chunks;                /* chunks stored uncompressed (packed = unpacked) */
};

/* Reads every channel of path in its own type, through the library's
 * decoding pipeline (failures are CHECKs); ctx_out (if given) keeps the
 * context open for the attributes (exr_finish it). */
bool exr_read(const char *path, struct exr_file *f, exr_context_t *ctx_out);
void exr_file_free(struct exr_file *f);
/* The index of channel name, or -1. */
int exr_channel(const struct exr_file *f, const char *name);

#endif
