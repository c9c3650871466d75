/* detect_impl: the state of the Hopfield network of agents, shared by the
 * detection's files (internal):
 *
 *   detect.c             the network: create, the update's order, inputs,
 *                        thresholds and states, accessors, checkpoint state
 *   detect_learn.c       Hebbian learning: the links rebuilt each learning step
 *   detect_structures.c  structures: connected components of the links, reified
 *   detect_track.c       tracking: ids kept from step to step, and the events
 *
 * The readings of docs/MODEL.md section 6 taken, and why the results are
 * the same bits for any thread count, are at the top of detect.c. */
#ifndef TAXIS_DETECT_IMPL_H
#define TAXIS_DETECT_IMPL_H

#include "detect_internal.h"

#include <math.h>
#include <omp.h>
#include <stdint.h>

#include "interrupt.h"
#include "isa.h"
#include "taxis_limits.h"
#include "util.h"

/* Threads a detection loop runs on at most (more are not asked for). */
#define TAXIS_DETECT_MAX_THREADS 256

/* End of agent i's zone list in the view's CSR (see taxis_zone_view). */
static inline size_t zone_end(const struct taxis_zone_view *z, size_t i)
{
    return z->nbr_end ? z->nbr_end[i] : z->nbr_start[i + 1];
}

struct taxis_detect {
    /* parameters, copied from struct taxis_detect_params */
    size_t n;
    int learning;                  /* detection.learning */
    long learn_after;              /* detection.learn_after */
    double lambda, rho, rho_prime; /* lambda, rho, rho' */
    int nu;                        /* agents.neighbours */
    enum taxis_threshold_count threshold_count;
    enum taxis_zone_rule zone_rule;
    enum taxis_similarity similarity;
    enum taxis_pairs pairs;
    int patches;                                  /* P, for the occupied-cell area */
    void (*sort_ids)(int *v, size_t m, int *tmp); /* built for the instruction set (isa.h) */
    double h_low;                                 /* the smallest h_i of this update */
    const atomic_int *interrupt;                  /* polled by the update (sim.h); NULL: none */

    /* network state */
    long learning_steps;    /* n: steps on which Hebbian learning ran */
    double mu, theta, umax; /* of the last update */
    int *state;             /* E_i */
    double *input;          /* I_i */
    double *theta_i;        /* theta of agent i (threshold_count = zone) */
    double *zone_max;       /* M_i, the largest u of i and zone(i) (similarity = zone) */
    size_t active;

    /* links: symmetric CSR (each link in both rows), rows ascending */
    size_t part[TAXIS_DETECT_MAX_THREADS]; /* per-thread partial sums */
    size_t *link_start;
    int *link_j;
    double *link_w;
    size_t link_cap;
    size_t *next_start; /* the links being built, swapped in */
    int *next_j;
    double *next_w;
    size_t next_cap;
    size_t nlinks; /* unordered */

    /* scratch of the learning rule */
    int *own_j; /* links owned by i, at i's zone-list offset */
    double *own_w;
    size_t own_cap;
    size_t *own_count;
    uint32_t *row_cnt; /* per thread, n: link entries per row */
    int *slot;         /* per thread, n: -1, or a link's offset in a row */
    size_t slot_cap;
    size_t row_cnt_cap;

    /* scratch of the structures */
    int *parent;        /* union-find */
    int *comp;          /* component of agent i, -1 if unlinked */
    size_t *comp_start; /* members of c: member[comp_start[c] .. [c+1]) */
    int *member;
    double *trig;          /* cos, sin of x and y, periodic centroid */
    uint32_t *patch_stamp; /* P x P per thread */
    uint32_t *stamp;       /* per thread */
    int stamp_threads;

    /* structures and tracking */
    struct taxis_structure *st; /* this update, ordered by id */
    size_t nst;
    int *structure_of;
    int *comp_id;                  /* id given to component c */
    int *comp_continued;           /* c kept a previous id */
    int *best_prev, *best_count;   /* per component: prev index sharing most */
    int *tally, *touched;          /* per previous structure */
    int *claim;                    /* component that keeps prev p's id */
    int *pbest_comp, *pbest_count; /* per prev: component holding most of it */
    struct taxis_structure *prev;  /* previous update, ordered by id */
    size_t nprev;
    int *prev_sidx; /* index into prev of agent i, or -1 */
    int *rank;      /* sorted position of component c */
    struct taxis_event *ev;
    size_t nev;
    int next_id;
};

/* Threads a detection loop asks for. */
static inline int detect_threads(void)
{
    return omp_get_max_threads() < TAXIS_DETECT_MAX_THREADS ? omp_get_max_threads()
                                                            : TAXIS_DETECT_MAX_THREADS;
}

/* Grows the parallel arrays *j and *w, which share the capacity *cap, to
 * hold need entries. Returns 0, or -1 out of memory (*cap then still fits
 * both). */
static inline int grow_pair(int **j, double **w, size_t *cap, size_t need)
{
    size_t cj = *cap, cw = *cap;
    int rc = taxis_grow((void **)j, &cj, need, sizeof **j);
    if (rc == 0) rc = taxis_grow((void **)w, &cw, need, sizeof **w);
    *cap = cj < cw ? cj : cw;
    return rc;
}

/* Whether |x_i - x_j| <= h, with |x_i - x_j| to the bit as the zone search
 * computes it (neighbours_zone.c: (x_i - x_j) less the image shift, the minimum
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

/* Instantaneous similarity, docs/MODEL.md 6 (paper eq. 4):
 * S_ij = ((u_i + u_j) / 2) / max_k u_k. Symmetric bit for bit, since
 * floating-point addition commutes; 0 if no agent has a positive density. */
static inline double similarity(double ui, double uj, double umax)
{
    return umax > 0 ? ((ui + uj) / 2) / umax : 0.0;
}

/* The denominator of a link's rate R: max_k u_k, or with similarity = zone
 * max(M_i, M_j), the same from either end (docs/MODEL.md 6). */
static inline double pair_max(const struct taxis_detect *d, int i, int j)
{
    if (d->similarity != TAXIS_SIMILARITY_ZONE) return d->umax;
    const double mi = d->zone_max[i], mj = d->zone_max[j];
    return mi > mj ? mi : mj;
}

/* Whether two densities are similar (detection.pairs = similar):
 * |u_i - u_j| <= rho max(u_i, u_j); symmetric bit for bit. */
static inline int similar_densities(double ui, double uj, double rho)
{
    return fabs(ui - uj) <= rho * (ui > uj ? ui : uj);
}

/* v[0..n) replaced by its exclusive prefix sums; returns the total. */
static inline size_t exclusive_prefix(size_t *v, int n)
{
    size_t sum = 0;
    for (int u = 0; u < n; u++) {
        const size_t x = v[u];
        v[u] = sum;
        sum += x;
    }
    return sum;
}

/* detect_learn.c: sort_ids built for each instruction set (the same order
 * for each, isa.h); learning (docs/MODEL.md 6), -1 out of memory, 1
 * interrupted. */
extern void (*const taxis_detect_sort_ids_by_isa[TAXIS_ISA_COUNT])(int *, size_t, int *);
int taxis_detect_learn_links(struct taxis_detect *d, const struct taxis_zone_view *z);
/* detect_structures.c: the components of the link graph, their count or
 * (size_t)-1 out of memory; each one's figures (members, centroid, area,
 * weights) into d->st. */
size_t taxis_detect_link_components(struct taxis_detect *d);
void taxis_detect_structure_stats(struct taxis_detect *d, const struct taxis_zone_view *z, size_t ncomp,
                                  long step);
/* detect_track.c: ids from the previous step's structures, the events. */
void taxis_detect_track_structures(struct taxis_detect *d, size_t ncomp, long step);

#endif
