/* waitpolicy: OpenMP's idle threads sleep rather than spin, unless the
 * user chose (OMP_WAIT_POLICY or GOMP_SPINCOUNT set). Included once by each
 * executable (taxis, taxis_bench): it hooks the program's preinit array,
 * which runs before any library's constructor, so before libgomp reads its
 * environment (setenv in main would be too late).
 *
 * Why: spinning threads take their core from whatever else runs there: two
 * runs side by side on as many cores as each has threads take several times
 * as long as one (each team's waiting threads spin against the other's
 * working ones); a team whose threads sleep when idle shares the node
 * (bench/load.sh measures it; bench/HISTORY.md has the figures). */
#ifndef TAXIS_WAITPOLICY_H
#define TAXIS_WAITPOLICY_H

#include <stdlib.h>

static void taxis_wait_policy_preinit(int argc, char **argv, char **envp)
{
    (void)argc;
    (void)argv;
    (void)envp;
    if (!getenv("OMP_WAIT_POLICY") && !getenv("GOMP_SPINCOUNT")) setenv("OMP_WAIT_POLICY", "PASSIVE", 0);
}

__attribute__((section(".preinit_array"),
               used)) static void (*const taxis_wait_policy_hook)(int, char **,
                                                                  char **) = taxis_wait_policy_preinit;

#endif
