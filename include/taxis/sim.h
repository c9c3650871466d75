/* sim: the state of a run and its time step (docs/MODEL.md sections 2, 4, 5, 5b).
 *
 * The life of a simulation (examples/embed.c):
 *
 *     struct taxis_scene scene;                       taxis/scene.h
 *     taxis_scene_load(&scene, "scene.yaml", NULL, 0, err, sizeof err);
 *     struct taxis_sim *sim = taxis_sim_create(&scene, err, sizeof err);
 *     taxis_sim_prepare(sim, err, sizeof err);        zones and densities of step 0
 *     for (long k = 0; k < scene.steps; k++)
 *         if (taxis_sim_step(sim, err, sizeof err)) break;
 *     printf("%ld structures\n", taxis_sim_stats(sim)->structures);
 *     taxis_sim_free(sim);
 *
 * Every function that can fail returns 0 or -1 (a pointer or NULL) and
 * fills the caller's err buffer with a message that names the step, the
 * agent or the key; none exits. Results are the same bits for any number
 * of OpenMP threads. The fields of struct taxis_sim may be read between
 * steps (positions x, y; u, h, velocities); only the functions below
 * change them. */
#ifndef TAXIS_SIM_H
#define TAXIS_SIM_H

#include <stdatomic.h>
#include <stddef.h>
#include "taxis/scene.h"
#include "taxis/snapshot.h"

struct taxis_signal;
struct taxis_neighbours;
struct taxis_detect;
struct taxis_zone_result;
struct taxis_sim_work;

/* Phases of a step, for timing (docs/MODEL.md section 5). */
enum taxis_phase {
    TAXIS_PHASE_NEIGHBOURS = 0,   /* 1: sort, zones, h_i, u_i */
    TAXIS_PHASE_DETECT,           /* 2-3: states, links, structures */
    TAXIS_PHASE_PRODUCE,          /* 4 */
    TAXIS_PHASE_DIFFUSE,          /* 5 */
    TAXIS_PHASE_GRADIENT,         /* 6: V_i */
    TAXIS_PHASE_EVAPORATE,        /* 7 */
    TAXIS_PHASE_MOVE,             /* 8: A_i, motion, boundaries */
    TAXIS_PHASE_COUNT
};

/* One row of series.csv. */
struct taxis_step_stats {
    long step;                  /* 1-based number of the step just done */
    double time;                /* step * dt */
    long structures;
    long active;
    double mass;                /* total agent mass in the domain */
    double max_density;         /* max u_i */
    double signal_total;        /* sum of s_p vol_p (the signal's mass) */
    double cfl;                 /* max dt |V+A| / h_i */
    long clamped;               /* agents whose move was clamped (cfl_action clamp) */
};

struct taxis_sim {
    struct taxis_scene scene;   /* the scene as run */
    size_t n;                   /* agents */
    long step;                  /* steps done */
    double *x, *y;              /* positions */
    double *u, *h;              /* density u_i and zone radius h_i (phase 1) */
    double *gx, *gy;            /* sum_j m grad_i W(x_i - x_j, h_i) (phase 1) */
    double *vx, *vy;            /* chemotactic velocity V_i (phase 6) */
    double *ax, *ay;            /* diffusion velocity A_i (phase 8) */
    double *rguess;             /* next step's first search radius: h_i plus the move */
    struct taxis_signal *signal;
    struct taxis_neighbours *nb;
    struct taxis_detect *detect; /* NULL unless detection.enabled */
    struct taxis_sim_work *work; /* the step's own: zone lists, thread buffers (internal) */
    struct taxis_step_stats stats; /* of the last step */
    double phase_seconds[TAXIS_PHASE_COUNT]; /* accumulated wall time */
    int cfl_warned;
    char warning[512];          /* set when a step emits a warning (cfl warn); caller clears */
};

/* A new simulation of scene *s (copied: the caller's scene may change or go
 * afterwards), its agents placed by agents.init from time.seed, step 0,
 * nothing computed yet. The caller owns the result and frees it with
 * taxis_sim_free. NULL with err filled and errno ENOMEM when memory ran out
 * (else EINVAL: the scene cannot run, e.g. an unreadable init file). */
struct taxis_sim *taxis_sim_create(const struct taxis_scene *s, char *err, size_t errlen);
/* Free everything sim owns, and sim. NULL: nothing. */
void taxis_sim_free(struct taxis_sim *sim);
/* A state of n agents at the origin, agents.init not applied, for a
 * checkpoint to fill (checkpoint.h). NULL with err filled. */
struct taxis_sim *taxis_sim_create_blank(const struct taxis_scene *s, size_t n, char *err,
                                         size_t errlen);

/* What taxis_sim_prepare, taxis_sim_step and taxis_sim_snapshot return
 * when they saw the interrupt flag set (taxis_sim_set_interrupt). */
#define TAXIS_SIM_INTERRUPTED 1

/* A flag for the simulation to poll: once *flag is non-zero, the step (or
 * snapshot) in progress stops part-way -- within a few milliseconds even
 * when a step takes minutes -- and returns TAXIS_SIM_INTERRUPTED. The
 * state is then half a step: not to be stepped, drawn or saved, only
 * freed. The caller sets the flag (from a signal handler, say: a lock-free
 * atomic may be stored there); the simulation only reads it. NULL (the
 * default): never interrupted. Polling never changes a result. */
void taxis_sim_set_interrupt(struct taxis_sim *sim, const atomic_int *flag);

/* Phase 1 only (zones, h_i, u_i) at the current positions, so that the
 * initial state can be drawn and dumped; moves nothing. Call it once after
 * taxis_sim_create. Returns 0, or -1 with err filled (a zone of radius 0,
 * a non-finite density, no memory), or TAXIS_SIM_INTERRUPTED. */
int taxis_sim_prepare(struct taxis_sim *sim, char *err, size_t errlen);

/* One step: the eight phases of docs/MODEL.md section 5, sim->step + 1.
 * Returns 0; -1 with err filled (naming the step and the agent or patch)
 * on a CFL stop (time.cfl_action = stop), a non-finite value or no
 * memory -- the state is then not to be stepped again; or
 * TAXIS_SIM_INTERRUPTED (err names the step). With cfl_action = warn the
 * warning is left in sim->warning (cleared by the caller). */
int taxis_sim_step(struct taxis_sim *sim, char *err, size_t errlen);

/* The figures of the last step done (a row of series.csv): step, time,
 * structures, active agents, mass, max density, signal mass, Courant
 * number, clamped moves. Owned by sim, valid until its next step. */
const struct taxis_step_stats *taxis_sim_stats(const struct taxis_sim *sim);

/* A snapshot sized for sim (taxis/snapshot.h), owned by the caller
 * (taxis_snapshot_free). NULL out of memory. */
struct taxis_snapshot *taxis_sim_snapshot_create(const struct taxis_sim *sim);
/* Copy what a frame needs (positions, densities, signal, states, links)
 * into snap, made by taxis_sim_snapshot_create for this sim: the renderer
 * draws from it while the simulation steps on. Returns 0, or -1 out of
 * memory for the links, or TAXIS_SIM_INTERRUPTED (snap then half made). */
int taxis_sim_snapshot(const struct taxis_sim *sim, struct taxis_snapshot *snap);

/* Deterministic random numbers (splitmix64 seeding xoshiro256**). */
struct taxis_rng { unsigned long long s[4]; };
void taxis_rng_seed(struct taxis_rng *r, unsigned long long seed);
double taxis_rng_uniform(struct taxis_rng *r);  /* [0, 1) */

/* Read x,y columns of a CSV file. *x, *y malloc'ed. Returns count or -1. */
long taxis_read_positions(const char *path, double **x, double **y, char *err, size_t errlen);
/* The columns of x and y in a CSV header line (names may be quoted; the
 * line is cut up in place). Returns 0, or -1 when either is missing. */
int taxis_positions_header(char *line, int *cx, int *cy);

#endif
