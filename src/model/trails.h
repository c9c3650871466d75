/* trails: what the paths layer draws, kept by the simulation once asked
 * (taxis_sim_keep_trails): each agent's positions at the last K steps and
 * the step and structure of its last join. Recording reads the state and
 * writes nothing the model reads, so it changes no bit of a run; the
 * checkpoint holds it, so that a resumed run draws the frames of one that
 * never stopped. Internal to the core (sim.c records it, checkpoint.c
 * saves it, the snapshot carries the trails a frame draws). */
#ifndef TAXIS_TRAILS_H
#define TAXIS_TRAILS_H

#include <stddef.h>

struct taxis_join;
struct taxis_snapshot;

struct taxis_trails {
    size_t n;         /* agents */
    int K;            /* positions a trail keeps (render.paths_length) */
    long first, last; /* the steps recorded: first .. last, the last K of them kept */
    float *x, *y;     /* K x n: step t's positions in row t mod K */
    long *joined_at;  /* each agent's step of its last join; 0: none yet */
    int *joined_to;   /* the structure it joined then */
};

/* Trails of n agents keeping K positions, recording from step `step` on,
 * whose positions are x, y. The caller owns it (taxis_trails_free). NULL
 * out of memory. */
struct taxis_trails *taxis_trails_create(size_t n, int K, long step, const double *x, const double *y);
void taxis_trails_free(struct taxis_trails *t);

/* Step `step` done: its joins (njoins of them) and the positions x, y. */
void taxis_trails_record(struct taxis_trails *t, long step, const struct taxis_join *joins, size_t njoins,
                         const double *x, const double *y);

/* Into snap (taken at t->last): the trail of each agent that joined in the
 * last K steps -- its positions from K - 1 steps back (or the first step
 * recorded) to now, oldest first -- and the structure it joined, in agent
 * order. 0, or -1 out of memory (snap then holds no trail). */
int taxis_trails_snapshot(const struct taxis_trails *t, struct taxis_snapshot *snap);

#endif
