/* detect_learn: Hebbian learning (docs/MODEL.md 6, paper Algorithm 3) --
 * each learning step the links are rebuilt from the active pairs within
 * each other's zone: every pair found once, by its owner, in parallel over
 * contiguous ranges of owners, then written into both its rows in the
 * order of one serial walk, whatever the thread count. */
#include "detect_impl.h"

#include <stdlib.h>
#include <string.h>

/* Distinct ids v[0..m) in ascending order. Up to 256 each one's rank is
 * counted against all at once, branch-free (the compiler vectorises the
 * compare-and-add over a width rounded up to 8, padded with values that
 * rank last), then each stored at its rank: a comparison sort would
 * mispredict on ids in no useful order. Longer lists (where h_min puts
 * hundreds of agents in a zone) take an LSD radix sort through tmp (m
 * ints), 8 bits a pass, as many passes as the largest id needs. */
__attribute__((always_inline)) static inline void sort_ids(int *v, size_t m, int *tmp)
{
    enum { RANK_MAX = 256 };
    if (m < 2) return;
    if (m > RANK_MAX) {
        unsigned max = 0;
        for (size_t c = 0; c < m; c++) max |= (unsigned)v[c];
        int *src = v, *dst = tmp;
        for (int shift = 0; shift < 32 && (max >> shift); shift += 8) {
            size_t cnt[257] = { 0 };
            for (size_t c = 0; c < m; c++) cnt[(((unsigned)src[c] >> shift) & 255u) + 1]++;
            for (int b = 0; b < 256; b++) cnt[b + 1] += cnt[b];
            for (size_t c = 0; c < m; c++) dst[cnt[((unsigned)src[c] >> shift) & 255u]++] = src[c];
            int *t = src;
            src = dst;
            dst = t;
        }
        if (src != v) memcpy(v, src, m * sizeof *v);
        return;
    }
    int key[RANK_MAX], rank[RANK_MAX];
    const size_t width = (m + 7) & ~(size_t)7;
    for (size_t c = 0; c < width; c++) {
        key[c] = c < m ? v[c] : INT32_MAX;
        rank[c] = 0;
    }
    for (size_t a = 0; a < m; a++) {
        const int x = key[a];
        for (size_t c = 0; c < width; c++) rank[c] += x < key[c];
    }
    for (size_t c = 0; c < m; c++) v[rank[c]] = key[c];
}

static void sort_ids_plain(int *v, size_t m, int *tmp) { sort_ids(v, m, tmp); }

#if TAXIS_X86
__attribute__((target("avx2"))) static void sort_ids_avx2(int *v, size_t m, int *tmp) { sort_ids(v, m, tmp); }
#endif

/* sort_ids for each instruction set (the same order for each, isa.h). */
void (*const taxis_detect_sort_ids_by_isa[TAXIS_ISA_COUNT])(int *, size_t, int *) = {
    [TAXIS_ISA_PLAIN] = sort_ids_plain,
#if TAXIS_X86
    [TAXIS_ISA_AVX2] = sort_ids_avx2,
    [TAXIS_ISA_AVX512] = sort_ids_avx2,
#else
    [TAXIS_ISA_AVX2] = sort_ids_plain,
    [TAXIS_ISA_AVX512] = sort_ids_plain,
#endif
};

/* The candidates owned by active agent i, compacted into out_j: every
 * unordered pair within each other's zone is seen from exactly one end,
 * its owner i, with j in zone(i) and E_j = 1 (and, with `similar`, the
 * densities similar). zone_rule max (j in zone(i) or i in zone(j)): i owns
 * it if j > i or i is not in zone(j); zone_rule min (both): i owns it if
 * j > i and i is in zone(j). Returns the count. Inlined with `similar` a
 * constant, so that pairs = all runs the loop without the density test. */
__attribute__((always_inline)) static inline size_t owned_ends(const struct taxis_detect *d,
                                                               const struct taxis_zone_view *z, size_t i,
                                                               int *out_j, const int similar)
{
    const int ii = (int)i, max_rule = d->zone_rule != TAXIS_ZONE_MIN;
    const double hi = z->h[i];
    /* without a branch: which pairs i owns is a coin toss per neighbour
     * (j > i, h_j >= h_i), so every test is computed and the list
     * compacted by moving its end */
    const double *restrict x = z->x, *restrict y = z->y, *restrict h = z->h, *restrict u = z->u;
    const int *restrict nbr = z->nbr, *restrict state = d->state;
    const double xi = x[i], yi = y[i], a = z->half_width, ui = u[i], rho = d->rho;
    const int periodic = z->periodic;
    const size_t e = zone_end(z, i);
    size_t m = 0;
    if (hi <= d->h_low) {
        /* h_i is the smallest zone radius, <= h_j: every pair is mutual, i
         * owns those with j > i (under either rule) -- the common case
         * where h_min sets the zones */
        for (size_t k = z->nbr_start[i]; k < e; k++) {
            const int j = nbr[k];
            out_j[m] = j;
            m += (size_t)(state[j] & (j > ii) & (!similar || similar_densities(ui, u[j], rho)));
        }
    } else {
        for (size_t k = z->nbr_start[i]; k < e; k++) {
            const int j = nbr[k];
            const double hj = h[j];
            /* i in zone(j) (in_zone(z, j, i)) */
            const int mutual = (hj >= hi) || image_within(xi - x[j], yi - y[j], a, periodic, hj);
            const int own = max_rule ? (j > ii) | !mutual : (j > ii) & mutual;
            out_j[m] = j;
            m += (size_t)(state[j] & own & (!similar || similar_densities(ui, u[j], rho)));
        }
    }
    return m;
}

/* The links owned by active agent i after learning (owned_ends): writes j
 * and the new weight, ascending j; returns the count. */
static size_t owned_links(const struct taxis_detect *d, const struct taxis_zone_view *z, size_t i, int *out_j,
                          double *out_w, int *restrict slot)
{
    const size_t m = d->pairs == TAXIS_PAIRS_SIMILAR ? owned_ends(d, z, i, out_j, 1)
                                                     : owned_ends(d, z, i, out_j, 0);
    /* ascending j (out_w, not yet written, lends its room as scratch), so
     * that the rows come out nearly sorted */
    d->sort_ids(out_j, m, (int *)(void *)out_w);
    /* their weights: R = S_ij, plus the old P_ij if linked (P_ij += R). A
     * short old row is merged with the ascending j (cheaper than scanning
     * it whole for each); a
     * long one is first spread into slot (the thread's n entries, all -1
     * between calls: offset in the row by j), then cleared */
    const double ui = z->u[i];
    const size_t lb = d->link_start[i], le = d->link_start[i + 1];
    const int *restrict lj = d->link_j;
    const double *restrict lw = d->link_w;
    const int learning = d->learning, scan = le - lb <= 16;
    if (learning && !scan)
        for (size_t l = lb; l < le; l++) slot[lj[l]] = (int)(l - lb);
    size_t walk = lb; /* the merge's place in a short row */
    for (size_t k = 0; k < m; k++) {
        const int j = out_j[k];
        size_t at = le;
        if (learning && scan) {
            /* both ascending: a merge */
            while (walk < le && lj[walk] < j) walk++;
            at = walk < le && lj[walk] == j ? walk : le;
        } else if (learning) {
            at = slot[j] >= 0 ? lb + (size_t)slot[j] : le;
        }
        const double r = similarity(ui, z->u[j], pair_max(d, (int)i, j));
        out_w[k] = at < le ? lw[at] + r : r;
    }
    if (learning && !scan)
        for (size_t l = lb; l < le; l++) slot[lj[l]] = -1;
    return m;
}

/* A link row in ascending j, by insertion: rows come out of taxis_detect_learn_links
 * nearly sorted (each owner's links ascending, owners ascending), only the
 * one-sided pairs out of place. */
static void sort_row(int *rj, double *rw, size_t len)
{
    for (size_t a = 1; a < len; a++) {
        const int vj = rj[a];
        if (rj[a - 1] < vj) continue;
        const double vw = rw[a];
        size_t b = a;
        for (; b > 0 && rj[b - 1] > vj; b--) {
            rj[b] = rj[b - 1];
            rw[b] = rw[b - 1];
        }
        rj[b] = vj;
        rw[b] = vw;
    }
}

/* The learning rule's scratch: room for the owned links at the owners'
 * zone-list offsets (nnz entries), and for each of maxt threads a row
 * count and a slot array (n each; slots -1 between uses). */
static int learn_scratch(struct taxis_detect *d, size_t nnz, int maxt)
{
    const size_t n = d->n;
    if (grow_pair(&d->own_j, &d->own_w, &d->own_cap, nnz) != 0) return -1;
    if (taxis_grow((void **)&d->row_cnt, &d->row_cnt_cap, (size_t)maxt * n, sizeof *d->row_cnt) != 0)
        return -1;
    if (d->slot_cap < (size_t)maxt * n) {
        size_t cap = d->slot_cap;
        if (taxis_grow((void **)&d->slot, &cap, (size_t)maxt * n, sizeof *d->slot) != 0) return -1;
        for (size_t k = 0; k < cap; k++) d->slot[k] = -1;
        d->slot_cap = cap;
    }
    return 0;
}

/* Owners lo..hi (one thread's range): each active owner's links, at its
 * offset in the zone lists, and in cnt (the thread's, n rows) the entries
 * this thread will write per row: the owner's own links in row i, (i, w)
 * in row j. */
static void count_owned(struct taxis_detect *d, const struct taxis_zone_view *z, size_t lo, size_t hi,
                        uint32_t *cnt, int *slot)
{
    memset(cnt, 0, d->n * sizeof *cnt);
    for (size_t i = lo; i < hi; i++) {
        /* a poll an owner (a zone may hold every agent); the owners left
         * own nothing, so what follows stays in bounds */
        if (taxis_interrupted(d->interrupt)) {
            for (; i < hi; i++) d->own_count[i] = 0;
            break;
        }
        const size_t off = z->nbr_start[i];
        const size_t oc = d->state[i] ? owned_links(d, z, i, d->own_j + off, d->own_w + off, slot) : 0;
        d->own_count[i] = oc;
        cnt[i] += (uint32_t)oc;
        const int *pj = d->own_j + off;
        for (size_t k = 0; k < oc; k++) cnt[pj[k]]++;
    }
}

/* Rows lo..hi: each row's length into start[r + 1], and each of the nt
 * threads' counts in it replaced by that thread's offset in the row.
 * Returns the rows' total length. */
static size_t row_lengths(struct taxis_detect *d, size_t *start, size_t lo, size_t hi, int nt)
{
    const size_t n = d->n;
    size_t part = 0;
    for (size_t r = lo; r < hi; r++) {
        uint32_t sum = 0;
        for (int u = 0; u < nt; u++) {
            uint32_t *c = d->row_cnt + (size_t)u * n + r;
            const uint32_t v = *c;
            *c = sum;
            sum += v;
        }
        start[r + 1] = sum;
        part += sum;
    }
    return part;
}

/* Owners lo..hi write their links into the new rows: the owner's in its
 * own row, the mirror (i, w) in row j, each at the thread's place (cnt). */
static void write_rows(struct taxis_detect *d, const struct taxis_zone_view *z, const size_t *start,
                       size_t lo, size_t hi, uint32_t *cnt)
{
    int *restrict nj = d->next_j;
    double *restrict nw = d->next_w;
    for (size_t i = lo; i < hi; i++) {
        const size_t oc = d->own_count[i];
        if (oc == 0) continue;
        if (taxis_interrupted(d->interrupt)) /* the rows are not used then */
            break;
        const size_t off = z->nbr_start[i];
        const int *pj = d->own_j + off;
        const double *pw = d->own_w + off;
        const size_t p0 = start[i] + cnt[i];
        cnt[i] += (uint32_t)oc;
        memcpy(nj + p0, pj, oc * sizeof *nj);
        memcpy(nw + p0, pw, oc * sizeof *nw);
        for (size_t k = 0; k < oc; k++) {
            const size_t j = (size_t)pj[k], p = start[j] + cnt[j]++;
            nj[p] = (int)i;
            nw[p] = pw[k];
        }
    }
}

/* The rows just built become the links (the old ones the next build's room). */
static void swap_in_rows(struct taxis_detect *d)
{
    size_t *ts = d->link_start;
    d->link_start = d->next_start;
    d->next_start = ts;
    int *tj = d->link_j;
    d->link_j = d->next_j;
    d->next_j = tj;
    double *tw = d->link_w;
    d->link_w = d->next_w;
    d->next_w = tw;
    size_t tc = d->link_cap;
    d->link_cap = d->next_cap;
    d->next_cap = tc;
    d->nlinks = d->link_start[d->n] / 2;
}

/* Learning, docs/MODEL.md 6 (Hebb's rule, paper Algorithm 3), on unordered pairs:
 * a link whose ends are not both active or not within each other's zone
 * (or, with detection.pairs = similar, not of similar densities) is
 * removed; a remaining link gets P_ij += R; an unlinked pair in zone with
 * E_i = E_j = 1 gets P_ij = R; R = S_ij of this step. So the links after the
 * step are exactly the active pairs in zone. With learning off every link
 * weighs R (see detect.c's opening comment). Rows are rebuilt, never an
 * N x N matrix: each pair is found once by its owner, then written into
 * both rows, and each row sorted (all in parallel).
 *
 * Each thread takes a contiguous range of owners, in thread order. A
 * row's entries are laid out thread after thread, each thread's in
 * ascending owner order -- the order of one serial walk over the owners,
 * whatever the thread count. */
int taxis_detect_learn_links(struct taxis_detect *d, const struct taxis_zone_view *z)
{
    const size_t n = d->n;
    const long ln = (long)n;
    const int maxt = detect_threads();
    if (learn_scratch(d, z->nbr_start[n], maxt) != 0) return -1;
    size_t *start = d->next_start;
    int failed = 0;
#pragma omp parallel num_threads(maxt) if (ln >= TAXIS_PAR_MIN)
    {
        const int nt = omp_get_num_threads(), t = omp_get_thread_num();
        const size_t lo = n * (size_t)t / (size_t)nt, hi = n * (size_t)(t + 1) / (size_t)nt;
        uint32_t *cnt = d->row_cnt + (size_t)t * n;
        count_owned(d, z, lo, hi, cnt, d->slot + (size_t)t * n);
#pragma omp barrier
        d->part[t] = row_lengths(d, start, lo, hi, nt);
#pragma omp barrier
#pragma omp single
        {
            /* row starts: a prefix sum over the thread ranges, then within */
            const size_t sum = exclusive_prefix(d->part, nt);
            start[0] = 0;
            failed = grow_pair(&d->next_j, &d->next_w, &d->next_cap, sum) != 0;
        }
        size_t at = d->part[t];
        for (size_t r = lo; r < hi; r++) {
            at += start[r + 1];
            start[r + 1] = at;
        }
#pragma omp barrier
        if (!failed) write_rows(d, z, start, lo, hi, cnt);
    }
    if (failed) return -1;
    if (taxis_interrupted(d->interrupt)) return 1;
        /* rows ascending */
#pragma omp parallel for schedule(dynamic, 256) if (ln >= TAXIS_PAR_MIN)
    for (long i = 0; i < ln; i++)
        sort_row(d->next_j + start[i], d->next_w + start[i], start[i + 1] - start[i]);
    swap_in_rows(d);
    if (d->learning) d->learning_steps++;
    return 0;
}
