/* scene_write: the scene written back, every key resolved, as YAML that
 * taxis_scene_load reads back to the same scene -- through libyaml's
 * emitter, so that every string returns as it was. */
#include "scene_keys.h"

#include <yaml.h>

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

/* The writer goes through libyaml's emitter, so that every string comes
 * back as it was: it quotes and escapes what YAML would otherwise read
 * differently (controls, U+0085, U+2028, a BOM, "null", "yes", ...). */
struct emit {
    yaml_emitter_t em;
    int ok;
};

static void emit_event(struct emit *e, yaml_event_t *ev, int made)
{
    if (!made || !yaml_emitter_emit(&e->em, ev)) e->ok = 0;
}

static void emit_scalar(struct emit *e, const char *v, int quoted)
{
    yaml_event_t ev;
    if (!e->ok) return;
    int made = yaml_scalar_event_initialize(
        &ev, NULL, NULL, (yaml_char_t *)v, (int)strlen(v), !quoted, quoted,
        quoted ? YAML_DOUBLE_QUOTED_SCALAR_STYLE : YAML_PLAIN_SCALAR_STYLE);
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
    if (!e->ok) return;
    int made = start ? yaml_sequence_start_event_initialize(&ev, NULL, NULL, 1, YAML_FLOW_SEQUENCE_STYLE)
                     : yaml_sequence_end_event_initialize(&ev);
    emit_event(e, &ev, made);
}

static void emit_map(struct emit *e, int start)
{
    yaml_event_t ev;
    if (!e->ok) return;
    int made = start ? yaml_mapping_start_event_initialize(&ev, NULL, NULL, 1, YAML_BLOCK_MAPPING_STYLE)
                     : yaml_mapping_end_event_initialize(&ev);
    emit_event(e, &ev, made);
}

/* A key of a scalar type as one scalar. */
static void write_scalar(const struct taxis_scene *s, const struct taxis_key *k, struct emit *e)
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
        emit_scalar(e, b, 0);
        break;
    }
    case K_INT:
        snprintf(b, sizeof b, "%d", key_int(s, k));
        emit_scalar(e, b, 0);
        break;
    case K_ULONG: {
        unsigned long v;
        memcpy(&v, key_cfield(s, k), sizeof v);
        snprintf(b, sizeof b, "%lu", v);
        emit_scalar(e, b, 0);
        break;
    }
    case K_BOOL: emit_scalar(e, key_int(s, k) ? "true" : "false", 0); break;
    case K_ENUM: {
        int v = key_int(s, k);
        emit_scalar(e, v >= 0 && v < names_count(k->names) ? k->names[v] : "?", 0);
        break;
    }
    default: /* K_STRING, K_PATH */ emit_scalar(e, key_cfield(s, k), 1); break;
    }
}

/* Numbers as a flow list: [a, b, c]. */
static void write_numbers(struct emit *e, const double *v, int n)
{
    emit_seq(e, 1);
    for (int j = 0; j < n; j++) emit_double(e, v[j]);
    emit_seq(e, 0);
}

/* A key of a list type (or render.range = auto, render.view = all). */
static void write_list(const struct taxis_scene *s, const struct taxis_key *k, struct emit *e)
{
    char b[48];
    switch (k->type) {
    case K_LAYERS: {
        unsigned bits;
        memcpy(&bits, key_cfield(s, k), sizeof bits);
        emit_seq(e, 1);
        for (int j = 0; k->names[j]; j++)
            if (bits & (1u << j)) emit_scalar(e, k->names[j], 0);
        emit_seq(e, 0);
        break;
    }
    case K_DISKS:
        emit_seq(e, 1);
        for (int j = 0; j < s->ndisks; j++)
            write_numbers(e, (const double[3]){ s->disks[j].x, s->disks[j].y, s->disks[j].r }, 3);
        emit_seq(e, 0);
        break;
    case K_RANGE:
        if (s->range_auto) emit_scalar(e, "auto", 0);
        else write_numbers(e, (const double[2]){ s->range_lo, s->range_hi }, 2);
        break;
    case K_VIEW:
        if (s->view_all) emit_scalar(e, "all", 0);
        else write_numbers(e, (const double[3]){ s->view_x, s->view_y, s->view_half }, 3);
        break;
    case K_RGB: write_numbers(e, s->particle_rgb, 3); break;
    default: /* K_STEPS */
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
    struct emit e = { .ok = 1 };
    yaml_event_t ev;

    fputs("# taxis scene, every key resolved (docs/SCENE.md)\n", f);
    if (!yaml_emitter_initialize(&e.em)) return -1;
    yaml_emitter_set_output_file(&e.em, f);
    yaml_emitter_set_unicode(&e.em, 1);
    yaml_emitter_set_width(&e.em, -1);
    yaml_emitter_set_indent(&e.em, 2);
    emit_event(&e, &ev, yaml_stream_start_event_initialize(&ev, YAML_UTF8_ENCODING));
    emit_event(&e, &ev, yaml_document_start_event_initialize(&ev, NULL, NULL, NULL, 1));
    emit_map(&e, 1);
    for (int i = 0; i < taxis_scene_nkeys; i++) {
        const struct taxis_key *k = &taxis_scene_keys[i];
        const char *dot = strchr(k->name, '.');
        if (!dot) {
            if (section[0]) emit_map(&e, 0);
            section[0] = '\0';
            emit_scalar(&e, k->name, 0);
        } else {
            size_t n = (size_t)(dot - k->name);
            if (strlen(section) != n || strncmp(section, k->name, n) != 0) {
                if (section[0]) emit_map(&e, 0);
                snprintf(section, sizeof section, "%.*s", (int)n, k->name);
                emit_scalar(&e, section, 0);
                emit_map(&e, 1);
            }
            emit_scalar(&e, dot + 1, 0);
        }
        if (taxis_scene_is_list_key(k)) write_list(s, k, &e);
        else write_scalar(s, k, &e);
    }
    if (section[0]) emit_map(&e, 0);
    emit_map(&e, 0);
    emit_event(&e, &ev, yaml_document_end_event_initialize(&ev, 1));
    emit_event(&e, &ev, yaml_stream_end_event_initialize(&ev));
    if (e.ok && !yaml_emitter_flush(&e.em)) e.ok = 0;
    yaml_emitter_delete(&e.em);
    return e.ok && !ferror(f) ? 0 : -1;
}
