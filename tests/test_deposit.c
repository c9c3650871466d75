/* test_deposit: the two readings of the netlogo signal deposit
 * (signal.deposit, docs/MODEL.md section 3). agent: every agent adds alpha u_i,
 * so a patch of k agents gains k alpha u; patch: an occupied patch gains
 * alpha max u_i once. Checked on the grid alone, on a frozen disc of agents
 * through the whole step, and for the same bits on 1 and 2 threads. */
#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "scene/scene_internal.h"
#include "taxis/sim.h"
#include "model/signal.h"
#include "model/sim_internal.h"

static char err[2048];

typedef void (*producer)(struct taxis_signal *g, size_t n, const double *x, const double *y, const double *u,
                         double alpha);

/* Does k agents of equal u on one patch add alpha u to it once (and nothing
 * elsewhere), for k = 1..12? Exact: alpha u is one rounding, the same for
 * any k when the deposit is made once. */
static int adds_once(producer produce)
{
    const double alpha = 0.3, u0 = 2.5;
    int ok = 1;
    for (size_t k = 1; k <= 12; k++) {
        struct taxis_signal *g = taxis_signal_create(10, 0.5, 1);
        double x[12], y[12], u[12];
        for (size_t i = 0; i < k; i++) { /* spread inside patch (3, 6) */
            x[i] = -0.5 + 0.31 + 0.005 * (double)i / 12.0;
            y[i] = -0.5 + 0.62 + 0.007 * (double)i / 12.0;
            u[i] = u0;
        }
        const size_t p = taxis_signal_patch_of(g, x[0], y[0]);
        produce(g, k, x, y, u, alpha);
        ok &= g->s[p] == alpha * u0;
        ok &= taxis_signal_total(g) == alpha * u0;
        taxis_signal_free(g);
    }
    return ok;
}

static void test_one_patch(void)
{
    CHECKF(adds_once(taxis_signal_produce_netlogo_patch), "patch reading adds k alpha u");
    /* the check discriminates: the agent reading adds k alpha u */
    CHECKF(!adds_once(taxis_signal_produce_netlogo), "agent reading passed the once-a-patch check");

    /* unequal densities: the largest counts, added to what the patch held;
     * a second patch with one agent, the other patches untouched */
    struct taxis_signal *g = taxis_signal_create(10, 0.5, 0);
    double x[4] = { 0.01, 0.02, 0.03, -0.41 }, y[4] = { 0.01, 0.05, 0.08, 0.33 };
    double u[4] = { 1.0, 3.0, 2.0, 0.5 };
    size_t p = taxis_signal_patch_of(g, x[0], y[0]), q = taxis_signal_patch_of(g, x[3], y[3]);
    CHECK(p == taxis_signal_patch_of(g, x[2], y[2]) && p != q);
    g->s[p] = 1.0;
    taxis_signal_produce_netlogo_patch(g, 4, x, y, u, 0.5);
    CHECK(g->s[p] == 1.0 + 0.5 * 3.0);
    CHECK(g->s[q] == 0.5 * 0.5);
    CHECK(taxis_signal_total(g) == 1.0 + 1.5 + 0.25);
    taxis_signal_free(g);
}

/* A disc of agents, frozen (Da = chi = 0), no diffusion or evaporation, so
 * the signal after one step is what the agents deposited: per patches whose
 * centre lies within 0.05 of the origin, `per` agents of mass M / k at
 * random places in the patch (k = per * those patches: the same density u
 * for every per). patch: the same mass for per = 4, 8, 16; agent: it
 * doubles with per. */
static double disc_deposit(int per, enum taxis_deposit reading)
{
    struct taxis_scene s;
    taxis_scene_defaults(&s);
    s.render = s.video = s.model.detection = 0;
    s.model.patches = 100;
    const double delta = 2.0 * s.model.half_width / s.model.patches, R = 0.05;
    int disc[400], nd = 0; /* the disc's patches, iy * P + ix */
    for (int iy = 0; iy < s.model.patches; iy++)
        for (int ix = 0; ix < s.model.patches; ix++) {
            double cx = -s.model.half_width + (ix + 0.5) * delta,
                   cy = -s.model.half_width + (iy + 0.5) * delta;
            if (cx * cx + cy * cy <= R * R && nd < 400) disc[nd++] = iy * s.model.patches + ix;
        }
    s.model.count = (long)per * nd;
    s.model.mass = 0.2 / (double)s.model.count;
    s.model.diffusivity = 0.0;
    s.model.sensitivity = 0.0;
    s.model.signal_diffusivity = 0.0;
    s.model.evaporation = 0.0;
    s.model.h_min = 0.12; /* u smooth over the disc */
    s.model.deposit = reading;
    struct taxis_sim *sim = taxis_sim_create(&s, err, sizeof err);
    CHECKF(sim != NULL, "%s", err);
    if (!sim) return NAN;
    struct taxis_rng rng;
    taxis_rng_seed(&rng, 11);
    for (size_t i = 0; i < sim->n; i++) {
        int p = disc[i / (size_t)per];
        sim->x[i] = -s.model.half_width + (p % s.model.patches + taxis_rng_uniform(&rng)) * delta;
        sim->y[i] = -s.model.half_width + (p / s.model.patches + taxis_rng_uniform(&rng)) * delta;
    }
    double x0 = sim->x[7];
    CHECKF(taxis_sim_step(sim, err, sizeof err) == 0, "%s", err);
    CHECK(sim->x[7] == x0); /* frozen */
    double total = taxis_signal_total(sim->signal);
    taxis_sim_free(sim);
    return total;
}

static void test_frozen_disc(void)
{
    const int per[3] = { 4, 8, 16 };
    double patch[3], agent[3];
    for (int j = 0; j < 3; j++) {
        patch[j] = disc_deposit(per[j], TAXIS_DEPOSIT_PATCH);
        agent[j] = disc_deposit(per[j], TAXIS_DEPOSIT_AGENT);
        printf("frozen disc, %2d agents a patch: deposit patch %.6g, agent %.6g\n", per[j], patch[j],
               agent[j]);
    }
    for (int j = 1; j < 3; j++) {
        CHECKF(fabs(patch[j] / patch[0] - 1.0) < 0.03, "patch: %d a patch deposit %.6g, %d a patch %.6g",
               per[j], patch[j], per[0], patch[0]);
        CHECKF(fabs(agent[j] / agent[0] / (double)(1 << j) - 1.0) < 0.03,
               "agent: %d a patch deposit %.6g, %d a patch %.6g", per[j], agent[j], per[0], agent[0]);
    }
}

/* The paper's setting with the patch reading, 2500 agents and 100 x 100
 * patches (both deposit loops on the threads), 40 steps: 1 and 2 threads
 * give the same bits, and not those of the agent reading. */
static struct taxis_sim *run_threads(int threads, enum taxis_deposit reading)
{
    struct taxis_scene s;
    taxis_scene_defaults(&s);
    s.render = s.video = s.model.detection = 0;
    s.model.h_min = 0.12;
    s.model.diffusion_kernel = TAXIS_KERNEL_SPIKY;
    s.model.deposit = reading;
    omp_set_num_threads(threads);
    struct taxis_sim *sim = taxis_sim_create(&s, err, sizeof err);
    CHECKF(sim != NULL, "%s", err);
    for (int k = 0; sim && k < 40; k++) CHECKF(taxis_sim_step(sim, err, sizeof err) == 0, "%s", err);
    return sim;
}

static void test_threads(void)
{
    struct taxis_sim *one = run_threads(1, TAXIS_DEPOSIT_PATCH);
    struct taxis_sim *two = run_threads(2, TAXIS_DEPOSIT_PATCH);
    struct taxis_sim *agent = run_threads(2, TAXIS_DEPOSIT_AGENT);
    if (one && two && agent) {
        size_t n = one->n, np = (size_t)one->model.patches * (size_t)one->model.patches;
        CHECK(memcmp(one->x, two->x, n * sizeof(double)) == 0);
        CHECK(memcmp(one->y, two->y, n * sizeof(double)) == 0);
        CHECK(memcmp(one->u, two->u, n * sizeof(double)) == 0);
        CHECK(memcmp(one->signal->s, two->signal->s, np * sizeof(double)) == 0);
        CHECK(memcmp(one->signal->s, agent->signal->s, np * sizeof(double)) != 0);
    }
    taxis_sim_free(one);
    taxis_sim_free(two);
    taxis_sim_free(agent);
    omp_set_num_threads(2);
}

int main(void)
{
    test_one_patch();
    test_frozen_disc();
    test_threads();
    if (check_failures) fprintf(stderr, "test_deposit: %d failures\n", check_failures);
    return check_failures ? 1 : 0;
}
