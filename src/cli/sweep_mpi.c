/* sweep_mpi: rank 0's work queue over MPI point-to-point messages (see
 * sweep_mpi.h). Messages: a worker's request (no data), rank 0's answer
 * (a run index, -1 for none left), a worker's result ("RUN\n" then the
 * run's status text) and a worker's last word (no data). */
#include "sweep_mpi.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The functions taxis-mpi.so hands the command, as one table (modules.h):
 * the one name the module exports is its getter's. */
#define TAXIS_MPI_FUNCTIONS(X) \
    X(taxis_mpi_version)       \
    X(taxis_mpi_start)         \
    X(taxis_mpi_stop)          \
    X(taxis_mpi_agree)         \
    X(taxis_mpi_share)         \
    X(taxis_mpi_request)       \
    X(taxis_mpi_report)        \
    X(taxis_mpi_finished)      \
    X(taxis_mpi_serve)

struct taxis_mpi_fns {
#define TAXIS_MPI_MEMBER(name) __typeof__(&name) name;
    TAXIS_MPI_FUNCTIONS(TAXIS_MPI_MEMBER)
#undef TAXIS_MPI_MEMBER
};
__attribute__((visibility("default"))) const struct taxis_mpi_fns *taxis_mpi_fns(void);

int taxis_mpi_launched(void)
{
    /* OpenMPI's and the PMI launchers' variables for the world size */
    const char *vars[] = { "OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE" };
    for (int i = 0; i < 3; i++) {
        const char *v = getenv(vars[i]);
        if (v && atoi(v) > 1) return 1;
    }
    return 0;
}

#ifdef TAXIS_HAVE_MPI

#include <mpi.h>

enum { TAG_REQUEST = 1, TAG_RUN, TAG_RESULT, TAG_FINISHED };
enum { RESULT_MAX = 8192 };

int taxis_mpi_built(void) { return 1; }

int taxis_mpi_version(char *buf, size_t len)
{
    char v[MPI_MAX_LIBRARY_VERSION_STRING];
    int n = 0;
    MPI_Get_library_version(v, &n); /* allowed before MPI_Init */
    while (n > 0 && (v[n - 1] == '\n' || v[n - 1] == '\0')) n--;
    snprintf(buf, len, "%.*s", n, v);
    return 0;
}

int taxis_mpi_start(int *rank, int *size, int *local_ranks)
{
    if (MPI_Init(NULL, NULL) != MPI_SUCCESS) return -1;
    MPI_Comm_rank(MPI_COMM_WORLD, rank);
    MPI_Comm_size(MPI_COMM_WORLD, size);
    MPI_Comm local;
    MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &local);
    MPI_Comm_size(local, local_ranks);
    MPI_Comm_free(&local);
    return 0;
}

void taxis_mpi_stop(void) { MPI_Finalize(); }

int taxis_mpi_agree(int rc)
{
    int all = rc;
    MPI_Allreduce(&rc, &all, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    return all;
}

int taxis_mpi_share(int rc)
{
    MPI_Bcast(&rc, 1, MPI_INT, 0, MPI_COMM_WORLD);
    return rc;
}

long taxis_mpi_request(void)
{
    long run = -1;
    MPI_Send(NULL, 0, MPI_BYTE, 0, TAG_REQUEST, MPI_COMM_WORLD);
    MPI_Recv(&run, 1, MPI_LONG, 0, TAG_RUN, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    return run;
}

void taxis_mpi_report(long run, const char *text)
{
    char buf[RESULT_MAX];
    int n = snprintf(buf, sizeof buf, "%ld\n%s", run, text);
    if (n >= (int)sizeof buf) n = (int)sizeof buf - 1;
    MPI_Send(buf, n + 1, MPI_CHAR, 0, TAG_RESULT, MPI_COMM_WORLD);
}

void taxis_mpi_finished(void) { MPI_Send(NULL, 0, MPI_BYTE, 0, TAG_FINISHED, MPI_COMM_WORLD); }

int taxis_mpi_serve(long (*next)(void *ctx), void (*done)(void *ctx, long run, const char *text), void *ctx)
{
    static int finished = 0;
    for (;;) {
        int flag = 0;
        MPI_Status st;
        MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
        if (!flag) return finished;
        if (st.MPI_TAG == TAG_RESULT) {
            char buf[RESULT_MAX];
            MPI_Recv(buf, RESULT_MAX, MPI_CHAR, st.MPI_SOURCE, TAG_RESULT, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            buf[RESULT_MAX - 1] = 0;
            char *nl = strchr(buf, '\n');
            if (nl) done(ctx, strtol(buf, NULL, 10), nl + 1);
            continue;
        }
        MPI_Recv(NULL, 0, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (st.MPI_TAG == TAG_REQUEST) {
            long run = next(ctx);
            MPI_Send(&run, 1, MPI_LONG, st.MPI_SOURCE, TAG_RUN, MPI_COMM_WORLD);
        } else if (st.MPI_TAG == TAG_FINISHED) {
            finished++;
        }
    }
}

const struct taxis_mpi_fns *taxis_mpi_fns(void)
{
    static const struct taxis_mpi_fns fns = {
#define TAXIS_MPI_INIT(name) .name = name,
        TAXIS_MPI_FUNCTIONS(TAXIS_MPI_INIT)
#undef TAXIS_MPI_INIT
    };
    return &fns;
}

#elif defined TAXIS_MPI_MODULE

/* The command's side: each function forwards to the same function of
 * taxis-mpi.so (this file built with TAXIS_HAVE_MPI), opened on the first
 * call, which only a sweep under mpirun makes (modules.h). */
#include "modules.h"

#define FORWARD(name)      \
    __typeof__(&name) f_ = \
        ((const struct taxis_mpi_fns *)taxis_module_table(TAXIS_MPI_MODULE_FILE, "taxis_mpi_fns"))->name

int taxis_mpi_built(void) { return taxis_module_available(TAXIS_MPI_MODULE_FILE); }

int taxis_mpi_version(char *buf, size_t len)
{
    FORWARD(taxis_mpi_version);
    return f_(buf, len);
}

int taxis_mpi_start(int *rank, int *size, int *local_ranks)
{
    FORWARD(taxis_mpi_start);
    return f_(rank, size, local_ranks);
}

void taxis_mpi_stop(void)
{
    FORWARD(taxis_mpi_stop);
    f_();
}

int taxis_mpi_agree(int rc)
{
    FORWARD(taxis_mpi_agree);
    return f_(rc);
}

int taxis_mpi_share(int rc)
{
    FORWARD(taxis_mpi_share);
    return f_(rc);
}

long taxis_mpi_request(void)
{
    FORWARD(taxis_mpi_request);
    return f_();
}

void taxis_mpi_report(long run, const char *text)
{
    FORWARD(taxis_mpi_report);
    f_(run, text);
}

void taxis_mpi_finished(void)
{
    FORWARD(taxis_mpi_finished);
    f_();
}

int taxis_mpi_serve(long (*next)(void *ctx), void (*done)(void *ctx, long run, const char *text), void *ctx)
{
    FORWARD(taxis_mpi_serve);
    return f_(next, done, ctx);
}

#else

int taxis_mpi_built(void) { return 0; }
int taxis_mpi_version(char *buf, size_t len)
{
    (void)buf;
    (void)len;
    return -1;
}
int taxis_mpi_start(int *rank, int *size, int *local_ranks)
{
    *rank = 0;
    *size = *local_ranks = 1;
    return -1;
}
void taxis_mpi_stop(void) {}
int taxis_mpi_agree(int rc) { return rc; }
int taxis_mpi_share(int rc) { return rc; }
long taxis_mpi_request(void) { return -1; }
void taxis_mpi_report(long run, const char *text)
{
    (void)run;
    (void)text;
}
void taxis_mpi_finished(void) {}
int taxis_mpi_serve(long (*next)(void *ctx), void (*done)(void *ctx, long run, const char *text), void *ctx)
{
    (void)next;
    (void)done;
    (void)ctx;
    return 0;
}

#endif
