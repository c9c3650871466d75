/* detect: the Hopfield network of agents of docs/MODEL.md section 6 -- inputs,
 * states, Hebbian links, structures as connected components, and their
 * tracking from step to step.
 *
 * Readings of docs/MODEL.md section 6 taken here (the paper is ambiguous on them):
 *
 * - Zone of a pair. The input I_i sums over i's own zone (the CSR list of i).
 *   Learning works on unordered pairs "within each other's zone": with
 *   detection.zone_rule = max, |xi - xj| <= max(hi, hj), i.e. the pair is in
 *   i's list or in j's; with zone_rule = min, <= min(hi, hj), in both lists.
 * - When links form. Links are created, strengthened and removed only on
 *   learning steps, step >= learn_after, whether detection.learning is on or
 *   off; before that no link exists, so there is no structure either. This
 *   keeps the with/without learning runs comparable (paper Fig. 5): they find
 *   structures from the same step and differ only in the weights.
 * - Learning off (mu = 0). Links form and disappear by the same rules, but a
 *   link's weight is R = S_ij of the current step, not an accumulation: every
 *   link then weighs about the same, which is what the paper reports for its
 *   mu = 0 run. The counter n stays 0 and theta = lambda rho nu.
 * - Learning on (mu = 1/n). A link that survives gets P_ij += R, a new one
 *   P_ij = R, R = S_ij of this step, once per unordered pair (the paper's
 *   R/2 from each side). n counts the steps on which learning ran; the input
 *   of step t uses mu = 1/n with n the learning steps before t (mu = 0 while
 *   n = 0), and the links left by step t-1.
 * - Threshold. theta = lambda rho c + mu rho' c n with c = nu, or with
 *   threshold_count = zone c = n_i, agent i's own count of others in its zone.
 *
 * Zone lists come in any order (the search's): nothing here depends on it
 * but the rounding of the similarity sum, taken in list order, which is the
 * same for any thread count. Whether j is in zone(i) is r_ij <= h_i with
 * r_ij the search's own distance (in_zone), so no list is searched.
 *
 * Determinism: every parallel loop writes only its own agents' (or rows',
 * or components') slots, or lays shared output out by per-thread counts in
 * thread-range order; sums run in a fixed order (list order, or ascending
 * link index); link rows are sorted; components come from a union-find
 * whose roots are always the smallest member. Results are bit-identical
 * for any number of threads.
 */
#include "taxis/detect.h"
#include "taxis/scene.h"

#include <math.h>
#include <omp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "interrupt.h"
#include "isa.h"
#include "util.h"

/* Below this many agents a loop runs on one thread: fork/join would cost
 * more than the work. Results are the same either way. */
#define TAXIS_DETECT_PAR_MIN 2048
/* Threads a detection loop runs on at most (more are not asked for). */
#define TAXIS_DETECT_MAX_THREADS 256

/* End of agent i's zone list in the view's CSR (see taxis_zone_view). */
static inline size_t zone_end(const struct taxis_zone_view *z, size_t i)
{
    return z->nbr_end ? z->nbr_end[i] : z->nbr_start[i + 1];
}

struct taxis_detect {
    /* parameters, copied from the scene */
    size_t n;
    int learning;                       /* detection.learning */
    long learn_after;                   /* detection.learn_after */
    double lambda, rho, rho_prime;      /* lambda, rho, rho' */
    int nu;                             /* agents.neighbours */
    enum taxis_threshold_count threshold_count;
    enum taxis_zone_rule zone_rule;
    int patches;                        /* P, for the occupied-cell area */
    void (*sort_ids)(int *v, size_t m, int *tmp);   /* built for the instruction set (isa.h) */
    double h_low;                       /* the smallest h_i of this update */
    const atomic_int *interrupt;        /* polled by the update (sim.h); NULL: none */

    /* network state */
    long learning_steps;                /* n: steps on which Hebbian learning ran */
    double mu, theta, umax;             /* of the last update */
    int *state;                         /* E_i */
    double *input;                      /* I_i */
    double *theta_i;                    /* theta of agent i (threshold_count = zone) */
    size_t active;

    /* links: symmetric CSR (each link in both rows), rows ascending */
    size_t part[TAXIS_DETECT_MAX_THREADS];  /* per-thread partial sums */
    size_t *link_start;
    int *link_j;
    double *link_w;
    size_t link_cap;
    size_t *next_start;                 /* the links being built, swapped in */
    int *next_j;
    double *next_w;
    size_t next_cap;
    size_t nlinks;                      /* unordered */

    /* scratch of the learning rule */
    int *own_j;                         /* links owned by i, at i's zone-list offset */
    double *own_w;
    size_t own_cap;
    size_t *own_count;
    uint32_t *row_cnt;                  /* per thread, n: link entries per row */
    int *slot;                          /* per thread, n: -1, or a link's offset in a row */
    size_t slot_cap;
    size_t row_cnt_cap;

    /* scratch of the structures */
    int *parent;                        /* union-find */
    int *comp;                          /* component of agent i, -1 if unlinked */
    size_t *comp_start;                 /* members of c: member[comp_start[c] .. [c+1]) */
    int *member;
    double *trig;                       /* cos, sin of x and y, periodic centroid */
    uint32_t *patch_stamp;              /* P x P per thread */
    uint32_t *stamp;                    /* per thread */
    int stamp_threads;

    /* structures and tracking */
    struct taxis_structure *st;         /* this update, ordered by id */
    size_t nst;
    int *structure_of;
    int *comp_id;                       /* id given to component c */
    int *comp_continued;                /* c kept a previous id */
    int *best_prev, *best_count;        /* per component: prev index sharing most */
    int *tally, *touched;               /* per previous structure */
    int *claim;                         /* component that keeps prev p's id */
    int *pbest_comp, *pbest_count;      /* per prev: component holding most of it */
    struct taxis_structure *prev;       /* previous update, ordered by id */
    size_t nprev;
    int *prev_sidx;                     /* index into prev of agent i, or -1 */
    int *rank;                          /* sorted position of component c */
    struct taxis_event *ev;
    size_t nev;
    int next_id;
};

static void (*const sort_ids_by_isa[TAXIS_ISA_COUNT])(int *, size_t, int *);  /* below */

/* ---------------------------------------------------------------------- */

static void *xcalloc(size_t count, size_t size)
{
    return calloc(count ? count : 1, size);
}

static const double PI = 3.14159265358979323846;

/* Grows the parallel arrays *j and *w, which share the capacity *cap, to
 * hold need entries. Returns 0, or -1 out of memory (*cap then still fits
 * both). */
static int grow_pair(int **j, double **w, size_t *cap, size_t need)
{
    size_t cj = *cap, cw = *cap;
    int rc = taxis_grow((void **)j, &cj, need, sizeof **j);
    if (rc == 0) rc = taxis_grow((void **)w, &cw, need, sizeof **w);
    *cap = cj < cw ? cj : cw;
    return rc;
}

struct taxis_detect *taxis_detect_create(const struct taxis_scene *s, size_t n, char *err, size_t errlen)
{
    if (s->patches < 1 || !(s->half_width > 0) || s->neighbours < 0 || n > (size_t)INT32_MAX) {
        if (err && errlen)
            snprintf(err, errlen, "detect: invalid parameters (signal.patches = %d, domain.half_width = %g, "
                     "agents.neighbours = %d, %zu agents)", s->patches, s->half_width, s->neighbours, n);
        return NULL;
    }
    struct taxis_detect *d = calloc(1, sizeof *d);
    if (!d)
        goto oom;
    d->n = n;
    d->learning = s->learning;
    d->learn_after = s->learn_after;
    d->lambda = s->lambda;
    d->rho = s->rho;
    d->rho_prime = s->rho_prime;
    d->nu = s->neighbours;
    d->threshold_count = s->threshold_count;
    d->zone_rule = s->zone_rule;
    d->patches = s->patches;
    d->sort_ids = sort_ids_by_isa[taxis_isa()];

    size_t half = n / 2 + 1;            /* a structure has >= 2 members */
    d->state = xcalloc(n, sizeof *d->state);
    d->input = xcalloc(n, sizeof *d->input);
    d->theta_i = xcalloc(n, sizeof *d->theta_i);
    d->link_start = xcalloc(n + 1, sizeof *d->link_start);
    d->next_start = xcalloc(n + 1, sizeof *d->next_start);
    d->own_count = xcalloc(n, sizeof *d->own_count);
    d->parent = xcalloc(n, sizeof *d->parent);
    d->comp = xcalloc(n, sizeof *d->comp);
    d->comp_start = xcalloc(half + 1, sizeof *d->comp_start);
    d->member = xcalloc(n, sizeof *d->member);
    d->trig = xcalloc(4 * n, sizeof *d->trig);
    d->stamp_threads = omp_get_max_threads();
    d->patch_stamp = xcalloc((size_t)d->stamp_threads * (size_t)s->patches * (size_t)s->patches,
                             sizeof *d->patch_stamp);
    d->stamp = xcalloc((size_t)d->stamp_threads, sizeof *d->stamp);
    d->st = xcalloc(half, sizeof *d->st);
    d->structure_of = xcalloc(n, sizeof *d->structure_of);
    d->comp_id = xcalloc(half, sizeof *d->comp_id);
    d->comp_continued = xcalloc(half, sizeof *d->comp_continued);
    d->best_prev = xcalloc(half, sizeof *d->best_prev);
    d->best_count = xcalloc(half, sizeof *d->best_count);
    d->tally = xcalloc(half, sizeof *d->tally);
    d->touched = xcalloc(half, sizeof *d->touched);
    d->claim = xcalloc(half, sizeof *d->claim);
    d->pbest_comp = xcalloc(half, sizeof *d->pbest_comp);
    d->pbest_count = xcalloc(half, sizeof *d->pbest_count);
    d->prev = xcalloc(half, sizeof *d->prev);
    d->prev_sidx = xcalloc(n, sizeof *d->prev_sidx);
    d->rank = xcalloc(half, sizeof *d->rank);
    d->ev = xcalloc(2 * half, sizeof *d->ev);
    if (!d->state || !d->input || !d->theta_i || !d->link_start || !d->next_start || !d->own_count ||
        !d->parent || !d->comp || !d->comp_start || !d->member ||
        !d->trig || !d->patch_stamp || !d->stamp || !d->st ||
        !d->structure_of || !d->comp_id || !d->comp_continued || !d->best_prev || !d->best_count ||
        !d->tally || !d->touched || !d->claim || !d->pbest_comp || !d->pbest_count || !d->prev ||
        !d->prev_sidx || !d->rank || !d->ev)
        goto oom;
    for (size_t i = 0; i < n; i++) {
        d->structure_of[i] = -1;
        d->prev_sidx[i] = -1;
    }
    d->theta = taxis_detect_threshold(d->lambda, d->rho, d->rho_prime, 0.0, d->nu, 0);
    return d;
oom:
    taxis_detect_free(d);
    if (err && errlen)
        snprintf(err, errlen, "detect: out of memory for %zu agents", n);
    return NULL;
}

void taxis_detect_set_interrupt(struct taxis_detect *d, const atomic_int *flag)
{
    d->interrupt = flag;
}

void taxis_detect_free(struct taxis_detect *d)
{
    if (!d)
        return;
    free(d->state); free(d->input); free(d->theta_i);
    free(d->link_start); free(d->link_j); free(d->link_w);
    free(d->next_start); free(d->next_j); free(d->next_w);
    free(d->own_j); free(d->own_w); free(d->own_count); free(d->row_cnt); free(d->slot);
    free(d->parent); free(d->comp); free(d->comp_start); free(d->member); free(d->trig);
    free(d->patch_stamp); free(d->stamp);
    free(d->st); free(d->structure_of); free(d->comp_id); free(d->comp_continued);
    free(d->best_prev); free(d->best_count); free(d->tally); free(d->touched); free(d->claim);
    free(d->pbest_comp); free(d->pbest_count); free(d->prev); free(d->prev_sidx); free(d->rank);
    free(d->ev);
    free(d);
}

/* ---------------------------------------------------------------------- */

/* Whether |x_i - x_j| <= h, with |x_i - x_j| to the bit as the zone search
 * computes it (neighbours.c: (x_i - x_j) less the image shift, the minimum
 * image on a torus; the shift is the one the search picks for every pair
 * within its radius; the same from either end, since (x_j - x_i) - (-s) is
 * exactly -((x_i - x_j) - s)), and so j is in zone(i) exactly when this
 * holds with h = h_i. Mostly without the root: where the squared distance
 * is below h^2 (1 - 1e-12) the root is below h, above h^2 (1 + 1e-12) it is
 * above, whatever their roundings (a few 1e-16); the root is taken only
 * between, or where h^2 is far from 1 (its rounding, subnormal or
 * infinite, would not be a few 1e-16 then). */
static inline int image_within(double dx, double dy, double a, int periodic, double h)
{
    if (periodic) {
        const double L = 2.0 * a;
        dx = dx - (dx > a ? L : dx < -a ? -L : 0.0);
        dy = dy - (dy > a ? L : dy < -a ? -L : 0.0);
    }
    const double d2 = dx * dx + dy * dy, h2 = h * h;
    if (h2 >= 0x1p-900 && h2 <= 0x1p900) {
        if (d2 <= h2 * (1.0 - 1e-12)) return 1;
        if (d2 >= h2 * (1.0 + 1e-12)) return 0;
    }
    return sqrt(d2) <= h;
}

/* j in zone(i), as the search found it (see image_within) */
static inline int in_zone(const struct taxis_zone_view *z, int i, int j)
{
    return image_within(z->x[i] - z->x[j], z->y[i] - z->y[j], z->half_width, z->periodic, z->h[i]);
}

/* Position of j in the ascending link row [b, e), or e. */
static inline size_t find_link(const int *lj, size_t b, size_t e, int j)
{
    size_t lo = b, hi = e;
    while (lo < hi) {
        const size_t mid = lo + (hi - lo) / 2;
        if (lj[mid] < j)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo < e && lj[lo] == j ? lo : e;
}

/* Instantaneous similarity, docs/MODEL.md 6 (paper eq. 4):
 * S_ij = ((u_i + u_j) / 2) / max_k u_k. Symmetric bit for bit, since
 * floating-point addition commutes; 0 if no agent has a positive density. */
static inline double similarity(double ui, double uj, double umax)
{
    return umax > 0 ? ((ui + uj) / 2) / umax : 0.0;
}

/* Input, docs/MODEL.md 6 (paper eq. 3, Algorithm 1):
 * I_i = lambda sum_{j in zone(i)} S_ij + mu sum_{j in zone(i), linked} P_ij,
 * with the links left by the previous step. The similarity sum is taken as
 * (n_i u_i + sum_j u_j) / 2 / max u, one division per agent instead of one
 * per pair (equal to the sum of S_ij up to rounding). The linked sum walks
 * i's link row (short, ascending j) and keeps the links whose other end is
 * in this step's zone(i). */
static void zone_input(struct taxis_detect *d, const struct taxis_zone_view *z)
{
    const long n = (long)d->n;
    const double umax = d->umax, lambda = d->lambda, mu = d->mu;
    const size_t *ls = d->link_start;
    const int *lj = d->link_j;
    const double *lw = d->link_w;
#pragma omp parallel for schedule(static) if (n >= TAXIS_DETECT_PAR_MIN)
    for (long i = 0; i < n; i++) {
        if (taxis_interrupted(d->interrupt)) continue;   /* a zone may hold every agent */
        const size_t b = z->nbr_start[i], e = zone_end(z, i);
        double sum_u = 0, sum_p = 0;
        for (size_t k = b; k < e; k++)
            sum_u += z->u[z->nbr[k]];
        if (mu != 0)
            for (size_t l = ls[i]; l < ls[i + 1]; l++)
                if (in_zone(z, (int)i, lj[l]))
                    sum_p += lw[l];
        const double sum_s = umax > 0 ? (((double)(e - b) * z->u[i] + sum_u) / 2) / umax : 0.0;
        d->input[i] = lambda * sum_s + mu * sum_p;
    }
}

/* Threshold, docs/MODEL.md 6 (paper eq. 6): theta = lambda rho c + mu rho' c n,
 * c = nu, or c = n_i (others in i's zone) with threshold_count = zone.
 * For mu = 1/n this is c (lambda rho + rho'); for mu = 0, lambda rho c. */
double taxis_detect_threshold(double lambda, double rho, double rho_prime, double mu, double count,
                              long n)
{
    return lambda * rho * count + mu * rho_prime * count * (double)n;
}

double taxis_detect_learning_rate(int learning, long n)
{
    return learning && n > 0 ? 1.0 / (double)n : 0.0;
}

static double threshold(const struct taxis_detect *d, double count)
{
    return taxis_detect_threshold(d->lambda, d->rho, d->rho_prime, d->mu, count, d->learning_steps);
}

static void thresholds(struct taxis_detect *d, const struct taxis_zone_view *z)
{
    d->theta = threshold(d, (double)d->nu);
    const long n = (long)d->n;
    if (d->threshold_count == TAXIS_THRESHOLD_ZONE) {
#pragma omp parallel for schedule(static) if (n >= TAXIS_DETECT_PAR_MIN)
        for (long i = 0; i < n; i++)
            d->theta_i[i] = threshold(d, (double)(zone_end(z, i) - z->nbr_start[i]));
    } else {
        for (long i = 0; i < n; i++)
            d->theta_i[i] = d->theta;
    }
}

/* State update, docs/MODEL.md 6 (paper Algorithm 2), synchronous: all inputs are
 * computed before any state changes, E_i = [I_i > theta]. */
static void update_states(struct taxis_detect *d)
{
    const long n = (long)d->n;
    long active = 0;
#pragma omp parallel for schedule(static) reduction(+:active) if (n >= TAXIS_DETECT_PAR_MIN)
    for (long i = 0; i < n; i++) {
        d->state[i] = d->input[i] > d->theta_i[i];
        active += d->state[i];
    }
    d->active = (size_t)active;
}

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
    if (m < 2)
        return;
    if (m > RANK_MAX) {
        unsigned max = 0;
        for (size_t c = 0; c < m; c++)
            max |= (unsigned)v[c];
        int *src = v, *dst = tmp;
        for (int shift = 0; shift < 32 && (max >> shift); shift += 8) {
            size_t cnt[257] = { 0 };
            for (size_t c = 0; c < m; c++)
                cnt[(((unsigned)src[c] >> shift) & 255u) + 1]++;
            for (int b = 0; b < 256; b++)
                cnt[b + 1] += cnt[b];
            for (size_t c = 0; c < m; c++)
                dst[cnt[((unsigned)src[c] >> shift) & 255u]++] = src[c];
            int *t = src; src = dst; dst = t;
        }
        if (src != v)
            memcpy(v, src, m * sizeof *v);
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
        for (size_t c = 0; c < width; c++)
            rank[c] += x < key[c];
    }
    for (size_t c = 0; c < m; c++)
        v[rank[c]] = key[c];
}

static void sort_ids_plain(int *v, size_t m, int *tmp)
{
    sort_ids(v, m, tmp);
}

#if TAXIS_X86
__attribute__((target("avx2")))
static void sort_ids_avx2(int *v, size_t m, int *tmp)
{
    sort_ids(v, m, tmp);
}
#endif

/* sort_ids for each instruction set (the same order for each, isa.h). */
static void (*const sort_ids_by_isa[TAXIS_ISA_COUNT])(int *, size_t, int *) = {
    [TAXIS_ISA_PLAIN] = sort_ids_plain,
#if TAXIS_X86
    [TAXIS_ISA_AVX2] = sort_ids_avx2,
    [TAXIS_ISA_AVX512] = sort_ids_avx2,
#else
    [TAXIS_ISA_AVX2] = sort_ids_plain,
    [TAXIS_ISA_AVX512] = sort_ids_plain,
#endif
};

/* The links owned by active agent i after learning: every unordered pair
 * within each other's zone is seen from exactly one end, its owner i, with
 * j in zone(i) and E_j = 1. zone_rule max (j in zone(i) or i in zone(j)):
 * i owns it if j > i or i is not in zone(j); zone_rule min (both): i owns it
 * if j > i and i is in zone(j). Writes j and the new weight, ascending j;
 * returns the count. */
static size_t owned_links(const struct taxis_detect *d, const struct taxis_zone_view *z, size_t i,
                          int *out_j, double *out_w, int *restrict slot)
{
    const int ii = (int)i, max_rule = d->zone_rule != TAXIS_ZONE_MIN;
    const double hi = z->h[i];
    /* the owned ends first, without a branch: which pairs i owns is a coin
     * toss per neighbour (j > i, h_j >= h_i), so every test is computed and
     * the list compacted by moving its end */
    const double *restrict x = z->x, *restrict y = z->y, *restrict h = z->h;
    const int *restrict nbr = z->nbr, *restrict state = d->state;
    const double xi = x[i], yi = y[i], a = z->half_width;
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
            m += (size_t)(state[j] & (j > ii));
        }
    } else {
        for (size_t k = z->nbr_start[i]; k < e; k++) {
            const int j = nbr[k];
            const double hj = h[j];
            /* i in zone(j) (in_zone(z, j, i)) */
            const int mutual = (hj >= hi) || image_within(xi - x[j], yi - y[j], a, periodic, hj);
            const int own = max_rule ? (j > ii) | !mutual : (j > ii) & mutual;
            out_j[m] = j;
            m += (size_t)(state[j] & own);
        }
    }
    /* ascending j (out_w, not yet written, lends its room as scratch), so
     * that the rows come out nearly sorted */
    d->sort_ids(out_j, m, (int *)(void *)out_w);
    /* their weights: R = S_ij, plus the old P_ij if linked (P_ij += R). A
     * short old row is merged with the ascending j (cheaper than scanning
     * it whole for each); a
     * long one is first spread into slot (the thread's n entries, all -1
     * between calls: offset in the row by j), then cleared */
    const double ui = z->u[i], umax = d->umax;
    const size_t lb = d->link_start[i], le = d->link_start[i + 1];
    const int *restrict lj = d->link_j;
    const double *restrict lw = d->link_w;
    const int learning = d->learning, scan = le - lb <= 16;
    if (learning && !scan)
        for (size_t l = lb; l < le; l++)
            slot[lj[l]] = (int)(l - lb);
    size_t walk = lb;                     /* the merge's place in a short row */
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
        const double r = similarity(ui, z->u[j], umax);
        out_w[k] = at < le ? lw[at] + r : r;
    }
    if (learning && !scan)
        for (size_t l = lb; l < le; l++)
            slot[lj[l]] = -1;
    return m;
}

/* A link row in ascending j, by insertion: rows come out of learn_links
 * nearly sorted (each owner's links ascending, owners ascending), only the
 * one-sided pairs out of place. */
static void sort_row(int *rj, double *rw, size_t len)
{
    for (size_t a = 1; a < len; a++) {
        const int vj = rj[a];
        if (rj[a - 1] < vj)
            continue;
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

/* v[0..n) replaced by its exclusive prefix sums; returns the total. */
static size_t exclusive_prefix(size_t *v, int n)
{
    size_t sum = 0;
    for (int u = 0; u < n; u++) {
        const size_t x = v[u];
        v[u] = sum;
        sum += x;
    }
    return sum;
}

/* Learning, docs/MODEL.md 6 (Hebb's rule, paper Algorithm 3), on unordered pairs:
 * a link whose ends are not both active or not within each other's zone is
 * removed; a remaining link gets P_ij += R; an unlinked pair in zone with
 * E_i = E_j = 1 gets P_ij = R; R = S_ij of this step. So the links after the
 * step are exactly the active pairs in zone. With learning off every link
 * weighs R (see the file comment). Rows are rebuilt, never an N x N matrix:
 * each pair is found once by its owner, then written into both rows, and
 * each row sorted (all in parallel). 0, -1 out of memory, 1 interrupted. */
static int learn_links(struct taxis_detect *d, const struct taxis_zone_view *z)
{
    const size_t n = d->n;
    const size_t nnz = z->nbr_start[n];
    if (grow_pair(&d->own_j, &d->own_w, &d->own_cap, nnz) != 0)
        return -1;

    /* Each thread takes a contiguous range of owners, in thread order. It
     * finds each owner's pairs (at the owner's offset in the zone lists)
     * and counts, per row, the entries it will write: the owner's own
     * links in row i, (i, w) in row j. A row's entries are then laid out
     * thread after thread, each thread's in ascending owner order -- the
     * order of one serial walk over the owners, whatever the thread count. */
    const long ln = (long)n;
    const int maxt = omp_get_max_threads() < TAXIS_DETECT_MAX_THREADS ? omp_get_max_threads()
                                                                     : TAXIS_DETECT_MAX_THREADS;
    if (taxis_grow((void **)&d->row_cnt, &d->row_cnt_cap, (size_t)maxt * n, sizeof *d->row_cnt) != 0)
        return -1;
    if (d->slot_cap < (size_t)maxt * n) {
        size_t cap = d->slot_cap;
        if (taxis_grow((void **)&d->slot, &cap, (size_t)maxt * n, sizeof *d->slot) != 0)
            return -1;
        for (size_t k = 0; k < cap; k++)
            d->slot[k] = -1;
        d->slot_cap = cap;
    }
    size_t *start = d->next_start;
    int failed = 0;
#pragma omp parallel num_threads(maxt) if (ln >= TAXIS_DETECT_PAR_MIN)
    {
        const int nt = omp_get_num_threads(), t = omp_get_thread_num();
        const size_t lo = n * (size_t)t / (size_t)nt, hi = n * (size_t)(t + 1) / (size_t)nt;
        uint32_t *cnt = d->row_cnt + (size_t)t * n;
        int *slot = d->slot + (size_t)t * n;
        memset(cnt, 0, n * sizeof *cnt);
        for (size_t i = lo; i < hi; i++) {
            /* a poll an owner (a zone may hold every agent); the owners
             * left own nothing, so what follows stays in bounds */
            if (taxis_interrupted(d->interrupt)) {
                for (; i < hi; i++) d->own_count[i] = 0;
                break;
            }
            const size_t off = z->nbr_start[i];
            const size_t oc = d->state[i] ? owned_links(d, z, i, d->own_j + off, d->own_w + off, slot) : 0;
            d->own_count[i] = oc;
            cnt[i] += (uint32_t)oc;
            const int *pj = d->own_j + off;
            for (size_t k = 0; k < oc; k++)
                cnt[pj[k]]++;
        }
#pragma omp barrier
        /* rows lo..hi: their lengths, and each thread's offset in them */
        for (size_t r = lo; r < hi; r++) {
            uint32_t sum = 0;
            for (int u = 0; u < nt; u++) {
                uint32_t *c = d->row_cnt + (size_t)u * n + r;
                const uint32_t v = *c;
                *c = sum;
                sum += v;
            }
            start[r + 1] = sum;
        }
        /* row starts: a prefix sum over the thread ranges, then within */
        size_t part = 0;
        for (size_t r = lo; r < hi; r++)
            part += start[r + 1];
        d->part[t] = part;
#pragma omp barrier
#pragma omp single
        {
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
        if (!failed) {
            int *restrict nj = d->next_j;
            double *restrict nw = d->next_w;
            for (size_t i = lo; i < hi; i++) {
                const size_t oc = d->own_count[i];
                if (oc == 0)
                    continue;
                if (taxis_interrupted(d->interrupt))   /* the rows are not used then */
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
    }
    if (failed)
        return -1;
    if (taxis_interrupted(d->interrupt))
        return 1;
    const size_t total = start[n];
    /* rows ascending */
#pragma omp parallel for schedule(dynamic, 256) if (ln >= TAXIS_DETECT_PAR_MIN)
    for (long i = 0; i < ln; i++)
        sort_row(d->next_j + start[i], d->next_w + start[i], start[i + 1] - start[i]);

    /* swap the new rows in */
    size_t *ts = d->link_start; d->link_start = d->next_start; d->next_start = ts;
    int *tj = d->link_j; d->link_j = d->next_j; d->next_j = tj;
    double *tw = d->link_w; d->link_w = d->next_w; d->next_w = tw;
    size_t tc = d->link_cap; d->link_cap = d->next_cap; d->next_cap = tc;
    d->nlinks = total / 2;
    if (d->learning)
        d->learning_steps++;
    return 0;
}

/* ---------------------------------------------------------------------- */

/* Union-find shared by the threads: parent[i] <= i always (a root is only
 * ever hung under a smaller one, by compare-and-swap), so a tree's root is
 * its smallest member and the final forest -- the components -- does not
 * depend on the order of the unions. Path halving only ever points a
 * non-root at an ancestor, so racing halvings are harmless. */
static int uf_find(int *parent, int i)
{
    for (;;) {
        int p = __atomic_load_n(&parent[i], __ATOMIC_RELAXED);
        if (p == i)
            return i;
        int gp = __atomic_load_n(&parent[p], __ATOMIC_RELAXED);
        if (gp != p)
            __atomic_compare_exchange_n(&parent[i], &p, gp, 0, __ATOMIC_RELAXED, __ATOMIC_RELAXED);
        i = gp;
    }
}

static void uf_union(int *parent, int a, int b)
{
    for (;;) {
        a = uf_find(parent, a);
        b = uf_find(parent, b);
        if (a == b)
            return;
        if (a > b) {
            const int t = a;
            a = b;
            b = t;
        }
        int root = b;                   /* hang b under a, if b is still a root */
        if (__atomic_compare_exchange_n(&parent[b], &root, a, 0, __ATOMIC_RELAXED, __ATOMIC_RELAXED))
            return;
    }
}

/* Structures, docs/MODEL.md 6: connected components of the link graph (agents
 * with at least one link, so two or more members), numbered by their
 * smallest member; members grouped by component in ascending order. Returns
 * the count, or (size_t)-1 out of memory. */
static size_t link_components(struct taxis_detect *d)
{
    const size_t n = d->n;
    const long ln = (long)n;
    const int maxt = omp_get_max_threads() < TAXIS_DETECT_MAX_THREADS ? omp_get_max_threads()
                                                                     : TAXIS_DETECT_MAX_THREADS;
    const size_t *ls = d->link_start;
    size_t ncomp = 0;
    if (taxis_grow((void **)&d->row_cnt, &d->row_cnt_cap, (size_t)maxt * n, sizeof *d->row_cnt) != 0)
        return (size_t)-1;
#pragma omp parallel num_threads(maxt) if (ln >= TAXIS_DETECT_PAR_MIN)
    {
        const int nt = omp_get_num_threads(), t = omp_get_thread_num();
        const size_t lo = n * (size_t)t / (size_t)nt, hi = n * (size_t)(t + 1) / (size_t)nt;
        for (size_t i = lo; i < hi; i++)
            d->parent[i] = (int)i;
#pragma omp barrier
#pragma omp for schedule(dynamic, 1024)
        for (long i = 0; i < ln; i++)
            for (size_t l = ls[i]; l < ls[i + 1]; l++) {
                const int j = d->link_j[l];
                if (j > (int)i)
                    uf_union(d->parent, (int)i, j);
            }
        /* (the loop's barrier orders the unions before the finds) every
         * linked agent straight to its root, and the roots of this range
         * counted: components are numbered in order of their root, their
         * smallest member */
        size_t roots = 0;
        for (size_t i = lo; i < hi; i++)
            if (ls[i] < ls[i + 1]) {
                const int r = uf_find(d->parent, (int)i);
                __atomic_store_n(&d->parent[i], r, __ATOMIC_RELAXED);
                roots += (size_t)r == i;
            }
        d->part[t] = roots;
#pragma omp barrier
#pragma omp single
        ncomp = exclusive_prefix(d->part, nt);
        size_t c = d->part[t];
        for (size_t i = lo; i < hi; i++)
            d->comp[i] = ls[i] == ls[i + 1] ? -1 : (size_t)d->parent[i] == i ? (int)c++ : -2;
#pragma omp barrier
        /* members: counted per thread range and component, laid out
         * component by component, thread ranges in order within one, so
         * each component's members ascend */
        uint32_t *cnt = d->row_cnt + (size_t)t * n;
        memset(cnt, 0, ncomp * sizeof *cnt);
        for (size_t i = lo; i < hi; i++) {
            if (d->comp[i] == -2)
                d->comp[i] = d->comp[d->parent[i]];   /* a root, smaller, labelled */
            if (d->comp[i] >= 0)
                cnt[d->comp[i]]++;
        }
#pragma omp barrier
#pragma omp for schedule(static)
        for (long lc = 0; lc < (long)ncomp; lc++) {
            size_t sum = 0;
            for (int u = 0; u < nt; u++) {
                uint32_t *cu = d->row_cnt + (size_t)u * n + lc;
                const uint32_t v = *cu;
                *cu = (uint32_t)sum;
                sum += v;
            }
            d->comp_start[lc + 1] = sum;
        }
#pragma omp single
        {
            d->comp_start[0] = 0;
            for (size_t k = 0; k < ncomp; k++)
                d->comp_start[k + 1] += d->comp_start[k];
        }
        for (size_t i = lo; i < hi; i++)
            if (d->comp[i] >= 0) {
                const size_t k = (size_t)d->comp[i];
                d->member[d->comp_start[k] + cnt[k]++] = (int)i;
            }
    }
    return ncomp;
}

/* Circular mean on [-a, a): the centroid of a periodic axis, inside the
 * structure even when it straddles the edge, wrapped into the domain. */
static double circular_mean(double sc, double ss, double a)
{
    double phi = atan2(ss, sc);
    if (phi < 0)
        phi += 2 * PI;
    double x = -a + a * phi / PI;
    return x >= a ? x - 2 * a : x;
}

/* The reified structure of each component: members, centroid, occupied-cell
 * area (distinct patches times Delta^2, Delta = 2a/P), link weights. */
static void structure_stats(struct taxis_detect *d, const struct taxis_zone_view *z, size_t ncomp, long step)
{
    const double a = z->half_width;
    const int P = d->patches;
    const double delta = 2 * a / P;
    const long n = (long)d->n;
    if (z->periodic) {
        const double k = PI / a;
#pragma omp parallel for schedule(static) if (n >= TAXIS_DETECT_PAR_MIN)
        for (long i = 0; i < n; i++)
            if (d->comp[i] >= 0) {
                d->trig[4 * i + 0] = cos((z->x[i] + a) * k);
                d->trig[4 * i + 1] = sin((z->x[i] + a) * k);
                d->trig[4 * i + 2] = cos((z->y[i] + a) * k);
                d->trig[4 * i + 3] = sin((z->y[i] + a) * k);
            }
    }
    /* each component on its own (in parallel): its link weights summed over
     * its members in ascending order and their links in ascending order,
     * the order of one walk over all links; occupied cells stamped in the
     * thread's own patch array */
    const size_t PP = (size_t)P * (size_t)P;
#pragma omp parallel num_threads(d->stamp_threads) if (n >= TAXIS_DETECT_PAR_MIN)
    {
        const int t = omp_get_thread_num();
        uint32_t *stamps = d->patch_stamp + (size_t)t * PP;
#pragma omp for schedule(dynamic, 4)
        for (long lc = 0; lc < (long)ncomp; lc++) {
            const size_t c = (size_t)lc;
            struct taxis_structure *s = &d->st[c];
            const size_t b = d->comp_start[c], e = d->comp_start[c + 1];
            double wsum = 0, wmax = 0;
            size_t nlinks = 0;
            double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
            size_t cells = 0;
            if (++d->stamp[t] == 0) {   /* wrapped: forget every stamp */
                memset(stamps, 0, PP * sizeof *stamps);
                d->stamp[t] = 1;
            }
            const uint32_t stamp = d->stamp[t];
            for (size_t k = b; k < e; k++) {
                const int i = d->member[k];
                for (size_t l = d->link_start[i]; l < d->link_start[i + 1]; l++)
                    if (d->link_j[l] > i) {
                        const double w = d->link_w[l];
                        wsum += w;
                        if (w > wmax)
                            wmax = w;
                        nlinks++;
                    }
                if (z->periodic) {
                    s0 += d->trig[4 * (size_t)i + 0];
                    s1 += d->trig[4 * (size_t)i + 1];
                    s2 += d->trig[4 * (size_t)i + 2];
                    s3 += d->trig[4 * (size_t)i + 3];
                } else {
                    s0 += z->x[i];
                    s2 += z->y[i];
                }
                long px = (long)floor((z->x[i] + a) / delta), py = (long)floor((z->y[i] + a) / delta);
                px = px < 0 ? 0 : px >= P ? P - 1 : px;
                py = py < 0 ? 0 : py >= P ? P - 1 : py;
                uint32_t *cell = &stamps[(size_t)py * (size_t)P + (size_t)px];
                if (*cell != stamp) {
                    *cell = stamp;
                    cells++;
                }
            }
            const double m = (double)(e - b);
            s->members = (int)(e - b);
            s->cx = z->periodic ? circular_mean(s0, s1, a) : s0 / m;
            s->cy = z->periodic ? circular_mean(s2, s3, a) : s2 / m;
            s->area = (double)cells * delta * delta;
            s->mean_weight = nlinks ? wsum / (double)nlinks : 0;
            s->max_weight = wmax;
            s->birth_step = step;
            s->id = -1;
        }
    }
}

static void add_event(struct taxis_detect *d, long step, enum taxis_event_kind kind, int id, int other)
{
    struct taxis_event *e = &d->ev[d->nev++];
    e->step = step;
    e->kind = kind;
    e->id = id;
    e->other = other;
}

static int by_id(const void *pa, const void *pb)
{
    const struct taxis_structure *a = pa, *b = pb;
    return (a->id > b->id) - (a->id < b->id);
}

/* Tracking, docs/MODEL.md 6: a structure keeps the id of the previous structure
 * with which it shares most members (ties: smaller id). When several claim
 * the same id, the one sharing more members keeps it (ties: smaller smallest
 * member), the others get fresh ids and a SPLIT. A previous structure not
 * continued whose members mostly (more than half) went into one structure
 * that kept another id is a MERGE into it; otherwise a DEATH. A structure
 * sharing no member with the previous step is a BIRTH. Events are recorded
 * BIRTH/SPLIT in order of components, then MERGE/DEATH in order of old ids. */
static void track_structures(struct taxis_detect *d, size_t ncomp, long step)
{
    const size_t nprev = d->nprev;
    for (size_t p = 0; p < nprev; p++) {
        d->tally[p] = 0;
        d->claim[p] = -1;
        d->pbest_comp[p] = -1;
        d->pbest_count[p] = 0;
    }
    for (size_t c = 0; c < ncomp; c++) {
        size_t ntouched = 0;
        for (size_t k = d->comp_start[c]; k < d->comp_start[c + 1]; k++) {
            const int p = d->prev_sidx[d->member[k]];
            if (p < 0)
                continue;
            if (d->tally[p]++ == 0)
                d->touched[ntouched++] = p;
        }
        int best = -1, best_count = 0;
        for (size_t t = 0; t < ntouched; t++) {
            const int p = d->touched[t];
            if (d->tally[p] > best_count || (d->tally[p] == best_count && p < best)) {
                best = p;
                best_count = d->tally[p];
            }
            if (d->tally[p] > d->pbest_count[p]) {   /* c ascending: ties keep the first */
                d->pbest_count[p] = d->tally[p];
                d->pbest_comp[p] = (int)c;
            }
            d->tally[p] = 0;
        }
        d->best_prev[c] = best;
        d->best_count[c] = best_count;
        if (best >= 0 && (d->claim[best] < 0 || best_count > d->best_count[d->claim[best]]))
            d->claim[best] = (int)c;
    }
    d->nev = 0;
    for (size_t c = 0; c < ncomp; c++) {
        const int b = d->best_prev[c];
        d->comp_continued[c] = b >= 0 && d->claim[b] == (int)c;
        if (d->comp_continued[c]) {
            d->comp_id[c] = d->prev[b].id;
            d->st[c].birth_step = d->prev[b].birth_step;
        } else {
            d->comp_id[c] = d->next_id++;
            add_event(d, step, b < 0 ? TAXIS_EVENT_BIRTH : TAXIS_EVENT_SPLIT, d->comp_id[c],
                      b < 0 ? -1 : d->prev[b].id);
        }
        d->st[c].id = d->comp_id[c];
    }
    for (size_t p = 0; p < nprev; p++) {
        if (d->claim[p] >= 0)
            continue;
        const int q = d->pbest_comp[p];
        if (q >= 0 && d->comp_continued[q] && 2 * d->pbest_count[p] > d->prev[p].members)
            add_event(d, step, TAXIS_EVENT_MERGE, d->comp_id[q], d->prev[p].id);
        else
            add_event(d, step, TAXIS_EVENT_DEATH, d->prev[p].id, -1);
    }

    /* order by id; remember this step as the previous one */
    qsort(d->st, ncomp, sizeof *d->st, by_id);
    /* position of component c in the sorted order: ids are unique, search */
    for (size_t c = 0; c < ncomp; c++) {
        size_t lo = 0, hi = ncomp;
        while (lo < hi) {
            size_t mid = lo + (hi - lo) / 2;
            if (d->st[mid].id < d->comp_id[c])
                lo = mid + 1;
            else
                hi = mid;
        }
        d->rank[c] = (int)lo;
    }
    memcpy(d->prev, d->st, ncomp * sizeof *d->st);
    d->nprev = d->nst = ncomp;
    for (size_t i = 0; i < d->n; i++) {
        const int c = d->comp[i];
        d->structure_of[i] = c >= 0 ? d->comp_id[c] : -1;
        d->prev_sidx[i] = c >= 0 ? d->rank[c] : -1;
    }
}

/* ---------------------------------------------------------------------- */

int taxis_detect_update(struct taxis_detect *d, const struct taxis_zone_view *z, long step)
{
    if (z->n != d->n)
        return -1;
    const long n = (long)d->n;
    double umax = 0;
    double hlow = INFINITY;
#pragma omp parallel for schedule(static) reduction(max:umax) reduction(min:hlow) if (n >= TAXIS_DETECT_PAR_MIN)
    for (long i = 0; i < n; i++) {
        if (z->u[i] > umax)
            umax = z->u[i];
        if (z->h[i] < hlow)
            hlow = z->h[i];
    }
    d->umax = umax;
    d->h_low = hlow;
    /* mu = 1/n after n learning steps, 0 before learning or with it off */
    d->mu = taxis_detect_learning_rate(d->learning, d->learning_steps);

    zone_input(d, z);
    if (taxis_interrupted(d->interrupt))
        return 1;
    thresholds(d, z);
    update_states(d);
    const int rc = step >= d->learn_after ? learn_links(d, z) : 0;
    if (rc != 0)
        return rc;
    const size_t ncomp = link_components(d);
    if (ncomp == (size_t)-1)
        return -1;
    if (taxis_interrupted(d->interrupt))
        return 1;
    structure_stats(d, z, ncomp, step);
    track_structures(d, ncomp, step);
    return 0;
}

const int *taxis_detect_states(const struct taxis_detect *d) { return d->state; }
const int *taxis_detect_structure_of(const struct taxis_detect *d) { return d->structure_of; }
size_t taxis_detect_active(const struct taxis_detect *d) { return d->active; }
double taxis_detect_theta(const struct taxis_detect *d) { return d->theta; }
double taxis_detect_input(const struct taxis_detect *d, size_t i) { return d->input[i]; }
double taxis_detect_theta_of(const struct taxis_detect *d, size_t i) { return d->theta_i[i]; }
long taxis_detect_learning_steps(const struct taxis_detect *d) { return d->learning_steps; }
double taxis_detect_mu(const struct taxis_detect *d) { return d->mu; }

size_t taxis_detect_link_count(const struct taxis_detect *d) { return d->nlinks; }

void taxis_detect_links(const struct taxis_detect *d, int *li, int *lj, double *w)
{
    size_t m = 0;
    for (size_t i = 0; i < d->n; i++)
        for (size_t l = d->link_start[i]; l < d->link_start[i + 1]; l++)
            if ((size_t)d->link_j[l] > i) {
                if (li)
                    li[m] = (int)i;
                if (lj)
                    lj[m] = d->link_j[l];
                if (w)
                    w[m] = d->link_w[l];
                m++;
            }
}

double taxis_detect_link_weight(const struct taxis_detect *d, int i, int j)
{
    if (i < 0 || j < 0 || (size_t)i >= d->n || (size_t)j >= d->n)
        return 0;
    const size_t e = d->link_start[i + 1], l = find_link(d->link_j, d->link_start[i], e, j);
    return l < e ? d->link_w[l] : 0;
}

size_t taxis_detect_structure_count(const struct taxis_detect *d) { return d->nst; }
const struct taxis_structure *taxis_detect_structures(const struct taxis_detect *d) { return d->st; }
size_t taxis_detect_event_count(const struct taxis_detect *d) { return d->nev; }
const struct taxis_event *taxis_detect_events(const struct taxis_detect *d) { return d->ev; }

const char *taxis_event_name(enum taxis_event_kind k)
{
    switch (k) {
    case TAXIS_EVENT_BIRTH: return "birth";
    case TAXIS_EVENT_DEATH: return "death";
    case TAXIS_EVENT_MERGE: return "merge";
    case TAXIS_EVENT_SPLIT: return "split";
    }
    return "unknown";
}

/* ---- checkpoint state -------------------------------------------------- */

void taxis_detect_state_view(const struct taxis_detect *d, struct taxis_detect_state *v)
{
    v->n = d->n;
    v->learning_steps = d->learning_steps;
    v->next_id = d->next_id;
    v->mu = d->mu;
    v->theta = d->theta;
    v->umax = d->umax;
    v->h_low = d->h_low;
    v->active = d->active;
    v->state = d->state;
    v->structure_of = d->structure_of;
    v->prev_sidx = d->prev_sidx;
    v->link_start = d->link_start;
    v->link_j = d->link_j;
    v->link_w = d->link_w;
    v->nlinks = d->nlinks;
    v->nst = d->nst;
    v->st = d->st;
}

/* The checks that keep a restored state from indexing out of its arrays. */
static const char *state_misfit(const struct taxis_detect *d, const struct taxis_detect_state *v)
{
    const size_t n = d->n;
    if (v->n != n)
        return "agent count differs";
    if (v->nst > n / 2 + 1)
        return "more structures than agents allow";
    if (v->link_start[0] != 0 || v->link_start[n] != 2 * v->nlinks)
        return "link rows do not hold 2 entries a link";
    for (size_t i = 0; i < n; i++) {
        if (v->link_start[i + 1] < v->link_start[i])
            return "link rows out of order";
        if (v->prev_sidx[i] < -1 || v->prev_sidx[i] >= (long)v->nst)
            return "an agent's structure index is out of range";
        if (v->state[i] != 0 && v->state[i] != 1)
            return "a state is neither 0 nor 1";
        for (size_t l = v->link_start[i]; l < v->link_start[i + 1]; l++)
            if (v->link_j[l] < 0 || (size_t)v->link_j[l] >= n ||
                (l > v->link_start[i] && v->link_j[l] <= v->link_j[l - 1]))
                return "a link row is not ascending agent indices";
    }
    for (size_t k = 1; k < v->nst; k++)
        if (v->st[k].id <= v->st[k - 1].id)
            return "structures are not ordered by id";
    return NULL;
}

int taxis_detect_state_restore(struct taxis_detect *d, const struct taxis_detect_state *v,
                               char *err, size_t errlen)
{
    const char *why = state_misfit(d, v);
    if (why) {
        snprintf(err, errlen, "detection state: %s", why);
        return -1;
    }
    const size_t n = d->n, entries = v->link_start[n];
    if (grow_pair(&d->link_j, &d->link_w, &d->link_cap, entries) != 0) {
        d->nlinks = 0;
        memset(d->link_start, 0, (n + 1) * sizeof *d->link_start);
        snprintf(err, errlen, "detection state: out of memory for %zu links", v->nlinks);
        return -1;
    }
    d->learning_steps = v->learning_steps;
    d->next_id = v->next_id;
    d->mu = v->mu;
    d->theta = v->theta;
    d->umax = v->umax;
    d->h_low = v->h_low;
    d->active = v->active;
    memcpy(d->state, v->state, n * sizeof *d->state);
    memcpy(d->structure_of, v->structure_of, n * sizeof *d->structure_of);
    memcpy(d->prev_sidx, v->prev_sidx, n * sizeof *d->prev_sidx);
    memcpy(d->link_start, v->link_start, (n + 1) * sizeof *d->link_start);
    memcpy(d->link_j, v->link_j, entries * sizeof *d->link_j);
    memcpy(d->link_w, v->link_w, entries * sizeof *d->link_w);
    d->nlinks = v->nlinks;
    /* the structures of the update saved are the previous ones of the next */
    memcpy(d->st, v->st, v->nst * sizeof *d->st);
    memcpy(d->prev, v->st, v->nst * sizeof *d->prev);
    d->nst = d->nprev = v->nst;
    d->nev = 0;
    return 0;
}
