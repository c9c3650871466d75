/* sweepplot: the sweep's figures from its table: sweep.png (the last
 * step's structure count of each ok run against the varied keys) and
 * montage.png (each point's last frame, from its first run that rendered
 * one). media/sweepfig.c draws them. */
#include "core/util.h"
#include "sweeptable.h"

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "media/sweepfig.h"

static const char *base_name(const char *path, char *buf, size_t len)
{
    const char *b = strrchr(path, '/');
    snprintf(buf, len, "%.200s", b ? b + 1 : path);
    buf[strcspn(buf, ".")] = 0;
    return buf;
}

static int plot(const struct taxis_sweep *sw, const struct taxis_sweep_row *rows, const char *dir, char *err,
                size_t errlen)
{
    struct taxis_sweep_axis axis[TAXIS_SWEEP_MAX_KEYS];
    for (int k = 0; k < sw->nkeys; k++)
        axis[k] = (struct taxis_sweep_axis){ sw->key[k].name, sw->key[k].nvalues,
                                             (const char *const *)sw->key[k].values };
    double *y = malloc((size_t)sw->nruns * sizeof *y);
    if (!y) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    long steps = -1;
    for (long r = 0; r < sw->nruns; r++) {
        y[r] = rows[r].status == TAXIS_RUN_OK ? rows[r].structures : NAN;
        if (rows[r].status == TAXIS_RUN_OK) steps = steps < 0 || steps == rows[r].steps ? rows[r].steps : -2;
    }
    char name[256], title[512], path[TAXIS_PATH_MAX + 32];
    snprintf(title, sizeof title, "Structures detected, sweep %s", base_name(sw->path, name, sizeof name));
    char ylabel[64];
    if (steps >= 0) snprintf(ylabel, sizeof ylabel, "structures at step %ld", steps);
    else snprintf(ylabel, sizeof ylabel, "structures at the last step");
    struct taxis_sweep_plot p = { sw->nkeys, axis, sw->nseeds ? sw->nseeds : 1, y, title, ylabel };
    snprintf(path, sizeof path, "%s/sweep.png", dir);
    int rc = taxis_sweep_plot_write(&p, path, NULL, err, errlen);
    free(y);
    return rc;
}

/* The last frame a run wrote (frames/NNNNNN.png, the largest step). */
static int last_frame(const char *rundir, char *path, size_t len)
{
    char frames[TAXIS_PATH_MAX + 128], best[256] = "";
    snprintf(frames, sizeof frames, "%s/frames", rundir);
    DIR *d = opendir(frames);
    if (!d) return 0;
    for (struct dirent *e; (e = readdir(d));) {
        size_t n = strlen(e->d_name);
        if (n == 10 && !strcmp(e->d_name + 6, ".png") && strcmp(e->d_name, best) > 0)
            snprintf(best, sizeof best, "%s", e->d_name);
    }
    closedir(d);
    if (!best[0]) return 0;
    return taxis_path_join(path, len, frames, best) == 0;
}

static int montage(const struct taxis_sweep *sw, const struct taxis_sweep_row *rows, const char *dir,
                   char *err, size_t errlen)
{
    enum { MAX = 64 };
    struct taxis_montage_tile tile[MAX];
    char png[MAX][TAXIS_PATH_MAX + 400], label[MAX][256];
    int n = 0;
    long per = sw->nseeds ? sw->nseeds : 1;
    for (long p = 0; p < sw->npoints && n < MAX; p++) {
        for (long s = 0; s < per; s++) {
            long r = p * per + s;
            char name[32], rundir[TAXIS_PATH_MAX + 64];
            if (rows[r].status != TAXIS_RUN_OK) continue;
            taxis_sweep_run_name(sw, r, name, sizeof name);
            snprintf(rundir, sizeof rundir, "%s/runs/%s", dir, name);
            if (!last_frame(rundir, png[n], sizeof png[n])) continue;
            size_t used = 0;
            label[n][0] = 0;
            for (int k = 0; k < sw->nkeys && used < sizeof label[n]; k++) {
                const char *key = strrchr(sw->key[k].name, '.');
                used += (size_t)snprintf(label[n] + used, sizeof label[n] - used, "%s%s = %s", k ? ", " : "",
                                         key ? key + 1 : sw->key[k].name,
                                         sw->key[k].values[taxis_sweep_value_index(sw, p, k)]);
            }
            if (used < sizeof label[n])
                snprintf(label[n] + used, sizeof label[n] - used, "%sseed %lu", sw->nkeys ? ", " : "",
                         taxis_sweep_seed(sw, r));
            tile[n] = (struct taxis_montage_tile){ png[n], label[n] };
            n++;
            break;
        }
    }
    if (n == 0) return 0; /* no run rendered frames */
    char name[256], title[512], path[TAXIS_PATH_MAX + 32];
    snprintf(title, sizeof title, "Last frame of each point, sweep %s%s",
             base_name(sw->path, name, sizeof name), sw->npoints > MAX ? " (the first points only)" : "");
    int last = sw->nkeys ? sw->key[sw->nkeys - 1].nvalues : 0;
    snprintf(path, sizeof path, "%s/montage.png", dir);
    return taxis_montage_write(tile, n, last > 1 && last <= 8 && n > last ? last : 0, title, path, NULL, err,
                               errlen);
}

int taxis_sweep_figures(const struct taxis_sweep *sw, const struct taxis_sweep_row *rows, const char *dir,
                        char *err, size_t errlen)
{
    if (plot(sw, rows, dir, err, errlen)) return -1;
    return montage(sw, rows, dir, err, errlen);
}
