/* test_sim: the step (docs/MODEL.md 2, 5, 7): lattice densities and zone radii, a
 * hand-computed three-agent case, the 4 Da t spreading law, domain
 * containment, the CFL and non-finite stops, bit-identical results across
 * thread counts, the zone lists handed to detection, the sharing of a
 * loop's items among threads by stretches, and the interrupt flag. */
#include <math.h>
#include <omp.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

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

static char err[2048];

static void scene_base(struct taxis_scene *s)
{
    taxis_scene_defaults(s);
    s->render = 0;
    s->video = 0;
    s->model.detection = 0;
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
    s.model.count = L * L;
    s.model.mass = 1.0 / (L * L);
    s.model.boundary = TAXIS_PERIODIC;
    struct {
        int nu;
        double shell;
    } cases[] = { { 4, 1.0 }, { 8, sqrt(2.0) }, { 12, 2.0 }, { 20, sqrt(5.0) } };
    for (size_t c = 0; c < 4; c++) {
        s.model.neighbours = cases[c].nu;
        struct taxis_sim *sim = taxis_sim_create(&s, err, sizeof err);
        CHECK(sim != NULL);
        if (!sim) return;
        double d = 2.0 * s.model.half_width / L;
        for (int iy = 0; iy < L; iy++)
            for (int ix = 0; ix < L; ix++) {
                sim->x[iy * L + ix] = -s.model.half_width + (ix + 0.5) * d;
                sim->y[iy * L + ix] = -s.model.half_width + (iy + 0.5) * d;
            }
        CHECK(taxis_sim_prepare(sim, err, sizeof err) == 0);
        double hmax = 0, hmin = 1e9, umax = 0, umin = 1e9;
        for (size_t i = 0; i < sim->n; i++) {
            hmax = fmax(hmax, sim->h[i]);
            hmin = fmin(hmin, sim->h[i]);
            umax = fmax(umax, sim->u[i]);
            umin = fmin(umin, sim->u[i]);
        }
        CHECK_REL(hmin, cases[c].shell * d, 1e-9);
        CHECK_REL(hmax, cases[c].shell * d, 1e-9);
        if (cases[c].nu == 20) {
            /* h = sqrt5 d: the cubic spline's lattice sum is within 1% */
            CHECK_REL(umin, s.model.mass / (d * d), 0.01);
            CHECK_REL(umax, s.model.mass / (d * d), 0.01);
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
    s.model.count = 3;
    s.model.mass = 1e-3;
    s.model.boundary = TAXIS_REFLECT;
    s.model.neighbours = 1;
    s.model.h_min = 0.25;
    s.model.patches = 10;
    s.model.diffusivity = 0.01;
    s.model.sensitivity = 0.1;
    s.model.production = 0.0;
    s.model.signal_diffusivity = 0.0;
    s.model.evaporation = 0.0;
    s.model.dt = 1e-3;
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

static double spread(const struct taxis_sim *sim)
{
    double mx = 0, my = 0, s2 = 0;
    for (size_t i = 0; i < sim->n; i++) {
        mx += sim->x[i];
        my += sim->y[i];
    }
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
    s.model.count = 1500;
    s.model.mass = 1.0 / 1500;
    s.model.sensitivity = 0.0;
    s.model.diffusivity = 1e-2;
    s.model.boundary = TAXIS_REFLECT;
    s.model.dt = 1e-3;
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
    double ratio = (spread(sim) - s0) / (4.0 * s.model.diffusivity * steps * s.model.dt);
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
        s.model.count = 600;
        s.model.mass = 1.0 / 600;
        s.model.boundary = b ? TAXIS_REFLECT : TAXIS_PERIODIC;
        s.model.sensitivity = 5.0; /* strong pull: agents race to the walls too */
        s.model.patches = 20;
        s.model.cfl_action = TAXIS_CFL_CLAMP;
        s.model.h_min = 0.03; /* keeps the clumps from collapsing to points */
        s.model.dt = 1e-2;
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
                double a = s.model.half_width;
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
    s.model.count = 400;
    s.model.mass = 1.0 / 400;
    s.model.sensitivity = 50.0;
    s.model.dt = 0.05;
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
    s.model.count = 2000;
    s.model.mass = 1.0 / 2000;
    s.model.detection = 1;
    s.model.learn_after = 5;
    s.model.cfl_action = TAXIS_CFL_CLAMP;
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
        CHECKF(memcmp(sims[0]->signal->s, sims[t]->signal->s,
                      (size_t)s.model.patches * s.model.patches * sizeof(double)) == 0,
               "%d threads", t + 1);
        CHECK(taxis_detect_link_count(sims[0]->detect) == taxis_detect_link_count(sims[t]->detect));
        CHECK(memcmp(taxis_detect_states(sims[0]->detect), taxis_detect_states(sims[t]->detect),
                     n * sizeof(int)) == 0);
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
    s.model.count = 3000;
    s.model.mass = 1.0 / 3000;
    s.model.detection = 1;
    s.model.learn_after = 1;
    s.model.cfl_action = TAXIS_CFL_CLAMP;
    struct taxis_sim *sim = taxis_sim_create(&s, err, sizeof err);
    CHECK(sim != NULL);
    if (!sim) return;
    for (int k = 0; k < 6; k++) CHECK(taxis_sim_step(sim, err, sizeof err) == 0);
    /* zones of ~28 (some lists outgrow their slot, some not), then ~60 (all
     * do): each time rebuild at the current positions and compare */
    double hmins[2] = { 0.055, 0.08 };
    for (int c = 0; c < 2; c++) {
        sim->model.h_min = hmins[c];
        CHECK(taxis_sim_prepare(sim, err, sizeof err) == 0);
        int bad = 0;
        double a = s.model.half_width;
        for (size_t i = 0; i < sim->n && bad < 5; i++) {
            /* the list in the search's order: sorted here, then it must
             * hold exactly the agents with r <= h_i (r the minimum image
             * distance as detection computes it), each once */
            size_t b = sim->work->nbr_start[i], e = sim->work->nbr_end[i], m = 0;
            if (e > sim->work->nbr_start[i + 1]) {
                bad++;
                continue;
            }
            qsort(sim->work->nbr + b, e - b, sizeof *sim->work->nbr, cmp_int);
            for (size_t k = b + 1; k < e; k++)
                if (sim->work->nbr[k - 1] >= sim->work->nbr[k]) bad++;
            for (size_t j = 0; j < sim->n; j++) {
                if (j == i) continue;
                double dx = sim->x[i] - sim->x[j], dy = sim->y[i] - sim->y[j];
                dx -= 2 * a * round(dx / (2 * a));
                dy -= 2 * a * round(dy / (2 * a));
                if (sqrt(dx * dx + dy * dy) <= sim->h[i]) {
                    if (b + m >= e || sim->work->nbr[b + m] != (int)j) {
                        bad++;
                        break;
                    }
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
                            seen[m]++; /* out of range */
                        }
                    }
                }
                size_t bad = 0;
                for (size_t k = 0; k < m; k++) bad += seen[k] != 1;
                CHECKF(bad == 0 && seen[m] == 0,
                       "m %zu, team %d, cap %d: %zu items not taken once, %d out of range", m, tn, caps[ci],
                       bad, seen[m]);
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
        for (int d = !two || t == 0; !d;) { /* thread 1: after thread 0's first take */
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
            if (t == 1 && k == 32 + 31) { /* its own stretch's last */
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
    s.model.count = 5000;
    s.model.mass = 1.0 / 5000;
    s.model.patches = 200;
    for (int t = 1; t <= 2; t++) {
        omp_set_num_threads(t);
        struct taxis_sim *sim = taxis_sim_create(&s, err, sizeof err);
        CHECK(sim != NULL);
        if (!sim) return;
        /* the netlogo diffusion spreads each to its eight neighbours, the
         * first of which is one row and one column before it: patch 3050
         * (column 50 of row 15) makes 3050 - P - 1 the first bad one */
        const int P = s.model.patches;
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

/* The interrupt flag (taxis_sim_set_interrupt). Clear, it changes no bit:
 * a run polling it against one without, detection and the pde scheme's
 * sub-steps on. Set from another thread 50 ms into a step that takes far
 * longer (zones of thousands of agents, wide in patches), the step
 * returns TAXIS_SIM_INTERRUPTED within a fraction of an uninterrupted
 * step, its count unchanged; set before, taxis_sim_prepare returns it. */
static atomic_int stop_flag;

static void *raise_later(void *arg)
{
    (void)arg;
    const struct timespec t = { 0, 50 * 1000 * 1000 };
    nanosleep(&t, NULL);
    atomic_store(&stop_flag, 1);
    return NULL;
}

static void test_interrupt(void)
{
    struct taxis_scene s;
    scene_base(&s);
    s.model.count = 2000;
    s.model.mass = 1.0 / 2000;
    s.model.detection = 1;
    s.model.learn_after = 2;
    s.model.scheme = TAXIS_SCHEME_PDE;
    s.model.signal_diffusivity = 0.5; /* several sub-steps a step */
    s.model.cfl_action = TAXIS_CFL_CLAMP;
    struct taxis_sim *a = taxis_sim_create(&s, err, sizeof err), *b = taxis_sim_create(&s, err, sizeof err);
    CHECK(a && b);
    if (!a || !b) return;
    atomic_store(&stop_flag, 0);
    taxis_sim_set_interrupt(b, &stop_flag);
    CHECK(taxis_sim_prepare(a, err, sizeof err) == 0 && taxis_sim_prepare(b, err, sizeof err) == 0);
    for (int k = 0; k < 12; k++) {
        CHECK(taxis_sim_step(a, err, sizeof err) == 0);
        CHECK(taxis_sim_step(b, err, sizeof err) == 0);
    }
    const size_t n = a->n;
    CHECK(memcmp(a->x, b->x, n * sizeof(double)) == 0 && memcmp(a->y, b->y, n * sizeof(double)) == 0);
    CHECK(memcmp(a->signal->s, b->signal->s, (size_t)s.model.patches * s.model.patches * sizeof(double)) ==
          0);
    CHECK(taxis_detect_link_count(a->detect) == taxis_detect_link_count(b->detect));
    CHECK(memcmp(taxis_detect_states(a->detect), taxis_detect_states(b->detect), n * sizeof(int)) == 0);
    taxis_sim_free(a);
    taxis_sim_free(b);

    /* long steps: every zone holds about a fifth of the agents, and there
     * are agents enough (doubled until it is so on this machine) that a
     * prepare and a step take a good part of a second */
    s.model.detection = 0;
    s.model.scheme = TAXIS_SCHEME_NETLOGO;
    s.model.signal_diffusivity = 0.5;
    s.model.h_min = 0.5;
    struct taxis_sim *sim = NULL;
    double whole = 0.0, t0; /* a prepare and a step */
    for (long count = 6000; count <= 96000; count *= 2) {
        s.model.count = count;
        s.model.mass = 1.0 / (double)count;
        sim = taxis_sim_create(&s, err, sizeof err);
        CHECK(sim != NULL);
        if (!sim) return;
        taxis_sim_set_interrupt(sim, &stop_flag);
        t0 = omp_get_wtime();
        CHECK(taxis_sim_prepare(sim, err, sizeof err) == 0);
        CHECK(taxis_sim_step(sim, err, sizeof err) == 0);
        whole = omp_get_wtime() - t0;
        if (whole > 0.4 || count == 96000) break;
        taxis_sim_free(sim);
    }
    pthread_t th;
    CHECK(pthread_create(&th, NULL, raise_later, NULL) == 0);
    t0 = omp_get_wtime();
    const int rc = taxis_sim_step(sim, err, sizeof err);
    const double part = omp_get_wtime() - t0;
    pthread_join(th, NULL);
    fprintf(stderr, "interrupt: a prepare and a step %.3f s, the interrupted step %.3f s\n", whole, part);
    CHECKF(rc == TAXIS_SIM_INTERRUPTED, "an interrupted step returned %d", rc);
    CHECKF(strstr(err, "step 2: interrupted") != NULL, "message '%s'", err);
    CHECK(sim->step == 1);
    /* 50 ms to the flag, a little more to the next poll; the uninterrupted
     * pair took several times that (a margin for a loaded machine) */
    CHECKF(part < 0.05 + 0.25 * whole, "interrupted after %.3f s; a prepare and a step took %.3f s", part,
           whole);
    CHECKF(whole > 0.3, "the steps are too short (%.3f s) to show an interrupt", whole);
    CHECK(taxis_sim_prepare(sim, err, sizeof err) == TAXIS_SIM_INTERRUPTED);
    taxis_sim_free(sim);
}

int main(void)
{
    test_lattice();
    test_hand_case();
    test_spread_law();
    test_containment();
    test_cfl_stop();
    test_nonfinite_stop();
    test_threads_identical();
    test_zone_lists();
    test_share();
    test_interrupt();
    if (check_failures) fprintf(stderr, "test_sim: %d failures\n", check_failures);
    return check_failures ? 1 : 0;
}
