/* taxis_limits: the fixed sizes and thresholds of taxis, each said once. Every
 * number a scene gives has its bounds in the key table (scene_keys.c);
 * these are the sizes of the buffers and lists that hold them, and the
 * sizes below which a loop is not worth sharing among threads. */
#ifndef TAXIS_LIMITS_H
#define TAXIS_LIMITS_H

/* A path as a scene or the command names it (agents.init_file, --out). */
#define TAXIS_PATH_MAX 1024
/* A folder of a run folder (DIR/particles), and a file in one
 * (DIR/particles/000300.csv): room for the names taxis adds to a path. */
#define TAXIS_DIR_MAX (TAXIS_PATH_MAX + 76)
#define TAXIS_FILE_MAX (TAXIS_PATH_MAX + 176)
/* An error message: a location, a key and what is wrong, or a quoted
 * message of a library below. */
#define TAXIS_MSG_MAX 2048

/* agents.disks and figure.steps hold at most this many entries. */
#define TAXIS_MAX_DISKS 64
#define TAXIS_MAX_MONTAGE 16
/* render.paths_length: the positions a trail keeps (the simulation keeps
 * 8 bytes an agent for each). */
#define TAXIS_MAX_PATHS_LENGTH 1000

/* Below this many agents a phase of the step or of detection runs on one
 * thread: the fork/join and barrier costs would exceed the work (results
 * are the same bits either way). A check pass (a read and a compare an
 * element) pays its fork and join only from TAXIS_CHECK_PAR_MIN on
 * (bench/HISTORY.md). */
#define TAXIS_PAR_MIN 2048
#define TAXIS_CHECK_PAR_MIN 32768

#endif
