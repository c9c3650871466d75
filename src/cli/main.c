/* main: the taxis command line (README, docs/). Only this file decides the
 * exit status. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/waitpolicy.h"
#include "media/figure.h"
#include "run.h"
#include "sweep.h"
#include "taxis/image.h"
#include "core/util.h"

#ifndef TAXIS_VERSION
#define TAXIS_VERSION "0"
#endif

static void usage(FILE *f)
{
    fprintf(f,
            "usage: taxis run SCENE [--out DIR] [--force] [--set KEY=VALUE]... [--threads N]\n"
            "                 [--quiet] [--reference DIR] [--timing]\n"
            "       taxis run --resume DIR [--set time.steps=N] [--threads N] [--quiet]\n"
            "       taxis info SCENE [--set KEY=VALUE]...\n"
            "       taxis sweep SWEEP.yaml [--out DIR] [--jobs N] [--set KEY=VALUE]... [--quiet]\n"
            "                   [--task I | --collect | --slurm]   (taxis sweep --help)\n"
            "       taxis figure OUT.png RUNDIR... [--caption TEXT] [--columns N] [--font TTF]\n"
            "       taxis diff A.png B.png [--out DIFF.png] [--min-psnr DB] [--min-ssim S]\n"
            "                 [--pixel-threshold N] [--max-fraction F]\n"
            "       taxis --help | --version\n"
            "\n"
            "Simulates the agent-particle taxis aggregation model of Dembele & Cambier (2012)\n"
            "and renders it headless into PNG frames and an H.264 movie.\n"
            "Exit status: 0 success, 1 run failure, 2 bad command line or scene, 130 interrupted.\n");
}

static int parse_double(const char *s, double *v)
{
    char *end;
    *v = strtod(s, &end);
    return end != s && !*end;
}

/* A tolerance value: a number in [lo, hi] (NaN never is); integer: whole. */
static int parse_tolerance(const char *opt, const char *s, double lo, double hi, int integer,
                           double *v)
{
    if (parse_double(s, v) && *v >= lo && *v <= hi && (!integer || *v == floor(*v))) return 1;
    fprintf(stderr, "taxis diff: %s: expected %s in [%g, %g], got '%s'\n", opt,
            integer ? "an integer" : "a number", lo, hi, s);
    return 0;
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
        double v;
        const char *next = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--out") && next) out = argv[++i];
        /* a PSNR of identical images is infinite: inf is a valid bound */
        else if (!strcmp(a, "--min-psnr") && next) {
            if (!parse_tolerance(a, next, 0, INFINITY, 0, &v)) return 2;
            tol.min_psnr = v; i++;
        } else if (!strcmp(a, "--min-ssim") && next) {
            if (!parse_tolerance(a, next, -1, 1, 0, &v)) return 2;
            tol.min_ssim = v; i++;
        } else if (!strcmp(a, "--pixel-threshold") && next) {
            if (!parse_tolerance(a, next, 0, 255, 1, &v)) return 2;
            tol.pixel_threshold = (int)v; i++;
        } else if (!strcmp(a, "--max-fraction") && next) {
            if (!parse_tolerance(a, next, 0, 1, 0, &v)) return 2;
            tol.max_fraction = v; i++;
        }
        else if (a[0] != '-' && nfiles < 2) files[nfiles++] = a;
        else {
            fprintf(stderr, "taxis diff: bad argument '%s'\n", a);
            return 2;
        }
    }
    if (nfiles != 2) {
        fprintf(stderr, "taxis diff: needs two PNG files\n");
        return 2;
    }
    char err[1024];
    struct taxis_image a = { 0 }, b = { 0 };
    if (taxis_png_read(files[0], &a, err, sizeof err) || taxis_png_read(files[1], &b, err, sizeof err)) {
        fprintf(stderr, "taxis diff: %s\n", err);
        taxis_image_free(&a);
        taxis_image_free(&b);
        return 2;
    }
    if (a.width != b.width || a.height != b.height) {
        fprintf(stderr, "taxis diff: sizes differ: %s is %dx%d, %s is %dx%d\n", files[0], a.width,
                a.height, files[1], b.width, b.height);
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

/* taxis figure OUT.png RUNDIR...: one montage from the panels that runs
 * with figure.steps saved in RUNDIR/panels, one block of rows per run. */
static int cmd_figure(int argc, char **argv)
{
    const char *out = NULL, *caption = NULL, *font = NULL;
    const char **runs = calloc((size_t)argc, sizeof *runs);
    int nruns = 0, columns = 0;
    if (!runs) return 1;
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i];
        double v;
        if (!strcmp(a, "--caption") && i + 1 < argc) caption = argv[++i];
        else if (!strcmp(a, "--font") && i + 1 < argc) font = argv[++i];
        else if (!strcmp(a, "--columns") && i + 1 < argc && parse_double(argv[i + 1], &v) &&
                 v >= 0 && v <= 64 && v == floor(v)) { columns = (int)v; i++; }
        else if (a[0] != '-' && !out) out = a;
        else if (a[0] != '-') runs[nruns++] = a;
        else {
            fprintf(stderr, "taxis figure: bad argument '%s'\n", a);
            free(runs);
            return 2;
        }
    }
    if (!out || nruns == 0) {
        fprintf(stderr, "taxis figure: needs OUT.png and at least one run directory\n");
        free(runs);
        return 2;
    }
    char err[2048];
    int rc = taxis_figure_compose(out, runs, nruns, caption, columns, font, err, sizeof err);
    if (rc) fprintf(stderr, "taxis figure: %s\n", err);
    free(runs);
    return rc ? 1 : 0;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return 2;
    }
    const char *cmd = argv[1];
    if (!strcmp(cmd, "--help") || !strcmp(cmd, "-h") || !strcmp(cmd, "help")) {
        usage(stdout);
        return 0;
    }
    if (!strcmp(cmd, "--version")) {
        printf("taxis %s\n", TAXIS_VERSION);
        return 0;
    }
    if (!strcmp(cmd, "diff")) return cmd_diff(argc, argv);
    if (!strcmp(cmd, "figure")) return cmd_figure(argc, argv);
    if (!strcmp(cmd, "sweep")) return taxis_sweep_command(argc, argv);
    if (strcmp(cmd, "run") && strcmp(cmd, "info")) {
        fprintf(stderr, "taxis: unknown command '%s'\n", cmd);
        usage(stderr);
        return 2;
    }
    struct taxis_run_args a = { 0 };
    const char **sets = calloc((size_t)argc, sizeof *sets);
    if (!sets) return 1;
    a.sets = sets;
    for (int i = 2; i < argc; i++) {
        const char *s = argv[i];
        if (!strcmp(s, "--set") && i + 1 < argc) sets[a.nsets++] = argv[++i];
        else if (!strncmp(s, "--set=", 6)) sets[a.nsets++] = s + 6;
        else if (!strcmp(s, "--out") && i + 1 < argc) a.out = argv[++i];
        else if (!strcmp(s, "--reference") && i + 1 < argc) a.reference = argv[++i];
        else if (!strcmp(s, "--resume") && i + 1 < argc && !strcmp(cmd, "run")) a.resume = argv[++i];
        else if (!strcmp(s, "--force") && !strcmp(cmd, "run")) a.force = 1;
        else if (!strcmp(s, "--threads") && i + 1 < argc) {
            char *end;
            long t = strtol(argv[++i], &end, 10);
            if (*end || t < 1 || t > 1024) {
                fprintf(stderr, "taxis: --threads: expected a positive integer, got '%s'\n", argv[i]);
                free(sets);
                return 2;
            }
            a.threads = (int)t;
        } else if (!strcmp(s, "--quiet") || !strcmp(s, "-q")) a.quiet = 1;
        else if (!strcmp(s, "--timing")) a.timing = 1;
        else if (s[0] != '-' && !a.scene) a.scene = s;
        else {
            fprintf(stderr, "taxis %s: bad argument '%s'\n", cmd, s);
            usage(stderr);
            free(sets);
            return 2;
        }
    }
    if (a.resume && (a.scene || a.out || a.force || a.reference)) {
        fprintf(stderr, "taxis run: --resume DIR takes no scene, --out, --force or --reference "
                "(the scene is DIR/scene.resolved.yaml)\n");
        free(sets);
        return 2;
    }
    if (!a.scene && !a.resume) {
        fprintf(stderr, "taxis %s: no scene file given\n", cmd);
        free(sets);
        return 2;
    }
    int rc = !strcmp(cmd, "run") ? taxis_run(&a) : taxis_info(&a);
    free(sets);
    return rc;
}
