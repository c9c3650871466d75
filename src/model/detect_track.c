/* detect_track: tracking (docs/MODEL.md 6) -- each structure keeps the id
 * of the previous step's structure it shares most members with, or gets a
 * new one, and the births, deaths, merges and splits between the two
 * steps are recorded. */
#include "detect_impl.h"

#include <stdlib.h>
#include <string.h>

static void add_event(struct taxis_detect *d, long step, enum taxis_event_kind kind, int id, int other)
{
    struct taxis_event *e = &d->ev[d->nev++];
    e->step = step;
    e->kind = kind;
    e->id = id;
    e->other = other;
}

static int by_id(const void *pa, const void *pb)
{
    const struct taxis_structure *a = pa, *b = pb;
    return (a->id > b->id) - (a->id < b->id);
}

/* For each component c, the previous structure sharing most of its
 * members (best_prev, best_count; ties: smaller index), and for each
 * previous structure p the component that keeps its id (claim: the one
 * sharing most, ties: the first) and the component holding most of it
 * (pbest_comp, pbest_count). */
static void tally_previous(struct taxis_detect *d, size_t ncomp)
{
    const size_t nprev = d->nprev;
    for (size_t p = 0; p < nprev; p++) {
        d->tally[p] = 0;
        d->claim[p] = -1;
        d->pbest_comp[p] = -1;
        d->pbest_count[p] = 0;
    }
    for (size_t c = 0; c < ncomp; c++) {
        size_t ntouched = 0;
        for (size_t k = d->comp_start[c]; k < d->comp_start[c + 1]; k++) {
            const int p = d->prev_sidx[d->member[k]];
            if (p < 0) continue;
            if (d->tally[p]++ == 0) d->touched[ntouched++] = p;
        }
        int best = -1, best_count = 0;
        for (size_t t = 0; t < ntouched; t++) {
            const int p = d->touched[t];
            if (d->tally[p] > best_count || (d->tally[p] == best_count && p < best)) {
                best = p;
                best_count = d->tally[p];
            }
            if (d->tally[p] > d->pbest_count[p]) { /* c ascending: ties keep the first */
                d->pbest_count[p] = d->tally[p];
                d->pbest_comp[p] = (int)c;
            }
            d->tally[p] = 0;
        }
        d->best_prev[c] = best;
        d->best_count[c] = best_count;
        if (best >= 0 && (d->claim[best] < 0 || best_count > d->best_count[d->claim[best]]))
            d->claim[best] = (int)c;
    }
}

/* Each component's id: the claimed previous one's (and its birth step), or
 * a fresh one with a BIRTH or a SPLIT; then each previous structure not
 * continued, a MERGE or a DEATH. */
static void assign_ids(struct taxis_detect *d, size_t ncomp, long step)
{
    d->nev = 0;
    for (size_t c = 0; c < ncomp; c++) {
        const int b = d->best_prev[c];
        d->comp_continued[c] = b >= 0 && d->claim[b] == (int)c;
        if (d->comp_continued[c]) {
            d->comp_id[c] = d->prev[b].id;
            d->st[c].birth_step = d->prev[b].birth_step;
        } else {
            d->comp_id[c] = d->next_id++;
            add_event(d, step, b < 0 ? TAXIS_EVENT_BIRTH : TAXIS_EVENT_SPLIT, d->comp_id[c],
                      b < 0 ? -1 : d->prev[b].id);
        }
        d->st[c].id = d->comp_id[c];
    }
    for (size_t p = 0; p < d->nprev; p++) {
        if (d->claim[p] >= 0) continue;
        const int q = d->pbest_comp[p];
        if (q >= 0 && d->comp_continued[q] && 2 * d->pbest_count[p] > d->prev[p].members)
            add_event(d, step, TAXIS_EVENT_MERGE, d->comp_id[q], d->prev[p].id);
        else add_event(d, step, TAXIS_EVENT_DEATH, d->prev[p].id, -1);
    }
}

/* The structures ordered by id, kept as the next step's previous ones,
 * and each agent's id and place among them. */
static void remember_structures(struct taxis_detect *d, size_t ncomp)
{
    qsort(d->st, ncomp, sizeof *d->st, by_id);
    /* position of component c in the sorted order: ids are unique, search */
    for (size_t c = 0; c < ncomp; c++) {
        size_t lo = 0, hi = ncomp;
        while (lo < hi) {
            size_t mid = lo + (hi - lo) / 2;
            if (d->st[mid].id < d->comp_id[c]) lo = mid + 1;
            else hi = mid;
        }
        d->rank[c] = (int)lo;
    }
    memcpy(d->prev, d->st, ncomp * sizeof *d->st);
    d->nprev = d->nst = ncomp;
    for (size_t i = 0; i < d->n; i++) {
        const int c = d->comp[i];
        d->structure_of[i] = c >= 0 ? d->comp_id[c] : -1;
        d->prev_sidx[i] = c >= 0 ? d->rank[c] : -1;
    }
}

/* Tracking, docs/MODEL.md 6: a structure keeps the id of the previous structure
 * with which it shares most members (ties: smaller id). When several claim
 * the same id, the one sharing more members keeps it (ties: smaller smallest
 * member), the others get fresh ids and a SPLIT. A previous structure not
 * continued whose members mostly (more than half) went into one structure
 * that kept another id is a MERGE into it; otherwise a DEATH. A structure
 * sharing no member with the previous step is a BIRTH. Events are recorded
 * BIRTH/SPLIT in order of components, then MERGE/DEATH in order of old ids. */
void taxis_detect_track_structures(struct taxis_detect *d, size_t ncomp, long step)
{
    tally_previous(d, ncomp);
    assign_ids(d, ncomp, step);
    remember_structures(d, ncomp);
}
