/* renderer: draws a snapshot (signal/density heatmap, links, particles,
 * overlays) with OpenGL 3.3 core shaders into an RGBA buffer, with options
 * of its own (internal to libtaxis; programs draw a simulation through
 * taxis/render.h). */
#ifndef TAXIS_RENDERER_H
#define TAXIS_RENDERER_H

#include <stdatomic.h>
#include <stddef.h>
#include <stdint.h>
#include "scene/render_options.h"
#include "model/snapshot.h"
#include "taxis/render.h"

struct taxis_renderer;
struct taxis_scene;

/* Defaults matching the scene defaults (512x512, signal+links+particles+
 * overlays, viridis, linear auto range, structure colours). */
void taxis_render_options_defaults(struct taxis_render_options *o);

/* Options from a scene's render.* keys. The font and shader_dir pointers
 * refer into the scene, which must outlive taxis_renderer_create. */
void taxis_render_options_from_scene(struct taxis_render_options *o, const struct taxis_scene *s);

/* A renderer drawing width x height frames with the options *o (copied;
 * the font and shader_dir strings are read now): its own GL context
 * (o->backend), shaders, font and buffers. The caller owns it
 * (taxis_renderer_free). NULL with err filled when no GL context of that
 * backend can be made, a shader does not compile or link (the GL log
 * quoted), the font cannot be loaded, or memory ran out. */
struct taxis_renderer *taxis_renderer_create(const struct taxis_render_options *o, char *err, size_t errlen);

/* Whether the programs of o's shaders (o->shader_dir's, or the built-in
 * ones when it is "") compile and link, in a GL context of o->backend
 * made for the check and freed: 0; TAXIS_SHADERS_BAD with err naming the
 * shader's file and quoting GL's log; -1 when no GL context can be made
 * (err says why). For a run to refuse a bad render.shader_dir before it
 * writes anything. */
#define TAXIS_SHADERS_BAD 1
int taxis_renderer_check_shaders(const struct taxis_render_options *o, char *err, size_t errlen);

/* The name of shader i (0, 1, ...; NULL past the last): the files a
 * render.shader_dir folder must hold. */
const char *taxis_renderer_shader_name(int i);

/* What taxis_render_frame returns when it saw the interrupt flag set. */
#define TAXIS_RENDER_INTERRUPTED 1

/* Draw one frame. On return *rgba points to width*height*4 bytes, row 0 at
 * the top, valid until the next call. Returns 0, or -1 with err filled, or
 * TAXIS_RENDER_INTERRUPTED (no frame: *rgba is not set). */
int taxis_render_frame(struct taxis_renderer *r, const struct taxis_snapshot *s, const uint8_t **rgba,
                       char *err, size_t errlen);

/* The following frames are drawn into `frame` (width*height*4 bytes, the
 * caller's, which must stay valid until the next call or free): *rgba of
 * taxis_render_frame then points to it, and no copy is needed to keep a
 * frame while the next is drawn. NULL: the renderer's own buffer again.
 * Returns 0, -1 if the GL context refuses the buffer. */
int taxis_render_set_frame(struct taxis_renderer *r, uint8_t *frame);

/* How many particles and link pieces the last frame left out because
 * opaque discs drawn after them hide every pixel they would touch (0 with
 * the option no_cull). Into *particles and *links. */
void taxis_render_culled(const struct taxis_renderer *r, size_t *particles, size_t *links);

/* Pixel coordinates (x right, y down, pixel (i, j) covers [i, i+1) x
 * [j, j+1)) of the domain point (x, y) for a domain of the given half width,
 * in the layout of this renderer (overlays shrink and move the domain). */
void taxis_render_domain_to_pixel(const struct taxis_renderer *r, double x, double y, double half_width,
                                  double *px, double *py);

/* The domain square in frame pixels: left, top, side (y down). */
void taxis_render_domain_rect(const struct taxis_renderer *r, int *left, int *top, int *side);

/* Colour (0..255) the heatmap gives to value t in [0, 1] of colormap map,
 * and the colour of a structure id (-1: grey) when particles are coloured
 * by structure. For tests and figure legends. */
void taxis_render_colormap_rgb(enum taxis_colormap map, double t, uint8_t rgb[3]);
void taxis_render_structure_rgb(int id, uint8_t rgb[3]);

/* Turn a snapshot of the whole domain (P x P patches) into one of the window
 * v (scene.h, render.view): positions relative to the window's centre
 * (minimum image on a torus) times v->zoom, the signal and density grids cut
 * to the window's nv x nv patches, links parted by the seam opposite the
 * window dropped;
 * the snapshot is then drawn as a domain of the same half width without
 * wrapping. Agents outside the window stay, drawn clipped. 0, -1 no memory. */
struct taxis_view;
int taxis_snapshot_view(struct taxis_snapshot *s, const struct taxis_view *v);

/* What a frame of sim shows, into snap (taxis_sim_snapshot_create): the
 * state, the density field when render.layers has density, cut to
 * render.view's window. Returns 0, -1 out of memory, or
 * TAXIS_SIM_INTERRUPTED (the simulation's interrupt flag; snap then half
 * made). */
struct taxis_sim;
int taxis_frame_snapshot(const struct taxis_sim *sim, struct taxis_snapshot *snap);
#endif
