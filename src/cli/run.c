/* run: `taxis run` and `taxis info`. The pipeline reads top to bottom in
 * taxis_run: scene -> simulation -> step -> snapshot, then on a thread of
 * its own render, then on writer threads PNG and video, each stage
 * overlapping the next steps -> data files. */
#include "run.h"

#include <errno.h>
#include <math.h>
#include <omp.h>
#include <pthread.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "media/figure.h"
#include "progress.h"
#include "taxis/detect.h"
#include "taxis/image.h"
#include "taxis/output.h"
#include "taxis/render.h"
#include "taxis/scene.h"
#include "taxis/signal.h"
#include "taxis/sim.h"
#include "taxis/video.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static volatile sig_atomic_t interrupted = 0;

static void on_signal(int sig)
{
    (void)sig;
    interrupted = 1;
}

/* ---- the frame sink: PNGs on two threads, the movie on a third ----------- */

/* Each frame slot is handed to its writers: a PNG writer (frames taken in
 * turn by two of them, PNG writer 0 the even frames and 1 the odd ones; one
 * alone, taking every frame, when frames are compared with --reference,
 * whose tallies it keeps) and the movie writer, each taking its slots in
 * order on its own thread; a slot is free again once all of its writers
 * are done with it. At 1080p a frame's PNG takes ~40 ms and its encoding
 * ~17: one thread doing both was the slowest stage of a default run. */
enum { SLOTS = 4, WRITERS = 3 };            /* SLOTS even: PNG writer w takes slots w, w + 2 */
enum { W_PNG = 0, W_PNG2 = 1, W_VIDEO = 2 };

struct frame_slot {
    uint8_t *rgba;
    long step;
    unsigned pending;           /* bit w: writer w has yet to take it */
};

struct reference_summary {
    long compared, failed, missing;
    long worst_step;
    struct taxis_diff_result worst;
};

struct frame_sink;

struct sink_writer {
    struct frame_sink *k;
    int w;                      /* W_PNG, W_PNG2 or W_VIDEO */
    double seconds;             /* spent writing */
};

struct frame_sink {
    int width, height;
    const char *frames_dir;     /* NULL: no PNG */
    struct taxis_video *video;  /* NULL: no movie */
    const char *reference;      /* NULL: no comparison */
    struct taxis_diff_tolerance tol;
    struct reference_summary ref;
    struct frame_slot slot[SLOTS];
    int head;                   /* next slot to fill */
    unsigned writers;           /* bits of the writers wanted */
    unsigned started;           /* bits of the writers whose threads run */
    int done;                   /* producer finished */
    int failed;                 /* under mu, with err */
    char err[2048];
    pthread_mutex_t mu;
    pthread_cond_t cv;
    pthread_t thread[WRITERS];
    struct sink_writer wr[WRITERS];
    uint8_t *rgb;               /* scratch for the reference comparison */
    uint8_t *diff;
};

static void compare_reference(struct frame_sink *k, const struct frame_slot *s)
{
    char path[1200], err[1024];
    snprintf(path, sizeof path, "%s/%06ld.png", k->reference, s->step);
    struct taxis_image ref = { 0 };
    if (taxis_png_read(path, &ref, err, sizeof err) != 0) {
        k->ref.missing++;
        k->ref.failed++;
        fprintf(stderr, "taxis: reference: %s\n", err);
        return;
    }
    size_t np = (size_t)k->width * k->height;
    for (size_t p = 0; p < np; p++) memcpy(k->rgb + 3 * p, s->rgba + 4 * p, 3);
    struct taxis_image act = { k->width, k->height, k->rgb };
    struct taxis_diff_result r;
    if (taxis_image_compare(&act, &ref, &k->tol, &r, k->diff) != 0) {
        fprintf(stderr, "taxis: reference: %s is %dx%d, frames are %dx%d\n", path, ref.width,
                ref.height, k->width, k->height);
        k->ref.failed++;
        taxis_image_free(&ref);
        return;
    }
    taxis_image_free(&ref);
    k->ref.compared++;
    if (k->ref.compared == 1 || r.psnr < k->ref.worst.psnr || (!r.pass && k->ref.worst.pass)) {
        if (!(k->ref.worst.pass == 0 && r.pass && k->ref.compared > 1)) {
            k->ref.worst = r;
            k->ref.worst_step = s->step;
        }
    }
    if (!r.pass) {
        k->ref.failed++;
        if (k->frames_dir) {
            snprintf(path, sizeof path, "%s/%06ld.diff.png", k->frames_dir, s->step);
            if (taxis_png_write_rgb(path, k->diff, k->width, k->height, 1, err, sizeof err))
                fprintf(stderr, "taxis: %s\n", err);
        }
    }
}

/* The first failure's message, kept; later writes are skipped. */
static void sink_fail(struct frame_sink *k, const char *fmt, long step, const char *why)
{
    pthread_mutex_lock(&k->mu);
    if (!k->failed) {
        snprintf(k->err, sizeof k->err, fmt, step, why);
        k->failed = 1;
    }
    pthread_mutex_unlock(&k->mu);
}

static void *sink_main(void *arg)
{
    struct sink_writer *sw = arg;
    struct frame_sink *k = sw->k;
    const unsigned bit = 1u << sw->w;
    /* with two PNG writers each takes every other slot */
    const int two = (k->writers >> W_PNG2) & 1u, png = sw->w != W_VIDEO;
    const int first = png && two ? sw->w : 0, step = png && two ? 2 : 1;
    char err[1024];
    for (int tail = first;; tail = (tail + step) % SLOTS) {
        pthread_mutex_lock(&k->mu);
        while (!(k->slot[tail].pending & bit) && !k->done) pthread_cond_wait(&k->cv, &k->mu);
        if (!(k->slot[tail].pending & bit)) {
            pthread_mutex_unlock(&k->mu);
            break;
        }
        const int failed = k->failed;
        pthread_mutex_unlock(&k->mu);
        struct frame_slot *s = &k->slot[tail];

        if (!failed) {
            double t0 = taxis_now();
            if (png) {
                int ok = 1;
                if (k->frames_dir) {
                    char path[1200];
                    snprintf(path, sizeof path, "%s/%06ld.png", k->frames_dir, s->step);
                    if (taxis_png_write_rgba(path, s->rgba, k->width, k->height, 1, err, sizeof err)) {
                        sink_fail(k, "frame of step %ld: %s", s->step, err);
                        ok = 0;
                    }
                }
                if (ok && k->reference) compare_reference(k, s);
            } else if (taxis_video_write(k->video, s->rgba, err, sizeof err)) {
                sink_fail(k, "movie, frame of step %ld: %s", s->step, err);
            }
            sw->seconds += taxis_now() - t0;
        }

        pthread_mutex_lock(&k->mu);
        s->pending &= ~bit;
        pthread_cond_broadcast(&k->cv);
        pthread_mutex_unlock(&k->mu);
    }
    return NULL;
}

/* Drain every queued frame and stop the writers. */
static void sink_finish(struct frame_sink *k)
{
    pthread_mutex_lock(&k->mu);
    k->done = 1;
    pthread_cond_broadcast(&k->cv);
    pthread_mutex_unlock(&k->mu);
    for (int w = 0; w < WRITERS; w++)
        if (k->started & (1u << w)) pthread_join(k->thread[w], NULL);
    pthread_mutex_destroy(&k->mu);
    pthread_cond_destroy(&k->cv);
}

static int sink_start(struct frame_sink *k)
{
    size_t bytes = (size_t)k->width * k->height * 4;
    for (int i = 0; i < SLOTS; i++) {
        k->slot[i].rgba = malloc(bytes);
        if (!k->slot[i].rgba) return -1;
    }
    if (k->reference) {
        k->rgb = malloc(bytes);
        k->diff = malloc(bytes);
        if (!k->rgb || !k->diff) return -1;
    }
    pthread_mutex_init(&k->mu, NULL);
    pthread_cond_init(&k->cv, NULL);
    const int want[WRITERS] = { k->frames_dir || k->reference, k->frames_dir && !k->reference,
                                k->video != NULL };
    for (int w = 0; w < WRITERS; w++) if (want[w]) k->writers |= 1u << w;
    for (int w = 0; w < WRITERS; w++) {
        if (!want[w]) continue;
        k->wr[w] = (struct sink_writer){ k, w, 0.0 };
        if (pthread_create(&k->thread[w], NULL, sink_main, &k->wr[w])) {
            sink_finish(k);             /* the writers already started */
            return -1;
        }
        k->started |= 1u << w;
    }
    return 0;
}

/* The next free slot's frame buffer, waiting for one: the renderer draws
 * straight into it (no copy), and sink_commit hands it over. */
static uint8_t *sink_acquire(struct frame_sink *k)
{
    pthread_mutex_lock(&k->mu);
    while (k->slot[k->head].pending) pthread_cond_wait(&k->cv, &k->mu);
    uint8_t *buf = k->slot[k->head].rgba;
    pthread_mutex_unlock(&k->mu);
    return buf;
}

/* Hand the acquired slot (its frame drawn) to the sink thread. rgba: the
 * frame, copied in unless it is the slot's own buffer. */
static int sink_commit(struct frame_sink *k, long step, const uint8_t *rgba)
{
    struct frame_slot *s = &k->slot[k->head];
    if (rgba != s->rgba) memcpy(s->rgba, rgba, (size_t)k->width * k->height * 4);
    s->step = step;
    pthread_mutex_lock(&k->mu);
    /* the movie writer, and the PNG writer of the slot's parity */
    unsigned to = k->writers & (1u << W_VIDEO);
    if (k->writers & (1u << W_PNG))
        to |= (k->writers & (1u << W_PNG2)) && (k->head & 1) ? 1u << W_PNG2 : 1u << W_PNG;
    s->pending = to;
    k->head = (k->head + 1) % SLOTS;
    const int failed = k->failed;
    pthread_cond_broadcast(&k->cv);
    pthread_mutex_unlock(&k->mu);
    return failed ? -1 : 0;
}

static void sink_free(struct frame_sink *k)
{
    for (int i = 0; i < SLOTS; i++) free(k->slot[i].rgba);
    free(k->rgb);
    free(k->diff);
}

/* ---- the render stage: snapshots drawn on a thread of its own ----------- */

/* The simulation hands each frame's snapshot over and goes on with the next
 * steps while the frame is drawn, so stepping, drawing and encoding overlap
 * (Fig. 5 at 1080p: drawing and stepping took 20 and 12 ms a frame one after
 * the other on the main thread, while the encoder waited). The renderer and
 * its GL context live and die in this thread. Frames are drawn in order from
 * snapshots alone, so they are the same bytes as when drawn in line. */
enum { SNAPS = 2 };

struct render_stage {
    const struct taxis_render_options *ro;
    int threads;                /* --threads, for this thread's OpenMP teams */
    struct frame_sink *sink;
    struct taxis_snapshot *snap[SNAPS];
    int to_sink[SNAPS];         /* 0: drawn only (a montage step without a frame) */
    int full[SNAPS];
    int head, tail;             /* next snapshot to fill / to draw */
    int ready;                  /* 1 renderer made, -1 failed, 0 not yet */
    int done, failed;
    char err[2048];
    double seconds;             /* drawing, for TAXIS_TIMING */
    pthread_mutex_t mu;
    pthread_cond_t cv;
    pthread_t thread;
};

static void stage_fail(struct render_stage *st, const char *msg)
{
    pthread_mutex_lock(&st->mu);
    if (!st->failed) snprintf(st->err, sizeof st->err, "%s", msg);
    st->failed = 1;
    pthread_mutex_unlock(&st->mu);
}

static void *stage_main(void *arg)
{
    struct render_stage *st = arg;
    char err[2048];
    if (st->threads > 0) omp_set_num_threads(st->threads);
    struct taxis_renderer *ren = taxis_renderer_create(st->ro, err, sizeof err);
    pthread_mutex_lock(&st->mu);
    st->ready = ren ? 1 : -1;
    if (!ren) snprintf(st->err, sizeof st->err, "%s", err);
    pthread_cond_broadcast(&st->cv);
    pthread_mutex_unlock(&st->mu);
    if (!ren) return NULL;
    for (;;) {
        pthread_mutex_lock(&st->mu);
        while (!st->full[st->tail] && !st->done) pthread_cond_wait(&st->cv, &st->mu);
        if (!st->full[st->tail]) {
            pthread_mutex_unlock(&st->mu);
            break;
        }
        int k = st->tail, failed = st->failed;
        pthread_mutex_unlock(&st->mu);
        if (!failed) {
            const struct taxis_snapshot *s = st->snap[k];
            const uint8_t *rgba;
            double t0 = taxis_now();
            /* a frame for the sink is drawn straight into its next slot
             * (waiting for the sink if it is behind); if the context
             * refuses the buffer, into the renderer's own and copied */
            if (!st->to_sink[k] || taxis_render_set_frame(ren, sink_acquire(st->sink)) != 0)
                taxis_render_set_frame(ren, NULL);
            if (taxis_render_frame(ren, s, &rgba, err, sizeof err) != 0) {
                stage_fail(st, err);
            } else {
                st->seconds += taxis_now() - t0;
                if (st->to_sink[k] && sink_commit(st->sink, s->step, rgba) != 0)
                    stage_fail(st, st->sink->err);
            }
        }
        pthread_mutex_lock(&st->mu);
        st->full[k] = 0;
        st->tail = (k + 1) % SNAPS;
        pthread_cond_broadcast(&st->cv);
        pthread_mutex_unlock(&st->mu);
    }
    taxis_render_set_frame(ren, NULL);   /* off the sink's slots before they go */
    taxis_renderer_free(ren);
    return NULL;
}

/* Start the thread and wait for its renderer. -1: err says why. */
static int stage_start(struct render_stage *st, const struct taxis_sim *sim, char *err, size_t errlen)
{
    for (int k = 0; k < SNAPS; k++) {
        st->snap[k] = taxis_sim_snapshot_create(sim);
        if (!st->snap[k]) {
            snprintf(err, errlen, "out of memory for the snapshots");
            return -1;
        }
    }
    pthread_mutex_init(&st->mu, NULL);
    pthread_cond_init(&st->cv, NULL);
    if (pthread_create(&st->thread, NULL, stage_main, st)) {
        pthread_mutex_destroy(&st->mu);
        pthread_cond_destroy(&st->cv);
        snprintf(err, errlen, "cannot start the render thread");
        return -1;
    }
    pthread_mutex_lock(&st->mu);
    while (!st->ready) pthread_cond_wait(&st->cv, &st->mu);
    pthread_mutex_unlock(&st->mu);
    if (st->ready < 0) {
        pthread_join(st->thread, NULL);
        pthread_mutex_destroy(&st->mu);
        pthread_cond_destroy(&st->cv);
        snprintf(err, errlen, "%s", st->err);
        return -1;
    }
    return 0;
}

/* The next free snapshot, waiting for the renderer to finish with one. */
static struct taxis_snapshot *stage_acquire(struct render_stage *st)
{
    pthread_mutex_lock(&st->mu);
    while (st->full[st->head]) pthread_cond_wait(&st->cv, &st->mu);
    struct taxis_snapshot *s = st->snap[st->head];
    pthread_mutex_unlock(&st->mu);
    return s;
}

/* Hand the acquired snapshot (filled) over. -1: the stage has failed (err). */
static int stage_commit(struct render_stage *st, int to_sink, char *err, size_t errlen)
{
    pthread_mutex_lock(&st->mu);
    int failed = st->failed;
    if (!failed) {
        st->to_sink[st->head] = to_sink;
        st->full[st->head] = 1;
        st->head = (st->head + 1) % SNAPS;
        pthread_cond_broadcast(&st->cv);
    } else {
        snprintf(err, errlen, "%s", st->err);
    }
    pthread_mutex_unlock(&st->mu);
    return failed ? -1 : 0;
}

/* Draw every snapshot handed over and stop the thread. -1: something failed
 * (err says what). */
static int stage_finish(struct render_stage *st, char *err, size_t errlen)
{
    pthread_mutex_lock(&st->mu);
    st->done = 1;
    pthread_cond_broadcast(&st->cv);
    pthread_mutex_unlock(&st->mu);
    pthread_join(st->thread, NULL);
    pthread_mutex_destroy(&st->mu);
    pthread_cond_destroy(&st->cv);
    if (st->failed) snprintf(err, errlen, "%s", st->err);
    return st->failed ? -1 : 0;
}

static void stage_free(struct render_stage *st)
{
    for (int k = 0; k < SNAPS; k++) taxis_snapshot_free(st->snap[k]);
}

/* ---- scene loading shared by run and info -------------------------------- */

static int load_scene(const struct taxis_run_args *a, struct taxis_scene *s)
{
    char err[2048];
    if (taxis_scene_load(s, a->scene, a->sets, a->nsets, err, sizeof err) != 0) {
        fprintf(stderr, "taxis: %s\n", err);
        return 2;
    }
    return 0;
}

static int is_montage_step(const struct taxis_scene *s, long step)
{
    for (int k = 0; k < s->nmontage; k++) if (s->montage_steps[k] == step) return 1;
    return 0;
}

/* ---- taxis run ----------------------------------------------------------- */

int taxis_run(const struct taxis_run_args *a)
{
    struct taxis_scene scene;
    int rc = load_scene(a, &scene);
    if (rc) return rc;
    if (a->threads > 0) omp_set_num_threads(a->threads);

    char dir[1024], path[1200], err[2048], note[512];
    if (a->out) snprintf(dir, sizeof dir, "%s", a->out);
    else snprintf(dir, sizeof dir, "out/%s", scene.name);

    struct taxis_sim *sim = NULL;
    struct taxis_figure *fig = NULL;
    struct taxis_output out;
    struct frame_sink sink;
    struct render_stage stage;
    struct taxis_render_options ro;
    int out_open = 0, sink_running = 0, stage_running = 0;
    const char *status = "done";
    char frames_dir[1100];
    memset(&sink, 0, sizeof sink);
    memset(&stage, 0, sizeof stage);
    memset(&out, 0, sizeof out);

    /* The simulation first: a bad init file is a scene error (exit 2),
     * reported before anything is written. */
    sim = taxis_sim_create(&scene, err, sizeof err);
    if (!sim) {
        fprintf(stderr, "taxis: %s\n", err);
        return 2;
    }
    scene.count = sim->scene.count;  /* an init file fixes the count */

    if (taxis_mkdirs(dir, err, sizeof err)) goto fail;
    {
        struct taxis_file tf;
        snprintf(path, sizeof path, "%s/scene.resolved.yaml", dir);
        if (taxis_file_open(&tf, path, err, sizeof err)) goto fail;
        taxis_scene_write(&sim->scene, tf.f);
        if (taxis_file_commit(&tf, err, sizeof err)) goto fail;
    }
    if (taxis_output_open(&out, dir, scene.detection, err, sizeof err)) goto fail;
    out_open = 1;

    int drawing = scene.render && (scene.png || scene.video || a->reference || scene.nmontage);
    if (drawing) {
        /* the renderer first (in its thread): a shader or context error
         * stops the run before the movie is opened */
        taxis_render_options_from_scene(&ro, &scene);
        stage.ro = &ro;
        stage.threads = a->threads;
        stage.sink = &sink;
        if (stage_start(&stage, sim, err, sizeof err)) goto fail;
        stage_running = 1;
        sink.width = scene.width;
        sink.height = scene.height;
        if (scene.png || a->reference) {
            snprintf(frames_dir, sizeof frames_dir, "%s/frames", dir);
            if (taxis_mkdirs(frames_dir, err, sizeof err)) goto fail;
            sink.frames_dir = scene.png ? frames_dir : NULL;
        }
        if (scene.video) {
            struct taxis_video_params vp = { .width = scene.width, .height = scene.height,
                                             .fps = scene.fps, .crf = scene.crf,
                                             .preset = scene.preset, .codec = scene.codec };
            snprintf(path, sizeof path, "%s/movie.mp4", dir);
            note[0] = 0;
            sink.video = taxis_video_open(path, &vp, note, sizeof note, err, sizeof err);
            if (!sink.video) goto fail;
            if (note[0] && !a->quiet) fprintf(stderr, "taxis: %s\n", note);
        }
        if (a->reference) {
            sink.reference = a->reference;
            taxis_diff_tolerance_defaults(&sink.tol);
        }
        if (scene.nmontage) {
            fig = taxis_figure_create(&scene, scene.width, scene.height);
            if (!fig) { snprintf(err, sizeof err, "out of memory for the figure"); goto fail; }
        }
        if (sink_start(&sink)) { snprintf(err, sizeof err, "cannot start the frame writer"); goto fail; }
        sink_running = 1;
    }

    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);

    struct taxis_progress prog;
    taxis_progress_begin(&prog, scene.steps, a->quiet);
    long frames = 0;
    for (long step = 0; step <= scene.steps; step++) {
        if (interrupted) { status = "interrupted"; break; }
        if (step > 0) {
            if (taxis_sim_step(sim, err, sizeof err) != 0) { status = "failed"; break; }
            if (sim->warning[0]) {
                if (!a->quiet) fprintf(stderr, "\ntaxis: %s\n", sim->warning);
                sim->warning[0] = 0;
            }
            if (taxis_output_series(&out, &sim->stats) || taxis_output_events(&out, sim)) {
                snprintf(err, sizeof err, "step %ld: writing series.csv/events.csv failed", step);
                status = "failed";
                break;
            }
        } else if (taxis_sim_prepare(sim, err, sizeof err) != 0) {
            status = "failed";
            break;
        }
        int dump = scene.dump_every > 0 && step % scene.dump_every == 0;
        int frame = drawing && step % scene.every == 0 && (scene.png || scene.video || a->reference);
        int capture = fig && is_montage_step(&scene, step);
        if (dump && taxis_output_dump(&out, sim, err, sizeof err)) { status = "failed"; break; }
        if (step > 0 && (dump || (scene.dump_every == 0 && step % scene.every == 0)))
            taxis_output_structures(&out, sim);
        if (frame || capture) {
            struct taxis_snapshot *snap = stage_acquire(&stage);
            if (taxis_sim_snapshot(sim, snap) != 0) {
                snprintf(err, sizeof err, "step %ld: out of memory for the snapshot", step);
                status = "failed";
                break;
            }
            /* The montage keeps a copy of the snapshot and draws its panels
             * at the end with one colour range and no overlays (figure.h). */
            if (capture && taxis_figure_capture(fig, snap) != 0) {
                snprintf(err, sizeof err, "step %ld: out of memory for a montage panel", step);
                status = "failed";
                break;
            }
            /* a montage step without a frame is drawn all the same, so that
             * the renderer sees every snapshot it saw before */
            if (stage_commit(&stage, frame, err, sizeof err) != 0) {
                status = "failed";
                break;
            }
            if (frame) frames++;
        }
        taxis_progress_update(&prog, step, frames);
    }

    /* Finalise whatever happened: every finished frame, a playable movie
     * and the data files stay. */
    if (stage_running) {
        stage_running = 0;
        char err3[2048];
        if (stage_finish(&stage, err3, sizeof err3) && strcmp(status, "failed")) {
            snprintf(err, sizeof err, "%s", err3);
            status = "failed";
        }
    }
    if (sink_running) {
        sink_finish(&sink);
        if (sink.failed && strcmp(status, "failed")) {
            snprintf(err, sizeof err, "%s", sink.err);
            status = "failed";
        }
    }
    char err2[1024];
    if (sink.video && taxis_video_close(sink.video, err2, sizeof err2)) {
        fprintf(stderr, "taxis: movie: %s\n", err2);
        if (strcmp(status, "failed")) { status = "failed"; snprintf(err, sizeof err, "%s", err2); }
    }
    sink.video = NULL;
    if (out_open && taxis_output_close(&out, err2, sizeof err2)) {
        fprintf(stderr, "taxis: %s\n", err2);
        if (strcmp(status, "failed")) { status = "failed"; snprintf(err, sizeof err, "%s", err2); }
    }
    out_open = 0;
    if (fig && !strcmp(status, "done")) {
        snprintf(path, sizeof path, "%s/figure.png", dir);
        if (taxis_figure_write(fig, path, err2, sizeof err2))
            fprintf(stderr, "taxis: figure: %s\n", err2);
    }
    if (scene.plots && scene.render) {
        char series[1200];
        snprintf(series, sizeof series, "%s/series.csv", dir);
        if (taxis_plot_series(series, dir, scene.font, err2, sizeof err2))
            fprintf(stderr, "taxis: plots: %s\n", err2);
    }
    taxis_progress_end(&prog, sim->step, frames, status);
    if (!a->quiet && frames && getenv("TAXIS_TIMING"))
        fprintf(stderr, "taxis: per frame: render %.2f ms, png %.2f ms, encode %.2f ms\n",
                1e3 * stage.seconds / frames,
                1e3 * (sink.wr[W_PNG].seconds + sink.wr[W_PNG2].seconds) / frames,
                1e3 * sink.wr[W_VIDEO].seconds / frames);
    if (a->reference) {
        fprintf(stderr, "taxis: reference %s: %ld frames compared, %ld failed, %ld missing",
                a->reference, sink.ref.compared, sink.ref.failed, sink.ref.missing);
        if (sink.ref.compared)
            fprintf(stderr, "; worst frame %06ld: psnr %.2f dB, ssim %.5f, max diff %d, %.4f%% pixels differ",
                    sink.ref.worst_step, sink.ref.worst.psnr, sink.ref.worst.ssim,
                    sink.ref.worst.max_diff, 100.0 * sink.ref.worst.fraction);
        fprintf(stderr, "\n");
    }
    if (!strcmp(status, "failed")) {
        fprintf(stderr, "taxis: %s\n", err);
        rc = 1;
    } else if (!strcmp(status, "interrupted")) {
        rc = 130;
    } else {
        rc = (a->reference && (sink.ref.failed || sink.ref.compared == 0)) ? 1 : 0;
    }
    goto cleanup;

fail:
    fprintf(stderr, "taxis: %s\n", err);
    rc = 1;
    if (stage_running) {
        char err3[2048];
        stage_finish(&stage, err3, sizeof err3);
    }
    if (sink_running) sink_finish(&sink);
    if (sink.video) taxis_video_close(sink.video, err, sizeof err);
    if (out_open) taxis_output_close(&out, err, sizeof err);
cleanup:
    sink_free(&sink);
    stage_free(&stage);
    taxis_figure_free(fig);
    taxis_sim_free(sim);
    return rc;
}

/* ---- taxis info ---------------------------------------------------------- */

int taxis_info(const struct taxis_run_args *a)
{
    struct taxis_scene s;
    int rc = load_scene(a, &s);
    if (rc) return rc;
    printf("# scene %s, resolved\n", s.path);
    taxis_scene_write(&s, stdout);
    double delta = taxis_scene_patch_size(&s);
    double area = 4.0 * s.half_width * s.half_width;
    printf("\n# derived\n");
    printf("# patch size delta = 2a/P          %.6g\n", delta);
    printf("# patch area                       %.6g\n", delta * delta);
    printf("# mean agent density N m / (2a)^2  %.6g\n", s.count * s.mass / area);
    double number_density = s.count / area;
    double r_nu = sqrt(s.neighbours / (M_PI * number_density));
    double h_exp = taxis_scene_expected_zone_radius(&s);
    printf("# zone radius at the mean density  %.6g (the disc holding nu = %d others); "
           "with h_min = %g: %.6g, about %.0f others in a zone\n",
           r_nu, s.neighbours, s.h_min, h_exp, M_PI * h_exp * h_exp * number_density);
    if (s.scheme == TAXIS_SCHEME_NETLOGO) {
        printf("# signal scheme netlogo: per step keep 1-Ds = %g, give Ds/8 = %g to each neighbour, "
               "evaporate factor 1-beta = %g (stable for 0 <= Ds, beta <= 1)\n",
               1.0 - s.signal_diffusivity, s.signal_diffusivity / 8.0, 1.0 - s.evaporation);
        if (s.deposit == TAXIS_DEPOSIT_PATCH)
            printf("# signal deposit patch: each patch holding agents gains alpha max u_i = %g max u_i "
                   "once a step, however many agents it holds\n", s.production);
        else
            printf("# signal deposit agent: each agent adds alpha u_i = %g u_i to its patch "
                   "(a patch of k agents gains about k alpha u)\n", s.production);
    } else {
        int k = taxis_scene_pde_substeps(&s);
        printf("# signal scheme pde: dt Ds / delta^2 = %.6g; sub-steps k = %d, "
               "(dt/k) Ds / delta^2 = %.6g <= 1/4; evaporate factor 1 - beta dt = %g\n",
               s.dt * s.signal_diffusivity / (delta * delta), k,
               s.dt / k * s.signal_diffusivity / (delta * delta), 1.0 - s.evaporation * s.dt);
        printf("# signal deposit pde: s_p += dt alpha (mass on p) / vol_p (a patch density)\n");
    }
    if (s.detection) {
        printf("# threshold theta before learning  %.6g (lambda rho nu)\n", taxis_scene_theta(&s, 0));
        if (s.learning)
            printf("# threshold theta while learning   %.6g (nu (lambda rho + rho'))\n",
                   taxis_scene_theta(&s, 1));
    } else {
        printf("# detection off (theta would be %.6g)\n", taxis_scene_theta(&s, 0));
    }
    long frames = s.render ? s.steps / s.every + 1 : 0;
    printf("# frames                           %ld (%dx%d, every %ld steps)\n", frames, s.width,
           s.height, s.every);
    struct taxis_view v;
    if (taxis_scene_view(&s, &v))
        printf("# view                             %d x %d patches from (%d, %d): centre (%g, %g), "
               "half width %g, zoom %g\n", v.nv, v.nv, v.ix0, v.iy0, v.cx, v.cy, v.half, v.zoom);
    return 0;
}
