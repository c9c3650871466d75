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
};

int taxis_file_open(struct taxis_file *tf, const char *path, char *err, size_t errlen);
/* Flush, close and rename to the final name. Returns 0 or -1. */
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
int taxis_output_series(struct taxis_output *o, const struct taxis_step_stats *st);
/* Structures and events of the sim's last step. */
int taxis_output_structures(struct taxis_output *o, const struct taxis_sim *sim);
int taxis_output_events(struct taxis_output *o, const struct taxis_sim *sim);
/* particles/NNNNNN.csv and links/NNNNNN.csv of the sim's last step. */
int taxis_output_dump(struct taxis_output *o, const struct taxis_sim *sim, char *err, size_t errlen);
/* Commit every streaming file. Returns 0 or -1. */
int taxis_output_close(struct taxis_output *o, char *err, size_t errlen);

#endif
