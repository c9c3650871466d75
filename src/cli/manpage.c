/* manpage: writes taxis.1, the manual page, from the help table of help.c
 * (the texts of `taxis --help` and `taxis COMMAND --help`), so that the two
 * cannot drift apart. Built and run at build time:
 *   taxis_manpage VERSION OUT
 * (written as OUT.tmp, renamed when complete) */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "help.h"

/* text in roff: '-' as \-, '\' as \e, a line never starting with '.' or '''
 * (the texts have no line breaks but paragraph breaks, "\n\n" -> .PP) */
static void roff(const char *text)
{
    int bol = 1;
    for (const char *p = text; *p; p++) {
        if (*p == '\n') {
            while (p[1] == '\n') p++;
            fputs("\n.PP\n", stdout);
            bol = 1;
            continue;
        }
        if (bol && (*p == '.' || *p == '\'')) fputs("\\&", stdout);
        bol = 0;
        if (*p == '-') fputs("\\-", stdout);
        else if (*p == '\\') fputs("\\e", stdout);
        else putchar(*p);
    }
    putchar('\n');
}

/* a word for a macro's quoted argument: '-' as \-, '"' dropped */
static void word(const char *w)
{
    for (const char *p = w; *p; p++) {
        if (*p == '-') fputs("\\-", stdout);
        else if (*p == '\\') fputs("\\e", stdout);
        else if (*p != '"') putchar(*p);
    }
}

static void options(const struct taxis_help_command *c)
{
    for (const struct taxis_help_option *o = taxis_help_next_option(c, NULL); o;
         o = taxis_help_next_option(c, o)) {
        fputs(".TP\n.BI \"", stdout);
        word(o->flag);
        fputs(o->arg ? " \" \"" : "\"", stdout);
        if (o->arg) {
            word(o->arg);
            putchar('"');
        }
        putchar('\n');
        roff(o->text);
    }
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: taxis_manpage VERSION OUT\n");
        return 2;
    }
    const char *version = argv[1];
    char tmp[4096];
    snprintf(tmp, sizeof tmp, "%s.tmp", argv[2]);
    if (!freopen(tmp, "w", stdout)) {
        perror(tmp);
        return 1;
    }
    printf(".TH TAXIS 1 \"\" \"taxis %s\" \"User Commands\"\n", version);
    fputs(".SH NAME\ntaxis \\- simulate and render taxis-based aggregation of agent-particles\n", stdout);
    fputs(".SH SYNOPSIS\n", stdout);
    for (const struct taxis_help_command *c = taxis_help_commands; c->name; c++) {
        printf(".B taxis %s\n", c->name);
        roff(c->synopsis);
        fputs(".br\n", stdout);
    }
    fputs(".B taxis\n.I COMMAND\n.B \\-\\-help\n.br\n.B taxis \\-\\-help\n.br\n.B taxis \\-\\-version\n",
          stdout);
    fputs(".SH DESCRIPTION\n", stdout);
    roff(taxis_help_about);
    fputs(".SH COMMANDS\n", stdout);
    for (const struct taxis_help_command *c = taxis_help_commands; c->name; c++) {
        printf(".SS taxis %s\n", c->name);
        roff(c->description);
        options(c);
        if (c->exit_status) {
            fputs(".PP\nExit status: ", stdout);
            roff(c->exit_status);
        }
    }
    fputs(".SH EXIT STATUS\n", stdout);
    roff(taxis_help_exit_status);
    fputs(".SH ENVIRONMENT\n", stdout);
    roff(taxis_help_environment);
    fputs(".SH FILES\n", stdout);
    roff(taxis_help_files);
    fputs(".SH SEE ALSO\n.BR ffmpeg (1),\n.BR pkg-config (1)\n", stdout);
    if (fflush(stdout) != 0 || ferror(stdout) || rename(tmp, argv[2]) != 0) {
        perror(argv[2]);
        remove(tmp);
        return 1;
    }
    return 0;
}
