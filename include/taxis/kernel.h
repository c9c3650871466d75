/* kernel: SPH smoothing kernels W(r, h) with compact support radius h
 * (MODEL.md section 2), each normalised so that the integral over the plane is 1. */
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

#endif
