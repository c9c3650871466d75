/* rundir: which files of a folder a run wrote (rundir.h). */
#include "rundir.h"

#include "scene/scene_internal.h"
#include "model/util.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include "io/runfiles.h"
#include "model/safefile.h"

static int exists(const char *path)
{
    struct stat st;
    return lstat(path, &st) == 0;
}

/* A file or link there: a folder of a run file's name is the user's. */
static int exists_not_folder(const char *path)
{
    struct stat st;
    return lstat(path, &st) == 0 && !S_ISDIR(st.st_mode);
}

/* Row k is a file of the run at the top of its folder / one of its folders. */
static int top_file(int k)
{
    const struct taxis_runfile *f = &taxis_runfiles[k];
    return f->forced && f->in == TAXIS_RUNFILE_TOP && f->kind == TAXIS_RUNFILE_FILE;
}

static int run_folder(int k)
{
    const struct taxis_runfile *f = &taxis_runfiles[k];
    return f->forced && f->kind == TAXIS_RUNFILE_FOLDER;
}

int taxis_rundir_holds_run(const char *dir, char *what, size_t whatlen)
{
    char path[2100];
    for (int k = 0; k < TAXIS_RUNFILE_COUNT; k++) {
        if (!top_file(k)) continue;
        for (int t = -1; t < 0 || taxis_runfile_temp[t]; t++) {
            const char *suffix = t < 0 ? "" : taxis_runfile_temp[t];
            snprintf(path, sizeof path, "%s/%s%s", dir, taxis_runfiles[k].name, suffix);
            if (exists_not_folder(path)) {
                snprintf(what, whatlen, "%s%s", taxis_runfiles[k].name, suffix);
                return 1;
            }
        }
    }
    for (int k = 0; k < TAXIS_RUNFILE_COUNT; k++) {
        if (run_folder(k) && taxis_runfile_path(path, sizeof path, dir, k, 0) == 0 && exists(path)) {
            snprintf(what, whatlen, "%s/", taxis_runfiles[k].name);
            return 1;
        }
    }
    return 0;
}

static int remove_file(const char *path, char *err, size_t errlen)
{
    if (unlink(path) != 0 && errno != ENOENT) {
        snprintf(err, errlen, "%s: cannot remove: %s", path, strerror(errno));
        return -1;
    }
    return 0;
}

/* The name in the run's folder `folder` is the run's file: its row, that
 * row's file under a temporary name in *temp. -1: the user's. */
static int run_file(int folder, const char *name, int *temp)
{
    const int k = taxis_runfile_match(folder, name, temp);
    return k >= 0 && taxis_runfiles[k].forced ? k : -1;
}

void taxis_rundir_clear_parts(const char *dir)
{
    char path[2100];
    for (int k = 0; k < TAXIS_RUNFILE_COUNT; k++) {
        char sub[TAXIS_DIR_MAX];
        if (!run_folder(k) || taxis_runfile_path(sub, sizeof sub, dir, k, 0)) continue;
        DIR *d = opendir(sub);
        if (!d) continue;
        struct dirent *e;
        int temp;
        while ((e = readdir(d)) != NULL)
            if (run_file(k, e->d_name, &temp) >= 0 && temp &&
                taxis_path_join(path, sizeof path, sub, e->d_name) == 0)
                unlink(path);
        closedir(d);
    }
    for (int k = 0; k < TAXIS_RUNFILE_COUNT; k++) {
        /* a file a resume goes on with keeps its .part */
        if (!top_file(k) || taxis_runfiles[k].resume == TAXIS_RESUME_CONTINUES) continue;
        for (int t = 0; taxis_runfile_temp[t]; t++) {
            snprintf(path, sizeof path, "%s/%s%s", dir, taxis_runfiles[k].name, taxis_runfile_temp[t]);
            unlink(path);
        }
    }
    for (int k = 0; k < TAXIS_RUNFILE_COUNT; k++)
        if (top_file(k) && taxis_runfiles[k].resume == TAXIS_RESUME_REMOVES &&
            taxis_runfile_path(path, sizeof path, dir, k, 0) == 0)
            unlink(path);
}

int taxis_rundir_clear(const char *dir, char *err, size_t errlen)
{
    char path[2100];
    for (int k = 0; k < TAXIS_RUNFILE_COUNT; k++)
        for (int t = -1; top_file(k) && (t < 0 || taxis_runfile_temp[t]); t++) {
            snprintf(path, sizeof path, "%s/%s%s", dir, taxis_runfiles[k].name,
                     t < 0 ? "" : taxis_runfile_temp[t]);
            if (remove_file(path, err, errlen)) return -1;
        }
    for (int k = 0; k < TAXIS_RUNFILE_COUNT; k++) {
        char sub[TAXIS_DIR_MAX];
        if (!run_folder(k)) continue;
        if (taxis_runfile_path(sub, sizeof sub, dir, k, 0)) {
            snprintf(err, errlen, "%s: path too long", dir);
            return -1;
        }
        DIR *d = opendir(sub);
        if (!d) continue;
        struct dirent *e;
        int rc = 0, temp;
        while (rc == 0 && (e = readdir(d)) != NULL) {
            if (run_file(k, e->d_name, &temp) < 0) continue;
            if (taxis_path_join(path, sizeof path, sub, e->d_name)) {
                snprintf(err, errlen, "%s/%s: path too long", sub, e->d_name);
                rc = -1;
            } else {
                rc = remove_file(path, err, errlen);
            }
        }
        closedir(d);
        if (rc) return -1;
        rmdir(sub); /* only if the user left nothing in it */
    }
    return 0;
}

/* The process holding an flock on the file of inode ino, from the
 * kernel's table of locks (/proc/locks): this host's only; 0 if none is
 * found (a holder on another host of a shared file system). */
static long lock_holder(unsigned long ino)
{
    FILE *f = fopen("/proc/locks", "r");
    char line[256];
    long pid = 0;
    while (f && !pid && fgets(line, sizeof line, f)) {
        char kind[16], dev[64];
        long p;
        unsigned long i;
        /* "1: FLOCK  ADVISORY  WRITE 4046 08:01:1234 0 EOF"; waiters have "->" */
        if (sscanf(line, "%*d: %15s %*s %*s %ld %63s", kind, &p, dev) != 3 || strcmp(kind, "FLOCK")) continue;
        const char *c = strrchr(dev, ':');
        if (c && sscanf(c + 1, "%lu", &i) == 1 && i == ino) pid = p;
    }
    if (f) fclose(f);
    return pid;
}

int taxis_lock_take(const char *path, const char *what, char *err, size_t errlen)
{
    int fd = open(path, O_RDONLY | O_CREAT | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK, 0666);
    struct stat st;
    if (fd < 0 || fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        snprintf(err, errlen, "%s: cannot make its lock file: %s", path,
                 fd < 0 && errno != ELOOP ? strerror(errno) : "not a regular file");
        if (fd >= 0) close(fd);
        return -1;
    }
    if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
        const int e = errno;
        close(fd);
        const long pid = e == EWOULDBLOCK ? lock_holder((unsigned long)st.st_ino) : 0;
        if (e != EWOULDBLOCK) snprintf(err, errlen, "%s: cannot lock: %s", path, strerror(e));
        else if (pid > 0)
            snprintf(err, errlen, "%s is in use by process %ld: wait for it to end, or stop it", what, pid);
        else
            snprintf(err, errlen,
                     "%s is in use by another process (on another host?): wait for it to end, or stop it",
                     what);
        return -1;
    }
    return fd;
}

int taxis_rundir_lock(const char *dir, char *err, size_t errlen)
{
    char path[2100];
    if (taxis_runfile_path(path, sizeof path, dir, TAXIS_RUNFILE_LOCK, 0)) {
        snprintf(err, errlen, "%s: path too long", dir);
        return -1;
    }
    return taxis_lock_take(path, dir, err, errlen);
}

int taxis_prefix_extend(struct taxis_prefix *p, const char *path, long upto)
{
    if (upto <= p->bytes) return 0;
    const int fd = taxis_open_regular(path, O_RDONLY);
    if (fd < 0) return -1;
    unsigned char buf[1 << 16];
    uLong crc = p->crc;
    long at = p->bytes;
    while (at < upto) {
        const size_t want = (size_t)(upto - at) < sizeof buf ? (size_t)(upto - at) : sizeof buf;
        const ssize_t got = pread(fd, buf, want, at);
        if (got <= 0) {
            close(fd);
            return -1;
        }
        crc = crc32(crc, buf, (uInt)got);
        at += got;
    }
    close(fd);
    p->bytes = at;
    p->crc = crc;
    return 0;
}

int taxis_prefix_check(const char *path, const struct taxis_prefix *want, char *err, size_t errlen)
{
    struct taxis_prefix got = { 0, crc32(0L, Z_NULL, 0) };
    if (taxis_prefix_extend(&got, path, want->bytes) != 0) {
        snprintf(err, errlen, "%s: cannot read its first %ld bytes, which the checkpoint counts on", path,
                 want->bytes);
        return -1;
    }
    if (got.crc != want->crc) {
        snprintf(err, errlen,
                 "%s: its first %ld bytes are not the ones the checkpoint recorded (edited, or another "
                 "run's): it cannot be continued",
                 path, want->bytes);
        return -1;
    }
    return 0;
}
