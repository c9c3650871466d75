/* modules: the parts of the command that load large library stacks --
 * the renderer and the movie writer (GL through OSMesa and LLVM, FreeType,
 * libavcodec with every codec: taxis-media.so) and the sweep over MPI
 * ranks (OpenMPI: taxis-mpi.so) -- built as modules that the command
 * opens on first use. `taxis info`, `--help`, a run without frames and a
 * sweep's dispatcher then load only the model's libraries, and start in a
 * few milliseconds instead of the dynamic loader's tenth of a second.
 *
 * A module is looked for beside the executable (the build tree), then in
 * TAXIS_MODULE_DIR relative to it (the install: lib/taxis beside libtaxis).
 * libtaxis itself still holds the renderer and the writer for embedders. */
#ifndef TAXIS_CLI_MODULES_H
#define TAXIS_CLI_MODULES_H

/* The address of function `name` of the module file `module` (opened
 * once, thread-safe). A module that cannot be opened, or lacks the
 * function, is fatal: the message names the file and the reason, exit 1. */
void *taxis_module_symbol(const char *module, const char *name);
/* The table of functions the module's function `getter` returns, looked
 * up on the first call (thread-safe; fatal as taxis_module_symbol). Each
 * module exports only its getter, so its functions may stay hidden. */
const void *taxis_module_table(const char *module, const char *getter);
/* 1 when the module can be opened (opening it). */
int taxis_module_available(const char *module);

#define TAXIS_MEDIA_MODULE "taxis-media.so"
#define TAXIS_MPI_MODULE_FILE "taxis-mpi.so"

#endif
