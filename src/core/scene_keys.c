/* scene_keys: the scene's keys, one table entry each -- name, type,
 * default, field, bounds -- so that the parser, the checks, the writer and
 * the defaults read the same entry (scene_keys.h). Also looking a key up,
 * and the suggestion for a misspelt one. */
#include "scene_keys.h"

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
static const char *const backend_names[] = { "osmesa", "egl", NULL };
static const char *const raster_names[] = { "cpu", "gl", NULL };
static const char *const cmap_names[] = { "viridis", "magma", "inferno", "greys", NULL };
static const char *const scale_names[] = { "linear", "log", NULL };
static const char *const color_names[] = { "single", "density", "state", "structure", NULL };
/* In the order of the TAXIS_LAYER_* bits. */
static const char *const layer_names[] = { "signal",   "density",    "links", "particles",
                                           "overlays", "structures", NULL };
/* In the order of the TAXIS_FORMAT_* bits. */
static const char *const format_names[] = { "csv", "vtk", NULL };

const char *const taxis_scene_sections[TAXIS_SCENE_NSECTIONS + 1] = {
    "domain", "agents", "signal", "detection", "time", "render", "video", "output", "figure", NULL
};

#define FIELD(f) offsetof(struct taxis_scene, f), sizeof(((struct taxis_scene *)0)->f)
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
    { "name", K_STRING, "scene", FIELD(name), NULL, ANY, F_NONEMPTY | F_FILENAME },

    { "domain.half_width", K_DOUBLE, "0.5", FIELD(half_width), NULL, IN(1e-6, BIG), 0 },
    { "domain.boundary", K_ENUM, "periodic", FIELD(boundary), boundary_names, ANY, 0 },

    { "agents.count", K_LONG, "2500", FIELD(count), NULL, IN(1, 1e9), 0 },
    { "agents.mass", K_DOUBLE, "4e-4", FIELD(mass), NULL, GT_LE(0, BIG), 0 },
    { "agents.diffusivity", K_DOUBLE, "1e-2", FIELD(diffusivity), NULL, IN(0, BIG), 0 },
    { "agents.sensitivity", K_DOUBLE, "0.1", FIELD(sensitivity), NULL, IN(0, BIG), 0 },
    { "agents.neighbours", K_INT, "20", FIELD(neighbours), NULL, IN(1, 1e5), 0 },
    { "agents.h_min", K_DOUBLE, "0", FIELD(h_min), NULL, IN(0, BIG), 0 },
    { "agents.kernel", K_ENUM, "cubic", FIELD(kernel), kernel_names, ANY, 0 },
    { "agents.diffusion_kernel", K_ENUM, "same", FIELD(diffusion_kernel), diffusion_kernel_names, ANY, 0 },
    { "agents.init", K_ENUM, "uniform", FIELD(init), init_names, ANY, 0 },
    { "agents.init_file", K_PATH, "", FIELD(init_file), NULL, ANY, 0 },
    { "agents.disks", K_DISKS, "", FIELD(disks), NULL, ANY, 0 },

    { "signal.patches", K_INT, "100", FIELD(patches), NULL, IN(1, 1e5), 0 },
    { "signal.scheme", K_ENUM, "netlogo", FIELD(scheme), scheme_names, ANY, 0 },
    { "signal.diffusivity", K_DOUBLE, "0.2", FIELD(signal_diffusivity), NULL, IN(0, BIG), 0 },
    { "signal.production", K_DOUBLE, "0.3", FIELD(production), NULL, IN(0, BIG), 0 },
    { "signal.evaporation", K_DOUBLE, "0.1", FIELD(evaporation), NULL, IN(0, BIG), 0 },
    { "signal.gradient", K_ENUM, "plain", FIELD(gradient), gradient_names, ANY, 0 },
    { "signal.deposit", K_ENUM, "agent", FIELD(deposit), deposit_names, ANY, 0 },

    { "detection.enabled", K_BOOL, "false", FIELD(detection), NULL, ANY, 0 },
    { "detection.learning", K_BOOL, "true", FIELD(learning), NULL, ANY, 0 },
    { "detection.learn_after", K_LONG, "40", FIELD(learn_after), NULL, IN(0, MANY), 0 },
    { "detection.lambda", K_DOUBLE, "1", FIELD(lambda), NULL, IN(0, BIG), 0 },
    { "detection.rho", K_DOUBLE, "0.3", FIELD(rho), NULL, IN(0, BIG), 0 },
    { "detection.rho_prime", K_DOUBLE, "0.1", FIELD(rho_prime), NULL, IN(0, BIG), 0 },
    { "detection.threshold_count", K_ENUM, "nu", FIELD(threshold_count), count_names, ANY, 0 },
    { "detection.zone_rule", K_ENUM, "max", FIELD(zone_rule), zone_names, ANY, 0 },
    { "detection.similarity", K_ENUM, "global", FIELD(similarity), similarity_names, ANY, 0 },
    { "detection.pairs", K_ENUM, "all", FIELD(pairs), pairs_names, ANY, 0 },

    { "time.dt", K_DOUBLE, "1e-3", FIELD(dt), NULL, GT_LE(0, BIG), 0 },
    { "time.steps", K_LONG, "1000", FIELD(steps), NULL, IN(0, MANY), 0 },
    { "time.seed", K_ULONG, "1", FIELD(seed), NULL, ANY, 0 },
    { "time.cfl_limit", K_DOUBLE, "1", FIELD(cfl_limit), NULL, GT_LE(0, BIG), 0 },
    { "time.cfl_action", K_ENUM, "stop", FIELD(cfl_action), cfl_names, ANY, 0 },

    { "render.enabled", K_BOOL, "true", FIELD(render), NULL, ANY, 0 },
    { "render.width", K_INT, "512", FIELD(width), NULL, IN(1, 8192), 0 },
    { "render.height", K_INT, "512", FIELD(height), NULL, IN(1, 8192), 0 },
    { "render.every", K_LONG, "10", FIELD(every), NULL, IN(1, MANY), 0 },
    { "render.layers", K_LAYERS, "signal, links, particles, overlays", FIELD(layers), layer_names, ANY, 0 },
    { "render.backend", K_ENUM, "osmesa", FIELD(backend), backend_names, ANY, 0 },
    { "render.png", K_BOOL, "true", FIELD(png), NULL, ANY, 0 },
    { "render.colormap", K_ENUM, "viridis", FIELD(colormap), cmap_names, ANY, 0 },
    { "render.scale", K_ENUM, "linear", FIELD(scale), scale_names, ANY, 0 },
    { "render.range", K_RANGE, "auto", FIELD(range_auto), NULL, ANY, 0 },
    { "render.view", K_VIEW, "all", FIELD(view_all), NULL, ANY, 0 },
    { "render.particle_radius", K_DOUBLE, "0.004", FIELD(particle_radius), NULL, GT_LE(0, BIG), 0 },
    { "render.particle_color", K_ENUM, "structure", FIELD(color_by), color_names, ANY, 0 },
    { "render.particle_rgb", K_RGB, "1, 1, 1", FIELD(particle_rgb), NULL, IN(0, 1), 0 },
    { "render.link_colormap", K_ENUM, "greys", FIELD(link_colormap), cmap_names, ANY, 0 },
    { "render.link_width", K_DOUBLE, "1.5", FIELD(link_width), NULL, GT_LE(0, 64), 0 },
    { "render.link_raster", K_ENUM, "cpu", FIELD(link_raster), raster_names, ANY, 0 },
    { "render.particle_raster", K_ENUM, "cpu", FIELD(particle_raster), raster_names, ANY, 0 },
    { "render.font", K_STRING, "", FIELD(font), NULL, ANY, 0 },
    { "render.shader_dir", K_STRING, "", FIELD(shader_dir), NULL, ANY, 0 },

    { "video.enabled", K_BOOL, "true", FIELD(video), NULL, ANY, 0 },
    { "video.fps", K_INT, "30", FIELD(fps), NULL, IN(1, 1000), 0 },
    { "video.crf", K_INT, "23", FIELD(crf), NULL, IN(0, 51), 0 },
    { "video.preset", K_STRING, "ultrafast", FIELD(preset), NULL, ANY, F_NONEMPTY },
    { "video.codec", K_STRING, "libx264", FIELD(codec), NULL, ANY, F_NONEMPTY },

    { "output.dump_every", K_LONG, "0", FIELD(dump_every), NULL, IN(0, MANY), 0 },
    { "output.checkpoint_every", K_LONG, "0", FIELD(checkpoint_every), NULL, IN(0, MANY), 0 },
    { "output.groups_every", K_LONG, "10", FIELD(groups_every), NULL, IN(0, MANY), 0 },
    { "output.groups_link", K_DOUBLE, "0.01", FIELD(groups_link), NULL, GT_LE(0, 1), 0 },
    { "output.groups_min", K_INT, "10", FIELD(groups_min), NULL, IN(2, 1e9), 0 },
    { "output.format", K_LAYERS, "csv", FIELD(formats), format_names, ANY, F_NONEMPTY },

    { "figure.steps", K_STEPS, "", FIELD(montage_steps), NULL, IN(0, MANY), 0 },
    { "figure.columns", K_INT, "0", FIELD(montage_columns), NULL, IN(0, 64), 0 },
    { "figure.caption", K_STRING, "", FIELD(caption), NULL, ANY, 0 },
    { "figure.plots", K_BOOL, "true", FIELD(plots), NULL, ANY, 0 },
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

/* Every key at its default: the table's text applied as --set would apply
 * it (test_scene checks that each one is a valid value). */
void taxis_scene_defaults(struct taxis_scene *s)
{
    const struct taxis_scene_ctx c = { NULL, NULL, 0 };
    memset(s, 0, sizeof *s);
    for (int i = 0; i < NKEYS; i++) {
        const struct taxis_key *k = &taxis_scene_keys[i];
        if (taxis_scene_is_list_key(k)) taxis_scene_apply_text(s, i, k->def, 0, 0, &c);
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
