/* test_groups: taxis's density groups (src/model/groups.c) -- friends-of-
 * friends on the zone search's grid against a brute-force O(N^2)
 * reference, and the adjusted Rand index on partitions whose value is
 * known exactly. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "model/groups.h"
#include "model/neighbours.h"
#include "model/sim_internal.h"

/* Friends-of-friends by brute force: every pair tested, union-find, then
 * the components of >= min members numbered by their smallest agent. */
static long brute_fof(size_t n, const double *x, const double *y, double a, int periodic, double b, int min,
                      int *label)
{
    int *root = malloc(n * sizeof *root), *size = calloc(n, sizeof *size);
    for (size_t i = 0; i < n; i++) root[i] = (int)i;
    for (size_t i = 0; i < n; i++)
        for (size_t j = i + 1; j < n; j++) {
            double dx = x[i] - x[j], dy = y[i] - y[j];
            if (periodic) {
                dx -= 2 * a * round(dx / (2 * a));
                dy -= 2 * a * round(dy / (2 * a));
            }
            if (dx * dx + dy * dy > b * b) continue;
            int ri = (int)i, rj = (int)j;
            while (root[ri] != ri) ri = root[ri];
            while (root[rj] != rj) rj = root[rj];
            if (ri != rj) root[ri > rj ? ri : rj] = ri < rj ? ri : rj;
        }
    for (size_t i = 0; i < n; i++) {
        int r = (int)i;
        while (root[r] != r) r = root[r];
        root[i] = r;
        size[r]++;
    }
    long count = 0;
    for (size_t i = 0; i < n; i++) label[i] = root[i] == (int)i && size[i] >= min ? (int)count++ : -1;
    for (size_t i = 0; i < n; i++) label[i] = label[root[i]];
    free(root);
    free(size);
    return count;
}

/* Whether two labelings are the same partition up to the parts' names
 * (-1 must match -1). */
static int same_partition(size_t n, const int *p, const int *q, long parts)
{
    int *map = malloc((size_t)(parts > 0 ? parts : 1) * sizeof *map), ok = 1;
    for (long k = 0; k < parts; k++) map[k] = -1;
    for (size_t i = 0; i < n && ok; i++) {
        if ((p[i] < 0) != (q[i] < 0)) ok = 0;
        else if (p[i] >= 0 && map[p[i]] < 0) map[p[i]] = q[i];
        else if (p[i] >= 0 && map[p[i]] != q[i]) ok = 0;
    }
    free(map);
    return ok;
}

/* Clumps of agents (some across the torus' edges and corner), lines that
 * chain friends over many cells, and a uniform background; both
 * boundaries, linking lengths from below the grid's finest useful level
 * up to a quarter of the domain (one cell). */
static void test_fof_brute_force(void)
{
    const double links[] = { 0.004, 0.01, 0.013, 0.05, 0.3 };
    for (int periodic = 0; periodic <= 1; periodic++)
        for (size_t t = 0; t < sizeof links / sizeof links[0]; t++) {
            const size_t n = 3000;
            const double a = 0.5, b = links[t];
            double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y);
            struct taxis_rng rng;
            taxis_rng_seed(&rng, 11 + t);
            for (size_t i = 0; i < n; i++) {
                double u = taxis_rng_uniform(&rng), v = taxis_rng_uniform(&rng);
                if (i % 4 == 0) { /* background */
                    x[i] = -a + 2 * a * u;
                    y[i] = -a + 2 * a * v;
                } else if (i % 4 == 1) { /* a line along x, friends every ~0.001 */
                    x[i] = -0.45 + 0.9 * u;
                    y[i] = 0.3 + 0.002 * v;
                } else { /* clumps of radius 0.01: at 12 places, two on the edges */
                    static const double cx[12] = { 0.499, -0.3, 0.0, 0.2, -0.1, 0.49,
                                                   0.35,  -0.4, 0.1, 0.3, -0.2, -0.499 };
                    static const double cy[12] = { 0.499, -0.3, 0.0,  0.1, 0.4,  -0.2,
                                                   -0.45, 0.1,  -0.2, 0.2, -0.1, 0.0 };
                    const size_t c = (i / 4) % 12;
                    x[i] = cx[c] + 0.02 * (u - 0.5);
                    y[i] = cy[c] + 0.02 * (v - 0.5);
                    if (x[i] >= a) x[i] -= periodic ? 2 * a : 0.002;
                    if (y[i] >= a) y[i] -= periodic ? 2 * a : 0.002;
                    if (x[i] < -a) x[i] += periodic ? 2 * a : 0.002;
                }
            }
            struct taxis_neighbours *nb = taxis_neighbours_create(n, a, periodic);
            taxis_neighbours_build(nb, x, y);
            struct taxis_groups *g = taxis_groups_create(n);
            int *got = malloc(n * sizeof *got), *want = malloc(n * sizeof *want);
            /* the background's pairs and triples (2 members): no pair missed */
            long ng = taxis_groups_fof(g, nb, b, 2, got), nw = brute_fof(n, x, y, a, periodic, b, 2, want);
            CHECKF(ng == nw && same_partition(n, got, want, ng) && same_partition(n, want, got, nw),
                   "periodic %d, b %g, 2 members: %ld groups, the reference %ld", periodic, b, ng, nw);
            ng = taxis_groups_fof(g, nb, b, 10, got);
            nw = brute_fof(n, x, y, a, periodic, b, 10, want);
            CHECKF(ng == nw && same_partition(n, got, want, ng) && same_partition(n, want, got, nw),
                   "periodic %d, b %g: %ld groups, the reference %ld (or other members)", periodic, b, ng,
                   nw);
            CHECKF(nw >= 2 || b > 0.02, "periodic %d, b %g: only %ld groups to compare", periodic, b, nw);
            int top = -1;
            for (size_t i = 0; i < n; i++) top = got[i] > top ? got[i] : top;
            CHECKF(top == ng - 1, "labels run to %d for %ld groups", top, ng);
            free(got);
            free(want);
            taxis_groups_free(g);
            taxis_neighbours_free(nb);
            free(x);
            free(y);
        }
}

/* A pair of friends exactly b apart across the periodic edge, and the
 * least-members bound at its edge: 10 agents a group, 9 none. */
static void test_fof_edges(void)
{
    for (int members = 9; members <= 10; members++) {
        const size_t n = (size_t)members;
        double x[10], y[10];
        for (size_t i = 0; i < n; i++) { /* a chain 0.01 apart over x = +-0.5 */
            x[i] = 0.4725 + 0.01 * (double)i;
            if (x[i] >= 0.5) x[i] -= 1;
            y[i] = 0.1;
        }
        struct taxis_neighbours *nb = taxis_neighbours_create(n, 0.5, 1);
        taxis_neighbours_build(nb, x, y);
        struct taxis_groups *g = taxis_groups_create(n);
        int label[10];
        const long got = taxis_groups_fof(g, nb, 0.0100001, 10, label);
        CHECKF(got == (members == 10), "a chain of %d across the edge: %ld groups", members, got);
        const long apart = taxis_groups_fof(g, nb, 0.0099, 2, label);
        CHECKF(apart == 0, "friends 0.01 apart with b = 0.0099: %ld groups", apart);
        taxis_groups_free(g);
        taxis_neighbours_free(nb);
    }
}

/* The two ways of taxis_groups_fof give the same labels, agent for agent:
 * a dense uniform sea (one giant component), discs like the paper's on a
 * sparse background, friends exactly b apart along the cells' edges, on
 * both boundaries and for linking lengths about the cells' own width
 * (b / w = sqrt(2) .. 2 sqrt(2), where the reach changes). */
static void test_fof_cells_equal_pairs(void)
{
    const double links[] = { 0.0029, 0.004, 0.0055, 0.0078125, 0.011, 0.02 };
    const size_t n = 60000;
    const double a = 0.5;
    double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y);
    int *got = malloc(n * sizeof *got), *want = malloc(n * sizeof *want);
    for (int layout = 0; layout < 3; layout++)
        for (int periodic = 0; periodic <= 1; periodic++) {
            struct taxis_rng rng;
            taxis_rng_seed(&rng, 7 + (uint64_t)layout);
            for (size_t i = 0; i < n; i++) {
                const double u = taxis_rng_uniform(&rng), v = taxis_rng_uniform(&rng);
                if (layout == 0 || i % 8 == 0) { /* uniform (the sea, or the background) */
                    x[i] = -a + 2 * a * u;
                    y[i] = -a + 2 * a * v;
                } else if (layout == 1) { /* 24 discs of radius 0.03 */
                    const double cx = -0.4 + 0.16 * (double)(i % 6), cy = -0.3 + 0.2 * (double)(i / 6 % 4);
                    const double r = 0.03 * sqrt(u), t = 2 * acos(-1.0) * v;
                    x[i] = cx + r * cos(t);
                    y[i] = cy + r * sin(t);
                } else { /* on the 1/256 grid's lines: friends exactly k / 256 apart */
                    x[i] = -a + (double)(i % 256) / 256.0;
                    y[i] = -a + (double)((i / 256) % 256) / 256.0 * (u < 0.5 ? 1 : 2);
                    if (y[i] >= a) y[i] -= 2 * a;
                }
            }
            struct taxis_neighbours *nb = taxis_neighbours_create(n, a, periodic);
            taxis_neighbours_build(nb, x, y);
            struct taxis_groups *g = taxis_groups_create(n);
            for (size_t t = 0; t < sizeof links / sizeof links[0]; t++) {
                const double b = links[t];
                const long nc = taxis_groups_fof_cells(g, nb, b, 2, got);
                const long np = taxis_groups_fof_pairs(g, nb, b, 2, want);
                CHECKF(nc >= 0, "layout %d, b %g: the cells' way declined", layout, b);
                CHECKF(nc == np && !memcmp(got, want, n * sizeof *got),
                       "layout %d, periodic %d, b %g: %ld groups by cells, %ld by pairs (or other labels)",
                       layout, periodic, b, nc, np);
            }
            /* b near half the domain: too few cells an axis for the reach */
            CHECK(taxis_groups_fof_cells(g, nb, 0.45, 2, got) == -1);
            taxis_groups_free(g);
            taxis_neighbours_free(nb);
        }
    free(x);
    free(y);
    free(got);
    free(want);
}

/* The ARI on partitions computed by hand. */
static void test_ari(void)
{
    /* identical partitions (names swapped): 1 */
    const int a1[6] = { 0, 0, 0, 1, 1, 1 }, b1[6] = { 1, 1, 1, 0, 0, 0 };
    CHECK_NEAR(taxis_adjusted_rand(6, a1, 2, b1, 2), 1.0, 1e-15);
    /* {0,1,2},{3,4,5} against {0,1},{2,3},{4,5}: index = 1+0+... cells
     * (0,0)=2, (0,1)=1, (1,1)=1, (1,2)=2: index = 1+0+0+1 = 2; sum C(a_i,2) = 6,
     * sum C(b_j,2) = 3, expected = 6*3/15 = 1.2, max = 4.5:
     * ARI = (2 - 1.2)/(4.5 - 1.2) = 0.8/3.3 */
    const int b2[6] = { 0, 0, 1, 1, 2, 2 };
    CHECK_NEAR(taxis_adjusted_rand(6, a1, 2, b2, 3), 0.8 / 3.3, 1e-15);
    /* singletons (-1): {0,1,2,3} + 4 singletons against {0,1},{2,3} + 4
     * singletons: index = 2, sum C(a) = 6, sum C(b) = 2, C(8,2) = 28,
     * expected = 12/28 = 3/7, max = 4: ARI = (2 - 3/7)/(4 - 3/7) = 11/25 */
    const int a3[8] = { 0, 0, 0, 0, -1, -1, -1, -1 }, b3[8] = { 1, 1, 0, 0, -1, -1, -1, -1 };
    CHECK_NEAR(taxis_adjusted_rand(8, a3, 1, b3, 2), 11.0 / 25.0, 1e-15);
    /* one part against all singletons: index 0, sum C(b) = 0, expected 0,
     * max = C(4,2)/2 = 3: ARI 0 */
    const int a4[4] = { 0, 0, 0, 0 }, b4[4] = { -1, -1, -1, -1 };
    CHECK_NEAR(taxis_adjusted_rand(4, a4, 1, b4, 0), 0.0, 1e-15);
    /* all singletons on both sides: max = expected = 0, ARI 1 by convention */
    CHECK_NEAR(taxis_adjusted_rand(4, b4, 0, b4, 0), 1.0, 0);
    /* the sizes from the other side: {0..4},{5..9} vs {0..2},{3..9}:
     * cells (0,0)=3,(0,1)=2,(1,1)=5: index = 3+1+10 = 14; sum C(a) = 20,
     * sum C(b) = 3 + 21 = 24; expected = 480/45 = 32/3, max = 22:
     * ARI = (14 - 32/3)/(22 - 32/3) = (10/3)/(34/3) = 5/17 */
    const int a5[10] = { 0, 0, 0, 0, 0, 1, 1, 1, 1, 1 }, b5[10] = { 0, 0, 0, 1, 1, 1, 1, 1, 1, 1 };
    CHECK_NEAR(taxis_adjusted_rand(10, a5, 2, b5, 2), 5.0 / 17.0, 1e-15);
}

int main(void)
{
    test_fof_brute_force();
    test_fof_edges();
    test_fof_cells_equal_pairs();
    test_ari();
    if (check_failures) {
        fprintf(stderr, "test_groups: %d checks failed\n", check_failures);
        return 1;
    }
    printf("test_groups: all checks passed\n");
    return 0;
}
