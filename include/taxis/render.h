/* render: draws a snapshot (signal/density heatmap, links, particles,
 * overlays) with OpenGL 3.3 core shaders into an RGBA buffer. */
#ifndef TAXIS_RENDER_H
#define TAXIS_RENDER_H

#include <stddef.h>
#include <stdint.h>
#include "taxis/scene.h"
#include "taxis/snapshot.h"

struct taxis_renderer;

struct taxis_render_options {
    int width, height;
    enum taxis_backend backend;
    unsigned layers;                    /* TAXIS_LAYER_* bits */
    enum taxis_colormap colormap;
    enum taxis_scale scale;
    int range_auto; double range_lo, range_hi;
    double particle_radius;             /* domain units */
    enum taxis_color_by color_by;
    double particle_rgb[3];
    enum taxis_colormap link_colormap;
    double link_width;                  /* pixels */
    const char *font;                   /* "" or NULL: find DejaVu Sans */
    const char *shader_dir;             /* "" or NULL: build-time default */
};

/* Options from a scene's render.* keys. */
void taxis_render_options_from_scene(struct taxis_render_options *o, const struct taxis_scene *s);

struct taxis_renderer *taxis_renderer_create(const struct taxis_render_options *o, char *err, size_t errlen);
void taxis_renderer_free(struct taxis_renderer *r);

/* Draw one frame. On return *rgba points to width*height*4 bytes, row 0 at
 * the top, valid until the next call. Returns 0 or -1 with err filled. */
int taxis_render_frame(struct taxis_renderer *r, const struct taxis_snapshot *s,
                       const uint8_t **rgba, char *err, size_t errlen);

/* Name of the GL renderer/version actually obtained (for the README/info). */
const char *taxis_renderer_gl_info(const struct taxis_renderer *r);

#endif
