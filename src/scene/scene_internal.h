/* scene_internal: the scene's fields (internal to libtaxis; programs
 * reach them through taxis/scene.h's keys) -- the model's parameters
 * (model/params.h) and the run's options: render, video, output, figure
 * -- its defaults, and loading from YAML with --set overrides. */
#ifndef TAXIS_SCENE_INTERNAL_H
#define TAXIS_SCENE_INTERNAL_H

#include <stddef.h>
#include <stdio.h>
#include "model/params.h"
#include "model/taxis_limits.h"
#include "render_options.h"
#include "taxis/scene.h"

#define TAXIS_SCENE_NKEYS 81 /* room for every dotted key (scene.c checks) */

/* Where a key was last set, in taxis_scene.key_line[]: 0 = default,
 * > 0 = that 1-based line of taxis_scene.path, TAXIS_LINE_SET = by --set. */
#define TAXIS_LINE_SET (-1)

/* Bits of output.format. */
enum taxis_format { TAXIS_FORMAT_CSV = 1 << 0, TAXIS_FORMAT_VTK = 1 << 1 };

struct taxis_scene {
    char name[256];            /* scene file's base name without extension */
    char path[TAXIS_PATH_MAX]; /* file the scene was read from ("" if none) */

    struct taxis_model model; /* what the run computes (model/params.h) */

    /* render */
    int render;                   /* render.enabled = true */
    int width, height;            /* render.width/height = 512 x 512 */
    long every;                   /* render.every = 10 */
    unsigned layers;              /* render.layers = signal,links,particles,overlays */
    int paths_length;             /* render.paths_length = 30 (the paths layer's K) */
    enum taxis_backend backend;   /* render.backend = osmesa (env TAXIS_GL_BACKEND overrides) */
    int png;                      /* render.png = true: write frames/NNNNNN.png */
    enum taxis_colormap colormap; /* render.colormap = viridis (heatmap) */
    enum taxis_scale scale;       /* render.scale = linear */
    int range_auto;               /* render.range = auto, or [lo, hi] */
    double range_lo, range_hi;
    int view_all;                         /* render.view = all, or [x, y, half]: the window */
    double view_x, view_y, view_half;     /* a frame shows, widened to whole patches */
    double particle_radius;               /* render.particle_radius = 0.004 (domain units) */
    enum taxis_color_by color_by;         /* render.particle_color = structure */
    double particle_rgb[3];               /* render.particle_rgb = [1, 1, 1] */
    enum taxis_colormap link_colormap;    /* render.link_colormap = greys */
    double link_width;                    /* render.link_width = 1.5 (pixels) */
    enum taxis_link_path link_raster;     /* render.link_raster = cpu (or gl: one GL line a link) */
    enum taxis_link_path particle_raster; /* render.particle_raster = cpu (or gl: one GL point an agent) */
    char font[TAXIS_PATH_MAX];            /* render.font = "" (DejaVu Sans, found at run time) */
    char shader_dir[TAXIS_PATH_MAX];      /* render.shader_dir = "" (the built-in shaders) */

    /* video */
    int video;       /* video.enabled = true */
    int fps;         /* video.fps = 30 */
    int crf;         /* video.crf = 23 */
    char preset[32]; /* video.preset = ultrafast */
    char codec[32];  /* video.codec = libx264 */

    /* output */
    long dump_every;       /* output.dump_every = 0 */
    long checkpoint_every; /* output.checkpoint_every = 0 (only at the end and on a signal) */
    unsigned formats;      /* output.format = [csv] (bits of enum taxis_format) */

    /* figure (montage) */
    int nmontage; /* figure.steps = [] */
    long montage_steps[TAXIS_MAX_MONTAGE];
    int montage_columns; /* figure.columns = 0 (auto) */
    char caption[512];   /* figure.caption = "" (auto from key parameters) */
    int plots;           /* figure.plots = true: series plots as PNG */
    double figure_dpi;   /* figure.dpi = 0 (none): the montage's dots per inch, its fonts in points */

    /* Bookkeeping for error messages, not scene keys (not written, not
     * compared): where each key, disk and figure step was last set (see
     * TAXIS_LINE_SET). Filled by taxis_scene_load/_set, zero by _defaults. */
    int key_line[TAXIS_SCENE_NKEYS];
    int disk_line[TAXIS_MAX_DISKS];
    int montage_line[TAXIS_MAX_MONTAGE];
};

/* Fill every field of *s (the caller's storage) with its default: the
 * paper's Fig. 3 parameters (docs/SCENE.md, docs/MODEL.md). Cannot fail. */
void taxis_scene_defaults(struct taxis_scene *s);

/* Fill *s with the defaults, then the keys of the YAML file `path` (NULL
 * or "": none), then the nsets overrides sets[] ("key=value", as --set),
 * in order, then check the keys against each other (taxis_scene_validate).
 * The scene is plain data: nothing is allocated, nothing to free; sets
 * and path are not kept. Returns 0, or -1 with err (errlen bytes, the
 * caller's) filled as "file:line: key: what is wrong" -- an unknown key
 * names the nearest valid one and the section's keys. */
int taxis_scene_load(struct taxis_scene *s, const char *path, const char *const *sets, int nsets, char *err,
                     size_t errlen);

/* Apply one "key=value" override (--set) to *s: taxis_scene_set of the
 * key and value either side of the first '='. Returns 0, or -1 with err
 * filled ("--set: key: what is wrong"); a rejected value leaves *s as it
 * was. */
int taxis_scene_assign(struct taxis_scene *s, const char *assignment, char *err, size_t errlen);

/* The window a frame shows (render.view): nv x nv patches from patch
 * (ix0, iy0) (either may pass an edge of a periodic grid: wrap them),
 * centred at (cx, cy), half width half = nv delta / 2, drawn zoom = a / half
 * times larger than the whole domain. */
struct taxis_view {
    int ix0, iy0, nv;
    double cx, cy, half, zoom;
};

/* render.view widened to whole patches: the centre's patch-rounded
 * position, nv = ceil(2 half / delta) (at most P); with walls the window is
 * moved inside the domain. Returns 0 for render.view = all (v is then the
 * whole domain, zoom 1), 1 for a window. */
int taxis_scene_view(const struct taxis_scene *s, struct taxis_view *v);

#endif
