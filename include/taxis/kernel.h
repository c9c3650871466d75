/* kernel: SPH smoothing kernels W(r, h) with compact support radius h
 * (docs/MODEL.md section 2), each normalised so that the integral over the plane is 1. */
#ifndef TAXIS_KERNEL_H
#define TAXIS_KERNEL_H

#include "taxis/scene.h"

/* W(r, h) for the chosen kernel; 0 for r > h. */
double taxis_kernel_w(enum taxis_kernel_kind k, double r, double h);
/* dW/dr (r, h); the gradient with respect to x_i of W(|x_i - x_j|, h) is
 * dW/dr * (x_i - x_j) / r, and 0 at r = 0. */
double taxis_kernel_dwdr(enum taxis_kernel_kind k, double r, double h);
/* Both at once (the hot loops need both). */
void taxis_kernel_eval(enum taxis_kernel_kind k, double r, double h, double *w, double *dwdr);
const char *taxis_kernel_name(enum taxis_kernel_kind k);

/* The cubic spline's shape in q = r/h without its factor sigma = 40/(7 pi h^2):
 * W = sigma f(q), dW/dr = sigma f'(q) / h. For the hot loops, which hoist
 * sigma and 1/h out of the sum over neighbours. */
static inline void taxis_cubic_shape(double q, double *f, double *df)
{
    if (q <= 0.5) {
        *f = 1.0 - 6.0 * q * q + 6.0 * q * q * q;
        *df = -12.0 * q + 18.0 * q * q;
    } else if (q <= 1.0) {
        double t = 1.0 - q;
        *f = 2.0 * t * t * t;
        *df = -6.0 * t * t;
    } else {
        *f = 0.0;
        *df = 0.0;
    }
}

#endif
