/* neighbours: O(N) search for each agent's zone of influence (MODEL.md
 * section 2: h_i = max(h_min, distance to the nu-th nearest other agent)).
 *
 * Agents are sorted along a Morton (Z-order) curve of a 2^21 x 2^21 grid, so
 * that every cell of every coarser level is a contiguous range of the sorted
 * array: an implicit quadtree. A query looks at the 3x3 block of cells of the
 * level whose cell size is just above the agent's zone radius, so the number
 * of candidates stays about 9/pi nu whatever the local density: the search
 * does not degrade when agents aggregate (densities 10-1000x the mean). */
#ifndef TAXIS_NEIGHBOURS_H
#define TAXIS_NEIGHBOURS_H

#include <stddef.h>
#include <stdint.h>

struct taxis_neighbours;

/* Per-thread scratch and the result of one query. */
struct taxis_zone_result {
    size_t count;               /* other agents within h (self excluded) */
    int *idx;                   /* their ids */
    double *dx, *dy;            /* x_i - x_j (minimum image when periodic) */
    double *r;                  /* |x_i - x_j| */
    double h;                   /* the zone radius h_i */
    /* private scratch */
    size_t cap;
    double *sel;
};

struct taxis_neighbours *taxis_neighbours_create(size_t n, double half_width, int periodic);
void taxis_neighbours_free(struct taxis_neighbours *nb);

/* Sort the agents (stable radix sort: deterministic) and build the level
 * tables. x, y must stay unchanged until the queries are done. */
void taxis_neighbours_build(struct taxis_neighbours *nb, const double *x, const double *y);

/* Agent id at Morton rank r (iterate ranks for memory locality). */
int taxis_neighbours_id(const struct taxis_neighbours *nb, size_t rank);

/* Zone of the agent at Morton rank `rank`: h = max(h_min, distance to the
 * nu-th nearest other agent) (with fewer than nu others: the farthest one);
 * fills res with every other agent within h. h_guess (e.g. last step's h_i,
 * or 0) only picks the starting level. Returns 0, or -1 out of memory. */
int taxis_neighbours_zone(const struct taxis_neighbours *nb, size_t rank, int nu,
                          double h_min, double h_guess, struct taxis_zone_result *res);

void taxis_zone_result_free(struct taxis_zone_result *res);

/* Statistics of the last build (for the benchmark). */
size_t taxis_neighbours_memory(const struct taxis_neighbours *nb);

#endif
