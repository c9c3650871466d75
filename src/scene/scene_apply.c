/* scene_apply: a value's text onto its key's field -- parsed by the key's
 * type, checked against its bounds, its line remembered -- for a scene
 * file's scalars and lists (scene_yaml.c), for --set KEY=VALUE
 * (taxis_scene_set) and for the table's defaults. */
#include "scene_keys.h"
#include "model/util.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "model/util.h"

/* ---- scalar parsing ------------------------------------------------- */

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

static int parse_bool(const char *str, int *out)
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

int taxis_scene_parse_enum(const char *str, const char *const *names)
{
    for (int i = 0; names[i]; i++)
        if (strcmp(str, names[i]) == 0) return i;
    return -1;
}

/* YAML null as a plain scalar. */
int taxis_scene_is_null(const char *str)
{
    return !*str || !strcmp(str, "~") || !strcmp(str, "null") || !strcmp(str, "Null") || !strcmp(str, "NULL");
}

/* Copy a string into a fixed buffer, zero-filling the rest so that two
 * scenes with the same strings compare equal byte for byte. */
int taxis_scene_copy_str(char *dst, size_t size, const char *src)
{
    size_t n = strlen(src);
    if (n >= size) return -1;
    memset(dst, 0, size);
    memcpy(dst, src, n);
    return 0;
}

/* ---- applying values -------------------------------------------------- */

const char *taxis_scene_type_word(enum taxis_key_type t)
{
    switch (t) {
    case K_DOUBLE:
    case K_RGB:
    case K_RANGE:
    case K_VIEW: return "a number";
    case K_LONG:
    case K_INT:
    case K_ULONG:
    case K_STEPS: return "an integer";
    case K_BOOL: return "a boolean (true/false)";
    default: return "a string";
    }
}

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

/* Set a scalar-typed key (or render.range = auto) from its text. plain:
 * the text was a plain YAML scalar (null applies); from_file: path keys
 * resolve against the scene's directory rather than the cwd. */
int taxis_scene_apply_scalar(struct taxis_scene *s, int i, const char *str, int plain, int line,
                             int from_file, const struct taxis_scene_ctx *c)
{
    const struct taxis_key *k = &taxis_scene_keys[i];
    char b[160];

    switch (k->type) {
    case K_DOUBLE: {
        double v;
        if (parse_double(str, &v) < 0)
            return taxis_scene_fail(c, line, k->name, "expected a number, got '%s'", str);
        memcpy(key_field(s, k), &v, sizeof v);
        break;
    }
    case K_LONG:
    case K_INT: {
        long v;
        if (parse_long(str, &v) < 0)
            return taxis_scene_fail(c, line, k->name, "expected an integer, got '%s'", str);
        if (k->type == K_INT) {
            if (v < INT_MIN || v > INT_MAX) {
                if (k->hi_kind)
                    return taxis_scene_fail(c, line, k->name, "must be %s, got %ld",
                                            taxis_scene_bound_text(k, 1, b, sizeof b), v);
                return taxis_scene_fail(c, line, k->name, "%ld is out of range", v);
            }
            key_set_int(s, k, (int)v);
        } else {
            memcpy(key_field(s, k), &v, sizeof v);
        }
        break;
    }
    case K_ULONG: {
        long v;
        if (parse_long(str, &v) < 0)
            return taxis_scene_fail(c, line, k->name, "expected an integer, got '%s'", str);
        if (v < 0) return taxis_scene_fail(c, line, k->name, "must be >= 0, got %ld", v);
        unsigned long u = (unsigned long)v;
        memcpy(key_field(s, k), &u, sizeof u);
        break;
    }
    case K_BOOL: {
        int v;
        if (parse_bool(str, &v) < 0)
            return taxis_scene_fail(c, line, k->name, "expected true or false, got '%s'", str);
        key_set_int(s, k, v);
        break;
    }
    case K_ENUM: {
        int v = taxis_scene_parse_enum(str, k->names);
        if (v < 0) {
            taxis_scene_list_names(b, sizeof b, k->names);
            return taxis_scene_fail(c, line, k->name, "expected one of %s, got '%s'", b, str);
        }
        key_set_int(s, k, v);
        break;
    }
    case K_STRING:
    case K_PATH: {
        const char *v = plain && taxis_scene_is_null(str) ? "" : str;
        int r;
        if (k->type == K_PATH) {
            char dir[TAXIS_PATH_MAX];
            taxis_path_dir(from_file ? c->file : "", dir, sizeof dir);
            r = resolve_path(key_field(s, k), k->size, v, from_file ? dir : NULL);
        } else {
            r = taxis_scene_copy_str(key_field(s, k), k->size, v);
        }
        if (r < 0) return taxis_scene_fail(c, line, k->name, "longer than %zu characters", k->size - 1);
        break;
    }
    case K_RANGE:
        if (strcmp(str, "auto") != 0)
            return taxis_scene_fail(c, line, k->name, "expected auto or [lo, hi], got '%s'", str);
        s->range_auto = 1;
        s->range_lo = 0;
        s->range_hi = 1;
        break;
    case K_VIEW:
        if (strcmp(str, "all") != 0)
            return taxis_scene_fail(c, line, k->name, "expected all or [x, y, half], got '%s'", str);
        s->view_all = 1;
        s->view_x = s->view_y = s->view_half = 0;
        break;
    default: return taxis_scene_fail(c, line, k->name, "expected a list, got '%s'", str);
    }
    s->key_line[i] = line;
    return taxis_scene_check_key(s, i, c);
}

/* Set a list-typed key from its scalars. */
int taxis_scene_apply_list(struct taxis_scene *s, int i, const struct taxis_scene_item *it, int n, int line,
                           const struct taxis_scene_ctx *c)
{
    const struct taxis_key *k = &taxis_scene_keys[i];
    char b[160];

    switch (k->type) {
    case K_LAYERS: {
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
        break;
    }
    case K_RANGE:
    case K_RGB: {
        int want = k->type == K_RANGE ? 2 : 3;
        double v[3];
        if (n != want)
            return taxis_scene_fail(c, line, k->name,
                                    k->type == K_RANGE ? "expected auto or [lo, hi], got %d numbers"
                                                       : "expected [r, g, b], got %d numbers",
                                    n);
        for (int j = 0; j < n; j++)
            if (parse_double(it[j].str, &v[j]) < 0)
                return taxis_scene_fail(c, it[j].line, k->name, "expected a number, got '%s'", it[j].str);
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
            return taxis_scene_fail(c, line, k->name, "expected all or [x, y, half], got %d numbers", n);
        for (int j = 0; j < n; j++)
            if (parse_double(it[j].str, &v[j]) < 0)
                return taxis_scene_fail(c, it[j].line, k->name, "expected a number, got '%s'", it[j].str);
        s->view_all = 0;
        s->view_x = v[0];
        s->view_y = v[1];
        s->view_half = v[2];
        break;
    }
    case K_STEPS:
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
        break;
    default:
        return taxis_scene_fail(c, line, k->name, "expected %s, got a list", taxis_scene_type_word(k->type));
    }
    s->key_line[i] = line;
    return taxis_scene_check_key(s, i, c);
}

/* Set agents.disks from n triples (x, y, r), each with its line. */
int taxis_scene_apply_disks(struct taxis_scene *s, int i, struct taxis_scene_item (*d)[3], const int *dline,
                            int n, int line, const struct taxis_scene_ctx *c)
{
    const struct taxis_key *k = &taxis_scene_keys[i];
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
    s->key_line[i] = line;
    return taxis_scene_check_key(s, i, c);
}

int taxis_scene_is_list_key(const struct taxis_key *k)
{
    return k->type == K_LAYERS || k->type == K_DISKS || k->type == K_RANGE || k->type == K_RGB ||
           k->type == K_STEPS || k->type == K_VIEW;
}

/* Split text at sep into trimmed items; "" gives none. */
int taxis_scene_split(char *text, char sep, struct taxis_scene_item *it, int max, int line)
{
    int n = 0;
    if (!*taxis_trim(text)) return 0;
    for (char *p = text;;) {
        char *q = strchr(p, sep);
        if (q) *q = '\0';
        if (n == max) return max + 1;
        it[n].str = taxis_trim(p);
        it[n].line = line;
        n++;
        if (!q) return n;
        p = q + 1;
    }
}

/* A list key written as one string: "a,b,c", "[a, b]", disks "x,y,r;x,y,r". */
int taxis_scene_apply_text(struct taxis_scene *s, int i, const char *value, int plain, int line,
                           const struct taxis_scene_ctx *c)
{
    const struct taxis_key *k = &taxis_scene_keys[i];
    char buf[8192];
    struct taxis_scene_item it[TAXIS_SCENE_MAX_ITEMS + 1];
    char *t;

    if (strlen(value) >= sizeof buf) return taxis_scene_fail(c, line, k->name, "value is too long");
    snprintf(buf, sizeof buf, "%s", value);
    t = taxis_trim(buf);
    if (plain && taxis_scene_is_null(t)) t[0] = '\0';
    if (k->type == K_RANGE && strcmp(t, "auto") == 0) return taxis_scene_apply_scalar(s, i, t, 1, line, 0, c);
    if (k->type == K_VIEW && !strchr(t, ',')) /* all, or a word that is not */
        return taxis_scene_apply_scalar(s, i, t, 1, line, 0, c);
    size_t len = strlen(t);
    if (len >= 2 && t[0] == '[' && t[len - 1] == ']') {
        t[len - 1] = '\0';
        t++;
    }
    if (k->type != K_DISKS) {
        int n = taxis_scene_split(t, ',', it, TAXIS_SCENE_MAX_ITEMS, line);
        if (n > TAXIS_SCENE_MAX_ITEMS) return taxis_scene_fail(c, line, k->name, "too many entries");
        return taxis_scene_apply_list(s, i, it, n, line, c);
    }
    struct taxis_scene_item d[TAXIS_MAX_DISKS + 1][3];
    struct taxis_scene_item parts[TAXIS_MAX_DISKS + 2];
    int dline[TAXIS_MAX_DISKS + 1];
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
    return taxis_scene_apply_disks(s, i, d, dline, nd, line, c);
}

/* Key i (already looked up) of s set to value as --set gives it: list keys
 * from their text, scalars trimmed (strings kept as given), a quoted value
 * taken literally as YAML would. On a copy, so that a rejected value
 * leaves the scene as it was. */
static int set_value(struct taxis_scene *s, int i, const char *value, struct taxis_scene_ctx *c)
{
    const struct taxis_key *k = &taxis_scene_keys[i];
    struct taxis_scene tmp = *s;
    int rc;

    c->file = tmp.path;
    if (taxis_scene_is_list_key(k)) {
        rc = taxis_scene_apply_text(&tmp, i, value, 0, TAXIS_LINE_SET, c);
    } else {
        char buf[4096];
        if (strlen(value) >= sizeof buf)
            return taxis_scene_fail(c, TAXIS_LINE_SET, k->name, "value is too long");
        snprintf(buf, sizeof buf, "%s", value);
        char *v = k->type == K_STRING || k->type == K_PATH ? buf : taxis_trim(buf);
        size_t n = strlen(v);
        int quoted = n >= 2 && (v[0] == '"' || v[0] == '\'') && v[n - 1] == v[0];
        if (quoted) {
            v[n - 1] = '\0';
            v++;
        }
        rc = taxis_scene_apply_scalar(&tmp, i, v, 0, TAXIS_LINE_SET, 0, c);
    }
    if (rc == 0) *s = tmp;
    return rc;
}

/* Key i of the dotted name key (trimmed), or -1 with "unknown key; did you
 * mean ...". */
static int find_key(const char *key, const struct taxis_scene_ctx *c)
{
    int i = taxis_scene_key_index(key);
    if (i < 0) {
        char msg[1024];
        taxis_scene_unknown_key(key, msg, sizeof msg);
        taxis_scene_fail(c, TAXIS_LINE_SET, key, "%s", msg);
    }
    return i;
}

int taxis_scene_set(struct taxis_scene *s, const char *key, const char *value, char *err, size_t errlen)
{
    struct taxis_scene_ctx c = { s->path, err, errlen };
    char kt[256];

    if (!key || !value)
        return taxis_scene_fail(&c, TAXIS_LINE_SET, "key", "no key or no value"), TAXIS_E_VALUE;
    if (strlen(key) >= sizeof kt)
        return taxis_scene_fail(&c, TAXIS_LINE_SET, "key", "is too long"), TAXIS_E_KEY;
    snprintf(kt, sizeof kt, "%s", key);
    int i = find_key(taxis_trim(kt), &c);
    if (i < 0) return TAXIS_E_KEY;
    return set_value(s, i, value, &c) == 0 ? TAXIS_OK : TAXIS_E_VALUE;
}

int taxis_scene_assign(struct taxis_scene *s, const char *assignment, char *err, size_t errlen)
{
    struct taxis_scene_ctx c = { s->path, err, errlen };
    char key[256];
    const char *eq = strchr(assignment, '=');

    if (!eq || eq == assignment)
        return taxis_scene_fail(&c, TAXIS_LINE_SET, assignment, "expected KEY=VALUE");
    if ((size_t)(eq - assignment) >= sizeof key)
        return taxis_scene_fail(&c, TAXIS_LINE_SET, "key", "is too long");
    memcpy(key, assignment, (size_t)(eq - assignment));
    key[eq - assignment] = '\0';
    int i = find_key(taxis_trim(key), &c);
    if (i < 0) return -1;
    return set_value(s, i, eq + 1, &c);
}
