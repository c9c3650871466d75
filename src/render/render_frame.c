/* render_frame: one frame, the layers in order -- heatmap (signal or
 * density), structures, links, particles, overlays (text and colour bar;
 * the structures are drawn after the links, under them) -- into the
 * context's buffer, handed back as RGBA rows top-down. When every layer
 * over the heatmap is drawn on the CPU, the heatmap waits for them and
 * takes them in one pass (in GL, or on the CPU after the read). */
#include <stdarg.h>
#include <stdio.h>
#include <time.h>

#include "render_internal.h"
#include "core/interrupt.h"

/* What one frame draws and how the domain joins the frame. */
struct frame_plan {
    int heat;        /* heatmap: 2 density field, 1 signal, 0 none */
    double lo, hi;   /* its colour range */
    float grid[3];   /* its cells: origin (GL pixels), size (pixels) */
    int merge;       /* 1: every layer over it on the CPU, joined in one pass */
    int overlays;    /* 1: text and colour bar drawn */
    int cpu_compose; /* 1: the join done on the CPU after the read */
    int cpu_layered; /* ... with rows of the CPU layer in it */
    double t, ms[5]; /* the option timing: the clock, each layer's ms */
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

/* Every layer over the heatmap drawn on the CPU: the heatmap waits for
 * them and takes them in the same pass (shaders/heatlayer.frag). */
static void plan_heatmap(const struct taxis_renderer *r, const struct taxis_snapshot *s, struct frame_plan *f)
{
    const unsigned L = r->o.layers;
    f->merge = f->heat && (L & (TAXIS_LAYER_STRUCTURES | TAXIS_LAYER_LINKS | TAXIS_LAYER_PARTICLES)) &&
               (!(L & TAXIS_LAYER_LINKS) || r->o.link_raster == TAXIS_LINK_RASTER_CPU) &&
               (!(L & TAXIS_LAYER_PARTICLES) || r->o.particle_raster == TAXIS_LINK_RASTER_CPU);
    f->grid[0] = (float)r->dom_x;
    f->grid[1] = (float)(r->o.height - (r->dom_y + r->dom_s));
    f->grid[2] = f->heat ? (float)((double)r->dom_s / s->patches) : 1.0f;
}

/* The heatmap and the CPU layer joined: on the CPU after the read, unless
 * an overlay reaches into the domain; else in GL, in one pass with the
 * heatmap when it waited, or as a quad over what is drawn. */
static void join_domain(struct taxis_renderer *r, struct frame_plan *f)
{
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
    if (f.heat && !f.merge) taxis_heatmap_draw(r, f.grid);
    f.ms[0] = lap_ms(r, &f.t);

    taxis_particles_geometry(r, s);
    if (taxis_occlusion_pass(r, s, (L & TAXIS_LAYER_PARTICLES) != 0) != 0)
        return fail(err, errlen, "render: out of memory for %zu particles", s->n);
    f.ms[1] = lap_ms(r, &f.t);
    gl->Enable(GL_BLEND);
    /* Keep the destination alpha at 1 so the buffer stays opaque. */
    gl->BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    /* the long layers poll the interrupt inside (and are looked at after) */
    int rc = (L & TAXIS_LAYER_LINKS) ? taxis_links_draw(r, s) : 0;
    if (rc > 0 || taxis_interrupted(r->o.interrupt)) return TAXIS_RENDER_INTERRUPTED;
    if (rc != 0) return fail(err, errlen, "render: out of memory for %zu links", s->nlinks);
    if ((L & TAXIS_LAYER_STRUCTURES) && taxis_structures_draw(r, s) != 0)
        return fail(err, errlen, "render: out of memory for the structures");
    f.ms[2] = lap_ms(r, &f.t);
    rc = (L & TAXIS_LAYER_PARTICLES) ? taxis_particles_draw(r, s) : 0;
    if (rc > 0 || taxis_interrupted(r->o.interrupt)) return TAXIS_RENDER_INTERRUPTED;
    if (rc != 0) return fail(err, errlen, "render: out of memory for %zu particles", s->n);

    /* the overlays laid out now: the CPU composite needs to know that none
     * reaches into the domain */
    f.overlays = (L & TAXIS_LAYER_OVERLAYS) && r->font;
    if (f.overlays && taxis_overlays_build(r, s, f.heat, f.lo, f.hi) != 0)
        return fail(err, errlen, "render: out of memory for overlays");
    join_domain(r, &f);
    f.ms[3] = lap_ms(r, &f.t);
    if (f.overlays) taxis_overlays_draw(r, f.heat);
    gl->BindVertexArray(0);

    GLenum e = gl->GetError();
    if (e != GL_NO_ERROR) return fail(err, errlen, "render: GL error 0x%x", e);
    uint8_t *frame = taxis_glctx_read(r->ctx);
    if (f.cpu_compose && taxis_layer_compose_domain(r, frame, s->patches, f.grid[2], f.cpu_layered) != 0)
        return fail(err, errlen, "render: out of memory for the composite");
    *rgba = frame;
    f.ms[4] = lap_ms(r, &f.t);
    if (r->timing)
        fprintf(stderr,
                "render timing: heatmap %.1f occlusion %.1f links %.1f particles %.1f "
                "overlays+read %.1f ms\n",
                f.ms[0], f.ms[1], f.ms[2], f.ms[3], f.ms[4]);
    return 0;
}
