/* chemotaxis: the chemotactic velocity V_i of docs/MODEL.md 2 (phase 6 of
 * the step), for a range of agents. Internal to the core. */
#ifndef TAXIS_CHEMOTAXIS_H
#define TAXIS_CHEMOTAXIS_H

#include <stddef.h>

#include "isa.h"

struct taxis_model;
struct taxis_signal;

/* V_i for the agents [i0, i1): positions x, y, zone radii h; into vx, vy. */
typedef void (*taxis_chemotaxis_fn)(const struct taxis_model *s, const struct taxis_signal *g, size_t i0,
                                    size_t i1, const double *x, const double *y, const double *h, double *vx,
                                    double *vy);

/* The loop built for the instruction set isa (the same bits for each). */
taxis_chemotaxis_fn taxis_chemotaxis_for(enum taxis_isa isa);

#endif
