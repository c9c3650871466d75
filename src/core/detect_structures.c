/* detect_structures: structures (docs/MODEL.md 6) -- the connected
 * components of the link graph, found by a union-find the threads share,
 * numbered by their smallest member, and each one reified: members,
 * centroid, occupied-cell area, link weights. */
#include "detect_impl.h"

#include <string.h>

static const double PI = 3.14159265358979323846;

/* Union-find shared by the threads: parent[i] <= i always (a root is only
 * ever hung under a smaller one, by compare-and-swap), so a tree's root is
 * its smallest member and the final forest -- the components -- does not
 * depend on the order of the unions. Path halving only ever points a
 * non-root at an ancestor, so racing halvings are harmless. */
static int uf_find(int *parent, int i)
{
    for (;;) {
        int p = __atomic_load_n(&parent[i], __ATOMIC_RELAXED);
        if (p == i) return i;
        int gp = __atomic_load_n(&parent[p], __ATOMIC_RELAXED);
        if (gp != p) __atomic_compare_exchange_n(&parent[i], &p, gp, 0, __ATOMIC_RELAXED, __ATOMIC_RELAXED);
        i = gp;
    }
}

static void uf_union(int *parent, int a, int b)
{
    for (;;) {
        a = uf_find(parent, a);
        b = uf_find(parent, b);
        if (a == b) return;
        if (a > b) {
            const int t = a;
            a = b;
            b = t;
        }
        int root = b; /* hang b under a, if b is still a root */
        if (__atomic_compare_exchange_n(&parent[b], &root, a, 0, __ATOMIC_RELAXED, __ATOMIC_RELAXED)) return;
    }
}

/* Structures, docs/MODEL.md 6: connected components of the link graph (agents
 * with at least one link, so two or more members), numbered by their
 * smallest member; members grouped by component in ascending order. Returns
 * the count, or (size_t)-1 out of memory. */
size_t taxis_detect_link_components(struct taxis_detect *d)
{
    const size_t n = d->n;
    const long ln = (long)n;
    const int maxt = detect_threads();
    const size_t *ls = d->link_start;
    size_t ncomp = 0;
    if (taxis_grow((void **)&d->row_cnt, &d->row_cnt_cap, (size_t)maxt * n, sizeof *d->row_cnt) != 0)
        return (size_t)-1;
#pragma omp parallel num_threads(maxt) if (ln >= TAXIS_DETECT_PAR_MIN)
    {
        const int nt = omp_get_num_threads(), t = omp_get_thread_num();
        const size_t lo = n * (size_t)t / (size_t)nt, hi = n * (size_t)(t + 1) / (size_t)nt;
        for (size_t i = lo; i < hi; i++) d->parent[i] = (int)i;
#pragma omp barrier
#pragma omp for schedule(dynamic, 1024)
        for (long i = 0; i < ln; i++)
            for (size_t l = ls[i]; l < ls[i + 1]; l++) {
                const int j = d->link_j[l];
                if (j > (int)i) uf_union(d->parent, (int)i, j);
            }
        /* (the loop's barrier orders the unions before the finds) every
         * linked agent straight to its root, and the roots of this range
         * counted: components are numbered in order of their root, their
         * smallest member */
        size_t roots = 0;
        for (size_t i = lo; i < hi; i++)
            if (ls[i] < ls[i + 1]) {
                const int r = uf_find(d->parent, (int)i);
                __atomic_store_n(&d->parent[i], r, __ATOMIC_RELAXED);
                roots += (size_t)r == i;
            }
        d->part[t] = roots;
#pragma omp barrier
#pragma omp single
        ncomp = exclusive_prefix(d->part, nt);
        size_t c = d->part[t];
        for (size_t i = lo; i < hi; i++)
            d->comp[i] = ls[i] == ls[i + 1] ? -1 : (size_t)d->parent[i] == i ? (int)c++ : -2;
#pragma omp barrier
        /* members: counted per thread range and component, laid out
         * component by component, thread ranges in order within one, so
         * each component's members ascend */
        uint32_t *cnt = d->row_cnt + (size_t)t * n;
        memset(cnt, 0, ncomp * sizeof *cnt);
        for (size_t i = lo; i < hi; i++) {
            if (d->comp[i] == -2) d->comp[i] = d->comp[d->parent[i]]; /* a root, smaller, labelled */
            if (d->comp[i] >= 0) cnt[d->comp[i]]++;
        }
#pragma omp barrier
#pragma omp for schedule(static)
        for (long lc = 0; lc < (long)ncomp; lc++) {
            size_t sum = 0;
            for (int u = 0; u < nt; u++) {
                uint32_t *cu = d->row_cnt + (size_t)u * n + lc;
                const uint32_t v = *cu;
                *cu = (uint32_t)sum;
                sum += v;
            }
            d->comp_start[lc + 1] = sum;
        }
#pragma omp single
        {
            d->comp_start[0] = 0;
            for (size_t k = 0; k < ncomp; k++) d->comp_start[k + 1] += d->comp_start[k];
        }
        for (size_t i = lo; i < hi; i++)
            if (d->comp[i] >= 0) {
                const size_t k = (size_t)d->comp[i];
                d->member[d->comp_start[k] + cnt[k]++] = (int)i;
            }
    }
    return ncomp;
}

/* Circular mean on [-a, a): the centroid of a periodic axis, inside the
 * structure even when it straddles the edge, wrapped into the domain. */
static double circular_mean(double sc, double ss, double a)
{
    double phi = atan2(ss, sc);
    if (phi < 0) phi += 2 * PI;
    double x = -a + a * phi / PI;
    return x >= a ? x - 2 * a : x;
}

/* The reified structure of each component: members, centroid, occupied-cell
 * area (distinct patches times Delta^2, Delta = 2a/P), link weights. */
void taxis_detect_structure_stats(struct taxis_detect *d, const struct taxis_zone_view *z, size_t ncomp,
                                  long step)
{
    const double a = z->half_width;
    const int P = d->patches;
    const double delta = 2 * a / P;
    const long n = (long)d->n;
    if (z->periodic) {
        const double k = PI / a;
#pragma omp parallel for schedule(static) if (n >= TAXIS_DETECT_PAR_MIN)
        for (long i = 0; i < n; i++)
            if (d->comp[i] >= 0) {
                d->trig[4 * i + 0] = cos((z->x[i] + a) * k);
                d->trig[4 * i + 1] = sin((z->x[i] + a) * k);
                d->trig[4 * i + 2] = cos((z->y[i] + a) * k);
                d->trig[4 * i + 3] = sin((z->y[i] + a) * k);
            }
    }
    /* each component on its own (in parallel): its link weights summed over
     * its members in ascending order and their links in ascending order,
     * the order of one walk over all links; occupied cells stamped in the
     * thread's own patch array */
    const size_t PP = (size_t)P * (size_t)P;
    const int stamp_threads = omp_get_max_threads() < d->stamp_threads ? omp_get_max_threads()
                                                                       : d->stamp_threads;
#pragma omp parallel num_threads(stamp_threads) if (n >= TAXIS_DETECT_PAR_MIN)
    {
        const int t = omp_get_thread_num();
        uint32_t *stamps = d->patch_stamp + (size_t)t * PP;
#pragma omp for schedule(dynamic, 4)
        for (long lc = 0; lc < (long)ncomp; lc++) {
            const size_t c = (size_t)lc;
            struct taxis_structure *s = &d->st[c];
            const size_t b = d->comp_start[c], e = d->comp_start[c + 1];
            double wsum = 0, wmax = 0;
            size_t nlinks = 0;
            double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
            size_t cells = 0;
            if (++d->stamp[t] == 0) { /* wrapped: forget every stamp */
                memset(stamps, 0, PP * sizeof *stamps);
                d->stamp[t] = 1;
            }
            const uint32_t stamp = d->stamp[t];
            for (size_t k = b; k < e; k++) {
                const int i = d->member[k];
                for (size_t l = d->link_start[i]; l < d->link_start[i + 1]; l++)
                    if (d->link_j[l] > i) {
                        const double w = d->link_w[l];
                        wsum += w;
                        if (w > wmax) wmax = w;
                        nlinks++;
                    }
                if (z->periodic) {
                    s0 += d->trig[4 * (size_t)i + 0];
                    s1 += d->trig[4 * (size_t)i + 1];
                    s2 += d->trig[4 * (size_t)i + 2];
                    s3 += d->trig[4 * (size_t)i + 3];
                } else {
                    s0 += z->x[i];
                    s2 += z->y[i];
                }
                long px = (long)floor((z->x[i] + a) / delta), py = (long)floor((z->y[i] + a) / delta);
                px = px < 0 ? 0 : px >= P ? P - 1 : px;
                py = py < 0 ? 0 : py >= P ? P - 1 : py;
                uint32_t *cell = &stamps[(size_t)py * (size_t)P + (size_t)px];
                if (*cell != stamp) {
                    *cell = stamp;
                    cells++;
                }
            }
            const double m = (double)(e - b);
            s->members = (int)(e - b);
            s->cx = z->periodic ? circular_mean(s0, s1, a) : s0 / m;
            s->cy = z->periodic ? circular_mean(s2, s3, a) : s2 / m;
            s->area = (double)cells * delta * delta;
            s->mean_weight = nlinks ? wsum / (double)nlinks : 0;
            s->max_weight = wmax;
            s->birth_step = step;
            s->id = -1;
        }
    }
}
