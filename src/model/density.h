/* density: u_i = sum_j m W(|x_i - x_j|, h_i), self included, and the
 * diffusion sum sum_j m grad_i W(x_i - x_j, h_i) that A_i uses (docs/MODEL.md
 * 2), over an agent's zone. Internal to the core. */
#ifndef TAXIS_DENSITY_H
#define TAXIS_DENSITY_H

#include "isa.h"
#include "params.h"

struct taxis_zone_result;

/* k: the kernel W; kd: the diffusion kernel (TAXIS_KERNEL_SAME: W). */
typedef void (*taxis_density_fn)(enum taxis_kernel_kind k, enum taxis_kernel_kind kd, double m,
                                 const struct taxis_zone_result *z, double *u, double *gx, double *gy);

/* The sum built for the instruction set isa (the same bits for each). */
taxis_density_fn taxis_density_for(enum taxis_isa isa);

#endif
