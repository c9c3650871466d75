/* snapshot: allocation of the read-only frame copy handed to the renderer
 * (the renderer cuts it to render.view's window: render_snapshot.c). */
#include "snapshot.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "util.h"

struct taxis_snapshot *taxis_snapshot_create(size_t n, int patches, size_t nlinks)
{
    struct taxis_snapshot *s = calloc(1, sizeof *s);
    if (!s) return NULL;
    size_t np = (size_t)patches * (size_t)patches;
    s->n = n;
    s->patches = patches;
    s->x = calloc(n ? n : 1, sizeof *s->x);
    s->y = calloc(n ? n : 1, sizeof *s->y);
    s->u = calloc(n ? n : 1, sizeof *s->u);
    s->state = calloc(n ? n : 1, sizeof *s->state);
    s->structure = calloc(n ? n : 1, sizeof *s->structure);
    s->signal = calloc(np ? np : 1, sizeof *s->signal);
    s->density_field = calloc(np ? np : 1, sizeof *s->density_field);
    if (!s->x || !s->y || !s->u || !s->state || !s->structure || !s->signal || !s->density_field ||
        taxis_snapshot_reserve_links(s, nlinks) != 0) {
        taxis_snapshot_free(s);
        return NULL;
    }
    return s;
}

int taxis_snapshot_reserve_links(struct taxis_snapshot *s, size_t nlinks)
{
    if (nlinks <= s->link_cap && s->link_i) return 0;
    size_t cap = s->link_cap ? s->link_cap : 16;
    while (cap < nlinks) {
        if (cap > SIZE_MAX / 2) return -1;
        cap *= 2;
    }
    int *li = taxis_realloc2(s->link_i, cap, sizeof *li);
    if (!li) return -1;
    s->link_i = li;
    int *lj = taxis_realloc2(s->link_j, cap, sizeof *lj);
    if (!lj) return -1;
    s->link_j = lj;
    double *w = taxis_realloc2(s->link_w, cap, sizeof *w);
    if (!w) return -1;
    s->link_w = w;
    s->link_cap = cap;
    return 0;
}

int taxis_snapshot_reserve_paths(struct taxis_snapshot *s, size_t npaths, size_t npoints)
{
    size_t cap = s->path_cap;
    if (taxis_grow((void **)&s->path_start, &cap, npaths + 1, sizeof *s->path_start) != 0) return -1;
    cap = s->path_cap;
    if (taxis_grow((void **)&s->path_structure, &cap, npaths + 1, sizeof *s->path_structure) != 0) return -1;
    s->path_cap = cap;
    cap = s->point_cap;
    if (taxis_grow((void **)&s->path_x, &cap, npoints ? npoints : 1, sizeof *s->path_x) != 0) return -1;
    cap = s->point_cap;
    if (taxis_grow((void **)&s->path_y, &cap, npoints ? npoints : 1, sizeof *s->path_y) != 0) return -1;
    s->point_cap = cap;
    return 0;
}

int taxis_snapshot_copy_paths(struct taxis_snapshot *to, const struct taxis_snapshot *from)
{
    to->npaths = 0;
    if (!from->npaths) return 0;
    const size_t m = from->npaths, points = from->path_start[m];
    if (taxis_snapshot_reserve_paths(to, m, points) != 0) return -1;
    memcpy(to->path_start, from->path_start, (m + 1) * sizeof *to->path_start);
    memcpy(to->path_structure, from->path_structure, m * sizeof *to->path_structure);
    memcpy(to->path_x, from->path_x, points * sizeof *to->path_x);
    memcpy(to->path_y, from->path_y, points * sizeof *to->path_y);
    to->npaths = m;
    return 0;
}

void taxis_snapshot_free(struct taxis_snapshot *s)
{
    if (!s) return;
    free(s->path_start);
    free(s->path_structure);
    free(s->path_x);
    free(s->path_y);
    free(s->x);
    free(s->y);
    free(s->u);
    free(s->state);
    free(s->structure);
    free(s->signal);
    free(s->density_field);
    free(s->link_i);
    free(s->link_j);
    free(s->link_w);
    free(s);
}
