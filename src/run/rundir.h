/* rundir: the files a run writes in its folder (INTERFACE.md), known by
 * the table of io/runfiles.h so that a new run does not mix its files
 * with an earlier run's and --force removes exactly those, never a file
 * the user put there. */
#ifndef TAXIS_RUNDIR_H
#define TAXIS_RUNDIR_H

#include <stddef.h>

/* 1 if dir holds a file or folder a run writes (its name in what), else 0. */
int taxis_rundir_holds_run(const char *dir, char *what, size_t whatlen);

/* Remove every file a run writes in dir, and each of the run's folders
 * left empty then. Files of other names stay, and so do the folders that
 * hold them. Returns 0, or -1 with err (the first file that could not go). */
int taxis_rundir_clear(const char *dir, char *err, size_t errlen);

/* Remove the half-written files (NAME.part) a killed run left of the
 * run's files, except the streaming CSV files a resume goes on with. */
void taxis_rundir_clear_parts(const char *dir);

/* The lock file of a run folder (and of a sweep's folder), the row
 * TAXIS_RUNFILE_LOCK of io/runfiles.h: one process owns the folder while
 * it holds an flock(2) on it, which the kernel releases however the
 * process ends. The file stays empty: its holder is found in the
 * kernel's table of locks. */

/* Take the lock at path (made if need be, never through a link) for this
 * process: its fd, kept open for as long as the process owns what it
 * locks (close it to give it back). -1 with err: another process holds it
 * ("WHAT is in use by taxis process PID"), or it cannot be made. */
int taxis_lock_take(const char *path, const char *what, char *err, size_t errlen);

/* taxis_lock_take of DIR/.taxis-lock (TAXIS_RUNFILE_LOCK). */
int taxis_rundir_lock(const char *dir, char *err, size_t errlen);

/* A file's first bytes and their CRC-32, followed as it grows (a CSV log,
 * the movie): what a checkpoint records and a resume checks it keeps. */
struct taxis_prefix {
    long bytes;
    unsigned long crc;
};

/* Extend p over path's bytes up to upto (upto < p->bytes: p unchanged).
 * 0, or -1 (the file is shorter or cannot be read). */
int taxis_prefix_extend(struct taxis_prefix *p, const char *path, long upto);

/* Whether path's first want->bytes bytes have the CRC-32 want->crc: 0,
 * or -1 with err (shorter, other bytes, unreadable). */
int taxis_prefix_check(const char *path, const struct taxis_prefix *want, char *err, size_t errlen);

#endif
