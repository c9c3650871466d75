/* behaviour: structures that act back on the agents (docs/MODEL.md
 * section 2.8): each step, the joins of agents into structures (joins.csv)
 * and the velocity of behaviour.prefer, toward the structure a free agent
 * prefers among those it perceives. Internal to the core (sim.c runs it,
 * checkpoint.c saves what it keeps). */
#ifndef TAXIS_BEHAVIOUR_H
#define TAXIS_BEHAVIOUR_H

#include <stddef.h>

#include "taxis/sim.h"

struct taxis_structure;
struct taxis_model;

struct taxis_behaviour {
    size_t n;
    int *prev_of;                /* each agent's structure before this step's detection */
    double *anchor_x, *anchor_y; /* where each agent's leg began: left or joined a structure (kept) */
    long *member_steps;          /* steps each agent has stayed in its structure, 0: free (kept) */
    int *type;                   /* 1: differentiated (differentiation.enabled; kept) */
    double *production;          /* each agent's alpha this step (differentiation only) */
    struct taxis_model *as_differentiated; /* the scene with the differentiated rates (owned) */
    double *density;                       /* mean member density u of structure k (by index), this step */
    size_t density_cap;
    struct taxis_join *joins; /* this step's */
    size_t njoins, joins_cap;
    /* The structures' centroids binned on a G x G grid of cells of side at
     * least the widest perception radius: an agent looks at the cells
     * about it only. cell_start[c] .. cell_start[c + 1] index cell_of. */
    int G;
    double cell;
    size_t *cell_start, cell_cap;
    size_t *in_cell, in_cap;
};

/* For n agents, their anchors to be set (every agent starts free: where
 * it is placed). NULL out of memory. */
struct taxis_behaviour *taxis_behaviour_create(size_t n);
void taxis_behaviour_free(struct taxis_behaviour *b);

/* Before detection's update of a step: keep each agent's structure. */
void taxis_behaviour_before_detect(struct taxis_behaviour *b, const struct taxis_sim *sim);
/* After it: the structures' mean member densities and centroid grid, the
 * joins of the step (step0: its 0-based number), then the anchors, the
 * steps as a member and the types moved on. 0; -1 out of memory; 1 when the interrupt flag was seen (the state
 * is then half a step). */
int taxis_behaviour_after_detect(struct taxis_behaviour *b, const struct taxis_sim *sim, long step0);

/* The velocity hook of behaviour.prefer (taxis_velocity_fn; data: the
 * sim's struct taxis_behaviour): behaviour.strength toward the centroid of
 * the structure each free agent prefers, the shortest way. */
int taxis_behaviour_prefer(const struct taxis_sim *sim, double *bx, double *by, void *data);

/* The differentiated agents (type 1): their number. */
long taxis_behaviour_differentiated(const struct taxis_behaviour *b);

#endif
