/* render_internal: what the renderer's files share -- the renderer's state,
 * the vertex layouts, and each layer's entry points. Internal to
 * src/render: the public API is include/taxis/render.h.
 *
 * The files, in the order a frame is drawn (render_frame.c):
 *   render.c           options, create and free, GL objects, accessors
 *   render_program.c   the shaders: built-in or read from render.shader_dir
 *   render_overlay.c   the layout (domain, margins, colour bar) and the text
 *   render_heatmap.c   the signal or density field through the colormap
 *   render_occlusion.c which particles and links opaque discs hide
 *   render_links.c     the links, as GL lines or CPU raster segments
 *   render_structures.c the structures as filled areas, under the links
 *   render_paths.c     the trails of the agents that joined lately
 *   render_particles.c the particles, as GL points or CPU raster discs
 *   render_compose.c   the CPU layer: uploaded, or composited on the CPU
 *                      (compose_x86.c: the AVX2 row of that composite)
 *   render_frame.c     taxis_render_frame: the layers in order */
#ifndef TAXIS_RENDER_INTERNAL_H
#define TAXIS_RENDER_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "renderer.h"
#include "scene/scene_internal.h"
#include "glctx.h"
#include "linkraster.h"
#include "text.h"
#include "model/isa.h"

struct point_vertex {
    float x, y;
    uint8_t rgba[4];
};
struct link_vertex {
    float x, y, ox, oy;
    uint8_t rgba[4];
}; /* this end, other end */
struct overlay_vertex {
    float x, y, u, v;
    uint8_t rgba[4];
};

struct taxis_renderer {
    struct taxis_render_options o;
    char font_path[TAXIS_PATH_MAX];
    char shader_dir[TAXIS_PATH_MAX];
    char info[300];

    struct taxis_glctx *ctx;
    const struct taxis_gl *gl;

    /* layout, frame pixels, y down */
    int dom_x, dom_y, dom_s; /* domain square */
    int has_colorbar;
    int bar_x, bar_y, bar_w, bar_h; /* colorbar */
    int font_px;

    GLuint prog_heat, prog_points, prog_links, prog_overlay, prog_layer, prog_heatlayer;
    GLint heat_colorbar, heat_grid;
    GLint pts_inv_a, pts_size, pts_radius;
    GLint lnk_viewport, lnk_width, lnk_origin;
    GLint ovl_frame;
    GLint lay_origin, hl_grid, hl_origin;

    GLuint vao_empty, vao_points, vao_links, vao_overlay;
    GLuint vbo_points, vbo_links, vbo_overlay;
    GLuint tex_field, tex_cmap, tex_atlas, tex_links;
    int field_patches; /* size of tex_field, 0 = none yet */

    uint8_t cmap[256 * 4]; /* heatmap (and density-coloured particle) map */
    uint8_t link_cmap[256 * 4];

    struct taxis_font *font;

    /* staging arrays, grown only */
    uint8_t *field;
    size_t field_cap; /* P*P RGBA8 cells */
    float *scaled;
    size_t scaled_cap; /* P*P field values, log applied */
    struct point_vertex *pts;
    size_t pts_cap;
    struct link_vertex *lnk;
    size_t lnk_cap;
    struct taxis_seg *seg;
    size_t seg_cap; /* links for the CPU raster */
    uint8_t *layer;
    size_t layer_cap;                 /* dom_s^2 premultiplied RGBA8 CPU layer */
    int layer_lo, layer_hi, layer_on; /* its rows drawn; 1: not composited yet */
    struct taxis_disc *disc;
    size_t disc_cap; /* particles for the CPU raster */
    struct taxis_link_raster *raster;
    struct overlay_vertex *ovl;
    size_t ovl_cap, ovl_n;
    uint64_t *opaque;
    size_t opaque_cap;                     /* dom_s rows of opaque_w words, a bit a pixel: */
    size_t opaque_w;                       /* set = inside a particle's opaque interior */
    int opaque_on;                         /* the mask was built this frame */
    size_t culled_particles, culled_links; /* left out of the last frame */
    double *chord_wide, *chord_narrow;     /* occlusion's chord tables */
    uint8_t *hid;
    size_t hid_cap; /* per link: hidden under discs */
    double *occ_pos;
    size_t occ_pos_cap; /* occlusion: disc centres (pixels), */
    int *occ_span;
    size_t occ_span_cap;              /* their rows, */
    struct taxis_row_bands occ_bands; /* and the discs of each band */
    size_t chord_wide_cap, chord_narrow_cap;
    uint8_t *keep;
    /* the structures layer's scratch (render_structures.c) */
    int *st_ids;
    double *st_w;
    uint8_t (*st_rgb)[3];
    uint32_t *st_area;
    size_t st_ids_cap, st_w_cap, st_rgb_cap, st_area_cap;
    struct taxis_seg *path_seg; /* the paths layer's segments (render_paths.c) */
    size_t path_seg_cap;
    size_t keep_cap; /* per agent: 1 = some pixel shows it */
    int cull;        /* 0 with the option no_cull */
    int timing;      /* the option timing */
    int compose_cpu; /* heatmap + CPU layer composited on the CPU */
    int *col_cell;
    size_t col_cell_cap; /* per domain column: its heatmap cell */
    size_t *chunk_off;
    size_t chunk_off_cap; /* particles kept before each chunk */
    uint8_t *heat_row;
    size_t heat_row_cap;    /* per thread: a row of heatmap pixels */
    double pt_rad, pt_size; /* this frame's disc radius, sprite size (px) */
};

/* Domain pixel coordinates (x right, y down from the domain's top-left) of
 * the point (x, y) of a domain of half width a. */
static inline void to_dom_px(const struct taxis_renderer *r, double a, double x, double y, double *px,
                             double *py)
{
    double sc = r->dom_s / (2.0 * a);
    *px = (x + a) * sc;
    *py = (a - y) * sc;
}

/* Vertices per draw call. llvmpipe's draw module walks every vertex of the
 * current draw each time its vertex buffer fills, so one huge draw costs
 * time quadratic in its size; chunks keep that walk short. */
enum { DRAW_CHUNK = 8192 };

static inline void draw_chunked(const struct taxis_gl *gl, GLenum mode, size_t count, size_t chunk)
{
    for (size_t k = 0; k < count; k += chunk)
        gl->DrawArrays(mode, (GLint)k, (GLsizei)(count - k < chunk ? count - k : chunk));
}

/* ---- render.c ---- */

/* A new 2D texture, bound to the active unit: nearest, clamped (every
 * texture here is read texel for texel). */
GLuint taxis_render_texture(const struct taxis_gl *gl);

/* ---- render_program.c ---- */

/* The program vbase.vert + fbase.frag; 0 with err filled (the file and the
 * GL info log) when a shader is missing or does not compile or link. */
GLuint taxis_render_program(struct taxis_renderer *r, const char *vbase, const char *fbase, char *err,
                            size_t errlen);

/* ---- render_overlay.c ---- */

/* The domain square and the colour bar in the frame, from the size, the
 * layers and the font; overlays that do not fit are turned off. */
void taxis_render_layout(struct taxis_renderer *r);

/* The overlay quads (text, frames, ticks) for snapshot s; heat: the
 * heatmap drawn (2 density, 1 signal, 0 none) over [lo, hi]. 0, or -1 out
 * of memory. */
int taxis_overlays_build(struct taxis_renderer *r, const struct taxis_snapshot *s, int heat, double lo,
                         double hi);

/* 1 if an overlay quad reaches into the domain. */
int taxis_overlays_meet_domain(const struct taxis_renderer *r);

/* Draws the colour bar (when a heatmap is drawn) and the overlay quads. */
void taxis_overlays_draw(struct taxis_renderer *r, int heat);

/* ---- render_heatmap.c ---- */

/* Colours snapshot s's field (density when that layer is on and the
 * snapshot has it, else the signal) into the field texture: *heat 2, 1, or
 * 0 when there is none to draw, *lo and *hi its colour range. 0, or -1 out
 * of memory. */
int taxis_heatmap_upload(struct taxis_renderer *r, const struct taxis_snapshot *s, int *heat, double *lo,
                         double *hi);

/* The heatmap over the domain viewport; grid: its cells' origin (GL
 * pixels) and size. */
void taxis_heatmap_draw(struct taxis_renderer *r, const float grid[3]);

/* The heatmap with the CPU layer over it in one pass (heatlayer.frag), or
 * alone when nothing was drawn into the layer; blending off meanwhile. */
void taxis_heatmap_draw_merged(struct taxis_renderer *r, const float grid[3]);

/* ---- render_occlusion.c ---- */

/* Fills r->keep (1 = draw) and the opaque mask. Returns 0, or -1 out of
 * memory; with culling off or no particle layer, keeps everything. */
int taxis_occlusion_pass(struct taxis_renderer *r, const struct taxis_snapshot *s, int particles);

/* 1 if the segment (domain pixels, already lengthened) draws no pixel that
 * is not under the opaque mask; ramp: the coverage ramp's half width,
 * halfw: half the rasterised line's width. */
int taxis_occlusion_segment_covered(const struct taxis_renderer *r, double x0, double y0, double x1,
                                    double y1, double ramp, double halfw);

/* ---- render_links.c ---- */

/* The links of s, as GL lines or into the CPU layer. 0, or -1 out of
 * memory, or TAXIS_RENDER_INTERRUPTED (the options' interrupt flag). */
int taxis_links_draw(struct taxis_renderer *r, const struct taxis_snapshot *s);

/* ---- render_structures.c ---- */

/* The structures of s as filled areas under what the CPU layer holds. 0,
 * or -1 out of memory. */
int taxis_structures_draw(struct taxis_renderer *r, const struct taxis_snapshot *s);

/* ---- render_paths.c ---- */

/* The trails of s, each in the colour of the structure its agent joined,
 * into the CPU layer over what it holds. 0, or -1 out of memory, or
 * TAXIS_RENDER_INTERRUPTED. */
int taxis_paths_draw(struct taxis_renderer *r, const struct taxis_snapshot *s);

/* ---- render_particles.c ---- */

/* This frame's disc radius and sprite size in pixels (r->pt_rad, pt_size),
 * shared by the occlusion pass and the draw. */
void taxis_particles_geometry(struct taxis_renderer *r, const struct taxis_snapshot *s);

/* The kept particles of s, as GL points or into the CPU layer. 0, or -1
 * out of memory, or TAXIS_RENDER_INTERRUPTED. */
int taxis_particles_draw(struct taxis_renderer *r, const struct taxis_snapshot *s);

/* ---- render_compose.c ---- */

/* A fresh CPU layer over the domain, no rows drawn yet. 0, or -1 out of memory. */
int taxis_layer_begin(struct taxis_renderer *r);

/* Uploads the layer's drawn rows to its texture (unit 2); 0 if none. */
int taxis_layer_upload(struct taxis_renderer *r);

/* The layer composited over the frame by one quad (layer.frag). */
void taxis_layer_composite(struct taxis_renderer *r);

/* heatlayer.frag on the CPU into the finished frame (row 0 at the top):
 * the P x P heatmap cells of `cell` pixels under the layer (layered: 1 if
 * it holds rows). 0, or -1 out of memory. */
int taxis_layer_compose_domain(struct taxis_renderer *r, uint8_t *frame, int P, float cell, int layered);

/* One row of that composite, out = o + (1 - alpha_o) h; the plain loop is
 * in render_compose.c, the AVX2 one (the same bytes) in compose_x86.c. */
typedef void taxis_compose_row_fn(uint8_t *restrict out, const uint8_t *restrict o, const uint8_t *restrict h,
                                  int S);
void taxis_compose_row_plain(uint8_t *restrict out, const uint8_t *restrict o, const uint8_t *restrict h,
                             int S);
#if TAXIS_X86
void taxis_compose_row_avx2(uint8_t *restrict out, const uint8_t *restrict o, const uint8_t *restrict h,
                            int S);
#endif

#endif
