/* signal: the patch grid and its schemes (docs/MODEL.md section 3). Row
 * iy = 0 is the bottom of the domain (y = -a); deposits are made in the
 * agents' order, or as a per-patch maximum (their patches found on the
 * threads), so the result is bit-identical for any thread count; stencils
 * are parallel over rows. */
#include "signal.h"

#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "util.h"

struct taxis_signal *taxis_signal_create(int P, double half_width, int periodic)
{
    struct taxis_signal *g = calloc(1, sizeof *g);
    if (!g) return NULL;
    g->P = P;
    g->a = half_width;
    g->delta = 2.0 * half_width / P;
    g->vol = g->delta * g->delta;
    g->periodic = periodic;
    size_t np = (size_t)P * (size_t)P;
    /* (padded: the chemotactic velocity reads rows in whole vectors) */
    g->s = calloc(np + TAXIS_SIGNAL_PAD, sizeof *g->s);
    g->tmp = calloc(np + TAXIS_SIGNAL_PAD, sizeof *g->tmp);
    if (!g->s || !g->tmp) {
        taxis_signal_free(g);
        return NULL;
    }
    return g;
}

void taxis_signal_free(struct taxis_signal *g)
{
    if (!g) return;
    free(g->s);
    free(g->tmp);
    free(g->own);
    free(g);
}

static int coord(const struct taxis_signal *g, double v)
{
    int i = (int)floor((v + g->a) / g->delta);
    if (i < 0) i = 0;
    if (i >= g->P) i = g->P - 1;
    return i;
}

size_t taxis_signal_patch_of(const struct taxis_signal *g, double x, double y)
{
    return (size_t)coord(g, y) * (size_t)g->P + (size_t)coord(g, x);
}

/* Each agent's patch into g->own, on the threads (n >= 2048: below that a
 * fork costs more than it saves). NULL, out of memory: patch() then finds
 * them one by one. */
static const size_t *agents_patches(struct taxis_signal *g, size_t n, const double *x, const double *y)
{
    if (n > g->own_cap) {
        size_t *o = taxis_realloc2(g->own, n, sizeof *o);
        if (!o) return NULL;
        g->own = o;
        g->own_cap = n;
    }
    size_t *own = g->own;
#pragma omp parallel for schedule(static) if (n >= 2048)
    for (size_t i = 0; i < n; i++) own[i] = taxis_signal_patch_of(g, x[i], y[i]);
    return own;
}

/* Agent i's patch: from agents_patches' list, or found now without one. */
static inline size_t patch(const struct taxis_signal *g, const size_t *own, size_t i, const double *x,
                           const double *y)
{
    return own ? own[i] : taxis_signal_patch_of(g, x[i], y[i]);
}

void taxis_signal_produce_netlogo(struct taxis_signal *g, size_t n, const double *x, const double *y,
                                  const double *u, double alpha)
{
    const size_t *own = agents_patches(g, n, x, y);
    const double *each = g->alpha_each;
    for (size_t i = 0; i < n; i++) g->s[patch(g, own, i, x, y)] += (each ? each[i] : alpha) * u[i];
}

/* Per-patch reading (signal.deposit = patch): t_p = max u_i over the agents
 * on p, then s_p += alpha t_p. Every u_i > 0 (an agent's own W(0, h_i)
 * counts), so t_p = 0 marks an empty patch, which gains exactly 0. The max
 * does not depend on the agents' order, the patch loop is one write a
 * patch: the same bits for any thread count. */
void taxis_signal_produce_netlogo_patch(struct taxis_signal *g, size_t n, const double *x, const double *y,
                                        const double *u, double alpha)
{
    const size_t np = (size_t)g->P * (size_t)g->P;
    double *top = g->tmp; /* t_p; tmp is free between the phases */
    memset(top, 0, np * sizeof *top);
    const size_t *own = agents_patches(g, n, x, y);
    const double *each = g->alpha_each;
    /* with a rate each, t_p = max alpha_i u_i and the patch gains t_p */
    for (size_t i = 0; i < n; i++) {
        size_t p = patch(g, own, i, x, y);
        const double v = each ? each[i] * u[i] : u[i];
        if (v > top[p]) top[p] = v;
    }
    double *s = g->s;
#pragma omp parallel for schedule(static) if (np >= 8192)
    for (size_t p = 0; p < np; p++) s[p] += each ? top[p] : alpha * top[p];
}

void taxis_signal_produce_pde(struct taxis_signal *g, size_t n, const double *x, const double *y, double mass,
                              double alpha, double dt)
{
    size_t np = (size_t)g->P * (size_t)g->P;
    memset(g->tmp, 0, np * sizeof *g->tmp);
    const size_t *own = agents_patches(g, n, x, y);
    const double *each = g->alpha_each;
    /* with a rate each, the patch's mass is weighed by its agents' rates */
    for (size_t i = 0; i < n; i++) g->tmp[patch(g, own, i, x, y)] += each ? mass * each[i] : mass;
    double f = each ? dt / g->vol : dt * alpha / g->vol;
    for (size_t p = 0; p < np; p++) g->s[p] += f * g->tmp[p];
}

static void swap(struct taxis_signal *g)
{
    double *t = g->s;
    g->s = g->tmp;
    g->tmp = t;
}

/* Patch (ix, iy) of the netlogo scheme: its eight neighbours' shares
 * gathered in a fixed order, and the shares that would leave a walled
 * domain kept. */
static double netlogo_patch(const struct taxis_signal *g, const double *s, int ix, int iy, double Ds,
                            double share)
{
    const int P = g->P;
    double gathered = 0.0;
    int kept_shares = 0; /* shares that would leave the domain */
    for (int dy = -1; dy <= 1; dy++) {
        for (int dx = -1; dx <= 1; dx++) {
            if (!dx && !dy) continue;
            int jx = ix + dx, jy = iy + dy;
            if (jx < 0 || jx >= P || jy < 0 || jy >= P) {
                if (!g->periodic) {
                    kept_shares++;
                    continue;
                }
                jx = (jx + P) % P;
                jy = (jy + P) % P;
            }
            gathered += s[(size_t)jy * P + jx];
        }
    }
    double own = s[(size_t)iy * P + ix];
    return own * (1.0 - Ds) + own * share * kept_shares + share * gathered;
}

void taxis_signal_diffuse_netlogo(struct taxis_signal *g, double Ds)
{
    const int P = g->P;
    const double *s = g->s;
    double *out = g->tmp;
    const double share = Ds / 8.0;
/* (on the threads from 8192 patches, where the work outweighs a fork) */
#pragma omp parallel for schedule(static) if ((size_t)P * P >= 8192)
    for (int iy = 0; iy < P; iy++) {
        const int rows = g->periodic || (iy > 0 && iy < P - 1);
        if (!rows || P < 3) {
            for (int ix = 0; ix < P; ix++) out[(size_t)iy * P + ix] = netlogo_patch(g, s, ix, iy, Ds, share);
            continue;
        }
        /* a row with both neighbour rows (wrapped when periodic): its inner
         * patches in one loop the compiler vectorises -- netlogo_patch's
         * additions in its order, no share kept (kept_shares = 0) */
        const double *dn = s + (size_t)(iy > 0 ? iy - 1 : P - 1) * P;
        const double *md = s + (size_t)iy * P;
        const double *up = s + (size_t)(iy < P - 1 ? iy + 1 : 0) * P;
        double *o = out + (size_t)iy * P;
        const int kept = 0;
        o[0] = netlogo_patch(g, s, 0, iy, Ds, share);
        for (int ix = 1; ix < P - 1; ix++) {
            double gathered = 0.0;
            gathered += dn[ix - 1];
            gathered += dn[ix];
            gathered += dn[ix + 1];
            gathered += md[ix - 1];
            gathered += md[ix + 1];
            gathered += up[ix - 1];
            gathered += up[ix];
            gathered += up[ix + 1];
            const double own = md[ix];
            o[ix] = own * (1.0 - Ds) + own * share * kept + share * gathered;
        }
        o[P - 1] = netlogo_patch(g, s, P - 1, iy, Ds, share);
    }
    swap(g);
}

/* The one rule for the run and for `taxis info`. The ceiling of 4 dt Ds / Δ²
 * is the answer in exact arithmetic; the two loops then test the ratio as
 * the sub-step computes it, (dt/k) Ds / Δ², so that its rounding decides
 * (dt = 1e-3, Ds = 0.2, Δ = 0.01 gives exactly 1/4 at k = 8). A ratio not
 * positive or not a number takes 1; a count past TAXIS_PDE_MAX_SUBSTEPS is
 * returned as it is (saturated at INT_MAX) for the scene's check to name. */
int taxis_signal_pde_substeps(double Ds, double dt, double delta)
{
    const double r = dt * Ds / (delta * delta);
    if (!(r > 0.0) || !isfinite(r)) return 1;
    double k = ceil(r / 0.25);
    /* past the cap the count is only reported (the scene refuses it):
     * saturated, and no stepping by one through a huge double */
    if (!(k <= TAXIS_PDE_MAX_SUBSTEPS)) return k > INT_MAX ? INT_MAX : (int)k;
    while (k > 1 && (dt / (k - 1)) * Ds / (delta * delta) <= 0.25) k--;
    while ((dt / k) * Ds / (delta * delta) > 0.25) k++;
    return k < 1 ? 1 : (int)k;
}

void taxis_signal_diffuse_pde(struct taxis_signal *g, double Ds, double dt, int k)
{
    const int P = g->P;
    const double c = (dt / k) * Ds / (g->delta * g->delta);
    for (int sub = 0; sub < k; sub++) {
        const double *s = g->s;
        double *out = g->tmp;
#pragma omp parallel for schedule(static) if ((size_t)P * P >= 65536)
        for (int iy = 0; iy < P; iy++) {
            for (int ix = 0; ix < P; ix++) {
                double own = s[(size_t)iy * P + ix];
                int xs[2] = { ix - 1, ix + 1 }, ys[2] = { iy - 1, iy + 1 };
                double sum = 0.0;
                /* zero flux at a wall: the missing neighbour mirrors the patch */
                for (int t = 0; t < 2; t++) {
                    int jx = xs[t];
                    if (jx < 0 || jx >= P) {
                        if (g->periodic) jx = (jx + P) % P;
                        else jx = ix;
                    }
                    sum += s[(size_t)iy * P + jx];
                }
                for (int t = 0; t < 2; t++) {
                    int jy = ys[t];
                    if (jy < 0 || jy >= P) {
                        if (g->periodic) jy = (jy + P) % P;
                        else jy = iy;
                    }
                    sum += s[(size_t)jy * P + ix];
                }
                out[(size_t)iy * P + ix] = own + c * (sum - 4.0 * own);
            }
        }
        swap(g);
    }
}

void taxis_signal_evaporate(struct taxis_signal *g, double factor)
{
    size_t np = (size_t)g->P * (size_t)g->P;
    for (size_t p = 0; p < np; p++) g->s[p] *= factor;
}

double taxis_signal_total(const struct taxis_signal *g)
{
    size_t np = (size_t)g->P * (size_t)g->P;
    double t = 0.0;
    for (size_t p = 0; p < np; p++) t += g->s[p];
    return t;
}
