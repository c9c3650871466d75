/* output: the data files of a run (docs/SCENE.md, README): series.csv, particle and
 * link dumps, structures.csv, events.csv, joins.csv. Every file is written under a
 * temporary name and renamed only once complete. */
#ifndef TAXIS_OUTPUT_H
#define TAXIS_OUTPUT_H

#include <stddef.h>
#include <stdio.h>

struct taxis_sim;
struct taxis_step_stats;

/* A file being written: `path.part` until taxis_file_commit renames it. */
struct taxis_file {
    FILE *f;
    char path[1200];
    char part[1210];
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
/* The directory part of path: "." when it has no '/', "/" for a file at
 * the root. */
void taxis_path_dir(const char *path, char *dir, size_t len);

/* The streaming files of a run, opened together: the caller's storage,
 * filled by taxis_output_open and closed by taxis_output_close. */
struct taxis_output {
    char dir[1024];
    struct taxis_file series, structures, events, joins; /* joins: with detection only */
    int detection, differentiation;
};

/* What a run writes beyond the plain files, for taxis_output_open's
 * columns: structures, events and joins (detection.enabled), the series'
 * `differentiated` (differentiation.enabled). */
enum { TAXIS_OUTPUT_DETECTION = 1, TAXIS_OUTPUT_DIFFERENTIATION = 2 };

/* The streaming files: series.csv, structures.csv, events.csv, joins.csv. */
#define TAXIS_OUTPUT_STREAMS 4

/* Open series.csv, structures.csv and events.csv in dir (an existing
 * folder: taxis_mkdirs), and with TAXIS_OUTPUT_DETECTION in columns
 * joins.csv, each under NAME.part with its header row (structures and
 * events stay empty of rows without detection). Returns 0, or -1 with err filled (a file that
 * cannot be created; a path too long). */
int taxis_output_open(struct taxis_output *o, const char *dir, int columns, char *err, size_t errlen);
/* Resuming a run in dir: whether the streaming files (or their .part)
 * hold at least bytes[0..3] (joins.csv only with detection; 0 or -1 with
 * err; nothing changes), and then going on with them cut to those lengths
 * (under NAME.part until taxis_output_close, as when first written). */
int taxis_output_resume_check(const char *dir, int columns, const long bytes[TAXIS_OUTPUT_STREAMS], char *err,
                              size_t errlen);
int taxis_output_resume(struct taxis_output *o, const char *dir, int columns,
                        const long bytes[TAXIS_OUTPUT_STREAMS], char *err, size_t errlen);
/* The streaming files' lengths so far, rows still buffered included (0:
 * a file not written). */
void taxis_output_lengths(const struct taxis_output *o, long bytes[TAXIS_OUTPUT_STREAMS]);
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
/* The rows of joins.csv for the sim's last step (taxis_sim_joins; nothing
 * without detection). 0, or -1 once a write failed (errno in
 * o->joins.err_no). */
int taxis_output_joins(struct taxis_output *o, const struct taxis_sim *sim);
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
