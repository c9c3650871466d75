/* scene_keys: what the scene's files share (internal). The key table --
 * each key's dotted name, type, default, field and bounds, in one entry --
 * and the steps every way of setting a key goes through: field access,
 * parsing and applying a value, the single-key check, and the message
 * "file:line: key: what is wrong".
 *
 *   scene_keys.c      the table, key lookup and suggestions, the defaults
 *   scene_types.c     each type's parse, check, write and get: one entry a type
 *   scene_apply.c     a value's text onto its field (--set, and the YAML's)
 *   scene_check.c     one key's value checked by its type; the messages
 *   scene_validate.c  the checks that involve several keys
 *   scene_yaml.c      reading a scene file (libyaml)
 *   scene_write.c     writing the scene back resolved (libyaml's emitter)
 *   scene.c           the numbers derived from a scene */
#ifndef TAXIS_SCENE_KEYS_H
#define TAXIS_SCENE_KEYS_H

#include "scene/scene_internal.h"

#include <stddef.h>
#include <string.h>

enum taxis_key_type {
    K_DOUBLE,
    K_LONG,
    K_INT,
    K_ULONG,
    K_BOOL,
    K_ENUM,
    K_STRING,
    K_PATH,
    K_LAYERS,
    K_DISKS,
    K_RANGE,
    K_RGB,
    K_STEPS,
    K_VIEW
};

/* F_NONEMPTY: a string or a set of bits must not be empty; F_FILENAME: a
 * string is one plain directory entry; F_READ_FILE, F_READ_DIR: a string,
 * when set, names a regular file taxis can read, or a folder it can list
 * (checked when the scene is read, not when a frame first needs it);
 * F_FROM_CWD: a relative path, in a scene file too, is the working
 * folder's (made absolute all the same, so that a resume or a rerun of
 * scene.resolved.yaml from another folder reads the same file). */
enum { F_NONEMPTY = 1, F_FILENAME = 2, F_READ_FILE = 4, F_READ_DIR = 8, F_FROM_CWD = 16 };

struct taxis_key {
    const char *name; /* dotted path */
    enum taxis_key_type type;
    const char *def;          /* the default, as a scene file would write it */
    size_t off, size;         /* field in struct taxis_scene */
    const char *const *names; /* K_ENUM, K_LAYERS: allowed strings, by value or bit */
    char lo_kind;             /* '[' value >= lo, '(' value > lo, 0 none */
    double lo;
    char hi_kind; /* ']' value <= hi, 0 none */
    double hi;
    int flags;
    const char *doc; /* one line: what the key means (taxis_scene_key_doc adds the default and range) */
};

/* The keys, grouped by section in the order taxis_scene_write prints them. */
extern const struct taxis_key taxis_scene_keys[];
extern const int taxis_scene_nkeys;
/* The top-level sections, NULL-ended. */
#define TAXIS_SCENE_NSECTIONS 11
extern const char *const taxis_scene_sections[TAXIS_SCENE_NSECTIONS + 1];

/* Index of the key with dotted name `name`, or -1. */
int taxis_scene_key_index(const char *name);
/* The word of words[] (NULL-ended) near enough to w to be a slip, or NULL. */
const char *taxis_scene_nearest_word(const char *w, const char *const *words);
/* "unknown key; did you mean `count`? agents keys: count, mass, ..." */
void taxis_scene_unknown_key(const char *dotted, char *buf, size_t n);

/* ---- field access ---------------------------------------------------- */

static inline void *key_field(struct taxis_scene *s, const struct taxis_key *k) { return (char *)s + k->off; }

static inline const void *key_cfield(const struct taxis_scene *s, const struct taxis_key *k)
{
    return (const char *)s + k->off;
}

static inline int key_int(const struct taxis_scene *s, const struct taxis_key *k)
{
    int v;
    memcpy(&v, key_cfield(s, k), sizeof v);
    return v;
}

static inline void key_set_int(struct taxis_scene *s, const struct taxis_key *k, int v)
{
    memcpy(key_field(s, k), &v, sizeof v);
}

/* Number of names in a NULL-ended list. */
static inline int names_count(const char *const *names)
{
    int n = 0;
    while (names[n]) n++;
    return n;
}

/* ---- messages (scene_check.c) ------------------------------------------ */

/* Where the values come from: the scene file (NULL or "": none), and the
 * caller's buffer for the message. */
struct taxis_scene_ctx {
    const char *file;
    char *err;
    size_t errlen;
};

/* Fill c->err with "file:line: key: message" (line 0: no line;
 * TAXIS_LINE_SET: "--set: key: ..."). Returns -1. */
int taxis_scene_fail(const struct taxis_scene_ctx *c, int line, const char *key, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
/* The shortest %g that reads back as the same double. */
void taxis_scene_fmt_num(char *buf, size_t n, double v);
/* "a, b, c" of a NULL-ended list. */
void taxis_scene_list_names(char *buf, size_t n, const char *const *names);

/* "in 1..8192", "in (0, 1e+06]", ">= 0": key k's bounds as a message says
 * them (integer: without a fraction). Returns buf. */
const char *taxis_scene_bound_text(const struct taxis_key *k, int integer, char *buf, size_t n);
/* Key i of s within its type's rules and its bounds: 0, or -1 with the
 * message (at the line key i was set from). */
int taxis_scene_check_key(const struct taxis_scene *s, int i, const struct taxis_scene_ctx *c);

/* ---- applying values (scene_apply.c) ------------------------------------ */

/* One scalar of a list value, with its line. */
struct taxis_scene_item {
    const char *str;
    int line;
};

#define TAXIS_SCENE_MAX_ITEMS 256

/* Copy src into dst[size], zero-filling the rest (two scenes with the same
 * strings compare equal byte for byte). -1 when it does not fit. */
int taxis_scene_copy_str(char *dst, size_t size, const char *src);
/* Index of str in names (NULL-ended), or -1. */
int taxis_scene_parse_enum(const char *str, const char *const *names);
/* A YAML null as a plain scalar ("", ~, null). */
int taxis_scene_is_null(const char *str);
/* text cut at sep into trimmed items; "" gives none, more than max gives max + 1. */
int taxis_scene_split(char *text, char sep, struct taxis_scene_item *it, int max, int line);

/* Set key i, then check it (taxis_scene_check_key), key_line[i] = line.
 * apply_scalar: a scalar-typed key (or render.range = auto, render.view =
 * all) from its text; plain: the text was a plain YAML scalar (so null
 * applies); from_file: path keys resolve against the scene's folder, not
 * the working directory. apply_list: a list-typed key from its items.
 * apply_disks: agents.disks from n triples (x, y, r), each disk with its
 * line. apply_text: a list key written as one string ("a,b", "[a, b]",
 * disks "x,y,r;x,y,r"). Each returns 0, or -1 with the message. */
int taxis_scene_apply_scalar(struct taxis_scene *s, int i, const char *str, int plain, int line,
                             int from_file, const struct taxis_scene_ctx *c);
int taxis_scene_apply_list(struct taxis_scene *s, int i, const struct taxis_scene_item *it, int n, int line,
                           const struct taxis_scene_ctx *c);
int taxis_scene_apply_disks(struct taxis_scene *s, int i, struct taxis_scene_item (*d)[3], const int *dline,
                            int n, int line, const struct taxis_scene_ctx *c);
int taxis_scene_apply_text(struct taxis_scene *s, int i, const char *value, int plain, int line,
                           const struct taxis_scene_ctx *c);

/* ---- the types (scene_types.c) ------------------------------------------- */

struct taxis_yaml_emit;

/* What a type's check reads: the scene, the key, the line it was set at. */
struct taxis_scene_check {
    const struct taxis_scene *s;
    const struct taxis_key *k;
    int line;
    const struct taxis_scene_ctx *c;
};

/* Text appended to a bounded buffer (taxis_scene_get); once it does not
 * fit, every later append is refused too. */
struct taxis_scene_text {
    char *buf;
    size_t len, cap;
    int over;
};

/* What one type of key does, every step of a value in one entry. Each
 * parse sets the field only (taxis_scene_apply_* then record the line and
 * run check); each returns 0, or -1 with the message. */
struct taxis_key_ops {
    const char *api;   /* taxis_scene_key_type's word: "real", "int", "list", ... */
    const char *word;  /* what a scalar of it must be: "a number", "an integer", ... */
    int integer;       /* its numbers are integers (bounds said without a fraction) */
    int list;          /* its value is a list (or one word standing for it: auto, all) */
    int text;          /* its value is text: --set keeps its spaces */
    const char *items; /* what a list's entries are ("names", "numbers"), for a message */
    /* one scalar's text onto the field; plain: a plain YAML scalar (null
     * applies); from_file: a path resolves against the scene's folder */
    int (*parse)(struct taxis_scene *s, const struct taxis_key *k, const char *str, int plain, int line,
                 int from_file, const struct taxis_scene_ctx *c);
    /* a list's items onto the field */
    int (*parse_list)(struct taxis_scene *s, const struct taxis_key *k, const struct taxis_scene_item *it,
                      int n, int line, const struct taxis_scene_ctx *c);
    /* a list written as one string ("a,b", "[a, b]", "x,y,r;x,y,r"), t
     * trimmed and writable; applied and checked (NULL: not a list) */
    int (*parse_text)(struct taxis_scene *s, const struct taxis_key *k, char *t, int line,
                      const struct taxis_scene_ctx *c);
    int (*check)(const struct taxis_scene_check *x); /* NULL: any value parsed is valid */
    void (*write)(const struct taxis_scene *s, const struct taxis_key *k, struct taxis_yaml_emit *e);
    void (*get)(const struct taxis_scene *s, const struct taxis_key *k, struct taxis_scene_text *t);
};

/* The entries, by enum taxis_key_type. */
extern const struct taxis_key_ops taxis_key_type_ops[];

#endif
