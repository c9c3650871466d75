/* params: the numbers of docs/MODEL.md derived from the model's
 * parameters -- patch size, pde sub-steps, theta, the expected zone
 * radius -- and the parameters detection takes. */
#include "params.h"
#include "signal.h"

#include <math.h>

static const double PI = 3.14159265358979323846;

double taxis_model_patch_size(const struct taxis_model *m)
{
    return 2 * m->half_width / m->patches; /* Δ = 2a/P */
}

/* Smallest k >= 1 with (dt/k) Ds / Δ² <= 1/4 (section 3, pde): the run's
 * rule, taxis_signal_pde_substeps. */
int taxis_model_pde_substeps(const struct taxis_model *m)
{
    return taxis_signal_pde_substeps(m->signal_diffusivity, m->dt, taxis_model_patch_size(m));
}

void taxis_model_detect_params(const struct taxis_model *m, struct taxis_detect_params *p)
{
    *p = (struct taxis_detect_params){
        .learning = m->learning,
        .learn_after = m->learn_after,
        .lambda = m->lambda,
        .rho = m->rho,
        .rho_prime = m->rho_prime,
        .nu = m->neighbours,
        .threshold_count = m->threshold_count,
        .zone_rule = m->zone_rule,
        .similarity = m->similarity,
        .pairs = m->pairs,
        .patches = m->patches,
    };
}

/* θ = λρν + μρ′νn with μ = 1/n when learning and n > 0, else 0 (section 6). */
double taxis_model_theta(const struct taxis_model *m, long learning_steps)
{
    struct taxis_detect_params p;
    taxis_model_detect_params(m, &p);
    double mu = taxis_detect_learning_rate(p.learning, learning_steps);
    return taxis_detect_threshold(p.lambda, p.rho, p.rho_prime, mu, p.nu, learning_steps);
}

/* Radius of a disc holding ν other agents at the mean density N/(2a)². */
double taxis_model_expected_zone_radius(const struct taxis_model *m)
{
    double side = 2 * m->half_width;
    double density = (double)m->count / (side * side);
    double r = sqrt((double)m->neighbours / (PI * density));
    return r > m->h_min ? r : m->h_min;
}
