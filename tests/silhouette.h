/* Silhouettes measured in images: each pixel is labelled with the palette
 * colour it shows (scenes of flat, ambient-only colours), and each label's
 * pixel count, centroid and bounding box are summed up. Shared by the
 * findings (chapter 5) and POV-Ray cross-check suites. */
#ifndef SRT_TEST_SILHOUETTE_H
#define SRT_TEST_SILHOUETTE_H

#include <stdbool.h>

#include "sewerrt/sewerrt.h"

/* Per-pixel labels, row-major, y = 0 the top row: 0..n-1 the palette entry,
 * -1 for none of them (background, no ray, or a colour not in the palette). */
struct labels {
	int width, height;
	int *label;
};

struct silhouette {
	int count;           /* pixels */
	double cx, cy;       /* centroid of the pixel centres (x + 1/2, y + 1/2) */
	int x0, y0, x1, y1;  /* bounding box, inclusive; x1 < x0 when empty */
};

/* Labels a rendered image by nearest palette colour (linear RGB), within
 * tol in every channel. */
bool labels_from_image(struct labels *out, const struct srt_image *img,
		       const struct srt_color *palette, int n, double tol);
/* Labels an 8-bit RGB PNG (POV-Ray's output) whose palette colours are all
 * 0 or 1 per channel, so that sRGB encoding does not matter: each channel
 * is thresholded at half. false when the file cannot be read. */
bool labels_from_png(struct labels *out, const char *path,
		     const struct srt_color *palette, int n);
void labels_free(struct labels *l);

/* One silhouette a palette entry, out[0..n-1]. */
void silhouettes(const struct labels *l, int n, struct silhouette *out);
/* Pixels whose labels differ between a and b (same size). */
int labels_differ(const struct labels *a, const struct labels *b);
/* sqrt(count / pi): the radius of a disc of that area, in pixels. */
double silhouette_radius(const struct silhouette *s);

#endif
