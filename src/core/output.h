/* output: the data files of a run (their writing: file.h) (docs/SCENE.md, README): series.csv, particle and
 * link dumps, structures.csv, events.csv. Every file is written under a
 * temporary name and renamed only once complete. */
#ifndef TAXIS_OUTPUT_H
#define TAXIS_OUTPUT_H

#include <stddef.h>
#include <stdio.h>
#include "core/file.h"

struct taxis_sim;
struct taxis_step_stats;

/* The streaming files of a run, opened together: the caller's storage,
 * filled by taxis_output_open and closed by taxis_output_close. */
struct taxis_output {
    char dir[1024];
    struct taxis_file series, structures, events;
    int detection;
};

/* Open series.csv, structures.csv and events.csv in dir (an existing
 * folder: taxis_mkdirs), each under NAME.part with its header row (the
 * last two stay empty of rows without detection). Returns 0, or -1 with
 * err filled (a file that cannot be created; a path too long). */
int taxis_output_open(struct taxis_output *o, const char *dir, int detection, char *err, size_t errlen);
/* Resuming a run in dir: whether series.csv, structures.csv and events.csv
 * (or their .part) hold at least bytes[0..2] (0 or -1 with err; nothing
 * changes), and then going on with them cut to those lengths (under
 * NAME.part until taxis_output_close, as when first written). */
int taxis_output_resume_check(const char *dir, const long bytes[3], char *err, size_t errlen);
int taxis_output_resume(struct taxis_output *o, const char *dir, int detection, const long bytes[3],
                        char *err, size_t errlen);
/* The streaming files' lengths so far, rows still buffered included. */
void taxis_output_lengths(const struct taxis_output *o, long bytes[3]);
/* Hand the rows buffered to the files. 0 or -1. */
int taxis_output_flush(struct taxis_output *o);

/* A row of series.csv (taxis_sim_stats gives it). Returns 0, or -1 once a
 * write failed (its errno is kept in o->series.err_no). */
int taxis_output_series(struct taxis_output *o, const struct taxis_step_stats *st);
/* The rows of structures.csv and events.csv for the sim's last step
 * (nothing without detection). 0, or -1 once a write failed (errno in
 * o->structures.err_no, o->events.err_no). */
int taxis_output_structures(struct taxis_output *o, const struct taxis_sim *sim);
int taxis_output_events(struct taxis_output *o, const struct taxis_sim *sim);
/* The dump of the sim's last step in the scene's output.format:
 * particles/NNNNNN.csv and links/NNNNNN.csv (csv), the VTK files (vtk.h),
 * and always particles/NNNNNN.json, the dump's step, time and mass; each
 * file written whole under NAME.part, then renamed. Returns 0, or -1 with
 * err filled (a file that cannot be written). */
int taxis_output_dump(struct taxis_output *o, const struct taxis_sim *sim, char *err, size_t errlen);
/* Commit every streaming file (taxis_file_commit). Returns 0, or -1 with
 * err naming the last that failed; the others are committed all the same. */
int taxis_output_close(struct taxis_output *o, char *err, size_t errlen);

#endif
