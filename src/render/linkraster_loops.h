/* linkraster_loops: the inner loops of the CPU rasters (linkraster.c):
 * the pixels of a segment and of a small disc, as one table per
 * instruction set (model/isa.h). The plain loops, the reference, are in
 * linkraster.c; the AVX2 and AVX-512 ones, which give the same bytes, in
 * linkraster_x86.c. Internal to the renderer. */
#ifndef TAXIS_LINKRASTER_LOOPS_H
#define TAXIS_LINKRASTER_LOOPS_H

#include <math.h>
#include <stdint.h>
#include <string.h>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "model/isa.h"
#include "model/util.h"
#include "linkraster.h"

/* x / 255 rounded, for x <= 255 * 255 (exact) */
static inline uint8_t div255(uint32_t x)
{
    x += 128u;
    return (uint8_t)((x + (x >> 8)) >> 8);
}

/* 'over' of colour c at coverage cov (> 0 where the pixel is touched) onto
 * premultiplied pixel q; coverage in 1/255 steps, 8-bit like GL's blend. */
static inline void blend(uint8_t *q, const uint32_t c[3], float cov)
{
    if (cov <= 0.0f) return;
    uint32_t a = cov >= 1.0f ? 255u : (uint32_t)(cov * 255.0f + 0.5f), k = 255u - a;
#if defined(__SSE2__)
    /* the four channels at once, in 16-bit lanes: c a + q k <= 255 * 255,
     * so the sums and div255's steps all fit, and every lane computes
     * exactly the scalar formula below */
    uint32_t word;
    memcpy(&word, q, 4);
    const __m128i z = _mm_setzero_si128();
    const __m128i qv = _mm_unpacklo_epi8(_mm_cvtsi32_si128((int)word), z);
    const __m128i cv = _mm_setr_epi16((short)c[0], (short)c[1], (short)c[2], 255, 0, 0, 0, 0);
    __m128i x = _mm_add_epi16(_mm_mullo_epi16(cv, _mm_set1_epi16((short)a)),
                              _mm_mullo_epi16(qv, _mm_set1_epi16((short)k)));
    x = _mm_add_epi16(x, _mm_set1_epi16(128));
    x = _mm_srli_epi16(_mm_add_epi16(x, _mm_srli_epi16(x, 8)), 8);
    word = (uint32_t)_mm_cvtsi128_si32(_mm_packus_epi16(x, z));
    memcpy(q, &word, 4);
#else
    q[0] = div255(c[0] * a + q[0] * k);
    q[1] = div255(c[1] * a + q[1] * k);
    q[2] = div255(c[2] * a + q[2] * k);
    q[3] = div255(255u * a + q[3] * k);
#endif
}

/* A segment in the frame of its major axis u (x for an x-major segment,
 * y otherwise) and minor axis v. */
struct seg_frame {
    int ulo, uhi;         /* the major pixels whose centres lie between the ends */
    double u0, v0, m, hs; /* first end, minor per major pixel, minor half extent */
    float fr, fw;         /* reach, across per minor pixel */
    uint32_t c[3], word;  /* colour; as an RGBA word, alpha 255 */
};

/* Pixel (u, v)'s coverage: reach - |offset across the centre line| w. */
static inline float seg_cov(const struct seg_frame *f, int u, int v)
{
    const double vl = f->v0 + (u + 0.5 - f->u0) * f->m;
    return f->fr - fabsf((float)((v + 0.5) - vl)) * f->fw;
}

/* An x-major tile of tw columns from ut: its last column *ue and the rows
 * [*va, *vb] (within [r0, r1]) its pixels of positive coverage can lie on. */
static inline void tile_span(const struct seg_frame *f, int ut, int tw, int r0, int r1, int *ue, int *va,
                             int *vb)
{
    *ue = ut + tw - 1 < f->uhi ? ut + tw - 1 : f->uhi;
    const double la = f->v0 + (ut + 0.5 - f->u0) * f->m, lb = f->v0 + (*ue + 0.5 - f->u0) * f->m;
    *va = taxis_ifloor((la < lb ? la : lb) - f->hs - 0.5) + 1;
    *vb = taxis_ifloor((la < lb ? lb : la) + f->hs - 0.5);
    if (*va < r0) *va = r0;
    if (*vb > r1) *vb = r1;
}

/* The plain loops the tuned ones fall back on at the layer's edges. */
void taxis_seg_row_plain(uint8_t *rgba, int S, const struct seg_frame *f, int u);
void taxis_seg_tile_plain(uint8_t *rgba, int S, const struct seg_frame *f, int ut, int ue, int va, int vb);

struct taxis_raster_loops {
    /* a y-major segment's rows f->ulo..f->uhi */
    void (*seg_ymajor)(uint8_t *rgba, int S, const struct seg_frame *f);
    /* an x-major segment's columns f->ulo..f->uhi in tiles of tw, rows r0..r1 */
    void (*seg_xmajor)(uint8_t *rgba, int S, const struct seg_frame *f, int tw, int r0, int r1);
    /* a small disc as one window of win pixels a row from column i0 (NULL:
     * row by row with disc_run) */
    void (*disc_window)(uint8_t *rgba, int S, const struct taxis_disc *d, float rad, int i0, int win, int r0,
                        int r1);
    /* pixels i0..i1 of one row of a disc */
    void (*disc_run)(uint8_t *row, const float base[3], float rad, int rim, float cx, float dy, int i0,
                     int i1);
};

enum { DISC_WIN = 16 }; /* the widest disc window */

#if TAXIS_X86
extern const struct taxis_raster_loops taxis_raster_loops_avx2, taxis_raster_loops_avx512;
#endif

#endif
