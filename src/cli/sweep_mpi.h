/* sweep_mpi: the runs of a sweep shared among MPI ranks by a work queue:
 * rank 0 hands out run indices one at a time on request (so a long run
 * never holds back the others) and takes each finished run's status text;
 * it runs work of its own between messages. Without MPI in the build the
 * functions are stubs and taxis_mpi_built() is 0; with it, the command's
 * functions forward to taxis-mpi.so (modules.h), which is only opened for
 * a sweep under mpirun. */
#ifndef TAXIS_SWEEP_MPI_H
#define TAXIS_SWEEP_MPI_H

#include <stddef.h>

/* 1 when this process was started by mpirun/mpiexec among several ranks. */
int taxis_mpi_launched(void);
int taxis_mpi_built(void);
/* The MPI library's version text; 0, or -1 without MPI. */
int taxis_mpi_version(char *buf, size_t len);

/* MPI_Init; this rank, the ranks, and the ranks on this host. */
int taxis_mpi_start(int *rank, int *size, int *local_ranks);
void taxis_mpi_stop(void);

/* The largest rc over the ranks (every rank calls it). */
int taxis_mpi_agree(int rc);
/* Rank 0's rc to every rank. */
int taxis_mpi_share(int rc);

/* A worker (rank > 0): the next run index to do, -1 when none is left;
 * report a finished run's status text; say it has stopped. */
long taxis_mpi_request(void);
void taxis_mpi_report(long run, const char *text);
void taxis_mpi_finished(void);

/* Rank 0: answer every message waiting. next gives a run index for a
 * request (-1: none left), done takes a worker's finished run. Returns the
 * number of workers that have stopped so far. */
int taxis_mpi_serve(long (*next)(void *ctx), void (*done)(void *ctx, long run, const char *text), void *ctx);

#endif
