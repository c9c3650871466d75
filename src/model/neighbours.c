/* neighbours: the agents sorted along the Morton curve and the start
 * tables of the levels -- the implicit quadtree of neighbours_grid.h,
 * rebuilt each step (see the header). The zone search over it is in
 * neighbours_zone.c. */
#include "neighbours.h"

#include "neighbours_grid.h"
#include "share.h"

#include <omp.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "util.h"

enum { RADIX_BITS = 13 }; /* the sort's first pass: at most the codes' top 13 bits */

uint16_t taxis_neighbours_spread8[256];

static void spread_init(void)
{
    for (unsigned v = 0; v < 256; v++) {
        uint16_t r = 0;
        for (int b = 0; b < 8; b++) r |= (uint16_t)(((v >> b) & 1u) << (2 * b));
        taxis_neighbours_spread8[v] = r;
    }
}

static void init_once(void)
{
    spread_init();
    taxis_zone_loops_init();
}

struct taxis_neighbours *taxis_neighbours_create(size_t n, double half_width, int periodic)
{
    struct taxis_neighbours *nb = calloc(1, sizeof *nb);
    if (!nb) return NULL;
    static pthread_once_t once = PTHREAD_ONCE_INIT;
    pthread_once(&once, init_once);
    nb->n = n;
    nb->a = half_width;
    nb->periodic = periodic;
    /* Dense tables down to about 4 cells per agent: O(N) memory. */
    int tl = 0;
    while (tl < LEVELS && ((size_t)1 << (2 * (tl + 1))) <= 4 * (n ? n : 1)) tl++;
    nb->table_level = tl;
    nb->table_off = calloc((size_t)tl + 2, sizeof *nb->table_off);
    size_t total = 0;
    for (int l = 0; l <= tl; l++) {
        nb->table_off[l] = total;
        total += ((size_t)1 << (2 * l)) + 1;
    }
    nb->table_off[tl + 1] = total;
    nb->tables = taxis_malloc2(total, sizeof *nb->tables);
    size_t nn = n ? n : 1;
    nb->code = taxis_malloc2(nn, sizeof *nb->code);
    nb->code_tmp = taxis_malloc2(nn, sizeof *nb->code_tmp);
    nb->order = taxis_malloc2(nn, sizeof *nb->order);
    nb->order_tmp = taxis_malloc2(nn, sizeof *nb->order_tmp);
    nb->xs = taxis_malloc2(nn, sizeof *nb->xs);
    nb->ys = taxis_malloc2(nn, sizeof *nb->ys);
    nb->hist_threads = omp_get_max_threads();
    nb->hist = taxis_malloc2((size_t)nb->hist_threads * ((size_t)1 << RADIX_BITS), sizeof *nb->hist);
    nb->bucket_start = taxis_malloc2((((size_t)1 << RADIX_BITS) + 1), sizeof *nb->bucket_start);
    const size_t chunks = (n + CHUNK - 1) / CHUNK, batches = n / BATCH + chunks + 1;
    nb->gend = taxis_malloc2(nn, sizeof *nb->gend);
    nb->ngrp = taxis_malloc2((chunks + 1), sizeof *nb->ngrp);
    nb->bstart = taxis_malloc2((batches + 1), sizeof *nb->bstart);
    nb->bgrp = taxis_malloc2((batches + 1), sizeof *nb->bgrp);
    nb->share = taxis_share_create(nb->hist_threads);
    if (!nb->share || !nb->table_off || !nb->tables || !nb->code || !nb->code_tmp || !nb->order ||
        !nb->order_tmp || !nb->xs || !nb->ys || !nb->hist || !nb->bucket_start || !nb->gend || !nb->ngrp ||
        !nb->bstart || !nb->bgrp) {
        taxis_neighbours_free(nb);
        return NULL;
    }
    return nb;
}

void taxis_neighbours_free(struct taxis_neighbours *nb)
{
    if (!nb) return;
    free(nb->code);
    free(nb->code_tmp);
    free(nb->order);
    free(nb->order_tmp);
    free(nb->xs);
    free(nb->ys);
    free(nb->tables);
    free(nb->table_off);
    free(nb->hist);
    free(nb->bucket_start);
    free(nb->gend);
    free(nb->ngrp);
    free(nb->bstart);
    free(nb->bgrp);
    taxis_share_free(nb->share);
    free(nb);
}

/* One bucket's (code, id) pairs sorted, stably, by the code's low `bits`
 * (all its codes share those above): insertion for a few, else LSD passes
 * of 8 bits through the scratch (a pass whose digit all of them share is
 * skipped), ending in place. */
static void sort_bucket(uint64_t *code, int *order, uint64_t *ctmp, int *otmp, size_t m, int bits)
{
    if (m <= 48) {
        for (size_t i = 1; i < m; i++) {
            const uint64_t c = code[i];
            const int o = order[i];
            size_t j = i;
            for (; j > 0 && code[j - 1] > c; j--) {
                code[j] = code[j - 1];
                order[j] = order[j - 1];
            }
            code[j] = c;
            order[j] = o;
        }
        return;
    }
    uint64_t *src = code, *dst = ctmp;
    int *osrc = order, *odst = otmp;
    for (int pass = 0; 8 * pass < bits; pass++) {
        const int shift = 8 * pass;
        uint32_t h[256];
        memset(h, 0, sizeof h);
        for (size_t i = 0; i < m; i++) h[(src[i] >> shift) & 255]++;
        uint32_t sum = 0;
        int shared = 0;
        for (int d = 0; d < 256; d++) {
            const uint32_t c = h[d];
            shared |= c == m;
            h[d] = sum;
            sum += c;
        }
        if (shared) continue; /* every code has this digit */
        for (size_t i = 0; i < m; i++) {
            const uint32_t k = h[(src[i] >> shift) & 255]++;
            dst[k] = src[i];
            odst[k] = osrc[i];
        }
        uint64_t *t = src;
        src = dst;
        dst = t;
        int *ot = osrc;
        osrc = odst;
        odst = ot;
    }
    if (src != code) {
        memcpy(code, src, m * sizeof *code);
        memcpy(order, osrc, m * sizeof *order);
    }
}

/* The first of the buckets [0, buckets) whose start (bstart, nondecreasing,
 * buckets + 1 entries) is >= rank; buckets if none. */
static size_t first_bucket(const uint32_t *bstart, size_t buckets, size_t rank)
{
    size_t lo = 0, hi = buckets;
    while (lo < hi) {
        const size_t mid = lo + (hi - lo) / 2;
        if (bstart[mid] < rank) lo = mid + 1;
        else hi = mid;
    }
    return lo;
}

/* Stable radix sort of (code, id), starting from the id order: the result
 * depends only on the positions, never on threads. First one pass on the
 * codes' top bits (6 to RADIX_BITS of them: the cell of a coarse level):
 * the array is split into one contiguous chunk per thread, and a bucket's
 * elements are placed chunk after chunk, each chunk's in its order -- the
 * placement of a serial pass, so the same for any thread count. Then each
 * bucket is sorted on its own (sort_bucket), the buckets shared out among
 * the threads: a bucket's few (or, from 2^19 agents, few hundred) pairs
 * sort within the cache, where passes over the whole array scatter to
 * thousands of places at once. */
static void radix_sort(struct taxis_neighbours *nb)
{
    const size_t n = nb->n;
    /* buckets of about 4 (insertion sorts them fast), but no more than
     * 2048 from 2^19 agents on (the first pass's scatter then leaves the
     * cache), and at most 2^RADIX_BITS */
    int top = 6;
    while (top < RADIX_BITS && ((size_t)4 << (top + 1)) <= n && (top < 11 || n < ((size_t)1 << 19))) top++;
    const int low = 2 * LEVELS - top;
    const size_t buckets = (size_t)1 << top;
    int nt = n >= 65536 ? omp_get_max_threads() : 1;
    if (nt > nb->hist_threads) nt = nb->hist_threads;
    uint32_t *hist = nb->hist;           /* nt x buckets */
    uint32_t *bstart = nb->bucket_start; /* buckets + 1 */
#pragma omp parallel num_threads(nt) if (nt > 1)
    {
        const int t = omp_get_thread_num(), tn = omp_get_num_threads();
        const size_t lo = n * (size_t)t / (size_t)tn, hi = n * (size_t)(t + 1) / (size_t)tn;
        const uint64_t *code = nb->code;
        const int *order = nb->order;
        uint32_t *h = hist + (size_t)t * buckets;
        memset(h, 0, buckets * sizeof *h);
        for (size_t i = lo; i < hi; i++) h[code[i] >> low]++;
#pragma omp barrier
#pragma omp single
        {
            uint32_t sum = 0; /* bucket-major, thread-minor offsets */
            for (size_t b = 0; b < buckets; b++) {
                bstart[b] = sum;
                for (int u = 0; u < tn; u++) {
                    uint32_t c = hist[(size_t)u * buckets + b];
                    hist[(size_t)u * buckets + b] = sum;
                    sum += c;
                }
            }
            bstart[buckets] = sum;
        }
        for (size_t i = lo; i < hi; i++) {
            uint32_t dst = h[code[i] >> low]++;
            nb->code_tmp[dst] = code[i];
            nb->order_tmp[dst] = order[i];
        }
#pragma omp barrier
#pragma omp single
        {
            uint64_t *tc = nb->code;
            nb->code = nb->code_tmp;
            nb->code_tmp = tc;
            int *to = nb->order;
            nb->order = nb->order_tmp;
            nb->order_tmp = to;
        }
        /* each thread the buckets that start in its share of the ranks:
         * mostly those its own scatter has just written */
        const size_t b0 = first_bucket(bstart, buckets, lo), b1 = first_bucket(bstart, buckets, hi);
        for (size_t b = b0; b < b1; b++) {
            const size_t s = bstart[b], m = bstart[b + 1] - s;
            if (m > 1) sort_bucket(nb->code + s, nb->order + s, nb->code_tmp + s, nb->order_tmp + s, m, low);
        }
    }
}

void taxis_neighbours_build(struct taxis_neighbours *nb, const double *x, const double *y)
{
    size_t n = nb->n;
#pragma omp parallel for schedule(static) if (n >= 2048)
    for (size_t i = 0; i < n; i++) {
        nb->code[i] = morton(quantise(x[i], nb->a), quantise(y[i], nb->a));
        nb->order[i] = (int)i;
    }
    radix_sort(nb);
#pragma omp parallel for schedule(static) if (n >= 2048)
    for (size_t r = 0; r < n; r++) {
        nb->xs[r] = x[nb->order[r]];
        nb->ys[r] = y[nb->order[r]];
    }
    /* Start table of the deepest dense level: first rank with prefix >= c. */
    int tl = nb->table_level;
    uint32_t *t = nb->tables + nb->table_off[tl];
    size_t cells = (size_t)1 << (2 * tl);
    int shift = 2 * (LEVELS - tl);
/* (each thread a range of cells, from the first rank at or past it) */
#pragma omp parallel if (n >= 65536)
    {
        const int th = omp_get_thread_num(), tn = omp_get_num_threads();
        const size_t c0 = (cells + 1) * (size_t)th / (size_t)tn;
        const size_t c1 = (cells + 1) * (size_t)(th + 1) / (size_t)tn;
        size_t r = lower_bound(nb->code, 0, n, (uint64_t)c0 << shift);
        for (size_t c = c0; c < c1; c++) {
            while (r < n && (nb->code[r] >> shift) < c) r++;
            t[c] = (uint32_t)r;
        }
    }
    /* Coarser levels: a cell's range starts where its first child's does. */
    for (int l = tl - 1; l >= 0; l--) {
        uint32_t *fine = nb->tables + nb->table_off[l + 1];
        uint32_t *coarse = nb->tables + nb->table_off[l];
        const long nc = 1L << (2 * l);
#pragma omp parallel for schedule(static) if (nc >= 65536)
        for (long c = 0; c < nc; c++) coarse[c] = fine[4 * c];
        coarse[nc] = (uint32_t)n;
    }
}

const int *taxis_neighbours_order(const struct taxis_neighbours *nb) { return nb->order; }

int taxis_neighbours_id(const struct taxis_neighbours *nb, size_t rank) { return nb->order[rank]; }
