#include "contact_sheet.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "font5x7.h"

enum {
	PAD = 12,          /* around and between tiles */
	TITLE_SCALE = 3,
	NOTE_SCALE = 2,
	LABEL_SCALE = 2,
	GLYPH_W = 5,
	GLYPH_H = 7,
	ADVANCE = 6,       /* glyph width plus one column of space */
};

static const struct srt_color paper = {1, 1, 1};
static const struct srt_color ink = {0, 0, 0};
static const struct srt_color faint = {0.25, 0.25, 0.25};

struct sheet {
	struct srt_image *img;
	int cols, rows, tile_w, tile_h;
	int grid_top; /* y of the first row of tiles */
};

static int label_height(void)
{
	return GLYPH_H * LABEL_SCALE + PAD;
}

/* The next character of text: UTF-8's degree sign (C2 B0) as the font's
 * '\x01', other non-ASCII bytes as '?'. */
static char next_char(const char **p)
{
	unsigned char c = (unsigned char)**p;
	(*p)++;
	if (c == 0xC2 && (unsigned char)**p == 0xB0) {
		(*p)++;
		return '\x01';
	}
	if (c >= 0x80) {
		while (((unsigned char)**p & 0xC0) == 0x80)
			(*p)++;
		return '?';
	}
	return (char)c;
}

int sheet_text_width(const char *text, int scale)
{
	int n = 0;
	for (const char *p = text; *p;) {
		next_char(&p);
		n++;
	}
	return n ? (n * ADVANCE - 1) * scale : 0;
}

int sheet_text(struct srt_image *img, int x, int y, int scale, const char *text,
	       struct srt_color color)
{
	int w = srt_image_width(img), h = srt_image_height(img), x0 = x;
	for (const char *p = text; *p;) {
		const struct font_glyph *g = font_glyph(next_char(&p));
		for (int row = 0; row < GLYPH_H; row++)
			for (int col = 0; col < GLYPH_W; col++) {
				if (g->rows[row][col] != '#')
					continue;
				for (int dy = 0; dy < scale; dy++)
					for (int dx = 0; dx < scale; dx++) {
						int px = x + col * scale + dx;
						int py = y + row * scale + dy;
						if (px >= 0 && px < w && py >= 0 && py < h)
							srt_image_set_pixel(img, px, py, color);
					}
			}
		x += ADVANCE * scale;
	}
	return x - x0;
}

struct sheet *sheet_create(const char *title, const char *note, int cols, int rows,
			   int tile_w, int tile_h, struct srt_error *err)
{
	struct sheet *sh = calloc(1, sizeof *sh);
	if (!sh) {
		if (err) {
			err->code = SRT_ERR_NOMEM;
			snprintf(err->message, sizeof err->message, "sheet: out of memory");
		}
		return NULL;
	}
	sh->cols = cols;
	sh->rows = rows;
	sh->tile_w = tile_w;
	sh->tile_h = tile_h;
	sh->grid_top = PAD + GLYPH_H * TITLE_SCALE + PAD;
	if (note)
		sh->grid_top += GLYPH_H * NOTE_SCALE + PAD / 2;
	int width = cols * tile_w + (cols + 1) * PAD;
	int title_w = sheet_text_width(title, TITLE_SCALE) + 2 * PAD;
	int note_w = note ? sheet_text_width(note, NOTE_SCALE) + 2 * PAD : 0;
	width = width > title_w ? width : title_w;
	width = width > note_w ? width : note_w;
	int height = sh->grid_top + rows * (tile_h + PAD / 2 + label_height());
	sh->img = srt_image_create(width, height, err);
	if (!sh->img) {
		free(sh);
		return NULL;
	}
	for (int y = 0; y < height; y++)
		for (int x = 0; x < width; x++)
			srt_image_set_pixel(sh->img, x, y, paper);
	sheet_text(sh->img, PAD, PAD, TITLE_SCALE, title, ink);
	if (note)
		sheet_text(sh->img, PAD, PAD + GLYPH_H * TITLE_SCALE + PAD / 2, NOTE_SCALE, note,
			   faint);
	return sh;
}

void sheet_destroy(struct sheet *sh)
{
	if (!sh)
		return;
	srt_image_destroy(sh->img);
	free(sh);
}

bool sheet_put(struct sheet *sh, int col, int row, const struct srt_image *tile,
	       const char *label)
{
	if (col < 0 || col >= sh->cols || row < 0 || row >= sh->rows ||
	    srt_image_width(tile) != sh->tile_w || srt_image_height(tile) != sh->tile_h)
		return false;
	int x0 = PAD + col * (sh->tile_w + PAD);
	int y0 = sh->grid_top + row * (sh->tile_h + PAD / 2 + label_height());
	for (int y = 0; y < sh->tile_h; y++)
		for (int x = 0; x < sh->tile_w; x++)
			srt_image_set_pixel(sh->img, x0 + x, y0 + y, srt_image_pixel(tile, x, y));
	/* the label centred under the tile */
	int lw = sheet_text_width(label, LABEL_SCALE);
	int lx = x0 + (sh->tile_w - lw) / 2;
	sheet_text(sh->img, lx < x0 ? x0 : lx, y0 + sh->tile_h + PAD / 2, LABEL_SCALE, label,
		   ink);
	return true;
}

bool sheet_write(const struct sheet *sh, const char *path, struct srt_error *err)
{
	return srt_image_write(sh->img, path, err);
}
