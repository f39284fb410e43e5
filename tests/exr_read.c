/* Reading an OpenEXR file back through OpenEXR's C API, for the tests
 * (suites exr and dataset): every channel in its own type. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "exr_read.h"
#include "test.h"

void exr_file_free(struct exr_file *f)
{
	for (int c = 0; c < f->nch; c++)
		free(f->data[c]);
	memset(f, 0, sizeof *f);
}

/* Reads every channel of path in its own type, through the library's
 * decoding pipeline; ctx_out (if given) keeps the context open for the
 * attributes (exr_finish it). */
bool exr_read(const char *path, struct exr_file *f, exr_context_t *ctx_out)
{
	memset(f, 0, sizeof *f);
	exr_context_t ctx;
	if (!CHECK(exr_start_read(&ctx, path, NULL) == EXR_ERR_SUCCESS))
		return false;
	int parts = 0;
	exr_attr_box2i_t dw, disp;
	const exr_attr_chlist_t *cl = NULL;
	bool ok = CHECK(exr_get_count(ctx, &parts) == EXR_ERR_SUCCESS && parts == 1) &&
		  CHECK(exr_get_data_window(ctx, 0, &dw) == EXR_ERR_SUCCESS) &&
		  CHECK(exr_get_display_window(ctx, 0, &disp) == EXR_ERR_SUCCESS) &&
		  CHECK(exr_get_compression(ctx, 0, &f->compression) == EXR_ERR_SUCCESS) &&
		  CHECK(exr_get_lineorder(ctx, 0, &f->lineorder) == EXR_ERR_SUCCESS) &&
		  CHECK(exr_get_storage(ctx, 0, &f->storage) == EXR_ERR_SUCCESS) &&
		  CHECK(exr_get_channels(ctx, 0, &cl) == EXR_ERR_SUCCESS) &&
		  CHECK(cl->num_channels <= MAX_CHANNELS);
	if (ok) {
		f->width = dw.max.x - dw.min.x + 1;
		f->height = dw.max.y - dw.min.y + 1;
		f->windows_are_the_image = dw.min.x == 0 && dw.min.y == 0 &&
					   !memcmp(&dw, &disp, sizeof dw);
		f->nch = cl->num_channels;
		for (int c = 0; c < f->nch; c++) {
			snprintf(f->name[c], sizeof f->name[c], "%s", cl->entries[c].name.str);
			f->type[c] = cl->entries[c].pixel_type;
			size_t bpe = f->type[c] == EXR_PIXEL_HALF ? 2 : 4;
			f->data[c] = calloc((size_t)f->width * f->height, bpe);
			ok = ok && f->data[c];
		}
	}
	int32_t lines = 0;
	ok = ok && CHECK(exr_get_scanlines_per_chunk(ctx, 0, &lines) == EXR_ERR_SUCCESS);
	exr_decode_pipeline_t dec = {0};
	bool started = false;
	for (int y = 0; ok && y < f->height; y += lines) {
		exr_chunk_info_t ci;
		ok = CHECK(exr_read_scanline_chunk_info(ctx, 0, dw.min.y + y, &ci) ==
			   EXR_ERR_SUCCESS);
		if (!ok)
			break;
		f->raw_chunks += ci.packed_size == ci.unpacked_size;
		ok = CHECK((started ? exr_decoding_update(ctx, 0, &ci, &dec)
				    : exr_decoding_initialize(ctx, 0, &ci, &dec)) == EXR_ERR_SUCCESS);
		started = true;
		for (int c = 0; ok && c < dec.channel_count; c++) {
			exr_coding_channel_info_t *ch = &dec.channels[c];
			int j = 0;
			while (j < f->nch && strcmp(f->name[j], ch->channel_name))
				j++;
			ok = CHECK(j < f->nch);
			if (!ok)
				break;
			int bpe = f->type[j] == EXR_PIXEL_HALF ? 2 : 4;
			ch->user_data_type = (uint16_t)f->type[j];
			ch->user_bytes_per_element = (int16_t)bpe;
			ch->user_pixel_stride = bpe;
			ch->user_line_stride = bpe * f->width;
			ch->decode_to_ptr = (uint8_t *)f->data[j] + (size_t)y * f->width * bpe;
		}
		ok = ok && CHECK(exr_decoding_choose_default_routines(ctx, 0, &dec) == EXR_ERR_SUCCESS) &&
		     CHECK(exr_decoding_run(ctx, 0, &dec) == EXR_ERR_SUCCESS);
	}
	if (started)
		exr_decoding_destroy(ctx, &dec);
	if (ok && ctx_out)
		*ctx_out = ctx;
	else
		exr_finish(&ctx);
	if (!ok)
		exr_file_free(f);
	return ok;
}

int exr_channel(const struct exr_file *f, const char *name)
{
	for (int c = 0; c < f->nch; c++)
		if (!strcmp(f->name[c], name))
			return c;
	return -1;
}

