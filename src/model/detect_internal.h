/* detect_internal: running a detector (internal to libtaxis): its
 * parameters, the zones it reads, creating and updating it, and the state a
 * checkpoint saves. Its results are read through taxis/detect.h. */
#ifndef TAXIS_DETECT_INTERNAL_H
#define TAXIS_DETECT_INTERNAL_H

#include <stdatomic.h>
#include <stddef.h>
#include <stdio.h>
#include "taxis/detect.h"

/* detection.threshold_count: c in theta is nu (nu), or agent i's own count
 * of others in its zone (zone). */
enum taxis_threshold_count { TAXIS_THRESHOLD_NU = 0, TAXIS_THRESHOLD_ZONE };
/* detection.zone_rule: a pair is within each other's zone when |xi - xj| <=
 * max(hi, hj) (max) or min(hi, hj) (min). */
enum taxis_zone_rule { TAXIS_ZONE_MAX = 0, TAXIS_ZONE_MIN };
/* detection.similarity: S_ij's denominator is the largest density of all
 * agents (global), or M_i, the largest of agent i and its zone (zone). */
enum taxis_similarity { TAXIS_SIMILARITY_GLOBAL = 0, TAXIS_SIMILARITY_ZONE };
/* detection.pairs: every pair of a zone counts in the input and may link
 * (all), or only those with |u_i - u_j| <= rho max(u_i, u_j) (similar). */
enum taxis_pairs { TAXIS_PAIRS_ALL = 0, TAXIS_PAIRS_SIMILAR };

/* What detection is told (docs/MODEL.md section 6): a scene's detection
 * keys and the two others it reads; taxis_model_detect_params fills it
 * from a scene. */
struct taxis_detect_params {
    int learning;                               /* detection.learning: mu = 1/n, or 0 */
    long learn_after;                           /* detection.learn_after: the first learning step */
    double lambda, rho, rho_prime;              /* detection.lambda, rho, rho_prime */
    int nu;                                     /* agents.neighbours: c in theta (>= 0) */
    enum taxis_threshold_count threshold_count; /* detection.threshold_count */
    enum taxis_zone_rule zone_rule;             /* detection.zone_rule */
    enum taxis_similarity similarity;           /* detection.similarity */
    enum taxis_pairs pairs;                     /* detection.pairs */
    int patches;                                /* signal.patches P (>= 1): a structure's area in cells */
};

/* What detection reads from phase 1 of a step. Read-only. */
struct taxis_zone_view {
    size_t n;
    const double *x, *y;     /* positions before the move */
    const double *u;         /* density u_i */
    const double *h;         /* zone radius h_i */
    const size_t *nbr_start; /* CSR: the other agents j != i with |xi-xj| <= h_i */
    const int *nbr;          /* are nbr[nbr_start[i] .. end_i), in any order, where */
    const size_t *nbr_end;   /* end_i = nbr_end[i], or nbr_start[i+1] if NULL (lists
                                   may then leave gaps; nbr_start[n] bounds them all) */
    double half_width;
    int periodic;
};

/* The threshold of docs/MODEL.md 6 (paper eq. 6): theta = lambda rho c +
 * mu rho' c n, for c others in a zone (nu, or the agent's own count) after
 * n learning steps; and the learning rate mu = 1/n while learning (0 before
 * it starts, or with learning off). The run and `taxis info` both use these. */
double taxis_detect_threshold(double lambda, double rho, double rho_prime, double mu, double count, long n);
double taxis_detect_learning_rate(int learning, long n);

/* A detector for n agents with the parameters *p (read now, not kept):
 * no links, no structures, learning not started. The caller owns it
 * (taxis_detect_free). NULL with err filled (err may be NULL) when the
 * parameters cannot hold (p->patches < 1, p->nu < 0, more than 2^31 - 1
 * agents) or memory ran out. */
struct taxis_detect *taxis_detect_create(const struct taxis_detect_params *p, size_t n, char *err,
                                         size_t errlen);
/* Free d and all it owns. NULL: nothing. */
void taxis_detect_free(struct taxis_detect *d);

/* Phases 2 and 3 of step `step` (0-based): inputs, synchronous state update
 * using the previous step's links and states, then learning and structures.
 * z (the caller's, read during the call only) holds the n agents of
 * taxis_detect_create. Returns 0, or -1 out of memory (d is then not to be
 * updated again), or 1: the interrupt flag was seen set and the update
 * left part-way (d is then only to be freed). */
int taxis_detect_update(struct taxis_detect *d, const struct taxis_zone_view *z, long step);
/* The flag taxis_detect_update polls (taxis_sim_set_interrupt); NULL: none. */
void taxis_detect_set_interrupt(struct taxis_detect *d, const atomic_int *flag);

/* theta of agent i in the last update (differs from
 * taxis_detect_theta only with detection.threshold_count = zone, where the
 * agent's own zone count replaces nu); n, the learning steps done so far
 * (stays 0 with learning off); mu used in the last update (1/n or 0). */
double taxis_detect_theta_of(const struct taxis_detect *d, size_t i);
long taxis_detect_learning_steps(const struct taxis_detect *d);
double taxis_detect_mu(const struct taxis_detect *d);

/* What a later update reads of this one (a checkpoint saves and restores
 * it; checkpoint.h): the learning count and the next id, the states, the
 * links (symmetric CSR: each link in both rows, rows ascending, so
 * link_start[n] = 2 nlinks), the structures and each agent's place among
 * them, and the figures of the last update its accessors report. The
 * rest of struct taxis_detect is rebuilt by every update (among it the
 * last update's inputs, per-agent thresholds and events, which a restored
 * state does not have: the next update makes them). */
struct taxis_detect_state {
    size_t n;
    long learning_steps;
    int next_id;
    double mu, theta, umax, h_low;
    size_t active;
    const int *state;         /* n */
    const int *structure_of;  /* n */
    const int *prev_sidx;     /* n: index in structures, or -1 */
    const size_t *link_start; /* n + 1 */
    const int *link_j;        /* link_start[n] */
    const double *link_w;
    size_t nlinks;
    size_t nst;
    const struct taxis_structure *st; /* nst, ordered by id */
};

/* The state, pointing into d (valid until the next update). */
void taxis_detect_state_view(const struct taxis_detect *d, struct taxis_detect_state *v);
/* Replace d's state by a copy of v. Returns 0, or -1 with err filled if v
 * does not fit d (agent count, an index out of range, rows not ascending)
 * or memory runs out; d is then unchanged or (out of memory) without links. */
int taxis_detect_state_restore(struct taxis_detect *d, const struct taxis_detect_state *v, char *err,
                               size_t errlen);

/* Agent i's input I_i in the last update (0 <= i < n). */
double taxis_detect_input(const struct taxis_detect *d, size_t i);

/* The weight of one pair, in either order (0 when unlinked or an index
 * is out of range). */
double taxis_detect_link_weight(const struct taxis_detect *d, int i, int j);

#endif
