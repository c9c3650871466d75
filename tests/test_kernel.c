/* test_kernel: the SPH kernels (docs/MODEL.md 2) against exact results: normalisation,
 * gradients, and the spiky kernel's repulsion at r = 0. */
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

static void scene_base(struct taxis_scene *s)
{
    taxis_scene_defaults(s);
    s->render = 0;
    s->video = 0;
    s->model.detection = 0;
}

/* The spiky kernel's gradient does not vanish at r = 0 (the cubic's does):
 * two agents 1e-4 apart among a lattice feel a repulsion of order Da/h with
 * agents.diffusion_kernel = spiky, and almost none with the cubic. */
static void test_spiky_repulsion(void)
{
    CHECK_NEAR(taxis_kernel_dwdr(TAXIS_KERNEL_SPIKY, 0.0, 0.1), -30.0 / (M_PI * 1e-3), 1e-9);
    CHECK(taxis_kernel_dwdr(TAXIS_KERNEL_CUBIC, 0.0, 0.1) == 0.0);
    double speed[2];
    for (int spiky = 0; spiky <= 1; spiky++) {
        struct taxis_scene s;
        scene_base(&s);
        int L = 10;
        s.model.count = L * L + 1;
        s.model.mass = 1.0 / s.model.count;
        s.model.sensitivity = 0.0;
        s.model.boundary = TAXIS_PERIODIC;
        s.model.diffusion_kernel = spiky ? TAXIS_KERNEL_SPIKY : TAXIS_KERNEL_SAME;
        struct taxis_sim *sim = taxis_sim_create(&s, err, sizeof err);
        CHECK(sim != NULL);
        if (!sim) return;
        for (int k = 0; k < L * L; k++) {
            sim->x[k] = -0.45 + 0.1 * (k % L);
            sim->y[k] = -0.45 + 0.1 * (k / L);
        }
        sim->x[L * L] = sim->x[0] + 1e-4; /* a close pair */
        sim->y[L * L] = sim->y[0];
        CHECK(taxis_sim_step(sim, err, sizeof err) == 0);
        speed[spiky] = fabs(sim->ax[L * L]);
        CHECK(sim->ax[L * L] > 0.0); /* pushed away from its partner, +x */
        taxis_sim_free(sim);
    }
    fprintf(stderr, "close pair |A|: cubic %.3g, spiky %.3g\n", speed[0], speed[1]);
    CHECK(speed[1] > 100.0 * speed[0]);
}

int main(void)
{
    test_kernel_normalisation();
    test_kernel_gradient();
    test_spiky_repulsion();
    if (check_failures) fprintf(stderr, "test_kernel: %d failures\n", check_failures);
    return check_failures ? 1 : 0;
}
