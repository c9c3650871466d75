/* linkraster_x86: the CPU rasters' inner loops for AVX2 and AVX-512
 * (linkraster_loops.h), the same bytes as the plain ones in linkraster.c:
 * a window of pixels a vector, the pixels off the item given alpha 0,
 * which leaves them as they are. */
#include "linkraster_loops.h"

#if TAXIS_X86
#include <immintrin.h>

/* 'over' of four pixels at q (RGBA8, premultiplied): pixel k gets colour
 * word k of col4 (straight RGB, alpha byte 255) at the 8-bit alpha in byte
 * k of a4, blend()'s formula in sixteen 16-bit lanes. Alpha 0 leaves a
 * pixel's bits as they are, alpha 255 gives the colour itself. */
__attribute__((target("avx2"))) static inline void blend4_avx2(uint8_t *q, __m128i a4, __m128i col4)
{
    const __m128i spread = _mm_setr_epi8(0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3);
    const __m256i av = _mm256_cvtepu8_epi16(_mm_shuffle_epi8(a4, spread));
    const __m256i cv = _mm256_cvtepu8_epi16(col4);
    const __m256i qv = _mm256_cvtepu8_epi16(_mm_loadu_si128((const __m128i *)q));
    __m256i x = _mm256_add_epi16(_mm256_mullo_epi16(cv, av),
                                 _mm256_mullo_epi16(qv, _mm256_sub_epi16(_mm256_set1_epi16(255), av)));
    x = _mm256_add_epi16(x, _mm256_set1_epi16(128));
    x = _mm256_srli_epi16(_mm256_add_epi16(x, _mm256_srli_epi16(x, 8)), 8);
    _mm_storeu_si128((__m128i *)q,
                     _mm_packus_epi16(_mm256_castsi256_si128(x), _mm256_extracti128_si256(x, 1)));
}

/* the same for eight pixels: alphas and colour words in 32-bit lanes */
__attribute__((target("avx2"))) static inline void blend8_avx2(uint8_t *q, __m256i a, __m256i col)
{
    /* the eight alphas as bytes: 32 -> 16 -> 8 bits (values <= 255) */
    const __m128i a16 = _mm_packus_epi32(_mm256_castsi256_si128(a), _mm256_extracti128_si256(a, 1));
    const __m128i a8 = _mm_packus_epi16(a16, _mm_setzero_si128());
    blend4_avx2(q, a8, _mm256_castsi256_si128(col));
    blend4_avx2(q + 16, _mm_srli_si128(a8, 4), _mm256_extracti128_si256(col, 1));
}

/* blend()'s 8-bit alpha of coverage cov, eight lanes: 0 for cov <= 0, 255
 * for cov >= 1, else cov 255 + 1/2 truncated. */
__attribute__((target("avx2"))) static inline __m256i alpha8_avx2(__m256 cov)
{
    const __m256 one = _mm256_set1_ps(1.0f);
    __m256i a = _mm256_cvttps_epi32(
        _mm256_add_ps(_mm256_mul_ps(cov, _mm256_set1_ps(255.0f)), _mm256_set1_ps(0.5f)));
    a = _mm256_blendv_epi8(a, _mm256_set1_epi32(255),
                           _mm256_castps_si256(_mm256_cmp_ps(cov, one, _CMP_GE_OQ)));
    return _mm256_andnot_si256(_mm256_castps_si256(_mm256_cmp_ps(cov, _mm256_setzero_ps(), _CMP_LE_OQ)), a);
}

/* 'over' of sixteen pixels dst (64 bytes, from any rows) with alphas al
 * and colour words `words` (32-bit lanes), blend4's integer steps in
 * 16-bit lanes; returns the sixteen pixels. */
__attribute__((target("avx512f,avx512bw"))) static inline __m512i over16_avx512(__m512i dst, __m512i al,
                                                                                __m512i words)
{
    const __m512i spread = _mm512_set_epi8(12, 12, 12, 12, 8, 8, 8, 8, 4, 4, 4, 4, 0, 0, 0, 0, 12, 12, 12, 12,
                                           8, 8, 8, 8, 4, 4, 4, 4, 0, 0, 0, 0, 12, 12, 12, 12, 8, 8, 8, 8, 4,
                                           4, 4, 4, 0, 0, 0, 0, 12, 12, 12, 12, 8, 8, 8, 8, 4, 4, 4, 4, 0, 0,
                                           0, 0);
    const __m512i c255 = _mm512_set1_epi16(255), c128 = _mm512_set1_epi16(128);
    const __m512i a4 = _mm512_shuffle_epi8(al, spread);
    __m256i out[2];
    for (int h = 0; h < 2; h++) {
        const __m512i av = _mm512_cvtepu8_epi16(h ? _mm512_extracti64x4_epi64(a4, 1)
                                                  : _mm512_castsi512_si256(a4));
        const __m512i cv = _mm512_cvtepu8_epi16(h ? _mm512_extracti64x4_epi64(words, 1)
                                                  : _mm512_castsi512_si256(words));
        const __m512i dv = _mm512_cvtepu8_epi16(h ? _mm512_extracti64x4_epi64(dst, 1)
                                                  : _mm512_castsi512_si256(dst));
        __m512i x = _mm512_add_epi16(_mm512_mullo_epi16(cv, av),
                                     _mm512_mullo_epi16(dv, _mm512_sub_epi16(c255, av)));
        x = _mm512_add_epi16(x, c128);
        x = _mm512_srli_epi16(_mm512_add_epi16(x, _mm512_srli_epi16(x, 8)), 8);
        out[h] = _mm512_cvtepi16_epi8(x);
    }
    return _mm512_inserti64x4(_mm512_castsi256_si512(out[0]), out[1], 1);
}

/* alpha8_avx2's steps on sixteen lanes of coverage */
__attribute__((target("avx512f,avx512bw"))) static inline __m512i alpha16_avx512(__m512 cov)
{
    __m512i a = _mm512_cvttps_epi32(
        _mm512_add_ps(_mm512_mul_ps(cov, _mm512_set1_ps(255.0f)), _mm512_set1_ps(0.5f)));
    a = _mm512_mask_mov_epi32(a, _mm512_cmp_ps_mask(cov, _mm512_set1_ps(1.0f), _CMP_GE_OQ),
                              _mm512_set1_epi32(255));
    return _mm512_maskz_mov_epi32(_mm512_cmp_ps_mask(cov, _mm512_setzero_ps(), _CMP_GT_OQ), a);
}

/* y-major row u: the eight pixels from column va, AVX2 */
__attribute__((target("avx2"))) static void seg_row_avx2(uint8_t *q, const struct seg_frame *f, int u, int va)
{
    const double vl = f->v0 + (u + 0.5 - f->u0) * f->m;
    const __m256d k0 = _mm256_setr_pd(0.0, 1.0, 2.0, 3.0), k1 = _mm256_setr_pd(4.0, 5.0, 6.0, 7.0);
    const __m256d base = _mm256_set1_pd(va + 0.5), vvl = _mm256_set1_pd(vl);
    const __m128 o0 = _mm256_cvtpd_ps(_mm256_sub_pd(_mm256_add_pd(base, k0), vvl));
    const __m128 o1 = _mm256_cvtpd_ps(_mm256_sub_pd(_mm256_add_pd(base, k1), vvl));
    const __m256 off = _mm256_set_m128(o1, o0);
    const __m256 absoff = _mm256_andnot_ps(_mm256_set1_ps(-0.0f), off);
    const __m256 cov = _mm256_sub_ps(_mm256_set1_ps(f->fr), _mm256_mul_ps(absoff, _mm256_set1_ps(f->fw)));
    blend8_avx2(q, alpha8_avx2(cov), _mm256_set1_epi32((int)f->word));
}

/* y-major row u: the four pixels from column va */
__attribute__((target("avx2"))) static void seg_row4_avx2(uint8_t *q, const struct seg_frame *f, int u,
                                                          int va)
{
    const double vl = f->v0 + (u + 0.5 - f->u0) * f->m;
    const __m256d k0 = _mm256_setr_pd(0.0, 1.0, 2.0, 3.0);
    const __m128 off = _mm256_cvtpd_ps(
        _mm256_sub_pd(_mm256_add_pd(_mm256_set1_pd(va + 0.5), k0), _mm256_set1_pd(vl)));
    const __m128 absoff = _mm_andnot_ps(_mm_set1_ps(-0.0f), off);
    const __m128 cov = _mm_sub_ps(_mm_set1_ps(f->fr), _mm_mul_ps(absoff, _mm_set1_ps(f->fw)));
    const __m256i a = alpha8_avx2(_mm256_castps128_ps256(cov));
    const __m128i a16 = _mm_packus_epi32(_mm256_castsi256_si128(a), _mm_setzero_si128());
    blend4_avx2(q, _mm_packus_epi16(a16, _mm_setzero_si128()), _mm_set1_epi32((int)f->word));
}

/* x-major tile: columns ut .. ut + 7 (those past uhi masked) on row v, AVX2 */
__attribute__((target("avx2"))) static void seg_tile_row_avx2(uint8_t *q, const struct seg_frame *f, int ut,
                                                              int v)
{
    const __m256d k0 = _mm256_setr_pd(0.0, 1.0, 2.0, 3.0), k1 = _mm256_setr_pd(4.0, 5.0, 6.0, 7.0);
    const __m256d ub = _mm256_set1_pd(ut + 0.5), vu0 = _mm256_set1_pd(f->u0);
    const __m256d vv0 = _mm256_set1_pd(f->v0), vm = _mm256_set1_pd(f->m), vc = _mm256_set1_pd(v + 0.5);
    /* vl = v0 + ((u + 0.5) - u0) m, then (v + 0.5) - vl, as seg_cov */
    const __m256d l0 = _mm256_add_pd(vv0, _mm256_mul_pd(_mm256_sub_pd(_mm256_add_pd(ub, k0), vu0), vm));
    const __m256d l1 = _mm256_add_pd(vv0, _mm256_mul_pd(_mm256_sub_pd(_mm256_add_pd(ub, k1), vu0), vm));
    const __m256 off = _mm256_set_m128(_mm256_cvtpd_ps(_mm256_sub_pd(vc, l1)),
                                       _mm256_cvtpd_ps(_mm256_sub_pd(vc, l0)));
    const __m256 absoff = _mm256_andnot_ps(_mm256_set1_ps(-0.0f), off);
    const __m256 cov = _mm256_sub_ps(_mm256_set1_ps(f->fr), _mm256_mul_ps(absoff, _mm256_set1_ps(f->fw)));
    const __m256i lanes = _mm256_cmpgt_epi32(_mm256_set1_epi32(f->uhi - ut + 1),
                                             _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
    blend8_avx2(q, _mm256_and_si256(alpha8_avx2(cov), lanes), _mm256_set1_epi32((int)f->word));
}
/* x-major tile of four columns ut .. ut + 3 on row v */
__attribute__((target("avx2"))) static void seg_tile4_row_avx2(uint8_t *q, const struct seg_frame *f, int ut,
                                                               int v)
{
    const __m256d k0 = _mm256_setr_pd(0.0, 1.0, 2.0, 3.0);
    const __m256d l0 = _mm256_add_pd(
        _mm256_set1_pd(f->v0),
        _mm256_mul_pd(_mm256_sub_pd(_mm256_add_pd(_mm256_set1_pd(ut + 0.5), k0), _mm256_set1_pd(f->u0)),
                      _mm256_set1_pd(f->m)));
    const __m128 off = _mm256_cvtpd_ps(_mm256_sub_pd(_mm256_set1_pd(v + 0.5), l0));
    const __m128 absoff = _mm_andnot_ps(_mm_set1_ps(-0.0f), off);
    const __m128 cov = _mm_sub_ps(_mm_set1_ps(f->fr), _mm_mul_ps(absoff, _mm_set1_ps(f->fw)));
    __m256i a = alpha8_avx2(_mm256_castps128_ps256(cov));
    a = _mm256_and_si256(
        a, _mm256_cmpgt_epi32(_mm256_set1_epi32(f->uhi - ut + 1), _mm256_setr_epi32(0, 1, 2, 3, 8, 8, 8, 8)));
    const __m128i a16 = _mm_packus_epi32(_mm256_castsi256_si128(a), _mm_setzero_si128());
    blend4_avx2(q, _mm_packus_epi16(a16, _mm_setzero_si128()), _mm_set1_epi32((int)f->word));
}

/* The AVX2 loops of draw_segment (so that the windows inline into them):
 * y-major rows u0..u1, x-major tiles of tw columns over rows r0..r1. */
__attribute__((target("avx2"))) static void seg_ymajor_avx2(uint8_t *rgba, int S, const struct seg_frame *f,
                                                            int u0, int u1)
{
    for (int u = u0; u <= u1; u++) {
        const double vl = f->v0 + (u + 0.5 - f->u0) * f->m;
        int va = taxis_ifloor(vl - f->hs - 0.5) + 1, vb = taxis_ifloor(vl + f->hs - 0.5);
        uint8_t *row = rgba + (size_t)u * S * 4;
        if (va >= 0 && va + 4 <= S && vb - va < 4) seg_row4_avx2(row + (size_t)va * 4, f, u, va);
        else if (va >= 0 && va + 8 <= S && vb - va < 8) seg_row_avx2(row + (size_t)va * 4, f, u, va);
        else taxis_seg_row_plain(rgba, S, f, u);
    }
}

/* 'over' of four runs of four pixels (16 bytes at each of q[0..3], any
 * rows) with the sixteen alphas al and colour words `words`, AVX-512. */
__attribute__((target("avx512f,avx512bw"))) static inline void over16_runs4_avx512(uint8_t *const q[4],
                                                                                   __m512i al, __m512i words)
{
    __m512i dst = _mm512_castsi128_si512(_mm_loadu_si128((const __m128i *)q[0]));
    dst = _mm512_inserti32x4(dst, _mm_loadu_si128((const __m128i *)q[1]), 1);
    dst = _mm512_inserti32x4(dst, _mm_loadu_si128((const __m128i *)q[2]), 2);
    dst = _mm512_inserti32x4(dst, _mm_loadu_si128((const __m128i *)q[3]), 3);
    const __m512i o = over16_avx512(dst, al, words);
    _mm_storeu_si128((__m128i *)q[0], _mm512_castsi512_si128(o));
    _mm_storeu_si128((__m128i *)q[1], _mm512_extracti32x4_epi32(o, 1));
    _mm_storeu_si128((__m128i *)q[2], _mm512_extracti32x4_epi32(o, 2));
    _mm_storeu_si128((__m128i *)q[3], _mm512_extracti32x4_epi32(o, 3));
}

/* seg_ymajor_avx2's rows four at a time, AVX-512 (F, BW): where the four
 * rows' runs each fit in four pixels inside the layer, their sixteen
 * pixels are one vector (offsets in double as seg_row4_avx2 computes them,
 * coverage in float, 'over' in 16-bit lanes: the same operations, so the
 * same bytes); other rows go the AVX2 way. */
__attribute__((target("avx512f,avx512bw"))) static void seg_ymajor_avx512(uint8_t *rgba, int S,
                                                                          const struct seg_frame *f)
{
    const __m256d half = _mm256_set1_pd(0.5), vu0 = _mm256_set1_pd(f->u0);
    const __m256d vv0 = _mm256_set1_pd(f->v0), vm = _mm256_set1_pd(f->m), vhs = _mm256_set1_pd(f->hs);
    const __m512d p4 = _mm512_setr_pd(0.0, 1.0, 2.0, 3.0, 0.0, 1.0, 2.0, 3.0);
    const __m512i lo_rows = _mm512_setr_epi64(0, 0, 0, 0, 1, 1, 1, 1);
    const __m512i hi_rows = _mm512_setr_epi64(2, 2, 2, 2, 3, 3, 3, 3);
    const __m512 fr = _mm512_set1_ps(f->fr), fw = _mm512_set1_ps(f->fw);
    const __m512i words = _mm512_set1_epi32((int)f->word);
    int u = f->ulo;
    for (; u + 3 <= f->uhi; u += 4) {
        /* vl = v0 + ((u + 0.5) - u0) m and the runs [va, vb], four rows */
        const __m256d uc = _mm256_add_pd(
            _mm256_cvtepi32_pd(_mm_add_epi32(_mm_set1_epi32(u), _mm_setr_epi32(0, 1, 2, 3))), half);
        const __m256d vl = _mm256_add_pd(vv0, _mm256_mul_pd(_mm256_sub_pd(uc, vu0), vm));
        const __m128i va = _mm_add_epi32(
            _mm256_cvttpd_epi32(_mm256_floor_pd(_mm256_sub_pd(_mm256_sub_pd(vl, vhs), half))),
            _mm_set1_epi32(1));
        const __m128i vb = _mm256_cvttpd_epi32(_mm256_floor_pd(_mm256_sub_pd(_mm256_add_pd(vl, vhs), half)));
        int a[4], b[4];
        _mm_storeu_si128((__m128i *)a, va);
        _mm_storeu_si128((__m128i *)b, vb);
        int ok = 1;
        for (int k = 0; k < 4; k++) ok &= (a[k] >= 0) & (a[k] + 4 <= S) & (b[k] - a[k] < 4);
        if (!ok) {
            seg_ymajor_avx2(rgba, S, f, u, u + 3); /* these four rows the AVX2 way */
            continue;
        }
        /* offsets (va + 0.5) + p - vl in double, rows 0-1 then 2-3 */
        const __m512d base = _mm512_castpd256_pd512(_mm256_add_pd(_mm256_cvtepi32_pd(va), half));
        const __m512d vl8 = _mm512_castpd256_pd512(vl);
        const __m512d o0 = _mm512_sub_pd(_mm512_add_pd(_mm512_permutexvar_pd(lo_rows, base), p4),
                                         _mm512_permutexvar_pd(lo_rows, vl8));
        const __m512d o1 = _mm512_sub_pd(_mm512_add_pd(_mm512_permutexvar_pd(hi_rows, base), p4),
                                         _mm512_permutexvar_pd(hi_rows, vl8));
        const __m512 off = _mm512_castpd_ps(
            _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_castps_pd(_mm512_cvtpd_ps(o0))),
                               _mm256_castps_pd(_mm512_cvtpd_ps(o1)), 1));
        const __m512 absoff = _mm512_castsi512_ps(
            _mm512_and_si512(_mm512_castps_si512(off), _mm512_set1_epi32(0x7fffffff)));
        const __m512 cov = _mm512_sub_ps(fr, _mm512_mul_ps(absoff, fw));
        const __m512i al = alpha16_avx512(cov);
        uint8_t *q[4];
        for (int k = 0; k < 4; k++) q[k] = rgba + ((size_t)(u + k) * S + (size_t)a[k]) * 4;
        over16_runs4_avx512(q, al, words);
    }
    seg_ymajor_avx2(rgba, S, f, u, f->uhi);
}

__attribute__((target("avx2"))) static void seg_xmajor_avx2(uint8_t *rgba, int S, const struct seg_frame *f,
                                                            int tw, int r0, int r1)
{
    for (int ut = f->ulo; ut <= f->uhi; ut += tw) {
        int ue, va, vb;
        tile_span(f, ut, tw, r0, r1, &ue, &va, &vb);
        if (ut + tw <= S) {
            uint8_t *q = rgba + ((size_t)va * S + (size_t)ut) * 4;
            if (tw == 4)
                for (int v = va; v <= vb; v++, q += (size_t)S * 4) seg_tile4_row_avx2(q, f, ut, v);
            else
                for (int v = va; v <= vb; v++, q += (size_t)S * 4) seg_tile_row_avx2(q, f, ut, v);
            continue;
        }
        taxis_seg_tile_plain(rgba, S, f, ut, ue, va, vb);
    }
}

/* seg_xmajor_avx2 with AVX-512 (F, BW): a tile's rows two at a time (tiles
 * of eight columns) or four (tiles of four) as one vector of sixteen
 * pixels, with seg_tile_row_avx2's expressions (the centre line's height
 * at each column once a tile); a last odd row goes the AVX2 way. */
__attribute__((target("avx512f,avx512bw"))) static void
seg_xmajor_avx512(uint8_t *rgba, int S, const struct seg_frame *f, int tw, int r0, int r1)
{
    const __m512 fr = _mm512_set1_ps(f->fr), fw = _mm512_set1_ps(f->fw);
    const __m512i absmask = _mm512_set1_epi32(0x7fffffff);
    const __m512i words = _mm512_set1_epi32((int)f->word);
    const size_t stride = (size_t)S * 4;
    for (int ut = f->ulo; ut <= f->uhi; ut += tw) {
        int ue, va, vb;
        tile_span(f, ut, tw, r0, r1, &ue, &va, &vb);
        if (ut + tw > S) {
            taxis_seg_tile_plain(rgba, S, f, ut, ue, va, vb);
            continue;
        }
        /* the centre line's height l at the tile's columns, each column
         * twice over (eight lanes: columns 0-7, or 0-3 twice) */
        const __m512d k = tw == 8 ? _mm512_setr_pd(0, 1, 2, 3, 4, 5, 6, 7)
                                  : _mm512_setr_pd(0, 1, 2, 3, 0, 1, 2, 3);
        const __m512d l = _mm512_add_pd(
            _mm512_set1_pd(f->v0),
            _mm512_mul_pd(_mm512_sub_pd(_mm512_add_pd(_mm512_set1_pd(ut + 0.5), k), _mm512_set1_pd(f->u0)),
                          _mm512_set1_pd(f->m)));
        const int live = f->uhi - ut + 1; /* columns ut .. uhi are the segment's */
        const __m512i col = tw == 8 ? _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 0, 1, 2, 3, 4, 5, 6, 7)
                                    : _mm512_setr_epi32(0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3);
        const __mmask16 cols = _mm512_cmpgt_epi32_mask(_mm512_set1_epi32(live), col);
        const int step = tw == 8 ? 2 : 4;
        uint8_t *q = rgba + ((size_t)va * S + (size_t)ut) * 4;
        int v = va;
        for (; v + step - 1 <= vb; v += step, q += (size_t)step * stride) {
            /* (v + 0.5) - l per row, in double, then float */
            __m512d c0, c1;
            if (tw == 8) {
                c0 = _mm512_set1_pd(v + 0.5);
                c1 = _mm512_set1_pd((v + 1) + 0.5);
            } else {
                c0 = _mm512_setr_pd(v + 0.5, v + 0.5, v + 0.5, v + 0.5, (v + 1) + 0.5, (v + 1) + 0.5,
                                    (v + 1) + 0.5, (v + 1) + 0.5);
                c1 = _mm512_setr_pd((v + 2) + 0.5, (v + 2) + 0.5, (v + 2) + 0.5, (v + 2) + 0.5, (v + 3) + 0.5,
                                    (v + 3) + 0.5, (v + 3) + 0.5, (v + 3) + 0.5);
            }
            const __m512 off = _mm512_castpd_ps(_mm512_insertf64x4(
                _mm512_castpd256_pd512(_mm256_castps_pd(_mm512_cvtpd_ps(_mm512_sub_pd(c0, l)))),
                _mm256_castps_pd(_mm512_cvtpd_ps(_mm512_sub_pd(c1, l))), 1));
            const __m512 absoff = _mm512_castsi512_ps(_mm512_and_si512(_mm512_castps_si512(off), absmask));
            const __m512 cov = _mm512_sub_ps(fr, _mm512_mul_ps(absoff, fw));
            const __m512i al = _mm512_maskz_mov_epi32(cols, alpha16_avx512(cov));
            __m512i dst;
            if (tw == 8) {
                dst = _mm512_inserti64x4(_mm512_castsi256_si512(_mm256_loadu_si256((const __m256i *)q)),
                                         _mm256_loadu_si256((const __m256i *)(q + stride)), 1);
                const __m512i o = over16_avx512(dst, al, words);
                _mm256_storeu_si256((__m256i *)q, _mm512_castsi512_si256(o));
                _mm256_storeu_si256((__m256i *)(q + stride), _mm512_extracti64x4_epi64(o, 1));
            } else {
                uint8_t *const rows[4] = { q, q + stride, q + 2 * stride, q + 3 * stride };
                over16_runs4_avx512(rows, al, words);
            }
        }
        for (; v <= vb; v++, q += stride) {
            if (tw == 4) seg_tile4_row_avx2(q, f, ut, v);
            else seg_tile_row_avx2(q, f, ut, v);
        }
    }
}

/* A small disc (reach + 1 pixel within win / 2 of its centre; win 8 or 16)
 * over the layer rows [r0, r1], AVX2: each row is one window of win pixels
 * from column i0, whose coverage and rim factor (disc_run's expressions, eight
 * float lanes) and 'over' (blend's formula, four pixels in sixteen 16-bit
 * lanes) are computed with no branch. A pixel of the window outside the
 * disc gets alpha 0, which leaves it as it is to the bit, and coverage >= 1
 * alpha 255, which gives the colour itself as the plain store does; so
 * the bytes are disc_run's. */

__attribute__((target("avx2"))) static void draw_disc_win(uint8_t *rgba, int S, const struct taxis_disc *d,
                                                          float rad, int i0, int win, int r0, int r1)
{
    const float outer = rad + 0.5f, inner = rad - 1.6f, rimf = rad >= 3.0f && !d->flat ? 1.0f : 0.0f;
    const __m256 vout = _mm256_set1_ps(outer), vin = _mm256_set1_ps(inner), one = _mm256_set1_ps(1.0f);
    const __m256 zero = _mm256_setzero_ps(), half = _mm256_set1_ps(0.5f), vcx = _mm256_set1_ps(d->x);
    const __m256 krim = _mm256_set1_ps(0.65f), vrim = _mm256_set1_ps(rimf);
    const __m256 b0 = _mm256_set1_ps((float)d->rgb[0]), b1 = _mm256_set1_ps((float)d->rgb[1]);
    const __m256 b2 = _mm256_set1_ps((float)d->rgb[2]);
    for (int j = r0; j <= r1; j++) {
        const float dy = (float)j + 0.5f - d->y, dy2 = dy * dy;
        uint8_t *q = rgba + ((size_t)j * S + (size_t)i0) * 4;
        for (int h = 0; h < win; h += 8) {
            const __m256 col = _mm256_cvtepi32_ps(
                _mm256_add_epi32(_mm256_set1_epi32(i0 + h), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7)));
            const __m256 dx = _mm256_sub_ps(_mm256_add_ps(col, half), vcx);
            const __m256 dist = _mm256_sqrt_ps(_mm256_add_ps(_mm256_mul_ps(dx, dx), _mm256_set1_ps(dy2)));
            __m256 v = _mm256_min_ps(_mm256_sub_ps(vout, dist), one);
            __m256 t = _mm256_sub_ps(dist, vin);
            t = _mm256_min_ps(_mm256_max_ps(t, zero), one);
            const __m256 fk = _mm256_sub_ps(one, _mm256_mul_ps(krim, _mm256_mul_ps(t, vrim)));
            const __m256i r = _mm256_cvttps_epi32(_mm256_add_ps(_mm256_mul_ps(b0, fk), half));
            const __m256i g = _mm256_cvttps_epi32(_mm256_add_ps(_mm256_mul_ps(b1, fk), half));
            const __m256i b = _mm256_cvttps_epi32(_mm256_add_ps(_mm256_mul_ps(b2, fk), half));
            /* eight pixels' colour words (alpha byte 255) */
            const __m256i rgba8 = _mm256_or_si256(
                _mm256_or_si256(r, _mm256_slli_epi32(g, 8)),
                _mm256_or_si256(_mm256_slli_epi32(b, 16), _mm256_set1_epi32((int)0xff000000u)));
            blend8_avx2(q + (size_t)h * 4, alpha8_avx2(v), rgba8);
        }
    }
}

/* draw_disc_win with win 16 in AVX-512 (F and BW): a row's sixteen pixels
 * are one vector of float lanes (the same IEEE operations, so the same
 * values) and two of 16-bit lanes for 'over' (blend4's integer steps), and
 * 32 registers hold every constant: the AVX2 version spills, and its disc
 * raster was bound by the arithmetic. The same bytes. */
__attribute__((target("avx512f,avx512bw"))) static void
draw_disc_win16_avx512(uint8_t *rgba, int S, const struct taxis_disc *d, float rad, int i0, int r0, int r1)
{
    const float outer = rad + 0.5f, inner = rad - 1.6f, rimf = rad >= 3.0f && !d->flat ? 1.0f : 0.0f;
    const __m512 vout = _mm512_set1_ps(outer), vin = _mm512_set1_ps(inner), one = _mm512_set1_ps(1.0f);
    const __m512 zero = _mm512_setzero_ps(), half = _mm512_set1_ps(0.5f);
    const __m512 krim = _mm512_set1_ps(0.65f), vrim = _mm512_set1_ps(rimf);
    const __m512 b0 = _mm512_set1_ps((float)d->rgb[0]), b1 = _mm512_set1_ps((float)d->rgb[1]);
    const __m512 b2 = _mm512_set1_ps((float)d->rgb[2]);
    const __m512i opaque = _mm512_set1_epi32((int)0xff000000u);
    const __m512 col = _mm512_cvtepi32_ps(_mm512_add_epi32(
        _mm512_set1_epi32(i0), _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15)));
    const __m512 dx = _mm512_sub_ps(_mm512_add_ps(col, half), _mm512_set1_ps(d->x));
    const __m512 dx2 = _mm512_mul_ps(dx, dx);
    for (int j = r0; j <= r1; j++) {
        const float dy = (float)j + 0.5f - d->y, dy2 = dy * dy;
        uint8_t *q = rgba + ((size_t)j * S + (size_t)i0) * 4;
        const __m512 dist = _mm512_sqrt_ps(_mm512_add_ps(dx2, _mm512_set1_ps(dy2)));
        const __m512 v = _mm512_min_ps(_mm512_sub_ps(vout, dist), one);
        __m512 t = _mm512_sub_ps(dist, vin);
        t = _mm512_min_ps(_mm512_max_ps(t, zero), one);
        const __m512 fk = _mm512_sub_ps(one, _mm512_mul_ps(krim, _mm512_mul_ps(t, vrim)));
        const __m512i r = _mm512_cvttps_epi32(_mm512_add_ps(_mm512_mul_ps(b0, fk), half));
        const __m512i g = _mm512_cvttps_epi32(_mm512_add_ps(_mm512_mul_ps(b1, fk), half));
        const __m512i b = _mm512_cvttps_epi32(_mm512_add_ps(_mm512_mul_ps(b2, fk), half));
        const __m512i word = _mm512_or_si512(_mm512_or_si512(r, _mm512_slli_epi32(g, 8)),
                                             _mm512_or_si512(_mm512_slli_epi32(b, 16), opaque));
        const __m512i qv = _mm512_loadu_si512((const void *)q);
        _mm512_storeu_si512((void *)q, over16_avx512(qv, alpha16_avx512(v), word));
    }
}

/* The table entries: the y-major rows from the frame's range; the disc
 * windows of 16 in AVX-512 where that table is chosen. */
__attribute__((target("avx2"))) static void seg_ymajor_rows_avx2(uint8_t *rgba, int S,
                                                                 const struct seg_frame *f)
{
    seg_ymajor_avx2(rgba, S, f, f->ulo, f->uhi);
}

__attribute__((target("avx512f,avx512bw"))) static void disc_window_avx512(uint8_t *rgba, int S,
                                                                           const struct taxis_disc *d,
                                                                           float rad, int i0, int win, int r0,
                                                                           int r1)
{
    if (win == 16) draw_disc_win16_avx512(rgba, S, d, rad, i0, r0, r1);
    else draw_disc_win(rgba, S, d, rad, i0, win, r0, r1);
}

/* disc_run (linkraster.c) built for AVX2 */
void taxis_disc_run_avx2(uint8_t *row, const float base[3], float rad, int rim, float cx, float dy, int i0,
                         int i1);

const struct taxis_raster_loops taxis_raster_loops_avx2 = { seg_ymajor_rows_avx2, seg_xmajor_avx2,
                                                            draw_disc_win, taxis_disc_run_avx2 };
const struct taxis_raster_loops taxis_raster_loops_avx512 = { seg_ymajor_avx512, seg_xmajor_avx512,
                                                              disc_window_avx512, taxis_disc_run_avx2 };
#endif
