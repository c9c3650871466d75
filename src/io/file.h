/* file: a file written under NAME.part and renamed only once complete, so
 * that nothing half-written lies under a final name; and the folders it
 * goes into. Used by every writer of a run folder. */
#ifndef TAXIS_FILE_H
#define TAXIS_FILE_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include "model/taxis_limits.h"

/* A file being written: `path.part` until taxis_file_commit renames it. */
struct taxis_file {
    FILE *f;
    char path[TAXIS_FILE_MAX];
    char part[TAXIS_FILE_MAX + 10];
    int keep_rows; /* a log (series, structures, events): kept on failure */
    int err_no;    /* errno of the first failed write, 0 none */
};

/* Open path.part. -1 with err: it cannot be created, or path is longer
 * than the buffer (never cut short). */
int taxis_file_open(struct taxis_file *tf, const char *path, char *err, size_t errlen);
/* After writes: 0, or -1 once any write has failed (its errno kept). */
int taxis_file_check(struct taxis_file *tf);
/* Flush, close and rename to the final name. Returns 0, or -1 with err
 * naming the cause (strerror). On a failed write a log keeps its whole
 * rows under the final name (as an interrupted run's would); any other
 * file is removed. Nothing stays under the .part name. */
int taxis_file_commit(struct taxis_file *tf, char *err, size_t errlen);

/* mkdir -p. Returns 0 or -1 with err. */
int taxis_mkdirs(const char *dir, char *err, size_t errlen);

/* A 64-bit FNV-1a hash of a file's bytes (never 0), or 0 if it cannot be
 * read. */
long taxis_file_hash(const char *path);

/* Hashes of what a run reads besides its scene, for a checkpoint to say
 * whether a resume reads the same: folded into h (FNV-1a 64), a regular
 * file's bytes (taxis_fold_file), a folder's regular files', name and
 * bytes, in the order of their names (taxis_fold_folder); something
 * unreadable folds in as a marker of its own. */
uint64_t taxis_fold_file(uint64_t h, const char *path);
uint64_t taxis_fold_folder(uint64_t h, const char *dir);

#endif
