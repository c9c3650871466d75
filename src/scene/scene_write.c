/* scene_write: the scene written back, every key resolved, as YAML that
 * taxis_scene_load reads back to the same scene -- through libyaml's
 * emitter (yaml_util.c), so that every string returns as it was -- and one
 * key's value as the text taxis_scene_set takes back (taxis_scene_get). */
#include "scene_keys.h"

#include "yaml_util.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

/* A key of a scalar type as one scalar. */
static void write_scalar(const struct taxis_scene *s, const struct taxis_key *k, struct taxis_yaml_emit *e)
{
    char b[48];
    switch (k->type) {
    case K_DOUBLE: {
        double v;
        memcpy(&v, key_cfield(s, k), sizeof v);
        emit_double(e, v);
        break;
    }
    case K_LONG: {
        long v;
        memcpy(&v, key_cfield(s, k), sizeof v);
        snprintf(b, sizeof b, "%ld", v);
        taxis_yaml_scalar(e, b, 0);
        break;
    }
    case K_INT:
        snprintf(b, sizeof b, "%d", key_int(s, k));
        taxis_yaml_scalar(e, b, 0);
        break;
    case K_ULONG: {
        unsigned long v;
        memcpy(&v, key_cfield(s, k), sizeof v);
        snprintf(b, sizeof b, "%lu", v);
        taxis_yaml_scalar(e, b, 0);
        break;
    }
    case K_BOOL: taxis_yaml_scalar(e, key_int(s, k) ? "true" : "false", 0); break;
    case K_ENUM: {
        int v = key_int(s, k);
        taxis_yaml_scalar(e, v >= 0 && v < names_count(k->names) ? k->names[v] : "?", 0);
        break;
    }
    default: /* K_STRING, K_PATH */ taxis_yaml_scalar(e, key_cfield(s, k), 1); break;
    }
}

/* Numbers as a flow list: [a, b, c]. */
static void write_numbers(struct taxis_yaml_emit *e, const double *v, int n)
{
    taxis_yaml_seq(e, 1);
    for (int j = 0; j < n; j++) emit_double(e, v[j]);
    taxis_yaml_seq(e, 0);
}

/* A key of a list type (or render.range = auto, render.view = all). */
static void write_list(const struct taxis_scene *s, const struct taxis_key *k, struct taxis_yaml_emit *e)
{
    char b[48];
    switch (k->type) {
    case K_LAYERS: {
        unsigned bits;
        memcpy(&bits, key_cfield(s, k), sizeof bits);
        taxis_yaml_seq(e, 1);
        for (int j = 0; k->names[j]; j++)
            if (bits & (1u << j)) taxis_yaml_scalar(e, k->names[j], 0);
        taxis_yaml_seq(e, 0);
        break;
    }
    case K_DISKS:
        taxis_yaml_seq(e, 1);
        for (int j = 0; j < s->model.ndisks; j++)
            write_numbers(
                e, (const double[3]){ s->model.disks[j].x, s->model.disks[j].y, s->model.disks[j].r }, 3);
        taxis_yaml_seq(e, 0);
        break;
    case K_RANGE:
        if (s->range_auto) taxis_yaml_scalar(e, "auto", 0);
        else write_numbers(e, (const double[2]){ s->range_lo, s->range_hi }, 2);
        break;
    case K_VIEW:
        if (s->view_all) taxis_yaml_scalar(e, "all", 0);
        else write_numbers(e, (const double[3]){ s->view_x, s->view_y, s->view_half }, 3);
        break;
    case K_RGB: write_numbers(e, s->particle_rgb, 3); break;
    default: /* K_STEPS */
        taxis_yaml_seq(e, 1);
        for (int j = 0; j < s->nmontage; j++) {
            snprintf(b, sizeof b, "%ld", s->montage_steps[j]);
            taxis_yaml_scalar(e, b, 0);
        }
        taxis_yaml_seq(e, 0);
        break;
    }
}

int taxis_scene_write(const struct taxis_scene *s, FILE *f)
{
    char section[32] = "";
    struct taxis_yaml_emit e;

    fputs("# taxis scene, every key resolved (docs/SCENE.md)\n", f);
    taxis_yaml_begin(&e, f);
    taxis_yaml_map(&e, 1);
    for (int i = 0; i < taxis_scene_nkeys; i++) {
        const struct taxis_key *k = &taxis_scene_keys[i];
        const char *dot = strchr(k->name, '.');
        if (!dot) {
            if (section[0]) taxis_yaml_map(&e, 0);
            section[0] = '\0';
            taxis_yaml_scalar(&e, k->name, 0);
        } else {
            size_t n = (size_t)(dot - k->name);
            if (strlen(section) != n || strncmp(section, k->name, n) != 0) {
                if (section[0]) taxis_yaml_map(&e, 0);
                snprintf(section, sizeof section, "%.*s", (int)n, k->name);
                taxis_yaml_scalar(&e, section, 0);
                taxis_yaml_map(&e, 1);
            }
            taxis_yaml_scalar(&e, dot + 1, 0);
        }
        if (taxis_scene_is_list_key(k)) write_list(s, k, &e);
        else write_scalar(s, k, &e);
    }
    if (section[0]) taxis_yaml_map(&e, 0);
    taxis_yaml_map(&e, 0);
    return taxis_yaml_end(&e, f) == 0 ? TAXIS_OK : TAXIS_E_IO;
}

char *taxis_scene_to_yaml(const struct taxis_scene *s)
{
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    if (!f) return NULL;
    int rc = taxis_scene_write(s, f);
    if (fclose(f) != 0 || rc != TAXIS_OK) {
        free(text);
        return NULL;
    }
    return text;
}

/* ---- one key as text (taxis_scene_get) ------------------------------------ */

/* Text appended to a bounded buffer; once it does not fit, every later
 * append is refused too. */
struct text {
    char *buf;
    size_t len, cap;
    int over;
};

static void put(struct text *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void put(struct text *t, const char *fmt, ...)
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
static void put_reals(struct text *t, const double *v, int n)
{
    char b[48];
    for (int j = 0; j < n; j++) {
        fmt_yaml_double(b, sizeof b, v[j]);
        put(t, "%s%s", j ? "," : "", b);
    }
}

static void get_scalar(const struct taxis_scene *s, const struct taxis_key *k, struct text *t)
{
    switch (k->type) {
    case K_DOUBLE: {
        double v;
        memcpy(&v, key_cfield(s, k), sizeof v);
        put_reals(t, &v, 1);
        break;
    }
    case K_LONG: {
        long v;
        memcpy(&v, key_cfield(s, k), sizeof v);
        put(t, "%ld", v);
        break;
    }
    case K_INT: put(t, "%d", key_int(s, k)); break;
    case K_ULONG: {
        unsigned long v;
        memcpy(&v, key_cfield(s, k), sizeof v);
        put(t, "%lu", v);
        break;
    }
    case K_BOOL: put(t, "%s", key_int(s, k) ? "true" : "false"); break;
    case K_ENUM: {
        int v = key_int(s, k);
        put(t, "%s", v >= 0 && v < names_count(k->names) ? k->names[v] : "?");
        break;
    }
    default: { /* K_STRING, K_PATH */
        const char *v = key_cfield(s, k);
        size_t n = strlen(v);
        /* set takes a quoted value literally: a value that looks quoted
         * itself is quoted once more, with the other mark */
        if (n >= 2 && (v[0] == '"' || v[0] == '\'') && v[n - 1] == v[0])
            put(t, v[0] == '"' ? "'%s'" : "\"%s\"", v);
        else put(t, "%s", v);
        break;
    }
    }
}

static void get_list(const struct taxis_scene *s, const struct taxis_key *k, struct text *t)
{
    switch (k->type) {
    case K_LAYERS: {
        unsigned bits;
        int m = 0;
        memcpy(&bits, key_cfield(s, k), sizeof bits);
        for (int j = 0; k->names[j]; j++)
            if (bits & (1u << j)) put(t, "%s%s", m++ ? "," : "", k->names[j]);
        break;
    }
    case K_DISKS:
        for (int j = 0; j < s->model.ndisks; j++) {
            if (j) put(t, ";");
            put_reals(t, (const double[3]){ s->model.disks[j].x, s->model.disks[j].y, s->model.disks[j].r },
                      3);
        }
        break;
    case K_RANGE:
        if (s->range_auto) put(t, "auto");
        else put_reals(t, (const double[2]){ s->range_lo, s->range_hi }, 2);
        break;
    case K_VIEW:
        if (s->view_all) put(t, "all");
        else put_reals(t, (const double[3]){ s->view_x, s->view_y, s->view_half }, 3);
        break;
    case K_RGB: put_reals(t, s->particle_rgb, 3); break;
    default: /* K_STEPS */
        for (int j = 0; j < s->nmontage; j++) put(t, "%s%ld", j ? "," : "", s->montage_steps[j]);
        break;
    }
}

int taxis_scene_get(const struct taxis_scene *s, const char *key, char *buf, size_t len)
{
    int i = key ? taxis_scene_key_index(key) : -1;
    if (i < 0) return TAXIS_E_KEY;
    if (!buf || len == 0) return TAXIS_ERROR;
    struct text t = { buf, 0, len, 0 };
    buf[0] = '\0';
    const struct taxis_key *k = &taxis_scene_keys[i];
    if (taxis_scene_is_list_key(k)) get_list(s, k, &t);
    else get_scalar(s, k, &t);
    if (t.over) {
        buf[0] = '\0';
        return TAXIS_ERROR;
    }
    return TAXIS_OK;
}
