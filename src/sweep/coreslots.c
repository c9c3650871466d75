/* coreslots: flock(2) slots for the cores a user's sweeps share
 * (coreslots.h says why). */
#define _GNU_SOURCE /* sched_getaffinity */
#include "coreslots.h"

#include <errno.h>
#include <fcntl.h>
#include <sched.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

/* FNV-1a over the indices of the cores this process may use: processes
 * with the same mask share a folder, processes bound elsewhere do not. */
static uint32_t mask_hash(void)
{
    uint32_t h = 2166136261u;
    cpu_set_t set;
    if (sched_getaffinity(0, sizeof set, &set) != 0) return h;
    for (int c = 0; c < CPU_SETSIZE; c++) {
        if (!CPU_ISSET(c, &set)) continue;
        for (int b = 0; b < 4; b++) {
            h ^= (uint32_t)((unsigned)c >> (8 * b)) & 0xffu;
            h *= 16777619u;
        }
    }
    return h;
}

void taxis_coreslots_open(struct taxis_coreslots *s, int cores)
{
    s->dir[0] = '\0';
    s->cores = cores;
    if (cores < 1) return;
    const char *tmp = getenv("TMPDIR");
    if (!tmp || !*tmp) tmp = "/tmp";
    char dir[sizeof s->dir];
    int n = snprintf(dir, sizeof dir, "%s/taxis-cores-%lu-%08x", tmp, (unsigned long)getuid(), mask_hash());
    if (n < 0 || (size_t)n >= sizeof dir) return;
    if (mkdir(dir, 0700) != 0 && errno != EEXIST) return;
    /* only a real folder of ours: not a link or someone else's folder */
    struct stat st;
    if (lstat(dir, &st) != 0 || !S_ISDIR(st.st_mode) || st.st_uid != getuid()) return;
    snprintf(s->dir, sizeof s->dir, "%s", dir);
}

/* Slot k's lock, or -1 when another process holds it (or it cannot be
 * opened, which counts as held: no slot is taken that is not locked). */
static int try_slot(const struct taxis_coreslots *s, int k)
{
    char path[sizeof s->dir + 16];
    snprintf(path, sizeof path, "%s/%d", s->dir, k);
    int fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0600);
    if (fd < 0) return -1;
    if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
        close(fd);
        return -1;
    }
    return fd;
}

int taxis_coreslots_take(const struct taxis_coreslots *s, int n, int *fds)
{
    for (int i = 0; i < n; i++) fds[i] = -1;
    if (!s->dir[0]) return 1;
    int got = 0;
    for (int k = 0; k < s->cores && got < n; k++) {
        int fd = try_slot(s, k);
        if (fd >= 0) fds[got++] = fd;
    }
    if (got == n) return 1;
    taxis_coreslots_give(got, fds); /* all or none: a run needs them all */
    return 0;
}

void taxis_coreslots_give(int n, int *fds)
{
    for (int i = 0; i < n; i++) {
        if (fds[i] >= 0) close(fds[i]); /* closing the description drops the lock */
        fds[i] = -1;
    }
}
