/* detect: the Hopfield network of agents (docs/MODEL.md section 6): states,
 * Hebbian links, structures as connected components, and their tracking.
 *
 * A simulation with detection.enabled runs one (taxis_sim_detect gives it,
 * read-only); a program reads its results through the accessors below.
 * Everything an accessor returns is owned by the detector and valid until
 * the simulation's next step or free. */
#ifndef TAXIS_DETECT_H
#define TAXIS_DETECT_H

#include <stddef.h>
#include "taxis/status.h"

struct taxis_structure {
    int id;        /* persistent id */
    int members;   /* number of agents */
    double cx, cy; /* centroid (periodic-aware, inside the domain) */
    double area;   /* occupied-cell area */
    double mean_weight, max_weight;
    long birth_step;
};

enum taxis_event_kind { TAXIS_EVENT_BIRTH = 0, TAXIS_EVENT_DEATH, TAXIS_EVENT_MERGE, TAXIS_EVENT_SPLIT };

struct taxis_event {
    long step;
    enum taxis_event_kind kind;
    int id;    /* structure concerned (after the event) */
    int other; /* merge: the id absorbed; split: the id split from; else -1 */
};

struct taxis_detect;

/* Each agent's state E_i (0 or 1) and the id of its structure (-1: none),
 * n values each; the number of active agents (sum of E_i); the threshold
 * theta of the last update (with threshold_count = nu: every agent's). */
TAXIS_API const int *taxis_detect_states(const struct taxis_detect *d);
TAXIS_API const int *taxis_detect_structure_of(const struct taxis_detect *d);
TAXIS_API size_t taxis_detect_active(const struct taxis_detect *d);
TAXIS_API double taxis_detect_theta(const struct taxis_detect *d);

/* The links with their weights P_ij (each pair once, i < j, ordered by
 * (i, j)): their number, and a copy of them into the caller's arrays li,
 * lj, w of taxis_detect_link_count entries each. */
TAXIS_API size_t taxis_detect_link_count(const struct taxis_detect *d);
TAXIS_API void taxis_detect_links(const struct taxis_detect *d, int *li, int *lj, double *w);

/* The structures of the last update (connected groups of at least two
 * linked agents), ordered by id: their number and the array. */
TAXIS_API size_t taxis_detect_structure_count(const struct taxis_detect *d);
TAXIS_API const struct taxis_structure *taxis_detect_structures(const struct taxis_detect *d);

/* The births, deaths, merges and splits of structures in the last update:
 * their number and the array. */
TAXIS_API size_t taxis_detect_event_count(const struct taxis_detect *d);
TAXIS_API const struct taxis_event *taxis_detect_events(const struct taxis_detect *d);

/* "birth", "death", "merge" or "split" (a static string; "unknown" for
 * any other value). */
TAXIS_API const char *taxis_event_name(enum taxis_event_kind k);

#endif
