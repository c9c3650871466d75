/* scene: the window a frame shows (render.view), derived from the
 * scene's keys. The keys themselves, their defaults, reading, checking
 * and writing are in the scene_*.c files (scene_keys.h lists them); the
 * numbers derived from the model's parameters are in model/params.c. */
#include "scene_internal.h"

#include <math.h>

int taxis_scene_view(const struct taxis_scene *s, struct taxis_view *v)
{
    const struct taxis_model *m = &s->model;
    const int P = m->patches;
    const double a = m->half_width, delta = taxis_model_patch_size(m);
    *v = (struct taxis_view){ 0, 0, P, 0.0, 0.0, a, 1.0 };
    if (s->view_all) return 0;
    double nv = ceil(2.0 * s->view_half / delta - 1e-9); /* 1e-9: an exact multiple stays */
    v->nv = nv < 1 ? 1 : nv > P ? P : (int)nv;
    v->ix0 = (int)floor((s->view_x + a) / delta - 0.5 * v->nv + 0.5);
    v->iy0 = (int)floor((s->view_y + a) / delta - 0.5 * v->nv + 0.5);
    if (m->boundary != TAXIS_PERIODIC) { /* walls: keep the window inside */
        v->ix0 = v->ix0 < 0 ? 0 : v->ix0 > P - v->nv ? P - v->nv : v->ix0;
        v->iy0 = v->iy0 < 0 ? 0 : v->iy0 > P - v->nv ? P - v->nv : v->iy0;
    }
    v->half = 0.5 * v->nv * delta;
    v->cx = -a + v->ix0 * delta + v->half;
    v->cy = -a + v->iy0 * delta + v->half;
    v->zoom = a / v->half;
    return 1;
}
