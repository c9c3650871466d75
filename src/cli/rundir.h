/* rundir: the files a run writes in its folder (INTERFACE.md), known by
 * name so that a new run does not mix its files with an earlier run's
 * and --force removes exactly those, never a file the user put there. */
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

#endif
