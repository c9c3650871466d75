/* main: the taxis command line (README, `taxis COMMAND --help`). Parses the
 * arguments of each command; only this file decides the exit status. The
 * help texts are the table of help.c. */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "model/safefile.h"
#include "model/util.h"
#include "model/waitpolicy.h"
#include "help.h"
#include "figure/figure.h"
#include "figure/figdraw.h"
#include "run/reference.h"
#include "run/run.h"
#include "sweep/sweep.h"
#include "media/image.h"
#include "render/text.h"
#include "model/scene_internal.h"
#include "run/version.h"

/* a bad argument: the message, the pointer to the help, status 2 */
static int bad(const char *cmd, const char *what, const char *arg)
{
    fprintf(stderr, "taxis %s: %s '%s' (taxis %s --help lists the options)\n", cmd, what, arg, cmd);
    return 2;
}

static int parse_double(const char *s, double *v)
{
    char *end;
    *v = strtod(s, &end);
    return end != s && !*end && *v == *v; /* (not NaN) */
}

/* The most threads --threads takes. */
#define TAXIS_THREADS_MAX 1024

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

/* One of diff's tolerance flags at argv[*i] (with its value): 1 taken,
 * 0 not one of them, -1 taken but its value is missing or out of range. */
static int tolerance_flag(int argc, char **argv, int *i, struct taxis_diff_tolerance *t)
{
    static const struct {
        const char *flag;
        double lo, hi;
        int integer;
    } flags[] = {
        { "--min-psnr", 0, INFINITY, 0 }, /* identical images: an infinite PSNR */
        { "--min-ssim", -1, 1, 0 },
        { "--pixel-threshold", 0, 255, 1 },
        { "--max-fraction", 0, 1, 0 },
    };
    const char *a = argv[*i];
    int k = 0;
    while (k < 4 && strcmp(a, flags[k].flag)) k++;
    if (k == 4) return 0;
    double v;
    if (*i + 1 >= argc || !parse_double(argv[*i + 1], &v) || v < flags[k].lo || v > flags[k].hi ||
        (flags[k].integer && v != floor(v))) {
        fprintf(stderr, "taxis: %s: expected %s in [%g, %g], got '%s'\n", a,
                flags[k].integer ? "an integer" : "a number", flags[k].lo, flags[k].hi,
                *i + 1 < argc ? argv[*i + 1] : "");
        return -1;
    }
    (*i)++;
    if (k == 0) t->min_psnr = v;
    else if (k == 1) t->min_ssim = v;
    else if (k == 2) t->pixel_threshold = (int)v;
    else t->max_fraction = v;
    return 1;
}

static int cmd_diff(int argc, char **argv)
{
    const char *files[2] = { NULL, NULL };
    const char *out = NULL;
    int nfiles = 0;
    struct taxis_diff_tolerance tol;
    taxis_diff_tolerance_defaults(&tol);
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i];
        int t = tolerance_flag(argc, argv, &i, &tol);
        if (t < 0) return bad("diff", "bad or missing value of", a);
        if (t > 0) continue;
        if (!strcmp(a, "--out") && i + 1 < argc) out = argv[++i];
        else if (a[0] != '-' && nfiles < 2) files[nfiles++] = a;
        else return bad("diff", "bad argument", a);
    }
    if (nfiles != 2) {
        fprintf(stderr, "taxis diff: needs two PNG files or two folders (taxis diff --help)\n");
        return 2;
    }
    if (path_option("the first image", files[0]) || path_option("the second image", files[1]) ||
        path_option("--out", out))
        return 2;
    struct stat st;
    if (stat(files[0], &st) == 0 && S_ISDIR(st.st_mode))
        return taxis_frames_diff(files[0], files[1], &tol, out, stdout);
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
static int cmd_figure(int argc, char **argv)
{
    const char *out = NULL, *caption = NULL, *font = NULL, *labels = NULL;
    const char **runs = calloc((size_t)argc, sizeof *runs);
    int nruns = 0, columns = 0;
    double dpi = 0.0;
    if (!runs) return 1;
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i];
        double v;
        if (!strcmp(a, "--caption") && i + 1 < argc) caption = argv[++i];
        else if (!strcmp(a, "--font") && i + 1 < argc) font = argv[++i];
        else if (!strcmp(a, "--labels") && i + 1 < argc) labels = argv[++i];
        else if (!strcmp(a, "--columns") && i + 1 < argc && parse_double(argv[i + 1], &v) && v >= 0 &&
                 v <= 64 && v == floor(v)) {
            columns = (int)v;
            i++;
        } else if (!strcmp(a, "--dpi") && i + 1 < argc && parse_double(argv[i + 1], &v) && v >= 1 &&
                   v <= 4800) {
            dpi = v;
            i++;
        } else if (a[0] != '-' && !out) out = a;
        else if (a[0] != '-') runs[nruns++] = a;
        else {
            free(runs);
            return bad("figure", "bad argument", a);
        }
    }
    if (!out || nruns == 0) {
        fprintf(stderr, "taxis figure: needs OUT.png (or .pdf, .svg) and at least one run directory\n");
        free(runs);
        return 2;
    }
    for (int k = 0; k < nruns; k++)
        if (path_option("a run folder", runs[k])) out = NULL;
    if (!out || path_option("the figure", out) || path_option("--font", font)) {
        free(runs);
        return 2;
    }
    for (int k = 0; k < nruns; k++)
        if (read_option("figure", "a run folder", runs[k], TAXIS_READ_DIR)) out = NULL;
    if (!out || read_option("figure", "--font", font, TAXIS_READ_FILE) || not_a_font("figure", font)) {
        free(runs);
        return 2;
    }
    if (taxis_figfmt_of(out) < 0) { /* after the path's own checks: an empty or root path says so */
        fprintf(stderr, "taxis figure: %s: the figure's name must end in .png, .pdf or .svg\n", out);
        free(runs);
        return 2;
    }
    char err[TAXIS_MSG_MAX];
    int rc = taxis_figure_compose(out, runs, nruns, caption, labels, columns, font, dpi, err, sizeof err);
    if (rc) fprintf(stderr, "taxis figure: %s\n", err);
    free(runs);
    return rc ? 1 : 0;
}

/* taxis run and taxis info: SCENE and the options of help.c's tables. */
static int cmd_run(const char *cmd, int argc, char **argv)
{
    struct taxis_run_args a = { 0 };
    struct taxis_diff_tolerance tol;
    taxis_diff_tolerance_defaults(&tol);
    const int run = !strcmp(cmd, "run");
    const char **sets = calloc((size_t)argc, sizeof *sets);
    if (!sets) return 1;
    a.sets = sets;
    int tol_given = 0, rc = 2;
    for (int i = 2; i < argc; i++) {
        const char *s = argv[i];
        int t = run ? tolerance_flag(argc, argv, &i, &tol) : 0;
        if (t < 0) {
            rc = bad(cmd, "bad or missing value of", s);
            goto done;
        }
        if (t > 0) {
            tol_given = 1;
            continue;
        }
        if (!strcmp(s, "--set") && i + 1 < argc) sets[a.nsets++] = argv[++i];
        else if (!strncmp(s, "--set=", 6)) sets[a.nsets++] = s + 6;
        else if (run && !strcmp(s, "--out") && i + 1 < argc) a.out = argv[++i];
        else if (run && !strcmp(s, "--reference") && i + 1 < argc) a.reference = argv[++i];
        else if (run && !strcmp(s, "--update-reference")) a.update_reference = 1;
        else if (run && !strcmp(s, "--resume") && i + 1 < argc) a.resume = argv[++i];
        else if (run && !strcmp(s, "--force")) a.force = 1;
        else if (run && !strcmp(s, "--threads") && i + 1 < argc) {
            char *end;
            long n = strtol(argv[++i], &end, 10);
            if (!*argv[i] || *end || n < 1 || n > TAXIS_THREADS_MAX) {
                fprintf(stderr, "taxis: --threads: expected an integer from 1 to %d, got '%s'\n",
                        TAXIS_THREADS_MAX, argv[i]);
                goto done;
            }
            a.threads = (int)n;
        } else if (run && (!strcmp(s, "--quiet") || !strcmp(s, "-q"))) a.quiet = 1;
        else if (run && !strcmp(s, "--timing")) a.timing = 1;
        else if (s[0] != '-' && !a.scene) a.scene = s;
        else {
            rc = bad(cmd, "bad argument", s);
            goto done;
        }
    }
    if (a.resume && (a.scene || a.out || a.force || a.reference)) {
        fprintf(stderr, "taxis run: --resume DIR takes no scene, --out, --force or --reference "
                        "(the scene is DIR/scene.resolved.yaml)\n");
        goto done;
    }
    if (!a.scene && !a.resume) {
        fprintf(stderr, "taxis %s: no scene file given (taxis %s --help)\n", cmd, cmd);
        goto done;
    }
    if ((a.update_reference || tol_given) && !a.reference) {
        fprintf(stderr, "taxis run: %s needs --reference DIR\n",
                a.update_reference ? "--update-reference" : "a tolerance flag");
        goto done;
    }
    if (path_option("", a.scene) || path_option("--out", a.out) || path_option("--resume", a.resume) ||
        path_option("--reference", a.reference) || (a.out && folder_option("--out", a.out)))
        goto done;
    a.tol = &tol;
    rc = run ? taxis_run(&a) : taxis_info(&a);
done:
    free(sets);
    return rc;
}

/* COMMAND --help (or -h) anywhere among the arguments */
static int wants_help(int argc, char **argv)
{
    for (int i = 2; i < argc; i++)
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) return 1;
    return 0;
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
    if (wants_help(argc, argv)) {
        taxis_help_print_command(stdout, c);
        return 0;
    }
    if (!strcmp(cmd, "diff")) return cmd_diff(argc, argv);
    if (!strcmp(cmd, "figure")) return cmd_figure(argc, argv);
    if (!strcmp(cmd, "sweep")) return taxis_sweep_command(argc, argv);
    return cmd_run(cmd, argc, argv);
}
