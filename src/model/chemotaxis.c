/* chemotaxis: the chemotactic velocity of docs/MODEL.md 2,
 *   V_i = chi sum_p (s_p - s_own) vol_p grad_i W(x_i - x_p, h_i),
 * over the patch centres within h_i (s_own = 0 for signal.gradient = plain,
 * the agent's own patch's signal for difference). chemotactic_velocity_any
 * is the equation as written, for every kernel; the cubic kernel, the
 * common case, takes the flat list below, which sums the same terms in
 * four fixed lanes. Each is built for the plain, AVX2 and AVX-512
 * instruction sets (the same IEEE operations in the same order: the same
 * bits), chosen in taxis_chemotaxis_for. */
#include "chemotaxis.h"

#include <math.h>

#include "lanes.h"
#include "kernel.h"
#include "cubic.h"
#include "params.h"
#include "signal.h"
#include "util.h"

/* The cubic-kernel part of V_i is evaluated over a flat list of the zone's
 * patches: the rows of the patch box that meet the zone, each trimmed to the
 * patches within it (with a margin of up to one patch each side for
 * rounding), are laid end to end as (dx, dy, s) triples, and each block of
 * GRAD_BLOCK terms is computed in one elementwise, branch-free loop that the
 * compiler vectorises. A zone of a few patch widths (the usual case) thus
 * costs one short loop instead of one per row. Patches outside the zone and
 * r = 0 give an exact 0, as do the padding terms that round a block up to a
 * multiple of four. The terms are summed into four lanes (lane k takes the
 * terms whose place in the list is k modulo 4), so the order of every
 * addition is fixed whatever the instruction set or the thread count. */
enum { GRAD_BLOCK = 256, GRAD_TRIM = 12 };

/* The terms of a block, in list order (x and y parts), and their count. */
struct grad_terms {
    double tx[GRAD_BLOCK + 4], ty[GRAD_BLOCK + 4]; /* + a vector's overrun */
    int n;
};

struct grad_zone {
    double ih, sigma_ih, h2, hi, s_own, vol;
};

/* One patch's term of V_i: (s_p - s_own) vol grad_i W times (dx, dy),
 * branch-free (the compiler vectorises loops of it), an exact 0 outside
 * the zone or at r = 0. Every path computes its terms here. */
__attribute__((always_inline)) static inline void grad_term(const struct grad_zone *z, double dx, double dy,
                                                            double sp, double *tx, double *ty)
{
    double r2 = dx * dx + dy * dy;
    double r = sqrt(r2);
    int ok = (r2 <= z->h2) & (r <= z->hi) & (r != 0.0);
    double q = r * z->ih, u = 1.0 - q;
    double inner = taxis_cubic_inner_slope(q), outer = taxis_cubic_outer_slope(-6.0, u);
    double df = q <= 0.5 ? inner : outer;
    double rs = ok ? r : 1.0;
    double f = (sp - z->s_own) * z->vol * (df * z->sigma_ih) / rs;
    *tx = ok ? f * dx : 0.0;
    *ty = ok ? f * dy : 0.0;
}

/* The block's terms into the four lanes (lane l: the terms at l modulo 4,
 * in order), padded with exact zeros to a multiple of four -- a lane is
 * never -0.0 (it starts at +0.0), so adding +0.0 leaves it as it is; the
 * next block starts again at lane 0. */
__attribute__((always_inline)) static inline void grad_flush(struct grad_terms *t, grad_lanes *lx,
                                                             grad_lanes *ly)
{
    int n = t->n;
    for (; n & 3; n++) t->tx[n] = t->ty[n] = 0.0;
    for (int k = 0; k < n; k += 4) {
        lanes_add(lx, t->tx + k);
        lanes_add(ly, t->ty + k);
    }
    t->n = 0;
}

/* The box of patches whose centres may lie within h_i, with a margin of
 * one patch each side, so rounding here never drops one; clipped to the
 * grid between walls. */
struct patch_box {
    int ix0, ix1, iy0, iy1;
};

__attribute__((always_inline)) static inline struct patch_box zone_box(const struct taxis_signal *g,
                                                                       double xi, double yi, double hi)
{
    const double a = g->a, id = 1.0 / g->delta;
    const int P = g->P;
    int ix0 = taxis_ifloor((xi - hi + a) * id - 0.5), ix1 = taxis_ifloor((xi + hi + a) * id - 0.5) + 1;
    int iy0 = taxis_ifloor((yi - hi + a) * id - 0.5), iy1 = taxis_ifloor((yi + hi + a) * id - 0.5) + 1;
    if (!g->periodic) {
        if (ix0 < 0) ix0 = 0;
        if (iy0 < 0) iy0 = 0;
        if (ix1 > P - 1) ix1 = P - 1;
        if (iy1 > P - 1) iy1 = P - 1;
    }
    return (struct patch_box){ ix0, ix1, iy0, iy1 };
}

/* V_i / chi for any kernel, one patch at a time: the reference. */
__attribute__((always_inline)) static inline void
chemotactic_velocity_any(const struct taxis_model *s, const struct taxis_signal *g, double xi, double yi,
                         const struct grad_zone *z, struct patch_box b, double *vx, double *vy)
{
    const double a = g->a, d = g->delta, hi = z->hi, h2 = z->h2, ih = z->ih, sigma_ih = z->sigma_ih;
    const double s_own = z->s_own;
    const int P = g->P, cubic = s->kernel == TAXIS_KERNEL_CUBIC;
    const int ix0 = b.ix0, ix1 = b.ix1, iy0 = b.iy0, iy1 = b.iy1;
    double sx = 0.0, sy = 0.0, w, dw;
    for (int iy = iy0; iy <= iy1; iy++) {
        double dy = yi - (-a + (iy + 0.5) * d);
        if (dy * dy > h2) continue;
        int wy = iy;
        if (wy < 0) wy += P;
        else if (wy >= P) wy -= P;
        if (wy < 0 || wy >= P) wy = ((iy % P) + P) % P; /* zones wider than the domain */
        const double *row = g->s + (size_t)wy * P;
        for (int ix = ix0; ix <= ix1; ix++) {
            double dx = xi - (-a + (ix + 0.5) * d);
            double r2 = dx * dx + dy * dy;
            if (r2 > h2) continue;
            double r = sqrt(r2);
            if (r > hi || r == 0.0) continue;
            int wx = ix;
            if (wx < 0) wx += P;
            else if (wx >= P) wx -= P;
            if (wx < 0 || wx >= P) wx = ((ix % P) + P) % P;
            if (cubic) {
                double f0;
                taxis_cubic_shape(r * ih, &f0, &dw);
                dw *= sigma_ih;
            } else {
                taxis_kernel_eval(s->kernel, r, hi, &w, &dw);
            }
            double f = (row[wx] - s_own) * g->vol * dw / r;
            sx += f * dx;
            sy += f * dy;
        }
    }
    *vx = sx;
    *vy = sy;
}

/* V_i / chi for the cubic kernel over the flat list of the zone's patches
 * (the box no wider than the grid or a block). */
__attribute__((always_inline)) static inline void
chemotactic_velocity_cubic(const struct taxis_signal *g, double xi, double yi, const struct grad_zone *z,
                           struct patch_box b, double *vx, double *vy)
{
    const double a = g->a, d = g->delta, id = 1.0 / d;
    const int P = g->P;
    const int ix0 = b.ix0, ix1 = b.ix1, iy0 = b.iy0, iy1 = b.iy1;
    struct grad_terms t;
    t.n = 0;
    double cdx[GRAD_BLOCK + 4];
    int cw[GRAD_BLOCK + 4];
    double wrapped[GRAD_BLOCK + 4];
    for (int ix = ix0; ix <= ix1; ix++) {
        cdx[ix - ix0] = xi - (-a + ((double)ix + 0.5) * d);
        cw[ix - ix0] = ix < 0 ? ix + P : ix >= P ? ix - P : ix;
    }
    for (int k = ix1 - ix0 + 1; k < ix1 - ix0 + 5; k++) {
        cdx[k] = 0.0; /* read by a row's last vector, never summed */
        cw[k] = 0;
    }
    grad_lanes lx = { 0 }, ly = { 0 };
    int trim = ix1 - ix0 >= GRAD_TRIM;
    const int inside_x = ix0 >= 0 && ix1 < P;
    for (int iy = iy0; iy <= iy1; iy++) {
        double dy = yi - (-a + (iy + 0.5) * d);
        double dy2 = dy * dy;
        if (dy2 > z->h2) continue;
        int wy = iy < 0 ? iy + P : iy >= P ? iy - P : iy;
        const double *row = g->s + (size_t)wy * P;
        int lo = ix0, m = ix1 - ix0 + 1;
        if (trim) {
            /* a wide zone: only the row's patches within it, with a
             * margin of up to one patch each side for rounding */
            double hx = sqrt(z->h2 - dy2);
            int hi_ix = taxis_ifloor((xi + hx + a) * id - 0.5) + 1;
            lo = taxis_ifloor((xi - hx + a) * id - 0.5);
            if (lo < ix0) lo = ix0;
            if (hi_ix > ix1) hi_ix = ix1;
            m = hi_ix - lo + 1;
            if (m <= 0) continue;
        }
        if (t.n + m > GRAD_BLOCK) grad_flush(&t, &lx, &ly);
        /* the row's terms, straight to their places in the list, in
         * whole vectors of four: the up to three past the row are
         * written where the next row's or the padding will be, and the
         * inputs they read exist (cdx, cw and the signal are padded) */
        const double *rdx = cdx + (lo - ix0);
        double *restrict tx = t.tx + t.n, *restrict ty = t.ty + t.n;
        /* the row's signal as one contiguous run: the row's own where
         * the box's columns are not wrapped, else gathered */
        const double *rs = row + lo;
        if (!inside_x) {
            const int *rw = cw + (lo - ix0);
            for (int k = 0; k < m + 3; k++) wrapped[k] = row[rw[k]];
            rs = wrapped;
        }
        for (int k = 0; k < m; k += 4)
            for (int l = 0; l < 4; l++) grad_term(z, rdx[k + l], dy, rs[k + l], &tx[k + l], &ty[k + l]);
        t.n += m;
    }
    if (t.n) grad_flush(&t, &lx, &ly);
    *vx = lanes_sum(&lx);
    *vy = lanes_sum(&ly);
}

/* V_i for the agent at (xi, yi) with zone radius hi. */
__attribute__((always_inline)) static inline void chemotactic_velocity(const struct taxis_model *s,
                                                                       const struct taxis_signal *g,
                                                                       double xi, double yi, double hi,
                                                                       double *vx, double *vy)
{
    const double a = g->a, d = g->delta;
    const int P = g->P;
    const int one_patch = s->kernel == TAXIS_KERNEL_CUBIC && hi < 0.5 * d * (1.0 - 1e-6);
    const int difference = s->gradient == TAXIS_GRADIENT_DIFFERENCE;
    const size_t own = one_patch || difference ? taxis_signal_patch_of(g, xi, yi) : 0;
    const double s_own = difference ? g->s[own] : 0.0;
    const double ih = 1.0 / hi, sigma_ih = taxis_cubic_sigma(hi) * ih, h2 = hi * hi;
    const struct grad_zone z = { ih, sigma_ih, h2, hi, s_own, g->vol };
    if (one_patch) {
        /* A zone narrower than half a patch holds at most one patch centre
         * (two are a patch apart), and only that of the agent's own patch
         * can be nearer than half a patch: one term, and the sum of the
         * lanes it would sit among (adding +0.0 turns a -0.0 term into
         * +0.0 there too). The same bits as the list. */
        const int px = (int)(own % (size_t)P), py = (int)(own / (size_t)P);
        double tx, ty;
        grad_term(&z, xi - (-a + ((double)px + 0.5) * d), yi - (-a + (py + 0.5) * d), g->s[own], &tx, &ty);
        *vx = s->sensitivity * ((tx + 0.0) + 0.0);
        *vy = s->sensitivity * ((ty + 0.0) + 0.0);
        return;
    }
    const struct patch_box b = zone_box(g, xi, yi, hi);
    double sx, sy;
    if (s->kernel == TAXIS_KERNEL_CUBIC && b.ix1 - b.ix0 < P && b.ix1 - b.ix0 < GRAD_BLOCK)
        chemotactic_velocity_cubic(g, xi, yi, &z, b, &sx, &sy);
    else chemotactic_velocity_any(s, g, xi, yi, &z, b, &sx, &sy);
    *vx = s->sensitivity * sx;
    *vy = s->sensitivity * sy;
}

/* The agents [i0, i1), built once per instruction set below. */
__attribute__((always_inline)) static inline void
chemotaxis_range(const struct taxis_model *s, const struct taxis_signal *g, size_t i0, size_t i1,
                 const double *x, const double *y, const double *h, double *vx, double *vy)
{
    for (size_t i = i0; i < i1; i++) chemotactic_velocity(s, g, x[i], y[i], h[i], &vx[i], &vy[i]);
}

static void chemotaxis_plain(const struct taxis_model *s, const struct taxis_signal *g, size_t i0, size_t i1,
                             const double *x, const double *y, const double *h, double *vx, double *vy)
{
    chemotaxis_range(s, g, i0, i1, x, y, h, vx, vy);
}

#if TAXIS_X86
__attribute__((target("avx2"))) static void chemotaxis_avx2(const struct taxis_model *s,
                                                            const struct taxis_signal *g, size_t i0,
                                                            size_t i1, const double *x, const double *y,
                                                            const double *h, double *vx, double *vy)
{
    chemotaxis_range(s, g, i0, i1, x, y, h, vx, vy);
}

__attribute__((target("arch=x86-64-v4"))) static void
chemotaxis_avx512(const struct taxis_model *s, const struct taxis_signal *g, size_t i0, size_t i1,
                  const double *x, const double *y, const double *h, double *vx, double *vy)
{
    chemotaxis_range(s, g, i0, i1, x, y, h, vx, vy);
}
#endif

taxis_chemotaxis_fn taxis_chemotaxis_for(enum taxis_isa isa)
{
    static const taxis_chemotaxis_fn by_isa[TAXIS_ISA_COUNT] = {
        [TAXIS_ISA_PLAIN] = chemotaxis_plain,
#if TAXIS_X86
        [TAXIS_ISA_AVX2] = chemotaxis_avx2,
        [TAXIS_ISA_AVX512] = chemotaxis_avx512,
#else
        [TAXIS_ISA_AVX2] = chemotaxis_plain,
        [TAXIS_ISA_AVX512] = chemotaxis_plain,
#endif
    };
    return by_isa[isa];
}
