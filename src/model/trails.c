/* trails: each agent's last K positions and its last join, for the paths
 * layer (trails.h). */
#include "trails.h"

#include <stdlib.h>

#include "snapshot.h"
#include "taxis/sim.h"
#include "util.h"

static void put_row(struct taxis_trails *t, long step, const double *x, const double *y)
{
    float *rx = t->x + (size_t)(step % t->K) * t->n, *ry = t->y + (size_t)(step % t->K) * t->n;
    for (size_t i = 0; i < t->n; i++) {
        rx[i] = (float)x[i];
        ry[i] = (float)y[i];
    }
}

struct taxis_trails *taxis_trails_create(size_t n, int K, long step, const double *x, const double *y)
{
    struct taxis_trails *t = calloc(1, sizeof *t);
    if (!t || K < 1) {
        free(t);
        return NULL;
    }
    const size_t m = n ? n : 1;
    t->n = n;
    t->K = K;
    t->first = t->last = step;
    t->x = taxis_malloc2((size_t)K * m, sizeof *t->x);
    t->y = taxis_malloc2((size_t)K * m, sizeof *t->y);
    t->joined_at = calloc(m, sizeof *t->joined_at);
    t->joined_to = calloc(m, sizeof *t->joined_to);
    if (!t->x || !t->y || !t->joined_at || !t->joined_to) {
        taxis_trails_free(t);
        return NULL;
    }
    put_row(t, step, x, y);
    return t;
}

void taxis_trails_free(struct taxis_trails *t)
{
    if (!t) return;
    free(t->x);
    free(t->y);
    free(t->joined_at);
    free(t->joined_to);
    free(t);
}

void taxis_trails_record(struct taxis_trails *t, long step, const struct taxis_join *joins, size_t njoins,
                         const double *x, const double *y)
{
    for (size_t k = 0; k < njoins; k++) {
        t->joined_at[joins[k].agent] = joins[k].step;
        t->joined_to[joins[k].agent] = joins[k].structure;
    }
    t->last = step;
    put_row(t, step, x, y);
}

/* 1 if agent i joined a structure in the last K steps. */
static int joined_lately(const struct taxis_trails *t, size_t i)
{
    return t->joined_at[i] > 0 && t->joined_at[i] > t->last - t->K;
}

int taxis_trails_snapshot(const struct taxis_trails *t, struct taxis_snapshot *snap)
{
    const long now = t->last, from = now - t->K + 1 > t->first ? now - t->K + 1 : t->first;
    const size_t len = (size_t)(now - from + 1);
    size_t m = 0;
    for (size_t i = 0; i < t->n; i++) m += joined_lately(t, i);
    snap->npaths = 0;
    if (taxis_snapshot_reserve_paths(snap, m, m * len) != 0) return -1;
    size_t p = 0;
    snap->path_start[0] = 0;
    for (size_t i = 0; i < t->n; i++) {
        if (!joined_lately(t, i)) continue;
        for (long s = from; s <= now; s++, p++) {
            snap->path_x[p] = t->x[(size_t)(s % t->K) * t->n + i];
            snap->path_y[p] = t->y[(size_t)(s % t->K) * t->n + i];
        }
        snap->path_structure[snap->npaths] = t->joined_to[i];
        snap->path_start[++snap->npaths] = p;
    }
    return 0;
}
