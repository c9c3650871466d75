/* checkpoint_internal: the checkpoint as the run pipeline uses it
 * (internal to libtaxis; programs use taxis/checkpoint.h): the whole state of a run after a completed step, in one
 * versioned, checksummed binary file, so that a run can go on from it and
 * end as if it had never stopped (docs/OUTPUT.md).
 *
 * The file holds everything a later step reads -- the agents' positions
 * and per-agent fields, the next zone search's first radii, the signal
 * grid, detection's states, links with their weights, structures and
 * tracking memory, each agent's anchor, steps as a member and type
 * (behaviour.h) -- and the step, plus the marks the run pipeline gives
 * (frames made, lengths of the streaming CSV files). The model draws random
 * numbers only to place the agents, so there is no running random state;
 * the seed is part of the scene.
 *
 * It is tied to one scene and one build: it records a hash of the resolved
 * scene (time.steps left out, so a finished run can be extended) and the
 * build's id (a hash of the core's sources, the compiler and its flags),
 * and refuses to load with another of either, as it does a file that is
 * truncated, corrupt or of another format version.
 *
 * Layout (native byte order, which the header records): a 256-byte header
 * (magic, version, byte-order mark, payload length, CRC-32 of the payload,
 * scene hash, step, agents, patches, build id, CRC-32 of the header), then
 * the payload: tagged sections (a 4-byte tag, an 8-byte length, the bytes):
 * the model's state, the paths layer's trails when the run keeps them
 * (model/trails.h), the pipeline's marks and the montage's snapshots.
 * It is written under NAME.part, fsync'ed, renamed, and its folder
 * fsync'ed: a crash leaves the previous checkpoint or the new one, whole. */
#ifndef TAXIS_CHECKPOINT_INTERNAL_H
#define TAXIS_CHECKPOINT_INTERNAL_H

#include "taxis/checkpoint.h"

#include <stddef.h>
#include <stdint.h>

struct taxis_sim;
struct taxis_scene;

struct taxis_snapshot;

#define TAXIS_CHECKPOINT_VERSION 4

/* What the run pipeline records with the model's state to go on from it. */
struct taxis_run_marks {
    long frames;           /* frames handed to PNG and movie by then */
    long series_bytes;     /* lengths of series.csv, structures.csv and */
    long structures_bytes; /* events.csv once the step's rows were written */
    long events_bytes;
    long joins_bytes; /* and of joins.csv */
    /* The montage's snapshots taken by then (figure.steps, at most
     * TAXIS_MAX_MONTAGE): its panels are drawn at the end from all of them
     * with one colour range, so a run resumed after one of them needs it.
     * Read from the caller's on capture; allocated by taxis_checkpoint_load
     * (taxis_run_marks_free frees them). */
    int npanels;
    struct taxis_snapshot *const *panels;
    /* What a resume checks it keeps (version 3): the CRC-32 of the first
     * *_bytes bytes of each CSV file; movie_bytes and movie_crc are kept
     * 0 (a movie's bytes on disk at a step depend on its writer thread's
     * timing); a 64-bit FNV-1a hash of the
     * agents.init_file the run read at its start (0: none). */
    long series_crc, structures_crc, events_crc;
    long movie_bytes, movie_crc;
    long init_hash;
};

/* Free the snapshots taxis_checkpoint_load gave marks. */
void taxis_run_marks_free(struct taxis_run_marks *m);

/* A checkpoint in memory, captured at one step and written later; the
 * caller's storage, zeroed before the first capture, its buffer owned by
 * it until taxis_checkpoint_release. */
struct taxis_checkpoint {
    unsigned char *buf;
    size_t len, cap;
    long step;
};

/* Serialise sim (after a completed step, or prepared at step 0) and marks
 * into c, reusing its buffer. Returns 0, or -1 with err (out of memory). */
int taxis_checkpoint_capture(struct taxis_checkpoint *c, const struct taxis_sim *sim,
                             const struct taxis_run_marks *marks, char *err, size_t errlen);
/* Write c to path atomically (path.part, fsync, rename, fsync of the
 * folder). Returns 0, or -1 with err. */
int taxis_checkpoint_write(const struct taxis_checkpoint *c, const char *path, char *err, size_t errlen);
/* Capture sim and marks and write them to path as taxis_checkpoint_write
 * does, the same bytes, without holding them in memory (a checkpoint is
 * 72 B an agent and more; this needs a counting pass and 1 MiB). Returns
 * 0, or -1 with err. */
int taxis_checkpoint_write_now(const struct taxis_sim *sim, const struct taxis_run_marks *marks,
                               const char *path, char *err, size_t errlen);
/* Free c's buffer and zero c (it may be captured into again). */
void taxis_checkpoint_release(struct taxis_checkpoint *c);

/* Read path and check it against scene (the scene as resumed: its hash,
 * time.steps aside, must be the one recorded) and this build. Returns the
 * state at the recorded step with marks filled, a new simulation the
 * caller owns (taxis_sim_free) and steps on as any other, or NULL with err
 * saying what is wrong (another build or scene, truncated, corrupt, not a
 * checkpoint); nothing else is touched. */
struct taxis_sim *taxis_checkpoint_resume(const char *path, const struct taxis_scene *scene,
                                          struct taxis_run_marks *marks, char *err, size_t errlen);

/* The hash a checkpoint records of a scene (64-bit FNV-1a of its resolved
 * YAML with time.steps set to 0). */
uint64_t taxis_checkpoint_scene_hash(const struct taxis_scene *scene);
/* This build's id, as recorded in a checkpoint (hex digits). */
const char *taxis_checkpoint_build_id(void);

#endif
