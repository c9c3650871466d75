/* output: the data files of a run (docs/SCENE.md, README): series.csv, particle and
 * link dumps, structures.csv, events.csv. Every file is written under a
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
    int keep_rows;              /* a log (series, structures, events): kept on failure */
    int err_no;                 /* errno of the first failed write, 0 none */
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

/* The streaming files of a run, opened together. */
struct taxis_output {
    char dir[1024];
    struct taxis_file series, structures, events;
    int detection;
};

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

int taxis_output_series(struct taxis_output *o, const struct taxis_step_stats *st);
/* Structures and events of the sim's last step. */
int taxis_output_structures(struct taxis_output *o, const struct taxis_sim *sim);
int taxis_output_events(struct taxis_output *o, const struct taxis_sim *sim);
/* The dump of the sim's last step in the scene's output.format:
 * particles/NNNNNN.csv and links/NNNNNN.csv (csv), the VTK files (vtk.h),
 * and always particles/NNNNNN.json, the dump's step, time and mass. */
int taxis_output_dump(struct taxis_output *o, const struct taxis_sim *sim, char *err, size_t errlen);
/* Commit every streaming file. Returns 0 or -1. */
int taxis_output_close(struct taxis_output *o, char *err, size_t errlen);

#endif
