/* shaders: the GLSL sources of shaders/, embedded in the library at build
 * time (cmake/embed_shaders.cmake), so that a taxis moved or installed away
 * from its source folder still draws. render.shader_dir, when set, reads
 * them from a folder instead (to try an edited shader without rebuilding). */
#ifndef TAXIS_RENDER_SHADERS_H
#define TAXIS_RENDER_SHADERS_H

struct taxis_shader_source {
    const char *name; /* file name in shaders/, e.g. "points.frag" */
    const char *text; /* its source, NUL-terminated */
};

/* Every shader, ended by an entry whose name is NULL. */
extern const struct taxis_shader_source taxis_embedded_shaders[];

#endif
