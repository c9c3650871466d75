/* run: the pipeline of `taxis run` and `taxis info`, read top to bottom:
 * scene -> simulation -> step -> snapshot -> render -> PNG and video -> data. */
#ifndef TAXIS_RUN_H
#define TAXIS_RUN_H

#include "media/image.h"

struct taxis_run_args {
    const char *scene;       /* scene file */
    const char *out;         /* output directory, NULL = out/<scene name> */
    const char *const *sets; /* KEY=VALUE overrides */
    int nsets;
    int threads; /* 0 = OpenMP default */
    int quiet;
    const char *reference;                  /* reference frames (a folder, or a run folder), or NULL */
    int update_reference;                   /* copy the frames into the reference instead of failing */
    const struct taxis_diff_tolerance *tol; /* of the comparison; NULL: the defaults */
    int timing;                             /* --timing: each stage's ms a frame at the end */
    int force;                              /* --force: clear an earlier run's files from the folder */
    const char *resume;                     /* --resume DIR: go on from DIR/checkpoint, or NULL */
};

/* The longest a run's file path is past its directory
 * ("/particles/1000000000000000.csv.part", "/frames/... .diff.png.tmp"). */
#define TAXIS_RUN_SUFFIX_MAX 64

/* Each returns the process exit status (0, 1, 2 or 130). */
int taxis_run(const struct taxis_run_args *a);
/* SIGINT and SIGTERM from now on set the run's interrupt flag: a run
 * interrupted before its first file is written exits 130 having written
 * nothing. main calls it first thing for `taxis run`. */
void taxis_run_catch_signals(void);
int taxis_info(const struct taxis_run_args *a);

#endif
