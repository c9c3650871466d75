/* help: the help texts of the command line (see help.h). */
#include "help.h"

#include <math.h>
#include <string.h>

/* where a row's value is stored: its offset and size (test_options checks
 * the size is its kind's) */
#define AT(field) offsetof(struct taxis_cli_args, field), sizeof(((struct taxis_cli_args *)0)->field)
#define OFF(field) offsetof(struct taxis_cli_args, field)
#define RUN TAXIS_CMD_RUN
#define INFO TAXIS_CMD_INFO
#define DIFF TAXIS_CMD_DIFF
#define FIGURE TAXIS_CMD_FIGURE
#define SWEEP TAXIS_CMD_SWEEP

/* The rows of one command stay together, in the order its help prints
 * them; a row several commands share sits where each of them wants it. */
const struct taxis_help_option taxis_help_options[] = {
    { RUN, "SCENE", NULL, NULL, TAXIS_OPT_TEXT, AT(run.scene), 0, 0, 0,
      "The scene: a YAML file of sections (domain, agents, signal, detection, time, "
      "render, video, output, figure); every key is optional (docs/SCENE.md)." },
    { RUN, "--out", NULL, "DIR", TAXIS_OPT_TEXT, AT(run.out), 0, 0, 0,
      "Write the run into DIR (default out/NAME, NAME the scene's name). A DIR "
      "that already holds a run's files is refused (exit 2) unless --force." },
    { RUN, "--force", NULL, NULL, TAXIS_OPT_FLAG, AT(run.force), 0, 0, 0,
      "First remove every file an earlier run wrote into DIR, so that no file of "
      "it is left mixed with the new ones." },
    { RUN, "--resume", NULL, "DIR", TAXIS_OPT_TEXT, AT(run.resume), 0, 0, 0,
      "Go on with the run in DIR from its checkpoint (the scene is "
      "DIR/scene.resolved.yaml; no SCENE, --out, --force or --reference): "
      "frames, dumps, series and movie end as if the run had never stopped. "
      "With --set time.steps=N (larger) a finished run is extended." },
    { RUN, "--set", NULL, "KEY=VALUE", TAXIS_OPT_LIST, AT(run.sets), OFF(run.nsets), 0, 0,
      "Override one scene key after the file is read, validated like the "
      "file; repeatable, later ones win. Lists are comma-separated: "
      "--set render.layers=particles,links." },
    { RUN, "--threads", NULL, "N", TAXIS_OPT_INT, AT(run.threads), 0, 1, 1024,
      "Threads for the simulation and the renderer (default: OMP_NUM_THREADS, else the CPUs "
      "the process may use: its affinity and cgroup quota). Each step uses one thread when "
      "that is measured to be faster (a busy machine, few agents). The results are the same "
      "bits for any N." },
    { RUN, "--quiet", "-q", NULL, TAXIS_OPT_FLAG, AT(run.quiet), 0, 0, 0,
      "Print nothing but errors (also -q). Otherwise a progress bar on a "
      "terminal, one summary line when not." },
    { RUN, "--reference", NULL, "DIR", TAXIS_OPT_TEXT, AT(run.reference), 0, 0, 0,
      "Compare every frame with the PNG of the same name in DIR (a folder "
      "of frames, or a run folder: its frames/). DIR is checked before the "
      "run: missing or without frames, exit 2 and nothing is run. A "
      "reference frame that the run does not produce is a failure "
      "(missing). Each failing frame gets frames/NNNNNN.diff.png; a summary "
      "names the worst frame; exit 1 on any failure." },
    { RUN, "--timing", NULL, NULL, TAXIS_OPT_FLAG, AT(run.timing), 0, 0, 0,
      "At the end, print each stage's milliseconds a frame (simulate, draw, "
      "PNG, encode) on stderr." },
    { DIFF, "A B", NULL, NULL, TAXIS_OPT_LIST, AT(diff_files), OFF(ndiff_files), 0, 2,
      "Two PNG files, or two folders: every NNNNNN.png of A is compared with the "
      "one of the same name in B (a run folder stands for its frames/); a frame "
      "present on one side only is a failure (missing)." },
    { DIFF, "--out", NULL, "PATH", TAXIS_OPT_TEXT, AT(diff_out), 0, 0, 0,
      "Two files: write a diff image to PATH (A in grey, the differences in red, "
      "amplified). Two folders: write NNNNNN.diff.png of each failing frame into "
      "the folder PATH." },
    /* the tolerance of a comparison: identical images have an infinite PSNR */
    { RUN | DIFF, "--min-psnr", NULL, "DB", TAXIS_OPT_REAL, AT(tol.min_psnr), 0, 0, INFINITY,
      "A frame passes with a PSNR of at least DB decibels over all channels "
      "(default 40)." },
    { RUN | DIFF, "--min-ssim", NULL, "S", TAXIS_OPT_REAL, AT(tol.min_ssim), 0, -1, 1,
      "... and an SSIM of at least S, the mean over 8x8 windows of the BT.709 "
      "luminance (default 0.99)." },
    { RUN | DIFF, "--pixel-threshold", NULL, "N", TAXIS_OPT_WHOLE, AT(tol.pixel_threshold), 0, 0, 255,
      "A pixel differs when one of its channels differs by more than N "
      "levels (default 16)." },
    { RUN | DIFF, "--max-fraction", NULL, "F", TAXIS_OPT_REAL, AT(tol.max_fraction), 0, 0, 1,
      "... and a frame passes with at most this share F of differing pixels "
      "(default 2e-5: one pixel of a 256x256 frame)." },
    { RUN, "--update-reference", NULL, NULL, TAXIS_OPT_FLAG, AT(run.update_reference), 0, 0, 0,
      "With --reference: after the run, copy its frames into DIR "
      "(a run folder's frames/) instead of failing on a difference, "
      "and remove DIR's frames the run no longer produces. For "
      "updating a project's own references on purpose: look at the "
      "frames first." },
    { INFO, "SCENE", NULL, NULL, TAXIS_OPT_TEXT, AT(run.scene), 0, 0, 0, "The scene file." },
    { INFO, "--set", NULL, "KEY=VALUE", TAXIS_OPT_LIST, AT(run.sets), OFF(run.nsets), 0, 0,
      "Override one scene key, as for run; repeatable." },
    { FIGURE, "OUT", NULL, NULL, TAXIS_OPT_TEXT, AT(figure_out), 0, 0, 0,
      "The figure to write, by its extension: OUT.png (pixels), OUT.pdf or OUT.svg (the panels "
      "as images at their resolution; labels, caption, colorbar and ticks as text and lines)." },
    { FIGURE, "RUNDIR", NULL, NULL, TAXIS_OPT_LIST, AT(figure_runs), OFF(nfigure_runs), 0, 0,
      "Run folders whose scenes had figure.steps: their panels/ are composed, "
      "one block of rows per run." },
    { FIGURE, "--caption", NULL, "TEXT", TAXIS_OPT_TEXT, AT(caption), 0, 0, 0,
      "The caption, broken at each newline (default: the key parameters; with several runs what "
      "differs between them after each run's labels, then what they share)." },
    { FIGURE, "--labels", NULL, "LIST", TAXIS_OPT_TEXT, AT(labels), 0, 0, 0,
      "The panels' labels in order: comma-separated labels or ranges of letters or integers, "
      "e.g. a-d,1-4 for two runs of four panels (default: a, b, c, ...)." },
    { FIGURE, "--columns", NULL, "N", TAXIS_OPT_WHOLE, AT(columns), 0, 0, 64,
      "Panels a row (default: automatic)." },
    { FIGURE, "--font", NULL, "TTF", TAXIS_OPT_TEXT, AT(font), 0, 0, 0,
      "Font file for the labels (default: DejaVu Sans)." },
    { FIGURE, "--dpi", NULL, "N", TAXIS_OPT_REAL, AT(dpi), 0, 1, 4800,
      "Dots per inch: written into a PNG (pHYs), the page size of a PDF or SVG, and the text set "
      "in 9-point type at it (default: none; a PDF or SVG page at 150 dpi)." },
    { SWEEP, "SWEEP.yaml", NULL, NULL, TAXIS_OPT_TEXT, AT(sweep.file), 0, 0, 0,
      "The sweep file: the scene (a path relative to the file), the keys set "
      "for every run, the keys varied (every combination is a point) and the "
      "seeds (docs/SWEEPS.md)." },
    { SWEEP, "--out", NULL, "DIR", TAXIS_OPT_TEXT, AT(sweep.out), 0, 0, 0,
      "Write the sweep into DIR: runs/RUN/ (one taxis run folder a run), "
      "results.csv, sweep.png. Running it again into DIR resumes it." },
    { SWEEP, "--jobs", NULL, "N", TAXIS_OPT_INT, AT(sweep.jobs), 0, 1, 4096,
      "Runs at a time on this machine." },
    { SWEEP, "--set", NULL, "KEY=VALUE", TAXIS_OPT_LIST, AT(sweep.sets), OFF(sweep.nsets), 0, 0,
      "Override one scene key in every run; repeatable." },
    { SWEEP, "--task", NULL, "I", TAXIS_OPT_LONG, AT(sweep.task), 0, 0, TAXIS_SWEEP_MAX_RUNS - 1,
      "Run only run I (0-based): one task of a Slurm job array." },
    { SWEEP, "--collect", NULL, NULL, TAXIS_OPT_FLAG, AT(sweep.collect), 0, 0, 0,
      "Gather the runs already done into results.csv and sweep.png." },
    { SWEEP, "--metric", NULL, "COLUMN", TAXIS_OPT_TEXT, AT(sweep.metric), 0, 0, 0,
      "The column of results.csv that sweep.png plots: structures (the default), structures_mean, "
      "active, max_density, signal_total, cfl or wall_seconds." },
    { SWEEP, "--slurm", NULL, NULL, TAXIS_OPT_FLAG, AT(sweep.slurm), 0, 0, 0,
      "Print a Slurm batch script: a job array of --task runs and a --collect "
      "job that depends on it." },
    { SWEEP, "--quiet", "-q", NULL, TAXIS_OPT_FLAG, AT(sweep.quiet), 0, 0, 0,
      "Print nothing but errors (also -q)." },
    { TAXIS_CMD_ALL, "--help", "-h", NULL, TAXIS_OPT_HELP, 0, 0, 0, 0, 0, "Print this help and exit." },
    { 0, NULL, NULL, NULL, TAXIS_OPT_HELP, 0, 0, 0, 0, 0, NULL }
};

_Static_assert(sizeof taxis_help_options / sizeof taxis_help_options[0] <=
                   sizeof((struct taxis_cli_args *)0)->given,
               "struct taxis_cli_args's given[] has a byte for every option row");

const struct taxis_help_command taxis_help_commands[] = {
    { "run", RUN,
      "SCENE [--out DIR] [--force] [--set KEY=VALUE]... [--threads N] [--quiet] "
      "[--reference DIR [--update-reference] [tolerance]] | --resume DIR [--set "
      "time.steps=N] [--threads N] [--quiet]",
      "simulate a scene, render its frames and movie, write its data files",
      "Simulates the scene step by step, renders a frame every render.every steps (and step 0), "
      "encodes them into movie.mp4 and writes the data files into DIR: scene.resolved.yaml (the "
      "scene as run, every key: running it again repeats the run bit for bit), frames/NNNNNN.png, "
      "series.csv (a row a step), structures.csv, events.csv, with detection joins.csv (a row each "
      "time an agent enters a structure), particles/ and links/ dumps every output.dump_every steps, "
      "and with figure.steps the montage figure.png and its panels/.\n\n"
      "Every file is written under a temporary name and renamed when complete; the movie is "
      "written as fragments, playable even if the run is killed.",
      NULL, "taxis", NULL },
    { "info", INFO, "SCENE [--set KEY=VALUE]...",
      "validate a scene and print it resolved, with the derived numbers",
      "Validates the scene and prints every key as resolved (defaults filled, overrides applied), "
      "then the derived numbers: the patch size, the signal scheme's stability numbers and "
      "sub-steps, the detection threshold theta and the zone radius expected at the mean density.",
      "0 the scene is valid; 2 it is not (file:line: key: what is wrong), or a bad command line.", "taxis",
      NULL },
    { "diff", DIFF, "A B [--out PATH] [tolerance]", "compare two frames, or two folders of frames",
      "Prints the PSNR, the SSIM, the largest channel difference and the share of differing "
      "pixels of two PNG files and says whether they are within the tolerance. For two folders, "
      "one line a frame that fails or is missing and one summary: frames compared, failed, "
      "missing, the worst frame.",
      "0 within the tolerance; 1 not; 2 unreadable input or a bad command line.", "taxis", NULL },
    { "figure", FIGURE,
      "OUT.png|OUT.pdf|OUT.svg RUNDIR... [--caption TEXT] [--labels LIST] [--columns N] [--font TTF] [--dpi "
      "N]",
      "compose the montage panels of several runs into one figure",
      "Composes the panels that runs with figure.steps saved in RUNDIR/panels into one figure, "
      "one block of rows per run, with one shared colorbar when the runs share a colour range "
      "(e.g. the paper's Fig. 3 rows at two diffusivities).",
      "0 the figure is written; 1 it could not be (a run without panels, an unreadable panel, a "
      "full disk: the message says which), nothing left under OUT; 2 a bad command line, before "
      "anything is read.",
      NULL, NULL },
    { "sweep", SWEEP,
      "SWEEP.yaml [--out DIR] [--jobs N] [--set KEY=VALUE]... [--metric COLUMN] [--quiet] "
      "[--task I | --collect | --slurm]",
      "run one scene over a grid of parameter values and seeds",
      "Runs the sweep file's scene over every combination of its varied values and seeds, each "
      "run a taxis run folder in DIR/runs, the table of results in DIR/results.csv and the "
      "figure in DIR/sweep.png. Under mpirun (a build with MPI) the runs are shared among the "
      "ranks; --slurm prints a job-array script. However it is run, the same sweep gives the "
      "same runs, bit for bit.",
      "0 every run ok; 1 some run failed (results.csv's status column says which) or the sweep "
      "could not go on; 2 a bad command line or sweep file, before any run starts; 130 "
      "interrupted by SIGINT or SIGTERM (running it again resumes it).",
      "taxis sweep",
      "usage: taxis sweep SWEEP.yaml [--out DIR] [--jobs N] [--set KEY=VALUE]... [--quiet]\n"
      "       taxis sweep SWEEP.yaml [--out DIR] --task I | --collect | --slurm\n"
      "       mpirun -np R taxis sweep SWEEP.yaml [--out DIR] ...\n"
      "Runs the sweep file's scene over every combination of its varied values and seeds,\n"
      "each run a `taxis run` folder in DIR/runs, the table in DIR/results.csv and the\n"
      "figure in DIR/sweep.png (docs/SWEEPS.md). Running it again resumes it.\n" },
    { NULL, 0, NULL, NULL, NULL, NULL, NULL, NULL }
};

const char taxis_help_about[] =
    "taxis simulates the agent-particle model of taxis-based aggregation of Dembele & Cambier "
    "(ICCS 2012) -- agents that diffuse by an SPH density gradient, deposit a diffusing, "
    "evaporating signal and climb its gradient, and a Hopfield network of agents that detects "
    "the structures they form -- and renders it headless into PNG frames and an H.264 movie.";

const char taxis_help_exit_status[] =
    "0 success; 1 a failure while running (the message names the step), or frames unlike the "
    "reference; 2 a bad command line or scene (file:line: key: what is wrong), before anything "
    "is written; 130 interrupted by SIGINT or SIGTERM, after the frames so far, the data files "
    "and a playable movie have been finalised.";

const char taxis_help_environment[] =
    "TAXIS_GL_BACKEND (osmesa or egl) overrides render.backend. OMP_NUM_THREADS sets the "
    "default thread count; TAXIS_ADAPT=off keeps that many threads on every step (no fallback "
    "to one thread). LP_NUM_THREADS sets llvmpipe's rasteriser threads.";

const char taxis_help_files[] =
    "The scene keys, their types, defaults and ranges are in docs/SCENE.md; the model, every "
    "equation and default, in docs/MODEL.md (installed under share/doc/taxis/).";

const struct taxis_help_command *taxis_help_find(const char *name)
{
    for (const struct taxis_help_command *c = taxis_help_commands; c->name; c++)
        if (!strcmp(c->name, name)) return c;
    return NULL;
}

const struct taxis_help_option *taxis_help_next_option(const struct taxis_help_command *c,
                                                       const struct taxis_help_option *o)
{
    for (o = o ? o + 1 : taxis_help_options; o->flag; o++)
        if (o->commands & c->bit) return o;
    return NULL;
}

/* text wrapped to `width` columns, each line starting at column `indent`;
 * the caller has printed the first line up to column `first` */
static void wrap(FILE *f, const char *text, int first, int indent, int width)
{
    int col = first, fresh = 1; /* fresh: no word yet on this line */
    const char *p = text;
    while (*p) {
        if (*p == '\n') { /* a paragraph break: "\n\n" */
            while (*p == '\n') p++;
            fprintf(f, "\n\n%*s", indent, "");
            col = indent;
            fresh = 1;
            continue;
        }
        if (*p == ' ') {
            p++;
            continue;
        }
        const char *e = p;
        while (*e && *e != ' ' && *e != '\n') e++;
        int len = (int)(e - p);
        if (!fresh && col + 1 + len > width) {
            fprintf(f, "\n%*s", indent, "");
            col = indent;
            fresh = 1;
        }
        if (!fresh) {
            fputc(' ', f);
            col++;
        }
        fwrite(p, 1, (size_t)len, f);
        col += len;
        fresh = 0;
        p = e;
    }
    fputc('\n', f);
}

void taxis_help_print_usage(FILE *f)
{
    const char *lead = "usage: ";
    for (const struct taxis_help_command *c = taxis_help_commands; c->name; c++) {
        int n = fprintf(f, "%staxis %s ", lead, c->name);
        wrap(f, c->synopsis, n, 17, 79);
        lead = "       ";
    }
    fprintf(f, "       taxis COMMAND --help | taxis --help | taxis --version\n\n");
    for (const struct taxis_help_command *c = taxis_help_commands; c->name; c++)
        fprintf(f, "  %-8s %s\n", c->name, c->summary);
    fputc('\n', f);
    wrap(f, taxis_help_about, 0, 0, 79);
    fputs("\nExit status: ", f);
    wrap(f, taxis_help_exit_status, 13, 0, 79);
    fputs("\n'taxis COMMAND --help' gives the options of a command; man taxis the manual.\n", f);
}

void taxis_help_print_command(FILE *f, const struct taxis_help_command *c)
{
    int n = fprintf(f, "usage: taxis %s ", c->name);
    wrap(f, c->synopsis, n, 17, 79);
    fprintf(f, "\nTo %s.\n\n", c->summary);
    wrap(f, c->description, 0, 0, 79);
    fputs("\nOptions:\n", f);
    for (const struct taxis_help_option *o = taxis_help_next_option(c, NULL); o;
         o = taxis_help_next_option(c, o)) {
        n = fprintf(f, "  %s%s%s", o->flag, o->arg ? " " : "", o->arg ? o->arg : "");
        if (n > 24) {
            fprintf(f, "\n%*s", 26, "");
            n = 26;
        } else {
            fprintf(f, "%*s", 26 - n, "");
            n = 26;
        }
        wrap(f, o->text, n, 26, 79);
    }
    fputs("\nExit status: ", f);
    wrap(f, c->exit_status ? c->exit_status : taxis_help_exit_status, 13, 0, 79);
}
