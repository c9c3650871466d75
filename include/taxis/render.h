/* render: a simulation drawn headless (OpenGL 3.3 through OSMesa or EGL)
 * into an RGBA image, as `taxis run` draws its frames: the layers, colours
 * and size of the scene's render.* keys. The full build only. */
#ifndef TAXIS_RENDER_H
#define TAXIS_RENDER_H

#include <stddef.h>
#include <stdint.h>
#include "taxis/status.h"

struct taxis_renderer;
struct taxis_scene;
struct taxis_sim;

/* A renderer for frames of scene s's render.* keys (read now: s may go
 * afterwards), with its own GL context, shaders, font and buffers. The
 * caller owns it (taxis_renderer_free). NULL with err filled when no GL
 * context can be made, a shader does not build, the font cannot be loaded
 * or memory ran out. */
TAXIS_API struct taxis_renderer *taxis_renderer_for_scene(const struct taxis_scene *s, char *err,
                                                          size_t errlen);
/* Free r, its GL context and all it owns. NULL: nothing. */
TAXIS_API void taxis_renderer_free(struct taxis_renderer *r);

/* The frame's width and height in pixels (render.width, render.height). */
TAXIS_API void taxis_renderer_size(const struct taxis_renderer *r, int *width, int *height);

/* Draw sim as it is now (between steps) into rgba, the caller's width *
 * height * 4 bytes, row 0 at the top: the frame `taxis run` would write
 * at this step. Returns TAXIS_OK, TAXIS_INTERRUPTED (the simulation's
 * interrupt flag was seen; rgba then holds no frame), TAXIS_E_NOMEM, or
 * TAXIS_ERROR with err filled (a GL failure). */
TAXIS_API int taxis_render_sim(struct taxis_renderer *r, const struct taxis_sim *sim, uint8_t *rgba,
                               char *err, size_t errlen);

/* The GL renderer and version the context got (e.g. for --version): a
 * string owned by r. */
TAXIS_API const char *taxis_renderer_gl_info(const struct taxis_renderer *r);

#endif
