/* render_links: the links between agents, shaded by weight / max weight,
 * a link across a periodic edge drawn as its two pieces. Each is a GL line
 * (links.frag's coverage ramp) or, with render.link_raster: cpu, a segment
 * of the CPU raster into the layer over the heatmap (linkraster.c): the
 * same ends, lengthened half a pixel, either way. */
#include <math.h>
#include <string.h>

#include "render_internal.h"
#include "model/interrupt.h"
#include "model/util.h"

/* Non-antialiased wide lines are rasterised with vertical (x-major) or
 * horizontal ends, so at 45 degrees only 1/sqrt(2) of the width lies across
 * the line: widen enough for the coverage ramp at any angle. */
static double line_raster_width(double lw) { return (lw + 1.0) * 1.4143 + 0.01; }

/* A segment's ends p = {x0, y0, x1, y1} (pixels) moved half a pixel
 * outwards along it (a point becomes a 1-pixel horizontal segment): the
 * coverage ramp only runs across a line, so every link path draws these
 * lengthened ends. */
static void lengthen(double p[4])
{
    double dx = p[2] - p[0], dy = p[3] - p[1], len = sqrt(dx * dx + dy * dy);
    if (len > 1e-9) {
        dx *= 0.5 / len;
        dy *= 0.5 / len;
    } else {
        dx = 0.5;
        dy = 0.0;
    }
    p[0] -= dx;
    p[1] -= dy;
    p[2] += dx;
    p[3] += dy;
}

/* Append one segment (domain units) as a GL line in viewport pixels, with
 * lengthened ends. */
static void link_line(struct link_vertex *v, double x0, double y0, double x1, double y1, double scale,
                      double a, const uint8_t c[4])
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
static void dom_px_segment(const struct taxis_renderer *r, double a, double x0, double y0, double x1,
                           double y1, double p[4])
{
    to_dom_px(r, a, x0, y0, &p[0], &p[1]);
    to_dom_px(r, a, x1, y1, &p[2], &p[3]);
    lengthen(p);
}

/* 1 if both pieces (one unless wrapped) of a link are hidden. */
static int links_hidden(const struct taxis_renderer *r, const struct taxis_snapshot *s, double xi, double yi,
                        double xj, double yj, double dx, double dy, int wrapped, double ramp, double halfw)
{
    double a = s->half_width, p[4];
    dom_px_segment(r, a, xi, yi, xi + dx, yi + dy, p);
    if (!taxis_occlusion_segment_covered(r, p[0], p[1], p[2], p[3], ramp, halfw)) return 0;
    if (!wrapped) return 1;
    dom_px_segment(r, a, xj, yj, xj - dx, yj - dy, p);
    return taxis_occlusion_segment_covered(r, p[0], p[1], p[2], p[3], ramp, halfw);
}

/* Append one segment (domain units) for the CPU raster: layer pixels, y
 * down, lengthened as link_line's. */
static void link_seg(struct taxis_seg *g, const struct taxis_renderer *r, double a, double x0, double y0,
                     double x1, double y1, const uint8_t c[4])
{
    double p[4];
    dom_px_segment(r, a, x0, y0, x1, y1, p);
    g->x0 = (float)p[0];
    g->y0 = (float)p[1];
    g->x1 = (float)p[2];
    g->y1 = (float)p[3];
    memcpy(g->rgb, c, 3);
}

/* The m link segments into a fresh layer (cleared). */
static int raster_links(struct taxis_renderer *r, size_t m)
{
    if (taxis_layer_begin(r) != 0) return -1;
    return taxis_link_raster_draw(r->raster, r->layer, r->dom_s, r->seg, m, r->o.link_width, &r->layer_lo,
                                  &r->layer_hi);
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
    g[0] = xi;
    g[1] = yi;
    g[2] = xj;
    g[3] = yj;
    g[4] = dx;
    g[5] = dy;
    return 1;
}

/* What every link of one frame shares. */
struct link_pass {
    double a, L, scale;     /* half width, side, domain pixels a unit */
    double lw, ramp, halfw; /* line width, coverage ramp, half the rasterised width */
    double wmax;            /* the largest finite weight */
    int cpu;                /* 1: segments for the CPU raster, 0: GL lines */
    int cull;               /* 1: links under opaque discs left out */
};

static void link_pass_init(const struct taxis_renderer *r, const struct taxis_snapshot *s,
                           struct link_pass *lp)
{
    /* the CPU raster exists when either layer uses it: links take it only
     * with render.link_raster: cpu */
    lp->cpu = r->raster != NULL && r->o.link_raster == TAXIS_LINK_RASTER_CPU;
    lp->wmax = 0.0;
    for (size_t k = 0; k < s->nlinks; k++) {
        double w = s->link_w ? s->link_w[k] : 1.0;
        if (isfinite(w) && w > lp->wmax) lp->wmax = w;
    }
    lp->a = s->half_width;
    lp->L = 2.0 * lp->a;
    lp->scale = r->dom_s / lp->L;
    lp->lw = r->o.link_width;
    lp->ramp = 0.5 * lp->lw + 0.5 + 0.25;
    lp->halfw = 0.5 * line_raster_width(lp->lw);
    /* Links under opaque discs are left out only for GL lines (llvmpipe
     * sets each up on one thread): the CPU raster draws a short link in about
     * the time its visibility test takes, and the bytes are the same
     * either way */
    lp->cull = r->cull && r->opaque_on && (r->o.layers & TAXIS_LAYER_PARTICLES) && s->n && !lp->cpu;
}

/* Room for every piece (a periodic link may take two), the hidden flags
 * and the chunks' offsets. 0, or -1 out of memory. */
static int links_reserve(struct taxis_renderer *r, const struct taxis_snapshot *s, const struct link_pass *lp,
                         size_t nch)
{
    const size_t maxl = 2 * s->nlinks;
    if (lp->cpu ? taxis_grow((void **)&r->seg, &r->seg_cap, maxl, sizeof *r->seg)
                : taxis_grow((void **)&r->lnk, &r->lnk_cap, 2 * maxl, sizeof *r->lnk))
        return -1;
    if (lp->cull && taxis_grow((void **)&r->hid, &r->hid_cap, s->nlinks, 1) != 0) return -1;
    return taxis_grow((void **)&r->chunk_off, &r->chunk_off_cap, nch + 1, sizeof *r->chunk_off);
}

/* Which links are hidden: read-only tests, in parallel. */
static void links_mark_hidden(struct taxis_renderer *r, const struct taxis_snapshot *s,
                              const struct link_pass *lp)
{
    const long nl = (long)s->nlinks;
#pragma omp parallel for schedule(dynamic, 1024) if (nl >= 4096)
    for (long k = 0; k < nl; k++) {
        double g[6];
        int wrapped;
        r->hid[k] = link_geometry(s, (size_t)k, lp->L, g, &wrapped) &&
                    links_hidden(r, s, g[0], g[1], g[2], g[3], g[4], g[5], wrapped, lp->ramp, lp->halfw);
    }
}

/* The pieces are written in link order: chunks of links counted, then
 * filled from their offsets, in parallel. */
enum { LCHUNK = 4096 };

/* r->chunk_off[c]: the pieces drawn before chunk c (of nch); [nch]: all. */
static void links_count(struct taxis_renderer *r, const struct taxis_snapshot *s, const struct link_pass *lp,
                        size_t nch)
{
    size_t *off = r->chunk_off;
    const long lnch = (long)nch;
#pragma omp parallel for schedule(static) if (s->nlinks >= 16384)
    for (long c = 0; c < lnch; c++) {
        if (taxis_interrupted(r->o.interrupt)) continue; /* the pass is then given up */
        const size_t e = ((size_t)c + 1) * LCHUNK < s->nlinks ? ((size_t)c + 1) * LCHUNK : s->nlinks;
        size_t pieces = 0;
        for (size_t k = (size_t)c * LCHUNK; k < e; k++) {
            double g[6];
            int wrapped;
            if (!link_geometry(s, k, lp->L, g, &wrapped) || (lp->cull && r->hid[k])) continue;
            pieces += 1 + (size_t)wrapped;
        }
        off[c + 1] = pieces;
    }
    off[0] = 0;
    for (size_t c = 0; c < nch; c++) off[c + 1] += off[c];
}

/* Link k's colour: weak links light, the heaviest full colour (black for
 * greys, Fig. 5). */
static void link_colour(const struct taxis_renderer *r, const struct taxis_snapshot *s,
                        const struct link_pass *lp, size_t k, uint8_t col[4])
{
    double w = s->link_w ? s->link_w[k] : 1.0;
    double f = lp->wmax > 0.0 && isfinite(w) && w > 0.0 ? w / lp->wmax : 0.0;
    const uint8_t *cm = r->link_cmap + 4 * (int)lround((0.2 + 0.8 * f) * 255.0);
    col[0] = cm[0];
    col[1] = cm[1];
    col[2] = cm[2];
    col[3] = 255;
}

/* Writes the pieces of the links not hidden from the chunks' offsets;
 * returns how many pieces were left out. */
static size_t links_fill(struct taxis_renderer *r, const struct taxis_snapshot *s, const struct link_pass *lp,
                         size_t nch)
{
    const size_t *off = r->chunk_off;
    const long lnch = (long)nch;
    const double a = lp->a;
    size_t culled = 0;
#pragma omp parallel for schedule(static) reduction(+ : culled) if (s->nlinks >= 16384)
    for (long c = 0; c < lnch; c++) {
        if (taxis_interrupted(r->o.interrupt)) continue; /* the pass is then given up */
        const size_t e = ((size_t)c + 1) * LCHUNK < s->nlinks ? ((size_t)c + 1) * LCHUNK : s->nlinks;
        size_t m = off[c];
        for (size_t k = (size_t)c * LCHUNK; k < e; k++) {
            double g[6];
            int wrapped;
            if (!link_geometry(s, k, lp->L, g, &wrapped)) continue;
            if (lp->cull && r->hid[k]) {
                culled += 1 + (size_t)wrapped;
                continue;
            }
            uint8_t col[4];
            link_colour(r, s, lp, k, col);
            double xi = g[0], yi = g[1], xj = g[2], yj = g[3], dx = g[4], dy = g[5];
            if (lp->cpu) {
                link_seg(r->seg + m++, r, a, xi, yi, xi + dx, yi + dy, col);
                if (wrapped) link_seg(r->seg + m++, r, a, xj, yj, xj - dx, yj - dy, col);
                continue;
            }
            link_line(r->lnk + 2 * m++, xi, yi, xi + dx, yi + dy, lp->scale, a, col);
            if (wrapped) link_line(r->lnk + 2 * m++, xj, yj, xj - dx, yj - dy, lp->scale, a, col);
        }
    }
    return culled;
}

/* The m pieces as GL lines over the domain viewport. */
static void links_draw_gl(struct taxis_renderer *r, size_t m, double lw)
{
    const struct taxis_gl *gl = r->gl;
    gl->UseProgram(r->prog_links);
    gl->Uniform2f(r->lnk_viewport, (float)r->dom_s, (float)r->dom_s);
    gl->Uniform2f(r->lnk_origin, (float)r->dom_x, (float)(r->o.height - (r->dom_y + r->dom_s)));
    gl->Uniform1f(r->lnk_width, (float)lw);
    gl->LineWidth((float)(line_raster_width(lw)));
    gl->BindVertexArray(r->vao_links);
    gl->BindBuffer(GL_ARRAY_BUFFER, r->vbo_links);
    gl->BufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(2 * m * sizeof *r->lnk), r->lnk, GL_STREAM_DRAW);
    draw_chunked(gl, GL_LINES, 2 * m, 2 * DRAW_CHUNK);
}

int taxis_links_draw(struct taxis_renderer *r, const struct taxis_snapshot *s)
{
    if (!s->nlinks || !s->link_i || !s->link_j) return 0;
    struct link_pass lp;
    link_pass_init(r, s, &lp);
    const size_t nch = (s->nlinks + LCHUNK - 1) / LCHUNK;
    if (links_reserve(r, s, &lp, nch) != 0) return -1;
    if (lp.cull) links_mark_hidden(r, s, &lp);
    /* Both passes poll the interrupt a chunk (a frame of millions of links
     * takes seconds); a chunk left out leaves its offsets or pieces unset,
     * so the layer is given up whole after either. */
    links_count(r, s, &lp, nch);
    if (taxis_interrupted(r->o.interrupt)) return TAXIS_RENDER_INTERRUPTED;
    r->culled_links += links_fill(r, s, &lp, nch);
    if (taxis_interrupted(r->o.interrupt)) return TAXIS_RENDER_INTERRUPTED;
    const size_t m = r->chunk_off[nch];
    if (!m) return 0;
    if (lp.cpu) return raster_links(r, m);
    links_draw_gl(r, m, lp.lw);
    return 0;
}
