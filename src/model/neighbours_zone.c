/* neighbours_zone: each agent's zone of influence (docs/MODEL.md section
 * 2) over the grid of neighbours_grid.h -- the gather of the cells around
 * a group of agents, each member's exact test of the candidates near it,
 * the selection of the nu-th nearest distance, and the work shared out in
 * fixed chunks of ranks (so the zones do not depend on the thread count).
 * The plain inner loops here are the reference of the tuned ones
 * (neighbours_loops.h). */
#include "neighbours.h"

#include "neighbours_grid.h"
#include "share.h"

#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "util.h"

static struct taxis_zone_loops zl; /* the inner loops, chosen by taxis_zone_loops_init */

/* A capacity of at least need: cap (first if 0) doubled as often as it takes. */
static size_t grown(size_t cap, size_t need, size_t first)
{
    if (!cap) cap = first;
    while (cap < need) {
        if (cap > SIZE_MAX / 2) return SIZE_MAX; /* the allocation then fails */
        cap *= 2;
    }
    return cap;
}

static int reserve(struct taxis_zone_result *res, size_t need)
{
    if (need <= res->cap) return 0;
    size_t cap = grown(res->cap, need, 64);
    int *idx = taxis_realloc2(res->idx, cap, sizeof *idx);
    if (!idx) return -1;
    res->idx = idx;
    double **arrs[] = { &res->dx, &res->dy, &res->r, &res->sel, &res->selw };
    for (size_t k = 0; k < sizeof arrs / sizeof arrs[0]; k++) {
        double *p = taxis_realloc2(*arrs[k], cap, sizeof *p);
        if (!p) return -1;
        *arrs[k] = p;
    }
    res->cap = cap;
    return 0;
}

struct taxis_zone_result *taxis_zone_results_alloc(size_t n)
{
    const size_t bytes = (n ? n : 1) * sizeof(struct taxis_zone_result);
    struct taxis_zone_result *r = aligned_alloc(_Alignof(struct taxis_zone_result), bytes);
    if (r) memset(r, 0, bytes);
    return r;
}

void taxis_zone_result_free(struct taxis_zone_result *res)
{
    if (!res) return;
    free(res->idx);
    free(res->dx);
    free(res->dy);
    free(res->r);
    free(res->sel);
    free(res->selw);
    free(res->gx);
    free(res->gy);
    free(res->gsx);
    free(res->gsy);
    free(res->grank);
    free(res->gcell);
    free(res->gcols);
    if (res->solo) {
        taxis_zone_result_free(res->solo);
        free(res->solo);
    }
    memset(res, 0, sizeof *res);
}

/* k-th smallest (0-based) of v[0..n), using w[0..n) as scratch; both are
 * overwritten. Quickselect whose partitions are branch-free and out of
 * place (each round reads one buffer and writes the other): the values are
 * random, so data-dependent branches would mispredict half the time, and an
 * in-place swap would make every store wait on the last one. */
static double select_kth(double *v, double *w, size_t n, size_t k)
{
    while (n > 1) {
        double a = v[0], b = v[n / 2], c = v[n - 1];
        double p = a < b ? (b < c ? b : (a < c ? c : a)) : (a < c ? a : (b < c ? c : b));
        size_t nl = 0, ng = 0;
        for (size_t i = 0; i < n; i++) { /* less than p to the front */
            double x = v[i];
            w[nl] = x;
            nl += (size_t)(x < p);
        }
        /* greater to the back: p itself is in v, so this never reaches the front */
        for (size_t i = 0; i < n; i++) {
            double x = v[i];
            w[n - 1 - ng] = x;
            ng += (size_t)(x > p);
        }
        size_t ne = n - nl - ng;
        double *t = v;
        if (k < nl) {
            v = w;
            n = nl;
        } else if (k < nl + ne) {
            return p;
        } else {
            v = w + (n - ng);
            k -= nl + ne;
            n = ng;
        }
        w = t;
    }
    return v[0];
}

/* How many of v[0..n) (squared distances: >= 0, finite) lie below p, the
 * largest of those (0 if none) and the smallest of the others (infinity if
 * none). (neighbours_avx2.c and neighbours_avx512.c: the same results.) */
static size_t split_plain(const double *v, size_t n, double p, double *lo_max, double *hi_min)
{
    size_t nl = 0;
    double lo = 0.0, hi = INFINITY;
    for (size_t i = 0; i < n; i++) {
        const double x = v[i];
        if (x < p) {
            nl++;
            lo = x > lo ? x : lo;
        } else {
            hi = x < hi ? x : hi;
        }
    }
    *lo_max = lo;
    *hi_min = hi;
    return nl;
}

/* k-th smallest (0-based) of v[0..n) (squared distances: >= 0, finite),
 * k < n, as select_kth, with a first guess p that need not be one of the
 * values (v is left as it is; t and w are scratch of n). One pass counts
 * the values below p and keeps the largest of them and the smallest of the
 * rest, which are the answer when p falls just above or just below it --
 * the common case, p being last step's value. Otherwise the answer lies in
 * a bracket [blo, bhi] (clo values below blo) that each further pass
 * narrows, at a guess from the area law (the count within a radius grows
 * as its square); after three, quickselect runs on the values left in the
 * bracket. The k-th smallest is one value, whatever the route to it. */
static double select_near(const double *v, double *t, double *w, size_t n, size_t k, double p)
{
    double lo_max, hi_min;
    size_t nl = zl.split(v, n, p, &lo_max, &hi_min);
    if (k + 1 == nl) return lo_max;
    if (k == nl) return hi_min;
    double blo = 0.0, bhi = INFINITY;
    size_t clo = 0, chi = n; /* clo values below blo, chi up to bhi */
    if (k < nl) {
        bhi = lo_max; /* k + 1 values lie below p */
        chi = nl;
    } else {
        blo = hi_min; /* at most k do: none in [p, hi_min) */
        clo = nl;
    }
    for (int it = 0; it < 6; it++) {
        /* the count grows about linearly in the squared distance: the
         * secant through the bracket, or the area law from p */
        double q = bhi < INFINITY ? blo + ((double)(k - clo) + 0.5) * (bhi - blo) / (double)(chi - clo)
                   : nl           ? p * (double)(k + 1) / (double)nl
                                  : 4.0 * p;
        if (!(q > blo && q < bhi)) {
            if (bhi == INFINITY) break;
            q = 0.5 * (blo + bhi);
            if (!(q > blo && q < bhi)) break;
        }
        p = q;
        nl = zl.split(v, n, p, &lo_max, &hi_min);
        if (k + 1 == nl) return lo_max;
        if (k == nl) return hi_min;
        if (k < nl) {
            bhi = lo_max;
            chi = nl;
        } else {
            blo = hi_min;
            clo = nl;
        }
    }
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
        t[m] = v[i];
        m += (size_t)((v[i] >= blo) & (v[i] <= bhi));
    }
    return select_kth(t, w, m, k - clo);
}

/* The zone's members among the candidates in res (ranks in idx, x_i - x_j
 * in dx/dy, squared distances in sel): r = sqrt(sel) (correctly rounded)
 * <= h and not the agent itself (rank), compacted in order, ranks in idx
 * and r in r; returns their count. (neighbours_avx512.c: the same roots,
 * the same tests, the same order.) */
size_t taxis_keep_zone_plain(struct taxis_zone_result *res, size_t count, double h, size_t rank)
{
    /* the distances first, in a loop the compiler vectorises, then the
     * compaction */
    double *restrict rr = res->r;
    const double *restrict sel = res->sel;
    for (size_t c = 0; c < count; c++) rr[c] = sqrt(sel[c]);
    size_t k = 0;
    for (size_t c = 0; c < count; c++) {
        const double r = rr[c];
        const int j = res->idx[c];
        res->idx[k] = j;
        res->dx[k] = res->dx[c];
        res->dy[k] = res->dy[c];
        rr[k] = r;
        k += (size_t)((r <= h) & ((size_t)j != rank));
    }
    return k;
}

/* From the candidates in res (ranks in idx, x_i - x_j in dx/dy, squared
 * distances in sel, self included): h = max(h_min, nu-th smallest distance to
 * another agent), then keep the others with r <= h, ranks in idx. The zone is
 * r <= h with r and h both correctly rounded square roots, so the nu-th
 * neighbour (r = h exactly) is always inside. pivot2 > 0: a squared distance
 * near the nu-th (it only speeds the selection up). */
static void finish_zone(size_t rank, size_t need, double h_min, double pivot2, struct taxis_zone_result *res)
{
    double dnu2 = 0.0;
    int at_min = 0;
    if (need > 0 && h_min > 0.0 && pivot2 > 0.0 && pivot2 <= h_min * h_min * 1.0001) {
        /* last step's h was h_min: if need + 1 values (self included) lie
         * below p < h_min^2 (exactly: p is the rounded square shrunk by
         * more than its rounding), the nu-th distance is below h_min, and
         * then h = h_min with no selection */
        double lo_max, hi_min;
        const double p = h_min * h_min * (1.0 - 0x1p-50);
        at_min = zl.split(res->sel, res->count, p, &lo_max, &hi_min) >= need + 1;
    }
    if (need > 0 && !at_min) { /* index need: self is at 0 */
        if (pivot2 > 0.0) {
            dnu2 = select_near(res->sel, res->r, res->selw, res->count, need, pivot2);
        } else {
            memcpy(res->r, res->sel, res->count * sizeof *res->r);
            dnu2 = select_kth(res->r, res->selw, res->count, need);
        }
    }
    double h = at_min ? h_min : sqrt(dnu2);
    if (h < h_min) h = h_min;
    res->h = h;
    res->count = zl.keep_zone(res, res->count, h, rank);
}

/* Room for `need` candidates in the group arrays. */
static int reserve_group(struct taxis_zone_result *res, size_t need)
{
    if (need <= res->gcap) return 0;
    size_t cap = grown(res->gcap, need, 256);
    double **arrs[] = { &res->gx, &res->gy, &res->gsx, &res->gsy };
    for (size_t k = 0; k < 4; k++) {
        double *p = taxis_realloc2(*arrs[k], cap, sizeof *p);
        if (!p) return -1;
        *arrs[k] = p;
    }
    int *r = taxis_realloc2(res->grank, cap, sizeof *r);
    if (!r) return -1;
    res->grank = r;
    res->gcap = cap;
    return 0;
}

/* A column of a gathered box: its wrapped cell (-1: none, a wall), the
 * shift of its periodic image, its gap to the box and the x half of its
 * Morton code -- the same for every row. */
struct taxis_box_col {
    long w;
    double sx, gap;
    uint64_t mx;
};

/* Room for the cell table of a box of nx x ny cells and its nx columns. */
static int reserve_box(struct taxis_zone_result *res, size_t nx, size_t ny)
{
    const size_t cells = (nx + 1) * ny;
    if (cells > res->gcellcap) {
        size_t cap = grown(res->gcellcap, cells, 64);
        uint32_t *c = taxis_realloc2(res->gcell, cap, sizeof *c);
        if (!c) return -1;
        res->gcell = c;
        res->gcellcap = cap;
    }
    if (nx > res->gcolcap) {
        size_t cap = grown(res->gcolcap, nx, 16);
        struct taxis_box_col *c = taxis_realloc2(res->gcols, cap, sizeof *c);
        if (!c) return -1;
        res->gcols = c;
        res->gcolcap = cap;
    }
    return 0;
}

/* Cell coordinate j of a grid of g cells along one axis: its cell *w in
 * the grid and the shift *shift of its periodic image. 0: no such cell
 * (outside a walled domain). */
static int wrap_cell(const struct taxis_neighbours *nb, long j, long g, long *w, double *shift)
{
    *w = j;
    *shift = 0.0;
    if (j >= 0 && j < g) return 1;
    if (!nb->periodic) return 0;
    *w = (j % g + g) % g;
    *shift = j < 0 ? -2.0 * nb->a : 2.0 * nb->a;
    return 1;
}

/* Distance between the cell [lo, lo + c] and the interval [b0, b1]. */
static double gap(double lo, double c, double b0, double b1)
{
    double hi = lo + c;
    return hi < b0 ? b0 - hi : lo > b1 ? lo - b1 : 0.0;
}

/* The sorted agents [s, e) into the group arrays at gn: positions and ranks
 * (no shifts). */
static inline void copy_run(struct taxis_zone_result *res, size_t gn, const double *restrict xs,
                            const double *restrict ys, size_t s, size_t e)
{
    double *restrict gx = res->gx + gn, *restrict gy = res->gy + gn;
    int *restrict grank = res->grank + gn;
    for (size_t k = 0; k < e - s; k++) {
        gx[k] = xs[s + k];
        gy[k] = ys[s + k];
        grank[k] = (int)(s + k);
    }
}

/* Every agent of the cells (of the level whose cells are [R, 2R) wide: at
 * [R/2, R) the fewer candidates a query tests do not pay for the four
 * times as many cells a gather looks up) that
 * meet the box [bx0, bx1] x [by0, by1] grown by R, into the group arrays:
 * position, periodic image shift, rank; cell row by cell row, each row's
 * cells from left to right. The box's cells and where each starts in the
 * arrays are kept (res->gcell), so that a query scans only the cells near
 * it (scan_runs). Where the grown box spans the whole periodic domain,
 * each cell is taken once and each agent's shift is its minimum image
 * about the box centre -- exact only for a box that is a point, so
 * *wrapped says when that happened. *count receives the number gathered. */
static int gather_box(const struct taxis_neighbours *nb, double bx0, double bx1, double by0, double by1,
                      double R, struct taxis_zone_result *res, size_t *count, int *wrapped)
{
    const double a = nb->a, L = 2.0 * a;
    double lcv = floor(log2(L / R));
    int lc = lcv < 0 ? 0 : lcv > LEVELS ? LEVELS : (int)lcv;
    long g = 1L << lc;
    double c = L / (double)g;
    long x0 = (long)floor((bx0 - R + a) / c), x1 = (long)floor((bx1 + R + a) / c);
    long y0 = (long)floor((by0 - R + a) / c), y1 = (long)floor((by1 + R + a) / c);
    int whole_x = x1 - x0 + 1 >= g, whole_y = y1 - y0 + 1 >= g;
    if (whole_x) {
        x0 = 0;
        x1 = g - 1;
    }
    if (whole_y) {
        y0 = 0;
        y1 = g - 1;
    }
    int whole = whole_x || whole_y;
    *wrapped = whole && nb->periodic;
    /* no cell of the box wraps round the periodic domain: every shift is
     * 0, so none is stored and the scan subtracts none (x - 0 is x: the
     * same bits) */
    const int shifted = nb->periodic && (whole || x0 < 0 || x1 >= g || y0 < 0 || y1 >= g);
    res->box_shifted = shifted;
    const long nx = x1 - x0 + 1, ny = y1 - y0 + 1;
    res->box_whole = whole;
    res->box_ic = 1.0 / c;
    res->box_x0 = x0;
    res->box_y0 = y0;
    res->box_nx = nx;
    res->box_ny = ny;
    /* cell (jx, jy) starts at gcell[(jy - y0) (nx + 1) + jx - x0]; a row's
     * last entry is where it ends (a cell not taken has no agents) */
    /* (no cell table when whole: the scan then takes every candidate) */
    if (reserve_box(res, (size_t)nx, whole ? 0 : (size_t)ny) != 0) return -1;
    double xm = 0.5 * (bx0 + bx1), ym = 0.5 * (by0 + by1);
    struct taxis_box_col *cols = res->gcols;
    for (long jx = x0; jx <= x1; jx++) {
        struct taxis_box_col *col = &cols[jx - x0];
        if (!wrap_cell(nb, jx, g, &col->w, &col->sx)) col->w = -1;
        else col->mx = spread((uint32_t)col->w);
        col->gap = gap(-a + jx * c, c, bx0, bx1);
    }
    size_t gn = 0;
    for (long jy = y0; jy <= y1; jy++) {
        uint32_t *cs = whole ? NULL : res->gcell + (size_t)((jy - y0) * (nx + 1));
        long wy;
        double sy; /* the cell's image is shifted by sy */
        double gapy = gap(-a + jy * c, c, by0, by1);
        if (!wrap_cell(nb, jy, g, &wy, &sy) || (!whole && gapy > R)) {
            if (cs)
                for (long k = 0; k <= nx; k++) cs[k] = (uint32_t)gn;
            continue;
        }
        const uint64_t my = spread((uint32_t)wy) << 1;
        for (long jx = x0; jx <= x1; jx++) {
            if (cs) cs[jx - x0] = (uint32_t)gn;
            const struct taxis_box_col *col = &cols[jx - x0];
            if (col->w < 0) continue;
            const double sx = col->sx, gapx = col->gap;
            if (!whole && gapx * gapx + gapy * gapy > R * R) continue;
            size_t s, e;
            prefix_range(nb, lc, col->mx | my, &s, &e);
            if (e <= s) continue;
            if (gn + (e - s) > res->gcap && reserve_group(res, gn + (e - s)) != 0) return -1;
            if (!shifted) {
                copy_run(res, gn, nb->xs, nb->ys, s, e);
                gn += e - s;
                continue;
            }
            for (size_t k = s; k < e; k++, gn++) {
                double px = nb->xs[k], py = nb->ys[k], tx = sx, ty = sy;
                if (whole && nb->periodic) {
                    double dx = xm - px, dy = ym - py;
                    tx = dx > a ? L : dx < -a ? -L : 0.0;
                    ty = dy > a ? L : dy < -a ? -L : 0.0;
                }
                res->gx[gn] = px;
                res->gy[gn] = py;
                res->gsx[gn] = tx;
                res->gsy[gn] = ty;
                res->grank[gn] = (int)k;
            }
        }
        if (cs) cs[nx] = (uint32_t)gn;
    }
    *count = gn;
    return 0;
}

/* The exact test of the group's candidates [s, e) for the agent at (xq,
 * yq): (x_i - x_j) - shift, the rounding of the minimum image, and those
 * with d2 <= R2 appended at cnt, in order; returns the new count. Plain
 * and AVX2 versions, the same expression on the same values: the same
 * results. The AVX2 one tests four a vector and packs the kept lanes to
 * the front (four stores at the count: RUN_OVERRUN more must fit). */
__attribute__((always_inline)) static inline size_t exact_run_plain(const struct group_view *g, size_t s,
                                                                    size_t e, double xq, double yq, double R2,
                                                                    size_t cnt, const int shifted)
{
    const double *restrict gx = g->gx, *restrict gy = g->gy, *restrict gsx = g->gsx, *restrict gsy = g->gsy;
    const int *restrict grank = g->grank;
    double *restrict odx = g->dx, *restrict ody = g->dy, *restrict osel = g->sel;
    int *restrict idx = g->idx;
    for (size_t k = s; k < e; k++) {
        double dx = xq - gx[k], dy = yq - gy[k];
        if (shifted) {
            dx -= gsx[k];
            dy -= gsy[k];
        }
        double d2 = dx * dx + dy * dy;
        idx[cnt] = grank[k];
        odx[cnt] = dx;
        ody[cnt] = dy;
        osel[cnt] = d2;
        cnt += (size_t)(d2 <= R2);
    }
    return cnt;
}

/* scan_runs (neighbours_loops.h) with the plain exact test inlined; the
 * AVX2 and AVX-512 files inline theirs, their vector constants set up once
 * a scan, not once a run. */
static size_t scan_runs_plain(const struct taxis_neighbours *nb, size_t q, double R, size_t gn,
                              struct taxis_zone_result *res)
{
    return scan_runs_with(nb, q, R, gn, res, exact_run_plain);
}

/* The zone search's loops for each instruction set, chosen once (isa.h). */
static const struct taxis_zone_loops zone_loops_plain = { split_plain, taxis_keep_zone_plain,
                                                          scan_runs_plain };
static const struct taxis_zone_loops *const zone_loops_by_isa[TAXIS_ISA_COUNT] = {
    [TAXIS_ISA_PLAIN] = &zone_loops_plain,
#if TAXIS_X86
    [TAXIS_ISA_AVX2] = &taxis_zone_loops_avx2,
    [TAXIS_ISA_AVX512] = &taxis_zone_loops_avx512,
#else
    [TAXIS_ISA_AVX2] = &zone_loops_plain,
    [TAXIS_ISA_AVX512] = &zone_loops_plain,
#endif
};

void taxis_zone_loops_init(void)
{
#if TAXIS_X86
    taxis_zone_loops_avx2_init();
#endif
    zl = *zone_loops_by_isa[taxis_isa()];
}

int taxis_neighbours_zone(const struct taxis_neighbours *nb, size_t rank, int nu, double h_min,
                          double h_guess, struct taxis_zone_result *res)
{
    double L = 2.0 * nb->a;
    size_t others = nb->n - 1;
    size_t need = (size_t)nu < others ? (size_t)nu : others;
    /* Search radius: the guess, never below h_min; grown until it holds nu
     * others (or the whole domain). */
    double R = h_guess;
    if (!(R > 0.0)) R = L / 64.0;
    if (R < h_min) R = h_min * (1.0 + 1e-9);
    double diag = L * 1.4142135623730951; /* beyond this every agent is in */
    double x = nb->xs[rank], y = nb->ys[rank];
    size_t got;
    for (;;) {
        size_t gn;
        int wrapped;
        if (gather_box(nb, x, x, y, y, R, res, &gn, &wrapped) != 0 || reserve(res, gn + RUN_OVERRUN) != 0)
            return -1;
        /* the gathered set includes the agent itself (at distance 0) */
        got = zl.scan_runs(nb, rank, R, gn, res);
        if (got < need + 1 && R < diag) {
            /* grow by the area the missing agents need at the density seen
             * so far (never by less than 1.2 nor more than 2) */
            double f = got > 1 ? 1.1 * sqrt((double)(need + 1) / (double)got) : 2.0;
            R *= f < 1.2 ? 1.2 : f > 2.0 ? 2.0 : f;
            continue;
        }
        break;
    }
    /* the selection's first pivot: where the area law puts the nu-th of
     * the got within R (it only speeds the selection up) */
    finish_zone(rank, need, h_min, got ? R * R * (double)(need + 1) / (double)got : 0.0, res);
    return 0;
}

/* A first search radius for the agent at `rank` when there is no guess:
 * from the deepest level whose cell around the agent still holds nu + 1
 * agents, the radius that holds them at that cell's density. */
static double estimate_radius(const struct taxis_neighbours *nb, size_t rank, int nu)
{
    double L = 2.0 * nb->a;
    uint32_t qx = quantise(nb->xs[rank], nb->a), qy = quantise(nb->ys[rank], nb->a);
    int lo = 0, hi = LEVELS; /* level lo holds enough (level 0: all) */
    while (lo < hi) {
        int mid = (lo + hi + 1) / 2;
        size_t s, e;
        cell_range(nb, mid, qx >> (LEVELS - mid), qy >> (LEVELS - mid), &s, &e);
        if (e - s >= (size_t)nu + 1) lo = mid;
        else hi = mid - 1;
    }
    size_t s, e;
    cell_range(nb, lo, qx >> (LEVELS - lo), qy >> (LEVELS - lo), &s, &e);
    double c = L / (double)(1L << lo);
    return 1.2 * c * sqrt((double)(nu + 1) / (3.14159265358979 * (double)(e - s)));
}

/* Search radius of agent `id`: the caller's guess, >= h_min. */
static double search_radius(const double *h_guess, int id, double h_min, double L)
{
    double R = h_guess[id];
    if (!(R > 0.0)) R = L / 64.0;
    if (R < h_min) R = h_min * (1.0 + 1e-9);
    return R;
}

/* The level of the cells of side <= 4 R0 a group shares: wide enough that
 * a group holds tens of agents and its gather copies a few cells' worth a
 * member, uniform or aggregated (bench/HISTORY.md has the counts). */
static int group_level(double R0, double L)
{
    double lgv = ceil(log2(0.5 * L / R0)) - 1;
    return lgv < 0 ? 0 : lgv > LEVELS ? LEVELS : (int)lgv;
}

/* The end of the group that starts at rank r within the chunk ending at r1:
 * the ranks sharing the cell of size <= 4R of the first, with search radii
 * within a factor GROUP_SPREAD of the first's. */
static size_t group_end(const struct taxis_neighbours *nb, size_t r, size_t r1, const double *h_guess,
                        double h_min)
{
    const double L = 2.0 * nb->a;
    const double R0 = search_radius(h_guess, nb->order[r], h_min, L);
    const int shift = 2 * (LEVELS - group_level(R0, L));
    uint64_t prefix = nb->code[r] >> shift;
    size_t end = r + 1;
    /* ... and a similar search radius: a sparse agent beside a clump
     * would otherwise make every clump member scan its wide box */
    while (end < r1 && end - r < GROUP_MAX && (nb->code[end] >> shift) == prefix) {
        double Re = search_radius(h_guess, nb->order[end], h_min, L);
        if (Re > GROUP_SPREAD * R0 || Re < R0 / GROUP_SPREAD) break;
        end++;
    }
    return end;
}

/* Zones of the group of ranks [r, end) (group_end's), from one gather. */
static int zones_of_group(const struct taxis_neighbours *nb, size_t r, size_t end, int nu, double h_min,
                          const double *h_guess, struct taxis_zone_result *res, int thread,
                          taxis_zone_visitor visit, void *ctx)
{
    const double a = nb->a, L = 2.0 * a;
    size_t others = nb->n - 1;
    size_t need = (size_t)nu < others ? (size_t)nu : others;
    const int lg = group_level(search_radius(h_guess, nb->order[r], h_min, L), L);
    double Rg = 0.0;
    for (size_t q = r; q < end; q++) {
        double Rq = search_radius(h_guess, nb->order[q], h_min, L);
        if (Rq > Rg) Rg = Rq;
    }
    /* a hair wider than needed: agents on a cell edge by rounding */
    Rg *= 1.0 + 1e-9;
    double cg = L / (double)(1L << lg);
    long gcx = (long)(quantise(nb->xs[r], a) >> (LEVELS - lg));
    long gcy = (long)(quantise(nb->ys[r], a) >> (LEVELS - lg));
    double bx0 = -a + gcx * cg, bx1 = bx0 + cg, by0 = -a + gcy * cg, by1 = by0 + cg;
    size_t gn;
    int wrapped;
    if (gather_box(nb, bx0, bx1, by0, by1, Rg, res, &gn, &wrapped) != 0 ||
        reserve(res, gn + RUN_OVERRUN) != 0)
        return -1;
    for (size_t q = r; q < end; q++) {
        int id = nb->order[q];
        double Rq = search_radius(h_guess, id, h_min, L);
        /* a zone as wide as the torus: minimum images are per agent */
        size_t cnt = wrapped ? 0 : zl.scan_runs(nb, q, Rq, gn, res);
        /* too few within its own radius: the gather holds every agent
         * within Rg of the group's cell, so a wider scan of it is still
         * exact (groups mix radii within a factor of GROUP_SPREAD) */
        double Rs = Rq;
        if (cnt < need + 1 && !wrapped && Rq < Rg) {
            cnt = zl.scan_runs(nb, q, Rg, gn, res);
            Rs = Rg;
        }
        if (cnt >= need + 1) {
            /* pivot: last step's h, just above (as the guess was made) */
            const double p = Rq / TAXIS_ZONE_GUESS_MARGIN * (1.0 + 1e-9);
            finish_zone(q, need, h_min, p * p, res);
        } else {
            /* zone larger than guessed: search alone, in scratch of its
             * own so the group's gather stays for the others */
            if (!res->solo && !(res->solo = taxis_zone_results_alloc(1))) return -1;
            struct taxis_zone_result *z = res->solo;
            if (taxis_neighbours_zone(nb, q, nu, h_min, 1.5 * Rs, z) != 0 || reserve(res, z->count) != 0)
                return -1;
            memcpy(res->idx, z->idx, z->count * sizeof *res->idx);
            memcpy(res->dx, z->dx, z->count * sizeof *res->dx);
            memcpy(res->dy, z->dy, z->count * sizeof *res->dy);
            memcpy(res->r, z->r, z->count * sizeof *res->r);
            res->count = z->count;
            res->h = z->h;
        }
        int rc = visit(ctx, thread, id, res);
        if (rc) return rc;
    }
    return 0;
}

/* The groups are formed chunk by chunk (CHUNK ranks: so a group never
 * spans two chunks, whatever the thread count), then handed out in batches
 * of about BATCH ranks: the groups, and so every gather and result, are
 * those of the chunks, while the threads share the work in finer pieces
 * (2500 agents are 5 chunks: a thread could get 3 of them, or the clump).
 * Each thread takes the batches of its own stretch of the ranks first
 * (share.h), so it mostly searches the agents whose positions, guesses and
 * results its core already holds. */
int taxis_neighbours_all_zones(const struct taxis_neighbours *nb, int nu, double h_min, double *h_guess,
                               struct taxis_zone_result *scratch, int nthreads, taxis_zone_visitor visit,
                               void *ctx)
{
    size_t n = nb->n;
    /* no guess yet (first step): estimate from the agent's cell occupancy,
     * so a clustered start does not scan a mean-density radius in a clump
     * (a plain pass over the guesses first: after the first step there is
     * nearly always none to make) */
    int missing = 0;
/* (on the threads from 32768 agents, like sim.c's checks: each reads
     * the guesses it wrote in the move) */
#pragma omp parallel for schedule(static) reduction(| : missing) num_threads(nthreads) if (n >= 32768)
    for (size_t i = 0; i < n; i++) missing |= !(h_guess[i] > 0.0);
    if (missing) {
#pragma omp parallel for schedule(static) num_threads(nthreads) if (n >= 2048)
        for (size_t r = 0; r < n; r++) {
            int id = nb->order[r];
            if (!(h_guess[id] > 0.0)) h_guess[id] = estimate_radius(nb, r, nu);
        }
    }
    const size_t chunks = (n + CHUNK - 1) / CHUNK;
    uint32_t *gend = nb->gend, *bstart = nb->bstart, *bgrp = nb->bgrp;
    size_t *ngrp = nb->ngrp;
#pragma omp parallel for schedule(static) num_threads(nthreads) if (n >= 2048)
    for (size_t ch = 0; ch < chunks; ch++) {
        size_t r0 = ch * CHUNK, r1 = r0 + CHUNK < n ? r0 + CHUNK : n, m = 0;
        for (size_t r = r0; r < r1; r = gend[r0 + m - 1])
            gend[r0 + m++] = (uint32_t)group_end(nb, r, r1, h_guess, h_min);
        ngrp[ch] = m;
    }
    /* batches: runs of whole groups of at least BATCH ranks (or a chunk's
     * rest), found in order */
    size_t nbatch = 0;
    for (size_t ch = 0; ch < chunks; ch++) {
        size_t r0 = ch * CHUNK, from = r0, first = r0;
        for (size_t g = 0; g < ngrp[ch]; g++) {
            size_t e = gend[r0 + g];
            if (e - from >= BATCH || g + 1 == ngrp[ch]) {
                bstart[nbatch] = (uint32_t)from;
                bgrp[nbatch++] = (uint32_t)first;
                from = e;
                first = r0 + g + 1;
            }
        }
    }
    bstart[nbatch] = (uint32_t)n;
    int failed = 0;
    /* each thread the batches of its stretch of the ranks first (share.h);
     * from 512 agents (8 batches or more: below that the team's fork and
     * join cost more than the batches save; figures in bench/HISTORY.md) */
    struct taxis_share *share = nb->share;
#pragma omp parallel num_threads(nthreads) if (n >= 512)
    {
        int t = omp_get_thread_num();
#pragma omp single
        taxis_share_reset(share, nbatch, omp_get_num_threads());
        for (long bi; (bi = taxis_share_next(share, t)) >= 0;) {
            const size_t b = (size_t)bi;
            int stop;
#pragma omp atomic read
            stop = failed;
            if (stop) continue;
            size_t r = bstart[b], r1 = bstart[b + 1], g = bgrp[b];
            int rc = 0;
            while (r < r1 && !rc) {
                size_t e = gend[g++];
                rc = zones_of_group(nb, r, e, nu, h_min, h_guess, &scratch[t], t, visit, ctx);
                r = e;
            }
            if (rc) {
/* unnamed: a named critical section is a global symbol of the library */
#pragma omp critical
                if (!failed) failed = rc;
            }
        }
    }
    return failed;
}
