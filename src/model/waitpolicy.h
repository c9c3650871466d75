/* waitpolicy: OpenMP's idle threads spin a short while, then sleep, unless
 * the user chose (OMP_WAIT_POLICY or GOMP_SPINCOUNT set). Included once by
 * each executable (taxis, taxis_bench), which calls taxis_wait_policy first
 * thing in main.
 *
 * Why: a step has a few dozen parallel regions and barriers, a few hundred
 * microseconds apart when the agents are few. libgomp's default spins
 * 300000 times at each (milliseconds): on a busy machine the spinning
 * threads take their core from whatever else runs there, and from their
 * own team's working thread. Never spinning (a sleep and a wake at every
 * barrier) costs a quiet machine more than the team saves, so a small run
 * kept to one thread (team.h) and lost to the spinning build. A bounded
 * spin, TAXIS_SPIN_COUNT waits of a pause instruction (tens of
 * nanoseconds each), covers the gap between two regions of a step and
 * sleeps through anything longer: the waits of a quiet machine stay cheap,
 * and a busy one loses at most that much CPU a barrier
 * (bench/load.sh measures both; bench/HISTORY.md has the figures).
 *
 * How: libgomp reads its environment in its constructor, before main, so
 * the variable must be in the environment the process started with; a
 * setenv from the preinit array is lost, because glibc installs the
 * startup environment again after the preinit functions run. So the
 * variable is set here and, where the command runs OpenMP teams, the
 * program executes itself again with it (cheap: the command loads only
 * the model's libraries, src/run/modules.h). */
#ifndef TAXIS_WAITPOLICY_H
#define TAXIS_WAITPOLICY_H

#include <stdlib.h>
#include <unistd.h>

/* Pause instructions an idle thread waits before it sleeps. */
#define TAXIS_SPIN_COUNT "10000"

/* Sets GOMP_SPINCOUNT=TAXIS_SPIN_COUNT unless it or OMP_WAIT_POLICY is set
 * (processes started from here inherit it); with reexec, then executes
 * the program again (argv as given) so that its own OpenMP runtime takes
 * it. Returns only when nothing was to be done or the exec failed. */
static void taxis_wait_policy(char **argv, int reexec)
{
    if (getenv("OMP_WAIT_POLICY") || getenv("GOMP_SPINCOUNT")) return;
    setenv("GOMP_SPINCOUNT", TAXIS_SPIN_COUNT, 0);
    /* not under valgrind (without --trace-children its launcher cannot
     * run the program again): there libgomp's default holds */
    if (!reexec || getenv("VALGRIND_LAUNCHER")) return;
    /* the program's own path (under valgrind /proc/self/exe is the tool,
     * but readlink gives the program) */
    char self[4096];
    const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    if (n <= 0 || (size_t)n >= sizeof self - 1) return;
    self[n] = '\0';
    execv(self, argv); /* on failure: go on with libgomp's default */
}

#endif
