/* sweep: `taxis sweep` (INTERFACE.md, "Sweeps"): one scene run over every
 * combination of the varied keys' values and the seeds, each run a complete
 * `taxis run` folder, with one table and one figure for the whole sweep.
 * sweepfile.c reads and validates the sweep file, sweep.c runs it on this
 * machine (and drives the MPI queue of sweep_mpi.c), sweeptable.c keeps the
 * table and the runs' status files. */
#ifndef TAXIS_SWEEP_H
#define TAXIS_SWEEP_H

#include <stddef.h>
#include <stdio.h>

#include "scene/scene_internal.h"

/* Bounds on a sweep file (a bad or hostile file cannot make us allocate
 * without limit). */
#define TAXIS_SWEEP_MAX_KEYS 16          /* varied keys */
#define TAXIS_SWEEP_MAX_VALUES 10000     /* values of one key, and seeds */
#define TAXIS_SWEEP_MAX_SETS 256         /* `set` entries */
#define TAXIS_SWEEP_MAX_RUNS 1000000L    /* points x seeds */
#define TAXIS_SWEEP_MAX_BYTES (1L << 20) /* size of the sweep file */
#define TAXIS_SWEEP_VALUE_MAX 1024       /* one value's text */

struct taxis_sweep_key {
    char name[64]; /* dotted scene key */
    int line;      /* its line in the sweep file */
    int nvalues;
    char **values; /* each as --set writes it (lists comma-separated) */
    int *value_line;
};

struct taxis_sweep {
    char path[TAXIS_PATH_MAX];   /* the sweep file */
    char origin[TAXIS_PATH_MAX]; /* the file it was resolved from: path, or a resolved file's `sweep` */
    char scene[TAXIS_PATH_MAX];  /* the scene, resolved against the sweep file's folder */
    int nsets;                   /* `set` of the file, then --set of the command line */
    char **sets;                 /* "key=value" */
    int *set_line;               /* line in the sweep file, TAXIS_LINE_SET for --set */
    int nkeys;
    struct taxis_sweep_key key[TAXIS_SWEEP_MAX_KEYS];
    int nseeds; /* 0: no `seeds`, one run a point with the scene's seed */
    unsigned long *seeds;
    unsigned long scene_seed;    /* time.seed of the scene and sets, when nseeds == 0 */
    long npoints, nruns;         /* nruns = npoints * max(nseeds, 1) */
    long file_points, file_runs; /* a resolved file's `points` and `runs` (0: none) */
    int name_width;              /* digits of a run's folder name */
};

/* Read and validate sweep file path; cli_sets are the command line's --set.
 * Every run's scene is validated (exit-2 errors before anything runs):
 * returns 0, or -1 with err as "file:line: key: what is wrong". */
int taxis_sweep_load(struct taxis_sweep *sw, const char *path, const char *const *cli_sets, int ncli,
                     char *err, size_t errlen);
void taxis_sweep_free(struct taxis_sweep *sw);

/* Run r's point index, its value index for key k, and its seed. */
long taxis_sweep_point(const struct taxis_sweep *sw, long r);
int taxis_sweep_value_index(const struct taxis_sweep *sw, long point, int k);
unsigned long taxis_sweep_seed(const struct taxis_sweep *sw, long r);

/* Run r's folder name ("0042"). */
void taxis_sweep_run_name(const struct taxis_sweep *sw, long r, char *buf, size_t len);

/* Run r's overrides, in order: the sets, each varied key's value, then
 * time.seed. Fills up to max pointers into buf (the strings live there);
 * returns the count, or -1 if buf is too small. */
int taxis_sweep_run_sets(const struct taxis_sweep *sw, long r, const char **sets, int max, char *buf,
                         size_t buflen);

/* A message of point p's scene that names a key as "--set: KEY: ...":
 * the sweep file's line of the set or value it came from instead, where
 * it came from that file. */
void taxis_sweep_locate(const struct taxis_sweep *sw, long point, char *err, size_t errlen);

/* Run r's scene, resolved (0, or -1 with err), and a hash of its resolved
 * text: what a run folder is checked against before it is reused. */
int taxis_sweep_run_scene(const struct taxis_sweep *sw, long r, struct taxis_scene *s, char *err,
                          size_t errlen);
unsigned long long taxis_sweep_run_hash(const struct taxis_sweep *sw, long r);
/* The same hash of any resolved scene (a run folder's scene.resolved.yaml,
 * read back, hashes as the run's scene). */
unsigned long long taxis_sweep_scene_hash(const struct taxis_scene *s);

/* The sweep as run: the file it came from, the scene's absolute path, the
 * sets in force, the values, the seeds and the counts -- a sweep file that
 * taxis_sweep_load reads back to the same runs (and writes back the same). */
int taxis_sweep_write(const struct taxis_sweep *sw, FILE *f);

/* Write text to path atomically (a temporary name unique to this process,
 * then rename), so that concurrent writers on a shared file system never
 * leave a half-written file. Returns 0 or -1 with err. */
int taxis_write_atomic(const char *path, const char *text, size_t len, char *err, size_t errlen);

/* ---- the command -------------------------------------------------------- */

struct taxis_sweep_args {
    const char *file;        /* SWEEP.yaml */
    const char *out;         /* NULL: out/<sweep file's base name> */
    const char *const *sets; /* --set, for every run */
    int nsets;
    int jobs; /* 0: the cores (of this rank) */
    int quiet;
    long task;          /* >= 0: run only this run (--task I) */
    int collect;        /* --collect: table and figures from what is there */
    int slurm;          /* --slurm: print an sbatch script */
    const char *exe;    /* the taxis binary the runs are started with */
    const char *metric; /* --metric: the results.csv column sweep.png plots (NULL: structures) */
};

/* Returns the process exit status: 0 every run ok, 1 some run failed, 2 a
 * bad sweep file, key or command line, 130 interrupted. */
int taxis_sweep_main(const struct taxis_sweep_args *a);

#endif
