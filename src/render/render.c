/* render: draws a read-only snapshot with OpenGL 3.3 core shaders, in layer
 * order heatmap (signal or density), links, particles, overlays (text and
 * colorbar), into the context's buffer, and hands back RGBA rows top-down.
 * All GL calls go through the glctx entry-point table. */
#include "taxis/render.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <omp.h>
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "colormap.h"
#include "linkraster.h"
#include "glctx.h"
#include "text.h"
#include "shaders.h"
#include "ticks.h"
#include "core/interrupt.h"
#include "core/isa.h"
#include "core/util.h"


struct program {
    GLuint id;
};

struct point_vertex { float x, y; uint8_t rgba[4]; };
struct link_vertex { float x, y, ox, oy; uint8_t rgba[4]; };   /* this end, other end */
struct overlay_vertex { float x, y, u, v; uint8_t rgba[4]; };

struct taxis_renderer {
    struct taxis_render_options o;
    char font_path[TAXIS_PATH_MAX];
    char shader_dir[TAXIS_PATH_MAX];
    char info[300];

    struct taxis_glctx *ctx;
    const struct taxis_gl *gl;

    /* layout, frame pixels, y down */
    int dom_x, dom_y, dom_s;            /* domain square */
    int has_colorbar;
    int bar_x, bar_y, bar_w, bar_h;     /* colorbar */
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
    int field_patches;                  /* size of tex_field, 0 = none yet */

    uint8_t cmap[256 * 4];              /* heatmap (and density-coloured particle) map */
    uint8_t link_cmap[256 * 4];

    struct taxis_font *font;

    /* staging arrays, grown only */
    uint8_t *field; size_t field_cap;  /* P*P RGBA8 cells */
    float *scaled; size_t scaled_cap;  /* P*P field values, log applied */
    struct point_vertex *pts; size_t pts_cap;
    struct link_vertex *lnk; size_t lnk_cap;
    struct taxis_seg *seg; size_t seg_cap;      /* links for the CPU raster */
    uint8_t *layer; size_t layer_cap;           /* dom_s^2 premultiplied RGBA8 CPU layer */
    int layer_lo, layer_hi, layer_on;           /* its rows drawn; 1: not composited yet */
    struct taxis_disc *disc; size_t disc_cap;   /* particles for the CPU raster */
    struct taxis_link_raster *raster;
    struct overlay_vertex *ovl; size_t ovl_cap, ovl_n;
    uint64_t *opaque; size_t opaque_cap;        /* dom_s rows of opaque_w words, a bit a pixel: */
    size_t opaque_w;                            /* set = inside a particle's opaque interior */
    int opaque_on;                              /* the mask was built this frame */
    size_t culled_particles, culled_links;      /* left out of the last frame */
    double *chord_wide, *chord_narrow;          /* occlusion's chord tables */
    uint8_t *hid; size_t hid_cap;               /* per link: hidden under discs */
    double *occ_pos; size_t occ_pos_cap;        /* occlusion: disc centres (pixels), */
    int *occ_span; size_t occ_span_cap;         /* their rows, */
    struct taxis_row_bands occ_bands;           /* and the discs of each band */
    size_t chord_wide_cap, chord_narrow_cap;
    uint8_t *keep; size_t keep_cap;             /* per agent: 1 = some pixel shows it */
    int cull;                                   /* 0 with the option no_cull */
    int timing;                                 /* the option timing */
    int compose_cpu;                            /* heatmap + CPU layer composited on the CPU */
    int *col_cell; size_t col_cell_cap;         /* per domain column: its heatmap cell */
    size_t *chunk_off; size_t chunk_off_cap;    /* particles kept before each chunk */
    uint8_t *heat_row; size_t heat_row_cap;     /* per thread: a row of heatmap pixels */
    double pt_rad, pt_size;                     /* this frame's disc radius, sprite size (px) */
};

/* ---- options ------------------------------------------------------------ */

void taxis_render_options_defaults(struct taxis_render_options *o)
{
    /* the scene's render.* defaults are the one source of these values */
    struct taxis_scene s;
    taxis_scene_defaults(&s);
    taxis_render_options_from_scene(o, &s);
    o->font = "";                       /* not pointers into the local scene */
    o->shader_dir = "";
}

void taxis_render_options_from_scene(struct taxis_render_options *o, const struct taxis_scene *s)
{
    memset(o, 0, sizeof *o);
    o->width = s->width;
    o->height = s->height;
    o->backend = s->backend;
    o->layers = s->layers;
    o->colormap = s->colormap;
    o->scale = s->scale;
    o->range_auto = s->range_auto;
    o->range_lo = s->range_lo;
    o->range_hi = s->range_hi;
    struct taxis_view v;
    taxis_scene_view(s, &v);
    o->particle_radius = s->particle_radius * v.zoom;  /* a window is drawn zoom times larger */
    o->color_by = s->color_by;
    memcpy(o->particle_rgb, s->particle_rgb, sizeof o->particle_rgb);
    o->link_colormap = s->link_colormap;
    o->link_width = s->link_width;
    o->link_raster = s->link_raster;
    o->particle_raster = s->particle_raster;
    o->font = s->font;
    o->shader_dir = s->shader_dir;
}

/* ---- small helpers ------------------------------------------------------ */

static uint8_t to_byte(double v)
{
    return (uint8_t)lround((v < 0.0 ? 0.0 : v > 1.0 ? 1.0 : v) * 255.0);
}

/* ---- shaders ------------------------------------------------------------ */

static char *read_text(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    char *buf = NULL;
    if (fseek(f, 0, SEEK_END) == 0) {
        long n = ftell(f);
        if (n >= 0 && fseek(f, 0, SEEK_SET) == 0 && (buf = malloc((size_t)n + 1)) != NULL) {
            if (fread(buf, 1, (size_t)n, f) != (size_t)n) {
                free(buf);
                buf = NULL;
            } else {
                buf[n] = '\0';
            }
        }
    }
    fclose(f);
    return buf;
}

/* The source of shader `name`: from r->shader_dir when one is set (a copy
 * to free), else the one embedded at build time (not to free). NULL with
 * err filled when there is none. */
static const char *shader_text(const struct taxis_renderer *r, const char *name, char **owned,
                               char *err, size_t errlen)
{
    *owned = NULL;
    if (!r->shader_dir[0]) {
        for (const struct taxis_shader_source *e = taxis_embedded_shaders; e->name; e++)
            if (!strcmp(e->name, name)) return e->text;
        snprintf(err, errlen, "shader %s: not among the shaders built in", name);
        return NULL;
    }
    char path[TAXIS_PATH_MAX + 64];
    snprintf(path, sizeof path, "%s/%s", r->shader_dir, name);
    *owned = read_text(path);
    if (!*owned) snprintf(err, errlen, "shader %s: cannot read %s: %s", name, path, strerror(errno));
    return *owned;
}

static GLuint compile_shader(struct taxis_renderer *r, GLenum type, const char *name,
                             char *err, size_t errlen)
{
    const struct taxis_gl *gl = r->gl;
    char *owned;
    const char *src = shader_text(r, name, &owned, err, errlen);
    if (!src) return 0;
    char path[TAXIS_PATH_MAX + 64];
    snprintf(path, sizeof path, "%s%s%s", r->shader_dir, r->shader_dir[0] ? "/" : "", name);
    GLuint sh = gl->CreateShader(type);
    const GLchar *srcs[1] = { src };
    gl->ShaderSource(sh, 1, srcs, NULL);
    gl->CompileShader(sh);
    free(owned);
    GLint ok = 0;
    gl->GetShaderiv(sh, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[2048] = "";
        gl->GetShaderInfoLog(sh, sizeof log, NULL, log);
        snprintf(err, errlen, "shader %s: compile error: %s", path, log);
        gl->DeleteShader(sh);
        return 0;
    }
    return sh;
}

/* The program vbase.vert + fbase.frag. */
static GLuint load_program2(struct taxis_renderer *r, const char *vbase, const char *fbase,
                            char *err, size_t errlen)
{
    const struct taxis_gl *gl = r->gl;
    char vname[64], fname[64];
    snprintf(vname, sizeof vname, "%s.vert", vbase);
    snprintf(fname, sizeof fname, "%s.frag", fbase);
    GLuint vs = compile_shader(r, GL_VERTEX_SHADER, vname, err, errlen);
    if (!vs) return 0;
    GLuint fs = compile_shader(r, GL_FRAGMENT_SHADER, fname, err, errlen);
    if (!fs) {
        gl->DeleteShader(vs);
        return 0;
    }
    GLuint p = gl->CreateProgram();
    gl->AttachShader(p, vs);
    gl->AttachShader(p, fs);
    gl->LinkProgram(p);
    gl->DeleteShader(vs);
    gl->DeleteShader(fs);
    GLint ok = 0;
    gl->GetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[2048] = "";
        gl->GetProgramInfoLog(p, sizeof log, NULL, log);
        snprintf(err, errlen, "shader %s%s%s + %s: link error: %s", r->shader_dir,
                 r->shader_dir[0] ? "/" : "", vname, fname, log);
        gl->DeleteProgram(p);
        return 0;
    }
    return p;
}

static GLuint load_program(struct taxis_renderer *r, const char *base, char *err, size_t errlen)
{
    return load_program2(r, base, base, err, errlen);
}

/* ---- layout --------------------------------------------------------------- */

static int heat_layer(unsigned layers)
{
    return (layers & (TAXIS_LAYER_SIGNAL | TAXIS_LAYER_DENSITY)) != 0;
}

static void compute_layout(struct taxis_renderer *r)
{
    int W = r->o.width, H = r->o.height;
    if (!(r->o.layers & TAXIS_LAYER_OVERLAYS) || !r->font) {
        r->dom_s = W < H ? W : H;
        r->dom_x = (W - r->dom_s) / 2;
        r->dom_y = (H - r->dom_s) / 2;
        r->has_colorbar = 0;
        return;
    }
    double fs = r->font_px;
    int top = (int)lround(2.0 * fs), bottom = (int)lround(0.9 * fs);
    int left = (int)lround(0.9 * fs), right = (int)lround(0.6 * fs);
    int cbar = 0;
    r->has_colorbar = heat_layer(r->o.layers);
    if (r->has_colorbar) {
        int gap = (int)lround(1.0 * fs), bar = (int)lround(1.1 * fs);
        double ticks = 0.35 * fs + 0.3 * fs + taxis_font_text_width(r->font, "-0.000");
        double label = taxis_font_text_width(r->font, "density u (log)");
        cbar = gap + (int)ceil(fmax(bar + ticks, label));
        r->bar_w = bar;
    }
    int s = H - top - bottom;
    if (W - left - right - cbar < s) s = W - left - right - cbar;
    if (s < 8) {
        /* The frame is too small for the margins, the text and the colour
         * bar: no overlays rather than a domain that outgrows the frame. */
        r->o.layers &= ~(unsigned)TAXIS_LAYER_OVERLAYS;
        compute_layout(r);
        return;
    }
    int group = s + cbar;
    r->dom_s = s;
    r->dom_x = (W - group) / 2;
    if (r->dom_x < left && W - group >= left + right) r->dom_x = left;
    r->dom_y = top + (H - top - bottom - s) / 2;
    if (r->has_colorbar) {
        r->bar_x = r->dom_x + s + (int)lround(1.0 * fs);
        r->bar_y = r->dom_y + (int)lround(1.5 * fs);
        r->bar_h = r->dom_y + s - r->bar_y;
    }
    /* Every box inside the frame, or no overlays (the composite and the
     * CPU rasters write these boxes' pixels unclipped). */
    int fits = r->dom_x >= 0 && r->dom_y >= 0 && r->dom_x + s <= W && r->dom_y + s <= H;
    if (r->has_colorbar)
        fits = fits && r->bar_h >= 4 && r->bar_y >= 0 && r->bar_x + r->bar_w <= W
               && r->bar_y + r->bar_h <= H;
    if (!fits) {
        r->o.layers &= ~(unsigned)TAXIS_LAYER_OVERLAYS;
        compute_layout(r);
    }
}

void taxis_render_domain_to_pixel(const struct taxis_renderer *r, double x, double y,
                                  double half_width, double *px, double *py)
{
    double s = r->dom_s / (2.0 * half_width);
    *px = r->dom_x + (x + half_width) * s;
    *py = r->dom_y + (half_width - y) * s;
}

void taxis_render_domain_rect(const struct taxis_renderer *r, int *left, int *top, int *side)
{
    *left = r->dom_x;
    *top = r->dom_y;
    *side = r->dom_s;
}

void taxis_render_colormap_rgb(enum taxis_colormap map, double t, uint8_t rgb[3])
{
    uint8_t table[256 * 4];
    taxis_colormap_table(map, table);
    int k = (int)lround((t < 0 ? 0 : t > 1 ? 1 : t) * 255.0);
    memcpy(rgb, table + 4 * k, 3);
}

void taxis_render_structure_rgb(int id, uint8_t rgb[3])
{
    taxis_structure_color(id, rgb);
}

/* ---- creation ------------------------------------------------------------ */

/* A new 2D texture, bound to the active unit: nearest, clamped (every
 * texture here is read texel for texel). */
static GLuint nearest_texture(const struct taxis_gl *gl)
{
    GLuint t;
    gl->GenTextures(1, &t);
    gl->BindTexture(GL_TEXTURE_2D, t);
    gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    return t;
}

struct taxis_renderer *taxis_renderer_create(const struct taxis_render_options *o, char *err, size_t errlen)
{
    struct taxis_renderer *r = calloc(1, sizeof *r);
    if (!r) {
        snprintf(err, errlen, "renderer: out of memory");
        return NULL;
    }
    r->o = *o;
    snprintf(r->font_path, sizeof r->font_path, "%s", o->font ? o->font : "");
    snprintf(r->shader_dir, sizeof r->shader_dir, "%s", o->shader_dir ? o->shader_dir : "");
    r->o.font = r->font_path;
    r->o.shader_dir = r->shader_dir;
    if (!(r->o.link_width > 0)) r->o.link_width = 1.0;
    r->cull = !o->no_cull;
    r->timing = o->timing;
    /* The domain, when both layers over the heatmap are drawn on the CPU:
     * composited on the CPU into the finished frame with OSMesa (a
     * full-domain pass is dear on llvmpipe), by the
     * heatlayer pass with EGL (a GPU does it for nothing);
     * the option compose chooses otherwise. */
    r->compose_cpu = o->compose == TAXIS_COMPOSE_CPU ? 1 : o->compose == TAXIS_COMPOSE_GL ? 0 : -1;

    if (r->o.layers & TAXIS_LAYER_OVERLAYS) {
        r->font_px = (int)lround(o->height / 36.0);
        if (r->font_px < 9) r->font_px = 9;
        if (r->font_px > 64) r->font_px = 64;
        r->font = taxis_font_load(r->font_path, r->font_px, err, errlen);
        if (!r->font) goto fail;
    }
    compute_layout(r);

    r->ctx = taxis_glctx_create(o->backend, o->width, o->height, err, errlen);
    if (!r->ctx) goto fail;
    r->gl = taxis_glctx_gl(r->ctx);
    const struct taxis_gl *gl = r->gl;
    snprintf(r->info, sizeof r->info, "%s", taxis_glctx_info(r->ctx));
    if (r->compose_cpu < 0) r->compose_cpu = taxis_glctx_backend(r->ctx) == TAXIS_BACKEND_OSMESA;

    if (!(r->prog_heat = load_program(r, "heatmap", err, errlen))) goto fail;
    if (!(r->prog_points = load_program(r, "points", err, errlen))) goto fail;
    if (!(r->prog_links = load_program(r, "links", err, errlen))) goto fail;
    if (!(r->prog_overlay = load_program(r, "overlay", err, errlen))) goto fail;
    if (!(r->prog_layer = load_program2(r, "heatmap", "layer", err, errlen))) goto fail;
    if (!(r->prog_heatlayer = load_program2(r, "heatmap", "heatlayer", err, errlen))) goto fail;
    if ((r->o.link_raster == TAXIS_LINK_RASTER_CPU || r->o.particle_raster == TAXIS_LINK_RASTER_CPU) &&
        !(r->raster = taxis_link_raster_create())) {
        snprintf(err, errlen, "renderer: out of memory");
        goto fail;
    }
    if (r->raster) taxis_link_raster_set_interrupt(r->raster, o->interrupt);

    r->heat_colorbar = gl->GetUniformLocation(r->prog_heat, "u_colorbar");
    r->heat_grid = gl->GetUniformLocation(r->prog_heat, "u_grid");
    gl->UseProgram(r->prog_heat);
    gl->Uniform1i(gl->GetUniformLocation(r->prog_heat, "u_field"), 0);
    gl->Uniform1i(gl->GetUniformLocation(r->prog_heat, "u_cmap"), 1);
    r->pts_inv_a = gl->GetUniformLocation(r->prog_points, "u_inv_a");
    r->pts_size = gl->GetUniformLocation(r->prog_points, "u_size");
    r->pts_radius = gl->GetUniformLocation(r->prog_points, "u_radius");
    r->lnk_viewport = gl->GetUniformLocation(r->prog_links, "u_viewport");
    r->lnk_width = gl->GetUniformLocation(r->prog_links, "u_width");
    r->lnk_origin = gl->GetUniformLocation(r->prog_links, "u_origin");
    gl->UseProgram(r->prog_links);
    r->ovl_frame = gl->GetUniformLocation(r->prog_overlay, "u_frame");
    gl->UseProgram(r->prog_overlay);
    gl->Uniform1i(gl->GetUniformLocation(r->prog_overlay, "u_atlas"), 3);
    r->lay_origin = gl->GetUniformLocation(r->prog_layer, "u_origin");
    gl->UseProgram(r->prog_layer);
    gl->Uniform1i(gl->GetUniformLocation(r->prog_layer, "u_layer"), 2);
    r->hl_grid = gl->GetUniformLocation(r->prog_heatlayer, "u_grid");
    r->hl_origin = gl->GetUniformLocation(r->prog_heatlayer, "u_origin");
    gl->UseProgram(r->prog_heatlayer);
    gl->Uniform1i(gl->GetUniformLocation(r->prog_heatlayer, "u_field"), 0);
    gl->Uniform1i(gl->GetUniformLocation(r->prog_heatlayer, "u_layer"), 2);

    /* Vertex layouts are recorded once; per frame only the buffer contents
     * change (glBufferData orphans the old storage). */
    gl->GenVertexArrays(1, &r->vao_empty);
    gl->GenVertexArrays(1, &r->vao_points);
    gl->GenVertexArrays(1, &r->vao_links);
    gl->GenVertexArrays(1, &r->vao_overlay);
    gl->GenBuffers(1, &r->vbo_points);
    gl->GenBuffers(1, &r->vbo_links);
    gl->GenBuffers(1, &r->vbo_overlay);

    gl->BindVertexArray(r->vao_points);
    gl->BindBuffer(GL_ARRAY_BUFFER, r->vbo_points);
    gl->VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(struct point_vertex), (void *)0);
    gl->VertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(struct point_vertex),
                            (void *)offsetof(struct point_vertex, rgba));
    gl->EnableVertexAttribArray(0);
    gl->EnableVertexAttribArray(1);

    gl->BindVertexArray(r->vao_links);
    gl->BindBuffer(GL_ARRAY_BUFFER, r->vbo_links);
    gl->VertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, sizeof(struct link_vertex), (void *)0);
    gl->VertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(struct link_vertex),
                            (void *)offsetof(struct link_vertex, rgba));
    gl->EnableVertexAttribArray(0);
    gl->EnableVertexAttribArray(1);

    gl->BindVertexArray(r->vao_overlay);
    gl->BindBuffer(GL_ARRAY_BUFFER, r->vbo_overlay);
    gl->VertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, sizeof(struct overlay_vertex), (void *)0);
    gl->VertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(struct overlay_vertex),
                            (void *)offsetof(struct overlay_vertex, rgba));
    gl->EnableVertexAttribArray(0);
    gl->EnableVertexAttribArray(1);
    gl->BindVertexArray(0);

    gl->PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    taxis_colormap_table(r->o.colormap, r->cmap);
    taxis_colormap_table(r->o.link_colormap, r->link_cmap);
    gl->ActiveTexture(GL_TEXTURE1);
    r->tex_cmap = nearest_texture(gl);
    gl->TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 256, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE, r->cmap);

    gl->ActiveTexture(GL_TEXTURE0);
    r->tex_field = nearest_texture(gl);

    if (r->font) {
        const uint8_t *px;
        int aw, ah;
        taxis_font_atlas(r->font, &px, &aw, &ah);
        gl->ActiveTexture(GL_TEXTURE3);
        r->tex_atlas = nearest_texture(gl);
        gl->TexImage2D(GL_TEXTURE_2D, 0, GL_R8, aw, ah, 0, GL_RED, GL_UNSIGNED_BYTE, px);
    }
    gl->ActiveTexture(GL_TEXTURE0);

    GLenum e = gl->GetError();
    if (e != GL_NO_ERROR) {
        snprintf(err, errlen, "renderer: GL error 0x%x during setup", e);
        goto fail;
    }
    return r;
fail:
    taxis_renderer_free(r);
    return NULL;
}

void taxis_renderer_free(struct taxis_renderer *r)
{
    if (!r) return;
    if (r->ctx) {
        const struct taxis_gl *gl = r->gl;
        taxis_glctx_bind_target(r->ctx);
        GLuint progs[6] = { r->prog_heat, r->prog_points, r->prog_links, r->prog_overlay, r->prog_layer,
                            r->prog_heatlayer };
        for (size_t i = 0; i < sizeof progs / sizeof progs[0]; i++)
            if (progs[i]) gl->DeleteProgram(progs[i]);
        GLuint vaos[4] = { r->vao_empty, r->vao_points, r->vao_links, r->vao_overlay };
        gl->DeleteVertexArrays(4, vaos);
        GLuint vbos[3] = { r->vbo_points, r->vbo_links, r->vbo_overlay };
        gl->DeleteBuffers(3, vbos);
        GLuint texs[4] = { r->tex_field, r->tex_cmap, r->tex_atlas, r->tex_links };
        gl->DeleteTextures(4, texs);
        taxis_glctx_free(r->ctx);
    }
    taxis_font_free(r->font);
    taxis_link_raster_free(r->raster);
    free(r->seg);
    free(r->layer);
    free(r->field);
    free(r->col_cell);
    free(r->chunk_off);
    free(r->heat_row);
    free(r->scaled);
    free(r->pts);
    free(r->lnk);
    free(r->ovl);
    free(r->opaque);
    free(r->chord_wide);
    free(r->hid);
    free(r->occ_pos);
    free(r->occ_span);
    taxis_row_bands_free(&r->occ_bands);
    free(r->disc);
    free(r->chord_narrow);
    free(r->keep);
    free(r);
}

void taxis_render_culled(const struct taxis_renderer *r, size_t *particles, size_t *links)
{
    if (particles) *particles = r->culled_particles;
    if (links) *links = r->culled_links;
}

int taxis_render_set_frame(struct taxis_renderer *r, uint8_t *frame)
{
    return taxis_glctx_set_frame(r->ctx, frame);
}

const char *taxis_renderer_gl_info(const struct taxis_renderer *r)
{
    return r->info;
}

/* ---- heatmap ------------------------------------------------------------- */

/* Scale the field (log10 with a floor for the log scale), find the colour
 * range and colour the cells through the colormap table (t quantised to
 * 1/255, as a 256-entry lookup texture would). Non-finite values get the
 * low end. */
static int prepare_field(struct taxis_renderer *r, const double *v, int P, double *lo, double *hi)
{
    size_t n = (size_t)P * (size_t)P;
    if (taxis_grow((void **)&r->field, &r->field_cap, 4 * n, 1) != 0 ||
        taxis_grow((void **)&r->scaled, &r->scaled_cap, n, sizeof *r->scaled) != 0) return -1;
    int logs = r->o.scale == TAXIS_SCALE_LOG;
    double floor_v = 0.0;
    if (logs) {
        double vmax = 0.0, vpos = DBL_MAX;
        for (size_t k = 0; k < n; k++) {
            if (!isfinite(v[k])) continue;
            if (v[k] > vmax) vmax = v[k];
            if (v[k] > 0.0 && v[k] < vpos) vpos = v[k];
        }
        /* At most six decades below the maximum, never zero. */
        floor_v = vmax > 0.0 ? fmax(vpos, vmax * 1e-6) : 1e-30;
        if (!r->o.range_auto && r->o.range_lo > 0.0) floor_v = r->o.range_lo;
    }
    double mn = DBL_MAX, mx = -DBL_MAX;
    for (size_t k = 0; k < n; k++) {
        double x = v[k];
        if (!isfinite(x)) { r->scaled[k] = -FLT_MAX; continue; }
        if (logs) x = log10(x > floor_v ? x : floor_v);
        r->scaled[k] = (float)x;
        if (x < mn) mn = x;
        if (x > mx) mx = x;
    }
    double a, b;
    if (r->o.range_auto) {
        a = mn <= mx ? mn : 0.0;
        b = mn <= mx ? mx : 1.0;
    } else if (logs) {
        a = log10(r->o.range_lo > 0.0 ? r->o.range_lo : floor_v);
        b = log10(r->o.range_hi > 0.0 ? r->o.range_hi : floor_v);
    } else {
        a = r->o.range_lo;
        b = r->o.range_hi;
    }
    if (!(b > a)) b = a + (fabs(a) > 0 ? fabs(a) * 1e-6 : 1.0);
    *lo = a;
    *hi = b;
    double scale = 255.0 / (b - a);
    for (size_t k = 0; k < n; k++) {
        double t = (r->scaled[k] - a) * scale;
        int i = t <= 0.0 ? 0 : t >= 255.0 ? 255 : (int)(t + 0.5);
        memcpy(r->field + 4 * k, r->cmap + 4 * i, 4);
    }
    return 0;
}

static void set_domain_viewport(struct taxis_renderer *r)
{
    const struct taxis_gl *gl = r->gl;
    int gy = r->o.height - (r->dom_y + r->dom_s);       /* GL counts rows from the bottom */
    gl->Viewport(r->dom_x, gy, r->dom_s, r->dom_s);
    gl->Scissor(r->dom_x, gy, r->dom_s, r->dom_s);
}

/* ---- overlays --------------------------------------------------------------- */

static int ovl_quad(struct taxis_renderer *r, double x0, double y0, double x1, double y1,
                    double u0, double v0, double u1, double v1, const uint8_t rgba[4])
{
    if (taxis_grow((void **)&r->ovl, &r->ovl_cap, r->ovl_n + 6, sizeof *r->ovl) != 0) return -1;
    const double c[6][4] = { { x0, y0, u0, v0 }, { x1, y0, u1, v0 }, { x0, y1, u0, v1 },
                             { x1, y0, u1, v0 }, { x1, y1, u1, v1 }, { x0, y1, u0, v1 } };
    for (int i = 0; i < 6; i++) {
        struct overlay_vertex *q = &r->ovl[r->ovl_n++];
        q->x = (float)c[i][0]; q->y = (float)c[i][1];
        q->u = (float)c[i][2]; q->v = (float)c[i][3];
        memcpy(q->rgba, rgba, 4);
    }
    return 0;
}

static int ovl_rect(struct taxis_renderer *r, double x0, double y0, double x1, double y1,
                    const uint8_t rgba[4])
{
    const uint8_t *px;
    int aw, ah;
    taxis_font_atlas(r->font, &px, &aw, &ah);
    double u = 1.0 / aw, v = 1.0 / ah;          /* centre of the solid 2x2 block */
    return ovl_quad(r, x0, y0, x1, y1, u, v, u, v, rgba);
}

/* Outline of a rectangle, lines of width w drawn just outside it. */
static int ovl_frame(struct taxis_renderer *r, double x, double y, double w, double h, double lw,
                     const uint8_t rgba[4])
{
    int rc = ovl_rect(r, x - lw, y - lw, x + w + lw, y, rgba);
    rc |= ovl_rect(r, x - lw, y + h, x + w + lw, y + h + lw, rgba);
    rc |= ovl_rect(r, x - lw, y, x, y + h, rgba);
    rc |= ovl_rect(r, x + w, y, x + w + lw, y + h, rgba);
    return rc;
}

/* align: 0 left, 1 centre, 2 right of x. */
static int ovl_text(struct taxis_renderer *r, const char *text, double x, double y, int align,
                    const uint8_t rgba[4])
{
    float q[8 * 128];
    if (align) x -= taxis_font_text_width(r->font, text) * (align == 1 ? 0.5 : 1.0);
    size_t n = taxis_font_layout(r->font, text, x, y, q, 128);
    for (size_t i = 0; i < n; i++) {
        const float *g = q + 8 * i;
        if (ovl_quad(r, g[0], g[1], g[2], g[3], g[4], g[5], g[6], g[7], rgba) != 0) return -1;
    }
    return 0;
}

static void format_tick(char *buf, size_t len, double v, double step, int logs)
{
    if (logs) {
        double x = pow(10.0, v);
        snprintf(buf, len, "%.3g", x);
        return;
    }
    double a = fmax(fabs(v), step);
    if (a >= 1e5 || a < 1e-3) {
        snprintf(buf, len, "%.2g", v);
    } else {
        int dec = step >= 1.0 ? 0 : (int)ceil(-log10(step) - 1e-9);
        snprintf(buf, len, "%.*f", dec, v);
    }
}

static int build_overlays(struct taxis_renderer *r, const struct taxis_snapshot *s,
                          int heat, double lo, double hi)
{
    static const uint8_t ink[4] = { 25, 25, 25, 255 };
    r->ovl_n = 0;
    double fs = r->font_px;
    char buf[128];
    double base = r->dom_y - 0.65 * fs;
    snprintf(buf, sizeof buf, "step %ld  t = %.4g", s->step, s->time);
    int rc = ovl_text(r, buf, r->dom_x, base, 0, ink);
    snprintf(buf, sizeof buf, "structures: %d", s->structures);
    rc |= ovl_text(r, buf, r->dom_x + r->dom_s, base, 2, ink);
    rc |= ovl_frame(r, r->dom_x, r->dom_y, r->dom_s, r->dom_s, 1.0, ink);
    if (heat && r->has_colorbar) {
        int logs = r->o.scale == TAXIS_SCALE_LOG;
        const char *name = heat == 2 ? "density u" : "signal s";
        snprintf(buf, sizeof buf, "%s%s", name, logs ? " (log)" : "");
        rc |= ovl_text(r, buf, r->bar_x, r->bar_y - 0.55 * fs, 0, ink);
        rc |= ovl_frame(r, r->bar_x, r->bar_y, r->bar_w, r->bar_h, 1.0, ink);
        double ticks[16], step = 1.0;
        int nt = hi > lo ? taxis_ticks_nice(lo, hi, 4, 0.0, ticks, 16, &step) : 0;
        double tl = 0.35 * fs;
        for (int i = 0; i < nt; i++) {
            double y = r->bar_y + r->bar_h - (ticks[i] - lo) / (hi - lo) * r->bar_h;
            double x = r->bar_x + r->bar_w;
            rc |= ovl_rect(r, x, floor(y) - 0.5, x + tl, floor(y) + 0.5, ink);
            format_tick(buf, sizeof buf, ticks[i], step, logs);
            rc |= ovl_text(r, buf, x + tl + 0.3 * fs, y + 0.36 * fs, 0, ink);
        }
    }
    return rc ? -1 : 0;
}

/* ---- frame --------------------------------------------------------------- */

static void particle_rgb(const struct taxis_renderer *r, const struct taxis_snapshot *s, size_t i,
                         double ulo, double uhi, uint8_t out[4])
{
    out[3] = 255;
    switch (r->o.color_by) {
    case TAXIS_COLOR_DENSITY: {
        double t = (s->u[i] - ulo) / (uhi - ulo);
        int k = isfinite(t) ? (int)lround((t < 0 ? 0 : t > 1 ? 1 : t) * 255.0) : 0;
        memcpy(out, r->cmap + 4 * k, 3);
        return;
    }
    case TAXIS_COLOR_STATE:
        if (s->state && s->state[i]) { out[0] = 230; out[1] = 40; out[2] = 40; }   /* E = 1: red */
        else { out[0] = 245; out[1] = 245; out[2] = 245; }                          /* E = 0: white */
        return;
    case TAXIS_COLOR_STRUCTURE:
        taxis_structure_color(s->structure ? s->structure[i] : -1, out);
        return;
    case TAXIS_COLOR_SINGLE:
    default:
        for (int c = 0; c < 3; c++) out[c] = to_byte(r->o.particle_rgb[c]);
        return;
    }
}

/* Vertices per draw call. llvmpipe's draw module walks every vertex of the
 * current draw each time its vertex buffer fills, so one huge draw costs
 * time quadratic in its size; chunks keep that walk short. */
enum { DRAW_CHUNK = 8192 };

static void draw_chunked(const struct taxis_gl *gl, GLenum mode, size_t count, size_t chunk)
{
    for (size_t k = 0; k < count; k += chunk)
        gl->DrawArrays(mode, (GLint)k, (GLsizei)(count - k < chunk ? count - k : chunk));
}

/* Non-antialiased wide lines are rasterised with vertical (x-major) or
 * horizontal ends, so at 45 degrees only 1/sqrt(2) of the width lies across
 * the line: widen enough for the coverage ramp at any angle. */
static double line_raster_width(double lw)
{
    return (lw + 1.0) * 1.4143 + 0.01;
}

/* ---- occlusion ------------------------------------------------------------
 * Particles are opaque (alpha 1) inside radius - 1/2 and drawn in index order
 * over the links, so in dense aggregates most discs and links are hidden.
 * Going through the agents backwards, an agent whose whole footprint (every
 * pixel its sprite can touch) is already under the opaque interiors of
 * later agents is dropped; then a link whose footprint is under any opaque
 * interior is dropped. Blending with alpha 1 replaces the destination
 * exactly, so the image is the same bit for bit (the option no_cull
 * turns this off to check). Margins of 1/4 px absorb float rounding. */

/* Domain pixel coordinates (x right, y down from the domain's top-left). */
static void to_dom_px(const struct taxis_renderer *r, double a, double x, double y,
                      double *px, double *py)
{
    double sc = r->dom_s / (2.0 * a);
    *px = (x + a) * sc;
    *py = (a - y) * sc;
}

/* The rows of pixel centres a disc of radius rad around (cx, cy) may
 * reach, and on one row the columns whose centres lie within the chord
 * half-width h of cx, both clipped to the S x S mask. */
static inline void disc_rows(int S, double cy, double rad, int *y0, int *y1)
{
    *y0 = taxis_ifloor(cy - rad);           /* floor and ceil without libm calls */
    *y1 = -taxis_ifloor(-(cy + rad));
    if (*y0 < 0) *y0 = 0;
    if (*y1 > S - 1) *y1 = S - 1;
}

static inline void disc_cols(int S, double cx, double h, int *i0, int *i1)
{
    *i0 = -taxis_ifloor(-(cx - h - 0.5));
    *i1 = taxis_ifloor(cx + h - 0.5);
    if (*i0 < 0) *i0 = 0;
    if (*i1 > S - 1) *i1 = S - 1;
}

/* The opaque mask is one bit a pixel, rows of w 64-bit words, so that a
 * run of pixels on a row is tested or marked a word at a time. */
static inline uint64_t run_mask(int lo, int hi)   /* bits lo..hi of one word, 0 <= lo <= hi < 64 */
{
    return (~0ull >> (63 - hi)) & (~0ull << lo);
}

/* 1 if the pixels i0..i1 of the row are all opaque (or the run is empty). */
__attribute__((always_inline)) static inline int run_opaque(const uint64_t *row, int i0, int i1)
{
    if (i1 < i0) return 1;
    int w0 = i0 >> 6, w1 = i1 >> 6;
    if (w0 == w1) {
        uint64_t m = run_mask(i0 & 63, i1 & 63);
        return (row[w0] & m) == m;
    }
    uint64_t m = run_mask(i0 & 63, 63);
    if ((row[w0] & m) != m) return 0;
    for (int w = w0 + 1; w < w1; w++)
        if (row[w] != ~0ull) return 0;
    m = run_mask(0, i1 & 63);
    return (row[w1] & m) == m;
}

__attribute__((always_inline)) static inline void run_mark(uint64_t *row, int i0, int i1)
{
    if (i1 < i0) return;
    int w0 = i0 >> 6, w1 = i1 >> 6;
    if (w0 == w1) {
        row[w0] |= run_mask(i0 & 63, i1 & 63);
        return;
    }
    row[w0] |= run_mask(i0 & 63, 63);
    for (int w = w0 + 1; w < w1; w++) row[w] = ~0ull;
    row[w1] |= run_mask(0, i1 & 63);
}

/* Chord half-widths of a disc by the row's distance |dy| from its centre,
 * in bins of 1/CHORD_BINS pixel, so that no row needs a square root: the
 * test of a disc's reach takes each bin's nearest |dy| (the widest chord:
 * it tests at least the true pixels), the mark of its opaque interior the
 * farthest (the narrowest: it marks at most the true ones). -1: no chord. */
enum { CHORD_BINS = 64 };

static int chord_table(double **t, size_t *cap, double rad, int widest, size_t *nb)
{
    size_t n = (size_t)((rad > 0.0 ? rad : 0.0) * CHORD_BINS) + 2;
    if (taxis_grow((void **)t, cap, n, sizeof **t) != 0) return -1;
    for (size_t b = 0; b < n; b++) {
        double dy = (double)(widest ? b : b + 1) / CHORD_BINS, h2 = rad * rad - dy * dy;
        (*t)[b] = h2 > 0.0 || (!widest && h2 == 0.0) ? sqrt(h2) : -1.0;
    }
    *nb = n;
    return 0;
}

static inline double chord(const double *t, size_t nb, double dy)
{
    size_t b = (size_t)(fabs(dy) * CHORD_BINS);
    return b < nb ? t[b] : -1.0;
}

/* 1 if every pixel centre within distance `reach` of (cx, cy) is opaque or
 * outside the domain (wide: reach's widest chords). */
static int disc_covered(const uint64_t *op, size_t w, int S, double cx, double cy, double reach,
                        const double *wide, size_t nb, int r0, int r1)
{
    int y0, y1, i0, i1;
    disc_rows(S, cy, reach, &y0, &y1);
    if (y0 < r0) y0 = r0;                   /* the band's rows only */
    if (y1 > r1) y1 = r1;
    for (int j = y0; j <= y1; j++) {
        double h = chord(wide, nb, j + 0.5 - cy);
        if (h < 0.0) continue;
        disc_cols(S, cx, h, &i0, &i1);
        if (!run_opaque(op + (size_t)j * w, i0, i1)) return 0;
    }
    return 1;
}

/* Marks the pixel centres within `inner` of (cx, cy) (narrow: inner's
 * narrowest chords). */
static void disc_mark(uint64_t *op, size_t w, int S, double cx, double cy, double inner,
                      const double *narrow, size_t nb, int r0, int r1)
{
    if (inner <= 0.0) return;
    int y0, y1, i0, i1;
    disc_rows(S, cy, inner, &y0, &y1);
    if (y0 < r0) y0 = r0;
    if (y1 > r1) y1 = r1;
    for (int j = y0; j <= y1; j++) {
        double h = chord(narrow, nb, j + 0.5 - cy);
        if (h < 0.0) continue;
        disc_cols(S, cx, h, &i0, &i1);
        run_mark(op + (size_t)j * w, i0, i1);
    }
}

/* Sprite radius and size in pixels for this frame (shared by the occlusion
 * pass and the draw). */
static void particle_geometry(struct taxis_renderer *r, const struct taxis_snapshot *s)
{
    double rad = r->o.particle_radius * r->dom_s / (2.0 * s->half_width);
    if (rad < 0.6) rad = 0.6;
    r->pt_rad = rad;
    r->pt_size = ceil(2.0 * rad + 1.0);         /* the disc plus its half-pixel ramp */
}

enum { OCC_BAND = 32 };                 /* rows a band of the occlusion pass */

/* Fills r->keep (1 = draw) and r->opaque. Returns 0, or -1 out of memory;
 * with culling off or no particle layer, keeps everything. */
static int occlusion_pass(struct taxis_renderer *r, const struct taxis_snapshot *s, int particles)
{
    if (taxis_grow((void **)&r->keep, &r->keep_cap, s->n ? s->n : 1, 1) != 0) return -1;
    memset(r->keep, 1, s->n);
    r->opaque_on = 0;
    /* Only where GL draws: llvmpipe sets up each GL point and line on one
     * thread, so leaving hidden ones out pays; the CPU rasters draw a disc
     * or a short link in about the time its test takes, so there the pass
     * would cost more than it saves (bench/HISTORY.md). */
    const int gl_points = r->o.particle_raster != TAXIS_LINK_RASTER_CPU;
    const int gl_lines = (r->o.layers & TAXIS_LAYER_LINKS) && r->o.link_raster != TAXIS_LINK_RASTER_CPU;
    if (!r->cull || !particles || !s->n || !(gl_points || gl_lines)) return 0;
    r->opaque_on = 1;
    int S = r->dom_s;
    size_t w = ((size_t)S + 63) / 64, np = (size_t)S * w;
    if (taxis_grow((void **)&r->opaque, &r->opaque_cap, np, sizeof *r->opaque) != 0) return -1;
    memset(r->opaque, 0, np * sizeof *r->opaque);
    r->opaque_w = w;
    double a = s->half_width;
    double reach = r->pt_rad + 0.5 + 0.25, inner = r->pt_rad - 0.5 - 0.25;
    size_t nw, nn;
    if (chord_table(&r->chord_wide, &r->chord_wide_cap, reach, 1, &nw) != 0 ||
        chord_table(&r->chord_narrow, &r->chord_narrow_cap, inner, 0, &nn) != 0)
        return -1;
    /* Bands of rows, in parallel. A disc found covered would mark only
     * pixels already opaque (its interior lies inside its reach), so the
     * mask grows the same whether or not it is kept: each band can run the
     * backward walk over the discs crossing it on its own rows, and a disc
     * is hidden when every band it crosses finds it covered. */
    const size_t n = s->n;
    if (taxis_grow((void **)&r->occ_pos, &r->occ_pos_cap, 2 * n, sizeof *r->occ_pos) != 0 ||
        taxis_grow((void **)&r->occ_span, &r->occ_span_cap, 2 * n, sizeof *r->occ_span) != 0)
        return -1;
    #pragma omp parallel for schedule(static) if (n >= 16384)
    for (size_t k = 0; k < n; k++) {
        double cx, cy;
        to_dom_px(r, a, s->x[k], s->y[k], &cx, &cy);
        int y0 = 0, y1 = -1;
        if (isfinite(cx) && isfinite(cy) && fabs(cx) < 1e8 && fabs(cy) < 1e8) {
            r->keep[k] = 0;                    /* until a band sees some of it */
            disc_rows(S, cy, reach, &y0, &y1);
        }
        r->occ_pos[2 * k] = cx;
        r->occ_pos[2 * k + 1] = cy;
        r->occ_span[2 * k] = y0;
        r->occ_span[2 * k + 1] = y1;
    }
    const struct taxis_row_bands *bd = &r->occ_bands;
    if (taxis_row_bands_fill(&r->occ_bands, r->occ_span, n, OCC_BAND, S) != 0) return -1;
    uint8_t *keep = r->keep;
    #pragma omp parallel for schedule(dynamic, 1) if (bd->start[bd->nb] >= 2048)
    for (size_t b = 0; b < bd->nb; b++) {
        const int r0 = (int)b * OCC_BAND, r1 = r0 + OCC_BAND - 1 < S - 1 ? r0 + OCC_BAND - 1 : S - 1;
        for (size_t e = bd->start[b + 1]; e-- > bd->start[b];) {
            const unsigned k = bd->items[e];
            const double cx = r->occ_pos[2 * k], cy = r->occ_pos[2 * k + 1];
            if (!disc_covered(r->opaque, w, S, cx, cy, reach, r->chord_wide, nw, r0, r1)) {
                __atomic_store_n(&keep[k], 1, __ATOMIC_RELAXED);
                disc_mark(r->opaque, w, S, cx, cy, inner, r->chord_narrow, nn, r0, r1);
            }
        }
    }
    size_t culled = 0;
    #pragma omp parallel for schedule(static) reduction(+:culled) if (n >= 16384)
    for (size_t k = 0; k < n; k++) culled += !keep[k];
    r->culled_particles += culled;
    return 0;
}

/* 1 if the segment (domain pixels, already lengthened) draws no pixel that
 * is not opaque: its footprint is the rasterised line's box cut to pixels
 * within the coverage ramp of the centre line. On each row of the box that
 * is one run of pixels, |(i + 1/2 - x0) dy - py dx| < ramp solved for i,
 * widened by a pixel each side against rounding (testing more pixels only
 * keeps more links). */
static int segment_covered(const struct taxis_renderer *r, double x0, double y0, double x1, double y1,
                           double ramp, double halfw)
{
    int S = r->dom_s;
    int i0 = (int)floor(fmin(x0, x1) - halfw - 1.0), i1 = (int)ceil(fmax(x0, x1) + halfw + 1.0);
    int j0 = (int)floor(fmin(y0, y1) - halfw - 1.0), j1 = (int)ceil(fmax(y0, y1) + halfw + 1.0);
    if (i0 < 0) i0 = 0;
    if (j0 < 0) j0 = 0;
    if (i1 > S - 1) i1 = S - 1;
    if (j1 > S - 1) j1 = S - 1;
    double dx = x1 - x0, dy = y1 - y0, len = sqrt(dx * dx + dy * dy);
    if (!(len > 1e-9)) { dx = 1.0; dy = 0.0; len = 1.0; }
    dx /= len;
    dy /= len;
    const size_t w = r->opaque_w;
    /* the pixel under the midpoint first (its centre is within 0.71 of the
     * line, so the test below would visit it): most links that show are
     * found here */
    const double mx = 0.5 * (x0 + x1), my = 0.5 * (y0 + y1);
    if (mx >= 0.0 && my >= 0.0 && mx < S && my < S) {
        const int im = (int)mx, jm = (int)my;
        if (!(r->opaque[(size_t)jm * w + (size_t)(im >> 6)] >> (im & 63) & 1u)) return 0;
    }
    const double idy = fabs(dy) > 1e-12 ? 1.0 / dy : 0.0;
    for (int j = j0; j <= j1; j++) {
        double py = j + 0.5 - y0;
        int a = i0, b = i1;
        if (fabs(dy) > 1e-12) {
            /* (i + 1/2 - x0) dy in (py dx - ramp, py dx + ramp), the run
             * widened by a pixel each side below (so the rounding of the
             * product by 1/dy cannot narrow it) */
            double lo = (py * dx - ramp) * idy, hi = (py * dx + ramp) * idy;
            if (lo > hi) { double t = lo; lo = hi; hi = t; }
            double fa = lo + x0 - 0.5, fb = hi + x0 - 0.5;   /* floor(fa) - 1, ceil(fb) + 1 */
            if (fa >= 1e9) a = i1 + 1;
            else if (fa > -1e9) { int t = taxis_ifloor(fa) - 1; if (t > a) a = t; }
            if (fb <= -1e9) b = i0 - 1;
            else if (fb < 1e9) { int t = -taxis_ifloor(-fb) + 1; if (t < b) b = t; }
        } else if (fabs(py * dx) >= ramp + 1e-6) {
            continue;                   /* a horizontal line misses this row */
        }
        if (!run_opaque(r->opaque + (size_t)j * w, a, b)) return 0;
    }
    return 1;
}

/* A segment's ends p = {x0, y0, x1, y1} (pixels) moved half a pixel
 * outwards along it (a point becomes a 1-pixel horizontal segment): the
 * coverage ramp only runs across a line, so every link path draws these
 * lengthened ends. */
static void lengthen(double p[4])
{
    double dx = p[2] - p[0], dy = p[3] - p[1], len = sqrt(dx * dx + dy * dy);
    if (len > 1e-9) { dx *= 0.5 / len; dy *= 0.5 / len; } else { dx = 0.5; dy = 0.0; }
    p[0] -= dx;
    p[1] -= dy;
    p[2] += dx;
    p[3] += dy;
}

/* Append one segment (domain units) as a GL line in viewport pixels, with
 * lengthened ends. */
static void link_line(struct link_vertex *v, double x0, double y0, double x1, double y1,
                      double scale, double a, const uint8_t c[4])
{
    double p[4] = { (x0 + a) * scale, (y0 + a) * scale, (x1 + a) * scale, (y1 + a) * scale };
    lengthen(p);
    v[0].x = v[1].ox = (float)p[0];
    v[0].y = v[1].oy = (float)p[1];
    v[1].x = v[0].ox = (float)p[2];
    v[1].y = v[0].oy = (float)p[3];
    memcpy(v[0].rgba, c, 4);
    memcpy(v[1].rgba, c, 4);
}

/* The segment (domain units) in domain pixels (y down), lengthened. */
static void dom_px_segment(const struct taxis_renderer *r, double a, double x0, double y0,
                           double x1, double y1, double p[4])
{
    to_dom_px(r, a, x0, y0, &p[0], &p[1]);
    to_dom_px(r, a, x1, y1, &p[2], &p[3]);
    lengthen(p);
}

/* 1 if both pieces (one unless wrapped) of a link are hidden. */
static int links_hidden(const struct taxis_renderer *r, const struct taxis_snapshot *s,
                        double xi, double yi, double xj, double yj, double dx, double dy,
                        int wrapped, double ramp, double halfw)
{
    double a = s->half_width, p[4];
    dom_px_segment(r, a, xi, yi, xi + dx, yi + dy, p);
    if (!segment_covered(r, p[0], p[1], p[2], p[3], ramp, halfw)) return 0;
    if (!wrapped) return 1;
    dom_px_segment(r, a, xj, yj, xj - dx, yj - dy, p);
    return segment_covered(r, p[0], p[1], p[2], p[3], ramp, halfw);
}

/* Append one segment (domain units) for the CPU raster: layer pixels, y
 * down, lengthened as link_line's. */
static void link_seg(struct taxis_seg *g, const struct taxis_renderer *r, double a, double x0,
                     double y0, double x1, double y1, const uint8_t c[4])
{
    double p[4];
    dom_px_segment(r, a, x0, y0, x1, y1, p);
    g->x0 = (float)p[0];
    g->y0 = (float)p[1];
    g->x1 = (float)p[2];
    g->y1 = (float)p[3];
    memcpy(g->rgb, c, 3);
}

/* The CPU layer over the domain (links and/or particles rasterised on the
 * CPU): one premultiplied texture, uploaded for the rows that were drawn,
 * composited as one quad. layer_lo > layer_hi: nothing drawn. */
static int layer_begin(struct taxis_renderer *r)
{
    int S = r->dom_s;
    if (taxis_grow((void **)&r->layer, &r->layer_cap, (size_t)S * S * 4, 1) != 0) return -1;
    r->layer_lo = S;
    r->layer_hi = -1;
    r->layer_on = 1;
    return 0;
}

/* Uploads the layer's drawn rows to its texture (unit 2); 0 if none. */
static int layer_upload(struct taxis_renderer *r)
{
    const struct taxis_gl *gl = r->gl;
    int S = r->dom_s, lo = r->layer_lo, hi = r->layer_hi;
    r->layer_on = 0;
    if (hi < lo) return 0;
    gl->ActiveTexture(GL_TEXTURE2);
    if (!r->tex_links) {
        r->tex_links = nearest_texture(gl);
        gl->TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, S, S, 0, GL_RGBA, GL_UNSIGNED_BYTE, NULL);
    } else {
        gl->BindTexture(GL_TEXTURE_2D, r->tex_links);
    }
    /* texture row t = layer row t (the shader flips): only the rows touched */
    gl->TexSubImage2D(GL_TEXTURE_2D, 0, 0, lo, S, hi - lo + 1, GL_RGBA, GL_UNSIGNED_BYTE,
                      r->layer + (size_t)lo * S * 4);
    gl->ActiveTexture(GL_TEXTURE0);
    return 1;
}

static void layer_composite(struct taxis_renderer *r)
{
    const struct taxis_gl *gl = r->gl;
    if (!layer_upload(r)) return;
    gl->UseProgram(r->prog_layer);
    gl->Uniform4f(r->lay_origin, (float)r->dom_x, (float)(r->o.height - (r->dom_y + r->dom_s)),
                  (float)r->layer_lo, (float)r->layer_hi);
    gl->BlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    gl->BindVertexArray(r->vao_empty);
    gl->DrawArrays(GL_TRIANGLE_STRIP, 0, 4);
    gl->BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
}

/* The m link segments into a fresh layer (cleared). */
static int raster_links(struct taxis_renderer *r, size_t m)
{
    if (layer_begin(r) != 0) return -1;
    return taxis_link_raster_draw(r->raster, r->layer, r->dom_s, r->seg, m, r->o.link_width,
                                  &r->layer_lo, &r->layer_hi);
}

/* Link k's ends and its minimum-image offset {xi, yi, xj, yj, dx, dy};
 * *wrapped: it crosses a periodic edge (drawn as two pieces, each from one
 * end toward the other's image, clipped by the scissor). 0: not a link
 * between two of the snapshot's agents. */
static int link_geometry(const struct taxis_snapshot *s, size_t k, double L, double g[6], int *wrapped)
{
    int i = s->link_i[k], j = s->link_j[k];
    if (i < 0 || j < 0 || (size_t)i >= s->n || (size_t)j >= s->n) return 0;
    double xi = s->x[i], yi = s->y[i], xj = s->x[j], yj = s->y[j];
    double dx = xj - xi, dy = yj - yi;
    *wrapped = 0;
    if (s->periodic) {
        double mx = dx - L * round(dx / L), my = dy - L * round(dy / L);
        *wrapped = mx != dx || my != dy;
        dx = mx;
        dy = my;
    }
    g[0] = xi; g[1] = yi; g[2] = xj; g[3] = yj; g[4] = dx; g[5] = dy;
    return 1;
}

static int draw_links(struct taxis_renderer *r, const struct taxis_snapshot *s)
{
    const struct taxis_gl *gl = r->gl;
    if (!s->nlinks || !s->link_i || !s->link_j) return 0;
    size_t maxl = 2 * s->nlinks;            /* a periodic link may take two pieces */
    /* the CPU raster exists when either layer uses it: links take it only
     * with render.link_raster: cpu */
    int cpu = r->raster != NULL && r->o.link_raster == TAXIS_LINK_RASTER_CPU;
    if (cpu ? taxis_grow((void **)&r->seg, &r->seg_cap, maxl, sizeof *r->seg)
            : taxis_grow((void **)&r->lnk, &r->lnk_cap, 2 * maxl, sizeof *r->lnk)) return -1;
    double wmax = 0.0;
    for (size_t k = 0; k < s->nlinks; k++) {
        double w = s->link_w ? s->link_w[k] : 1.0;
        if (isfinite(w) && w > wmax) wmax = w;
    }
    double a = s->half_width, L = 2.0 * a, scale = r->dom_s / L, lw = r->o.link_width;
    double ramp = 0.5 * lw + 0.5 + 0.25, halfw = 0.5 * line_raster_width(lw);
    /* Links under opaque discs are left out only for GL lines (llvmpipe
     * sets each up on one thread): the CPU raster draws a short link in about
     * the time its visibility test takes, and the bytes are the same
     * either way */
    int cull = r->cull && r->opaque_on && (r->o.layers & TAXIS_LAYER_PARTICLES) && s->n && !cpu;
    /* which links are hidden: read-only tests, in parallel */
    if (cull && taxis_grow((void **)&r->hid, &r->hid_cap, s->nlinks, 1) != 0) return -1;
    if (cull) {
        const long nl = (long)s->nlinks;
        #pragma omp parallel for schedule(dynamic, 1024) if (nl >= 4096)
        for (long k = 0; k < nl; k++) {
            double g[6];
            int wrapped;
            r->hid[k] = link_geometry(s, (size_t)k, L, g, &wrapped) &&
                        links_hidden(r, s, g[0], g[1], g[2], g[3], g[4], g[5], wrapped, ramp, halfw);
        }
    }
    /* the pieces in link order: chunks of links counted, then filled from
     * their offsets, in parallel */
    enum { LCHUNK = 4096 };
    const size_t nch = (s->nlinks + LCHUNK - 1) / LCHUNK;
    if (taxis_grow((void **)&r->chunk_off, &r->chunk_off_cap, nch + 1, sizeof *r->chunk_off) != 0)
        return -1;
    size_t *off = r->chunk_off;
    const long lnch = (long)nch;
    /* (both passes poll the interrupt a chunk, and are given up whole once
     * it is seen: a chunk left out leaves its offsets unset) */
    #pragma omp parallel for schedule(static) if (s->nlinks >= 16384)
    for (long c = 0; c < lnch; c++) {
        if (taxis_interrupted(r->o.interrupt)) continue;
        const size_t e = ((size_t)c + 1) * LCHUNK < s->nlinks ? ((size_t)c + 1) * LCHUNK : s->nlinks;
        size_t pieces = 0;
        for (size_t k = (size_t)c * LCHUNK; k < e; k++) {
            double g[6];
            int wrapped;
            if (!link_geometry(s, k, L, g, &wrapped) || (cull && r->hid[k])) continue;
            pieces += 1 + (size_t)wrapped;
        }
        off[c + 1] = pieces;
    }
    if (taxis_interrupted(r->o.interrupt)) return TAXIS_RENDER_INTERRUPTED;
    off[0] = 0;
    for (size_t c = 0; c < nch; c++) off[c + 1] += off[c];
    size_t culled = 0;
    #pragma omp parallel for schedule(static) reduction(+:culled) if (s->nlinks >= 16384)
    for (long c = 0; c < lnch; c++) {
        if (taxis_interrupted(r->o.interrupt)) continue;
        const size_t e = ((size_t)c + 1) * LCHUNK < s->nlinks ? ((size_t)c + 1) * LCHUNK : s->nlinks;
        size_t m = off[c];
        for (size_t k = (size_t)c * LCHUNK; k < e; k++) {
            double g[6];
            int wrapped;
            if (!link_geometry(s, k, L, g, &wrapped)) continue;
            if (cull && r->hid[k]) {
                culled += 1 + (size_t)wrapped;
                continue;
            }
            double w = s->link_w ? s->link_w[k] : 1.0;
            double f = wmax > 0.0 && isfinite(w) && w > 0.0 ? w / wmax : 0.0;
            /* Weak links light, the heaviest full colour (black for greys, Fig. 5). */
            const uint8_t *cm = r->link_cmap + 4 * (int)lround((0.2 + 0.8 * f) * 255.0);
            const uint8_t col[4] = { cm[0], cm[1], cm[2], 255 };
            double xi = g[0], yi = g[1], xj = g[2], yj = g[3], dx = g[4], dy = g[5];
            if (cpu) {
                link_seg(r->seg + m++, r, a, xi, yi, xi + dx, yi + dy, col);
                if (wrapped) link_seg(r->seg + m++, r, a, xj, yj, xj - dx, yj - dy, col);
                continue;
            }
            link_line(r->lnk + 2 * m++, xi, yi, xi + dx, yi + dy, scale, a, col);
            if (wrapped) link_line(r->lnk + 2 * m++, xj, yj, xj - dx, yj - dy, scale, a, col);
        }
    }
    if (taxis_interrupted(r->o.interrupt)) return TAXIS_RENDER_INTERRUPTED;
    r->culled_links += culled;
    const size_t m = off[nch];
    if (!m) return 0;
    if (cpu) return raster_links(r, m);
    gl->UseProgram(r->prog_links);
    gl->Uniform2f(r->lnk_viewport, (float)r->dom_s, (float)r->dom_s);
    gl->Uniform2f(r->lnk_origin, (float)r->dom_x, (float)(r->o.height - (r->dom_y + r->dom_s)));
    gl->Uniform1f(r->lnk_width, (float)lw);
    /* Non-antialiased wide lines are rasterised with vertical (x-major) or
     * horizontal ends, so at 45 degrees only 1/sqrt(2) of the width lies
     * across the line: widen enough for the coverage ramp at any angle. */
    gl->LineWidth((float)(line_raster_width(lw)));
    gl->BindVertexArray(r->vao_links);
    gl->BindBuffer(GL_ARRAY_BUFFER, r->vbo_links);
    gl->BufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(2 * m * sizeof *r->lnk), r->lnk, GL_STREAM_DRAW);
    draw_chunked(gl, GL_LINES, 2 * m, 2 * DRAW_CHUNK);
    return 0;
}

static int draw_particles(struct taxis_renderer *r, const struct taxis_snapshot *s)
{
    const struct taxis_gl *gl = r->gl;
    if (!s->n) return 0;
    if (r->o.particle_raster != TAXIS_LINK_RASTER_CPU &&
        taxis_grow((void **)&r->pts, &r->pts_cap, s->n, sizeof *r->pts) != 0)
        return -1;
    double ulo = 0.0, uhi = 1.0;
    if (r->o.color_by == TAXIS_COLOR_DENSITY && s->u) {
        ulo = DBL_MAX; uhi = -DBL_MAX;
        for (size_t i = 0; i < s->n; i++) {
            if (!isfinite(s->u[i])) continue;
            if (s->u[i] < ulo) ulo = s->u[i];
            if (s->u[i] > uhi) uhi = s->u[i];
        }
        if (!(uhi > ulo)) { ulo = ulo <= uhi ? ulo : 0.0; uhi = ulo + 1.0; }
    }
    int by = r->o.color_by;
    if (by == TAXIS_COLOR_DENSITY && !s->u) r->o.color_by = TAXIS_COLOR_SINGLE;
    /* CPU discs in layer pixels, or GL points in domain units */
    const int cpu = r->o.particle_raster == TAXIS_LINK_RASTER_CPU;
    if (cpu && taxis_grow((void **)&r->disc, &r->disc_cap, s->n, sizeof *r->disc) != 0) return -1;
    /* the kept agents in agent order (those hidden under later discs left
     * out): chunks of agents counted, then filled from their offsets, in
     * parallel */
    enum { PCHUNK = 4096 };
    const size_t nch = (s->n + PCHUNK - 1) / PCHUNK;
    if (taxis_grow((void **)&r->chunk_off, &r->chunk_off_cap, nch + 1, sizeof *r->chunk_off) != 0) return -1;
    size_t *off = r->chunk_off;
    const long lnch = (long)nch;
    #pragma omp parallel for schedule(static) if (s->n >= 16384)
    for (long c = 0; c < lnch; c++) {
        size_t k = 0, e = ((size_t)c + 1) * PCHUNK < s->n ? ((size_t)c + 1) * PCHUNK : s->n;
        for (size_t i = (size_t)c * PCHUNK; i < e; i++) k += r->keep[i] != 0;
        off[c + 1] = k;
    }
    off[0] = 0;
    for (size_t c = 0; c < nch; c++) off[c + 1] += off[c];
    #pragma omp parallel for schedule(static) if (s->n >= 16384)
    for (long c = 0; c < lnch; c++) {
        size_t m = off[c], e = ((size_t)c + 1) * PCHUNK < s->n ? ((size_t)c + 1) * PCHUNK : s->n;
        for (size_t i = (size_t)c * PCHUNK; i < e; i++) {
            if (!r->keep[i]) continue;
            if (cpu) {
                uint8_t rgba[4];
                double cx, cy;
                particle_rgb(r, s, i, ulo, uhi, rgba);
                to_dom_px(r, s->half_width, s->x[i], s->y[i], &cx, &cy);
                r->disc[m] = (struct taxis_disc){ (float)cx, (float)cy, { rgba[0], rgba[1], rgba[2] } };
            } else {
                r->pts[m].x = (float)s->x[i];
                r->pts[m].y = (float)s->y[i];
                particle_rgb(r, s, i, ulo, uhi, r->pts[m].rgba);
            }
            m++;
        }
    }
    const size_t m = off[nch];
    r->o.color_by = by;
    double rad = r->pt_rad, size = r->pt_size;
    if (cpu) {
        /* into the CPU layer, over the links already there */
        if (!r->layer_on) {
            if (layer_begin(r) != 0) return -1;
            memset(r->layer, 0, (size_t)r->dom_s * (size_t)r->dom_s * 4);
        }
        return taxis_link_raster_discs(r->raster, r->layer, r->dom_s, r->disc, m, rad,
                                       &r->layer_lo, &r->layer_hi);
    }
    if (r->layer_on) layer_composite(r);        /* the links under the points */
    gl->UseProgram(r->prog_points);
    gl->Uniform1f(r->pts_inv_a, (float)(1.0 / s->half_width));
    gl->Uniform1f(r->pts_size, (float)size);
    gl->Uniform1f(r->pts_radius, (float)rad);
    gl->BindVertexArray(r->vao_points);
    gl->BindBuffer(GL_ARRAY_BUFFER, r->vbo_points);
    gl->BufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(m * sizeof *r->pts), r->pts, GL_STREAM_DRAW);
    draw_chunked(gl, GL_POINTS, m, DRAW_CHUNK);
    return 0;
}

/* 1 if an overlay quad reaches into the domain (then the domain must be
 * drawn before the overlays, in GL). */
static int overlays_meet_domain(const struct taxis_renderer *r)
{
    const float x0 = (float)r->dom_x, y0 = (float)r->dom_y, x1 = x0 + (float)r->dom_s, y1 = y0 + (float)r->dom_s;
    for (size_t q = 0; q + 6 <= r->ovl_n; q += 6) {
        float qx0 = r->ovl[q].x, qx1 = qx0, qy0 = r->ovl[q].y, qy1 = qy0;
        for (int k = 1; k < 6; k++) {
            const struct overlay_vertex *v = &r->ovl[q + (size_t)k];
            qx0 = v->x < qx0 ? v->x : qx0; qx1 = v->x > qx1 ? v->x : qx1;
            qy0 = v->y < qy0 ? v->y : qy0; qy1 = v->y > qy1 ? v->y : qy1;
        }
        if (qx1 > x0 && qx0 < x1 && qy1 > y0 && qy0 < y1) return 1;
    }
    return 0;
}

/* One domain row: out = o + (1 - alpha_o) h, pixel by pixel (layer o
 * premultiplied, heat h opaque), alpha 255, with x / 255 rounded as
 * (x + 128 + ((x + 128) >> 8)) >> 8. o + (255 - a) h / 255 <= 255 since
 * o <= a: no lane overflows. */
static void compose_row_plain(uint8_t *restrict out, const uint8_t *restrict o,
                              const uint8_t *restrict h, int S)
{
    for (int i = 0; i < S; i++) {
        const uint32_t k = 255u - o[4 * i + 3];
        for (int c = 0; c < 3; c++) {
            const uint32_t x = k * h[4 * i + c] + 128u;
            out[4 * i + c] = (uint8_t)(o[4 * i + c] + ((x + (x >> 8)) >> 8));
        }
        out[4 * i + 3] = 255;
    }
}

#if defined(__x86_64__) && defined(__GNUC__)
/* the same, four pixels in sixteen 16-bit lanes (the same integer steps) */
__attribute__((target("avx2")))
static void compose_row_avx2(uint8_t *restrict out, const uint8_t *restrict o,
                             const uint8_t *restrict h, int S)
{
    const __m128i spread = _mm_setr_epi8(3, 3, 3, 3, 7, 7, 7, 7, 11, 11, 11, 11, 15, 15, 15, 15);
    const __m128i opaque = _mm_set1_epi32((int)0xff000000u);
    const __m256i c255 = _mm256_set1_epi16(255), c128 = _mm256_set1_epi16(128);
    int i = 0;
    for (; i + 4 <= S; i += 4) {
        const __m128i o8 = _mm_loadu_si128((const __m128i *)(o + 4 * i));
        const __m256i ov = _mm256_cvtepu8_epi16(o8);
        const __m256i hv = _mm256_cvtepu8_epi16(_mm_loadu_si128((const __m128i *)(h + 4 * i)));
        const __m256i kv = _mm256_sub_epi16(c255, _mm256_cvtepu8_epi16(_mm_shuffle_epi8(o8, spread)));
        __m256i x = _mm256_add_epi16(_mm256_mullo_epi16(kv, hv), c128);
        x = _mm256_add_epi16(ov, _mm256_srli_epi16(_mm256_add_epi16(x, _mm256_srli_epi16(x, 8)), 8));
        const __m128i px = _mm_packus_epi16(_mm256_castsi256_si128(x), _mm256_extracti128_si256(x, 1));
        _mm_storeu_si128((__m128i *)(out + 4 * i), _mm_or_si128(px, opaque));
    }
    if (i < S) compose_row_plain(out + 4 * i, o + 4 * i, h + 4 * i, S - i);
}
#endif

/* heatlayer.frag on the CPU, into the finished frame (row 0 at the top):
 * each domain pixel is its heatmap cell's colour h under the layer's
 * premultiplied pixel o (transparent outside the rows drawn this frame),
 * o + (1 - alpha) h with 8-bit rounding. The cell of a pixel is found as
 * the shader finds it, floor((pixel centre - domain corner) / cell size)
 * in float, clamped. Each thread expands a row of cells to a row of
 * pixels when its rows reach a new row of cells. */
static int compose_domain(struct taxis_renderer *r, uint8_t *frame, int P, float cell, int layered)
{
    const int S = r->dom_s, W = r->o.width, lo = r->layer_lo, hi = r->layer_hi;
    const int T = omp_get_max_threads();
    if (taxis_grow((void **)&r->col_cell, &r->col_cell_cap, (size_t)S, sizeof *r->col_cell) != 0 ||
        taxis_grow((void **)&r->heat_row, &r->heat_row_cap, (size_t)S * 4 * (size_t)T, 1) != 0)
        return -1;
    int *cc = r->col_cell;
    for (int i = 0; i < S; i++) {
        int c = (int)floorf(((float)i + 0.5f) / cell);
        cc[i] = c < 0 ? 0 : c > P - 1 ? P - 1 : c;
    }
    const uint8_t *field = r->field, *layer = r->layer;
    void (*row_fn)(uint8_t *restrict, const uint8_t *restrict, const uint8_t *restrict, int) =
        compose_row_plain;
#if defined(__x86_64__) && defined(__GNUC__)
    if (taxis_isa() >= TAXIS_ISA_AVX2) row_fn = compose_row_avx2;
#endif
    #pragma omp parallel num_threads(T) if ((size_t)S * (size_t)S >= 65536)
    {
        uint8_t *hx = r->heat_row + (size_t)S * 4 * (size_t)omp_get_thread_num();
        int have = -1;                          /* the row of cells in hx */
        #pragma omp for schedule(static)
        for (int j = 0; j < S; j++) {
            /* window rows count from the bottom: the domain's row j is its
             * (S - 1 - j)-th from the bottom */
            int cy = (int)floorf(((float)(S - 1 - j) + 0.5f) / cell);
            cy = cy < 0 ? 0 : cy > P - 1 ? P - 1 : cy;
            if (cy != have) {
                const uint8_t *hrow = field + (size_t)cy * (size_t)P * 4;
                for (int i = 0; i < S; i++) {
                    const uint8_t *q = hrow + (size_t)cc[i] * 4;
                    hx[4 * i] = q[0]; hx[4 * i + 1] = q[1]; hx[4 * i + 2] = q[2]; hx[4 * i + 3] = 255;
                }
                have = cy;
            }
            uint8_t *out = frame + ((size_t)(r->dom_y + j) * (size_t)W + (size_t)r->dom_x) * 4;
            if (!layered || j < lo || j > hi) {
                memcpy(out, hx, (size_t)S * 4);
                continue;
            }
            row_fn(out, layer + (size_t)j * (size_t)S * 4, hx, S);
        }
    }
    return 0;
}

/* The option timing: finish GL after each layer and print its ms on
 * stderr (for the benchmark; the finishes serialise CPU and llvmpipe). */
static double lap_ms(const struct taxis_renderer *r, double *t)
{
    if (!r->timing) return 0.0;
    r->gl->Finish();
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    double now = ts.tv_sec * 1e3 + ts.tv_nsec / 1e6, d = now - *t;
    *t = now;
    return d;
}

int taxis_render_frame(struct taxis_renderer *r, const struct taxis_snapshot *s,
                       const uint8_t **rgba, char *err, size_t errlen)
{
    double tl = 0.0, tm[5] = { 0 };
    lap_ms(r, &tl);
    r->culled_particles = r->culled_links = 0;
    r->layer_on = 0;
    if (!(s->half_width > 0.0)) {
        snprintf(err, errlen, "render: snapshot half_width must be > 0");
        return -1;
    }
    taxis_glctx_bind_target(r->ctx);
    const struct taxis_gl *gl = r->gl;
    unsigned L = r->o.layers;

    gl->Disable(GL_SCISSOR_TEST);
    gl->Disable(GL_BLEND);
    gl->Enable(GL_PROGRAM_POINT_SIZE);      /* else gl_PointSize is ignored */
    gl->Viewport(0, 0, r->o.width, r->o.height);
    gl->ClearColor(1.0f, 1.0f, 1.0f, 1.0f);
    gl->Clear(GL_COLOR_BUFFER_BIT);

    set_domain_viewport(r);
    gl->Enable(GL_SCISSOR_TEST);

    /* Heatmap: 2 = density field, 1 = signal, 0 = none. */
    int heat = 0;
    const double *field = NULL;
    if ((L & TAXIS_LAYER_DENSITY) && s->density_field) { heat = 2; field = s->density_field; }
    else if ((L & TAXIS_LAYER_SIGNAL) && s->signal) { heat = 1; field = s->signal; }
    double lo = 0.0, hi = 1.0;
    if (heat && s->patches > 0) {
        int P = s->patches;
        if (prepare_field(r, field, P, &lo, &hi) != 0) {
            snprintf(err, errlen, "render: out of memory for a %dx%d field", P, P);
            return -1;
        }
        gl->ActiveTexture(GL_TEXTURE0);
        gl->BindTexture(GL_TEXTURE_2D, r->tex_field);
        if (P != r->field_patches) {
            gl->TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, P, P, 0, GL_RGBA, GL_UNSIGNED_BYTE, r->field);
            r->field_patches = P;
        } else {
            gl->TexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, P, P, GL_RGBA, GL_UNSIGNED_BYTE, r->field);
        }
    } else {
        heat = 0;
    }
    /* Every layer over the heatmap drawn on the CPU: the heatmap waits for
     * them and takes them in the same pass (shaders/heatlayer.frag) */
    const int merge = heat && (L & (TAXIS_LAYER_LINKS | TAXIS_LAYER_PARTICLES)) &&
                      (!(L & TAXIS_LAYER_LINKS) || r->o.link_raster == TAXIS_LINK_RASTER_CPU) &&
                      (!(L & TAXIS_LAYER_PARTICLES) || r->o.particle_raster == TAXIS_LINK_RASTER_CPU);
    const float heat_grid[3] = { (float)r->dom_x, (float)(r->o.height - (r->dom_y + r->dom_s)),
                                 heat ? (float)((double)r->dom_s / s->patches) : 1.0f };
    if (heat && !merge) {
        gl->UseProgram(r->prog_heat);
        gl->Uniform1i(r->heat_colorbar, 0);
        gl->Uniform3f(r->heat_grid, heat_grid[0], heat_grid[1], heat_grid[2]);
        gl->BindVertexArray(r->vao_empty);
        gl->DrawArrays(GL_TRIANGLE_STRIP, 0, 4);
    }
    tm[0] = lap_ms(r, &tl);

    particle_geometry(r, s);
    if (occlusion_pass(r, s, (L & TAXIS_LAYER_PARTICLES) != 0) != 0) {
        snprintf(err, errlen, "render: out of memory for %zu particles", s->n);
        return -1;
    }
    tm[1] = lap_ms(r, &tl);
    gl->Enable(GL_BLEND);
    /* Keep the destination alpha at 1 so the buffer stays opaque. */
    gl->BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    /* (the long layers: polled inside, and after each) */
    int rc = (L & TAXIS_LAYER_LINKS) ? draw_links(r, s) : 0;
    if (rc > 0 || taxis_interrupted(r->o.interrupt)) return TAXIS_RENDER_INTERRUPTED;
    if (rc != 0) {
        snprintf(err, errlen, "render: out of memory for %zu links", s->nlinks);
        return -1;
    }
    tm[2] = lap_ms(r, &tl);
    rc = (L & TAXIS_LAYER_PARTICLES) ? draw_particles(r, s) : 0;
    if (rc > 0 || taxis_interrupted(r->o.interrupt)) return TAXIS_RENDER_INTERRUPTED;
    if (rc != 0) {
        snprintf(err, errlen, "render: out of memory for %zu particles", s->n);
        return -1;
    }
    /* the overlays laid out now: the CPU composite needs to know that none
     * reaches into the domain */
    const int overlays = (L & TAXIS_LAYER_OVERLAYS) && r->font;
    if (overlays && build_overlays(r, s, heat, lo, hi) != 0) {
        snprintf(err, errlen, "render: out of memory for overlays");
        return -1;
    }
    const int cpu_compose = merge && r->compose_cpu && !(overlays && overlays_meet_domain(r));
    int cpu_layered = 0;
    if (cpu_compose) {
        cpu_layered = r->layer_on && r->layer_hi >= r->layer_lo;
        r->layer_on = 0;                        /* composited after the read */
    } else if (merge) {
        const int layered = r->layer_on && layer_upload(r);
        gl->Disable(GL_BLEND);
        gl->UseProgram(layered ? r->prog_heatlayer : r->prog_heat);
        if (layered) {
            gl->Uniform3f(r->hl_grid, heat_grid[0], heat_grid[1], heat_grid[2]);
            gl->Uniform4f(r->hl_origin, heat_grid[0], heat_grid[1], (float)r->layer_lo, (float)r->layer_hi);
        } else {
            gl->Uniform1i(r->heat_colorbar, 0);
            gl->Uniform3f(r->heat_grid, heat_grid[0], heat_grid[1], heat_grid[2]);
        }
        gl->BindVertexArray(r->vao_empty);
        gl->DrawArrays(GL_TRIANGLE_STRIP, 0, 4);
        gl->Enable(GL_BLEND);
    } else if (r->layer_on) {
        layer_composite(r);
    }
    tm[3] = lap_ms(r, &tl);

    if (overlays) {
        gl->Disable(GL_SCISSOR_TEST);
        if (heat && r->has_colorbar) {
            gl->Disable(GL_BLEND);
            gl->Viewport(r->bar_x, r->o.height - (r->bar_y + r->bar_h), r->bar_w, r->bar_h);
            gl->UseProgram(r->prog_heat);
            gl->Uniform1i(r->heat_colorbar, 1);
            gl->BindVertexArray(r->vao_empty);
            gl->DrawArrays(GL_TRIANGLE_STRIP, 0, 4);
            gl->Enable(GL_BLEND);
        }
        gl->Viewport(0, 0, r->o.width, r->o.height);
        gl->UseProgram(r->prog_overlay);
        gl->Uniform2f(r->ovl_frame, (float)r->o.width, (float)r->o.height);
        gl->BindVertexArray(r->vao_overlay);
        gl->BindBuffer(GL_ARRAY_BUFFER, r->vbo_overlay);
        gl->BufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(r->ovl_n * sizeof *r->ovl), r->ovl, GL_STREAM_DRAW);
        gl->DrawArrays(GL_TRIANGLES, 0, (GLsizei)r->ovl_n);
    }
    gl->BindVertexArray(0);

    GLenum e = gl->GetError();
    if (e != GL_NO_ERROR) {
        snprintf(err, errlen, "render: GL error 0x%x", e);
        return -1;
    }
    uint8_t *frame = taxis_glctx_read(r->ctx);
    if (cpu_compose && compose_domain(r, frame, s->patches, heat_grid[2], cpu_layered) != 0) {
        snprintf(err, errlen, "render: out of memory for the composite");
        return -1;
    }
    *rgba = frame;
    tm[4] = lap_ms(r, &tl);
    if (r->timing)
        fprintf(stderr, "render timing: heatmap %.1f occlusion %.1f links %.1f particles %.1f "
                "overlays+read %.1f ms\n", tm[0], tm[1], tm[2], tm[3], tm[4]);
    return 0;
}
