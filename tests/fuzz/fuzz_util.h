/* fuzz_util: the input of one libFuzzer run as a file (the readers under
 * test take paths), on /dev/shm when it exists so no disk is touched. */
#ifndef TAXIS_FUZZ_UTIL_H
#define TAXIS_FUZZ_UTIL_H

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static char fuzz_dir_path[256];

static void fuzz_cleanup(void)
{
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", fuzz_dir_path);
    if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", fuzz_dir_path);
}

static const char *fuzz_dir(void)
{
    char *dir = fuzz_dir_path;
    if (!dir[0]) {
        const char *base = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
        snprintf(dir, sizeof fuzz_dir_path, "%s/taxis-fuzz-%ld", base, (long)getpid());
        char cmd[300];
        snprintf(cmd, sizeof cmd, "mkdir -p '%s'", dir);
        if (system(cmd) != 0) abort();
        atexit(fuzz_cleanup);
    }
    return dir;
}

/* Write data to DIR/name; returns the path (static storage, one per name slot). */
static const char *fuzz_file(const char *name, const uint8_t *data, size_t size)
{
    static char path[4][512];
    static int turn;
    char *p = path[turn++ % 4];
    snprintf(p, 512, "%s/%s", fuzz_dir(), name);
    FILE *f = fopen(p, "wb");
    if (!f) abort();
    if (size && fwrite(data, 1, size, f) != size) abort();
    if (fclose(f) != 0) abort();
    return p;
}

/* An input's first line, when it starts with "--set ", as a command-line
 * override KEY=VALUE in set (len bytes): returns 1, else 0. */
static inline int fuzz_first_set(const uint8_t *data, size_t size, char *set, size_t len)
{
    if (size <= 6 || memcmp(data, "--set ", 6) != 0) return 0;
    const uint8_t *nl = memchr(data, '\n', size);
    size_t n = (size_t)((nl ? nl : data + size) - data) - 6;
    if (n >= len) return 0;
    memcpy(set, data + 6, n);
    set[n] = '\0';
    return memchr(set, '\0', n) == NULL;
}

#endif
