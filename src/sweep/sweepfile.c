/* sweepfile: the sweep file (INTERFACE.md, "Sweeps") read with libyaml,
 * every run's scene validated before anything runs, and the runs named,
 * enumerated and hashed. Errors read "file:line: key: what is wrong". */
#define _XOPEN_SOURCE 700 /* realpath */
#include "sweep.h"

#include <yaml.h>

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "model/safefile.h"
#include "model/util.h"
#include "scene/yaml_util.h"
#include "io/output.h"

/* ---- messages ------------------------------------------------------------ */

static int fail(const struct taxis_sweep *sw, int line, const char *key, char *err, size_t errlen,
                const char *fmt, ...)
{
    char msg[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (line > 0) snprintf(err, errlen, "%s:%d: %s: %s", sw->path, line, key, msg);
    else snprintf(err, errlen, "%s: %s: %s", sw->path, key, msg);
    return -1;
}

/* A scene error about an override says "--set: key: ..."; when the
 * override came from the sweep file, say where in it instead. */
static void locate(const struct taxis_sweep *sw, int line, char *err, size_t errlen)
{
    if (line <= 0 || strncmp(err, "--set: ", 7) != 0) return;
    char head[TAXIS_PATH_MAX + 16];
    int n = snprintf(head, sizeof head, "%s:%d: ", sw->path, line);
    size_t tail = strlen(err + 7);
    if ((size_t)n + tail >= errlen) tail = errlen - (size_t)n - 1;
    if ((size_t)n >= errlen) return;
    memmove(err + n, err + 7, tail);
    memcpy(err, head, (size_t)n);
    err[n + tail] = 0;
}

/* ---- YAML nodes ---------------------------------------------------------- */

static int line_of(const yaml_node_t *n) { return (int)n->start_mark.line + 1; }

static const char *scalar(const yaml_node_t *n)
{
    return n && n->type == YAML_SCALAR_NODE ? (const char *)n->data.scalar.value : NULL;
}

static char *dup_str(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d) memcpy(d, s, n);
    return d;
}

/* A value as --set takes it: a scalar as it is, a sequence of scalars
 * comma-separated (render.layers: [signal, particles]). */
/* The scene keys whose values name files: a relative one resolves
 * against the folder of the file that gives it (a scene's, a sweep
 * file's) or, on the command line, the working folder. */
static int path_key(const char *key)
{
    return !strcmp(key, "agents.init_file") || !strcmp(key, "render.font") ||
           !strcmp(key, "render.shader_dir");
}

/* buf, a path key's value, made absolute against the folder of file (NULL:
 * the working folder), so that the same sweep makes the same runs from
 * any folder and sweep.resolved.yaml says which files. 0, or -1 when the
 * result does not fit len. */
static int absolute_value(const char *key, const char *file, char *buf, size_t len)
{
    if (!path_key(key) || !buf[0] || buf[0] == '/') return 0;
    char dir[TAXIS_PATH_MAX], real[PATH_MAX], out[TAXIS_PATH_MAX + PATH_MAX + 2];
    taxis_path_dir(file ? file : "", dir, sizeof dir);
    const char *base = realpath(dir, real) ? real : dir;
    const char *rel = buf;
    while (rel[0] == '.' && rel[1] == '/') rel += 2;
    const int n = snprintf(out, sizeof out, "%s/%s", base, rel);
    if (n < 0 || (size_t)n >= len) return -1;
    memcpy(buf, out, (size_t)n + 1);
    return 0;
}

static int value_text(const struct taxis_sweep *sw, yaml_document_t *doc, yaml_node_t *n, const char *key,
                      char *buf, size_t len, char *err, size_t errlen)
{
    const char *s = scalar(n);
    if (s) {
        if (strlen(s) >= len) return fail(sw, line_of(n), key, err, errlen, "value is too long");
        snprintf(buf, len, "%s", s);
        if (absolute_value(key, sw->path, buf, len))
            return fail(sw, line_of(n), key, err, errlen, "value is too long once made absolute");
        return 0;
    }
    if (n->type != YAML_SEQUENCE_NODE)
        return fail(sw, line_of(n), key, err, errlen, "expected a value or a list of values");
    size_t used = 0;
    buf[0] = 0;
    for (yaml_node_item_t *it = n->data.sequence.items.start; it < n->data.sequence.items.top; it++) {
        const char *e = scalar(yaml_document_get_node(doc, *it));
        if (!e) return fail(sw, line_of(n), key, err, errlen, "a list value holds only scalars");
        size_t el = strlen(e);
        if (used + el + 2 >= len) return fail(sw, line_of(n), key, err, errlen, "value is too long");
        used += (size_t)snprintf(buf + used, len - used, "%s%s", used ? "," : "", e);
    }
    return 0;
}

static int add_set(struct taxis_sweep *sw, const char *key, const char *value, int line)
{
    size_t n = strlen(key) + strlen(value) + 2;
    char *s = malloc(n);
    if (!s) return -1;
    snprintf(s, n, "%s=%s", key, value);
    sw->sets[sw->nsets] = s;
    sw->set_line[sw->nsets] = line;
    sw->nsets++;
    return 0;
}

/* ---- the sections --------------------------------------------------------- */

static int read_set(struct taxis_sweep *sw, yaml_document_t *doc, yaml_node_t *map, char *err, size_t errlen)
{
    if (map->type != YAML_MAPPING_NODE)
        return fail(sw, line_of(map), "set", err, errlen, "expected a mapping of scene keys to values");
    char buf[TAXIS_SWEEP_VALUE_MAX];
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; p++) {
        yaml_node_t *k = yaml_document_get_node(doc, p->key), *v = yaml_document_get_node(doc, p->value);
        const char *key = scalar(k);
        if (!key) return fail(sw, line_of(k), "set", err, errlen, "expected a dotted scene key");
        if (sw->nsets >= TAXIS_SWEEP_MAX_SETS)
            return fail(sw, line_of(k), key, err, errlen, "more than %d set entries", TAXIS_SWEEP_MAX_SETS);
        size_t kn = strlen(key);
        for (int j = 0; j < sw->nsets; j++)
            if (!strncmp(sw->sets[j], key, kn) && sw->sets[j][kn] == '=')
                return fail(sw, line_of(k), key, err, errlen, "set twice (first at line %d)",
                            sw->set_line[j]);
        if (value_text(sw, doc, v, key, buf, sizeof buf, err, errlen)) return -1;
        if (add_set(sw, key, buf, line_of(k))) return fail(sw, 0, "set", err, errlen, "out of memory");
    }
    return 0;
}

static int read_vary(struct taxis_sweep *sw, yaml_document_t *doc, yaml_node_t *map, char *err, size_t errlen)
{
    if (map->type != YAML_MAPPING_NODE)
        return fail(sw, line_of(map), "vary", err, errlen,
                    "expected a mapping of scene keys to lists of values");
    char buf[TAXIS_SWEEP_VALUE_MAX];
    for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; p++) {
        yaml_node_t *k = yaml_document_get_node(doc, p->key), *v = yaml_document_get_node(doc, p->value);
        const char *name = scalar(k);
        if (!name || strlen(name) >= sizeof sw->key[0].name)
            return fail(sw, line_of(k), "vary", err, errlen, "expected a dotted scene key");
        if (sw->nkeys >= TAXIS_SWEEP_MAX_KEYS)
            return fail(sw, line_of(k), name, err, errlen, "more than %d varied keys", TAXIS_SWEEP_MAX_KEYS);
        for (int j = 0; j < sw->nkeys; j++)
            if (!strcmp(sw->key[j].name, name))
                return fail(sw, line_of(k), name, err, errlen, "varied twice (first at line %d)",
                            sw->key[j].line);
        if (v->type != YAML_SEQUENCE_NODE)
            return fail(sw, line_of(v), name, err, errlen, "expected a list of values ([a, b, c])");
        long n = v->data.sequence.items.top - v->data.sequence.items.start;
        if (n < 1 || n > TAXIS_SWEEP_MAX_VALUES)
            return fail(sw, line_of(v), name, err, errlen, "expected 1 to %d values, got %ld",
                        TAXIS_SWEEP_MAX_VALUES, n);
        struct taxis_sweep_key *key = &sw->key[sw->nkeys++];
        snprintf(key->name, sizeof key->name, "%s", name);
        key->line = line_of(k);
        key->values = calloc((size_t)n, sizeof *key->values);
        key->value_line = calloc((size_t)n, sizeof *key->value_line);
        if (!key->values || !key->value_line) return fail(sw, 0, "vary", err, errlen, "out of memory");
        for (long i = 0; i < n; i++) {
            yaml_node_t *e = yaml_document_get_node(doc, v->data.sequence.items.start[i]);
            if (value_text(sw, doc, e, name, buf, sizeof buf, err, errlen)) return -1;
            key->values[i] = dup_str(buf);
            key->value_line[i] = line_of(e);
            key->nvalues++;
            if (!key->values[i]) return fail(sw, 0, "vary", err, errlen, "out of memory");
        }
    }
    return 0;
}

static int parse_seed(const char *s, unsigned long *v)
{
    char *end;
    if (!s || !*s || *s == '-' || *s == '+') return -1;
    errno = 0;
    unsigned long long x = strtoull(s, &end, 10);
    if (*end || errno == ERANGE || x > ULONG_MAX) return -1;
    *v = (unsigned long)x;
    return 0;
}

/* seeds: [1, 2, 3], or a count N for the seeds 1..N. */
static int read_seeds(struct taxis_sweep *sw, yaml_document_t *doc, yaml_node_t *n, char *err, size_t errlen)
{
    unsigned long v;
    if (scalar(n)) {
        if (parse_seed(scalar(n), &v) || v < 1 || v > TAXIS_SWEEP_MAX_VALUES)
            return fail(sw, line_of(n), "seeds", err, errlen,
                        "expected a list of seeds or a count from 1 to %d, got '%s'", TAXIS_SWEEP_MAX_VALUES,
                        scalar(n));
        sw->seeds = calloc(v, sizeof *sw->seeds);
        if (!sw->seeds) return fail(sw, 0, "seeds", err, errlen, "out of memory");
        for (unsigned long i = 0; i < v; i++) sw->seeds[i] = i + 1;
        sw->nseeds = (int)v;
        return 0;
    }
    if (n->type != YAML_SEQUENCE_NODE)
        return fail(sw, line_of(n), "seeds", err, errlen, "expected a list of seeds or a count");
    long m = n->data.sequence.items.top - n->data.sequence.items.start;
    if (m < 1 || m > TAXIS_SWEEP_MAX_VALUES)
        return fail(sw, line_of(n), "seeds", err, errlen, "expected 1 to %d seeds, got %ld",
                    TAXIS_SWEEP_MAX_VALUES, m);
    sw->seeds = calloc((size_t)m, sizeof *sw->seeds);
    if (!sw->seeds) return fail(sw, 0, "seeds", err, errlen, "out of memory");
    for (long i = 0; i < m; i++) {
        yaml_node_t *e = yaml_document_get_node(doc, n->data.sequence.items.start[i]);
        if (parse_seed(scalar(e), &sw->seeds[i]))
            return fail(sw, line_of(e), "seeds", err, errlen,
                        "expected a non-negative integer seed, got '%s'", scalar(e) ? scalar(e) : "a list");
        for (long j = 0; j < i; j++)
            if (sw->seeds[j] == sw->seeds[i])
                return fail(sw, line_of(e), "seeds", err, errlen, "seed %lu given twice", sw->seeds[i]);
    }
    sw->nseeds = (int)m;
    return 0;
}

/* The scene, relative to the sweep file's folder unless absolute. */
static int read_scene(struct taxis_sweep *sw, yaml_node_t *n, char *err, size_t errlen)
{
    const char *s = scalar(n);
    if (!s || !*s) return fail(sw, line_of(n), "scene", err, errlen, "expected the scene file's path");
    const char *slash = strrchr(sw->path, '/');
    int dirlen = s[0] == '/' || !slash ? 0 : (int)(slash - sw->path + 1);
    if ((size_t)dirlen + strlen(s) >= sizeof sw->scene)
        return fail(sw, line_of(n), "scene", err, errlen, "path is too long");
    snprintf(sw->scene, sizeof sw->scene, "%.*s%s", dirlen, sw->path, s);
    return 0;
}

/* A resolved sweep's `sweep`: the file it was resolved from. */
static int read_origin(struct taxis_sweep *sw, yaml_node_t *n, char *err, size_t errlen)
{
    const char *s = scalar(n);
    if (!s || !*s)
        return fail(sw, line_of(n), "sweep", err, errlen, "expected the original sweep file's path");
    if (strlen(s) >= sizeof sw->origin) return fail(sw, line_of(n), "sweep", err, errlen, "path is too long");
    snprintf(sw->origin, sizeof sw->origin, "%s", s);
    return 0;
}

/* A resolved sweep's `points` or `runs`: a count, checked against the
 * sweep's own once vary and seeds are read. */
static int read_count(struct taxis_sweep *sw, yaml_node_t *n, const char *key, long *out, char *err,
                      size_t errlen)
{
    unsigned long v;
    if (parse_seed(scalar(n), &v) || v < 1 || v > (unsigned long)TAXIS_SWEEP_MAX_RUNS)
        return fail(sw, line_of(n), key, err, errlen, "expected a count from 1 to %ld", TAXIS_SWEEP_MAX_RUNS);
    *out = (long)v;
    return 0;
}

/* The keys of a sweep file, then those a resolved one adds (taxis_sweep_write). */
enum { K_SCENE, K_SET, K_VARY, K_SEEDS, K_SWEEP, K_POINTS, K_RUNS, K_NKEYS };

static int read_document(struct taxis_sweep *sw, yaml_document_t *doc, int seen[K_NKEYS], char *err,
                         size_t errlen)
{
    yaml_node_t *root = yaml_document_get_root_node(doc);
    if (!root || root->type != YAML_MAPPING_NODE)
        return fail(sw, root ? line_of(root) : 0, "sweep", err, errlen,
                    "expected a mapping with scene, set, vary and seeds");
    static const char *const names[K_NKEYS] = { "scene", "set", "vary", "seeds", "sweep", "points", "runs" };
    for (yaml_node_pair_t *p = root->data.mapping.pairs.start; p < root->data.mapping.pairs.top; p++) {
        yaml_node_t *k = yaml_document_get_node(doc, p->key), *v = yaml_document_get_node(doc, p->value);
        const char *key = scalar(k);
        int which = -1;
        for (int i = 0; key && i < K_NKEYS; i++)
            if (!strcmp(key, names[i])) which = i;
        if (which < 0)
            return fail(sw, line_of(k), key ? key : "sweep", err, errlen,
                        "unknown key (a sweep file has scene, set, vary and seeds; "
                        "a resolved one also sweep, points and runs)");
        if (seen[which])
            return fail(sw, line_of(k), key, err, errlen, "duplicate key (first at line %d)", seen[which]);
        seen[which] = line_of(k);
        int rc = which == K_SCENE    ? read_scene(sw, v, err, errlen)
                 : which == K_SET    ? read_set(sw, doc, v, err, errlen)
                 : which == K_VARY   ? read_vary(sw, doc, v, err, errlen)
                 : which == K_SEEDS  ? read_seeds(sw, doc, v, err, errlen)
                 : which == K_SWEEP  ? read_origin(sw, v, err, errlen)
                 : which == K_POINTS ? read_count(sw, v, key, &sw->file_points, err, errlen)
                                     : read_count(sw, v, key, &sw->file_runs, err, errlen);
        if (rc) return -1;
    }
    if (!seen[K_SCENE]) return fail(sw, 0, "scene", err, errlen, "missing: the scene file to run");
    return 0;
}

/* The deepest a sweep file nests is 4 (the root, vary, a key's values, a
 * list value); past this the input is not a sweep file. */
#define SWEEP_MAX_DEPTH 16

static int parse_file(struct taxis_sweep *sw, int seen[K_NKEYS], char *err, size_t errlen)
{
    struct taxis_yaml_problem pb;
    char *text = NULL;
    size_t len = 0;
    if (taxis_yaml_read_text(sw->path, TAXIS_SWEEP_MAX_BYTES, "sweep file", "sweep", &text, &len, &pb) ||
        taxis_yaml_check_structure(text, len, SWEEP_MAX_DEPTH, "sweep file", &pb)) {
        free(text);
        if (pb.key) return fail(sw, pb.line, pb.key, err, errlen, "%s", pb.msg);
        snprintf(err, errlen, "%s: %s", sw->path, pb.msg);
        return -1;
    }
    yaml_parser_t parser;
    yaml_document_t doc;
    yaml_parser_initialize(&parser);
    yaml_parser_set_input_string(&parser, (const unsigned char *)text, len);
    int rc;
    if (!yaml_parser_load(&parser, &doc)) {
        rc = fail(sw, (int)parser.problem_mark.line + 1, "yaml", err, errlen, "%s",
                  parser.problem ? parser.problem : "syntax error");
    } else {
        rc = read_document(sw, &doc, seen, err, errlen);
        yaml_document_delete(&doc);
    }
    yaml_parser_delete(&parser);
    free(text);
    return rc;
}

/* ---- validation ------------------------------------------------------------ */

/* The line a point's override of key came from, for a cross-key error. */
static int line_for_key(const struct taxis_sweep *sw, long point, const char *msg)
{
    for (int k = 0; k < sw->nkeys; k++) {
        size_t n = strlen(sw->key[k].name);
        if (!strncmp(msg, sw->key[k].name, n) && msg[n] == ':')
            return sw->key[k].value_line[taxis_sweep_value_index(sw, point, k)];
    }
    for (int j = sw->nsets - 1; j >= 0; j--) {
        size_t n = strcspn(sw->sets[j], "=");
        if (!strncmp(msg, sw->sets[j], n) && msg[n] == ':') return sw->set_line[j];
    }
    return 0;
}

void taxis_sweep_locate(const struct taxis_sweep *sw, long point, char *err, size_t errlen)
{
    if (!strncmp(err, "--set: ", 7)) locate(sw, line_for_key(sw, point, err + 7), err, errlen);
}

/* The line of the value that makes point p invalid: the first varied key
 * whose value, added to the base, fails the cross-key checks; else the
 * override the message names. */
static int culprit(const struct taxis_sweep *sw, const struct taxis_scene *base, long p, const char *msg)
{
    struct taxis_scene s = *base;
    char e[TAXIS_MSG_MAX];
    if (taxis_scene_validate(&s, e, sizeof e)) return line_for_key(sw, p, msg);
    for (int k = 0; k < sw->nkeys; k++) {
        char a[TAXIS_SWEEP_VALUE_MAX + 80];
        int i = taxis_sweep_value_index(sw, p, k);
        snprintf(a, sizeof a, "%s=%s", sw->key[k].name, sw->key[k].values[i]);
        taxis_scene_assign(&s, a, e, sizeof e);
        if (taxis_scene_validate(&s, e, sizeof e)) return sw->key[k].value_line[i];
    }
    return line_for_key(sw, p, msg);
}

/* The base (scene and sets), each value and seed alone, then every point. */
static int validate(struct taxis_sweep *sw, int scene_line, char *err, size_t errlen)
{
    struct taxis_scene base, s;
    char e[TAXIS_MSG_MAX];
    if (taxis_scene_load(&base, sw->scene, NULL, 0, e, sizeof e)) {
        if (access(sw->scene, R_OK) != 0)
            return fail(sw, scene_line, "scene", err, errlen, "%s: %s", sw->scene, strerror(errno));
        snprintf(err, errlen, "%s", e);
        return -1;
    }
    for (int j = 0; j < sw->nsets; j++) {
        if (taxis_scene_assign(&base, sw->sets[j], e, sizeof e)) {
            locate(sw, sw->set_line[j], e, sizeof e);
            snprintf(err, errlen, "%s", e);
            return -1;
        }
    }
    sw->scene_seed = base.model.seed;
    for (int k = 0; k < sw->nkeys; k++) {
        const struct taxis_sweep_key *key = &sw->key[k];
        if (sw->nseeds && !strcmp(key->name, "time.seed"))
            return fail(sw, key->line, key->name, err, errlen, "is given by seeds; vary one or the other");
        for (int j = 0; j < sw->nsets; j++) {
            size_t n = strlen(key->name);
            if (!strncmp(sw->sets[j], key->name, n) && sw->sets[j][n] == '=' &&
                sw->set_line[j] == TAXIS_LINE_SET)
                return fail(sw, 0, key->name, err, errlen, "--set of a key the sweep varies (line %d)",
                            key->line);
            /* a key given twice is an error: vary would win silently */
            if (!strncmp(sw->sets[j], key->name, n) && sw->sets[j][n] == '=')
                return fail(sw, key->line, key->name, err, errlen,
                            "both set (line %d) and varied: give it in one of them", sw->set_line[j]);
        }
        for (int i = 0; i < key->nvalues; i++) {
            char a[TAXIS_SWEEP_VALUE_MAX + 80];
            snprintf(a, sizeof a, "%s=%s", key->name, key->values[i]);
            s = base;
            if (taxis_scene_assign(&s, a, e, sizeof e)) {
                locate(sw, key->value_line[i], e, sizeof e);
                snprintf(err, errlen, "%s", e);
                return -1;
            }
        }
    }
    for (int j = 0; sw->nseeds && j < sw->nsets; j++)
        if (!strncmp(sw->sets[j], "time.seed=", 10))
            return fail(sw, sw->set_line[j], "time.seed", err, errlen,
                        "is given by seeds; set one or the other");
    /* Each point: the base with its values, checked across keys. */
    for (long p = 0; p < sw->npoints; p++) {
        s = base;
        for (int k = 0; k < sw->nkeys; k++) {
            char a[TAXIS_SWEEP_VALUE_MAX + 80];
            snprintf(a, sizeof a, "%s=%s", sw->key[k].name,
                     sw->key[k].values[taxis_sweep_value_index(sw, p, k)]);
            taxis_scene_assign(&s, a, e, sizeof e); /* each was checked alone above */
        }
        if (taxis_scene_validate(&s, e, sizeof e)) {
            if (!strncmp(e, "--set: ", 7)) locate(sw, culprit(sw, &base, p, e + 7), e, sizeof e);
            snprintf(err, errlen, "%s", e);
            return -1;
        }
    }
    return 0;
}

int taxis_sweep_load(struct taxis_sweep *sw, const char *path, const char *const *cli_sets, int ncli,
                     char *err, size_t errlen)
{
    memset(sw, 0, sizeof *sw);
    if (strlen(path) >= sizeof sw->path) {
        snprintf(err, errlen, "%s: path is too long", path);
        return -1;
    }
    snprintf(sw->path, sizeof sw->path, "%s", path);
    if (ncli > TAXIS_SWEEP_MAX_SETS) return fail(sw, 0, "--set", err, errlen, "too many");
    sw->sets = calloc(2 * TAXIS_SWEEP_MAX_SETS, sizeof *sw->sets);
    sw->set_line = calloc(2 * TAXIS_SWEEP_MAX_SETS, sizeof *sw->set_line);
    if (!sw->sets || !sw->set_line) return fail(sw, 0, "sweep", err, errlen, "out of memory");
    int seen[K_NKEYS] = { 0 };
    if (parse_file(sw, seen, err, errlen)) return -1;
    if (!sw->origin[0]) snprintf(sw->origin, sizeof sw->origin, "%s", path);
    for (int j = 0; j < ncli; j++) {
        const char *eq = strchr(cli_sets[j], '=');
        if (!eq || eq == cli_sets[j]) {
            snprintf(err, errlen, "--set: %s: expected KEY=VALUE", cli_sets[j]);
            return -1;
        }
        char key[256], value[TAXIS_SWEEP_VALUE_MAX];
        snprintf(key, sizeof key, "%.*s", (int)(eq - cli_sets[j] < 255 ? eq - cli_sets[j] : 255),
                 cli_sets[j]);
        snprintf(value, sizeof value, "%s", eq + 1);
        if (path_key(key) && absolute_value(key, NULL, value, sizeof value) == 0 && value[0] == '/') {
            if (add_set(sw, key, value, TAXIS_LINE_SET))
                return fail(sw, 0, "--set", err, errlen, "out of memory");
            continue;
        }
        sw->sets[sw->nsets] = dup_str(cli_sets[j]);
        sw->set_line[sw->nsets++] = TAXIS_LINE_SET;
        if (!sw->sets[sw->nsets - 1]) return fail(sw, 0, "--set", err, errlen, "out of memory");
    }
    long n = 1;
    for (int k = 0; k < sw->nkeys; k++) {
        n *= sw->key[k].nvalues;
        if (n > TAXIS_SWEEP_MAX_RUNS)
            return fail(sw, sw->key[k].line, sw->key[k].name, err, errlen, "more than %ld points in all",
                        TAXIS_SWEEP_MAX_RUNS);
    }
    sw->npoints = n;
    sw->nruns = n * (sw->nseeds ? sw->nseeds : 1);
    if (sw->nruns > TAXIS_SWEEP_MAX_RUNS)
        return fail(sw, 0, "seeds", err, errlen, "more than %ld runs in all", TAXIS_SWEEP_MAX_RUNS);
    /* a resolved sweep says what it makes: an edit that changes it is a mistake */
    if (seen[K_POINTS] && sw->file_points != sw->npoints)
        return fail(sw, seen[K_POINTS], "points", err, errlen, "%ld, but vary makes %ld", sw->file_points,
                    sw->npoints);
    if (seen[K_RUNS] && sw->file_runs != sw->nruns)
        return fail(sw, seen[K_RUNS], "runs", err, errlen, "%ld, but vary and seeds make %ld", sw->file_runs,
                    sw->nruns);
    sw->name_width = 4;
    for (long m = 10000; m < sw->nruns; m *= 10) sw->name_width++;
    return validate(sw, seen[K_SCENE], err, errlen);
}

void taxis_sweep_free(struct taxis_sweep *sw)
{
    for (int j = 0; sw->sets && j < sw->nsets; j++) free(sw->sets[j]);
    free(sw->sets);
    free(sw->set_line);
    for (int k = 0; k < sw->nkeys; k++) {
        for (int i = 0; i < sw->key[k].nvalues; i++) free(sw->key[k].values[i]);
        free(sw->key[k].values);
        free(sw->key[k].value_line);
    }
    free(sw->seeds);
    memset(sw, 0, sizeof *sw);
}

/* ---- the runs ---------------------------------------------------------------- */

/* Runs are numbered point by point, the seeds innermost; points in the
 * order of nested loops over the keys, the last key fastest. */
long taxis_sweep_point(const struct taxis_sweep *sw, long r) { return sw->nseeds ? r / sw->nseeds : r; }

int taxis_sweep_value_index(const struct taxis_sweep *sw, long point, int k)
{
    for (int j = sw->nkeys - 1; j > k; j--) point /= sw->key[j].nvalues;
    return (int)(point % sw->key[k].nvalues);
}

unsigned long taxis_sweep_seed(const struct taxis_sweep *sw, long r)
{
    return sw->nseeds ? sw->seeds[r % sw->nseeds] : sw->scene_seed;
}

void taxis_sweep_run_name(const struct taxis_sweep *sw, long r, char *buf, size_t len)
{
    snprintf(buf, len, "%0*ld", sw->name_width, r);
}

int taxis_sweep_run_sets(const struct taxis_sweep *sw, long r, const char **sets, int max, char *buf,
                         size_t buflen)
{
    int n = 0;
    size_t used = 0;
    long p = taxis_sweep_point(sw, r);
    for (int j = 0; j < sw->nsets && n < max; j++) sets[n++] = sw->sets[j];
    for (int k = 0; k <= sw->nkeys && n < max; k++) {
        int w;
        if (k < sw->nkeys)
            w = snprintf(buf + used, buflen - used, "%s=%s", sw->key[k].name,
                         sw->key[k].values[taxis_sweep_value_index(sw, p, k)]);
        else if (sw->nseeds)
            w = snprintf(buf + used, buflen - used, "time.seed=%lu", taxis_sweep_seed(sw, r));
        else break;
        if (w < 0 || (size_t)w >= buflen - used) return -1;
        sets[n++] = buf + used;
        used += (size_t)w + 1;
    }
    return n < max ? n : -1;
}

int taxis_sweep_run_scene(const struct taxis_sweep *sw, long r, struct taxis_scene *s, char *err,
                          size_t errlen)
{
    const char *sets[2 * TAXIS_SWEEP_MAX_SETS + TAXIS_SWEEP_MAX_KEYS + 2];
    char buf[(TAXIS_SWEEP_MAX_KEYS + 1) * (TAXIS_SWEEP_VALUE_MAX + 80)];
    int n = taxis_sweep_run_sets(sw, r, sets, (int)(sizeof sets / sizeof *sets), buf, sizeof buf);
    if (n < 0) {
        snprintf(err, errlen, "%s: run %ld: overrides too long", sw->path, r);
        return -1;
    }
    return taxis_scene_load(s, sw->scene, sets, n, err, errlen);
}

/* FNV-1a, 64 bits, of a resolved scene's text. */
unsigned long long taxis_sweep_scene_hash(const struct taxis_scene *s)
{
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    if (!f) return 0;
    taxis_scene_write(s, f);
    fclose(f);
    unsigned long long h = 1469598103934665603ULL;
    for (size_t i = 0; i < len; i++) {
        h ^= (unsigned char)text[i];
        h *= 1099511628211ULL;
    }
    free(text);
    return h;
}

unsigned long long taxis_sweep_run_hash(const struct taxis_sweep *sw, long r)
{
    struct taxis_scene s;
    char err[TAXIS_MSG_MAX];
    if (taxis_sweep_run_scene(sw, r, &s, err, sizeof err)) return 0;
    return taxis_sweep_scene_hash(&s);
}

/* Is set j overridden by a later set of the same key (a --set of a key
 * the file sets)? Only the last one is in force, and only it is written. */
static int overridden(const struct taxis_sweep *sw, int j)
{
    size_t n = strcspn(sw->sets[j], "=");
    for (int i = j + 1; i < sw->nsets; i++)
        if (!strncmp(sw->sets[i], sw->sets[j], n + 1)) return 1;
    return 0;
}

int taxis_sweep_write(const struct taxis_sweep *sw, FILE *f)
{
    struct taxis_yaml_emit e;
    char buf[TAXIS_SWEEP_VALUE_MAX + 64], scene[PATH_MAX];
    /* the scene by its absolute path, so the file runs from any folder */
    const char *sc = realpath(sw->scene, scene) ? scene : sw->scene;
    fputs("# taxis sweep, as run (docs/SWEEPS.md); `taxis sweep` runs this file again\n", f);
    taxis_yaml_begin(&e, f);
    taxis_yaml_map(&e, 1);
    taxis_yaml_scalar(&e, "sweep", 0);
    taxis_yaml_scalar(&e, sw->origin, 1);
    taxis_yaml_scalar(&e, "scene", 0);
    taxis_yaml_scalar(&e, sc, 1);
    taxis_yaml_scalar(&e, "set", 0);
    taxis_yaml_map(&e, 1);
    for (int j = 0; j < sw->nsets; j++) {
        if (overridden(sw, j)) continue;
        size_t n = strcspn(sw->sets[j], "=");
        snprintf(buf, sizeof buf, "%.*s", (int)n, sw->sets[j]);
        taxis_yaml_scalar(&e, buf, 0);
        taxis_yaml_scalar(&e, sw->sets[j] + n + 1, 1);
    }
    taxis_yaml_map(&e, 0);
    taxis_yaml_scalar(&e, "vary", 0);
    taxis_yaml_map(&e, 1);
    for (int k = 0; k < sw->nkeys; k++) {
        taxis_yaml_scalar(&e, sw->key[k].name, 0);
        taxis_yaml_seq(&e, 1);
        for (int i = 0; i < sw->key[k].nvalues; i++) taxis_yaml_scalar(&e, sw->key[k].values[i], 1);
        taxis_yaml_seq(&e, 0);
    }
    taxis_yaml_map(&e, 0);
    if (sw->nseeds) { /* none: each point once, with the scene's own time.seed */
        taxis_yaml_scalar(&e, "seeds", 0);
        taxis_yaml_seq(&e, 1);
        for (int i = 0; i < sw->nseeds; i++) {
            snprintf(buf, sizeof buf, "%lu", sw->seeds[i]);
            taxis_yaml_scalar(&e, buf, 0);
        }
        taxis_yaml_seq(&e, 0);
    }
    taxis_yaml_scalar(&e, "points", 0);
    snprintf(buf, sizeof buf, "%ld", sw->npoints);
    taxis_yaml_scalar(&e, buf, 0);
    taxis_yaml_scalar(&e, "runs", 0);
    snprintf(buf, sizeof buf, "%ld", sw->nruns);
    taxis_yaml_scalar(&e, buf, 0);
    taxis_yaml_map(&e, 0);
    return taxis_yaml_end(&e, f);
}

int taxis_write_atomic(const char *path, const char *text, size_t len, char *err, size_t errlen)
{
    char tmp[TAXIS_PATH_MAX + 64], host[64] = "";
    gethostname(host, sizeof host - 1);
    snprintf(tmp, sizeof tmp, "%s.tmp-%s-%ld", path, host, (long)getpid());
    int fd = taxis_create_fresh(tmp);
    if (fd < 0) {
        snprintf(err, errlen, "%s: %s", tmp, strerror(errno));
        return -1;
    }
    size_t done = 0;
    while (done < len) {
        ssize_t w = write(fd, text + done, len - done);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) break;
        done += (size_t)w;
    }
    int bad = done < len;
    if (close(fd) != 0) bad = 1;
    if (bad || rename(tmp, path) != 0) {
        snprintf(err, errlen, "%s: %s", path, strerror(errno ? errno : EIO));
        unlink(tmp);
        return -1;
    }
    return 0;
}
