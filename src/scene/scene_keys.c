/* scene_keys: the scene's keys, one table entry each -- name, type,
 * default, field, bounds -- so that the parser, the checks, the writer and
 * the defaults read the same entry (scene_keys.h). Also looking a key up,
 * and the suggestion for a misspelt one. */
#include "scene_keys.h"

#include <pthread.h>
#include <stdio.h>
#include <string.h>

static const char *const boundary_names[] = { "periodic", "reflect", NULL };
static const char *const kernel_names[] = { "cubic", "wendland", "gaussian", "spiky", NULL };
static const char *const diffusion_kernel_names[] = { "cubic", "wendland", "gaussian", "spiky", "same", NULL };
static const char *const init_names[] = { "uniform", "disks", "file", NULL };
static const char *const scheme_names[] = { "netlogo", "pde", NULL };
static const char *const gradient_names[] = { "plain", "difference", NULL };
static const char *const deposit_names[] = { "agent", "patch", NULL };
static const char *const count_names[] = { "nu", "zone", NULL };
static const char *const zone_names[] = { "max", "min", NULL };
static const char *const similarity_names[] = { "global", "zone", NULL };
static const char *const pairs_names[] = { "all", "similar", NULL };
static const char *const cfl_names[] = { "stop", "clamp", "warn", NULL };
static const char *const prefer_names[] = { "none",       "closer",  "younger", "older",
                                            "less_dense", "smaller", NULL };
static const char *const backend_names[] = { "osmesa", "egl", NULL };
static const char *const raster_names[] = { "cpu", "gl", NULL };
static const char *const cmap_names[] = { "viridis", "magma", "inferno", "greys", NULL };
static const char *const scale_names[] = { "linear", "log", NULL };
static const char *const color_names[] = { "single", "density", "state", "structure", "type", NULL };
/* Indexed by the TAXIS_LAYER_* bits (render_options.h's table). */
#define LAYER_NAME(ID, BIT, name, draw, where, doc) [BIT] = #name,
static const char *const layer_names[TAXIS_LAYER_COUNT + 1] = { TAXIS_LAYER_TABLE(LAYER_NAME) };
#undef LAYER_NAME
/* render.layers' doc: each layer's name and what it draws, in drawing order */
#define LAYER_IN_ORDER(ID, BIT, name, draw, where, doc) " " #name " (" doc ")"
#define LAYERS_DOC "layers drawn, in this order:" TAXIS_LAYER_TABLE(LAYER_IN_ORDER)
/* In the order of the TAXIS_FORMAT_* bits. */
static const char *const format_names[] = { "csv", "vtk", NULL };

const char *const taxis_scene_sections[TAXIS_SCENE_NSECTIONS + 1] = {
    "domain", "agents", "signal", "detection", "behaviour", "differentiation",
    "time",   "render", "video",  "output",    "figure",    NULL
};

#define FIELD(f) offsetof(struct taxis_scene, f), sizeof(((struct taxis_scene *)0)->f)
/* a field of the model's parameters (model/params.h) */
#define MODEL(f) FIELD(model.f)
#define ANY 0, 0, 0, 0
#define IN(a, b) '[', (a), ']', (b)
#define GT_LE(a, b) '(', (a), ']', (b)
/* Upper bounds: every number has one, so that no product, square or
 * conversion to an integer downstream can overflow. BIG for physical
 * quantities (any real scene is many orders below), MANY for step counts. */
#define BIG 1e6
#define MANY 1e15

/* Grouped by section, in the order taxis_scene_write prints them; each
 * default is the text a scene file would hold (docs/SCENE.md). */
const struct taxis_key taxis_scene_keys[] = {
    { "name", K_STRING, "scene", FIELD(name), NULL, ANY, F_NONEMPTY | F_FILENAME,
      "the run's name; taxis run writes to out/<name> by default" },

    { "domain.half_width", K_DOUBLE, "0.5", MODEL(half_width), NULL, IN(1e-6, BIG), 0,
      "a: the domain is the square [−a, a]²" },
    { "domain.boundary", K_ENUM, "periodic", MODEL(boundary), boundary_names, ANY, 0,
      "torus (minimum image, wrap) or walls (positions mirror back, zero signal flux)" },

    { "agents.count", K_LONG, "2500", MODEL(count), NULL, IN(1, 1e9), 0, "N, number of agents" },
    { "agents.mass", K_DOUBLE, "4e-4", MODEL(mass), NULL, GT_LE(0, BIG), 0, "m, mass of each agent" },
    { "agents.diffusivity", K_DOUBLE, "1e-2", MODEL(diffusivity), NULL, IN(0, BIG), 0,
      "Da, agent diffusivity" },
    { "agents.sensitivity", K_DOUBLE, "0.1", MODEL(sensitivity), NULL, IN(0, BIG), 0,
      "χ, sensitivity to the signal gradient" },
    { "agents.neighbours", K_INT, "20", MODEL(neighbours), NULL, IN(1, 1e5), 0,
      "ν, other agents in a zone of influence" },
    { "agents.h_min", K_DOUBLE, "0", MODEL(h_min), NULL, IN(0, BIG), 0,
      "smallest zone radius (support radius of the kernel)" },
    { "agents.kernel", K_ENUM, "cubic", MODEL(kernel), kernel_names, ANY, 0,
      "SPH kernel W (density, and the gradients unless overridden)" },
    { "agents.diffusion_kernel", K_ENUM, "same", MODEL(diffusion_kernel), diffusion_kernel_names, ANY, 0,
      "kernel whose gradient drives the diffusion velocity A_i" },
    { "agents.init", K_ENUM, "uniform", MODEL(init), init_names, ANY, 0,
      "initial positions: uniform random, uniform in the discs of agents.disks, or read from "
      "agents.init_file" },
    { "agents.init_file", K_PATH, "", MODEL(init_file), NULL, ANY, 0, "CSV of initial positions" },
    { "agents.disks", K_DISKS, "", MODEL(disks), NULL, ANY, 0, "discs x,y,r for agents.init = disks" },

    { "signal.patches", K_INT, "100", MODEL(patches), NULL, IN(1, 1e5), 0,
      "P: the grid has P × P patches of side Δ = 2a/P" },
    { "signal.scheme", K_ENUM, "netlogo", MODEL(scheme), scheme_names, ANY, 0,
      "discretisation of the signal (docs/MODEL.md section 3)" },
    { "signal.diffusivity", K_DOUBLE, "0.2", MODEL(signal_diffusivity), NULL, IN(0, BIG), 0,
      "Ds: with netlogo the fraction of a patch shared with its 8 neighbours a step, with pde the "
      "diffusivity" },
    { "signal.production", K_DOUBLE, "0.3", MODEL(production), NULL, IN(0, BIG), 0,
      "α, signal production rate" },
    { "signal.evaporation", K_DOUBLE, "0.1", MODEL(evaporation), NULL, IN(0, BIG), 0,
      "β: with netlogo the fraction lost per step, with pde the rate" },
    { "signal.gradient", K_ENUM, "plain", MODEL(gradient), gradient_names, ANY, 0,
      "the paper's gradient sum, or the difference form that vanishes for a constant signal" },
    { "signal.deposit", K_ENUM, "agent", MODEL(deposit), deposit_names, ANY, 0,
      "netlogo production: every agent adds α·uᵢ to its patch (agent), or each occupied patch α·max uᵢ once "
      "(patch)" },

    { "detection.enabled", K_BOOL, "false", MODEL(detection), NULL, ANY, 0,
      "run the Hopfield detection of structures" },
    { "detection.learning", K_BOOL, "true", MODEL(learning), NULL, ANY, 0,
      "μ = 1/n once learning has started (else μ = 0)" },
    { "detection.learn_after", K_LONG, "40", MODEL(learn_after), NULL, IN(0, MANY), 0,
      "steps before learning starts" },
    { "detection.lambda", K_DOUBLE, "1", MODEL(lambda), NULL, IN(0, BIG), 0,
      "λ, weight of the similarity term" },
    { "detection.rho", K_DOUBLE, "0.3", MODEL(rho), NULL, IN(0, BIG), 0,
      "ρ, tolerance ratio of the similarity term" },
    { "detection.rho_prime", K_DOUBLE, "0.1", MODEL(rho_prime), NULL, IN(0, BIG), 0,
      "ρ′, tolerance ratio of the link term" },
    { "detection.threshold_count", K_ENUM, "nu", MODEL(threshold_count), count_names, ANY, 0,
      "count in θ: ν (the paper) or each agent's own count of others in its zone" },
    { "detection.zone_rule", K_ENUM, "max", MODEL(zone_rule), zone_names, ANY, 0,
      "\"within each other's zone\": |xi − xj| ≤ max(hi, hj) or ≤ min(hi, hj)" },
    { "detection.similarity", K_ENUM, "global", MODEL(similarity), similarity_names, ANY, 0,
      "denominator of Sᵢⱼ: the largest density of all agents, or Mᵢ, the largest of i and its zone" },
    { "detection.pairs", K_ENUM, "all", MODEL(pairs), pairs_names, ANY, 0,
      "pairs of a zone that count in Iᵢ and may link: all, or those with |uᵢ − uⱼ| ≤ ρ max(uᵢ, uⱼ)" },

    { "behaviour.prefer", K_ENUM, "none", MODEL(prefer), prefer_names, ANY, 0,
      "the structure a free agent heads for among those it perceives (docs/MODEL.md section 2.8)" },
    { "behaviour.strength", K_DOUBLE, "0.5", MODEL(prefer_speed), NULL, IN(0, BIG), 0,
      "speed of that velocity, domain units per unit time" },
    { "behaviour.perception", K_DOUBLE, "0", MODEL(perception), NULL, IN(0, BIG), 0,
      "radius within which an agent sees structures' centroids; 0: its zone radius h_i" },

    { "differentiation.enabled", K_BOOL, "false", MODEL(differentiation), NULL, ANY, 0,
      "agents that stayed differentiation.after steps in one structure take the rates below" },
    { "differentiation.after", K_LONG, "100", MODEL(diff_after), NULL, IN(1, MANY), 0,
      "steps as a member of one structure before an agent differentiates" },
    { "differentiation.diffusivity", K_DOUBLE, "1e-2", MODEL(diff_diffusivity), NULL, IN(0, BIG), 0,
      "Da of a differentiated agent" },
    { "differentiation.sensitivity", K_DOUBLE, "0.1", MODEL(diff_sensitivity), NULL, IN(0, BIG), 0,
      "χ of a differentiated agent" },
    { "differentiation.production", K_DOUBLE, "0.3", MODEL(diff_production), NULL, IN(0, BIG), 0,
      "α of a differentiated agent" },

    { "time.dt", K_DOUBLE, "1e-3", MODEL(dt), NULL, GT_LE(0, BIG), 0, "time step" },
    { "time.steps", K_LONG, "1000", MODEL(steps), NULL, IN(0, MANY), 0, "number of steps" },
    { "time.seed", K_ULONG, "1", MODEL(seed), NULL, ANY, 0, "random seed (initial positions)" },
    { "time.cfl_limit", K_DOUBLE, "1", MODEL(cfl_limit), NULL, GT_LE(0, BIG), 0,
      "largest allowed Courant number c = max dt·|V+A|/h" },
    { "time.cfl_action", K_ENUM, "stop", MODEL(cfl_action), cfl_names, ANY, 0,
      "what happens above time.cfl_limit (docs/MODEL.md section 5b)" },

    { "render.enabled", K_BOOL, "true", FIELD(render), NULL, ANY, 0, "render frames" },
    { "render.width", K_INT, "512", FIELD(width), NULL, IN(1, 8192), 0, "frame width in pixels" },
    { "render.height", K_INT, "512", FIELD(height), NULL, IN(1, 8192), 0, "frame height in pixels" },
    { "render.every", K_LONG, "10", FIELD(every), NULL, IN(1, MANY), 0,
      "render one frame every this many steps" },
    { "render.layers", K_LAYERS, "signal, links, particles, overlays", FIELD(layers), layer_names, ANY, 0,
      LAYERS_DOC },
    { "render.paths_length", K_INT, "30", FIELD(paths_length), NULL, IN(1, TAXIS_MAX_PATHS_LENGTH), 0,
      "the paths layer's K: each trail's last K positions, of the agents that joined in the last K steps" },
    { "render.backend", K_ENUM, "osmesa", FIELD(backend), backend_names, ANY, 0,
      "GL context (the environment variable TAXIS_GL_BACKEND overrides)" },
    { "render.png", K_BOOL, "true", FIELD(png), NULL, ANY, 0, "write frames/NNNNNN.png" },
    { "render.colormap", K_ENUM, "viridis", FIELD(colormap), cmap_names, ANY, 0,
      "heat map of the signal/density layers" },
    { "render.scale", K_ENUM, "linear", FIELD(scale), scale_names, ANY, 0, "heat-map scale" },
    { "render.range", K_RANGE, "auto", FIELD(range_auto), NULL, ANY, 0,
      "heat-map value range: auto, or lo,hi" },
    { "render.view", K_VIEW, "all", FIELD(view_all), NULL, ANY, 0,
      "the window a frame shows: all, or x,y,half (widened to whole patches)" },
    { "render.particle_radius", K_DOUBLE, "0.004", FIELD(particle_radius), NULL, GT_LE(0, BIG), 0,
      "particle radius in domain units" },
    { "render.particle_color", K_ENUM, "structure", FIELD(color_by), color_names, ANY, 0,
      "what colours a particle" },
    { "render.particle_rgb", K_RGB, "1, 1, 1", FIELD(particle_rgb), NULL, IN(0, 1), 0,
      "particle colour r,g,b for render.particle_color = single" },
    { "render.link_colormap", K_ENUM, "greys", FIELD(link_colormap), cmap_names, ANY, 0,
      "link colour by weight" },
    { "render.link_width", K_DOUBLE, "1.5", FIELD(link_width), NULL, GT_LE(0, 64), 0,
      "link width in pixels" },
    { "render.link_raster", K_ENUM, "cpu", FIELD(link_raster), raster_names, ANY, 0,
      "how links are drawn: into a CPU raster layer on all threads (cpu), or one GL line a link (gl)" },
    { "render.particle_raster", K_ENUM, "cpu", FIELD(particle_raster), raster_names, ANY, 0,
      "how particles are drawn: into the CPU raster layer (cpu), or one GL point an agent (gl)" },
    { "render.font", K_PATH, "", FIELD(font), NULL, ANY, F_READ_FILE | F_FROM_CWD,
      "font file for overlays (\"\": DejaVu Sans, found at run time); a relative path is the working "
      "folder's, recorded absolute" },
    { "render.shader_dir", K_PATH, "", FIELD(shader_dir), NULL, ANY, F_READ_DIR | F_FROM_CWD,
      "a folder of *.vert/*.frag shaders read instead of the ones compiled in (\"\": the built-in ones); a "
      "relative path is the working folder's, recorded absolute" },

    { "video.enabled", K_BOOL, "true", FIELD(video), NULL, ANY, 0, "encode movie.mp4 from the frames" },
    { "video.fps", K_INT, "30", FIELD(fps), NULL, IN(1, 1000), 0, "frames per second" },
    { "video.crf", K_INT, "23", FIELD(crf), NULL, IN(0, 51), 0,
      "H.264 constant rate factor (lower is better)" },
    { "video.preset", K_STRING, "ultrafast", FIELD(preset), NULL, ANY, F_NONEMPTY,
      "x264 preset (ultrafast … placebo)" },
    { "video.codec", K_STRING, "libx264", FIELD(codec), NULL, ANY, F_NONEMPTY, "encoder name" },

    { "output.dump_every", K_LONG, "0", FIELD(dump_every), NULL, IN(0, MANY), 0,
      "write a dump (particles/, links/ in the formats of output.format) every this many steps (0: never)" },
    { "output.checkpoint_every", K_LONG, "0", FIELD(checkpoint_every), NULL, IN(0, MANY), 0,
      "write the checkpoint taxis run --resume goes on from every this many steps (0: at the end and on a "
      "signal)" },
    { "output.groups_every", K_LONG, "10", MODEL(groups_every), NULL, IN(0, MANY), 0,
      "count the density groups (groups, ari of series.csv) every this many steps and at every dump (0: at "
      "the "
      "dumps only)" },
    { "output.groups_link", K_DOUBLE, "0.01", MODEL(groups_link), NULL, GT_LE(0, 1), 0,
      "the groups' linking length, as a fraction of the domain's width 2a" },
    { "output.groups_min", K_INT, "10", MODEL(groups_min), NULL, IN(2, 1e9), 0,
      "the least members of a group (and of a structure, for ari)" },
    { "output.format", K_LAYERS, "csv", FIELD(formats), format_names, ANY, F_NONEMPTY,
      "the dumps' formats: csv, vtk (for ParaView)" },

    { "figure.steps", K_STEPS, "", FIELD(montage_steps), NULL, IN(0, MANY), 0,
      "steps shown side by side in the montage" },
    { "figure.columns", K_INT, "0", FIELD(montage_columns), NULL, IN(0, 64), 0,
      "montage columns (0 = automatic)" },
    { "figure.caption", K_STRING, "", FIELD(caption), NULL, ANY, 0,
      "montage caption, wrapped to the figure's width and broken at each newline" },
    { "figure.plots", K_BOOL, "true", FIELD(plots), NULL, ANY, 0, "write plots of the series as PNG" },
    { "figure.dpi", K_DOUBLE, "0", FIELD(figure_dpi), NULL, IN(0, 4800), 0,
      "dots per inch written into the figures' PNGs, which size their fonts in points (0: none)" },
};

#define NKEYS ((int)(sizeof taxis_scene_keys / sizeof taxis_scene_keys[0]))
const int taxis_scene_nkeys = NKEYS;
_Static_assert(sizeof taxis_scene_keys / sizeof taxis_scene_keys[0] <= TAXIS_SCENE_NKEYS,
               "raise TAXIS_SCENE_NKEYS");
_Static_assert(sizeof(enum taxis_boundary) == sizeof(int), "enums are stored as int");

int taxis_scene_key_index(const char *name)
{
    for (int i = 0; i < NKEYS; i++)
        if (strcmp(taxis_scene_keys[i].name, name) == 0) return i;
    return -1;
}

int taxis_scene_key_count(void) { return NKEYS; }

const char *taxis_scene_key_name(int i) { return i >= 0 && i < NKEYS ? taxis_scene_keys[i].name : NULL; }

const char *taxis_scene_key_type(int i)
{
    return i >= 0 && i < NKEYS ? taxis_key_type_ops[taxis_scene_keys[i].type].api : NULL;
}

/* One line a key: its meaning, its default and what it accepts (the bounds as a
 * message says them, the names of a choice or a list), made once. */
static char key_docs[NKEYS][512];
static pthread_once_t key_docs_once = PTHREAD_ONCE_INIT;

static void make_doc(const struct taxis_key *k, char *buf, size_t n)
{
    char what[400] = "";
    int integer = taxis_key_type_ops[k->type].integer;
    if (k->names) {
        char names[360];
        taxis_scene_list_names(names, sizeof names, k->names);
        snprintf(what, sizeof what, "; %s %s", k->type == K_ENUM ? "one of" : "any of", names);
    } else if (k->lo_kind) {
        char b[96];
        snprintf(what, sizeof what, "; %s", taxis_scene_bound_text(k, integer, b, sizeof b));
    }
    snprintf(buf, n, "%s; default %s%s", k->doc, *k->def ? k->def : "empty", what);
}

static void make_docs(void)
{
    for (int i = 0; i < NKEYS; i++) make_doc(&taxis_scene_keys[i], key_docs[i], sizeof key_docs[i]);
}

const char *taxis_scene_key_doc(int i)
{
    if (i < 0 || i >= NKEYS) return NULL;
    pthread_once(&key_docs_once, make_docs);
    return key_docs[i];
}

/* Every key at its default: the table's text applied as --set would apply
 * it (test_scene checks that each one is a valid value). */
void taxis_scene_defaults(struct taxis_scene *s)
{
    const struct taxis_scene_ctx c = { NULL, NULL, 0 };
    memset(s, 0, sizeof *s);
    for (int i = 0; i < NKEYS; i++) {
        const struct taxis_key *k = &taxis_scene_keys[i];
        if (taxis_key_type_ops[k->type].list) taxis_scene_apply_text(s, i, k->def, 0, 0, &c);
        else taxis_scene_apply_scalar(s, i, k->def, 0, 0, 0, &c);
    }
}

/* Edit distance (Levenshtein, an adjacent swap counting one) of a and b,
 * or a large number past 63 characters. */
static int edit_distance(const char *a, const char *b)
{
    enum { M = 64 };
    size_t la = strlen(a), lb = strlen(b);
    if (la >= M || lb >= M) return 1000;
    int d[M][M];
    for (size_t i = 0; i <= la; i++) d[i][0] = (int)i;
    for (size_t j = 0; j <= lb; j++) d[0][j] = (int)j;
    for (size_t i = 1; i <= la; i++)
        for (size_t j = 1; j <= lb; j++) {
            int best = d[i - 1][j - 1] + (a[i - 1] != b[j - 1]);
            if (d[i - 1][j] + 1 < best) best = d[i - 1][j] + 1;
            if (d[i][j - 1] + 1 < best) best = d[i][j - 1] + 1;
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] && d[i - 2][j - 2] + 1 < best)
                best = d[i - 2][j - 2] + 1;
            d[i][j] = best;
        }
    return d[la][lb];
}

/* The word of words[] (NULL-ended) nearest to w, if near enough to be a
 * slip (at most 2 edits, and fewer than half of w's letters); else NULL. */
const char *taxis_scene_nearest_word(const char *w, const char *const *words)
{
    const char *best = NULL;
    int bd = 3;
    int limit = (int)(strlen(w) + 1) / 2;
    for (int k = 0; words[k]; k++) {
        int d = edit_distance(w, words[k]);
        if (d < bd && d <= limit) {
            bd = d;
            best = words[k];
        }
    }
    return best;
}

/* "unknown key" for `dotted` with a suggestion and the section's keys:
 * "unknown key; did you mean `count`? agents keys: count, mass, ..." */
void taxis_scene_unknown_key(const char *dotted, char *buf, size_t n)
{
    const char *dot = strchr(dotted, '.');
    char sec[64];
    size_t sl = dot ? (size_t)(dot - dotted) : 0;
    if (!dot || sl >= sizeof sec) {
        snprintf(buf, n, "unknown key");
        return;
    }
    memcpy(sec, dotted, sl);
    sec[sl] = '\0';
    const char *names[TAXIS_SCENE_NKEYS + 1];
    int m = 0;
    for (int i = 0; i < NKEYS; i++)
        if (!strncmp(taxis_scene_keys[i].name, dotted, sl + 1))
            names[m++] = taxis_scene_keys[i].name + sl + 1;
    names[m] = NULL;
    const char *near = taxis_scene_nearest_word(dot + 1, names);
    size_t len = (size_t)snprintf(buf, n, "unknown key");
    if (near && len < n) len += (size_t)snprintf(buf + len, n - len, "; did you mean `%s`?", near);
    if (len < n) len += (size_t)snprintf(buf + len, n - len, " %s keys:", sec);
    for (int k = 0; k < m && len < n; k++)
        len += (size_t)snprintf(buf + len, n - len, "%s %s", k ? "," : "", names[k]);
}
