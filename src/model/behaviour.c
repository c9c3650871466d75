/* behaviour: the joins of agents into structures and the velocity of
 * behaviour.prefer (behaviour.h, docs/MODEL.md section 2.8). Both read the
 * structures of this step's detection, found at the positions the previous
 * step's move left; every per-agent loop writes only its own slots and
 * every sum runs in agent order, so the results are the same for any
 * thread count. */
#include "behaviour.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "taxis/detect.h"
#include "interrupt.h"
#include "sim_internal.h"
#include "sim_work.h"
#include "util.h"

#define BEHAVIOUR_PAR_MIN 2048 /* agents from which a loop shares out its work */
#define GRID_MAX 256           /* cells a side of the centroid grid, at most */

struct taxis_behaviour *taxis_behaviour_create(size_t n)
{
    struct taxis_behaviour *b = calloc(1, sizeof *b);
    if (!b) return NULL;
    b->n = n;
    const size_t m = n ? n : 1;
    b->prev_of = taxis_malloc2(m, sizeof *b->prev_of);
    b->anchor_x = taxis_malloc2(m, sizeof *b->anchor_x);
    b->anchor_y = taxis_malloc2(m, sizeof *b->anchor_y);
    b->member_steps = calloc(m, sizeof *b->member_steps);
    b->type = calloc(m, sizeof *b->type);
    b->production = taxis_malloc2(m, sizeof *b->production);
    if (!b->prev_of || !b->anchor_x || !b->anchor_y || !b->member_steps || !b->type || !b->production) {
        taxis_behaviour_free(b);
        return NULL;
    }
    return b;
}

void taxis_behaviour_free(struct taxis_behaviour *b)
{
    if (!b) return;
    free(b->prev_of);
    free(b->anchor_x);
    free(b->anchor_y);
    free(b->member_steps);
    free(b->type);
    free(b->production);
    free(b->as_differentiated);
    free(b->density);
    free(b->joins);
    free(b->cell_start);
    free(b->in_cell);
    free(b);
}

void taxis_behaviour_before_detect(struct taxis_behaviour *b, const struct taxis_sim *sim)
{
    memcpy(b->prev_of, taxis_detect_structure_of(sim->detect), b->n * sizeof *b->prev_of);
}

/* The shortest offset from p to c along one axis (through the wrap on a
 * periodic domain of half width a). */
static double toward(double p, double c, double a, int periodic)
{
    double d = c - p;
    if (periodic && d > a) d -= 2.0 * a;
    if (periodic && d < -a) d += 2.0 * a;
    return d;
}

/* What a preference ranks a structure by, as seen from one place. */
struct candidate {
    const struct taxis_structure *s;
    double distance, density;
};

/* Whether p ranks strictly before q by preference kind: nearer centroid
 * (closer), later birth (younger), earlier (older), lower mean member
 * density (less_dense), fewer members (smaller); then the lower id. */
static int ranks_before(enum taxis_prefer kind, const struct candidate *p, const struct candidate *q)
{
    double a = 0.0, b = 0.0;
    switch (kind) {
    case TAXIS_PREFER_CLOSER: a = p->distance, b = q->distance; break;
    case TAXIS_PREFER_YOUNGER: a = (double)-p->s->birth_step, b = (double)-q->s->birth_step; break;
    case TAXIS_PREFER_OLDER: a = (double)p->s->birth_step, b = (double)q->s->birth_step; break;
    case TAXIS_PREFER_LESS_DENSE: a = p->density, b = q->density; break;
    case TAXIS_PREFER_SMALLER: a = p->s->members, b = q->s->members; break;
    case TAXIS_PREFER_NONE: break;
    }
    return a < b || (a == b && p->s->id < q->s->id);
}

/* The radius within which agent i perceives centroids: behaviour.perception,
 * or (0) its zone radius h_i. */
static double perception_of(const struct taxis_sim *sim, size_t i)
{
    return sim->model.perception > 0.0 ? sim->model.perception : sim->h[i];
}

/* Structure k seen from (px, py): its offset, distance and density. */
static struct candidate seen_from(const struct taxis_sim *sim, const struct taxis_behaviour *b,
                                  const struct taxis_structure *st, size_t k, double px, double py,
                                  double *dx, double *dy)
{
    const double a = sim->model.half_width;
    const int periodic = sim->model.boundary == TAXIS_PERIODIC;
    *dx = toward(px, st[k].cx, a, periodic);
    *dy = toward(py, st[k].cy, a, periodic);
    return (struct candidate){ &st[k], sqrt(*dx * *dx + *dy * *dy), b->density[k] };
}

/* The cell column (or row) of coordinate v. */
static int cell_of(const struct taxis_behaviour *b, double v, double a)
{
    int c = (int)floor((v + a) / b->cell);
    return c < 0 ? 0 : c >= b->G ? b->G - 1 : c;
}

/* Bin this step's centroids on cells of side >= the widest perception
 * radius of any agent (so that a perceived centroid lies in the 3 x 3
 * cells about the agent's, or wider when the radius is), at most GRID_MAX
 * a side. */
static int centroid_grid(struct taxis_behaviour *b, const struct taxis_sim *sim)
{
    const size_t ns = taxis_detect_structure_count(sim->detect);
    const struct taxis_structure *st = taxis_detect_structures(sim->detect);
    const double a = sim->model.half_width;
    double rmax = sim->model.perception;
    if (rmax <= 0.0)
        for (size_t i = 0; i < b->n; i++) rmax = fmax(rmax, sim->h[i]);
    int G = rmax > 0.0 ? (int)fmin(GRID_MAX, floor(2.0 * a / rmax)) : GRID_MAX;
    b->G = G < 1 ? 1 : G;
    b->cell = 2.0 * a / b->G;
    const size_t nc = (size_t)b->G * (size_t)b->G;
    if (taxis_grow((void **)&b->cell_start, &b->cell_cap, nc + 1, sizeof *b->cell_start) != 0 ||
        taxis_grow((void **)&b->in_cell, &b->in_cap, ns + 1, sizeof *b->in_cell) != 0)
        return -1;
    memset(b->cell_start, 0, (nc + 1) * sizeof *b->cell_start);
    for (size_t k = 0; k < ns; k++)
        b->cell_start[(size_t)cell_of(b, st[k].cy, a) * b->G + cell_of(b, st[k].cx, a) + 1]++;
    for (size_t c = 0; c < nc; c++) b->cell_start[c + 1] += b->cell_start[c];
    /* each cell's structures in id order: fill from the counts' starts */
    size_t *fill = b->in_cell; /* (the fill moves the starts; restored below) */
    for (size_t k = 0; k < ns; k++) {
        size_t c = (size_t)cell_of(b, st[k].cy, a) * b->G + cell_of(b, st[k].cx, a);
        fill[b->cell_start[c]++] = k;
    }
    for (size_t c = nc; c > 0; c--) b->cell_start[c] = b->cell_start[c - 1];
    b->cell_start[0] = 0;
    return 0;
}

/* The structures whose centroids may lie within r of (px, py): those
 * binned in the cells the disc touches, each once, handed to visit. */
static void near_structures(const struct taxis_behaviour *b, const struct taxis_sim *sim, double px,
                            double py, double r, void (*visit)(size_t k, void *ctx), void *ctx)
{
    const double a = sim->model.half_width;
    const int periodic = sim->model.boundary == TAXIS_PERIODIC, G = b->G;
    const int reach = (int)fmin(G, ceil(r / b->cell)), cx = cell_of(b, px, a), cy = cell_of(b, py, a);
    const int all = 2 * reach + 1 >= G; /* the disc spans the grid: every cell once */
    const int x0 = all ? 0 : cx - reach, x1 = all ? G - 1 : cx + reach;
    const int y0 = all ? 0 : cy - reach, y1 = all ? G - 1 : cy + reach;
    for (int gy = y0; gy <= y1; gy++) {
        if (!periodic && (gy < 0 || gy >= G)) continue;
        for (int gx = x0; gx <= x1; gx++) {
            if (!periodic && (gx < 0 || gx >= G)) continue;
            const size_t c = (size_t)((gy % G + G) % G) * (size_t)G + (size_t)((gx % G + G) % G);
            for (size_t q = b->cell_start[c]; q < b->cell_start[c + 1]; q++) visit(b->in_cell[q], ctx);
        }
    }
}

/* Index of the structure with id `id` in st (ordered by id), or -1. */
static long index_of(const struct taxis_structure *st, size_t ns, int id)
{
    size_t lo = 0, hi = ns;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (st[mid].id < id) lo = mid + 1;
        else hi = mid;
    }
    return lo < ns && st[lo].id == id ? (long)lo : -1;
}

/* The mean density u of each structure's members, summed in agent order. */
static int member_densities(struct taxis_behaviour *b, const struct taxis_sim *sim)
{
    const size_t ns = taxis_detect_structure_count(sim->detect);
    const struct taxis_structure *st = taxis_detect_structures(sim->detect);
    const int *of = taxis_detect_structure_of(sim->detect);
    if (taxis_grow((void **)&b->density, &b->density_cap, ns + 1, sizeof *b->density) != 0) return -1;
    memset(b->density, 0, ns * sizeof *b->density);
    for (size_t i = 0; i < b->n; i++) {
        long k = of[i] >= 0 ? index_of(st, ns, of[i]) : -1;
        if (k >= 0) b->density[k] += sim->u[i];
    }
    for (size_t k = 0; k < ns; k++) b->density[k] /= st[k].members > 0 ? st[k].members : 1;
    return 0;
}

/* Whether structure `to` was born of `from` by this step's merge or split:
 * its members changed structure without moving, which is no join. */
static int renamed(const struct taxis_detect *d, int from, int to)
{
    const struct taxis_event *ev = taxis_detect_events(d);
    for (size_t k = 0; k < taxis_detect_event_count(d); k++)
        if ((ev[k].kind == TAXIS_EVENT_MERGE || ev[k].kind == TAXIS_EVENT_SPLIT) && ev[k].id == to &&
            ev[k].other == from)
            return 1;
    return 0;
}

/* What a join's flags are worked out from: the joined structure, seen
 * from the agent's anchor, and the flags still standing. */
struct join_ctx {
    const struct taxis_behaviour *b;
    const struct taxis_sim *sim;
    const struct taxis_structure *st;
    double px, py, r;
    long j;
    int from;
    struct candidate joined;
    int first;
};

/* A perceived structure other than the joined and the left one clears the
 * flags of the kinds it ranks before the joined by. */
static void clear_flags(size_t k, void *vctx)
{
    static const enum taxis_prefer kinds[4] = { TAXIS_PREFER_CLOSER, TAXIS_PREFER_YOUNGER,
                                                TAXIS_PREFER_LESS_DENSE, TAXIS_PREFER_SMALLER };
    struct join_ctx *c = vctx;
    if ((long)k == c->j || c->st[k].id == c->from) return;
    double dx, dy;
    const struct candidate o = seen_from(c->sim, c->b, c->st, k, c->px, c->py, &dx, &dy);
    if (!(o.distance <= c->r)) return;
    for (int q = 0; q < 4; q++)
        if (ranks_before(kinds[q], &o, &c->joined)) c->first &= ~(1 << q);
}

/* The join of agent i into structure index j: the structure's figures, the
 * distance from the agent's anchor to its centroid, and for each kind
 * whether no structure the agent perceived from its anchor (its previous
 * structure aside) ranks before it. */
static struct taxis_join join_of(const struct taxis_behaviour *b, const struct taxis_sim *sim, size_t i,
                                 long j, long step0)
{
    const struct taxis_structure *st = taxis_detect_structures(sim->detect);
    double dx, dy;
    struct join_ctx c = {
        .b = b,
        .sim = sim,
        .st = st,
        .px = b->anchor_x[i],
        .py = b->anchor_y[i],
        .r = perception_of(sim, i),
        .j = j,
        .from = b->prev_of[i],
        .joined = seen_from(sim, b, st, (size_t)j, b->anchor_x[i], b->anchor_y[i], &dx, &dy),
        .first = TAXIS_JOIN_CLOSEST | TAXIS_JOIN_YOUNGEST | TAXIS_JOIN_LEAST_DENSE | TAXIS_JOIN_SMALLEST,
    };
    near_structures(b, sim, c.px, c.py, c.r, clear_flags, &c);
    return (struct taxis_join){
        .step = step0 + 1,
        .agent = (int)i,
        .structure = st[j].id,
        .from_structure = b->prev_of[i],
        .structure_age = step0 - st[j].birth_step,
        .structure_members = st[j].members,
        .structure_density = c.joined.density,
        .distance = c.joined.distance,
        .first = c.first,
    };
}

static void differentiate(struct taxis_behaviour *b, const struct taxis_sim *sim);

int taxis_behaviour_after_detect(struct taxis_behaviour *b, const struct taxis_sim *sim, long step0)
{
    const size_t ns = taxis_detect_structure_count(sim->detect);
    const struct taxis_structure *st = taxis_detect_structures(sim->detect);
    const int *of = taxis_detect_structure_of(sim->detect);
    if (member_densities(b, sim) != 0 || centroid_grid(b, sim) != 0) return -1;
    b->njoins = 0;
    for (size_t i = 0; i < b->n; i++) {
        if (i % 4096 == 0 && taxis_interrupted(sim->work->interrupt)) return 1;
        if (of[i] < 0 || of[i] == b->prev_of[i]) continue;
        if (b->prev_of[i] >= 0 && renamed(sim->detect, b->prev_of[i], of[i])) continue;
        const long j = index_of(st, ns, of[i]);
        if (j < 0) continue; /* (every member's structure is listed) */
        if (taxis_grow((void **)&b->joins, &b->joins_cap, b->njoins + 1, sizeof *b->joins) != 0) return -1;
        b->joins[b->njoins++] = join_of(b, sim, i, j, step0);
    }
    /* the anchors move on: where a leg of each agent's path began -- where
     * it left its structure, or where it joined one */
    for (size_t i = 0; i < b->n; i++)
        if (of[i] < 0 && b->prev_of[i] >= 0) {
            b->anchor_x[i] = sim->x[i];
            b->anchor_y[i] = sim->y[i];
        }
    for (size_t k = 0; k < b->njoins; k++) {
        const size_t i = (size_t)b->joins[k].agent;
        b->anchor_x[i] = sim->x[i];
        b->anchor_y[i] = sim->y[i];
    }
    differentiate(b, sim);
    return 0;
}

/* Each agent's steps in its structure -- one more while it stays (a merge
 * or a split renames its structure, it stays), 1 in a structure just
 * joined, 0 free -- and with differentiation on, type 1 from the step
 * they reach differentiation.after; a type is kept for good (the agent
 * leaving its structure stays what it became). Then this step's
 * production rate of each agent. */
static void differentiate(struct taxis_behaviour *b, const struct taxis_sim *sim)
{
    const struct taxis_model *s = &sim->model;
    const int *of = taxis_detect_structure_of(sim->detect);
    for (size_t i = 0; i < b->n; i++) {
        if (of[i] < 0) b->member_steps[i] = 0;
        else if (of[i] == b->prev_of[i] || (b->prev_of[i] >= 0 && renamed(sim->detect, b->prev_of[i], of[i])))
            b->member_steps[i]++;
        else b->member_steps[i] = 1;
        if (s->differentiation && b->member_steps[i] >= s->diff_after) b->type[i] = 1;
    }
    if (s->differentiation)
        for (size_t i = 0; i < b->n; i++) b->production[i] = b->type[i] ? s->diff_production : s->production;
}

long taxis_behaviour_differentiated(const struct taxis_behaviour *b)
{
    long k = 0;
    for (size_t i = 0; i < b->n; i++) k += b->type[i];
    return k;
}

/* The structure a free agent prefers, so far, among those it perceives. */
struct prefer_ctx {
    const struct taxis_behaviour *b;
    const struct taxis_sim *sim;
    const struct taxis_structure *st;
    double px, py, r;
    struct candidate best; /* best.s NULL: none yet */
    double dx, dy;         /* the offset to best's centroid */
};

static void consider(size_t k, void *vctx)
{
    struct prefer_ctx *c = vctx;
    double dx, dy;
    const struct candidate o = seen_from(c->sim, c->b, c->st, k, c->px, c->py, &dx, &dy);
    if (!(o.distance <= c->r) || (c->best.s && !ranks_before(c->sim->model.prefer, &o, &c->best))) return;
    c->best = o;
    c->dx = dx;
    c->dy = dy;
}

int taxis_behaviour_prefer(const struct taxis_sim *sim, double *bx, double *by, void *data)
{
    const struct taxis_behaviour *b = data;
    const size_t n = sim->n;
    const struct taxis_structure *st = taxis_detect_structures(sim->detect);
    const int *of = taxis_detect_structure_of(sim->detect);
    const double speed = sim->model.prefer_speed;
    if (taxis_detect_structure_count(sim->detect) == 0) return 0;
#pragma omp parallel for schedule(static) if (n >= BEHAVIOUR_PAR_MIN)
    for (size_t i = 0; i < n; i++) {
        if (of[i] >= 0) continue; /* members are unaffected */
        struct prefer_ctx c = { b, sim, st, sim->x[i], sim->y[i], perception_of(sim, i), { NULL, 0.0, 0.0 },
                                0, 0 };
        near_structures(b, sim, c.px, c.py, c.r, consider, &c);
        if (c.best.s && c.best.distance > 0.0) {
            bx[i] += speed * c.dx / c.best.distance;
            by[i] += speed * c.dy / c.best.distance;
        }
    }
    return 0;
}
