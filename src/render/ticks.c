/* ticks: where the axis and colour-bar labels go (ticks.h). */
#include "ticks.h"

#include <math.h>

int taxis_ticks_nice(double lo, double hi, int target, double min_step, double *ticks, int max,
                     double *step_out)
{
    double range = hi - lo;
    if (!(range > 0.0)) range = fabs(lo) > 0 ? fabs(lo) : 1.0;
    double raw = range / target;
    if (!(raw > 0.0) || !isfinite(raw)) return 0;
    double mag = pow(10.0, floor(log10(raw))), fr = raw / mag;
    double step = (fr < 1.5 ? 1.0 : fr < 3.0 ? 2.0 : fr < 7.0 ? 5.0 : 10.0) * mag;
    if (step < min_step) step = min_step;
    int n = 0;
    for (double k = ceil(lo / step - 1e-9); n < max; k += 1.0) {
        double v = k * step;
        if (v > hi + step * 1e-9) break;
        ticks[n++] = fabs(v) < step * 1e-9 ? 0.0 : v;
    }
    *step_out = step;
    return n;
}
