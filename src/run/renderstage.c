/* renderstage: frames drawn on a thread of their own (renderstage.h). Two
 * snapshots are enough for the simulation to fill one while the other is
 * drawn. */
#include "model/taxis_limits.h"
#include "renderstage.h"

#include <omp.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "model/interrupt.h"
#include "framequeue.h"
#include "progress.h"
#include "render/renderer.h"
#include "taxis/sim.h"

enum { SNAPS = 2 };

struct taxis_renderstage {
    struct taxis_render_options ro; /* the caller's, but for interrupt: &give_up */
    atomic_int give_up;             /* set by taxis_renderstage_drain_within: stop drawing */
    const atomic_int *interrupt;    /* the caller's (its options'): acquire waits no more */
    int threads;                    /* --threads, for this thread's OpenMP teams */
    struct taxis_snapshot *snap[SNAPS];
    struct taxis_framequeue *to[SNAPS]; /* where each frame goes; NULL: drawn only */
    int full[SNAPS];
    int head, tail; /* next snapshot to fill / to draw */
    int ready;      /* 1 renderer made, -1 failed, 0 not yet */
    int running;    /* the thread is to be joined */
    int done, failed;
    long dropped; /* snapshots not drawn: the run was interrupted */
    char err[TAXIS_MSG_MAX];
    double seconds; /* drawing */
    pthread_mutex_t mu;
    pthread_cond_t cv;
    pthread_t thread;
};

static void stage_fail(struct taxis_renderstage *st, const char *msg)
{
    pthread_mutex_lock(&st->mu);
    if (!st->failed) snprintf(st->err, sizeof st->err, "%s", msg);
    st->failed = 1;
    pthread_mutex_unlock(&st->mu);
}

/* Draw snapshot k and queue it if it is a frame. */
static void draw(struct taxis_renderstage *st, struct taxis_renderer *ren, int k)
{
    const struct taxis_snapshot *s = st->snap[k];
    const uint8_t *rgba;
    char err[TAXIS_MSG_MAX];
    double t0 = taxis_now();
    /* a frame is drawn straight into the queue's next slot (waiting for
     * the writers if they are behind); if the context refuses the buffer,
     * into the renderer's own and copied */
    struct taxis_framequeue *to = st->to[k];
    if (!to || taxis_render_set_frame(ren, taxis_framequeue_acquire(to)) != 0)
        taxis_render_set_frame(ren, NULL);
    const int rc = taxis_render_frame(ren, s, &rgba, err, sizeof err);
    if (rc == TAXIS_RENDER_INTERRUPTED) { /* given up part-way: no frame */
        st->dropped++;
        return;
    }
    if (rc != 0) {
        stage_fail(st, err);
        return;
    }
    st->seconds += taxis_now() - t0;
    if (to && taxis_framequeue_commit(to, s->step, rgba, err, sizeof err)) stage_fail(st, err);
}

static void *stage_main(void *arg)
{
    struct taxis_renderstage *st = arg;
    char err[TAXIS_MSG_MAX];
    if (st->threads > 0) omp_set_num_threads(st->threads);
    struct taxis_renderer *ren = taxis_renderer_create(&st->ro, err, sizeof err);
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
        /* once the run is interrupted, what is left is not drawn: a frame
         * can take seconds, the run is to stop within one */
        if (!failed && taxis_interrupted(&st->give_up)) st->dropped++;
        else if (!failed) draw(st, ren, k);
        pthread_mutex_lock(&st->mu);
        st->full[k] = 0;
        st->tail = (k + 1) % SNAPS;
        pthread_cond_broadcast(&st->cv);
        pthread_mutex_unlock(&st->mu);
    }
    taxis_render_set_frame(ren, NULL); /* off the queue's slots before they go */
    taxis_renderer_free(ren);
    return NULL;
}

struct taxis_renderstage *taxis_renderstage_start(const struct taxis_render_options *ro, int threads,
                                                  const struct taxis_sim *sim, char *err, size_t errlen)
{
    struct taxis_renderstage *st = calloc(1, sizeof *st);
    if (!st) {
        snprintf(err, errlen, "out of memory for the snapshots");
        return NULL;
    }
    st->ro = *ro;
    st->interrupt = ro->interrupt;
    st->ro.interrupt = &st->give_up;
    st->threads = threads;
    pthread_mutex_init(&st->mu, NULL);
    pthread_cond_init(&st->cv, NULL);
    for (int k = 0; k < SNAPS; k++) {
        if (!(st->snap[k] = taxis_sim_snapshot_create(sim))) {
            snprintf(err, errlen, "out of memory for the snapshots");
            taxis_renderstage_free(st);
            return NULL;
        }
    }
    if (pthread_create(&st->thread, NULL, stage_main, st)) {
        snprintf(err, errlen, "cannot start the render thread");
        taxis_renderstage_free(st);
        return NULL;
    }
    st->running = 1;
    pthread_mutex_lock(&st->mu);
    while (!st->ready) pthread_cond_wait(&st->cv, &st->mu);
    pthread_mutex_unlock(&st->mu);
    if (st->ready < 0) {
        snprintf(err, errlen, "%s", st->err);
        taxis_renderstage_free(st);
        return NULL;
    }
    return st;
}

/* now + ms, on the condition variable's clock */
static struct timespec after_ms(long ms)
{
    struct timespec t;
    clock_gettime(CLOCK_REALTIME, &t);
    t.tv_nsec += ms * 1000000L;
    t.tv_sec += t.tv_nsec / 1000000000L;
    t.tv_nsec %= 1000000000L;
    return t;
}

struct taxis_snapshot *taxis_renderstage_acquire(struct taxis_renderstage *st)
{
    pthread_mutex_lock(&st->mu);
    /* A frame of many links is slow to draw, so the wait wakes at short
     * intervals to look at the interrupt: a stop is not held up by it. */
    int stop = 0;
    while (st->full[st->head] && !(stop = taxis_interrupted(st->interrupt))) {
        const struct timespec t = after_ms(20);
        pthread_cond_timedwait(&st->cv, &st->mu, &t);
    }
    struct taxis_snapshot *s = stop ? NULL : st->snap[st->head];
    pthread_mutex_unlock(&st->mu);
    return s;
}

int taxis_renderstage_commit(struct taxis_renderstage *st, struct taxis_framequeue *frames, char *err,
                             size_t errlen)
{
    pthread_mutex_lock(&st->mu);
    int failed = st->failed;
    if (!failed) {
        st->to[st->head] = frames;
        st->full[st->head] = 1;
        st->head = (st->head + 1) % SNAPS;
        pthread_cond_broadcast(&st->cv);
    } else {
        snprintf(err, errlen, "%s", st->err);
    }
    pthread_mutex_unlock(&st->mu);
    return failed ? -1 : 0;
}

void taxis_renderstage_drain(struct taxis_renderstage *st)
{
    pthread_mutex_lock(&st->mu);
    for (int k = 0; k < SNAPS; k++)
        while (st->full[k]) pthread_cond_wait(&st->cv, &st->mu);
    pthread_mutex_unlock(&st->mu);
}

void taxis_renderstage_drain_within(struct taxis_renderstage *st, double seconds)
{
    const struct timespec until = after_ms((long)(seconds * 1e3));
    int late = 0;
    pthread_mutex_lock(&st->mu);
    for (int k = 0; k < SNAPS && !late; k++)
        while (st->full[k] && !late) late = pthread_cond_timedwait(&st->cv, &st->mu, &until) != 0;
    pthread_mutex_unlock(&st->mu);
    if (late) atomic_store(&st->give_up, 1);
    taxis_renderstage_drain(st);
}

int taxis_renderstage_finish(struct taxis_renderstage *st, char *err, size_t errlen)
{
    if (st->running) {
        pthread_mutex_lock(&st->mu);
        st->done = 1;
        pthread_cond_broadcast(&st->cv);
        pthread_mutex_unlock(&st->mu);
        pthread_join(st->thread, NULL);
        st->running = 0;
    }
    if (st->failed) snprintf(err, errlen, "%s", st->err);
    return st->failed ? -1 : 0;
}

double taxis_renderstage_seconds(const struct taxis_renderstage *st) { return st->seconds; }

long taxis_renderstage_dropped(const struct taxis_renderstage *st) { return st->dropped; }

void taxis_renderstage_free(struct taxis_renderstage *st)
{
    if (!st) return;
    char err[TAXIS_MSG_MAX];
    taxis_renderstage_finish(st, err, sizeof err);
    pthread_mutex_destroy(&st->mu);
    pthread_cond_destroy(&st->cv);
    for (int k = 0; k < SNAPS; k++) taxis_snapshot_free(st->snap[k]);
    free(st);
}
