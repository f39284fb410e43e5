/* Contact sheets: a title, then a grid of equal tiles (rendered images),
 * each with a label under it, as the thesis's figures 5.2-5.8 lay out their
 * experiments. The sheet is itself an srt_image, written as PNG by the
 * library. */
#ifndef SRT_CONTACT_SHEET_H
#define SRT_CONTACT_SHEET_H

#include <stdbool.h>

#include "sewerrt/sewerrt.h"

struct sheet;

/* note (may be NULL) is a second, smaller line under the title. */
struct sheet *sheet_create(const char *title, const char *note, int cols, int rows,
			   int tile_w, int tile_h, struct srt_error *err);
void sheet_destroy(struct sheet *sh);
/* Copies tile (tile_w x tile_h) into cell (col, row) and writes label
 * under it. false when the tile's size or the cell is wrong. */
bool sheet_put(struct sheet *sh, int col, int row, const struct srt_image *tile,
	       const char *label);
bool sheet_write(const struct sheet *sh, const char *path, struct srt_error *err);

/* Text in the 5 x 7 font, each font pixel a scale x scale block, top-left
 * corner at (x, y); clipped to the image. Returns the width drawn. */
int sheet_text(struct srt_image *img, int x, int y, int scale, const char *text,
	       struct srt_color color);
int sheet_text_width(const char *text, int scale);

#endif
