/* share: the items [0, m) of a loop shared among a team's threads so that
 * each thread keeps to one stretch of them from step to step.
 *
 * The per-agent arrays are laid out along space (sim.c numbers the agents
 * along the Morton curve, and the neighbour search goes in Morton order), so
 * the same stretch of items is the same agents and the same cache lines in
 * every phase. A line last written by the other core costs about ten times a
 * line of one's own cache (bench/HISTORY.md has the measurements), which a
 * dynamic schedule, dealing out neighbouring items to alternate threads,
 * pays again in every phase. Thread t takes the items of stretch t (the t-th
 * of tn equal parts) from the front; once they are done it takes items from
 * the back of the stretch with the most left, so a thread that finishes
 * early still helps: the balance of a dynamic schedule, the locality of a
 * static one. Which thread runs an item never changes a result. */
#ifndef TAXIS_SHARE_H
#define TAXIS_SHARE_H

#include <stdatomic.h>
#include <stddef.h>
#include <stdint.h>

/* one stretch: (front << 32) | back, one cache line each */
struct taxis_share_stretch {
    _Atomic uint64_t fb;
    char pad[64 - sizeof(uint64_t)];
};

struct taxis_share {
    struct taxis_share_stretch *s;
    int cap; /* stretches allocated */
    int tn;  /* stretches in use: the team's size */
};

/* Room for teams of up to `threads`; NULL out of memory. */
struct taxis_share *taxis_share_create(int threads);
void taxis_share_free(struct taxis_share *sh); /* NULL: nothing */

/* Split [0, m) (m < 2^32) into tn stretches: by one thread, before any
 * taxis_share_next (in an omp single, whose barrier then orders them). */
void taxis_share_reset(struct taxis_share *sh, size_t m, int tn);

/* The next item for thread t, or -1 when every item has been taken. */
long taxis_share_next(struct taxis_share *sh, int t);

#endif
