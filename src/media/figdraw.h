/* figdraw: where a montage figure is drawn, by the output's extension:
 * .png on the CPU canvas (FreeType text from the glyph atlas, exactly as
 * before); .pdf through cairo and .svg as SVG elements (cairo's own SVG
 * sets text as glyph outlines, which no reader can search or copy): the
 * panels embedded as images at their own resolution (for SVG, PNGs that
 * cairo encodes) and the text, frames and ticks as vector text and lines,
 * measured with the same font through cairo. The figure is laid out in
 * pixels; a PDF or SVG page maps them to points at the figure's dpi. */
#ifndef TAXIS_FIGDRAW_H
#define TAXIS_FIGDRAW_H

#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <strings.h>

enum taxis_figfmt { TAXIS_FIG_PNG, TAXIS_FIG_PDF, TAXIS_FIG_SVG };

/* The format of path by its extension (case-insensitive): .png, .pdf,
 * .svg; -1 for any other. Inline: the command checks a name without
 * opening the module that draws (lazy_media.h). */
static inline int taxis_figfmt_of(const char *path)
{
    const char *dot = strrchr(path, '.');
    if (!dot || strchr(dot, '/')) return -1;
    if (!strcasecmp(dot, ".png")) return TAXIS_FIG_PNG;
    if (!strcasecmp(dot, ".pdf")) return TAXIS_FIG_PDF;
    if (!strcasecmp(dot, ".svg")) return TAXIS_FIG_SVG;
    return -1;
}

/* Dots per inch of a PDF or SVG page drawn without a dpi of its own. */
#define TAXIS_FIG_VECTOR_DPI 150.0
/* A figure's text in points when it has a dpi (figure.dpi, --dpi). */
#define TAXIS_FIG_FONT_PT 9.0

struct figdraw;

/* A drawing of format fmt with the font at path (NULL or "": DejaVu Sans)
 * of fs pixels per em; dpi 0: none (a PNG without pHYs). NULL with err. */
struct figdraw *figdraw_open(int fmt, const char *font_path, double fs, double dpi, char *err, size_t errlen);
void figdraw_free(struct figdraw *d);

/* The font's metrics, in pixels. */
int figdraw_ascent(const struct figdraw *d);
int figdraw_line_height(const struct figdraw *d);
double figdraw_text_width(const struct figdraw *d, const char *s);

/* A white page of W x H pixels, written to path (under a temporary name
 * until figdraw_finish). Returns 0 or -1 with err. */
int figdraw_begin(struct figdraw *d, const char *path, int W, int H, char *err, size_t errlen);
/* An RGB image of w x h pixels at (x, y), one pixel a pixel. */
int figdraw_image(struct figdraw *d, const uint8_t *rgb, int w, int h, int x, int y);
/* Fill [x0, x1) x [y0, y1). */
void figdraw_fill(struct figdraw *d, int x0, int y0, int x1, int y1, const uint8_t col[3]);
/* A one-pixel frame just outside [x, x+w) x [y, y+h). */
void figdraw_frame(struct figdraw *d, int x, int y, int w, int h, const uint8_t col[3]);
/* UTF-8 text with its baseline at y; align 0 left, 1 centre, 2 right of x.
 * On the PNG canvas, whose atlas is ASCII, Greek letters are spelt out
 * (χ as chi). Returns 0 or -1. */
int figdraw_text(struct figdraw *d, const char *s, double x, double y, int align, const uint8_t col[3]);
/* Write the page to the path given to figdraw_begin. Returns 0 or -1. */
int figdraw_finish(struct figdraw *d, char *err, size_t errlen);

#endif
