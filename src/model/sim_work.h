/* sim_work: the parts of a run's state that only the step uses (sim.c):
 * the zone lists it builds for detection and the threads' buffers.
 * Internal to the core (and its tests). */
#ifndef TAXIS_SIM_WORK_H
#define TAXIS_SIM_WORK_H

#include <stdatomic.h>
#include <stddef.h>

#include "team.h"

struct taxis_list_buf;
struct taxis_zone_result;
struct taxis_share;

struct taxis_sim_work {
    size_t *nbr_start; /* CSR zone lists, only built for detection: agent i's */
    size_t *nbr_end;   /* list is nbr[nbr_start[i] .. nbr_end[i]) (slots have room) */
    int *nbr;
    size_t nbr_cap;
    struct taxis_list_buf *lists; /* per-thread zone lists before the CSR, kept across steps */
    size_t *list_off;             /* agent i's list: lists[list_thr[i]] at list_off[i] */
    int *list_thr;
    int nthreads;                      /* the per-thread buffers' count */
    struct taxis_team team;            /* each step's thread count (team.h) */
    struct taxis_zone_result *scratch; /* one per thread */
    struct taxis_share *share;         /* the per-agent loops' stretches (share.h) */
    const atomic_int *interrupt;       /* the caller's flag (taxis_sim_set_interrupt); NULL: none */
    struct taxis_groups *groups;       /* the density groups' scratch (groups.h) */
    int *group_of, *structure_idx;     /* per agent: its group, its structure's index (-1: none) */
    int hook_failed;                   /* the step under way's velocity hook failed */
};

#endif
