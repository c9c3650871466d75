/* density: the density u_i and the diffusion sum of docs/MODEL.md 2 (phase
 * 1 of the step, for each agent as its zone is found). The cubic kernel,
 * the common case, sums its terms in four fixed lanes; the other kernels
 * one by one, as the equation reads. Built for the plain, AVX2 and AVX-512
 * instruction sets (the same IEEE operations in the same order: the same
 * bits), chosen in taxis_density_for. */
#include "density.h"

#include <math.h>

#include "lanes.h"
#include "kernel.h"
#include "cubic.h"
#include "neighbours.h"

/* The cubic-kernel sums of density_and_gradient_sum (the hot path), with
 * sigma and 1/h hoisted out. The terms of a block of neighbours are computed
 * first, branch-free (both pieces of the kernel, then a select: the
 * compiler vectorises, and a branch on q <= 1/2 would mispredict on random
 * distances), with the pieces of taxis_cubic_shape (cubic.h); they are then
 * summed into four lanes in a fixed order (so the last bits differ from
 * the plain loop's one-by-one sum, but not between runs or thread counts).
 * A neighbour at r = 0 has no gradient term: -0.0, the exact identity of
 * addition, stands in for it. */
__attribute__((always_inline)) static inline void
cubic_density_and_gradient_sum(double m, const struct taxis_zone_result *z, double *u, double *gx, double *gy)
{
    enum { BLOCK = 64 };
    const double ih = 1.0 / z->h, sigma = taxis_cubic_sigma(z->h);
    grad_lanes lu = { 0 }, lx = { 0 }, ly = { 0 };
    double tf[BLOCK], tx[BLOCK], ty[BLOCK];
    for (size_t c0 = 0; c0 < z->count; c0 += BLOCK) {
        const size_t nb = z->count - c0 < BLOCK ? z->count - c0 : BLOCK;
        const double *restrict r = z->r + c0, *restrict dx = z->dx + c0, *restrict dy = z->dy + c0;
        for (size_t c = 0; c < nb; c++) {
            const double q = r[c] * ih, t = 1.0 - q;
            const double f_in = taxis_cubic_inner(q), d_in = taxis_cubic_inner_slope(q);
            const double f_out = taxis_cubic_outer(2.0, t), d_out = taxis_cubic_outer_slope(-6.0, t);
            const double f = q <= 0.5 ? f_in : q <= 1.0 ? f_out : 0.0;
            const double df = q <= 0.5 ? d_in : q <= 1.0 ? d_out : 0.0;
            const double g = df / r[c];
            tf[c] = f;
            tx[c] = r[c] > 0.0 ? g * dx[c] : -0.0;
            ty[c] = r[c] > 0.0 ? g * dy[c] : -0.0;
        }
        /* four lanes (lane k: the terms at k modulo 4), so that the
         * additions do not wait on each other; the order stays fixed. The
         * block is padded to whole vectors with +0.0, which leaves a lane
         * as it is (a lane starts at +0.0, so it is never -0.0) */
        size_t n4 = (nb + 3) & ~(size_t)3;
        for (size_t c = nb; c < n4; c++) tf[c] = tx[c] = ty[c] = 0.0;
        for (size_t c = 0; c < n4; c += 4) {
            lanes_add(&lu, tf + c);
            lanes_add(&lx, tx + c);
            lanes_add(&ly, ty + c);
        }
    }
    double su = 1.0 + lanes_sum(&lu);
    double sx = lanes_sum(&lx), sy = lanes_sum(&ly);
    *u = m * sigma * su;
    *gx = m * sigma * ih * sx;
    *gy = m * sigma * ih * sy;
}

/* Density u_i = sum_j m W(|x_i - x_j|, h_i), self included (docs/MODEL.md 2), and
 * the diffusion sum sum_j m grad_i W(x_i - x_j, h_i) used by A_i. */
__attribute__((always_inline)) static inline void
density_and_gradient_sum(enum taxis_kernel_kind k, enum taxis_kernel_kind kd, double m,
                         const struct taxis_zone_result *z, double *u, double *gx, double *gy)
{
    if (kd != k && kd != TAXIS_KERNEL_SAME) {
        /* density with W, the diffusion gradient with another kernel */
        double w, dw, su = 0.0, sx = 0.0, sy = 0.0;
        taxis_kernel_eval(k, 0.0, z->h, &w, &dw);
        su = m * w;
        for (size_t c = 0; c < z->count; c++) {
            taxis_kernel_eval(k, z->r[c], z->h, &w, &dw);
            su += m * w;
            if (z->r[c] > 0.0) {
                taxis_kernel_eval(kd, z->r[c], z->h, &w, &dw);
                double f = m * dw / z->r[c];
                sx += f * z->dx[c];
                sy += f * z->dy[c];
            }
        }
        *u = su;
        *gx = sx;
        *gy = sy;
        return;
    }
    if (k == TAXIS_KERNEL_CUBIC) {
        cubic_density_and_gradient_sum(m, z, u, gx, gy);
        return;
    }
    double w, dw;
    taxis_kernel_eval(k, 0.0, z->h, &w, &dw);
    double su = m * w, sx = 0.0, sy = 0.0;
    for (size_t c = 0; c < z->count; c++) {
        taxis_kernel_eval(k, z->r[c], z->h, &w, &dw);
        su += m * w;
        if (z->r[c] > 0.0) {
            double f = m * dw / z->r[c];
            sx += f * z->dx[c];
            sy += f * z->dy[c];
        }
    }
    *u = su;
    *gx = sx;
    *gy = sy;
}

static void density_plain(enum taxis_kernel_kind k, enum taxis_kernel_kind kd, double m,
                          const struct taxis_zone_result *z, double *u, double *gx, double *gy)
{
    density_and_gradient_sum(k, kd, m, z, u, gx, gy);
}

#if TAXIS_X86
__attribute__((target("avx2"))) static void density_avx2(enum taxis_kernel_kind k, enum taxis_kernel_kind kd,
                                                         double m, const struct taxis_zone_result *z,
                                                         double *u, double *gx, double *gy)
{
    density_and_gradient_sum(k, kd, m, z, u, gx, gy);
}

__attribute__((target("arch=x86-64-v4"))) static void density_avx512(enum taxis_kernel_kind k,
                                                                     enum taxis_kernel_kind kd, double m,
                                                                     const struct taxis_zone_result *z,
                                                                     double *u, double *gx, double *gy)
{
    density_and_gradient_sum(k, kd, m, z, u, gx, gy);
}
#endif

taxis_density_fn taxis_density_for(enum taxis_isa isa)
{
    static const taxis_density_fn by_isa[TAXIS_ISA_COUNT] = {
        [TAXIS_ISA_PLAIN] = density_plain,
#if TAXIS_X86
        [TAXIS_ISA_AVX2] = density_avx2,
        [TAXIS_ISA_AVX512] = density_avx512,
#else
        [TAXIS_ISA_AVX2] = density_plain,
        [TAXIS_ISA_AVX512] = density_plain,
#endif
    };
    return by_isa[isa];
}
