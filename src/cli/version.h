/* version: `taxis --version`, the build and the libraries it runs with. */
#ifndef TAXIS_CLI_VERSION_H
#define TAXIS_CLI_VERSION_H

#include <stdio.h>

/* taxis's version and git commit, then one line each for the GL renderer
 * (a 1x1 context is made to ask it), libavcodec, libpng, libyaml, FreeType,
 * OpenMP and MPI (where built). Returns 0. */
int taxis_version_print(FILE *f);
/* The lines from GL to FreeType: those of the libraries of taxis-media.so
 * (version_media.c, in that module; modules.h). */
void taxis_version_media(FILE *f);

#endif
