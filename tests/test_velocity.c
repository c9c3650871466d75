/* test_velocity: the velocity hooks of taxis_sim_add_velocity (taxis/sim.h,
 * docs/MODEL.md 5): a constant drift moves every agent by exactly
 * dt (V + A + drift); hooks add in the order they were added, each from
 * what the one before left, from zero each step; a failing hook fails the
 * step with -6 and leaves the whole step a run without hooks would have
 * done; the same bits for any thread count. */
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "scene/scene_internal.h"
#include "taxis/scene.h"
#include "taxis/sim.h"

static char err[2048];

static void scene_small(struct taxis_scene *s)
{
    taxis_scene_defaults(s);
    s->render = 0;
    s->video = 0;
    s->model.detection = 1;
    s->model.count = 400;
    s->model.mass = 1.0 / 400;
    s->model.boundary = TAXIS_PERIODIC;
}

struct drift {
    double x, y;
    int calls;
};

static int add_drift(const struct taxis_sim *sim, double *bx, double *by, void *data)
{
    struct drift *d = data;
    for (size_t i = 0; i < taxis_sim_agent_count(sim); i++) {
        bx[i] += d->x;
        by[i] += d->y;
    }
    d->calls++;
    return 0;
}

/* Periodic wrap into [-a, a), as the move does. */
static double wrap(double v, double a)
{
    double L = 2.0 * a;
    if (v >= -a && v < a) return v;
    double t = fmod(v + a, L);
    if (t < 0.0) t += L;
    if (t >= L) t = 0.0;
    return -a + t;
}

static struct taxis_sim *started(const struct taxis_scene *s)
{
    struct taxis_sim *sim = taxis_sim_create(s, err, sizeof err);
    CHECK(sim != NULL);
    if (sim) CHECK(taxis_sim_prepare(sim, err, sizeof err) == 0);
    return sim;
}

/* A drift d moves each agent to wrap(x + dt (V + A + d)) exactly, V and A
 * those of the same step; a run without the hook moves by dt (V + A), so
 * the two differ by dt d (to rounding). */
static void test_drift(void)
{
    struct taxis_scene s;
    scene_small(&s);
    struct taxis_sim *with = started(&s), *without = started(&s);
    if (!with || !without) return;
    struct drift d = { 0.25, -0.125, 0 };
    CHECK(taxis_sim_add_velocity(with, add_drift, &d) == 0);
    const size_t n = taxis_sim_agent_count(with);
    double *x0 = malloc(n * sizeof *x0), *y0 = malloc(n * sizeof *y0);
    const double a = s.model.half_width, dt = s.model.dt;
    for (int k = 0; k < 5; k++) {
        const double *x, *y, *vx, *vy, *ax, *ay;
        taxis_sim_positions(with, &x, &y);
        memcpy(x0, x, n * sizeof *x0);
        memcpy(y0, y, n * sizeof *y0);
        CHECK(taxis_sim_step(with, err, sizeof err) == 0);
        taxis_sim_chemotactic_velocity(with, &vx, &vy);
        taxis_sim_diffusion_velocity(with, &ax, &ay);
        size_t bad = 0;
        for (size_t i = 0; i < n; i++)
            bad += x[i] != wrap(x0[i] + dt * (vx[i] + ax[i] + d.x), a) ||
                   y[i] != wrap(y0[i] + dt * (vy[i] + ay[i] + d.y), a);
        CHECKF(bad == 0, "step %d: %zu agents off dt (V + A + drift)", k + 1, bad);
    }
    CHECK(d.calls == 5);
    /* the first step starts from the same state: without the hook, exactly
     * dt d less (modulo the torus) */
    struct taxis_sim *one = started(&s);
    struct drift d1 = { 0.25, -0.125, 0 };
    CHECK(taxis_sim_add_velocity(one, add_drift, &d1) == 0);
    CHECK(taxis_sim_step(one, err, sizeof err) == 0);
    CHECK(taxis_sim_step(without, err, sizeof err) == 0);
    const double *x1, *y1, *x2, *y2;
    taxis_sim_positions(one, &x1, &y1);
    taxis_sim_positions(without, &x2, &y2);
    double worst = 0.0;
    for (size_t i = 0; i < n; i++) {
        double ex = fabs(wrap(x1[i] - x2[i] - dt * d1.x, a)), ey = fabs(wrap(y1[i] - y2[i] - dt * d1.y, a));
        worst = fmax(worst, fmax(ex, ey));
    }
    CHECKF(worst < 1e-12, "moves differ from dt * drift by up to %g", worst);
    taxis_sim_free(one);
    taxis_sim_free(with);
    taxis_sim_free(without);
    free(x0);
    free(y0);
}

/* Hooks in order: the second sees the first's 1 in b, the first sees 0
 * every step (b is zeroed before it). */
struct probe {
    double add, seen_first;
    int calls, bad;
};

static int add_probe(const struct taxis_sim *sim, double *bx, double *by, void *data)
{
    struct probe *p = data;
    const size_t n = taxis_sim_agent_count(sim);
    for (size_t i = 0; i < n; i++) p->bad += bx[i] != p->seen_first || by[i] != -p->seen_first;
    for (size_t i = 0; i < n; i++) {
        bx[i] += p->add;
        by[i] -= p->add;
    }
    p->calls++;
    return 0;
}

static void test_order(void)
{
    struct taxis_scene s;
    scene_small(&s);
    struct taxis_sim *sim = started(&s), *sum = started(&s);
    if (!sim || !sum) return;
    struct probe first = { 0.5, 0.0, 0, 0 }, second = { 0.25, 0.5, 0, 0 };
    CHECK(taxis_sim_add_velocity(sim, add_probe, &first) == 0);
    CHECK(taxis_sim_add_velocity(sim, add_probe, &second) == 0);
    CHECK(taxis_sim_add_velocity(sim, NULL, NULL) == -3);
    /* one hook of the sum: 0.5 + 0.25 is exact, so the same bits */
    struct drift d = { 0.75, -0.75, 0 };
    CHECK(taxis_sim_add_velocity(sum, add_drift, &d) == 0);
    for (int k = 0; k < 4; k++) {
        CHECK(taxis_sim_step(sim, err, sizeof err) == 0);
        CHECK(taxis_sim_step(sum, err, sizeof err) == 0);
    }
    CHECK(first.calls == 4 && second.calls == 4);
    CHECKF(first.bad == 0, "%d values of b were not 0 before the first hook", first.bad);
    CHECKF(second.bad == 0, "%d values of b were not the first hook's", second.bad);
    const size_t n = taxis_sim_agent_count(sim);
    const double *x1, *y1, *x2, *y2;
    taxis_sim_positions(sim, &x1, &y1);
    taxis_sim_positions(sum, &x2, &y2);
    CHECK(memcmp(x1, x2, n * sizeof *x1) == 0 && memcmp(y1, y2, n * sizeof *y1) == 0);
    taxis_sim_free(sim);
    taxis_sim_free(sum);
}

/* A hook that adds, then one that fails at step 3: step 3 returns -6 with
 * "step 3: a velocity hook failed", is counted, and moved as a run without
 * hooks moves from the same state; stepping on works and adds again. */
static int fail_at_3(const struct taxis_sim *sim, double *bx, double *by, void *data)
{
    (void)bx;
    (void)by;
    (void)data;
    return taxis_sim_steps_done(sim) == 2 ? 7 : 0;
}

static int always_fail(const struct taxis_sim *sim, double *bx, double *by, void *data)
{
    (void)sim;
    (void)data;
    bx[0] = 1e9; /* what a failing hook left is dropped */
    by[0] = 1e9;
    return -1;
}

static void test_failure(void)
{
    struct taxis_scene s;
    scene_small(&s);
    struct taxis_sim *sim = started(&s), *plain = started(&s);
    if (!sim || !plain) return;
    struct drift d = { 0.5, 0.5, 0 };
    CHECK(taxis_sim_add_velocity(sim, add_drift, &d) == 0);
    CHECK(taxis_sim_add_velocity(sim, fail_at_3, NULL) == 0);
    const size_t n = taxis_sim_agent_count(sim);
    CHECK(taxis_sim_step(sim, err, sizeof err) == 0);
    CHECK(taxis_sim_step(sim, err, sizeof err) == 0);
    const double *x, *y, *vx, *vy, *ax, *ay;
    taxis_sim_positions(sim, &x, &y);
    double *x0 = malloc(n * sizeof *x0), *y0 = malloc(n * sizeof *y0);
    memcpy(x0, x, n * sizeof *x0);
    memcpy(y0, y, n * sizeof *y0);
    int rc = taxis_sim_step(sim, err, sizeof err);
    CHECKF(rc == -6, "rc %d", rc);
    CHECKF(strcmp(err, "step 3: a velocity hook failed") == 0, "err '%s'", err);
    CHECK(taxis_sim_steps_done(sim) == 3);
    CHECK(taxis_sim_stats(sim)->step == 3);
    taxis_sim_chemotactic_velocity(sim, &vx, &vy);
    taxis_sim_diffusion_velocity(sim, &ax, &ay);
    size_t bad = 0;
    for (size_t i = 0; i < n; i++)
        bad += x[i] != wrap(x0[i] + s.model.dt * (vx[i] + ax[i]), s.model.half_width) ||
               y[i] != wrap(y0[i] + s.model.dt * (vy[i] + ay[i]), s.model.half_width);
    CHECKF(bad == 0, "%zu agents moved by more than dt (V + A) in the failed step", bad);
    CHECK(taxis_sim_step(sim, err, sizeof err) == 0);
    CHECK(d.calls == 4);
    /* a run whose hooks fail every step (one adding first) is the run
     * without hooks, bit for bit */
    struct taxis_sim *failing = started(&s);
    CHECK(taxis_sim_add_velocity(failing, add_drift, &d) == 0);
    CHECK(taxis_sim_add_velocity(failing, always_fail, NULL) == 0);
    for (int k = 0; k < 4; k++) {
        CHECK(taxis_sim_step(failing, err, sizeof err) == -6);
        CHECK(taxis_sim_step(plain, err, sizeof err) == 0);
    }
    const double *xf, *yf, *xp, *yp;
    taxis_sim_positions(failing, &xf, &yf);
    taxis_sim_positions(plain, &xp, &yp);
    CHECK(memcmp(xf, xp, n * sizeof *xf) == 0 && memcmp(yf, yp, n * sizeof *yf) == 0);
    taxis_sim_free(failing);
    taxis_sim_free(plain);
    taxis_sim_free(sim);
    free(x0);
    free(y0);
}

/* A hook that reads the state (pushes agents away from the densest one)
 * gives the same bits on 1 and 2 threads, over enough agents for the
 * parallel loops. */
static int away_from_densest(const struct taxis_sim *sim, double *bx, double *by, void *data)
{
    (void)data;
    const size_t n = taxis_sim_agent_count(sim);
    const double *x, *y, *u = taxis_sim_density(sim);
    taxis_sim_positions(sim, &x, &y);
    size_t k = 0;
    for (size_t i = 1; i < n; i++)
        if (u[i] > u[k]) k = i;
    for (size_t i = 0; i < n; i++) {
        double dx = x[i] - x[k], dy = y[i] - y[k], r = sqrt(dx * dx + dy * dy);
        if (r > 0.0) {
            bx[i] += 0.05 * dx / r;
            by[i] += 0.05 * dy / r;
        }
    }
    return 0;
}

static void test_threads(void)
{
    struct taxis_scene s;
    scene_small(&s);
    s.model.count = 5000;
    s.model.mass = 1.0 / 5000;
    s.model.cfl_action = TAXIS_CFL_CLAMP;
    const int keep = omp_get_max_threads();
    struct taxis_sim *sims[2];
    for (int t = 0; t < 2; t++) {
        omp_set_num_threads(t + 1);
        sims[t] = started(&s);
        if (!sims[t]) return;
        CHECK(taxis_sim_add_velocity(sims[t], away_from_densest, NULL) == 0);
        for (int k = 0; k < 6; k++) CHECKF(taxis_sim_step(sims[t], err, sizeof err) == 0, "%s", err);
    }
    omp_set_num_threads(keep);
    const double *x1, *y1, *x2, *y2;
    taxis_sim_positions(sims[0], &x1, &y1);
    taxis_sim_positions(sims[1], &x2, &y2);
    CHECK(memcmp(x1, x2, s.model.count * sizeof *x1) == 0 && memcmp(y1, y2, s.model.count * sizeof *y1) == 0);
    taxis_sim_free(sims[0]);
    taxis_sim_free(sims[1]);
}

int main(void)
{
    test_drift();
    test_order();
    test_failure();
    test_threads();
    if (check_failures) fprintf(stderr, "test_velocity: %d checks failed\n", check_failures);
    return check_failures ? 1 : 0;
}
