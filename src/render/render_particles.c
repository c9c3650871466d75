/* render_particles: the agents as antialiased discs, coloured by
 * structure, state, type, density or one colour, in agent order over the links:
 * GL points (points.frag) or, with render.particle_raster: cpu, discs of
 * the CPU raster into the layer over the heatmap (linkraster.c). Agents
 * the occlusion pass found hidden are left out. */
#include <float.h>
#include <math.h>
#include <string.h>

#include "render_internal.h"
#include "colormap.h"
#include "core/util.h"

static uint8_t to_byte(double v) { return (uint8_t)lround((v < 0.0 ? 0.0 : v > 1.0 ? 1.0 : v) * 255.0); }

static void particle_rgb(const struct taxis_renderer *r, const struct taxis_snapshot *s, size_t i, double ulo,
                         double uhi, uint8_t out[4])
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
        if (s->state && s->state[i]) {
            out[0] = 230;
            out[1] = 40;
            out[2] = 40;
        } /* E = 1: red */
        else {
            out[0] = 245;
            out[1] = 245;
            out[2] = 245;
        } /* E = 0: white */
        return;
    case TAXIS_COLOR_STRUCTURE: taxis_structure_color(s->structure ? s->structure[i] : -1, out); return;
    case TAXIS_COLOR_TYPE: { /* the snapshot's state slot holds the type */
        static const uint8_t differentiated[3] = { 255, 150, 20 }, plain[3] = { 120, 190, 255 };
        memcpy(out, s->state && s->state[i] ? differentiated : plain, 3);
        return;
    }
    case TAXIS_COLOR_SINGLE:
    default:
        for (int c = 0; c < 3; c++) out[c] = to_byte(r->o.particle_rgb[c]);
        return;
    }
}

void taxis_particles_geometry(struct taxis_renderer *r, const struct taxis_snapshot *s)
{
    double rad = r->o.particle_radius * r->dom_s / (2.0 * s->half_width);
    if (rad < 0.6) rad = 0.6;
    r->pt_rad = rad;
    r->pt_size = ceil(2.0 * rad + 1.0); /* the disc plus its half-pixel ramp */
}

/* The density range the colours span: the finite u_i's, widened to 1 when
 * they are all equal ([0, 1] when not coloured by density). */
static void density_range(const struct taxis_renderer *r, const struct taxis_snapshot *s, double *ulo,
                          double *uhi)
{
    *ulo = 0.0;
    *uhi = 1.0;
    if (r->o.color_by != TAXIS_COLOR_DENSITY || !s->u) return;
    double lo = DBL_MAX, hi = -DBL_MAX;
    for (size_t i = 0; i < s->n; i++) {
        if (!isfinite(s->u[i])) continue;
        if (s->u[i] < lo) lo = s->u[i];
        if (s->u[i] > hi) hi = s->u[i];
    }
    if (!(hi > lo)) {
        lo = lo <= hi ? lo : 0.0;
        hi = lo + 1.0;
    }
    *ulo = lo;
    *uhi = hi;
}

/* The kept agents are written in agent order (those hidden under later
 * discs left out): chunks of agents counted, then filled from their
 * offsets, in parallel. */
enum { PCHUNK = 4096 };

/* r->chunk_off[c]: the agents kept before chunk c (of nch); [nch]: all. */
static void particles_count(struct taxis_renderer *r, const struct taxis_snapshot *s, size_t nch)
{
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
}

/* The kept agents as CPU discs in layer pixels (cpu) or GL points in
 * domain units, from the chunks' offsets. */
static void particles_fill(struct taxis_renderer *r, const struct taxis_snapshot *s, size_t nch, int cpu,
                           double ulo, double uhi)
{
    const size_t *off = r->chunk_off;
    const long lnch = (long)nch;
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
                /* over its structure's area a member needs no rim: the
                 * rims of a dense structure's overlapping discs would
                 * blacken it */
                const uint8_t flat = (r->o.layers & TAXIS_LAYER_STRUCTURES) && s->structure &&
                                     s->structure[i] >= 0;
                r->disc[m] = (struct taxis_disc){ (float)cx, (float)cy, { rgba[0], rgba[1], rgba[2] }, flat };
            } else {
                r->pts[m].x = (float)s->x[i];
                r->pts[m].y = (float)s->y[i];
                particle_rgb(r, s, i, ulo, uhi, r->pts[m].rgba);
            }
            m++;
        }
    }
}

/* The m discs into the CPU layer, over the links already there. */
static int particles_raster(struct taxis_renderer *r, size_t m)
{
    if (!r->layer_on) {
        if (taxis_layer_begin(r) != 0) return -1;
        memset(r->layer, 0, (size_t)r->dom_s * (size_t)r->dom_s * 4);
    }
    return taxis_link_raster_discs(r->raster, r->layer, r->dom_s, r->disc, m, r->pt_rad, &r->layer_lo,
                                   &r->layer_hi);
}

/* The m points as GL point sprites, over the links (a CPU layer of links
 * is composited first). */
static void particles_draw_gl(struct taxis_renderer *r, const struct taxis_snapshot *s, size_t m)
{
    const struct taxis_gl *gl = r->gl;
    if (r->layer_on) taxis_layer_composite(r);
    gl->UseProgram(r->prog_points);
    gl->Uniform1f(r->pts_inv_a, (float)(1.0 / s->half_width));
    gl->Uniform1f(r->pts_size, (float)r->pt_size);
    gl->Uniform1f(r->pts_radius, (float)r->pt_rad);
    gl->BindVertexArray(r->vao_points);
    gl->BindBuffer(GL_ARRAY_BUFFER, r->vbo_points);
    gl->BufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(m * sizeof *r->pts), r->pts, GL_STREAM_DRAW);
    draw_chunked(gl, GL_POINTS, m, DRAW_CHUNK);
}

int taxis_particles_draw(struct taxis_renderer *r, const struct taxis_snapshot *s)
{
    if (!s->n) return 0;
    const int cpu = r->o.particle_raster == TAXIS_LINK_RASTER_CPU;
    const size_t nch = (s->n + PCHUNK - 1) / PCHUNK;
    if (cpu ? taxis_grow((void **)&r->disc, &r->disc_cap, s->n, sizeof *r->disc)
            : taxis_grow((void **)&r->pts, &r->pts_cap, s->n, sizeof *r->pts))
        return -1;
    if (taxis_grow((void **)&r->chunk_off, &r->chunk_off_cap, nch + 1, sizeof *r->chunk_off) != 0) return -1;
    double ulo, uhi;
    density_range(r, s, &ulo, &uhi);
    /* without densities in the snapshot, coloured as one colour this frame */
    const enum taxis_color_by by = r->o.color_by;
    if (by == TAXIS_COLOR_DENSITY && !s->u) r->o.color_by = TAXIS_COLOR_SINGLE;
    particles_count(r, s, nch);
    particles_fill(r, s, nch, cpu, ulo, uhi);
    r->o.color_by = by;
    const size_t m = r->chunk_off[nch];
    if (cpu) return particles_raster(r, m);
    particles_draw_gl(r, s, m);
    return 0;
}
