/* version: what `taxis --version` prints (see version.h). The library
 * versions are those the process runs with (asked of the libraries), the
 * GL renderer that of a context made for the question. */
#include "run/version.h"

#include "sweep/sweep_mpi.h"
#include "taxis_git.h"

#ifndef TAXIS_VERSION
#define TAXIS_VERSION "0"
#endif

int taxis_version_print(FILE *f)
{
    fprintf(f, "taxis %s (git %s)\n", TAXIS_VERSION, TAXIS_GIT_DESCRIBE);
    taxis_version_media(f);
#ifdef _OPENMP
    fprintf(f, "  %-11s %d\n", "OpenMP", _OPENMP);
#endif
    char v[1024];
    if (taxis_mpi_built() && taxis_mpi_version(v, sizeof v) == 0) fprintf(f, "  %-11s %s\n", "MPI", v);
    else fprintf(f, "  %-11s not built\n", "MPI");
    return 0;
}
