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

#include "model/safefile.h"

/* Files at the top of the folder, each also under NAME.part while written. */
static const char *const top_files[] = { "scene.resolved.yaml", "series.csv",     "structures.csv",
                                         "events.csv",          "joins.csv",      "movie.mp4",
                                         "movie.mp4.resume",    "checkpoint",     "figure.png",
                                         "structures.png",      "active.png",     "particles.pvd",
                                         "signal.pvd",          "structures.pvd", NULL };

/* Folders, and the extensions of the NNNNNN.EXT files a run writes in each. */
struct run_folder {
    const char *name;
    const char *const ext[4];
};
static const struct run_folder folders[] = {
    { "frames", { "png", "diff.png", NULL } },
    { "particles", { "csv", "json", "vtu", NULL } },
    { "links", { "csv", NULL } },
    { "signal", { "vti", NULL } },
    { "structures", { "vtp", NULL } },
    { "panels", { "png", NULL } },
};
enum { NFOLDERS = sizeof folders / sizeof folders[0] };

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

/* The temporary names a file of the run has while it is written: .part
 * (data files, checkpoint) and .tmp (PNG files). */
static const char *const temp_suffix[] = { ".part", ".tmp", NULL };

/* rest is "" or one of temp_suffix. */
static int final_or_temp(const char *rest)
{
    if (!rest[0]) return 1;
    for (int k = 0; temp_suffix[k]; k++)
        if (!strcmp(rest, temp_suffix[k])) return 1;
    return 0;
}

/* name is NNNNNN.EXT (a step of 6 digits or more: past step 999999 the
 * names grow) with one of ext, optionally with a temporary suffix; or
 * panels.txt in panels/. */
static int run_file_name(const struct run_folder *f, const char *name)
{
    if (!strcmp(f->name, "panels") && !strncmp(name, "panels.txt", 10) && final_or_temp(name + 10)) return 1;
    size_t digits = strspn(name, "0123456789");
    if (digits < 6 || digits > 20 || name[digits] != '.') return 0;
    const char *rest = name + digits + 1;
    for (int e = 0; f->ext[e]; e++) {
        size_t l = strlen(f->ext[e]);
        if (!strncmp(rest, f->ext[e], l) && final_or_temp(rest + l)) return 1;
    }
    return 0;
}

int taxis_rundir_holds_run(const char *dir, char *what, size_t whatlen)
{
    char path[2100];
    for (int k = 0; top_files[k]; k++) {
        for (int t = -1; t < 0 || temp_suffix[t]; t++) {
            const char *suffix = t < 0 ? "" : temp_suffix[t];
            snprintf(path, sizeof path, "%s/%s%s", dir, top_files[k], suffix);
            if (exists_not_folder(path)) {
                snprintf(what, whatlen, "%s%s", top_files[k], suffix);
                return 1;
            }
        }
    }
    for (int k = 0; k < NFOLDERS; k++) {
        if (taxis_path_join(path, sizeof path, dir, folders[k].name) == 0 && exists(path)) {
            snprintf(what, whatlen, "%s/", folders[k].name);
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

static int ends_with_temp(const char *name)
{
    size_t l = strlen(name);
    for (int k = 0; temp_suffix[k]; k++) {
        size_t t = strlen(temp_suffix[k]);
        if (l > t && !strcmp(name + l - t, temp_suffix[k])) return 1;
    }
    return 0;
}

void taxis_rundir_clear_parts(const char *dir)
{
    char path[2100];
    for (int k = 0; k < NFOLDERS; k++) {
        char sub[TAXIS_DIR_MAX];
        if (taxis_path_join(sub, sizeof sub, dir, folders[k].name)) continue;
        DIR *d = opendir(sub);
        if (!d) continue;
        struct dirent *e;
        while ((e = readdir(d)) != NULL)
            if (ends_with_temp(e->d_name) && run_file_name(&folders[k], e->d_name) &&
                taxis_path_join(path, sizeof path, sub, e->d_name) == 0)
                unlink(path);
        closedir(d);
    }
    for (int k = 0; top_files[k]; k++) {
        /* the streaming CSV files' .part are what a resume goes on with */
        if (!strcmp(top_files[k], "series.csv") || !strcmp(top_files[k], "structures.csv") ||
            !strcmp(top_files[k], "events.csv") || !strcmp(top_files[k], "joins.csv"))
            continue;
        for (int t = 0; temp_suffix[t]; t++) {
            snprintf(path, sizeof path, "%s/%s%s", dir, top_files[k], temp_suffix[t]);
            unlink(path);
        }
    }
    snprintf(path, sizeof path, "%s/movie.mp4.resume", dir);
    unlink(path);
}

int taxis_rundir_clear(const char *dir, char *err, size_t errlen)
{
    char path[2100];
    for (int k = 0; top_files[k]; k++)
        for (int t = -1; t < 0 || temp_suffix[t]; t++) {
            snprintf(path, sizeof path, "%s/%s%s", dir, top_files[k], t < 0 ? "" : temp_suffix[t]);
            if (remove_file(path, err, errlen)) return -1;
        }
    for (int k = 0; k < NFOLDERS; k++) {
        char sub[TAXIS_DIR_MAX];
        if (taxis_path_join(sub, sizeof sub, dir, folders[k].name)) {
            snprintf(err, errlen, "%s: path too long", dir);
            return -1;
        }
        DIR *d = opendir(sub);
        if (!d) continue;
        struct dirent *e;
        int rc = 0;
        while (rc == 0 && (e = readdir(d)) != NULL) {
            if (!run_file_name(&folders[k], e->d_name)) continue;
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
    snprintf(path, sizeof path, "%s/%s", dir, TAXIS_LOCK_NAME);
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

long taxis_file_hash(const char *path)
{
    FILE *f = taxis_fopen_regular(path);
    if (!f) return 0;
    uint64_t h = 0xcbf29ce484222325ULL;
    unsigned char buf[1 << 16];
    for (size_t n; (n = fread(buf, 1, sizeof buf, f)) > 0;)
        for (size_t i = 0; i < n; i++) h = (h ^ buf[i]) * 0x100000001b3ULL;
    const int bad = ferror(f);
    fclose(f);
    if (bad) return 0;
    return h ? (long)h : 1;
}
