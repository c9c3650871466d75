/* render_frame: one frame -- the layers of render_options.h's table, in
 * its order (heatmap, links, structures under them, paths, particles,
 * overlays), each row's draw function called when its bit is on -- into
 * the context's buffer, handed back as RGBA rows top-down. When every
 * layer over the heatmap is drawn on the CPU, the heatmap waits for them
 * and takes them in one pass (in GL, or on the CPU after the read). */
#include <stdarg.h>
#include <stdio.h>
#include <time.h>

#include "render_internal.h"
#include "model/interrupt.h"

/* What one frame draws and how the domain joins the frame. */
struct frame_plan {
    int heat;                         /* heatmap: 2 density field, 1 signal, 0 none */
    double lo, hi;                    /* its colour range */
    float grid[3];                    /* its cells: origin (GL pixels), size (pixels) */
    int merge;                        /* 1: every layer over it on the CPU, joined in one pass */
    int heat_drawn;                   /* the heatmap's row has been drawn (signal and density share it) */
    int joined;                       /* the domain joined to the frame (join_domain) */
    int overlays;                     /* 1: text and colour bar drawn */
    int cpu_compose;                  /* 1: the join done on the CPU after the read */
    int cpu_layered;                  /* ... with rows of the CPU layer in it */
    double t;                         /* the option timing: the clock, */
    double ms[TAXIS_LAYER_COUNT + 2]; /* the occlusion pass, each row, the read */
};

__attribute__((format(printf, 3, 4))) static int fail(char *err, size_t errlen, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
    return -1;
}

/* The option timing: finish GL after each layer and record its ms (for the
 * benchmark; the finishes serialise CPU and llvmpipe). */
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

static void set_domain_viewport(struct taxis_renderer *r)
{
    const struct taxis_gl *gl = r->gl;
    int gy = r->o.height - (r->dom_y + r->dom_s); /* GL counts rows from the bottom */
    gl->Viewport(r->dom_x, gy, r->dom_s, r->dom_s);
    gl->Scissor(r->dom_x, gy, r->dom_s, r->dom_s);
}

/* A white frame, drawing clipped to the domain from here on. */
static void frame_begin(struct taxis_renderer *r)
{
    const struct taxis_gl *gl = r->gl;
    taxis_glctx_bind_target(r->ctx);
    gl->Disable(GL_SCISSOR_TEST);
    gl->Disable(GL_BLEND);
    gl->Enable(GL_PROGRAM_POINT_SIZE); /* else gl_PointSize is ignored */
    gl->Viewport(0, 0, r->o.width, r->o.height);
    gl->ClearColor(1.0f, 1.0f, 1.0f, 1.0f);
    gl->Clear(GL_COLOR_BUFFER_BIT);
    set_domain_viewport(r);
    gl->Enable(GL_SCISSOR_TEST);
}

/* How each layer meets the heatmap (the table's `where`). */
static int not_over(const struct taxis_renderer *r)
{
    (void)r;
    return -1;
}
static int in_layer(const struct taxis_renderer *r)
{
    (void)r;
    return 1;
}
static int links_where(const struct taxis_renderer *r) { return r->o.link_raster == TAXIS_LINK_RASTER_CPU; }
static int particles_where(const struct taxis_renderer *r)
{
    return r->o.particle_raster == TAXIS_LINK_RASTER_CPU;
}

static int draw_heatmap(struct taxis_renderer *, const struct taxis_snapshot *, struct frame_plan *);
static int draw_links(struct taxis_renderer *, const struct taxis_snapshot *, struct frame_plan *);
static int draw_structures(struct taxis_renderer *, const struct taxis_snapshot *, struct frame_plan *);
static int draw_paths(struct taxis_renderer *, const struct taxis_snapshot *, struct frame_plan *);
static int draw_particles(struct taxis_renderer *, const struct taxis_snapshot *, struct frame_plan *);
static int draw_overlays(struct taxis_renderer *, const struct taxis_snapshot *, struct frame_plan *);

/* One layer of the table: its bit and name, how it is drawn (0, -1 out of memory, or
 * TAXIS_RENDER_INTERRUPTED) and how it meets the heatmap. */
struct layer_row {
    unsigned bit;
    const char *name;
    int (*draw)(struct taxis_renderer *r, const struct taxis_snapshot *s, struct frame_plan *f);
    int (*where)(const struct taxis_renderer *r);
};

#define LAYER_ROW(ID, BIT, name, draw, where, doc) { TAXIS_LAYER_##ID, #name, draw, where },
static const struct layer_row layers[TAXIS_LAYER_COUNT] = { TAXIS_LAYER_TABLE(LAYER_ROW) };
#undef LAYER_ROW

/* Every layer over the heatmap drawn on the CPU: the heatmap waits for
 * them and takes them in the same pass (shaders/heatlayer.frag). */
static void plan_heatmap(const struct taxis_renderer *r, const struct taxis_snapshot *s, struct frame_plan *f)
{
    int cpu = 0, gl = 0;
    for (int k = 0; k < TAXIS_LAYER_COUNT; k++) {
        if (!(r->o.layers & layers[k].bit)) continue;
        const int w = layers[k].where(r);
        cpu |= w == 1;
        gl |= w == 0;
    }
    f->merge = f->heat && cpu && !gl;
    f->grid[0] = (float)r->dom_x;
    f->grid[1] = (float)(r->o.height - (r->dom_y + r->dom_s));
    f->grid[2] = f->heat ? (float)((double)r->dom_s / s->patches) : 1.0f;
}

/* The heatmap and the CPU layer joined: on the CPU after the read, unless
 * an overlay reaches into the domain; else in GL, in one pass with the
 * heatmap when it waited, or as a quad over what is drawn. */
static void join_domain(struct taxis_renderer *r, struct frame_plan *f)
{
    f->joined = 1;
    f->cpu_compose = f->merge && r->compose_cpu && !(f->overlays && taxis_overlays_meet_domain(r));
    if (f->cpu_compose) {
        f->cpu_layered = r->layer_on && r->layer_hi >= r->layer_lo;
        r->layer_on = 0; /* composited after the read */
    } else if (f->merge) {
        taxis_heatmap_draw_merged(r, f->grid);
    } else if (r->layer_on) {
        taxis_layer_composite(r);
    }
}

/* ---- the rows' draw functions ---- */

/* The heatmap, once (signal's row or density's): blending off meanwhile;
 * when it waits for the CPU layer, join_domain draws it. */
static int draw_heatmap(struct taxis_renderer *r, const struct taxis_snapshot *s, struct frame_plan *f)
{
    (void)s;
    if (f->heat_drawn) return 0;
    f->heat_drawn = 1;
    if (!f->heat || f->merge) return 0;
    r->gl->Disable(GL_BLEND);
    taxis_heatmap_draw(r, f->grid);
    r->gl->Enable(GL_BLEND);
    return 0;
}

static int draw_links(struct taxis_renderer *r, const struct taxis_snapshot *s, struct frame_plan *f)
{
    (void)f;
    return taxis_links_draw(r, s);
}

static int draw_structures(struct taxis_renderer *r, const struct taxis_snapshot *s, struct frame_plan *f)
{
    (void)f;
    return taxis_structures_draw(r, s);
}

static int draw_paths(struct taxis_renderer *r, const struct taxis_snapshot *s, struct frame_plan *f)
{
    (void)f;
    return taxis_paths_draw(r, s);
}

static int draw_particles(struct taxis_renderer *r, const struct taxis_snapshot *s, struct frame_plan *f)
{
    (void)f;
    return taxis_particles_draw(r, s);
}

/* The overlays over the joined domain: laid out first, since the CPU
 * composite needs to know that none reaches into the domain. */
static int draw_overlays(struct taxis_renderer *r, const struct taxis_snapshot *s, struct frame_plan *f)
{
    f->overlays = r->font != NULL;
    if (f->overlays && taxis_overlays_build(r, s, f->heat, f->lo, f->hi) != 0) return -1;
    join_domain(r, f);
    if (f->overlays) taxis_overlays_draw(r, f->heat);
    return 0;
}

int taxis_render_frame(struct taxis_renderer *r, const struct taxis_snapshot *s, const uint8_t **rgba,
                       char *err, size_t errlen)
{
    struct frame_plan f = { 0 };
    lap_ms(r, &f.t);
    r->culled_particles = r->culled_links = 0;
    r->layer_on = 0;
    if (!(s->half_width > 0.0)) return fail(err, errlen, "render: snapshot half_width must be > 0");
    const struct taxis_gl *gl = r->gl;
    const unsigned L = r->o.layers;
    frame_begin(r);

    if (taxis_heatmap_upload(r, s, &f.heat, &f.lo, &f.hi) != 0)
        return fail(err, errlen, "render: out of memory for a %dx%d field", s->patches, s->patches);
    plan_heatmap(r, s, &f);
    taxis_particles_geometry(r, s);
    if (taxis_occlusion_pass(r, s, (L & TAXIS_LAYER_PARTICLES) != 0) != 0)
        return fail(err, errlen, "render: out of memory for %zu particles", s->n);
    f.ms[0] = lap_ms(r, &f.t);
    gl->Enable(GL_BLEND);
    /* Keep the destination alpha at 1 so the buffer stays opaque. */
    gl->BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    for (int k = 0; k < TAXIS_LAYER_COUNT; k++) {
        if (!(L & layers[k].bit)) continue;
        /* the long layers poll the interrupt inside (and are looked at after) */
        const int rc = layers[k].draw(r, s, &f);
        if (rc > 0 || taxis_interrupted(r->o.interrupt)) return TAXIS_RENDER_INTERRUPTED;
        if (rc != 0) return fail(err, errlen, "render: out of memory for the %s layer", layers[k].name);
        f.ms[1 + k] = lap_ms(r, &f.t);
    }
    if (!f.joined) join_domain(r, &f);
    gl->BindVertexArray(0);

    GLenum e = gl->GetError();
    if (e != GL_NO_ERROR) return fail(err, errlen, "render: GL error 0x%x", e);
    uint8_t *frame = taxis_glctx_read(r->ctx);
    if (f.cpu_compose && taxis_layer_compose_domain(r, frame, s->patches, f.grid[2], f.cpu_layered) != 0)
        return fail(err, errlen, "render: out of memory for the composite");
    *rgba = frame;
    f.ms[1 + TAXIS_LAYER_COUNT] = lap_ms(r, &f.t);
    if (r->timing) {
        fprintf(stderr, "render timing: occlusion %.1f", f.ms[0]);
        for (int k = 0; k < TAXIS_LAYER_COUNT; k++)
            if (L & layers[k].bit) fprintf(stderr, " %s %.1f", layers[k].name, f.ms[1 + k]);
        fprintf(stderr, " read %.1f ms\n", f.ms[1 + TAXIS_LAYER_COUNT]);
    }
    return 0;
}
