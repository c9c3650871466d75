/* scene_types: what each type of key does, one operations entry a type
 * (as Redis's config.c has a typeInterface): how a value's text becomes
 * its field (parse, parse_list, parse_text), the rules the field keeps
 * (check), how it is written back as YAML (write) and as the text --set
 * takes (get). The key table (scene_keys.c) gives each key its type;
 * scene_apply.c, scene_check.c, scene_write.c and scene_yaml.c walk the
 * keys and call these, so a new type is one block here and one entry. */
#include "scene_keys.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "model/safefile.h"
#include "model/util.h"
#include "yaml_util.h"

/* ---- what the types share ------------------------------------------------ */

static int parse_double(const char *str, double *out)
{
    char *end;
    if (!*str || isspace((unsigned char)*str)) return -1;
    errno = 0;
    double v = strtod(str, &end);
    if (*end || errno == ERANGE || !isfinite(v)) return -1;
    *out = v;
    return 0;
}

/* Integers; "1e3" is accepted as long as it is an exact integer. */
static int parse_long(const char *str, long *out)
{
    char *end;
    if (!*str || isspace((unsigned char)*str)) return -1;
    errno = 0;
    long v = strtol(str, &end, 10);
    if (!*end && errno != ERANGE) {
        *out = v;
        return 0;
    }
    double d;
    if (parse_double(str, &d) < 0 || d != floor(d) || fabs(d) >= 9.2e18) return -1;
    *out = (long)d;
    return 0;
}

static int out_of_bounds(const struct taxis_key *k, double v)
{
    if (k->lo_kind == '[' && !(v >= k->lo)) return 1;
    if (k->lo_kind == '(' && !(v > k->lo)) return 1;
    if (k->hi_kind == ']' && !(v <= k->hi)) return 1;
    return 0;
}

/* A double that reads back exactly and that YAML 1.1 readers see as a
 * float (it has a '.'): 1 -> "1.0", 1e-05 -> "1.0e-05". */
static void fmt_yaml_double(char *buf, size_t n, double v)
{
    char t[32];
    taxis_scene_fmt_num(t, sizeof t, v);
    char *e = strchr(t, 'e');
    if (strchr(t, '.')) snprintf(buf, n, "%s", t);
    else if (e) snprintf(buf, n, "%.*s.0%s", (int)(e - t), t, e);
    else snprintf(buf, n, "%s.0", t);
}

static void emit_double(struct taxis_yaml_emit *e, double v)
{
    char b[48];
    fmt_yaml_double(b, sizeof b, v);
    taxis_yaml_scalar(e, b, 0);
}

/* Numbers as a flow list: [a, b, c]. */
static void write_numbers(struct taxis_yaml_emit *e, const double *v, int n)
{
    taxis_yaml_seq(e, 1);
    for (int j = 0; j < n; j++) emit_double(e, v[j]);
    taxis_yaml_seq(e, 0);
}

static void put(struct taxis_scene_text *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void put(struct taxis_scene_text *t, const char *fmt, ...)
{
    if (t->over) return;
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(t->buf + t->len, t->cap - t->len, fmt, ap);
    va_end(ap);
    if (n < 0 || (size_t)n >= t->cap - t->len) t->over = 1;
    else t->len += (size_t)n;
}

/* Reals as the YAML writes them, comma-separated. */
static void put_reals(struct taxis_scene_text *t, const double *v, int n)
{
    char b[48];
    for (int j = 0; j < n; j++) {
        fmt_yaml_double(b, sizeof b, v[j]);
        put(t, "%s%s", j ? "," : "", b);
    }
}

/* n numbers of a list, each at its line, into v. */
static int parse_numbers(const struct taxis_key *k, const struct taxis_scene_item *it, int n, double *v,
                         const struct taxis_scene_ctx *c)
{
    for (int j = 0; j < n; j++)
        if (parse_double(it[j].str, &v[j]) < 0)
            return taxis_scene_fail(c, it[j].line, k->name, "expected a number, got '%s'", it[j].str);
    return 0;
}

/* A list type given a scalar, or a scalar type given a list. */
static int parse_not_scalar(struct taxis_scene *s, const struct taxis_key *k, const char *str, int plain,
                            int line, int from_file, const struct taxis_scene_ctx *c)
{
    (void)s, (void)plain, (void)from_file;
    return taxis_scene_fail(c, line, k->name, "expected a list, got '%s'", str);
}

static int parse_not_list(struct taxis_scene *s, const struct taxis_key *k, const struct taxis_scene_item *it,
                          int n, int line, const struct taxis_scene_ctx *c)
{
    (void)s, (void)it, (void)n;
    return taxis_scene_fail(c, line, k->name, "expected %s, got a list", taxis_key_type_ops[k->type].word);
}

/* A list written as one string: "a,b,c" or "[a, b, c]". */
static int parse_text_items(struct taxis_scene *s, const struct taxis_key *k, char *t, int line,
                            const struct taxis_scene_ctx *c)
{
    struct taxis_scene_item it[TAXIS_SCENE_MAX_ITEMS + 1];
    size_t len = strlen(t);
    if (len >= 2 && t[0] == '[' && t[len - 1] == ']') {
        t[len - 1] = '\0';
        t++;
    }
    int n = taxis_scene_split(t, ',', it, TAXIS_SCENE_MAX_ITEMS, line);
    if (n > TAXIS_SCENE_MAX_ITEMS) return taxis_scene_fail(c, line, k->name, "too many entries");
    return taxis_key_type_ops[k->type].parse_list(s, k, it, n, line, c);
}

/* ---- real: a double within its bounds ------------------------------------- */

static int parse_real(struct taxis_scene *s, const struct taxis_key *k, const char *str, int plain, int line,
                      int from_file, const struct taxis_scene_ctx *c)
{
    (void)plain, (void)from_file;
    double v;
    if (parse_double(str, &v) < 0)
        return taxis_scene_fail(c, line, k->name, "expected a number, got '%s'", str);
    memcpy(key_field(s, k), &v, sizeof v);
    return 0;
}

static int check_real(const struct taxis_scene_check *x)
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

static void write_real(const struct taxis_scene *s, const struct taxis_key *k, struct taxis_yaml_emit *e)
{
    double v;
    memcpy(&v, key_cfield(s, k), sizeof v);
    emit_double(e, v);
}

static void get_real(const struct taxis_scene *s, const struct taxis_key *k, struct taxis_scene_text *t)
{
    double v;
    memcpy(&v, key_cfield(s, k), sizeof v);
    put_reals(t, &v, 1);
}

/* ---- long, int: an integer within its bounds ------------------------------ */

static int parse_long_key(struct taxis_scene *s, const struct taxis_key *k, const char *str, int plain,
                          int line, int from_file, const struct taxis_scene_ctx *c)
{
    (void)plain, (void)from_file;
    long v;
    if (parse_long(str, &v) < 0)
        return taxis_scene_fail(c, line, k->name, "expected an integer, got '%s'", str);
    memcpy(key_field(s, k), &v, sizeof v);
    return 0;
}

static int parse_int_key(struct taxis_scene *s, const struct taxis_key *k, const char *str, int plain,
                         int line, int from_file, const struct taxis_scene_ctx *c)
{
    (void)plain, (void)from_file;
    char b[160];
    long v;
    if (parse_long(str, &v) < 0)
        return taxis_scene_fail(c, line, k->name, "expected an integer, got '%s'", str);
    if (v < INT_MIN || v > INT_MAX) {
        if (k->hi_kind)
            return taxis_scene_fail(c, line, k->name, "must be %s, got %ld",
                                    taxis_scene_bound_text(k, 1, b, sizeof b), v);
        return taxis_scene_fail(c, line, k->name, "%ld is out of range", v);
    }
    key_set_int(s, k, (int)v);
    return 0;
}

static int check_integer(const struct taxis_scene_check *x)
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

static void write_long(const struct taxis_scene *s, const struct taxis_key *k, struct taxis_yaml_emit *e)
{
    char b[48];
    long v;
    memcpy(&v, key_cfield(s, k), sizeof v);
    snprintf(b, sizeof b, "%ld", v);
    taxis_yaml_scalar(e, b, 0);
}

static void get_long(const struct taxis_scene *s, const struct taxis_key *k, struct taxis_scene_text *t)
{
    long v;
    memcpy(&v, key_cfield(s, k), sizeof v);
    put(t, "%ld", v);
}

static void write_int(const struct taxis_scene *s, const struct taxis_key *k, struct taxis_yaml_emit *e)
{
    char b[48];
    snprintf(b, sizeof b, "%d", key_int(s, k));
    taxis_yaml_scalar(e, b, 0);
}

static void get_int(const struct taxis_scene *s, const struct taxis_key *k, struct taxis_scene_text *t)
{
    put(t, "%d", key_int(s, k));
}

/* ---- ulong: an integer >= 0 (a seed) -------------------------------------- */

static int parse_ulong(struct taxis_scene *s, const struct taxis_key *k, const char *str, int plain, int line,
                       int from_file, const struct taxis_scene_ctx *c)
{
    (void)plain, (void)from_file;
    long v;
    if (parse_long(str, &v) < 0)
        return taxis_scene_fail(c, line, k->name, "expected an integer, got '%s'", str);
    if (v < 0) return taxis_scene_fail(c, line, k->name, "must be >= 0, got %ld", v);
    unsigned long u = (unsigned long)v;
    memcpy(key_field(s, k), &u, sizeof u);
    return 0;
}

static void write_ulong(const struct taxis_scene *s, const struct taxis_key *k, struct taxis_yaml_emit *e)
{
    char b[48];
    unsigned long v;
    memcpy(&v, key_cfield(s, k), sizeof v);
    snprintf(b, sizeof b, "%lu", v);
    taxis_yaml_scalar(e, b, 0);
}

static void get_ulong(const struct taxis_scene *s, const struct taxis_key *k, struct taxis_scene_text *t)
{
    unsigned long v;
    memcpy(&v, key_cfield(s, k), sizeof v);
    put(t, "%lu", v);
}

/* ---- bool: true/false, yes/no, on/off, 1/0 -------------------------------- */

static int parse_bool_word(const char *str, int *out)
{
    static const char *const yes[] = { "true", "yes", "on", "1", NULL };
    static const char *const no[] = { "false", "no", "off", "0", NULL };
    char low[8];
    if (strlen(str) >= sizeof low) return -1;
    for (size_t i = 0; i < sizeof low; i++) {
        low[i] = (char)tolower((unsigned char)str[i]);
        if (!str[i]) break;
    }
    for (int i = 0; yes[i]; i++) {
        if (strcmp(low, yes[i]) == 0) {
            *out = 1;
            return 0;
        }
        if (strcmp(low, no[i]) == 0) {
            *out = 0;
            return 0;
        }
    }
    return -1;
}

static int parse_bool(struct taxis_scene *s, const struct taxis_key *k, const char *str, int plain, int line,
                      int from_file, const struct taxis_scene_ctx *c)
{
    (void)plain, (void)from_file;
    int v;
    if (parse_bool_word(str, &v) < 0)
        return taxis_scene_fail(c, line, k->name, "expected true or false, got '%s'", str);
    key_set_int(s, k, v);
    return 0;
}

static void write_bool(const struct taxis_scene *s, const struct taxis_key *k, struct taxis_yaml_emit *e)
{
    taxis_yaml_scalar(e, key_int(s, k) ? "true" : "false", 0);
}

static void get_bool(const struct taxis_scene *s, const struct taxis_key *k, struct taxis_scene_text *t)
{
    put(t, "%s", key_int(s, k) ? "true" : "false");
}

/* ---- enum: one of the key's names ---------------------------------------- */

static int parse_enum(struct taxis_scene *s, const struct taxis_key *k, const char *str, int plain, int line,
                      int from_file, const struct taxis_scene_ctx *c)
{
    (void)plain, (void)from_file;
    char b[160];
    int v = taxis_scene_parse_enum(str, k->names);
    if (v < 0) {
        taxis_scene_list_names(b, sizeof b, k->names);
        return taxis_scene_fail(c, line, k->name, "expected one of %s, got '%s'", b, str);
    }
    key_set_int(s, k, v);
    return 0;
}

static int check_enum(const struct taxis_scene_check *x)
{
    char b[80];
    int v = key_int(x->s, x->k);
    if (v < 0 || v >= names_count(x->k->names)) {
        taxis_scene_list_names(b, sizeof b, x->k->names);
        return taxis_scene_fail(x->c, x->line, x->k->name, "must be one of %s, got value %d", b, v);
    }
    return 0;
}

static const char *enum_name(const struct taxis_scene *s, const struct taxis_key *k)
{
    int v = key_int(s, k);
    return v >= 0 && v < names_count(k->names) ? k->names[v] : "?";
}

static void write_enum(const struct taxis_scene *s, const struct taxis_key *k, struct taxis_yaml_emit *e)
{
    taxis_yaml_scalar(e, enum_name(s, k), 0);
}

static void get_enum(const struct taxis_scene *s, const struct taxis_key *k, struct taxis_scene_text *t)
{
    put(t, "%s", enum_name(s, k));
}

/* ---- string, path: text in a fixed buffer; a path made absolute ---------- */

/* Make a relative path absolute against dir (or the cwd when dir is NULL). */
static int resolve_path(char *dst, size_t size, const char *path, const char *dir)
{
    char buf[2 * TAXIS_PATH_MAX + 2], cwd[TAXIS_PATH_MAX];
    if (!*path || path[0] == '/') return taxis_scene_copy_str(dst, size, path);
    if (dir && *dir) snprintf(buf, sizeof buf, "%s/%s", dir, path);
    else snprintf(buf, sizeof buf, "%s", path);
    if (buf[0] != '/' && getcwd(cwd, sizeof cwd)) {
        char tmp[sizeof buf + sizeof cwd];
        const char *rel = buf;
        while (rel[0] == '.' && rel[1] == '/') rel += 2;
        snprintf(tmp, sizeof tmp, "%s/%s", cwd, rel);
        return taxis_scene_copy_str(dst, size, tmp);
    }
    return taxis_scene_copy_str(dst, size, buf);
}

/* plain: a plain YAML scalar (null applies); from_file: a path resolves
 * against the scene's folder rather than the working one. */
static int parse_text(struct taxis_scene *s, const struct taxis_key *k, const char *str, int plain, int line,
                      int from_file, const struct taxis_scene_ctx *c)
{
    const char *v = plain && taxis_scene_is_null(str) ? "" : str;
    int r;
    if (k->type == K_PATH) {
        char dir[TAXIS_PATH_MAX];
        if (k->flags & F_FROM_CWD) from_file = 0;
        taxis_path_dir(from_file ? c->file : "", dir, sizeof dir);
        r = resolve_path(key_field(s, k), k->size, v, from_file ? dir : NULL);
    } else {
        r = taxis_scene_copy_str(key_field(s, k), k->size, v);
    }
    if (r < 0) return taxis_scene_fail(c, line, k->name, "longer than %zu characters", k->size - 1);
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

static int check_text(const struct taxis_scene_check *x)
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

static void write_text(const struct taxis_scene *s, const struct taxis_key *k, struct taxis_yaml_emit *e)
{
    taxis_yaml_scalar(e, key_cfield(s, k), 1);
}

static void get_text(const struct taxis_scene *s, const struct taxis_key *k, struct taxis_scene_text *t)
{
    const char *v = key_cfield(s, k);
    size_t n = strlen(v);
    /* set takes a quoted value literally: a value that looks quoted
     * itself is quoted once more, with the other mark */
    if (n >= 2 && (v[0] == '"' || v[0] == '\'') && v[n - 1] == v[0])
        put(t, v[0] == '"' ? "'%s'" : "\"%s\"", v);
    else put(t, "%s", v);
}

/* ---- layers: a set of the key's names, one bit each ----------------------- */

static int parse_layers(struct taxis_scene *s, const struct taxis_key *k, const struct taxis_scene_item *it,
                        int n, int line, const struct taxis_scene_ctx *c)
{
    (void)line;
    char b[160];
    unsigned bits = 0;
    for (int j = 0; j < n; j++) {
        int v = taxis_scene_parse_enum(it[j].str, k->names);
        if (v < 0) {
            taxis_scene_list_names(b, sizeof b, k->names);
            return taxis_scene_fail(c, it[j].line, k->name, "expected one of %s, got '%s'", b, it[j].str);
        }
        bits |= 1u << v;
    }
    memcpy(key_field(s, k), &bits, sizeof bits);
    return 0;
}

static int check_layers(const struct taxis_scene_check *x)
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

static void write_layers(const struct taxis_scene *s, const struct taxis_key *k, struct taxis_yaml_emit *e)
{
    unsigned bits;
    memcpy(&bits, key_cfield(s, k), sizeof bits);
    taxis_yaml_seq(e, 1);
    for (int j = 0; k->names[j]; j++)
        if (bits & (1u << j)) taxis_yaml_scalar(e, k->names[j], 0);
    taxis_yaml_seq(e, 0);
}

static void get_layers(const struct taxis_scene *s, const struct taxis_key *k, struct taxis_scene_text *t)
{
    unsigned bits;
    int m = 0;
    memcpy(&bits, key_cfield(s, k), sizeof bits);
    for (int j = 0; k->names[j]; j++)
        if (bits & (1u << j)) put(t, "%s%s", m++ ? "," : "", k->names[j]);
}

/* ---- disks: agents.disks, triples (x, y, r) -------------------------------- */

/* n triples onto agents.disks, each disk with its line. */
static int set_disks(struct taxis_scene *s, const struct taxis_key *k, struct taxis_scene_item (*d)[3],
                     const int *dline, int n, int line, const struct taxis_scene_ctx *c)
{
    if (n > TAXIS_MAX_DISKS)
        return taxis_scene_fail(c, line, k->name, "at most %d disks, got %d", TAXIS_MAX_DISKS, n);
    for (int j = 0; j < n; j++) {
        double v[3];
        for (int e = 0; e < 3; e++)
            if (parse_double(d[j][e].str, &v[e]) < 0)
                return taxis_scene_fail(c, d[j][e].line, k->name, "disk %d: expected a number, got '%s'",
                                        j + 1, d[j][e].str);
        s->model.disks[j].x = v[0];
        s->model.disks[j].y = v[1];
        s->model.disks[j].r = v[2];
        s->disk_line[j] = dline[j];
    }
    for (int j = n; j < TAXIS_MAX_DISKS; j++) {
        memset(&s->model.disks[j], 0, sizeof s->model.disks[j]);
        s->disk_line[j] = 0;
    }
    s->model.ndisks = n;
    return 0;
}

int taxis_scene_apply_disks(struct taxis_scene *s, int i, struct taxis_scene_item (*d)[3], const int *dline,
                            int n, int line, const struct taxis_scene_ctx *c)
{
    if (set_disks(s, &taxis_scene_keys[i], d, dline, n, line, c) < 0) return -1;
    s->key_line[i] = line;
    return taxis_scene_check_key(s, i, c);
}

/* Disks written as one string: "x,y,r;x,y,r", each maybe in brackets. */
static int parse_disks_text(struct taxis_scene *s, const struct taxis_key *k, char *t, int line,
                            const struct taxis_scene_ctx *c)
{
    struct taxis_scene_item d[TAXIS_MAX_DISKS + 1][3];
    struct taxis_scene_item parts[TAXIS_MAX_DISKS + 2];
    int dline[TAXIS_MAX_DISKS + 1];
    size_t len = strlen(t);
    if (len >= 2 && t[0] == '[' && t[len - 1] == ']') {
        t[len - 1] = '\0';
        t++;
    }
    int nd = taxis_scene_split(t, ';', parts, TAXIS_MAX_DISKS + 1, line);
    if (nd > TAXIS_MAX_DISKS)
        return taxis_scene_fail(c, line, k->name, "at most %d disks, got more", TAXIS_MAX_DISKS);
    for (int j = 0; j < nd; j++) {
        struct taxis_scene_item xyz[4];
        char *p = (char *)parts[j].str;
        size_t pl = strlen(p);
        if (pl >= 2 && p[0] == '[' && p[pl - 1] == ']') {
            p[pl - 1] = '\0';
            p = taxis_trim(p + 1);
        }
        if (taxis_scene_split(p, ',', xyz, 3, line) != 3)
            return taxis_scene_fail(c, line, k->name, "disk %d: expected x,y,r, got '%s'", j + 1, p);
        memcpy(d[j], xyz, sizeof d[j]);
        dline[j] = line;
    }
    return set_disks(s, k, d, dline, nd, line, c);
}

static int check_disks(const struct taxis_scene_check *x)
{
    const struct taxis_scene *s = x->s;
    char g[40];
    if (s->model.ndisks < 0 || s->model.ndisks > TAXIS_MAX_DISKS)
        return taxis_scene_fail(x->c, x->line, x->k->name, "at most %d disks, got %d", TAXIS_MAX_DISKS,
                                s->model.ndisks);
    for (int d = 0; d < s->model.ndisks; d++) {
        const struct taxis_disk *dk = &s->model.disks[d];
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

static void write_disks(const struct taxis_scene *s, const struct taxis_key *k, struct taxis_yaml_emit *e)
{
    (void)k;
    taxis_yaml_seq(e, 1);
    for (int j = 0; j < s->model.ndisks; j++)
        write_numbers(e, (const double[3]){ s->model.disks[j].x, s->model.disks[j].y, s->model.disks[j].r },
                      3);
    taxis_yaml_seq(e, 0);
}

static void get_disks(const struct taxis_scene *s, const struct taxis_key *k, struct taxis_scene_text *t)
{
    (void)k;
    for (int j = 0; j < s->model.ndisks; j++) {
        if (j) put(t, ";");
        put_reals(t, (const double[3]){ s->model.disks[j].x, s->model.disks[j].y, s->model.disks[j].r }, 3);
    }
}

/* ---- range: render.range, auto or [lo, hi] --------------------------------- */

static int parse_range_word(struct taxis_scene *s, const struct taxis_key *k, const char *str, int plain,
                            int line, int from_file, const struct taxis_scene_ctx *c)
{
    (void)plain, (void)from_file;
    if (strcmp(str, "auto") != 0)
        return taxis_scene_fail(c, line, k->name, "expected auto or [lo, hi], got '%s'", str);
    s->range_auto = 1;
    s->range_lo = 0;
    s->range_hi = 1;
    return 0;
}

static int parse_range(struct taxis_scene *s, const struct taxis_key *k, const struct taxis_scene_item *it,
                       int n, int line, const struct taxis_scene_ctx *c)
{
    double v[2];
    if (n != 2) return taxis_scene_fail(c, line, k->name, "expected auto or [lo, hi], got %d numbers", n);
    if (parse_numbers(k, it, n, v, c) < 0) return -1;
    s->range_auto = 0;
    s->range_lo = v[0];
    s->range_hi = v[1];
    return 0;
}

static int parse_range_text(struct taxis_scene *s, const struct taxis_key *k, char *t, int line,
                            const struct taxis_scene_ctx *c)
{
    if (strcmp(t, "auto") == 0) return parse_range_word(s, k, t, 1, line, 0, c);
    return parse_text_items(s, k, t, line, c);
}

static int check_range(const struct taxis_scene_check *x)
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

static void write_range(const struct taxis_scene *s, const struct taxis_key *k, struct taxis_yaml_emit *e)
{
    (void)k;
    if (s->range_auto) taxis_yaml_scalar(e, "auto", 0);
    else write_numbers(e, (const double[2]){ s->range_lo, s->range_hi }, 2);
}

static void get_range(const struct taxis_scene *s, const struct taxis_key *k, struct taxis_scene_text *t)
{
    (void)k;
    if (s->range_auto) put(t, "auto");
    else put_reals(t, (const double[2]){ s->range_lo, s->range_hi }, 2);
}

/* ---- view: render.view, all or [x, y, half] -------------------------------- */

static int parse_view_word(struct taxis_scene *s, const struct taxis_key *k, const char *str, int plain,
                           int line, int from_file, const struct taxis_scene_ctx *c)
{
    (void)plain, (void)from_file;
    if (strcmp(str, "all") != 0)
        return taxis_scene_fail(c, line, k->name, "expected all or [x, y, half], got '%s'", str);
    s->view_all = 1;
    s->view_x = s->view_y = s->view_half = 0;
    return 0;
}

static int parse_view(struct taxis_scene *s, const struct taxis_key *k, const struct taxis_scene_item *it,
                      int n, int line, const struct taxis_scene_ctx *c)
{
    double v[3];
    if (n != 3) return taxis_scene_fail(c, line, k->name, "expected all or [x, y, half], got %d numbers", n);
    if (parse_numbers(k, it, n, v, c) < 0) return -1;
    s->view_all = 0;
    s->view_x = v[0];
    s->view_y = v[1];
    s->view_half = v[2];
    return 0;
}

/* all, or a word that is not: as a scalar */
static int parse_view_text(struct taxis_scene *s, const struct taxis_key *k, char *t, int line,
                           const struct taxis_scene_ctx *c)
{
    if (!strchr(t, ',')) return parse_view_word(s, k, t, 1, line, 0, c);
    return parse_text_items(s, k, t, line, c);
}

static int check_view(const struct taxis_scene_check *x)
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

static void write_view(const struct taxis_scene *s, const struct taxis_key *k, struct taxis_yaml_emit *e)
{
    (void)k;
    if (s->view_all) taxis_yaml_scalar(e, "all", 0);
    else write_numbers(e, (const double[3]){ s->view_x, s->view_y, s->view_half }, 3);
}

static void get_view(const struct taxis_scene *s, const struct taxis_key *k, struct taxis_scene_text *t)
{
    (void)k;
    if (s->view_all) put(t, "all");
    else put_reals(t, (const double[3]){ s->view_x, s->view_y, s->view_half }, 3);
}

/* ---- rgb: render.particle_rgb, [r, g, b] in [0, 1] ------------------------- */

static int parse_rgb(struct taxis_scene *s, const struct taxis_key *k, const struct taxis_scene_item *it,
                     int n, int line, const struct taxis_scene_ctx *c)
{
    double v[3];
    if (n != 3) return taxis_scene_fail(c, line, k->name, "expected [r, g, b], got %d numbers", n);
    if (parse_numbers(k, it, n, v, c) < 0) return -1;
    memcpy(s->particle_rgb, v, sizeof s->particle_rgb);
    return 0;
}

static int check_rgb(const struct taxis_scene_check *x)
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

static void write_rgb(const struct taxis_scene *s, const struct taxis_key *k, struct taxis_yaml_emit *e)
{
    (void)k;
    write_numbers(e, s->particle_rgb, 3);
}

static void get_rgb(const struct taxis_scene *s, const struct taxis_key *k, struct taxis_scene_text *t)
{
    (void)k;
    put_reals(t, s->particle_rgb, 3);
}

/* ---- steps: figure.steps, a list of steps ---------------------------------- */

static int parse_steps(struct taxis_scene *s, const struct taxis_key *k, const struct taxis_scene_item *it,
                       int n, int line, const struct taxis_scene_ctx *c)
{
    if (n > TAXIS_MAX_MONTAGE)
        return taxis_scene_fail(c, line, k->name, "at most %d entries, got %d", TAXIS_MAX_MONTAGE, n);
    for (int j = 0; j < n; j++) {
        if (parse_long(it[j].str, &s->montage_steps[j]) < 0)
            return taxis_scene_fail(c, it[j].line, k->name, "expected an integer, got '%s'", it[j].str);
        s->montage_line[j] = it[j].line;
    }
    for (int j = n; j < TAXIS_MAX_MONTAGE; j++) {
        s->montage_steps[j] = 0;
        s->montage_line[j] = 0;
    }
    s->nmontage = n;
    return 0;
}

static int check_steps(const struct taxis_scene_check *x)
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

static void write_steps(const struct taxis_scene *s, const struct taxis_key *k, struct taxis_yaml_emit *e)
{
    (void)k;
    char b[48];
    taxis_yaml_seq(e, 1);
    for (int j = 0; j < s->nmontage; j++) {
        snprintf(b, sizeof b, "%ld", s->montage_steps[j]);
        taxis_yaml_scalar(e, b, 0);
    }
    taxis_yaml_seq(e, 0);
}

static void get_steps(const struct taxis_scene *s, const struct taxis_key *k, struct taxis_scene_text *t)
{
    (void)k;
    for (int j = 0; j < s->nmontage; j++) put(t, "%s%ld", j ? "," : "", s->montage_steps[j]);
}

/* ---- the entries ----------------------------------------------------------- */

#define SCALAR 0, 0, NULL /* list, text, items */
#define TEXT 0, 1, NULL
#define LIST(items) 1, 0, items

const struct taxis_key_ops taxis_key_type_ops[] = {
    [K_DOUBLE] = { "real", "a number", 0, SCALAR, parse_real, parse_not_list, NULL, check_real, write_real,
                   get_real },
    [K_LONG] = { "int", "an integer", 1, SCALAR, parse_long_key, parse_not_list, NULL, check_integer,
                 write_long, get_long },
    [K_INT] = { "int", "an integer", 1, SCALAR, parse_int_key, parse_not_list, NULL, check_integer, write_int,
                get_int },
    [K_ULONG] = { "int", "an integer", 1, SCALAR, parse_ulong, parse_not_list, NULL, NULL, write_ulong,
                  get_ulong },
    [K_BOOL] = { "bool", "a boolean (true/false)", 0, SCALAR, parse_bool, parse_not_list, NULL, NULL,
                 write_bool, get_bool },
    [K_ENUM] = { "choice", "a string", 0, SCALAR, parse_enum, parse_not_list, NULL, check_enum, write_enum,
                 get_enum },
    [K_STRING] = { "text", "a string", 0, TEXT, parse_text, parse_not_list, NULL, check_text, write_text,
                   get_text },
    [K_PATH] = { "text", "a string", 0, TEXT, parse_text, parse_not_list, NULL, check_text, write_text,
                 get_text },
    [K_LAYERS] = { "list", "a string", 0, LIST("names"), parse_not_scalar, parse_layers, parse_text_items,
                   check_layers, write_layers, get_layers },
    [K_DISKS] = { "disks", "a string", 0, LIST("numbers"), parse_not_scalar, parse_not_list, parse_disks_text,
                  check_disks, write_disks, get_disks },
    [K_RANGE] = { "reals", "a number", 0, LIST("numbers"), parse_range_word, parse_range, parse_range_text,
                  check_range, write_range, get_range },
    [K_RGB] = { "reals", "a number", 0, LIST("numbers"), parse_not_scalar, parse_rgb, parse_text_items,
                check_rgb, write_rgb, get_rgb },
    [K_STEPS] = { "steps", "an integer", 1, LIST("numbers"), parse_not_scalar, parse_steps, parse_text_items,
                  check_steps, write_steps, get_steps },
    [K_VIEW] = { "reals", "a number", 0, LIST("numbers"), parse_view_word, parse_view, parse_view_text,
                 check_view, write_view, get_view },
};
