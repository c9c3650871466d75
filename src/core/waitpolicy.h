/* waitpolicy: OpenMP's idle threads sleep rather than spin, unless the
 * user chose (OMP_WAIT_POLICY or GOMP_SPINCOUNT set). Included once by each
 * executable (taxis, taxis_bench), which calls taxis_wait_policy first
 * thing in main.
 *
 * Why: spinning threads take their core from whatever else runs there, and
 * on a busy machine from their own team's working thread: libgomp's
 * default spins 300000 times at every barrier, and a step has dozens of
 * barriers (bench/load.sh measures a run beside other work).
 *
 * How: libgomp reads its environment in its constructor, before main, so
 * the variables must be in the environment the process started with; a
 * setenv from the preinit array is lost, because glibc installs the
 * startup environment again after the preinit functions run. So the
 * variables are set here and, where the command runs OpenMP teams, the
 * program executes itself again with them (cheap: the command loads only
 * the model's libraries, src/cli/modules.h). */
#ifndef TAXIS_WAITPOLICY_H
#define TAXIS_WAITPOLICY_H

#include <stdlib.h>
#include <unistd.h>

/* Sets OMP_WAIT_POLICY=PASSIVE and GOMP_SPINCOUNT=0 unless either is set
 * (processes started from here inherit them); with reexec, then executes
 * the program again (argv as given) so that its own OpenMP runtime takes
 * them. Returns only when nothing was to be done or the exec failed. */
static void taxis_wait_policy(char **argv, int reexec)
{
    if (getenv("OMP_WAIT_POLICY") || getenv("GOMP_SPINCOUNT")) return;
    setenv("OMP_WAIT_POLICY", "PASSIVE", 0);
    setenv("GOMP_SPINCOUNT", "0", 0);
    /* not under valgrind (without --trace-children its launcher cannot
     * run the program again): there the threads spin */
    if (!reexec || getenv("VALGRIND_LAUNCHER")) return;
    /* the program's own path (under valgrind /proc/self/exe is the tool,
     * but readlink gives the program) */
    char self[4096];
    const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    if (n <= 0 || (size_t)n >= sizeof self - 1) return;
    self[n] = '\0';
    execv(self, argv); /* on failure: go on, spinning */
}

#endif
