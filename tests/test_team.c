/* The step's thread count (src/model/team.h): the grain, the choice of the
 * faster way on synthetic step times, the back-off of lost team probes, the
 * TAXIS_ADAPT modes, and the CPUs the process may use. */
#include <stdlib.h>

#include "check.h"
#include "model/team.h"

/* Runs steps of a run where a team step takes team_s and a one-thread
 * step one_s; returns how many of the steps used one thread. */
static int run_steps(struct taxis_team *tm, int steps, double team_s, double one_s)
{
    int ones = 0;
    for (int k = 0; k < steps; k++) {
        const int th = taxis_team_begin(tm, 60000, 2);
        ones += th == 1;
        taxis_team_end(tm, th == 1 ? one_s : team_s);
    }
    return ones;
}

int main(void)
{
    unsetenv("TAXIS_ADAPT");
    struct taxis_team tm;

    /* the grain: below 2 TAXIS_GRAIN agents one thread, then n / GRAIN */
    setenv("TAXIS_ADAPT", "off", 1);
    taxis_team_init(&tm, 60000);
    CHECK(taxis_team_begin(&tm, 2 * TAXIS_GRAIN - 1, 8) == 1);
    CHECK(taxis_team_begin(&tm, 2 * TAXIS_GRAIN, 8) == 2);
    CHECK(taxis_team_begin(&tm, 5 * TAXIS_GRAIN + 7, 8) == 5);
    CHECK(taxis_team_begin(&tm, 100 * TAXIS_GRAIN, 8) == 8);
    CHECK(taxis_team_begin(&tm, 100 * TAXIS_GRAIN, 1) == 1);
    unsetenv("TAXIS_ADAPT");

    /* a quiet machine: the team is faster; it starts on one thread, takes
     * the team at its first probe, then probes one thread now and then */
    taxis_team_init(&tm, 60000);
    CHECK(taxis_team_chosen(&tm, 60000, 2) == 1);
    int ones = run_steps(&tm, 1000, 1.0, 1.6);
    CHECKF(tm.one == 0 && tm.switches == 1, "one %d, switches %d", tm.one, tm.switches);
    CHECK(taxis_team_chosen(&tm, 60000, 2) == 2 && taxis_team_chosen(&tm, 100, 2) == 1);
    CHECKF(ones > 0 && ones <= 1000 / 32 + 4, "%d one-thread probes in 1000 team steps", ones);

    /* a busy machine: a team step costs ten one-thread steps; one thread
     * stays, and after the first probe (two steps) the team's probes become
     * rare */
    taxis_team_init(&tm, 60000);
    ones = run_steps(&tm, 1000, 10.0, 1.0);
    CHECKF(tm.one == 1 && tm.switches == 0, "one %d, switches %d", tm.one, tm.switches);
    const int teams = 1000 - ones;
    CHECKF(teams <= 3, "%d team steps in 1000 on a busy machine", teams);
    /* what the run cost against one thread throughout: a few percent */
    const double cost = (teams * 10.0 + ones * 1.0) / 1000.0;
    CHECKF(cost < 1.04, "%.3f x the one-thread run", cost);

    /* the machine quiet again: the next team probe wins it back */
    int back = 0;
    for (int k = 0; k < 2000 && tm.one; k++, back++) {
        const int th = taxis_team_begin(&tm, 60000, 2);
        taxis_team_end(&tm, th == 1 ? 1.0 : 0.6);
    }
    CHECKF(tm.one == 0 && back <= 512 + 1, "team back after %d steps (one %d)", back, tm.one);

    /* from TAXIS_TEAM_FIRST agents it starts on the team, the preparing
     * pass included; one thread wins the first probe where the team is
     * slower, and a faster team keeps it */
    struct taxis_team big;
    taxis_team_init(&big, TAXIS_TEAM_FIRST);
    CHECK(taxis_team_chosen(&big, TAXIS_TEAM_FIRST, 2) == 2);
    int big_ones = 0;
    for (int k = 0; k < 1000; k++) {
        const int th = taxis_team_begin(&big, TAXIS_TEAM_FIRST, 2);
        big_ones += th == 1;
        if (k < 3) CHECKF(th == 2, "step %d of a big run on %d threads", k, th);
        taxis_team_end(&big, th == 1 ? 1.6 : 1.0);
    }
    CHECKF(big.one == 0 && big.switches == 0 && big_ones <= 1000 / 32 + 4, "one %d, switches %d, %d ones",
           big.one, big.switches, big_ones);
    taxis_team_init(&big, TAXIS_TEAM_FIRST);
    int big_teams = 0;
    for (int k = 0; k < 1000; k++) {
        const int th = taxis_team_begin(&big, TAXIS_TEAM_FIRST, 2);
        big_teams += th == 2;
        taxis_team_end(&big, th == 1 ? 1.0 : 3.0);
    }
    CHECKF(big.one == 1 && big.switches == 1 && big_teams <= 8, "one %d, switches %d, %d team steps", big.one,
           big.switches, big_teams);
    taxis_team_init(&big, TAXIS_TEAM_FIRST - 1);
    CHECK(taxis_team_chosen(&big, TAXIS_TEAM_FIRST - 1, 2) == 1);

    /* within the margin: no change */
    taxis_team_init(&tm, 60000);
    run_steps(&tm, 500, 0.97, 1.0);
    CHECK(tm.one == 1 && tm.switches == 0);

    /* TAXIS_ADAPT=off: always the team; alternate: every other step */
    setenv("TAXIS_ADAPT", "off", 1);
    taxis_team_init(&tm, 60000);
    CHECK(run_steps(&tm, 100, 10.0, 1.0) == 0);
    setenv("TAXIS_ADAPT", "alternate", 1);
    taxis_team_init(&tm, 60000);
    CHECK(run_steps(&tm, 100, 1.0, 1.0) == 50);
    CHECK(taxis_team_begin(&tm, 100, 2) == 1); /* the grain still holds */
    unsetenv("TAXIS_ADAPT");

    const int cpus = taxis_cpus_usable();
    CHECKF(cpus >= 1 && cpus <= 4096, "%d CPUs", cpus);
    return check_failures ? 1 : 0;
}
