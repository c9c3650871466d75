/* sweepfig: a sweep's figures, drawn on the CPU like the other figures:
 * a value (the structure count) against the varied keys — one key: a line
 * of the seeds' mean with their range as a band and each seed as a dot;
 * two: a heatmap of the mean; more: small multiples of heatmaps of the
 * first two, one panel per combination of the others — and a montage of
 * one frame per point. */
#ifndef TAXIS_SWEEPFIG_H
#define TAXIS_SWEEPFIG_H

#include <stddef.h>

/* A varied key and the labels of its values. */
struct taxis_sweep_axis {
    const char *name;
    int n;
    const char *const *labels;
};

/* Points in the order of nested loops over the axes (the last fastest),
 * nseeds values each: y[point * nseeds + s], NaN where a run gave none. */
struct taxis_sweep_plot {
    int naxes;
    const struct taxis_sweep_axis *axis;
    int nseeds;
    const double *y;
    const char *title;  /* above the plot */
    const char *ylabel; /* the value's name */
};

/* Write the plot as a PNG. font NULL: DejaVu Sans. Returns 0 or -1 with err. */
int taxis_sweep_plot_write(const struct taxis_sweep_plot *p, const char *path, const char *font, char *err,
                           size_t errlen);

/* One tile of the montage: a frame's PNG and a label under it. */
struct taxis_montage_tile {
    const char *png;
    const char *label;
};

/* The tiles on a grid of columns (0: about square), each scaled to the
 * same side, a title above. Returns 0 or -1 with err. */
int taxis_montage_write(const struct taxis_montage_tile *t, int n, int columns, const char *title,
                        const char *path, const char *font, char *err, size_t errlen);

#endif
