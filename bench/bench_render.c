/* bench_render: per-frame cost at 1920x1080 of the `taxis run` stages on the
 * real simulator, for (a) the paper scene (2500 agents, detection with
 * learning, heatmap + links + particles + overlays; h_min = 0.06 as in
 * docs/MODEL.md, and 0.12 as scenes/paper reads it) and (b) 1e5 agents +
 * heatmap + 1e5 links + particles. Medians over FRAMES frames of: simulate
 * (one step), snapshot, draw (taxis_render_frame, llvmpipe runs at its
 * glFinish), copy to the sink (what run.c's frame hand-off costs; OSMesa
 * needs no read-back), PNG (level 1), colour conversion and encode (x264,
 * the default preset ultrafast). With TAXIS_BIN it also times `taxis run` end
 * to end on a 1080p paper scene written to /tmp, PNG off and on.
 *
 *   bench_render [FRAMES [OUTDIR]]     OUTDIR keeps (b)'s PNG frames (for
 *                                      bench/peer_ffmpeg.sh); default /tmp/bench_render
 *
 * (b) links: detection at 1e5 agents gives a different count; the snapshot's
 * links are replaced by exactly 1e5 short synthetic links (each agent to
 * the next agent in its grid cell, cells of about a zone radius), which is
 * the length the detector's links have. The bench says how many it found. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "media/image.h"
#include "render/renderer.h"
#include "scene/scene_internal.h"
#include "taxis/sim.h"
#include "model/snapshot.h"
#include "media/video.h"

#define W 1920
#define H 1080

static double now_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    return n ? v[n / 2] : 0.0;
}

static double mean(const double *v, int n)
{
    double s = 0.0;
    for (int i = 0; i < n; i++) s += v[i];
    return n ? s / n : 0.0;
}

enum { T_SIM, T_SNAP, T_DRAW, T_COPY, T_PNG, T_CONV, T_ENC, T_N };
static const char *names[T_N] = { "simulate", "snapshot", "draw", "copy", "png", "convert", "encode" };

/* Replace the snapshot's links by n short ones: agents bucketed in cells of
 * side `cell`, each joined to the next agent of its bucket. */
static int synthetic_links(struct taxis_snapshot *s, size_t n, double cell)
{
    if (taxis_snapshot_reserve_links(s, n) != 0) return -1;
    int G = (int)(2.0 * s->half_width / cell);
    if (G < 1) G = 1;
    size_t cells = (size_t)G * G;
    int *last = malloc(cells * sizeof *last);
    if (!last) return -1;
    for (size_t c = 0; c < cells; c++) last[c] = -1;
    size_t m = 0;
    for (size_t i = 0; i < s->n && m < n; i++) {
        int gx = (int)((s->x[i] + s->half_width) / cell), gy = (int)((s->y[i] + s->half_width) / cell);
        gx = gx < 0 ? 0 : gx >= G ? G - 1 : gx;
        gy = gy < 0 ? 0 : gy >= G ? G - 1 : gy;
        size_t c = (size_t)gy * G + gx;
        if (last[c] >= 0) {
            s->link_i[m] = last[c];
            s->link_j[m] = (int)i;
            s->link_w[m] = 0.2 + 0.8 * (double)(i % 97) / 96.0;
            m++;
        }
        last[c] = (int)i;
    }
    free(last);
    s->nlinks = m;
    return 0;
}

static int run_case(const char *label, long count, double h_min2500, int warmup, int frames, int synth_links,
                    const char *pngdir)
{
    char err[2048], note[256];
    struct taxis_scene sc;
    taxis_scene_defaults(&sc);
    /* Fig. 5 (scenes/paper/fig5-learn.yaml) parameters, total mass 1. */
    sc.model.count = count;
    sc.model.mass = 1.0 / (double)count;
    sc.model.diffusivity = 1e-2;
    sc.model.h_min = h_min2500 * sqrt(2500.0 / (double)count);
    sc.model.detection = 1;
    sc.model.learning = 1;
    sc.model.learn_after = 40;
    sc.width = W;
    sc.height = H;
    sc.every = 1;
    sc.model.cfl_action = TAXIS_CFL_CLAMP; /* 1e5 agents at dt = 1e-3 exceed the CFL limit */
    if (synth_links) sc.layers = TAXIS_LAYER_SIGNAL | TAXIS_LAYER_LINKS | TAXIS_LAYER_PARTICLES;
    /* BENCH_LINK_RASTER=gl: GL lines instead of the CPU link layer */
    if (getenv("BENCH_LINK_RASTER") && !strcmp(getenv("BENCH_LINK_RASTER"), "gl"))
        sc.link_raster = TAXIS_LINK_RASTER_GL;
    struct taxis_sim *sim = taxis_sim_create(&sc, err, sizeof err);
    if (!sim || taxis_sim_prepare(sim, err, sizeof err) != 0) {
        fprintf(stderr, "bench_render: %s\n", err);
        return 1;
    }
    struct taxis_render_options ro;
    taxis_render_options_from_scene(&ro, &sc);
    struct taxis_renderer *r = taxis_renderer_create(&ro, err, sizeof err);
    if (!r) {
        fprintf(stderr, "bench_render: %s\n", err);
        return 1;
    }
    struct taxis_snapshot *snap = taxis_sim_snapshot_create(sim);
    char path[1200];
    snprintf(path, sizeof path, "%s/bench_%s.mp4", pngdir, label);
    struct taxis_video_params vp = {
        .width = W, .height = H, .fps = sc.fps, .crf = sc.crf, .preset = sc.preset, .codec = sc.codec
    };
    struct taxis_video *v = taxis_video_open(path, &vp, note, sizeof note, err, sizeof err);
    uint8_t *copy = malloc((size_t)W * H * 4);
    double *t[T_N];
    for (int k = 0; k < T_N; k++) t[k] = calloc((size_t)frames, sizeof(double));
    if (!snap || !v || !copy) {
        fprintf(stderr, "bench_render: %s\n", v ? "out of memory" : err);
        return 1;
    }
    for (int k = 0; k < warmup; k++)
        if (taxis_sim_step(sim, err, sizeof err) != 0) {
            fprintf(stderr, "bench_render: %s\n", err);
            return 1;
        }
    size_t detected = 0;
    const uint8_t *px = NULL;
    for (int f = -1; f < frames; f++) { /* frame -1: shader JIT, not counted */
        double a = now_ms();
        if (taxis_sim_step(sim, err, sizeof err) != 0) {
            fprintf(stderr, "bench_render: %s\n", err);
            return 1;
        }
        double b = now_ms();
        if (taxis_frame_snapshot(sim, snap) != 0) {
            fprintf(stderr, "bench_render: snapshot\n");
            return 1;
        }
        detected = snap->nlinks;
        if (synth_links &&
            synthetic_links(snap, (size_t)synth_links, 2.0 * taxis_sim_zone_radius(sim)[0] + 1e-3) != 0)
            return 1;
        double c = now_ms();
        if (taxis_render_frame(r, snap, &px, err, sizeof err) != 0) {
            fprintf(stderr, "bench_render: %s\n", err);
            return 1;
        }
        double d = now_ms();
        memcpy(copy, px, (size_t)W * H * 4);
        double e = now_ms();
        snprintf(path, sizeof path, "%s/%06d.png", pngdir, f + 1);
        if (f >= 0 && synth_links && taxis_png_write_rgba(path, copy, W, H, 1, err, sizeof err) != 0) {
            fprintf(stderr, "bench_render: %s\n", err);
            return 1;
        }
        if (f >= 0 && !synth_links) { /* time PNG on (a) too, into one file */
            snprintf(path, sizeof path, "%s/a.png", pngdir);
            if (taxis_png_write_rgba(path, copy, W, H, 1, err, sizeof err) != 0) return 1;
        }
        double g = now_ms();
        if (taxis_video_write(v, copy, err, sizeof err) != 0) {
            fprintf(stderr, "bench_render: %s\n", err);
            return 1;
        }
        double conv, enc;
        taxis_video_last_timing(v, &conv, &enc);
        if (f < 0) continue;
        t[T_SIM][f] = b - a;
        t[T_SNAP][f] = c - b;
        t[T_DRAW][f] = d - c;
        t[T_COPY][f] = e - d;
        t[T_PNG][f] = g - e;
        t[T_CONV][f] = conv;
        t[T_ENC][f] = enc;
    }
    double t0 = now_ms();
    if (taxis_video_close(v, err, sizeof err) != 0) fprintf(stderr, "bench_render: %s\n", err);
    double flush = now_ms() - t0;
    /* the last snapshot drawn again and again with nothing else running
     * (no step, no encoder thread): the renderer alone */
    const int reps = getenv("BENCH_RENDER_ALONE") ? atoi(getenv("BENCH_RENDER_ALONE")) : frames;
    double *alone = reps > 0 ? calloc((size_t)reps, sizeof(double)) : NULL;
    for (int f = 0; alone && f < reps; f++) {
        double a = now_ms();
        if (taxis_render_frame(r, snap, &px, err, sizeof err) != 0) {
            fprintf(stderr, "bench_render: %s\n", err);
            return 1;
        }
        alone[f] = now_ms() - a;
    }
    printf("(%s) %ld agents, %zu links drawn (%zu detected%s), %dx%d, %d frames, %s, x264 %s\n", label, count,
           snap->nlinks, detected, synth_links ? ", replaced by synthetic short links" : "", W, H, frames,
           taxis_renderer_gl_info(r), sc.preset);
    double sum = 0.0;
    for (int k = 0; k < T_N; k++) {
        double mn = mean(t[k], frames), md = median(t[k], frames);
        if (k != T_PNG) sum += k == T_ENC ? mn : md;
        printf("  %-9s median %7.1f ms  mean %7.1f ms\n", names[k], md, mn);
    }
    printf("  encoder flush at close %.1f ms; serial sum without PNG %.1f ms a frame "
           "(%.1f frames/s on one core)\n",
           flush, sum, 1e3 / sum);
    if (alone)
        printf("  draw alone (the last snapshot again, nothing else running) median %.1f ms  mean %.1f ms\n",
               median(alone, reps), mean(alone, reps));
    /* BENCH_RENDER_AB=NAME=VALUE: the same, alternating with a renderer
     * made with that environment variable set, so that both see the same
     * machine (a variable read when a renderer is made, such as
     * TAXIS_GL_BACKEND; TAXIS_ISA is read once a process: time it in two
     * runs) */
    const char *ab = getenv("BENCH_RENDER_AB");
    if (alone && ab && strchr(ab, '=')) {
        char name[64];
        const char *eq = strchr(ab, '=');
        snprintf(name, sizeof name, "%.*s", (int)(eq - ab), ab);
        const char *old = getenv(name);
        char *keep = old ? strdup(old) : NULL;
        setenv(name, eq + 1, 1);
        struct taxis_renderer *r2 = taxis_renderer_create(&ro, err, sizeof err);
        if (keep) setenv(name, keep, 1);
        else unsetenv(name);
        free(keep);
        double *other = calloc((size_t)reps, sizeof(double));
        if (!r2 || !other || taxis_render_frame(r2, snap, &px, err, sizeof err) != 0) return 1;
        for (int f = 0; f < reps; f++) {
            double a = now_ms();
            if (taxis_render_frame(r, snap, &px, err, sizeof err) != 0) return 1;
            double b = now_ms();
            if (taxis_render_frame(r2, snap, &px, err, sizeof err) != 0) return 1;
            alone[f] = b - a;
            other[f] = now_ms() - b;
        }
        printf("  draw alone, alternated: as built %.1f ms, with %s %.1f ms (medians of %d)\n",
               median(alone, reps), ab, median(other, reps), reps);
        free(other);
        taxis_renderer_free(r2);
    }
    free(alone);
    for (int k = 0; k < T_N; k++) free(t[k]);
    free(copy);
    taxis_snapshot_free(snap);
    taxis_renderer_free(r);
    taxis_sim_free(sim);
    return 0;
}

/* `taxis run` end to end on Fig. 5 at 1080p, a frame every step. */
static void run_cli(const char *bin, const char *dir, long steps)
{
    char path[1200], cmd[4096];
    snprintf(path, sizeof path, "%s/paper1080.yaml", dir);
    FILE *f = fopen(path, "w");
    if (!f) return;
    fprintf(f,
            "name: paper1080\nagents:\n  count: 2500\n  mass: 4e-4\n  diffusivity: 1e-2\n"
            "  sensitivity: 0.1\n  h_min: 0.12\nsignal:\n  patches: 100\n  scheme: netlogo\n"
            "detection:\n  enabled: true\n  learning: true\n  learn_after: 40\n"
            "time:\n  dt: 1e-3\n  steps: %ld\nrender:\n  width: 1920\n  height: 1080\n"
            "  every: 1\n  layers: [signal, links, particles, overlays]\n"
            "  particle_color: structure\nfigure:\n  plots: false\n",
            steps);
    fclose(f);
    for (int png = 0; png <= 1; png++) {
        /* --force: the bench's own folder, from the last time; the exit
         * status is taxis's own (a failed run timed as a fast one would
         * be a false figure) */
        snprintf(cmd, sizeof cmd,
                 "'%s' run '%s' --timing --force --out '%s/run%d' --set render.png=%s > '%s/run%d.log' 2>&1",
                 bin, path, dir, png, png ? "true" : "false", dir, png);
        double a = now_ms();
        int rc = system(cmd);
        double s = (now_ms() - a) / 1e3;
        snprintf(cmd, sizeof cmd, "grep -E 'per frame|taxis:' '%s/run%d.log' | tail -2", dir, png);
        if (system(cmd) < 0) perror("grep");
        printf("taxis run 1080p Fig. 5, %ld frames, PNG %s: %.2f s, %.1f frames/s%s\n", steps + 1,
               png ? "on " : "off", s, (steps + 1) / s, rc ? " (FAILED: see the log above)" : "");
    }
}

int main(int argc, char **argv)
{
    int frames = argc > 1 ? atoi(argv[1]) : 20;
    const char *dir = argc > 2 ? argv[2] : "/tmp/bench_render";
    if (frames < 1) frames = 1;
    mkdir(dir, 0777);
    /* (a) at docs/MODEL.md's h_min = 6e-2 (about 1e4 links, as the issue has it)
     * and at the 0.12 reading of scenes/paper (~1.2e5 links) */
    if (!getenv("BENCH_RENDER_SKIP_A") && run_case("a", 2500, 0.06, 60, frames, 0, dir)) return 1;
    if (!getenv("BENCH_RENDER_SKIP_A") && run_case("a12", 2500, 0.12, 60, frames, 0, dir)) return 1;
    if (!getenv("BENCH_RENDER_SKIP_B") && run_case("b", 100000, 0.12, 2, frames, 100000, dir)) return 1;
#ifdef TAXIS_BIN
    if (!getenv("BENCH_RENDER_SKIP_CLI")) run_cli(TAXIS_BIN, dir, 60);
#endif
    return 0;
}
