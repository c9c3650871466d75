/* coreslots: the cores a user's sweeps share on one machine.
 *
 * Two sweeps started side by side would each run as many one-thread runs
 * as there are cores, so twice as many processes as cores take turns and
 * both finish later than if one had waited for the other. Every sweep of a
 * user takes one slot a thread before it starts a run and gives it back when
 * the run ends, so together they never run more threads than the cores, and
 * two sweeps at once take no longer than one after the other.
 *
 * A slot is an flock(2) on one of CORES files in a folder named after the
 * user and the set of cores the process may use (its affinity mask): the
 * kernel releases a slot when its holder ends, however it ends, so a killed
 * sweep cannot leak one; and processes bound to different cores (Slurm
 * jobs, MPI ranks bound to cores) get different folders and do not wait for
 * each other. Without a usable folder (TMPDIR read-only, say) every take
 * succeeds: the sweep runs as it would alone. */
#ifndef TAXIS_CORESLOTS_H
#define TAXIS_CORESLOTS_H

struct taxis_coreslots {
    char dir[512]; /* "" when slots are not in use */
    int cores;     /* slot files 0 .. cores-1 */
};

/* Find or make the slot folder for the CORES cores of this process.
 * Never fails: on any error the slots are simply not used. */
void taxis_coreslots_open(struct taxis_coreslots *s, int cores);

/* Take n free slots now, without waiting: their descriptors go to fds[0..n)
 * and 1 is returned; 0 (none taken) when fewer than n are free. With slots
 * not in use, returns 1 and sets every fds[i] to -1. */
int taxis_coreslots_take(const struct taxis_coreslots *s, int n, int *fds);

/* Give back the n slots taken into fds (-1 entries are skipped). */
void taxis_coreslots_give(int n, int *fds);

#endif
