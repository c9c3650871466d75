/* test_model: the SPH model against exact results: kernel normalisation and
 * gradients, lattice densities and zone radii, a hand-computed three-agent
 * case, the neighbour search against brute force, signal conservation, the
 * pde sub-step rule, the 4 Da t spreading law, domain containment,
 * bit-identical results across thread counts, and the sharing of a loop's
 * items among threads by stretches. */
#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "core/share.h"
#include "taxis/detect.h"
#include "taxis/kernel.h"
#include "taxis/neighbours.h"
#include "taxis/scene.h"
#include "taxis/signal.h"
#include "taxis/sim.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static char err[2048];

/* int_0^h W(r, h) 2 pi r dr by composite Simpson with 2e5 intervals. */
static void test_kernel_normalisation(void)
{
    enum taxis_kernel_kind kinds[] = { TAXIS_KERNEL_CUBIC, TAXIS_KERNEL_WENDLAND, TAXIS_KERNEL_GAUSSIAN,
                                       TAXIS_KERNEL_SPIKY };
    double hs[] = { 0.01, 0.3, 2.0 };
    for (size_t k = 0; k < 4; k++) {
        for (size_t t = 0; t < 3; t++) {
            double h = hs[t];
            int n = 200000;
            double dr = h / n, sum = 0.0;
            for (int i = 0; i <= n; i++) {
                double r = i * dr;
                double f = taxis_kernel_w(kinds[k], r, h) * 2.0 * M_PI * r;
                sum += f * (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2));
            }
            sum *= dr / 3.0;
            CHECK_NEAR(sum, 1.0, 1e-6);
            CHECK(taxis_kernel_w(kinds[k], 1.0001 * h, h) == 0.0);
        }
    }
}

/* dW/dr against central differences, away from the q = 1/2 seam. */
static void test_kernel_gradient(void)
{
    enum taxis_kernel_kind kinds[] = { TAXIS_KERNEL_CUBIC, TAXIS_KERNEL_WENDLAND, TAXIS_KERNEL_GAUSSIAN,
                                       TAXIS_KERNEL_SPIKY };
    double h = 0.2;
    for (size_t k = 0; k < 4; k++) {
        for (double q = 0.05; q < 0.99; q += 0.07) {
            double r = q * h, e = 1e-7;
            double fd = (taxis_kernel_w(kinds[k], r + e, h) - taxis_kernel_w(kinds[k], r - e, h)) / (2 * e);
            double an = taxis_kernel_dwdr(kinds[k], r, h);
            CHECK_NEAR(an, fd, 1e-5 * (fabs(fd) + 1.0));
        }
    }
}

/* The spiky kernel's gradient does not vanish at r = 0 (the cubic's does):
 * two agents 1e-4 apart among a lattice feel a repulsion of order Da/h with
 * agents.diffusion_kernel = spiky, and almost none with the cubic. */
static void scene_base(struct taxis_scene *s);
static void test_spiky_repulsion(void)
{
    CHECK_NEAR(taxis_kernel_dwdr(TAXIS_KERNEL_SPIKY, 0.0, 0.1), -30.0 / (M_PI * 1e-3), 1e-9);
    CHECK(taxis_kernel_dwdr(TAXIS_KERNEL_CUBIC, 0.0, 0.1) == 0.0);
    double speed[2];
    for (int spiky = 0; spiky <= 1; spiky++) {
        struct taxis_scene s;
        scene_base(&s);
        int L = 10;
        s.count = L * L + 1;
        s.mass = 1.0 / s.count;
        s.sensitivity = 0.0;
        s.boundary = TAXIS_PERIODIC;
        s.diffusion_kernel = spiky ? TAXIS_KERNEL_SPIKY : TAXIS_KERNEL_SAME;
        struct taxis_sim *sim = taxis_sim_create(&s, err, sizeof err);
        CHECK(sim != NULL);
        if (!sim) return;
        for (int k = 0; k < L * L; k++) {
            sim->x[k] = -0.45 + 0.1 * (k % L);
            sim->y[k] = -0.45 + 0.1 * (k / L);
        }
        sim->x[L * L] = sim->x[0] + 1e-4;       /* a close pair */
        sim->y[L * L] = sim->y[0];
        CHECK(taxis_sim_step(sim, err, sizeof err) == 0);
        speed[spiky] = fabs(sim->ax[L * L]);
        CHECK(sim->ax[L * L] > 0.0);          /* pushed away from its partner, +x */
        taxis_sim_free(sim);
    }
    fprintf(stderr, "close pair |A|: cubic %.3g, spiky %.3g\n", speed[0], speed[1]);
    CHECK(speed[1] > 100.0 * speed[0]);
}

static void scene_base(struct taxis_scene *s)
{
    taxis_scene_defaults(s);
    s->render = 0;
    s->video = 0;
    s->detection = 0;
}

/* Agents on a periodic L x L lattice of spacing d: h_i is the nu-th
 * neighbour distance (square lattice shells: 4 at d, 4 at sqrt2 d, 4 at 2d,
 * 8 at sqrt5 d), and u_i the lattice mass density m/d^2 up to the kernel's
 * lattice-sum error. */
static void test_lattice(void)
{
    int L = 40;
    struct taxis_scene s;
    scene_base(&s);
    s.count = L * L;
    s.mass = 1.0 / (L * L);
    s.boundary = TAXIS_PERIODIC;
    struct { int nu; double shell; } cases[] = { { 4, 1.0 }, { 8, sqrt(2.0) }, { 12, 2.0 }, { 20, sqrt(5.0) } };
    for (size_t c = 0; c < 4; c++) {
        s.neighbours = cases[c].nu;
        struct taxis_sim *sim = taxis_sim_create(&s, err, sizeof err);
        CHECK(sim != NULL);
        if (!sim) return;
        double d = 2.0 * s.half_width / L;
        for (int iy = 0; iy < L; iy++)
            for (int ix = 0; ix < L; ix++) {
                sim->x[iy * L + ix] = -s.half_width + (ix + 0.5) * d;
                sim->y[iy * L + ix] = -s.half_width + (iy + 0.5) * d;
            }
        CHECK(taxis_sim_prepare(sim, err, sizeof err) == 0);
        double hmax = 0, hmin = 1e9, umax = 0, umin = 1e9;
        for (size_t i = 0; i < sim->n; i++) {
            hmax = fmax(hmax, sim->h[i]); hmin = fmin(hmin, sim->h[i]);
            umax = fmax(umax, sim->u[i]); umin = fmin(umin, sim->u[i]);
        }
        CHECK_REL(hmin, cases[c].shell * d, 1e-9);
        CHECK_REL(hmax, cases[c].shell * d, 1e-9);
        if (cases[c].nu == 20) {
            /* h = sqrt5 d: the cubic spline's lattice sum is within 1% */
            CHECK_REL(umin, s.mass / (d * d), 0.01);
            CHECK_REL(umax, s.mass / (d * d), 0.01);
        }
        taxis_sim_free(sim);
    }
}

/* Three agents, hand-computed. h_min = 0.25 > every pair distance fixes
 * h_i = 0.25; a = 0.5, reflecting walls, P = 10 (patch size 0.1), m = 1e-3,
 * Da = 0.01, chi = 0.1, alpha = Ds = beta = 0 so the signal set by hand is
 * what phase 6 reads. A = (0.05, 0.05), B = (0.15, 0.05), C = (0.05, 0.15);
 * one patch, (6, 6) centred at (0.15, 0.15), holds s = 2.
 *   sigma = 40 / (7 pi 0.25^2) = 29.102618165375148
 *   |AB| = |AC| = 0.1: q = 0.4, W = sigma (1 - 6q^2 + 6q^3) = 0.424 sigma,
 *                      dW/dq = sigma (-12q + 18q^2) = -1.92 sigma
 *   |BC| = 0.1 sqrt2: q = 0.565685, W = 2 sigma (1-q)^3 = 0.163848778 sigma,
 *                      dW/dq = -6 sigma (1-q)^2 = -1.131774901 sigma
 *   u_A = m sigma (1 + 2 * 0.424) = 0.05378163836961327
 *   u_B = u_C = m sigma (1 + 0.424 + 0.163848778) = 0.04621055670030084
 *   A_A = -(Da/u_A) m (1.92 sigma / h) (1, 1) = -Da 1.92 / (1.848 h) (1, 1)
 *       = (-0.04155844155844155, -0.04155844155844155)
 *   V_A = chi s vol (-dW/dq / h) sigma (1/sqrt2) (1, 1), patch at distance
 *         0.1 sqrt2 toward +x,+y: = (0.18632327483163405, same)
 *   A_B: from A (x_B - x_A = (0.1, 0)): m (-1.92 sigma/h)(1, 0);
 *        from C (x_B - x_C = (0.1, -0.1), r = 0.141421): m (-1.131775 sigma/h)(0.707107, -0.707107)
 *        sum = m sigma / h (-1.92 - 0.800284, 0.800284);
 *        A_B = -(Da / u_B) * that = Da / (h (1.587848778)) (2.720284, -0.800284)
 */
static void test_hand_case(void)
{
    struct taxis_scene s;
    scene_base(&s);
    s.count = 3;
    s.mass = 1e-3;
    s.boundary = TAXIS_REFLECT;
    s.neighbours = 1;
    s.h_min = 0.25;
    s.patches = 10;
    s.diffusivity = 0.01;
    s.sensitivity = 0.1;
    s.production = 0.0;
    s.signal_diffusivity = 0.0;
    s.evaporation = 0.0;
    s.dt = 1e-3;
    struct taxis_sim *sim = taxis_sim_create(&s, err, sizeof err);
    CHECK(sim != NULL);
    if (!sim) return;
    double px[3] = { 0.05, 0.15, 0.05 }, py[3] = { 0.05, 0.05, 0.15 };
    memcpy(sim->x, px, sizeof px);
    memcpy(sim->y, py, sizeof py);
    sim->signal->s[6 * 10 + 6] = 2.0;
    CHECK(taxis_sim_step(sim, err, sizeof err) == 0);
    double sigma = 40.0 / (7.0 * M_PI * 0.0625);
    CHECK_NEAR(sigma, 29.102618165375148, 1e-12);
    CHECK_REL(sim->u[0], 0.05378163836961327, 1e-12);
    CHECK_REL(sim->u[1], 0.04621055670030084, 1e-12);
    CHECK_REL(sim->u[2], 0.04621055670030084, 1e-12);
    CHECK_REL(sim->ax[0], -0.04155844155844155, 1e-12);
    CHECK_REL(sim->ay[0], -0.04155844155844155, 1e-12);
    CHECK_REL(sim->vx[0], 0.18632327483163405, 1e-9);
    CHECK_REL(sim->vy[0], 0.18632327483163405, 1e-9);
    double wbc = 1.131774900609143 * sqrt(0.5);
    double ub = 1.0 + 0.424 + 0.16384877833705944;
    CHECK_REL(sim->ax[1], 0.01 / (0.25 * ub) * (1.92 + wbc), 1e-9);
    CHECK_REL(sim->ay[1], 0.01 / (0.25 * ub) * (-wbc), 1e-9);
    /* the move: x = x_before + dt (V + A) */
    CHECK_NEAR(sim->x[0], 0.05 + 1e-3 * (0.18632327483163405 - 0.04155844155844155), 1e-15);
    taxis_sim_free(sim);
}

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
                    if (periodic) { dx -= 2 * a * round(dx / (2 * a)); dy -= 2 * a * round(dy / (2 * a)); }
                    d2[m++] = dx * dx + dy * dy;
                }
                /* 20th smallest by partial selection sort */
                for (size_t k = 0; k < 20; k++)
                    for (size_t j = k + 1; j < m; j++)
                        if (d2[j] < d2[k]) { double t = d2[k]; d2[k] = d2[j]; d2[j] = t; }
                double h = sqrt(d2[19]);
                if (fabs(z.h - h) > 1e-15) bad_h++;
                size_t within = 0;
                for (size_t j = 0; j < m; j++) if (sqrt(d2[j]) <= z.h) within++;
                if (within != z.count) bad_set++;
            }
            CHECK(bad_h == 0);
            if (bad_set) fprintf(stderr, "periodic %d clustered %d: %d bad sets\n", periodic, clustered, bad_set);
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
            if (kind == 2) {                /* 50 x 50 lattice */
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
                    if (d2[j] < d2[k]) { double t = d2[k]; d2[k] = d2[j]; d2[j] = t; }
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
    free(x); free(y); free(d2); free(guess); free(h); free(count);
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
        if (i % 4 == 3) {               /* on the point of an earlier agent */
            size_t j = (size_t)(taxis_rng_uniform(&rng) * (double)i);
            x[i] = x[j];
            y[i] = y[j];
        } else if (i % 8 == 1) {        /* a clump: one bucket of the sort's first pass holds it */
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
                    if (d < best[k]) { double tmp = best[k]; best[k] = d; d = tmp; }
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

/* NetLogo diffusion conserves the total with beta = 0 and no agents, for
 * both boundaries; a spike hands exactly Ds/8 to each neighbour. */
static void test_netlogo_conservation(void)
{
    for (int periodic = 0; periodic <= 1; periodic++) {
        struct taxis_signal *g = taxis_signal_create(37, 0.5, periodic);
        struct taxis_rng rng;
        taxis_rng_seed(&rng, 3);
        for (int p = 0; p < 37 * 37; p++) g->s[p] = taxis_rng_uniform(&rng);
        g->s[0] = 50.0;              /* a corner spike exercises the walls */
        double before = taxis_signal_total(g);
        for (int k = 0; k < 200; k++) taxis_signal_diffuse_netlogo(g, 0.2);
        CHECK_REL(taxis_signal_total(g), before, 1e-12);
        taxis_signal_free(g);
    }
    struct taxis_signal *g = taxis_signal_create(9, 0.5, 0);
    g->s[4 * 9 + 4] = 8.0;
    taxis_signal_diffuse_netlogo(g, 0.2);
    CHECK_NEAR(g->s[4 * 9 + 4], 8.0 * 0.8, 1e-15);
    CHECK_NEAR(g->s[3 * 9 + 3], 8.0 * 0.2 / 8.0, 1e-15);
    CHECK_NEAR(g->s[4 * 9 + 5], 8.0 * 0.2 / 8.0, 1e-15);
    CHECK_NEAR(g->s[4 * 9 + 6], 0.0, 0.0);
    /* corner with walls: 5 of its 8 shares stay */
    memset(g->s, 0, 81 * sizeof *g->s);
    g->s[0] = 8.0;
    taxis_signal_diffuse_netlogo(g, 0.2);
    CHECK_NEAR(g->s[0], 8.0 * (0.8 + 5 * 0.025), 1e-15);
    CHECK_NEAR(g->s[1], 0.2, 1e-15);
    taxis_signal_free(g);
    /* pde diffusion conserves too (zero-flux walls, and the torus) */
    for (int periodic = 0; periodic <= 1; periodic++) {
        struct taxis_signal *q = taxis_signal_create(20, 0.5, periodic);
        q->s[0] = 1.0;
        q->s[55] = 3.0;
        double before = taxis_signal_total(q);
        taxis_signal_diffuse_pde(q, 0.2, 1e-3, taxis_signal_pde_substeps(0.2, 1e-3, q->delta));
        CHECK_REL(taxis_signal_total(q), before, 1e-12);
        taxis_signal_free(q);
    }
}

/* k = smallest integer with (dt/k) Ds / delta^2 <= 1/4. */
static void test_pde_substeps(void)
{
    /* dt Ds / delta^2 = 1e-3 * 0.2 / 1e-4 = 2 -> k = 8 */
    CHECK(taxis_signal_pde_substeps(0.2, 1e-3, 0.01) == 8);
    /* 1e-3 * 0.2 / 4e-4 = 0.5 -> 2 */
    CHECK(taxis_signal_pde_substeps(0.2, 1e-3, 0.02) == 2);
    /* P = 33: delta = 1/33, ratio 0.2178 -> 1 */
    CHECK(taxis_signal_pde_substeps(0.2, 1e-3, 1.0 / 33.0) == 1);
    /* P = 256: delta = 1/256, ratio 13.1072 -> 53 (52 gives 0.25206) */
    CHECK(taxis_signal_pde_substeps(0.2, 1e-3, 1.0 / 256.0) == 53);
    /* exactly on the limit: ratio 0.25 -> 1 */
    CHECK(taxis_signal_pde_substeps(0.25, 1.0, 1.0) == 1);
    for (int P = 5; P < 400; P += 17) {
        double d = 1.0 / P;
        int k = taxis_signal_pde_substeps(0.2, 1e-3, d);
        CHECK((1e-3 / k) * 0.2 / (d * d) <= 0.25);
        CHECK(k == 1 || (1e-3 / (k - 1)) * 0.2 / (d * d) > 0.25);
    }
}

/* taxis info and the run count the same sub-steps: one rule, no tolerance of
 * its own in either. Near the limit, dt Ds / delta^2 = 2.0000000001 needs 9
 * (8 give a ratio just above 1/4). */
static void test_pde_substeps_info_equals_run(void)
{
    struct taxis_scene s;
    taxis_scene_defaults(&s);
    s.scheme = TAXIS_SCHEME_PDE;
    s.half_width = 0.5;
    s.patches = 100;
    s.dt = 1e-3;
    const double ratios[] = { 2.0000000001, 2.0, 0.5, 0.25, 0.2500000001, 13.1072, 1e-3 };
    for (size_t i = 0; i < sizeof ratios / sizeof *ratios; i++) {
        const double delta = taxis_scene_patch_size(&s);
        s.signal_diffusivity = ratios[i] * delta * delta / s.dt;
        const int run = taxis_signal_pde_substeps(s.signal_diffusivity, s.dt, delta);
        CHECK(taxis_scene_pde_substeps(&s) == run);
    }
    s.signal_diffusivity = 2.0000000001 * 1e-4 / 1e-3;
    CHECK(taxis_signal_pde_substeps(s.signal_diffusivity, s.dt, 0.01) == 9);
    CHECK(taxis_scene_pde_substeps(&s) == 9);
}

static double spread(const struct taxis_sim *sim)
{
    double mx = 0, my = 0, s2 = 0;
    for (size_t i = 0; i < sim->n; i++) { mx += sim->x[i]; my += sim->y[i]; }
    mx /= sim->n;
    my /= sim->n;
    for (size_t i = 0; i < sim->n; i++)
        s2 += (sim->x[i] - mx) * (sim->x[i] - mx) + (sim->y[i] - my) * (sim->y[i] - my);
    return s2 / sim->n;
}

/* docs/MODEL.md section 7: with chi = 0 the spread of a kernel-resolved
 * Gaussian blob grows by 4 Da t (within 10%) while far from the walls. */
static void test_spread_law(void)
{
    struct taxis_scene s;
    scene_base(&s);
    s.count = 1500;
    s.mass = 1.0 / 1500;
    s.sensitivity = 0.0;
    s.diffusivity = 1e-2;
    s.boundary = TAXIS_REFLECT;
    s.dt = 1e-3;
    struct taxis_sim *sim = taxis_sim_create(&s, err, sizeof err);
    CHECK(sim != NULL);
    if (!sim) return;
    struct taxis_rng rng;
    taxis_rng_seed(&rng, 11);
    for (size_t i = 0; i < sim->n; i++) {
        double u1 = taxis_rng_uniform(&rng), u2 = taxis_rng_uniform(&rng);
        double r = 0.08 * sqrt(-2.0 * log(1.0 - u1));
        sim->x[i] = r * cos(2 * M_PI * u2);
        sim->y[i] = r * sin(2 * M_PI * u2);
    }
    double s0 = spread(sim);
    int steps = 200;
    for (int k = 0; k < steps; k++) CHECK(taxis_sim_step(sim, err, sizeof err) == 0);
    double ratio = (spread(sim) - s0) / (4.0 * s.diffusivity * steps * s.dt);
    fprintf(stderr, "spread law: growth / (4 Da t) = %.4f\n", ratio);
    CHECK(ratio > 0.9 && ratio < 1.1);
    taxis_sim_free(sim);
}

/* An aggregating run (paper parameters, clamped moves) never leaves an
 * agent outside the domain, for either boundary, and keeps its mass. */
static void test_containment(void)
{
    for (int b = 0; b <= 1; b++) {
        struct taxis_scene s;
        scene_base(&s);
        s.count = 600;
        s.mass = 1.0 / 600;
        s.boundary = b ? TAXIS_REFLECT : TAXIS_PERIODIC;
        s.sensitivity = 5.0;             /* strong pull: agents race to the walls too */
        s.patches = 20;
        s.cfl_action = TAXIS_CFL_CLAMP;
        s.h_min = 0.03;                  /* keeps the clumps from collapsing to points */
        s.dt = 1e-2;
        struct taxis_sim *sim = taxis_sim_create(&s, err, sizeof err);
        CHECK(sim != NULL);
        if (!sim) return;
        int outside = 0;
        for (int k = 0; k < 60; k++) {
            if (taxis_sim_step(sim, err, sizeof err) != 0) {
                fprintf(stderr, "containment: %s\n", err);
                CHECK(0);
                break;
            }
            for (size_t i = 0; i < sim->n; i++) {
                double a = s.half_width;
                if (b ? (fabs(sim->x[i]) > a || fabs(sim->y[i]) > a)
                      : (sim->x[i] < -a || sim->x[i] >= a || sim->y[i] < -a || sim->y[i] >= a))
                    outside++;
            }
            CHECK_REL(sim->stats.mass, 1.0, 1e-12);
        }
        CHECK(outside == 0);
        taxis_sim_free(sim);
    }
}

/* The CFL guard stops an unstable run naming the step and the agent. */
static void test_cfl_stop(void)
{
    struct taxis_scene s;
    scene_base(&s);
    s.count = 400;
    s.mass = 1.0 / 400;
    s.sensitivity = 50.0;
    s.dt = 0.05;
    struct taxis_sim *sim = taxis_sim_create(&s, err, sizeof err);
    int rc = 0;
    for (int k = 0; k < 50 && rc == 0; k++) rc = taxis_sim_step(sim, err, sizeof err);
    CHECK(rc == -1);
    CHECK(strstr(err, "Courant number") != NULL);
    CHECK(strstr(err, "at agent") != NULL);
    CHECK(strstr(err, "step ") == err);
    taxis_sim_free(sim);
}

/* Same scene and seed, 1, 2 and 3 threads: identical bits (detection on). */
static void test_threads_identical(void)
{
    struct taxis_scene s;
    scene_base(&s);
    s.count = 2000;
    s.mass = 1.0 / 2000;
    s.detection = 1;
    s.learn_after = 5;
    s.cfl_action = TAXIS_CFL_CLAMP;
    /* 1, 2 and 3 threads (3: stretches of the shared loops, share.h, that
     * do not split the work in halves; on 2 cores, oversubscribed) */
    enum { RUNS = 3 };
    struct taxis_sim *sims[RUNS];
    for (int t = 0; t < RUNS; t++) {
        omp_set_num_threads(t + 1);
        sims[t] = taxis_sim_create(&s, err, sizeof err);
        CHECK(sims[t] != NULL);
        if (!sims[t]) return;
        for (int k = 0; k < 30; k++) CHECK(taxis_sim_step(sims[t], err, sizeof err) == 0);
    }
    size_t n = sims[0]->n;
    for (int t = 1; t < RUNS; t++) {
        CHECKF(memcmp(sims[0]->x, sims[t]->x, n * sizeof(double)) == 0, "%d threads", t + 1);
        CHECKF(memcmp(sims[0]->y, sims[t]->y, n * sizeof(double)) == 0, "%d threads", t + 1);
        CHECKF(memcmp(sims[0]->u, sims[t]->u, n * sizeof(double)) == 0, "%d threads", t + 1);
        CHECKF(memcmp(sims[0]->signal->s, sims[t]->signal->s, (size_t)s.patches * s.patches * sizeof(double)) == 0,
               "%d threads", t + 1);
        CHECK(taxis_detect_link_count(sims[0]->detect) == taxis_detect_link_count(sims[t]->detect));
        CHECK(memcmp(taxis_detect_states(sims[0]->detect), taxis_detect_states(sims[t]->detect), n * sizeof(int)) == 0);
    }
    omp_set_num_threads(2);
    for (int t = 0; t < RUNS; t++) taxis_sim_free(sims[t]);
}

/* The zone lists handed to detection (a CSR laid out with room from the
 * last step, lists that outgrow their slot placed afterwards) hold, for
 * every agent, exactly the others within h_i, ascending -- checked against
 * brute force on a run whose zones jump from ~20 to ~60 agents (h_min set
 * after a few steps, so every slot overflows once). */
static int cmp_int(const void *a, const void *b)
{
    const int x = *(const int *)a, y = *(const int *)b;
    return (x > y) - (x < y);
}

static void test_zone_lists(void)
{
    struct taxis_scene s;
    scene_base(&s);
    s.count = 3000;
    s.mass = 1.0 / 3000;
    s.detection = 1;
    s.learn_after = 1;
    s.cfl_action = TAXIS_CFL_CLAMP;
    struct taxis_sim *sim = taxis_sim_create(&s, err, sizeof err);
    CHECK(sim != NULL);
    if (!sim) return;
    for (int k = 0; k < 6; k++) CHECK(taxis_sim_step(sim, err, sizeof err) == 0);
    /* zones of ~28 (some lists outgrow their slot, some not), then ~60 (all
     * do): each time rebuild at the current positions and compare */
    double hmins[2] = { 0.055, 0.08 };
    for (int c = 0; c < 2; c++) {
        sim->scene.h_min = hmins[c];
        CHECK(taxis_sim_prepare(sim, err, sizeof err) == 0);
        int bad = 0;
        double a = s.half_width;
        for (size_t i = 0; i < sim->n && bad < 5; i++) {
            /* the list in the search's order: sorted here, then it must
             * hold exactly the agents with r <= h_i (r the minimum image
             * distance as detection computes it), each once */
            size_t b = sim->nbr_start[i], e = sim->nbr_end[i], m = 0;
            if (e > sim->nbr_start[i + 1]) { bad++; continue; }
            qsort(sim->nbr + b, e - b, sizeof *sim->nbr, cmp_int);
            for (size_t k = b + 1; k < e; k++) if (sim->nbr[k - 1] >= sim->nbr[k]) bad++;
            for (size_t j = 0; j < sim->n; j++) {
                if (j == i) continue;
                double dx = sim->x[i] - sim->x[j], dy = sim->y[i] - sim->y[j];
                dx -= 2 * a * round(dx / (2 * a));
                dy -= 2 * a * round(dy / (2 * a));
                if (sqrt(dx * dx + dy * dy) <= sim->h[i]) {
                    if (b + m >= e || sim->nbr[b + m] != (int)j) { bad++; break; }
                    m++;
                }
            }
            if (b + m != e) bad++;
        }
        CHECK(bad == 0);
    }
    taxis_sim_free(sim);
}

/* share.h: every item of [0, m) taken exactly once, whatever the team (also
 * larger than the stretches allocated, and m < threads); the order of the
 * takes, played by one thread: each thread its own stretch from the front,
 * then the back of the stretch with the most left; and in a real team, a
 * thread done early takes items off the back of a slow thread's stretch. */
static void test_share(void)
{
    const size_t ms[] = { 0, 1, 3, 1000, 100003 };
    const int teams[] = { 1, 2, 3, 4 }, caps[] = { 2, 4 };
    for (size_t ci = 0; ci < 2; ci++) {
        struct taxis_share *sh = taxis_share_create(caps[ci]);
        CHECK(sh != NULL);
        if (!sh) return;
        for (size_t mi = 0; mi < sizeof ms / sizeof *ms; mi++) {
            const size_t m = ms[mi];
            int *seen = calloc(m + 1, sizeof *seen);
            for (size_t ti = 0; ti < sizeof teams / sizeof *teams; ti++) {
                memset(seen, 0, (m + 1) * sizeof *seen);
                int tn = 0;
                #pragma omp parallel num_threads(teams[ti])
                {
                    const int t = omp_get_thread_num();
                    #pragma omp single
                    {
                        tn = omp_get_num_threads();
                        taxis_share_reset(sh, m, tn);
                    }
                    long k;
                    while ((k = taxis_share_next(sh, t)) >= 0) {
                        if (k < (long)m) {
                            #pragma omp atomic
                            seen[k]++;
                        } else {
                            #pragma omp atomic
                            seen[m]++;       /* out of range */
                        }
                    }
                }
                size_t bad = 0;
                for (size_t k = 0; k < m; k++) bad += seen[k] != 1;
                CHECKF(bad == 0 && seen[m] == 0, "m %zu, team %d, cap %d: %zu items not taken once, %d out of range",
                       m, tn, caps[ci], bad, seen[m]);
            }
            free(seen);
        }
        taxis_share_free(sh);
    }
    /* the policy, thread by thread: 10 items in 3 stretches [0,3) [3,6) [6,10) */
    {
        struct taxis_share *sh = taxis_share_create(3);
        CHECK(sh != NULL);
        if (!sh) return;
        taxis_share_reset(sh, 10, 3);
        const int who[] = { 0, 1, 2, 2, 2, 2, 2, 1, 1, 1, 0 };
        /* thread 2 done: [1,3) and [4,6) have most (a tie: the first), and
         * once thread 1 has done its own, [1,2) is left */
        const long want[] = { 0, 3, 6, 7, 8, 9, 2, 4, 5, 1, -1 };
        for (size_t k = 0; k < sizeof who / sizeof *who; k++) {
            long got = taxis_share_next(sh, who[k]);
            CHECKF(got == want[k], "take %zu by thread %d: %ld, want %ld", k, who[k], got, want[k]);
        }
        taxis_share_free(sh);
    }
    /* stealing: thread 0 is slow (once it has its first item, it waits for
     * thread 1 to finish its own stretch), so thread 1 must take items from
     * the back of stretch 0 */
    struct taxis_share *sh = taxis_share_create(2);
    CHECK(sh != NULL);
    if (!sh) return;
    const size_t m = 64;
    int owner[64];
    int started0 = 0, done1 = 0;
    #pragma omp parallel num_threads(2)
    {
        const int t = omp_get_thread_num(), two = omp_get_num_threads() == 2;
        #pragma omp single
        taxis_share_reset(sh, m, omp_get_num_threads());
        for (int d = !two || t == 0; !d;) {    /* thread 1: after thread 0's first take */
            #pragma omp atomic read
            d = started0;
        }
        long k, got = 0;
        while ((k = taxis_share_next(sh, t)) >= 0) {
            owner[k] = t;
            if (t == 0 && got++ == 0 && two) {
                #pragma omp atomic write
                started0 = 1;
                for (int d = 0; !d;) {
                    #pragma omp atomic read
                    d = done1;
                }
            }
            if (t == 1 && k == 32 + 31) {  /* its own stretch's last */
                #pragma omp atomic write
                done1 = 1;
            }
        }
    }
    int stolen = 0;
    for (size_t k = 1; k < 32; k++) stolen += owner[k] == 1;
    CHECKF(stolen > 0 && owner[0] == 0, "thread 1 took %d of stretch 0's items", stolen);
    taxis_share_free(sh);
}

/* A non-finite value stops the step with a message naming the smallest
 * patch that has one, whatever the thread count: 200 x 200 patches, so the
 * check runs on the threads (a reduction to the smallest index), with the
 * two bad patches in different threads' halves. */
static void test_nonfinite_stop(void)
{
    struct taxis_scene s;
    scene_base(&s);
    s.count = 5000;
    s.mass = 1.0 / 5000;
    s.patches = 200;
    for (int t = 1; t <= 2; t++) {
        omp_set_num_threads(t);
        struct taxis_sim *sim = taxis_sim_create(&s, err, sizeof err);
        CHECK(sim != NULL);
        if (!sim) return;
        /* the netlogo diffusion spreads each to its eight neighbours, the
         * first of which is one row and one column before it: patch 3050
         * (column 50 of row 15) makes 3050 - P - 1 the first bad one */
        const int P = s.patches;
        sim->signal->s[30050] = INFINITY;
        sim->signal->s[3050] = NAN;
        CHECK(taxis_sim_step(sim, err, sizeof err) == -1);
        char want[64];
        snprintf(want, sizeof want, "step 1: non-finite signal at patch %d ", 3050 - P - 1);
        CHECKF(strstr(err, want) == err, "%d thread(s): %s", t, err);
        taxis_sim_free(sim);
    }
    omp_set_num_threads(2);
}

int main(void)
{
    test_kernel_normalisation();
    test_kernel_gradient();
    test_spiky_repulsion();
    test_lattice();
    test_hand_case();
    test_neighbours_brute_force();
    test_zone_guesses();
    test_netlogo_conservation();
    test_pde_substeps();
    test_pde_substeps_info_equals_run();
    test_spread_law();
    test_containment();
    test_cfl_stop();
    test_nonfinite_stop();
    test_threads_identical();
    test_sort_threads();
    test_zone_lists();
    test_share();
    if (check_failures) fprintf(stderr, "test_model: %d failures\n", check_failures);
    return check_failures ? 1 : 0;
}
