/* sim: the state of a run and its time step (docs/MODEL.md sections 2, 4, 5, 5b). */
#ifndef TAXIS_SIM_H
#define TAXIS_SIM_H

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

/* Create the state: agents placed by agents.init. NULL with err filled and
 * errno ENOMEM when memory ran out (else EINVAL: the scene cannot run). */
struct taxis_sim *taxis_sim_create(const struct taxis_scene *s, char *err, size_t errlen);
void taxis_sim_free(struct taxis_sim *sim);
/* A state of n agents at the origin, agents.init not applied, for a
 * checkpoint to fill (checkpoint.h). NULL with err filled. */
struct taxis_sim *taxis_sim_create_blank(const struct taxis_scene *s, size_t n, char *err,
                                         size_t errlen);

/* Phase 1 only (zones, h_i, u_i) at the current positions, so that the
 * initial state can be drawn and dumped; moves nothing. */
int taxis_sim_prepare(struct taxis_sim *sim, char *err, size_t errlen);

/* One step: the eight phases of docs/MODEL.md section 5. Returns 0; -1 with err
 * filled (naming the step) on a CFL stop, a non-finite value or no memory. */
int taxis_sim_step(struct taxis_sim *sim, char *err, size_t errlen);

/* Copy what a frame needs into snap (allocated for this sim). */
int taxis_sim_snapshot(const struct taxis_sim *sim, struct taxis_snapshot *snap);
struct taxis_snapshot *taxis_sim_snapshot_create(const struct taxis_sim *sim);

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
