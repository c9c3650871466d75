/* framequeue: finished frames on their way to the disk. The renderer
 * acquires a free slot's RGBA buffer, draws into it and commits it; writer
 * threads then save it as PNG (two writers taking turns), encode it into the
 * movie and compare it with a reference frame, each in step order. A slot
 * is free again once every writer is done with it. */
#ifndef TAXIS_FRAMEQUEUE_H
#define TAXIS_FRAMEQUEUE_H

#include <stddef.h>
#include <stdint.h>

#include "media/image.h"

struct taxis_video;
struct taxis_framequeue;

struct taxis_framequeue_params {
    int width, height;                      /* of every frame */
    const char *frames_dir;                 /* write <frames_dir>/NNNNNN.png; NULL: no PNG */
    struct taxis_video *video;              /* encode each frame (not owned); NULL: no movie */
    const char *reference;                  /* compare with <reference>/NNNNNN.png; NULL: none */
    const struct taxis_diff_tolerance *tol; /* of the comparison; NULL: the defaults */
};

/* The comparison with --reference, over the frames committed: missing
 * counts the frames that have no reference (each also a failure). */
struct taxis_reference_summary {
    long compared, failed, missing;
    long worst_step;
    struct taxis_diff_result worst;
};

/* Start the writer threads. NULL: err says why. */
struct taxis_framequeue *taxis_framequeue_start(const struct taxis_framequeue_params *p, char *err,
                                                size_t errlen);

/* The next free slot's buffer (width * height * 4 bytes), waiting for one. */
uint8_t *taxis_framequeue_acquire(struct taxis_framequeue *q);

/* Hand the acquired slot over as the frame of step. rgba: the frame, copied
 * into the slot unless it is the slot's own buffer. -1: a writer has failed
 * (err says how); the frame is still queued. */
int taxis_framequeue_commit(struct taxis_framequeue *q, long step, const uint8_t *rgba, char *err,
                            size_t errlen);

/* Wait until every committed frame is written (the writers go on): a
 * checkpoint then knows the files hold them. */
void taxis_framequeue_drain(struct taxis_framequeue *q);

/* Write every committed frame and stop the writers. -1: a writer failed
 * (err: the first failure). Calling it again does nothing and returns the
 * same. */
int taxis_framequeue_finish(struct taxis_framequeue *q, char *err, size_t errlen);

const struct taxis_reference_summary *taxis_framequeue_reference(const struct taxis_framequeue *q);

/* Seconds the writers spent on PNG files and on the movie. */
void taxis_framequeue_seconds(const struct taxis_framequeue *q, double *png, double *video);

/* Finish if need be, then free. NULL: nothing. */
void taxis_framequeue_free(struct taxis_framequeue *q);

#endif
