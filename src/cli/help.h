/* help: the command line in one table. Each option is one row of
 * taxis_help_options: its name, its argument, the commands that take it,
 * where its value is stored and its doc. `taxis --help`, `taxis COMMAND
 * --help`, the man page (taxis_manpage, at build time) and the parsing of
 * the arguments (options.c) all read that row, so they cannot drift
 * apart: a new option is one more row. */
#ifndef TAXIS_CLI_HELP_H
#define TAXIS_CLI_HELP_H

#include <stddef.h>
#include <stdio.h>

#include "media/image.h"
#include "run/run.h"
#include "sweep/sweep.h"

/* The commands, one bit each: an option row's `commands`. */
enum taxis_command_bit {
    TAXIS_CMD_RUN = 1u << 0,
    TAXIS_CMD_INFO = 1u << 1,
    TAXIS_CMD_DIFF = 1u << 2,
    TAXIS_CMD_FIGURE = 1u << 3,
    TAXIS_CMD_SWEEP = 1u << 4,
    TAXIS_CMD_ALL = (1u << 5) - 1,
};

/* What an option takes and how it is stored at `at`. An operand (a row
 * whose flag does not start with '-') is TEXT or LIST: each word that is
 * not an option goes to the first operand row with room. */
enum taxis_option_kind {
    TAXIS_OPT_HELP,  /* print the command's help and exit 0 */
    TAXIS_OPT_FLAG,  /* no argument: int, set to 1 */
    TAXIS_OPT_TEXT,  /* const char *, the argument as given */
    TAXIS_OPT_LIST,  /* const char *const * with its int count at count_at, each use appends
                      * (also --flag=VALUE); at most hi entries when hi > 0 */
    TAXIS_OPT_INT,   /* int, a decimal integer in [lo, hi] */
    TAXIS_OPT_LONG,  /* long, a decimal integer in [lo, hi] */
    TAXIS_OPT_REAL,  /* double, a number in [lo, hi] (not NaN) */
    TAXIS_OPT_WHOLE, /* int, a number in [lo, hi] that is an integer ("16", "16.0") */
};

/* Where every command's options are stored: the field an option row's
 * `at` is the offset of. */
struct taxis_cli_args {
    struct taxis_run_args run;       /* run, info */
    struct taxis_diff_tolerance tol; /* run (with --reference), diff */
    struct taxis_sweep_args sweep;
    const char *const *diff_files; /* diff A B */
    int ndiff_files;
    const char *diff_out;
    const char *figure_out;
    const char *const *figure_runs;
    int nfigure_runs;
    const char *caption, *labels, *font;
    int columns;
    double dpi;
    unsigned char given[64]; /* given[k]: row k of taxis_help_options was given */
};

struct taxis_help_option {
    unsigned commands; /* the commands that take it: TAXIS_CMD_ bits */
    const char *flag;  /* "--out", or "SCENE" for an operand */
    const char *alias; /* "-q", or NULL */
    const char *arg;   /* its argument ("DIR"), or NULL */
    enum taxis_option_kind kind;
    size_t at, size;  /* the value: offsetof(struct taxis_cli_args, ...), the field's size */
    size_t count_at;  /* a LIST's count: offsetof(struct taxis_cli_args, ...) */
    double lo, hi;    /* the range of a number, a LIST's most entries */
    const char *text; /* what it does: one paragraph, no line breaks */
};

struct taxis_help_command {
    const char *name;        /* "run" */
    unsigned bit;            /* its TAXIS_CMD_ bit */
    const char *synopsis;    /* what follows the name on the usage line */
    const char *summary;     /* one line */
    const char *description; /* paragraphs separated by "\n\n", lines unbroken */
    const char *exit_status; /* its own exit statuses; NULL: taxis_help_exit_status */
    /* A bad value of a number option: "PREFIX: --flag: expected ..., got
     * 'V'" (a REAL or WHOLE one then also "bad or missing value of", and
     * its value missing is one); NULL: it is a bad argument like any. */
    const char *value_prefix;
    const char *error_usage; /* printed on stderr after a bad command line, or NULL */
};

/* Every option, ended by a row whose flag is NULL. A command's options
 * are printed in this order. */
extern const struct taxis_help_option taxis_help_options[];

/* Every command, in the order of the usage text, ended by a NULL name. */
extern const struct taxis_help_command taxis_help_commands[];

/* What taxis is, the exit status, the environment and the files: one
 * paragraph each, for --help and the man page. */
extern const char taxis_help_about[];
extern const char taxis_help_exit_status[];
extern const char taxis_help_environment[];
extern const char taxis_help_files[];

/* The command named `name`, or NULL. */
const struct taxis_help_command *taxis_help_find(const char *name);

/* The first of c's options after o (o NULL: the first), or NULL. */
const struct taxis_help_option *taxis_help_next_option(const struct taxis_help_command *c,
                                                       const struct taxis_help_option *o);

/* `taxis --help`: the usage lines of every command, then the about,
 * exit status and "taxis COMMAND --help" pointer. */
void taxis_help_print_usage(FILE *f);
/* `taxis COMMAND --help`: usage, description and a table of the options,
 * wrapped to 79 columns. */
void taxis_help_print_command(FILE *f, const struct taxis_help_command *c);

#endif
