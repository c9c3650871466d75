/* yaml_util: a YAML file's text checked before it is loaded, and YAML
 * written through libyaml's emitter (see yaml_util.h). */
#include "yaml_util.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/safefile.h"
#include "model/util.h"

static int problem(struct taxis_yaml_problem *pb, int line, const char *key, const char *fmt, ...)
{
    va_list ap;
    pb->line = line;
    pb->key = key;
    va_start(ap, fmt);
    vsnprintf(pb->msg, sizeof pb->msg, fmt, ap);
    va_end(ap);
    return -1;
}

static int line_at(const char *buf, size_t off)
{
    int line = 1;
    for (size_t i = 0; i < off; i++) line += buf[i] == '\n';
    return line;
}

int taxis_yaml_read_text(const char *path, size_t max_bytes, const char *what, const char *whole, char **buf,
                         size_t *len, struct taxis_yaml_problem *pb)
{
    FILE *f = taxis_fopen_regular(path);
    if (!f) return problem(pb, 0, NULL, "cannot open: %s", taxis_open_why(errno));
    /* room for the file as it is now (a file that grows meanwhile is read
     * up to the cap, in steps) */
    size_t cap = 4096, n = 0;
    char *b = NULL;
    int bad_read = 0;
    if (fseek(f, 0, SEEK_END) == 0) {
        long end = ftell(f);
        cap = end > 0 && (size_t)end <= max_bytes ? (size_t)end + 1 : end > 0 ? max_bytes + 1 : 4096;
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
        if (n < cap || cap > max_bytes) break;
        cap = cap * 2 > max_bytes + 1 ? max_bytes + 1 : cap * 2;
    }
    int read_errno = errno;
    fclose(f);
    if (!b) return problem(pb, 0, whole, "out of memory");
    if (bad_read) {
        free(b);
        return problem(pb, 0, whole, "cannot read: %s", strerror(read_errno));
    }
    if (n > max_bytes) {
        free(b);
        return problem(pb, 0, whole, "larger than %zu bytes: not a %s", max_bytes, what);
    }
    b[n] = '\0';
    const char *nul = memchr(b, '\0', n);
    size_t bad;
    if (nul) {
        size_t off = (size_t)(nul - b);
        int line = line_at(b, off);
        free(b);
        return problem(pb, line, "yaml", "a NUL byte at offset %zu: a %s is text", off, what);
    }
    if (!taxis_utf8_check(b, n, &bad)) {
        int line = line_at(b, bad);
        unsigned byte = (unsigned char)b[bad];
        free(b);
        return problem(pb, line, "yaml", "not valid UTF-8 (byte 0x%02x at offset %zu)", byte, bad);
    }
    *buf = b;
    *len = n;
    return 0;
}

/* The mappings and sequences open while the events are read: which of
 * them are mappings, whether a mapping's next scalar is a key, and its
 * current key, so that a problem in a value names it ("section.key"). */
enum { NEST_MAX = 64 };
struct nest {
    int map[NEST_MAX], want_key[NEST_MAX];
    char key[NEST_MAX][64];
};

/* A value (a scalar, or a whole collection) ended at level d: its
 * mapping's next scalar is a key again. */
static void value_done(struct nest *n, int d)
{
    if (d > 0 && d <= NEST_MAX && n->map[d - 1]) n->want_key[d - 1] = 1;
}

/* The dotted key of the value at level d into buf. */
static const char *key_path(const struct nest *n, int d, char *buf, size_t len)
{
    size_t at = 0;
    buf[0] = 0;
    for (int k = 0; k < d && k < NEST_MAX; k++)
        if (n->map[k] && n->key[k][0] && at < len) {
            int w = snprintf(buf + at, len - at, "%s%s", at ? "." : "", n->key[k]);
            at += w > 0 ? (size_t)w : 0;
        }
    return buf[0] ? buf : "yaml";
}

int taxis_yaml_check_structure(const char *buf, size_t len, int max_depth, const char *what,
                               struct taxis_yaml_problem *pb)
{
    yaml_parser_t parser;
    yaml_event_t ev;
    int depth = 0, docs = 0, rc = 0;
    static struct nest none;
    struct nest nest = none;
    if (max_depth > NEST_MAX - 1) max_depth = NEST_MAX - 1;

    if (!yaml_parser_initialize(&parser)) return problem(pb, 0, "yaml", "cannot start the YAML parser");
    yaml_parser_set_input_string(&parser, (const unsigned char *)buf, len);
    for (int done = 0; !done && rc == 0;) {
        if (!yaml_parser_parse(&parser, &ev)) {
            rc = problem(pb, (int)parser.problem_mark.line + 1, "yaml", "%s%s%s%s",
                         parser.problem ? parser.problem : "syntax error", parser.context ? " (" : "",
                         parser.context ? parser.context : "", parser.context ? ")" : "");
            break;
        }
        int line = (int)ev.start_mark.line + 1;
        switch (ev.type) {
        case YAML_DOCUMENT_START_EVENT:
            if (++docs > 1) rc = problem(pb, line, "yaml", "more than one YAML document: a %s is one", what);
            break;
        case YAML_SEQUENCE_START_EVENT:
        case YAML_MAPPING_START_EVENT:
            if (++depth > max_depth) {
                rc = problem(pb, line, "yaml", "nested deeper than %d levels: not a %s", max_depth, what);
                break;
            }
            nest.map[depth - 1] = ev.type == YAML_MAPPING_START_EVENT;
            nest.want_key[depth - 1] = 1;
            nest.key[depth - 1][0] = 0;
            break;
        case YAML_SEQUENCE_END_EVENT:
        case YAML_MAPPING_END_EVENT:
            depth--;
            value_done(&nest, depth);
            break;
        case YAML_SCALAR_EVENT: {
            const int is_key = depth > 0 && nest.map[depth - 1] && nest.want_key[depth - 1];
            const char *v = (const char *)ev.data.scalar.value;
            const size_t n = ev.data.scalar.length;
            if (memchr(v, 0, n)) {
                const char *key = is_key ? key_path(&nest, depth - 1, pb->keyname, sizeof pb->keyname)
                                         : key_path(&nest, depth, pb->keyname, sizeof pb->keyname);
                rc = problem(pb, line, key, "a NUL character (\"\\0\") in %s: a %s holds text",
                             is_key ? "a key" : "its value", what);
                break;
            }
            if (is_key) {
                snprintf(nest.key[depth - 1], sizeof nest.key[depth - 1], "%.*s", (int)n, v);
                nest.want_key[depth - 1] = 0;
            } else value_done(&nest, depth);
            break;
        }
        case YAML_ALIAS_EVENT: value_done(&nest, depth); break;
        case YAML_STREAM_END_EVENT: done = 1; break;
        default: break;
        }
        yaml_event_delete(&ev);
    }
    yaml_parser_delete(&parser);
    return rc;
}

/* ---- writing ------------------------------------------------------------ */

static void emit_event(struct taxis_yaml_emit *e, yaml_event_t *ev, int made)
{
    if (!made || !yaml_emitter_emit(&e->em, ev)) e->ok = 0;
}

void taxis_yaml_begin(struct taxis_yaml_emit *e, FILE *f)
{
    yaml_event_t ev;
    e->ok = yaml_emitter_initialize(&e->em);
    if (!e->ok) return;
    yaml_emitter_set_output_file(&e->em, f);
    yaml_emitter_set_unicode(&e->em, 1);
    yaml_emitter_set_width(&e->em, -1);
    yaml_emitter_set_indent(&e->em, 2);
    emit_event(e, &ev, yaml_stream_start_event_initialize(&ev, YAML_UTF8_ENCODING));
    emit_event(e, &ev, yaml_document_start_event_initialize(&ev, NULL, NULL, NULL, 1));
}

void taxis_yaml_scalar(struct taxis_yaml_emit *e, const char *v, int quoted)
{
    yaml_event_t ev;
    if (!e->ok) return;
    int made = yaml_scalar_event_initialize(
        &ev, NULL, NULL, (yaml_char_t *)v, (int)strlen(v), !quoted, quoted,
        quoted ? YAML_DOUBLE_QUOTED_SCALAR_STYLE : YAML_PLAIN_SCALAR_STYLE);
    emit_event(e, &ev, made);
}

void taxis_yaml_seq(struct taxis_yaml_emit *e, int start)
{
    yaml_event_t ev;
    if (!e->ok) return;
    int made = start ? yaml_sequence_start_event_initialize(&ev, NULL, NULL, 1, YAML_FLOW_SEQUENCE_STYLE)
                     : yaml_sequence_end_event_initialize(&ev);
    emit_event(e, &ev, made);
}

void taxis_yaml_map(struct taxis_yaml_emit *e, int start)
{
    yaml_event_t ev;
    if (!e->ok) return;
    int made = start ? yaml_mapping_start_event_initialize(&ev, NULL, NULL, 1, YAML_BLOCK_MAPPING_STYLE)
                     : yaml_mapping_end_event_initialize(&ev);
    emit_event(e, &ev, made);
}

int taxis_yaml_end(struct taxis_yaml_emit *e, FILE *f)
{
    yaml_event_t ev;
    if (e->ok) {
        emit_event(e, &ev, yaml_document_end_event_initialize(&ev, 1));
        emit_event(e, &ev, yaml_stream_end_event_initialize(&ev));
    }
    if (e->ok && !yaml_emitter_flush(&e->em)) e->ok = 0;
    yaml_emitter_delete(&e->em);
    return e->ok && !ferror(f) ? 0 : -1;
}
