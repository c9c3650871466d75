/* signal: the P x P grid of patches holding the gathering signal s_p and
 * its two discretisations, netlogo and pde (docs/MODEL.md section 3).
 * The core's own (not installed): a program reads the grid through
 * taxis_sim_signal (taxis/sim.h). */
#ifndef TAXIS_SIGNAL_H
#define TAXIS_SIGNAL_H

#include <stddef.h>

/* Doubles past the P*P patches that may be read (and are ignored). */
#define TAXIS_SIGNAL_PAD 4

struct taxis_signal {
    int P;        /* patches per side */
    double a;     /* domain half width */
    double delta; /* patch size 2a/P */
    double vol;   /* patch area delta^2 */
    int periodic; /* 1: the grid wraps; 0: zero-flux walls */
    /* P*P, index iy*P + ix, iy = 0 at y = -a, then TAXIS_SIGNAL_PAD readable doubles */
    double *s;
    double *tmp; /* scratch of the same size */
    size_t *own; /* scratch of the deposits: each agent's patch */
    size_t own_cap;
    /* each agent's production rate in place of the alpha the produce
     * functions take (differentiation); NULL: alpha for every agent */
    const double *alpha_each;
};

struct taxis_signal *taxis_signal_create(int P, double half_width, int periodic);
void taxis_signal_free(struct taxis_signal *g);

/* Index of the patch holding (x, y). */
size_t taxis_signal_patch_of(const struct taxis_signal *g, double x, double y);

/* netlogo production, agent reading (signal.deposit = agent): each agent
 * adds alpha u_i to its patch. The agents' patches are found on the OpenMP
 * threads, the deposits then made in the agents' order (the same bits for
 * any thread count). */
void taxis_signal_produce_netlogo(struct taxis_signal *g, size_t n, const double *x, const double *y,
                                  const double *u, double alpha);
/* netlogo production, per-patch reading (signal.deposit = patch): each
 * patch holding agents adds alpha max{u_i : i on p} once, however many
 * agents it holds. Bit-identical for any thread count. */
void taxis_signal_produce_netlogo_patch(struct taxis_signal *g, size_t n, const double *x, const double *y,
                                        const double *u, double alpha);
/* pde production: s_p += dt alpha ubar_p, ubar_p = (mass on p) / vol_p. */
void taxis_signal_produce_pde(struct taxis_signal *g, size_t n, const double *x, const double *y, double mass,
                              double alpha, double dt);
/* NetLogo's `diffuse s Ds`: keep (1 - Ds), give Ds/8 to each of the 8
 * neighbours; at a wall the share that would leave stays. */
void taxis_signal_diffuse_netlogo(struct taxis_signal *g, double Ds);
/* k explicit sub-steps of dt/k of ds/dt = Ds Laplacian(s), 5-point stencil. */
void taxis_signal_diffuse_pde(struct taxis_signal *g, double Ds, double dt, int k);
/* Smallest k >= 1 with (dt/k) Ds / delta^2 <= 1/4. */
int taxis_signal_pde_substeps(double Ds, double dt, double delta);
/* The most sub-steps a step may take (a scene that needs more is refused:
 * signal.diffusivity): past it the run would crawl, not diffuse better. */
#define TAXIS_PDE_MAX_SUBSTEPS 10000
/* s <- factor s (evaporation: 1 - beta, or 1 - beta dt). */
void taxis_signal_evaporate(struct taxis_signal *g, double factor);
/* Sum of s_p (netlogo quantity) in a fixed order. */
double taxis_signal_total(const struct taxis_signal *g);

#endif
