/* render_snapshot: what a frame shows, taken from a simulation -- its
 * state (taxis_sim_snapshot), the SPH density sampled at the patch centres
 * when the density layer is drawn, and the cut to render.view's window.
 * The model knows nothing of layers and windows: they are read here. */
#include "model/kernel.h"
#include "scene/scene_internal.h"
#include "model/interrupt.h"
#include "model/sim_internal.h"
#include "renderer.h"
#include "taxis/sim.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* SPH density sampled at the patch centres, scatter form with each agent's
 * own zone radius h_j (serial: deterministic). Returns
 * TAXIS_SIM_INTERRUPTED if the interrupt was seen (polled every 256
 * agents: a zone can cover the whole grid), else 0. */
static int density_field(const struct taxis_sim *sim, const atomic_int *interrupt, double *out)
{
    const struct taxis_scene *s = taxis_sim_scene(sim);
    const int P = s->model.patches, periodic = s->model.boundary == TAXIS_PERIODIC;
    const double a = s->model.half_width, d = taxis_model_patch_size(&s->model);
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
                out[(size_t)wy * P + wx] += s->model.mass * taxis_kernel_w(s->model.kernel, r, hj);
            }
        }
    }
    return 0;
}

/* The window's nv x nv patches of a P x P grid, in place (through tmp). */
static void cut_grid(double *g, double *tmp, int P, const struct taxis_view *v)
{
    for (int jy = 0; jy < v->nv; jy++) {
        int iy = ((v->iy0 + jy) % P + P) % P;
        for (int jx = 0; jx < v->nv; jx++) {
            int ix = ((v->ix0 + jx) % P + P) % P;
            tmp[(size_t)jy * v->nv + jx] = g[(size_t)iy * P + ix];
        }
    }
    memcpy(g, tmp, (size_t)v->nv * v->nv * sizeof *g);
}

int taxis_snapshot_view(struct taxis_snapshot *s, const struct taxis_view *v)
{
    const double a = s->half_width, L = 2.0 * a;
    const int P = s->patches;
    double *tmp = malloc((size_t)v->nv * v->nv * sizeof *tmp);
    if (!tmp) return -1;
    cut_grid(s->signal, tmp, P, v);
    cut_grid(s->density_field, tmp, P, v);
    free(tmp);
    s->patches = v->nv;
    for (size_t i = 0; i < s->n; i++) {
        double dx = s->x[i] - v->cx, dy = s->y[i] - v->cy;
        if (s->periodic) {
            dx -= L * round(dx / L);
            dy -= L * round(dy / L);
        }
        s->x[i] = dx * v->zoom;
        s->y[i] = dy * v->zoom;
    }
    /* the trails' points alike: a step across the seam opposite the
     * window's centre is then longer than a, and not drawn (render_paths.c) */
    for (size_t p = 0; s->npaths && p < s->path_start[s->npaths]; p++) {
        double dx = s->path_x[p] - v->cx, dy = s->path_y[p] - v->cy;
        if (s->periodic) {
            dx -= L * round(dx / L);
            dy -= L * round(dy / L);
        }
        s->path_x[p] = dx * v->zoom;
        s->path_y[p] = dy * v->zoom;
    }
    /* A link is shorter than a zone: ends now more than a apart on an axis
     * were parted by the seam opposite the window's centre, at least a - h
     * from the window; drop those links. */
    const double far = a * v->zoom;
    size_t kept = 0;
    for (size_t l = 0; l < s->nlinks; l++) {
        int i = s->link_i[l], j = s->link_j[l];
        if (s->periodic && (fabs(s->x[i] - s->x[j]) > far || fabs(s->y[i] - s->y[j]) > far)) continue;
        s->link_i[kept] = i;
        s->link_j[kept] = j;
        s->link_w[kept] = s->link_w[l];
        kept++;
    }
    s->nlinks = kept;
    s->periodic = 0;
    return 0;
}

int taxis_frame_snapshot(const struct taxis_sim *sim, struct taxis_snapshot *snap)
{
    int rc = taxis_sim_snapshot(sim, snap);
    if (rc != 0) return rc;
    const struct taxis_scene *s = taxis_sim_scene(sim);
    const int *type = taxis_sim_types(sim);
    /* coloured by type, the state slot carries the type */
    if (s->color_by == TAXIS_COLOR_TYPE && type) memcpy(snap->state, type, snap->n * sizeof *snap->state);
    if ((s->layers & TAXIS_LAYER_DENSITY) &&
        density_field(sim, taxis_sim_interrupt_flag(sim), snap->density_field) != 0)
        return TAXIS_SIM_INTERRUPTED;
    struct taxis_view v;
    if (taxis_scene_view(s, &v)) return taxis_snapshot_view(snap, &v);
    return 0;
}
