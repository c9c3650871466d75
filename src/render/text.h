/* text: a FreeType glyph atlas of printable ASCII for overlay labels, and
 * the layout of strings into textured quads (no GL here). */
#ifndef TAXIS_TEXT_H
#define TAXIS_TEXT_H

#include <stddef.h>
#include <stdint.h>

struct taxis_font;

/* Load path (NULL or "": DejaVu Sans, searched under /usr/share/fonts) at
 * pixel_size pixels per em. Returns NULL with err filled. */
struct taxis_font *taxis_font_load(const char *path, int pixel_size, char *err, size_t errlen);
void taxis_font_free(struct taxis_font *f);

/* The atlas: one byte of coverage a texel, row 0 at the top. The texels
 * [0,2)x[0,2) are fully covered, for solid rectangles. */
void taxis_font_atlas(const struct taxis_font *f, const uint8_t **pixels, int *width, int *height);

/* Ascender and line height in pixels. */
int taxis_font_ascent(const struct taxis_font *f);
int taxis_font_line_height(const struct taxis_font *f);
/* Advance width of a string in pixels. */
double taxis_font_text_width(const struct taxis_font *f, const char *text);

/* Lay text out with its baseline at y (pixels, y down) starting at x. Each
 * glyph writes one quad of 8 floats: x0, y0, x1, y1 (pixels), then u0, v0,
 * u1, v1 (atlas coordinates in [0, 1]). Returns the number of quads written
 * (at most max_quads). */
size_t taxis_font_layout(const struct taxis_font *f, const char *text, double x, double y, float *quads,
                         size_t max_quads);

#endif
