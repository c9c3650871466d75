/* params: the model's parameters -- the scene keys that decide what a
 * run computes (domain, agents, signal, detection, behaviour,
 * differentiation, time, and the density groups counted each step), apart
 * from how a run is shown and written (render, video, output, figure: the
 * scene's, scene/scene_internal.h). The model reads nothing else, so a new
 * render or output key never reaches it. */
#ifndef TAXIS_PARAMS_H
#define TAXIS_PARAMS_H

#include "detect_internal.h"
#include "kernel.h"
#include "taxis_limits.h"

enum taxis_boundary { TAXIS_PERIODIC = 0, TAXIS_REFLECT = 1 };
enum taxis_init { TAXIS_INIT_UNIFORM = 0, TAXIS_INIT_DISKS, TAXIS_INIT_FILE };
enum taxis_scheme { TAXIS_SCHEME_NETLOGO = 0, TAXIS_SCHEME_PDE };
enum taxis_gradient { TAXIS_GRADIENT_PLAIN = 0, TAXIS_GRADIENT_DIFFERENCE };
/* netlogo production: every agent adds alpha u_i (agent), or each occupied
 * patch adds alpha max u_i of its agents once (patch); docs/MODEL.md section 3. */
enum taxis_deposit { TAXIS_DEPOSIT_AGENT = 0, TAXIS_DEPOSIT_PATCH };
enum taxis_cfl_action { TAXIS_CFL_STOP = 0, TAXIS_CFL_CLAMP, TAXIS_CFL_WARN };
/* behaviour.prefer: the structure a free agent heads for among those it
 * perceives (docs/MODEL.md section 2.8). */
enum taxis_prefer {
    TAXIS_PREFER_NONE = 0,
    TAXIS_PREFER_CLOSER,     /* nearest centroid */
    TAXIS_PREFER_YOUNGER,    /* latest birth */
    TAXIS_PREFER_OLDER,      /* earliest birth */
    TAXIS_PREFER_LESS_DENSE, /* lowest mean member density */
    TAXIS_PREFER_SMALLER     /* fewest members */
};

struct taxis_disk {
    double x, y, r;
};

struct taxis_model {
    /* domain */
    double half_width;            /* domain.half_width a = 0.5 */
    enum taxis_boundary boundary; /* domain.boundary = periodic */

    /* agents */
    long count;                              /* agents.count N = 2500 */
    double mass;                             /* agents.mass m = 4e-4 */
    double diffusivity;                      /* agents.diffusivity Da = 1e-2 */
    double sensitivity;                      /* agents.sensitivity chi = 0.1 */
    int neighbours;                          /* agents.neighbours nu = 20 */
    double h_min;                            /* agents.h_min = 0 */
    enum taxis_kernel_kind kernel;           /* agents.kernel = cubic */
    enum taxis_kernel_kind diffusion_kernel; /* agents.diffusion_kernel = same: the kernel whose
                                       gradient drives A_i (spiky: nonzero at r = 0) */
    enum taxis_init init;                    /* agents.init = uniform */
    char init_file[TAXIS_PATH_MAX];          /* agents.init_file = "" (resolved against the scene's dir) */
    int ndisks;                              /* agents.disks: list of [x, y, r] */
    struct taxis_disk disks[TAXIS_MAX_DISKS];

    /* signal */
    int patches;                  /* signal.patches P = 100 */
    enum taxis_scheme scheme;     /* signal.scheme = netlogo */
    double signal_diffusivity;    /* signal.diffusivity Ds = 0.2 */
    double production;            /* signal.production alpha = 0.3 */
    double evaporation;           /* signal.evaporation beta = 0.1 */
    enum taxis_gradient gradient; /* signal.gradient = plain */
    enum taxis_deposit deposit;   /* signal.deposit = agent (patch: netlogo only) */

    /* detection */
    int detection;                              /* detection.enabled = false */
    int learning;                               /* detection.learning = true */
    long learn_after;                           /* detection.learn_after = 40 */
    double lambda;                              /* detection.lambda = 1 */
    double rho;                                 /* detection.rho = 0.3 */
    double rho_prime;                           /* detection.rho_prime = 0.1 */
    enum taxis_threshold_count threshold_count; /* detection.threshold_count = nu */
    enum taxis_zone_rule zone_rule;             /* detection.zone_rule = max (|xi-xj| <= max(hi,hj)) */
    enum taxis_similarity similarity;           /* detection.similarity = global (max u of all) */
    enum taxis_pairs pairs;                     /* detection.pairs = all (or similar densities only) */

    /* behaviour (docs/MODEL.md section 2.8) */
    enum taxis_prefer prefer; /* behaviour.prefer = none */
    double prefer_speed;      /* behaviour.strength = 0.5 (domain units per unit time) */
    double perception;        /* behaviour.perception = 0: each agent's zone radius h_i */

    /* differentiation (docs/MODEL.md section 2.9): the rates of an agent
     * that has stayed `after` steps in one structure */
    int differentiation;     /* differentiation.enabled = false */
    long diff_after;         /* differentiation.after = 100 */
    double diff_diffusivity; /* differentiation.diffusivity = 1e-2 */
    double diff_sensitivity; /* differentiation.sensitivity = 0.1 */
    double diff_production;  /* differentiation.production = 0.3 */

    /* time */
    double dt;                        /* time.dt = 1e-3 */
    long steps;                       /* time.steps = 1000 */
    unsigned long seed;               /* time.seed = 1 */
    double cfl_limit;                 /* time.cfl_limit = 1 */
    enum taxis_cfl_action cfl_action; /* time.cfl_action = stop */

    /* density groups (output.groups_*), counted by the step */
    long groups_every;  /* output.groups_every = 10 (0: at the dumps only) */
    double groups_link; /* output.groups_link = 0.01 (of the domain's width) */
    int groups_min;     /* output.groups_min = 10 (least members) */
};

/* Numbers derived from the parameters (docs/MODEL.md), as the run uses
 * them: the patch size Delta = 2a/P; the sub-steps a pde diffusion step
 * takes (the smallest k with (dt/k) Ds / Delta^2 <= 1/4); the detection
 * threshold theta after learning_steps learning steps with nu others in a
 * zone (taxis_detect_threshold); the radius of a disc that holds nu other
 * agents at the mean density N / (2a)^2, at least agents.h_min (what h_i
 * is near where the agents are spread evenly). Pure functions of *m. */
double taxis_model_patch_size(const struct taxis_model *m);
int taxis_model_pde_substeps(const struct taxis_model *m);
double taxis_model_theta(const struct taxis_model *m, long learning_steps);
double taxis_model_expected_zone_radius(const struct taxis_model *m);

/* The parameters detection takes (detect_internal.h): the one place they
 * are read from the model's. */
void taxis_model_detect_params(const struct taxis_model *m, struct taxis_detect_params *p);

#endif
