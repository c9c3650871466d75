/* linkraster: see linkraster.h. */
#include "linkraster.h"
#include "linkraster_loops.h"

#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "model/interrupt.h"

enum { BAND = 16 }; /* rows a band: one task of the parallel loop */

struct taxis_link_raster {
    struct taxis_row_bands bands; /* the items of each band */
    int *span;
    size_t span_cap;             /* per item: first and last row */
    const atomic_int *interrupt; /* polled by draw_bands; NULL: none */
};

struct taxis_link_raster *taxis_link_raster_create(void)
{
    return calloc(1, sizeof(struct taxis_link_raster));
}

void taxis_link_raster_set_interrupt(struct taxis_link_raster *lr, const atomic_int *flag)
{
    lr->interrupt = flag;
}

void taxis_link_raster_free(struct taxis_link_raster *lr)
{
    if (!lr) return;
    taxis_row_bands_free(&lr->bands);
    free(lr->span);
    free(lr);
}

/* y-major row u's pixels one by one: those of positive coverage, clipped
 * to the layer. */
void taxis_seg_row_plain(uint8_t *rgba, int S, const struct seg_frame *f, int u)
{
    const double vl = f->v0 + (u + 0.5 - f->u0) * f->m;
    int va = taxis_ifloor(vl - f->hs - 0.5) + 1, vb = taxis_ifloor(vl + f->hs - 0.5);
    uint8_t *row = rgba + (size_t)u * S * 4;
    if (va < 0) va = 0;
    if (vb > S - 1) vb = S - 1;
    for (int v = va; v <= vb; v++) blend(row + (size_t)v * 4, f->c, seg_cov(f, u, v));
}

/* The tile's pixels one by one (the plain path, and a SIMD tile at the
 * layer's right edge). */
void taxis_seg_tile_plain(uint8_t *rgba, int S, const struct seg_frame *f, int ut, int ue, int va, int vb)
{
    for (int v = va; v <= vb; v++) {
        uint8_t *row = rgba + (size_t)v * S * 4;
        for (int u = ut; u <= ue; u++) blend(row + (size_t)u * 4, f->c, seg_cov(f, u, v));
    }
}

/* A y-major segment row by row, an x-major one tile by tile, pixel by
 * pixel: the reference. */
static void seg_ymajor_plain(uint8_t *rgba, int S, const struct seg_frame *f)
{
    for (int u = f->ulo; u <= f->uhi; u++) taxis_seg_row_plain(rgba, S, f, u);
}

static void seg_xmajor_plain(uint8_t *rgba, int S, const struct seg_frame *f, int tw, int r0, int r1)
{
    for (int ut = f->ulo; ut <= f->uhi; ut += tw) {
        int ue, va, vb;
        tile_span(f, ut, tw, r0, r1, &ue, &va, &vb);
        taxis_seg_tile_plain(rgba, S, f, ut, ue, va, vb);
    }
}

/* Segment s over the layer rows [r0, r1], as GL rasterises a wide line: an
 * x-major segment lights, in each column whose centre lies between its
 * ends, the pixels of positive coverage (so its ends are vertical, as GL's
 * are); y-major the same with rows. Coverage (seg_cov): reach - distance to
 * the centre line measured across it. With AVX2 a y-major segment's row is
 * one window of 4 or 8 pixels, and an x-major segment is drawn in tiles of
 * 4 or 8 columns, each row of a tile one window; pixels of a window off the
 * segment get alpha 0, which leaves them as they are. The plain path
 * visits the same pixels one by one: the bytes are the same. */
static void draw_segment(const struct taxis_raster_loops *lp, uint8_t *rgba, int S, const struct taxis_seg *s,
                         double reach, int r0, int r1)
{
    double x0 = s->x0, y0 = s->y0, x1 = s->x1, y1 = s->y1;
    double dx = x1 - x0, dy = y1 - y0, len = sqrt(dx * dx + dy * dy);
    if (!(len > 1e-9)) {
        dx = 1.0;
        dy = 0.0;
        len = 1.0;
        x1 = x0;
        y1 = y0;
    }
    struct seg_frame f;
    const int xmajor = fabs(dx) >= fabs(dy);
    double u0 = xmajor ? x0 : y0, u1 = xmajor ? x1 : y1, v0 = xmajor ? y0 : x0;
    double du = xmajor ? dx : dy, dv = xmajor ? dy : dx;
    if (u1 < u0) {
        double t = u0;
        u0 = u1;
        u1 = t;
        v0 = xmajor ? y1 : x1;
        du = -du;
        dv = -dv;
    }
    const double m = du != 0.0 ? dv / du : 0.0;                     /* minor per major pixel */
    const double w = fabs(du) / len;                                /* across per minor pixel */
    const double hs = reach / w;                                    /* minor half extent */
    int ulo = taxis_ifloor(u0 - 0.5), uhi = taxis_ifloor(u1 - 0.5); /* centres in [u0, u1] */
    ulo += ulo < u0 - 0.5;
    if (ulo < 0) ulo = 0;
    if (uhi > S - 1) uhi = S - 1;
    f.u0 = u0;
    f.v0 = v0;
    f.m = m;
    f.hs = hs;
    f.fr = (float)reach;
    f.fw = (float)w;
    for (int k = 0; k < 3; k++) f.c[k] = s->rgb[k];
    f.word = f.c[0] | f.c[1] << 8 | f.c[2] << 16 | 0xff000000u;
    if (!xmajor) {
        /* rows u, the pixels across them contiguous */
        if (ulo < r0) ulo = r0;
        if (uhi > r1) uhi = r1;
        f.ulo = ulo;
        f.uhi = uhi;
        lp->seg_ymajor(rgba, S, &f);
        return;
    }
    /* x-major: the columns whose span can reach the band */
    if (m != 0.0) {
        double a = u0 + (r0 + 0.5 - hs - 1.0 - v0) / m, b = u0 + (r1 + 0.5 + hs + 1.0 - v0) / m;
        if (a > b) {
            double t = a;
            a = b;
            b = t;
        }
        if (a - 0.5 > ulo) ulo = taxis_ifloor(a - 0.5);
        if (b - 0.5 < uhi) uhi = taxis_ifloor(b - 0.5) + 1;
        if (ulo < 0) ulo = 0;
        if (uhi > S - 1) uhi = S - 1;
    } else if (v0 + hs < r0 - 1.0 || v0 - hs > r1 + 1.0) {
        return;
    }
    f.ulo = ulo;
    f.uhi = uhi;
    /* steep segments in tiles of four columns (fewer rows a tile) */
    const int tw = fabs(m) > 0.3 ? 4 : 8;
    lp->seg_xmajor(rgba, S, &f, tw, r0, r1);
}

/* Items k0..k1 into their bands: items NULL, counts each band's entries in
 * at[band]; else writes them at items[at[band]++]. */
static void bin_stretch(const int *span, size_t k0, size_t k1, int band, size_t *at, unsigned *items)
{
    for (size_t k = k0; k < k1; k++) {
        const int j0 = span[2 * k], j1 = span[2 * k + 1];
        for (int c = j0 / band; j1 >= j0 && c <= j1 / band; c++) {
            if (items) items[at[c]] = (unsigned)k;
            at[c]++;
        }
    }
}

int taxis_row_bands_fill(struct taxis_row_bands *b, const int *span, size_t n, int band, int rows)
{
    const size_t nb = ((size_t)(rows > 0 ? rows : 0) + (size_t)band - 1) / (size_t)band;
    if (taxis_grow((void **)&b->start, &b->start_cap, nb + 1, sizeof *b->start) != 0) return -1;
    b->nb = nb;
    /* Each thread counts, then places, the items of its own stretch of
     * item numbers; band c's entries go thread by thread, so they stay in
     * item order whatever the thread count. */
    const int T = n >= 16384 ? omp_get_max_threads() : 1;
    if (taxis_grow((void **)&b->part, &b->part_cap, (size_t)T * (nb + 1), sizeof *b->part) != 0) return -1;
    size_t *part = b->part;
    memset(part, 0, (size_t)T * (nb + 1) * sizeof *part);
/* stretch t: items [n t / T, n (t + 1) / T), whatever threads run */
#pragma omp parallel num_threads(T) if (T > 1)
    for (int t = omp_get_thread_num(); t < T; t += omp_get_num_threads())
        bin_stretch(span, n * (size_t)t / (size_t)T, n * (size_t)(t + 1) / (size_t)T, band,
                    part + (size_t)t * (nb + 1), NULL);
    /* band starts, and each stretch's first place in every band */
    size_t total = 0;
    for (size_t c = 0; c < nb; c++) {
        b->start[c] = total;
        for (int t = 0; t < T; t++) {
            const size_t k = part[(size_t)t * (nb + 1) + c];
            part[(size_t)t * (nb + 1) + c] = total;
            total += k;
        }
    }
    b->start[nb] = total;
    if (taxis_grow((void **)&b->items, &b->items_cap, total ? total : 1, sizeof *b->items) != 0) return -1;
#pragma omp parallel num_threads(T) if (T > 1)
    for (int t = omp_get_thread_num(); t < T; t += omp_get_num_threads())
        bin_stretch(span, n * (size_t)t / (size_t)T, n * (size_t)(t + 1) / (size_t)T, band,
                    part + (size_t)t * (nb + 1), b->items);
    return 0;
}

void taxis_row_bands_free(struct taxis_row_bands *b)
{
    free(b->start);
    free(b->items);
    free(b->part);
    b->start = NULL;
    b->items = NULL;
    b->part = NULL;
    b->start_cap = b->items_cap = b->part_cap = 0;
}

/* Item k's rows: those of the box [xmin, xmax] x [ymin, ymax] (layer
 * pixels) on the S x S layer, none when the box misses it or is not
 * finite; *lo, *hi widen to them. */
static void box_rows(int *span, size_t k, double xmin, double xmax, double ymin, double ymax, int S, int *lo,
                     int *hi)
{
    int j0 = 0, j1 = -1;
    if (isfinite(ymin) && isfinite(ymax) && isfinite(xmin) && isfinite(xmax) && ymax >= 0.0 && ymin < S &&
        xmax >= 0.0 && xmin < S) {
        j0 = ymin < 0.0 ? 0 : (int)ymin;
        j1 = ymax > S - 1 ? S - 1 : (int)ymax;
        if (j0 < *lo) *lo = j0;
        if (j1 > *hi) *hi = j1;
    }
    span[2 * k] = j0;
    span[2 * k + 1] = j1;
}

/* Pixels i0..i1 of one row of disc d (points.frag's coverage and rim):
 * the coverage and colour factor of up to 64 pixels at a time in a
 * branch-free loop (the compiler vectorises it: square roots included,
 * the same IEEE operations as pixel by pixel), then each pixel stored
 * (alpha 1 replaces it, as blend would) or blended. */
enum { DISC_RUN = 64 };

__attribute__((always_inline)) static inline void disc_run(uint8_t *row, const float base[3], float rad,
                                                           int rim, float cx, float dy, int i0, int i1)
{
    float cov[DISC_RUN], fk[DISC_RUN];
    const float dy2 = dy * dy, outer = rad + 0.5f, inner = rad - 1.6f, rimf = rim ? 1.0f : 0.0f;
    for (int s0 = i0; s0 <= i1; s0 += DISC_RUN) {
        const int m = i1 - s0 + 1 < DISC_RUN ? i1 - s0 + 1 : DISC_RUN;
        for (int c = 0; c < m; c++) {
            const float dx = (float)(s0 + c) + 0.5f - cx, dist = sqrtf(dx * dx + dy2);
            float v = outer - dist, t = dist - inner;
            v = v > 1.0f ? 1.0f : v;
            t = t < 0.0f ? 0.0f : t > 1.0f ? 1.0f : t;
            cov[c] = v;
            fk[c] = 1.0f - 0.65f * (t * rimf); /* mix(c, 0.35 c, t) */
        }
        for (int c = 0; c < m; c++) {
            if (cov[c] <= 0.0f) continue;
            uint8_t *q = row + (size_t)(s0 + c) * 4;
            const uint32_t col[3] = { (uint32_t)(base[0] * fk[c] + 0.5f), (uint32_t)(base[1] * fk[c] + 0.5f),
                                      (uint32_t)(base[2] * fk[c] + 0.5f) };
            if (cov[c] >= 1.0f) {
                q[0] = (uint8_t)col[0];
                q[1] = (uint8_t)col[1];
                q[2] = (uint8_t)col[2];
                q[3] = 255;
            } else {
                blend(q, col, cov[c]);
            }
        }
    }
}

static void disc_run_plain(uint8_t *row, const float base[3], float rad, int rim, float cx, float dy, int i0,
                           int i1)
{
    disc_run(row, base, rad, rim, cx, dy, i0, i1);
}

#if TAXIS_X86
__attribute__((target("avx2"))) void taxis_disc_run_avx2(uint8_t *row, const float base[3], float rad,
                                                         int rim, float cx, float dy, int i0, int i1)
{
    disc_run(row, base, rad, rim, cx, dy, i0, i1);
}
#endif

/* The raster loops for each instruction set (model/isa.h). */
static const struct taxis_raster_loops raster_loops_plain = { seg_ymajor_plain, seg_xmajor_plain, NULL,
                                                              disc_run_plain };
static const struct taxis_raster_loops *raster_loops(void)
{
    static const struct taxis_raster_loops *const by_isa[TAXIS_ISA_COUNT] = {
        [TAXIS_ISA_PLAIN] = &raster_loops_plain,
#if TAXIS_X86
        [TAXIS_ISA_AVX2] = &taxis_raster_loops_avx2,
        [TAXIS_ISA_AVX512] = &taxis_raster_loops_avx512,
#else
        [TAXIS_ISA_AVX2] = &raster_loops_plain,
        [TAXIS_ISA_AVX512] = &raster_loops_plain,
#endif
    };
    return by_isa[taxis_isa()];
}

/* Disc d over the layer rows [r0, r1]: on each row the columns of its
 * chord (a pixel spare each side) as one run. */
static void draw_disc(const struct taxis_raster_loops *lp, uint8_t *rgba, int S, const struct taxis_disc *d,
                      float rad, int r0, int r1)
{
    const double cx = d->x, cy = d->y, reach = (double)rad + 0.5;
    const int rim = rad >= 3.0f && !d->flat;
    const float base[3] = { d->rgb[0], d->rgb[1], d->rgb[2] };
    const int win = reach + 1.0 < 4.0 ? 8 : DISC_WIN;
    if (reach + 1.0 < 0.5 * win && lp->disc_window) {
        /* the window [i0, i0 + win) holds every pixel centre within reach
         * of cx, a pixel spare each side */
        const int i0 = taxis_ifloor(cx - 0.5 * win + 0.5);
        if (i0 >= 0 && i0 + win <= S) {
            lp->disc_window(rgba, S, d, rad, i0, win, r0, r1);
            return;
        }
    }
    for (int j = r0; j <= r1; j++) {
        const double dy = j + 0.5 - cy, h2 = reach * reach - dy * dy;
        if (h2 <= 0.0) continue;
        const double h = sqrt(h2);
        int i0 = taxis_ifloor(cx - h - 0.5), i1 = taxis_ifloor(cx + h - 0.5) + 1;
        if (i0 < 0) i0 = 0;
        if (i1 > S - 1) i1 = S - 1;
        if (i1 >= i0)
            lp->disc_run(rgba + (size_t)j * S * 4, base, rad, rim, d->x, (float)j + 0.5f - d->y, i0, i1);
    }
}

/* The binned items (segments seg with reach, or discs d with radius:
 * one of seg, d is NULL) drawn band by band on the threads, each band's
 * items in item order on the band's rows. */
/* 0, or 1: the interrupt was seen (a poll every 1024 items: a band of a
 * frame of millions of links takes seconds) and the layer left unfinished. */
static int draw_bands(const struct taxis_link_raster *lr, uint8_t *rgba, int S, const struct taxis_seg *seg,
                      const struct taxis_disc *d, double size)
{
    const struct taxis_row_bands *bd = &lr->bands;
    const float rad = (float)size;
    const struct taxis_raster_loops *lp = raster_loops();
#pragma omp parallel for schedule(dynamic, 1) if (bd->start[bd->nb] >= 2048)
    for (size_t b = 0; b < bd->nb; b++) {
        int r0 = (int)b * BAND, r1 = r0 + BAND - 1 < S - 1 ? r0 + BAND - 1 : S - 1;
        for (size_t e = bd->start[b]; e < bd->start[b + 1]; e++) {
            if (e % 1024 == 0 && taxis_interrupted(lr->interrupt)) break;
            unsigned k = bd->items[e];
            int j0 = lr->span[2 * k] > r0 ? lr->span[2 * k] : r0;
            int j1 = lr->span[2 * k + 1] < r1 ? lr->span[2 * k + 1] : r1;
            if (seg) draw_segment(lp, rgba, S, &seg[k], size, j0, j1);
            else draw_disc(lp, rgba, S, &d[k], rad, j0, j1);
        }
    }
    return taxis_interrupted(lr->interrupt);
}

int taxis_link_raster_discs(struct taxis_link_raster *lr, uint8_t *rgba, int S, const struct taxis_disc *d,
                            size_t n, double radius, int *rows_lo, int *rows_hi)
{
    double reach = radius + 0.5;
    if (taxis_grow((void **)&lr->span, &lr->span_cap, 2 * (n ? n : 1), sizeof *lr->span) != 0) return -1;
    int lo = *rows_lo, hi = *rows_hi;
    for (size_t k = 0; k < n; k++)
        box_rows(lr->span, k, d[k].x - reach, d[k].x + reach, d[k].y - reach, d[k].y + reach, S, &lo, &hi);
    if (taxis_row_bands_fill(&lr->bands, lr->span, n, BAND, S) != 0) return -1;
    const int stopped = draw_bands(lr, rgba, S, NULL, d, radius);
    *rows_lo = lo;
    *rows_hi = hi;
    return stopped;
}

/* The segments over rgba (cleared first when `clear`), *rows_lo and
 * *rows_hi set to the rows touched (clear) or widened to them. */
static int raster_segments(struct taxis_link_raster *lr, uint8_t *rgba, int S, const struct taxis_seg *seg,
                           size_t n, double width, int clear, int *rows_lo, int *rows_hi)
{
    double reach = 0.5 * width + 0.5;
    if (taxis_grow((void **)&lr->span, &lr->span_cap, 2 * (n ? n : 1), sizeof *lr->span) != 0) return -1;
    int lo = S, hi = -1;
    /* a line reaches up to reach / w <= reach sqrt 2 across its major axis
     * (w = 1/sqrt 2 at 45 degrees) */
    const double ext = reach * 1.4142135623730951;
    for (size_t k = 0; k < n; k++) {
        if (k % 4096 == 0 && taxis_interrupted(lr->interrupt)) return 1;
        const struct taxis_seg *s = &seg[k];
        box_rows(lr->span, k, fmin(s->x0, s->x1) - ext, fmax(s->x0, s->x1) + ext, fmin(s->y0, s->y1) - ext,
                 fmax(s->y0, s->y1) + ext, S, &lo, &hi);
    }
    if (taxis_row_bands_fill(&lr->bands, lr->span, n, BAND, S) != 0) return -1;
    if (taxis_interrupted(lr->interrupt)) return 1;
    if (clear) memset(rgba, 0, (size_t)S * (size_t)S * 4);
    const int stopped = draw_bands(lr, rgba, S, seg, NULL, reach);
    *rows_lo = clear || lo < *rows_lo ? lo : *rows_lo;
    *rows_hi = clear || hi > *rows_hi ? hi : *rows_hi;
    return stopped;
}

int taxis_link_raster_draw(struct taxis_link_raster *lr, uint8_t *rgba, int S, const struct taxis_seg *seg,
                           size_t n, double width, int *rows_lo, int *rows_hi)
{
    return raster_segments(lr, rgba, S, seg, n, width, 1, rows_lo, rows_hi);
}

int taxis_link_raster_over(struct taxis_link_raster *lr, uint8_t *rgba, int S, const struct taxis_seg *seg,
                           size_t n, double width, int *rows_lo, int *rows_hi)
{
    return raster_segments(lr, rgba, S, seg, n, width, 0, rows_lo, rows_hi);
}
