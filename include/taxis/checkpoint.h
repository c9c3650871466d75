/* checkpoint: the whole state of a run after a completed step in one
 * versioned, checksummed file, so that a run can go on from it and end as
 * if it had never stopped (docs/OUTPUT.md). A checkpoint is tied to one
 * scene (time.steps aside) and to one build of libtaxis, and refuses to
 * load with another of either, as it does a truncated or corrupt file. */
#ifndef TAXIS_CHECKPOINT_H
#define TAXIS_CHECKPOINT_H

#include <stddef.h>
#include "taxis/status.h"

struct taxis_sim;
struct taxis_scene;

/* Write sim's state (after a completed step, or prepared at step 0) to
 * path atomically: path.part, fsync, rename, fsync of the folder, so that a
 * crash leaves the file before or after, whole. Returns TAXIS_OK, or
 * TAXIS_E_NOMEM or TAXIS_E_IO with err filled. */
TAXIS_API int taxis_checkpoint_save(const struct taxis_sim *sim, const char *path, char *err, size_t errlen);

/* The simulation path holds, checked against scene (its resolved keys,
 * time.steps aside, must be those it was saved with) and this build: a
 * new simulation the caller owns (taxis_sim_free) and steps on as any
 * other, bit for bit as the one saved would have. NULL with err saying
 * what is wrong (another build or scene, truncated, corrupt, not a
 * checkpoint). */
TAXIS_API struct taxis_sim *taxis_checkpoint_load(const char *path, const struct taxis_scene *scene,
                                                  char *err, size_t errlen);

/* The step recorded in path's header, or -1 (err filled) if it is no
 * readable checkpoint of this format. */
TAXIS_API long taxis_checkpoint_step(const char *path, char *err, size_t errlen);

#endif
