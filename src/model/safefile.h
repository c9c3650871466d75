/* safefile: opening the files of a run folder so that nothing planted in
 * it (a symbolic link, a FIFO, a device, a stale temporary file) can turn
 * a write against another file or a read into a wait that never ends. */
#ifndef TAXIS_SAFEFILE_H
#define TAXIS_SAFEFILE_H

#include <stddef.h>
#include <stdio.h>

/* errno of an open refused because the path is not a regular file (a
 * FIFO, a device, a socket, a folder): taxis_open_why says so. */
#define TAXIS_ENOTREG EMEDIUMTYPE

/* strerror(e), or "not a regular file" for TAXIS_ENOTREG. */
const char *taxis_open_why(int e);

/* A temporary file (NAME.part, NAME.tmp) created afresh: whatever held
 * the name before -- a stale temporary file, a planted symbolic link -- is
 * removed first (never followed), then the file is made with O_CREAT |
 * O_EXCL | O_NOFOLLOW, so that a link planted meanwhile fails the open
 * instead of redirecting the write. An fd, or -1 with errno. */
int taxis_create_fresh(const char *path);
/* The same as a stdio stream opened for writing ("w" or "wb"). */
FILE *taxis_fopen_fresh(const char *path);

/* A file taxis reads (a scene, a checkpoint, an init file, a reference
 * frame), opened only if it is a regular file: opened without blocking
 * (a FIFO with no writer would block open() for ever) and checked with
 * fstat before anything is read. flags: O_RDONLY or O_WRONLY|O_APPEND
 * (O_NOFOLLOW is added to the latter: a file taxis goes on writing is its
 * own). An fd, or -1 with errno (TAXIS_ENOTREG: not a regular file). */
int taxis_open_regular(const char *path, int flags);
/* The same as a stdio stream opened for reading ("r"). */
FILE *taxis_fopen_regular(const char *path);

/* An empty path, or one that names the root folder ("/", "//", "/.",
 * "/..", "/tmp/.."): refused for every folder and file option, so that an
 * unset variable never makes taxis write, clear or read at "/". 0, or -1
 * with err "WHAT: ..." */
int taxis_path_check(const char *what, const char *path, char *err, size_t errlen);

/* What a path key or option names must be: a regular file taxis can open
 * for reading (TAXIS_READ_FILE: a font, an init file), or a folder whose
 * entries it can list and open (TAXIS_READ_DIR: render.shader_dir).
 * Checked when the scene or command line is read, so that "/" or a typo
 * is refused before anything is written, not when a frame is drawn. 0,
 * or -1 with why ("'/' is a folder, not a file", "no such file", ...). */
enum taxis_read_kind { TAXIS_READ_FILE, TAXIS_READ_DIR };
int taxis_path_readable(const char *path, enum taxis_read_kind kind, char *why, size_t n);

#endif
