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

long taxis_groups_fof(struct taxis_groups *g, const struct taxis_neighbours *nb, double b, int min_members,
                      int *label)
{
    const size_t n = nb->n;
    const int l = fof_level(nb->a, b), cells = 1 << l, shift = LEVELS - l;
    const double b2 = b * b;
    int *parent = g->parent, *size = g->size;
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
    memset(size, 0, n * sizeof *size);
    for (size_t r = 0; r < n; r++) size[find_root(parent, (int)r)]++;
    long count = 0;
    for (size_t r = 0; r < n; r++) /* roots in rank order: a root is its component's first rank */
        if (parent[r] == (int)r) size[r] = size[r] >= min_members ? (int)count++ : -1;
    for (size_t r = 0; r < n; r++) label[nb->order[r]] = size[find_root(parent, (int)r)];
    return count;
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
