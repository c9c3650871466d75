/* scene_validate: the checks that involve several keys (taxis_scene_validate).
 * Each names the key at fault -- at its line, or at the line of the key
 * that made it wrong -- and says the fix. They run in a fixed order, so a
 * scene with several faults always reports the same first one. */
#include "scene_keys.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "model/safefile.h"
#include "model/signal.h"
#include "positions.h"
#include "model/sim_internal.h"
#include "scene/scene_internal.h"

/* Line of key a, or of key b when a was never set (a cross-key error
 * caused by b). */
static int line_of(const struct taxis_scene *s, const char *a, const char *b)
{
    int la = s->key_line[taxis_scene_key_index(a)];
    return la || !b ? la : s->key_line[taxis_scene_key_index(b)];
}

/* A preference and differentiation read the structures detection finds:
 * none without it. */
static int check_behaviour(const struct taxis_scene *s, const struct taxis_scene_ctx *c)
{
    static const char *const names[] = { "none", "closer", "younger", "older", "less_dense", "smaller" };
    if (s->model.prefer != TAXIS_PREFER_NONE && !s->model.detection)
        return taxis_scene_fail(c, line_of(s, "behaviour.prefer", "detection.enabled"), "behaviour.prefer",
                                "%s needs detection.enabled = true (a free agent heads for a structure "
                                "detection found): set detection.enabled: true, or behaviour.prefer: none",
                                names[s->model.prefer]);
    if (s->model.differentiation && !s->model.detection)
        return taxis_scene_fail(c, line_of(s, "differentiation.enabled", "detection.enabled"),
                                "differentiation.enabled",
                                "needs detection.enabled = true (an agent differentiates after "
                                "differentiation.after steps in one structure): set detection.enabled: true, "
                                "or differentiation.enabled: false");
    return 0;
}

/* netlogo reads Ds and beta as per-tick fractions (docs/MODEL.md section 3). */
static int check_netlogo_fractions(const struct taxis_scene *s, const struct taxis_scene_ctx *c)
{
    static const char *const frac[] = { "signal.diffusivity", "signal.evaporation" };
    const double v[2] = { s->model.signal_diffusivity, s->model.evaporation };
    char g[40];
    if (s->model.scheme != TAXIS_SCHEME_NETLOGO) return 0;
    for (int j = 0; j < 2; j++)
        if (v[j] < 0 || v[j] > 1) {
            taxis_scene_fmt_num(g, sizeof g, v[j]);
            return taxis_scene_fail(c, line_of(s, frac[j], "signal.scheme"), frac[j],
                                    "must be in [0, 1] with signal.scheme = netlogo (a fraction per step), "
                                    "got %s",
                                    g);
        }
    return 0;
}

/* pde's production, dt alpha (mass on p) / vol_p, is already a patch
 * density: the per-patch reading is netlogo's alone. And its explicit
 * diffusion needs sub-steps, at most TAXIS_PDE_MAX_SUBSTEPS of them. */
static int check_pde(const struct taxis_scene *s, const struct taxis_scene_ctx *c)
{
    if (s->model.scheme != TAXIS_SCHEME_PDE) return 0;
    if (s->model.deposit == TAXIS_DEPOSIT_PATCH)
        return taxis_scene_fail(c, line_of(s, "signal.deposit", "signal.scheme"), "signal.deposit",
                                "patch needs signal.scheme = netlogo (pde's deposit is already a patch "
                                "density)");
    int k = taxis_model_pde_substeps(&s->model);
    if (k > TAXIS_PDE_MAX_SUBSTEPS)
        return taxis_scene_fail(c, line_of(s, "signal.diffusivity", "signal.scheme"), "signal.diffusivity",
                                "with signal.scheme = pde a step would need %d%s sub-steps (at most %d): "
                                "lower signal.diffusivity or time.dt, or use fewer signal.patches",
                                k, k == INT_MAX ? " or more" : "", TAXIS_PDE_MAX_SUBSTEPS);
    return 0;
}

/* A zone wider than the domain holds every agent: no such scene. A
 * particle disc wider than half the domain draws nothing readable and
 * costs a frame's area per agent. */
static int check_sizes(const struct taxis_scene *s, const struct taxis_scene_ctx *c)
{
    char g[40], h[40];
    if (s->model.h_min > 2 * sqrt(2) * s->model.half_width) {
        taxis_scene_fmt_num(g, sizeof g, s->model.h_min);
        taxis_scene_fmt_num(h, sizeof h, 2 * sqrt(2) * s->model.half_width);
        return taxis_scene_fail(c, line_of(s, "agents.h_min", "domain.half_width"), "agents.h_min",
                                "must be at most the domain's diagonal 2 sqrt(2) a = %s, got %s", h, g);
    }
    if (s->particle_radius > s->model.half_width / 2) {
        taxis_scene_fmt_num(g, sizeof g, s->particle_radius);
        taxis_scene_fmt_num(h, sizeof h, s->model.half_width / 2);
        return taxis_scene_fail(c, line_of(s, "render.particle_radius", "domain.half_width"),
                                "render.particle_radius",
                                "must be at most domain.half_width / 2 = %s, got %s", h, g);
    }
    return 0;
}

/* agents.init = disks has disks, and every disk lies inside the domain. */
static int check_disks_inside(const struct taxis_scene *s, const struct taxis_scene_ctx *c)
{
    if (s->model.init == TAXIS_INIT_DISKS && s->model.ndisks == 0)
        return taxis_scene_fail(c, line_of(s, "agents.disks", "agents.init"), "agents.disks",
                                "agents.init = disks needs at least one disk");
    for (int d = 0; d < s->model.ndisks; d++) {
        const struct taxis_disk *dk = &s->model.disks[d];
        double a = s->model.half_width;
        if (fabs(dk->x) + dk->r > a || fabs(dk->y) + dk->r > a) {
            char x[40], y[40], r[40], g[40];
            taxis_scene_fmt_num(x, sizeof x, dk->x);
            taxis_scene_fmt_num(y, sizeof y, dk->y);
            taxis_scene_fmt_num(r, sizeof r, dk->r);
            taxis_scene_fmt_num(g, sizeof g, a);
            return taxis_scene_fail(
                c, s->disk_line[d] ? s->disk_line[d] : line_of(s, "agents.disks", NULL), "agents.disks",
                "disk %d [%s, %s, %s] is not inside the domain [-%s, %s]^2", d + 1, x, y, r, g, g);
        }
    }
    return 0;
}

/* agents.init = file: the file opens and its header has x and y. */
static int check_init_file(const struct taxis_scene *s, const struct taxis_scene_ctx *c)
{
    const char *k = "agents.init_file";
    int line = line_of(s, k, "agents.init");
    char head[4096];
    FILE *f;

    if (s->model.init != TAXIS_INIT_FILE) return 0;
    if (!s->model.init_file[0])
        return taxis_scene_fail(c, line, k, "agents.init = file needs an init_file (CSV with x,y columns)");
    char why[TAXIS_PATH_MAX + 80];
    if (taxis_path_readable(s->model.init_file, TAXIS_READ_FILE, why, sizeof why))
        return taxis_scene_fail(c, line, k, "%s", why);
    f = taxis_fopen_regular(s->model.init_file);
    if (!f)
        return taxis_scene_fail(c, line, k, "cannot open '%s': %s", s->model.init_file,
                                taxis_open_why(errno));
    if (!fgets(head, sizeof head, f)) head[0] = '\0';
    fclose(f);

    int cx, cy;
    if (taxis_positions_header(head, &cx, &cy) != 0)
        return taxis_scene_fail(c, line, k, "'%s' has no x,y header columns", s->model.init_file);
    return 0;
}

/* figure.steps within time.steps; the message gives both fixes: the steps
 * that are within the run, or enough steps for the last. */
static int check_figure_steps(const struct taxis_scene *s, const struct taxis_scene_ctx *c)
{
    for (int j = 0; j < s->nmontage; j++) {
        if (s->montage_steps[j] <= s->model.steps) continue;
        char kept[256] = "";
        size_t len = 0;
        long last = 0;
        for (int k = 0; k < s->nmontage; k++)
            if (s->montage_steps[k] > last) last = s->montage_steps[k];
        for (int k = 0; k < s->nmontage && len < sizeof kept; k++)
            if (s->montage_steps[k] <= s->model.steps)
                len += (size_t)snprintf(kept + len, sizeof kept - len, "%s%ld", len ? "," : "",
                                        s->montage_steps[k]);
        return taxis_scene_fail(c, s->montage_line[j] ? s->montage_line[j] : line_of(s, "figure.steps", NULL),
                                "figure.steps",
                                "%ld is past time.steps = %ld: set time.steps to %ld or more, "
                                "or keep figure.steps within the run (--set figure.steps=%s)",
                                s->montage_steps[j], s->model.steps, last, len ? kept : "");
    }
    return 0;
}

/* render.view's window inside the domain; render.scale = log with a
 * range that is positive. */
static int check_view_and_range(const struct taxis_scene *s, const struct taxis_scene_ctx *c)
{
    char g[40], h[40];
    if (!s->view_all && (s->view_half > s->model.half_width || fabs(s->view_x) > s->model.half_width ||
                         fabs(s->view_y) > s->model.half_width)) {
        char x[40], y[40];
        taxis_scene_fmt_num(x, sizeof x, s->view_x);
        taxis_scene_fmt_num(y, sizeof y, s->view_y);
        taxis_scene_fmt_num(g, sizeof g, s->view_half);
        taxis_scene_fmt_num(h, sizeof h, s->model.half_width);
        return taxis_scene_fail(c, line_of(s, "render.view", NULL), "render.view",
                                "[%s, %s, %s]: the centre must lie in the domain and the half width be "
                                "<= a = %s",
                                x, y, g, h);
    }
    if (s->scale == TAXIS_SCALE_LOG && !s->range_auto && !(s->range_lo > 0)) {
        taxis_scene_fmt_num(g, sizeof g, s->range_lo);
        taxis_scene_fmt_num(h, sizeof h, s->range_hi);
        return taxis_scene_fail(c, line_of(s, "render.range", "render.scale"), "render.range",
                                "with render.scale = log, lo must be > 0, got [%s, %s]", g, h);
    }
    return 0;
}

int taxis_scene_validate(const struct taxis_scene *s, char *err, size_t errlen)
{
    const struct taxis_scene_ctx c = { s->path, err, errlen };
    for (int i = 0; i < taxis_scene_nkeys; i++)
        if (taxis_scene_check_key(s, i, &c) < 0) return TAXIS_E_VALUE;
    if (check_behaviour(s, &c) < 0 || check_netlogo_fractions(s, &c) < 0 || check_pde(s, &c) < 0 ||
        check_sizes(s, &c) < 0 || check_disks_inside(s, &c) < 0 || check_init_file(s, &c) < 0 ||
        check_figure_steps(s, &c) < 0 || check_view_and_range(s, &c) < 0)
        return TAXIS_E_VALUE;
    return TAXIS_OK;
}
