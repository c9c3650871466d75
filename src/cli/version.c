/* version: what `taxis --version` prints (see version.h). The library
 * versions are those the process runs with (asked of the libraries), the
 * GL renderer that of a context made for the question. */
#include "version.h"

#include <ft2build.h>
#include FT_FREETYPE_H
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <png.h>
#include <yaml.h>

#ifdef TAXIS_HAVE_MPI
#include <mpi.h>
#endif

#include "render/glctx.h"
#include "taxis_git.h"

#ifndef TAXIS_VERSION
#define TAXIS_VERSION "0"
#endif

static void av_line(FILE *f, const char *name, unsigned v)
{
    fprintf(f, "  %-11s %u.%u.%u\n", name, v >> 16, (v >> 8) & 255u, v & 255u);
}

int taxis_version_print(FILE *f)
{
    fprintf(f, "taxis %s (git %s)\n", TAXIS_VERSION, TAXIS_GIT_DESCRIBE);
    char err[512];
    struct taxis_glctx *c = taxis_glctx_create(TAXIS_BACKEND_OSMESA, 1, 1, err, sizeof err);
    fprintf(f, "  %-11s %s\n", "GL", c ? taxis_glctx_info(c) : err);
    taxis_glctx_free(c);
    av_line(f, "libavcodec", avcodec_version());
    av_line(f, "libavformat", avformat_version());
    fprintf(f, "  %-11s %s\n", "libpng", png_get_libpng_ver(NULL));
    fprintf(f, "  %-11s %s\n", "libyaml", yaml_get_version_string());
    FT_Library ft;
    if (FT_Init_FreeType(&ft) == 0) {
        FT_Int a, b, p;
        FT_Library_Version(ft, &a, &b, &p);
        fprintf(f, "  %-11s %d.%d.%d\n", "FreeType", (int)a, (int)b, (int)p);
        FT_Done_FreeType(ft);
    }
#ifdef _OPENMP
    fprintf(f, "  %-11s %d\n", "OpenMP", _OPENMP);
#endif
#ifdef TAXIS_HAVE_MPI
    {
        char v[MPI_MAX_LIBRARY_VERSION_STRING];
        int len = 0;
        MPI_Get_library_version(v, &len); /* allowed before MPI_Init */
        while (len > 0 && (v[len - 1] == '\n' || v[len - 1] == '\0')) len--;
        fprintf(f, "  %-11s %.*s\n", "MPI", len, v);
    }
#else
    fprintf(f, "  %-11s not built\n", "MPI");
#endif
    return 0;
}
