/* file: a file written under NAME.part and renamed once complete, and
 * the folders it goes into (file.h). */
#include "file.h"

#include <dirent.h>
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "model/safefile.h"
#include "model/util.h"

int taxis_file_open(struct taxis_file *tf, const char *path, char *err, size_t errlen)
{
    memset(tf, 0, sizeof *tf);
    if ((size_t)snprintf(tf->path, sizeof tf->path, "%s", path) >= sizeof tf->path) {
        snprintf(err, errlen, "%.200s...: path longer than %zu bytes", path, sizeof tf->path - 1);
        return -1;
    }
    snprintf(tf->part, sizeof tf->part, "%s.part", path);
    tf->f = taxis_fopen_fresh(tf->part);
    if (!tf->f) {
        snprintf(err, errlen, "%s: cannot write: %s", tf->part, strerror(errno));
        return -1;
    }
    return 0;
}

int taxis_file_check(struct taxis_file *tf)
{
    if (!tf->f || !ferror(tf->f)) return 0;
    if (!tf->err_no) tf->err_no = errno ? errno : EIO;
    return -1;
}

/* Cut a log back to its last complete row (a full disk can stop a write
 * in the middle of one). */
static void keep_whole_rows(const char *path)
{
    FILE *f = fopen(path, "r+");
    if (!f) return;
    char buf[4096];
    long end = fseek(f, 0, SEEK_END) == 0 ? ftell(f) : -1, keep = 0;
    for (long at = end; at > 0 && !keep;) {
        long from = at > (long)sizeof buf ? at - (long)sizeof buf : 0;
        size_t n = (size_t)(at - from);
        if (fseek(f, from, SEEK_SET) != 0 || fread(buf, 1, n, f) != n) break;
        for (size_t i = n; i > 0 && !keep; i--)
            if (buf[i - 1] == '\n') keep = from + (long)i;
        at = from;
    }
    if (end >= 0 && keep < end && ftruncate(fileno(f), keep) != 0) keep = -1;
    fclose(f);
}

int taxis_file_commit(struct taxis_file *tf, char *err, size_t errlen)
{
    if (!tf->f) return 0;
    errno = 0;
    if (fflush(tf->f) != 0 && !tf->err_no) tf->err_no = errno ? errno : EIO;
    if (ferror(tf->f) && !tf->err_no) tf->err_no = EIO;
    if (fclose(tf->f) != 0 && !tf->err_no) tf->err_no = errno ? errno : EIO;
    tf->f = NULL;
    if (tf->err_no) {
        snprintf(err, errlen, "%s: write failed: %s", tf->keep_rows ? tf->path : tf->part,
                 strerror(tf->err_no));
        if (tf->keep_rows) {
            keep_whole_rows(tf->part);
            rename(tf->part, tf->path);
        }
        remove(tf->part);
        return -1;
    }
    if (rename(tf->part, tf->path) != 0) {
        snprintf(err, errlen, "%s: cannot rename to %s: %s", tf->part, tf->path, strerror(errno));
        remove(tf->part);
        return -1;
    }
    return 0;
}

int taxis_mkdirs(const char *dir, char *err, size_t errlen)
{
    char buf[1024];
    if ((size_t)snprintf(buf, sizeof buf, "%s", dir) >= sizeof buf) {
        snprintf(err, errlen, "%.200s...: directory path longer than %zu bytes", dir, sizeof buf - 1);
        return -1;
    }
    for (char *p = buf + 1;; p++) {
        char c = *p;
        if (c == '/' || c == 0) {
            *p = 0;
            if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
                snprintf(err, errlen, "%s: cannot create directory: %s", buf, strerror(errno));
                return -1;
            }
            *p = c;
        }
        if (!c) break;
    }
    return 0;
}

/* ---- hashes of files ----------------------------------------------------- */

#define FNV_OFFSET 0xcbf29ce484222325ULL
#define FNV_PRIME 0x100000001b3ULL

static uint64_t fold_bytes(uint64_t h, const unsigned char *p, size_t n)
{
    for (size_t i = 0; i < n; i++) h = (h ^ p[i]) * FNV_PRIME;
    return h;
}

/* h with the bytes of the regular file at path; *ok 0 when it cannot be
 * read through. */
static uint64_t fold_contents(uint64_t h, const char *path, int *ok)
{
    *ok = 0;
    FILE *f = taxis_fopen_regular(path);
    if (!f) return h;
    unsigned char buf[1 << 16];
    for (size_t n; (n = fread(buf, 1, sizeof buf, f)) > 0;) h = fold_bytes(h, buf, n);
    *ok = !ferror(f);
    fclose(f);
    return h;
}

long taxis_file_hash(const char *path)
{
    int ok;
    const uint64_t h = fold_contents(FNV_OFFSET, path, &ok);
    if (!ok) return 0;
    return h ? (long)h : 1;
}

uint64_t taxis_fold_file(uint64_t h, const char *path)
{
    int ok;
    h = fold_contents(h, path, &ok);
    return ok ? h : fold_bytes(h, (const unsigned char *)"\0unreadable", 11);
}

static int by_name(const struct dirent **a, const struct dirent **b)
{
    return strcmp((*a)->d_name, (*b)->d_name);
}

static int not_dots(const struct dirent *e) { return strcmp(e->d_name, ".") && strcmp(e->d_name, ".."); }

uint64_t taxis_fold_folder(uint64_t h, const char *dir)
{
    struct dirent **names = NULL;
    const int n = scandir(dir, &names, not_dots, by_name);
    if (n < 0) return fold_bytes(h, (const unsigned char *)"\0unlistable", 11);
    for (int k = 0; k < n; k++) {
        char path[TAXIS_FILE_MAX];
        struct stat st;
        const int fits = snprintf(path, sizeof path, "%s/%s", dir, names[k]->d_name) < (int)sizeof path;
        if (fits && stat(path, &st) == 0 && S_ISREG(st.st_mode)) {
            h = fold_bytes(h, (const unsigned char *)names[k]->d_name, strlen(names[k]->d_name) + 1);
            h = taxis_fold_file(h, path);
        }
        free(names[k]);
    }
    free(names);
    return h;
}
