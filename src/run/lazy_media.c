/* lazy_media: the renderer's, the text's and the movie writer's functions
 * the command calls, each forwarding to the same function of
 * taxis-media.so, opened on the first call (lazy_media.h, modules.h). */
#include "lazy_media.h"

#include "modules.h"

static const struct taxis_media_fns *media(void)
{
    return taxis_module_table(TAXIS_MEDIA_MODULE, "taxis_media_fns");
}

#define FORWARD(name) __typeof__(&name) f_ = media()->name

void taxis_render_options_from_scene(struct taxis_render_options *o, const struct taxis_scene *s)
{
    FORWARD(taxis_render_options_from_scene);
    f_(o, s);
}

struct taxis_renderer *taxis_renderer_create(const struct taxis_render_options *o, char *err, size_t errlen)
{
    FORWARD(taxis_renderer_create);
    return f_(o, err, errlen);
}

void taxis_renderer_free(struct taxis_renderer *r)
{
    if (!r) return; /* nothing to load the module for */
    FORWARD(taxis_renderer_free);
    f_(r);
}

const char *taxis_renderer_shader_name(int i)
{
    FORWARD(taxis_renderer_shader_name);
    return f_(i);
}

int taxis_renderer_check_shaders(const struct taxis_render_options *o, char *err, size_t errlen)
{
    FORWARD(taxis_renderer_check_shaders);
    return f_(o, err, errlen);
}

int taxis_render_frame(struct taxis_renderer *r, const struct taxis_snapshot *s, const uint8_t **rgba,
                       char *err, size_t errlen)
{
    FORWARD(taxis_render_frame);
    return f_(r, s, rgba, err, errlen);
}

int taxis_render_set_frame(struct taxis_renderer *r, uint8_t *frame)
{
    FORWARD(taxis_render_set_frame);
    return f_(r, frame);
}

void taxis_render_colormap_rgb(enum taxis_colormap map, double t, uint8_t rgb[3])
{
    FORWARD(taxis_render_colormap_rgb);
    f_(map, t, rgb);
}

int taxis_ticks_nice(double lo, double hi, int target, double min_step, double *ticks, int max,
                     double *step_out)
{
    FORWARD(taxis_ticks_nice);
    return f_(lo, hi, target, min_step, ticks, max, step_out);
}

struct taxis_font *taxis_font_load(const char *path, int pixel_size, char *err, size_t errlen)
{
    FORWARD(taxis_font_load);
    return f_(path, pixel_size, err, errlen);
}

void taxis_font_free(struct taxis_font *f)
{
    if (!f) return;
    FORWARD(taxis_font_free);
    f_(f);
}

void taxis_font_atlas(const struct taxis_font *f, const uint8_t **pixels, int *width, int *height)
{
    FORWARD(taxis_font_atlas);
    f_(f, pixels, width, height);
}

int taxis_font_ascent(const struct taxis_font *f)
{
    FORWARD(taxis_font_ascent);
    return f_(f);
}

int taxis_font_line_height(const struct taxis_font *f)
{
    FORWARD(taxis_font_line_height);
    return f_(f);
}

double taxis_font_text_width(const struct taxis_font *f, const char *text)
{
    FORWARD(taxis_font_text_width);
    return f_(f, text);
}

size_t taxis_font_layout(const struct taxis_font *f, const char *text, double x, double y, float *quads,
                         size_t max_quads)
{
    FORWARD(taxis_font_layout);
    return f_(f, text, x, y, quads, max_quads);
}

struct taxis_video *taxis_video_open(const char *path, const struct taxis_video_params *p, char *note,
                                     size_t notelen, char *err, size_t errlen)
{
    FORWARD(taxis_video_open);
    return f_(path, p, note, notelen, err, errlen);
}

struct taxis_video *taxis_video_resume(const char *path, const struct taxis_video_params *p, long frames,
                                       long crc, char *note, size_t notelen, char *err, size_t errlen)
{
    FORWARD(taxis_video_resume);
    return f_(path, p, frames, crc, note, notelen, err, errlen);
}

int taxis_video_crc(const struct taxis_video *v, long frames, uint32_t *crc)
{
    FORWARD(taxis_video_crc);
    return f_(v, frames, crc);
}

int taxis_video_write(struct taxis_video *v, const uint8_t *rgba, char *err, size_t errlen)
{
    FORWARD(taxis_video_write);
    return f_(v, rgba, err, errlen);
}

int taxis_video_close(struct taxis_video *v, char *err, size_t errlen)
{
    if (!v) return 0; /* as the writer's: NULL is a no-op */
    FORWARD(taxis_video_close);
    return f_(v, err, errlen);
}

void taxis_version_media(FILE *f)
{
    FORWARD(taxis_version_media);
    f_(f);
}

/* figdraw (media/figdraw.h): the figures' PDF, SVG and PNG drawing */

struct figdraw *figdraw_open(int fmt, const char *font_path, double fs, double dpi, char *err, size_t errlen)
{
    FORWARD(figdraw_open);
    return f_(fmt, font_path, fs, dpi, err, errlen);
}

void figdraw_free(struct figdraw *d)
{
    if (!d) return;
    FORWARD(figdraw_free);
    f_(d);
}

int figdraw_ascent(const struct figdraw *d)
{
    FORWARD(figdraw_ascent);
    return f_(d);
}

int figdraw_line_height(const struct figdraw *d)
{
    FORWARD(figdraw_line_height);
    return f_(d);
}

double figdraw_text_width(const struct figdraw *d, const char *s)
{
    FORWARD(figdraw_text_width);
    return f_(d, s);
}

int figdraw_begin(struct figdraw *d, const char *path, int W, int H, char *err, size_t errlen)
{
    FORWARD(figdraw_begin);
    return f_(d, path, W, H, err, errlen);
}

int figdraw_image(struct figdraw *d, const uint8_t *rgb, int w, int h, int x, int y)
{
    FORWARD(figdraw_image);
    return f_(d, rgb, w, h, x, y);
}

void figdraw_fill(struct figdraw *d, int x0, int y0, int x1, int y1, const uint8_t col[3])
{
    FORWARD(figdraw_fill);
    f_(d, x0, y0, x1, y1, col);
}

void figdraw_frame(struct figdraw *d, int x, int y, int w, int h, const uint8_t col[3])
{
    FORWARD(figdraw_frame);
    f_(d, x, y, w, h, col);
}

int figdraw_text(struct figdraw *d, const char *s, double x, double y, int align, const uint8_t col[3])
{
    FORWARD(figdraw_text);
    return f_(d, s, x, y, align, col);
}

int figdraw_finish(struct figdraw *d, char *err, size_t errlen)
{
    FORWARD(figdraw_finish);
    return f_(d, err, errlen);
}
