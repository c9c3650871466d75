/* rundir: which files of a folder a run wrote (rundir.h). */
#include "rundir.h"

#include "core/scene_internal.h"
#include "core/util.h"

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* Files at the top of the folder, each also under NAME.part while written. */
static const char *const top_files[] = {
    "scene.resolved.yaml", "series.csv", "structures.csv", "events.csv", "movie.mp4",     "movie.mp4.resume",
    "checkpoint",          "figure.png", "structures.png", "active.png", "particles.pvd", "signal.pvd",
    "structures.pvd",      NULL
};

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

/* name is NNNNNN.EXT (6 digits) with one of ext, optionally + ".part"; or
 * panels.txt in panels/. */
static int run_file_name(const struct run_folder *f, const char *name)
{
    if (!strcmp(f->name, "panels") && (!strcmp(name, "panels.txt") || !strcmp(name, "panels.txt.part")))
        return 1;
    for (int k = 0; k < 6; k++)
        if (name[k] < '0' || name[k] > '9') return 0;
    if (name[6] != '.') return 0;
    const char *rest = name + 7;
    for (int e = 0; f->ext[e]; e++) {
        size_t l = strlen(f->ext[e]);
        if (!strncmp(rest, f->ext[e], l) && (!rest[l] || !strcmp(rest + l, ".part"))) return 1;
    }
    return 0;
}

int taxis_rundir_holds_run(const char *dir, char *what, size_t whatlen)
{
    char path[2100];
    for (int k = 0; top_files[k]; k++) {
        for (int part = 0; part < 2; part++) {
            snprintf(path, sizeof path, "%s/%s%s", dir, top_files[k], part ? ".part" : "");
            if (exists(path)) {
                snprintf(what, whatlen, "%s%s", top_files[k], part ? ".part" : "");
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

static int ends_with_part(const char *name)
{
    size_t l = strlen(name);
    return l > 5 && !strcmp(name + l - 5, ".part");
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
            if (ends_with_part(e->d_name) && run_file_name(&folders[k], e->d_name) &&
                taxis_path_join(path, sizeof path, sub, e->d_name) == 0)
                unlink(path);
        closedir(d);
    }
    for (int k = 0; top_files[k]; k++) {
        /* the streaming CSV files' .part are what a resume goes on with */
        if (!strcmp(top_files[k], "series.csv") || !strcmp(top_files[k], "structures.csv") ||
            !strcmp(top_files[k], "events.csv"))
            continue;
        snprintf(path, sizeof path, "%s/%s.part", dir, top_files[k]);
        unlink(path);
    }
    snprintf(path, sizeof path, "%s/movie.mp4.resume", dir);
    unlink(path);
}

int taxis_rundir_clear(const char *dir, char *err, size_t errlen)
{
    char path[2100];
    for (int k = 0; top_files[k]; k++)
        for (int part = 0; part < 2; part++) {
            snprintf(path, sizeof path, "%s/%s%s", dir, top_files[k], part ? ".part" : "");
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
