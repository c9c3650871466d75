/* scene: what is derived from a scene's keys -- the parameters a module
 * takes (detection's), and the numbers of docs/MODEL.md: patch size, the
 * window a frame shows, pde sub-steps, theta, the expected zone radius.
 * The keys themselves, their defaults, reading, checking and writing are
 * in the scene_*.c files (scene_keys.h lists them). */
#include "model/scene_internal.h"
#include "model/detect_internal.h"
#include "model/signal.h"

#include <math.h>

static const double PI = 3.14159265358979323846;

double taxis_scene_patch_size(const struct taxis_scene *s)
{
    return 2 * s->half_width / s->patches; /* Δ = 2a/P */
}

int taxis_scene_view(const struct taxis_scene *s, struct taxis_view *v)
{
    const int P = s->patches;
    const double a = s->half_width, delta = taxis_scene_patch_size(s);
    *v = (struct taxis_view){ 0, 0, P, 0.0, 0.0, a, 1.0 };
    if (s->view_all) return 0;
    double nv = ceil(2.0 * s->view_half / delta - 1e-9); /* 1e-9: an exact multiple stays */
    v->nv = nv < 1 ? 1 : nv > P ? P : (int)nv;
    v->ix0 = (int)floor((s->view_x + a) / delta - 0.5 * v->nv + 0.5);
    v->iy0 = (int)floor((s->view_y + a) / delta - 0.5 * v->nv + 0.5);
    if (s->boundary != TAXIS_PERIODIC) { /* walls: keep the window inside */
        v->ix0 = v->ix0 < 0 ? 0 : v->ix0 > P - v->nv ? P - v->nv : v->ix0;
        v->iy0 = v->iy0 < 0 ? 0 : v->iy0 > P - v->nv ? P - v->nv : v->iy0;
    }
    v->half = 0.5 * v->nv * delta;
    v->cx = -a + v->ix0 * delta + v->half;
    v->cy = -a + v->iy0 * delta + v->half;
    v->zoom = a / v->half;
    return 1;
}

/* Smallest k >= 1 with (dt/k) Ds / Δ² <= 1/4 (section 3, pde): the run's
 * rule, taxis_signal_pde_substeps. */
int taxis_scene_pde_substeps(const struct taxis_scene *s)
{
    return taxis_signal_pde_substeps(s->signal_diffusivity, s->dt, taxis_scene_patch_size(s));
}

void taxis_scene_detect_params(const struct taxis_scene *s, struct taxis_detect_params *p)
{
    *p = (struct taxis_detect_params){
        .learning = s->learning,
        .learn_after = s->learn_after,
        .lambda = s->lambda,
        .rho = s->rho,
        .rho_prime = s->rho_prime,
        .nu = s->neighbours,
        .threshold_count = s->threshold_count,
        .zone_rule = s->zone_rule,
        .similarity = s->similarity,
        .pairs = s->pairs,
        .patches = s->patches,
    };
}

/* θ = λρν + μρ′νn with μ = 1/n when learning and n > 0, else 0 (section 6). */
double taxis_scene_theta(const struct taxis_scene *s, long learning_steps)
{
    struct taxis_detect_params p;
    taxis_scene_detect_params(s, &p);
    double mu = taxis_detect_learning_rate(p.learning, learning_steps);
    return taxis_detect_threshold(p.lambda, p.rho, p.rho_prime, mu, p.nu, learning_steps);
}

/* Radius of a disc holding ν other agents at the mean density N/(2a)². */
double taxis_scene_expected_zone_radius(const struct taxis_scene *s)
{
    double side = 2 * s->half_width;
    double density = (double)s->count / (side * side);
    double r = sqrt((double)s->neighbours / (PI * density));
    return r > s->h_min ? r : s->h_min;
}
