/* render_heatmap: the signal (or SPH density) field as a heatmap -- scaled
 * (linear, or log10 with a floor), given its colour range, coloured
 * through the colormap table on the CPU and drawn as one texture of P x P
 * cells (heatmap.frag), alone or with the CPU layer over it
 * (heatlayer.frag). */
#include <float.h>
#include <math.h>
#include <string.h>

#include "render_internal.h"
#include "model/util.h"

/* Scale the field (log10 with a floor for the log scale), find the colour
 * range and colour the cells through the colormap table (t quantised to
 * 1/255, as a 256-entry lookup texture would). Non-finite values get the
 * low end. */
static int prepare_field(struct taxis_renderer *r, const double *v, int P, double *lo, double *hi)
{
    size_t n = (size_t)P * (size_t)P;
    if (taxis_grow((void **)&r->field, &r->field_cap, 4 * n, 1) != 0 ||
        taxis_grow((void **)&r->scaled, &r->scaled_cap, n, sizeof *r->scaled) != 0)
        return -1;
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
        if (!isfinite(x)) {
            r->scaled[k] = -FLT_MAX;
            continue;
        }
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

int taxis_heatmap_upload(struct taxis_renderer *r, const struct taxis_snapshot *s, int *heat, double *lo,
                         double *hi)
{
    const unsigned L = r->o.layers;
    const double *field = NULL;
    *heat = 0;
    *lo = 0.0;
    *hi = 1.0;
    if ((L & TAXIS_LAYER_DENSITY) && s->density_field) {
        *heat = 2;
        field = s->density_field;
    } else if ((L & TAXIS_LAYER_SIGNAL) && s->signal) {
        *heat = 1;
        field = s->signal;
    }
    if (!*heat || s->patches <= 0) {
        *heat = 0;
        return 0;
    }
    const struct taxis_gl *gl = r->gl;
    const int P = s->patches;
    if (prepare_field(r, field, P, lo, hi) != 0) return -1;
    gl->ActiveTexture(GL_TEXTURE0);
    gl->BindTexture(GL_TEXTURE_2D, r->tex_field);
    if (P != r->field_patches) {
        gl->TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, P, P, 0, GL_RGBA, GL_UNSIGNED_BYTE, r->field);
        r->field_patches = P;
    } else {
        gl->TexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, P, P, GL_RGBA, GL_UNSIGNED_BYTE, r->field);
    }
    return 0;
}

void taxis_heatmap_draw(struct taxis_renderer *r, const float grid[3])
{
    const struct taxis_gl *gl = r->gl;
    gl->UseProgram(r->prog_heat);
    gl->Uniform1i(r->heat_colorbar, 0);
    gl->Uniform3f(r->heat_grid, grid[0], grid[1], grid[2]);
    gl->BindVertexArray(r->vao_empty);
    gl->DrawArrays(GL_TRIANGLE_STRIP, 0, 4);
}

void taxis_heatmap_draw_merged(struct taxis_renderer *r, const float grid[3])
{
    const struct taxis_gl *gl = r->gl;
    const int layered = r->layer_on && taxis_layer_upload(r);
    gl->Disable(GL_BLEND);
    if (layered) {
        gl->UseProgram(r->prog_heatlayer);
        gl->Uniform3f(r->hl_grid, grid[0], grid[1], grid[2]);
        gl->Uniform4f(r->hl_origin, grid[0], grid[1], (float)r->layer_lo, (float)r->layer_hi);
        gl->BindVertexArray(r->vao_empty);
        gl->DrawArrays(GL_TRIANGLE_STRIP, 0, 4);
    } else {
        taxis_heatmap_draw(r, grid);
    }
    gl->Enable(GL_BLEND);
}
