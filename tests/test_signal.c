/* test_signal: the signal grid (docs/MODEL.md 3): netlogo and pde conservation, and
 * the pde sub-step rule, one for taxis info and the run. */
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

/* NetLogo diffusion conserves the total with beta = 0 and no agents, for
 * both boundaries; a spike hands exactly Ds/8 to each neighbour. */
static void test_netlogo_conservation(void)
{
    for (int periodic = 0; periodic <= 1; periodic++) {
        struct taxis_signal *g = taxis_signal_create(37, 0.5, periodic);
        struct taxis_rng rng;
        taxis_rng_seed(&rng, 3);
        for (int p = 0; p < 37 * 37; p++) g->s[p] = taxis_rng_uniform(&rng);
        g->s[0] = 50.0; /* a corner spike exercises the walls */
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
    s.model.scheme = TAXIS_SCHEME_PDE;
    s.model.half_width = 0.5;
    s.model.patches = 100;
    s.model.dt = 1e-3;
    const double ratios[] = { 2.0000000001, 2.0, 0.5, 0.25, 0.2500000001, 13.1072, 1e-3 };
    for (size_t i = 0; i < sizeof ratios / sizeof *ratios; i++) {
        const double delta = taxis_model_patch_size(&s.model);
        s.model.signal_diffusivity = ratios[i] * delta * delta / s.model.dt;
        const int run = taxis_signal_pde_substeps(s.model.signal_diffusivity, s.model.dt, delta);
        CHECK(taxis_model_pde_substeps(&s.model) == run);
    }
    s.model.signal_diffusivity = 2.0000000001 * 1e-4 / 1e-3;
    CHECK(taxis_signal_pde_substeps(s.model.signal_diffusivity, s.model.dt, 0.01) == 9);
    CHECK(taxis_model_pde_substeps(&s.model) == 9);
}

int main(void)
{
    test_netlogo_conservation();
    test_pde_substeps();
    test_pde_substeps_info_equals_run();
    if (check_failures) fprintf(stderr, "test_signal: %d failures\n", check_failures);
    return check_failures ? 1 : 0;
}
