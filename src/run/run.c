/* run: `taxis run` and `taxis info`. The pipeline reads top to bottom in
 * taxis_run: scene -> simulation -> step -> data files and snapshot; the
 * snapshot is drawn on a thread of its own (renderstage.h) and the frame
 * written as PNG and video on writer threads (framequeue.h), each stage
 * overlapping the next steps. */
#define _GNU_SOURCE /* realpath */
#include "run.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <omp.h>
#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "model/safefile.h"
#include "model/team.h"
#include "model/util.h"
#include "framequeue.h"
#include "joinshares.h"
#include "figure/figure.h"
#include "progress.h"
#include "reference.h"
#include "drawcheck.h"
#include "renderstage.h"
#include "io/file.h"
#include "rundir.h"
#include "io/checkpoint_internal.h"
#include "io/runfiles.h"
#include "model/detect_internal.h"
#include "media/image.h"
#include "io/output.h"
#include "render/renderer.h"
#include "render/text.h"
#include "scene/scene_internal.h"
#include "taxis/sim.h"
#include "media/video.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Set by SIGINT or SIGTERM (a lock-free atomic may be stored from a signal
 * handler) and polled by the simulation inside its steps (sim.h), as well
 * as read here between them. */
static atomic_int interrupted = 0;

static void on_signal(int sig)
{
    (void)sig;
    atomic_store_explicit(&interrupted, 1, memory_order_relaxed);
}

/* ---- scene loading shared by run and info -------------------------------- */

static int load_scene(const struct taxis_run_args *a, struct taxis_scene *s)
{
    char err[TAXIS_MSG_MAX];
    if (taxis_scene_load(s, a->scene, a->sets, a->nsets, err, sizeof err) != 0) {
        fprintf(stderr, "taxis: %s\n", err);
        return 2;
    }
    return 0;
}

/* ---- taxis run ----------------------------------------------------------- */

enum run_status { RUN_DONE, RUN_INTERRUPTED, RUN_FAILED };
static const char *const status_name[] = { "done", "interrupted", "failed" };

/* Everything a run opens, closed in one place (run_close) and freed in
 * another (run_free), whatever happened. */
struct run {
    const struct taxis_run_args *a;
    struct taxis_scene scene;
    char dir[1024], frames_dir[1100];
    struct taxis_sim *sim;
    struct taxis_output out;
    int out_open;
    struct taxis_render_options ro;
    struct taxis_renderstage *stage; /* NULL: nothing drawn */
    struct taxis_framequeue *frames; /* NULL: no frame written or compared */
    struct taxis_video *video;       /* NULL: no movie */
    struct taxis_figure *fig;        /* NULL: no montage */
    long nframes;
    char refdir[1024];                   /* --reference's folder of frames */
    long ref_unmade;                     /* reference frames the run did not make */
    long first_step;                     /* 0, or the step after the one resumed from */
    struct taxis_run_marks resume_marks; /* what the checkpoint resumed from recorded */
    struct taxis_checkpoint held;        /* the last state the movie can go on from */
    long held_frames;                    /* the frames handed on by then */
    struct taxis_checkpoint writing;     /* a copy of it, being written on its own thread */
    pthread_t ck_thread;
    int ck_busy, ck_rc; /* the thread runs; what it returned */
    char ck_path[TAXIS_FILE_MAX], ck_err[1024];
    int checkpoints;   /* written */
    int movie_refused; /* a resume found the movie short or not this run's */
    int part_way;      /* interrupted inside a step or a snapshot: the state
                                           is half a step, never captured */
    enum run_status status;
    char err[TAXIS_MSG_MAX]; /* why it failed: the first failure */
    /* The watchdog (below): mu is held by the main thread whenever it
     * touches the files, so the watchdog can close them only while the
     * main thread is inside a step; closing: the main thread has begun
     * to close them itself. */
    pthread_mutex_t mu;
    pthread_t watchdog;
    int watching, closing, stepped;
    struct taxis_progress prog;
    int lock;     /* the run folder's lock (rundir.h), or -1 */
    int resuming; /* from a checkpoint (--resume, a checkpoint there) */
    /* what a checkpoint records for a resume to check it keeps: the CSV
     * files' first bytes and their CRC-32, followed as they grow; the
     * init file's hash */
    struct taxis_prefix logs[3];
    long init_hash;
    struct taxis_join_shares shares; /* of the joins so far (a resume's earlier ones too) */
};

static void run_fail(struct run *r, const char *why)
{
    if (r->status == RUN_FAILED) return;
    snprintf(r->err, sizeof r->err, "%s", why);
    r->status = RUN_FAILED;
}

static int is_montage_step(const struct taxis_scene *s, long step)
{
    for (int k = 0; k < s->nmontage; k++)
        if (s->montage_steps[k] == step) return 1;
    return 0;
}

/* The output directory, the resolved scene and the CSV files (on a
 * resume: the CSV files cut to the checkpoint's lengths). */
static int open_data(struct run *r)
{
    char path[TAXIS_FILE_MAX];
    if (taxis_mkdirs(r->dir, r->err, sizeof r->err)) return -1;
    struct taxis_file tf;
    taxis_runfile_path(path, sizeof path, r->dir, TAXIS_RUNFILE_SCENE, 0);
    if (taxis_file_open(&tf, path, r->err, sizeof r->err)) return -1;
    taxis_scene_write(taxis_sim_scene(r->sim), tf.f);
    if (taxis_file_commit(&tf, r->err, sizeof r->err)) return -1;
    const struct taxis_run_marks *m = &r->resume_marks;
    const long bytes[TAXIS_OUTPUT_STREAMS] = { m->series_bytes, m->structures_bytes, m->events_bytes,
                                               m->joins_bytes };
    const int columns = (r->scene.model.detection ? TAXIS_OUTPUT_DETECTION : 0) |
                        (r->scene.model.differentiation ? TAXIS_OUTPUT_DIFFERENTIATION : 0);
    if (r->resuming ? taxis_output_resume(&r->out, r->dir, columns, bytes, r->err, sizeof r->err)
                    : taxis_output_open(&r->out, r->dir, columns, r->err, sizeof r->err))
        return -1;
    r->out_open = 1;
    return 0;
}

/* What the checkpoint resumed from recorded of the movie's frames it
 * keeps (-1: nothing, a checkpoint written without a movie so far). */
static long movie_crc(const struct run *r)
{
    const struct taxis_run_marks *m = &r->resume_marks;
    return m->movie_frames > 0 && m->movie_frames == r->nframes ? m->movie_crc : -1;
}

static int open_video(struct run *r)
{
    const struct taxis_scene *s = &r->scene;
    struct taxis_video_params vp = { .width = s->width,
                                     .height = s->height,
                                     .fps = s->fps,
                                     .crf = s->crf,
                                     .preset = s->preset,
                                     .codec = s->codec };
    char path[TAXIS_FILE_MAX], note[512] = "";
    taxis_runfile_path(path, sizeof path, r->dir, TAXIS_RUNFILE_MOVIE, 0);
    r->video = r->resuming ? taxis_video_resume(path, &vp, r->nframes, movie_crc(r), note, sizeof note,
                                                r->err, sizeof r->err)
                           : taxis_video_open(path, &vp, note, sizeof note, r->err, sizeof r->err);
    if (!r->video) {
        r->movie_refused = r->resuming;
        return -1;
    }
    if (note[0] && !r->a->quiet) fprintf(stderr, "taxis: %s\n", note);
    return 0;
}

/* The renderer first (in its thread): a shader or context error stops the
 * run before the movie is opened. Then the frames' writers and the
 * montage. */
static int open_drawing(struct run *r)
{
    const struct taxis_scene *s = &r->scene;
    const struct taxis_run_args *a = r->a;
    const int framing = s->png || s->video || a->reference;
    if (!s->render || !(framing || s->nmontage)) return 0;
    /* the paths layer's trails, from the first step this run makes (a
     * resumed run's checkpoint holds those of the steps before it) */
    if ((s->layers & TAXIS_LAYER_PATHS) && taxis_sim_keep_trails(r->sim, s->paths_length) != 0) {
        snprintf(r->err, sizeof r->err, "out of memory for the paths layer's trails");
        return -1;
    }
    taxis_render_options_from_scene(&r->ro, s);
    r->ro.interrupt = &interrupted; /* frames can take seconds: no waiting for one then */
    r->stage = taxis_renderstage_start(&r->ro, a->threads, r->sim, r->err, sizeof r->err);
    if (!r->stage) return -1;
    struct taxis_framequeue_params fp = {
        .width = s->width, .height = s->height, .reference = a->reference ? r->refdir : NULL, .tol = a->tol
    };
    if (s->png || a->reference) {
        taxis_runfile_path(r->frames_dir, sizeof r->frames_dir, r->dir, TAXIS_RUNFILE_FRAMES, 0);
        if (taxis_mkdirs(r->frames_dir, r->err, sizeof r->err)) return -1;
        fp.frames_dir = s->png ? r->frames_dir : NULL;
    }
    /* the movie may be the first file of the run (render.png: false) */
    if (s->video && (taxis_mkdirs(r->dir, r->err, sizeof r->err) || open_video(r))) return -1;
    fp.video = r->video;
    if (s->nmontage && !(r->fig = taxis_figure_create(s, s->width, s->height))) {
        snprintf(r->err, sizeof r->err, "out of memory for the figure");
        return -1;
    }
    /* a resumed run's montage: the snapshots taken before its checkpoint */
    for (int k = 0; r->fig && k < r->resume_marks.npanels; k++)
        if (taxis_figure_capture(r->fig, r->resume_marks.panels[k]) != 0) {
            snprintf(r->err, sizeof r->err, "out of memory for a montage panel");
            return -1;
        }
    taxis_run_marks_free(&r->resume_marks);
    if (framing && !(r->frames = taxis_framequeue_start(&fp, r->err, sizeof r->err))) return -1;
    return 0;
}

/* --reference DIR: a folder of frames, or a run folder (its frames/),
 * holding frames -- or, to be updated, not there yet -- and frames to
 * compare it with. 0, or -1 with the message printed. */
static int check_reference(struct run *r)
{
    const struct taxis_run_args *a = r->a;
    char e[1800];
    if (taxis_frames_resolve(a->reference, r->refdir, sizeof r->refdir, a->update_reference, e, sizeof e)) {
        fprintf(stderr, "taxis: --reference: %s\n", e);
        return -1;
    }
    if (!r->scene.render || (a->update_reference && !r->scene.png)) {
        fprintf(stderr, "taxis: --reference%s: the scene draws no frame%s (render.enabled%s)\n",
                a->update_reference ? " with --update-reference" : "", a->update_reference ? " file" : "",
                a->update_reference ? ", render.png" : "");
        return -1;
    }
    return 0;
}

/* Installed before anything is read or written, so that SIGINT or SIGTERM
 * at any moment leaves finished files (exit 130), never .part ones. With
 * SA_RESTART a signal does not fail a write in flight on another thread. */
void taxis_run_catch_signals(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sa.sa_flags = SA_RESTART;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}

/* Step 0 prepares the state (zones, densities, velocities); every later
 * step advances it by dt. Called without r->mu: only the state changes.
 * 0, -1 failed, TAXIS_SIM_INTERRUPTED (the signal came inside the step). */
static int advance(struct run *r, long step)
{
    if (step == 0) return taxis_sim_prepare(r->sim, r->err, sizeof r->err);
    return taxis_sim_step(r->sim, r->err, sizeof r->err);
}

/* The step's row of the series (and its events, its warning). */
static int record(struct run *r, long step)
{
    if (step == 0) return 0;
    if (taxis_sim_warning(r->sim)[0]) {
        if (!r->a->quiet) fprintf(stderr, "\ntaxis: %s\n", taxis_sim_warning(r->sim));
        taxis_sim_warning_clear(r->sim);
    }
    if (taxis_output_series(&r->out, taxis_sim_stats(r->sim)) || taxis_output_events(&r->out, r->sim) ||
        taxis_output_joins(&r->out, r->sim)) {
        const struct taxis_file *f = r->out.series.err_no   ? &r->out.series
                                     : r->out.events.err_no ? &r->out.events
                                                            : &r->out.joins;
        snprintf(r->err, sizeof r->err, "step %ld: writing %s failed: %s", step, f->path,
                 strerror(f->err_no ? f->err_no : EIO));
        return -1;
    }
    size_t nj;
    const struct taxis_join *joins = taxis_sim_joins(r->sim, &nj);
    taxis_join_shares_add(&r->shares, joins, nj);
    return 0;
}

/* The particle and link dumps, and the structures' rows. */
static int write_dumps(struct run *r, long step)
{
    const struct taxis_scene *s = &r->scene;
    const int dump = s->dump_every > 0 && step % s->dump_every == 0;
    if (dump && taxis_output_dump(&r->out, r->sim, r->err, sizeof r->err)) {
        char e[sizeof r->err - 32];
        snprintf(e, sizeof e, "%.2000s", r->err);
        snprintf(r->err, sizeof r->err, "step %ld: %s", step, e);
        return -1;
    }
    if (step > 0 && (dump || (s->dump_every == 0 && step % s->every == 0)) &&
        taxis_output_structures(&r->out, r->sim)) {
        snprintf(r->err, sizeof r->err, "step %ld: writing %s failed: %s", step, r->out.structures.path,
                 strerror(r->out.structures.err_no));
        return -1;
    }
    return 0;
}

/* A snapshot for the renderer, on frame and montage steps. -1 failed,
 * TAXIS_SIM_INTERRUPTED. */
static int hand_over(struct run *r, long step)
{
    const int frame = r->frames && step % r->scene.every == 0;
    const int capture = r->fig && is_montage_step(&r->scene, step);
    if (!frame && !capture) return 0;
    struct taxis_snapshot *snap = taxis_renderstage_acquire(r->stage);
    if (!snap) return TAXIS_SIM_INTERRUPTED;
    const int rc = taxis_frame_snapshot(r->sim, snap);
    if (rc == TAXIS_SIM_INTERRUPTED) return rc; /* the snapshot is not drawn */
    if (rc != 0) {
        snprintf(r->err, sizeof r->err, "step %ld: out of memory for the snapshot", step);
        return -1;
    }
    /* The montage keeps a copy of the snapshot and draws its panels at the
     * end with one colour range and no overlays (figure.h). */
    if (capture && taxis_figure_capture(r->fig, snap) != 0) {
        snprintf(r->err, sizeof r->err, "step %ld: out of memory for a montage panel", step);
        return -1;
    }
    /* a montage step without a frame is drawn all the same, so that the
     * renderer sees every snapshot it saw before */
    if (taxis_renderstage_commit(r->stage, frame ? r->frames : NULL, r->err, sizeof r->err)) return -1;
    if (frame) r->nframes++;
    return 0;
}

/* ---- checkpoints ---------------------------------------------------------- */

/* Whether a run could go on from now: always without a movie; with one,
 * where it holds whole GOPs (taxis_video_resume). */
static int resumable(const struct run *r) { return !r->video || r->nframes % r->scene.fps == 0; }

/* The CSV files' prefixes followed up to their lengths now (bytes), their
 * rows flushed first. (Not the movie's: how much of it is on the disk at
 * a step depends on the writer threads, and a checkpoint is the same
 * bits whatever the timing.) 0, or -1. */
static int follow_prefixes(struct run *r, const long bytes[3])
{
    const struct taxis_file *f[3] = { &r->out.series, &r->out.structures, &r->out.events };
    if (taxis_output_flush(&r->out) != 0) {
        snprintf(r->err, sizeof r->err, "step %ld: writing the CSV files failed",
                 taxis_sim_steps_done(r->sim));
        return -1;
    }
    for (int k = 0; k < 3; k++)
        if (taxis_prefix_extend(&r->logs[k], f[k]->part, bytes[k]) != 0) {
            snprintf(r->err, sizeof r->err, "%s: cannot read it back for the checkpoint", f[k]->part);
            return -1;
        }
    return 0;
}

/* The pipeline's marks now (the CSV files flushed and their prefixes
 * followed). 0, or -1. */
static int marks_now(struct run *r, struct taxis_run_marks *m)
{
    long bytes[TAXIS_OUTPUT_STREAMS];
    taxis_output_lengths(&r->out, bytes);
    if (follow_prefixes(r, bytes) != 0) return -1;
    *m = (struct taxis_run_marks){ .frames = r->nframes,
                                   .series_bytes = bytes[0],
                                   .structures_bytes = bytes[1],
                                   .events_bytes = bytes[2],
                                   .joins_bytes = bytes[3],
                                   .series_crc = (long)r->logs[0].crc,
                                   .structures_crc = (long)r->logs[1].crc,
                                   .events_crc = (long)r->logs[2].crc,
                                   .init_hash = r->init_hash };
    m->panels = taxis_figure_snapshots(r->fig, &m->npanels);
    return 0;
}

/* The state now and the pipeline's marks, into c. */
static int capture(struct run *r, struct taxis_checkpoint *c)
{
    struct taxis_run_marks m;
    if (marks_now(r, &m) != 0) return -1;
    if (c == &r->held) r->held_frames = r->nframes;
    return taxis_checkpoint_capture(c, r->sim, &m, r->err, sizeof r->err);
}

static void *checkpoint_main(void *arg)
{
    struct run *r = arg;
    r->ck_rc = taxis_checkpoint_write(&r->writing, r->ck_path, r->ck_err, sizeof r->ck_err);
    return NULL;
}

/* Wait for the checkpoint being written. -1: it failed (r->err says why). */
static int checkpoint_join(struct run *r)
{
    if (!r->ck_busy) return 0;
    pthread_join(r->ck_thread, NULL);
    r->ck_busy = 0;
    if (r->ck_rc == 0) return 0;
    snprintf(r->err, sizeof r->err, "%s", r->ck_err);
    return -1;
}

/* The CRC-32 of the movie's packets of its first `frames` frames, into
 * *crc, once the frame queue has written them: a resume copies them only
 * from the movie they came from. 1, or 0 when there is no movie or no
 * frame to record. */
static int movie_mark(struct run *r, long frames, uint32_t *crc)
{
    return r->video && frames > 0 && taxis_video_crc(r->video, frames, crc) == 0;
}

/* DIR/checkpoint: the latest state the run can go on from -- now, or with
 * a movie the end of its last whole GOP, kept since (re-run on resume) --
 * once every frame and row it counts is in its file. The file is written
 * (and fsync'ed, which waits for the disk) on a thread of its own while
 * the steps go on, from a copy; `wait`: here, at the end. */
static int write_checkpoint(struct run *r, int wait)
{
    /* at the end, of the state now: straight from it into the file, as a
     * checkpoint held in memory is 72 B an agent and more */
    const int stream = wait && !r->part_way && resumable(r);
    if (!stream && !r->part_way && resumable(r) && capture(r, &r->held) != 0) return -1;
    if (!stream && !r->held.buf) return 0; /* the movie's first GOP is not whole yet */
    if (r->stage) taxis_renderstage_drain(r->stage);
    /* interrupted with frames not drawn: a checkpoint now would count them
     * (the one written last stays) */
    if (r->stage && taxis_renderstage_dropped(r->stage)) return 0;
    if (r->frames) taxis_framequeue_drain(r->frames);
    if (taxis_output_flush(&r->out) != 0) {
        snprintf(r->err, sizeof r->err, "step %ld: writing the CSV files failed",
                 taxis_sim_steps_done(r->sim));
        return -1;
    }
    if (checkpoint_join(r) != 0) return -1;
    taxis_runfile_path(r->ck_path, sizeof r->ck_path, r->dir, TAXIS_RUNFILE_CHECKPOINT, 0);
    if (wait) {
        /* here and now, no copy: the steps are over */
        taxis_checkpoint_release(&r->writing);
        struct taxis_run_marks m = { 0 };
        uint32_t crc;
        if (stream) {
            taxis_checkpoint_release(&r->held);
            if (marks_now(r, &m) != 0) return -1;
            if (movie_mark(r, r->nframes, &crc)) {
                m.movie_frames = r->nframes;
                m.movie_crc = crc;
            }
        } else if (movie_mark(r, r->held_frames, &crc) &&
                   taxis_checkpoint_set_movie(&r->held, r->held_frames, crc) != 0) {
            snprintf(r->err, sizeof r->err, "the checkpoint holds no marks");
            return -1;
        }
        r->checkpoints++;
        r->ck_rc = stream ? taxis_checkpoint_write_now(r->sim, &m, r->ck_path, r->ck_err, sizeof r->ck_err)
                          : taxis_checkpoint_write(&r->held, r->ck_path, r->ck_err, sizeof r->ck_err);
        if (r->ck_rc == 0) return 0;
        snprintf(r->err, sizeof r->err, "%s", r->ck_err);
        return -1;
    }
    struct taxis_checkpoint *w = &r->writing;
    if (w->cap < r->held.len) {
        unsigned char *b = realloc(w->buf, r->held.len);
        if (!b) {
            snprintf(r->err, sizeof r->err, "out of memory for a copy of the checkpoint");
            return -1;
        }
        w->buf = b;
        w->cap = r->held.len;
    }
    memcpy(w->buf, r->held.buf, r->held.len);
    w->len = r->held.len;
    w->step = r->held.step;
    uint32_t crc;
    if (movie_mark(r, r->held_frames, &crc) && taxis_checkpoint_set_movie(w, r->held_frames, crc) != 0) {
        snprintf(r->err, sizeof r->err, "the checkpoint holds no marks");
        return -1;
    }
    r->checkpoints++;
    if (pthread_create(&r->ck_thread, NULL, checkpoint_main, r) == 0) {
        r->ck_busy = 1;
        return 0;
    }
    r->ck_rc = taxis_checkpoint_write(w, r->ck_path, r->ck_err, sizeof r->ck_err);
    if (r->ck_rc == 0) return 0;
    snprintf(r->err, sizeof r->err, "%s", r->ck_err);
    return -1;
}

/* After a step's files and frame: keep the state where the movie closed a
 * GOP, and write a checkpoint every output.checkpoint_every steps. */
static int after_step(struct run *r, long step, long frames_before)
{
    if (r->video && r->nframes > frames_before && resumable(r) && capture(r, &r->held) != 0) return -1;
    const long every = r->scene.checkpoint_every;
    if (every > 0 && step > 0 && step % every == 0 && step < r->scene.model.steps)
        return write_checkpoint(r, 0);
    return 0;
}

/* Drain and close whatever was opened: every finished frame, a playable
 * movie and the data files stay. */
static void run_close(struct run *r)
{
    char e[TAXIS_MSG_MAX];
    if (r->stage && taxis_renderstage_finish(r->stage, e, sizeof e)) run_fail(r, e);
    if (r->frames && taxis_framequeue_finish(r->frames, e, sizeof e)) run_fail(r, e);
    if (r->video && taxis_video_close(r->video, e, sizeof e)) {
        fprintf(stderr, "taxis: movie: %s\n", e);
        run_fail(r, e);
    }
    r->video = NULL;
    if (r->out_open && taxis_output_close(&r->out, e, sizeof e)) {
        fprintf(stderr, "taxis: %s\n", e);
        run_fail(r, e);
    }
    r->out_open = 0;
}

static void report_reference(struct run *r);

/* The summary's line on the joins: the paper's path kinds counted. */
static void report_joins(const struct taxis_join_shares *sh)
{
    fprintf(stderr, "taxis: joins: %ld (%ld from another structure)", sh->joins, sh->from_other);
    if (sh->joins)
        fprintf(stderr,
                "; the structure joined was the closest perceived in %.1f %%, the youngest in %.1f %%, "
                "the least dense in %.1f %%, the smallest in %.1f %% (joins.csv)",
                100 * taxis_join_share(sh, 0), 100 * taxis_join_share(sh, 1), 100 * taxis_join_share(sh, 2),
                100 * taxis_join_share(sh, 3));
    fprintf(stderr, "\n");
}

/* After the steps: the montage, the plots and the summary lines. */
static void run_report(struct run *r, struct taxis_progress *prog)
{
    const struct taxis_scene *s = &r->scene;
    const struct taxis_run_args *a = r->a;
    char path[TAXIS_FILE_MAX], e[1024];
    if (r->fig && r->status == RUN_DONE) {
        taxis_runfile_path(path, sizeof path, r->dir, TAXIS_RUNFILE_FIGURE, 0);
        /* a figure asked for and not made fails the run (exit 1) */
        if (taxis_figure_write(r->fig, path, e, sizeof e)) {
            char why[TAXIS_DIR_MAX];
            snprintf(why, sizeof why, "figure: %s", e);
            run_fail(r, why);
        }
    }
    if (s->plots && s->render) {
        taxis_runfile_path(path, sizeof path, r->dir, TAXIS_RUNFILE_SERIES, 0);
        if (taxis_plot_series(path, r->dir, s->name, s->model.count, s->font, e, sizeof e)) {
            char why[TAXIS_DIR_MAX];
            snprintf(why, sizeof why, "plots: %s", e);
            run_fail(r, why);
        }
    }
    taxis_progress_end(prog, taxis_sim_steps_done(r->sim), r->nframes, status_name[r->status]);
    if (s->model.detection && !a->quiet) report_joins(&r->shares);
    if (a->timing && r->nframes) {
        double png, video;
        taxis_framequeue_seconds(r->frames, &png, &video);
        fprintf(stderr, "taxis: per frame: render %.2f ms, png %.2f ms, encode %.2f ms\n",
                1e3 * taxis_renderstage_seconds(r->stage) / r->nframes, 1e3 * png / r->nframes,
                1e3 * video / r->nframes);
    }
    if (a->reference) report_reference(r);
}

/* --reference: the reference frames that the run did not make (a frame is
 * made every render.every steps up to the last step done), then the
 * summary; with --update-reference the run's frames replace the
 * reference's. */
static void report_reference(struct run *r)
{
    const struct taxis_run_args *a = r->a;
    const struct taxis_reference_summary none = { 0 },
                                         *ref = r->frames ? taxis_framequeue_reference(r->frames) : &none;
    long *steps = NULL, n;
    char e[1800];
    n = taxis_frames_list(r->refdir, &steps, e, sizeof e);
    for (long k = 0; k < n; k++) {
        const long st = steps[k];
        if (st % r->scene.every || st > taxis_sim_steps_done(r->sim) || !r->frames) {
            if (!a->update_reference)
                fprintf(stderr,
                        "taxis: reference %s/%06ld.png: missing: the run made no frame of "
                        "step %ld\n",
                        r->refdir, st, st);
            r->ref_unmade++;
        }
    }
    free(steps);
    fprintf(stderr, "taxis: reference %s: %ld frames compared, %ld failed, %ld missing", r->refdir,
            ref->compared, ref->failed, ref->missing + r->ref_unmade);
    if (ref->compared)
        fprintf(stderr, "; worst frame %06ld: psnr %.2f dB, ssim %.5f, max diff %d, %.4f%% pixels differ",
                ref->worst_step, ref->worst.psnr, ref->worst.ssim, ref->worst.max_diff,
                100.0 * ref->worst.fraction);
    fprintf(stderr, "\n");
    if (a->update_reference && r->status == RUN_DONE) {
        long copied, removed;
        if (taxis_frames_update(r->frames_dir, r->refdir, &copied, &removed, e, sizeof e)) {
            fprintf(stderr, "taxis: --update-reference: %s\n", e);
            run_fail(r, e);
        } else {
            fprintf(stderr, "taxis: reference %s updated: %ld frames written, %ld removed\n", r->refdir,
                    copied, removed);
        }
    }
}

/* 0 done, 1 failed (or frames unlike the reference), 130 interrupted. */
static int run_exit_status(const struct run *r)
{
    if (r->status == RUN_FAILED) return 1;
    if (r->status == RUN_INTERRUPTED) return 130;
    if (!r->a->reference || r->a->update_reference) return 0;
    const struct taxis_reference_summary *ref = r->frames ? taxis_framequeue_reference(r->frames) : NULL;
    return !ref || ref->failed || ref->compared == 0 || r->ref_unmade;
}

static void run_free(struct run *r)
{
    checkpoint_join(r);
    taxis_checkpoint_release(&r->held);
    taxis_checkpoint_release(&r->writing);
    taxis_renderstage_free(r->stage); /* before the queue whose slots it draws into */
    taxis_framequeue_free(r->frames);
    taxis_figure_free(r->fig);
    taxis_run_marks_free(&r->resume_marks);
    taxis_sim_free(r->sim);
    if (r->lock >= 0) close(r->lock); /* the folder is given back last */
    r->lock = -1;
}

/* path made absolute and free of links, as far as it exists (the rest
 * appended as given): 0, or -1. */
static int resolve_path(const char *path, char *out, size_t len)
{
    char head[PATH_MAX], real[PATH_MAX];
    if ((size_t)snprintf(head, sizeof head, "%s", path) >= sizeof head) return -1;
    const char *tail = "";
    while (!realpath(head, real)) {
        char *slash = strrchr(head, '/');
        if (slash == head)
            return (size_t)snprintf(out, len, "%s", path) < len ? 0 : -1; /* "/" alone exists */
        if (!slash) { /* nothing of it exists: it is in the working folder */
            if (!realpath(".", real)) return -1;
            return (size_t)snprintf(out, len, "%s/%s", real, path) < len ? 0 : -1;
        }
        *slash = 0;
        tail = path + (slash - head);
    }
    return (size_t)snprintf(out, len, "%s%s", real, tail) < len ? 0 : -1;
}

/* Whether the reference's frames lie in the run's folder: the run would
 * replace (--force) or write the frames it compares with. 1 with the
 * message printed. */
static int reference_inside(const struct run *r)
{
    char ref[PATH_MAX + 64], dir[PATH_MAX + 64];
    if (resolve_path(r->refdir, ref, sizeof ref) || resolve_path(r->dir, dir, sizeof dir)) return 0;
    const size_t n = strlen(dir);
    if (strncmp(ref, dir, n) != 0 || (ref[n] != '/' && ref[n] != 0 && strcmp(dir, "/") != 0)) return 0;
    fprintf(stderr,
            "taxis: --reference %s: inside the run's folder %s, which this run %s: the frames would "
            "be compared with themselves; copy the reference elsewhere\n",
            r->a->reference, r->dir, r->a->force ? "replaces (--force)" : "writes");
    return 1;
}

/* What the run reads once it draws (drawcheck.h), checked before anything
 * is written: 0, or the exit status (2 a wrong file, 1 no GL) with the
 * message printed after prefix. */
static int check_drawing(struct run *r, const char *prefix)
{
    const int rc = taxis_run_check_drawing(&r->scene, r->a->reference != NULL, r->err, sizeof r->err);
    if (rc) fprintf(stderr, "taxis: %s%s\n", prefix, r->err);
    return rc;
}

/* A new run: the scene and its state at step 0; the folder refused (2)
 * if it holds an earlier run's files, unless --force clears them. */
static int begin_new(struct run *r)
{
    const struct taxis_run_args *a = r->a;
    int rc = load_scene(a, &r->scene);
    if (rc || (rc = check_drawing(r, ""))) return rc;
    /* the reference is checked before anything is run or written */
    if (a->reference && check_reference(r)) return 2;
    /* The simulation first: a bad init file is a scene error (exit 2),
     * reported before anything is written; no memory for it is exit 1. */
    r->sim = taxis_sim_create(&r->scene, r->err, sizeof r->err);
    if (!r->sim) {
        const int oom = errno == ENOMEM;
        fprintf(stderr, "taxis: %s\n", r->err);
        return oom ? 1 : 2;
    }
    r->scene.model.count = taxis_sim_scene(r->sim)->model.count; /* an init file fixes the count */
    if (r->scene.model.init == TAXIS_INIT_FILE) r->init_hash = taxis_file_hash(r->scene.model.init_file);
    if (a->out) snprintf(r->dir, sizeof r->dir, "%s", a->out);
    else snprintf(r->dir, sizeof r->dir, "out/%s", r->scene.name);
    /* one process owns the folder: the lock before anything in it is read,
     * cleared or written */
    if (taxis_mkdirs(r->dir, r->err, sizeof r->err)) {
        fprintf(stderr, "taxis: %s\n", r->err);
        return 1;
    }
    if ((r->lock = taxis_rundir_lock(r->dir, r->err, sizeof r->err)) < 0) {
        fprintf(stderr, "taxis: %s\n", r->err);
        return 2;
    }
    if (a->reference && reference_inside(r)) return 2;
    char what[64];
    if (taxis_rundir_holds_run(r->dir, what, sizeof what)) {
        if (!a->force) {
            fprintf(stderr,
                    "taxis: %s already holds a run's files (%s): add --force to replace "
                    "them, or continue that run with --resume %s\n",
                    r->dir, what, r->dir);
            return 2;
        }
        if (taxis_rundir_clear(r->dir, r->err, sizeof r->err) != 0) {
            fprintf(stderr, "taxis: --force: %s\n", r->err);
            return 1;
        }
    }
    return 0;
}

/* Whether the checkpoint holds the montage's snapshots of the steps
 * before it, one a figure.steps step, in the order the run that never
 * stopped took them (only a run that draws takes them). */
static int resume_montage(const struct run *r)
{
    const struct taxis_scene *s = &r->scene;
    const struct taxis_run_marks *m = &r->resume_marks;
    int want = 0;
    for (int k = 0; s->render && k < s->nmontage; k++) {
        int again = 0; /* a step listed twice is taken once */
        for (int j = 0; j < k; j++) again |= s->montage_steps[j] == s->montage_steps[k];
        want += !again && s->montage_steps[k] < r->first_step;
    }
    if (want != m->npanels) return 0;
    for (int k = 0; k < m->npanels; k++) {
        const long step = m->panels[k]->step;
        if (!is_montage_step(s, step) || step >= r->first_step || (k > 0 && step <= m->panels[k - 1]->step))
            return 0;
    }
    return 1;
}

/* The file a resume goes on with: NAME.part if a run was writing it,
 * else NAME. */
static void stream_path(const char *dir, enum taxis_runfile_id id, char *path, size_t len)
{
    struct stat st;
    snprintf(path, len, "%s/%s.part", dir, taxis_runfiles[id].name);
    if (lstat(path, &st) != 0) taxis_runfile_path(path, len, dir, id, 0);
}

/* The last step that DIR/series.csv (or the .part a stopped run left) has
 * a whole row of (-1: none): how far the run went past its checkpoint. */
static long series_last_step(const char *dir)
{
    char path[1200], line[512];
    stream_path(dir, TAXIS_RUNFILE_SERIES, path, sizeof path); /* .part: a run stopped while writing it */
    FILE *f = fopen(path, "r");
    if (!f) return -1;
    long last = -1;
    while (fgets(line, sizeof line, f)) {
        char *end;
        long v = strtol(line, &end, 10);
        if (end != line && *end == ',' && strchr(end, '\n')) last = v;
    }
    fclose(f);
    return last;
}

/* "resuming DIR from step N of M", and the steps done after the checkpoint
 * that are run again (a checkpoint with a movie is kept at the movie's last
 * whole second, where it can go on from). */
static void say_resuming(const struct run *r, long last)
{
    long from = taxis_sim_steps_done(r->sim);
    fprintf(stderr, "taxis: resuming %s from step %ld of %ld", r->dir, from, r->scene.model.steps);
    if (last > from)
        fprintf(stderr, "; steps %ld-%ld (%ld) are run again, from %s", from + 1, last, last - from,
                r->scene.video ? "the movie's last whole second" : "the last checkpoint");
    fputc('\n', stderr);
}

/* Whether a run file the checkpoint counts on is there. 0, or -1 with err. */
static int kept_file(struct run *r, enum taxis_runfile_id id, long step)
{
    char path[1300];
    struct stat st;
    taxis_runfile_path(path, sizeof path, r->dir, id, step);
    if (lstat(path, &st) == 0 && S_ISREG(st.st_mode)) return 0;
    snprintf(r->err, sizeof r->err, "%s: missing, though the checkpoint (step %ld) counts it", path,
             taxis_sim_steps_done(r->sim));
    return -1;
}

/* What a resume keeps is what the checkpoint recorded: the CSV files'
 * first bytes (their CRC-32), the frames and dumps of the
 * steps before it, the init file's contents if it is still there (a run
 * whose init file is gone goes on from the checkpoint's agents). 0, or -1
 * with r->err. */
static int check_kept(struct run *r)
{
    const struct taxis_run_marks *m = &r->resume_marks;
    const struct taxis_scene *s = &r->scene;
    static const enum taxis_runfile_id logs[3] = { TAXIS_RUNFILE_SERIES, TAXIS_RUNFILE_STRUCTURES_CSV,
                                                   TAXIS_RUNFILE_EVENTS };
    const long bytes[3] = { m->series_bytes, m->structures_bytes, m->events_bytes };
    const long crcs[3] = { m->series_crc, m->structures_crc, m->events_crc };
    char path[1200];
    for (int k = 0; k < 3; k++) {
        r->logs[k] = (struct taxis_prefix){ bytes[k], (unsigned long)crcs[k] & 0xffffffffUL };
        stream_path(r->dir, logs[k], path, sizeof path);
        if (taxis_prefix_check(path, &r->logs[k], r->err, sizeof r->err) != 0) return -1;
    }
    const long step = taxis_sim_steps_done(r->sim);
    for (long f = 0; s->render && s->png && f < m->frames; f++)
        if (kept_file(r, TAXIS_RUNFILE_FRAME, f * s->every) != 0) return -1;
    for (long d = 0; s->dump_every > 0 && d <= step; d += s->dump_every) {
        const int csv = (s->formats & TAXIS_FORMAT_CSV) != 0, vtk = (s->formats & TAXIS_FORMAT_VTK) != 0;
        if (kept_file(r, TAXIS_RUNFILE_DUMP_JSON, d) || (csv && kept_file(r, TAXIS_RUNFILE_DUMP_CSV, d)) ||
            (csv && kept_file(r, TAXIS_RUNFILE_LINKS_CSV, d)) ||
            (vtk && kept_file(r, TAXIS_RUNFILE_DUMP_VTU, d)) ||
            (vtk && kept_file(r, TAXIS_RUNFILE_SIGNAL_VTI, d)) ||
            (vtk && s->model.detection && kept_file(r, TAXIS_RUNFILE_STRUCTURES_VTP, d)))
            return -1;
    }
    r->init_hash = m->init_hash;
    if (s->model.init == TAXIS_INIT_FILE && access(s->model.init_file, F_OK) == 0 &&
        taxis_file_hash(s->model.init_file) != m->init_hash) {
        snprintf(
            r->err, sizeof r->err,
            "agents.init_file %s: not the file this run began with (its contents differ from the ones the "
            "checkpoint recorded)",
            s->model.init_file);
        return -1;
    }
    return 0;
}

/* Whether the run in r->dir stopped before its movie's first whole second
 * (fps x render.every steps): its series.csv holds fewer rows. A run
 * past it, or without a movie, wrote a checkpoint whenever it stopped:
 * none there is one removed since, and the resume is refused. */
static int before_first_second(const struct run *r)
{
    const struct taxis_scene *s = &r->scene;
    if (!s->render || !s->video) return 0;
    char path[1200];
    stream_path(r->dir, TAXIS_RUNFILE_SERIES, path, sizeof path);
    FILE *f = taxis_fopen_regular(path);
    if (!f) return 0;
    long rows = -1; /* the header */
    for (int c; (c = getc(f)) != EOF;) rows += c == '\n';
    fclose(f);
    return rows >= 0 && rows < (long)s->fps * s->every;
}

/* --resume of a run stopped before its movie's first whole second: a
 * checkpoint holds the state at the movie's last whole second, so it has
 * none. The run starts again from step
 * 0 in its folder, from its resolved scene (the same bits as the run that
 * never stopped), the earlier run's files cleared first. */
static int restart(struct run *r)
{
    r->sim = taxis_sim_create(&r->scene, r->err, sizeof r->err);
    if (!r->sim) {
        const int oom = errno == ENOMEM;
        fprintf(stderr, "taxis: --resume: %s\n", r->err);
        return oom ? 1 : 2;
    }
    r->scene.model.count = taxis_sim_scene(r->sim)->model.count;
    if (r->scene.model.init == TAXIS_INIT_FILE) r->init_hash = taxis_file_hash(r->scene.model.init_file);
    if (taxis_rundir_clear(r->dir, r->err, sizeof r->err) != 0) {
        fprintf(stderr, "taxis: --resume: %s\n", r->err);
        return 1;
    }
    if (!r->a->quiet)
        fprintf(stderr,
                "taxis: --resume: %s holds no checkpoint (it stopped before one was written: with a movie, "
                "before its first whole second): the run starts again from step 0\n",
                r->dir);
    return 0;
}

/* The resumed run's scene: DIR/scene.resolved.yaml with sets. Its
 * agents come from the checkpoint, so a run whose agents.init_file is
 * gone since it began is read with the file's check left out (its path
 * is kept: the checkpoint's scene hash covers it, check_kept its
 * contents). 0, or -1 with r->err. */
static int load_resumed_scene(struct run *r, const char *path, const char *const *sets, int nsets,
                              struct taxis_scene *s)
{
    if (taxis_scene_load(s, path, sets, nsets, r->err, sizeof r->err) == 0) return 0;
    const char **more = malloc((size_t)(nsets + 1) * sizeof *more);
    char err[sizeof r->err];
    if (!more) return -1;
    for (int k = 0; k < nsets; k++) more[k] = sets[k];
    more[nsets] = "agents.init=uniform";
    int rc = taxis_scene_load(s, path, more, nsets + 1, err, sizeof err);
    free(more);
    if (rc != 0 || !s->model.init_file[0] || access(s->model.init_file, F_OK) == 0)
        return -1; /* r->err says why */
    s->model.init = TAXIS_INIT_FILE;
    if (sets == NULL && !r->a->quiet)
        fprintf(stderr, "taxis: --resume: agents.init_file %s is gone: the agents are the checkpoint's\n",
                s->model.init_file);
    return 0;
}

/* A resumed run: DIR's scene (only time.steps may be set, and only
 * larger) and its checkpoint; refused (2) with nothing changed if they do
 * not fit this build, or the files they count on are short. */
static int begin_resume(struct run *r)
{
    const struct taxis_run_args *a = r->a;
    char path[TAXIS_FILE_MAX];
    snprintf(r->dir, sizeof r->dir, "%s", a->resume);
    struct stat st;
    if (stat(r->dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
        fprintf(stderr, "taxis: --resume %s: %s\n", r->dir,
                errno == ENOENT ? "no such folder" : "not a folder");
        return 2;
    }
    if ((r->lock = taxis_rundir_lock(r->dir, r->err, sizeof r->err)) < 0) {
        fprintf(stderr, "taxis: --resume: %s\n", r->err);
        return 2;
    }
    taxis_runfile_path(path, sizeof path, r->dir, TAXIS_RUNFILE_SCENE, 0);
    for (int k = 0; k < a->nsets; k++)
        if (strncmp(a->sets[k], "time.steps=", 11) != 0) {
            fprintf(stderr,
                    "taxis: --resume: --set %s: only time.steps may be set when resuming "
                    "(any other key would make it another run)\n",
                    a->sets[k]);
            return 2;
        }
    struct taxis_scene before;
    if (load_resumed_scene(r, path, NULL, 0, &before) != 0 ||
        load_resumed_scene(r, path, a->sets, a->nsets, &r->scene) != 0) {
        fprintf(stderr, "taxis: --resume: %s\n", r->err);
        return 2;
    }
    if (r->scene.model.steps < before.model.steps) {
        fprintf(stderr,
                "taxis: --resume: time.steps = %ld is less than the run's %ld (it can "
                "only be extended)\n",
                r->scene.model.steps, before.model.steps);
        return 2;
    }
    /* the files it reads once it draws, as a new run checks them: before
     * the folder is cleared (restart) or anything in it changed */
    int rc = check_drawing(r, "--resume: ");
    if (rc) return rc;
    taxis_runfile_path(path, sizeof path, r->dir, TAXIS_RUNFILE_CHECKPOINT, 0);
    struct stat cst;
    if (lstat(path, &cst) != 0 && errno == ENOENT && before_first_second(r)) return restart(r);
    r->sim = taxis_checkpoint_resume(path, &r->scene, &r->resume_marks, r->err, sizeof r->err);
    if (!r->sim) {
        fprintf(stderr, "taxis: --resume: %s\n", r->err);
        return 2;
    }
    r->resuming = 1;
    r->scene.model.count = taxis_sim_scene(r->sim)->model.count;
    const struct taxis_run_marks *m = &r->resume_marks;
    const long bytes[TAXIS_OUTPUT_STREAMS] = { m->series_bytes, m->structures_bytes, m->events_bytes,
                                               m->joins_bytes };
    if (taxis_output_resume_check(r->dir, r->scene.model.detection ? TAXIS_OUTPUT_DETECTION : 0, bytes,
                                  r->err, sizeof r->err) != 0) {
        fprintf(stderr, "taxis: --resume: %s\n", r->err);
        return 2;
    }
    if (check_kept(r) != 0) {
        fprintf(stderr, "taxis: --resume: %s\n", r->err);
        return 2;
    }
    if (r->scene.model.detection) { /* the joins before the checkpoint, for the summary */
        snprintf(path, sizeof path, "%s/%s.part", r->dir, taxis_runfiles[TAXIS_RUNFILE_JOINS].name);
        if (taxis_join_shares_read(&r->shares, path, m->joins_bytes) != 0) {
            taxis_runfile_path(path, sizeof path, r->dir, TAXIS_RUNFILE_JOINS, 0);
            taxis_join_shares_read(&r->shares, path, m->joins_bytes);
        }
    }
    r->nframes = m->frames;
    r->first_step = taxis_sim_steps_done(r->sim) + 1;
    if (!a->quiet) say_resuming(r, series_last_step(r->dir));
    taxis_rundir_clear_parts(r->dir);
    if (!resume_montage(r)) {
        if (!a->quiet)
            fprintf(stderr,
                    "taxis: --resume: figure.png is not made again (the checkpoint does not "
                    "hold its panels before step %ld)\n",
                    taxis_sim_steps_done(r->sim));
        r->scene.nmontage = 0;
        taxis_run_marks_free(&r->resume_marks);
    }
    return 0;
}

/* ---- the watchdog --------------------------------------------------------- */

/* A step can take long (a zone holding every agent: seconds to minutes at
 * thousands of agents). Its long loops poll the signal flag (sim.h), so
 * the main thread leaves the step within milliseconds of a signal and
 * closes the files itself. The watchdog is the net under that: should a
 * loop that does not poll hold the main thread inside a step for
 * WATCHDOG_GRACE after a signal, it takes the files (r->mu: the main
 * thread is inside a step, not touching them), closes what is open as an
 * interrupted run does (frames drawn so far, a playable movie, the data
 * files with their whole rows) and exits 130, leaving the simulation's
 * state as it is: nothing reads it. The grace is long enough that a
 * polling step never meets it. */
#define WATCHDOG_GRACE 2.0
/* Seconds an interrupted run waits for the frames being drawn. */
#define DRAW_GRACE 0.25

static void *watchdog_main(void *arg)
{
    struct run *r = arg;
    double since = 0;
    for (;;) {
        struct timespec tick = { 0, 50 * 1000 * 1000 };
        nanosleep(&tick, NULL);
        if (!interrupted) continue;
        double t = taxis_now();
        if (since == 0) since = t;
        if (t - since < WATCHDOG_GRACE || pthread_mutex_trylock(&r->mu) != 0) continue;
        if (r->closing) { /* the main thread is closing: it will exit */
            pthread_mutex_unlock(&r->mu);
            return NULL;
        }
        r->status = RUN_INTERRUPTED;
        run_close(r);
        if (r->stepped) run_report(r, &r->prog);
        fflush(NULL);
        _exit(130);
    }
}

static void watchdog_start(struct run *r)
{
    pthread_mutex_init(&r->mu, NULL);
    pthread_mutex_lock(&r->mu);
    r->watching = pthread_create(&r->watchdog, NULL, watchdog_main, r) == 0;
}

/* The main thread closes the files from here on: the watchdog no longer may. */
static void watchdog_stop(struct run *r)
{
    r->closing = 1;
    if (r->watching) pthread_detach(r->watchdog);
    r->watching = 0;
}

/* A step's zone sums cost N times the agents of a zone, and agents.h_min
 * is a length: at many agents a zone of h_min holds a share of all of
 * them, and a step's cost grows as N squared. Said once, before the first
 * step, from the mean density, when a zone holds ten times agents.neighbours
 * and a step sums WIDE_ZONE_PAIRS pairs or more (seconds a step). */
#define WIDE_ZONE_PAIRS 1e8
static void warn_wide_zones(const struct taxis_model *s, int quiet)
{
    const double area = 4.0 * s->half_width * s->half_width, h = taxis_model_expected_zone_radius(s);
    const double others = fmin(M_PI * h * h / area, 1.0) * (double)s->count;
    if (quiet || others <= 10.0 * s->neighbours || others * (double)s->count < WIDE_ZONE_PAIRS) return;
    fprintf(stderr,
            "taxis: warning: agents.h_min = %g puts about %.0f agents in each zone (agents.neighbours = %d): "
            "a step sums about %.2g pairs, a cost that grows as agents.count squared; with a smaller "
            "h_min a zone holds the %d nearest and the cost grows as agents.count\n",
            s->h_min, others, s->neighbours, others * (double)s->count, s->neighbours);
}

int taxis_run(const struct taxis_run_args *a)
{
    static struct run r; /* the watchdog thread may outlive this frame's return path */
    memset(&r, 0, sizeof r);
    r.lock = -1;
    r.a = a;
    r.status = RUN_DONE;
    taxis_run_catch_signals(); /* again: main's call is for `taxis run`, this for any caller */
    watchdog_start(&r);        /* from here on r.mu is the main thread's, but inside steps */
    /* Every file's path is the directory and at most TAXIS_RUN_SUFFIX_MAX
     * bytes more: a directory too long for that is refused, never cut. */
    const size_t most = sizeof r.dir - TAXIS_RUN_SUFFIX_MAX;
    const char *dir_arg = a->resume ? a->resume : a->out;
    if (dir_arg && strlen(dir_arg) > most) {
        fprintf(stderr, "taxis: %s: longer than %zu bytes\n", a->resume ? "--resume" : "--out", most);
        watchdog_stop(&r);
        return 2;
    }
    /* the team: --threads, else OMP_NUM_THREADS, else the CPUs this
     * process may use (libgomp counts the affinity mask, not a cgroup
     * quota); each step then takes what suits it (src/model/team.h) */
    if (a->threads > 0) omp_set_num_threads(a->threads);
    else if (!getenv("OMP_NUM_THREADS")) omp_set_num_threads(taxis_cpus_usable());
    int rc = a->resume ? begin_resume(&r) : begin_new(&r);
    if (!rc) taxis_sim_set_interrupt(r.sim, &interrupted);
    if (!rc) warn_wide_zones(&r.scene.model, a->quiet);
    if (!rc && interrupted) rc = 130; /* before anything was written */
    if (rc) {
        watchdog_stop(&r);
        run_free(&r);
        return rc;
    }

    /* the movie before the data files: on a resume it is the one check
     * left that reads a file (the movie's first frames), and it changes
     * nothing if it fails */
    if (open_drawing(&r)) {
        if (r.movie_refused) {
            fprintf(stderr, "taxis: --resume: %s\n", r.err);
            watchdog_stop(&r);
            run_close(&r);
            run_free(&r);
            return 2;
        }
        r.status = RUN_FAILED;
        goto end;
    }
    if (open_data(&r)) {
        r.status = RUN_FAILED;
        goto end;
    }
    taxis_progress_begin(&r.prog, r.scene.model.steps, a->quiet);
    r.stepped = 1;
    for (long step = r.first_step; step <= r.scene.model.steps; step++) {
        if (interrupted) {
            r.status = RUN_INTERRUPTED;
            break;
        }
        const long frames_before = r.nframes;
        pthread_mutex_unlock(&r.mu); /* inside the step the watchdog may close the files */
        int rc_step = advance(&r, step);
        pthread_mutex_lock(&r.mu);
        if (rc_step == 0 && (record(&r, step) || write_dumps(&r, step))) rc_step = -1;
        if (rc_step == 0) rc_step = hand_over(&r, step);
        if (rc_step == 0 && after_step(&r, step, frames_before)) rc_step = -1;
        if (rc_step == TAXIS_SIM_INTERRUPTED) {
            /* the step's rows are not written (or, from inside its
             * snapshot, its frame); the files are closed below as at a
             * step's end, and a checkpoint is only the one held */
            r.status = RUN_INTERRUPTED;
            r.part_way = 1;
            break;
        }
        if (rc_step != 0) {
            r.status = RUN_FAILED;
            break;
        }
        taxis_progress_update(&r.prog, step, r.nframes);
    }
    /* interrupted: the frames in flight get a moment to be drawn, not the
     * seconds one of millions of links takes */
    if (r.status == RUN_INTERRUPTED && r.stage) taxis_renderstage_drain_within(r.stage, DRAW_GRACE);
    if (r.status != RUN_FAILED && write_checkpoint(&r, 1) != 0) r.status = RUN_FAILED;
    if (checkpoint_join(&r) != 0) r.status = RUN_FAILED;

end:
    watchdog_stop(&r);
    run_close(&r);
    if (r.stepped) run_report(&r, &r.prog);
    if (r.status == RUN_FAILED) fprintf(stderr, "taxis: %s\n", r.err);
    rc = run_exit_status(&r);
    run_free(&r);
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
    double delta = taxis_model_patch_size(&s.model);
    double area = 4.0 * s.model.half_width * s.model.half_width;
    printf("\n# derived\n");
    printf("# patch size delta = 2a/P          %.6g\n", delta);
    printf("# patch area                       %.6g\n", delta * delta);
    printf("# mean agent density N m / (2a)^2  %.6g\n", s.model.count * s.model.mass / area);
    double number_density = s.model.count / area;
    double r_nu = sqrt(s.model.neighbours / (M_PI * number_density));
    double h_exp = taxis_model_expected_zone_radius(&s.model);
    printf("# zone radius at the mean density  %.6g (the disc holding nu = %d others); "
           "with h_min = %g: %.6g, about %.0f others in a zone\n",
           r_nu, s.model.neighbours, s.model.h_min, h_exp, M_PI * h_exp * h_exp * number_density);
    if (s.model.scheme == TAXIS_SCHEME_NETLOGO) {
        printf("# signal scheme netlogo: per step keep 1-Ds = %g, give Ds/8 = %g to each neighbour, "
               "evaporate factor 1-beta = %g (stable for 0 <= Ds, beta <= 1)\n",
               1.0 - s.model.signal_diffusivity, s.model.signal_diffusivity / 8.0, 1.0 - s.model.evaporation);
        if (s.model.deposit == TAXIS_DEPOSIT_PATCH)
            printf("# signal deposit patch: each patch holding agents gains alpha max u_i = %g max u_i "
                   "once a step, however many agents it holds\n",
                   s.model.production);
        else
            printf("# signal deposit agent: each agent adds alpha u_i = %g u_i to its patch "
                   "(a patch of k agents gains about k alpha u)\n",
                   s.model.production);
    } else {
        int k = taxis_model_pde_substeps(&s.model);
        printf("# signal scheme pde: dt Ds / delta^2 = %.6g; sub-steps k = %d, "
               "(dt/k) Ds / delta^2 = %.6g <= 1/4; evaporate factor 1 - beta dt = %g\n",
               s.model.dt * s.model.signal_diffusivity / (delta * delta), k,
               s.model.dt / k * s.model.signal_diffusivity / (delta * delta),
               1.0 - s.model.evaporation * s.model.dt);
        printf("# signal deposit pde: s_p += dt alpha (mass on p) / vol_p (a patch density)\n");
    }
    if (s.model.detection) {
        printf("# detection reading                similarity %s (S_ij over %s), pairs %s (%s)\n",
               s.model.similarity == TAXIS_SIMILARITY_ZONE ? "zone" : "global",
               s.model.similarity == TAXIS_SIMILARITY_ZONE ? "M_i, the largest u of i and its zone"
                                                           : "max u of all",
               s.model.pairs == TAXIS_PAIRS_SIMILAR ? "similar" : "all",
               s.model.pairs == TAXIS_PAIRS_SIMILAR ? "|u_i - u_j| <= rho max(u_i, u_j) in I_i and the links"
                                                    : "every pair of a zone");
        printf("# threshold theta before learning  %.6g (lambda rho nu)\n", taxis_model_theta(&s.model, 0));
        if (s.model.learning)
            printf("# threshold theta while learning   %.6g (nu (lambda rho + rho'))\n",
                   taxis_model_theta(&s.model, 1));
    } else {
        printf("# detection off (theta would be %.6g)\n", taxis_model_theta(&s.model, 0));
    }
    char when[96];
    if (s.model.groups_every > 0)
        snprintf(when, sizeof when, "every %ld steps%s", s.model.groups_every,
                 s.dump_every > 0 ? " and at the dumps" : "");
    else snprintf(when, sizeof when, "%s", s.dump_every > 0 ? "at the dumps" : "never (no dumps)");
    printf("# density groups                   friends-of-friends, linking length %.6g (%g of 2a), >= %d "
           "agents, "
           "%s\n",
           s.model.groups_link * 2 * s.model.half_width, s.model.groups_link, s.model.groups_min, when);
    long frames = s.render ? s.model.steps / s.every + 1 : 0;
    printf("# frames                           %ld (%dx%d, every %ld steps)\n", frames, s.width, s.height,
           s.every);
    /* info loads no GL nor FreeType (modules.h): what only they can tell
     * of these files is checked when a run starts (drawcheck.h) */
    const int draws = taxis_run_draws(&s, 0);
    if ((draws & TAXIS_DRAWS_FONT) && s.font[0])
        printf("# render.font                      read by FreeType when a run starts, before it writes "
               "anything (not here)\n");
    if ((draws & TAXIS_DRAWS_GL) && s.shader_dir[0])
        printf("# render.shader_dir                its shaders compiled by a run when it starts, before it "
               "writes anything (not here)\n");
    struct taxis_view v;
    if (taxis_scene_view(&s, &v))
        printf("# view                             %d x %d patches from (%d, %d): centre (%g, %g), "
               "half width %g, zoom %g\n",
               v.nv, v.nv, v.ix0, v.iy0, v.cx, v.cy, v.half, v.zoom);
    return 0;
}
