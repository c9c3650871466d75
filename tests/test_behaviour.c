/* test_behaviour: structures acting back (docs/MODEL.md 2.8). behaviour.prefer
 * moves each free agent by exactly dt (V + A + b), b of behaviour.strength
 * toward the centroid of the structure its preference ranks first among
 * those it perceives (recomputed here by brute force), members by
 * dt (V + A); none and strength 0 give the bits of a run without them; any
 * thread count the same bits; a run resumed from a checkpoint the same
 * joins and positions. joins.csv's rows (taxis_sim_joins) against the
 * structures and anchors tracked here. The scene's refusals. */
#include <math.h>
#include <omp.h>
#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "model/behaviour.h"
#include "model/signal.h"
#include "model/sim_internal.h"
#include "scene/scene_internal.h"
#include "io/checkpoint_internal.h"
#include "taxis/detect.h"
#include "taxis/scene.h"
#include "taxis/sim.h"

static char err[2048];

/* tests/golden/links.yaml's model: 300 agents, structures from step ~10 */
static void scene_small(struct taxis_scene *s)
{
    taxis_scene_defaults(s);
    s->render = 0;
    s->video = 0;
    s->model.count = 300;
    s->model.diffusivity = 0.001;
    s->model.patches = 40;
    s->model.detection = 1;
    s->model.learn_after = 10;
    s->model.seed = 7;
    s->model.cfl_action = TAXIS_CFL_CLAMP;
}

static struct taxis_sim *started(const struct taxis_scene *s)
{
    struct taxis_sim *sim = taxis_sim_create(s, err, sizeof err);
    CHECKF(sim != NULL, "%s", err);
    if (sim) CHECK(taxis_sim_prepare(sim, err, sizeof err) == 0);
    return sim;
}

/* Four clusters of 80, 50, 100 and 30 agents and 200 agents scattered
 * around them, with detection reading zones by each agent's own count:
 * several structures from the first steps, free agents joining them and
 * members moving between them, step after step. */
static void scene_clusters(struct taxis_scene *s)
{
    scene_small(s);
    s->model.count = 460;
    s->model.mass = 2e-3;
    s->model.h_min = 0.01;
    s->model.learn_after = 5;
    s->model.threshold_count = TAXIS_THRESHOLD_ZONE;
}

static struct taxis_sim *started_clusters(const struct taxis_scene *s)
{
    struct taxis_sim *sim = taxis_sim_create(s, err, sizeof err);
    CHECKF(sim != NULL, "%s", err);
    if (!sim) return NULL;
    static const double c[4][4] = { { -0.25, -0.25, 0.03, 80 },
                                    { -0.17, -0.25, 0.04, 50 },
                                    { 0.0, 0.25, 0.05, 100 },
                                    { -0.3, 0.3, 0.03, 30 } };
    unsigned long long r = 3;
#define UNIFORM() ((double)((r = r * 6364136223846793005ULL + 1442695040888963407ULL) >> 11) * 0x1.0p-53)
    size_t i = 0;
    for (int k = 0; k < 4; k++)
        for (int m = 0; m < (int)c[k][3]; m++, i++) {
            double t = 2 * M_PI * UNIFORM(), q = c[k][2] * sqrt(UNIFORM());
            sim->x[i] = c[k][0] + q * cos(t);
            sim->y[i] = c[k][1] + q * sin(t);
        }
    for (; i < sim->n; i++) {
        sim->x[i] = UNIFORM() - 0.5;
        sim->y[i] = UNIFORM() - 0.5;
    }
#undef UNIFORM
    memcpy(sim->behaviour->anchor_x, sim->x, sim->n * sizeof(double));
    memcpy(sim->behaviour->anchor_y, sim->y, sim->n * sizeof(double));
    CHECK(taxis_sim_prepare(sim, err, sizeof err) == 0);
    return sim;
}

static double wrap(double v, double a)
{
    if (v >= -a && v < a) return v;
    double t = fmod(v + a, 2 * a);
    if (t < 0.0) t += 2 * a;
    if (t >= 2 * a) t = 0.0;
    return -a + t;
}

static double shortest(double d, double a) { return d > a ? d - 2 * a : d < -a ? d + 2 * a : d; }

/* The mean density u of structure k's members. */
static double mean_density(const struct taxis_sim *sim, int id)
{
    const int *of = taxis_detect_structure_of(taxis_sim_detect(sim));
    const double *u = taxis_sim_density(sim);
    double sum = 0.0;
    int m = 0;
    for (size_t i = 0; i < taxis_sim_agent_count(sim); i++)
        if (of[i] == id) sum += u[i], m++;
    return m ? sum / m : 0.0;
}

/* The key a preference sorts by, ascending (then the id). */
static double key_of(enum taxis_prefer p, const struct taxis_sim *sim, const struct taxis_structure *s,
                     double dist)
{
    switch (p) {
    case TAXIS_PREFER_CLOSER: return dist;
    case TAXIS_PREFER_YOUNGER: return -(double)s->birth_step;
    case TAXIS_PREFER_OLDER: return (double)s->birth_step;
    case TAXIS_PREFER_LESS_DENSE: return mean_density(sim, s->id);
    case TAXIS_PREFER_SMALLER: return s->members;
    default: return 0.0;
    }
}

static long choices; /* agent-steps that saw two structures or more */

/* One step of sim, checked against the rule: every agent at exactly
 * wrap(x + dt (V + A + b)), b recomputed here. Returns the free agents
 * that had a structure to head for. */
static long step_checked(struct taxis_sim *sim, const struct taxis_scene *s)
{
    const size_t n = taxis_sim_agent_count(sim);
    const double *x, *y;
    taxis_sim_positions(sim, &x, &y);
    double *x0 = malloc(n * sizeof *x0), *y0 = malloc(n * sizeof *y0);
    memcpy(x0, x, n * sizeof *x0);
    memcpy(y0, y, n * sizeof *y0);
    CHECKF(taxis_sim_step(sim, err, sizeof err) == 0, "%s", err);
    const struct taxis_detect *d = taxis_sim_detect(sim);
    const struct taxis_structure *st = taxis_detect_structures(d);
    const size_t ns = taxis_detect_structure_count(d);
    const int *of = taxis_detect_structure_of(d);
    const double *vx, *vy, *ax, *ay, *h = taxis_sim_zone_radius(sim), a = s->model.half_width;
    taxis_sim_chemotactic_velocity(sim, &vx, &vy);
    taxis_sim_diffusion_velocity(sim, &ax, &ay);
    long heading = 0;
    size_t bad = 0;
    for (size_t i = 0; i < n; i++) {
        double bx = 0.0, by = 0.0;
        if (of[i] < 0 && s->model.prefer != TAXIS_PREFER_NONE && s->model.prefer_speed > 0) {
            const double r = s->model.perception > 0 ? s->model.perception : h[i];
            long best = -1, seen = 0;
            double bk = 0.0, bdx = 0.0, bdy = 0.0;
            for (size_t k = 0; k < ns; k++) {
                double dx = shortest(st[k].cx - x0[i], a), dy = shortest(st[k].cy - y0[i], a);
                double dist = sqrt(dx * dx + dy * dy), key = key_of(s->model.prefer, sim, &st[k], dist);
                if (dist > r) continue;
                seen++;
                if (best < 0 || key < bk || (key == bk && st[k].id < st[best].id)) {
                    best = (long)k;
                    bk = key;
                    bdx = dx;
                    bdy = dy;
                }
            }
            choices += seen >= 2;
            if (best >= 0) {
                double len = sqrt(bdx * bdx + bdy * bdy);
                bx = s->model.prefer_speed * bdx / len;
                by = s->model.prefer_speed * bdy / len;
                heading++;
            }
        }
        double ex = vx[i] + ax[i] + bx, ey = vy[i] + ay[i] + by;
        if (bx == 0.0 && by == 0.0) ex = vx[i] + ax[i], ey = vy[i] + ay[i];
        bad += x[i] != wrap(x0[i] + s->model.dt * ex, a) || y[i] != wrap(y0[i] + s->model.dt * ey, a);
    }
    CHECKF(bad == 0, "step %ld: %zu agents off dt (V + A + b)", taxis_sim_steps_done(sim), bad);
    free(x0);
    free(y0);
    return heading;
}

/* Every preference moves exactly as recomputed, over 30 steps with a
 * perception wide enough for a choice; some free agents had one. */
static void test_rule(void)
{
    for (int p = TAXIS_PREFER_CLOSER; p <= TAXIS_PREFER_SMALLER; p++) {
        struct taxis_scene s;
        scene_clusters(&s);
        s.model.cfl_action = TAXIS_CFL_WARN; /* no clamp: the move is dt (V + A + b) as it is */
        s.model.prefer = (enum taxis_prefer)p;
        s.model.prefer_speed = 0.5;
        s.model.perception = 0.3;
        struct taxis_sim *sim = started_clusters(&s);
        if (!sim) return;
        long heading = 0;
        choices = 0;
        for (int k = 0; k < 30; k++) heading += step_checked(sim, &s);
        CHECKF(heading > 100 && choices > 100, "prefer %d: %ld agent-steps headed for a structure, %ld chose",
               p, heading, choices);
        taxis_sim_free(sim);
    }
    /* the default perception: each agent's own zone radius */
    struct taxis_scene s;
    scene_small(&s);
    s.model.prefer = TAXIS_PREFER_CLOSER;
    struct taxis_sim *sim = started(&s);
    for (int k = 0; sim && k < 30; k++) step_checked(sim, &s);
    taxis_sim_free(sim);
}

static int same_positions(const struct taxis_sim *a, const struct taxis_sim *b)
{
    const size_t n = taxis_sim_agent_count(a);
    const double *xa, *ya, *xb, *yb;
    taxis_sim_positions(a, &xa, &ya);
    taxis_sim_positions(b, &xb, &yb);
    return memcmp(xa, xb, n * sizeof *xa) == 0 && memcmp(ya, yb, n * sizeof *ya) == 0;
}

/* none, or a preference of strength 0: the bits of a run without; a
 * preference changes them. */
static void test_off(void)
{
    struct taxis_scene s;
    scene_small(&s);
    struct taxis_scene zero = s, on = s;
    zero.model.prefer = TAXIS_PREFER_YOUNGER;
    zero.model.prefer_speed = 0.0;
    on.model.prefer = TAXIS_PREFER_YOUNGER;
    on.model.perception = 0.3;
    struct taxis_sim *a = started(&s), *b = started(&zero), *c = started(&on);
    if (!a || !b || !c) return;
    for (int k = 0; k < 40; k++) {
        CHECK(taxis_sim_step(a, err, sizeof err) == 0);
        CHECK(taxis_sim_step(b, err, sizeof err) == 0);
        CHECK(taxis_sim_step(c, err, sizeof err) == 0);
    }
    CHECK(same_positions(a, b));
    CHECK(!same_positions(a, c));
    taxis_sim_free(a);
    taxis_sim_free(b);
    taxis_sim_free(c);
}

/* 1, 2 and 3 threads, over enough agents for the parallel loops. */
static void test_threads(void)
{
    struct taxis_scene s;
    scene_small(&s);
    s.model.count = 3000;
    s.model.mass = 1.0 / 3000;
    s.model.prefer = TAXIS_PREFER_LESS_DENSE;
    s.model.perception = 0.2;
    const int keep = omp_get_max_threads();
    struct taxis_sim *sims[3];
    for (int t = 0; t < 3; t++) {
        omp_set_num_threads(t + 1);
        sims[t] = started(&s);
        if (!sims[t]) return;
        for (int k = 0; k < 25; k++) CHECKF(taxis_sim_step(sims[t], err, sizeof err) == 0, "%s", err);
    }
    omp_set_num_threads(keep);
    for (int t = 1; t < 3; t++) CHECKF(same_positions(sims[0], sims[t]), "%d threads differ from 1", t + 1);
    for (int t = 0; t < 3; t++) taxis_sim_free(sims[t]);
}

/* Each join against the structures and the anchors kept here: the agent
 * changed structure (and not by a merge or split), its figures are the
 * structure's, the distance runs from where its leg began (where it left
 * a structure, or joined the one it leaves),
 * and the flags say whether a perceived structure ranked before. Every
 * change of structure that is no merge or split is a join. */
static void test_joins(void)
{
    struct taxis_scene s;
    scene_clusters(&s);
    s.model.prefer = TAXIS_PREFER_CLOSER;
    s.model.perception = 0.3;
    struct taxis_sim *sim = started_clusters(&s);
    if (!sim) return;
    const size_t n = taxis_sim_agent_count(sim);
    const double a = s.model.half_width;
    double *anx = malloc(n * sizeof *anx), *any = malloc(n * sizeof *any);
    int *prev = malloc(n * sizeof *prev);
    const double *x, *y;
    taxis_sim_positions(sim, &x, &y);
    memcpy(anx, x, n * sizeof *anx);
    memcpy(any, y, n * sizeof *any);
    for (size_t i = 0; i < n; i++) prev[i] = -1;
    double *x0 = malloc(n * sizeof *x0), *y0 = malloc(n * sizeof *y0);
    long total = 0, from_other = 0, flagged[4] = { 0 };
    int bad = 0;
    for (int k = 0; k < 60; k++) {
        memcpy(x0, x, n * sizeof *x0);
        memcpy(y0, y, n * sizeof *y0);
        CHECK(taxis_sim_step(sim, err, sizeof err) == 0);
        const struct taxis_detect *d = taxis_sim_detect(sim);
        const struct taxis_structure *st = taxis_detect_structures(d);
        const size_t ns = taxis_detect_structure_count(d);
        const int *of = taxis_detect_structure_of(d);
        const struct taxis_event *ev = taxis_detect_events(d);
        const double *h = taxis_sim_zone_radius(sim);
        size_t nj, next = 0;
        const struct taxis_join *j = taxis_sim_joins(sim, &nj);
        for (size_t i = 0; i < n; i++) {
            int renamed = 0;
            for (size_t e = 0; e < taxis_detect_event_count(d); e++)
                renamed |= (ev[e].kind == TAXIS_EVENT_MERGE || ev[e].kind == TAXIS_EVENT_SPLIT) &&
                           ev[e].id == of[i] && ev[e].other == prev[i];
            if (of[i] >= 0 && of[i] != prev[i] && !renamed) {
                if (next >= nj || j[next].agent != (int)i) {
                    bad++;
                    continue;
                }
                const struct taxis_join *r = &j[next++];
                size_t m = 0;
                while (m < ns && st[m].id != of[i]) m++;
                double dx = shortest(st[m].cx - anx[i], a), dy = shortest(st[m].cy - any[i], a);
                double dist = sqrt(dx * dx + dy * dy);
                bad += r->step != k + 1 || r->structure != of[i] || r->from_structure != prev[i] ||
                       r->structure_age != k - st[m].birth_step || r->structure_members != st[m].members ||
                       fabs(r->structure_density - mean_density(sim, of[i])) >
                           1e-12 * mean_density(sim, of[i]) ||
                       fabs(r->distance - dist) > 1e-12;
                static const enum taxis_prefer kinds[4] = { TAXIS_PREFER_CLOSER, TAXIS_PREFER_YOUNGER,
                                                            TAXIS_PREFER_LESS_DENSE, TAXIS_PREFER_SMALLER };
                for (int q = 0; q < 4; q++) {
                    int first = 1;
                    const double kj = key_of(kinds[q], sim, &st[m], dist);
                    for (size_t o = 0; o < ns; o++) {
                        if (o == m || st[o].id == prev[i]) continue;
                        double ox = shortest(st[o].cx - anx[i], a), oy = shortest(st[o].cy - any[i], a);
                        double od = sqrt(ox * ox + oy * oy), ko = key_of(kinds[q], sim, &st[o], od);
                        if (od <= (s.model.perception > 0 ? s.model.perception : h[i]) &&
                            (ko < kj || (ko == kj && st[o].id < st[m].id)))
                            first = 0;
                    }
                    bad += first != !!(r->first & (1 << q));
                    flagged[q] += first;
                }
                total++;
                from_other += prev[i] >= 0;
            }
        }
        bad += next != nj;
        for (size_t k = 0; k < nj; k++) { /* a join starts a leg */
            anx[j[k].agent] = x0[j[k].agent];
            any[j[k].agent] = y0[j[k].agent];
        }
        for (size_t i = 0; i < n; i++) {
            if (of[i] < 0 && prev[i] >= 0) { /* so does leaving a structure */
                anx[i] = x0[i];
                any[i] = y0[i];
            }
            prev[i] = of[i];
        }
    }
    CHECKF(bad == 0, "%d join rows differ from the structures and anchors", bad);
    CHECKF(total > 50, "only %ld joins in 60 steps", total);
    int varied = 0;
    for (int q = 0; q < 4; q++) varied += flagged[q] > 0 && flagged[q] < total;
    CHECKF(varied >= 3, "%d of the 4 flags vary over the joins: too few choices tested", varied);
    CHECKF(from_other > 0, "no join from another structure");
    printf(
        "test_joins: %ld joins (%ld from another structure), first: closest %ld youngest %ld least dense %ld "
        "smallest %ld\n",
        total, from_other, flagged[0], flagged[1], flagged[2], flagged[3]);
    free(anx);
    free(any);
    free(prev);
    free(x0);
    free(y0);
    taxis_sim_free(sim);
}

/* A run resumed from a checkpoint at step 8 has the same anchors and
 * makes the same joins and positions as one that never stopped. */
static void test_resume(void)
{
    struct taxis_scene s;
    scene_clusters(&s);
    s.model.prefer = TAXIS_PREFER_SMALLER;
    s.model.perception = 0.25;
    s.model.steps = 50;
    struct taxis_sim *ref = started_clusters(&s), *part = started_clusters(&s);
    if (!ref || !part) return;
    for (int k = 0; k < 8; k++) {
        CHECK(taxis_sim_step(ref, err, sizeof err) == 0);
        CHECK(taxis_sim_step(part, err, sizeof err) == 0);
    }
    char dir[] = "/tmp/test_behaviour_XXXXXX", path[64];
    CHECK(mkdtemp(dir) != NULL);
    snprintf(path, sizeof path, "%s/checkpoint", dir);
    struct taxis_checkpoint c = { 0 };
    struct taxis_run_marks marks = { 0 }, back;
    CHECK(taxis_checkpoint_capture(&c, part, &marks, err, sizeof err) == 0);
    CHECKF(taxis_checkpoint_write(&c, path, err, sizeof err) == 0, "%s", err);
    taxis_checkpoint_release(&c);
    taxis_sim_free(part);
    struct taxis_sim *resumed = taxis_checkpoint_resume(path, &s, &back, err, sizeof err);
    CHECKF(resumed != NULL, "%s", err);
    if (!resumed) return;
    taxis_run_marks_free(&back);
    const size_t n = taxis_sim_agent_count(ref);
    CHECK(memcmp(ref->behaviour->anchor_x, resumed->behaviour->anchor_x, n * sizeof(double)) == 0 &&
          memcmp(ref->behaviour->anchor_y, resumed->behaviour->anchor_y, n * sizeof(double)) == 0);
    long joins = 0;
    int differ = 0;
    for (int k = 8; k < 50; k++) {
        CHECK(taxis_sim_step(ref, err, sizeof err) == 0);
        CHECK(taxis_sim_step(resumed, err, sizeof err) == 0);
        size_t na, nb;
        const struct taxis_join *ja = taxis_sim_joins(ref, &na), *jb = taxis_sim_joins(resumed, &nb);
        differ += na != nb;
        for (size_t k = 0; k < na && k < nb; k++)
            differ += ja[k].step != jb[k].step || ja[k].agent != jb[k].agent ||
                      ja[k].structure != jb[k].structure || ja[k].from_structure != jb[k].from_structure ||
                      ja[k].structure_age != jb[k].structure_age ||
                      ja[k].structure_members != jb[k].structure_members ||
                      ja[k].structure_density != jb[k].structure_density ||
                      ja[k].distance != jb[k].distance || ja[k].first != jb[k].first;
        joins += (long)na;
    }
    CHECKF(differ == 0, "%d steps' joins differ after the resume", differ);
    CHECK(joins > 0);
    CHECK(same_positions(ref, resumed));
    unlink(path);
    rmdir(dir);
    taxis_sim_free(ref);
    taxis_sim_free(resumed);
}

/* Differentiation: an agent is of type 1 from the step it has stayed
 * `after` steps in one structure (a merge or split keeps it there;
 * counted here from the structures alone) and stays so; a differentiated
 * agent moves by its own rates (0 here: V = A = 0 exactly) while the others
 * keep theirs; the stats count them. */
static void test_differentiation(void)
{
    struct taxis_scene s;
    scene_clusters(&s);
    s.model.differentiation = 1;
    s.model.diff_after = 12;
    s.model.diff_diffusivity = 0.0;
    s.model.diff_sensitivity = 0.0;
    s.model.diff_production = 0.0;
    struct taxis_sim *sim = started_clusters(&s);
    if (!sim) return;
    const size_t n = taxis_sim_agent_count(sim);
    int *prev = malloc(n * sizeof *prev), *type = calloc(n, sizeof *type);
    long *steps = calloc(n, sizeof *steps);
    for (size_t i = 0; i < n; i++) prev[i] = -1;
    int bad = 0, moving = 0;
    long seen_at_12 = -1;
    for (int k = 0; k < 40; k++) {
        CHECK(taxis_sim_step(sim, err, sizeof err) == 0);
        const struct taxis_detect *d = taxis_sim_detect(sim);
        const int *of = taxis_detect_structure_of(d);
        const struct taxis_event *ev = taxis_detect_events(d);
        long count = 0;
        for (size_t i = 0; i < n; i++) {
            int renamed = 0;
            for (size_t e = 0; e < taxis_detect_event_count(d); e++)
                renamed |= (ev[e].kind == TAXIS_EVENT_MERGE || ev[e].kind == TAXIS_EVENT_SPLIT) &&
                           ev[e].id == of[i] && ev[e].other == prev[i];
            steps[i] = of[i] < 0 ? 0 : of[i] == prev[i] || (prev[i] >= 0 && renamed) ? steps[i] + 1 : 1;
            if (steps[i] >= 12) type[i] = 1;
            prev[i] = of[i];
            count += type[i];
        }
        bad += memcmp(type, sim->behaviour->type, n * sizeof *type) != 0;
        bad += taxis_sim_stats(sim)->differentiated != count;
        const double *vx, *vy, *ax, *ay;
        taxis_sim_chemotactic_velocity(sim, &vx, &vy);
        taxis_sim_diffusion_velocity(sim, &ax, &ay);
        for (size_t i = 0; i < n; i++) {
            if (type[i]) bad += vx[i] != 0.0 || vy[i] != 0.0 || ax[i] != 0.0 || ay[i] != 0.0;
            else moving += ax[i] != 0.0;
        }
        if (k == 11) seen_at_12 = count;
    }
    CHECKF(bad == 0, "%d differences in the types, their count or their rates", bad);
    CHECKF(seen_at_12 == 0, "%ld differentiated at step 12, before any could", seen_at_12);
    CHECKF(taxis_sim_stats(sim)->differentiated > 50, "only %ld differentiated by step 40",
           taxis_sim_stats(sim)->differentiated);
    CHECK(moving > 0);
    free(prev);
    free(type);
    free(steps);
    taxis_sim_free(sim);
}

/* Each agent's own production rate (signal.alpha_each): the agent reading
 * adds alpha_i u_i, the patch reading max alpha_i u_i once, pde dt/vol sum
 * m alpha_i; without rates each, alpha as before. */
static void test_production_each(void)
{
    const double x[3] = { 0.01, 0.02, -0.3 }, y[3] = { 0.01, 0.03, 0.2 }, u[3] = { 2.0, 3.0, 1.5 };
    const double each[3] = { 0.5, 0.25, 2.0 };
    struct taxis_signal *g = taxis_signal_create(10, 0.5, 1);
    const size_t p = taxis_signal_patch_of(g, x[0], y[0]), q = taxis_signal_patch_of(g, x[2], y[2]);
    CHECK(p == taxis_signal_patch_of(g, x[1], y[1]) && p != q);
    g->alpha_each = each;
    taxis_signal_produce_netlogo(g, 3, x, y, u, 0.3);
    CHECK(g->s[p] == 0.5 * 2.0 + 0.25 * 3.0 && g->s[q] == 2.0 * 1.5);
    memset(g->s, 0, 100 * sizeof *g->s);
    taxis_signal_produce_netlogo_patch(g, 3, x, y, u, 0.3);
    CHECK(g->s[p] == 0.5 * 2.0 && g->s[q] == 2.0 * 1.5);
    memset(g->s, 0, 100 * sizeof *g->s);
    taxis_signal_produce_pde(g, 3, x, y, 0.1, 0.3, 0.01);
    CHECK_NEAR(g->s[p], 0.01 / g->vol * (0.1 * 0.5 + 0.1 * 0.25), 1e-12);
    g->alpha_each = NULL;
    memset(g->s, 0, 100 * sizeof *g->s);
    taxis_signal_produce_netlogo(g, 3, x, y, u, 0.3);
    CHECK(g->s[p] == 0.3 * 2.0 + 0.3 * 3.0);
    taxis_signal_free(g);
}

/* file:line: key: refusals: an unknown preference, negative strength or
 * perception, a preference without detection (naming detection.enabled). */
static void test_refusals(void)
{
    char dir[] = "/tmp/test_behaviour_XXXXXX", path[64];
    CHECK(mkdtemp(dir) != NULL);
    snprintf(path, sizeof path, "%s/s.yaml", dir);
    struct {
        const char *text, *want;
    } cases[] = {
        { "detection:\n  enabled: true\nbehaviour:\n  prefer: nearer\n", ":4: behaviour.prefer:" },
        { "detection:\n  enabled: true\nbehaviour:\n  prefer: closer\n  strength: -1\n",
          ":5: behaviour.strength:" },
        { "detection:\n  enabled: true\nbehaviour:\n  perception: -0.1\n", ":4: behaviour.perception:" },
        { "behaviour:\n  prefer: younger\n", ":2: behaviour.prefer: younger needs detection.enabled = true" },
        { "differentiation:\n  enabled: true\n",
          ":2: differentiation.enabled: needs detection.enabled = true" },
        { "detection:\n  enabled: true\ndifferentiation:\n  after: 0\n", ":4: differentiation.after:" },
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        FILE *f = fopen(path, "w");
        fputs(cases[k].text, f);
        fclose(f);
        struct taxis_scene s;
        int rc = taxis_scene_load(&s, path, NULL, 0, err, sizeof err);
        CHECKF(rc != 0 && strstr(err, path) == err && strstr(err, cases[k].want), "case %zu: '%s'", k, err);
    }
    struct taxis_scene s;
    const char *const sets[] = { "behaviour.prefer=smaller" };
    CHECK(taxis_scene_load(&s, NULL, sets, 1, err, sizeof err) != 0 && strstr(err, "detection.enabled"));
    CHECK(taxis_scene_load(&s, NULL,
                           (const char *const[]){ "behaviour.prefer=less_dense", "detection.enabled=true" },
                           2, err, sizeof err) == 0);
    unlink(path);
    rmdir(dir);
}

int main(void)
{
    test_rule();
    test_off();
    test_threads();
    test_joins();
    test_resume();
    test_differentiation();
    test_production_each();
    test_refusals();
    if (check_failures) fprintf(stderr, "test_behaviour: %d checks failed\n", check_failures);
    return check_failures ? 1 : 0;
}
