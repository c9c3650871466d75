/* sim_access: what a program reads of a run between steps (taxis/sim.h),
 * so that struct taxis_sim stays the core's own (sim_internal.h). */
#include "taxis/sim.h"

#include "behaviour.h"
#include "signal.h"
#include "sim_internal.h"

const struct taxis_scene *taxis_sim_scene(const struct taxis_sim *sim) { return sim->scene; }

const struct taxis_model *taxis_sim_model(const struct taxis_sim *sim) { return &sim->model; }

const int *taxis_sim_types(const struct taxis_sim *sim)
{
    return sim->behaviour && sim->model.differentiation ? sim->behaviour->type : NULL;
}

size_t taxis_sim_agent_count(const struct taxis_sim *sim) { return sim->n; }

long taxis_sim_steps_done(const struct taxis_sim *sim) { return sim->step; }

/* (the product taxis_sim_step writes into the stats, so the two agree) */
double taxis_sim_time(const struct taxis_sim *sim) { return sim->step * sim->model.dt; }

void taxis_sim_positions(const struct taxis_sim *sim, const double **x, const double **y)
{
    if (x) *x = sim->x;
    if (y) *y = sim->y;
}

const double *taxis_sim_density(const struct taxis_sim *sim) { return sim->u; }

const double *taxis_sim_zone_radius(const struct taxis_sim *sim) { return sim->h; }

void taxis_sim_chemotactic_velocity(const struct taxis_sim *sim, const double **vx, const double **vy)
{
    if (vx) *vx = sim->vx;
    if (vy) *vy = sim->vy;
}

void taxis_sim_diffusion_velocity(const struct taxis_sim *sim, const double **ax, const double **ay)
{
    if (ax) *ax = sim->ax;
    if (ay) *ay = sim->ay;
}

const double *taxis_sim_signal(const struct taxis_sim *sim, int *patches)
{
    if (patches) *patches = sim->signal->P;
    return sim->signal->s;
}

const struct taxis_detect *taxis_sim_detect(const struct taxis_sim *sim) { return sim->detect; }

const struct taxis_step_stats *taxis_sim_stats(const struct taxis_sim *sim) { return &sim->stats; }

const char *taxis_sim_warning(const struct taxis_sim *sim) { return sim->warning; }

void taxis_sim_warning_clear(struct taxis_sim *sim) { sim->warning[0] = 0; }

const double *taxis_sim_phase_seconds(const struct taxis_sim *sim) { return sim->phase_seconds; }

const struct taxis_join *taxis_sim_joins(const struct taxis_sim *sim, size_t *count)
{
    *count = sim->behaviour ? sim->behaviour->njoins : 0;
    return sim->behaviour ? sim->behaviour->joins : NULL;
}
