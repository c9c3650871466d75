/* neighbours: O(N) search for each agent's zone of influence (docs/MODEL.md
 * section 2: h_i = max(h_min, distance to the nu-th nearest other agent)).
 *
 * Agents are sorted along a Morton (Z-order) curve of a 2^21 x 2^21 grid, so
 * that every cell of every coarser level is a contiguous range of the sorted
 * array: an implicit quadtree. Agents that share a cell of about their
 * search radius share one gather of the cells of the level whose size is
 * just under that radius, within the radius of it, copied cell row by cell
 * row; each tests, exactly, the candidates of the gathered cells within its
 * own radius (one run of the copy a cell row). The gather's size scales with
 * nu, not with the local density, so the search does not degrade when
 * agents aggregate. The core's own (not installed): a program reads h_i
 * through taxis_sim_zone_radius (taxis/sim.h). */
#ifndef TAXIS_NEIGHBOURS_H
#define TAXIS_NEIGHBOURS_H

#include <stddef.h>
#include <stdint.h>

struct taxis_neighbours;
struct taxis_box_col;

/* Per-thread scratch and the result of one query. */
/* Aligned to (and so sized in) whole pairs of cache lines: each thread has
 * one, written for every agent it searches, and two threads' results must
 * not share a line (that cost 2-thread runs up to 20%, depending on where
 * the heap put the array). Allocate them with taxis_zone_results_alloc. */
struct taxis_zone_result {
    _Alignas(128) size_t count; /* other agents within h (self excluded) */
    int *idx;                   /* their ranks (taxis_neighbours_order gives the ids) */
    double *dx, *dy;            /* x_i - x_j (minimum image when periodic) */
    double *r;                  /* |x_i - x_j| */
    double h;                   /* the zone radius h_i */
    /* private scratch */
    size_t cap;
    double *sel, *selw;
    size_t gcap; /* candidates of a group of agents */
    double *gx, *gy, *gsx, *gsy;
    int *grank;
    size_t gcellcap; /* the gathered box's cells: */
    uint32_t *gcell; /* where each starts in the group arrays */
    size_t gcolcap;
    struct taxis_box_col *gcols; /* the box's columns (neighbours_zone.c) */
    long box_x0, box_y0, box_nx, box_ny;
    double box_ic; /* 1 / the box's cell size */
    int box_whole;
    int box_shifted;                /* some cell wraps: the shifts gsx, gsy are stored */
    struct taxis_zone_result *solo; /* scratch of a zone searched alone */
};

/* n zeroed results, suitably aligned (free() them after
 * taxis_zone_result_free of each); NULL out of memory. */
struct taxis_zone_result *taxis_zone_results_alloc(size_t n);

struct taxis_neighbours *taxis_neighbours_create(size_t n, double half_width, int periodic);
void taxis_neighbours_free(struct taxis_neighbours *nb);

/* Sort the agents (stable radix sort: deterministic) and build the level
 * tables. x, y must stay unchanged until the queries are done. */
void taxis_neighbours_build(struct taxis_neighbours *nb, const double *x, const double *y);

/* Agent id at Morton rank r (iterate ranks for memory locality). */
int taxis_neighbours_id(const struct taxis_neighbours *nb, size_t rank);
/* The ids by rank (n of them), until the next build. */
const int *taxis_neighbours_order(const struct taxis_neighbours *nb);

/* Zone of the agent at Morton rank `rank`: h = max(h_min, distance to the
 * nu-th nearest other agent) (with fewer than nu others: the farthest one);
 * fills res with every other agent within h. h_guess is the first search
 * radius tried (e.g. a little above last step's h_i; 0: a default); it only
 * affects the cost, never the result. Returns 0, or -1 out of memory. */
int taxis_neighbours_zone(const struct taxis_neighbours *nb, size_t rank, int nu, double h_min,
                          double h_guess, struct taxis_zone_result *res);

void taxis_zone_result_free(struct taxis_zone_result *res);

/* Called once per agent by taxis_neighbours_all_zones, from the OpenMP
 * thread `thread`, with the agent's zone. */
typedef int (*taxis_zone_visitor)(void *ctx, int thread, int id, const struct taxis_zone_result *z);

/* The search radius a caller is expected to guess: this factor times last
 * step's h_i. The selection of the nu-th distance pivots first at last h_i
 * taken back from the guess; a guess made otherwise only costs time. */
#define TAXIS_ZONE_GUESS_MARGIN 1.1

/* Every agent's zone, as taxis_neighbours_zone would give it, but computed
 * group by group: agents that share a small cell (consecutive Morton ranks)
 * share one gather of the cells around them, and each then scans only that
 * compact list. h_guess is indexed by agent id; entries <= 0 are first
 * replaced by an estimate from the occupancy of the agent's cell. scratch holds one result per
 * thread. The work is split in fixed chunks of ranks, so the results do not
 * depend on the number of threads. Returns 0, or the first non-zero value
 * of the visitor, or -1 out of memory. */
int taxis_neighbours_all_zones(const struct taxis_neighbours *nb, int nu, double h_min, double *h_guess,
                               struct taxis_zone_result *scratch, int nthreads, taxis_zone_visitor visit,
                               void *ctx);

#endif
