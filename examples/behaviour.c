/* behaviour: a rule of your own through a velocity hook. Free agents (in no
 * structure) flee the oldest structure at STRENGTH (domain units per unit
 * time, default 0.5), the shortest way on a torus: the hook reads the state
 * (taxis/sim.h, taxis/detect.h) and adds to b; the step moves by dt (V + A
 * + b). It prints the structures and the free agents' mean distance from it.
 *
 *   cc behaviour.c $(pkg-config --cflags --libs taxis) -lm -o behaviour
 *   ./behaviour scenes/default.yaml [STRENGTH] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <taxis/detect.h>
#include <taxis/scene.h>
#include <taxis/sim.h>

/* The oldest structure (earliest birth, then lowest id), or NULL. */
static const struct taxis_structure *oldest(const struct taxis_detect *d)
{
    const struct taxis_structure *s = taxis_detect_structures(d), *best = NULL;
    for (size_t k = 0; k < taxis_detect_structure_count(d); k++) /* ordered by id */
        if (!best || s[k].birth_step < best->birth_step) best = &s[k];
    return best;
}

struct rule {
    double strength, half_width;
    int periodic;
};

/* The shortest offset from c to p (on the torus when periodic). */
static double offset(const struct rule *r, double p, double c)
{
    double d = p - c, a = r->half_width;
    return r->periodic && d > a ? d - 2 * a : r->periodic && d < -a ? d + 2 * a : d;
}

static int flee_oldest(const struct taxis_sim *sim, double *bx, double *by, void *data)
{
    const struct rule *r = data;
    const struct taxis_detect *d = taxis_sim_detect(sim);
    const struct taxis_structure *o = oldest(d);
    const int *of = taxis_detect_structure_of(d);
    const double *x, *y;
    taxis_sim_positions(sim, &x, &y);
    for (size_t i = 0; o && i < taxis_sim_agent_count(sim); i++) { /* none: nothing to flee */
        if (of[i] >= 0) continue;                                  /* members stay as they are */
        double dx = offset(r, x[i], o->cx), dy = offset(r, y[i], o->cy), len = hypot(dx, dy);
        double k = len > 0 ? r->strength / len : 0; /* speed r->strength, away from o */
        bx[i] += k * dx;
        by[i] += k * dy;
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 2 || argc > 3) {
        fprintf(stderr, "usage: behaviour SCENE.yaml [STRENGTH]\n");
        return 2;
    }
    char err[2048], text[64];
    /* the rule reads structures: detection on, as --set would turn it on */
    struct taxis_scene *scene = taxis_scene_create(argv[1], err, sizeof err);
    if (!scene || taxis_scene_set(scene, "detection.enabled", "true", err, sizeof err) != TAXIS_OK ||
        taxis_scene_validate(scene, err, sizeof err) != TAXIS_OK) {
        fprintf(stderr, "behaviour: %s\n", err);
        taxis_scene_free(scene);
        return 2;
    }
    struct rule rule = { argc == 3 ? atof(argv[2]) : 0.5, 0.5, 1 }; /* keys read back as text: */
    rule.half_width = strtod((taxis_scene_get(scene, "domain.half_width", text, sizeof text), text), NULL);
    rule.periodic = (taxis_scene_get(scene, "domain.boundary", text, sizeof text), text[0] == 'p');
    const long steps = strtol((taxis_scene_get(scene, "time.steps", text, sizeof text), text), NULL, 10);
    struct taxis_sim *sim = taxis_sim_create(scene, err, sizeof err);
    taxis_scene_free(scene); /* the simulation keeps its own copy */
    if (!sim || taxis_sim_add_velocity(sim, flee_oldest, &rule) != 0) {
        fprintf(stderr, "behaviour: %s\n", sim ? "out of memory" : err);
        taxis_sim_free(sim);
        return 1;
    }
    int rc = taxis_sim_prepare(sim, err, sizeof err);
    for (long k = 0; k < steps && rc == 0; k++) rc = taxis_sim_step(sim, err, sizeof err);
    const struct taxis_detect *d = taxis_sim_detect(sim);
    const struct taxis_structure *o = rc == 0 ? oldest(d) : NULL;
    if (o) {
        const int *of = taxis_detect_structure_of(d);
        const double *x, *y;
        taxis_sim_positions(sim, &x, &y);
        double sum = 0, free_agents = 0;
        for (size_t i = 0; i < taxis_sim_agent_count(sim); i++)
            if (of[i] < 0) {
                sum += hypot(offset(&rule, x[i], o->cx), offset(&rule, y[i], o->cy));
                free_agents++;
            }
        printf("%ld steps, strength %g, %zu structures; oldest %d (born at step %ld, %d members)\n"
               "%.0f free agents, mean distance from it %.4f\n",
               taxis_sim_steps_done(sim), rule.strength, taxis_detect_structure_count(d), o->id,
               o->birth_step, o->members, free_agents, sum / (free_agents ? free_agents : 1));
    } else {
        fprintf(stderr, "behaviour: %s\n", rc ? err : "no structure at the end");
    }
    taxis_sim_free(sim);
    return rc == 0 ? 0 : 1;
}
