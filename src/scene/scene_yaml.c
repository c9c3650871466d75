/* scene_yaml: reading a scene file with libyaml -- the text checked
 * first (yaml_util.c: size, NUL bytes, UTF-8, one document, nesting
 * depth), then each section's keys applied through the key table
 * (scene_apply.c) -- and taxis_scene_load, which puts defaults, the file
 * and the --set overrides together. */
#include "scene_keys.h"

#include <yaml.h>

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/util.h"
#include "yaml_util.h"

static int node_line(const yaml_node_t *n) { return (int)n->start_mark.line + 1; }
static const char *node_str(const yaml_node_t *n) { return (const char *)n->data.scalar.value; }
static int node_plain(const yaml_node_t *n) { return n->data.scalar.style == YAML_PLAIN_SCALAR_STYLE; }

static const char *kind_word(const yaml_node_t *n)
{
    return n->type == YAML_SEQUENCE_NODE ? "a list" : n->type == YAML_MAPPING_NODE ? "a mapping" : "nothing";
}

/* One disk node: [x, y, r], {x:, y:, r:} or "x, y, r". */
static int disk_from_node(yaml_document_t *doc, yaml_node_t *n, struct taxis_scene_item out[3], int j,
                          const char *kname, const struct taxis_scene_ctx *c)
{
    if (n->type == YAML_SEQUENCE_NODE) {
        int cnt = (int)(n->data.sequence.items.top - n->data.sequence.items.start);
        if (cnt != 3)
            return taxis_scene_fail(c, node_line(n), kname, "disk %d: expected [x, y, r], got %d numbers",
                                    j + 1, cnt);
        for (int e = 0; e < 3; e++) {
            yaml_node_t *v = yaml_document_get_node(doc, n->data.sequence.items.start[e]);
            if (v->type != YAML_SCALAR_NODE)
                return taxis_scene_fail(c, node_line(v), kname, "disk %d: expected a number, got %s", j + 1,
                                        kind_word(v));
            out[e].str = node_str(v);
            out[e].line = node_line(v);
        }
        return 0;
    }
    if (n->type == YAML_MAPPING_NODE) {
        static const char *const xyz[] = { "x", "y", "r", NULL };
        int have[3] = { 0, 0, 0 };
        for (yaml_node_pair_t *p = n->data.mapping.pairs.start; p < n->data.mapping.pairs.top; p++) {
            yaml_node_t *kn = yaml_document_get_node(doc, p->key);
            yaml_node_t *vn = yaml_document_get_node(doc, p->value);
            int e = kn->type == YAML_SCALAR_NODE ? taxis_scene_parse_enum(node_str(kn), xyz) : -1;
            if (e < 0)
                return taxis_scene_fail(c, node_line(kn), kname, "disk %d: unknown key (expected x, y, r)",
                                        j + 1);
            if (vn->type != YAML_SCALAR_NODE)
                return taxis_scene_fail(c, node_line(vn), kname, "disk %d: expected a number, got %s", j + 1,
                                        kind_word(vn));
            out[e].str = node_str(vn);
            out[e].line = node_line(vn);
            have[e] = 1;
        }
        for (int e = 0; e < 3; e++)
            if (!have[e])
                return taxis_scene_fail(c, node_line(n), kname, "disk %d: missing %s", j + 1, xyz[e]);
        return 0;
    }
    return -2; /* scalar: the caller splits it */
}

static int apply_node(struct taxis_scene *s, int i, yaml_document_t *doc, yaml_node_t *v, int line,
                      const struct taxis_scene_ctx *c)
{
    const struct taxis_key *k = &taxis_scene_keys[i];

    if (v->type == YAML_SCALAR_NODE) {
        if (taxis_key_type_ops[k->type].list)
            return taxis_scene_apply_text(s, i, node_str(v), node_plain(v), line, c);
        return taxis_scene_apply_scalar(s, i, node_str(v), node_plain(v), line, 1, c);
    }
    if (v->type == YAML_MAPPING_NODE || !taxis_key_type_ops[k->type].list)
        return taxis_scene_fail(
            c, line, k->name, "expected %s, got %s",
            taxis_key_type_ops[k->type].list ? "a list" : taxis_key_type_ops[k->type].word, kind_word(v));

    int n = (int)(v->data.sequence.items.top - v->data.sequence.items.start);
    if (k->type == K_DISKS) {
        struct taxis_scene_item d[TAXIS_MAX_DISKS][3];
        char text[TAXIS_MAX_DISKS][256]; /* disks written as one scalar "x, y, r" */
        int dline[TAXIS_MAX_DISKS];
        if (n > TAXIS_MAX_DISKS)
            return taxis_scene_fail(c, line, k->name, "at most %d disks, got %d", TAXIS_MAX_DISKS, n);
        for (int j = 0; j < n; j++) {
            yaml_node_t *e = yaml_document_get_node(doc, v->data.sequence.items.start[j]);
            int r = disk_from_node(doc, e, d[j], j, k->name, c);
            if (r == -2) {
                struct taxis_scene_item xyz[4];
                snprintf(text[j], sizeof text[j], "%s", node_str(e));
                if (taxis_scene_split(text[j], ',', xyz, 3, node_line(e)) != 3)
                    return taxis_scene_fail(c, node_line(e), k->name, "disk %d: expected [x, y, r], got '%s'",
                                            j + 1, node_str(e));
                memcpy(d[j], xyz, sizeof d[j]);
            } else if (r < 0) {
                return -1;
            }
            dline[j] = node_line(e);
        }
        return taxis_scene_apply_disks(s, i, d, dline, n, line, c);
    }

    struct taxis_scene_item it[TAXIS_SCENE_MAX_ITEMS];
    if (n > TAXIS_SCENE_MAX_ITEMS) return taxis_scene_fail(c, line, k->name, "too many entries");
    for (int j = 0; j < n; j++) {
        yaml_node_t *e = yaml_document_get_node(doc, v->data.sequence.items.start[j]);
        if (e->type != YAML_SCALAR_NODE)
            return taxis_scene_fail(c, node_line(e), k->name, "expected a list of %s, got %s in it",
                                    taxis_key_type_ops[k->type].items, kind_word(e));
        it[j].str = node_str(e);
        it[j].line = node_line(e);
    }
    return taxis_scene_apply_list(s, i, it, n, line, c);
}

/* Key i set from node v at line, once: a second setting in the file is
 * refused (seen[i]: the line it was first set at). */
static int apply_once(struct taxis_scene *s, int i, yaml_document_t *doc, yaml_node_t *v, int line, int *seen,
                      const struct taxis_scene_ctx *c)
{
    if (seen[i])
        return taxis_scene_fail(c, line, taxis_scene_keys[i].name, "duplicate key (first set at line %d)",
                                seen[i]);
    seen[i] = line;
    return apply_node(s, i, doc, v, line, c);
}

/* The keys of section `sec` (its value sv, at line). */
static int load_section(struct taxis_scene *s, yaml_document_t *doc, const char *sec, yaml_node_t *sv,
                        int line, int *seen, const struct taxis_scene_ctx *c)
{
    if (sv->type == YAML_SCALAR_NODE && node_plain(sv) && taxis_scene_is_null(node_str(sv)))
        return 0; /* "render:" with nothing under it */
    if (sv->type != YAML_MAPPING_NODE)
        return taxis_scene_fail(c, line, sec, "expected a mapping of keys, got %s",
                                sv->type == YAML_SEQUENCE_NODE ? "a list" : "a scalar");

    for (yaml_node_pair_t *q = sv->data.mapping.pairs.start; q < sv->data.mapping.pairs.top; q++) {
        yaml_node_t *kn = yaml_document_get_node(doc, q->key);
        yaml_node_t *vn = yaml_document_get_node(doc, q->value);
        char dotted[256];
        int kl = node_line(kn);
        if (kn->type != YAML_SCALAR_NODE)
            return taxis_scene_fail(c, kl, sec, "expected a key name, got %s", kind_word(kn));
        snprintf(dotted, sizeof dotted, "%s.%s", sec, node_str(kn));
        int i = taxis_scene_key_index(dotted);
        if (i < 0) {
            char msg[1024];
            taxis_scene_unknown_key(dotted, msg, sizeof msg);
            return taxis_scene_fail(c, kl, dotted, "%s", msg);
        }
        if (apply_once(s, i, doc, vn, kl, seen, c) < 0) return -1;
    }
    return 0;
}

/* The root mapping: `name`, and each section once. */
static int load_document(struct taxis_scene *s, yaml_document_t *doc, const struct taxis_scene_ctx *c)
{
    char names[160];
    int seen[TAXIS_SCENE_NKEYS] = { 0 };
    int seen_section[TAXIS_SCENE_NSECTIONS] = { 0 };
    yaml_node_t *root = yaml_document_get_root_node(doc);

    taxis_scene_list_names(names, sizeof names, taxis_scene_sections);
    if (!root) return 0; /* an empty file: every default */
    if (root->type == YAML_SCALAR_NODE && node_plain(root) && taxis_scene_is_null(node_str(root))) return 0;
    if (root->type != YAML_MAPPING_NODE)
        return taxis_scene_fail(c, node_line(root), "scene", "expected a mapping of sections (%s)", names);

    for (yaml_node_pair_t *p = root->data.mapping.pairs.start; p < root->data.mapping.pairs.top; p++) {
        yaml_node_t *sk = yaml_document_get_node(doc, p->key);
        yaml_node_t *sv = yaml_document_get_node(doc, p->value);
        if (sk->type != YAML_SCALAR_NODE)
            return taxis_scene_fail(c, node_line(sk), "scene", "expected a section name, got %s",
                                    kind_word(sk));
        const char *sec = node_str(sk);
        int line = node_line(sk);

        if (strcmp(sec, "name") == 0) {
            if (apply_once(s, taxis_scene_key_index("name"), doc, sv, line, seen, c) < 0) return -1;
            continue;
        }
        int si = taxis_scene_parse_enum(sec, taxis_scene_sections);
        if (si < 0) {
            const char *near = taxis_scene_nearest_word(sec, taxis_scene_sections);
            return taxis_scene_fail(c, line, sec, "unknown key (%s%s%sexpected name or a section: %s)",
                                    near ? "did you mean `" : "", near ? near : "", near ? "`? " : "", names);
        }
        if (seen_section[si])
            return taxis_scene_fail(c, line, sec, "duplicate section (first at line %d): one block a section",
                                    seen_section[si]);
        seen_section[si] = line;
        if (load_section(s, doc, sec, sv, line, seen, c) < 0) return -1;
    }
    return 0;
}

/* A scene is a small text file: larger is a mistake, not a scene. */
#define SCENE_MAX_BYTES (1 << 20)
/* The deepest a scene nests is 4 (the root, a section, agents.disks, a
 * disk); past this the input is not a scene. Checked while parsing, since
 * libyaml's loader is quadratic in the nesting depth. */
#define SCENE_MAX_DEPTH 16

static int yaml_fail(const struct taxis_scene_ctx *c, const yaml_parser_t *p)
{
    return taxis_scene_fail(c, (int)p->problem_mark.line + 1, "yaml", "%s%s%s%s",
                            p->problem ? p->problem : "syntax error", p->context ? " (" : "",
                            p->context ? p->context : "", p->context ? ")" : "");
}

/* A problem of the text checks (yaml_util.c), as a scene error. */
static int text_fail(const struct taxis_scene_ctx *c, const char *path, const struct taxis_yaml_problem *pb)
{
    if (pb->key) return taxis_scene_fail(c, pb->line, pb->key, "%s", pb->msg);
    if (c->err && c->errlen) snprintf(c->err, c->errlen, "%s: %s", path, pb->msg);
    return -1;
}

static int load_file(struct taxis_scene *s, const char *path, const struct taxis_scene_ctx *c)
{
    yaml_parser_t parser;
    yaml_document_t doc;
    char *buf = NULL;
    size_t n = 0;
    int rc;

    struct taxis_yaml_problem pb;
    if (taxis_yaml_read_text(path, SCENE_MAX_BYTES, "scene", "scene", &buf, &n, &pb) < 0)
        return text_fail(c, path, &pb);
    if (taxis_yaml_check_structure(buf, n, SCENE_MAX_DEPTH, "scene", &pb) < 0) {
        free(buf);
        return text_fail(c, path, &pb);
    }
    if (!yaml_parser_initialize(&parser)) {
        free(buf);
        return taxis_scene_fail(c, 0, "yaml", "cannot start the YAML parser");
    }
    yaml_parser_set_input_string(&parser, (const unsigned char *)buf, n);
    if (!yaml_parser_load(&parser, &doc)) {
        rc = yaml_fail(c, &parser);
    } else {
        rc = load_document(s, &doc, c);
        yaml_document_delete(&doc);
    }
    yaml_parser_delete(&parser);
    free(buf);
    return rc;
}

/* The default name comes from the file's base name: made safe (see
 * is_safe_name) by replacing what would not be, rather than refused. */
static void safe_default_name(char *name)
{
    size_t n = strlen(name);
    for (size_t i = 0; i < n; i++) {
        unsigned char ch = (unsigned char)name[i];
        if (ch == '/' || ch < 0x20 || ch == 0x7f || (i == 0 && (ch == '.' || ch == '-'))) name[i] = '_';
    }
    if (!taxis_utf8_valid(name, n))
        for (size_t i = 0; i < n; i++)
            if ((unsigned char)name[i] >= 0x80) name[i] = '_';
}

int taxis_scene_load(struct taxis_scene *s, const char *path, const char *const *sets, int nsets, char *err,
                     size_t errlen)
{
    struct taxis_scene_ctx c = { path, err, errlen };

    if (err && errlen) err[0] = '\0';
    taxis_scene_defaults(s);
    if (path && *path) {
        const char *base = strrchr(path, '/');
        base = base ? base + 1 : path;
        const char *dot = strrchr(base, '.');
        size_t n = dot && dot != base ? (size_t)(dot - base) : strlen(base);
        if (n >= sizeof s->name) n = sizeof s->name - 1;
        if (n > 0) {
            memset(s->name, 0, sizeof s->name);
            memcpy(s->name, base, n);
            safe_default_name(s->name);
        }
        if (taxis_scene_copy_str(s->path, sizeof s->path, path) < 0)
            return taxis_scene_fail(&c, 0, "path", "longer than %d characters", TAXIS_PATH_MAX - 1);
        c.file = s->path;
        if (load_file(s, path, &c) < 0) return -1;
    }
    for (int j = 0; j < nsets; j++)
        if (taxis_scene_assign(s, sets[j], err, errlen) < 0) return -1;
    return taxis_scene_validate(s, err, errlen) == TAXIS_OK ? 0 : -1;
}
