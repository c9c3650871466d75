/* sim: the state struct, initial conditions and the eight phases of a time
 * step (docs/MODEL.md sections 2-5b). Every per-agent loop writes only its own
 * slots and every scatter is serial, so results are bit-identical for any
 * number of threads. */
#include "taxis/sim.h"

#include <errno.h>
#include <float.h>
#include <limits.h>
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "detect_internal.h"
#include "kernel.h"
#include "behaviour.h"
#include "trails.h"
#include "chemotaxis.h"
#include "density.h"
#include "groups.h"
#include "interrupt.h"
#include "neighbours.h"
#include "safefile.h"
#include "share.h"
#include "signal.h"
#include "sim_internal.h"
#include "sim_work.h"
#include "team.h"
#include "util.h"

/* The phases run on one thread below TAXIS_PAR_MIN agents (model/taxis_limits.h);
 * not the chemotactic phase, whose agents are dear when zones span several
 * patches: it shares out its work from two blocks of GRAD_AGENTS on
 * (bench/HISTORY.md). */
#define GRAD_AGENTS 64 /* agents a work item of the chemotactic phase */
/* TAXIS_E_VALUE, TAXIS_E_NOMEM and TAXIS_E_HOOK of the status codes
 * (taxis_sim_add_velocity, a failed hook) */
#define STATUS_E_VALUE (-3)
#define STATUS_E_NOMEM (-4)
#define STATUS_E_HOOK (-6)

/* Per-thread list storage for the CSR zone lists (detection only). */
struct taxis_list_buf {
    int *v;
    size_t len, cap;
};

/* ---- random numbers: splitmix64 seeding xoshiro256** ------------------- */

static unsigned long long splitmix64(unsigned long long *x)
{
    unsigned long long z = (*x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

void taxis_rng_seed(struct taxis_rng *r, unsigned long long seed)
{
    for (int k = 0; k < 4; k++) r->s[k] = splitmix64(&seed);
}

static unsigned long long rotl(unsigned long long x, int k) { return (x << k) | (x >> (64 - k)); }

double taxis_rng_uniform(struct taxis_rng *r)
{
    unsigned long long *s = r->s;
    unsigned long long result = rotl(s[1] * 5, 7) * 9;
    unsigned long long t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return (double)(result >> 11) * 0x1.0p-53;
}

/* ---- initial conditions -------------------------------------------------- */

static void init_uniform(struct taxis_sim *sim, struct taxis_rng *rng)
{
    double a = sim->model.half_width;
    for (size_t i = 0; i < sim->n; i++) {
        sim->x[i] = -a + 2.0 * a * taxis_rng_uniform(rng);
        sim->y[i] = -a + 2.0 * a * taxis_rng_uniform(rng);
    }
}

/* Agents split between the discs in proportion to their areas (largest
 * remainders get the leftover agents), uniform inside each disc. */
static void init_disks(struct taxis_sim *sim, struct taxis_rng *rng)
{
    const struct taxis_model *s = &sim->model;
    double total = 0.0, rmax = 0.0, w[TAXIS_MAX_DISKS];
    for (int k = 0; k < s->ndisks; k++) total += s->disks[k].r * s->disks[k].r;
    for (int k = 0; k < s->ndisks; k++) rmax = fmax(rmax, s->disks[k].r);
    /* Radii so small that their squares underflow are weighed relative to
     * the largest (whose weight is then 1): total is never 0 or subnormal. */
    const int scaled = !(total >= DBL_MIN);
    if (scaled) total = 0.0;
    for (int k = 0; k < s->ndisks && scaled; k++) {
        w[k] = (s->disks[k].r / rmax) * (s->disks[k].r / rmax);
        total += w[k];
    }
    size_t share[TAXIS_MAX_DISKS];
    double frac[TAXIS_MAX_DISKS];
    size_t given = 0;
    for (int k = 0; k < s->ndisks; k++) {
        const double r = s->disks[k].r;
        double exact = scaled ? (double)sim->n * w[k] / total : (double)sim->n * r * r / total;
        share[k] = (size_t)floor(exact);
        frac[k] = exact - floor(exact);
        given += share[k];
    }
    while (given < sim->n) {
        int best = 0;
        for (int k = 1; k < s->ndisks; k++)
            if (frac[k] > frac[best]) best = k;
        share[best]++;
        frac[best] = -1.0;
        given++;
    }
    size_t i = 0;
    for (int k = 0; k < s->ndisks; k++) {
        const struct taxis_disk *d = &s->disks[k];
        for (size_t c = 0; c < share[k]; c++, i++) {
            double px, py;
            do {
                px = 2.0 * taxis_rng_uniform(rng) - 1.0;
                py = 2.0 * taxis_rng_uniform(rng) - 1.0;
            } while (px * px + py * py > 1.0);
            sim->x[i] = d->x + d->r * px;
            sim->y[i] = d->y + d->r * py;
        }
    }
}

/* Drawn agents (uniform, disks) are numbered along the Morton curve of
 * their starting positions: their ids carry no meaning of their own, and
 * agents near in space then sit near in every per-agent array, which the
 * neighbour lists, the zone sums and detection read agent by agent (a run
 * keeps that order long, agents moving little a step). A file keeps its
 * rows' order. */
static int number_spatially(struct taxis_sim *sim)
{
    const size_t n = sim->n;
    double *tx = taxis_malloc2((n ? n : 1), sizeof *tx), *ty = taxis_malloc2((n ? n : 1), sizeof *ty);
    if (!tx || !ty) {
        free(tx);
        free(ty);
        return -1;
    }
    taxis_neighbours_build(sim->nb, sim->x, sim->y);
    for (size_t r = 0; r < n; r++) {
        const int i = taxis_neighbours_id(sim->nb, r);
        tx[r] = sim->x[i];
        ty[r] = sim->y[i];
    }
    memcpy(sim->x, tx, n * sizeof *tx);
    memcpy(sim->y, ty, n * sizeof *ty);
    free(tx);
    free(ty);
    return 0;
}

static int alloc_agents(struct taxis_sim *sim)
{
    size_t n = sim->n;
    double **arrs[] = { &sim->x,  &sim->y,  &sim->u,  &sim->h,  &sim->gx,    &sim->gy,
                        &sim->vx, &sim->vy, &sim->ax, &sim->ay, &sim->rguess };
    for (size_t k = 0; k < sizeof arrs / sizeof arrs[0]; k++) {
        *arrs[k] = calloc(n, sizeof(double));
        if (!*arrs[k]) return -1;
    }
    return 0;
}

/* The public state and the step's own in one block, zeroed; freed as one
 * by taxis_sim_free. */
static struct taxis_sim *sim_alloc(void)
{
    struct sim_block {
        struct taxis_sim sim;
        struct taxis_sim_work work;
    } *block = calloc(1, sizeof *block);
    if (!block) return NULL;
    block->sim.work = &block->work;
    block->sim.stats.groups = -1; /* not counted yet */
    block->sim.stats.ari = NAN;
    return &block->sim;
}

/* Everything but the agents' places: the signal grid, the neighbour
 * search, the threads' scratch and detection. Returns 0, or -1 with err
 * (every failure here is out of memory: the scene was valid). */
static int sim_build(struct taxis_sim *sim, char *err, size_t errlen)
{
    const struct taxis_model *s = &sim->model;
    int periodic = s->boundary == TAXIS_PERIODIC;
    if (alloc_agents(sim) != 0) goto oom;
    sim->signal = taxis_signal_create(s->patches, s->half_width, periodic);
    if (!sim->signal) {
        snprintf(err, errlen, "out of memory for the signal's %d x %d patches", s->patches, s->patches);
        return -1;
    }
    sim->nb = taxis_neighbours_create(sim->n, s->half_width, periodic);
    sim->work->nthreads = omp_get_max_threads();
    taxis_team_init(&sim->work->team, sim->n);
    sim->work->scratch = taxis_zone_results_alloc((size_t)sim->work->nthreads);
    sim->work->share = taxis_share_create(sim->work->nthreads);
    sim->work->groups = taxis_groups_create(sim->n);
    sim->work->group_of = taxis_malloc2(sim->n ? sim->n : 1, sizeof *sim->work->group_of);
    sim->work->structure_idx = taxis_malloc2(sim->n ? sim->n : 1, sizeof *sim->work->structure_idx);
    if (!sim->nb || !sim->work->scratch || !sim->work->share || !sim->work->groups || !sim->work->group_of ||
        !sim->work->structure_idx)
        goto oom;
    if (s->detection) {
        struct taxis_detect_params dp;
        taxis_model_detect_params(&sim->model, &dp);
        sim->detect = taxis_detect_create(&dp, sim->n, err, errlen);
        if (!sim->detect) return -1; /* a valid scene: only memory can fail it */
        sim->work->nbr_start = calloc(sim->n + 1, sizeof *sim->work->nbr_start);
        sim->work->nbr_end = calloc(sim->n, sizeof *sim->work->nbr_end);
        sim->work->lists = calloc((size_t)sim->work->nthreads, sizeof *sim->work->lists);
        sim->work->list_off = taxis_malloc2(sim->n, sizeof *sim->work->list_off);
        sim->work->list_thr = taxis_malloc2(sim->n, sizeof *sim->work->list_thr);
        sim->behaviour = taxis_behaviour_create(sim->n);
        if (!sim->work->nbr_start || !sim->work->nbr_end || !sim->work->lists || !sim->work->list_off ||
            !sim->work->list_thr || !sim->behaviour)
            goto oom;
        /* the scene a differentiated agent's V_i is computed with */
        if (s->differentiation) {
            struct taxis_model *d = malloc(sizeof *d);
            if (!d) goto oom;
            *d = *s;
            d->sensitivity = s->diff_sensitivity;
            sim->behaviour->as_differentiated = d;
        }
        /* the built-in preference is the first velocity hook */
        if (s->prefer != TAXIS_PREFER_NONE && s->prefer_speed > 0.0 &&
            taxis_sim_add_velocity(sim, taxis_behaviour_prefer, sim->behaviour) != 0)
            goto oom;
    }
    /* rguess = 0: the first search radius is estimated from the local
     * occupancy of the neighbour grid (calloc left it 0) */
    return 0;
oom:
    snprintf(err, errlen, "out of memory for %zu agents", sim->n);
    return -1;
}

struct taxis_sim *taxis_sim_create_model(const struct taxis_model *s, const double *x0, const double *y0,
                                         long n0, char *err, size_t errlen)
{
    struct taxis_sim *sim = sim_alloc();
    if (!sim) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    sim->model = *s;
    int oom = 0;
    if (s->init == TAXIS_INIT_FILE) {
        if (n0 < 1) {
            snprintf(err, errlen, "%s: agents.init_file: no agents in the file", s->init_file);
            goto fail;
        }
        for (long i = 0; i < n0; i++) {
            if (fabs(x0[i]) > s->half_width || fabs(y0[i]) > s->half_width) {
                snprintf(err, errlen, "%s:%ld: agent %ld at (%g, %g) is outside the domain [-%g, %g]^2",
                         s->init_file, i + 2, i, x0[i], y0[i], s->half_width, s->half_width);
                goto fail;
            }
        }
        sim->model.count = n0; /* the file fixes the count */
    }
    sim->n = (size_t)sim->model.count;
    if (sim_build(sim, err, errlen) != 0) goto fail_oom;
    struct taxis_rng rng;
    taxis_rng_seed(&rng, s->seed);
    switch (s->init) {
    case TAXIS_INIT_FILE:
        memcpy(sim->x, x0, sim->n * sizeof *x0);
        memcpy(sim->y, y0, sim->n * sizeof *y0);
        break;
    case TAXIS_INIT_DISKS: init_disks(sim, &rng); break;
    default: init_uniform(sim, &rng); break;
    }
    if (s->init != TAXIS_INIT_FILE && number_spatially(sim) != 0) {
        snprintf(err, errlen, "out of memory for %zu agents", sim->n);
        goto fail_oom;
    }
    if (sim->behaviour) { /* every agent starts free, where it is placed */
        memcpy(sim->behaviour->anchor_x, sim->x, sim->n * sizeof *sim->x);
        memcpy(sim->behaviour->anchor_y, sim->y, sim->n * sizeof *sim->y);
    }
    return sim;
fail_oom:
    oom = 1;
fail:
    taxis_sim_free(sim);
    /* the caller tells a scene it cannot run (exit 1) from a bad one */
    errno = oom ? ENOMEM : EINVAL;
    return NULL;
}

struct taxis_sim *taxis_sim_create_blank(const struct taxis_model *s, size_t n, char *err, size_t errlen)
{
    struct taxis_sim *sim = sim_alloc();
    if (!sim) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    sim->model = *s;
    sim->model.count = (long)n;
    sim->n = n;
    if (sim_build(sim, err, errlen) != 0) {
        taxis_sim_free(sim);
        errno = ENOMEM;
        return NULL;
    }
    return sim;
}

void taxis_sim_keep_scene(struct taxis_sim *sim, struct taxis_scene *s, void (*free_fn)(struct taxis_scene *))
{
    if (sim->scene_free) sim->scene_free(sim->scene);
    sim->scene = s;
    sim->scene_free = free_fn;
}

void taxis_sim_set_interrupt(struct taxis_sim *sim, const atomic_int *flag)
{
    sim->work->interrupt = flag;
    if (sim->detect) taxis_detect_set_interrupt(sim->detect, flag);
}

/* The caller's interrupt flag is set (polled between phases and inside the
 * long loops: a poll is one load). */
static int interrupted(const struct taxis_sim *sim) { return taxis_interrupted(sim->work->interrupt); }

/* The step left part-way for the caller's interrupt. */
static int left_off(const struct taxis_sim *sim, char *err, size_t errlen)
{
    snprintf(err, errlen, "step %ld: interrupted", sim->step + 1);
    return TAXIS_SIM_INTERRUPTED;
}

void taxis_sim_free(struct taxis_sim *sim)
{
    if (!sim) return;
    if (sim->scene_free) sim->scene_free(sim->scene);
    free(sim->x);
    free(sim->y);
    free(sim->u);
    free(sim->h);
    free(sim->gx);
    free(sim->gy);
    free(sim->vx);
    free(sim->vy);
    free(sim->ax);
    free(sim->ay);
    free(sim->rguess);
    free(sim->hooks);
    free(sim->bx);
    free(sim->by);
    taxis_signal_free(sim->signal);
    taxis_neighbours_free(sim->nb);
    taxis_detect_free(sim->detect);
    taxis_behaviour_free(sim->behaviour);
    taxis_trails_free(sim->trails);
    free(sim->work->nbr_start);
    free(sim->work->nbr_end);
    free(sim->work->nbr);
    if (sim->work->lists)
        for (int t = 0; t < sim->work->nthreads; t++) free(sim->work->lists[t].v);
    free(sim->work->lists);
    free(sim->work->list_off);
    free(sim->work->list_thr);
    taxis_groups_free(sim->work->groups);
    free(sim->work->group_of);
    free(sim->work->structure_idx);
    if (sim->work->scratch)
        for (int t = 0; t < sim->work->nthreads; t++) taxis_zone_result_free(&sim->work->scratch[t]);
    free(sim->work->scratch);
    taxis_share_free(sim->work->share);
    free(sim);
}

/* v not finite (positive: also not > 0) */
static inline int is_bad(double v, int positive) { return positive ? !(v > 0.0) : !isfinite(v); }

/* The first i < n with v[i] bad, or n. On the threads from
 * TAXIS_CHECK_PAR_MIN, in static halves, each thread then reading mostly
 * the agents its own phases wrote (share.h): a pass of one thread would
 * read the other half from the other core's cache. */
static size_t first_bad(const double *v, size_t n, int positive)
{
    if (n < TAXIS_CHECK_PAR_MIN) {
        for (size_t i = 0; i < n; i++)
            if (is_bad(v[i], positive)) return i;
        return n;
    }
    size_t first = n;
#pragma omp parallel for schedule(static) reduction(min : first)
    for (size_t i = 0; i < n; i++)
        if (is_bad(v[i], positive) && i < first) first = i;
    return first;
}

/* ---- phase 1: neighbours, h_i, u_i --------------------------------------- */

/* The ids of the k agents at ranks rank[0..k) (order: the ids by rank),
 * appended to b. */
static int list_push(struct taxis_list_buf *b, const int *order, const int *rank, size_t k)
{
    if (taxis_grow((void **)&b->v, &b->cap, b->len + k, sizeof *b->v) != 0) return -1;
    for (size_t c = 0; c < k; c++) b->v[b->len + c] = order[rank[c]];
    b->len += k;
    return 0;
}

/* What the zone visitor writes to. */
struct zone_ctx {
    struct taxis_sim *sim;
    taxis_density_fn density;    /* u_i and the diffusion sum (density.h) */
    struct taxis_list_buf *bufs; /* per thread, detection only */
    size_t *src_off;
    int *src_thr;
};

static int visit_zone(void *vctx, int t, int i, const struct taxis_zone_result *z)
{
    struct zone_ctx *c = vctx;
    struct taxis_sim *sim = c->sim;
    /* a poll an agent: a zone can hold every agent, and then one agent's
     * search is the work of a whole ordinary step */
    if (interrupted(sim)) return TAXIS_SIM_INTERRUPTED;
    sim->h[i] = z->h;
    c->density(sim->model.kernel, sim->model.diffusion_kernel, sim->model.mass, z, &sim->u[i], &sim->gx[i],
               &sim->gy[i]);
    if (c->bufs) {
        /* straight into the agent's slot of the CSR when it fits, in the
         * search's order (detection needs no order: see detect.c); otherwise
         * aside, placed after the search */
        size_t b = sim->work->nbr_start[i], cap = sim->work->nbr_start[i + 1] - b;
        const int *order = taxis_neighbours_order(sim->nb); /* the zone lists ranks */
        sim->work->nbr_end[i] = b + z->count;
        if (z->count <= cap) {
            int *restrict out = sim->work->nbr + b;
            for (size_t k = 0; k < z->count; k++) out[k] = order[z->idx[k]];
            c->src_thr[i] = -1;
        } else {
            c->src_thr[i] = t;
            c->src_off[i] = c->bufs[t].len;
            if (list_push(&c->bufs[t], order, z->idx, z->count) != 0) return -1;
        }
    }
    return 0;
}

/* The CSR of zone lists for detection is laid out before the search with
 * room for each agent's last count plus a quarter, so that the search writes
 * every list that fits straight into place. nbr_end[i] holds the end of
 * agent i's list (its count before the layout). */
static int csr_layout(struct taxis_sim *sim)
{
    size_t n = sim->n;
    int first = sim->step == 0 && sim->work->nbr_start[n] == 0;
    size_t total = 0;
    for (size_t i = 0; i < n; i++) {
        size_t last = first ? 2 * (size_t)sim->model.neighbours
                            : sim->work->nbr_end[i] - sim->work->nbr_start[i];
        sim->work->nbr_start[i] = total;
        total += last + last / 4 + 4;
    }
    sim->work->nbr_start[n] = total;
    if (total > sim->work->nbr_cap) {
        int *v = taxis_realloc2(sim->work->nbr, total, sizeof *v);
        if (!v) return -1;
        sim->work->nbr = v;
        sim->work->nbr_cap = total;
    }
    return 0;
}

/* Lists that did not fit their slot: widen those slots (the others keep
 * theirs, so every list moves only towards the end: moving from the last
 * agent back never overwrites one not yet moved), then copy them in. */
static int csr_place_overflow(struct taxis_sim *sim)
{
    size_t n = sim->n;
    int any = 0;
    for (size_t i = 0; i < n && !any; i++) any = sim->work->list_thr[i] >= 0;
    if (!any) return 0;
    size_t total = 0;
    for (size_t i = 0; i < n; i++) {
        size_t cap = sim->work->nbr_start[i + 1] - sim->work->nbr_start[i];
        size_t cnt = sim->work->nbr_end[i] - sim->work->nbr_start[i];
        total += cnt > cap ? cnt : cap;
    }
    if (total > sim->work->nbr_cap) {
        int *v = taxis_realloc2(sim->work->nbr, total, sizeof *v);
        if (!v) return -1;
        sim->work->nbr = v;
        sim->work->nbr_cap = total;
    }
    size_t end = total; /* new start of agent i+1 */
    for (size_t k = n; k-- > 0;) {
        size_t b = sim->work->nbr_start[k], cap = sim->work->nbr_start[k + 1] - b;
        size_t cnt = sim->work->nbr_end[k] - b;
        size_t nb = end - (cnt > cap ? cnt : cap);
        if (sim->work->list_thr[k] < 0) {
            if (nb != b) memmove(sim->work->nbr + nb, sim->work->nbr + b, cnt * sizeof *sim->work->nbr);
        } else {
            memcpy(sim->work->nbr + nb, sim->work->lists[sim->work->list_thr[k]].v + sim->work->list_off[k],
                   cnt * sizeof *sim->work->nbr);
        }
        sim->work->nbr_start[k + 1] = end;
        sim->work->nbr_end[k] = nb + cnt;
        end = nb;
    }
    sim->work->nbr_start[0] = 0;
    return 0;
}

static int phase_zones(struct taxis_sim *sim, char *err, size_t errlen)
{
    const struct taxis_model *s = &sim->model;
    size_t n = sim->n;
    int want_lists = sim->detect != NULL;
    taxis_neighbours_build(sim->nb, sim->x, sim->y);
    /* the step's team (taxis_sim_step), within the buffers' */
    const int nthreads = omp_get_max_threads() < sim->work->nthreads ? omp_get_max_threads()
                                                                     : sim->work->nthreads;
    struct taxis_list_buf *bufs = want_lists ? sim->work->lists : NULL;
    size_t *src_off = sim->work->list_off;
    int *src_thr = sim->work->list_thr;
    int failed = 0;
    if (bufs) {
        for (int t = 0; t < sim->work->nthreads; t++) bufs[t].len = 0;
        failed = csr_layout(sim) != 0;
    }
    if (!failed) {
        struct zone_ctx ctx = { sim, taxis_density_for(taxis_isa()), bufs, src_off, src_thr };
        failed = taxis_neighbours_all_zones(sim->nb, s->neighbours, s->h_min, sim->rguess, sim->work->scratch,
                                            nthreads, visit_zone, &ctx) != 0;
    }
    if (interrupted(sim)) return left_off(sim, err, errlen);
    if (!failed && bufs) failed = csr_place_overflow(sim) != 0;
    if (failed) {
        snprintf(err, errlen, "step %ld: out of memory in the neighbour search", sim->step + 1);
        return -1;
    }
    /* nu + 1 agents on one point: the zone has no size and the density is
     * infinite (the collapse of docs/MODEL.md 5b) -- stop rather than divide by 0. */
    const size_t i = first_bad(sim->h, n, 1);
    if (i < n) {
        snprintf(err, errlen,
                 "step %ld: agent %zu: zone radius h = %g (%d or more agents on "
                 "one point), the density is infinite; set agents.h_min > 0 or reduce time.dt",
                 sim->step + 1, i, sim->h[i], s->neighbours);
        return -1;
    }
    return 0;
}

/* ---- phase 6: chemotactic velocity ---------------------------------------- */

/* V_i again for the differentiated agents, with their own sensitivity
 * (differentiation.sensitivity): the same loop, agent by agent. */
static void differentiated_chemotaxis(struct taxis_sim *sim, taxis_chemotaxis_fn chemotaxis)
{
    const struct taxis_model *d = sim->behaviour->as_differentiated;
    const int *type = sim->behaviour->type;
    for (size_t i = 0; i < sim->n; i++)
        if (type[i]) chemotaxis(d, sim->signal, i, i + 1, sim->x, sim->y, sim->h, sim->vx, sim->vy);
}

/* ---- phase 8: diffusion velocity, motion, boundaries ---------------------- */

/* A_i = -(Da / u_i) sum_j m grad_i W(x_i - x_j, h_i) (docs/MODEL.md 2). */
static void diffusion_velocity(const struct taxis_sim *sim, size_t i, double *ax, double *ay)
{
    const int *type = sim->model.differentiation ? sim->behaviour->type : NULL;
    const double Da = type && type[i] ? sim->model.diff_diffusivity : sim->model.diffusivity;
    double f = -Da / sim->u[i];
    *ax = f * sim->gx[i];
    *ay = f * sim->gy[i];
}

/* Periodic: wrap into [-a, a). Reflect: mirror at the walls into [-a, a]. */
static double apply_boundary(double v, double a, int periodic)
{
    double L = 2.0 * a;
    if (v >= -a && v < a) return v;
    if (periodic) {
        double t = fmod(v + a, L);
        if (t < 0.0) t += L;
        if (t >= L) t = 0.0;
        return -a + t;
    }
    double t = fmod(v + a, 2.0 * L);
    if (t < 0.0) t += 2.0 * L;
    if (t > L) t = 2.0 * L - t;
    return -a + t;
}

static int check_finite(const struct taxis_sim *sim, const double *v, size_t n, const char *what,
                        const char *unit, char *err, size_t errlen)
{
    const size_t i = first_bad(v, n, 0);
    if (i < n) {
        snprintf(err, errlen,
                 "step %ld: non-finite %s at %s %zu (value %g); "
                 "the run is stopped (try a smaller time.dt or a larger agents.h_min)",
                 sim->step + 1, what, unit, i, v[i]);
        return -1;
    }
    return 0;
}

int taxis_sim_add_velocity(struct taxis_sim *sim, taxis_velocity_fn fn, void *data)
{
    if (!fn) return STATUS_E_VALUE;
    if (!sim->bx) {
        sim->bx = calloc(sim->n ? sim->n : 1, sizeof *sim->bx);
        sim->by = calloc(sim->n ? sim->n : 1, sizeof *sim->by);
        if (!sim->bx || !sim->by) {
            free(sim->bx);
            free(sim->by);
            sim->bx = sim->by = NULL;
            return STATUS_E_NOMEM;
        }
    }
    struct taxis_velocity_hook *h = realloc(sim->hooks, (size_t)(sim->nhooks + 1) * sizeof *h);
    if (!h) return STATUS_E_NOMEM;
    h[sim->nhooks++] = (struct taxis_velocity_hook){ fn, data };
    sim->hooks = h;
    return 0;
}

/* b_i: the hooks' velocities, each adding to what those before it left,
 * from zero. Returns 0, or -1 when a hook failed: b is then zero again,
 * so that the step moves by V + A alone and stays whole. */
static int added_velocity(struct taxis_sim *sim)
{
    const size_t n = sim->n;
    memset(sim->bx, 0, n * sizeof *sim->bx);
    memset(sim->by, 0, n * sizeof *sim->by);
    for (int k = 0; k < sim->nhooks; k++) {
        if (sim->hooks[k].fn(sim, sim->bx, sim->by, sim->hooks[k].data) != 0) {
            memset(sim->bx, 0, n * sizeof *sim->bx);
            memset(sim->by, 0, n * sizeof *sim->by);
            return -1;
        }
    }
    return 0;
}

/* The move of agent i, dt (V_i + A_i + b_i) (b_i only with a hook: without,
 * the sum of two, as it always was). */
static inline void agent_move(const struct taxis_sim *sim, size_t i, double dt, double *dx, double *dy)
{
    if (sim->bx) {
        *dx = dt * (sim->vx[i] + sim->ax[i] + sim->bx[i]);
        *dy = dt * (sim->vy[i] + sim->ay[i] + sim->by[i]);
    } else {
        *dx = dt * (sim->vx[i] + sim->ax[i]);
        *dy = dt * (sim->vy[i] + sim->ay[i]);
    }
}

/* Agent i's Courant number |dt (V_i + A_i + b_i)| / h_i (NaN: infinite). */
static inline double courant(const struct taxis_sim *sim, size_t i, double dt)
{
    double dx, dy;
    agent_move(sim, i, dt, &dx, &dy);
    const double c = sqrt(dx * dx + dy * dy) / sim->h[i];
    return c != c ? INFINITY : c;
}

/* Phase 8. A velocity hook that failed is noted in work->hook_failed (the
 * step then moves without any added velocity and says so once whole). */
static int phase_move(struct taxis_sim *sim, char *err, size_t errlen)
{
    const struct taxis_model *s = &sim->model;
    size_t n = sim->n;
    double dt = s->dt, a = s->half_width;
    int periodic = s->boundary == TAXIS_PERIODIC;
    double cfl = 0.0;
    sim->work->hook_failed = 0;
    if (sim->nhooks == 0) {
        /* no hook: A_i and the Courant number in one pass (a max is the same
         * bits in any order) */
#pragma omp parallel for schedule(static) reduction(max : cfl) if (n >= TAXIS_PAR_MIN)
        for (size_t i = 0; i < n; i++) {
            diffusion_velocity(sim, i, &sim->ax[i], &sim->ay[i]);
            const double c = courant(sim, i, dt);
            if (c > cfl) cfl = c;
        }
    } else {
#pragma omp parallel for schedule(static) if (n >= TAXIS_PAR_MIN)
        for (size_t i = 0; i < n; i++) diffusion_velocity(sim, i, &sim->ax[i], &sim->ay[i]);
        /* the hooks, from this thread, with V and A of this step at hand */
        sim->work->hook_failed = added_velocity(sim) != 0;
#pragma omp parallel for schedule(static) reduction(max : cfl) if (n >= TAXIS_PAR_MIN)
        for (size_t i = 0; i < n; i++) {
            const double c = courant(sim, i, dt);
            if (c > cfl) cfl = c;
        }
    }
    sim->stats.cfl = cfl;
    sim->stats.clamped = 0;
    if (cfl > s->cfl_limit) {
        /* The agent with the largest Courant number (smallest id on ties). */
        size_t worst = 0;
        double wc = -1.0;
        for (size_t i = 0; i < n; i++) {
            double dx, dy;
            agent_move(sim, i, dt, &dx, &dy);
            double c = sqrt(dx * dx + dy * dy) / sim->h[i];
            if (c > wc || c != c) {
                wc = c;
                worst = i;
                if (c != c) break;
            }
        }
        if (s->cfl_action == TAXIS_CFL_STOP) {
            snprintf(err, errlen,
                     "step %ld: Courant number %.3g at agent %zu exceeds time.cfl_limit = %g "
                     "(|V+A%s| = %.3g, h = %.3g): the agent would jump past its zone. "
                     "Reduce time.dt, raise agents.h_min, reduce agents.sensitivity, or set "
                     "time.cfl_action = clamp (with signal.gradient = difference: the plain "
                     "gradient drives clamped agents onto patch centres)",
                     sim->step + 1, wc, worst, s->cfl_limit, sim->bx ? "+b" : "",
                     hypot(sim->vx[worst] + sim->ax[worst] + (sim->bx ? sim->bx[worst] : 0.0),
                           sim->vy[worst] + sim->ay[worst] + (sim->by ? sim->by[worst] : 0.0)),
                     sim->h[worst]);
            return -1;
        }
        if (s->cfl_action == TAXIS_CFL_WARN && !sim->cfl_warned) {
            snprintf(sim->warning, sizeof sim->warning,
                     "warning: step %ld: Courant number %.3g at agent %zu exceeds time.cfl_limit = %g "
                     "(reported once)",
                     sim->step + 1, wc, worst, s->cfl_limit);
            sim->cfl_warned = 1;
        }
    }
    int clamp = s->cfl_action == TAXIS_CFL_CLAMP;
    long clamped = 0;
#pragma omp parallel for schedule(static) reduction(+ : clamped) if (n >= TAXIS_PAR_MIN)
    for (size_t i = 0; i < n; i++) {
        double dx, dy;
        agent_move(sim, i, dt, &dx, &dy);
        if (clamp) {
            double len = sqrt(dx * dx + dy * dy), lim = s->cfl_limit * sim->h[i];
            if (len > lim) {
                dx *= lim / len;
                dy *= lim / len;
                clamped++;
            }
        }
        sim->x[i] = apply_boundary(sim->x[i] + dx, a, periodic);
        sim->y[i] = apply_boundary(sim->y[i] + dy, a, periodic);
        /* next zone search: the zone grows by at most the agent's move plus
         * its neighbours' (taken alike); a miss only costs a wider search */
        sim->rguess[i] = TAXIS_ZONE_GUESS_MARGIN * sim->h[i];
    }
    sim->stats.clamped = clamped;
    if (check_finite(sim, sim->x, n, "position x", "agent", err, errlen) ||
        check_finite(sim, sim->y, n, "position y", "agent", err, errlen))
        return -1;
    return 0;
}

/* The step's team, within the buffers' (the caller's count when smaller). */
static int team_most(const struct taxis_sim *sim)
{
    const int caller = omp_get_max_threads();
    return caller < sim->work->nthreads ? caller : sim->work->nthreads;
}

int taxis_sim_prepare(struct taxis_sim *sim, char *err, size_t errlen)
{
    const int caller = omp_get_max_threads();
    omp_set_num_threads(taxis_team_chosen(&sim->work->team, sim->n, team_most(sim)));
    int rc = phase_zones(sim, err, errlen);
    if (rc == 0) rc = check_finite(sim, sim->u, sim->n, "density u", "agent", err, errlen);
    omp_set_num_threads(caller);
    return rc;
}

/* ---- the step ------------------------------------------------------------ */

/* Whether the step numbered `step` (1-based) counts the density groups:
 * every output.groups_every steps, and at every dump (every
 * sim->groups_dump_every steps: taxis_sim_count_groups_every). */
static int groups_step(const struct taxis_sim *sim, long step)
{
    const long every = sim->model.groups_every, dumps = sim->groups_dump_every;
    return (every > 0 && step % every == 0) || (dumps > 0 && step % dumps == 0);
}

void taxis_sim_count_groups_every(struct taxis_sim *sim, long dump_every)
{
    sim->groups_dump_every = dump_every;
}

/* The structures of at least min members as a partition: agent i's
 * structure index, or -1 (unlinked, or in a smaller structure). Returns
 * the number of indices. */
static int structure_partition(const struct taxis_detect *d, size_t n, int min, int *idx)
{
    const struct taxis_structure *st = taxis_detect_structures(d);
    const size_t nst = taxis_detect_structure_count(d);
    const int *of = taxis_detect_structure_of(d);
    for (size_t i = 0; i < n; i++) {
        idx[i] = -1;
        if (of[i] < 0) continue;
        size_t lo = 0, hi = nst; /* st is ordered by id */
        while (lo < hi) {
            const size_t mid = lo + (hi - lo) / 2;
            if (st[mid].id < of[i]) lo = mid + 1;
            else hi = mid;
        }
        if (lo < nst && st[lo].id == of[i] && st[lo].members >= min) idx[i] = (int)lo;
    }
    return (int)nst;
}

/* The density groups of the step about to end (friends-of-friends on the
 * positions before the move, those the zones and detection saw: groups.h)
 * and, with detection, the ARI between them and the structures; -1 and
 * NAN on the steps that do not count them. */
static void count_groups(struct taxis_sim *sim)
{
    const struct taxis_model *s = &sim->model;
    struct taxis_sim_work *w = sim->work;
    sim->stats.groups = -1;
    sim->stats.ari = NAN;
    if (!groups_step(sim, sim->step + 1)) return;
    const double b = s->groups_link * 2 * s->half_width;
    const long g = taxis_groups_fof(w->groups, sim->nb, b, s->groups_min, w->group_of);
    sim->stats.groups = g;
    if (!sim->detect) return;
    const int k = structure_partition(sim->detect, sim->n, s->groups_min, w->structure_idx);
    sim->stats.ari = taxis_adjusted_rand(sim->n, w->group_of, (int)g, w->structure_idx, k);
}

/* Phase 1: neighbours, h_i, u_i. */
static int phase_neighbours(struct taxis_sim *sim, char *err, size_t errlen)
{
    const int rc = phase_zones(sim, err, errlen);
    if (rc != 0) return rc;
    return check_finite(sim, sim->u, sim->n, "density u", "agent", err, errlen);
}

/* Phases 2-3: detection's input and state, then learning; and the density
 * groups, on the positions detection saw (docs/OUTPUT.md). */
static int phase_detect(struct taxis_sim *sim, char *err, size_t errlen)
{
    const struct taxis_model *s = &sim->model;
    if (sim->detect) {
        struct taxis_zone_view zv = {
            .n = sim->n,
            .x = sim->x,
            .y = sim->y,
            .u = sim->u,
            .h = sim->h,
            .nbr_start = sim->work->nbr_start,
            .nbr = sim->work->nbr,
            .nbr_end = sim->work->nbr_end,
            .half_width = s->half_width,
            .periodic = s->boundary == TAXIS_PERIODIC,
        };
        taxis_behaviour_before_detect(sim->behaviour, sim);
        int rc = taxis_detect_update(sim->detect, &zv, sim->step);
        if (rc == 0) rc = taxis_behaviour_after_detect(sim->behaviour, sim, sim->step);
        if (rc > 0 || interrupted(sim)) return left_off(sim, err, errlen);
        if (rc != 0) {
            snprintf(err, errlen, "step %ld: out of memory in detection", sim->step + 1);
            return -1;
        }
    }
    count_groups(sim);
    return 0;
}

/* Phase 4: agents produce signal on their patch (differentiated ones at
 * their rate). */
static int phase_produce(struct taxis_sim *sim, char *err, size_t errlen)
{
    (void)err;
    (void)errlen;
    const struct taxis_model *s = &sim->model;
    const size_t n = sim->n;
    sim->signal->alpha_each = s->differentiation ? sim->behaviour->production : NULL;
    if (s->scheme == TAXIS_SCHEME_NETLOGO && s->deposit == TAXIS_DEPOSIT_PATCH)
        taxis_signal_produce_netlogo_patch(sim->signal, n, sim->x, sim->y, sim->u, s->production);
    else if (s->scheme == TAXIS_SCHEME_NETLOGO)
        taxis_signal_produce_netlogo(sim->signal, n, sim->x, sim->y, sim->u, s->production);
    else taxis_signal_produce_pde(sim->signal, n, sim->x, sim->y, s->mass, s->production, s->dt);
    return 0;
}

/* Phase 5: patches diffuse. */
static int phase_diffuse(struct taxis_sim *sim, char *err, size_t errlen)
{
    const struct taxis_model *s = &sim->model;
    if (s->scheme == TAXIS_SCHEME_NETLOGO) {
        taxis_signal_diffuse_netlogo(sim->signal, s->signal_diffusivity);
        return 0;
    }
    /* k sub-steps of dt/k, one call each so that the interrupt is polled
     * between them (up to TAXIS_PDE_MAX_SUBSTEPS of them over the whole
     * grid): the same bits as one call of k, whose every sub-step uses
     * (dt/k) too */
    const int k = taxis_signal_pde_substeps(s->signal_diffusivity, s->dt, sim->signal->delta);
    const double dt_sub = s->dt / k;
    for (int sub = 0; sub < k; sub++) {
        if (interrupted(sim)) return left_off(sim, err, errlen);
        taxis_signal_diffuse_pde(sim->signal, s->signal_diffusivity, dt_sub, 1);
    }
    return 0;
}

/* Phase 6: agents read the gradient (chemotaxis.c), in blocks of
 * GRAD_AGENTS, each thread those of its stretch first: the agents whose
 * zones it has just found (share.h). */
static int phase_gradient(struct taxis_sim *sim, char *err, size_t errlen)
{
    const struct taxis_model *s = &sim->model;
    const size_t n = sim->n;
    const taxis_chemotaxis_fn chemotaxis = taxis_chemotaxis_for(taxis_isa());
#pragma omp parallel if (n >= 2 * GRAD_AGENTS)
    {
        const int t = omp_get_thread_num();
#pragma omp single
        taxis_share_reset(sim->work->share, (n + GRAD_AGENTS - 1) / GRAD_AGENTS, omp_get_num_threads());
        /* (a poll a block: a zone wide in patches makes each agent dear) */
        for (long b; !interrupted(sim) && (b = taxis_share_next(sim->work->share, t)) >= 0;) {
            const size_t i0 = (size_t)b * GRAD_AGENTS, i1 = i0 + GRAD_AGENTS;
            chemotaxis(s, sim->signal, i0, i1 < n ? i1 : n, sim->x, sim->y, sim->h, sim->vx, sim->vy);
        }
    }
    if (interrupted(sim)) return left_off(sim, err, errlen);
    if (s->differentiation) differentiated_chemotaxis(sim, chemotaxis);
    return 0;
}

/* Phase 7: patches evaporate. */
static int phase_evaporate(struct taxis_sim *sim, char *err, size_t errlen)
{
    const struct taxis_model *s = &sim->model;
    taxis_signal_evaporate(sim->signal, s->scheme == TAXIS_SCHEME_NETLOGO ? 1.0 - s->evaporation
                                                                          : 1.0 - s->evaporation * s->dt);
    const size_t np = (size_t)s->patches * (size_t)s->patches;
    return check_finite(sim, sim->signal->s, np, "signal", "patch", err, errlen);
}

/* The step: its phases in order (docs/MODEL.md), each timed into
 * sim->phase_seconds[lap]. A phase returns 0, or with err a nonzero status
 * (TAXIS_SIM_INTERRUPTED, or -1) that stops the step there. */
static const struct step_phase {
    const char *name; /* as the benchmarks print it */
    enum taxis_phase lap;
    int (*run)(struct taxis_sim *sim, char *err, size_t errlen);
} step_table[TAXIS_PHASE_COUNT] = {
    { "zones", TAXIS_PHASE_NEIGHBOURS, phase_neighbours },
    { "detect", TAXIS_PHASE_DETECT, phase_detect },
    { "produce", TAXIS_PHASE_PRODUCE, phase_produce },
    { "diffuse", TAXIS_PHASE_DIFFUSE, phase_diffuse },
    { "gradient", TAXIS_PHASE_GRADIENT, phase_gradient },
    { "evap", TAXIS_PHASE_EVAPORATE, phase_evaporate },
    { "move", TAXIS_PHASE_MOVE, phase_move },
};

const char *taxis_sim_phase_name(int phase)
{
    return phase >= 0 && phase < TAXIS_PHASE_COUNT ? step_table[phase].name : "?";
}

/* The step's statistics once its phases are done. */
static void step_stats(struct taxis_sim *sim)
{
    const struct taxis_model *s = &sim->model;
    const size_t n = sim->n;
    struct taxis_step_stats *st = &sim->stats;
    st->step = sim->step;
    st->time = sim->step * s->dt;
    st->mass = (double)n * s->mass;
    double umax = 0.0;
#pragma omp parallel for schedule(static) reduction(max : umax) if (n >= TAXIS_CHECK_PAR_MIN)
    for (size_t i = 0; i < n; i++) umax = sim->u[i] > umax ? sim->u[i] : umax;
    st->max_density = umax;
    st->signal_total = taxis_signal_total(sim->signal) * sim->signal->vol;
    st->structures = sim->detect ? (long)taxis_detect_structure_count(sim->detect) : 0;
    st->active = sim->detect ? (long)taxis_detect_active(sim->detect) : 0;
    st->differentiated = s->differentiation ? taxis_behaviour_differentiated(sim->behaviour) : 0;
}

static int step_phases(struct taxis_sim *sim, char *err, size_t errlen)
{
    double t0 = omp_get_wtime();
    for (int p = 0; p < TAXIS_PHASE_COUNT; p++) {
        const int rc = step_table[p].run(sim, err, errlen);
        if (rc != 0) return rc;
        const double t1 = omp_get_wtime();
        sim->phase_seconds[step_table[p].lap] += t1 - t0;
        t0 = t1;
    }
    sim->step++;
    step_stats(sim);
    if (sim->trails)
        taxis_trails_record(sim->trails, sim->step, sim->behaviour ? sim->behaviour->joins : NULL,
                            sim->behaviour ? sim->behaviour->njoins : 0, sim->x, sim->y);
    if (sim->work->hook_failed) {
        snprintf(err, errlen, "step %ld: a velocity hook failed", sim->step);
        return STATUS_E_HOOK;
    }
    return 0;
}

/* One step on the thread count the team controller chose (team.h): the
 * caller's OpenMP thread count is put back after it. */
int taxis_sim_step(struct taxis_sim *sim, char *err, size_t errlen)
{
    const int caller = omp_get_max_threads();
    const int threads = taxis_team_begin(&sim->work->team, sim->n, team_most(sim));
    omp_set_num_threads(threads);
    const double t0 = omp_get_wtime();
    const int rc = step_phases(sim, err, errlen);
    taxis_team_end(&sim->work->team, omp_get_wtime() - t0);
    omp_set_num_threads(caller);
    return rc;
}

int taxis_sim_keep_trails(struct taxis_sim *sim, int K)
{
    if (sim->trails && sim->trails->K == K) return 0;
    taxis_trails_free(sim->trails);
    sim->trails = taxis_trails_create(sim->n, K, sim->step, sim->x, sim->y);
    return sim->trails ? 0 : -1;
}

/* ---- snapshots ------------------------------------------------------------ */

struct taxis_snapshot *taxis_sim_snapshot_create(const struct taxis_sim *sim)
{
    return taxis_snapshot_create(sim->n, sim->model.patches, 0);
}

const atomic_int *taxis_sim_interrupt_flag(const struct taxis_sim *sim) { return sim->work->interrupt; }

int taxis_sim_snapshot(const struct taxis_sim *sim, struct taxis_snapshot *snap)
{
    size_t n = sim->n;
    snap->step = sim->step;
    snap->time = sim->step * sim->model.dt;
    snap->half_width = sim->model.half_width;
    snap->periodic = sim->model.boundary == TAXIS_PERIODIC;
    snap->n = n;
    memcpy(snap->x, sim->x, n * sizeof *snap->x);
    memcpy(snap->y, sim->y, n * sizeof *snap->y);
    memcpy(snap->u, sim->u, n * sizeof *snap->u);
    size_t np = (size_t)sim->model.patches * sim->model.patches;
    memcpy(snap->signal, sim->signal->s, np * sizeof *snap->signal);
    snap->mean_density = (double)n * sim->model.mass / (4.0 * sim->model.half_width * sim->model.half_width);
    snap->nlinks = 0;
    snap->structures = 0;
    if (sim->detect) {
        memcpy(snap->state, taxis_detect_states(sim->detect), n * sizeof *snap->state);
        memcpy(snap->structure, taxis_detect_structure_of(sim->detect), n * sizeof *snap->structure);
        size_t nl = taxis_detect_link_count(sim->detect);
        if (taxis_snapshot_reserve_links(snap, nl) != 0) return -1;
        taxis_detect_links(sim->detect, snap->link_i, snap->link_j, snap->link_w);
        snap->nlinks = nl;
        snap->structures = (int)taxis_detect_structure_count(sim->detect);
    } else {
        memset(snap->state, 0, n * sizeof *snap->state);
        for (size_t i = 0; i < n; i++) snap->structure[i] = -1;
    }
    snap->patches = sim->model.patches;
    snap->npaths = 0;
    return sim->trails ? taxis_trails_snapshot(sim->trails, snap) : 0;
}
