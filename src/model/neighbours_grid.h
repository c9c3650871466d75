/* neighbours_grid: the implicit quadtree the zone search walks (internal).
 * Agents sorted along the Morton curve of a 2^LEVELS x 2^LEVELS grid make
 * every cell of every coarser level one range of ranks: neighbours.c sorts
 * them and builds the start tables, neighbours_zone.c searches the cells.
 * Also the fixed sizes of the search's work items, shared by both. */
#ifndef TAXIS_NEIGHBOURS_GRID_H
#define TAXIS_NEIGHBOURS_GRID_H

#include "neighbours_loops.h"

#include <stddef.h>
#include <stdint.h>

enum { LEVELS = 21 }; /* bits per axis of the finest grid */

enum {
    CHUNK = 512,      /* ranks forming their groups together: fixed, so thread-independent */
    GROUP_MAX = 64,   /* agents sharing one gather at most */
    GROUP_SPREAD = 3, /* the largest ratio of two search radii in a group */
    BATCH = 64
}; /* ranks of whole groups a work item (at least, but for a chunk's rest) */

/* 8-bit value -> its bits spread to the even bits of 16 (neighbours.c
 * fills it once, before the first search). */
extern uint16_t taxis_neighbours_spread8[256];

static inline uint64_t spread(uint32_t v)
{
    const uint16_t *s8 = taxis_neighbours_spread8;
    return (uint64_t)s8[v & 0xff] | (uint64_t)s8[(v >> 8) & 0xff] << 16 |
           (uint64_t)s8[(v >> 16) & 0xff] << 32;
}

/* Interleave (cx, cy), up to 21 bits each: x in the even bits, y in the odd. */
static inline uint64_t morton(uint32_t cx, uint32_t cy) { return spread(cx) | spread(cy) << 1; }

/* Grid coordinate of v in [-a, a): 0 .. 2^LEVELS - 1, clamped. */
static inline uint32_t quantise(double v, double a)
{
    double t = (v + a) / (2.0 * a) * (double)(1u << LEVELS);
    if (!(t >= 0.0)) return 0; /* also catches NaN */
    if (t >= (double)((1u << LEVELS) - 1)) return (1u << LEVELS) - 1;
    return (uint32_t)t;
}

/* The first rank in [lo, hi) whose code is >= key (hi if none). Without a
 * branch on the comparisons (a conditional move): below the dense tables
 * each gathered cell costs two of these, and their halvings would
 * mispredict about every other time. */
static inline size_t lower_bound(const uint64_t *code, size_t lo, size_t hi, uint64_t key)
{
    size_t n = hi - lo;
    if (n == 0) return lo;
    const uint64_t *base = code + lo;
    while (n > 1) {
        const size_t half = n / 2;
        base = base[half] < key ? base + half : base;
        n -= half;
    }
    return (size_t)(base - code) + (size_t)(base[0] < key);
}

/* Rank range [*s, *e) of the cell of level l whose Morton code is prefix. */
static inline void prefix_range(const struct taxis_neighbours *nb, int l, uint64_t prefix, size_t *s,
                                size_t *e)
{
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

/* Rank range [*s, *e) of cell (cx, cy) of level l. */
static inline void cell_range(const struct taxis_neighbours *nb, int l, uint32_t cx, uint32_t cy, size_t *s,
                              size_t *e)
{
    prefix_range(nb, l, morton(cx, cy), s, e);
}

/* neighbours_zone.c: choose the search's inner loops for the instruction
 * set (isa.h); once, before the first search. */
void taxis_zone_loops_init(void);

#endif
