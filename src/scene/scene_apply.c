/* scene_apply: a value's text onto its key's field -- parsed and checked
 * by its type's entry (scene_types.c), its line remembered -- for a scene
 * file's scalars and lists (scene_yaml.c), for --set KEY=VALUE
 * (taxis_scene_set) and for the table's defaults. */
#include "scene_keys.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/util.h"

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

/* Key i's field was set at line: remember the line, check the value. */
static int applied(struct taxis_scene *s, int i, int line, const struct taxis_scene_ctx *c)
{
    s->key_line[i] = line;
    return taxis_scene_check_key(s, i, c);
}

int taxis_scene_apply_scalar(struct taxis_scene *s, int i, const char *str, int plain, int line,
                             int from_file, const struct taxis_scene_ctx *c)
{
    const struct taxis_key *k = &taxis_scene_keys[i];
    if (taxis_key_type_ops[k->type].parse(s, k, str, plain, line, from_file, c) < 0) return -1;
    return applied(s, i, line, c);
}

int taxis_scene_apply_list(struct taxis_scene *s, int i, const struct taxis_scene_item *it, int n, int line,
                           const struct taxis_scene_ctx *c)
{
    const struct taxis_key *k = &taxis_scene_keys[i];
    if (taxis_key_type_ops[k->type].parse_list(s, k, it, n, line, c) < 0) return -1;
    return applied(s, i, line, c);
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

    if (strlen(value) >= sizeof buf) return taxis_scene_fail(c, line, k->name, "value is too long");
    snprintf(buf, sizeof buf, "%s", value);
    char *t = taxis_trim(buf);
    if (plain && taxis_scene_is_null(t)) t[0] = '\0';
    if (taxis_key_type_ops[k->type].parse_text(s, k, t, line, c) < 0) return -1;
    return applied(s, i, line, c);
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
    if (taxis_key_type_ops[k->type].list) {
        rc = taxis_scene_apply_text(&tmp, i, value, 0, TAXIS_LINE_SET, c);
    } else {
        char buf[4096];
        if (strlen(value) >= sizeof buf)
            return taxis_scene_fail(c, TAXIS_LINE_SET, k->name, "value is too long");
        snprintf(buf, sizeof buf, "%s", value);
        char *v = taxis_key_type_ops[k->type].text ? buf : taxis_trim(buf);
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
