/* figure: paper-like outputs: a montage of snapshots with panel labels,
 * a shared colorbar and a caption, and plots of series.csv. */
#ifndef TAXIS_FIGURE_H
#define TAXIS_FIGURE_H

#include <stddef.h>
#include <stdint.h>

struct taxis_scene;
struct taxis_snapshot;
struct taxis_figure;

/* A montage for scene s (figure.steps, figure.columns, figure.caption, the
 * render.* keys). Panels are square, side min(width, height). NULL: out of
 * memory. */
struct taxis_figure *taxis_figure_create(const struct taxis_scene *s, int width, int height);
void taxis_figure_free(struct taxis_figure *f);

/* Keep a deep copy of the snapshot of a montage step. The panels are drawn
 * in taxis_figure_write, all with one colour range (render.range if fixed,
 * else the union of the captured fields' ranges) and without overlays, so
 * that one colorbar is true for every panel. Returns 0 or -1 (memory). */
int taxis_figure_capture(struct taxis_figure *f, const struct taxis_snapshot *snap);
/* The snapshots kept so far, in the order captured (*n of them; f owns
 * them): what a checkpoint keeps, for a resumed run to capture again. */
struct taxis_snapshot *const *taxis_figure_snapshots(const struct taxis_figure *f, int *n);

/* Render the panels into <dir of path>/panels/NNNNNN.png with their
 * description panels/panels.txt (for taxis_figure_compose), then write the
 * montage PNG to path. Returns 0 or -1 with err. */
int taxis_figure_write(struct taxis_figure *f, const char *path, char *err, size_t errlen);

/* A --labels list ("a-d,1-4": comma-separated labels of up to 7
 * characters, or ranges of letters or of integers) expanded into at most
 * max labels; their count, or -1 with err. */
int taxis_figure_labels(const char *list, char (*out)[8], int max, char *err, size_t errlen);

/* `taxis figure`: one montage from the saved panels of several runs, one
 * block of rows per run (the paper's Fig. 3: one row per Da), as PNG, PDF
 * or SVG by out's extension. caption NULL or "": the key parameters (with
 * several runs, what differs between them after each run's labels, then
 * what they share); labels NULL or "": a, b, c, ..., else a --labels list
 * naming every panel in order ("a-d,1-4"); columns 0: automatic (all of a
 * run's panels in one row). font NULL or "": DejaVu Sans. dpi > 0: written
 * into a PNG (pHYs), the page size of a PDF or SVG, and the fonts sized in
 * points at it; 0: none (fonts from the panel side, vector pages at
 * TAXIS_FIG_VECTOR_DPI). Returns 0 or -1 with err. */
int taxis_figure_compose(const char *out, const char *const *run_dirs, int nruns, const char *caption,
                         const char *labels, int columns, const char *font, double dpi, char *err,
                         size_t errlen);

/* Plots of a run's series.csv into dir: structures.png (structures vs step)
 * and active.png (active / N vs step), titled with the scene's name, N
 * its agents.count: the run's own, not read again from
 * dir/scene.resolved.yaml, whose path keys (an init file gone since the
 * run began) need not pass a new run's checks. */
int taxis_plot_series(const char *series_csv, const char *dir, const char *name, long count, const char *font,
                      char *err, size_t errlen);

#endif
