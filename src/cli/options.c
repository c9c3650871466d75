/* options: a command's arguments parsed by the help table (options.h). */
#include "options.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The value at an option's offset: stored and read through memcpy, each
 * row's kind saying its type. */
static void *field(struct taxis_cli_args *a, size_t at) { return (char *)a + at; }

static const char *text_at(struct taxis_cli_args *a, size_t at)
{
    const char *s;
    memcpy(&s, field(a, at), sizeof s);
    return s;
}

static int is_operand(const struct taxis_help_option *o) { return o->flag[0] != '-'; }

int taxis_options_bad(const struct taxis_help_command *c, const char *what, const char *arg)
{
    if (c->error_usage) fprintf(stderr, "taxis %s: %s '%s'\n", c->name, what, arg);
    else
        fprintf(stderr, "taxis %s: %s '%s' (taxis %s --help lists the options)\n", c->name, what, arg,
                c->name);
    return 2;
}

static int names(const struct taxis_help_option *o, const char *arg)
{
    return !strcmp(arg, o->flag) || (o->alias && !strcmp(arg, o->alias));
}

int taxis_options_want_help(const struct taxis_help_command *c, int argc, char **argv)
{
    for (const struct taxis_help_option *o = taxis_help_next_option(c, NULL); o;
         o = taxis_help_next_option(c, o))
        if (o->kind == TAXIS_OPT_HELP)
            for (int i = 2; i < argc; i++)
                if (names(o, argv[i])) return 1;
    return 0;
}

/* Append v to the LIST of row o, its array made for up to `room` entries
 * on first use. 0, 1 out of memory, -1 full (hi entries). */
static int list_append(const struct taxis_help_option *o, struct taxis_cli_args *a, const char *v, int room)
{
    const char **list;
    int n;
    memcpy(&list, field(a, o->at), sizeof list);
    memcpy(&n, field(a, o->count_at), sizeof n);
    if (o->hi > 0 && n >= o->hi) return -1;
    if (!list) {
        if (!(list = calloc((size_t)room, sizeof *list))) return 1;
        memcpy(field(a, o->at), &list, sizeof list);
    }
    list[n++] = v;
    memcpy(field(a, o->count_at), &n, sizeof n);
    return 0;
}

/* The decimal integer s in [lo, hi] (strtol: as --threads always took). */
static int integer_in(const char *s, double lo, double hi, long *v)
{
    char *end;
    errno = 0;
    *v = strtol(s, &end, 10);
    return *s && !*end && !errno && *v >= lo && *v <= hi;
}

/* The number s in [lo, hi], not NaN; whole: an integer. */
static int number_in(const char *s, double lo, double hi, int whole, double *v)
{
    char *end;
    *v = strtod(s, &end);
    return end != s && !*end && *v == *v && *v >= lo && *v <= hi && (!whole || *v == floor(*v));
}

/* A number option's value v (NULL: missing): stored, 0; or 2 with the
 * message its command gives. */
static int number_value(const struct taxis_help_command *c, const struct taxis_help_option *o,
                        struct taxis_cli_args *a, const char *v)
{
    const int whole = o->kind == TAXIS_OPT_WHOLE;
    long l = 0;
    double d = 0;
    const int real = o->kind == TAXIS_OPT_REAL || whole;
    if (v && (real ? number_in(v, o->lo, o->hi, whole, &d) : integer_in(v, o->lo, o->hi, &l))) {
        const int i = real ? (int)d : (int)l;
        if (o->kind == TAXIS_OPT_REAL) memcpy(field(a, o->at), &d, sizeof d);
        else if (o->kind == TAXIS_OPT_LONG) memcpy(field(a, o->at), &l, sizeof l);
        else memcpy(field(a, o->at), &i, sizeof i);
        return 0;
    }
    if (!c->value_prefix || (!v && !real)) return taxis_options_bad(c, "bad argument", o->flag);
    if (!real) {
        fprintf(stderr, "%s: %s: expected an integer from %ld to %ld, got '%s'\n", c->value_prefix, o->flag,
                (long)o->lo, (long)o->hi, v);
        return 2;
    }
    fprintf(stderr, "%s: %s: expected %s in [%g, %g], got '%s'\n", c->value_prefix, o->flag,
            whole ? "an integer" : "a number", o->lo, o->hi, v ? v : "");
    return taxis_options_bad(c, "bad or missing value of", o->flag);
}

/* The operand s: to the first operand row of c with room. */
static int operand(const struct taxis_help_command *c, struct taxis_cli_args *a, const char *s, int room)
{
    for (const struct taxis_help_option *o = taxis_help_next_option(c, NULL); o;
         o = taxis_help_next_option(c, o)) {
        if (!is_operand(o)) continue;
        if (o->kind == TAXIS_OPT_LIST) {
            const int rc = list_append(o, a, s, room);
            if (rc >= 0) {
                a->given[o - taxis_help_options] = 1;
                return rc;
            }
        } else if (!text_at(a, o->at)) {
            memcpy(field(a, o->at), &s, sizeof s);
            a->given[o - taxis_help_options] = 1;
            return 0;
        }
    }
    return taxis_options_bad(c, "bad argument", s);
}

/* The option o at argv[*i] (its value, if it takes one, from argv[*i + 1];
 * eq: given as --flag=VALUE). */
static int option(const struct taxis_help_command *c, const struct taxis_help_option *o,
                  struct taxis_cli_args *a, int argc, char **argv, int *i, const char *eq)
{
    const int one = 1;
    a->given[o - taxis_help_options] = 1;
    switch (o->kind) {
    case TAXIS_OPT_HELP: return 0; /* taxis_options_want_help saw it first */
    case TAXIS_OPT_FLAG: memcpy(field(a, o->at), &one, sizeof one); return 0;
    default: break;
    }
    const char *v = eq ? eq : *i + 1 < argc ? argv[++*i] : NULL;
    switch (o->kind) {
    case TAXIS_OPT_TEXT:
        if (!v) return taxis_options_bad(c, "bad argument", o->flag);
        memcpy(field(a, o->at), &v, sizeof v);
        return 0;
    case TAXIS_OPT_LIST:
        if (!v) return taxis_options_bad(c, "bad argument", o->flag);
        return list_append(o, a, v, argc) < 0 ? taxis_options_bad(c, "bad argument", o->flag) : 0;
    default: return number_value(c, o, a, v);
    }
}

int taxis_options_parse(const struct taxis_help_command *c, int argc, char **argv, struct taxis_cli_args *a)
{
    for (int i = 2; i < argc; i++) {
        const char *s = argv[i];
        const struct taxis_help_option *o = NULL;
        const char *eq = NULL;
        for (o = taxis_help_next_option(c, NULL); o; o = taxis_help_next_option(c, o)) {
            if (is_operand(o)) continue;
            if (names(o, s)) break;
            const size_t l = strlen(o->flag);
            if (o->kind == TAXIS_OPT_LIST && !strncmp(s, o->flag, l) && s[l] == '=') {
                eq = s + l + 1; /* --set=KEY=VALUE */
                break;
            }
        }
        const int rc = o             ? option(c, o, a, argc, argv, &i, eq)
                       : s[0] != '-' ? operand(c, a, s, argc)
                                     : taxis_options_bad(c, "bad argument", s);
        if (rc) return rc;
    }
    return 0;
}

int taxis_options_given(const struct taxis_help_command *c, const struct taxis_cli_args *a, size_t at,
                        size_t size)
{
    for (const struct taxis_help_option *o = taxis_help_next_option(c, NULL); o;
         o = taxis_help_next_option(c, o))
        if (a->given[o - taxis_help_options] && o->at >= at && o->at < at + size) return 1;
    return 0;
}

void taxis_options_free(const struct taxis_help_command *c, struct taxis_cli_args *a)
{
    for (const struct taxis_help_option *o = taxis_help_next_option(c, NULL); o;
         o = taxis_help_next_option(c, o)) {
        if (o->kind != TAXIS_OPT_LIST) continue;
        const char **list;
        memcpy(&list, field(a, o->at), sizeof list);
        free(list);
        list = NULL;
        memcpy(field(a, o->at), &list, sizeof list);
    }
}
