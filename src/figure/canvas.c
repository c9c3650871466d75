/* canvas: an RGB image drawn on the CPU for figures: filled rectangles,
 * frames, FreeType text (upright or rotated), anti-aliased polylines and
 * tick labels. */
#include "canvas.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/util.h"
#include "render/text.h"

/* ---- canvas: RGB, row 0 at the top --------------------------------------- */

const uint8_t TAXIS_INK[3] = { 25, 25, 25 };
const uint8_t TAXIS_GRID[3] = { 225, 225, 225 };
const uint8_t TAXIS_LINE[3] = { 31, 119, 180 };

int taxis_canvas_init(struct taxis_canvas *c, int w, int h)
{
    c->w = w;
    c->h = h;
    c->rgb = taxis_malloc2((size_t)w * (size_t)h, 3);
    if (!c->rgb) return -1;
    memset(c->rgb, 255, (size_t)w * (size_t)h * 3);
    return 0;
}

/* Blend colour col over pixel (x, y) with opacity a in [0, 1]. */
void taxis_canvas_blend(struct taxis_canvas *c, int x, int y, const uint8_t col[3], double a)
{
    if (x < 0 || y < 0 || x >= c->w || y >= c->h || a <= 0.0) return;
    if (a > 1.0) a = 1.0;
    uint8_t *p = c->rgb + ((size_t)y * c->w + x) * 3;
    for (int k = 0; k < 3; k++) p[k] = (uint8_t)lround(p[k] + (col[k] - p[k]) * a);
}

/* Fill the pixels [x0, x1) x [y0, y1). */
void taxis_canvas_fill(struct taxis_canvas *c, int x0, int y0, int x1, int y1, const uint8_t col[3])
{
    for (int y = y0; y < y1; y++)
        for (int x = x0; x < x1; x++) taxis_canvas_blend(c, x, y, col, 1.0);
}

/* A one-pixel frame just outside [x, x+w) x [y, y+h). */
void taxis_canvas_frame(struct taxis_canvas *c, int x, int y, int w, int h, const uint8_t col[3])
{
    taxis_canvas_fill(c, x - 1, y - 1, x + w + 1, y, col);
    taxis_canvas_fill(c, x - 1, y + h, x + w + 1, y + h + 1, col);
    taxis_canvas_fill(c, x - 1, y, x, y + h, col);
    taxis_canvas_fill(c, x + w, y, x + w + 1, y + h, col);
}

/* ---- text ------------------------------------------------------------------ */

/* Coverage of a line of text, baseline at the font's ascent: *w x *h bytes. */
static uint8_t *text_mask(const struct taxis_font *f, const char *s, int *w, int *h)
{
    size_t len = strlen(s);
    *w = (int)ceil(taxis_font_text_width(f, s)) + 4;
    *h = taxis_font_line_height(f) + 2;
    uint8_t *m = calloc((size_t)*w * (size_t)*h, 1);
    float *q = taxis_malloc2((len + 1) * 8, sizeof *q);
    if (!m || !q) {
        free(m);
        free(q);
        return NULL;
    }
    size_t n = taxis_font_layout(f, s, 1.0, taxis_font_ascent(f) + 1.0, q, len + 1);
    const uint8_t *atlas;
    int aw, ah;
    taxis_font_atlas(f, &atlas, &aw, &ah);
    for (size_t g = 0; g < n; g++) {
        const float *p = q + 8 * g;
        int x0 = (int)lround(p[0]), y0 = (int)lround(p[1]);
        int gw = (int)lround(p[2] - p[0]), gh = (int)lround(p[3] - p[1]);
        int u0 = (int)lround(p[4] * aw), v0 = (int)lround(p[5] * ah);
        for (int j = 0; j < gh; j++) {
            int y = y0 + j;
            if (y < 0 || y >= *h) continue;
            for (int i = 0; i < gw; i++) {
                int x = x0 + i;
                if (x < 0 || x >= *w) continue;
                uint8_t a = atlas[(size_t)(v0 + j) * aw + u0 + i];
                uint8_t *d = m + (size_t)y * *w + x;
                if (a > *d) *d = a;
            }
        }
    }
    free(q);
    return m;
}

/* Draw text with its baseline at y; align 0 left, 1 centre, 2 right of x.
 * vertical: rotated a quarter turn anticlockwise (reads bottom to top), x is
 * then the baseline and y the anchor along the text. Returns 0 or -1. */
int taxis_canvas_text(struct taxis_canvas *c, const struct taxis_font *f, const char *s, double x, double y,
                      int align, int vertical, const uint8_t col[3])
{
    int w, h;
    uint8_t *m = text_mask(f, s, &w, &h);
    if (!m) return -1;
    double tw = taxis_font_text_width(f, s);
    int asc = taxis_font_ascent(f) + 1;
    if (!vertical) {
        int ox = (int)lround(x - tw * align / 2.0) - 1, oy = (int)lround(y) - asc;
        for (int j = 0; j < h; j++)
            for (int i = 0; i < w; i++)
                if (m[(size_t)j * w + i])
                    taxis_canvas_blend(c, ox + i, oy + j, col, m[(size_t)j * w + i] / 255.0);
    } else {
        /* Mask (i, j) goes to canvas (bx + j, by - i): the text runs upwards. */
        int bx = (int)lround(x) - asc, by = (int)lround(y + tw * align / 2.0) + 1;
        for (int j = 0; j < h; j++)
            for (int i = 0; i < w; i++)
                if (m[(size_t)j * w + i])
                    taxis_canvas_blend(c, bx + j, by - i, col, m[(size_t)j * w + i] / 255.0);
    }
    free(m);
    return 0;
}
/* ---- ticks ----------------------------------------------------------------- */

void taxis_tick_label(char *buf, size_t len, double v, double step)
{
    double a = fmax(fabs(v), step);
    if (a >= 1e6 || a < 1e-3) snprintf(buf, len, "%.2g", v);
    else snprintf(buf, len, "%.*f", step >= 1.0 ? 0 : (int)ceil(-log10(step) - 1e-9), v);
}

/* Stroke a polyline of width lw pixels into cov (w x h, max coverage), so
 * that joins are not blended twice. */
void taxis_stroke(float *cov, int w, int h, const double *px, const double *py, size_t n, double lw)
{
    double hw = 0.5 * lw;
    for (size_t k = 0; k + 1 < n || (n == 1 && k == 0); k++) {
        double x0 = px[k], y0 = py[k], x1 = n > 1 ? px[k + 1] : x0, y1 = n > 1 ? py[k + 1] : y0;
        double dx = x1 - x0, dy = y1 - y0, l2 = dx * dx + dy * dy;
        int ix0 = (int)floor(fmin(x0, x1) - hw - 1), ix1 = (int)ceil(fmax(x0, x1) + hw + 1);
        int iy0 = (int)floor(fmin(y0, y1) - hw - 1), iy1 = (int)ceil(fmax(y0, y1) + hw + 1);
        for (int y = iy0 < 0 ? 0 : iy0; y <= iy1 && y < h; y++)
            for (int x = ix0 < 0 ? 0 : ix0; x <= ix1 && x < w; x++) {
                double cx = x + 0.5 - x0, cy = y + 0.5 - y0;
                double t = l2 > 0 ? (cx * dx + cy * dy) / l2 : 0.0;
                t = t < 0 ? 0 : t > 1 ? 1 : t;
                double ex = cx - t * dx, ey = cy - t * dy;
                double a = hw + 0.5 - sqrt(ex * ex + ey * ey);
                if (a > 1.0) a = 1.0;
                if (a > cov[(size_t)y * w + x]) cov[(size_t)y * w + x] = (float)a;
            }
        if (n == 1) break;
    }
}
