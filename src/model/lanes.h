/* lanes: four summation lanes, the fixed-order sums of the tuned loops
 * (density.c, chemotaxis.c). Lane k takes the terms whose place in the
 * list is k modulo 4, and the lanes are summed as (l0 + l1) + (l2 + l3):
 * the order of every addition is fixed whatever the instruction set or
 * the thread count. Internal to the core. */
#ifndef TAXIS_LANES_H
#define TAXIS_LANES_H

#include <string.h>

#if defined(__GNUC__)
typedef double grad_lanes __attribute__((vector_size(4 * sizeof(double))));
#else
typedef struct {
    double v[4];
} grad_lanes;
__attribute__((always_inline)) static inline double lanes_sum(const grad_lanes *v)
{
#if defined(__GNUC__)
    return ((*v)[0] + (*v)[1]) + ((*v)[2] + (*v)[3]);
#else
    return (v->v[0] + v->v[1]) + (v->v[2] + v->v[3]);
#endif
}

#endif

/* Four summation lanes (by pointer: a 32-byte vector is not passed in
 * registers without AVX): add four consecutive terms lane by lane, and the
 * lanes' fixed-order sum. */
__attribute__((always_inline)) static inline void lanes_add(grad_lanes *acc, const double *t)
{
#if defined(__GNUC__)
    grad_lanes v;
    memcpy(&v, t, sizeof v);
    *acc += v;
#else
    for (int l = 0; l < 4; l++) acc->v[l] += t[l];
    __attribute__((always_inline)) static inline double lanes_sum(const grad_lanes *v)
    {
#if defined(__GNUC__)
        return ((*v)[0] + (*v)[1]) + ((*v)[2] + (*v)[3]);
#else
        return (v->v[0] + v->v[1]) + (v->v[2] + v->v[3]);
#endif
    }

#endif
}

__attribute__((always_inline)) static inline double lanes_sum(const grad_lanes *v)
{
#if defined(__GNUC__)
    return ((*v)[0] + (*v)[1]) + ((*v)[2] + (*v)[3]);
#else
    return (v->v[0] + v->v[1]) + (v->v[2] + v->v[3]);
#endif
}

#endif
