/* framequeue: finished frames on their way to the disk (framequeue.h).
 * At 1080p a frame's PNG takes about twice its encoding: one thread doing
 * both would be the slowest stage of a run, so the PNGs go to two writers,
 * the even slots to one and the odd ones to the other, and the movie to a
 * third. With --reference one PNG writer takes every frame, since it keeps
 * the comparison's tallies. */
#include "model/taxis_limits.h"
#include "framequeue.h"

#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "progress.h"
#include "io/runfiles.h"
#include "media/video.h"

enum { SLOTS = 4, WRITERS = 3 }; /* SLOTS even: PNG writer w takes slots w, w + 2 */
enum { W_PNG = 0, W_PNG2 = 1, W_VIDEO = 2 };

struct frame_slot {
    uint8_t *rgba;
    long step;
    unsigned pending; /* bit w: writer w has yet to take it */
};

struct writer {
    struct taxis_framequeue *q;
    int w;          /* W_PNG, W_PNG2 or W_VIDEO */
    double seconds; /* spent writing */
};

struct taxis_framequeue {
    struct taxis_framequeue_params p;
    struct taxis_diff_tolerance tol;
    struct taxis_reference_summary ref;
    struct frame_slot slot[SLOTS];
    int head;         /* next slot to fill */
    unsigned writers; /* bits of the writers wanted */
    unsigned started; /* bits of the writers whose threads run */
    int done;         /* no more frames */
    int finished;     /* the writers joined */
    int failed;       /* under mu, with err */
    char err[TAXIS_MSG_MAX];
    pthread_mutex_t mu;
    pthread_cond_t cv;
    pthread_t thread[WRITERS];
    struct writer wr[WRITERS];
    uint8_t *rgb; /* scratch for the reference comparison */
    uint8_t *diff;
};

/* Keep the worst frame: the first failure, else the lowest PSNR. */
static void reference_tally(struct taxis_reference_summary *ref, const struct taxis_diff_result *r, long step)
{
    ref->compared++;
    if (ref->compared == 1 || r->psnr < ref->worst.psnr || (!r->pass && ref->worst.pass)) {
        if (!(ref->worst.pass == 0 && r->pass && ref->compared > 1)) {
            ref->worst = *r;
            ref->worst_step = step;
        }
    }
    if (!r->pass) ref->failed++;
}

static void compare_reference(struct taxis_framequeue *q, const struct frame_slot *s)
{
    const int width = q->p.width, height = q->p.height;
    char path[TAXIS_FILE_MAX], err[1024];
    taxis_runfile_step_in(path, sizeof path, q->p.reference, TAXIS_RUNFILE_FRAME, s->step);
    struct taxis_image ref = { 0 };
    if (taxis_png_read(path, &ref, err, sizeof err) != 0) {
        q->ref.missing++;
        q->ref.failed++;
        fprintf(stderr, "taxis: reference: %s\n", err);
        return;
    }
    size_t np = (size_t)width * height;
    for (size_t p = 0; p < np; p++) memcpy(q->rgb + 3 * p, s->rgba + 4 * p, 3);
    struct taxis_image act = { width, height, q->rgb };
    struct taxis_diff_result r;
    int cmp = taxis_image_compare(&act, &ref, &q->tol, &r, q->diff);
    if (cmp != 0) {
        if (cmp == -2) fprintf(stderr, "taxis: reference: out of memory comparing %s\n", path);
        else
            fprintf(stderr, "taxis: reference: %s is %dx%d, frames are %dx%d\n", path, ref.width, ref.height,
                    width, height);
        q->ref.failed++;
        taxis_image_free(&ref);
        return;
    }
    taxis_image_free(&ref);
    reference_tally(&q->ref, &r, s->step);
    if (!r.pass && q->p.frames_dir) {
        taxis_runfile_step_in(path, sizeof path, q->p.frames_dir, TAXIS_RUNFILE_FRAME_DIFF, s->step);
        if (taxis_png_write_rgb(path, q->diff, width, height, 1, err, sizeof err))
            fprintf(stderr, "taxis: %s\n", err);
    }
}

/* The first failure's message, kept; later writes are skipped. */
static void queue_fail(struct taxis_framequeue *q, const char *fmt, long step, const char *why)
{
    pthread_mutex_lock(&q->mu);
    if (!q->failed) {
        snprintf(q->err, sizeof q->err, fmt, step, why);
        q->failed = 1;
    }
    pthread_mutex_unlock(&q->mu);
}

/* One slot's work for writer w. */
static void write_slot(struct taxis_framequeue *q, int w, const struct frame_slot *s)
{
    char err[1024];
    if (w == W_VIDEO) {
        if (taxis_video_write(q->p.video, s->rgba, err, sizeof err))
            queue_fail(q, "movie, frame of step %ld: %s", s->step, err);
        return;
    }
    if (q->p.frames_dir) {
        char path[TAXIS_FILE_MAX];
        taxis_runfile_step_in(path, sizeof path, q->p.frames_dir, TAXIS_RUNFILE_FRAME, s->step);
        if (taxis_png_write_rgba(path, s->rgba, q->p.width, q->p.height, 1, err, sizeof err)) {
            queue_fail(q, "frame of step %ld: %s", s->step, err);
            return;
        }
    }
    if (q->p.reference) compare_reference(q, s);
}

static void *writer_main(void *arg)
{
    struct writer *wr = arg;
    struct taxis_framequeue *q = wr->q;
    const unsigned bit = 1u << wr->w;
    /* with two PNG writers each takes every other slot */
    const int two = (q->writers >> W_PNG2) & 1u, png = wr->w != W_VIDEO;
    const int first = png && two ? wr->w : 0, stride = png && two ? 2 : 1;
    for (int tail = first;; tail = (tail + stride) % SLOTS) {
        pthread_mutex_lock(&q->mu);
        while (!(q->slot[tail].pending & bit) && !q->done) pthread_cond_wait(&q->cv, &q->mu);
        if (!(q->slot[tail].pending & bit)) {
            pthread_mutex_unlock(&q->mu);
            break;
        }
        const int failed = q->failed;
        pthread_mutex_unlock(&q->mu);
        if (!failed) {
            double t0 = taxis_now();
            write_slot(q, wr->w, &q->slot[tail]);
            wr->seconds += taxis_now() - t0;
        }
        pthread_mutex_lock(&q->mu);
        q->slot[tail].pending &= ~bit;
        pthread_cond_broadcast(&q->cv);
        pthread_mutex_unlock(&q->mu);
    }
    return NULL;
}

static void join_writers(struct taxis_framequeue *q)
{
    pthread_mutex_lock(&q->mu);
    q->done = 1;
    pthread_cond_broadcast(&q->cv);
    pthread_mutex_unlock(&q->mu);
    for (int w = 0; w < WRITERS; w++)
        if (q->started & (1u << w)) pthread_join(q->thread[w], NULL);
    q->finished = 1;
}

static void release(struct taxis_framequeue *q)
{
    for (int i = 0; i < SLOTS; i++) free(q->slot[i].rgba);
    free(q->rgb);
    free(q->diff);
    free(q);
}

struct taxis_framequeue *taxis_framequeue_start(const struct taxis_framequeue_params *p, char *err,
                                                size_t errlen)
{
    struct taxis_framequeue *q = calloc(1, sizeof *q);
    if (!q) goto nomem;
    q->p = *p;
    taxis_diff_tolerance_defaults(&q->tol);
    if (p->tol) q->tol = *p->tol;
    size_t bytes = (size_t)p->width * p->height * 4;
    for (int i = 0; i < SLOTS; i++)
        if (!(q->slot[i].rgba = malloc(bytes))) goto nomem;
    if (p->reference && (!(q->rgb = malloc(bytes)) || !(q->diff = malloc(bytes)))) goto nomem;

    pthread_mutex_init(&q->mu, NULL);
    pthread_cond_init(&q->cv, NULL);
    const int want[WRITERS] = { p->frames_dir || p->reference, p->frames_dir && !p->reference,
                                p->video != NULL };
    for (int w = 0; w < WRITERS; w++)
        if (want[w]) q->writers |= 1u << w;
    for (int w = 0; w < WRITERS; w++) {
        if (!want[w]) continue;
        q->wr[w] = (struct writer){ q, w, 0.0 };
        if (pthread_create(&q->thread[w], NULL, writer_main, &q->wr[w])) {
            taxis_framequeue_free(q); /* joins the writers already started */
            snprintf(err, errlen, "cannot start the frame writer");
            return NULL;
        }
        q->started |= 1u << w;
    }
    return q;
nomem:
    if (q) release(q);
    snprintf(err, errlen, "out of memory for the frame queue");
    return NULL;
}

uint8_t *taxis_framequeue_acquire(struct taxis_framequeue *q)
{
    pthread_mutex_lock(&q->mu);
    while (q->slot[q->head].pending) pthread_cond_wait(&q->cv, &q->mu);
    uint8_t *buf = q->slot[q->head].rgba;
    pthread_mutex_unlock(&q->mu);
    return buf;
}

int taxis_framequeue_commit(struct taxis_framequeue *q, long step, const uint8_t *rgba, char *err,
                            size_t errlen)
{
    struct frame_slot *s = &q->slot[q->head];
    if (rgba != s->rgba) memcpy(s->rgba, rgba, (size_t)q->p.width * q->p.height * 4);
    s->step = step;
    pthread_mutex_lock(&q->mu);
    /* the movie writer, and the PNG writer of the slot's parity */
    unsigned to = q->writers & (1u << W_VIDEO);
    if (q->writers & (1u << W_PNG))
        to |= (q->writers & (1u << W_PNG2)) && (q->head & 1) ? 1u << W_PNG2 : 1u << W_PNG;
    s->pending = to;
    q->head = (q->head + 1) % SLOTS;
    const int failed = q->failed;
    if (failed) snprintf(err, errlen, "%s", q->err);
    pthread_cond_broadcast(&q->cv);
    pthread_mutex_unlock(&q->mu);
    return failed ? -1 : 0;
}

void taxis_framequeue_drain(struct taxis_framequeue *q)
{
    pthread_mutex_lock(&q->mu);
    for (int k = 0; k < SLOTS; k++)
        while (q->slot[k].pending) pthread_cond_wait(&q->cv, &q->mu);
    pthread_mutex_unlock(&q->mu);
}

int taxis_framequeue_finish(struct taxis_framequeue *q, char *err, size_t errlen)
{
    if (!q->finished) join_writers(q);
    if (q->failed) snprintf(err, errlen, "%s", q->err);
    return q->failed ? -1 : 0;
}

const struct taxis_reference_summary *taxis_framequeue_reference(const struct taxis_framequeue *q)
{
    return &q->ref;
}

void taxis_framequeue_seconds(const struct taxis_framequeue *q, double *png, double *video)
{
    *png = q->wr[W_PNG].seconds + q->wr[W_PNG2].seconds;
    *video = q->wr[W_VIDEO].seconds;
}

void taxis_framequeue_free(struct taxis_framequeue *q)
{
    if (!q) return;
    if (!q->finished) join_writers(q);
    pthread_mutex_destroy(&q->mu);
    pthread_cond_destroy(&q->cv);
    release(q);
}
