/* canvas: RGB images drawn on the CPU for the figures (figure.c,
 * sweepfig.c): rectangles, frames, FreeType text, polylines, tick labels
 * (where the ticks go: render/ticks.h). */
#ifndef TAXIS_CANVAS_H
#define TAXIS_CANVAS_H

#include <stddef.h>
#include <stdint.h>

struct taxis_font;

/* RGB, row 0 at the top. */
struct taxis_canvas {
    int w, h;
    uint8_t *rgb;
};

extern const uint8_t TAXIS_INK[3];  /* text and axes */
extern const uint8_t TAXIS_GRID[3]; /* grid lines */
extern const uint8_t TAXIS_LINE[3]; /* a plot's line */

/* w x h, white. Returns 0 or -1 (memory). */
int taxis_canvas_init(struct taxis_canvas *c, int w, int h);
/* Blend col over pixel (x, y) with opacity a in [0, 1]; outside: nothing. */
void taxis_canvas_blend(struct taxis_canvas *c, int x, int y, const uint8_t col[3], double a);
/* Fill [x0, x1) x [y0, y1). */
void taxis_canvas_fill(struct taxis_canvas *c, int x0, int y0, int x1, int y1, const uint8_t col[3]);
/* A one-pixel frame just outside [x, x+w) x [y, y+h). */
void taxis_canvas_frame(struct taxis_canvas *c, int x, int y, int w, int h, const uint8_t col[3]);
/* Text with its baseline at y; align 0 left, 1 centre, 2 right of x;
 * vertical: read bottom to top (x the baseline). Returns 0 or -1. */
int taxis_canvas_text(struct taxis_canvas *c, const struct taxis_font *f, const char *s, double x, double y,
                      int align, int vertical, const uint8_t col[3]);

/* A tick's label with the digits its step needs. */
void taxis_tick_label(char *buf, size_t len, double v, double step);

/* Stroke a polyline of width lw pixels into the coverage cov (w x h, max
 * coverage, so that joins are not blended twice). */
void taxis_stroke(float *cov, int w, int h, const double *px, const double *py, size_t n, double lw);

#endif
