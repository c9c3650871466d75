/* file: a file written under NAME.part and renamed once complete, and
 * the folders it goes into (file.h). */
#include "file.h"

#include <errno.h>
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
