/* figure: paper-like outputs: a montage of snapshot panels (labels, one
 * colorbar, caption), recomposed from saved panels across runs, as PNG on
 * the CPU or as PDF and SVG through cairo (figdraw.h), and line plots of
 * series.csv drawn on the CPU. PNG text is FreeType coverage from the glyph
 * atlas of text.h, blended per pixel. */
#include "figure.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "media/image.h"
#include "io/output.h"
#include "io/runfiles.h"
#include "render/renderer.h"
#include "scene/scene_internal.h"
#include "model/snapshot.h"
#include "model/safefile.h"
#include "taxis/scene.h"
#include "render/text.h"
#include "canvas.h"
#include "figdraw.h"
#include "render/ticks.h"
#include "model/util.h"

/* Split s into lines of at most max_w pixels at spaces (", " preferred),
 * and at every newline (a caption may set its own breaks). Writes up to
 * maxl lines of at most 511 characters; returns the count. */
static int wrap(const struct figdraw *f, const char *s, double max_w, char lines[][512], int maxl)
{
    int nl = 0;
    while (*s && nl < maxl) {
        while (*s == ' ') s++;
        size_t len = strcspn(s, "\n"), best = 0;
        char buf[512];
        for (size_t k = 1; k <= len && k < sizeof buf; k++) {
            if (k < len && s[k] != ' ') continue;
            memcpy(buf, s, k);
            buf[k] = 0;
            if (figdraw_text_width(f, buf) > max_w && best) break;
            best = k;
        }
        if (!best) best = len < sizeof buf ? len : sizeof buf - 1;
        memcpy(lines[nl], s, best);
        lines[nl][best] = 0;
        nl++;
        s += best;
        if (*s == '\n') s++; /* the break itself; "a\n\nb" keeps its empty line */
    }
    return nl;
}

/* ---- montage -------------------------------------------------------------- */

struct panel {
    long step;
    double time;
    int structures;
    uint8_t *rgb; /* side x side */
};

/* One run's panels and what its colorbar shows. */
struct block {
    char dir[1024];
    int side, n;
    struct panel p[TAXIS_MAX_MONTAGE];
    int heat; /* 0 none, 1 signal, 2 density */
    int logscale;
    int colormap;
    double lo, hi;    /* colorbar range, display units (log10 with the log scale) */
    char params[512]; /* key parameters, the automatic caption */
};

static void block_free(struct block *b)
{
    for (int i = 0; i < b->n; i++) free(b->p[i].rgb);
    b->n = 0;
}

static const char *heat_name(int heat) { return heat == 2 ? "density u" : "signal s"; }

static int same_colorbar(const struct block *a, const struct block *b)
{
    return a->heat == b->heat && a->logscale == b->logscale && a->colormap == b->colormap && a->lo == b->lo &&
           a->hi == b->hi;
}

static int auto_columns(int n)
{
    if (n <= 4) return n > 0 ? n : 1;
    int rows = (n + 3) / 4;
    return (n + rows - 1) / rows;
}

/* Draw a vertical colorbar at (x, y) of w x h with ticks and a title above;
 * the bar itself is an image (one colour a pixel row). */
static int draw_colorbar(struct figdraw *c, const struct block *b, int x, int y, int w, int h, double fs)
{
    uint8_t *bar = malloc((size_t)w * (size_t)h * 3);
    if (!bar) return -1;
    for (int j = 0; j < h; j++) {
        uint8_t rgb[3];
        taxis_render_colormap_rgb((enum taxis_colormap)b->colormap, 1.0 - (j + 0.5) / h, rgb);
        for (int i = 0; i < w; i++) memcpy(bar + ((size_t)j * w + i) * 3, rgb, 3);
    }
    int rc = figdraw_image(c, bar, w, h, x, y);
    free(bar);
    figdraw_frame(c, x, y, w, h, TAXIS_INK);
    char buf[64];
    snprintf(buf, sizeof buf, "%s%s", heat_name(b->heat), b->logscale ? " (log10)" : "");
    rc |= figdraw_text(c, buf, x, y - 0.5 * fs, 0, TAXIS_INK);
    double ticks[32], step;
    int nt = taxis_ticks_nice(b->lo, b->hi, h > 8 * fs ? 6 : 3, 0.0, ticks, 32, &step);
    int tl = (int)lround(0.35 * fs);
    for (int i = 0; i < nt; i++) {
        int ty = y + h - 1 - (int)lround((ticks[i] - b->lo) / (b->hi - b->lo) * (h - 1));
        figdraw_fill(c, x + w, ty, x + w + tl, ty + 1, TAXIS_INK);
        taxis_tick_label(buf, sizeof buf, ticks[i], step);
        rc |= figdraw_text(c, buf, x + w + tl + 0.3 * fs, ty + 0.36 * fs, 0, TAXIS_INK);
    }
    return rc ? -1 : 0;
}

static double colorbar_width(const struct figdraw *f, const struct block *b, double fs)
{
    char buf[64];
    double ticks[32], step, tw = 0.0;
    int nt = taxis_ticks_nice(b->lo, b->hi, 6, 0.0, ticks, 32, &step);
    for (int i = 0; i < nt; i++) {
        taxis_tick_label(buf, sizeof buf, ticks[i], step);
        tw = fmax(tw, figdraw_text_width(f, buf));
    }
    snprintf(buf, sizeof buf, "%s%s", heat_name(b->heat), b->logscale ? " (log10)" : "");
    double bar = round(1.1 * fs);
    return fmax(bar + 0.65 * fs + tw, figdraw_text_width(f, buf));
}

/* Panel i's letter: a..z, then A..Z (and round again), in the panels'
 * labels and in the automatic caption alike. */
static char panel_letter(int i) { return (char)(i < 26 ? 'a' + i : 'A' + (i - 26) % 26); }

/* A panel's label: the letters above, or those --labels gave. */
typedef char panel_label[8];

/* One item of a --labels list into out (max labels at most): "a-d" or
 * "A-D" (letters, in order), "1-4" (integers 0..9999, in order), or one
 * label of up to 7 characters (no dash). Returns the labels written, -1
 * when item is none of these, -2 when it names more than max. */
static int label_item(const char *item, panel_label *out, int max)
{
    const char *dash = strchr(item, '-');
    if (!dash) {
        if (!item[0] || strlen(item) > 7) return -1;
        if (max < 1) return -2;
        snprintf(out[0], sizeof out[0], "%s", item);
        return 1;
    }
    const char *b = dash + 1;
    const size_t la = (size_t)(dash - item);
    int n = 0;
    if (la == 1 && strlen(b) == 1 && isalpha((unsigned char)item[0]) && isalpha((unsigned char)b[0]) &&
        !!isupper((unsigned char)item[0]) == !!isupper((unsigned char)b[0]) && item[0] <= b[0]) {
        for (char c = item[0]; c <= b[0] && n < max; c++, n++) snprintf(out[n], sizeof out[n], "%c", c);
        return item[0] + n - 1 == b[0] ? n : -2;
    }
    char *e1, *e2;
    const long lo = strtol(item, &e1, 10), hi = strtol(b, &e2, 10);
    if (e1 != dash || *e2 || !isdigit((unsigned char)item[0]) || !isdigit((unsigned char)b[0]) || lo > hi ||
        hi > 9999)
        return -1;
    for (long v = lo; v <= hi && n < max; v++, n++) snprintf(out[n], sizeof out[n], "%ld", v);
    return lo + n - 1 == hi ? n : -2;
}

int taxis_figure_labels(const char *list, panel_label *out, int max, char *err, size_t errlen)
{
    char buf[512];
    if (snprintf(buf, sizeof buf, "%s", list) >= (int)sizeof buf) {
        snprintf(err, errlen, "--labels: the list is too long");
        return -1;
    }
    int n = 0;
    for (char *save = NULL, *item = strtok_r(buf, ",", &save); item; item = strtok_r(NULL, ",", &save)) {
        while (*item == ' ') item++;
        const int k = label_item(item, out + n, max - n);
        if (k == -2) {
            snprintf(err, errlen, "--labels: more labels than panels (%d) by '%s'", max, item);
            return -1;
        }
        if (k < 0) {
            snprintf(err, errlen,
                     "--labels: '%s' is not a label (up to 7 characters) or a range of letters or integers "
                     "(a-d, 1-4)",
                     item);
            return -1;
        }
        n += k;
    }
    if (n == 0) snprintf(err, errlen, "--labels: no label in '%s'", list);
    return n ? n : -1;
}

/* The blocks can share one grid: the same panel side, some panel at all. */
static int check_blocks(const struct block *b, int nb, const char *path, int *maxn, char *err, size_t errlen)
{
    *maxn = 0;
    for (int k = 0; k < nb; k++) {
        if (b[k].side != b[0].side) {
            snprintf(err, errlen, "panels of %s are %d px, of %s %d px: cannot share a grid", b[0].dir,
                     b[0].side, b[k].dir, b[k].side);
            return -1;
        }
        if (b[k].n > *maxn) *maxn = b[k].n;
    }
    if (*maxn == 0) {
        snprintf(err, errlen, "%s: no panels (figure.steps captured nothing)", path);
        return -1;
    }
    return 0;
}

/* Whether the parameter `item` (one of a params line's ", "-separated
 * items) is in params. */
static int has_param(const char *params, const char *item, size_t len)
{
    for (const char *p = params; *p;) {
        const size_t l = strcspn(p, ",");
        if (l == len && !strncmp(p, item, len)) return 1;
        p += l;
        while (*p == ',' || *p == ' ') p++;
    }
    return 0;
}

/* Into out, the items of block k's params that some other block lacks
 * (common: 0), or that every block has (common: 1), ", "-separated. */
static void params_part(const struct block *b, int nb, int k, int common, char *out, size_t len)
{
    size_t w = 0;
    out[0] = 0;
    for (const char *p = b[k].params; *p;) {
        const size_t l = strcspn(p, ",");
        int everywhere = 1;
        for (int o = 0; o < nb; o++) everywhere &= has_param(b[o].params, p, l);
        if (everywhere == common && w + l + 3 < len) {
            w += (size_t)snprintf(out + w, len - w, "%s%.*s", w ? ", " : "", (int)l, p);
        }
        p += l;
        while (*p == ',' || *p == ' ') p++;
    }
}

/* The caption's lines, wrapped to width: the given text; or for one run
 * its parameters; or for several, when their parameters differ, what
 * differs after the labels of each run's panels ("(a)-(d): learning off;
 * (1)-(4): learning on"), then what they share; else each run's
 * parameters after its labels. Returns the count. */
static int caption_lines(const struct figdraw *f, const struct block *b, int nb, const char *caption,
                         panel_label *label, double width, char (*lines)[512], int max)
{
    if (caption && caption[0]) return wrap(f, caption, width, lines, max);
    if (nb == 1) return wrap(f, b[0].params, width, lines, max);
    int nl = 0, first = 0, differ = 0;
    char buf[1400], part[512];
    for (int k = 0; k < nb; k++) {
        params_part(b, nb, k, 0, part, sizeof part);
        differ |= part[0] != 0;
    }
    size_t w = 0;
    for (int k = 0; k < nb && nl < max; k++) {
        if (differ) params_part(b, nb, k, 0, part, sizeof part);
        const char *what = differ ? part : b[k].params;
        const int end = first + b[k].n - 1;
        char labels[40];
        snprintf(labels, sizeof labels, b[k].n > 1 ? "(%s)-(%s)" : "(%s)", label[first], label[end]);
        if (differ)
            w += (size_t)snprintf(buf + w, sizeof buf - w, "%s%s: %s", k ? "; " : "", labels,
                                  part[0] ? what : "-");
        else {
            snprintf(buf, sizeof buf, "%s: %s", labels, what);
            nl += wrap(f, buf, width, lines + nl, max - nl);
        }
        first += b[k].n;
        if (w >= sizeof buf - 1) break;
    }
    if (differ) {
        nl += wrap(f, buf, width, lines + nl, max - nl);
        params_part(b, nb, 0, 1, part, sizeof part);
        if (part[0] && nl < max) nl += wrap(f, part, width, lines + nl, max - nl);
    }
    return nl;
}

/* Where a figure's parts go, in pixels. */
struct layout {
    int S, cols, margin, gap, lab; /* panel side, columns, margin, gap between panels, label row */
    int W, H, top, body, cb_x;     /* canvas, first row, the rows' height, the colorbar's x */
    int shared;                    /* one colorbar for every block */
    double fs;                     /* font size */
};

/* Each block's panels on its own rows, labelled, with its colorbar unless
 * it is shared; returns the y below the last row (or -1 in *rc on a text
 * that could not be drawn). */
static int draw_blocks(struct figdraw *c, const struct block *b, int nb, panel_label *labels,
                       const struct layout *L, int *rc)
{
    const int S = L->S, lh = figdraw_line_height(c);
    int y = L->top, label = 0;
    for (int k = 0; k < nb; k++) {
        int rows = (b[k].n + L->cols - 1) / L->cols, y0 = y;
        for (int i = 0; i < b[k].n; i++) {
            const struct panel *p = &b[k].p[i];
            int px = L->margin + (i % L->cols) * (S + L->gap), py = y0 + (i / L->cols) * (S + L->lab);
            *rc |= figdraw_image(c, p->rgb, S, S, px, py);
            figdraw_frame(c, px, py, S, S, TAXIS_INK);
            char buf[128];
            snprintf(buf, sizeof buf, "(%s)  step %ld, t = %.4g", labels[label++], p->step, p->time);
            *rc |= figdraw_text(c, buf, px + S / 2.0, py + S + 0.3 * lh + figdraw_ascent(c), 1, TAXIS_INK);
        }
        y = y0 + rows * (S + L->lab);
        if (b[k].heat && !L->shared)
            *rc |= draw_colorbar(c, &b[k], L->cb_x, y0, (int)lround(1.1 * L->fs),
                                 rows * (S + L->lab) - L->lab, L->fs);
    }
    if (b[0].heat && L->shared)
        *rc |= draw_colorbar(c, &b[0], L->cb_x, L->top, (int)lround(1.1 * L->fs), L->body - L->lab, L->fs);
    return y;
}

/* The font size in pixels: with a dpi, TAXIS_FIG_FONT_PT points at that
 * dpi; without, a share of the panel side (12 to 22 pixels). */
static double font_pixels(int side, double dpi)
{
    if (dpi > 0) return fmax(6.0, round(TAXIS_FIG_FONT_PT * dpi / 72.0));
    return fmin(22.0, fmax(12.0, round(side / 18.0)));
}

/* Lay out blocks (one after the other, each on its own rows) and write the
 * figure in the format of path's extension. The colorbar is shared when
 * every block has the same one, else each block gets its own at the right
 * of its rows. */
static int compose(const struct block *b, int nb, int columns, const char *caption, const char *label_list,
                   const char *font_path, double dpi, const char *path, char *err, size_t errlen)
{
    struct layout L = { .S = b[0].side };
    int maxn, fmt = taxis_figfmt_of(path);
    if (fmt < 0) {
        snprintf(err, errlen, "%s: the figure's name must end in .png, .pdf or .svg", path);
        return -1;
    }
    if (check_blocks(b, nb, path, &maxn, err, errlen)) return -1;
    int npanels = 0;
    for (int k = 0; k < nb; k++) npanels += b[k].n;
    panel_label *labels = calloc((size_t)npanels, sizeof *labels);
    if (!labels) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    if (label_list && label_list[0]) {
        const int n = taxis_figure_labels(label_list, labels, npanels, err, errlen);
        if (n >= 0 && n != npanels)
            snprintf(err, errlen, "--labels names %d panels, the runs have %d", n, npanels);
        if (n != npanels) {
            free(labels);
            return -1;
        }
    } else {
        for (int i = 0; i < npanels; i++) snprintf(labels[i], sizeof labels[i], "%c", panel_letter(i));
    }
    L.cols = columns > 0 ? columns : nb == 1 ? auto_columns(b[0].n) : maxn;
    L.fs = font_pixels(L.S, dpi);
    struct figdraw *f = figdraw_open(fmt, font_path, L.fs, dpi, err, errlen);
    if (!f) {
        free(labels);
        return -1;
    }
    int lh = figdraw_line_height(f);
    L.margin = (int)L.fs, L.gap = (int)lround(0.8 * L.fs), L.lab = (int)lround(1.5 * lh);
    L.shared = 1;
    int any_heat = 0;
    double cbw = 0.0;
    for (int k = 0; k < nb; k++) {
        if (!same_colorbar(&b[k], &b[0])) L.shared = 0;
        if (b[k].heat) {
            any_heat = 1;
            cbw = fmax(cbw, colorbar_width(f, &b[k], L.fs));
        }
    }
    int grid_w = L.cols * L.S + (L.cols - 1) * L.gap;
    L.cb_x = L.margin + grid_w + (int)L.fs;
    L.W = L.margin + grid_w + (any_heat ? (int)L.fs + (int)ceil(cbw) : 0) + L.margin;
    L.top = L.margin + (any_heat ? lh : 0);
    char(*lines)[512] = calloc(64, sizeof *lines);
    if (!lines) {
        free(labels);
        figdraw_free(f);
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    int nl = caption_lines(f, b, nb, caption, labels, L.W - 2.0 * L.margin, lines, 64);
    for (int k = 0; k < nb; k++) L.body += ((b[k].n + L.cols - 1) / L.cols) * (L.S + L.lab);
    L.H = L.top + L.body + (int)lround(0.4 * L.fs) + nl * lh + L.margin;
    if (figdraw_begin(f, path, L.W, L.H, err, errlen)) {
        free(labels);
        free(lines);
        figdraw_free(f);
        return -1;
    }
    int rc = 0, y = draw_blocks(f, b, nb, labels, &L, &rc);
    free(labels);
    int cy = y + (int)lround(0.4 * L.fs) + figdraw_ascent(f);
    for (int i = 0; i < nl; i++) rc |= figdraw_text(f, lines[i], L.margin, cy + (double)i * lh, 0, TAXIS_INK);
    free(lines);
    if (rc) {
        figdraw_free(f);
        snprintf(err, errlen, "out of memory for the figure's text");
        return -1;
    }
    rc = figdraw_finish(f, err, errlen);
    figdraw_free(f);
    return rc;
}

struct taxis_figure {
    struct taxis_scene scene;
    int side;
    int n;
    struct taxis_snapshot *snap[TAXIS_MAX_MONTAGE];
};

struct taxis_figure *taxis_figure_create(const struct taxis_scene *s, int width, int height)
{
    struct taxis_figure *f = calloc(1, sizeof *f);
    if (!f) return NULL;
    f->scene = *s;
    f->side = width < height ? width : height;
    return f;
}

void taxis_figure_free(struct taxis_figure *f)
{
    if (!f) return;
    for (int i = 0; i < f->n; i++) taxis_snapshot_free(f->snap[i]);
    free(f);
}

#define COPY(field, count)                                             \
    do {                                                               \
        if (!s->field) {                                               \
            free(c->field);                                            \
            c->field = NULL;                                           \
        } else memcpy(c->field, s->field, (count) * sizeof *s->field); \
    } while (0)

int taxis_figure_capture(struct taxis_figure *f, const struct taxis_snapshot *s)
{
    if (f->n >= TAXIS_MAX_MONTAGE) return 0;
    struct taxis_snapshot *c = taxis_snapshot_create(s->n, s->patches, s->nlinks);
    if (!c) return -1;
    size_t np = (size_t)s->patches * (size_t)s->patches;
    COPY(x, s->n);
    COPY(y, s->n);
    COPY(u, s->n);
    COPY(state, s->n);
    COPY(structure, s->n);
    COPY(signal, np);
    COPY(density_field, np);
    COPY(link_i, s->nlinks);
    COPY(link_j, s->nlinks);
    COPY(link_w, s->nlinks);
    c->step = s->step;
    c->time = s->time;
    c->half_width = s->half_width;
    c->periodic = s->periodic;
    c->nlinks = s->nlinks;
    c->structures = s->structures;
    c->mean_density = s->mean_density;
    if (taxis_snapshot_copy_paths(c, s) != 0) {
        taxis_snapshot_free(c);
        return -1;
    }
    f->snap[f->n++] = c;
    return 0;
}

struct taxis_snapshot *const *taxis_figure_snapshots(const struct taxis_figure *f, int *n)
{
    *n = f ? f->n : 0;
    return f ? f->snap : NULL;
}

static const double *snap_field(const struct taxis_snapshot *s, int heat)
{
    return heat == 2 ? s->density_field : heat == 1 ? s->signal : NULL;
}

static void scene_params(const struct taxis_scene *s, char *buf, size_t len)
{
    snprintf(buf, len,
             "N = %ld, Da = %g, χ = %g, h_min = %g, scheme %s, P = %d, dt = %g, "
             "detection %s",
             s->model.count, s->model.diffusivity, s->model.sensitivity, s->model.h_min,
             s->model.scheme == TAXIS_SCHEME_PDE       ? "pde"
             : s->model.deposit == TAXIS_DEPOSIT_PATCH ? "netlogo (patch deposit)"
                                                       : "netlogo",
             s->model.patches, s->model.dt,
             !s->model.detection ? "off"
             : s->model.learning ? "on, learning on"
                                 : "on, learning off");
}

static int write_panels_txt(const struct block *b, const char *pdir, char *err, size_t errlen)
{
    char path[TAXIS_FILE_MAX];
    snprintf(path, sizeof path, "%s/%s", pdir, taxis_runfiles[TAXIS_RUNFILE_PANELS_TXT].name);
    struct taxis_file tf;
    if (taxis_file_open(&tf, path, err, errlen)) return -1;
    fprintf(tf.f, "# taxis montage panels: read by `taxis figure OUT.png RUNDIR...`\n");
    fprintf(tf.f, "taxis-panels 1\nside %d\nfield %s\nscale %s\ncolormap %d\nrange %.17g %.17g\n", b->side,
            b->heat == 2   ? "density"
            : b->heat == 1 ? "signal"
                           : "none",
            b->logscale ? "log" : "linear", b->colormap, b->lo, b->hi);
    fprintf(tf.f, "params %s\n", b->params);
    for (int i = 0; i < b->n; i++) {
        char name[64];
        taxis_runfile_step_name(name, sizeof name, TAXIS_RUNFILE_PANEL, b->p[i].step);
        fprintf(tf.f, "panel %ld %.17g %d %s\n", b->p[i].step, b->p[i].time, b->p[i].structures, name);
    }
    return taxis_file_commit(&tf, err, errlen);
}

int taxis_figure_write(struct taxis_figure *f, const char *path, char *err, size_t errlen)
{
    const struct taxis_scene *s = &f->scene;
    struct block *b = calloc(1, sizeof *b);
    if (!b) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    taxis_path_dir(path, b->dir, sizeof b->dir);
    b->side = f->side;
    b->heat = (s->layers & TAXIS_LAYER_DENSITY) ? 2 : (s->layers & TAXIS_LAYER_SIGNAL) ? 1 : 0;
    b->logscale = s->scale == TAXIS_SCALE_LOG;
    b->colormap = s->colormap;
    scene_params(s, b->params, sizeof b->params);

    /* One colour range for every panel: render.range, or the union of the
     * fields' ranges (log: six decades at most below the maximum, as the
     * renderer's auto range). */
    double lo = s->range_lo, hi = s->range_hi;
    if (s->range_auto) {
        double mn = INFINITY, mx = -INFINITY, vpos = INFINITY;
        for (int i = 0; i < f->n; i++) {
            const double *v = snap_field(f->snap[i], b->heat);
            size_t np = (size_t)f->snap[i]->patches * (size_t)f->snap[i]->patches;
            for (size_t k = 0; v && k < np; k++) {
                if (!isfinite(v[k])) continue;
                if (v[k] < mn) mn = v[k];
                if (v[k] > mx) mx = v[k];
                if (v[k] > 0.0 && v[k] < vpos) vpos = v[k];
            }
        }
        if (!(mn <= mx)) {
            mn = 0.0;
            mx = 1.0;
        }
        if (b->logscale) {
            lo = mx > 0.0 ? fmax(vpos, mx * 1e-6) : 1e-30;
            hi = mx > 0.0 ? mx : 1e-30;
        } else {
            lo = mn;
            hi = mx;
        }
    }
    double a = b->logscale ? log10(lo) : lo, z = b->logscale ? log10(hi) : hi;
    if (!(z > a)) z = a + (fabs(a) > 0 ? fabs(a) * 1e-6 : 1.0);
    b->lo = a;
    b->hi = z;

    struct taxis_render_options ro;
    taxis_render_options_from_scene(&ro, s);
    ro.width = ro.height = f->side;
    ro.layers &= ~(unsigned)TAXIS_LAYER_OVERLAYS;
    ro.range_auto = 0;
    ro.range_lo = b->logscale ? pow(10.0, a) : a;
    ro.range_hi = b->logscale ? pow(10.0, z) : z;
    char pdir[TAXIS_DIR_MAX];
    taxis_runfile_path(pdir, sizeof pdir, b->dir, TAXIS_RUNFILE_PANELS, 0);
    int rc = -1;
    struct taxis_renderer *r = NULL;
    if (taxis_mkdirs(pdir, err, errlen)) goto end;
    r = taxis_renderer_create(&ro, err, errlen);
    if (!r) goto end;
    size_t np = (size_t)f->side * (size_t)f->side;
    for (int i = 0; i < f->n; i++) {
        const uint8_t *rgba;
        if (taxis_render_frame(r, f->snap[i], &rgba, err, errlen)) goto end;
        struct panel *p = &b->p[b->n];
        p->rgb = taxis_malloc2(np, 3);
        if (!p->rgb) {
            snprintf(err, errlen, "out of memory");
            goto end;
        }
        for (size_t k = 0; k < np; k++) memcpy(p->rgb + 3 * k, rgba + 4 * k, 3);
        p->step = f->snap[i]->step;
        p->time = f->snap[i]->time;
        p->structures = f->snap[i]->structures;
        b->n++;
        char ppath[TAXIS_FILE_MAX];
        taxis_runfile_step_in(ppath, sizeof ppath, pdir, TAXIS_RUNFILE_PANEL, p->step);
        if (taxis_png_write_rgb(ppath, p->rgb, f->side, f->side, 6, err, errlen)) goto end;
    }
    if (write_panels_txt(b, pdir, err, errlen)) goto end;
    rc = compose(b, 1, s->montage_columns, s->caption, NULL, s->font, s->figure_dpi, path, err, errlen);
end:
    taxis_renderer_free(r);
    block_free(b);
    free(b);
    return rc;
}

/* Read RUNDIR/panels/panels.txt and its PNGs. */
static int block_load(struct block *b, const char *run, char *err, size_t errlen)
{
    char path[TAXIS_FILE_MAX], line[1024];
    memset(b, 0, sizeof *b);
    snprintf(b->dir, sizeof b->dir, "%s", run);
    taxis_runfile_path(path, sizeof path, run, TAXIS_RUNFILE_PANELS_TXT, 0);
    FILE *fp = taxis_fopen_regular(path);
    if (!fp) {
        snprintf(err, errlen, "%s: %s (was the run made with figure.steps?)", path, strerror(errno));
        return -1;
    }
    int ln = 0, version = 0;
    while (fgets(line, sizeof line, fp)) {
        ln++;
        line[strcspn(line, "\r\n")] = 0;
        char word[32], name[256];
        if (!line[0] || line[0] == '#') continue;
        if (sscanf(line, "%31s", word) != 1) continue;
        int ok = 1;
        if (!strcmp(word, "taxis-panels")) ok = sscanf(line, "%*s %d", &version) == 1;
        else if (!strcmp(word, "side")) ok = sscanf(line, "%*s %d", &b->side) == 1 && b->side > 0;
        else if (!strcmp(word, "field")) {
            ok = sscanf(line, "%*s %255s", name) == 1;
            b->heat = !strcmp(name, "density") ? 2 : !strcmp(name, "signal") ? 1 : 0;
        } else if (!strcmp(word, "scale")) {
            ok = sscanf(line, "%*s %255s", name) == 1;
            b->logscale = !strcmp(name, "log");
        } else if (!strcmp(word, "colormap")) ok = sscanf(line, "%*s %d", &b->colormap) == 1;
        else if (!strcmp(word, "range"))
            ok = sscanf(line, "%*s %lf %lf", &b->lo, &b->hi) == 2 && b->hi > b->lo;
        else if (!strcmp(word, "params")) snprintf(b->params, sizeof b->params, "%.511s", line + 7);
        else if (!strcmp(word, "panel") && b->n < TAXIS_MAX_MONTAGE) {
            struct panel *p = &b->p[b->n];
            ok = sscanf(line, "%*s %ld %lf %d %255s", &p->step, &p->time, &p->structures, name) == 4;
            if (ok) {
                struct taxis_image img = { 0 };
                char ppath[1600];
                snprintf(ppath, sizeof ppath, "%s/%s/%s", run, taxis_runfiles[TAXIS_RUNFILE_PANELS].name,
                         name);
                if (taxis_png_read(ppath, &img, err, errlen)) {
                    fclose(fp);
                    return -1;
                }
                if (img.width != b->side || img.height != b->side) {
                    snprintf(err, errlen, "%s is %dx%d, panels.txt says side %d", ppath, img.width,
                             img.height, b->side);
                    taxis_image_free(&img);
                    fclose(fp);
                    return -1;
                }
                p->rgb = img.rgb;
                b->n++;
            }
        }
        if (!ok) {
            snprintf(err, errlen, "%s:%d: cannot read '%s'", path, ln, line);
            fclose(fp);
            return -1;
        }
    }
    fclose(fp);
    if (version != 1) {
        snprintf(err, errlen, "%s: not a taxis panels file (no 'taxis-panels 1')", path);
        return -1;
    }
    return 0;
}

int taxis_figure_compose(const char *out, const char *const *run_dirs, int nruns, const char *caption,
                         const char *labels, int columns, const char *font, double dpi, char *err,
                         size_t errlen)
{
    struct block *b = calloc((size_t)nruns, sizeof *b);
    if (!b) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    int rc = 0;
    for (int k = 0; k < nruns && !rc; k++) rc = block_load(&b[k], run_dirs[k], err, errlen);
    if (!rc) rc = compose(b, nruns, columns, caption, labels, font, dpi, out, err, errlen);
    for (int k = 0; k < nruns; k++) block_free(&b[k]);
    free(b);
    return rc;
}

/* ---- plots ------------------------------------------------------------------ */

struct plot {
    const char *title, *xlabel, *ylabel;
    double ymin, ymax; /* NAN: from the data (from 0) */
    double ystep_min;  /* 1 for counts */
};

static int plot_write(const char *path, const struct plot *pl, const double *xs, const double *ys, size_t n,
                      const char *font_path, char *err, size_t errlen)
{
    const int W = 800, H = 500;
    struct taxis_font *f = taxis_font_load(font_path, 15, err, errlen);
    if (!f) return -1;
    struct taxis_font *ft = taxis_font_load(font_path, 18, err, errlen);
    if (!ft) {
        taxis_font_free(f);
        return -1;
    }
    double xlo = 0.0, xhi = 1.0, yhi = 0.0;
    for (size_t k = 0; k < n; k++) {
        if (k == 0 || xs[k] > xhi) xhi = xs[k];
        if (isfinite(ys[k]) && ys[k] > yhi) yhi = ys[k];
    }
    if (!(xhi > xlo)) xhi = xlo + 1.0;
    double ylo = isnan(pl->ymin) ? 0.0 : pl->ymin;
    yhi = isnan(pl->ymax) ? (yhi > 0 ? yhi * 1.08 : 1.0) : pl->ymax;
    if (pl->ystep_min >= 1.0 && yhi < ylo + 2.0) yhi = ylo + 2.0;

    double yt[32], xt[32], ystep, xstep;
    int nyt = taxis_ticks_nice(ylo, yhi, 6, pl->ystep_min, yt, 32, &ystep);
    int nxt = taxis_ticks_nice(xlo, xhi, 7, 1.0, xt, 32, &xstep);
    char buf[64];
    double ytw = 0.0;
    for (int i = 0; i < nyt; i++) {
        taxis_tick_label(buf, sizeof buf, yt[i], ystep);
        ytw = fmax(ytw, taxis_font_text_width(f, buf));
    }
    int lh = taxis_font_line_height(f);
    int L = (int)ceil(18 + lh + 8 + ytw + 8), R = W - 30, T = 50, B = H - (2 * lh + 22);
    int pw = R - L, ph = B - T;

    struct taxis_canvas c;
    float *cov = calloc((size_t)pw * (size_t)ph, sizeof *cov);
    double *px = taxis_malloc2((n ? n : 1), sizeof *px), *py = taxis_malloc2((n ? n : 1), sizeof *py);
    if (taxis_canvas_init(&c, W, H) || !cov || !px || !py) {
        free(c.rgb);
        free(cov);
        free(px);
        free(py);
        taxis_font_free(f);
        taxis_font_free(ft);
        snprintf(err, errlen, "out of memory for a plot");
        return -1;
    }
    int rc = 0;
    /* Grid and ticks, then the line, then the axes box on top. */
    for (int i = 0; i < nyt; i++) {
        int y = B - 1 - (int)lround((yt[i] - ylo) / (yhi - ylo) * (ph - 1));
        taxis_canvas_fill(&c, L, y, R, y + 1, TAXIS_GRID);
        taxis_canvas_fill(&c, L - 6, y, L, y + 1, TAXIS_INK);
        taxis_tick_label(buf, sizeof buf, yt[i], ystep);
        rc |= taxis_canvas_text(&c, f, buf, L - 10, y + 0.36 * 15, 2, 0, TAXIS_INK);
    }
    for (int i = 0; i < nxt; i++) {
        int x = L + (int)lround((xt[i] - xlo) / (xhi - xlo) * (pw - 1));
        taxis_canvas_fill(&c, x, T, x + 1, B, TAXIS_GRID);
        taxis_canvas_fill(&c, x, B, x + 1, B + 6, TAXIS_INK);
        taxis_tick_label(buf, sizeof buf, xt[i], xstep);
        rc |= taxis_canvas_text(&c, f, buf, x, B + 8 + taxis_font_ascent(f), 1, 0, TAXIS_INK);
    }
    size_t m = 0;
    for (size_t k = 0; k < n; k++) {
        if (!isfinite(ys[k])) continue;
        px[m] = (xs[k] - xlo) / (xhi - xlo) * (pw - 1) + 0.5;
        py[m] = (ph - 1) - (ys[k] - ylo) / (yhi - ylo) * (ph - 1) + 0.5;
        m++;
    }
    taxis_stroke(cov, pw, ph, px, py, m, 1.8);
    for (int y = 0; y < ph; y++)
        for (int x = 0; x < pw; x++)
            if (cov[(size_t)y * pw + x] > 0)
                taxis_canvas_blend(&c, L + x, T + y, TAXIS_LINE, cov[(size_t)y * pw + x]);
    taxis_canvas_frame(&c, L, T, pw, ph, TAXIS_INK);
    rc |= taxis_canvas_text(&c, f, pl->xlabel, L + pw / 2.0, H - 12, 1, 0, TAXIS_INK);
    rc |= taxis_canvas_text(&c, f, pl->ylabel, 14 + taxis_font_ascent(f), T + ph / 2.0, 1, 1, TAXIS_INK);
    rc |= taxis_canvas_text(&c, ft, pl->title, L + pw / 2.0, T - 16, 1, 0, TAXIS_INK);
    free(cov);
    free(px);
    free(py);
    taxis_font_free(f);
    taxis_font_free(ft);
    if (rc) {
        free(c.rgb);
        snprintf(err, errlen, "out of memory for a plot's text");
        return -1;
    }
    rc = taxis_png_write_rgb(path, c.rgb, W, H, 6, err, errlen);
    free(c.rgb);
    return rc;
}

int taxis_plot_series(const char *series_csv, const char *dir, const char *name, long count, const char *font,
                      char *err, size_t errlen)
{
    FILE *fp = taxis_fopen_regular(series_csv);
    if (!fp) {
        snprintf(err, errlen, "%s: %s", series_csv, strerror(errno));
        return -1;
    }
    char line[4096];
    int cstep = -1, cstruct = -1, cactive = -1;
    if (fgets(line, sizeof line, fp)) {
        int col = 0;
        for (char *tok = strtok(line, ",\r\n"); tok; tok = strtok(NULL, ",\r\n"), col++) {
            if (!strcmp(tok, "step")) cstep = col;
            else if (!strcmp(tok, "structures")) cstruct = col;
            else if (!strcmp(tok, "active")) cactive = col;
        }
    }
    if (cstep < 0 || cstruct < 0 || cactive < 0) {
        fclose(fp);
        snprintf(err, errlen, "%s: header lacks step, structures or active", series_csv);
        return -1;
    }
    size_t n = 0, cap = 1024;
    double *xs = taxis_malloc2(cap, sizeof *xs), *s = taxis_malloc2(cap, sizeof *s),
           *a = taxis_malloc2(cap, sizeof *a);
    int rc = -1;
    if (!xs || !s || !a) {
        snprintf(err, errlen, "out of memory");
        goto end;
    }
    while (fgets(line, sizeof line, fp)) {
        if (n == cap) {
            cap *= 2;
            double *nx = taxis_realloc2(xs, cap, sizeof *xs);
            if (nx) xs = nx;
            double *ns = taxis_realloc2(s, cap, sizeof *s);
            if (ns) s = ns;
            double *na = taxis_realloc2(a, cap, sizeof *a);
            if (na) a = na;
            if (!nx || !ns || !na) {
                snprintf(err, errlen, "out of memory");
                goto end;
            }
        }
        int col = 0, got = 0;
        char *p = line;
        while (p && *p && *p != '\n') {
            double v = strtod(p, NULL);
            if (col == cstep) {
                xs[n] = v;
                got |= 1;
            }
            if (col == cstruct) {
                s[n] = v;
                got |= 2;
            }
            if (col == cactive) {
                a[n] = v;
                got |= 4;
            }
            p = strchr(p, ',');
            if (p) p++;
            col++;
        }
        if (got == 7) n++;
    }
    for (size_t k = 0; k < n; k++) a[k] = count > 0 ? a[k] / (double)count : NAN;
    char path[TAXIS_FILE_MAX], title[400];
    taxis_runfile_path(path, sizeof path, dir, TAXIS_RUNFILE_STRUCTURES_PNG, 0);
    snprintf(title, sizeof title, "Structures detected%s%s%s", name[0] ? "  (scene " : "", name,
             name[0] ? ")" : "");
    struct plot ps = { title, "step", "number of structures", 0.0, NAN, 1.0 };
    if (plot_write(path, &ps, xs, s, n, font, err, errlen)) goto end;
    if (count <= 0) {
        snprintf(err, errlen, "%s: no agents (agents.count %ld): %s not written", dir, count,
                 taxis_runfiles[TAXIS_RUNFILE_ACTIVE_PNG].name);
        goto end;
    }
    taxis_runfile_path(path, sizeof path, dir, TAXIS_RUNFILE_ACTIVE_PNG, 0);
    snprintf(title, sizeof title, "Active agents (E = 1) out of N = %ld%s%s%s", count,
             name[0] ? "  (scene " : "", name, name[0] ? ")" : "");
    struct plot pa = { title, "step", "active fraction", 0.0, 1.0, 0.0 };
    if (plot_write(path, &pa, xs, a, n, font, err, errlen)) goto end;
    rc = 0;
end:
    fclose(fp);
    free(xs);
    free(s);
    free(a);
    return rc;
}
