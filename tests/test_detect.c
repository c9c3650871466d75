/* test_detect: known answers for the detection module (docs/MODEL.md section 6)
 * on configurations whose zone views (h_i, u_i, zone lists) are built here by
 * brute force; agents move only where a test moves them. */
#include "model/detect_internal.h"
#include "scene/scene_internal.h"

#include <math.h>
#include <omp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "check.h"

static const double PI = 3.14159265358979323846;

/* ---- a brute-force phase 1 ------------------------------------------- */

struct world {
    size_t n;
    double a;
    int periodic, nu;
    double h_min, m;
    double *x, *y, *u, *h, *dist;
    size_t *start;
    int *nbr;
    size_t cap;
    struct taxis_zone_view z;
};

static uint64_t rng_state;

static double rnd(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return (double)(rng_state >> 11) / 9007199254740992.0;
}

/* The 2D cubic spline of docs/MODEL.md section 2, support radius h. */
static double kernel_w(double r, double h)
{
    double q = r / h, c = 40.0 / (7.0 * PI * h * h);
    if (q <= 0.5) return c * (1 - 6 * q * q + 6 * q * q * q);
    if (q <= 1) return c * 2 * (1 - q) * (1 - q) * (1 - q);
    return 0;
}

static double wrap(double x, double a)
{
    while (x >= a) x -= 2 * a;
    while (x < -a) x += 2 * a;
    return x;
}

static double dist_xy(double dx, double dy, double a, int periodic)
{
    if (periodic) {
        dx = wrap(dx, a);
        dy = wrap(dy, a);
    }
    return sqrt(dx * dx + dy * dy);
}

static double distance(const struct world *w, size_t i, size_t j)
{
    return dist_xy(w->x[i] - w->x[j], w->y[i] - w->y[j], w->a, w->periodic);
}

static void world_init(struct world *w, size_t n, int nu)
{
    memset(w, 0, sizeof *w);
    w->n = n;
    w->a = 0.5;
    w->periodic = 1;
    w->nu = nu;
    w->m = 1.0 / (double)n;
    w->x = calloc(n, sizeof *w->x);
    w->y = calloc(n, sizeof *w->y);
    w->u = calloc(n, sizeof *w->u);
    w->h = calloc(n, sizeof *w->h);
    w->dist = calloc(n, sizeof *w->dist);
    w->start = calloc(n + 1, sizeof *w->start);
}

static void world_free(struct world *w)
{
    free(w->x);
    free(w->y);
    free(w->u);
    free(w->h);
    free(w->dist);
    free(w->start);
    free(w->nbr);
}

/* Phase 1 (docs/MODEL.md 2): h_i = max(h_min, distance to the nu-th nearest
 * other), u_i = sum_j m W(r_ij, h_i) with i itself, zone(i) = the others
 * within h_i, ascending; minimum image when periodic. */
static const struct taxis_zone_view *world_zone(struct world *w)
{
    const size_t n = w->n;
    size_t nnz = 0;
    const size_t k_nu = (size_t)w->nu < n - 1 ? (size_t)w->nu : n - 1; /* N < nu+1: the farthest */
    for (size_t i = 0; i < n; i++) {
        /* the k_nu smallest distances, ascending, in w->dist */
        size_t m = 0;
        for (size_t j = 0; j < n; j++) {
            if (j == i) continue;
            double r = distance(w, i, j);
            if (m == k_nu && r >= w->dist[m - 1]) continue;
            size_t p = m < k_nu ? m++ : m - 1;
            while (p > 0 && w->dist[p - 1] > r) {
                w->dist[p] = w->dist[p - 1];
                p--;
            }
            w->dist[p] = r;
        }
        double h = m == 0 ? 0 : w->dist[m - 1];
        w->h[i] = h > w->h_min ? h : w->h_min;
    }
    for (size_t i = 0; i < n; i++) {
        w->start[i] = nnz;
        double u = w->m * kernel_w(0, w->h[i]);
        for (size_t j = 0; j < n; j++) {
            if (j == i) continue;
            double r = distance(w, i, j);
            if (r > w->h[i]) continue;
            u += w->m * kernel_w(r, w->h[i]);
            if (nnz == w->cap) {
                w->cap = w->cap ? 2 * w->cap : 4096;
                w->nbr = realloc(w->nbr, w->cap * sizeof *w->nbr);
            }
            w->nbr[nnz++] = (int)j;
        }
        w->u[i] = u;
    }
    w->start[n] = nnz;
    struct taxis_zone_view *z = &w->z;
    z->n = n;
    z->x = w->x;
    z->y = w->y;
    z->u = w->u;
    z->h = w->h;
    z->nbr_start = w->start;
    z->nbr = w->nbr;
    z->half_width = w->a;
    z->periodic = w->periodic;
    return z;
}

static int in_zone(const struct world *w, size_t i, size_t j) /* j in zone(i) */
{
    for (size_t k = w->start[i]; k < w->start[i + 1]; k++)
        if ((size_t)w->nbr[k] == j) return 1;
    return 0;
}

static double umax_of(const struct world *w)
{
    double m = 0;
    for (size_t i = 0; i < w->n; i++)
        if (w->u[i] > m) m = w->u[i];
    return m;
}

static double sim_ij(const struct world *w, size_t i, size_t j, double umax)
{
    return ((w->u[i] + w->u[j]) / 2) / umax;
}

/* ---- the configuration ------------------------------------------------ */

/* Two blobs of NBLOB agents, each a Gaussian of sigma 0.02 cut at 2 sigma and
 * laid out deterministically (radii at the distribution's quantiles, angles
 * on a golden-angle spiral, so the densest point and max u are the same for
 * any seed): A centred at (-0.25, -0.2) and B at (0.495, 0.2), so that B
 * straddles the periodic edge x = +-a. Then NBG background agents, uniform
 * outside discs of radius 0.2 about the blob centres, and NEXTRA more
 * background agents (parked, for tests that move them). Blob A is agents
 * [0, 60), B [60, 120), the background after.
 *
 * Why the answer is clear with the paper's nu = 20, rho = 0.3, rho' = 0.1,
 * lambda = 1: the similarity sum of every blob agent is >= 0.37 nu = 7.45
 * (the blob's outermost ring) while no background agent exceeds 0.15 nu =
 * 2.94 (8 seeds tried), around the first threshold lambda rho nu = 6
 * (check_margins checks 7.2 and 4.6). Once learning runs, theta = nu (lambda
 * rho + rho') = 8, but a member's input about doubles with its links (mu P_ij
 * ~ S_ij for a link as old as the learning) while an unlinked background
 * agent stays below 2.94 < 8. Random Gaussian blobs were not clear-cut: their
 * outliers and their noisy max u move the blob minimum from 0.14 to 0.3 nu. */
enum { NBLOB = 60, NBG = 200 };
static const double BLOB_X[2] = { -0.25, 0.495 }, BLOB_Y[2] = { -0.2, 0.2 };
static const double SIGMA = 0.02;

static void place_background(struct world *w, size_t i)
{
    double d0, d1;
    do {
        w->x[i] = rnd() - 0.5;
        w->y[i] = rnd() - 0.5;
        d0 = dist_xy(w->x[i] - BLOB_X[0], w->y[i] - BLOB_Y[0], w->a, 1);
        d1 = dist_xy(w->x[i] - BLOB_X[1], w->y[i] - BLOB_Y[1], w->a, 1);
    } while (d0 < 0.2 || d1 < 0.2);
}

static void place_blob(struct world *w, size_t first, size_t count, double cx, double cy)
{
    const double tail = exp(-2.0), golden = PI * (3 - sqrt(5.0)), turn = 2 * PI * rnd();
    for (size_t k = 0; k < count; k++) {
        double q = ((double)k + 0.5) / (double)count;
        double r = SIGMA * sqrt(-2 * log(1 - q * (1 - tail))); /* quantile of the cut Gaussian */
        w->x[first + k] = wrap(cx + r * cos(turn + golden * (double)k), w->a);
        w->y[first + k] = wrap(cy + r * sin(turn + golden * (double)k), w->a);
    }
}

static void two_blobs(struct world *w, size_t nextra)
{
    rng_state = 88172645463325252ull;
    world_init(w, 2 * NBLOB + NBG + nextra, 20);
    place_blob(w, 0, NBLOB, BLOB_X[0], BLOB_Y[0]);
    place_blob(w, NBLOB, NBLOB, BLOB_X[1], BLOB_Y[1]);
    for (size_t i = 2 * NBLOB; i < w->n; i++) place_background(w, i);
}

/* The scene defaults (a = 0.5 periodic, nu = 20, 100 patches, lambda 1,
 * rho 0.3, rho' 0.1, threshold count nu, zone rule max) with detection on. */
static void scene_for(struct taxis_scene *s, int learning, long learn_after)
{
    taxis_scene_defaults(s);
    s->model.detection = 1;
    s->model.learning = learning;
    s->model.learn_after = learn_after;
}

static struct taxis_detect *create(const struct taxis_scene *s, size_t n)
{
    char err[256] = "";
    struct taxis_detect_params p;
    taxis_model_detect_params(&s->model, &p);
    struct taxis_detect *d = taxis_detect_create(&p, n, err, sizeof err);
    if (!d) {
        fprintf(stderr, "taxis_detect_create: %s\n", err);
        exit(1);
    }
    return d;
}

static void update(struct taxis_detect *d, struct world *w, long step)
{
    int rc = taxis_detect_update(d, world_zone(w), step);
    CHECKF(rc == 0, "taxis_detect_update at step %ld returned %d", step, rc);
}

static double sum_similarity(const struct world *w, size_t i, double umax)
{
    double s = 0;
    for (size_t k = w->start[i]; k < w->start[i + 1]; k++) s += sim_ij(w, i, (size_t)w->nbr[k], umax);
    return s;
}

/* ---- tests ------------------------------------------------------------ */

static void check_margins(void)
{
    struct world w;
    two_blobs(&w, 0);
    world_zone(&w);
    double umax = umax_of(&w), blob_min = 1e300, bg_max = 0;
    for (size_t i = 0; i < w.n; i++) {
        double s = sum_similarity(&w, i, umax);
        if (i < 2 * NBLOB) blob_min = s < blob_min ? s : blob_min;
        else bg_max = s > bg_max ? s : bg_max;
    }
    CHECKF(blob_min > 1.2 * 6 && bg_max < 6 / 1.3, "blob min %g, background max %g around theta 6", blob_min,
           bg_max);
    world_free(&w);
}

/* Two blobs on a background: exactly two structures, exactly the blob
 * agents, from the first learning step; ids, births, centroids, areas. */
static void test_two_blobs(void)
{
    struct world w;
    struct taxis_scene s;
    two_blobs(&w, 0);
    scene_for(&s, 1, 5);
    struct taxis_detect *d = create(&s, w.n);
    int id[2] = { -1, -1 };
    for (long step = 0; step < 20; step++) {
        update(d, &w, step);
        const int *of = taxis_detect_structure_of(d);
        if (step < 5) {
            CHECKF(taxis_detect_link_count(d) == 0 && taxis_detect_structure_count(d) == 0,
                   "step %ld: links before learn_after", step);
            continue;
        }
        CHECKF(taxis_detect_structure_count(d) == 2, "step %ld: %zu structures", step,
               taxis_detect_structure_count(d));
        if (step == 5) {
            id[0] = of[0];
            id[1] = of[NBLOB];
            CHECKF(id[0] == 0 && id[1] == 1, "fresh ids %d %d", id[0], id[1]);
            CHECKF(taxis_detect_event_count(d) == 2, "%zu events at the first learning step",
                   taxis_detect_event_count(d));
            for (size_t e = 0; e < taxis_detect_event_count(d); e++)
                CHECKF(taxis_detect_events(d)[e].kind == TAXIS_EVENT_BIRTH &&
                           taxis_detect_events(d)[e].other == -1,
                       "event %zu is %s", e, taxis_event_name(taxis_detect_events(d)[e].kind));
        } else {
            CHECKF(taxis_detect_event_count(d) == 0, "step %ld: %zu events while blobs stay", step,
                   taxis_detect_event_count(d));
        }
        int wrong = 0;
        for (size_t i = 0; i < w.n; i++) {
            int want = i < NBLOB ? id[0] : i < 2 * NBLOB ? id[1] : -1;
            wrong += of[i] != want;
        }
        CHECKF(wrong == 0, "step %ld: %d agents in the wrong structure", step, wrong);
        const struct taxis_structure *st = taxis_detect_structures(d);
        for (int b = 0; b < 2 && taxis_detect_structure_count(d) == 2; b++) {
            CHECKF(st[b].id == id[b] && st[b].members == NBLOB && st[b].birth_step == 5,
                   "structure %d: id %d members %d birth %ld", b, st[b].id, st[b].members, st[b].birth_step);
            double off = dist_xy(st[b].cx - BLOB_X[b], st[b].cy - BLOB_Y[b], 0.5, 1);
            CHECKF(off < 0.01 && st[b].cx >= -0.5 && st[b].cx < 0.5, "centroid %d (%g, %g) is %g off", b,
                   st[b].cx, st[b].cy, off);
            /* area: distinct occupied patches x Delta^2, Delta = 1/100 */
            char cell[100 * 100] = { 0 };
            int cells = 0;
            for (size_t i = (size_t)b * NBLOB; i < (size_t)(b + 1) * NBLOB; i++) {
                int px = (int)floor((w.x[i] + 0.5) * 100), py = (int)floor((w.y[i] + 0.5) * 100);
                if (!cell[py * 100 + px]++) cells++;
            }
            CHECKF(fabs(st[b].area - cells * 1e-4) < 1e-12, "area %g, want %g", st[b].area, cells * 1e-4);
            CHECKF(st[b].max_weight >= st[b].mean_weight && st[b].mean_weight > 0, "weights %g %g",
                   st[b].mean_weight, st[b].max_weight);
        }
    }
    taxis_detect_free(d);
    world_free(&w);
}

/* Theta against hand values: theta = lambda rho nu + mu rho' nu n,
 * mu = 1/n once learning has run n > 0 steps, else 0. */
static void test_theta(void)
{
    struct world w;
    struct taxis_scene s;
    two_blobs(&w, 0);
    for (int learning = 0; learning <= 1; learning++)
        for (int lam = 1; lam <= 2; lam++) {
            scene_for(&s, learning, 3);
            s.model.lambda = lam;
            struct taxis_detect *d = create(&s, w.n);
            for (long step = 0; step < 8; step++) {
                update(d, &w, step);
                /* lambda rho nu = 6 lambda; + (1/n) 0.1 20 n = 2 once n > 0 */
                double want = 6.0 * lam + (learning && step > 3 ? 2.0 : 0.0);
                long n_want = learning ? (step >= 3 ? step - 2 : 0) : 0;
                CHECKF(fabs(taxis_detect_theta(d) - want) < 1e-12,
                       "learning %d lambda %d step %ld: theta %g want %g", learning, lam, step,
                       taxis_detect_theta(d), want);
                CHECKF(taxis_detect_learning_steps(d) == n_want, "step %ld: n = %ld", step,
                       taxis_detect_learning_steps(d));
                double mu_want = learning && step > 3 ? 1.0 / (double)(step - 3) : 0.0;
                CHECKF(fabs(taxis_detect_mu(d) - mu_want) < 1e-15, "step %ld: mu %g want %g", step,
                       taxis_detect_mu(d), mu_want);
            }
            taxis_detect_free(d);
        }
    /* threshold_count = zone: agent i counts its own zone (h_min fills it) */
    w.h_min = 0.12;
    scene_for(&s, 1, 0);
    s.model.threshold_count = TAXIS_THRESHOLD_ZONE;
    struct taxis_detect *d = create(&s, w.n);
    for (long step = 0; step < 3; step++) {
        update(d, &w, step);
        for (size_t i = 0; i < w.n; i += 7) {
            double c = (double)(w.start[i + 1] - w.start[i]);
            double want = step == 0 ? 0.3 * c : 0.3 * c + 0.1 * c;
            CHECKF(fabs(taxis_detect_theta_of(d, i) - want) < 1e-12, "zone count: agent %zu theta %g want %g",
                   i, taxis_detect_theta_of(d, i), want);
        }
        CHECKF(fabs(taxis_detect_theta(d) - (step == 0 ? 6 : 8)) < 1e-12, "nominal theta %g",
               taxis_detect_theta(d));
    }
    taxis_detect_free(d);
    world_free(&w);
}

/* A link bookkeeping of our own: (i, j, w), i < j, sorted. */
struct linkset {
    size_t n;
    int *i, *j;
    double *w;
};

static void linkset_take(struct linkset *l, const struct taxis_detect *d)
{
    l->n = taxis_detect_link_count(d);
    l->i = realloc(l->i, (l->n + 1) * sizeof *l->i);
    l->j = realloc(l->j, (l->n + 1) * sizeof *l->j);
    l->w = realloc(l->w, (l->n + 1) * sizeof *l->w);
    taxis_detect_links(d, l->i, l->j, l->w);
}

static double linkset_weight(const struct linkset *l, int i, int j)
{
    size_t lo = 0, hi = l->n;
    while (lo < hi) {
        size_t mid = (lo + hi) / 2;
        if (l->i[mid] < i || (l->i[mid] == i && l->j[mid] < j)) lo = mid + 1;
        else hi = mid;
    }
    return lo < l->n && l->i[lo] == i && l->j[lo] == j ? l->w[lo] : 0;
}

static void linkset_free(struct linkset *l)
{
    free(l->i);
    free(l->j);
    free(l->w);
}

/* Blob A breathes (scaled about its centre each step) so that u and S_ij
 * change from step to step. Checks every step: the input against
 * lambda sum S + mu sum P over the previous links; the links are exactly the
 * active pairs within each other's zone (rule max or min); each weight is
 * the sum of S_ij over the steps the link lived (learning on), or this
 * step's S_ij (learning off). */
static void breathe(struct world *w, long step)
{
    double f = 1 + 0.15 * sin(0.7 * (double)step);
    static double x0[NBLOB], y0[NBLOB];
    if (step == 0)
        for (int k = 0; k < NBLOB; k++) {
            x0[k] = w->x[k];
            y0[k] = w->y[k];
        }
    for (int k = 0; k < NBLOB; k++) {
        w->x[k] = wrap(BLOB_X[0] + f * (x0[k] - BLOB_X[0]), w->a);
        w->y[k] = wrap(BLOB_Y[0] + f * (y0[k] - BLOB_Y[0]), w->a);
    }
}

/* The reading of docs/MODEL.md 6 a test checks against: S_ij's denominator
 * (detection.similarity) and the pairs that count (detection.pairs). */
struct reading {
    enum taxis_similarity similarity;
    enum taxis_pairs pairs;
};
static const struct reading PAPER = { TAXIS_SIMILARITY_GLOBAL, TAXIS_PAIRS_ALL };

/* M_i: the largest u of i and zone(i), by brute force. */
static double zone_max_of(const struct world *w, size_t i)
{
    double m = w->u[i];
    for (size_t k = w->start[i]; k < w->start[i + 1]; k++)
        if (w->u[w->nbr[k]] > m) m = w->u[w->nbr[k]];
    return m;
}

/* Whether the pair counts under reading r: |u_i - u_j| <= rho max(u_i, u_j)
 * with pairs = similar (rho = 0.3, the scene default). */
static int pair_counts(const struct world *w, struct reading r, size_t i, size_t j)
{
    const double ui = w->u[i], uj = w->u[j];
    return r.pairs == TAXIS_PAIRS_ALL || fabs(ui - uj) <= 0.3 * (ui > uj ? ui : uj);
}

static void test_weights(int learning, enum taxis_zone_rule rule, struct reading r)
{
    struct world w;
    struct taxis_scene s;
    two_blobs(&w, 0);
    scene_for(&s, learning, 4);
    s.model.zone_rule = rule;
    s.model.similarity = r.similarity;
    s.model.pairs = r.pairs;
    const int zone = r.similarity == TAXIS_SIMILARITY_ZONE;
    struct taxis_detect *d = create(&s, w.n);
    struct linkset prev = { 0 }, cur = { 0 };
    int bad_input = 0, bad_set = 0, bad_w = 0;
    size_t unlike = 0; /* pairs in zone, both active, not similar */
    double *zmax = malloc(w.n * sizeof *zmax);
    for (long step = 0; step < 25; step++) {
        breathe(&w, step);
        world_zone(&w);
        double umax = umax_of(&w);
        for (size_t i = 0; i < w.n; i++) zmax[i] = zone ? zone_max_of(&w, i) : umax;
        double mu = learning && step > 4 ? 1.0 / (double)(step - 4) : 0.0;
        CHECKF(taxis_detect_update(d, &w.z, step) == 0, "update");
        linkset_take(&cur, d);
        const int *e = taxis_detect_states(d);
        for (size_t i = 0; i < w.n; i++) {
            double ss = 0, sp = 0;
            for (size_t k = w.start[i]; k < w.start[i + 1]; k++) {
                size_t j = (size_t)w.nbr[k];
                if (pair_counts(&w, r, i, j)) ss += sim_ij(&w, i, j, zmax[i]);
                sp += i < j ? linkset_weight(&prev, (int)i, (int)j) : linkset_weight(&prev, (int)j, (int)i);
            }
            double want = ss + mu * sp;
            bad_input += fabs(taxis_detect_input(d, i) - want) > 1e-12 * (1 + want);
            bad_input += e[i] != (taxis_detect_input(d, i) > taxis_detect_theta(d));
        }
        size_t expect_links = 0;
        for (size_t i = 0; i < w.n; i++)
            for (size_t j = i + 1; j < w.n; j++) {
                int zi = in_zone(&w, i, j), zj = in_zone(&w, j, i);
                int pair = rule == TAXIS_ZONE_MIN ? zi && zj : zi || zj;
                int counts = pair_counts(&w, r, i, j);
                unlike += step >= 4 && pair && e[i] && e[j] && !counts;
                int want = step >= 4 && pair && e[i] && e[j] && counts;
                double got = linkset_weight(&cur, (int)i, (int)j);
                bad_set += want != (got > 0);
                if (!want) continue;
                expect_links++;
                double m = zmax[i] > zmax[j] ? zmax[i] : zmax[j];
                double ww = sim_ij(&w, i, j, m) + (learning ? linkset_weight(&prev, (int)i, (int)j) : 0);
                bad_w += fabs(got - ww) > 1e-12 * ww;
                bad_w += fabs(taxis_detect_link_weight(d, (int)j, (int)i) - got) != 0;
            }
        bad_set += expect_links != cur.n;
        struct linkset t = prev;
        prev = cur;
        cur = t;
    }
    CHECKF(bad_input == 0, "learning %d rule %d reading %d/%d: %d inputs or states off", learning, rule,
           r.similarity, r.pairs, bad_input);
    CHECKF(bad_set == 0, "learning %d rule %d reading %d/%d: %d pairs linked wrongly", learning, rule,
           r.similarity, r.pairs, bad_set);
    CHECKF(bad_w == 0, "learning %d rule %d reading %d/%d: %d link weights off", learning, rule, r.similarity,
           r.pairs, bad_w);
    CHECKF(prev.n > 300, "reading %d/%d: only %zu links", r.similarity, r.pairs, prev.n);
    /* the similar reading is tried where it has something to leave out */
    CHECKF(r.pairs == TAXIS_PAIRS_ALL || unlike > 100, "only %zu active pairs of unlike densities", unlike);
    free(zmax);
    linkset_free(&prev);
    linkset_free(&cur);
    taxis_detect_free(d);
    world_free(&w);
}

/* A disc of 120 agents (radius 0.03) and one stray 0.045 from its centre,
 * zones of h_min = 0.06 and no other agent: the stray's zone holds about
 * 40 members, its density is a fraction of theirs (checked below 0.5). With
 * detection.pairs = all it scores the members as similar, passes theta and
 * links to them; with similar no pair of its zone counts, it stays inactive
 * and unlinked while the disc is one structure either way. */
static void test_stray(enum taxis_pairs pairs)
{
    enum { NDISC = 120 };
    struct world w;
    struct taxis_scene s;
    rng_state = 2463534242ull;
    world_init(&w, NDISC + 1, 20);
    w.h_min = 0.06;
    for (size_t k = 0; k < NDISC; k++) { /* uniform in the disc, by a sunflower spiral */
        double r = 0.03 * sqrt(((double)k + 0.5) / NDISC), t = (double)k * PI * (3 - sqrt(5.0));
        w.x[k] = r * cos(t);
        w.y[k] = r * sin(t);
    }
    const size_t stray = NDISC;
    w.x[stray] = 0.045;
    w.y[stray] = 0;
    scene_for(&s, 1, 0);
    s.model.pairs = pairs;
    struct taxis_detect *d = create(&s, w.n);
    for (long step = 0; step < 5; step++) update(d, &w, step);
    double disc_min = 1e300;
    for (size_t k = 0; k < NDISC; k++) disc_min = w.u[k] < disc_min ? w.u[k] : disc_min;
    CHECKF(w.u[stray] < 0.5 * disc_min && w.start[stray + 1] - w.start[stray] > 30,
           "the stray: u %g against the disc's least %g, %zu in its zone", w.u[stray], disc_min,
           w.start[stray + 1] - w.start[stray]);
    const int *of = taxis_detect_structure_of(d);
    int stray_links = 0, outside = 0;
    for (size_t k = 0; k < NDISC; k++) {
        stray_links += taxis_detect_link_weight(d, (int)stray, (int)k) > 0;
        outside += of[k] != of[0] || of[k] < 0;
    }
    CHECKF(taxis_detect_structure_count(d) == 1 && outside == 0, "pairs %d: %zu structures, %d members out",
           pairs, taxis_detect_structure_count(d), outside);
    if (pairs == TAXIS_PAIRS_SIMILAR)
        CHECKF(stray_links == 0 && of[stray] == -1 && !taxis_detect_states(d)[stray],
               "pairs similar: the stray has %d links, state %d, structure %d", stray_links,
               taxis_detect_states(d)[stray], of[stray]);
    else
        CHECKF(stray_links > 30 && of[stray] == of[0], "pairs all: the stray has %d links, structure %d",
               stray_links, of[stray]);
    taxis_detect_free(d);
    world_free(&w);
}

/* Two blobs of 60 agents, nothing else: A as two_blobs lays it out (sigma
 * 0.02), B three times wider (sigma 0.06), so about 9 times less dense.
 * With the global maximum B's members score S_ij ~ 0.1 against A's peak,
 * their sums stay far below theta = 6 and only A is a structure; with the
 * zone maximum each agent is measured against its own zone, S_ij ~ 1 in
 * both blobs, and both are structures, exactly the blobs' agents. */
/* The edges of the reading: an agent alone (an empty zone) is its own
 * maximum, its input 0, no link; rho = 0 with similar pairs leaves only
 * pairs of equal densities to link (theta is 0 then, so any agent with a
 * positive input is active). */
static void test_reading_edges(void)
{
    struct world w;
    struct taxis_scene s;
    world_init(&w, 1, 20);
    w.h_min = 0.05;
    scene_for(&s, 1, 0);
    s.model.similarity = TAXIS_SIMILARITY_ZONE;
    s.model.pairs = TAXIS_PAIRS_SIMILAR;
    struct taxis_detect *d = create(&s, 1);
    for (long step = 0; step < 3; step++) update(d, &w, step);
    CHECKF(taxis_detect_input(d, 0) == 0 && !taxis_detect_states(d)[0] && taxis_detect_link_count(d) == 0,
           "an agent alone: input %g, state %d, %zu links", taxis_detect_input(d, 0),
           taxis_detect_states(d)[0], taxis_detect_link_count(d));
    taxis_detect_free(d);
    world_free(&w);

    two_blobs(&w, 0);
    scene_for(&s, 0, 0);
    s.model.rho = 0;
    s.model.pairs = TAXIS_PAIRS_SIMILAR;
    d = create(&s, w.n);
    for (long step = 0; step < 3; step++) update(d, &w, step);
    struct linkset l = { 0 };
    linkset_take(&l, d);
    int unequal = 0, nan = 0;
    for (size_t k = 0; k < l.n; k++) unequal += w.u[l.i[k]] != w.u[l.j[k]];
    for (size_t i = 0; i < w.n; i++) nan += !isfinite(taxis_detect_input(d, i));
    CHECKF(unequal == 0 && nan == 0, "rho = 0: %d links of unequal densities, %d inputs not finite", unequal,
           nan);
    linkset_free(&l);
    taxis_detect_free(d);
    world_free(&w);
}

static void test_zone_maximum(enum taxis_similarity similarity)
{
    struct world w;
    struct taxis_scene s;
    rng_state = 88172645463325252ull;
    world_init(&w, 2 * NBLOB, 20);
    place_blob(&w, 0, NBLOB, BLOB_X[0], BLOB_Y[0]);
    place_blob(&w, NBLOB, NBLOB, 0, 0.2);
    for (size_t k = NBLOB; k < 2 * NBLOB; k++) {
        w.x[k] *= 3;
        w.y[k] = 0.2 + 3 * (w.y[k] - 0.2);
    }
    scene_for(&s, 1, 0);
    s.model.similarity = similarity;
    struct taxis_detect *d = create(&s, w.n);
    for (long step = 0; step < 5; step++) update(d, &w, step);
    const int *of = taxis_detect_structure_of(d);
    const int zone = similarity == TAXIS_SIMILARITY_ZONE;
    CHECKF(taxis_detect_structure_count(d) == (size_t)(zone ? 2 : 1), "similarity %d: %zu structures",
           similarity, taxis_detect_structure_count(d));
    int wrong = 0;
    for (size_t i = 0; i < w.n; i++) {
        const int want = i < NBLOB ? of[0] : zone ? of[NBLOB] : -1;
        wrong += of[i] != want || (i >= NBLOB && zone && of[NBLOB] == of[0]);
    }
    CHECKF(of[0] >= 0 && wrong == 0, "similarity %d: %d agents in the wrong structure", similarity, wrong);
    taxis_detect_free(d);
    world_free(&w);
}

/* A static blob: the weight of a link that lived k steps is k S_ij. */
static void test_static_weight(void)
{
    struct world w;
    struct taxis_scene s;
    two_blobs(&w, 0);
    scene_for(&s, 1, 2);
    struct taxis_detect *d = create(&s, w.n);
    for (long step = 0; step < 12; step++) update(d, &w, step);
    double umax = umax_of(&w);
    int bad = 0, seen = 0;
    for (size_t k = w.start[0]; k < w.start[1]; k++) {
        size_t j = (size_t)w.nbr[k];
        double got = taxis_detect_link_weight(d, 0, (int)j);
        bad += fabs(got - 10 * sim_ij(&w, 0, j, umax)) > 1e-12;
        seen++;
    }
    CHECKF(bad == 0 && seen == 20, "%d of %d links of agent 0 are not 10 S_0j", bad, seen);
    taxis_detect_free(d);
    world_free(&w);
}

/* A linked pair that moves apart loses its link, though both stay active:
 * agent 0 of blob A jumps into blob B. */
static void test_move_apart(void)
{
    struct world w;
    struct taxis_scene s;
    two_blobs(&w, 0);
    scene_for(&s, 1, 0);
    struct taxis_detect *d = create(&s, w.n);
    for (long step = 0; step < 10; step++) update(d, &w, step);
    int linked = 0;
    for (int j = 1; j < NBLOB; j++) linked += taxis_detect_link_weight(d, 0, j) > 0;
    CHECKF(linked >= 20, "agent 0 has %d links in blob A", linked);
    w.x[0] = BLOB_X[1];
    w.y[0] = BLOB_Y[1];
    update(d, &w, 10);
    linked = 0;
    for (int j = 1; j < NBLOB; j++) linked += taxis_detect_link_weight(d, 0, j) > 0;
    const int *of = taxis_detect_structure_of(d);
    CHECKF(linked == 0, "agent 0 kept %d links to blob A", linked);
    CHECKF(taxis_detect_states(d)[0] == 1 && of[0] == of[NBLOB] && of[1] != of[0],
           "agent 0: state %d structure %d (blob B %d)", taxis_detect_states(d)[0], of[0], of[NBLOB]);
    taxis_detect_free(d);
    world_free(&w);
}

/* Early and late members: LATE parked agents join blob A at step 20.
 * Learning on: links among the early members (living since step 5) are far
 * heavier than links of the late ones; learning off: about the same. */
enum { LATE = 30 };

static void early_late(int learning, double *ratio, double *heaviest)
{
    struct world w;
    struct taxis_scene s;
    two_blobs(&w, LATE);
    scene_for(&s, learning, 5);
    struct taxis_detect *d = create(&s, w.n);
    const size_t late0 = w.n - LATE;
    for (long step = 0; step < 30; step++) {
        if (step == 20) place_blob(&w, late0, LATE, BLOB_X[0], BLOB_Y[0]);
        update(d, &w, step);
    }
    struct linkset l = { 0 };
    linkset_take(&l, d);
    double se = 0, sl = 0, hi = 0;
    int ne = 0, nl = 0;
    for (size_t k = 0; k < l.n; k++) {
        int early = l.i[k] < NBLOB && l.j[k] < NBLOB;
        int late = (size_t)l.j[k] >= late0 && l.i[k] < NBLOB; /* early-late or late-late */
        late |= (size_t)l.i[k] >= late0;
        if (early) {
            se += l.w[k];
            ne++;
        } else if (late) {
            sl += l.w[k];
            nl++;
        }
        if (early || late) hi = l.w[k] > hi ? l.w[k] : hi;
    }
    CHECKF(ne > 100 && nl > 20, "learning %d: %d early and %d late links", learning, ne, nl);
    *ratio = (se / ne) / (sl / (nl ? nl : 1));
    *heaviest = hi;
    const int *of = taxis_detect_structure_of(d);
    int joined = 0;
    for (size_t i = late0; i < w.n; i++) joined += of[i] == of[0];
    CHECKF(joined > 5, "learning %d: only %d late agents joined", learning, joined);
    linkset_free(&l);
    taxis_detect_free(d);
    world_free(&w);
}

static void test_early_late(void)
{
    double r_on, r_off, heavy_on, heavy_off;
    early_late(1, &r_on, &heavy_on);
    early_late(0, &r_off, &heavy_off);
    /* early links lived 25 steps, late ones at most 10 */
    CHECKF(r_on > 2, "learning on: early/late mean weight ratio %g", r_on);
    CHECKF(r_off > 0.7 && r_off < 1.4, "learning off: early/late mean weight ratio %g", r_off);
    /* learning off a weight is one step's S_ij <= 1; on, up to 25 of them */
    CHECKF(heavy_off <= 1 && heavy_on > 10, "heaviest link %g (off), %g (on)", heavy_off, heavy_on);
}

/* Blob B moved onto blob A: one structure, a MERGE with the right ids; then
 * half of the merged blob moved away: a SPLIT. */
static void test_merge_split(void)
{
    struct world w;
    struct taxis_scene s;
    two_blobs(&w, 0);
    scene_for(&s, 1, 0);
    struct taxis_detect *d = create(&s, w.n);
    long step = 0;
    for (; step < 10; step++) update(d, &w, step);
    const int *of = taxis_detect_structure_of(d);
    int a = of[0], b = of[NBLOB];
    CHECKF(taxis_detect_structure_count(d) == 2 && a == 0 && b == 1,
           "before merge: %zu structures, ids %d %d", taxis_detect_structure_count(d), a, b);
    int prev_of[2 * NBLOB];
    memcpy(prev_of, of, sizeof prev_of);
    for (size_t i = NBLOB; i < 2 * NBLOB; i++) {
        w.x[i] = wrap(w.x[i] - BLOB_X[1] + BLOB_X[0] + 0.004, w.a);
        w.y[i] = wrap(w.y[i] - BLOB_Y[1] + BLOB_Y[0], w.a);
    }
    update(d, &w, step++);
    CHECKF(taxis_detect_structure_count(d) == 1, "after merge: %zu structures",
           taxis_detect_structure_count(d));
    int from_a = 0, from_b = 0, survivor = taxis_detect_structures(d)[0].id;
    for (size_t i = 0; i < 2 * NBLOB; i++)
        if (of[i] == survivor) {
            from_a += prev_of[i] == a;
            from_b += prev_of[i] == b;
        }
    int want = from_a >= from_b ? a : b, absorbed = want == a ? b : a;
    CHECKF(survivor == want, "survivor %d, want %d (shares %d with %d, %d with %d)", survivor, want, from_a,
           a, from_b, b);
    CHECKF(taxis_detect_event_count(d) == 1 && taxis_detect_events(d)[0].kind == TAXIS_EVENT_MERGE &&
               taxis_detect_events(d)[0].id == want && taxis_detect_events(d)[0].other == absorbed &&
               taxis_detect_events(d)[0].step == step - 1,
           "merge events: %zu, first %s %d<-%d", taxis_detect_event_count(d),
           taxis_detect_event_count(d) ? taxis_event_name(taxis_detect_events(d)[0].kind) : "-",
           taxis_detect_event_count(d) ? taxis_detect_events(d)[0].id : -1,
           taxis_detect_event_count(d) ? taxis_detect_events(d)[0].other : -1);
    CHECKF(taxis_detect_structures(d)[0].birth_step == 0, "survivor born at %ld",
           taxis_detect_structures(d)[0].birth_step);
    for (; step < 15; step++) update(d, &w, step);
    CHECKF(taxis_detect_structure_count(d) == 1 && taxis_detect_structures(d)[0].id == want &&
               taxis_detect_structures(d)[0].members >= 2 * NBLOB - 4,
           "merged: %zu structures", taxis_detect_structure_count(d));

    /* split: the old blob B goes back where it was; blob A is agents 0..59 */
    for (size_t i = NBLOB; i < 2 * NBLOB; i++) {
        w.x[i] = wrap(w.x[i] + BLOB_X[1] - BLOB_X[0] - 0.004, w.a);
        w.y[i] = wrap(w.y[i] + BLOB_Y[1] - BLOB_Y[0], w.a);
    }
    update(d, &w, step++);
    CHECKF(taxis_detect_structure_count(d) == 2, "after split: %zu structures",
           taxis_detect_structure_count(d));
    int keep = of[0] == want ? 0 : NBLOB, other = keep ? 0 : NBLOB;
    CHECKF(of[keep] == want && of[other] == 2, "split: %d kept by %d, new id %d", want, keep, of[other]);
    CHECKF(taxis_detect_event_count(d) == 1 && taxis_detect_events(d)[0].kind == TAXIS_EVENT_SPLIT &&
               taxis_detect_events(d)[0].id == 2 && taxis_detect_events(d)[0].other == want,
           "split events: %zu", taxis_detect_event_count(d));
    /* blob B's agents scatter into the background: a DEATH */
    const int b_id = of[NBLOB];
    for (size_t i = NBLOB; i < 2 * NBLOB; i++) place_background(&w, i);
    update(d, &w, step++);
    CHECKF(taxis_detect_structure_count(d) == 1 && taxis_detect_event_count(d) == 1 &&
               taxis_detect_events(d)[0].kind == TAXIS_EVENT_DEATH && taxis_detect_events(d)[0].id == b_id &&
               taxis_detect_structures(d)[0].id == of[0],
           "death: %zu structures, %zu events, first %s %d", taxis_detect_structure_count(d),
           taxis_detect_event_count(d),
           taxis_detect_event_count(d) ? taxis_event_name(taxis_detect_events(d)[0].kind) : "-",
           taxis_detect_event_count(d) ? taxis_detect_events(d)[0].id : -1);
    taxis_detect_free(d);
    world_free(&w);
}

/* Same states, inputs, links and structures with 1 and 2 threads. */
static void run_threads(int threads, struct linkset *l, int *state, int *of, double *input)
{
    omp_set_num_threads(threads);
    struct world w;
    struct taxis_scene s;
    two_blobs(&w, 0);
    scene_for(&s, 1, 3);
    struct taxis_detect *d = create(&s, w.n);
    for (long step = 0; step < 15; step++) {
        breathe(&w, step);
        update(d, &w, step);
    }
    linkset_take(l, d);
    memcpy(state, taxis_detect_states(d), w.n * sizeof *state);
    memcpy(of, taxis_detect_structure_of(d), w.n * sizeof *of);
    for (size_t i = 0; i < w.n; i++) input[i] = taxis_detect_input(d, i);
    taxis_detect_free(d);
    world_free(&w);
}

static void test_threads(void)
{
    enum { N = 2 * NBLOB + NBG };
    static int s1[N], s2[N], o1[N], o2[N];
    static double i1[N], i2[N];
    struct linkset l1 = { 0 }, l2 = { 0 };
    run_threads(1, &l1, s1, o1, i1);
    run_threads(2, &l2, s2, o2, i2);
    CHECKF(l1.n == l2.n && l1.n > 0, "links %zu vs %zu", l1.n, l2.n);
    if (l1.n == l2.n)
        CHECKF(!memcmp(l1.i, l2.i, l1.n * sizeof *l1.i) && !memcmp(l1.j, l2.j, l1.n * sizeof *l1.j) &&
                   !memcmp(l1.w, l2.w, l1.n * sizeof *l1.w),
               "links differ between 1 and 2 threads");
    CHECKF(!memcmp(s1, s2, sizeof s1) && !memcmp(o1, o2, sizeof o1) && !memcmp(i1, i2, sizeof i1),
           "states, structures or inputs differ between 1 and 2 threads");
    linkset_free(&l1);
    linkset_free(&l2);
}

int main(void)
{
    check_margins();
    test_two_blobs();
    test_theta();
    test_weights(1, TAXIS_ZONE_MAX, PAPER);
    test_weights(0, TAXIS_ZONE_MAX, PAPER);
    test_weights(1, TAXIS_ZONE_MIN, PAPER);
    test_weights(1, TAXIS_ZONE_MAX, (struct reading){ TAXIS_SIMILARITY_ZONE, TAXIS_PAIRS_ALL });
    test_weights(1, TAXIS_ZONE_MAX, (struct reading){ TAXIS_SIMILARITY_GLOBAL, TAXIS_PAIRS_SIMILAR });
    test_weights(0, TAXIS_ZONE_MIN, (struct reading){ TAXIS_SIMILARITY_ZONE, TAXIS_PAIRS_SIMILAR });
    test_stray(TAXIS_PAIRS_ALL);
    test_stray(TAXIS_PAIRS_SIMILAR);
    test_zone_maximum(TAXIS_SIMILARITY_GLOBAL);
    test_zone_maximum(TAXIS_SIMILARITY_ZONE);
    test_reading_edges();
    test_static_weight();
    test_move_apart();
    test_early_late();
    test_merge_split();
    test_threads();
    if (check_failures) {
        fprintf(stderr, "test_detect: %d checks failed\n", check_failures);
        return 1;
    }
    printf("test_detect: all checks passed\n");
    return 0;
}
