/* main: the taxis command line (README, `taxis COMMAND --help`). Parses the
 * arguments of each command; only this file decides the exit status. The
 * help texts are the table of help.c. */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "model/safefile.h"
#include "model/util.h"
#include "model/waitpolicy.h"
#include "help.h"
#include "options.h"
#include "figure/figure.h"
#include "figure/figdraw.h"
#include "run/reference.h"
#include "run/run.h"
#include "sweep/sweep.h"
#include "sweep/sweeptable.h"
#include "media/image.h"
#include "render/text.h"
#include "scene/scene_internal.h"
#include "run/version.h"

/* A path option given (NULL: not given) that is empty or the root folder:
 * the message, 1 (exit 2 before anything is read or written). */
static int path_option(const char *opt, const char *path)
{
    char err[1200];
    if (!path || taxis_path_check(opt[0] ? opt : "the scene file", path, err, sizeof err) == 0) return 0;
    fprintf(stderr, "taxis: %s\n", err);
    return 1;
}

/* An option that names what taxis reads (a font file, a run folder): it
 * must be one, readable, or the command stops here with exit 2, before it
 * writes anything. 1 with the message. */
static int read_option(const char *cmd, const char *opt, const char *path, enum taxis_read_kind kind)
{
    char why[4200];
    if (!path || taxis_path_readable(path, kind, why, sizeof why) == 0) return 0;
    fprintf(stderr, "taxis %s: %s: %s\n", cmd, opt, why);
    return 1;
}

/* --font FILE: a font FreeType reads, or exit 2 before anything is
 * written (not when the first label is drawn). 1 with the message. */
static int not_a_font(const char *cmd, const char *path)
{
    char why[TAXIS_MSG_MAX];
    struct taxis_font *f = path ? taxis_font_load(path, 12, why, sizeof why) : NULL;
    if (!path || f) return taxis_font_free(f), 0;
    fprintf(stderr, "taxis %s: --font: '%s' is not a font FreeType can read\n", cmd, path);
    return 1;
}

/* --out DIR: neither DIR nor a folder above it may be a file that is not a
 * folder (the run would fail once it had begun). 1 with the message. */
static int folder_option(const char *opt, const char *dir)
{
    char buf[4096];
    if ((size_t)snprintf(buf, sizeof buf, "%s", dir) >= sizeof buf) return 0; /* taxis_run says it */
    for (char *p = buf + 1;; p++) {
        const char c = *p;
        if (c != '/' && c != 0) continue;
        *p = 0;
        struct stat st;
        if (stat(buf, &st) == 0 && !S_ISDIR(st.st_mode)) {
            fprintf(stderr, "taxis: %s %s: %s is a file, not a folder\n", opt, dir, buf);
            return 1;
        }
        *p = c;
        if (!c) return 0;
    }
}

static int cmd_diff(struct taxis_cli_args *o)
{
    const char *const *files = o->diff_files;
    const char *out = o->diff_out;
    if (o->ndiff_files != 2) {
        fprintf(stderr, "taxis diff: needs two PNG files or two folders (taxis diff --help)\n");
        return 2;
    }
    if (path_option("the first image", files[0]) || path_option("the second image", files[1]) ||
        path_option("--out", out))
        return 2;
    struct stat st;
    if (stat(files[0], &st) == 0 && S_ISDIR(st.st_mode))
        return taxis_frames_diff(files[0], files[1], &o->tol, out, stdout);
    char err[1024];
    struct taxis_image a = { 0 }, b = { 0 };
    if (taxis_png_read(files[0], &a, err, sizeof err) || taxis_png_read(files[1], &b, err, sizeof err)) {
        /* no memory to read them is no verdict and no fault of the files */
        const int rc = errno == ENOMEM ? 1 : 2;
        fprintf(stderr, "taxis diff: %s\n", err);
        taxis_image_free(&a);
        taxis_image_free(&b);
        return rc;
    }
    if (a.width != b.width || a.height != b.height) {
        fprintf(stderr, "taxis diff: sizes differ: %s is %dx%d, %s is %dx%d\n", files[0], a.width, a.height,
                files[1], b.width, b.height);
        taxis_image_free(&a);
        taxis_image_free(&b);
        return 1;
    }
    unsigned char *diff = out ? taxis_malloc2((size_t)a.width * a.height, 3) : NULL;
    struct taxis_diff_result r;
    const struct taxis_diff_tolerance tol = o->tol;
    if ((out && !diff) || taxis_image_compare(&a, &b, &tol, &r, diff) != 0) {
        /* no verdict: an error, not a FAIL */
        fprintf(stderr, "taxis diff: out of memory comparing two %dx%d images\n", a.width, a.height);
        free(diff);
        taxis_image_free(&a);
        taxis_image_free(&b);
        return 1;
    }
    printf("psnr_db %.4f\nssim %.6f\nmax_channel_diff %d\ndiffering_fraction %.6f "
           "(pixels with a channel differing by more than %d)\nresult %s "
           "(tolerance: psnr >= %g dB, ssim >= %g, differing fraction <= %g)\n",
           r.psnr, r.ssim, r.max_diff, r.fraction, tol.pixel_threshold, r.pass ? "pass" : "FAIL",
           tol.min_psnr, tol.min_ssim, tol.max_fraction);
    int rc = r.pass ? 0 : 1;
    if (diff && taxis_png_write_rgb(out, diff, a.width, a.height, 6, err, sizeof err)) {
        fprintf(stderr, "taxis diff: %s\n", err);
        rc = 2;
    }
    free(diff);
    taxis_image_free(&a);
    taxis_image_free(&b);
    return rc;
}

/* taxis figure OUT.png|.pdf|.svg RUNDIR...: one montage from the panels
 * that runs with figure.steps saved in RUNDIR/panels, one block of rows per
 * run. */
static int cmd_figure(struct taxis_cli_args *o)
{
    const char *out = o->figure_out;
    const char *const *runs = o->figure_runs;
    const int nruns = o->nfigure_runs;
    if (!out || nruns == 0) {
        fprintf(stderr, "taxis figure: needs OUT.png (or .pdf, .svg) and at least one run directory\n");
        return 2;
    }
    for (int k = 0; k < nruns; k++)
        if (path_option("a run folder", runs[k])) out = NULL;
    if (!out || path_option("the figure", out) || path_option("--font", o->font)) return 2;
    for (int k = 0; k < nruns; k++)
        if (read_option("figure", "a run folder", runs[k], TAXIS_READ_DIR)) out = NULL;
    if (!out || read_option("figure", "--font", o->font, TAXIS_READ_FILE) || not_a_font("figure", o->font))
        return 2;
    if (taxis_figfmt_of(out) < 0) { /* after the path's own checks: an empty or root path says so */
        fprintf(stderr, "taxis figure: %s: the figure's name must end in .png, .pdf or .svg\n", out);
        return 2;
    }
    char err[TAXIS_MSG_MAX];
    int rc = taxis_figure_compose(out, runs, nruns, o->caption, o->labels, o->columns, o->font, o->dpi, err,
                                  sizeof err);
    if (rc) fprintf(stderr, "taxis figure: %s\n", err);
    return rc ? 1 : 0;
}

/* taxis run and taxis info: SCENE and the options of the help table. */
static int cmd_run(const struct taxis_help_command *c, struct taxis_cli_args *o)
{
    const char *cmd = c->name;
    struct taxis_run_args *a = &o->run;
    const int tol_given = taxis_options_given(c, o, offsetof(struct taxis_cli_args, tol), sizeof o->tol);
    if (a->resume && (a->scene || a->out || a->force || a->reference)) {
        fprintf(stderr, "taxis run: --resume DIR takes no scene, --out, --force or --reference "
                        "(the scene is DIR/scene.resolved.yaml)\n");
        return 2;
    }
    if (!a->scene && !a->resume) {
        fprintf(stderr, "taxis %s: no scene file given (taxis %s --help)\n", cmd, cmd);
        return 2;
    }
    if ((a->update_reference || tol_given) && !a->reference) {
        fprintf(stderr, "taxis run: %s needs --reference DIR\n",
                a->update_reference ? "--update-reference" : "a tolerance flag");
        return 2;
    }
    if (path_option("", a->scene) || path_option("--out", a->out) || path_option("--resume", a->resume) ||
        path_option("--reference", a->reference) || (a->out && folder_option("--out", a->out)))
        return 2;
    a->tol = &o->tol;
    return c->bit == TAXIS_CMD_RUN ? taxis_run(a) : taxis_info(a);
}

/* taxis sweep's command line as a whole: 0, or 2 with the message. */
static int sweep_args_check(const struct taxis_sweep_args *a)
{
    if (a->metric && !taxis_sweep_metric_known(a->metric)) {
        fprintf(stderr, "taxis sweep: --metric %s: not a column sweep.png can plot (%s)\n", a->metric,
                taxis_sweep_metric_names());
        return 2;
    }
    if (!a->file) {
        fprintf(stderr, "taxis sweep: no sweep file given\n");
        return 2;
    }
    char perr[1200];
    if (taxis_path_check("the sweep file", a->file, perr, sizeof perr) ||
        (a->out && taxis_path_check("--out", a->out, perr, sizeof perr))) {
        fprintf(stderr, "taxis sweep: %s\n", perr);
        return 2;
    }
    if ((a->collect + a->slurm + (a->task >= 0)) > 1) {
        fprintf(stderr, "taxis sweep: --task, --collect and --slurm exclude each other\n");
        return 2;
    }
    return 0;
}

/* taxis sweep: the sweep file and the options of the help table. */
static int cmd_sweep(const struct taxis_help_command *c, struct taxis_cli_args *o)
{
    if (sweep_args_check(&o->sweep)) {
        fputs(c->error_usage, stderr);
        return 2;
    }
    return taxis_sweep_main(&o->sweep);
}

/* Command c's arguments in the help table's rows, then its own checks
 * and work. */
static int command(const struct taxis_help_command *c, int argc, char **argv)
{
    struct taxis_cli_args o = { 0 };
    char exe[PATH_MAX];
    taxis_diff_tolerance_defaults(&o.tol);
    o.sweep.task = -1;
    if (c->bit == TAXIS_CMD_SWEEP) { /* the runs are started with this binary */
        const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
        if (n <= 0) {
            fprintf(stderr, "taxis sweep: cannot find the taxis binary\n");
            return 1;
        }
        exe[n] = 0;
        o.sweep.exe = exe;
    }
    int rc = taxis_options_parse(c, argc, argv, &o);
    if (rc == 2 && c->error_usage) fputs(c->error_usage, stderr);
    if (rc == 0) {
        switch (c->bit) {
        case TAXIS_CMD_DIFF: rc = cmd_diff(&o); break;
        case TAXIS_CMD_FIGURE: rc = cmd_figure(&o); break;
        case TAXIS_CMD_SWEEP: rc = cmd_sweep(c, &o); break;
        default: rc = cmd_run(c, &o); break;
        }
    }
    taxis_options_free(c, &o);
    return rc;
}

int main(int argc, char **argv)
{
    /* a run's OpenMP threads must sleep when idle: run again with the
     * variables libgomp reads (model/waitpolicy.h); others pass them on */
    taxis_wait_policy(argv, argc >= 2 && !strcmp(argv[1], "run"));
    if (argc >= 2 && !strcmp(argv[1], "run")) {
        taxis_run_catch_signals(); /* no window before the run's own */
        /* a sweep starts its runs with SIGINT and SIGTERM blocked (sweep.c,
         * run_start): one that came since waits for these handlers */
        sigset_t stop;
        sigemptyset(&stop);
        sigaddset(&stop, SIGINT);
        sigaddset(&stop, SIGTERM);
        sigprocmask(SIG_UNBLOCK, &stop, NULL);
    }
    if (argc < 2) {
        taxis_help_print_usage(stderr);
        return 2;
    }
    const char *cmd = argv[1];
    if (!strcmp(cmd, "--help") || !strcmp(cmd, "-h") || !strcmp(cmd, "help")) {
        const struct taxis_help_command *c = argc > 2 ? taxis_help_find(argv[2]) : NULL;
        if (c) taxis_help_print_command(stdout, c);
        else taxis_help_print_usage(stdout);
        return 0;
    }
    if (!strcmp(cmd, "--version")) return taxis_version_print(stdout);
    if (!strcmp(cmd, "--list-keys")) { /* for the shell completion */
        for (int i = 0; i < taxis_scene_key_count(); i++) puts(taxis_scene_key_name(i));
        return 0;
    }
    const struct taxis_help_command *c = taxis_help_find(cmd);
    if (!c) {
        fprintf(stderr, "taxis: unknown command '%s'\n", cmd);
        taxis_help_print_usage(stderr);
        return 2;
    }
    if (taxis_options_want_help(c, argc, argv)) {
        taxis_help_print_command(stdout, c);
        return 0;
    }
    return command(c, argc, argv);
}
