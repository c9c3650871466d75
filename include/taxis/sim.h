/* sim: the state of a run and its time step (docs/MODEL.md sections 2, 4, 5, 5b).
 *
 * The life of a simulation (examples/embed.c):
 *
 *     struct taxis_scene *scene = taxis_scene_create("scene.yaml", err, sizeof err);
 *     struct taxis_sim *sim = taxis_sim_create(scene, err, sizeof err);
 *     taxis_scene_free(scene);                        the simulation has its copy
 *     taxis_sim_prepare(sim, err, sizeof err);        zones and densities of step 0
 *     for (long k = 0; k < 1000; k++)
 *         if (taxis_sim_step(sim, err, sizeof err)) break;
 *     printf("%ld structures\n", taxis_sim_stats(sim)->structures);
 *     taxis_sim_free(sim);
 *
 * struct taxis_sim is opaque: only the functions below create, change and
 * free it, and a program reads a run through them, between steps. Every
 * array they return is owned by the simulation and read-only; it holds one
 * value an agent, indexed by the agent's id (0 .. taxis_sim_agent_count - 1,
 * the same agents for the whole run), stays at the same address for the
 * simulation's life, and its values change with each taxis_sim_prepare or
 * taxis_sim_step. None of them may be read while a step runs.
 *
 * Every function that can fail returns 0 or -1 (a pointer or NULL) and
 * fills the caller's err buffer (errlen bytes) with a message that names
 * the step, the agent or the key; none exits. Results are the same bits
 * for any number of OpenMP threads. */
#ifndef TAXIS_SIM_H
#define TAXIS_SIM_H

#include <stdatomic.h>
#include <stddef.h>
#include "taxis/scene.h"
#include "taxis/status.h"

struct taxis_sim;
struct taxis_detect;

/* Phases of a step, for timing (docs/MODEL.md section 5). */
enum taxis_phase {
    TAXIS_PHASE_NEIGHBOURS = 0, /* 1: sort, zones, h_i, u_i */
    TAXIS_PHASE_DETECT,         /* 2-3: states, links, structures */
    TAXIS_PHASE_PRODUCE,        /* 4 */
    TAXIS_PHASE_DIFFUSE,        /* 5 */
    TAXIS_PHASE_GRADIENT,       /* 6: V_i */
    TAXIS_PHASE_EVAPORATE,      /* 7 */
    TAXIS_PHASE_MOVE,           /* 8: A_i, motion, boundaries */
    TAXIS_PHASE_COUNT
};

/* One row of series.csv. */
struct taxis_step_stats {
    long step;   /* 1-based number of the step just done */
    double time; /* step * dt */
    long structures;
    long active;
    double mass;         /* total agent mass in the domain */
    double max_density;  /* max u_i */
    double signal_total; /* sum of s_p vol_p (the signal's mass) */
    double cfl;          /* max dt |V+A| / h_i */
    long clamped;        /* agents whose move was clamped (cfl_action clamp) */
    long groups;         /* density groups (docs/OUTPUT.md), -1 on a step they were not counted */
    double ari;          /* adjusted Rand index, groups vs structures; NAN when not computed */
    long differentiated; /* agents of type 1 (differentiation.enabled), 0 without */
};

/* One row of joins.csv (docs/OUTPUT.md): an agent entering a structure,
 * from none or from another, as this step's detection found it. */
struct taxis_join {
    long step;                /* 1-based number of the step */
    int agent;                /* its id */
    int structure;            /* the id of the structure it joined */
    int from_structure;       /* the one it left, -1: none */
    long structure_age;       /* steps since that structure's birth */
    int structure_members;    /* its members, the agent among them */
    double structure_density; /* the mean density u of its members */
    double distance;          /* from the agent's anchor to its centroid (the shortest way) */
    int first;                /* TAXIS_JOIN_* bits: it ranked first among those perceived */
};
/* Bits of taxis_join.first: no structure the agent perceived from its
 * anchor (its previous structure aside) was closer, younger, less dense or
 * smaller than the one it joined (ties: the lower id ranks first). */
enum { TAXIS_JOIN_CLOSEST = 1, TAXIS_JOIN_YOUNGEST = 2, TAXIS_JOIN_LEAST_DENSE = 4, TAXIS_JOIN_SMALLEST = 8 };

/* ---- life ----------------------------------------------------------------- */

/* A new simulation of scene *s (copied: the caller's scene may change or go
 * afterwards), its agents placed by agents.init from time.seed, step 0,
 * nothing computed yet. The caller owns the result and frees it with
 * taxis_sim_free. NULL with err filled and errno ENOMEM when memory ran out
 * (else EINVAL: the scene cannot run, e.g. an unreadable init file). */
TAXIS_API struct taxis_sim *taxis_sim_create(const struct taxis_scene *s, char *err, size_t errlen);
/* Free everything sim owns, and sim: every pointer its accessors returned
 * is then dangling. NULL: nothing. */
TAXIS_API void taxis_sim_free(struct taxis_sim *sim);

/* What taxis_sim_prepare, taxis_sim_step and taxis_sim_snapshot return
 * when they saw the interrupt flag set (taxis_sim_set_interrupt). */
#define TAXIS_SIM_INTERRUPTED TAXIS_INTERRUPTED

/* A flag for the simulation to poll: once *flag is non-zero, the step (or
 * snapshot) in progress stops part-way -- within a few milliseconds even
 * when a step takes minutes -- and returns TAXIS_SIM_INTERRUPTED. The
 * state is then half a step: not to be stepped, drawn or saved, only
 * freed. The caller sets the flag (from a signal handler, say: a lock-free
 * atomic may be stored there); the simulation only reads it. NULL (the
 * default): never interrupted. Polling never changes a result. */
TAXIS_API void taxis_sim_set_interrupt(struct taxis_sim *sim, const atomic_int *flag);

/* Phase 1 only (zones, h_i, u_i) at the current positions, so that the
 * initial state can be drawn and dumped; moves nothing. Call it once after
 * taxis_sim_create. Returns 0, or -1 with err filled (a zone of radius 0,
 * a non-finite density, no memory), or TAXIS_SIM_INTERRUPTED. */
TAXIS_API int taxis_sim_prepare(struct taxis_sim *sim, char *err, size_t errlen);

/* One step: the eight phases of docs/MODEL.md section 5; the steps done
 * grow by one. Returns 0; -1 with err filled (naming the step and the
 * agent or patch) on a CFL stop (time.cfl_action = stop), a non-finite
 * value or no memory -- the state is then not to be stepped again; -6
 * (TAXIS_E_HOOK) when a velocity hook failed (the step is done without the
 * hooks' velocities; see taxis_sim_add_velocity); or
 * TAXIS_SIM_INTERRUPTED (err names the step). With cfl_action = warn the
 * warning is kept for taxis_sim_warning. */
TAXIS_API int taxis_sim_step(struct taxis_sim *sim, char *err, size_t errlen);

/* ---- a behaviour of your own: velocity hooks -------------------------------- */

/* A velocity hook (in the spirit of REBOUND's additional_forces): called
 * once a step, after V and A of that step and before the move, from the
 * calling thread (outside any parallel region); positions are those before
 * the move, densities, zones, V, A and structures this step's (read them
 * through the accessors below: taxis_sim_positions, taxis_sim_density,
 * taxis_sim_zone_radius, taxis_sim_chemotactic_velocity,
 * taxis_sim_diffusion_velocity, taxis_sim_detect). bx, by: N per-agent
 * velocities, zeroed before the first hook, to ADD to; the move is
 * dt (V + A + b), then the boundary, and the Courant number and
 * time.cfl_action see the whole of it. Hooks run in the order they were
 * added, each seeing what those before it added. Return 0; non-zero fails
 * the step. A hook may use OpenMP inside; what it adds must not depend on
 * the thread count for a run to keep the same bits for any. */
typedef int (*taxis_velocity_fn)(const struct taxis_sim *sim, double *bx, double *by, void *data);

/* Add a hook fn (data is handed to it each call; the caller keeps it alive
 * for the simulation's life) after those already added. Returns 0, -3
 * (TAXIS_E_VALUE) when fn is NULL, or -4 (TAXIS_E_NOMEM). With no hook
 * added a run is every bit as without this function. When a hook returns
 * non-zero, taxis_sim_step completes that step without any added velocity
 * (no hook's b: the state is a whole step, as a run without hooks would
 * have moved), fills err ("step N: a velocity hook failed") and returns -6
 * (TAXIS_E_HOOK); the simulation may be stepped again. A checkpoint holds
 * no hook: a resumed run adds its hooks again. */
TAXIS_API int taxis_sim_add_velocity(struct taxis_sim *sim, taxis_velocity_fn fn, void *data);

/* ---- reading a run (between steps) --------------------------------------- */

/* The scene as run: the caller's, copied by taxis_sim_create, with
 * agents.count set to the agents an init file held. Owned by sim. */
TAXIS_API const struct taxis_scene *taxis_sim_scene(const struct taxis_sim *sim);

/* The number of agents N (fixed for the run). */
TAXIS_API size_t taxis_sim_agent_count(const struct taxis_sim *sim);

/* Steps done: 0 after taxis_sim_create and taxis_sim_prepare, k after k
 * successful calls of taxis_sim_step (or the step a checkpoint recorded). */
TAXIS_API long taxis_sim_steps_done(const struct taxis_sim *sim);
/* The simulated time: taxis_sim_steps_done(sim) * time.dt. */
TAXIS_API double taxis_sim_time(const struct taxis_sim *sim);

/* The agents' positions x_i, y_i, in [-a, a] (a = domain.half_width):
 * after the last step's move. *x and *y are set (either may be NULL). */
TAXIS_API void taxis_sim_positions(const struct taxis_sim *sim, const double **x, const double **y);

/* The SPH density u_i (paper eq. 1) and the zone radius h_i (the distance
 * to the nu-th nearest other agent, at least agents.h_min) of phase 1 of
 * the last step, at the positions before its move (after taxis_sim_prepare:
 * at the current positions). */
TAXIS_API const double *taxis_sim_density(const struct taxis_sim *sim);
TAXIS_API const double *taxis_sim_zone_radius(const struct taxis_sim *sim);

/* The chemotactic velocity V_i (phase 6) and the diffusion velocity A_i
 * (phase 8) of the last step: its move was dt (V_i + A_i + b_i), before
 * the boundary and any clamp, b_i the velocity hooks added (zero without
 * hooks). Zero before the first step. *vx, *vy are set (either may be
 * NULL). */
TAXIS_API void taxis_sim_chemotactic_velocity(const struct taxis_sim *sim, const double **vx,
                                              const double **vy);
TAXIS_API void taxis_sim_diffusion_velocity(const struct taxis_sim *sim, const double **ax,
                                            const double **ay);

/* The signal s_p of the P x P patches (signal.patches) after the last
 * step's evaporation: P*P values, index iy*P + ix, patch (0, 0) at the
 * corner (-a, -a), patch size 2a/P (taxis_scene_patch_size). netlogo:
 * a quantity per patch; pde: a concentration (the mass is s_p times the
 * patch area). *patches receives P when not NULL. */
TAXIS_API const double *taxis_sim_signal(const struct taxis_sim *sim, int *patches);

/* The Hopfield network of agents (taxis/detect.h: states, links,
 * structures and their events) as the last step left it, owned by sim;
 * NULL unless detection.enabled. Read it only through detect.h's
 * accessors (const: never update it). */
TAXIS_API const struct taxis_detect *taxis_sim_detect(const struct taxis_sim *sim);

/* The joins of the last step (rows of joins.csv, by agent id), *count of
 * them; NULL with *count = 0 unless detection.enabled. An agent's anchor
 * is where the leg of its path that ends in the join began: where it left
 * its last structure (or stood at step 0), or where it joined the
 * structure it now leaves for another. A merge or a split, which changes the structure of
 * agents that did not move, makes no join. Owned by sim. */
TAXIS_API const struct taxis_join *taxis_sim_joins(const struct taxis_sim *sim, size_t *count);

/* The figures of the last step done (a row of series.csv): step, time,
 * structures, active agents, mass, max density, signal mass, Courant
 * number, clamped moves; all 0 before a new simulation's first step. Owned by sim,
 * updated by each step. */
TAXIS_API const struct taxis_step_stats *taxis_sim_stats(const struct taxis_sim *sim);

/* The warning a step left (time.cfl_action = warn: the first step whose
 * Courant number passed time.cfl_limit, reported once a run), or "" when
 * there is none. Owned by sim; it stays until taxis_sim_warning_clear. */
TAXIS_API const char *taxis_sim_warning(const struct taxis_sim *sim);
TAXIS_API void taxis_sim_warning_clear(struct taxis_sim *sim);

/* Wall-clock seconds spent in each phase of every step so far
 * (TAXIS_PHASE_COUNT values, indexed by enum taxis_phase), for timing:
 * the only figures of a run that differ from one run to the next. */
TAXIS_API const double *taxis_sim_phase_seconds(const struct taxis_sim *sim);

#endif
