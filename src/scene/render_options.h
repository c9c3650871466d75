/* render_options: the renderer's own parameters -- the values of the
 * render.* keys (layers, colormaps, scale, particle colouring, the path
 * that draws links and particles, the GL backend) and the options struct
 * taxis_renderer_create takes. The scene holds these values (scene.h
 * includes this header); the renderer sees only its options (render.h). */
#ifndef TAXIS_RENDER_OPTIONS_H
#define TAXIS_RENDER_OPTIONS_H

#include <stdatomic.h>

enum taxis_backend { TAXIS_BACKEND_OSMESA = 0, TAXIS_BACKEND_EGL };
enum taxis_link_path { TAXIS_LINK_RASTER_CPU = 0, TAXIS_LINK_RASTER_GL };
enum taxis_colormap { TAXIS_CMAP_VIRIDIS = 0, TAXIS_CMAP_MAGMA, TAXIS_CMAP_INFERNO, TAXIS_CMAP_GREYS };
enum taxis_scale { TAXIS_SCALE_LINEAR = 0, TAXIS_SCALE_LOG };
enum taxis_color_by {
    TAXIS_COLOR_SINGLE = 0,
    TAXIS_COLOR_DENSITY,
    TAXIS_COLOR_STATE,
    TAXIS_COLOR_STRUCTURE,
    TAXIS_COLOR_TYPE /* differentiation: the agent's type (snapshot.state holds it) */
};

/* The render layers, one row each, in drawing order:
 *   X(ID, BIT, name, draw, where, what it draws)
 * ID names the bit TAXIS_LAYER_ID = 1 << BIT; BIT is the layer's place in
 * render.layers' name list (the resolved YAML lists the layers in that
 * order), so a new layer takes the next free bit and keeps every scene's
 * bits; its row goes where it is drawn (the structures after the links,
 * under them). `draw` draws it; `where` says how it meets the heatmap:
 * into the CPU layer (1), in GL (0), or not over it (-1). Both are
 * render_frame.c's functions; the scene reads the names only. */
#define TAXIS_LAYER_TABLE(X)                                                                                 \
    X(SIGNAL, 0, signal, draw_heatmap, not_over, "the signal field through render.colormap")                 \
    X(DENSITY, 1, density, draw_heatmap, not_over, "the SPH density at the patch centres, not the signal")   \
    X(LINKS, 2, links, draw_links, links_where, "detection's links, coloured by weight")                     \
    X(STRUCTURES, 5, structures, draw_structures, in_layer, "each structure a filled area, under the links") \
    X(PATHS, 6, paths, draw_paths, in_layer, "the trails of the agents that joined in the last K steps")     \
    X(PARTICLES, 3, particles, draw_particles, particles_where, "the agents as discs")                       \
    X(OVERLAYS, 4, overlays, draw_overlays, not_over, "the step, the counts and the colour bar")

#define TAXIS_LAYER_BIT_(ID, BIT, name, draw, where, doc) TAXIS_LAYER_##ID = 1 << (BIT),
enum taxis_layer { TAXIS_LAYER_TABLE(TAXIS_LAYER_BIT_) };
#undef TAXIS_LAYER_BIT_
#define TAXIS_LAYER_ONE_(ID, BIT, name, draw, where, doc) +1
enum { TAXIS_LAYER_COUNT = 0 TAXIS_LAYER_TABLE(TAXIS_LAYER_ONE_) };
#undef TAXIS_LAYER_ONE_
#define TAXIS_LAYER_SUM_(ID, BIT, name, draw, where, doc) +TAXIS_LAYER_##ID
/* the bits are 0 .. TAXIS_LAYER_COUNT - 1, each once: the name list has no hole */
_Static_assert((0 TAXIS_LAYER_TABLE(TAXIS_LAYER_SUM_)) == (1 << TAXIS_LAYER_COUNT) - 1,
               "render layers: the bits must be 0 .. count - 1, each once");
#undef TAXIS_LAYER_SUM_

enum taxis_compose { TAXIS_COMPOSE_AUTO = 0, TAXIS_COMPOSE_GL, TAXIS_COMPOSE_CPU };

struct taxis_render_options {
    int width, height;
    enum taxis_backend backend;
    unsigned layers; /* TAXIS_LAYER_* bits */
    enum taxis_colormap colormap;
    enum taxis_scale scale;
    int range_auto;
    double range_lo, range_hi;
    double particle_radius; /* domain units */
    enum taxis_color_by color_by;
    double particle_rgb[3];
    enum taxis_colormap link_colormap;
    double link_width;                    /* pixels */
    enum taxis_link_path link_raster;     /* cpu: a raster layer; gl: GL lines */
    enum taxis_link_path particle_raster; /* cpu: discs into that layer; gl: GL points */
    const char *font;                     /* "" or NULL: find DejaVu Sans */
    const char *shader_dir;               /* "" or NULL: the shaders built into the library */
    /* Ways to draw the same frame, for tests and measurements (none is a
     * scene key): */
    /* 1: nothing hidden is left out (default 0) */
    int no_cull;
    /* how the heatmap and the CPU layer are joined: auto (default; with
     * OSMesa on the CPU, with EGL in GL), gl or cpu */
    enum taxis_compose compose;
    /* 1: each layer's milliseconds on stderr, GL finished after each
     * (default 0; `taxis run --timing`) */
    int timing;
    /* Polled while a frame is drawn: once non-zero the frame is given up
     * (TAXIS_RENDER_INTERRUPTED), so that a run can stop within a second
     * even when a frame of millions of links takes seconds. NULL (the
     * default): never. */
    const atomic_int *interrupt;
};

#endif
