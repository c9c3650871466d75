/* kernel: the SPH kernels of docs/MODEL.md section 2. h is the support radius
 * (not half of it), q = r / h. */
#include "kernel.h"

#include <math.h>

#include "cubic.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Truncated Gaussian: exp(-(r/s)^2) with s = h/3, renormalised over the disc
 * of radius h so that it still integrates to exactly 1. */
static const double gauss_q = 3.0;

/* Cubic spline, docs/MODEL.md section 2 (its pieces in kernel.h):
 * W = 40/(7 pi h^2) {1 - 6q^2 + 6q^3 (q <= 1/2); 2(1-q)^3 (q <= 1); 0}. */
static void cubic(double r, double h, double *w, double *dwdr)
{
    double q = r / h;
    double sigma = taxis_cubic_sigma(h);
    if (q <= 0.5) {
        *w = sigma * taxis_cubic_inner(q);
        *dwdr = sigma * taxis_cubic_inner_slope(q) / h;
    } else if (q <= 1.0) {
        double t = 1.0 - q;
        *w = taxis_cubic_outer(sigma * 2.0, t);
        *dwdr = taxis_cubic_outer_slope(-sigma * 6.0, t) / h;
    } else {
        *w = 0.0;
        *dwdr = 0.0;
    }
}

/* Wendland C2 in 2D: W = 7/(pi h^2) (1-q)^4 (1+4q), q <= 1. */
static void wendland(double r, double h, double *w, double *dwdr)
{
    double q = r / h;
    if (q > 1.0) {
        *w = 0.0;
        *dwdr = 0.0;
        return;
    }
    double sigma = 7.0 / (M_PI * h * h);
    double t = 1.0 - q;
    double t3 = t * t * t;
    *w = sigma * t3 * t * (1.0 + 4.0 * q);
    *dwdr = sigma * (-20.0 * q * t3) / h;
}

/* Spiky kernel (Desbrun & Cani 1996) in 2D: W = 10/(pi h^2) (1-q)^3, q <= 1.
 * Its gradient -30/(pi h^3) (1-q)^2 does not vanish at r = 0, so agents
 * that come close keep repelling instead of pairing up. */
static void spiky(double r, double h, double *w, double *dwdr)
{
    double q = r / h;
    if (q > 1.0) {
        *w = 0.0;
        *dwdr = 0.0;
        return;
    }
    double t = 1.0 - q;
    *w = 10.0 / (M_PI * h * h) * t * t * t;
    *dwdr = -30.0 / (M_PI * h * h * h) * t * t;
}

static void gaussian(double r, double h, double *w, double *dwdr)
{
    if (r > h) {
        *w = 0.0;
        *dwdr = 0.0;
        return;
    }
    double s = h / gauss_q;
    double norm = 1.0 / (M_PI * s * s * (1.0 - exp(-gauss_q * gauss_q)));
    double e = norm * exp(-(r * r) / (s * s));
    *w = e;
    *dwdr = -2.0 * r / (s * s) * e;
}

void taxis_kernel_eval(enum taxis_kernel_kind k, double r, double h, double *w, double *dwdr)
{
    switch (k) {
    case TAXIS_KERNEL_WENDLAND: wendland(r, h, w, dwdr); break;
    case TAXIS_KERNEL_GAUSSIAN: gaussian(r, h, w, dwdr); break;
    case TAXIS_KERNEL_SPIKY: spiky(r, h, w, dwdr); break;
    case TAXIS_KERNEL_CUBIC:
    default: cubic(r, h, w, dwdr); break;
    }
}

double taxis_kernel_w(enum taxis_kernel_kind k, double r, double h)
{
    double w, d;
    taxis_kernel_eval(k, r, h, &w, &d);
    return w;
}

double taxis_kernel_dwdr(enum taxis_kernel_kind k, double r, double h)
{
    double w, d;
    taxis_kernel_eval(k, r, h, &w, &d);
    return d;
}

const char *taxis_kernel_name(enum taxis_kernel_kind k)
{
    switch (k) {
    case TAXIS_KERNEL_WENDLAND: return "wendland";
    case TAXIS_KERNEL_GAUSSIAN: return "gaussian";
    case TAXIS_KERNEL_SPIKY: return "spiky";
    case TAXIS_KERNEL_SAME: return "same";
    default: return "cubic";
    }
}
