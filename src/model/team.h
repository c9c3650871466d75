/* team: how many threads a step uses, chosen step by step so that a run
 * with a team is never slower than the same run on one thread.
 *
 * Every phase gives the same bits on any number of threads (sim.c), so the
 * count may change from one step to the next. A team pays for its forks and
 * barriers; on a quiet machine that is a small share of a step of a few
 * thousand agents, but when another process holds a core, every barrier
 * waits for a descheduled thread's next slice, which can be longer than a
 * whole step of a few thousand agents (bench/load.sh measures it). So:
 *
 *   - a step has at most n / TAXIS_GRAIN threads (one below 2 TAXIS_GRAIN
 *     agents), the team's size otherwise (the OpenMP thread count, which
 *     `taxis run` sets from the CPUs the process may use: taxis_cpus_usable);
 *   - the controller times every step, and now and then runs one step the
 *     other way (one thread while the team is chosen, the team while one
 *     thread is): the faster by a margin is chosen from then on. It starts
 *     on one thread and tries the team after a few steps (from
 *     TAXIS_TEAM_FIRST agents the other way round). A probe of
 *     the team that lost makes the next one wait longer, in proportion to
 *     what it cost, so a busy machine pays a few percent for the probes.
 *
 * TAXIS_ADAPT=off keeps the team for every step (benchmarks of a fixed
 * thread count); TAXIS_ADAPT=alternate switches every step (the tests'
 * check that switching keeps the bits). Internal to the core. */
#ifndef TAXIS_TEAM_H
#define TAXIS_TEAM_H

#include <stddef.h>

/* Agents a thread must have for a step to use it: below 2 TAXIS_GRAIN
 * agents a step runs on one thread. */
#define TAXIS_GRAIN 1024
/* Agents from which the controller starts on the team: a one-thread step
 * of that many agents takes longer than starting a team's threads beside
 * busy neighbours. */
#define TAXIS_TEAM_FIRST 65536
#define TAXIS_TEAM_RECENT 8 /* chosen steps whose median a probe is held against */

enum taxis_team_mode { TAXIS_TEAM_ADAPT, TAXIS_TEAM_FIXED, TAXIS_TEAM_ALTERNATE };

struct taxis_team {
    enum taxis_team_mode mode;
    int one;           /* 1: one thread is chosen, 0: the team */
    int period;        /* chosen steps between two probes */
    int until;         /* chosen steps left before the next probe */
    int active;        /* the step under way is timed (adapting, a team possible) */
    int probing;       /* steps of the probe under way left, this one included */
    double probe_best; /* the probe's fastest step so far */
    int team_ran;      /* a step has run on the team */
    int threads;       /* the step under way's thread count */
    int switches;      /* times the choice changed (tests, benchmarks) */
    double recent[TAXIS_TEAM_RECENT];
    int nrecent;
};

/* A controller for a run of n agents: on one thread first and soon trying
 * the team, or (from TAXIS_TEAM_FIRST agents) the other way round; mode
 * from TAXIS_ADAPT. */
void taxis_team_init(struct taxis_team *tm, size_t n);
/* The thread count chosen for n agents (no probe): for work between steps. */
int taxis_team_chosen(const struct taxis_team *tm, size_t n, int most);
/* Threads for the next step of n agents, most the team's size. */
int taxis_team_begin(struct taxis_team *tm, size_t n, int most);
/* The step begun last took seconds of wall time. */
void taxis_team_end(struct taxis_team *tm, double seconds);

/* CPUs this process may run on: its affinity mask, bounded by a cgroup
 * CPU quota (cpu.max, rounded up); at least 1. */
int taxis_cpus_usable(void);

#endif
