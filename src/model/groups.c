/* groups: friends-of-friends density groups on the zone search's grid,
 * and the adjusted Rand index (groups.h). */
#include "groups.h"

#include "neighbours_grid.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

struct taxis_groups {
    size_t n;
    int *parent; /* union-find over ranks */
    int *size;   /* members of each root; then a root's group, or -1 */
};

struct taxis_groups *taxis_groups_create(size_t n)
{
    struct taxis_groups *g = calloc(1, sizeof *g);
    if (!g) return NULL;
    g->n = n;
    g->parent = malloc((n ? n : 1) * sizeof *g->parent);
    g->size = malloc((n ? n : 1) * sizeof *g->size);
    if (!g->parent || !g->size) {
        taxis_groups_free(g);
        return NULL;
    }
    return g;
}

void taxis_groups_free(struct taxis_groups *g)
{
    if (!g) return;
    free(g->parent);
    free(g->size);
    free(g);
}

static int find_root(int *parent, int r)
{
    while (parent[r] != r) {
        parent[r] = parent[parent[r]]; /* path halving */
        r = parent[r];
    }
    return r;
}

/* The root of the union is the smaller rank (the result does not depend on
 * the order of the unions). */
static void unite(int *parent, int r, int s)
{
    r = find_root(parent, r);
    s = find_root(parent, s);
    if (r < s) parent[s] = r;
    else if (s < r) parent[r] = s;
}

/* Whether the agents at ranks r and s are friends: |x_r - x_s| <= b, the
 * minimum image on a torus of width 2a. */
static int friends(const struct taxis_neighbours *nb, size_t r, size_t s, double b2)
{
    double dx = nb->xs[r] - nb->xs[s], dy = nb->ys[r] - nb->ys[s];
    if (nb->periodic) {
        const double a = nb->a, L = 2 * a;
        dx = dx > a ? dx - L : dx < -a ? dx + L : dx;
        dy = dy > a ? dy - L : dy < -a ? dy + L : dy;
    }
    return dx * dx + dy * dy <= b2;
}

/* The finest level whose cells are at least b wide; 0 (one cell, the whole
 * domain) where fewer than 3 cells would span an axis, since the 3 x 3
 * cells about one would then repeat. */
static int fof_level(double a, double b)
{
    int l = 0;
    while (l < LEVELS && 2 * a / (double)(1u << (l + 1)) >= b) l++;
    return l < 2 ? 0 : l;
}

/* The groups of the components the union-find holds: a root is its
 * component's smallest rank, so numbering the roots in rank order numbers
 * the groups by their first agent. */
static long label_groups(struct taxis_groups *g, const struct taxis_neighbours *nb, int min_members,
                         int *label)
{
    const size_t n = nb->n;
    int *parent = g->parent, *size = g->size;
    memset(size, 0, n * sizeof *size);
    for (size_t r = 0; r < n; r++) size[find_root(parent, (int)r)]++;
    long count = 0;
    for (size_t r = 0; r < n; r++)
        if (parent[r] == (int)r) size[r] = size[r] >= min_members ? (int)count++ : -1;
    for (size_t r = 0; r < n; r++) label[nb->order[r]] = size[find_root(parent, (int)r)];
    return count;
}

long taxis_groups_fof_pairs(struct taxis_groups *g, const struct taxis_neighbours *nb, double b,
                            int min_members, int *label)
{
    const size_t n = nb->n;
    const int l = fof_level(nb->a, b), cells = 1 << l, shift = LEVELS - l;
    const double b2 = b * b;
    int *parent = g->parent;
    for (size_t r = 0; r < n; r++) parent[r] = (int)r;
    for (size_t r = 0; r < n; r++) {
        const long cx = (long)(quantise(nb->xs[r], nb->a) >> shift);
        const long cy = (long)(quantise(nb->ys[r], nb->a) >> shift);
        const int reach = cells >= 3 ? 1 : 0;
        for (long oy = -reach; oy <= reach; oy++)
            for (long ox = -reach; ox <= reach; ox++) {
                long qx = cx + ox, qy = cy + oy;
                if (nb->periodic) {
                    qx = (qx + cells) % cells;
                    qy = (qy + cells) % cells;
                } else if (qx < 0 || qy < 0 || qx >= cells || qy >= cells) {
                    continue;
                }
                size_t s0, s1;
                prefix_range(nb, l, morton((uint32_t)qx, (uint32_t)qy), &s0, &s1);
                /* each pair once, from its lower rank */
                for (size_t s = s0 > r + 1 ? s0 : r + 1; s < s1; s++)
                    if (friends(nb, r, s, b2)) unite(parent, (int)r, (int)s);
            }
    }
    return label_groups(g, nb, min_members, label);
}

/* ---- the same components from whole cells ------------------------------ */

/* Slack on the cells' geometry: quantise() places an agent in its cell to
 * within rounding, so a cell is taken as a little wider than it is. */
#define CELL_SLACK 1e-9

/* The coarsest level whose cells are at most b / sqrt(2) wide, so that any
 * two agents of one cell are friends; -1 where even the finest is wider. */
static int whole_level(double a, double b)
{
    for (int l = 0; l <= LEVELS; l++)
        if (2 * a / (double)(1u << l) * sqrt(2.0) * (1 + CELL_SLACK) <= b) return l;
    return -1;
}

/* The even bits of v, packed: a Morton code's x (v) or y (v >> 1). */
static uint32_t compact(uint64_t v)
{
    uint32_t c = 0;
    for (int k = 0; k < LEVELS; k++) c |= (uint32_t)((v >> (2 * k)) & 1) << k;
    return c;
}

/* Whether any agent of the cell [a0, a1) is a friend of one of [b0, b1). */
static int cells_touch(const struct taxis_neighbours *nb, size_t a0, size_t a1, size_t b0, size_t b1,
                       double b2)
{
    for (size_t r = a0; r < a1; r++)
        for (size_t s = b0; s < b1; s++)
            if (friends(nb, r, s, b2)) return 1;
    return 0;
}

long taxis_groups_fof_cells(struct taxis_groups *g, const struct taxis_neighbours *nb, double b,
                            int min_members, int *label)
{
    const size_t n = nb->n;
    const double a = nb->a, b2 = b * b;
    const int l = whole_level(a, b);
    if (l < 0) return -1;
    const long cells = 1L << l;
    /* cells o apart on an axis hold agents at least (o - 1) w apart on it
     * (a little less, w the slack's narrower width) */
    const double w = 2 * a / (double)cells * (1 - CELL_SLACK);
    const int reach = (int)floor(b / w) + 1; /* the most cells apart two friends can be, per axis */
    if (cells < 2 * reach + 1) return -1;    /* the cells about one would repeat */
    const int shift = 2 * (LEVELS - l);
    int *parent = g->parent;
    /* every cell is one component: its agents' root is its first rank */
    for (size_t r0 = 0, r1; r0 < n; r0 = r1) {
        prefix_range(nb, l, nb->code[r0] >> shift, &r0, &r1);
        for (size_t r = r0; r < r1; r++) parent[r] = (int)r0;
    }
    /* two cells within b of each other merge at the first pair of friends;
     * each pair of cells once, from the first in the offsets' order */
    for (size_t a0 = 0, a1; a0 < n; a0 = a1) {
        const uint64_t prefix = nb->code[a0] >> shift;
        prefix_range(nb, l, prefix, &a0, &a1);
        const long cx = compact(prefix), cy = compact(prefix >> 1);
        for (int oy = 0; oy <= reach; oy++)
            for (int ox = -reach; ox <= reach; ox++) {
                if (oy == 0 && ox <= 0) continue;
                const double gx = abs(ox) > 0 ? (abs(ox) - 1) * w : 0, gy = oy > 0 ? (oy - 1) * w : 0;
                if (gx * gx + gy * gy > b2) continue; /* no pair can be friends */
                long qx = cx + ox, qy = cy + oy;
                if (nb->periodic) {
                    qx = (qx + cells) % cells;
                    qy %= cells;
                } else if (qx < 0 || qx >= cells || qy >= cells) {
                    continue;
                }
                size_t b0, b1;
                prefix_range(nb, l, morton((uint32_t)qx, (uint32_t)qy), &b0, &b1);
                if (b0 == b1) continue;
                const int ra = find_root(parent, (int)a0), rb = find_root(parent, (int)b0);
                if (ra != rb && cells_touch(nb, a0, a1, b0, b1, b2)) unite(parent, ra, rb);
            }
    }
    return label_groups(g, nb, min_members, label);
}

/* The components by whole cells where the linking length allows it (it
 * tests a pair of cells until their first friends, not every pair), the
 * readable form otherwise; the same labels (test groups). */
long taxis_groups_fof(struct taxis_groups *g, const struct taxis_neighbours *nb, double b, int min_members,
                      int *label)
{
    const long count = taxis_groups_fof_cells(g, nb, b, min_members, label);
    return count >= 0 ? count : taxis_groups_fof_pairs(g, nb, b, min_members, label);
}

/* ---- adjusted Rand index ---------------------------------------------- */

static double pairs_of(double k) { return k * (k - 1) / 2; }

static int cmp_u64(const void *p, const void *q)
{
    const uint64_t a = *(const uint64_t *)p, b = *(const uint64_t *)q;
    return (a > b) - (a < b);
}

double taxis_adjusted_rand(size_t n, const int *a, int ka, const int *b, int kb)
{
    size_t *ca = calloc((size_t)(ka > 0 ? ka : 1), sizeof *ca);
    size_t *cb = calloc((size_t)(kb > 0 ? kb : 1), sizeof *cb);
    uint64_t *both = malloc((n ? n : 1) * sizeof *both);
    if (!ca || !cb || !both) {
        free(ca);
        free(cb);
        free(both);
        return NAN;
    }
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
        if (a[i] >= 0) ca[a[i]]++;
        if (b[i] >= 0) cb[b[i]]++;
        if (a[i] >= 0 && b[i] >= 0) both[m++] = (uint64_t)a[i] << 32 | (uint32_t)b[i];
    }
    /* the contingency table's cells: runs of equal (a, b); a singleton of
     * either side shares no cell with anything */
    qsort(both, m, sizeof *both, cmp_u64);
    double index = 0, sa = 0, sb = 0;
    for (size_t k = 0, run = 1; k < m; k++, run++)
        if (k + 1 == m || both[k + 1] != both[k]) {
            index += pairs_of((double)run);
            run = 0;
        }
    for (int k = 0; k < ka; k++) sa += pairs_of((double)ca[k]);
    for (int k = 0; k < kb; k++) sb += pairs_of((double)cb[k]);
    free(ca);
    free(cb);
    free(both);
    const double expected = n > 1 ? sa * sb / pairs_of((double)n) : 0, max = (sa + sb) / 2;
    return max == expected ? 1.0 : (index - expected) / (max - expected);
}
