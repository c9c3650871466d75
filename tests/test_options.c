/* test_options: every row of the command line's table (src/cli/help.c)
 * parses as its row says (src/cli/options.c): a flag sets its int, a
 * text or list option stores its argument where the row says, a number
 * takes both ends of its range and refuses past them, an operand goes to
 * the command's operand rows in order, and an option is refused by a
 * command its row does not name. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "cli/options.h"

static void *at(struct taxis_cli_args *a, size_t off) { return (char *)a + off; }

/* taxis CMD ARGS... parsed into *a (fresh defaults); its status. */
static int parse(const struct taxis_help_command *c, struct taxis_cli_args *a, int n, const char **args)
{
    char *argv[16] = { "taxis", (char *)c->name };
    for (int k = 0; k < n; k++) argv[2 + k] = (char *)args[k];
    taxis_options_free(c, a);
    memset(a, 0, sizeof *a);
    return taxis_options_parse(c, 2 + n, argv, a);
}

static const char *text_of(struct taxis_cli_args *a, size_t off)
{
    const char *s;
    memcpy(&s, at(a, off), sizeof s);
    return s;
}

static int int_of(struct taxis_cli_args *a, size_t off)
{
    int v;
    memcpy(&v, at(a, off), sizeof v);
    return v;
}

/* The number v as the command line would write it. */
static void num(char *buf, size_t n, double v, int integer)
{
    if (isinf(v)) snprintf(buf, n, "inf");
    else if (integer) snprintf(buf, n, "%.0f", v);
    else snprintf(buf, n, "%.17g", v);
}

/* The value a number row stored. */
static double number_of(const struct taxis_help_option *o, struct taxis_cli_args *a)
{
    if (o->kind == TAXIS_OPT_REAL) {
        double d;
        memcpy(&d, at(a, o->at), sizeof d);
        return d;
    }
    if (o->kind == TAXIS_OPT_LONG) {
        long l;
        memcpy(&l, at(a, o->at), sizeof l);
        return (double)l;
    }
    return int_of(a, o->at);
}

static void check_number(const struct taxis_help_command *c, const struct taxis_help_option *o,
                         struct taxis_cli_args *a)
{
    const int integer = o->kind != TAXIS_OPT_REAL;
    char v[64];
    const double ends[2] = { o->lo, o->hi };
    for (int e = 0; e < 2; e++) {
        num(v, sizeof v, ends[e], integer);
        CHECKF(parse(c, a, 2, (const char *[]){ o->flag, v }) == 0 && number_of(o, a) == ends[e],
               "%s %s %s: not taken", c->name, o->flag, v);
    }
    num(v, sizeof v, o->lo - 1, integer);
    CHECKF(parse(c, a, 2, (const char *[]){ o->flag, v }) == 2, "%s %s %s: taken", c->name, o->flag, v);
    if (!isinf(o->hi)) {
        num(v, sizeof v, o->hi + 1, integer);
        CHECKF(parse(c, a, 2, (const char *[]){ o->flag, v }) == 2, "%s %s %s: taken", c->name, o->flag, v);
    }
    if (integer) {
        snprintf(v, sizeof v, "%.17g", o->lo + 0.5);
        CHECKF(parse(c, a, 2, (const char *[]){ o->flag, v }) == 2, "%s %s %s: taken", c->name, o->flag, v);
    }
    CHECKF(parse(c, a, 2, (const char *[]){ o->flag, "x" }) == 2, "%s %s x: taken", c->name, o->flag);
}

static void check_list(const struct taxis_help_command *c, const struct taxis_help_option *o,
                       struct taxis_cli_args *a)
{
    const char *const *list;
    int n;
    if (o->flag[0] == '-') {
        char eq[64];
        snprintf(eq, sizeof eq, "%s=z", o->flag);
        CHECK(parse(c, a, 5, (const char *[]){ o->flag, "x", o->flag, "y", eq }) == 0);
        memcpy(&list, at(a, o->at), sizeof list);
        memcpy(&n, at(a, o->count_at), sizeof n);
        CHECKF(n == 3 && !strcmp(list[0], "x") && !strcmp(list[1], "y") && !strcmp(list[2], "z"),
               "%s %s: %d entries", c->name, o->flag, n);
        return;
    }
    /* an operand list: after the single operands before it, as many as
     * its row takes, one more refused */
    const char *words[8];
    int w = 0;
    for (const struct taxis_help_option *p = taxis_help_next_option(c, NULL); p != o;
         p = taxis_help_next_option(c, p))
        if (p->flag[0] != '-') words[w++] = "first";
    const int most = o->hi > 0 ? (int)o->hi : 3;
    for (int k = 0; k < most; k++) words[w++] = "w";
    CHECK(parse(c, a, w, words) == 0);
    memcpy(&n, at(a, o->count_at), sizeof n);
    CHECKF(n == most, "%s %s: %d operands, expected %d", c->name, o->flag, n, most);
    if (o->hi > 0) {
        words[w++] = "one-more";
        CHECKF(parse(c, a, w, words) == 2, "%s %s: more operands than its row takes", c->name, o->flag);
    }
}

/* The size of the field a row of that kind stores into. */
static size_t kind_size(enum taxis_option_kind k)
{
    switch (k) {
    case TAXIS_OPT_HELP: return 0;
    case TAXIS_OPT_TEXT:
    case TAXIS_OPT_LIST: return sizeof(const char *);
    case TAXIS_OPT_LONG: return sizeof(long);
    case TAXIS_OPT_REAL: return sizeof(double);
    default: return sizeof(int);
    }
}

static void check_row(const struct taxis_help_command *c, const struct taxis_help_option *o,
                      struct taxis_cli_args *a)
{
    CHECKF(o->size == kind_size(o->kind), "%s %s: a field of %zu bytes for a value of %zu", c->name, o->flag,
           o->size, kind_size(o->kind));
    if (o->size != kind_size(o->kind)) return; /* storing it would overrun the field */
    switch (o->kind) {
    case TAXIS_OPT_HELP: {
        char *argv[] = { "taxis", (char *)c->name, "x", (char *)o->flag, NULL };
        CHECK(taxis_options_want_help(c, 4, argv));
        break;
    }
    case TAXIS_OPT_FLAG:
        CHECKF(parse(c, a, 1, (const char *[]){ o->flag }) == 0 && int_of(a, o->at) == 1, "%s %s", c->name,
               o->flag);
        if (o->alias)
            CHECKF(parse(c, a, 1, (const char *[]){ o->alias }) == 0 && int_of(a, o->at) == 1, "%s %s",
                   c->name, o->alias);
        break;
    case TAXIS_OPT_TEXT:
        if (o->flag[0] == '-') {
            CHECKF(parse(c, a, 2, (const char *[]){ o->flag, "v" }) == 0 && text_of(a, o->at) &&
                       !strcmp(text_of(a, o->at), "v"),
                   "%s %s v", c->name, o->flag);
            CHECKF(parse(c, a, 1, (const char *[]){ o->flag }) == 2, "%s %s without its argument: taken",
                   c->name, o->flag);
        } else if (o == taxis_help_next_option(c, NULL)) { /* the first operand */
            CHECKF(parse(c, a, 1, (const char *[]){ "word" }) == 0 && text_of(a, o->at) &&
                       !strcmp(text_of(a, o->at), "word"),
                   "%s: its operand %s", c->name, o->flag);
        }
        break;
    case TAXIS_OPT_LIST: check_list(c, o, a); break;
    default: check_number(c, o, a); break;
    }
}

int main(void)
{
    /* the refusals print their messages (the point of cli_errors and the
     * harden tests); a failure here says which row, after them */
    struct taxis_cli_args a = { 0 };
    int rows = 0;
    for (const struct taxis_help_command *c = taxis_help_commands; c->name; c++) {
        for (const struct taxis_help_option *o = taxis_help_next_option(c, NULL); o;
             o = taxis_help_next_option(c, o)) {
            check_row(c, o, &a);
            rows++;
        }
        /* an option of another command is a bad argument here */
        for (const struct taxis_help_option *o = taxis_help_options; o->flag; o++)
            if (o->flag[0] == '-' && !(o->commands & c->bit)) {
                int named = 0;
                for (const struct taxis_help_option *p = taxis_help_next_option(c, NULL); p;
                     p = taxis_help_next_option(c, p))
                    named |= !strcmp(p->flag, o->flag);
                if (!named)
                    CHECKF(parse(c, &a, 2, (const char *[]){ o->flag, "1" }) == 2, "%s takes %s", c->name,
                           o->flag);
            }
        taxis_options_free(c, &a);
        memset(&a, 0, sizeof a);
    }
    if (check_failures) {
        fprintf(stdout, "test_options: %d failed\n", check_failures);
        return 1;
    }
    printf("test_options: %d rows ok\n", rows);
    return 0;
}
