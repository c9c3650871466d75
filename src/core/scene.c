/* scene: every parameter of a run. Defaults, loading from YAML (libyaml)
 * and from --set KEY=VALUE with validation ("file:line: key: what is
 * wrong"), cross-key checks, writing it back resolved, derived numbers. */
#include "taxis/scene.h"
#include "taxis/detect.h"
#include "taxis/output.h"
#include "signal.h"
#include "sim_internal.h"

#include "util.h"

#include <yaml.h>

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "util.h"

/* ---- the key table -------------------------------------------------- */

enum ktype {
    K_DOUBLE, K_LONG, K_INT, K_ULONG, K_BOOL, K_ENUM, K_STRING, K_PATH,
    K_LAYERS, K_DISKS, K_RANGE, K_RGB, K_STEPS, K_VIEW
};

enum { F_NONEMPTY = 1, F_FILENAME = 2 };

struct key {
    const char *name;           /* dotted path */
    enum ktype type;
    size_t off, size;           /* field in struct taxis_scene */
    const char *const *names;   /* K_ENUM: allowed strings, by value */
    char lo_kind;               /* '[' value >= lo, '(' value > lo, 0 none */
    double lo;
    char hi_kind;               /* ']' value <= hi, 0 none */
    double hi;
    int flags;
};

static const char *const boundary_names[] = {"periodic", "reflect", NULL};
static const char *const kernel_names[] = {"cubic", "wendland", "gaussian", "spiky", NULL};
static const char *const diffusion_kernel_names[] = {"cubic", "wendland", "gaussian", "spiky",
                                                    "same", NULL};
static const char *const init_names[] = {"uniform", "disks", "file", NULL};
static const char *const scheme_names[] = {"netlogo", "pde", NULL};
static const char *const gradient_names[] = {"plain", "difference", NULL};
static const char *const deposit_names[] = {"agent", "patch", NULL};
static const char *const count_names[] = {"nu", "zone", NULL};
static const char *const zone_names[] = {"max", "min", NULL};
static const char *const cfl_names[] = {"stop", "clamp", "warn", NULL};
static const char *const backend_names[] = {"osmesa", "egl", NULL};
static const char *const raster_names[] = {"cpu", "gl", NULL};
static const char *const cmap_names[] = {"viridis", "magma", "inferno", "greys", NULL};
static const char *const scale_names[] = {"linear", "log", NULL};
static const char *const color_names[] = {"single", "density", "state", "structure", NULL};
/* In the order of the TAXIS_LAYER_* bits. */
static const char *const layer_names[] = {"signal", "density", "links", "particles", "overlays", NULL};
/* In the order of the TAXIS_FORMAT_* bits. */
static const char *const format_names[] = {"csv", "vtk", NULL};

static const char *const sections[] = {
    "domain", "agents", "signal", "detection", "time", "render", "video", "output", "figure", NULL
};

#define FIELD(f) offsetof(struct taxis_scene, f), sizeof(((struct taxis_scene *)0)->f)
#define ANY 0, 0, 0, 0
#define GE(v) '[', (v), 0, 0
#define GT(v) '(', (v), 0, 0
#define IN(a, b) '[', (a), ']', (b)
#define GT_LE(a, b) '(', (a), ']', (b)
/* Upper bounds: every number has one, so that no product, square or
 * conversion to an integer downstream can overflow. BIG for physical
 * quantities (any real scene is many orders below), MANY for step counts. */
#define BIG 1e6
#define MANY 1e15

/* Grouped by section, in the order taxis_scene_write prints them. */
static const struct key keys[] = {
    {"name", K_STRING, FIELD(name), NULL, ANY, F_NONEMPTY | F_FILENAME},

    {"domain.half_width", K_DOUBLE, FIELD(half_width), NULL, IN(1e-6, BIG), 0},
    {"domain.boundary", K_ENUM, FIELD(boundary), boundary_names, ANY, 0},

    {"agents.count", K_LONG, FIELD(count), NULL, IN(1, 1e9), 0},
    {"agents.mass", K_DOUBLE, FIELD(mass), NULL, GT_LE(0, BIG), 0},
    {"agents.diffusivity", K_DOUBLE, FIELD(diffusivity), NULL, IN(0, BIG), 0},
    {"agents.sensitivity", K_DOUBLE, FIELD(sensitivity), NULL, IN(0, BIG), 0},
    {"agents.neighbours", K_INT, FIELD(neighbours), NULL, IN(1, 1e5), 0},
    {"agents.h_min", K_DOUBLE, FIELD(h_min), NULL, IN(0, BIG), 0},
    {"agents.kernel", K_ENUM, FIELD(kernel), kernel_names, ANY, 0},
    {"agents.diffusion_kernel", K_ENUM, FIELD(diffusion_kernel), diffusion_kernel_names, ANY, 0},
    {"agents.init", K_ENUM, FIELD(init), init_names, ANY, 0},
    {"agents.init_file", K_PATH, FIELD(init_file), NULL, ANY, 0},
    {"agents.disks", K_DISKS, FIELD(disks), NULL, ANY, 0},

    {"signal.patches", K_INT, FIELD(patches), NULL, IN(1, 1e5), 0},
    {"signal.scheme", K_ENUM, FIELD(scheme), scheme_names, ANY, 0},
    {"signal.diffusivity", K_DOUBLE, FIELD(signal_diffusivity), NULL, IN(0, BIG), 0},
    {"signal.production", K_DOUBLE, FIELD(production), NULL, IN(0, BIG), 0},
    {"signal.evaporation", K_DOUBLE, FIELD(evaporation), NULL, IN(0, BIG), 0},
    {"signal.gradient", K_ENUM, FIELD(gradient), gradient_names, ANY, 0},
    {"signal.deposit", K_ENUM, FIELD(deposit), deposit_names, ANY, 0},

    {"detection.enabled", K_BOOL, FIELD(detection), NULL, ANY, 0},
    {"detection.learning", K_BOOL, FIELD(learning), NULL, ANY, 0},
    {"detection.learn_after", K_LONG, FIELD(learn_after), NULL, IN(0, MANY), 0},
    {"detection.lambda", K_DOUBLE, FIELD(lambda), NULL, IN(0, BIG), 0},
    {"detection.rho", K_DOUBLE, FIELD(rho), NULL, IN(0, BIG), 0},
    {"detection.rho_prime", K_DOUBLE, FIELD(rho_prime), NULL, IN(0, BIG), 0},
    {"detection.threshold_count", K_ENUM, FIELD(threshold_count), count_names, ANY, 0},
    {"detection.zone_rule", K_ENUM, FIELD(zone_rule), zone_names, ANY, 0},

    {"time.dt", K_DOUBLE, FIELD(dt), NULL, GT_LE(0, BIG), 0},
    {"time.steps", K_LONG, FIELD(steps), NULL, IN(0, MANY), 0},
    {"time.seed", K_ULONG, FIELD(seed), NULL, ANY, 0},
    {"time.cfl_limit", K_DOUBLE, FIELD(cfl_limit), NULL, GT_LE(0, BIG), 0},
    {"time.cfl_action", K_ENUM, FIELD(cfl_action), cfl_names, ANY, 0},

    {"render.enabled", K_BOOL, FIELD(render), NULL, ANY, 0},
    {"render.width", K_INT, FIELD(width), NULL, IN(1, 8192), 0},
    {"render.height", K_INT, FIELD(height), NULL, IN(1, 8192), 0},
    {"render.every", K_LONG, FIELD(every), NULL, IN(1, MANY), 0},
    {"render.layers", K_LAYERS, FIELD(layers), layer_names, ANY, 0},
    {"render.backend", K_ENUM, FIELD(backend), backend_names, ANY, 0},
    {"render.png", K_BOOL, FIELD(png), NULL, ANY, 0},
    {"render.colormap", K_ENUM, FIELD(colormap), cmap_names, ANY, 0},
    {"render.scale", K_ENUM, FIELD(scale), scale_names, ANY, 0},
    {"render.range", K_RANGE, FIELD(range_auto), NULL, ANY, 0},
    {"render.view", K_VIEW, FIELD(view_all), NULL, ANY, 0},
    {"render.particle_radius", K_DOUBLE, FIELD(particle_radius), NULL, GT_LE(0, BIG), 0},
    {"render.particle_color", K_ENUM, FIELD(color_by), color_names, ANY, 0},
    {"render.particle_rgb", K_RGB, FIELD(particle_rgb), NULL, IN(0, 1), 0},
    {"render.link_colormap", K_ENUM, FIELD(link_colormap), cmap_names, ANY, 0},
    {"render.link_width", K_DOUBLE, FIELD(link_width), NULL, GT_LE(0, 64), 0},
    {"render.link_raster", K_ENUM, FIELD(link_raster), raster_names, ANY, 0},
    {"render.particle_raster", K_ENUM, FIELD(particle_raster), raster_names, ANY, 0},
    {"render.font", K_STRING, FIELD(font), NULL, ANY, 0},
    {"render.shader_dir", K_STRING, FIELD(shader_dir), NULL, ANY, 0},

    {"video.enabled", K_BOOL, FIELD(video), NULL, ANY, 0},
    {"video.fps", K_INT, FIELD(fps), NULL, IN(1, 1000), 0},
    {"video.crf", K_INT, FIELD(crf), NULL, IN(0, 51), 0},
    {"video.preset", K_STRING, FIELD(preset), NULL, ANY, F_NONEMPTY},
    {"video.codec", K_STRING, FIELD(codec), NULL, ANY, F_NONEMPTY},

    {"output.dump_every", K_LONG, FIELD(dump_every), NULL, IN(0, MANY), 0},
    {"output.checkpoint_every", K_LONG, FIELD(checkpoint_every), NULL, IN(0, MANY), 0},
    {"output.format", K_LAYERS, FIELD(formats), format_names, ANY, 0},

    {"figure.steps", K_STEPS, FIELD(montage_steps), NULL, IN(0, MANY), 0},
    {"figure.columns", K_INT, FIELD(montage_columns), NULL, IN(0, 64), 0},
    {"figure.caption", K_STRING, FIELD(caption), NULL, ANY, 0},
    {"figure.plots", K_BOOL, FIELD(plots), NULL, ANY, 0},
};

static const double PI = 3.14159265358979323846;

#define NKEYS ((int)(sizeof keys / sizeof keys[0]))
_Static_assert(sizeof keys / sizeof keys[0] <= TAXIS_SCENE_NKEYS, "raise TAXIS_SCENE_NKEYS");
_Static_assert(sizeof(enum taxis_boundary) == sizeof(int), "enums are stored as int");

static int key_index(const char *name)
{
    for (int i = 0; i < NKEYS; i++)
        if (strcmp(keys[i].name, name) == 0)
            return i;
    return -1;
}

int taxis_scene_key_count(void) { return NKEYS; }

const char *taxis_scene_key_name(int i) { return i >= 0 && i < NKEYS ? keys[i].name : NULL; }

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
static const char *nearest_word(const char *w, const char *const *words)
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
static void unknown_key_text(const char *dotted, char *buf, size_t n)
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
        if (!strncmp(keys[i].name, dotted, sl + 1)) names[m++] = keys[i].name + sl + 1;
    names[m] = NULL;
    const char *near = nearest_word(dot + 1, names);
    size_t len = (size_t)snprintf(buf, n, "unknown key");
    if (near && len < n) len += (size_t)snprintf(buf + len, n - len, "; did you mean `%s`?", near);
    if (len < n) len += (size_t)snprintf(buf + len, n - len, " %s keys:", sec);
    for (int k = 0; k < m && len < n; k++)
        len += (size_t)snprintf(buf + len, n - len, "%s %s", k ? "," : "", names[k]);
}

/* ---- field access ---------------------------------------------------- */

static void *fld(struct taxis_scene *s, const struct key *k) { return (char *)s + k->off; }
static const void *cfld(const struct taxis_scene *s, const struct key *k)
{
    return (const char *)s + k->off;
}

static int get_int(const struct taxis_scene *s, const struct key *k)
{
    int v;
    memcpy(&v, cfld(s, k), sizeof v);
    return v;
}

static void put_int(struct taxis_scene *s, const struct key *k, int v)
{
    memcpy(fld(s, k), &v, sizeof v);
}

/* Copy a string into a fixed buffer, zero-filling the rest so that two
 * scenes with the same strings compare equal byte for byte. */
static int copy_str(char *dst, size_t size, const char *src)
{
    size_t n = strlen(src);
    if (n >= size)
        return -1;
    memset(dst, 0, size);
    memcpy(dst, src, n);
    return 0;
}

/* ---- messages -------------------------------------------------------- */

/* Context of one value: the file and line it comes from. */
struct ctx {
    const char *file;   /* scene path, or NULL */
    char *err;
    size_t errlen;
};

/* Shortest %g that reads back as the same double. */
static void fmt_num(char *buf, size_t n, double v)
{
    for (int p = 1; p <= 17; p++) {
        snprintf(buf, n, "%.*g", p, v);
        if (strtod(buf, NULL) == v)
            return;
    }
}

static void fmt_loc(char *buf, size_t n, const char *file, int line)
{
    const char *f = file && *file ? file : "scene";
    if (line == TAXIS_LINE_SET)
        snprintf(buf, n, "--set");
    else if (line > 0)
        snprintf(buf, n, "%s:%d", f, line);
    else
        snprintf(buf, n, "%s", f);
}

static int fail(const struct ctx *c, int line, const char *key, const char *fmt, ...)
{
    char loc[TAXIS_PATH_MAX + 32], msg[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    fmt_loc(loc, sizeof loc, c->file, line);
    if (c->err && c->errlen)
        snprintf(c->err, c->errlen, "%s: %s: %s", loc, key, msg);
    return -1;
}

static void list_names(char *buf, size_t n, const char *const *names)
{
    size_t used = 0;
    buf[0] = '\0';
    for (int i = 0; names[i] && used < n; i++)
        used += (size_t)snprintf(buf + used, n - used, "%s%s", i ? ", " : "", names[i]);
}

/* ---- scalar parsing ------------------------------------------------- */

static int parse_double(const char *str, double *out)
{
    char *end;
    if (!*str || isspace((unsigned char)*str))
        return -1;
    errno = 0;
    double v = strtod(str, &end);
    if (*end || errno == ERANGE || !isfinite(v))
        return -1;
    *out = v;
    return 0;
}

/* Integers; "1e3" is accepted as long as it is an exact integer. */
static int parse_long(const char *str, long *out)
{
    char *end;
    if (!*str || isspace((unsigned char)*str))
        return -1;
    errno = 0;
    long v = strtol(str, &end, 10);
    if (!*end && errno != ERANGE) {
        *out = v;
        return 0;
    }
    double d;
    if (parse_double(str, &d) < 0 || d != floor(d) || fabs(d) >= 9.2e18)
        return -1;
    *out = (long)d;
    return 0;
}

static int parse_bool(const char *str, int *out)
{
    static const char *const yes[] = {"true", "yes", "on", "1", NULL};
    static const char *const no[] = {"false", "no", "off", "0", NULL};
    char low[8];
    if (strlen(str) >= sizeof low)
        return -1;
    for (size_t i = 0; i < sizeof low; i++) {
        low[i] = (char)tolower((unsigned char)str[i]);
        if (!str[i])
            break;
    }
    for (int i = 0; yes[i]; i++) {
        if (strcmp(low, yes[i]) == 0) { *out = 1; return 0; }
        if (strcmp(low, no[i]) == 0) { *out = 0; return 0; }
    }
    return -1;
}

static int parse_enum(const char *str, const char *const *names)
{
    for (int i = 0; names[i]; i++)
        if (strcmp(str, names[i]) == 0)
            return i;
    return -1;
}

/* YAML null as a plain scalar. */
static int is_null(const char *str)
{
    return !*str || !strcmp(str, "~") || !strcmp(str, "null") || !strcmp(str, "Null")
        || !strcmp(str, "NULL");
}

/* ---- single-key checks (also run by taxis_scene_validate) ------------ */

static const char *bound_text(const struct key *k, int integer, char *buf, size_t n)
{
    char lo[32], hi[32];
    fmt_num(lo, sizeof lo, k->lo);
    fmt_num(hi, sizeof hi, k->hi);
    if (integer) {
        snprintf(lo, sizeof lo, "%.0f", k->lo);
        snprintf(hi, sizeof hi, "%.0f", k->hi);
    }
    if (k->hi_kind && integer)
        snprintf(buf, n, "in %s..%s", lo, hi);
    else if (k->hi_kind)
        snprintf(buf, n, "in %c%s, %s]", k->lo_kind, lo, hi);
    else
        snprintf(buf, n, "%s %s", k->lo_kind == '(' ? ">" : ">=", lo);
    return buf;
}

/* A name that is one directory entry of its own under the output folder:
 * not ".", "..", hidden or an option, no separator, no control byte. */
static int is_safe_name(const char *str)
{
    if (str[0] == '.' || str[0] == '-')
        return 0;
    for (const unsigned char *p = (const unsigned char *)str; *p; p++)
        if (*p == '/' || *p < 0x20 || *p == 0x7f)
            return 0;
    return 1;
}

static int out_of_bounds(const struct key *k, double v)
{
    if (k->lo_kind == '[' && !(v >= k->lo)) return 1;
    if (k->lo_kind == '(' && !(v > k->lo)) return 1;
    if (k->hi_kind == ']' && !(v <= k->hi)) return 1;
    return 0;
}

static int check_key(const struct taxis_scene *s, int i, const struct ctx *c)
{
    const struct key *k = &keys[i];
    int line = s->key_line[i];
    char b[80], g[40];

    switch (k->type) {
    case K_DOUBLE: {
        double v;
        memcpy(&v, cfld(s, k), sizeof v);
        if (!isfinite(v))
            return fail(c, line, k->name, "must be a finite number");
        if (out_of_bounds(k, v)) {
            fmt_num(g, sizeof g, v);
            return fail(c, line, k->name, "must be %s, got %s", bound_text(k, 0, b, sizeof b), g);
        }
        return 0;
    }
    case K_LONG: case K_INT: {
        long v;
        if (k->type == K_INT)
            v = get_int(s, k);
        else
            memcpy(&v, cfld(s, k), sizeof v);
        if (out_of_bounds(k, (double)v))
            return fail(c, line, k->name, "must be %s, got %ld", bound_text(k, 1, b, sizeof b), v);
        return 0;
    }
    case K_ULONG: case K_BOOL:
        return 0;
    case K_ENUM: {
        int v = get_int(s, k), n = 0;
        while (k->names[n])
            n++;
        if (v < 0 || v >= n) {
            list_names(b, sizeof b, k->names);
            return fail(c, line, k->name, "must be one of %s, got value %d", b, v);
        }
        return 0;
    }
    case K_STRING: case K_PATH: {
        const char *str = cfld(s, k);
        if (!memchr(str, '\0', k->size))
            return fail(c, line, k->name, "is not terminated");
        if ((k->flags & F_NONEMPTY) && !*str)
            return fail(c, line, k->name, "must not be empty");
        if (!taxis_utf8_valid(str, strlen(str)))
            return fail(c, line, k->name, "is not valid UTF-8");
        if ((k->flags & F_FILENAME) && !is_safe_name(str))
            return fail(c, line, k->name,
                        "must be a plain file name (not starting with '.' or '-', without '/' or "
                        "control characters)");
        return 0;
    }
    case K_LAYERS: {
        int n = 0;
        unsigned bits;
        memcpy(&bits, cfld(s, k), sizeof bits);
        while (k->names[n])
            n++;
        if (bits & ~((1u << n) - 1u))
            return fail(c, line, k->name, "unknown bits 0x%x", bits);
        if (k->names == format_names && !bits)
            return fail(c, line, k->name, "must name at least one of csv, vtk");
        return 0;
    }
    case K_DISKS:
        if (s->ndisks < 0 || s->ndisks > TAXIS_MAX_DISKS)
            return fail(c, line, k->name, "at most %d disks, got %d", TAXIS_MAX_DISKS, s->ndisks);
        for (int d = 0; d < s->ndisks; d++) {
            const struct taxis_disk *dk = &s->disks[d];
            int dl = s->disk_line[d] ? s->disk_line[d] : line;
            if (!isfinite(dk->x) || !isfinite(dk->y) || !isfinite(dk->r))
                return fail(c, dl, k->name, "disk %d: must be finite numbers", d + 1);
            if (!(dk->r > 0)) {
                fmt_num(g, sizeof g, dk->r);
                return fail(c, dl, k->name, "disk %d: radius must be > 0, got %s", d + 1, g);
            }
        }
        return 0;
    case K_RANGE:
        if (!s->range_auto && !(s->range_lo < s->range_hi)) {
            char h[40];
            fmt_num(g, sizeof g, s->range_lo);
            fmt_num(h, sizeof h, s->range_hi);
            return fail(c, line, k->name, "lo must be < hi, got [%s, %s]", g, h);
        }
        if (!s->range_auto && !(fabs(s->range_lo) <= 1e300 && fabs(s->range_hi) <= 1e300))
            return fail(c, line, k->name, "must be finite numbers in [-1e300, 1e300]");
        return 0;
    case K_VIEW:
        if (s->view_all) return 0;
        if (!isfinite(s->view_x) || !isfinite(s->view_y) || !isfinite(s->view_half))
            return fail(c, line, k->name, "must be finite numbers");
        if (!(s->view_half > 0)) {
            fmt_num(g, sizeof g, s->view_half);
            return fail(c, line, k->name, "half width must be > 0, got %s", g);
        }
        return 0;
    case K_RGB:
        for (int j = 0; j < 3; j++)
            if (out_of_bounds(k, s->particle_rgb[j])) {
                fmt_num(g, sizeof g, s->particle_rgb[j]);
                return fail(c, line, k->name, "component %d must be in [0, 1], got %s", j + 1, g);
            }
        return 0;
    case K_STEPS:
        if (s->nmontage < 0 || s->nmontage > TAXIS_MAX_MONTAGE)
            return fail(c, line, k->name, "at most %d entries, got %d", TAXIS_MAX_MONTAGE,
                        s->nmontage);
        for (int j = 0; j < s->nmontage; j++)
            if (s->montage_steps[j] < 0)
                return fail(c, s->montage_line[j] ? s->montage_line[j] : line, k->name,
                            "must be >= 0, got %ld", s->montage_steps[j]);
        return 0;
    }
    return 0;
}

/* ---- applying values -------------------------------------------------- */

/* One scalar of a list value, with its line. */
struct item {
    const char *str;
    int line;
};

#define MAX_ITEMS 256

static const char *type_word(enum ktype t)
{
    switch (t) {
    case K_DOUBLE: case K_RGB: case K_RANGE: case K_VIEW: return "a number";
    case K_LONG: case K_INT: case K_ULONG: case K_STEPS: return "an integer";
    case K_BOOL: return "a boolean (true/false)";
    default: return "a string";
    }
}

/* Make a relative path absolute against dir (or the cwd when dir is NULL). */
static int resolve_path(char *dst, size_t size, const char *path, const char *dir)
{
    char buf[2 * TAXIS_PATH_MAX + 2], cwd[TAXIS_PATH_MAX];
    if (!*path || path[0] == '/')
        return copy_str(dst, size, path);
    if (dir && *dir)
        snprintf(buf, sizeof buf, "%s/%s", dir, path);
    else
        snprintf(buf, sizeof buf, "%s", path);
    if (buf[0] != '/' && getcwd(cwd, sizeof cwd)) {
        char tmp[sizeof buf + sizeof cwd];
        const char *rel = buf;
        while (rel[0] == '.' && rel[1] == '/')
            rel += 2;
        snprintf(tmp, sizeof tmp, "%s/%s", cwd, rel);
        return copy_str(dst, size, tmp);
    }
    return copy_str(dst, size, buf);
}

/* Set a scalar-typed key (or render.range = auto) from its text. plain:
 * the text was a plain YAML scalar (null applies); from_file: path keys
 * resolve against the scene's directory rather than the cwd. */
static int apply_scalar(struct taxis_scene *s, int i, const char *str, int plain, int line,
                        int from_file, const struct ctx *c)
{
    const struct key *k = &keys[i];
    char b[160];

    switch (k->type) {
    case K_DOUBLE: {
        double v;
        if (parse_double(str, &v) < 0)
            return fail(c, line, k->name, "expected a number, got '%s'", str);
        memcpy(fld(s, k), &v, sizeof v);
        break;
    }
    case K_LONG: case K_INT: {
        long v;
        if (parse_long(str, &v) < 0)
            return fail(c, line, k->name, "expected an integer, got '%s'", str);
        if (k->type == K_INT) {
            if (v < INT_MIN || v > INT_MAX) {
                if (k->hi_kind)
                    return fail(c, line, k->name, "must be %s, got %ld", bound_text(k, 1, b, sizeof b), v);
                return fail(c, line, k->name, "%ld is out of range", v);
            }
            put_int(s, k, (int)v);
        } else {
            memcpy(fld(s, k), &v, sizeof v);
        }
        break;
    }
    case K_ULONG: {
        long v;
        if (parse_long(str, &v) < 0)
            return fail(c, line, k->name, "expected an integer, got '%s'", str);
        if (v < 0)
            return fail(c, line, k->name, "must be >= 0, got %ld", v);
        unsigned long u = (unsigned long)v;
        memcpy(fld(s, k), &u, sizeof u);
        break;
    }
    case K_BOOL: {
        int v;
        if (parse_bool(str, &v) < 0)
            return fail(c, line, k->name, "expected true or false, got '%s'", str);
        put_int(s, k, v);
        break;
    }
    case K_ENUM: {
        int v = parse_enum(str, k->names);
        if (v < 0) {
            list_names(b, sizeof b, k->names);
            return fail(c, line, k->name, "expected one of %s, got '%s'", b, str);
        }
        put_int(s, k, v);
        break;
    }
    case K_STRING: case K_PATH: {
        const char *v = plain && is_null(str) ? "" : str;
        int r;
        if (k->type == K_PATH) {
            char dir[TAXIS_PATH_MAX];
            taxis_path_dir(from_file ? c->file : "", dir, sizeof dir);
            r = resolve_path(fld(s, k), k->size, v, from_file ? dir : NULL);
        } else {
            r = copy_str(fld(s, k), k->size, v);
        }
        if (r < 0)
            return fail(c, line, k->name, "longer than %zu characters", k->size - 1);
        break;
    }
    case K_RANGE:
        if (strcmp(str, "auto") != 0)
            return fail(c, line, k->name, "expected auto or [lo, hi], got '%s'", str);
        s->range_auto = 1;
        s->range_lo = 0;
        s->range_hi = 1;
        break;
    case K_VIEW:
        if (strcmp(str, "all") != 0)
            return fail(c, line, k->name, "expected all or [x, y, half], got '%s'", str);
        s->view_all = 1;
        s->view_x = s->view_y = s->view_half = 0;
        break;
    default:
        return fail(c, line, k->name, "expected a list, got '%s'", str);
    }
    s->key_line[i] = line;
    return check_key(s, i, c);
}

/* Set a list-typed key from its scalars. */
static int apply_list(struct taxis_scene *s, int i, const struct item *it, int n, int line,
                      const struct ctx *c)
{
    const struct key *k = &keys[i];
    char b[160];

    switch (k->type) {
    case K_LAYERS: {
        unsigned bits = 0;
        for (int j = 0; j < n; j++) {
            int v = parse_enum(it[j].str, k->names);
            if (v < 0) {
                list_names(b, sizeof b, k->names);
                return fail(c, it[j].line, k->name, "expected one of %s, got '%s'", b, it[j].str);
            }
            bits |= 1u << v;
        }
        memcpy(fld(s, k), &bits, sizeof bits);
        break;
    }
    case K_RANGE: case K_RGB: {
        int want = k->type == K_RANGE ? 2 : 3;
        double v[3];
        if (n != want)
            return fail(c, line, k->name, k->type == K_RANGE ? "expected auto or [lo, hi], got %d numbers"
                                                             : "expected [r, g, b], got %d numbers", n);
        for (int j = 0; j < n; j++)
            if (parse_double(it[j].str, &v[j]) < 0)
                return fail(c, it[j].line, k->name, "expected a number, got '%s'", it[j].str);
        if (k->type == K_RANGE) {
            s->range_auto = 0;
            s->range_lo = v[0];
            s->range_hi = v[1];
        } else {
            memcpy(s->particle_rgb, v, sizeof s->particle_rgb);
        }
        break;
    }
    case K_VIEW: {
        double v[3];
        if (n != 3)
            return fail(c, line, k->name, "expected all or [x, y, half], got %d numbers", n);
        for (int j = 0; j < n; j++)
            if (parse_double(it[j].str, &v[j]) < 0)
                return fail(c, it[j].line, k->name, "expected a number, got '%s'", it[j].str);
        s->view_all = 0;
        s->view_x = v[0];
        s->view_y = v[1];
        s->view_half = v[2];
        break;
    }
    case K_STEPS:
        if (n > TAXIS_MAX_MONTAGE)
            return fail(c, line, k->name, "at most %d entries, got %d", TAXIS_MAX_MONTAGE, n);
        for (int j = 0; j < n; j++) {
            if (parse_long(it[j].str, &s->montage_steps[j]) < 0)
                return fail(c, it[j].line, k->name, "expected an integer, got '%s'", it[j].str);
            s->montage_line[j] = it[j].line;
        }
        for (int j = n; j < TAXIS_MAX_MONTAGE; j++) {
            s->montage_steps[j] = 0;
            s->montage_line[j] = 0;
        }
        s->nmontage = n;
        break;
    default:
        return fail(c, line, k->name, "expected %s, got a list", type_word(k->type));
    }
    s->key_line[i] = line;
    return check_key(s, i, c);
}

/* Set agents.disks from n triples (x, y, r), each with its line. */
static int apply_disks(struct taxis_scene *s, int i, struct item (*d)[3], const int *dline,
                       int n, int line, const struct ctx *c)
{
    const struct key *k = &keys[i];
    if (n > TAXIS_MAX_DISKS)
        return fail(c, line, k->name, "at most %d disks, got %d", TAXIS_MAX_DISKS, n);
    for (int j = 0; j < n; j++) {
        double v[3];
        for (int e = 0; e < 3; e++)
            if (parse_double(d[j][e].str, &v[e]) < 0)
                return fail(c, d[j][e].line, k->name, "disk %d: expected a number, got '%s'", j + 1,
                            d[j][e].str);
        s->disks[j].x = v[0];
        s->disks[j].y = v[1];
        s->disks[j].r = v[2];
        s->disk_line[j] = dline[j];
    }
    for (int j = n; j < TAXIS_MAX_DISKS; j++) {
        memset(&s->disks[j], 0, sizeof s->disks[j]);
        s->disk_line[j] = 0;
    }
    s->ndisks = n;
    s->key_line[i] = line;
    return check_key(s, i, c);
}

static int is_list_key(const struct key *k)
{
    return k->type == K_LAYERS || k->type == K_DISKS || k->type == K_RANGE || k->type == K_RGB
        || k->type == K_STEPS || k->type == K_VIEW;
}

/* Split text at sep into trimmed items; "" gives none. */
static int split(char *text, char sep, struct item *it, int max, int line)
{
    int n = 0;
    if (!*taxis_trim(text))
        return 0;
    for (char *p = text;;) {
        char *q = strchr(p, sep);
        if (q)
            *q = '\0';
        if (n == max)
            return max + 1;
        it[n].str = taxis_trim(p);
        it[n].line = line;
        n++;
        if (!q)
            return n;
        p = q + 1;
    }
}

/* A list key written as one string: "a,b,c", "[a, b]", disks "x,y,r;x,y,r". */
static int apply_list_text(struct taxis_scene *s, int i, const char *value, int plain, int line,
                           const struct ctx *c)
{
    const struct key *k = &keys[i];
    char buf[8192];
    struct item it[MAX_ITEMS + 1];
    char *t;

    if (strlen(value) >= sizeof buf)
        return fail(c, line, k->name, "value is too long");
    snprintf(buf, sizeof buf, "%s", value);
    t = taxis_trim(buf);
    if (plain && is_null(t))
        t[0] = '\0';
    if (k->type == K_RANGE && strcmp(t, "auto") == 0)
        return apply_scalar(s, i, t, 1, line, 0, c);
    if (k->type == K_VIEW && !strchr(t, ','))          /* all, or a word that is not */
        return apply_scalar(s, i, t, 1, line, 0, c);
    size_t len = strlen(t);
    if (len >= 2 && t[0] == '[' && t[len - 1] == ']') {
        t[len - 1] = '\0';
        t++;
    }
    if (k->type != K_DISKS) {
        int n = split(t, ',', it, MAX_ITEMS, line);
        if (n > MAX_ITEMS)
            return fail(c, line, k->name, "too many entries");
        return apply_list(s, i, it, n, line, c);
    }
    struct item d[TAXIS_MAX_DISKS + 1][3];
    struct item parts[TAXIS_MAX_DISKS + 2];
    int dline[TAXIS_MAX_DISKS + 1];
    int nd = split(t, ';', parts, TAXIS_MAX_DISKS + 1, line);
    if (nd > TAXIS_MAX_DISKS)
        return fail(c, line, k->name, "at most %d disks, got more", TAXIS_MAX_DISKS);
    for (int j = 0; j < nd; j++) {
        struct item xyz[4];
        char *p = (char *)parts[j].str;
        size_t pl = strlen(p);
        if (pl >= 2 && p[0] == '[' && p[pl - 1] == ']') {
            p[pl - 1] = '\0';
            p = taxis_trim(p + 1);
        }
        if (split(p, ',', xyz, 3, line) != 3)
            return fail(c, line, k->name, "disk %d: expected x,y,r, got '%s'", j + 1, p);
        memcpy(d[j], xyz, sizeof d[j]);
        dline[j] = line;
    }
    return apply_disks(s, i, d, dline, nd, line, c);
}

/* ---- YAML ------------------------------------------------------------ */

static int node_line(const yaml_node_t *n) { return (int)n->start_mark.line + 1; }
static const char *node_str(const yaml_node_t *n) { return (const char *)n->data.scalar.value; }
static int node_plain(const yaml_node_t *n) { return n->data.scalar.style == YAML_PLAIN_SCALAR_STYLE; }

static const char *kind_word(const yaml_node_t *n)
{
    return n->type == YAML_SEQUENCE_NODE ? "a list" : n->type == YAML_MAPPING_NODE ? "a mapping"
                                                                                  : "nothing";
}

/* One disk node: [x, y, r], {x:, y:, r:} or "x, y, r". */
static int disk_from_node(yaml_document_t *doc, yaml_node_t *n, struct item out[3], int j,
                          const char *kname, const struct ctx *c)
{
    if (n->type == YAML_SEQUENCE_NODE) {
        int cnt = (int)(n->data.sequence.items.top - n->data.sequence.items.start);
        if (cnt != 3)
            return fail(c, node_line(n), kname, "disk %d: expected [x, y, r], got %d numbers", j + 1,
                        cnt);
        for (int e = 0; e < 3; e++) {
            yaml_node_t *v = yaml_document_get_node(doc, n->data.sequence.items.start[e]);
            if (v->type != YAML_SCALAR_NODE)
                return fail(c, node_line(v), kname, "disk %d: expected a number, got %s", j + 1,
                            kind_word(v));
            out[e].str = node_str(v);
            out[e].line = node_line(v);
        }
        return 0;
    }
    if (n->type == YAML_MAPPING_NODE) {
        static const char *const xyz[] = {"x", "y", "r", NULL};
        int have[3] = {0, 0, 0};
        for (yaml_node_pair_t *p = n->data.mapping.pairs.start; p < n->data.mapping.pairs.top; p++) {
            yaml_node_t *kn = yaml_document_get_node(doc, p->key);
            yaml_node_t *vn = yaml_document_get_node(doc, p->value);
            int e = kn->type == YAML_SCALAR_NODE ? parse_enum(node_str(kn), xyz) : -1;
            if (e < 0)
                return fail(c, node_line(kn), kname, "disk %d: unknown key (expected x, y, r)", j + 1);
            if (vn->type != YAML_SCALAR_NODE)
                return fail(c, node_line(vn), kname, "disk %d: expected a number, got %s", j + 1,
                            kind_word(vn));
            out[e].str = node_str(vn);
            out[e].line = node_line(vn);
            have[e] = 1;
        }
        for (int e = 0; e < 3; e++)
            if (!have[e])
                return fail(c, node_line(n), kname, "disk %d: missing %s", j + 1, xyz[e]);
        return 0;
    }
    return -2; /* scalar: the caller splits it */
}

static int apply_node(struct taxis_scene *s, int i, yaml_document_t *doc, yaml_node_t *v, int line,
                      const struct ctx *c)
{
    const struct key *k = &keys[i];

    if (v->type == YAML_SCALAR_NODE) {
        if (is_list_key(k))
            return apply_list_text(s, i, node_str(v), node_plain(v), line, c);
        return apply_scalar(s, i, node_str(v), node_plain(v), line, 1, c);
    }
    if (v->type == YAML_MAPPING_NODE || !is_list_key(k))
        return fail(c, line, k->name, "expected %s, got %s", is_list_key(k) ? "a list"
                                                                              : type_word(k->type),
                    kind_word(v));

    int n = (int)(v->data.sequence.items.top - v->data.sequence.items.start);
    if (k->type == K_DISKS) {
        struct item d[TAXIS_MAX_DISKS][3];
        char text[TAXIS_MAX_DISKS][256]; /* disks written as one scalar "x, y, r" */
        int dline[TAXIS_MAX_DISKS];
        if (n > TAXIS_MAX_DISKS)
            return fail(c, line, k->name, "at most %d disks, got %d", TAXIS_MAX_DISKS, n);
        for (int j = 0; j < n; j++) {
            yaml_node_t *e = yaml_document_get_node(doc, v->data.sequence.items.start[j]);
            int r = disk_from_node(doc, e, d[j], j, k->name, c);
            if (r == -2) {
                struct item xyz[4];
                snprintf(text[j], sizeof text[j], "%s", node_str(e));
                if (split(text[j], ',', xyz, 3, node_line(e)) != 3)
                    return fail(c, node_line(e), k->name, "disk %d: expected [x, y, r], got '%s'",
                                j + 1, node_str(e));
                memcpy(d[j], xyz, sizeof d[j]);
            } else if (r < 0) {
                return -1;
            }
            dline[j] = node_line(e);
        }
        return apply_disks(s, i, d, dline, n, line, c);
    }

    struct item it[MAX_ITEMS];
    if (n > MAX_ITEMS)
        return fail(c, line, k->name, "too many entries");
    for (int j = 0; j < n; j++) {
        yaml_node_t *e = yaml_document_get_node(doc, v->data.sequence.items.start[j]);
        if (e->type != YAML_SCALAR_NODE)
            return fail(c, node_line(e), k->name, "expected a list of %s, got %s in it",
                        k->type == K_LAYERS ? "names" : "numbers", kind_word(e));
        it[j].str = node_str(e);
        it[j].line = node_line(e);
    }
    return apply_list(s, i, it, n, line, c);
}

static int is_section(const char *name) { return parse_enum(name, sections) >= 0; }

static int load_document(struct taxis_scene *s, yaml_document_t *doc, const struct ctx *c)
{
    char names[160];
    int seen[TAXIS_SCENE_NKEYS] = {0};
    int seen_section[sizeof sections / sizeof sections[0]] = {0};
    yaml_node_t *root = yaml_document_get_root_node(doc);

    list_names(names, sizeof names, sections);
    if (!root)
        return 0; /* an empty file: every default */
    if (root->type == YAML_SCALAR_NODE && node_plain(root) && is_null(node_str(root)))
        return 0;
    if (root->type != YAML_MAPPING_NODE)
        return fail(c, node_line(root), "scene", "expected a mapping of sections (%s)", names);

    for (yaml_node_pair_t *p = root->data.mapping.pairs.start; p < root->data.mapping.pairs.top; p++) {
        yaml_node_t *sk = yaml_document_get_node(doc, p->key);
        yaml_node_t *sv = yaml_document_get_node(doc, p->value);
        if (sk->type != YAML_SCALAR_NODE)
            return fail(c, node_line(sk), "scene", "expected a section name, got %s", kind_word(sk));
        const char *sec = node_str(sk);
        int line = node_line(sk);

        if (strcmp(sec, "name") == 0) {
            int i = key_index("name");
            if (seen[i])
                return fail(c, line, "name", "duplicate key (first set at line %d)", seen[i]);
            seen[i] = line;
            if (apply_node(s, i, doc, sv, line, c) < 0)
                return -1;
            continue;
        }
        if (!is_section(sec))
        {
            const char *near = nearest_word(sec, sections);
            return fail(c, line, sec, "unknown key (%s%s%sexpected name or a section: %s)",
                        near ? "did you mean `" : "", near ? near : "", near ? "`? " : "", names);
        }
        int si = parse_enum(sec, sections);
        if (seen_section[si])
            return fail(c, line, sec, "duplicate section (first at line %d): one block a section",
                        seen_section[si]);
        seen_section[si] = line;
        if (sv->type == YAML_SCALAR_NODE && node_plain(sv) && is_null(node_str(sv)))
            continue; /* "render:" with nothing under it */
        if (sv->type != YAML_MAPPING_NODE)
            return fail(c, line, sec, "expected a mapping of keys, got %s",
                        sv->type == YAML_SEQUENCE_NODE ? "a list" : "a scalar");

        for (yaml_node_pair_t *q = sv->data.mapping.pairs.start; q < sv->data.mapping.pairs.top; q++) {
            yaml_node_t *kn = yaml_document_get_node(doc, q->key);
            yaml_node_t *vn = yaml_document_get_node(doc, q->value);
            char dotted[256];
            int kl = node_line(kn);
            if (kn->type != YAML_SCALAR_NODE)
                return fail(c, kl, sec, "expected a key name, got %s", kind_word(kn));
            snprintf(dotted, sizeof dotted, "%s.%s", sec, node_str(kn));
            int i = key_index(dotted);
            if (i < 0) {
                char msg[1024];
                unknown_key_text(dotted, msg, sizeof msg);
                return fail(c, kl, dotted, "%s", msg);
            }
            if (seen[i])
                return fail(c, kl, dotted, "duplicate key (first set at line %d)", seen[i]);
            seen[i] = kl;
            if (apply_node(s, i, doc, vn, kl, c) < 0)
                return -1;
        }
    }
    return 0;
}

/* A scene is a small text file: larger is a mistake, not a scene. */
#define SCENE_MAX_BYTES (1 << 20)
/* The deepest a scene nests is 4 (the root, a section, agents.disks, a
 * disk); past this the input is not a scene. Checked while parsing, since
 * libyaml's loader is quadratic in the nesting depth. */
#define SCENE_MAX_DEPTH 16

static int yaml_fail(const struct ctx *c, const yaml_parser_t *p)
{
    return fail(c, (int)p->problem_mark.line + 1, "yaml", "%s%s%s%s",
                p->problem ? p->problem : "syntax error", p->context ? " (" : "",
                p->context ? p->context : "", p->context ? ")" : "");
}

static int line_at(const char *buf, size_t off)
{
    int line = 1;
    for (size_t i = 0; i < off; i++)
        line += buf[i] == '\n';
    return line;
}

/* Read the whole file into *buf (NUL-terminated), refusing what cannot be
 * a scene: too large, a NUL byte, bytes that are not UTF-8. */
static int read_scene_text(const char *path, char **buf, size_t *len, const struct ctx *c)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        if (c->err && c->errlen)
            snprintf(c->err, c->errlen, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    /* room for the file as it is now (a file that grows meanwhile is
     * read up to the cap, in steps) */
    size_t cap = 4096, n = 0;
    char *b = NULL;
    int bad_read = 0;
    if (fseek(f, 0, SEEK_END) == 0) {
        long end = ftell(f);
        cap = end > 0 && end <= SCENE_MAX_BYTES ? (size_t)end + 1 : end > 0 ? SCENE_MAX_BYTES + 1 : 4096;
        rewind(f);
    }
    for (;;) {
        char *nb = realloc(b, cap + 1);
        if (!nb) {
            free(b);
            b = NULL;
            break;
        }
        b = nb;
        n += fread(b + n, 1, cap - n, f);
        if (ferror(f)) {
            bad_read = 1;
            break;
        }
        if (n < cap || cap > SCENE_MAX_BYTES)
            break;
        cap = cap * 2 > SCENE_MAX_BYTES + 1 ? SCENE_MAX_BYTES + 1 : cap * 2;
    }
    fclose(f);
    if (!b)
        return fail(c, 0, "scene", "out of memory");
    if (bad_read) {
        free(b);
        return fail(c, 0, "scene", "cannot read: %s", strerror(errno));
    }
    if (n > SCENE_MAX_BYTES) {
        free(b);
        return fail(c, 0, "scene", "larger than %d bytes: not a scene file", SCENE_MAX_BYTES);
    }
    b[n] = '\0';
    const char *nul = memchr(b, '\0', n);
    size_t bad;
    if (nul) {
        size_t off = (size_t)(nul - b);
        int line = line_at(b, off);
        free(b);
        return fail(c, line, "yaml", "a NUL byte at offset %zu: a scene is text", off);
    }
    if (!taxis_utf8_check(b, n, &bad)) {
        int line = line_at(b, bad);
        unsigned byte = (unsigned char)b[bad];
        free(b);
        return fail(c, line, "yaml", "not valid UTF-8 (byte 0x%02x at offset %zu)", byte, bad);
    }
    *buf = b;
    *len = n;
    return 0;
}

/* Parse the events alone: one document at most, nested at most
 * SCENE_MAX_DEPTH deep. Stops at the first excess, so a hostile nesting
 * costs no more than a legal one. */
static int check_structure(const char *buf, size_t n, const struct ctx *c)
{
    yaml_parser_t parser;
    yaml_event_t ev;
    int depth = 0, docs = 0, rc = 0;

    if (!yaml_parser_initialize(&parser))
        return fail(c, 0, "yaml", "cannot start the YAML parser");
    yaml_parser_set_input_string(&parser, (const unsigned char *)buf, n);
    for (int done = 0; !done && rc == 0;) {
        if (!yaml_parser_parse(&parser, &ev)) {
            rc = yaml_fail(c, &parser);
            break;
        }
        int line = (int)ev.start_mark.line + 1;
        switch (ev.type) {
        case YAML_DOCUMENT_START_EVENT:
            if (++docs > 1)
                rc = fail(c, line, "yaml", "more than one YAML document: a scene is one");
            break;
        case YAML_SEQUENCE_START_EVENT: case YAML_MAPPING_START_EVENT:
            if (++depth > SCENE_MAX_DEPTH)
                rc = fail(c, line, "yaml", "nested deeper than %d levels: not a scene",
                          SCENE_MAX_DEPTH);
            break;
        case YAML_SEQUENCE_END_EVENT: case YAML_MAPPING_END_EVENT:
            depth--;
            break;
        case YAML_STREAM_END_EVENT:
            done = 1;
            break;
        default:
            break;
        }
        yaml_event_delete(&ev);
    }
    yaml_parser_delete(&parser);
    return rc;
}

static int load_file(struct taxis_scene *s, const char *path, const struct ctx *c)
{
    yaml_parser_t parser;
    yaml_document_t doc;
    char *buf = NULL;
    size_t n = 0;
    int rc;

    if (read_scene_text(path, &buf, &n, c) < 0)
        return -1;
    if (check_structure(buf, n, c) < 0) {
        free(buf);
        return -1;
    }
    if (!yaml_parser_initialize(&parser)) {
        free(buf);
        return fail(c, 0, "yaml", "cannot start the YAML parser");
    }
    yaml_parser_set_input_string(&parser, (const unsigned char *)buf, n);
    if (!yaml_parser_load(&parser, &doc)) {
        rc = yaml_fail(c, &parser);
    } else {
        rc = load_document(s, &doc, c);
        yaml_document_delete(&doc);
    }
    yaml_parser_delete(&parser);
    free(buf);
    return rc;
}

/* ---- public ---------------------------------------------------------- */

void taxis_scene_defaults(struct taxis_scene *s)
{
    memset(s, 0, sizeof *s);
    copy_str(s->name, sizeof s->name, "scene");

    s->half_width = 0.5;
    s->boundary = TAXIS_PERIODIC;

    s->count = 2500;
    s->mass = 4e-4;
    s->diffusivity = 1e-2;
    s->sensitivity = 0.1;
    s->neighbours = 20;
    s->h_min = 0;
    s->kernel = TAXIS_KERNEL_CUBIC;
    s->diffusion_kernel = TAXIS_KERNEL_SAME;
    s->init = TAXIS_INIT_UNIFORM;

    s->patches = 100;
    s->scheme = TAXIS_SCHEME_NETLOGO;
    s->signal_diffusivity = 0.2;
    s->production = 0.3;
    s->evaporation = 0.1;
    s->gradient = TAXIS_GRADIENT_PLAIN;
    s->deposit = TAXIS_DEPOSIT_AGENT;

    s->detection = 0;
    s->learning = 1;
    s->learn_after = 40;
    s->lambda = 1;
    s->rho = 0.3;
    s->rho_prime = 0.1;
    s->threshold_count = TAXIS_THRESHOLD_NU;
    s->zone_rule = TAXIS_ZONE_MAX;

    s->dt = 1e-3;
    s->steps = 1000;
    s->seed = 1;
    s->cfl_limit = 1;
    s->cfl_action = TAXIS_CFL_STOP;

    s->render = 1;
    s->width = 512;
    s->height = 512;
    s->every = 10;
    s->layers = TAXIS_LAYER_SIGNAL | TAXIS_LAYER_LINKS | TAXIS_LAYER_PARTICLES | TAXIS_LAYER_OVERLAYS;
    s->backend = TAXIS_BACKEND_OSMESA;
    s->png = 1;
    s->colormap = TAXIS_CMAP_VIRIDIS;
    s->scale = TAXIS_SCALE_LINEAR;
    s->range_auto = 1;
    s->range_lo = 0;
    s->range_hi = 1;
    s->view_all = 1;
    s->particle_radius = 0.004;
    s->color_by = TAXIS_COLOR_STRUCTURE;
    s->particle_rgb[0] = s->particle_rgb[1] = s->particle_rgb[2] = 1;
    s->link_colormap = TAXIS_CMAP_GREYS;
    s->link_width = 1.5;
    s->link_raster = TAXIS_LINK_RASTER_CPU;
    s->particle_raster = TAXIS_LINK_RASTER_CPU;

    s->video = 1;
    s->fps = 30;
    s->crf = 23;
    copy_str(s->preset, sizeof s->preset, "ultrafast");
    copy_str(s->codec, sizeof s->codec, "libx264");

    s->dump_every = 0;
    s->checkpoint_every = 0;
    s->formats = TAXIS_FORMAT_CSV;

    s->nmontage = 0;
    s->montage_columns = 0;
    s->plots = 1;
}

/* The default name comes from the file's base name: made safe (see
 * is_safe_name) by replacing what would not be, rather than refused. */
static void safe_default_name(char *name)
{
    size_t n = strlen(name);
    for (size_t i = 0; i < n; i++) {
        unsigned char ch = (unsigned char)name[i];
        if (ch == '/' || ch < 0x20 || ch == 0x7f || (i == 0 && (ch == '.' || ch == '-')))
            name[i] = '_';
    }
    if (!taxis_utf8_valid(name, n))
        for (size_t i = 0; i < n; i++)
            if ((unsigned char)name[i] >= 0x80)
                name[i] = '_';
}

int taxis_scene_set(struct taxis_scene *s, const char *assignment, char *err, size_t errlen)
{
    struct ctx c = {s->path, err, errlen};
    char key[256];
    const char *eq = strchr(assignment, '=');
    struct taxis_scene tmp;
    int i, rc;

    if (!eq || eq == assignment)
        return fail(&c, TAXIS_LINE_SET, assignment, "expected KEY=VALUE");
    if ((size_t)(eq - assignment) >= sizeof key)
        return fail(&c, TAXIS_LINE_SET, "key", "is too long");
    memcpy(key, assignment, (size_t)(eq - assignment));
    key[eq - assignment] = '\0';
    char *kt = taxis_trim(key);
    i = key_index(kt);
    if (i < 0) {
        char msg[1024];
        unknown_key_text(kt, msg, sizeof msg);
        return fail(&c, TAXIS_LINE_SET, kt, "%s", msg);
    }

    /* Work on a copy so that a rejected value leaves the scene as it was. */
    tmp = *s;
    c.file = tmp.path;
    const char *value = eq + 1;
    if (is_list_key(&keys[i])) {
        rc = apply_list_text(&tmp, i, value, 0, TAXIS_LINE_SET, &c);
    } else {
        char buf[4096];
        if (strlen(value) >= sizeof buf)
            return fail(&c, TAXIS_LINE_SET, kt, "value is too long");
        snprintf(buf, sizeof buf, "%s", value);
        char *v = keys[i].type == K_STRING || keys[i].type == K_PATH ? buf : taxis_trim(buf);
        size_t n = strlen(v);
        /* A quoted value is taken literally, as YAML would. */
        int quoted = n >= 2 && (v[0] == '"' || v[0] == '\'') && v[n - 1] == v[0];
        if (quoted) {
            v[n - 1] = '\0';
            v++;
        }
        rc = apply_scalar(&tmp, i, v, 0, TAXIS_LINE_SET, 0, &c);
    }
    if (rc == 0)
        *s = tmp;
    return rc;
}

int taxis_scene_load(struct taxis_scene *s, const char *path, const char *const *sets, int nsets,
                     char *err, size_t errlen)
{
    struct ctx c = {path, err, errlen};

    if (err && errlen)
        err[0] = '\0';
    taxis_scene_defaults(s);
    if (path && *path) {
        const char *base = strrchr(path, '/');
        base = base ? base + 1 : path;
        const char *dot = strrchr(base, '.');
        size_t n = dot && dot != base ? (size_t)(dot - base) : strlen(base);
        if (n >= sizeof s->name)
            n = sizeof s->name - 1;
        if (n > 0) {
            memset(s->name, 0, sizeof s->name);
            memcpy(s->name, base, n);
            safe_default_name(s->name);
        }
        if (copy_str(s->path, sizeof s->path, path) < 0)
            return fail(&c, 0, "path", "longer than %d characters", TAXIS_PATH_MAX - 1);
        c.file = s->path;
        if (load_file(s, path, &c) < 0)
            return -1;
    }
    for (int j = 0; j < nsets; j++)
        if (taxis_scene_set(s, sets[j], err, errlen) < 0)
            return -1;
    return taxis_scene_validate(s, err, errlen);
}

/* Line of key a, or of key b when a was never set (a cross-key error
 * caused by b). */
static int line_of(const struct taxis_scene *s, const char *a, const char *b)
{
    int la = s->key_line[key_index(a)];
    return la || !b ? la : s->key_line[key_index(b)];
}

static int check_init_file(const struct taxis_scene *s, const struct ctx *c)
{
    const char *k = "agents.init_file";
    int line = line_of(s, k, "agents.init");
    char head[4096];
    FILE *f;

    if (!s->init_file[0])
        return fail(c, line, k, "agents.init = file needs an init_file (CSV with x,y columns)");
    f = fopen(s->init_file, "r");
    if (!f)
        return fail(c, line, k, "cannot open '%s': %s", s->init_file, strerror(errno));
    if (!fgets(head, sizeof head, f))
        head[0] = '\0';
    fclose(f);

    int cx, cy;
    if (taxis_positions_header(head, &cx, &cy) != 0)
        return fail(c, line, k, "'%s' has no x,y header columns", s->init_file);
    return 0;
}

int taxis_scene_validate(const struct taxis_scene *s, char *err, size_t errlen)
{
    struct ctx c = {s->path, err, errlen};
    char g[40], h[40];

    for (int i = 0; i < NKEYS; i++)
        if (check_key(s, i, &c) < 0)
            return -1;

    /* netlogo reads Ds and beta as per-tick fractions (docs/MODEL.md section 3). */
    if (s->scheme == TAXIS_SCHEME_NETLOGO) {
        static const char *const frac[] = {"signal.diffusivity", "signal.evaporation"};
        double v[2] = {s->signal_diffusivity, s->evaporation};
        for (int j = 0; j < 2; j++)
            if (v[j] < 0 || v[j] > 1) {
                fmt_num(g, sizeof g, v[j]);
                return fail(&c, line_of(s, frac[j], "signal.scheme"), frac[j],
                            "must be in [0, 1] with signal.scheme = netlogo (a fraction per step), got %s",
                            g);
            }
    }

    /* pde's production, dt alpha (mass on p) / vol_p, is already a patch
     * density: the per-patch reading is netlogo's alone. */
    if (s->scheme == TAXIS_SCHEME_PDE && s->deposit == TAXIS_DEPOSIT_PATCH)
        return fail(&c, line_of(s, "signal.deposit", "signal.scheme"), "signal.deposit",
                    "patch needs signal.scheme = netlogo (pde's deposit is already a patch density)");

    if (s->scheme == TAXIS_SCHEME_PDE) {
        int k = taxis_scene_pde_substeps(s);
        if (k > TAXIS_PDE_MAX_SUBSTEPS)
            return fail(&c, line_of(s, "signal.diffusivity", "signal.scheme"), "signal.diffusivity",
                        "with signal.scheme = pde a step would need %d%s sub-steps (at most %d): "
                        "lower signal.diffusivity or time.dt, or use fewer signal.patches",
                        k, k == INT_MAX ? " or more" : "", TAXIS_PDE_MAX_SUBSTEPS);
    }

    /* A zone wider than the domain holds every agent: no such scene. */
    if (s->h_min > 2 * sqrt(2) * s->half_width) {
        fmt_num(g, sizeof g, s->h_min);
        fmt_num(h, sizeof h, 2 * sqrt(2) * s->half_width);
        return fail(&c, line_of(s, "agents.h_min", "domain.half_width"), "agents.h_min",
                    "must be at most the domain's diagonal 2 sqrt(2) a = %s, got %s", h, g);
    }
    /* A particle disc wider than half the domain draws nothing readable
     * and costs a frame's area per agent. */
    if (s->particle_radius > s->half_width / 2) {
        fmt_num(g, sizeof g, s->particle_radius);
        fmt_num(h, sizeof h, s->half_width / 2);
        return fail(&c, line_of(s, "render.particle_radius", "domain.half_width"),
                    "render.particle_radius", "must be at most domain.half_width / 2 = %s, got %s", h, g);
    }

    if (s->init == TAXIS_INIT_DISKS && s->ndisks == 0)
        return fail(&c, line_of(s, "agents.disks", "agents.init"), "agents.disks",
                    "agents.init = disks needs at least one disk");
    for (int d = 0; d < s->ndisks; d++) {
        const struct taxis_disk *dk = &s->disks[d];
        double a = s->half_width;
        if (fabs(dk->x) + dk->r > a || fabs(dk->y) + dk->r > a) {
            char x[40], y[40], r[40];
            fmt_num(x, sizeof x, dk->x);
            fmt_num(y, sizeof y, dk->y);
            fmt_num(r, sizeof r, dk->r);
            fmt_num(g, sizeof g, a);
            return fail(&c, s->disk_line[d] ? s->disk_line[d] : line_of(s, "agents.disks", NULL),
                        "agents.disks", "disk %d [%s, %s, %s] is not inside the domain [-%s, %s]^2",
                        d + 1, x, y, r, g, g);
        }
    }
    if (s->init == TAXIS_INIT_FILE && check_init_file(s, &c) < 0)
        return -1;

    for (int j = 0; j < s->nmontage; j++)
        if (s->montage_steps[j] > s->steps) {
            /* the fix: the steps that are within the run, or more steps */
            char kept[256] = "";
            size_t len = 0;
            long last = 0;
            for (int k = 0; k < s->nmontage; k++)
                if (s->montage_steps[k] > last) last = s->montage_steps[k];
            for (int k = 0; k < s->nmontage && len < sizeof kept; k++)
                if (s->montage_steps[k] <= s->steps)
                    len += (size_t)snprintf(kept + len, sizeof kept - len, "%s%ld", len ? "," : "",
                                            s->montage_steps[k]);
            return fail(&c, s->montage_line[j] ? s->montage_line[j] : line_of(s, "figure.steps", NULL),
                        "figure.steps", "%ld is past time.steps = %ld: set time.steps to %ld or more, "
                        "or keep figure.steps within the run (--set figure.steps=%s)",
                        s->montage_steps[j], s->steps, last, len ? kept : "");
        }

    if (!s->view_all && (s->view_half > s->half_width || fabs(s->view_x) > s->half_width
                         || fabs(s->view_y) > s->half_width)) {
        char x[40], y[40];
        fmt_num(x, sizeof x, s->view_x);
        fmt_num(y, sizeof y, s->view_y);
        fmt_num(g, sizeof g, s->view_half);
        fmt_num(h, sizeof h, s->half_width);
        return fail(&c, line_of(s, "render.view", NULL), "render.view",
                    "[%s, %s, %s]: the centre must lie in the domain and the half width be <= a = %s",
                    x, y, g, h);
    }
    if (s->scale == TAXIS_SCALE_LOG && !s->range_auto && !(s->range_lo > 0)) {
        fmt_num(g, sizeof g, s->range_lo);
        fmt_num(h, sizeof h, s->range_hi);
        return fail(&c, line_of(s, "render.range", "render.scale"), "render.range",
                    "with render.scale = log, lo must be > 0, got [%s, %s]", g, h);
    }
    return 0;
}

/* ---- writing ---------------------------------------------------------- */

/* A double that reads back exactly and that YAML 1.1 readers see as a
 * float (it has a '.'): 1 -> "1.0", 1e-05 -> "1.0e-05". */
static void fmt_yaml_double(char *buf, size_t n, double v)
{
    char t[32];
    fmt_num(t, sizeof t, v);
    char *e = strchr(t, 'e');
    if (strchr(t, '.'))
        snprintf(buf, n, "%s", t);
    else if (e)
        snprintf(buf, n, "%.*s.0%s", (int)(e - t), t, e);
    else
        snprintf(buf, n, "%s.0", t);
}

/* The writer goes through libyaml's emitter, so that every string comes
 * back as it was: it quotes and escapes what YAML would otherwise read
 * differently (controls, U+0085, U+2028, a BOM, "null", "yes", ...). */
struct emit {
    yaml_emitter_t em;
    int ok;
};

static void emit_event(struct emit *e, yaml_event_t *ev, int made)
{
    if (!made || !yaml_emitter_emit(&e->em, ev))
        e->ok = 0;
}

static void emit_scalar(struct emit *e, const char *v, int quoted)
{
    yaml_event_t ev;
    if (!e->ok)
        return;
    int made = yaml_scalar_event_initialize(&ev, NULL, NULL, (yaml_char_t *)v, (int)strlen(v),
                                            !quoted, quoted,
                                            quoted ? YAML_DOUBLE_QUOTED_SCALAR_STYLE
                                                   : YAML_PLAIN_SCALAR_STYLE);
    emit_event(e, &ev, made);
}

static void emit_double(struct emit *e, double v)
{
    char b[48];
    fmt_yaml_double(b, sizeof b, v);
    emit_scalar(e, b, 0);
}

static void emit_seq(struct emit *e, int start)
{
    yaml_event_t ev;
    if (!e->ok)
        return;
    int made = start ? yaml_sequence_start_event_initialize(&ev, NULL, NULL, 1, YAML_FLOW_SEQUENCE_STYLE)
                     : yaml_sequence_end_event_initialize(&ev);
    emit_event(e, &ev, made);
}

static void emit_map(struct emit *e, int start)
{
    yaml_event_t ev;
    if (!e->ok)
        return;
    int made = start ? yaml_mapping_start_event_initialize(&ev, NULL, NULL, 1, YAML_BLOCK_MAPPING_STYLE)
                     : yaml_mapping_end_event_initialize(&ev);
    emit_event(e, &ev, made);
}

static void write_value(const struct taxis_scene *s, const struct key *k, struct emit *e)
{
    char b[48];
    switch (k->type) {
    case K_DOUBLE: {
        double v;
        memcpy(&v, cfld(s, k), sizeof v);
        emit_double(e, v);
        break;
    }
    case K_LONG: {
        long v;
        memcpy(&v, cfld(s, k), sizeof v);
        snprintf(b, sizeof b, "%ld", v);
        emit_scalar(e, b, 0);
        break;
    }
    case K_INT:
        snprintf(b, sizeof b, "%d", get_int(s, k));
        emit_scalar(e, b, 0);
        break;
    case K_ULONG: {
        unsigned long v;
        memcpy(&v, cfld(s, k), sizeof v);
        snprintf(b, sizeof b, "%lu", v);
        emit_scalar(e, b, 0);
        break;
    }
    case K_BOOL:
        emit_scalar(e, get_int(s, k) ? "true" : "false", 0);
        break;
    case K_ENUM: {
        int v = get_int(s, k), n = 0;
        while (k->names[n])
            n++;
        emit_scalar(e, v >= 0 && v < n ? k->names[v] : "?", 0);
        break;
    }
    case K_STRING: case K_PATH:
        emit_scalar(e, cfld(s, k), 1);
        break;
    case K_LAYERS: {
        unsigned bits;
        memcpy(&bits, cfld(s, k), sizeof bits);
        emit_seq(e, 1);
        for (int j = 0; k->names[j]; j++)
            if (bits & (1u << j))
                emit_scalar(e, k->names[j], 0);
        emit_seq(e, 0);
        break;
    }
    case K_DISKS:
        emit_seq(e, 1);
        for (int j = 0; j < s->ndisks; j++) {
            emit_seq(e, 1);
            emit_double(e, s->disks[j].x);
            emit_double(e, s->disks[j].y);
            emit_double(e, s->disks[j].r);
            emit_seq(e, 0);
        }
        emit_seq(e, 0);
        break;
    case K_RANGE:
        if (s->range_auto) {
            emit_scalar(e, "auto", 0);
        } else {
            emit_seq(e, 1);
            emit_double(e, s->range_lo);
            emit_double(e, s->range_hi);
            emit_seq(e, 0);
        }
        break;
    case K_VIEW:
        if (s->view_all) {
            emit_scalar(e, "all", 0);
        } else {
            emit_seq(e, 1);
            emit_double(e, s->view_x);
            emit_double(e, s->view_y);
            emit_double(e, s->view_half);
            emit_seq(e, 0);
        }
        break;
    case K_RGB:
        emit_seq(e, 1);
        for (int j = 0; j < 3; j++)
            emit_double(e, s->particle_rgb[j]);
        emit_seq(e, 0);
        break;
    case K_STEPS:
        emit_seq(e, 1);
        for (int j = 0; j < s->nmontage; j++) {
            snprintf(b, sizeof b, "%ld", s->montage_steps[j]);
            emit_scalar(e, b, 0);
        }
        emit_seq(e, 0);
        break;
    }
}

int taxis_scene_write(const struct taxis_scene *s, FILE *f)
{
    char section[32] = "";
    struct emit e = {.ok = 1};
    yaml_event_t ev;

    fputs("# taxis scene, every key resolved (docs/SCENE.md)\n", f);
    if (!yaml_emitter_initialize(&e.em))
        return -1;
    yaml_emitter_set_output_file(&e.em, f);
    yaml_emitter_set_unicode(&e.em, 1);
    yaml_emitter_set_width(&e.em, -1);
    yaml_emitter_set_indent(&e.em, 2);
    emit_event(&e, &ev, yaml_stream_start_event_initialize(&ev, YAML_UTF8_ENCODING));
    emit_event(&e, &ev, yaml_document_start_event_initialize(&ev, NULL, NULL, NULL, 1));
    emit_map(&e, 1);
    for (int i = 0; i < NKEYS; i++) {
        const struct key *k = &keys[i];
        const char *dot = strchr(k->name, '.');
        if (!dot) {
            if (section[0])
                emit_map(&e, 0);
            section[0] = '\0';
            emit_scalar(&e, k->name, 0);
        } else {
            size_t n = (size_t)(dot - k->name);
            if (strlen(section) != n || strncmp(section, k->name, n) != 0) {
                if (section[0])
                    emit_map(&e, 0);
                snprintf(section, sizeof section, "%.*s", (int)n, k->name);
                emit_scalar(&e, section, 0);
                emit_map(&e, 1);
            }
            emit_scalar(&e, dot + 1, 0);
        }
        write_value(s, k, &e);
    }
    if (section[0])
        emit_map(&e, 0);
    emit_map(&e, 0);
    emit_event(&e, &ev, yaml_document_end_event_initialize(&ev, 1));
    emit_event(&e, &ev, yaml_stream_end_event_initialize(&ev));
    if (e.ok && !yaml_emitter_flush(&e.em))
        e.ok = 0;
    yaml_emitter_delete(&e.em);
    return e.ok && !ferror(f) ? 0 : -1;
}

/* ---- derived numbers (docs/MODEL.md) ---------------------------------------- */

double taxis_scene_patch_size(const struct taxis_scene *s)
{
    return 2 * s->half_width / s->patches;   /* Δ = 2a/P */
}

int taxis_scene_view(const struct taxis_scene *s, struct taxis_view *v)
{
    const int P = s->patches;
    const double a = s->half_width, delta = taxis_scene_patch_size(s);
    *v = (struct taxis_view){ 0, 0, P, 0.0, 0.0, a, 1.0 };
    if (s->view_all) return 0;
    double nv = ceil(2.0 * s->view_half / delta - 1e-9);   /* 1e-9: an exact multiple stays */
    v->nv = nv < 1 ? 1 : nv > P ? P : (int)nv;
    v->ix0 = (int)floor((s->view_x + a) / delta - 0.5 * v->nv + 0.5);
    v->iy0 = (int)floor((s->view_y + a) / delta - 0.5 * v->nv + 0.5);
    if (s->boundary != TAXIS_PERIODIC) {               /* walls: keep the window inside */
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

/* θ = λρν + μρ′νn with μ = 1/n when learning and n > 0, else 0 (section 6). */
double taxis_scene_theta(const struct taxis_scene *s, long learning_steps)
{
    double mu = taxis_detect_learning_rate(s->learning, learning_steps);
    return taxis_detect_threshold(s->lambda, s->rho, s->rho_prime, mu, s->neighbours, learning_steps);
}

/* Radius of a disc holding ν other agents at the mean density N/(2a)². */
double taxis_scene_expected_zone_radius(const struct taxis_scene *s)
{
    double side = 2 * s->half_width;
    double density = (double)s->count / (side * side);
    double r = sqrt((double)s->neighbours / (PI * density));
    return r > s->h_min ? r : s->h_min;
}
