/* renderstage: frames drawn on a thread of their own. The simulation
 * acquires a free snapshot, fills it and commits it, then goes on with the
 * next steps while the frame is drawn, so stepping, drawing and encoding
 * overlap. The renderer and its GL context live and die in that thread;
 * frames are drawn in order from the snapshots alone, so they are the same
 * bytes as when drawn in line. */
#ifndef TAXIS_RENDERSTAGE_H
#define TAXIS_RENDERSTAGE_H

#include <stddef.h>

struct taxis_render_options;
struct taxis_sim;
struct taxis_snapshot;
struct taxis_framequeue;
struct taxis_renderstage;

/* Start the thread and wait for its renderer (a shader or context error is
 * reported here). Snapshots are sized for sim; threads > 0 sets the
 * thread's OpenMP team; ro->interrupt (NULL: none) is the run's interrupt
 * flag, which stops taxis_renderstage_acquire waiting. NULL: err says
 * why. */
struct taxis_renderstage *taxis_renderstage_start(const struct taxis_render_options *ro, int threads,
                                                  const struct taxis_sim *sim, char *err, size_t errlen);

/* The next free snapshot, waiting for the renderer to finish with one;
 * NULL once the interrupt flag is set (the frame is then not made). */
struct taxis_snapshot *taxis_renderstage_acquire(struct taxis_renderstage *st);

/* Hand the acquired snapshot (filled) over to be drawn, its frame drawn
 * straight into a slot of frames and committed there. frames NULL: drawn
 * only (a montage step without a frame, so that the renderer sees every
 * snapshot). -1: the stage has failed (err). */
int taxis_renderstage_commit(struct taxis_renderstage *st, struct taxis_framequeue *frames, char *err,
                             size_t errlen);

/* Wait until every snapshot committed has been drawn and handed to its
 * frame queue (the thread goes on). */
void taxis_renderstage_drain(struct taxis_renderstage *st);

/* Drain, but if the snapshots committed are not all drawn within
 * `seconds`, the renderer gives up the frame it is drawing and those left
 * (taxis_renderstage_dropped counts them) within milliseconds: for an
 * interrupted run, which is to stop within a second even when a frame
 * takes several. */
void taxis_renderstage_drain_within(struct taxis_renderstage *st, double seconds);

/* Draw every snapshot committed and stop the thread. -1: something failed
 * (err: the first failure). Calling it again does nothing and returns the
 * same. */
int taxis_renderstage_finish(struct taxis_renderstage *st, char *err, size_t errlen);

/* Seconds spent drawing. */
double taxis_renderstage_seconds(const struct taxis_renderstage *st);

/* Snapshots committed but not drawn (taxis_renderstage_drain_within): the
 * frames the run counted that no file holds. */
long taxis_renderstage_dropped(const struct taxis_renderstage *st);

/* Finish if need be, then free. NULL: nothing. */
void taxis_renderstage_free(struct taxis_renderstage *st);

#endif
