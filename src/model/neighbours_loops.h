/* neighbours_loops: the zone search's three inner loops -- split (how many
 * squared distances lie below a pivot), keep_zone (the zone's members among
 * the candidates) and scan_runs (the candidates within R of an agent) --
 * as one table per instruction set (isa.h). The plain loops, the
 * reference, are in neighbours_zone.c; the AVX2 and AVX-512 ones in
 * neighbours_avx2.c and neighbours_avx512.c give the same results. Internal
 * to the core. */
#ifndef TAXIS_NEIGHBOURS_LOOPS_H
#define TAXIS_NEIGHBOURS_LOOPS_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>

#include "isa.h"
#include "neighbours.h"

struct taxis_neighbours {
    size_t n;
    double a; /* half width */
    int periodic;
    int table_level; /* deepest level with a dense start table */
    uint64_t *code, *code_tmp;
    int *order, *order_tmp; /* rank -> id */
    double *xs, *ys;        /* positions by rank */
    uint32_t *tables;       /* start tables of levels 0..table_level, concatenated */
    size_t *table_off;      /* offset of level l's table in `tables` */
    uint32_t *hist;         /* radix histograms, one per thread */
    uint32_t *bucket_start; /* where each bucket of the sort's first pass starts */
    int hist_threads;
    /* the zone search's work items (taxis_neighbours_all_zones), sized once:
     * group g ends at rank gend[g], chunk ch's ngrp[ch] groups listed from
     * gend[ch CHUNK]; batch b starts at rank bstart[b] with group gend[bgrp[b]] */
    uint32_t *gend, *bstart, *bgrp;
    size_t *ngrp;
    struct taxis_share *share; /* the batches' stretches, one a thread */
};

/* The group's arrays, held in locals so that the stores of the results
 * (which could alias them as far as the compiler knows) do not force
 * reloads of the pointers. */
struct group_view {
    const double *restrict gx, *restrict gy, *restrict gsx, *restrict gsy;
    const int *restrict grank;
    int *restrict idx;
    double *restrict dx, *restrict dy, *restrict sel;
};

static inline struct group_view group_view(struct taxis_zone_result *res)
{
    struct group_view v = { res->gx,  res->gy, res->gsx, res->gsy, res->grank,
                            res->idx, res->dx, res->dy,  res->sel };
    return v;
}

enum { RUN_OVERRUN = 8 }; /* results a vector scan may write past its count */

typedef size_t (*taxis_split_fn)(const double *v, size_t n, double p, double *lo_max, double *hi_min);
typedef size_t (*taxis_keep_zone_fn)(struct taxis_zone_result *res, size_t count, double h, size_t rank);
typedef size_t (*taxis_scan_runs_fn)(const struct taxis_neighbours *nb, size_t q, double R, size_t gn,
                                     struct taxis_zone_result *res);

struct taxis_zone_loops {
    taxis_split_fn split;
    taxis_keep_zone_fn keep_zone;
    taxis_scan_runs_fn scan_runs;
};

#if TAXIS_X86
extern const struct taxis_zone_loops taxis_zone_loops_avx2, taxis_zone_loops_avx512;
void taxis_zone_loops_avx2_init(void); /* once, before the AVX2 scan runs */
#endif

/* The plain loops, which the AVX2 table shares where it has no loop of its
 * own. */
size_t taxis_keep_zone_plain(struct taxis_zone_result *res, size_t count, double h, size_t rank);

typedef size_t (*taxis_exact_run_fn)(const struct group_view *, size_t, size_t, double, double, double,
                                     size_t, int);
/* The gathered candidates within R of the agent at rank q, self included,
 * into idx (ranks), dx, dy (x_q - x_j, minimum image) and sel (squared
 * distances), in gather order. Only the cells of the box within R of the
 * agent (with a margin of 1e-6 cell for rounding) are tested: in each cell
 * row those are one run of the arrays, and a candidate farther than R in
 * x or y fails the exact test anyway, so the result is that of testing
 * them all. res must hold gn + RUN_OVERRUN. Returns the count. */
__attribute__((always_inline)) static inline size_t scan_runs_with(const struct taxis_neighbours *nb,
                                                                   size_t q, double R, size_t gn,
                                                                   struct taxis_zone_result *res,
                                                                   taxis_exact_run_fn run)
{
    const double xq = nb->xs[q], yq = nb->ys[q], R2 = R * R * (1.0 + 1e-12);
    const struct group_view g = group_view(res);
    size_t cnt = 0;
    if (res->box_whole) {
        cnt = run(&g, 0, gn, xq, yq, R2, 0, res->box_shifted);
    } else {
        /* (1/c: the margin of 1e-6 cell covers its rounding too) */
        const double a = nb->a, ic = res->box_ic;
        const long nx = res->box_nx, ny = res->box_ny;
        long r0 = (long)floor((yq - R + a) * ic - 1e-6) - res->box_y0;
        long r1 = (long)floor((yq + R + a) * ic + 1e-6) - res->box_y0;
        long c0 = (long)floor((xq - R + a) * ic - 1e-6) - res->box_x0;
        long c1 = (long)floor((xq + R + a) * ic + 1e-6) - res->box_x0;
        if (r0 < 0) r0 = 0;
        if (r1 > ny - 1) r1 = ny - 1;
        if (c0 < 0) c0 = 0;
        if (c1 > nx - 1) c1 = nx - 1;
        /* (each loop with its own copy of the test) */
        if (res->box_shifted)
            for (long r = r0; r <= r1 && c0 <= c1; r++) {
                const uint32_t *cs = res->gcell + (size_t)(r * (nx + 1));
                cnt = run(&g, cs[c0], cs[c1 + 1], xq, yq, R2, cnt, 1);
            }
        else
            for (long r = r0; r <= r1 && c0 <= c1; r++) {
                const uint32_t *cs = res->gcell + (size_t)(r * (nx + 1));
                cnt = run(&g, cs[c0], cs[c1 + 1], xq, yq, R2, cnt, 0);
            }
    }
    res->count = cnt;
    return cnt;
}

#endif
