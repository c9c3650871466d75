/* cubic: the pieces of the cubic spline kernel, inline for the hot loops
 * of the core (kernel.c, density.c, chemotaxis.c); taxis/kernel.h
 * evaluates every kernel for everyone else. */
#ifndef TAXIS_CUBIC_H
#define TAXIS_CUBIC_H

/* The cubic spline of docs/MODEL.md 2, written once for every loop that
 * evaluates it: W = sigma f(q) and dW/dr = sigma f'(q) / h, q = r / h,
 * sigma = 40 / (7 pi h^2), and
 *   f = 1 - 6 q^2 + 6 q^3,   f' = -12 q + 18 q^2   (q <= 1/2),
 *   f = 2 t^3,               f' = -6 t^2           (1/2 < q <= 1, t = 1 - q).
 * The outer pieces are c t^3 and c t^2 with the factor c (2 and -6, or
 * sigma times them) taken first: the order in which every caller
 * multiplies, so that each gets its own bits. */
static inline double taxis_cubic_sigma(double h) { return 40.0 / (7.0 * 3.14159265358979323846 * h * h); }
static inline double taxis_cubic_inner(double q) { return 1.0 - 6.0 * q * q + 6.0 * q * q * q; }
static inline double taxis_cubic_inner_slope(double q) { return -12.0 * q + 18.0 * q * q; }
static inline double taxis_cubic_outer(double c, double t) { return c * t * t * t; }
static inline double taxis_cubic_outer_slope(double c, double t) { return c * t * t; }

/* f(q) and f'(q), for the loops that hoist sigma and 1/h out of the sum
 * over neighbours. */
static inline void taxis_cubic_shape(double q, double *f, double *df)
{
    if (q <= 0.5) {
        *f = taxis_cubic_inner(q);
        *df = taxis_cubic_inner_slope(q);
    } else if (q <= 1.0) {
        *f = taxis_cubic_outer(2.0, 1.0 - q);
        *df = taxis_cubic_outer_slope(-6.0, 1.0 - q);
    } else {
        *f = 0.0;
        *df = 0.0;
    }
}

#endif
