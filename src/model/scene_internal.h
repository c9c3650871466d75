/* scene_internal: the scene's fields (internal to libtaxis; programs
 * reach them through taxis/scene.h's keys), its defaults, loading from YAML
 * with --set overrides, and the numbers derived from it. */
#ifndef TAXIS_SCENE_INTERNAL_H
#define TAXIS_SCENE_INTERNAL_H

#include <stddef.h>
#include <stdio.h>
#include "detect_internal.h"
#include "kernel.h"
#include "taxis_limits.h"
#include "render/render_options.h"
#include "taxis/scene.h"

#define TAXIS_SCENE_NKEYS 80 /* room for every dotted key (scene.c checks) */

/* Where a key was last set, in taxis_scene.key_line[]: 0 = default,
 * > 0 = that 1-based line of taxis_scene.path, TAXIS_LINE_SET = by --set. */
#define TAXIS_LINE_SET (-1)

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

/* Bits of output.format. */
enum taxis_format { TAXIS_FORMAT_CSV = 1 << 0, TAXIS_FORMAT_VTK = 1 << 1 };

struct taxis_disk {
    double x, y, r;
};

struct taxis_scene {
    char name[256];            /* scene file's base name without extension */
    char path[TAXIS_PATH_MAX]; /* file the scene was read from ("" if none) */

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

    /* render */
    int render;                   /* render.enabled = true */
    int width, height;            /* render.width/height = 512 x 512 */
    long every;                   /* render.every = 10 */
    unsigned layers;              /* render.layers = signal,links,particles,overlays */
    enum taxis_backend backend;   /* render.backend = osmesa (env TAXIS_GL_BACKEND overrides) */
    int png;                      /* render.png = true: write frames/NNNNNN.png */
    enum taxis_colormap colormap; /* render.colormap = viridis (heatmap) */
    enum taxis_scale scale;       /* render.scale = linear */
    int range_auto;               /* render.range = auto, or [lo, hi] */
    double range_lo, range_hi;
    int view_all;                         /* render.view = all, or [x, y, half]: the window */
    double view_x, view_y, view_half;     /* a frame shows, widened to whole patches */
    double particle_radius;               /* render.particle_radius = 0.004 (domain units) */
    enum taxis_color_by color_by;         /* render.particle_color = structure */
    double particle_rgb[3];               /* render.particle_rgb = [1, 1, 1] */
    enum taxis_colormap link_colormap;    /* render.link_colormap = greys */
    double link_width;                    /* render.link_width = 1.5 (pixels) */
    enum taxis_link_path link_raster;     /* render.link_raster = cpu (or gl: one GL line a link) */
    enum taxis_link_path particle_raster; /* render.particle_raster = cpu (or gl: one GL point an agent) */
    char font[TAXIS_PATH_MAX];            /* render.font = "" (DejaVu Sans, found at run time) */
    char shader_dir[TAXIS_PATH_MAX];      /* render.shader_dir = "" (the built-in shaders) */

    /* video */
    int video;       /* video.enabled = true */
    int fps;         /* video.fps = 30 */
    int crf;         /* video.crf = 23 */
    char preset[32]; /* video.preset = ultrafast */
    char codec[32];  /* video.codec = libx264 */

    /* output */
    long dump_every;       /* output.dump_every = 0 */
    long checkpoint_every; /* output.checkpoint_every = 0 (only at the end and on a signal) */
    long groups_every;     /* output.groups_every = 10 (0: at the dumps only) */
    double groups_link;    /* output.groups_link = 0.01 (of the domain's width) */
    int groups_min;        /* output.groups_min = 10 (least members) */
    unsigned formats;      /* output.format = [csv] (bits of enum taxis_format) */

    /* figure (montage) */
    int nmontage; /* figure.steps = [] */
    long montage_steps[TAXIS_MAX_MONTAGE];
    int montage_columns; /* figure.columns = 0 (auto) */
    char caption[512];   /* figure.caption = "" (auto from key parameters) */
    int plots;           /* figure.plots = true: series plots as PNG */
    double figure_dpi;   /* figure.dpi = 0 (none): the montage's dots per inch, its fonts in points */

    /* Bookkeeping for error messages, not scene keys (not written, not
     * compared): where each key, disk and figure step was last set (see
     * TAXIS_LINE_SET). Filled by taxis_scene_load/_set, zero by _defaults. */
    int key_line[TAXIS_SCENE_NKEYS];
    int disk_line[TAXIS_MAX_DISKS];
    int montage_line[TAXIS_MAX_MONTAGE];
};

/* Fill every field of *s (the caller's storage) with its default: the
 * paper's Fig. 3 parameters (docs/SCENE.md, docs/MODEL.md). Cannot fail. */
void taxis_scene_defaults(struct taxis_scene *s);

/* Fill *s with the defaults, then the keys of the YAML file `path` (NULL
 * or "": none), then the nsets overrides sets[] ("key=value", as --set),
 * in order, then check the keys against each other (taxis_scene_validate).
 * The scene is plain data: nothing is allocated, nothing to free; sets
 * and path are not kept. Returns 0, or -1 with err (errlen bytes, the
 * caller's) filled as "file:line: key: what is wrong" -- an unknown key
 * names the nearest valid one and the section's keys. */
int taxis_scene_load(struct taxis_scene *s, const char *path, const char *const *sets, int nsets, char *err,
                     size_t errlen);

/* Fill err as the scene's own checks would for key of s ("file:line:
 * key: what is wrong", at the line key was set from): for a check only a
 * layer above the scene can make (a font FreeType cannot read). Returns -1. */
int taxis_scene_key_error(const struct taxis_scene *s, const char *key, char *err, size_t errlen,
                          const char *fmt, ...) __attribute__((format(printf, 5, 6)));

/* Apply one "key=value" override (--set) to *s: taxis_scene_set of the
 * key and value either side of the first '='. Returns 0, or -1 with err
 * filled ("--set: key: what is wrong"); a rejected value leaves *s as it
 * was. */
int taxis_scene_assign(struct taxis_scene *s, const char *assignment, char *err, size_t errlen);

/* The window a frame shows (render.view): nv x nv patches from patch
 * (ix0, iy0) (either may pass an edge of a periodic grid: wrap them),
 * centred at (cx, cy), half width half = nv delta / 2, drawn zoom = a / half
 * times larger than the whole domain. */
struct taxis_view {
    int ix0, iy0, nv;
    double cx, cy, half, zoom;
};

/* render.view widened to whole patches: the centre's patch-rounded
 * position, nv = ceil(2 half / delta) (at most P); with walls the window is
 * moved inside the domain. Returns 0 for render.view = all (v is then the
 * whole domain, zoom 1), 1 for a window. */
int taxis_scene_view(const struct taxis_scene *s, struct taxis_view *v);

/* The parameters detection takes from the scene (taxis/detect.h): the one
 * place they are read from its keys. */
void taxis_scene_detect_params(const struct taxis_scene *s, struct taxis_detect_params *p);

/* Numbers derived from the keys (docs/MODEL.md), as the run uses them:
 * the patch size Delta = 2a/P; the sub-steps a pde diffusion step takes
 * (the smallest k with (dt/k) Ds / Delta^2 <= 1/4); the detection
 * threshold theta after learning_steps learning steps with nu others in a
 * zone (taxis_detect_threshold); the radius of a disc that holds nu other
 * agents at the mean density N / (2a)^2, at least agents.h_min (what h_i
 * is near where the agents are spread evenly). Pure functions of *s. */
double taxis_scene_patch_size(const struct taxis_scene *s);
int taxis_scene_pde_substeps(const struct taxis_scene *s);
double taxis_scene_theta(const struct taxis_scene *s, long learning_steps);
double taxis_scene_expected_zone_radius(const struct taxis_scene *s);

#endif
