/* render_occlusion: which particles and links the frame can leave out.
 * Particles are opaque (alpha 1) inside radius - 1/2 and drawn in index order
 * over the links, so in dense aggregates most discs and links are hidden.
 * Going through the agents backwards, an agent whose whole footprint (every
 * pixel its sprite can touch) is already under the opaque interiors of
 * later agents is dropped; then a link whose footprint is under any opaque
 * interior is dropped. Blending with alpha 1 replaces the destination
 * exactly, so the image is the same bit for bit (the option no_cull
 * turns this off to check). Margins of 1/4 px absorb float rounding. */
#include <math.h>
#include <string.h>

#include "render_internal.h"
#include "model/util.h"

/* The rows of pixel centres a disc of radius rad around (cx, cy) may
 * reach, and on one row the columns whose centres lie within the chord
 * half-width h of cx, both clipped to the S x S mask. */
static inline void disc_rows(int S, double cy, double rad, int *y0, int *y1)
{
    *y0 = taxis_ifloor(cy - rad); /* floor and ceil without libm calls */
    *y1 = -taxis_ifloor(-(cy + rad));
    if (*y0 < 0) *y0 = 0;
    if (*y1 > S - 1) *y1 = S - 1;
}

static inline void disc_cols(int S, double cx, double h, int *i0, int *i1)
{
    *i0 = -taxis_ifloor(-(cx - h - 0.5));
    *i1 = taxis_ifloor(cx + h - 0.5);
    if (*i0 < 0) *i0 = 0;
    if (*i1 > S - 1) *i1 = S - 1;
}

/* The opaque mask is one bit a pixel, rows of w 64-bit words, so that a
 * run of pixels on a row is tested or marked a word at a time. */
static inline uint64_t run_mask(int lo, int hi) /* bits lo..hi of one word, 0 <= lo <= hi < 64 */
{
    return (~0ull >> (63 - hi)) & (~0ull << lo);
}

/* 1 if the pixels i0..i1 of the row are all opaque (or the run is empty). */
__attribute__((always_inline)) static inline int run_opaque(const uint64_t *row, int i0, int i1)
{
    if (i1 < i0) return 1;
    int w0 = i0 >> 6, w1 = i1 >> 6;
    if (w0 == w1) {
        uint64_t m = run_mask(i0 & 63, i1 & 63);
        return (row[w0] & m) == m;
    }
    uint64_t m = run_mask(i0 & 63, 63);
    if ((row[w0] & m) != m) return 0;
    for (int w = w0 + 1; w < w1; w++)
        if (row[w] != ~0ull) return 0;
    m = run_mask(0, i1 & 63);
    return (row[w1] & m) == m;
}

__attribute__((always_inline)) static inline void run_mark(uint64_t *row, int i0, int i1)
{
    if (i1 < i0) return;
    int w0 = i0 >> 6, w1 = i1 >> 6;
    if (w0 == w1) {
        row[w0] |= run_mask(i0 & 63, i1 & 63);
        return;
    }
    row[w0] |= run_mask(i0 & 63, 63);
    for (int w = w0 + 1; w < w1; w++) row[w] = ~0ull;
    row[w1] |= run_mask(0, i1 & 63);
}

/* Chord half-widths of a disc by the row's distance |dy| from its centre,
 * in bins of 1/CHORD_BINS pixel, so that no row needs a square root: the
 * test of a disc's reach takes each bin's nearest |dy| (the widest chord:
 * it tests at least the true pixels), the mark of its opaque interior the
 * farthest (the narrowest: it marks at most the true ones). -1: no chord. */
enum { CHORD_BINS = 64 };

static int chord_table(double **t, size_t *cap, double rad, int widest, size_t *nb)
{
    size_t n = (size_t)((rad > 0.0 ? rad : 0.0) * CHORD_BINS) + 2;
    if (taxis_grow((void **)t, cap, n, sizeof **t) != 0) return -1;
    for (size_t b = 0; b < n; b++) {
        double dy = (double)(widest ? b : b + 1) / CHORD_BINS, h2 = rad * rad - dy * dy;
        (*t)[b] = h2 > 0.0 || (!widest && h2 == 0.0) ? sqrt(h2) : -1.0;
    }
    *nb = n;
    return 0;
}

static inline double chord(const double *t, size_t nb, double dy)
{
    size_t b = (size_t)(fabs(dy) * CHORD_BINS);
    return b < nb ? t[b] : -1.0;
}

/* 1 if every pixel centre within distance `reach` of (cx, cy) is opaque or
 * outside the domain (wide: reach's widest chords). */
static int disc_covered(const uint64_t *op, size_t w, int S, double cx, double cy, double reach,
                        const double *wide, size_t nb, int r0, int r1)
{
    int y0, y1, i0, i1;
    disc_rows(S, cy, reach, &y0, &y1);
    if (y0 < r0) y0 = r0; /* the band's rows only */
    if (y1 > r1) y1 = r1;
    for (int j = y0; j <= y1; j++) {
        double h = chord(wide, nb, j + 0.5 - cy);
        if (h < 0.0) continue;
        disc_cols(S, cx, h, &i0, &i1);
        if (!run_opaque(op + (size_t)j * w, i0, i1)) return 0;
    }
    return 1;
}

/* Marks the pixel centres within `inner` of (cx, cy) (narrow: inner's
 * narrowest chords). */
static void disc_mark(uint64_t *op, size_t w, int S, double cx, double cy, double inner, const double *narrow,
                      size_t nb, int r0, int r1)
{
    if (inner <= 0.0) return;
    int y0, y1, i0, i1;
    disc_rows(S, cy, inner, &y0, &y1);
    if (y0 < r0) y0 = r0;
    if (y1 > r1) y1 = r1;
    for (int j = y0; j <= y1; j++) {
        double h = chord(narrow, nb, j + 0.5 - cy);
        if (h < 0.0) continue;
        disc_cols(S, cx, h, &i0, &i1);
        run_mark(op + (size_t)j * w, i0, i1);
    }
}

enum { OCC_BAND = 32 }; /* rows a band of the occlusion pass */

int taxis_occlusion_pass(struct taxis_renderer *r, const struct taxis_snapshot *s, int particles)
{
    if (taxis_grow((void **)&r->keep, &r->keep_cap, s->n ? s->n : 1, 1) != 0) return -1;
    memset(r->keep, 1, s->n);
    r->opaque_on = 0;
    /* Only where GL draws: llvmpipe sets up each GL point and line on one
     * thread, so leaving hidden ones out pays; the CPU rasters draw a disc
     * or a short link in about the time its test takes, so there the pass
     * would cost more than it saves (bench/HISTORY.md). */
    const int gl_points = r->o.particle_raster != TAXIS_LINK_RASTER_CPU;
    const int gl_lines = (r->o.layers & TAXIS_LAYER_LINKS) && r->o.link_raster != TAXIS_LINK_RASTER_CPU;
    if (!r->cull || !particles || !s->n || !(gl_points || gl_lines)) return 0;
    r->opaque_on = 1;
    int S = r->dom_s;
    size_t w = ((size_t)S + 63) / 64, np = (size_t)S * w;
    if (taxis_grow((void **)&r->opaque, &r->opaque_cap, np, sizeof *r->opaque) != 0) return -1;
    memset(r->opaque, 0, np * sizeof *r->opaque);
    r->opaque_w = w;
    double a = s->half_width;
    double reach = r->pt_rad + 0.5 + 0.25, inner = r->pt_rad - 0.5 - 0.25;
    size_t nw, nn;
    if (chord_table(&r->chord_wide, &r->chord_wide_cap, reach, 1, &nw) != 0 ||
        chord_table(&r->chord_narrow, &r->chord_narrow_cap, inner, 0, &nn) != 0)
        return -1;
    /* Bands of rows, in parallel. A disc found covered would mark only
     * pixels already opaque (its interior lies inside its reach), so the
     * mask grows the same whether or not it is kept: each band can run the
     * backward walk over the discs crossing it on its own rows, and a disc
     * is hidden when every band it crosses finds it covered. */
    const size_t n = s->n;
    if (taxis_grow((void **)&r->occ_pos, &r->occ_pos_cap, 2 * n, sizeof *r->occ_pos) != 0 ||
        taxis_grow((void **)&r->occ_span, &r->occ_span_cap, 2 * n, sizeof *r->occ_span) != 0)
        return -1;
#pragma omp parallel for schedule(static) if (n >= 16384)
    for (size_t k = 0; k < n; k++) {
        double cx, cy;
        to_dom_px(r, a, s->x[k], s->y[k], &cx, &cy);
        int y0 = 0, y1 = -1;
        if (isfinite(cx) && isfinite(cy) && fabs(cx) < 1e8 && fabs(cy) < 1e8) {
            r->keep[k] = 0; /* until a band sees some of it */
            disc_rows(S, cy, reach, &y0, &y1);
        }
        r->occ_pos[2 * k] = cx;
        r->occ_pos[2 * k + 1] = cy;
        r->occ_span[2 * k] = y0;
        r->occ_span[2 * k + 1] = y1;
    }
    const struct taxis_row_bands *bd = &r->occ_bands;
    if (taxis_row_bands_fill(&r->occ_bands, r->occ_span, n, OCC_BAND, S) != 0) return -1;
    uint8_t *keep = r->keep;
#pragma omp parallel for schedule(dynamic, 1) if (bd->start[bd->nb] >= 2048)
    for (size_t b = 0; b < bd->nb; b++) {
        const int r0 = (int)b * OCC_BAND, r1 = r0 + OCC_BAND - 1 < S - 1 ? r0 + OCC_BAND - 1 : S - 1;
        for (size_t e = bd->start[b + 1]; e-- > bd->start[b];) {
            const unsigned k = bd->items[e];
            const double cx = r->occ_pos[2 * k], cy = r->occ_pos[2 * k + 1];
            if (!disc_covered(r->opaque, w, S, cx, cy, reach, r->chord_wide, nw, r0, r1)) {
                __atomic_store_n(&keep[k], 1, __ATOMIC_RELAXED);
                disc_mark(r->opaque, w, S, cx, cy, inner, r->chord_narrow, nn, r0, r1);
            }
        }
    }
    size_t culled = 0;
#pragma omp parallel for schedule(static) reduction(+ : culled) if (n >= 16384)
    for (size_t k = 0; k < n; k++) culled += !keep[k];
    r->culled_particles += culled;
    return 0;
}

/* A segment's footprint is the rasterised line's box cut to pixels within
 * the coverage ramp of the centre line: on each row of the box one run of
 * pixels, |(i + 1/2 - x0) dy - py dx| < ramp solved for i, widened by a
 * pixel each side against rounding (testing more pixels only keeps more
 * links). */
int taxis_occlusion_segment_covered(const struct taxis_renderer *r, double x0, double y0, double x1,
                                    double y1, double ramp, double halfw)
{
    int S = r->dom_s;
    int i0 = (int)floor(fmin(x0, x1) - halfw - 1.0), i1 = (int)ceil(fmax(x0, x1) + halfw + 1.0);
    int j0 = (int)floor(fmin(y0, y1) - halfw - 1.0), j1 = (int)ceil(fmax(y0, y1) + halfw + 1.0);
    if (i0 < 0) i0 = 0;
    if (j0 < 0) j0 = 0;
    if (i1 > S - 1) i1 = S - 1;
    if (j1 > S - 1) j1 = S - 1;
    double dx = x1 - x0, dy = y1 - y0, len = sqrt(dx * dx + dy * dy);
    if (!(len > 1e-9)) {
        dx = 1.0;
        dy = 0.0;
        len = 1.0;
    }
    dx /= len;
    dy /= len;
    const size_t w = r->opaque_w;
    /* the pixel under the midpoint first (its centre is within 0.71 of the
     * line, so the test below would visit it): most links that show are
     * found here */
    const double mx = 0.5 * (x0 + x1), my = 0.5 * (y0 + y1);
    if (mx >= 0.0 && my >= 0.0 && mx < S && my < S) {
        const int im = (int)mx, jm = (int)my;
        if (!(r->opaque[(size_t)jm * w + (size_t)(im >> 6)] >> (im & 63) & 1u)) return 0;
    }
    const double idy = fabs(dy) > 1e-12 ? 1.0 / dy : 0.0;
    for (int j = j0; j <= j1; j++) {
        double py = j + 0.5 - y0;
        int a = i0, b = i1;
        if (fabs(dy) > 1e-12) {
            /* (i + 1/2 - x0) dy in (py dx - ramp, py dx + ramp), the run
             * widened by a pixel each side below (so the rounding of the
             * product by 1/dy cannot narrow it) */
            double lo = (py * dx - ramp) * idy, hi = (py * dx + ramp) * idy;
            if (lo > hi) {
                double t = lo;
                lo = hi;
                hi = t;
            }
            double fa = lo + x0 - 0.5, fb = hi + x0 - 0.5; /* floor(fa) - 1, ceil(fb) + 1 */
            if (fa >= 1e9) a = i1 + 1;
            else if (fa > -1e9) {
                int t = taxis_ifloor(fa) - 1;
                if (t > a) a = t;
            }
            if (fb <= -1e9) b = i0 - 1;
            else if (fb < 1e9) {
                int t = -taxis_ifloor(-fb) + 1;
                if (t < b) b = t;
            }
        } else if (fabs(py * dx) >= ramp + 1e-6) {
            continue; /* a horizontal line misses this row */
        }
        if (!run_opaque(r->opaque + (size_t)j * w, a, b)) return 0;
    }
    return 1;
}
