/* share: a loop's items shared out by stretches (see share.h). */
#include "share.h"

#include <stdlib.h>

struct taxis_share *taxis_share_create(int threads)
{
    if (threads < 1) threads = 1;
    struct taxis_share *sh = malloc(sizeof *sh);
    if (!sh) return NULL;
    sh->s = aligned_alloc(64, (size_t)threads * sizeof *sh->s);
    if (!sh->s) {
        free(sh);
        return NULL;
    }
    sh->cap = threads;
    sh->tn = 0;
    return sh;
}

void taxis_share_free(struct taxis_share *sh)
{
    if (!sh) return;
    free(sh->s);
    free(sh);
}

void taxis_share_reset(struct taxis_share *sh, size_t m, int tn)
{
    if (tn > sh->cap) tn = sh->cap; /* (a larger team: the extra threads only steal) */
    sh->tn = tn;
    for (int t = 0; t < tn; t++) {
        uint64_t f = m * (size_t)t / (size_t)tn, b = m * (size_t)(t + 1) / (size_t)tn;
        atomic_store_explicit(&sh->s[t].fb, f << 32 | b, memory_order_relaxed);
    }
}

/* One item off the front (own stretch) or the back (another's) of stretch
 * u, or -1 if it is empty. */
static long take(struct taxis_share *sh, int u, int front)
{
    _Atomic uint64_t *p = &sh->s[u].fb;
    uint64_t v = atomic_load_explicit(p, memory_order_relaxed);
    for (;;) {
        const uint64_t f = v >> 32, b = v & 0xffffffffu;
        if (f >= b) return -1;
        const uint64_t w = front ? (f + 1) << 32 | b : f << 32 | (b - 1);
        /* (relaxed: an item's work needs no order with another's; the
         * loop's closing barrier orders the results) */
        if (atomic_compare_exchange_weak_explicit(p, &v, w, memory_order_relaxed, memory_order_relaxed))
            return (long)(front ? f : b - 1);
    }
}

long taxis_share_next(struct taxis_share *sh, int t)
{
    if (t < sh->tn) {
        long k = take(sh, t, 1);
        if (k >= 0) return k;
    }
    for (;;) {
        int best = -1;
        uint64_t most = 0;
        for (int u = 0; u < sh->tn; u++) {
            const uint64_t v = atomic_load_explicit(&sh->s[u].fb, memory_order_relaxed);
            const uint64_t f = v >> 32, b = v & 0xffffffffu;
            if (b > f && b - f > most) {
                most = b - f;
                best = u;
            }
        }
        if (best < 0) return -1;
        long k = take(sh, best, 0);
        if (k >= 0) return k;
    }
}
