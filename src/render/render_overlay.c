/* render_overlay: where the domain and the colour bar sit in the frame
 * (margins sized by the font), and the overlays drawn around them: the
 * step, time and structure count, the domain's frame, the colour bar with
 * its ticks and the quantity's name -- textured quads of the glyph atlas. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "render_internal.h"
#include "ticks.h"
#include "model/util.h"

/* ---- layout --------------------------------------------------------------- */

static int heat_layer(unsigned layers) { return (layers & (TAXIS_LAYER_SIGNAL | TAXIS_LAYER_DENSITY)) != 0; }

void taxis_render_layout(struct taxis_renderer *r)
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
        taxis_render_layout(r);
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
        fits = fits && r->bar_h >= 4 && r->bar_y >= 0 && r->bar_x + r->bar_w <= W && r->bar_y + r->bar_h <= H;
    if (!fits) {
        r->o.layers &= ~(unsigned)TAXIS_LAYER_OVERLAYS;
        taxis_render_layout(r);
    }
}

void taxis_render_domain_to_pixel(const struct taxis_renderer *r, double x, double y, double half_width,
                                  double *px, double *py)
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

/* ---- overlays --------------------------------------------------------------- */

static int ovl_quad(struct taxis_renderer *r, double x0, double y0, double x1, double y1, double u0,
                    double v0, double u1, double v1, const uint8_t rgba[4])
{
    if (taxis_grow((void **)&r->ovl, &r->ovl_cap, r->ovl_n + 6, sizeof *r->ovl) != 0) return -1;
    const double c[6][4] = { { x0, y0, u0, v0 }, { x1, y0, u1, v0 }, { x0, y1, u0, v1 },
                             { x1, y0, u1, v0 }, { x1, y1, u1, v1 }, { x0, y1, u0, v1 } };
    for (int i = 0; i < 6; i++) {
        struct overlay_vertex *q = &r->ovl[r->ovl_n++];
        q->x = (float)c[i][0];
        q->y = (float)c[i][1];
        q->u = (float)c[i][2];
        q->v = (float)c[i][3];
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
    double u = 1.0 / aw, v = 1.0 / ah; /* centre of the solid 2x2 block */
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

int taxis_overlays_build(struct taxis_renderer *r, const struct taxis_snapshot *s, int heat, double lo,
                         double hi)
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

/* 1 if an overlay quad reaches into the domain (then the domain must be
 * drawn before the overlays, in GL). */
int taxis_overlays_meet_domain(const struct taxis_renderer *r)
{
    const float x0 = (float)r->dom_x, y0 = (float)r->dom_y, x1 = x0 + (float)r->dom_s,
                y1 = y0 + (float)r->dom_s;
    for (size_t q = 0; q + 6 <= r->ovl_n; q += 6) {
        float qx0 = r->ovl[q].x, qx1 = qx0, qy0 = r->ovl[q].y, qy1 = qy0;
        for (int k = 1; k < 6; k++) {
            const struct overlay_vertex *v = &r->ovl[q + (size_t)k];
            qx0 = v->x < qx0 ? v->x : qx0;
            qx1 = v->x > qx1 ? v->x : qx1;
            qy0 = v->y < qy0 ? v->y : qy0;
            qy1 = v->y > qy1 ? v->y : qy1;
        }
        if (qx1 > x0 && qx0 < x1 && qy1 > y0 && qy0 < y1) return 1;
    }
    return 0;
}

void taxis_overlays_draw(struct taxis_renderer *r, int heat)
{
    const struct taxis_gl *gl = r->gl;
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
