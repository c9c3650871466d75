/* kernel: SPH smoothing kernels W(r, h) with compact support radius h
 * (docs/MODEL.md section 2), each normalised so that the integral over the plane is 1. */
#ifndef TAXIS_KERNEL_H
#define TAXIS_KERNEL_H

/* The kernels, by agents.kernel's names. */
enum taxis_kernel_kind {
    TAXIS_KERNEL_CUBIC = 0,
    TAXIS_KERNEL_WENDLAND,
    TAXIS_KERNEL_GAUSSIAN,
    TAXIS_KERNEL_SPIKY,
    TAXIS_KERNEL_SAME /* agents.diffusion_kernel only: = agents.kernel */
};

/* W(r, h) of kernel k (cubic, wendland, gaussian, spiky; any other value,
 * TAXIS_KERNEL_SAME among them, is the cubic) for a distance r >= 0 and a
 * support radius h > 0; 0 for r > h. Pure functions: no state, no errors. */
double taxis_kernel_w(enum taxis_kernel_kind k, double r, double h);
/* dW/dr (r, h); the gradient with respect to x_i of W(|x_i - x_j|, h) is
 * dW/dr * (x_i - x_j) / r, and 0 at r = 0. */
double taxis_kernel_dwdr(enum taxis_kernel_kind k, double r, double h);
/* Both at once, into *w and *dwdr. */
void taxis_kernel_eval(enum taxis_kernel_kind k, double r, double h, double *w, double *dwdr);
/* The kernel's name as a scene spells it (agents.kernel): a static string. */
const char *taxis_kernel_name(enum taxis_kernel_kind k);

#endif
