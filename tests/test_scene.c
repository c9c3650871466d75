/* test_scene: defaults, round trip through write/load, every kind of bad
 * value (file:line: key: message), --set overrides, derived numbers. */
#include "scene/scene_internal.h"

#include "scene/scene_keys.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"

static char dir[256];

static struct taxis_scene sa, sb; /* large: static */

static char written[32][64];
static int nwritten;

static void remember(const char *name)
{
    for (int i = 0; i < nwritten; i++)
        if (!strcmp(written[i], name)) return;
    if (nwritten < 32) snprintf(written[nwritten++], sizeof written[0], "%s", name);
}

static const char *write_file(const char *name, const char *text)
{
    remember(name);
    static char path[8][512];
    static int turn;
    char *p = path[turn++ % 8];
    snprintf(p, 512, "%s/%s", dir, name);
    FILE *f = fopen(p, "w");
    if (!f) {
        perror(p);
        exit(2);
    }
    fputs(text, f);
    fclose(f);
    return p;
}

/* Load text as a scene; expect failure at line (0: no line, -1: --set)
 * naming key, with msg in the message. */
static void expect_error(int at, const char *text, const char *const *sets, int nsets, int line,
                         const char *key, const char *msg)
{
    char err[2048], want[1024];
    const char *path = write_file("bad.yaml", text);
    int rc = taxis_scene_load(&sa, path, sets, nsets, err, sizeof err);
    CHECKF(rc == -1, "(test at line %d) load accepted:\n%s", at, text);
    if (rc != -1) return;
    if (line == TAXIS_LINE_SET) snprintf(want, sizeof want, "--set: %s: ", key);
    else if (line > 0) snprintf(want, sizeof want, "%s:%d: %s: ", path, line, key);
    else snprintf(want, sizeof want, "%s: %s: ", path, key);
    CHECKF(strncmp(err, want, strlen(want)) == 0, "(test at line %d) got '%s', want prefix '%s'", at, err,
           want);
    CHECKF(strstr(err, msg) != NULL, "(test at line %d) got '%s', want '%s' in it", at, err, msg);
}

#define BAD(text, line, key, msg) expect_error(__LINE__, text, NULL, 0, line, key, msg)

static void test_defaults(void)
{
    char err[1024];
    const char *path = write_file("fig3.yaml", "# nothing but defaults\n");
    int rc = taxis_scene_load(&sa, path, NULL, 0, err, sizeof err);
    CHECKF(rc == 0, "%s", err);
    CHECKF(strcmp(sa.name, "fig3") == 0, "name %s", sa.name);
    CHECKF(strcmp(sa.path, path) == 0, "path %s", sa.path);
    CHECKF(sa.model.half_width == 0.5 && sa.model.boundary == TAXIS_PERIODIC, "domain");
    CHECKF(sa.model.count == 2500 && sa.model.mass == 4e-4 && sa.model.diffusivity == 1e-2 &&
               sa.model.sensitivity == 0.1,
           "agents");
    CHECKF(sa.model.neighbours == 20 && sa.model.h_min == 0 && sa.model.kernel == TAXIS_KERNEL_CUBIC &&
               sa.model.init == TAXIS_INIT_UNIFORM && sa.model.init_file[0] == '\0' && sa.model.ndisks == 0,
           "agents 2");
    CHECKF(sa.model.patches == 100 && sa.model.scheme == TAXIS_SCHEME_NETLOGO &&
               sa.model.signal_diffusivity == 0.2 && sa.model.production == 0.3 &&
               sa.model.evaporation == 0.1 && sa.model.gradient == TAXIS_GRADIENT_PLAIN &&
               sa.model.deposit == TAXIS_DEPOSIT_AGENT,
           "signal");
    CHECKF(!sa.model.detection && sa.model.learning && sa.model.learn_after == 40 && sa.model.lambda == 1 &&
               sa.model.rho == 0.3 && sa.model.rho_prime == 0.1 &&
               sa.model.threshold_count == TAXIS_THRESHOLD_NU && sa.model.zone_rule == TAXIS_ZONE_MAX,
           "detection");
    CHECKF(sa.model.dt == 1e-3 && sa.model.steps == 1000 && sa.model.seed == 1 && sa.model.cfl_limit == 1 &&
               sa.model.cfl_action == TAXIS_CFL_STOP,
           "time");
    CHECKF(sa.render && sa.width == 512 && sa.height == 512 && sa.every == 10, "render");
    CHECKF(sa.layers ==
               (TAXIS_LAYER_SIGNAL | TAXIS_LAYER_LINKS | TAXIS_LAYER_PARTICLES | TAXIS_LAYER_OVERLAYS),
           "layers %u", sa.layers);
    CHECKF(sa.backend == TAXIS_BACKEND_OSMESA && sa.png && sa.colormap == TAXIS_CMAP_VIRIDIS &&
               sa.scale == TAXIS_SCALE_LINEAR && sa.range_auto && sa.particle_radius == 0.004 &&
               sa.color_by == TAXIS_COLOR_STRUCTURE && sa.particle_rgb[0] == 1 && sa.particle_rgb[1] == 1 &&
               sa.particle_rgb[2] == 1 && sa.link_colormap == TAXIS_CMAP_GREYS && sa.link_width == 1.5 &&
               !sa.font[0] && !sa.shader_dir[0],
           "render 2");
    CHECKF(sa.video && sa.fps == 30 && sa.crf == 23 && !strcmp(sa.preset, "ultrafast") &&
               !strcmp(sa.codec, "libx264"),
           "video");
    CHECKF(sa.dump_every == 0 && sa.nmontage == 0 && sa.montage_columns == 0 && !sa.caption[0] && sa.plots,
           "output/figure");

    /* No file at all: defaults, and the same struct as taxis_scene_defaults. */
    rc = taxis_scene_load(&sa, NULL, NULL, 0, err, sizeof err);
    taxis_scene_defaults(&sb);
    CHECKF(rc == 0 && memcmp(&sa, &sb, sizeof sa) == 0, "load(NULL) differs from defaults: %s", err);
    CHECKF(taxis_scene_validate(&sb, err, sizeof err) == 0, "defaults invalid: %s", err);
    CHECKF(sb.model.diffusion_kernel == TAXIS_KERNEL_SAME && sb.checkpoint_every == 0 &&
               sb.formats == TAXIS_FORMAT_CSV && sb.view_all && sb.range_auto &&
               sb.link_raster == TAXIS_LINK_RASTER_CPU && sb.particle_raster == TAXIS_LINK_RASTER_CPU,
           "defaults 2");

    /* Each key's default in the table is a value the key accepts, and the
     * one the defaults hold: applied as --set, it leaves them as they were
     * (but for the line it was set at). */
    for (int i = 0; i < taxis_scene_nkeys; i++) {
        const struct taxis_key *k = &taxis_scene_keys[i];
        char set[512];
        snprintf(set, sizeof set, "%s=%s", k->name, k->def);
        sa = sb;
        rc = taxis_scene_assign(&sa, set, err, sizeof err);
        CHECKF(rc == 0, "default of %s: %s", k->name, err);
        CHECKF(sa.key_line[i] == TAXIS_LINE_SET, "%s: line %d", k->name, sa.key_line[i]);
        sa.key_line[i] = 0;
        CHECKF(memcmp(&sa, &sb, sizeof sa) == 0, "default of %s ('%s') is not what the defaults hold",
               k->name, k->def);
    }

    /* An empty section and an explicit name. */
    path = write_file("other.scene.yaml", "name: my-run\nrender:\nvideo: {}\n");
    rc = taxis_scene_load(&sa, path, NULL, 0, err, sizeof err);
    CHECKF(rc == 0 && !strcmp(sa.name, "my-run"), "%s / %s", err, sa.name);
    path = write_file("other.scene.yaml", "render: {width: 64}\n");
    rc = taxis_scene_load(&sa, path, NULL, 0, err, sizeof err);
    CHECKF(rc == 0 && !strcmp(sa.name, "other.scene") && sa.width == 64, "%s / %s", err, sa.name);
}

/* Compare the scene keys of two scenes (not path or the line bookkeeping). */
static int same_keys(const struct taxis_scene *a, const struct taxis_scene *b)
{
    static struct taxis_scene x, y;
    x = *a;
    y = *b;
    memset(x.path, 0, sizeof x.path);
    memset(y.path, 0, sizeof y.path);
    memset(x.key_line, 0, sizeof x.key_line);
    memset(y.key_line, 0, sizeof y.key_line);
    memset(x.disk_line, 0, sizeof x.disk_line);
    memset(y.disk_line, 0, sizeof y.disk_line);
    memset(x.montage_line, 0, sizeof x.montage_line);
    memset(y.montage_line, 0, sizeof y.montage_line);
    return memcmp(&x, &y, sizeof x) == 0;
}

static void test_roundtrip(void)
{
    char err[1024], text[4096], initpath[600];
    write_file("init.csv", "id,x,y\n0,0.1,0.2\n1,-0.1,0.3\n");
    snprintf(text, sizeof text,
             "name: full \"quoted\" \\ name\n"
             "domain: {half_width: 0.75, boundary: reflect}\n"
             "agents:\n"
             "  count: 1403\n  mass: 2.0e-4\n  diffusivity: 0.001\n  sensitivity: 0\n"
             "  neighbours: 12\n  h_min: 0.12\n  kernel: wendland\n  init: file\n"
             "  init_file: init.csv\n"
             "  disks:\n    - [-0.2, 0.1, 0.15]\n    - {x: 0.3, y: -0.3, r: 0.1}\n"
             "signal:\n  patches: 33\n  scheme: pde\n  diffusivity: 2.5\n  production: 0.7\n"
             "  evaporation: 3\n  gradient: difference\n"
             "detection:\n  enabled: yes\n  learning: off\n  learn_after: 7\n  lambda: 0.5\n"
             "  rho: 0.25\n  rho_prime: 0.05\n  threshold_count: zone\n  zone_rule: min\n"
             "time:\n  dt: 0.0001\n  steps: 300\n  seed: 18446744073709551\n  cfl_limit: 0.5\n"
             "  cfl_action: clamp\n"
             "render:\n  enabled: false\n  width: 320\n  height: 200\n  every: 5\n"
             "  layers: [density, particles]\n  backend: egl\n  png: 0\n  colormap: magma\n"
             "  scale: log\n  range: [0.001, 7.5]\n  view: [0.1, -0.2, 0.05]\n  particle_radius: 0.01\n"
             "  particle_color: single\n  particle_rgb: [1, 0.5, 0.1]\n  link_colormap: inferno\n"
             "  link_width: 2\n  font: /usr/share/fonts/x.ttf\n  shader_dir: 'shaders dir'\n"
             "video:\n  enabled: no\n  fps: 24\n  crf: 0\n  preset: slow\n  codec: libx265\n"
             "output:\n  dump_every: 50\n"
             "figure:\n  steps: [0, 50, 300]\n  columns: 3\n  caption: \"a: b, c\"\n  plots: false\n");
    const char *path = write_file("full.yaml", text);
    int rc = taxis_scene_load(&sa, path, NULL, 0, err, sizeof err);
    CHECKF(rc == 0, "full scene: %s", err);
    if (rc != 0) return;
    snprintf(initpath, sizeof initpath, "%s/init.csv", dir);
    CHECKF(!strcmp(sa.model.init_file, initpath), "init_file %s, want %s", sa.model.init_file, initpath);
    CHECKF(!strcmp(sa.name, "full \"quoted\" \\ name"), "name %s", sa.name);
    CHECKF(sa.model.half_width == 0.75 && sa.model.boundary == TAXIS_REFLECT && sa.model.count == 1403 &&
               sa.model.mass == 2e-4 && sa.model.kernel == TAXIS_KERNEL_WENDLAND &&
               sa.model.init == TAXIS_INIT_FILE,
           "values 1");
    CHECKF(sa.model.ndisks == 2 && sa.model.disks[1].x == 0.3 && sa.model.disks[1].y == -0.3 &&
               sa.model.disks[1].r == 0.1,
           "disks");
    CHECKF(sa.model.detection == 1 && sa.model.learning == 0 && sa.model.seed == 18446744073709551UL,
           "values 2");
    CHECKF(sa.layers == (TAXIS_LAYER_DENSITY | TAXIS_LAYER_PARTICLES) && !sa.range_auto &&
               sa.range_lo == 0.001 && sa.range_hi == 7.5 && sa.particle_rgb[1] == 0.5 && !sa.view_all &&
               sa.view_x == 0.1 && sa.view_y == -0.2 && sa.view_half == 0.05,
           "render values");
    CHECKF(sa.nmontage == 3 && sa.montage_steps[2] == 300 && !strcmp(sa.caption, "a: b, c") &&
               !strcmp(sa.shader_dir, "shaders dir"),
           "figure values");
    CHECKF(sa.key_line[0] == 1, "line of name %d", sa.key_line[0]);

    /* Values that need all 17 digits. */
    sa.model.dt = 0.1 + 0.2;
    sa.model.mass = 1.0 / 3.0;
    sa.range_hi = 1e300;

    const char *out = write_file("resolved.yaml", "");
    FILE *f = fopen(out, "w");
    CHECKF(f && taxis_scene_write(&sa, f) == 0, "write");
    fclose(f);
    rc = taxis_scene_load(&sb, out, NULL, 0, err, sizeof err);
    CHECKF(rc == 0, "reload: %s", err);
    CHECKF(same_keys(&sa, &sb), "round trip differs (see %s)", out);

    /* Defaults round-trip too (empty lists, auto range, empty strings). */
    taxis_scene_defaults(&sa);
    f = fopen(out, "w");
    taxis_scene_write(&sa, f);
    fclose(f);
    rc = taxis_scene_load(&sb, out, NULL, 0, err, sizeof err);
    CHECKF(rc == 0 && same_keys(&sa, &sb), "defaults round trip: %s", err);

    /* render.layers: [] draws nothing. */
    path = write_file("nolayers.yaml", "render:\n  layers: []\n");
    rc = taxis_scene_load(&sa, path, NULL, 0, err, sizeof err);
    CHECKF(rc == 0 && sa.layers == 0, "layers [] -> %u: %s", sa.layers, err);

    /* Booleans in every spelling. */
    static const char *const t[] = { "true", "yes", "on", "1", "True", "YES" };
    static const char *const fl[] = { "false", "no", "off", "0", "False", "OFF" };
    for (int i = 0; i < 6; i++) {
        snprintf(text, sizeof text, "render:\n  enabled: %s\nvideo:\n  enabled: %s\n", fl[i], t[i]);
        path = write_file("bool.yaml", text);
        rc = taxis_scene_load(&sa, path, NULL, 0, err, sizeof err);
        CHECKF(rc == 0 && sa.render == 0 && sa.video == 1, "booleans %s/%s: %s", t[i], fl[i], err);
    }
    /* Integers written as exact floats, lists written as one string. */
    path = write_file("misc.yaml", "time: {steps: 1e3}\nrender:\n  layers: particles, links\n"
                                   "figure: {steps: '10, 20'}\n");
    rc = taxis_scene_load(&sa, path, NULL, 0, err, sizeof err);
    CHECKF(rc == 0 && sa.model.steps == 1000 && sa.layers == (TAXIS_LAYER_PARTICLES | TAXIS_LAYER_LINKS) &&
               sa.nmontage == 2 && sa.montage_steps[1] == 20,
           "misc: %s", err);
    path = write_file("misc.yaml", "agents:\n  disks:\n    - 0.1, 0.1, 0.05\n    - {r: 0.1, x: 0, y: 0}\n");
    rc = taxis_scene_load(&sa, path, NULL, 0, err, sizeof err);
    CHECKF(rc == 0 && sa.model.ndisks == 2 && sa.model.disks[0].r == 0.05 && sa.model.disks[1].r == 0.1 &&
               sa.disk_line[1] == 4,
           "disks as text: %s", err);
}

static void test_errors(void)
{
    char text[8192];

    BAD("domain:\n  half_width: 0.5\nrendr:\n  width: 5\n", 3, "rendr", "unknown key");
    BAD("agents:\n  count: 10\n  cont: 5\n", 3, "agents.cont", "unknown key");
    BAD("agents:\n  count: 10\n  count: 5\n", 3, "agents.count", "duplicate key");
    BAD("agents:\n  count: abc\n", 2, "agents.count", "expected an integer, got 'abc'");
    BAD("agents:\n  count: 2.5\n", 2, "agents.count", "expected an integer, got '2.5'");
    BAD("agents:\n  mass: heavy\n", 2, "agents.mass", "expected a number, got 'heavy'");
    BAD("agents:\n  mass: [1, 2]\n", 2, "agents.mass", "expected a number, got a list");
    BAD("agents: 5\n", 1, "agents", "expected a mapping");
    BAD("render:\n  enabled: maybe\n", 2, "render.enabled", "expected true or false, got 'maybe'");
    BAD("agents:\n  count: 0\n", 2, "agents.count", "must be in 1..1000000000, got 0");
    BAD("agents:\n  neighbours: 0\n", 2, "agents.neighbours", "must be in 1..100000, got 0");
    BAD("agents:\n  mass: 0\n", 2, "agents.mass", "must be in (0, 1e+06], got 0");
    BAD("agents:\n  mass: -1\n", 2, "agents.mass", "must be in (0, 1e+06], got -1");
    BAD("\n\nagents:\n  diffusivity: -0.1\n", 4, "agents.diffusivity", "must be in [0, 1e+06], got -0.1");
    BAD("agents:\n  sensitivity: -1\n", 2, "agents.sensitivity", "must be in [0, 1e+06], got -1");
    BAD("agents:\n  h_min: -1\n", 2, "agents.h_min", "must be in [0, 1e+06], got -1");
    BAD("signal:\n  production: -1\n", 2, "signal.production", "must be in [0, 1e+06], got -1");
    BAD("signal:\n  scheme: pde\n  diffusivity: -1\n", 3, "signal.diffusivity",
        "must be in [0, 1e+06], got -1");
    BAD("signal:\n  scheme: pde\n  evaporation: -1\n", 3, "signal.evaporation",
        "must be in [0, 1e+06], got -1");
    BAD("signal:\n  diffusivity: 1.5\n", 2, "signal.diffusivity",
        "must be in [0, 1] with signal.scheme = netlogo");
    BAD("signal:\n  scheme: netlogo\n  evaporation: 2\n", 3, "signal.evaporation", "must be in [0, 1]");
    BAD("render:\n  view: [0, 0]\n", 2, "render.view", "expected all or [x, y, half], got 2 numbers");
    BAD("render:\n  view: whole\n", 2, "render.view", "expected all or [x, y, half], got 'whole'");
    BAD("render:\n  view: [0, 0, 0]\n", 2, "render.view", "half width must be > 0, got 0");
    BAD("render:\n  view: [0.6, 0, 0.1]\n", 2, "render.view", "the centre must lie in the domain");
    BAD("render:\n  view: [0, 0, 0.7]\n", 2, "render.view", "half width be <= a = 0.5");
    BAD("signal:\n  deposit: patches\n", 2, "signal.deposit", "expected one of agent, patch, got 'patches'");
    BAD("signal:\n  deposit: patch\n  scheme: pde\n", 2, "signal.deposit",
        "patch needs signal.scheme = netlogo");
    BAD("signal:\n  patches: 0\n", 2, "signal.patches", "must be in 1..100000, got 0");
    BAD("signal:\n  scheme: upwind\n", 2, "signal.scheme", "expected one of netlogo, pde, got 'upwind'");
    BAD("domain:\n  boundary: torus\n", 2, "domain.boundary", "expected one of periodic, reflect");
    BAD("domain:\n  half_width: 0\n", 2, "domain.half_width", "must be in [1e-06, 1e+06], got 0");
    BAD("time:\n  dt: 0\n", 2, "time.dt", "must be in (0, 1e+06], got 0");
    BAD("time:\n  dt: -1e-3\n", 2, "time.dt", "must be in (0, 1e+06], got -0.001");
    BAD("time:\n  steps: -1\n", 2, "time.steps", "must be in 0..1000000000000000, got -1");
    BAD("time:\n  seed: -1\n", 2, "time.seed", "must be >= 0");
    BAD("time:\n  cfl_limit: 0\n", 2, "time.cfl_limit", "must be in (0, 1e+06], got 0");
    BAD("time:\n  cfl_action: ignore\n", 2, "time.cfl_action", "stop, clamp, warn");
    BAD("detection:\n  rho: -0.3\n", 2, "detection.rho", "must be in [0, 1e+06], got -0.3");
    BAD("detection:\n  rho_prime: -0.1\n", 2, "detection.rho_prime", "must be in [0, 1e+06], got -0.1");
    BAD("detection:\n  lambda: -1\n", 2, "detection.lambda", "must be in [0, 1e+06], got -1");
    BAD("detection:\n  learn_after: -1\n", 2, "detection.learn_after",
        "must be in 0..1000000000000000, got -1");
    BAD("detection:\n  threshold_count: all\n", 2, "detection.threshold_count", "nu, zone");
    BAD("render:\n  width: 0\n", 2, "render.width", "must be in 1..8192, got 0");
    BAD("render:\n  width: 512\n  height: 8193\n", 3, "render.height", "must be in 1..8192, got 8193");
    BAD("render:\n  every: 0\n", 2, "render.every", "must be in 1..1000000000000000, got 0");
    BAD("render:\n  particle_radius: 0\n", 2, "render.particle_radius", "must be in (0, 1e+06], got 0");
    BAD("render:\n  range: [5, 1]\n", 2, "render.range", "lo must be < hi");
    BAD("render:\n  range: [1, 1]\n", 2, "render.range", "lo must be < hi");
    BAD("render:\n  range: automatic\n", 2, "render.range", "expected auto or [lo, hi]");
    BAD("render:\n  range: [1, 2, 3]\n", 2, "render.range", "expected auto or [lo, hi]");
    BAD("render:\n  scale: log\n  range: [0, 1]\n", 3, "render.range", "lo must be > 0");
    BAD("render:\n  colormap: jet\n", 2, "render.colormap", "viridis, magma, inferno, greys");
    BAD("render:\n  particle_color: rainbow\n", 2, "render.particle_color",
        "single, density, state, structure");
    BAD("render:\n  layers:\n    - signal\n    - glow\n", 4, "render.layers",
        "expected one of signal, density, links, particles, overlays, structures, paths, got 'glow'");
    BAD("render:\n  particle_rgb: [1, 1.5, 0]\n", 2, "render.particle_rgb", "must be in [0, 1]");
    BAD("render:\n  particle_rgb: [1, 1]\n", 2, "render.particle_rgb", "expected [r, g, b]");
    BAD("video:\n  fps: 0\n", 2, "video.fps", "must be in 1..1000, got 0");
    BAD("video:\n  crf: 52\n", 2, "video.crf", "must be in 0..51, got 52");
    BAD("video:\n  crf: -1\n", 2, "video.crf", "must be in 0..51, got -1");
    BAD("video:\n  codec: ''\n", 2, "video.codec", "must not be empty");
    BAD("output:\n  dump_every: -1\n", 2, "output.dump_every", "must be in 0..1000000000000000, got -1");
    BAD("figure:\n  steps: [0, -5]\n", 2, "figure.steps", "must be >= 0, got -5");
    BAD("time:\n  steps: 100\nfigure:\n  steps:\n    - 50\n    - 200\n", 6, "figure.steps",
        "200 is past time.steps = 100");
    BAD("figure:\n  steps: [1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16,17]\n", 2, "figure.steps",
        "at most 16 entries, got 17");
    BAD("figure:\n  columns: -1\n", 2, "figure.columns", "must be in 0..64, got -1");
    BAD("agents:\n  init: disks\n", 2, "agents.disks", "needs at least one disk");
    BAD("agents:\n  init: disks\n  disks: []\n", 3, "agents.disks", "needs at least one disk");
    BAD("agents:\n  init: disks\n  disks:\n    - [0, 0, 0.1]\n    - [0.45, 0, 0.1]\n", 5, "agents.disks",
        "disk 2 [0.45, 0, 0.1] is not inside the domain");
    BAD("domain: {half_width: 0.2}\nagents:\n  disks: [[0, 0, 0.3]]\n", 3, "agents.disks",
        "not inside the domain");
    BAD("agents:\n  disks:\n    - [0, 0, -0.1]\n", 3, "agents.disks", "radius must be > 0");
    BAD("agents:\n  disks:\n    - [0, 0]\n", 3, "agents.disks", "expected [x, y, r]");
    BAD("agents:\n  disks:\n    - {x: 0, y: 0}\n", 3, "agents.disks", "missing r");
    BAD("agents:\n  disks:\n    - [0, zero, 0.1]\n", 3, "agents.disks", "expected a number, got 'zero'");
    BAD("agents:\n  init: circle\n", 2, "agents.init", "uniform, disks, file");
    BAD("agents:\n  init: file\n", 2, "agents.init_file", "needs an init_file");
    BAD("agents:\n  init: file\n  init_file: no-such-file.csv\n", 3, "agents.init_file", "cannot open");
    write_file("noheader.csv", "a,b\n0.1,0.2\n");
    BAD("agents:\n  init_file: noheader.csv\n  init: file\n", 2, "agents.init_file",
        "has no x,y header columns");
    BAD("name: a/b\n", 1, "name", "must be a plain file name");
    BAD("agents:\n  count: [1\n", 3, "yaml", "");

    /* More than TAXIS_MAX_DISKS disks. */
    size_t n = (size_t)snprintf(text, sizeof text, "agents:\n  disks:\n");
    for (int i = 0; i < TAXIS_MAX_DISKS + 1; i++)
        n += (size_t)snprintf(text + n, sizeof text - n, "    - [0, 0, 0.01]\n");
    BAD(text, 2, "agents.disks", "at most 64 disks, got 65");
}

static void test_set(void)
{
    char err[1024], cwd[512], want[700];
    const char *path = write_file("base.yaml", "agents:\n  count: 100\nsignal:\n  scheme: pde\n"
                                               "  diffusivity: 3\n");
    const char *sets[] = { "agents.count=200",
                           "render.layers=particles,links",
                           "render.range=0,5",
                           "figure.steps=100,500",
                           "agents.disks=0,0,0.1; 0.2,0.2,0.1",
                           "detection.enabled=on",
                           "figure.caption=x",
                           "video.preset=\"medium\"" };
    int rc = taxis_scene_load(&sa, path, sets, 8, err, sizeof err);
    CHECKF(rc == 0, "%s", err);
    CHECKF(sa.model.count == 200, "count %ld", sa.model.count);
    CHECKF(sa.layers == (TAXIS_LAYER_PARTICLES | TAXIS_LAYER_LINKS), "layers %u", sa.layers);
    CHECKF(!sa.range_auto && sa.range_lo == 0 && sa.range_hi == 5, "range");
    CHECKF(sa.nmontage == 2 && sa.montage_steps[0] == 100 && sa.montage_steps[1] == 500, "steps");
    CHECKF(sa.model.ndisks == 2 && sa.model.disks[1].x == 0.2 && sa.model.disks[1].r == 0.1, "disks");
    CHECKF(sa.model.detection == 1, "detection");
    CHECKF(!strcmp(sa.caption, "x") && !strcmp(sa.preset, "medium"), "caption/preset");
    CHECKF(sa.key_line[1] == 0, "untouched key has line %d", sa.key_line[1]);

    /* taxis_scene_set on its own; a rejected value leaves the scene alone. */
    CHECKF(taxis_scene_assign(&sa, "video.preset=\"medium\"", err, sizeof err) == 0 &&
               !strcmp(sa.preset, "medium"),
           "%s", err);
    CHECKF(taxis_scene_assign(&sa, "render.range=auto", err, sizeof err) == 0 && sa.range_auto, "%s", err);
    CHECKF(taxis_scene_assign(&sa, "render.layers=", err, sizeof err) == 0 && sa.layers == 0, "%s", err);
    CHECKF(taxis_scene_assign(&sa, "agents.count=0", err, sizeof err) == -1 && sa.model.count == 200,
           "count=0 accepted");
    CHECKF(!strcmp(err, "--set: agents.count: must be in 1..1000000000, got 0"), "message '%s'", err);
    CHECKF(taxis_scene_assign(&sa, "agents.count", err, sizeof err) == -1, "no '='");
    CHECKF(strstr(err, "expected KEY=VALUE"), "%s", err);

    /* init_file from --set is relative to the cwd. */
    if (getcwd(cwd, sizeof cwd)) {
        CHECKF(taxis_scene_assign(&sa, "agents.init_file=data/x.csv", err, sizeof err) == 0, "%s", err);
        snprintf(want, sizeof want, "%s/data/x.csv", cwd);
        CHECKF(!strcmp(sa.model.init_file, want), "init_file %s, want %s", sa.model.init_file, want);
    }

    const char *s1[] = { "agents.count=0" };
    expect_error(__LINE__, "", s1, 1, TAXIS_LINE_SET, "agents.count", "must be in 1..1000000000, got 0");
    const char *s2[] = { "agents.cnt=5" };
    expect_error(__LINE__, "", s2, 1, TAXIS_LINE_SET, "agents.cnt", "unknown key");
    const char *s3[] = { "agents.count=abc" };
    expect_error(__LINE__, "", s3, 1, TAXIS_LINE_SET, "agents.count", "expected an integer, got 'abc'");
    const char *s4[] = { "render.layers=particles,sparkles" };
    expect_error(__LINE__, "", s4, 1, TAXIS_LINE_SET, "render.layers", "got 'sparkles'");
    const char *s5[] = { "signal.diffusivity=2" };
    expect_error(__LINE__, "", s5, 1, TAXIS_LINE_SET, "signal.diffusivity", "must be in [0, 1]");
    /* Cross-key: the file's Ds = 3 is fine for pde, not once --set picks netlogo:
     * the offending key keeps its file line. */
    const char *s6[] = { "signal.scheme=netlogo" };
    expect_error(__LINE__, "signal:\n  scheme: pde\n  diffusivity: 3\n", s6, 1, 3, "signal.diffusivity",
                 "must be in [0, 1]");
    /* the per-patch deposit is netlogo's: pde chosen by --set names the deposit's line */
    const char *s11[] = { "signal.scheme=pde" };
    expect_error(__LINE__, "signal:\n  deposit: patch\n", s11, 1, 2, "signal.deposit",
                 "patch needs signal.scheme = netlogo");
    const char *s7[] = { "time.steps=100" };
    expect_error(__LINE__, "figure:\n  steps: [10, 200]\n", s7, 1, 2, "figure.steps",
                 "200 is past time.steps = 100");
    const char *s8[] = { "agents.disks=0,0" };
    expect_error(__LINE__, "", s8, 1, TAXIS_LINE_SET, "agents.disks", "expected x,y,r");
    const char *s9[] = { "render.range=3,1" };
    expect_error(__LINE__, "", s9, 1, TAXIS_LINE_SET, "render.range", "lo must be < hi");
    const char *s10[] = { "render.width=big" };
    expect_error(__LINE__, "", s10, 1, TAXIS_LINE_SET, "render.width", "expected an integer, got 'big'");
}

/* A value of key k other than its default, within its bounds. */
static void other_value(const struct taxis_key *k, char *buf, size_t n)
{
    double lo = k->lo_kind ? k->lo : 0, hi = k->hi_kind ? k->hi : lo + 10;
    switch (k->type) {
    case K_DOUBLE: snprintf(buf, n, "%.17g", lo + (hi - lo) / 3); break;
    case K_LONG:
    case K_INT: {
        long v = (long)(lo + 1 + (hi > lo + 2));
        snprintf(buf, n, "%ld", strtol(k->def, NULL, 10) == v ? (long)lo : v);
        break;
    }
    case K_ULONG: snprintf(buf, n, "123456789012"); break;
    case K_BOOL: snprintf(buf, n, "%s", !strcmp(k->def, "true") ? "false" : "true"); break;
    case K_ENUM: {
        int last = names_count(k->names) - 1;
        snprintf(buf, n, "%s", k->names[strcmp(k->names[last], k->def) ? last : 0]);
        break;
    }
    case K_LAYERS: snprintf(buf, n, "%s", k->names[names_count(k->names) - 1]); break;
    case K_DISKS: snprintf(buf, n, "0.1,-0.2,0.05;0,0,0.30000000000000004"); break;
    case K_RANGE: snprintf(buf, n, "0.25,1e-300"); break;
    case K_VIEW: snprintf(buf, n, "0.1,-0.1,0.2"); break;
    case K_RGB: snprintf(buf, n, "0.1,0.5,1"); break;
    case K_STEPS: snprintf(buf, n, "0,10,20"); break;
    default: snprintf(buf, n, "x y"); break;
    }
}

/* Every key of the table set to a value other than its default, read back
 * with taxis_scene_get, and set again from that text: the same field bytes
 * both times, and not the default's. */
static void test_get_set_every_key(void)
{
    static struct taxis_scene a, b, d;
    char err[1024], v[1024], g[1024], g2[1024];
    CHECKF(taxis_scene_load(&d, NULL, NULL, 0, err, sizeof err) == 0, "%s", err);
    for (int i = 0; i < taxis_scene_nkeys; i++) {
        const struct taxis_key *k = &taxis_scene_keys[i];
        a = d;
        b = d;
        other_value(k, v, sizeof v);
        if (k->type == K_RANGE) snprintf(v, sizeof v, "0.25,2");
        int rc = taxis_scene_set(&a, k->name, v, err, sizeof err);
        CHECKF(rc == TAXIS_OK, "%s = '%s': %s", k->name, v, err);
        CHECKF(taxis_scene_get(&a, k->name, g, sizeof g) == TAXIS_OK, "get %s", k->name);
        CHECKF(taxis_scene_set(&b, k->name, g, err, sizeof err) == TAXIS_OK, "%s = '%s': %s", k->name, g,
               err);
        CHECKF(taxis_scene_get(&b, k->name, g2, sizeof g2) == TAXIS_OK && !strcmp(g, g2),
               "%s: '%s' then '%s'", k->name, g, g2);
        CHECKF(!memcmp(key_cfield(&a, k), key_cfield(&b, k), k->size), "%s: '%s' does not set back '%s'",
               k->name, g, v);
        CHECKF(memcmp(key_cfield(&a, k), key_cfield(&d, k), k->size) || k->type == K_DISKS ||
                   k->type == K_STEPS,
               "%s: '%s' is the default", k->name, v);
    }
    /* the list keys keep their count beside the values */
    a = d;
    CHECKF(taxis_scene_set(&a, "agents.disks", "0.1,-0.2,0.05;0,0,0.25", err, sizeof err) == TAXIS_OK &&
               a.model.ndisks == 2 && a.model.disks[1].r == 0.25,
           "disks: %s", err);
    CHECKF(taxis_scene_get(&a, "agents.disks", g, sizeof g) == TAXIS_OK &&
               !strcmp(g, "0.1,-0.2,0.05;0.0,0.0,0.25"),
           "disks '%s'", g);
    CHECKF(taxis_scene_set(&a, "figure.steps", "0,10,20", err, sizeof err) == TAXIS_OK && a.nmontage == 3,
           "steps");
    CHECKF(taxis_scene_get(&a, "figure.steps", g, sizeof g) == TAXIS_OK && !strcmp(g, "0,10,20"),
           "steps '%s'", g);
}

static void test_derived(void)
{
    /* render.view widened to whole patches (P = 100, delta = 0.01): a
     * half width of 0.013 takes ceil(2.6) = 3 patches, centred on the patch
     * of (0.254, 0.22); all: the domain, zoom 1; walls move a window inside */
    {
        struct taxis_scene v;
        struct taxis_view w;
        taxis_scene_defaults(&v);
        CHECKF(taxis_scene_view(&v, &w) == 0 && w.zoom == 1.0 && w.nv == 100, "view all");
        v.view_all = 0;
        v.view_x = 0.254;
        v.view_y = 0.22;
        v.view_half = 0.013;
        CHECKF(taxis_scene_view(&v, &w) == 1 && w.nv == 3 && w.ix0 == 74 && w.iy0 == 71 &&
                   fabs(w.cx - 0.255) < 1e-12 && fabs(w.cy - 0.225) < 1e-12 && fabs(w.half - 0.015) < 1e-12 &&
                   fabs(w.zoom - 0.5 / 0.015) < 1e-9,
               "view: nv %d from (%d, %d), centre (%g, %g), half %g", w.nv, w.ix0, w.iy0, w.cx, w.cy, w.half);
        v.view_half = 0.02; /* an exact 4 patches */
        CHECKF(taxis_scene_view(&v, &w) == 1 && w.nv == 4 && w.ix0 == 73 && w.iy0 == 70, "view 4: %d", w.nv);
        v.view_x = -0.499; /* torus: the window passes the edge */
        CHECKF(taxis_scene_view(&v, &w) == 1 && w.ix0 == -2, "view at the edge: ix0 %d", w.ix0);
        v.model.boundary = TAXIS_REFLECT;
        CHECKF(taxis_scene_view(&v, &w) == 1 && w.ix0 == 0 && fabs(w.cx + 0.48) < 1e-12,
               "view at a wall: ix0 %d, cx %g", w.ix0, w.cx);
    }
    taxis_scene_defaults(&sa);
    sa.model.patches = 100;
    sa.model.half_width = 0.5;
    sa.model.dt = 1e-3;
    sa.model.signal_diffusivity = 0.2;
    /* Δ = 0.01; dt Ds / Δ² = 2, so k = 8 gives exactly 1/4. */
    CHECKF(fabs(taxis_model_patch_size(&sa.model) - 0.01) < 1e-15, "patch size %g",
           taxis_model_patch_size(&sa.model));
    CHECKF(taxis_model_pde_substeps(&sa.model) == 8, "k = %d", taxis_model_pde_substeps(&sa.model));
    sa.model.signal_diffusivity = 0.2001;
    CHECKF(taxis_model_pde_substeps(&sa.model) == 9, "k = %d", taxis_model_pde_substeps(&sa.model));
    sa.model.signal_diffusivity = 0.01; /* r = 0.1: one step is enough */
    CHECKF(taxis_model_pde_substeps(&sa.model) == 1, "k = %d", taxis_model_pde_substeps(&sa.model));
    sa.model.signal_diffusivity = 0;
    CHECKF(taxis_model_pde_substeps(&sa.model) == 1, "k = %d", taxis_model_pde_substeps(&sa.model));
    sa.model.patches = 33; /* Δ = 1/33: r = 1e-3·0.2·1089 = 0.2178 -> k = 1 */
    sa.model.signal_diffusivity = 0.2;
    CHECKF(taxis_model_pde_substeps(&sa.model) == 1, "k = %d", taxis_model_pde_substeps(&sa.model));
    sa.model.patches = 200; /* r = 8 -> k = 32 */
    CHECKF(taxis_model_pde_substeps(&sa.model) == 32, "k = %d", taxis_model_pde_substeps(&sa.model));

    /* θ = λρν + μρ′νn: defaults ν = 20, λ = 1, ρ = .3, ρ′ = .1. */
    CHECKF(fabs(taxis_model_theta(&sa.model, 0) - 6.0) < 1e-12, "theta(0) %g",
           taxis_model_theta(&sa.model, 0));
    CHECKF(fabs(taxis_model_theta(&sa.model, 10) - 8.0) < 1e-12, "theta(10) %g",
           taxis_model_theta(&sa.model, 10));
    sa.model.learning = 0;
    CHECKF(fabs(taxis_model_theta(&sa.model, 10) - 6.0) < 1e-12, "theta no learning %g",
           taxis_model_theta(&sa.model, 10));

    /* Zone radius: N = 2500 in the unit square, ν = 20: sqrt(20/(π 2500)). */
    double r = sqrt(20.0 / (3.14159265358979323846 * 2500.0));
    CHECKF(fabs(taxis_model_expected_zone_radius(&sa.model) - r) < 1e-12, "zone %g vs %g",
           taxis_model_expected_zone_radius(&sa.model), r);
    sa.model.h_min = 0.12;
    CHECKF(taxis_model_expected_zone_radius(&sa.model) == 0.12, "zone with h_min");
}

int main(void)
{
    const char *tmp = getenv("TMPDIR");
    snprintf(dir, sizeof dir, "%s/taxis-scene-XXXXXX", tmp && *tmp ? tmp : "/tmp");
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return 2;
    }
    test_defaults();
    test_roundtrip();
    test_errors();
    test_set();
    test_get_set_every_key();
    test_derived();
    if (check_failures) {
        fprintf(stderr, "test_scene: %d failed (files kept in %s)\n", check_failures, dir);
        return 1;
    }
    for (int i = 0; i < nwritten; i++) {
        char p[2400];
        snprintf(p, sizeof p, "%s/%s", dir, written[i]);
        unlink(p);
    }
    rmdir(dir);
    printf("test_scene: all passed\n");
    return 0;
}
