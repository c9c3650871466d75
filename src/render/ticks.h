/* ticks: where the axis and colour-bar labels go, for the frames'
 * overlays and the figures alike. */
#ifndef TAXIS_TICKS_H
#define TAXIS_TICKS_H

/* Ticks at k * step in [lo, hi], step a 1, 2 or 5 times a power of ten
 * near (hi - lo) / target and at least min_step (0: no bound). A range
 * that is not positive takes |lo| (or 1) in its place. Returns how many
 * (at most max) and the step. */
int taxis_ticks_nice(double lo, double hi, int target, double min_step, double *ticks, int max,
                     double *step_out);

#endif
