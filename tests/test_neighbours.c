/* test_neighbours: the zone search against brute force: zone lists, h_i with guesses
 * that miss, and the Morton sort on 1, 2 and 3 threads. */
#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "model/share.h"
#include "model/sim_work.h"
#include "model/detect_internal.h"
#include "model/kernel.h"
#include "scene/scene_internal.h"
#include "taxis/sim.h"
#include "model/neighbours.h"
#include "model/signal.h"
#include "model/sim_internal.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Zone lists of the Morton search against brute force, on a uniform and a
 * strongly clustered configuration, both boundaries. */
static void test_neighbours_brute_force(void)
{
    for (int periodic = 0; periodic <= 1; periodic++) {
        for (int clustered = 0; clustered <= 1; clustered++) {
            size_t n = 3000;
            double a = 0.5, *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y);
            struct taxis_rng rng;
            taxis_rng_seed(&rng, 7 + clustered);
            for (size_t i = 0; i < n; i++) {
                if (clustered && i % 3) {
                    /* three tight clumps, one across the corner of the torus */
                    double cx = (i % 3 == 1) ? 0.49 : -0.2, cy = (i % 3 == 1) ? 0.49 : 0.1;
                    x[i] = cx + 0.004 * (taxis_rng_uniform(&rng) - 0.5);
                    y[i] = cy + 0.004 * (taxis_rng_uniform(&rng) - 0.5);
                    if (x[i] >= a) x[i] -= periodic ? 2 * a : 0.02;
                    if (y[i] >= a) y[i] -= periodic ? 2 * a : 0.02;
                } else {
                    x[i] = -a + 2 * a * taxis_rng_uniform(&rng);
                    y[i] = -a + 2 * a * taxis_rng_uniform(&rng);
                }
            }
            struct taxis_neighbours *nb = taxis_neighbours_create(n, a, periodic);
            taxis_neighbours_build(nb, x, y);
            struct taxis_zone_result z;
            memset(&z, 0, sizeof z);
            double *d2 = malloc(n * sizeof *d2);
            int bad_h = 0, bad_set = 0;
            for (size_t r = 0; r < n; r++) {
                int i = taxis_neighbours_id(nb, r);
                CHECK(taxis_neighbours_zone(nb, r, 20, 0.0, 0.01, &z) == 0);
                size_t m = 0;
                for (size_t j = 0; j < n; j++) {
                    if ((int)j == i) continue;
                    double dx = x[i] - x[j], dy = y[i] - y[j];
                    if (periodic) {
                        dx -= 2 * a * round(dx / (2 * a));
                        dy -= 2 * a * round(dy / (2 * a));
                    }
                    d2[m++] = dx * dx + dy * dy;
                }
                /* 20th smallest by partial selection sort */
                for (size_t k = 0; k < 20; k++)
                    for (size_t j = k + 1; j < m; j++)
                        if (d2[j] < d2[k]) {
                            double t = d2[k];
                            d2[k] = d2[j];
                            d2[j] = t;
                        }
                double h = sqrt(d2[19]);
                if (fabs(z.h - h) > 1e-15) bad_h++;
                size_t within = 0;
                for (size_t j = 0; j < m; j++)
                    if (sqrt(d2[j]) <= z.h) within++;
                if (within != z.count) bad_set++;
            }
            CHECK(bad_h == 0);
            if (bad_set)
                fprintf(stderr, "periodic %d clustered %d: %d bad sets\n", periodic, clustered, bad_set);
            CHECK(bad_set == 0);
            free(d2);
            taxis_zone_result_free(&z);
            taxis_neighbours_free(nb);
            free(x);
            free(y);
        }
    }
}

/* taxis_neighbours_all_zones with guesses that miss (the selection's
 * pivot then falls far from the nu-th distance, on either side, or into a
 * run of equal distances): every h and zone count equals brute force's, on
 * random agents, clumps and a lattice (whose distances come in ties of 4
 * and 8). */
struct zone_check {
    double *h;
    size_t *count;
};

static int record_zone(void *ctx, int thread, int id, const struct taxis_zone_result *z)
{
    (void)thread;
    struct zone_check *c = ctx;
    c->h[id] = z->h;
    c->count[id] = z->count;
    return 0;
}

/* Squared minimum-image distance between agents i and j on the torus of
 * half width a. */
static double torus_d2(const double *x, const double *y, size_t i, size_t j, double a)
{
    double dx = x[i] - x[j], dy = y[i] - y[j];
    dx -= 2 * a * round(dx / (2 * a));
    dy -= 2 * a * round(dy / (2 * a));
    return dx * dx + dy * dy;
}

static void test_zone_guesses(void)
{
    const size_t n = 2500;
    const double a = 0.5;
    double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y), *d2 = malloc(n * sizeof *d2);
    double *guess = malloc(n * sizeof *guess), *h = malloc(n * sizeof *h);
    size_t *count = malloc(n * sizeof *count);
    struct taxis_zone_result *scratch = taxis_zone_results_alloc(2);
    for (int kind = 0; kind < 3; kind++) {
        struct taxis_rng rng;
        taxis_rng_seed(&rng, 21 + (unsigned)kind);
        for (size_t i = 0; i < n; i++) {
            if (kind == 2) { /* 50 x 50 lattice */
                x[i] = -a + (double)(i % 50 + 0.5) * 0.02;
                y[i] = -a + (double)(i / 50 + 0.5) * 0.02;
            } else if (kind == 1 && i % 2) { /* clumps of about 100 */
                double cx = -0.4 + 0.2 * (double)(i % 5), cy = -0.3 + 0.1 * (double)(i % 7);
                x[i] = cx + 0.01 * (taxis_rng_uniform(&rng) - 0.5);
                y[i] = cy + 0.01 * (taxis_rng_uniform(&rng) - 0.5);
            } else {
                x[i] = -a + 2 * a * taxis_rng_uniform(&rng);
                y[i] = -a + 2 * a * taxis_rng_uniform(&rng);
            }
        }
        struct taxis_neighbours *nb = taxis_neighbours_create(n, a, 1);
        taxis_neighbours_build(nb, x, y);
        /* the true h by brute force */
        double *truth = malloc(n * sizeof *truth);
        for (size_t i = 0; i < n; i++) {
            size_t m = 0;
            for (size_t j = 0; j < n; j++)
                if (j != i) d2[m++] = torus_d2(x, y, i, j, a);
            for (size_t k = 0; k < 20; k++)
                for (size_t j = k + 1; j < m; j++)
                    if (d2[j] < d2[k]) {
                        double t = d2[k];
                        d2[k] = d2[j];
                        d2[j] = t;
                    }
            truth[i] = sqrt(d2[19]);
        }
        /* guesses from half to twice the truth (times the margin), and the
         * lattice's exact h (the pivot then sits in a tie) */
        for (int round_ = 0; round_ < 4; round_++) {
            for (size_t i = 0; i < n; i++) {
                double f = round_ == 3 ? 1.0 : 0.5 + 1.5 * taxis_rng_uniform(&rng);
                guess[i] = TAXIS_ZONE_GUESS_MARGIN * truth[i] * f;
            }
            struct zone_check c = { h, count };
            CHECK(taxis_neighbours_all_zones(nb, 20, 0.0, guess, scratch, 2, record_zone, &c) == 0);
            int bad_h = 0, bad_n = 0;
            for (size_t i = 0; i < n; i++) {
                if (h[i] != truth[i]) bad_h++;
                size_t within = 0;
                for (size_t j = 0; j < n; j++)
                    if (j != i) within += sqrt(torus_d2(x, y, i, j, a)) <= h[i];
                if (within != count[i]) bad_n++;
            }
            if (bad_h || bad_n)
                fprintf(stderr, "zone guesses: kind %d round %d: %d bad h, %d bad counts\n", kind, round_,
                        bad_h, bad_n);
            CHECK(bad_h == 0);
            CHECK(bad_n == 0);
        }
        free(truth);
        taxis_neighbours_free(nb);
    }
    for (int t = 0; t < 2; t++) taxis_zone_result_free(&scratch[t]);
    free(scratch);
    free(x);
    free(y);
    free(d2);
    free(guess);
    free(h);
    free(count);
}

/* The Morton code of (x, y) on the 2^21 x 2^21 grid of [-a, a)^2, x in the
 * even bits (as neighbours.c quantises: its cell, the last one for the
 * upper edge). */
static unsigned long long morton21(double x, double y, double a)
{
    unsigned long long code = 0;
    double v[2] = { x, y };
    for (int c = 0; c < 2; c++) {
        double t = (v[c] + a) / (2.0 * a) * (double)(1u << 21);
        unsigned q = t <= 0.0 ? 0u : t >= (double)((1u << 21) - 1) ? (1u << 21) - 1 : (unsigned)t;
        for (int b = 0; b < 21; b++) code |= (unsigned long long)(q >> b & 1u) << (2 * b + c);
    }
    return code;
}

/* The Morton sort runs in parallel from 65536 agents: the same order for 1
 * and 2 threads, ranks in Morton order, agents on one point in ascending id
 * (the sort is stable from the id order), and a valid permutation; an
 * eighth of the agents in one small clump, so that one bucket of the sort's
 * first pass is sorted by LSD passes, the others by insertion. */
static void test_sort_threads(void)
{
    size_t n = 100000;
    double a = 0.5, *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y);
    struct taxis_rng rng;
    taxis_rng_seed(&rng, 11);
    for (size_t i = 0; i < n; i++) {
        if (i % 4 == 3) { /* on the point of an earlier agent */
            size_t j = (size_t)(taxis_rng_uniform(&rng) * (double)i);
            x[i] = x[j];
            y[i] = y[j];
        } else if (i % 8 == 1) { /* a clump: one bucket of the sort's first pass holds it */
            x[i] = 0.1 + 0.004 * taxis_rng_uniform(&rng);
            y[i] = 0.1 + 0.004 * taxis_rng_uniform(&rng);
        } else {
            x[i] = -a + 2 * a * taxis_rng_uniform(&rng);
            y[i] = -a + 2 * a * taxis_rng_uniform(&rng);
        }
    }
    /* the sort with 1, 2 and 3 threads (3: the buckets split in thirds of
     * the ranks); the zones with 1 and 2 */
    int *ids[3];
    double *hs[2];
    for (int t = 0; t < 3; t++) {
        omp_set_num_threads(t + 1);
        struct taxis_neighbours *nb = taxis_neighbours_create(n, a, 1);
        CHECK(nb != NULL);
        if (!nb) return;
        taxis_neighbours_build(nb, x, y);
        ids[t] = malloc(n * sizeof *ids[t]);
        for (size_t r = 0; r < n; r++) ids[t][r] = taxis_neighbours_id(nb, r);
        if (t == 2) {
            taxis_neighbours_free(nb);
            continue;
        }
        hs[t] = malloc(n * sizeof *hs[t]);
        /* every zone, through the level tables (built in parallel with 2
         * threads), and a sample against brute force: the 20th nearest
         * distance, minimum image */
        struct taxis_zone_result z;
        memset(&z, 0, sizeof z);
        int bad_h = 0;
        for (size_t r = 0; r < n; r++) {
            CHECK(taxis_neighbours_zone(nb, r, 20, 0.0, 0.0, &z) == 0);
            hs[t][r] = z.h;
            if (r % 997) continue;
            int i = ids[t][r];
            double best[20];
            for (int k = 0; k < 20; k++) best[k] = INFINITY;
            for (size_t j = 0; j < n; j++) {
                if ((int)j == i) continue;
                double dx = x[i] - x[j], dy = y[i] - y[j];
                dx -= 2 * a * round(dx / (2 * a));
                dy -= 2 * a * round(dy / (2 * a));
                double d = dx * dx + dy * dy;
                for (int k = 0; k < 20 && d < best[19]; k++)
                    if (d < best[k]) {
                        double tmp = best[k];
                        best[k] = d;
                        d = tmp;
                    }
            }
            if (fabs(z.h - sqrt(best[19])) > 1e-15) bad_h++;
        }
        CHECK(bad_h == 0);
        taxis_zone_result_free(&z);
        taxis_neighbours_free(nb);
    }
    omp_set_num_threads(2);
    CHECK(memcmp(ids[0], ids[1], n * sizeof *ids[0]) == 0);
    CHECK(memcmp(ids[0], ids[2], n * sizeof *ids[0]) == 0);
    CHECK(memcmp(hs[0], hs[1], n * sizeof *hs[0]) == 0);
    free(hs[0]);
    free(hs[1]);
    unsigned char *seen = calloc(n, 1);
    int bad_perm = 0, bad_ties = 0, bad_order = 0;
    for (size_t r = 0; r < n; r++) {
        int i = ids[1][r];
        if (i < 0 || (size_t)i >= n || seen[i]++) bad_perm++;
        if (r > 0) {
            int p = ids[1][r - 1];
            if (x[p] == x[i] && y[p] == y[i] && p > i) bad_ties++;
            /* ranks follow the Morton curve of the 2^21 grid */
            if (morton21(x[p], y[p], a) > morton21(x[i], y[i], a)) bad_order++;
        }
    }
    CHECK(bad_perm == 0);
    CHECK(bad_ties == 0);
    CHECKF(bad_order == 0, "%d ranks out of Morton order", bad_order);
    free(seen);
    free(ids[0]);
    free(ids[2]);
    free(ids[1]);
    free(x);
    free(y);
}

int main(void)
{
    test_neighbours_brute_force();
    test_zone_guesses();
    test_sort_threads();
    if (check_failures) fprintf(stderr, "test_neighbours: %d failures\n", check_failures);
    return check_failures ? 1 : 0;
}
