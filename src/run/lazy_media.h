/* lazy_media: the functions of taxis-media.so the command calls, as one
 * table the module hands out (modules.h). The command's functions of the
 * same names (lazy_media.c) call through it; the module fills it with its
 * own (version_media.c). One exported symbol, the table's, so the module's
 * functions may stay hidden. */
#ifndef TAXIS_CLI_LAZY_MEDIA_H
#define TAXIS_CLI_LAZY_MEDIA_H

#include <stdio.h>

#include "figure/figdraw.h"
#include "render/text.h"
#include "render/ticks.h"
#include "render/renderer.h"
#include "media/video.h"
#include "version.h"

#define TAXIS_MEDIA_FUNCTIONS(X)       \
    X(taxis_render_options_from_scene) \
    X(taxis_renderer_create)           \
    X(taxis_renderer_free)             \
    X(taxis_renderer_shader_name)      \
    X(taxis_renderer_check_shaders)    \
    X(taxis_render_frame)              \
    X(taxis_render_set_frame)          \
    X(taxis_render_colormap_rgb)       \
    X(taxis_ticks_nice)                \
    X(taxis_font_load)                 \
    X(taxis_font_free)                 \
    X(taxis_font_atlas)                \
    X(taxis_font_ascent)               \
    X(taxis_font_line_height)          \
    X(taxis_font_text_width)           \
    X(taxis_font_layout)               \
    X(taxis_video_open)                \
    X(taxis_video_resume)              \
    X(taxis_video_crc)                 \
    X(taxis_video_write)               \
    X(taxis_video_close)               \
    X(taxis_version_media)             \
    X(figdraw_open)                    \
    X(figdraw_free)                    \
    X(figdraw_ascent)                  \
    X(figdraw_line_height)             \
    X(figdraw_text_width)              \
    X(figdraw_begin)                   \
    X(figdraw_image)                   \
    X(figdraw_fill)                    \
    X(figdraw_frame)                   \
    X(figdraw_text)                    \
    X(figdraw_finish)

struct taxis_media_fns {
#define TAXIS_MEDIA_MEMBER(name) __typeof__(&name) name;
    TAXIS_MEDIA_FUNCTIONS(TAXIS_MEDIA_MEMBER)
#undef TAXIS_MEDIA_MEMBER
};

/* The module's table (the one name the command looks up in it). */
__attribute__((visibility("default"))) const struct taxis_media_fns *taxis_media_fns(void);

#endif
