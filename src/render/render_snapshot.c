/* render_snapshot: what a frame shows, taken from a simulation -- its
 * state (taxis_sim_snapshot), the SPH density sampled at the patch centres
 * when the density layer is drawn, and the cut to render.view's window.
 * The model knows nothing of layers and windows: they are read here. */
#include "model/kernel.h"
#include "model/scene_internal.h"
#include "model/interrupt.h"
#include "renderer.h"
#include "taxis/sim.h"

#include <math.h>
#include <string.h>

/* SPH density sampled at the patch centres, scatter form with each agent's
 * own zone radius h_j (serial: deterministic). Returns
 * TAXIS_SIM_INTERRUPTED if the interrupt was seen (polled every 256
 * agents: a zone can cover the whole grid), else 0. */
static int density_field(const struct taxis_sim *sim, const atomic_int *interrupt, double *out)
{
    const struct taxis_scene *s = taxis_sim_scene(sim);
    const int P = s->patches, periodic = s->boundary == TAXIS_PERIODIC;
    const double a = s->half_width, d = taxis_scene_patch_size(s);
    const double *x, *y, *h = taxis_sim_zone_radius(sim);
    taxis_sim_positions(sim, &x, &y);
    memset(out, 0, (size_t)P * P * sizeof *out);
    for (size_t j = 0; j < taxis_sim_agent_count(sim); j++) {
        if (j % 256 == 0 && taxis_interrupted(interrupt)) return TAXIS_SIM_INTERRUPTED;
        double xj = x[j], yj = y[j], hj = h[j];
        int ix0 = (int)floor((xj - hj + a) / d - 0.5), ix1 = (int)floor((xj + hj + a) / d - 0.5) + 1;
        int iy0 = (int)floor((yj - hj + a) / d - 0.5), iy1 = (int)floor((yj + hj + a) / d - 0.5) + 1;
        for (int iy = iy0; iy <= iy1; iy++) {
            if (!periodic && (iy < 0 || iy >= P)) continue;
            double dy = -a + (iy + 0.5) * d - yj;
            int wy = ((iy % P) + P) % P;
            for (int ix = ix0; ix <= ix1; ix++) {
                if (!periodic && (ix < 0 || ix >= P)) continue;
                double dx = -a + (ix + 0.5) * d - xj;
                double r = sqrt(dx * dx + dy * dy);
                if (r > hj) continue;
                int wx = ((ix % P) + P) % P;
                out[(size_t)wy * P + wx] += s->mass * taxis_kernel_w(s->kernel, r, hj);
            }
        }
    }
    return 0;
}

int taxis_frame_snapshot(const struct taxis_sim *sim, struct taxis_snapshot *snap)
{
    int rc = taxis_sim_snapshot(sim, snap);
    if (rc != 0) return rc;
    const struct taxis_scene *s = taxis_sim_scene(sim);
    if ((s->layers & TAXIS_LAYER_DENSITY) &&
        density_field(sim, taxis_sim_interrupt_flag(sim), snap->density_field) != 0)
        return TAXIS_SIM_INTERRUPTED;
    struct taxis_view v;
    if (taxis_scene_view(s, &v)) return taxis_snapshot_view(snap, &v);
    return 0;
}
