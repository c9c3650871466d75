/* render_compose: the CPU layer -- links and/or particles rasterised on the
 * CPU into one premultiplied S x S image over the domain -- and how it
 * joins the frame: uploaded and composited by one quad (layer.frag), taken
 * with the heatmap in one pass (heatlayer.frag, render_heatmap.c), or, on
 * OSMesa, composited with the heatmap on the CPU into the finished frame
 * (a full-domain pass is dear on llvmpipe). */
#include <math.h>
#include <omp.h>
#include <string.h>

#include "render_internal.h"
#include "model/util.h"

/* The CPU layer over the domain (links and/or particles rasterised on the
 * CPU): one premultiplied texture, uploaded for the rows that were drawn,
 * composited as one quad. layer_lo > layer_hi: nothing drawn. */
int taxis_layer_begin(struct taxis_renderer *r)
{
    int S = r->dom_s;
    if (taxis_grow((void **)&r->layer, &r->layer_cap, (size_t)S * S * 4, 1) != 0) return -1;
    r->layer_lo = S;
    r->layer_hi = -1;
    r->layer_on = 1;
    return 0;
}

int taxis_layer_upload(struct taxis_renderer *r)
{
    const struct taxis_gl *gl = r->gl;
    int S = r->dom_s, lo = r->layer_lo, hi = r->layer_hi;
    r->layer_on = 0;
    if (hi < lo) return 0;
    gl->ActiveTexture(GL_TEXTURE2);
    if (!r->tex_links) {
        r->tex_links = taxis_render_texture(gl);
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

void taxis_layer_composite(struct taxis_renderer *r)
{
    const struct taxis_gl *gl = r->gl;
    if (!taxis_layer_upload(r)) return;
    gl->UseProgram(r->prog_layer);
    gl->Uniform4f(r->lay_origin, (float)r->dom_x, (float)(r->o.height - (r->dom_y + r->dom_s)),
                  (float)r->layer_lo, (float)r->layer_hi);
    gl->BlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    gl->BindVertexArray(r->vao_empty);
    gl->DrawArrays(GL_TRIANGLE_STRIP, 0, 4);
    gl->BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
}

/* One domain row: out = o + (1 - alpha_o) h, pixel by pixel (layer o
 * premultiplied, heat h opaque), alpha 255, with x / 255 rounded as
 * (x + 128 + ((x + 128) >> 8)) >> 8. o + (255 - a) h / 255 <= 255 since
 * o <= a: no lane overflows. */
void taxis_compose_row_plain(uint8_t *restrict out, const uint8_t *restrict o, const uint8_t *restrict h,
                             int S)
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

/* The composite's row loop for each instruction set (model/isa.h). */
static taxis_compose_row_fn *compose_row(void)
{
    static taxis_compose_row_fn *const by_isa[TAXIS_ISA_COUNT] = {
        [TAXIS_ISA_PLAIN] = taxis_compose_row_plain,
#if TAXIS_X86
        [TAXIS_ISA_AVX2] = taxis_compose_row_avx2,
        [TAXIS_ISA_AVX512] = taxis_compose_row_avx2,
#else
        [TAXIS_ISA_AVX2] = taxis_compose_row_plain,
        [TAXIS_ISA_AVX512] = taxis_compose_row_plain,
#endif
    };
    return by_isa[taxis_isa()];
}

/* heatlayer.frag on the CPU, into the finished frame (row 0 at the top):
 * each domain pixel is its heatmap cell's colour h under the layer's
 * premultiplied pixel o (transparent outside the rows drawn this frame),
 * o + (1 - alpha) h with 8-bit rounding. The cell of a pixel is found as
 * the shader finds it, floor((pixel centre - domain corner) / cell size)
 * in float, clamped. Each thread expands a row of cells to a row of
 * pixels when its rows reach a new row of cells. */
int taxis_layer_compose_domain(struct taxis_renderer *r, uint8_t *frame, int P, float cell, int layered)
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
    taxis_compose_row_fn *const row_fn = compose_row();
#pragma omp parallel num_threads(T) if ((size_t)S * (size_t)S >= 65536)
    {
        uint8_t *hx = r->heat_row + (size_t)S * 4 * (size_t)omp_get_thread_num();
        int have = -1; /* the row of cells in hx */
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
                    hx[4 * i] = q[0];
                    hx[4 * i + 1] = q[1];
                    hx[4 * i + 2] = q[2];
                    hx[4 * i + 3] = 255;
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
