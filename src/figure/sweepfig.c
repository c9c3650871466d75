/* sweepfig: the sweep's figures (sweepfig.h), drawn on a canvas.h canvas
 * with the axes, ticks and fonts of the run's plots (figure.c). */
#include "sweepfig.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "canvas.h"
#include "render/text.h"
#include "render/ticks.h"
#include "media/image.h"
#include "render/renderer.h"
#include "scene/scene_internal.h"

enum { MAX_PANELS = 24, MAX_TILES = 64 };

struct fonts {
    struct taxis_font *f, *title, *small;
};

static void fonts_free(struct fonts *fo)
{
    taxis_font_free(fo->f);
    taxis_font_free(fo->title);
    taxis_font_free(fo->small);
}

static int fonts_load(struct fonts *fo, const char *font, char *err, size_t errlen)
{
    memset(fo, 0, sizeof *fo);
    fo->f = taxis_font_load(font, 15, err, errlen);
    fo->title = fo->f ? taxis_font_load(font, 18, err, errlen) : NULL;
    fo->small = fo->title ? taxis_font_load(font, 12, err, errlen) : NULL;
    if (!fo->small) {
        fonts_free(fo);
        return -1;
    }
    return 0;
}

/* Mean, smallest and largest of a point's finite seed values (NaN: none). */
static void point_stats(const struct taxis_sweep_plot *p, long point, double *mean, double *lo, double *hi)
{
    int n = 0;
    double s = 0.0;
    *lo = *hi = NAN;
    for (int k = 0; k < p->nseeds; k++) {
        double v = p->y[point * p->nseeds + k];
        if (!isfinite(v)) continue;
        if (!n || v < *lo) *lo = v;
        if (!n || v > *hi) *hi = v;
        s += v;
        n++;
    }
    *mean = n ? s / n : NAN;
}

/* ---- one key: a line with the seeds' range --------------------------------- */

/* x of each value: the numbers (log10 when positive over more than a
 * decade and a bit), or 0, 1, 2 ... when a label is not a number. */
static int axis_positions(const struct taxis_sweep_axis *a, double *x)
{
    int numeric = 1, positive = 1;
    double lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < a->n; i++) {
        char *end;
        x[i] = strtod(a->labels[i], &end);
        if (end == a->labels[i] || *end || !isfinite(x[i])) numeric = 0;
        if (!(x[i] > 0)) positive = 0;
        lo = fmin(lo, x[i]);
        hi = fmax(hi, x[i]);
    }
    int logx = numeric && positive && a->n > 1 && hi / lo >= 20.0;
    for (int i = 0; i < a->n; i++) x[i] = !numeric ? i : logx ? log10(x[i]) : x[i];
    return logx;
}

/* Pixels of a value on the line plot's axes. */
struct axes {
    int L, B, pw, ph;
    double xlo, xhi, ymax;
};

static double xpix(const struct axes *a, double v)
{
    return a->L + (v - a->xlo) / (a->xhi - a->xlo) * (a->pw - 1);
}
static double ypix(const struct axes *a, double v) { return a->B - 1 - v / a->ymax * (a->ph - 1); }

/* The band between the seeds' smallest and largest value. */
static void draw_band(struct taxis_canvas *c, const struct axes *ax, const double *x, const double *lo,
                      const double *hi, int n)
{
    const uint8_t band[3] = { 31, 119, 180 };
    for (int i = 0; i + 1 < n || (n == 1 && i == 0); i++) {
        int j = n == 1 ? 0 : i + 1;
        if (!isfinite(lo[i]) || !isfinite(lo[j])) continue;
        double x0 = xpix(ax, x[i]), x1 = xpix(ax, x[j]);
        if (n == 1) {
            x0 -= 8;
            x1 += 8;
        }
        for (int xp = (int)ceil(x0); xp <= (int)floor(x1); xp++) {
            double t = x1 > x0 ? (xp - x0) / (x1 - x0) : 0.0;
            double ya = ypix(ax, lo[i] + t * (lo[j] - lo[i])), yb = ypix(ax, hi[i] + t * (hi[j] - hi[i]));
            for (int yp = (int)floor(yb); yp <= (int)ceil(ya); yp++)
                taxis_canvas_blend(c, xp, yp, band, 0.18);
        }
        if (n == 1) break;
    }
}

/* Each run's value as a dot. */
static void draw_dots(struct taxis_canvas *c, const struct axes *ax, const struct taxis_sweep_plot *p,
                      const double *x, int n)
{
    for (int i = 0; i < n; i++)
        for (int s = 0; s < p->nseeds; s++) {
            double v = p->y[(long)i * p->nseeds + s];
            if (!isfinite(v)) continue;
            double cx = xpix(ax, x[i]), cy = ypix(ax, v);
            for (int dy = -4; dy <= 4; dy++)
                for (int dx = -4; dx <= 4; dx++) {
                    double d = sqrt(dx * dx + dy * dy);
                    if (d < 3.5)
                        taxis_canvas_blend(c, (int)lround(cx) + dx, (int)lround(cy) + dy, TAXIS_INK,
                                           0.55 * fmin(1.0, 3.5 - d));
                }
        }
}

static int plot_line(const struct taxis_sweep_plot *p, const struct fonts *fo, struct taxis_canvas *c)
{
    static const char *const none[] = { "all runs" };
    const struct taxis_sweep_axis one = { "", 1, none };
    const struct taxis_sweep_axis *a = p->naxes ? &p->axis[0] : &one;
    const int W = 800, H = 500, n = a->n;
    double *x = calloc((size_t)n, sizeof *x), *m = calloc((size_t)n, sizeof *m);
    double *lo = calloc((size_t)n, sizeof *lo), *hi = calloc((size_t)n, sizeof *hi);
    double *px = calloc((size_t)n, sizeof *px), *py = calloc((size_t)n, sizeof *py);
    int rc = -1;
    if (!x || !m || !lo || !hi || !px || !py || taxis_canvas_init(c, W, H)) goto end;
    int logx = axis_positions(a, x);
    double xlo = x[0], xhi = x[0], ymax = 0.0;
    for (int i = 0; i < n; i++) {
        xlo = fmin(xlo, x[i]);
        xhi = fmax(xhi, x[i]);
        point_stats(p, i, &m[i], &lo[i], &hi[i]);
        if (isfinite(hi[i])) ymax = fmax(ymax, hi[i]);
    }
    double pad = xhi > xlo ? 0.06 * (xhi - xlo) : 0.5;
    xlo -= pad;
    xhi += pad;
    ymax = ymax > 0 ? ymax * 1.08 : 1.0;
    double yt[32], ystep;
    int nyt = taxis_ticks_nice(0.0, ymax, 6, 0.0, yt, 32, &ystep);
    char buf[128];
    double ytw = 0.0;
    for (int i = 0; i < nyt; i++) {
        taxis_tick_label(buf, sizeof buf, yt[i], ystep);
        ytw = fmax(ytw, taxis_font_text_width(fo->f, buf));
    }
    int lh = taxis_font_line_height(fo->f);
    int L = (int)ceil(18 + lh + 8 + ytw + 8), R = W - 30, T = 56, B = H - (2 * lh + 22);
    int pw = R - L, ph = B - T;
    const struct axes ax = { L, B, pw, ph, xlo, xhi, ymax };
    int bad = 0;
    for (int i = 0; i < nyt; i++) {
        int y = (int)lround(ypix(&ax, yt[i]));
        taxis_canvas_fill(c, L, y, R, y + 1, TAXIS_GRID);
        taxis_canvas_fill(c, L - 6, y, L, y + 1, TAXIS_INK);
        taxis_tick_label(buf, sizeof buf, yt[i], ystep);
        bad |= taxis_canvas_text(c, fo->f, buf, L - 10, y + 0.36 * 15, 2, 0, TAXIS_INK);
    }
    /* a tick at each value, labelled as the sweep file writes it (every
     * other one when they would overlap) */
    double every = 1.0, minw = 1e9;
    for (int i = 0; i + 1 < n; i++) minw = fmin(minw, fabs(xpix(&ax, x[i + 1]) - xpix(&ax, x[i])));
    double lw = 0.0;
    for (int i = 0; i < n; i++) lw = fmax(lw, taxis_font_text_width(fo->f, a->labels[i]));
    if (n > 1 && minw < lw + 8) every = ceil((lw + 8) / fmax(minw, 1.0));
    for (int i = 0; i < n; i++) {
        int xp = (int)lround(xpix(&ax, x[i]));
        taxis_canvas_fill(c, xp, T, xp + 1, B, TAXIS_GRID);
        taxis_canvas_fill(c, xp, B, xp + 1, B + 6, TAXIS_INK);
        if (i % (int)every == 0)
            bad |= taxis_canvas_text(c, fo->f, a->labels[i], xp, B + 8 + taxis_font_ascent(fo->f), 1, 0,
                                     TAXIS_INK);
    }
    draw_band(c, &ax, x, lo, hi, n);
    /* the mean over the band, the runs over it */
    float *cov = calloc((size_t)pw * (size_t)ph, sizeof *cov);
    if (!cov) goto end;
    size_t k = 0;
    for (int i = 0; i < n; i++) {
        if (!isfinite(m[i])) continue;
        px[k] = xpix(&ax, x[i]) - L + 0.5;
        py[k] = ypix(&ax, m[i]) - T + 0.5;
        k++;
    }
    taxis_stroke(cov, pw, ph, px, py, k, 2.0);
    for (int y = 0; y < ph; y++)
        for (int xq = 0; xq < pw; xq++)
            if (cov[(size_t)y * pw + xq] > 0)
                taxis_canvas_blend(c, L + xq, T + y, TAXIS_LINE, cov[(size_t)y * pw + xq]);
    free(cov);
    draw_dots(c, &ax, p, x, n);
    taxis_canvas_frame(c, L, T, pw, ph, TAXIS_INK);
    snprintf(buf, sizeof buf, "%s%s", p->naxes ? a->name : "", logx ? " (log scale)" : "");
    bad |= taxis_canvas_text(c, fo->f, buf, L + pw / 2.0, H - 12, 1, 0, TAXIS_INK);
    bad |= taxis_canvas_text(c, fo->f, p->ylabel, 14 + taxis_font_ascent(fo->f), T + ph / 2.0, 1, 1,
                             TAXIS_INK);
    bad |= taxis_canvas_text(c, fo->title, p->title, L + pw / 2.0, 24, 1, 0, TAXIS_INK);
    snprintf(buf, sizeof buf, "line: mean of %d seed%s; band: their range; dots: each run", p->nseeds,
             p->nseeds == 1 ? "" : "s");
    bad |= taxis_canvas_text(c, fo->small, buf, L + pw / 2.0, T - 10, 1, 0, TAXIS_INK);
    rc = bad ? -1 : 0;
end:
    free(x);
    free(m);
    free(lo);
    free(hi);
    free(px);
    free(py);
    return rc;
}

/* ---- two keys and more: heatmaps ------------------------------------------------ */

struct heat_layout {
    int n0, n1, cs;           /* rows (axis 0), columns (axis 1), cell side */
    int left, pw, ph, bw, bh; /* label column, cells, one panel's box */
    int gap, titled;
};

static void cell_colour(double v, double vmax, uint8_t rgb[3])
{
    if (!isfinite(v)) {
        rgb[0] = rgb[1] = rgb[2] = 200;
        return;
    }
    taxis_render_colormap_rgb(TAXIS_CMAP_VIRIDIS, v / vmax, rgb);
}

/* One panel: the cells of the points (i0, i1, rest) at (x, y). */
static int heat_panel(struct taxis_canvas *c, const struct fonts *fo, const struct taxis_sweep_plot *p,
                      const struct heat_layout *hl, long rest, long nrest, double vmax, int x, int y,
                      const char *title)
{
    const struct taxis_sweep_axis *a0 = &p->axis[0], *a1 = &p->axis[1];
    int bad = 0, lh = taxis_font_line_height(fo->f);
    if (hl->titled) {
        bad |= taxis_canvas_text(c, fo->f, title, x + hl->left + hl->pw / 2.0, y + lh - 4, 1, 0, TAXIS_INK);
        y += lh + 4;
    }
    int cx = x + hl->left;
    for (int i0 = 0; i0 < hl->n0; i0++)
        for (int i1 = 0; i1 < hl->n1; i1++) {
            double mean, lo, hi;
            point_stats(p, ((long)i0 * hl->n1 + i1) * nrest + rest, &mean, &lo, &hi);
            uint8_t rgb[3];
            cell_colour(mean, vmax, rgb);
            /* the first value at the bottom, as on a plot's y axis */
            int x0 = cx + i1 * hl->cs, y0 = y + (hl->n0 - 1 - i0) * hl->cs;
            taxis_canvas_fill(c, x0, y0, x0 + hl->cs, y0 + hl->cs, rgb);
            char buf[32];
            if (isfinite(mean)) snprintf(buf, sizeof buf, "%.1f", mean);
            else snprintf(buf, sizeof buf, "-");
            if (taxis_font_text_width(fo->small, buf) < hl->cs - 4) {
                int light = 0.299 * rgb[0] + 0.587 * rgb[1] + 0.114 * rgb[2] < 128;
                static const uint8_t white[3] = { 255, 255, 255 };
                bad |= taxis_canvas_text(c, fo->small, buf, x0 + hl->cs / 2.0, y0 + hl->cs / 2.0 + 4, 1, 0,
                                         light ? white : TAXIS_INK);
            }
        }
    taxis_canvas_frame(c, cx, y, hl->pw, hl->ph, TAXIS_INK);
    for (int i0 = 0; i0 < hl->n0; i0++)
        bad |= taxis_canvas_text(c, fo->f, a0->labels[i0], cx - 6, y + (hl->n0 - 1 - i0 + 0.5) * hl->cs + 5,
                                 2, 0, TAXIS_INK);
    double lw = 0.0;
    for (int i1 = 0; i1 < hl->n1; i1++) lw = fmax(lw, taxis_font_text_width(fo->f, a1->labels[i1]));
    int every = lw + 6 > hl->cs ? (int)ceil((lw + 6) / hl->cs) : 1;
    for (int i1 = 0; i1 < hl->n1; i1 += every)
        bad |= taxis_canvas_text(c, fo->f, a1->labels[i1], cx + (i1 + 0.5) * hl->cs,
                                 y + hl->ph + 6 + taxis_font_ascent(fo->f), 1, 0, TAXIS_INK);
    return bad;
}

/* The title of panel rest: the values of the keys after the first two. */
static void rest_title(const struct taxis_sweep_plot *p, long rest, char *buf, size_t len)
{
    size_t used = 0;
    buf[0] = 0;
    for (int k = p->naxes - 1; k >= 2; k--) {
        int i = (int)(rest % p->axis[k].n);
        rest /= p->axis[k].n;
        char one[256];
        snprintf(one, sizeof one, "%s = %s", p->axis[k].name, p->axis[k].labels[i]);
        size_t n = strlen(one);
        if (used + n + 3 >= len) break;
        /* keys in their order: prepend */
        memmove(buf + n + (used ? 2 : 0), buf, used + 1);
        memcpy(buf, one, n);
        if (used) memcpy(buf + n, ", ", 2);
        used += n + (used ? 2 : 0);
    }
}

static int plot_heat(const struct taxis_sweep_plot *p, const struct fonts *fo, struct taxis_canvas *c)
{
    struct heat_layout hl = { .n0 = p->axis[0].n, .n1 = p->axis[1].n };
    long nrest = 1;
    for (int k = 2; k < p->naxes; k++) nrest *= p->axis[k].n;
    int npanels = nrest < MAX_PANELS ? (int)nrest : MAX_PANELS;
    double vmax = 0.0;
    for (long q = 0; q < (long)hl.n0 * hl.n1 * nrest; q++) {
        double mean, lo, hi;
        point_stats(p, q, &mean, &lo, &hi);
        if (isfinite(mean)) vmax = fmax(vmax, mean);
    }
    if (!(vmax > 0)) vmax = 1.0;
    int big = hl.n0 > hl.n1 ? hl.n0 : hl.n1;
    int side = npanels > 1 ? 300 : 480;
    hl.cs = side / big < 24 ? 24 : side / big > 90 ? 90 : side / big;
    double lw = 0.0;
    for (int i = 0; i < hl.n0; i++) lw = fmax(lw, taxis_font_text_width(fo->f, p->axis[0].labels[i]));
    int lh = taxis_font_line_height(fo->f);
    hl.left = (int)ceil(lw) + 12;
    hl.pw = hl.n1 * hl.cs;
    hl.ph = hl.n0 * hl.cs;
    hl.titled = nrest > 1;
    hl.gap = 24;
    hl.bw = hl.left + hl.pw;
    hl.bh = (hl.titled ? lh + 4 : 0) + hl.ph + lh + 10;
    int pc = (int)ceil(sqrt((double)npanels)), pr = (npanels + pc - 1) / pc;
    int X0 = 20 + lh + 8, Y0 = 64, cbw = 16;
    int gridw = pc * hl.bw + (pc - 1) * hl.gap, gridh = pr * hl.bh + (pr - 1) * hl.gap;
    int W = X0 + gridw + 30 + cbw + 70, H = Y0 + gridh + lh + 24;
    if (W < 560) W = 560;
    if (taxis_canvas_init(c, W, H)) return -1;
    int bad = 0;
    char buf[512];
    for (int q = 0; q < npanels; q++) {
        rest_title(p, q, buf, sizeof buf);
        bad |= heat_panel(c, fo, p, &hl, q, nrest, vmax, X0 + (q % pc) * (hl.bw + hl.gap),
                          Y0 + (q / pc) * (hl.bh + hl.gap), buf);
    }
    /* the colour bar */
    int bx = X0 + gridw + 30, bh = gridh - lh - 10 < 120 ? 120 : gridh - lh - 10,
        by = Y0 + (hl.titled ? lh + 4 : 0);
    if (by + bh > H - 10) bh = H - 10 - by;
    for (int j = 0; j < bh; j++) {
        uint8_t rgb[3];
        taxis_render_colormap_rgb(TAXIS_CMAP_VIRIDIS, 1.0 - (j + 0.5) / bh, rgb);
        taxis_canvas_fill(c, bx, by + j, bx + cbw, by + j + 1, rgb);
    }
    taxis_canvas_frame(c, bx, by, cbw, bh, TAXIS_INK);
    double ticks[32], step;
    int nt = taxis_ticks_nice(0.0, vmax, 5, 0.0, ticks, 32, &step);
    for (int i = 0; i < nt; i++) {
        int ty = by + bh - 1 - (int)lround(ticks[i] / vmax * (bh - 1));
        taxis_canvas_fill(c, bx + cbw, ty, bx + cbw + 5, ty + 1, TAXIS_INK);
        taxis_tick_label(buf, sizeof buf, ticks[i], step);
        bad |= taxis_canvas_text(c, fo->small, buf, bx + cbw + 8, ty + 4, 0, 0, TAXIS_INK);
    }
    bad |= taxis_canvas_text(c, fo->title, p->title, W / 2.0, 26, 1, 0, TAXIS_INK);
    snprintf(buf, sizeof buf, "cells: %s, mean of %d seed%s%s", p->ylabel, p->nseeds,
             p->nseeds == 1 ? "" : "s", nrest > npanels ? " (the first panels only)" : "");
    bad |= taxis_canvas_text(c, fo->small, buf, W / 2.0, 46, 1, 0, TAXIS_INK);
    bad |= taxis_canvas_text(c, fo->f, p->axis[1].name, X0 + gridw / 2.0, H - 10, 1, 0, TAXIS_INK);
    bad |= taxis_canvas_text(c, fo->f, p->axis[0].name, 14 + taxis_font_ascent(fo->f), Y0 + gridh / 2.0, 1, 1,
                             TAXIS_INK);
    return bad ? -1 : 0;
}

int taxis_sweep_plot_write(const struct taxis_sweep_plot *p, const char *path, const char *font, char *err,
                           size_t errlen)
{
    struct fonts fo;
    if (fonts_load(&fo, font, err, errlen)) return -1;
    struct taxis_canvas c = { 0, 0, NULL };
    int rc = p->naxes <= 1 ? plot_line(p, &fo, &c) : plot_heat(p, &fo, &c);
    fonts_free(&fo);
    if (rc) snprintf(err, errlen, "out of memory for the sweep's figure");
    else rc = taxis_png_write_rgb(path, c.rgb, c.w, c.h, 6, err, errlen);
    free(c.rgb);
    return rc;
}

/* ---- the montage ------------------------------------------------------------------ */

/* Box-filter img into a side x side square at (x, y), keeping its aspect. */
static void put_scaled(struct taxis_canvas *c, const struct taxis_image *img, int x, int y, int side)
{
    double s = fmax(img->width, img->height) / (double)side;
    int w = (int)(img->width / s), h = (int)(img->height / s);
    int ox = x + (side - w) / 2, oy = y + (side - h) / 2;
    for (int j = 0; j < h; j++)
        for (int i = 0; i < w; i++) {
            int sx0 = (int)(i * s), sx1 = (int)((i + 1) * s), sy0 = (int)(j * s), sy1 = (int)((j + 1) * s);
            if (sx1 <= sx0) sx1 = sx0 + 1;
            if (sy1 <= sy0) sy1 = sy0 + 1;
            double acc[3] = { 0, 0, 0 };
            int n = 0;
            for (int v = sy0; v < sy1 && v < img->height; v++)
                for (int u = sx0; u < sx1 && u < img->width; u++, n++)
                    for (int k = 0; k < 3; k++) acc[k] += img->rgb[((size_t)v * img->width + u) * 3 + k];
            uint8_t rgb[3];
            for (int k = 0; k < 3; k++) rgb[k] = (uint8_t)lround(n ? acc[k] / n : 255);
            taxis_canvas_fill(c, ox + i, oy + j, ox + i + 1, oy + j + 1, rgb);
        }
}

int taxis_montage_write(const struct taxis_montage_tile *t, int n, int columns, const char *title,
                        const char *path, const char *font, char *err, size_t errlen)
{
    if (n > MAX_TILES) n = MAX_TILES;
    if (n <= 0) {
        snprintf(err, errlen, "no frames");
        return -1;
    }
    struct fonts fo;
    if (fonts_load(&fo, font, err, errlen)) return -1;
    int cols = columns > 0 && columns <= n ? columns : (int)ceil(sqrt((double)n)),
        rows = (n + cols - 1) / cols;
    int side = cols > 6 ? 140 : 200, gap = 12, lh = taxis_font_line_height(fo.small);
    int W = 20 + cols * side + (cols - 1) * gap + 20, H = 50 + rows * (side + lh + 10 + gap) + 10;
    struct taxis_canvas c = { 0, 0, NULL };
    int rc = taxis_canvas_init(&c, W, H) ? -1 : 0;
    for (int k = 0; rc == 0 && k < n; k++) {
        int x = 20 + (k % cols) * (side + gap), y = 50 + (k / cols) * (side + lh + 10 + gap);
        struct taxis_image img = { 0, 0, NULL };
        char e[512];
        if (taxis_png_read(t[k].png, &img, e, sizeof e) == 0) put_scaled(&c, &img, x, y, side);
        taxis_image_free(&img);
        taxis_canvas_frame(&c, x, y, side, side, TAXIS_INK);
        rc |= taxis_canvas_text(&c, fo.small, t[k].label, x + side / 2.0, y + side + lh + 2, 1, 0, TAXIS_INK);
    }
    if (rc == 0) rc = taxis_canvas_text(&c, fo.title, title, W / 2.0, 30, 1, 0, TAXIS_INK);
    fonts_free(&fo);
    if (rc) snprintf(err, errlen, "out of memory for the montage");
    else rc = taxis_png_write_rgb(path, c.rgb, c.w, c.h, 6, err, errlen);
    free(c.rgb);
    return rc;
}
