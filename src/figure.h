/* figure: paper-like outputs: a montage of captured frames with panel labels,
 * a shared colorbar and a caption, and plots of series.csv. */
#ifndef TAXIS_FIGURE_H
#define TAXIS_FIGURE_H

#include <stddef.h>
#include <stdint.h>

struct taxis_scene;
struct taxis_figure;

struct taxis_figure *taxis_figure_create(const struct taxis_scene *s, int width, int height);
void taxis_figure_free(struct taxis_figure *f);
/* Keep a copy of the frame of `step` (RGBA, row 0 at the top). */
int taxis_figure_capture(struct taxis_figure *f, long step, const uint8_t *rgba);
/* Write the montage PNG. Returns 0 or -1 with err. */
int taxis_figure_write(struct taxis_figure *f, const char *path, char *err, size_t errlen);
/* Plots of a run's series.csv into dir (structures.png, active.png). */
int taxis_plot_series(const char *series_csv, const char *dir, const char *font,
                      char *err, size_t errlen);

#endif
