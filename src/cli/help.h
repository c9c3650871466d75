/* help: the command line's help texts in one table. `taxis --help`,
 * `taxis COMMAND --help` and the man page (taxis_manpage, at build time)
 * are all printed from it, so they cannot drift apart. A new command or
 * option is one more entry here. */
#ifndef TAXIS_CLI_HELP_H
#define TAXIS_CLI_HELP_H

#include <stdio.h>

struct taxis_help_option {
    const char *flag; /* "--out", or "SCENE" for an operand */
    const char *arg;  /* its argument ("DIR"), or NULL */
    const char *text; /* what it does: one paragraph, no line breaks */
};

struct taxis_help_command {
    const char *name;                        /* "run" */
    const char *synopsis;                    /* what follows the name on the usage line */
    const char *summary;                     /* one line */
    const char *description;                 /* paragraphs separated by "\n\n", lines unbroken */
    const struct taxis_help_option *options; /* ended by an entry whose flag is NULL */
    const char *exit_status;                 /* its own exit statuses; NULL: taxis_help_exit_status */
};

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

/* `taxis --help`: the usage lines of every command, then the about,
 * exit status and "taxis COMMAND --help" pointer. */
void taxis_help_print_usage(FILE *f);
/* `taxis COMMAND --help`: usage, description and a table of the options,
 * wrapped to 79 columns. */
void taxis_help_print_command(FILE *f, const struct taxis_help_command *c);

#endif
