/* sweepplot: the sweep's figures from its table: sweep.png (a column of
 * results.csv -- the last step's structure count unless --metric names
 * another -- of each ok run against the varied keys) and
 * montage.png (each point's last frame, from its first run that rendered
 * one). media/sweepfig.c draws them. */
#include "model/util.h"
#include "sweeptable.h"

#include <dirent.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "figure/sweepfig.h"

static const char *base_name(const char *path, char *buf, size_t len)
{
    const char *b = strrchr(path, '/');
    snprintf(buf, len, "%.200s", b ? b + 1 : path);
    buf[strcspn(buf, ".")] = 0;
    return buf;
}

/* The columns of results.csv that sweep.png can plot: the last step's
 * numbers of series.csv, and the structure count's mean over the last
 * tenth of the steps (a detector's flicker at one step is not a collapse). */
static const struct metric {
    const char *name, *label;
    size_t offset;
} metrics[] = {
    { "structures", "structures", offsetof(struct taxis_sweep_row, structures) },
    { "structures_mean", "mean structures over the last tenth",
      offsetof(struct taxis_sweep_row, structures_mean) },
    { "active", "active agents", offsetof(struct taxis_sweep_row, active) },
    { "max_density", "largest density", offsetof(struct taxis_sweep_row, max_density) },
    { "signal_total", "signal total", offsetof(struct taxis_sweep_row, signal_total) },
    { "cfl", "Courant number", offsetof(struct taxis_sweep_row, cfl) },
    { "wall_seconds", "wall seconds", offsetof(struct taxis_sweep_row, wall_seconds) },
};
#define NMETRICS (sizeof metrics / sizeof metrics[0])

static const struct metric *find_metric(const char *name)
{
    for (size_t i = 0; i < NMETRICS; i++)
        if (!strcmp(metrics[i].name, name ? name : "structures")) return &metrics[i];
    return NULL;
}

int taxis_sweep_metric_known(const char *name) { return find_metric(name) != NULL; }

const char *taxis_sweep_metric_names(void)
{
    return "structures, structures_mean, active, max_density, signal_total, cfl, wall_seconds";
}

static int plot(const struct taxis_sweep *sw, const struct taxis_sweep_row *rows, const char *dir,
                const char *metric, char *err, size_t errlen)
{
    const struct metric *m = find_metric(metric);
    if (!m) {
        snprintf(err, errlen, "--metric %s: not a column sweep.png can plot (%s)", metric,
                 taxis_sweep_metric_names());
        return -1;
    }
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
        y[r] = rows[r].status == TAXIS_RUN_OK
                   ? *(const double *)(const void *)((const char *)&rows[r] + m->offset)
                   : NAN;
        if (rows[r].status == TAXIS_RUN_OK) steps = steps < 0 || steps == rows[r].steps ? rows[r].steps : -2;
    }
    char name[256], title[512], path[TAXIS_PATH_MAX + 32];
    if (m == &metrics[0])
        snprintf(title, sizeof title, "Structures detected, sweep %s",
                 base_name(sw->path, name, sizeof name));
    else snprintf(title, sizeof title, "%s, sweep %s", m->name, base_name(sw->path, name, sizeof name));
    char ylabel[96];
    if (m->offset == offsetof(struct taxis_sweep_row, structures_mean) ||
        m->offset == offsetof(struct taxis_sweep_row, wall_seconds))
        snprintf(ylabel, sizeof ylabel, "%s", m->label);
    else if (steps >= 0) snprintf(ylabel, sizeof ylabel, "%s at step %ld", m->label, steps);
    else snprintf(ylabel, sizeof ylabel, "%s at the last step", m->label);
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
                        const char *metric, char *err, size_t errlen)
{
    if (plot(sw, rows, dir, metric, err, errlen)) return -1;
    return montage(sw, rows, dir, err, errlen);
}
