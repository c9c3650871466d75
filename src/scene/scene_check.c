/* scene_check: one key's value within its type's rules and its bounds
 * (run when a value is set and again by taxis_scene_validate), and the
 * message every scene error is written as: "file:line: key: what is
 * wrong". */
#include "scene_keys.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/safefile.h"
#include "model/util.h"

/* ---- messages -------------------------------------------------------- */

void taxis_scene_fmt_num(char *buf, size_t n, double v)
{
    for (int p = 1; p <= 17; p++) {
        snprintf(buf, n, "%.*g", p, v);
        if (strtod(buf, NULL) == v) return;
    }
}

static void fmt_loc(char *buf, size_t n, const char *file, int line)
{
    const char *f = file && *file ? file : "scene";
    if (line == TAXIS_LINE_SET) snprintf(buf, n, "--set");
    else if (line > 0) snprintf(buf, n, "%s:%d", f, line);
    else snprintf(buf, n, "%s", f);
}

int taxis_scene_fail(const struct taxis_scene_ctx *c, int line, const char *key, const char *fmt, ...)
{
    char loc[TAXIS_PATH_MAX + 32], msg[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    fmt_loc(loc, sizeof loc, c->file, line);
    if (c->err && c->errlen) snprintf(c->err, c->errlen, "%s: %s: %s", loc, key, msg);
    return -1;
}

int taxis_scene_key_error(const struct taxis_scene *s, const char *key, char *err, size_t errlen,
                          const char *fmt, ...)
{
    char msg[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    const int i = taxis_scene_key_index(key);
    const struct taxis_scene_ctx c = { s->path, err, errlen };
    return taxis_scene_fail(&c, i < 0 ? 0 : s->key_line[i], key, "%s", msg);
}

void taxis_scene_list_names(char *buf, size_t n, const char *const *names)
{
    size_t used = 0;
    buf[0] = '\0';
    for (int i = 0; names[i] && used < n; i++)
        used += (size_t)snprintf(buf + used, n - used, "%s%s", i ? ", " : "", names[i]);
}

/* ---- bounds ------------------------------------------------------------ */

/* "in 1..8192", "in (0, 1e+06]", ">= 0": key k's bounds as a message says them. */
const char *taxis_scene_bound_text(const struct taxis_key *k, int integer, char *buf, size_t n)
{
    char lo[32], hi[32];
    taxis_scene_fmt_num(lo, sizeof lo, k->lo);
    taxis_scene_fmt_num(hi, sizeof hi, k->hi);
    if (integer) {
        snprintf(lo, sizeof lo, "%.0f", k->lo);
        snprintf(hi, sizeof hi, "%.0f", k->hi);
    }
    if (k->hi_kind && integer) snprintf(buf, n, "in %s..%s", lo, hi);
    else if (k->hi_kind) snprintf(buf, n, "in %c%s, %s]", k->lo_kind, lo, hi);
    else snprintf(buf, n, "%s %s", k->lo_kind == '(' ? ">" : ">=", lo);
    return buf;
}

static int out_of_bounds(const struct taxis_key *k, double v)
{
    if (k->lo_kind == '[' && !(v >= k->lo)) return 1;
    if (k->lo_kind == '(' && !(v > k->lo)) return 1;
    if (k->hi_kind == ']' && !(v <= k->hi)) return 1;
    return 0;
}

/* A name that is one directory entry of its own under the output folder:
 * not ".", "..", hidden or an option, no separator, no control byte. */
static int is_safe_name(const char *str)
{
    if (str[0] == '.' || str[0] == '-') return 0;
    for (const unsigned char *p = (const unsigned char *)str; *p; p++)
        if (*p == '/' || *p < 0x20 || *p == 0x7f) return 0;
    return 1;
}

/* ---- one check a type -------------------------------------------------- */

/* What each check reads: the scene, the key, the line it was set at. */
struct check {
    const struct taxis_scene *s;
    const struct taxis_key *k;
    int line;
    const struct taxis_scene_ctx *c;
};

static int check_double(const struct check *x)
{
    char b[80], g[40];
    double v;
    memcpy(&v, key_cfield(x->s, x->k), sizeof v);
    if (!isfinite(v)) return taxis_scene_fail(x->c, x->line, x->k->name, "must be a finite number");
    if (out_of_bounds(x->k, v)) {
        taxis_scene_fmt_num(g, sizeof g, v);
        return taxis_scene_fail(x->c, x->line, x->k->name, "must be %s, got %s",
                                taxis_scene_bound_text(x->k, 0, b, sizeof b), g);
    }
    return 0;
}

static int check_integer(const struct check *x)
{
    char b[80];
    long v;
    if (x->k->type == K_INT) v = key_int(x->s, x->k);
    else memcpy(&v, key_cfield(x->s, x->k), sizeof v);
    if (out_of_bounds(x->k, (double)v))
        return taxis_scene_fail(x->c, x->line, x->k->name, "must be %s, got %ld",
                                taxis_scene_bound_text(x->k, 1, b, sizeof b), v);
    return 0;
}

static int check_enum(const struct check *x)
{
    char b[80];
    int v = key_int(x->s, x->k);
    if (v < 0 || v >= names_count(x->k->names)) {
        taxis_scene_list_names(b, sizeof b, x->k->names);
        return taxis_scene_fail(x->c, x->line, x->k->name, "must be one of %s, got value %d", b, v);
    }
    return 0;
}

static int check_string(const struct check *x)
{
    const struct taxis_key *k = x->k;
    const char *str = key_cfield(x->s, k);
    if (!memchr(str, '\0', k->size)) return taxis_scene_fail(x->c, x->line, k->name, "is not terminated");
    if ((k->flags & F_NONEMPTY) && !*str)
        return taxis_scene_fail(x->c, x->line, k->name, "must not be empty");
    if (!taxis_utf8_valid(str, strlen(str)))
        return taxis_scene_fail(x->c, x->line, k->name, "is not valid UTF-8");
    if ((k->flags & F_FILENAME) && !is_safe_name(str))
        return taxis_scene_fail(x->c, x->line, k->name,
                                "must be a plain file name (not starting with '.' or '-', without '/' or "
                                "control characters)");
    char why[TAXIS_PATH_MAX + 80];
    if ((k->flags & (F_READ_FILE | F_READ_DIR)) && *str &&
        taxis_path_readable(str, k->flags & F_READ_DIR ? TAXIS_READ_DIR : TAXIS_READ_FILE, why, sizeof why))
        return taxis_scene_fail(x->c, x->line, k->name, "%s", why);
    return 0;
}

/* render.layers, output.format: a set of named bits. */
static int check_bits(const struct check *x)
{
    char b[80];
    unsigned bits;
    memcpy(&bits, key_cfield(x->s, x->k), sizeof bits);
    if (bits & ~((1u << names_count(x->k->names)) - 1u))
        return taxis_scene_fail(x->c, x->line, x->k->name, "unknown bits 0x%x", bits);
    if ((x->k->flags & F_NONEMPTY) && !bits) {
        taxis_scene_list_names(b, sizeof b, x->k->names);
        return taxis_scene_fail(x->c, x->line, x->k->name, "must name at least one of %s", b);
    }
    return 0;
}

static int check_disks(const struct check *x)
{
    const struct taxis_scene *s = x->s;
    char g[40];
    if (s->ndisks < 0 || s->ndisks > TAXIS_MAX_DISKS)
        return taxis_scene_fail(x->c, x->line, x->k->name, "at most %d disks, got %d", TAXIS_MAX_DISKS,
                                s->ndisks);
    for (int d = 0; d < s->ndisks; d++) {
        const struct taxis_disk *dk = &s->disks[d];
        int dl = s->disk_line[d] ? s->disk_line[d] : x->line;
        if (!isfinite(dk->x) || !isfinite(dk->y) || !isfinite(dk->r))
            return taxis_scene_fail(x->c, dl, x->k->name, "disk %d: must be finite numbers", d + 1);
        if (!(dk->r > 0)) {
            taxis_scene_fmt_num(g, sizeof g, dk->r);
            return taxis_scene_fail(x->c, dl, x->k->name, "disk %d: radius must be > 0, got %s", d + 1, g);
        }
    }
    return 0;
}

static int check_range(const struct check *x)
{
    const struct taxis_scene *s = x->s;
    char g[40], h[40];
    if (!s->range_auto && !(s->range_lo < s->range_hi)) {
        taxis_scene_fmt_num(g, sizeof g, s->range_lo);
        taxis_scene_fmt_num(h, sizeof h, s->range_hi);
        return taxis_scene_fail(x->c, x->line, x->k->name, "lo must be < hi, got [%s, %s]", g, h);
    }
    if (!s->range_auto && !(fabs(s->range_lo) <= 1e300 && fabs(s->range_hi) <= 1e300))
        return taxis_scene_fail(x->c, x->line, x->k->name, "must be finite numbers in [-1e300, 1e300]");
    return 0;
}

static int check_view(const struct check *x)
{
    const struct taxis_scene *s = x->s;
    char g[40];
    if (s->view_all) return 0;
    if (!isfinite(s->view_x) || !isfinite(s->view_y) || !isfinite(s->view_half))
        return taxis_scene_fail(x->c, x->line, x->k->name, "must be finite numbers");
    if (!(s->view_half > 0)) {
        taxis_scene_fmt_num(g, sizeof g, s->view_half);
        return taxis_scene_fail(x->c, x->line, x->k->name, "half width must be > 0, got %s", g);
    }
    return 0;
}

static int check_rgb(const struct check *x)
{
    char g[40];
    for (int j = 0; j < 3; j++)
        if (out_of_bounds(x->k, x->s->particle_rgb[j])) {
            taxis_scene_fmt_num(g, sizeof g, x->s->particle_rgb[j]);
            return taxis_scene_fail(x->c, x->line, x->k->name, "component %d must be in [0, 1], got %s",
                                    j + 1, g);
        }
    return 0;
}

static int check_steps(const struct check *x)
{
    const struct taxis_scene *s = x->s;
    if (s->nmontage < 0 || s->nmontage > TAXIS_MAX_MONTAGE)
        return taxis_scene_fail(x->c, x->line, x->k->name, "at most %d entries, got %d", TAXIS_MAX_MONTAGE,
                                s->nmontage);
    for (int j = 0; j < s->nmontage; j++)
        if (s->montage_steps[j] < 0)
            return taxis_scene_fail(x->c, s->montage_line[j] ? s->montage_line[j] : x->line, x->k->name,
                                    "must be >= 0, got %ld", s->montage_steps[j]);
    return 0;
}

int taxis_scene_check_key(const struct taxis_scene *s, int i, const struct taxis_scene_ctx *c)
{
    const struct check x = { s, &taxis_scene_keys[i], s->key_line[i], c };
    switch (x.k->type) {
    case K_DOUBLE: return check_double(&x);
    case K_LONG:
    case K_INT: return check_integer(&x);
    case K_ULONG:
    case K_BOOL: return 0;
    case K_ENUM: return check_enum(&x);
    case K_STRING:
    case K_PATH: return check_string(&x);
    case K_LAYERS: return check_bits(&x);
    case K_DISKS: return check_disks(&x);
    case K_RANGE: return check_range(&x);
    case K_VIEW: return check_view(&x);
    case K_RGB: return check_rgb(&x);
    case K_STEPS: return check_steps(&x);
    }
    return 0;
}
