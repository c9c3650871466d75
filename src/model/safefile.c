/* safefile: safe opens of a run folder's files (safefile.h). */
#define _GNU_SOURCE /* O_NOFOLLOW, O_CLOEXEC, EMEDIUMTYPE */
#include "safefile.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

const char *taxis_open_why(int e)
{
    return e == TAXIS_ENOTREG ? "not a regular file (a FIFO, a device or a folder)" : strerror(e);
}

int taxis_create_fresh(const char *path)
{
    struct stat st;
    /* a stale temporary file, or a link in its place: the link goes, its
     * target is never touched */
    if (lstat(path, &st) == 0 && !S_ISDIR(st.st_mode)) unlink(path);
    return open(path, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
}

FILE *taxis_fopen_fresh(const char *path)
{
    int fd = taxis_create_fresh(path);
    if (fd < 0) return NULL;
    FILE *f = fdopen(fd, "w");
    if (!f) {
        int e = errno;
        close(fd);
        unlink(path);
        errno = e;
    }
    return f;
}

int taxis_open_regular(const char *path, int flags)
{
    if (flags & O_WRONLY) flags |= O_NOFOLLOW;
    int fd = open(path, flags | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
    if (fd < 0) return errno == ELOOP ? (errno = TAXIS_ENOTREG, -1) : -1;
    struct stat st;
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        close(fd);
        errno = TAXIS_ENOTREG;
        return -1;
    }
    /* a regular file: reads and writes block as they usually do */
    int fl = fcntl(fd, F_GETFL);
    if (fl >= 0) fcntl(fd, F_SETFL, fl & ~O_NONBLOCK);
    return fd;
}

FILE *taxis_fopen_regular(const char *path)
{
    int fd = taxis_open_regular(path, O_RDONLY);
    if (fd < 0) return NULL;
    FILE *f = fdopen(fd, "r");
    if (!f) {
        int e = errno;
        close(fd);
        errno = e;
    }
    return f;
}

/* Whether path, read component by component, stays at the root: only
 * slashes, "." and ".." (each ".." at the root is the root). */
static int lexically_root(const char *p)
{
    if (p[0] != '/') return 0;
    while (*p) {
        while (*p == '/') p++;
        size_t n = strcspn(p, "/");
        if (n == 0) break;
        if (!(n == 1 && p[0] == '.') && !(n == 2 && p[0] == '.' && p[1] == '.')) return 0;
        p += n;
    }
    return 1;
}

int taxis_path_check(const char *what, const char *path, char *err, size_t errlen)
{
    if (!path || !path[0]) {
        snprintf(err, errlen, "%s: an empty path (an unset variable?): give a folder or file", what);
        return -1;
    }
    char real[PATH_MAX];
    if (lexically_root(path) || (realpath(path, real) && !strcmp(real, "/"))) {
        snprintf(err, errlen, "%s: '%s' is the root folder: give a folder of its own", what, path);
        return -1;
    }
    return 0;
}

/* Why path, which the open refused as not a regular file, is not one. */
static const char *not_regular_why(const char *path)
{
    struct stat st;
    if (stat(path, &st) != 0) return "is not a regular file";
    if (S_ISDIR(st.st_mode)) return "is a folder, not a file";
    if (S_ISFIFO(st.st_mode)) return "is a FIFO, not a regular file";
    if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode)) return "is a device, not a regular file";
    if (S_ISSOCK(st.st_mode)) return "is a socket, not a regular file";
    return "is not a regular file";
}

int taxis_path_readable(const char *path, enum taxis_read_kind kind, char *why, size_t n)
{
    if (kind == TAXIS_READ_FILE) {
        /* opened as its reader will open it: a FIFO cannot block here */
        const int fd = taxis_open_regular(path, O_RDONLY);
        if (fd >= 0) return close(fd), 0;
        const int e = errno;
        if (e == TAXIS_ENOTREG) snprintf(why, n, "'%s' %s", path, not_regular_why(path));
        else if (e == ENOENT) snprintf(why, n, "'%s': no such file", path);
        else snprintf(why, n, "'%s' cannot be read: %s", path, strerror(e));
        return -1;
    }
    const int fd = open(path, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) {
        const int e = errno;
        if (e == ENOTDIR) snprintf(why, n, "'%s' is not a folder", path);
        else if (e == ENOENT) snprintf(why, n, "'%s': no such folder", path);
        else snprintf(why, n, "'%s' cannot be read: %s", path, strerror(e));
        return -1;
    }
    close(fd);
    /* its files are opened by name: the folder must be searchable too */
    if (access(path, X_OK) != 0) {
        snprintf(why, n, "'%s' cannot be searched: %s", path, strerror(errno));
        return -1;
    }
    return 0;
}
