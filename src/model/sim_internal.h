/* sim_internal: what struct taxis_sim holds, for the core's own files
 * (the step, checkpoints, dumps) and for the tests and benchmarks that
 * look inside a run. Not installed: programs that embed taxis read a run
 * through the accessors of taxis/sim.h. */
#ifndef TAXIS_SIM_INTERNAL_H
#define TAXIS_SIM_INTERNAL_H

#include <stddef.h>

#include "params.h"
#include "snapshot.h"
#include "taxis/sim.h"

struct taxis_signal;
struct taxis_neighbours;
struct taxis_detect;
struct taxis_sim_work;
struct taxis_behaviour;
struct taxis_trails;

/* A velocity hook added by taxis_sim_add_velocity. */
struct taxis_velocity_hook {
    taxis_velocity_fn fn;
    void *data;
};

struct taxis_sim {
    struct taxis_model model; /* the parameters as run */
    /* The scene the run was made from, for taxis_sim_scene: opaque here,
     * owned, released by scene_free (the layer that made the simulation
     * from a scene attaches it: taxis_sim_keep_scene). */
    struct taxis_scene *scene;
    void (*scene_free)(struct taxis_scene *);
    long groups_dump_every; /* the dumps' period: groups are counted at each (0: none) */
    size_t n;               /* agents */
    long step;              /* steps done */
    double *x, *y;          /* positions */
    double *u, *h;          /* density u_i and zone radius h_i (phase 1) */
    double *gx, *gy;        /* sum_j m grad_i W(x_i - x_j, h_i) (phase 1) */
    double *vx, *vy;        /* chemotactic velocity V_i (phase 6) */
    double *ax, *ay;        /* diffusion velocity A_i (phase 8) */
    double *rguess;         /* next step's first search radius: h_i plus the move */
    struct taxis_signal *signal;
    struct taxis_neighbours *nb;
    struct taxis_detect *detect;       /* NULL unless detection.enabled */
    struct taxis_sim_work *work;       /* the step's own: zone lists, thread buffers (sim_work.h) */
    struct taxis_behaviour *behaviour; /* joins and behaviour.prefer (behaviour.h); NULL unless detection */
    struct taxis_trails *trails;       /* the paths layer's (trails.h); NULL unless kept */
    struct taxis_velocity_hook *hooks; /* in the order added (behaviour.prefer's first); NULL: none */
    int nhooks;
    double *bx, *by;               /* the hooks' added velocity b_i of the last step (NULL: no hook) */
    struct taxis_step_stats stats; /* of the last step */
    double phase_seconds[TAXIS_PHASE_COUNT]; /* accumulated wall time */
    int cfl_warned;
    char warning[512]; /* set when a step emits a warning (cfl warn); caller clears */
};

/* A simulation of the parameters *m, its agents placed by agents.init:
 * for agents.init = file, the n0 positions (x0, y0) read from the file
 * (the caller reads it: the model reads no file), which must lie in the
 * domain. The caller owns it (taxis_sim_free). NULL with err filled and
 * errno ENOMEM (out of memory) or EINVAL (positions it cannot run). */
struct taxis_sim *taxis_sim_create_model(const struct taxis_model *m, const double *x0, const double *y0,
                                         long n0, char *err, size_t errlen);

/* A state of n agents at the origin, agents.init not applied, for a
 * checkpoint to fill (checkpoint.c). The caller owns it (taxis_sim_free).
 * NULL with err filled and errno ENOMEM. */
struct taxis_sim *taxis_sim_create_blank(const struct taxis_model *m, size_t n, char *err, size_t errlen);

/* The parameters the simulation runs (agents.count as placed: an init
 * file fixes it). */
const struct taxis_model *taxis_sim_model(const struct taxis_sim *sim);

/* The types of the agents (0, 1: differentiated), N of them; NULL
 * without differentiation. */
const int *taxis_sim_types(const struct taxis_sim *sim);

/* Count the density groups at every dump too, every dump_every steps (the
 * dumps are the run's, output.dump_every; 0: at groups_every only). */
void taxis_sim_count_groups_every(struct taxis_sim *sim, long dump_every);

/* Give the simulation the scene it was made from (owned from now on,
 * released with free_fn by taxis_sim_free): what taxis_sim_scene returns. */
void taxis_sim_keep_scene(struct taxis_sim *sim, struct taxis_scene *s,
                          void (*free_fn)(struct taxis_scene *));

/* The name of step phase `phase` (enum taxis_phase) as the benchmarks
 * print it; "?" out of range. */
const char *taxis_sim_phase_name(int phase);

/* Deterministic random numbers (splitmix64 seeding xoshiro256**): the
 * agents' initial places. */
struct taxis_rng {
    unsigned long long s[4];
};
void taxis_rng_seed(struct taxis_rng *r, unsigned long long seed);
double taxis_rng_uniform(struct taxis_rng *r); /* [0, 1) */

#endif
