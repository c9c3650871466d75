/* scene_check: one key's value checked by its type's entry (scene_types.c:
 * run when a value is set and again by taxis_scene_validate), the bounds
 * as a message says them, and the message every scene error is written
 * as: "file:line: key: what is wrong". */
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

int taxis_scene_check_key(const struct taxis_scene *s, int i, const struct taxis_scene_ctx *c)
{
    const struct taxis_scene_check x = { s, &taxis_scene_keys[i], s->key_line[i], c };
    int (*check)(const struct taxis_scene_check *) = taxis_key_type_ops[x.k->type].check;
    return check ? check(&x) : 0;
}
