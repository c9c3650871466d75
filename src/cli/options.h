/* options: the arguments of a command parsed by the rows of the help
 * table (help.h), so that what --help says an option takes is what the
 * command takes. */
#ifndef TAXIS_CLI_OPTIONS_H
#define TAXIS_CLI_OPTIONS_H

#include "help.h"

/* The bad argument arg of command c on stderr ("taxis CMD: WHAT 'ARG'",
 * and the pointer to its --help unless c has an error_usage). 2. */
int taxis_options_bad(const struct taxis_help_command *c, const char *what, const char *arg);

/* Whether argv[2..] asks for c's help (--help or -h anywhere). */
int taxis_options_want_help(const struct taxis_help_command *c, int argc, char **argv);

/* Store argv[2..] by c's option rows into a, which holds the defaults.
 * 0; 2 a bad command line, said on stderr (the first bad argument); 1 out
 * of memory. Free a's lists with taxis_options_free in every case. */
int taxis_options_parse(const struct taxis_help_command *c, int argc, char **argv, struct taxis_cli_args *a);

/* Whether an option of c stored within [at, at + size) of a was given
 * (e.g. any of the tolerance's fields). */
int taxis_options_given(const struct taxis_help_command *c, const struct taxis_cli_args *a, size_t at,
                        size_t size);

void taxis_options_free(const struct taxis_help_command *c, struct taxis_cli_args *a);

#endif
