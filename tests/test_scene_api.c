/* test_scene_api: the scene as a program holds it, through taxis/scene.h
 * alone and linked against libtaxis.so: set and get by key, the messages
 * of --set, the key list, and every key's text equal to what the resolved
 * YAML writes, on the defaults and on each scene given on the command line. */
#include "taxis/scene.h"
#include "taxis/status.h"

#include <yaml.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"

/* The text of a YAML value as taxis_scene_get gives it: a scalar as it
 * is, a sequence's items joined by ',' (a sequence of sequences, disks,
 * by ';'). Returns the node's text in out (n bytes). */
static void node_text(yaml_document_t *d, yaml_node_t *v, char *out, size_t n)
{
    out[0] = '\0';
    if (v->type == YAML_SCALAR_NODE) {
        snprintf(out, n, "%s", (const char *)v->data.scalar.value);
        return;
    }
    size_t len = 0;
    int j = 0;
    for (yaml_node_item_t *it = v->data.sequence.items.start; it < v->data.sequence.items.top; it++, j++) {
        yaml_node_t *c = yaml_document_get_node(d, *it);
        char sub[512];
        node_text(d, c, sub, sizeof sub);
        const char *sep = c->type == YAML_SEQUENCE_NODE ? ";" : ",";
        len += (size_t)snprintf(out + len, len < n ? n - len : 0, "%s%s", j ? sep : "", sub);
    }
}

/* Every key's get equals its value in the YAML taxis_scene_to_yaml wrote. */
static void check_get_is_yaml(const struct taxis_scene *s, const char *what)
{
    char *yaml = taxis_scene_to_yaml(s);
    CHECKF(yaml != NULL, "%s: to_yaml", what);
    if (!yaml) return;
    yaml_parser_t p;
    yaml_document_t d;
    yaml_parser_initialize(&p);
    yaml_parser_set_input_string(&p, (const unsigned char *)yaml, strlen(yaml));
    CHECKF(yaml_parser_load(&p, &d), "%s: the YAML does not parse", what);
    yaml_node_t *root = yaml_document_get_root_node(&d);
    int seen = 0;
    for (yaml_node_pair_t *sp = root->data.mapping.pairs.start; sp < root->data.mapping.pairs.top; sp++) {
        const char *sec = (const char *)yaml_document_get_node(&d, sp->key)->data.scalar.value;
        yaml_node_t *sv = yaml_document_get_node(&d, sp->value);
        int nested = sv->type == YAML_MAPPING_NODE;
        yaml_node_pair_t *a = nested ? sv->data.mapping.pairs.start : sp;
        yaml_node_pair_t *b = nested ? sv->data.mapping.pairs.top : sp + 1;
        for (; a < b; a++) {
            char key[128], want[2048], got[2048];
            const char *k = (const char *)yaml_document_get_node(&d, a->key)->data.scalar.value;
            if (nested) snprintf(key, sizeof key, "%s.%s", sec, k);
            else snprintf(key, sizeof key, "%s", k);
            node_text(&d, yaml_document_get_node(&d, a->value), want, sizeof want);
            CHECKF(taxis_scene_get(s, key, got, sizeof got) == TAXIS_OK, "%s: get %s", what, key);
            CHECKF(!strcmp(got, want), "%s: %s: get '%s', the YAML '%s'", what, key, got, want);
            seen++;
        }
    }
    CHECKF(seen == taxis_scene_key_count(), "%s: %d keys in the YAML, %d in the table", what, seen,
           taxis_scene_key_count());
    yaml_document_delete(&d);
    yaml_parser_delete(&p);
    taxis_free(yaml);
}

/* Every key of s, got and set into a scene of defaults, gives s again, bit
 * for bit (its resolved YAML); setting a key its own text changes nothing. */
static void check_copy_by_keys(const struct taxis_scene *s, const char *what)
{
    char err[1024];
    struct taxis_scene *t = taxis_scene_create(NULL, err, sizeof err);
    CHECKF(t != NULL, "defaults: %s", err);
    if (!t) return;
    for (int i = 0; i < taxis_scene_key_count(); i++) {
        const char *key = taxis_scene_key_name(i);
        char v[4096];
        CHECKF(taxis_scene_get(s, key, v, sizeof v) == TAXIS_OK, "%s: get %s", what, key);
        int rc = taxis_scene_set(t, key, v, err, sizeof err);
        CHECKF(rc == TAXIS_OK, "%s: set %s '%s': %s", what, key, v, err);
    }
    char *a = taxis_scene_to_yaml(s), *b = taxis_scene_to_yaml(t);
    CHECKF(a && b && !strcmp(a, b), "%s: the scene rebuilt key by key differs:\n%s\n--\n%s", what, a, b);
    taxis_free(a);
    taxis_free(b);
    struct taxis_scene *c = taxis_scene_copy(s);
    a = taxis_scene_to_yaml(c);
    b = taxis_scene_to_yaml(s);
    CHECKF(c && a && b && !strcmp(a, b), "%s: copy differs", what);
    taxis_free(a);
    taxis_free(b);
    taxis_scene_free(c);
    taxis_scene_free(t);
}

static void test_errors(void)
{
    char err[1024], v[64], before[64];
    struct taxis_scene *s = taxis_scene_create("", err, sizeof err);
    CHECKF(s != NULL, "%s", err);
    if (!s) return;
    CHECK(taxis_scene_set(s, "agents.count", "2500", err, sizeof err) == TAXIS_OK);
    CHECK(taxis_scene_set(s, "agents.cont", "5", err, sizeof err) == TAXIS_E_KEY);
    CHECKF(
        !strncmp(err, "--set: agents.cont: unknown key; did you mean `count`? agents keys: count, mass", 79),
        "'%s'", err);
    CHECK(taxis_scene_get(s, "agents.cont", v, sizeof v) == TAXIS_E_KEY);
    taxis_scene_get(s, "agents.count", before, sizeof before);
    CHECK(taxis_scene_set(s, "agents.count", "0", err, sizeof err) == TAXIS_E_VALUE);
    CHECKF(!strcmp(err, "--set: agents.count: must be in 1..1000000000, got 0"), "'%s'", err);
    CHECK(taxis_scene_set(s, "agents.count", "abc", err, sizeof err) == TAXIS_E_VALUE);
    CHECKF(!strcmp(err, "--set: agents.count: expected an integer, got 'abc'"), "'%s'", err);
    CHECK(taxis_scene_set(s, "domain.half_width", "0", err, sizeof err) == TAXIS_E_VALUE);
    CHECKF(strstr(err, "must be in [1e-06, 1e+06], got 0") != NULL, "'%s'", err);
    CHECK(taxis_scene_get(s, "agents.count", v, sizeof v) == TAXIS_OK && !strcmp(v, before));
    /* too small a buffer: an error, and no half value */
    CHECK(taxis_scene_get(s, "render.layers", v, 5) == TAXIS_ERROR && v[0] == '\0');
    CHECK(taxis_scene_get(s, "render.layers", v, sizeof v) == TAXIS_OK &&
          !strcmp(v, "signal,links,particles,overlays"));
    /* reals: the shortest text that reads back */
    CHECK(taxis_scene_set(s, "time.dt", "0.30000000000000004", err, sizeof err) == TAXIS_OK);
    CHECK(taxis_scene_get(s, "time.dt", v, sizeof v) == TAXIS_OK && !strcmp(v, "0.30000000000000004"));
    CHECK(taxis_scene_set(s, "time.dt", "1e-3", err, sizeof err) == TAXIS_OK);
    CHECK(taxis_scene_get(s, "time.dt", v, sizeof v) == TAXIS_OK && !strcmp(v, "0.001"));
    /* a quoted-looking text comes back quoted, and sets the same text */
    CHECK(taxis_scene_set(s, "figure.caption", "'\"q\"'", err, sizeof err) == TAXIS_OK);
    CHECK(taxis_scene_get(s, "figure.caption", v, sizeof v) == TAXIS_OK && !strcmp(v, "'\"q\"'"));
    /* cross-key checks wait for validate */
    CHECK(taxis_scene_set(s, "figure.steps", "5000", err, sizeof err) == TAXIS_OK);
    CHECK(taxis_scene_validate(s, err, sizeof err) == TAXIS_E_VALUE);
    CHECKF(strstr(err, "figure.steps") != NULL, "'%s'", err);
    /* a missing file, an unknown key in a file */
    CHECK(taxis_scene_create("/nonexistent/x.yaml", err, sizeof err) == NULL && err[0]);
    taxis_scene_free(s);
    taxis_scene_free(NULL);

    CHECK(!strcmp(taxis_status_string(TAXIS_E_KEY), "unknown scene key"));
    CHECK(!strcmp(taxis_status_string(42), "unknown status"));
}

static void test_key_list(void)
{
    const char *types[] = { "bool", "int", "real", "text", "choice", "list", "reals", "disks", "steps" };
    int n = taxis_scene_key_count();
    CHECK(n > 60);
    CHECK(taxis_scene_key_name(n) == NULL && taxis_scene_key_name(-1) == NULL);
    CHECK(taxis_scene_key_type(n) == NULL && taxis_scene_key_doc(n) == NULL);
    for (int i = 0; i < n; i++) {
        const char *t = taxis_scene_key_type(i), *doc = taxis_scene_key_doc(i);
        int known = 0;
        for (size_t j = 0; j < sizeof types / sizeof types[0]; j++) known |= t && !strcmp(t, types[j]);
        CHECKF(known, "%s: type %s", taxis_scene_key_name(i), t ? t : "NULL");
        CHECKF(doc && *doc && !strchr(doc, '\n'), "%s: doc", taxis_scene_key_name(i));
    }
    CHECK(!strcmp(taxis_scene_key_type(0), "text")); /* name */
}

int main(int argc, char **argv)
{
    char err[1024];
    test_errors();
    test_key_list();
    struct taxis_scene *d = taxis_scene_create(NULL, err, sizeof err);
    CHECKF(d != NULL, "%s", err);
    if (d) {
        check_get_is_yaml(d, "defaults");
        check_copy_by_keys(d, "defaults");
        taxis_scene_free(d);
    }
    for (int a = 1; a < argc; a++) {
        struct taxis_scene *s = taxis_scene_create(argv[a], err, sizeof err);
        CHECKF(s != NULL, "%s", err);
        if (!s) continue;
        check_get_is_yaml(s, argv[a]);
        check_copy_by_keys(s, argv[a]);
        taxis_scene_free(s);
    }
    if (check_failures) {
        fprintf(stderr, "test_scene_api: %d failed\n", check_failures);
        return 1;
    }
    printf("test_scene_api: all passed (%d scenes)\n", argc);
    return 0;
}
