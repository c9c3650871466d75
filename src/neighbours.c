/* neighbours: implicit quadtree over Morton-sorted agents (see the header). */
#include "taxis/neighbours.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { LEVELS = 21,           /* bits per axis of the finest grid */
       RADIX_BITS = 11,
       RADIX_PASSES = 4 };    /* 4 x 11 >= 2 x 21 bits */

struct taxis_neighbours {
    size_t n;
    double a;                 /* half width */
    int periodic;
    int table_level;          /* deepest level with a dense start table */
    uint64_t *code, *code_tmp;
    int *order, *order_tmp;   /* rank -> id */
    double *xs, *ys;          /* positions by rank */
    uint32_t *tables;         /* start tables of levels 0..table_level, concatenated */
    size_t *table_off;        /* offset of level l's table in `tables` */
    uint32_t *hist;           /* radix histogram */
};

/* Interleave (cx, cy) of `bits` bits each: x in the even bits, y in the odd. */
static uint64_t morton(uint32_t cx, uint32_t cy)
{
    uint64_t x = cx, y = cy;
    x = (x | x << 16) & 0x0000ffff0000ffffULL;
    x = (x | x << 8) & 0x00ff00ff00ff00ffULL;
    x = (x | x << 4) & 0x0f0f0f0f0f0f0f0fULL;
    x = (x | x << 2) & 0x3333333333333333ULL;
    x = (x | x << 1) & 0x5555555555555555ULL;
    y = (y | y << 16) & 0x0000ffff0000ffffULL;
    y = (y | y << 8) & 0x00ff00ff00ff00ffULL;
    y = (y | y << 4) & 0x0f0f0f0f0f0f0f0fULL;
    y = (y | y << 2) & 0x3333333333333333ULL;
    y = (y | y << 1) & 0x5555555555555555ULL;
    return x | y << 1;
}

static uint32_t quantise(double v, double a)
{
    double t = (v + a) / (2.0 * a) * (double)(1u << LEVELS);
    if (!(t >= 0.0)) return 0;                 /* also catches NaN */
    if (t >= (double)((1u << LEVELS) - 1)) return (1u << LEVELS) - 1;
    return (uint32_t)t;
}

struct taxis_neighbours *taxis_neighbours_create(size_t n, double half_width, int periodic)
{
    struct taxis_neighbours *nb = calloc(1, sizeof *nb);
    if (!nb) return NULL;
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
    nb->tables = malloc(total * sizeof *nb->tables);
    size_t nn = n ? n : 1;
    nb->code = malloc(nn * sizeof *nb->code);
    nb->code_tmp = malloc(nn * sizeof *nb->code_tmp);
    nb->order = malloc(nn * sizeof *nb->order);
    nb->order_tmp = malloc(nn * sizeof *nb->order_tmp);
    nb->xs = malloc(nn * sizeof *nb->xs);
    nb->ys = malloc(nn * sizeof *nb->ys);
    nb->hist = malloc(((size_t)1 << RADIX_BITS) * sizeof *nb->hist);
    if (!nb->table_off || !nb->tables || !nb->code || !nb->code_tmp || !nb->order ||
        !nb->order_tmp || !nb->xs || !nb->ys || !nb->hist) {
        taxis_neighbours_free(nb);
        return NULL;
    }
    return nb;
}

void taxis_neighbours_free(struct taxis_neighbours *nb)
{
    if (!nb) return;
    free(nb->code); free(nb->code_tmp); free(nb->order); free(nb->order_tmp);
    free(nb->xs); free(nb->ys); free(nb->tables); free(nb->table_off); free(nb->hist);
    free(nb);
}

size_t taxis_neighbours_memory(const struct taxis_neighbours *nb)
{
    return nb->n * (2 * sizeof(uint64_t) + 2 * sizeof(int) + 2 * sizeof(double)) +
           nb->table_off[nb->table_level + 1] * sizeof(uint32_t);
}

/* Stable LSD radix sort of (code, id), starting from the id order: the
 * result depends only on the positions, never on threads. */
static void radix_sort(struct taxis_neighbours *nb)
{
    size_t n = nb->n;
    const size_t buckets = (size_t)1 << RADIX_BITS;
    for (int pass = 0; pass < RADIX_PASSES; pass++) {
        int shift = pass * RADIX_BITS;
        memset(nb->hist, 0, buckets * sizeof *nb->hist);
        for (size_t i = 0; i < n; i++) nb->hist[(nb->code[i] >> shift) & (buckets - 1)]++;
        uint32_t sum = 0;
        for (size_t b = 0; b < buckets; b++) {
            uint32_t c = nb->hist[b];
            nb->hist[b] = sum;
            sum += c;
        }
        for (size_t i = 0; i < n; i++) {
            uint32_t dst = nb->hist[(nb->code[i] >> shift) & (buckets - 1)]++;
            nb->code_tmp[dst] = nb->code[i];
            nb->order_tmp[dst] = nb->order[i];
        }
        uint64_t *tc = nb->code; nb->code = nb->code_tmp; nb->code_tmp = tc;
        int *to = nb->order; nb->order = nb->order_tmp; nb->order_tmp = to;
    }
}

void taxis_neighbours_build(struct taxis_neighbours *nb, const double *x, const double *y)
{
    size_t n = nb->n;
    #pragma omp parallel for schedule(static)
    for (size_t i = 0; i < n; i++) {
        nb->code[i] = morton(quantise(x[i], nb->a), quantise(y[i], nb->a));
        nb->order[i] = (int)i;
    }
    radix_sort(nb);
    #pragma omp parallel for schedule(static)
    for (size_t r = 0; r < n; r++) {
        nb->xs[r] = x[nb->order[r]];
        nb->ys[r] = y[nb->order[r]];
    }
    /* Start table of the deepest dense level: first rank with prefix >= c. */
    int tl = nb->table_level;
    uint32_t *t = nb->tables + nb->table_off[tl];
    size_t cells = (size_t)1 << (2 * tl);
    int shift = 2 * (LEVELS - tl);
    size_t r = 0;
    for (size_t c = 0; c <= cells; c++) {
        while (r < n && (nb->code[r] >> shift) < c) r++;
        t[c] = (uint32_t)r;
    }
    /* Coarser levels: a cell's range starts where its first child's does. */
    for (int l = tl - 1; l >= 0; l--) {
        uint32_t *fine = nb->tables + nb->table_off[l + 1];
        uint32_t *coarse = nb->tables + nb->table_off[l];
        size_t nc = (size_t)1 << (2 * l);
        for (size_t c = 0; c < nc; c++) coarse[c] = fine[4 * c];
        coarse[nc] = (uint32_t)n;
    }
}

int taxis_neighbours_id(const struct taxis_neighbours *nb, size_t rank)
{
    return nb->order[rank];
}

static size_t lower_bound(const uint64_t *code, size_t lo, size_t hi, uint64_t key)
{
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (code[mid] < key) lo = mid + 1; else hi = mid;
    }
    return lo;
}

/* Rank range [*s, *e) of cell (cx, cy) of level l. */
static void cell_range(const struct taxis_neighbours *nb, int l, uint32_t cx, uint32_t cy,
                       size_t *s, size_t *e)
{
    uint64_t prefix = morton(cx, cy);
    int tl = nb->table_level;
    if (l <= tl) {
        const uint32_t *t = nb->tables + nb->table_off[l];
        *s = t[prefix];
        *e = t[prefix + 1];
        return;
    }
    uint64_t anc = prefix >> (2 * (l - tl));
    const uint32_t *t = nb->tables + nb->table_off[tl];
    size_t lo = t[anc], hi = t[anc + 1];
    int shift = 2 * (LEVELS - l);
    *s = lower_bound(nb->code, lo, hi, prefix << shift);
    *e = lower_bound(nb->code, *s, hi, (prefix + 1) << shift);
}

static int reserve(struct taxis_zone_result *res, size_t need)
{
    if (need <= res->cap) return 0;
    size_t cap = res->cap ? res->cap : 64;
    while (cap < need) cap *= 2;
    int *idx = realloc(res->idx, cap * sizeof *idx);
    if (!idx) return -1;
    res->idx = idx;
    double **arrs[] = { &res->dx, &res->dy, &res->r, &res->sel };
    for (size_t k = 0; k < sizeof arrs / sizeof arrs[0]; k++) {
        double *p = realloc(*arrs[k], cap * sizeof *p);
        if (!p) return -1;
        *arrs[k] = p;
    }
    res->cap = cap;
    return 0;
}

void taxis_zone_result_free(struct taxis_zone_result *res)
{
    if (!res) return;
    free(res->idx); free(res->dx); free(res->dy); free(res->r); free(res->sel);
    memset(res, 0, sizeof *res);
}

/* k-th smallest (0-based) of v[0..n) by quickselect; v is reordered. */
static double select_kth(double *v, size_t n, size_t k)
{
    size_t lo = 0, hi = n - 1;
    while (lo < hi) {
        double pivot = v[lo + (hi - lo) / 2];
        size_t i = lo, j = hi;
        while (i <= j) {
            while (v[i] < pivot) i++;
            while (v[j] > pivot) j--;
            if (i <= j) {
                double t = v[i]; v[i] = v[j]; v[j] = t;
                i++;
                if (j == 0) break;
                j--;
            }
        }
        if (k <= j) hi = j;
        else if (k >= i) lo = i;
        else return v[k];
    }
    return v[k];
}

/* Gather every other agent of the cells around (xi, yi) at level l into res
 * (all of them if `whole`). Fills idx, dx, dy and sel (= squared distance). */
static int gather(const struct taxis_neighbours *nb, size_t self, int l, int whole,
                  struct taxis_zone_result *res)
{
    double xi = nb->xs[self], yi = nb->ys[self];
    double L = 2.0 * nb->a;
    long g = 1L << l;
    long cx = (long)quantise(xi, nb->a) >> (LEVELS - l);
    long cy = (long)quantise(yi, nb->a) >> (LEVELS - l);
    long x0 = cx - 1, x1 = cx + 1, y0 = cy - 1, y1 = cy + 1;
    if (whole) { x0 = 0; x1 = g - 1; y0 = 0; y1 = g - 1; }
    res->count = 0;
    for (long jy = y0; jy <= y1; jy++) {
        long wy = jy;
        if (wy < 0 || wy >= g) {
            if (!nb->periodic) continue;
            wy = (wy + g) % g;
        }
        for (long jx = x0; jx <= x1; jx++) {
            long wx = jx;
            if (wx < 0 || wx >= g) {
                if (!nb->periodic) continue;
                wx = (wx + g) % g;
            }
            size_t s, e;
            cell_range(nb, l, (uint32_t)wx, (uint32_t)wy, &s, &e);
            if (e <= s) continue;
            if (reserve(res, res->count + (e - s)) != 0) return -1;
            for (size_t r = s; r < e; r++) {
                if (r == self) continue;
                double dx = xi - nb->xs[r], dy = yi - nb->ys[r];
                if (nb->periodic) {
                    if (dx > nb->a) dx -= L; else if (dx < -nb->a) dx += L;
                    if (dy > nb->a) dy -= L; else if (dy < -nb->a) dy += L;
                }
                size_t c = res->count++;
                res->idx[c] = nb->order[r];
                res->dx[c] = dx;
                res->dy[c] = dy;
                res->sel[c] = dx * dx + dy * dy;
            }
        }
    }
    return 0;
}

int taxis_neighbours_zone(const struct taxis_neighbours *nb, size_t rank, int nu,
                          double h_min, double h_guess, struct taxis_zone_result *res)
{
    double L = 2.0 * nb->a;
    size_t others = nb->n - 1;
    size_t need = (size_t)nu < others ? (size_t)nu : others;
    double target = h_guess > h_min ? h_guess : h_min;
    /* Deepest level whose cells are at least `target` wide. */
    int l = 0;
    if (target > 0.0) {
        double lv = floor(log2(L / target));
        l = lv < 0 ? 0 : lv > LEVELS ? LEVELS : (int)lv;
    } else {
        l = LEVELS;
    }
    double h = 0.0;
    for (;;) {
        /* A 3x3 block of a periodic grid narrower than 3 cells would visit
         * cells twice: take the whole domain instead. */
        int whole = (1L << l) < 3;
        if (gather(nb, rank, l, whole, res) != 0) return -1;
        double cell = L / (double)(1L << l);
        if (res->count < need && !whole) { l--; continue; }
        /* copy squared distances for selection (sel is reordered) */
        double dnu2 = 0.0;
        if (need > 0) {
            memcpy(res->r, res->sel, res->count * sizeof *res->r);
            dnu2 = select_kth(res->r, res->count, need - 1);
        }
        h = sqrt(dnu2);
        if (h < h_min) h = h_min;
        /* The block covers a disc of radius `cell` around the agent. */
        if (!whole && h > cell) { l--; continue; }
        break;
    }
    /* The zone is r <= h with r and h both correctly rounded square roots,
     * so the nu-th neighbour (r = h exactly) is always inside. */
    res->h = h;
    size_t k = 0;
    for (size_t c = 0; c < res->count; c++) {
        double r = sqrt(res->sel[c]);
        if (r <= h) {
            res->idx[k] = res->idx[c];
            res->dx[k] = res->dx[c];
            res->dy[k] = res->dy[c];
            res->r[k] = r;
            k++;
        }
    }
    res->count = k;
    return 0;
}
