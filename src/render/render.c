/* render: the renderer's life -- its options, the GL context, programs,
 * vertex layouts and textures made once in taxis_renderer_create and freed
 * in taxis_renderer_free -- and its small accessors. A frame is drawn by
 * render_frame.c from the layers' files (render_internal.h lists them);
 * every GL call goes through the glctx entry-point table. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render_internal.h"
#include "taxis/sim.h"
#include "colormap.h"

/* ---- options ------------------------------------------------------------ */

void taxis_render_options_defaults(struct taxis_render_options *o)
{
    /* the scene's render.* defaults are the one source of these values */
    struct taxis_scene s;
    taxis_scene_defaults(&s);
    taxis_render_options_from_scene(o, &s);
    o->font = ""; /* not pointers into the local scene */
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
    o->particle_radius = s->particle_radius * v.zoom; /* a window is drawn zoom times larger */
    o->color_by = s->color_by;
    memcpy(o->particle_rgb, s->particle_rgb, sizeof o->particle_rgb);
    o->link_colormap = s->link_colormap;
    o->link_width = s->link_width;
    o->link_raster = s->link_raster;
    o->particle_raster = s->particle_raster;
    o->font = s->font;
    o->shader_dir = s->shader_dir;
}

void taxis_render_colormap_rgb(enum taxis_colormap map, double t, uint8_t rgb[3])
{
    uint8_t table[256 * 4];
    taxis_colormap_table(map, table);
    int k = (int)lround((t < 0 ? 0 : t > 1 ? 1 : t) * 255.0);
    memcpy(rgb, table + 4 * k, 3);
}

void taxis_render_structure_rgb(int id, uint8_t rgb[3]) { taxis_structure_color(id, rgb); }

/* ---- creation ------------------------------------------------------------ */

GLuint taxis_render_texture(const struct taxis_gl *gl)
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

/* The caller's options, kept: the strings copied into the renderer. */
static void keep_options(struct taxis_renderer *r, const struct taxis_render_options *o)
{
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
     * the option compose chooses otherwise (-1: by the backend, below). */
    r->compose_cpu = o->compose == TAXIS_COMPOSE_CPU ? 1 : o->compose == TAXIS_COMPOSE_GL ? 0 : -1;
}

/* The overlays' font, its size a 36th of the frame's height (9 to 64 px). */
static int load_font(struct taxis_renderer *r, char *err, size_t errlen)
{
    r->font_px = (int)lround(r->o.height / 36.0);
    if (r->font_px < 9) r->font_px = 9;
    if (r->font_px > 64) r->font_px = 64;
    r->font = taxis_font_load(r->font_path, r->font_px, err, errlen);
    return r->font ? 0 : -1;
}

static int open_context(struct taxis_renderer *r, char *err, size_t errlen)
{
    r->ctx = taxis_glctx_create(r->o.backend, r->o.width, r->o.height, err, errlen);
    if (!r->ctx) return -1;
    r->gl = taxis_glctx_gl(r->ctx);
    snprintf(r->info, sizeof r->info, "%s", taxis_glctx_info(r->ctx));
    if (r->compose_cpu < 0) r->compose_cpu = taxis_glctx_backend(r->ctx) == TAXIS_BACKEND_OSMESA;
    return 0;
}

/* The renderer's programs: the shaders VERT.vert and FRAG.frag of each,
 * and the field that keeps it. The one list the renderer and the check
 * before a run (taxis_renderer_check_shaders) build. */
static const struct {
    const char *vert, *frag;
    size_t field;
} programs[] = {
    { "heatmap", "heatmap", offsetof(struct taxis_renderer, prog_heat) },
    { "points", "points", offsetof(struct taxis_renderer, prog_points) },
    { "links", "links", offsetof(struct taxis_renderer, prog_links) },
    { "overlay", "overlay", offsetof(struct taxis_renderer, prog_overlay) },
    { "heatmap", "layer", offsetof(struct taxis_renderer, prog_layer) },
    { "heatmap", "heatlayer", offsetof(struct taxis_renderer, prog_heatlayer) },
};

static int load_programs(struct taxis_renderer *r, char *err, size_t errlen)
{
    for (size_t k = 0; k < sizeof programs / sizeof *programs; k++) {
        GLuint p = taxis_render_program(r, programs[k].vert, programs[k].frag, err, errlen);
        if (!p) return -1;
        memcpy((char *)r + programs[k].field, &p, sizeof p);
    }
    return 0;
}

/* Each program's uniforms: the locations set per frame, and the texture
 * units, which never change, set once. */
static void bind_uniforms(struct taxis_renderer *r)
{
    const struct taxis_gl *gl = r->gl;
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
}

/* Vertex layouts are recorded once; per frame only the buffer contents
 * change (glBufferData orphans the old storage). */
static void vertex_arrays(struct taxis_renderer *r)
{
    const struct taxis_gl *gl = r->gl;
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
}

/* The colormaps' tables and the lookup texture, the field's texture, the
 * font's atlas. */
static void textures(struct taxis_renderer *r)
{
    const struct taxis_gl *gl = r->gl;
    gl->PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    taxis_colormap_table(r->o.colormap, r->cmap);
    taxis_colormap_table(r->o.link_colormap, r->link_cmap);
    gl->ActiveTexture(GL_TEXTURE1);
    r->tex_cmap = taxis_render_texture(gl);
    gl->TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 256, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE, r->cmap);

    gl->ActiveTexture(GL_TEXTURE0);
    r->tex_field = taxis_render_texture(gl);

    if (r->font) {
        const uint8_t *px;
        int aw, ah;
        taxis_font_atlas(r->font, &px, &aw, &ah);
        gl->ActiveTexture(GL_TEXTURE3);
        r->tex_atlas = taxis_render_texture(gl);
        gl->TexImage2D(GL_TEXTURE_2D, 0, GL_R8, aw, ah, 0, GL_RED, GL_UNSIGNED_BYTE, px);
    }
    gl->ActiveTexture(GL_TEXTURE0);
}

struct taxis_renderer *taxis_renderer_create(const struct taxis_render_options *o, char *err, size_t errlen)
{
    struct taxis_renderer *r = calloc(1, sizeof *r);
    if (!r) {
        snprintf(err, errlen, "renderer: out of memory");
        return NULL;
    }
    keep_options(r, o);
    if ((r->o.layers & TAXIS_LAYER_OVERLAYS) && load_font(r, err, errlen) != 0) goto fail;
    taxis_render_layout(r);
    if (open_context(r, err, errlen) != 0) goto fail;
    if (load_programs(r, err, errlen) != 0) goto fail;
    /* the CPU raster: links or particles drawn on the CPU, or the paths
     * (always drawn with its segments) */
    if ((r->o.link_raster == TAXIS_LINK_RASTER_CPU || r->o.particle_raster == TAXIS_LINK_RASTER_CPU ||
         (r->o.layers & TAXIS_LAYER_PATHS)) &&
        !(r->raster = taxis_link_raster_create())) {
        snprintf(err, errlen, "renderer: out of memory");
        goto fail;
    }
    if (r->raster) taxis_link_raster_set_interrupt(r->raster, o->interrupt);
    bind_uniforms(r);
    vertex_arrays(r);
    textures(r);
    GLenum e = r->gl->GetError();
    if (e != GL_NO_ERROR) {
        snprintf(err, errlen, "renderer: GL error 0x%x during setup", e);
        goto fail;
    }
    return r;
fail:
    taxis_renderer_free(r);
    return NULL;
}

/* The programs built in a small context of their own, then freed with it:
 * what taxis_renderer_create would say of the shaders, without a frame's
 * buffers, font or textures. */
int taxis_renderer_check_shaders(const struct taxis_render_options *o, char *err, size_t errlen)
{
    struct taxis_renderer *r = calloc(1, sizeof *r);
    if (!r) {
        snprintf(err, errlen, "renderer: out of memory");
        return -1;
    }
    keep_options(r, o);
    r->o.width = r->o.height = 16; /* the programs do not depend on the frame's size */
    int rc = -1;
    if (open_context(r, err, errlen) == 0) rc = load_programs(r, err, errlen) == 0 ? 0 : TAXIS_SHADERS_BAD;
    taxis_renderer_free(r);
    return rc;
}

void taxis_renderer_free(struct taxis_renderer *r)
{
    if (!r) return;
    if (r->ctx) {
        const struct taxis_gl *gl = r->gl;
        taxis_glctx_bind_target(r->ctx);
        for (size_t k = 0; k < sizeof programs / sizeof *programs; k++) {
            GLuint p;
            memcpy(&p, (const char *)r + programs[k].field, sizeof p);
            if (p) gl->DeleteProgram(p);
        }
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
    free(r->st_ids);
    free(r->st_w);
    free(r->st_rgb);
    free(r->st_area);
    free(r->path_seg);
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

const char *taxis_renderer_gl_info(const struct taxis_renderer *r) { return r->info; }

/* ---- a simulation drawn (taxis/render.h) ------------------------------------ */

struct taxis_renderer *taxis_renderer_for_scene(const struct taxis_scene *s, char *err, size_t errlen)
{
    struct taxis_render_options o;
    taxis_render_options_from_scene(&o, s);
    return taxis_renderer_create(&o, err, errlen);
}

void taxis_renderer_size(const struct taxis_renderer *r, int *width, int *height)
{
    if (width) *width = r->o.width;
    if (height) *height = r->o.height;
}

int taxis_render_sim(struct taxis_renderer *r, const struct taxis_sim *sim, uint8_t *rgba, char *err,
                     size_t errlen)
{
    struct taxis_snapshot *snap = taxis_sim_snapshot_create(sim);
    if (!snap) {
        snprintf(err, errlen, "renderer: out of memory for a snapshot");
        return TAXIS_E_NOMEM;
    }
    const uint8_t *frame = NULL;
    int rc = taxis_frame_snapshot(sim, snap);
    if (rc == TAXIS_SIM_INTERRUPTED) rc = TAXIS_INTERRUPTED;
    else if (rc != 0) {
        snprintf(err, errlen, "renderer: out of memory for the links");
        rc = TAXIS_E_NOMEM;
    } else {
        rc = taxis_render_frame(r, snap, &frame, err, errlen);
        if (rc == TAXIS_RENDER_INTERRUPTED) rc = TAXIS_INTERRUPTED;
        else if (rc != 0) rc = TAXIS_ERROR;
        else memcpy(rgba, frame, (size_t)r->o.width * (size_t)r->o.height * 4);
    }
    taxis_snapshot_free(snap);
    return rc;
}
