/* scene_write: the scene written back, every key resolved, as YAML that
 * taxis_scene_load reads back to the same scene -- through libyaml's
 * emitter (yaml_util.c), so that every string returns as it was. */
#include "scene_keys.h"

#include "yaml_util.h"

#include <stdio.h>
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
        for (int j = 0; j < s->ndisks; j++)
            write_numbers(e, (const double[3]){ s->disks[j].x, s->disks[j].y, s->disks[j].r }, 3);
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
    return taxis_yaml_end(&e, f);
}
