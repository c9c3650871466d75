/* detect: the Hopfield network of agents of docs/MODEL.md section 6 -- inputs,
 * states, Hebbian links, structures as connected components, and their
 * tracking from step to step. The update's order, the inputs, thresholds
 * and states are here; learning in detect_learn.c, the structures in
 * detect_structures.c, their tracking in detect_track.c (detect_impl.h).
 *
 * Readings of docs/MODEL.md section 6 taken here (the paper is ambiguous on them):
 *
 * - Zone of a pair. The input I_i sums over i's own zone (the CSR list of i).
 *   Learning works on unordered pairs "within each other's zone": with
 *   detection.zone_rule = max, |xi - xj| <= max(hi, hj), i.e. the pair is in
 *   i's list or in j's; with zone_rule = min, <= min(hi, hj), in both lists.
 * - When links form. Links are created, strengthened and removed only on
 *   learning steps, step >= learn_after, whether detection.learning is on or
 *   off; before that no link exists, so there is no structure either. This
 *   keeps the with/without learning runs comparable (paper Fig. 5): they find
 *   structures from the same step and differ only in the weights.
 * - Learning off (mu = 0). Links form and disappear by the same rules, but a
 *   link's weight is R = S_ij of the current step, not an accumulation: every
 *   link then weighs about the same, which is what the paper reports for its
 *   mu = 0 run. The counter n stays 0 and theta = lambda rho nu.
 * - Learning on (mu = 1/n). A link that survives gets P_ij += R, a new one
 *   P_ij = R, R = S_ij of this step, once per unordered pair (the paper's
 *   R/2 from each side). n counts the steps on which learning ran; the input
 *   of step t uses mu = 1/n with n the learning steps before t (mu = 0 while
 *   n = 0), and the links left by step t-1.
 * - Threshold. theta = lambda rho c + mu rho' c n with c = nu, or with
 *   threshold_count = zone c = n_i, agent i's own count of others in its zone.
 * - Similarity and pairs (detection.similarity, detection.pairs). S_ij is
 *   over the largest u of all agents, or (zone) over M_i, the largest of i
 *   and zone(i), in I_i, and over max(M_i, M_j) in a link's R so that both
 *   ends give the same weight. With pairs = similar only pairs with
 *   |u_i - u_j| <= rho max(u_i, u_j) count in I_i's similarity sum and may
 *   link; the linked sum of I_i is over the links as they are.
 *
 * Zone lists come in any order (the search's): nothing here depends on it
 * but the rounding of the similarity sum, taken in list order, which is the
 * same for any thread count. Whether j is in zone(i) is r_ij <= h_i with
 * r_ij the search's own distance (in_zone), so no list is searched.
 *
 * Determinism: every parallel loop writes only its own agents' (or rows',
 * or components') slots, or lays shared output out by per-thread counts in
 * thread-range order; sums run in a fixed order (list order, or ascending
 * link index); link rows are sorted; components come from a union-find
 * whose roots are always the smallest member. Results are bit-identical
 * for any number of threads.
 */
#include "detect_impl.h"

#include <stdlib.h>
#include <string.h>

static void *xcalloc(size_t count, size_t size) { return calloc(count ? count : 1, size); }

struct taxis_detect *taxis_detect_create(const struct taxis_detect_params *p, size_t n, char *err,
                                         size_t errlen)
{
    if (p->patches < 1 || p->nu < 0 || n > (size_t)INT32_MAX) {
        if (err && errlen)
            snprintf(err, errlen,
                     "detect: invalid parameters (signal.patches = %d, agents.neighbours = %d, "
                     "%zu agents)",
                     p->patches, p->nu, n);
        return NULL;
    }
    struct taxis_detect *d = calloc(1, sizeof *d);
    if (!d) goto oom;
    d->n = n;
    d->learning = p->learning;
    d->learn_after = p->learn_after;
    d->lambda = p->lambda;
    d->rho = p->rho;
    d->rho_prime = p->rho_prime;
    d->nu = p->nu;
    d->threshold_count = p->threshold_count;
    d->zone_rule = p->zone_rule;
    d->similarity = p->similarity;
    d->pairs = p->pairs;
    d->patches = p->patches;
    d->sort_ids = taxis_detect_sort_ids_by_isa[taxis_isa()];
    size_t half = n / 2 + 1; /* a structure has >= 2 members */
    d->state = xcalloc(n, sizeof *d->state);
    d->input = xcalloc(n, sizeof *d->input);
    d->theta_i = xcalloc(n, sizeof *d->theta_i);
    d->zone_max = xcalloc(n, sizeof *d->zone_max);
    d->link_start = xcalloc(n + 1, sizeof *d->link_start);
    d->next_start = xcalloc(n + 1, sizeof *d->next_start);
    d->own_count = xcalloc(n, sizeof *d->own_count);
    d->parent = xcalloc(n, sizeof *d->parent);
    d->comp = xcalloc(n, sizeof *d->comp);
    d->comp_start = xcalloc(half + 1, sizeof *d->comp_start);
    d->member = xcalloc(n, sizeof *d->member);
    d->trig = xcalloc(4 * n, sizeof *d->trig);
    d->stamp_threads = omp_get_max_threads();
    d->patch_stamp = xcalloc((size_t)d->stamp_threads * (size_t)p->patches * (size_t)p->patches,
                             sizeof *d->patch_stamp);
    d->stamp = xcalloc((size_t)d->stamp_threads, sizeof *d->stamp);
    d->st = xcalloc(half, sizeof *d->st);
    d->structure_of = xcalloc(n, sizeof *d->structure_of);
    d->comp_id = xcalloc(half, sizeof *d->comp_id);
    d->comp_continued = xcalloc(half, sizeof *d->comp_continued);
    d->best_prev = xcalloc(half, sizeof *d->best_prev);
    d->best_count = xcalloc(half, sizeof *d->best_count);
    d->tally = xcalloc(half, sizeof *d->tally);
    d->touched = xcalloc(half, sizeof *d->touched);
    d->claim = xcalloc(half, sizeof *d->claim);
    d->pbest_comp = xcalloc(half, sizeof *d->pbest_comp);
    d->pbest_count = xcalloc(half, sizeof *d->pbest_count);
    d->prev = xcalloc(half, sizeof *d->prev);
    d->prev_sidx = xcalloc(n, sizeof *d->prev_sidx);
    d->rank = xcalloc(half, sizeof *d->rank);
    d->ev = xcalloc(2 * half, sizeof *d->ev);
    if (!d->state || !d->input || !d->theta_i || !d->zone_max || !d->link_start || !d->next_start ||
        !d->own_count || !d->parent || !d->comp || !d->comp_start || !d->member || !d->trig ||
        !d->patch_stamp || !d->stamp || !d->st || !d->structure_of || !d->comp_id || !d->comp_continued ||
        !d->best_prev || !d->best_count || !d->tally || !d->touched || !d->claim || !d->pbest_comp ||
        !d->pbest_count || !d->prev || !d->prev_sidx || !d->rank || !d->ev)
        goto oom;
    for (size_t i = 0; i < n; i++) {
        d->structure_of[i] = -1;
        d->prev_sidx[i] = -1;
    }
    d->theta = taxis_detect_threshold(d->lambda, d->rho, d->rho_prime, 0.0, d->nu, 0);
    return d;
oom:
    taxis_detect_free(d);
    if (err && errlen) snprintf(err, errlen, "detect: out of memory for %zu agents", n);
    return NULL;
}

void taxis_detect_set_interrupt(struct taxis_detect *d, const atomic_int *flag) { d->interrupt = flag; }

void taxis_detect_free(struct taxis_detect *d)
{
    if (!d) return;
    free(d->state);
    free(d->input);
    free(d->theta_i);
    free(d->zone_max);
    free(d->link_start);
    free(d->link_j);
    free(d->link_w);
    free(d->next_start);
    free(d->next_j);
    free(d->next_w);
    free(d->own_j);
    free(d->own_w);
    free(d->own_count);
    free(d->row_cnt);
    free(d->slot);
    free(d->parent);
    free(d->comp);
    free(d->comp_start);
    free(d->member);
    free(d->trig);
    free(d->patch_stamp);
    free(d->stamp);
    free(d->st);
    free(d->structure_of);
    free(d->comp_id);
    free(d->comp_continued);
    free(d->best_prev);
    free(d->best_count);
    free(d->tally);
    free(d->touched);
    free(d->claim);
    free(d->pbest_comp);
    free(d->pbest_count);
    free(d->prev);
    free(d->prev_sidx);
    free(d->rank);
    free(d->ev);
    free(d);
}

/* Position of j in the ascending link row [b, e), or e. */
static inline size_t find_link(const int *lj, size_t b, size_t e, int j)
{
    size_t lo = b, hi = e;
    while (lo < hi) {
        const size_t mid = lo + (hi - lo) / 2;
        if (lj[mid] < j) lo = mid + 1;
        else hi = mid;
    }
    return lo < e && lj[lo] == j ? lo : e;
}

/* Zone maximum, docs/MODEL.md 6 (detection.similarity = zone): M_i, the
 * largest density of agent i and the agents of zone(i); an agent alone in
 * its zone is its own maximum. */
static void zone_maxima(struct taxis_detect *d, const struct taxis_zone_view *z)
{
    const long n = (long)d->n;
#pragma omp parallel for schedule(static) if (n >= TAXIS_PAR_MIN)
    for (long i = 0; i < n; i++) {
        double m = z->u[i];
        for (size_t k = z->nbr_start[i], e = zone_end(z, i); k < e; k++) {
            const double uj = z->u[z->nbr[k]];
            m = uj > m ? uj : m;
        }
        d->zone_max[i] = m;
    }
}

/* The similarity sum of agent i's input over the pairs that count: n_i,
 * the pairs' count, and sum u_j over them; with detection.pairs = all every
 * agent of zone(i), with similar those of similar density. */
static inline double zone_density_sum(const struct taxis_detect *d, const struct taxis_zone_view *z, long i,
                                      size_t *count)
{
    const size_t b = z->nbr_start[i], e = zone_end(z, i);
    double sum_u = 0;
    if (d->pairs == TAXIS_PAIRS_SIMILAR) {
        const double ui = z->u[i], rho = d->rho;
        size_t c = 0;
        for (size_t k = b; k < e; k++) {
            const double uj = z->u[z->nbr[k]];
            if (similar_densities(ui, uj, rho)) {
                sum_u += uj;
                c++;
            }
        }
        *count = c;
        return sum_u;
    }
    for (size_t k = b; k < e; k++) sum_u += z->u[z->nbr[k]];
    *count = e - b;
    return sum_u;
}

/* Threshold, docs/MODEL.md 6 (paper eq. 6): theta = lambda rho c + mu rho' c n,
 * c = nu, or c = n_i (others in i's zone) with threshold_count = zone.
 * For mu = 1/n this is c (lambda rho + rho'); for mu = 0, lambda rho c. */
double taxis_detect_threshold(double lambda, double rho, double rho_prime, double mu, double count, long n)
{
    return lambda * rho * count + mu * rho_prime * count * (double)n;
}

double taxis_detect_learning_rate(int learning, long n) { return learning && n > 0 ? 1.0 / (double)n : 0.0; }

static double threshold(const struct taxis_detect *d, double count)
{
    return taxis_detect_threshold(d->lambda, d->rho, d->rho_prime, d->mu, count, d->learning_steps);
}

/* Input, docs/MODEL.md 6 (paper eq. 3, Algorithm 1):
 * I_i = lambda sum_{j in zone(i)} S_ij + mu sum_{j in zone(i), linked} P_ij,
 * with the links left by the previous step; j runs over the similar pairs
 * only with detection.pairs = similar, and S_ij's denominator is M_i with
 * detection.similarity = zone. The similarity sum is taken as
 * (n_i u_i + sum_j u_j) / 2 / max u, one division per agent instead of one
 * per pair (equal to the sum of S_ij up to rounding). The linked sum walks
 * i's link row (short, ascending j) and keeps the links whose other end is
 * in this step's zone(i). */
static double zone_input(const struct taxis_detect *d, const struct taxis_zone_view *z, long i)
{
    const double *umax = d->similarity == TAXIS_SIMILARITY_ZONE ? d->zone_max : &d->umax;
    const size_t ustep = d->similarity == TAXIS_SIMILARITY_ZONE;
    const size_t *ls = d->link_start;
    const int *lj = d->link_j;
    const double *lw = d->link_w;
    size_t count;
    const double sum_u = zone_density_sum(d, z, i, &count), m = umax[(size_t)i * ustep];
    double sum_p = 0;
    if (d->mu != 0)
        for (size_t l = ls[i]; l < ls[i + 1]; l++)
            if (in_zone(z, (int)i, lj[l])) sum_p += lw[l];
    const double sum_s = m > 0 ? (((double)count * z->u[i] + sum_u) / 2) / m : 0.0;
    return d->lambda * sum_s + d->mu * sum_p;
}

/* State update, docs/MODEL.md 6 (paper Algorithm 2), synchronous: E_i =
 * [I_i > theta_i] from the links of the previous step, so agent by agent
 * in one pass (input, threshold, state): no agent's state is read before
 * all are computed. */
static void update_states(struct taxis_detect *d, const struct taxis_zone_view *z)
{
    const long n = (long)d->n;
    d->theta = threshold(d, (double)d->nu);
    const int by_zone = d->threshold_count == TAXIS_THRESHOLD_ZONE;
    long active = 0;
#pragma omp parallel for schedule(static) reduction(+ : active) if (n >= TAXIS_PAR_MIN)
    for (long i = 0; i < n; i++) {
        if (taxis_interrupted(d->interrupt)) continue; /* a zone may hold every agent */
        d->input[i] = zone_input(d, z, i);
        d->theta_i[i] = by_zone ? threshold(d, (double)(zone_end(z, i) - z->nbr_start[i])) : d->theta;
        d->state[i] = d->input[i] > d->theta_i[i];
        active += d->state[i];
    }
    d->active = (size_t)active;
}

/* ---------------------------------------------------------------------- */

int taxis_detect_update(struct taxis_detect *d, const struct taxis_zone_view *z, long step)
{
    if (z->n != d->n) return -1;
    const long n = (long)d->n;
    double umax = 0;
    double hlow = INFINITY;
#pragma omp parallel for schedule(static) reduction(max : umax) reduction(min : hlow) if (n >= TAXIS_PAR_MIN)
    for (long i = 0; i < n; i++) {
        if (z->u[i] > umax) umax = z->u[i];
        if (z->h[i] < hlow) hlow = z->h[i];
    }
    d->umax = umax;
    d->h_low = hlow;
    /* mu = 1/n after n learning steps, 0 before learning or with it off */
    d->mu = taxis_detect_learning_rate(d->learning, d->learning_steps);

    if (d->similarity == TAXIS_SIMILARITY_ZONE) zone_maxima(d, z);
    update_states(d, z);
    if (taxis_interrupted(d->interrupt)) return 1;
    const int rc = step >= d->learn_after ? taxis_detect_learn_links(d, z) : 0;
    if (rc != 0) return rc;
    const size_t ncomp = taxis_detect_link_components(d);
    if (ncomp == (size_t)-1) return -1;
    if (taxis_interrupted(d->interrupt)) return 1;
    taxis_detect_structure_stats(d, z, ncomp, step);
    taxis_detect_track_structures(d, ncomp, step);
    return 0;
}

const int *taxis_detect_states(const struct taxis_detect *d) { return d->state; }
const int *taxis_detect_structure_of(const struct taxis_detect *d) { return d->structure_of; }
size_t taxis_detect_active(const struct taxis_detect *d) { return d->active; }
double taxis_detect_theta(const struct taxis_detect *d) { return d->theta; }
double taxis_detect_input(const struct taxis_detect *d, size_t i) { return d->input[i]; }
double taxis_detect_theta_of(const struct taxis_detect *d, size_t i) { return d->theta_i[i]; }
long taxis_detect_learning_steps(const struct taxis_detect *d) { return d->learning_steps; }
double taxis_detect_mu(const struct taxis_detect *d) { return d->mu; }

size_t taxis_detect_link_count(const struct taxis_detect *d) { return d->nlinks; }

void taxis_detect_links(const struct taxis_detect *d, int *li, int *lj, double *w)
{
    size_t m = 0;
    for (size_t i = 0; i < d->n; i++)
        for (size_t l = d->link_start[i]; l < d->link_start[i + 1]; l++)
            if ((size_t)d->link_j[l] > i) {
                if (li) li[m] = (int)i;
                if (lj) lj[m] = d->link_j[l];
                if (w) w[m] = d->link_w[l];
                m++;
            }
}

double taxis_detect_link_weight(const struct taxis_detect *d, int i, int j)
{
    if (i < 0 || j < 0 || (size_t)i >= d->n || (size_t)j >= d->n) return 0;
    const size_t e = d->link_start[i + 1], l = find_link(d->link_j, d->link_start[i], e, j);
    return l < e ? d->link_w[l] : 0;
}

size_t taxis_detect_structure_count(const struct taxis_detect *d) { return d->nst; }
const struct taxis_structure *taxis_detect_structures(const struct taxis_detect *d) { return d->st; }
size_t taxis_detect_event_count(const struct taxis_detect *d) { return d->nev; }
const struct taxis_event *taxis_detect_events(const struct taxis_detect *d) { return d->ev; }

const char *taxis_event_name(enum taxis_event_kind k)
{
    switch (k) {
    case TAXIS_EVENT_BIRTH: return "birth";
    case TAXIS_EVENT_DEATH: return "death";
    case TAXIS_EVENT_MERGE: return "merge";
    case TAXIS_EVENT_SPLIT: return "split";
    }
    return "unknown";
}

/* ---- checkpoint state -------------------------------------------------- */

void taxis_detect_state_view(const struct taxis_detect *d, struct taxis_detect_state *v)
{
    v->n = d->n;
    v->learning_steps = d->learning_steps;
    v->next_id = d->next_id;
    v->mu = d->mu;
    v->theta = d->theta;
    v->umax = d->umax;
    v->h_low = d->h_low;
    v->active = d->active;
    v->state = d->state;
    v->structure_of = d->structure_of;
    v->prev_sidx = d->prev_sidx;
    v->link_start = d->link_start;
    v->link_j = d->link_j;
    v->link_w = d->link_w;
    v->nlinks = d->nlinks;
    v->nst = d->nst;
    v->st = d->st;
}

/* The checks that keep a restored state from indexing out of its arrays. */
static const char *state_misfit(const struct taxis_detect *d, const struct taxis_detect_state *v)
{
    const size_t n = d->n;
    if (v->n != n) return "agent count differs";
    if (v->nst > n / 2 + 1) return "more structures than agents allow";
    if (v->link_start[0] != 0 || v->link_start[n] != 2 * v->nlinks)
        return "link rows do not hold 2 entries a link";
    for (size_t i = 0; i < n; i++) {
        if (v->link_start[i + 1] < v->link_start[i]) return "link rows out of order";
        if (v->prev_sidx[i] < -1 || v->prev_sidx[i] >= (long)v->nst)
            return "an agent's structure index is out of range";
        if (v->state[i] != 0 && v->state[i] != 1) return "a state is neither 0 nor 1";
        for (size_t l = v->link_start[i]; l < v->link_start[i + 1]; l++)
            if (v->link_j[l] < 0 || (size_t)v->link_j[l] >= n ||
                (l > v->link_start[i] && v->link_j[l] <= v->link_j[l - 1]))
                return "a link row is not ascending agent indices";
    }
    for (size_t k = 1; k < v->nst; k++)
        if (v->st[k].id <= v->st[k - 1].id) return "structures are not ordered by id";
    return NULL;
}

int taxis_detect_state_restore(struct taxis_detect *d, const struct taxis_detect_state *v, char *err,
                               size_t errlen)
{
    const char *why = state_misfit(d, v);
    if (why) {
        snprintf(err, errlen, "detection state: %s", why);
        return -1;
    }
    const size_t n = d->n, entries = v->link_start[n];
    if (grow_pair(&d->link_j, &d->link_w, &d->link_cap, entries) != 0) {
        d->nlinks = 0;
        memset(d->link_start, 0, (n + 1) * sizeof *d->link_start);
        snprintf(err, errlen, "detection state: out of memory for %zu links", v->nlinks);
        return -1;
    }
    d->learning_steps = v->learning_steps;
    d->next_id = v->next_id;
    d->mu = v->mu;
    d->theta = v->theta;
    d->umax = v->umax;
    d->h_low = v->h_low;
    d->active = v->active;
    memcpy(d->state, v->state, n * sizeof *d->state);
    memcpy(d->structure_of, v->structure_of, n * sizeof *d->structure_of);
    memcpy(d->prev_sidx, v->prev_sidx, n * sizeof *d->prev_sidx);
    memcpy(d->link_start, v->link_start, (n + 1) * sizeof *d->link_start);
    memcpy(d->link_j, v->link_j, entries * sizeof *d->link_j);
    memcpy(d->link_w, v->link_w, entries * sizeof *d->link_w);
    d->nlinks = v->nlinks;
    /* the structures of the update saved are the previous ones of the next */
    memcpy(d->st, v->st, v->nst * sizeof *d->st);
    memcpy(d->prev, v->st, v->nst * sizeof *d->prev);
    d->nst = d->nprev = v->nst;
    d->nev = 0;
    return 0;
}
