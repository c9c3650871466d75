/* sweeptable: what a sweep knows of each run. A run's outcome is its status
 * file (DIR/status/RUN.yaml, written once the run has ended, atomically):
 * the same text goes from an MPI rank to rank 0, and --collect and a
 * resumed sweep read it back. results.csv is the table of every run. */
#ifndef TAXIS_SWEEPTABLE_H
#define TAXIS_SWEEPTABLE_H

#include <stddef.h>

#include "sweep.h"

enum taxis_run_status { TAXIS_RUN_PENDING = 0, TAXIS_RUN_OK, TAXIS_RUN_FAILED, TAXIS_RUN_INTERRUPTED };

/* One row of results.csv (the varied values and the seed follow from the
 * run's index). Numbers unknown are NaN. */
struct taxis_sweep_row {
    enum taxis_run_status status;
    long steps; /* the last step of series.csv */
    double wall_seconds;
    double structures, active, max_density, signal_total, cfl; /* the last step's */
    double structures_mean;                                    /* over the last tenth of the steps */
    double groups, ari;      /* the last values series.csv gives (the steps that count groups) */
    double joins;            /* rows of joins.csv (NaN: none written) */
    double join_first[4];    /* shares of them closest, youngest, least dense, smallest (joinshares.h) */
    unsigned long long hash; /* taxis_sweep_run_hash of the keys it ran with */
    int rank;                /* the MPI rank that ran it (0 without MPI) */
    char message[512];
};

const char *taxis_run_status_name(enum taxis_run_status s);
void taxis_sweep_row_clear(struct taxis_sweep_row *row);

/* The last step's figures, structures_mean and the last groups and ari
 * from rundir/series.csv, and the joins from rundir/joins.csv; the fields
 * stay NaN (steps 0) when it has no rows (groups and ari: no value). */
void taxis_sweep_row_summarize(struct taxis_sweep_row *row, const char *rundir);

/* A row as status text (YAML) and back. parse returns 0, or -1 when the
 * text is not a status (err says why). */
int taxis_sweep_row_format(const struct taxis_sweep_row *row, const char *name, char *buf, size_t len);
int taxis_sweep_row_parse(struct taxis_sweep_row *row, const char *text, size_t len, char *err,
                          size_t errlen);

/* DIR/status/NAME.yaml. read: 1 read, 0 none there, -1 unreadable (err). */
int taxis_sweep_status_write(const char *dir, const char *name, const struct taxis_sweep_row *row, char *err,
                             size_t errlen);
int taxis_sweep_status_read(const char *dir, const char *name, struct taxis_sweep_row *row, char *err,
                            size_t errlen);

/* results.csv of every run, atomically. Returns 0 or -1 with err. */
int taxis_sweep_table_write(const struct taxis_sweep *sw, const struct taxis_sweep_row *rows,
                            const char *path, char *err, size_t errlen);

/* DIR/sweep.png (the column metric of results.csv, NULL: structures,
 * against the varied keys) and, where the runs rendered frames,
 * DIR/montage.png (each point's last frame). sweepplot.c. */
int taxis_sweep_figures(const struct taxis_sweep *sw, const struct taxis_sweep_row *rows, const char *dir,
                        const char *metric, char *err, size_t errlen);
/* Whether sweep.png can plot the column name; the names, comma-separated. */
int taxis_sweep_metric_known(const char *name);
const char *taxis_sweep_metric_names(void);

#endif
