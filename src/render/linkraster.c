/* linkraster: see linkraster.h. */
#include "linkraster.h"
#include "core/util.h"

#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

enum { BAND = 16 };                 /* rows a band: one task of the parallel loop */

struct taxis_link_raster {
    struct taxis_row_bands bands;       /* the items of each band */
    int *span; size_t span_cap;         /* per item: first and last row */
};

struct taxis_link_raster *taxis_link_raster_create(void)
{
    return calloc(1, sizeof(struct taxis_link_raster));
}

void taxis_link_raster_free(struct taxis_link_raster *lr)
{
    if (!lr) return;
    taxis_row_bands_free(&lr->bands);
    free(lr->span);
    free(lr);
}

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

#if defined(__x86_64__) && defined(__GNUC__)
/* 'over' of four pixels at q (RGBA8, premultiplied): pixel k gets colour
 * word k of col4 (straight RGB, alpha byte 255) at the 8-bit alpha in byte
 * k of a4, blend()'s formula in sixteen 16-bit lanes. Alpha 0 leaves a
 * pixel's bits as they are, alpha 255 gives the colour itself. */
__attribute__((target("avx2")))
static inline void blend4_avx2(uint8_t *q, __m128i a4, __m128i col4)
{
    const __m128i spread = _mm_setr_epi8(0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3);
    const __m256i av = _mm256_cvtepu8_epi16(_mm_shuffle_epi8(a4, spread));
    const __m256i cv = _mm256_cvtepu8_epi16(col4);
    const __m256i qv = _mm256_cvtepu8_epi16(_mm_loadu_si128((const __m128i *)q));
    __m256i x = _mm256_add_epi16(_mm256_mullo_epi16(cv, av),
                                 _mm256_mullo_epi16(qv, _mm256_sub_epi16(_mm256_set1_epi16(255), av)));
    x = _mm256_add_epi16(x, _mm256_set1_epi16(128));
    x = _mm256_srli_epi16(_mm256_add_epi16(x, _mm256_srli_epi16(x, 8)), 8);
    _mm_storeu_si128((__m128i *)q, _mm_packus_epi16(_mm256_castsi256_si128(x), _mm256_extracti128_si256(x, 1)));
}

/* the same for eight pixels: alphas and colour words in 32-bit lanes */
__attribute__((target("avx2")))
static inline void blend8_avx2(uint8_t *q, __m256i a, __m256i col)
{
    /* the eight alphas as bytes: 32 -> 16 -> 8 bits (values <= 255) */
    const __m128i a16 = _mm_packus_epi32(_mm256_castsi256_si128(a), _mm256_extracti128_si256(a, 1));
    const __m128i a8 = _mm_packus_epi16(a16, _mm_setzero_si128());
    blend4_avx2(q, a8, _mm256_castsi256_si128(col));
    blend4_avx2(q + 16, _mm_srli_si128(a8, 4), _mm256_extracti128_si256(col, 1));
}

/* blend()'s 8-bit alpha of coverage cov, eight lanes: 0 for cov <= 0, 255
 * for cov >= 1, else cov 255 + 1/2 truncated. */
__attribute__((target("avx2")))
static inline __m256i alpha8_avx2(__m256 cov)
{
    const __m256 one = _mm256_set1_ps(1.0f);
    __m256i a = _mm256_cvttps_epi32(_mm256_add_ps(_mm256_mul_ps(cov, _mm256_set1_ps(255.0f)),
                                                  _mm256_set1_ps(0.5f)));
    a = _mm256_blendv_epi8(a, _mm256_set1_epi32(255), _mm256_castps_si256(_mm256_cmp_ps(cov, one, _CMP_GE_OQ)));
    return _mm256_andnot_si256(_mm256_castps_si256(_mm256_cmp_ps(cov, _mm256_setzero_ps(), _CMP_LE_OQ)), a);
}

/* 'over' of sixteen pixels dst (64 bytes, from any rows) with alphas al
 * and colour words `words` (32-bit lanes), blend4's integer steps in
 * 16-bit lanes; returns the sixteen pixels. */
__attribute__((target("avx512f,avx512bw")))
static inline __m512i over16_avx512(__m512i dst, __m512i al, __m512i words)
{
    const __m512i spread = _mm512_set_epi8(12, 12, 12, 12, 8, 8, 8, 8, 4, 4, 4, 4, 0, 0, 0, 0,
                                           12, 12, 12, 12, 8, 8, 8, 8, 4, 4, 4, 4, 0, 0, 0, 0,
                                           12, 12, 12, 12, 8, 8, 8, 8, 4, 4, 4, 4, 0, 0, 0, 0,
                                           12, 12, 12, 12, 8, 8, 8, 8, 4, 4, 4, 4, 0, 0, 0, 0);
    const __m512i c255 = _mm512_set1_epi16(255), c128 = _mm512_set1_epi16(128);
    const __m512i a4 = _mm512_shuffle_epi8(al, spread);
    __m256i out[2];
    for (int h = 0; h < 2; h++) {
        const __m512i av = _mm512_cvtepu8_epi16(h ? _mm512_extracti64x4_epi64(a4, 1) : _mm512_castsi512_si256(a4));
        const __m512i cv = _mm512_cvtepu8_epi16(h ? _mm512_extracti64x4_epi64(words, 1) : _mm512_castsi512_si256(words));
        const __m512i dv = _mm512_cvtepu8_epi16(h ? _mm512_extracti64x4_epi64(dst, 1) : _mm512_castsi512_si256(dst));
        __m512i x = _mm512_add_epi16(_mm512_mullo_epi16(cv, av), _mm512_mullo_epi16(dv, _mm512_sub_epi16(c255, av)));
        x = _mm512_add_epi16(x, c128);
        x = _mm512_srli_epi16(_mm512_add_epi16(x, _mm512_srli_epi16(x, 8)), 8);
        out[h] = _mm512_cvtepi16_epi8(x);
    }
    return _mm512_inserti64x4(_mm512_castsi256_si512(out[0]), out[1], 1);
}

/* alpha8_avx2's steps on sixteen lanes of coverage */
__attribute__((target("avx512f,avx512bw")))
static inline __m512i alpha16_avx512(__m512 cov)
{
    __m512i a = _mm512_cvttps_epi32(_mm512_add_ps(_mm512_mul_ps(cov, _mm512_set1_ps(255.0f)), _mm512_set1_ps(0.5f)));
    a = _mm512_mask_mov_epi32(a, _mm512_cmp_ps_mask(cov, _mm512_set1_ps(1.0f), _CMP_GE_OQ), _mm512_set1_epi32(255));
    return _mm512_maskz_mov_epi32(_mm512_cmp_ps_mask(cov, _mm512_setzero_ps(), _CMP_GT_OQ), a);
}

#endif

int taxis_raster_avx2(void)
{
#if defined(__x86_64__) && defined(__GNUC__)
    static int v = -1;
    if (v < 0) {
        __builtin_cpu_init();
        const char *e = getenv("TAXIS_PLAIN_RASTER");
        v = __builtin_cpu_supports("avx2") && !(e && *e == '1');
    }
    return v;
#else
    return 0;
#endif
}

/* 1 where the AVX-512 disc window runs: AVX-512 F and BW, and the AVX2
 * paths on (TAXIS_PLAIN_RASTER=1 turns both off; TAXIS_NO_AVX512=1 this
 * one). */
static int raster_avx512(void)
{
#if defined(__x86_64__) && defined(__GNUC__)
    static int v = -1;
    if (v < 0) {
        const char *e = getenv("TAXIS_NO_AVX512");
        v = taxis_raster_avx2() && __builtin_cpu_supports("avx512f") &&
            __builtin_cpu_supports("avx512bw") && !(e && *e == '1');
    }
    return v;
#else
    return 0;
#endif
}

/* A segment in the frame of its major axis u (x for an x-major segment,
 * y otherwise) and minor axis v. */
struct seg_frame {
    int ulo, uhi;                    /* the major pixels whose centres lie between the ends */
    double u0, v0, m, hs;            /* first end, minor per major pixel, minor half extent */
    float fr, fw;                    /* reach, across per minor pixel */
    uint32_t c[3], word;             /* colour; as an RGBA word, alpha 255 */
};

/* Pixel (u, v)'s coverage: reach - |offset across the centre line| w. */
static inline float seg_cov(const struct seg_frame *f, int u, int v)
{
    const double vl = f->v0 + (u + 0.5 - f->u0) * f->m;
    return f->fr - fabsf((float)((v + 0.5) - vl)) * f->fw;
}

/* y-major row u's pixels one by one: those of positive coverage, clipped
 * to the layer. */
static void row_plain(uint8_t *rgba, int S, const struct seg_frame *f, int u)
{
    const double vl = f->v0 + (u + 0.5 - f->u0) * f->m;
    int va = taxis_ifloor(vl - f->hs - 0.5) + 1, vb = taxis_ifloor(vl + f->hs - 0.5);
    uint8_t *row = rgba + (size_t)u * S * 4;
    if (va < 0) va = 0;
    if (vb > S - 1) vb = S - 1;
    for (int v = va; v <= vb; v++) blend(row + (size_t)v * 4, f->c, seg_cov(f, u, v));
}

/* An x-major tile of tw columns from ut: its last column *ue and the rows
 * [*va, *vb] (within [r0, r1]) its pixels of positive coverage can lie on. */
static inline void tile_span(const struct seg_frame *f, int ut, int tw, int r0, int r1, int *ue,
                             int *va, int *vb)
{
    *ue = ut + tw - 1 < f->uhi ? ut + tw - 1 : f->uhi;
    const double la = f->v0 + (ut + 0.5 - f->u0) * f->m, lb = f->v0 + (*ue + 0.5 - f->u0) * f->m;
    *va = taxis_ifloor((la < lb ? la : lb) - f->hs - 0.5) + 1;
    *vb = taxis_ifloor((la < lb ? lb : la) + f->hs - 0.5);
    if (*va < r0) *va = r0;
    if (*vb > r1) *vb = r1;
}

/* The tile's pixels one by one (the plain path, and a SIMD tile at the
 * layer's right edge). */
static void tile_plain(uint8_t *rgba, int S, const struct seg_frame *f, int ut, int ue, int va, int vb)
{
    for (int v = va; v <= vb; v++) {
        uint8_t *row = rgba + (size_t)v * S * 4;
        for (int u = ut; u <= ue; u++) blend(row + (size_t)u * 4, f->c, seg_cov(f, u, v));
    }
}

#if defined(__x86_64__) && defined(__GNUC__)
/* y-major row u: the eight pixels from column va, AVX2 */
__attribute__((target("avx2")))
static void seg_row_avx2(uint8_t *q, const struct seg_frame *f, int u, int va)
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
__attribute__((target("avx2")))
static void seg_row4_avx2(uint8_t *q, const struct seg_frame *f, int u, int va)
{
    const double vl = f->v0 + (u + 0.5 - f->u0) * f->m;
    const __m256d k0 = _mm256_setr_pd(0.0, 1.0, 2.0, 3.0);
    const __m128 off = _mm256_cvtpd_ps(_mm256_sub_pd(_mm256_add_pd(_mm256_set1_pd(va + 0.5), k0), _mm256_set1_pd(vl)));
    const __m128 absoff = _mm_andnot_ps(_mm_set1_ps(-0.0f), off);
    const __m128 cov = _mm_sub_ps(_mm_set1_ps(f->fr), _mm_mul_ps(absoff, _mm_set1_ps(f->fw)));
    const __m256i a = alpha8_avx2(_mm256_castps128_ps256(cov));
    const __m128i a16 = _mm_packus_epi32(_mm256_castsi256_si128(a), _mm_setzero_si128());
    blend4_avx2(q, _mm_packus_epi16(a16, _mm_setzero_si128()), _mm_set1_epi32((int)f->word));
}

/* x-major tile: columns ut .. ut + 7 (those past uhi masked) on row v, AVX2 */
__attribute__((target("avx2")))
static void seg_tile_row_avx2(uint8_t *q, const struct seg_frame *f, int ut, int v)
{
    const __m256d k0 = _mm256_setr_pd(0.0, 1.0, 2.0, 3.0), k1 = _mm256_setr_pd(4.0, 5.0, 6.0, 7.0);
    const __m256d ub = _mm256_set1_pd(ut + 0.5), vu0 = _mm256_set1_pd(f->u0);
    const __m256d vv0 = _mm256_set1_pd(f->v0), vm = _mm256_set1_pd(f->m), vc = _mm256_set1_pd(v + 0.5);
    /* vl = v0 + ((u + 0.5) - u0) m, then (v + 0.5) - vl, as seg_cov */
    const __m256d l0 = _mm256_add_pd(vv0, _mm256_mul_pd(_mm256_sub_pd(_mm256_add_pd(ub, k0), vu0), vm));
    const __m256d l1 = _mm256_add_pd(vv0, _mm256_mul_pd(_mm256_sub_pd(_mm256_add_pd(ub, k1), vu0), vm));
    const __m256 off = _mm256_set_m128(_mm256_cvtpd_ps(_mm256_sub_pd(vc, l1)), _mm256_cvtpd_ps(_mm256_sub_pd(vc, l0)));
    const __m256 absoff = _mm256_andnot_ps(_mm256_set1_ps(-0.0f), off);
    const __m256 cov = _mm256_sub_ps(_mm256_set1_ps(f->fr), _mm256_mul_ps(absoff, _mm256_set1_ps(f->fw)));
    const __m256i lanes = _mm256_cmpgt_epi32(_mm256_set1_epi32(f->uhi - ut + 1), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
    blend8_avx2(q, _mm256_and_si256(alpha8_avx2(cov), lanes), _mm256_set1_epi32((int)f->word));
}
/* x-major tile of four columns ut .. ut + 3 on row v */
__attribute__((target("avx2")))
static void seg_tile4_row_avx2(uint8_t *q, const struct seg_frame *f, int ut, int v)
{
    const __m256d k0 = _mm256_setr_pd(0.0, 1.0, 2.0, 3.0);
    const __m256d l0 = _mm256_add_pd(_mm256_set1_pd(f->v0),
                                     _mm256_mul_pd(_mm256_sub_pd(_mm256_add_pd(_mm256_set1_pd(ut + 0.5), k0),
                                                                 _mm256_set1_pd(f->u0)),
                                                   _mm256_set1_pd(f->m)));
    const __m128 off = _mm256_cvtpd_ps(_mm256_sub_pd(_mm256_set1_pd(v + 0.5), l0));
    const __m128 absoff = _mm_andnot_ps(_mm_set1_ps(-0.0f), off);
    const __m128 cov = _mm_sub_ps(_mm_set1_ps(f->fr), _mm_mul_ps(absoff, _mm_set1_ps(f->fw)));
    __m256i a = alpha8_avx2(_mm256_castps128_ps256(cov));
    a = _mm256_and_si256(a, _mm256_cmpgt_epi32(_mm256_set1_epi32(f->uhi - ut + 1), _mm256_setr_epi32(0, 1, 2, 3, 8, 8, 8, 8)));
    const __m128i a16 = _mm_packus_epi32(_mm256_castsi256_si128(a), _mm_setzero_si128());
    blend4_avx2(q, _mm_packus_epi16(a16, _mm_setzero_si128()), _mm_set1_epi32((int)f->word));
}

/* The AVX2 loops of draw_segment (so that the windows inline into them):
 * y-major rows u0..u1, x-major tiles of tw columns over rows r0..r1. */
__attribute__((target("avx2")))
static void seg_ymajor_avx2(uint8_t *rgba, int S, const struct seg_frame *f, int u0, int u1)
{
    for (int u = u0; u <= u1; u++) {
        const double vl = f->v0 + (u + 0.5 - f->u0) * f->m;
        int va = taxis_ifloor(vl - f->hs - 0.5) + 1, vb = taxis_ifloor(vl + f->hs - 0.5);
        uint8_t *row = rgba + (size_t)u * S * 4;
        if (va >= 0 && va + 4 <= S && vb - va < 4)
            seg_row4_avx2(row + (size_t)va * 4, f, u, va);
        else if (va >= 0 && va + 8 <= S && vb - va < 8)
            seg_row_avx2(row + (size_t)va * 4, f, u, va);
        else
            row_plain(rgba, S, f, u);
    }
}

/* 'over' of four runs of four pixels (16 bytes at each of q[0..3], any
 * rows) with the sixteen alphas al and colour words `words`, AVX-512. */
__attribute__((target("avx512f,avx512bw")))
static inline void over16_runs4_avx512(uint8_t *const q[4], __m512i al, __m512i words)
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
__attribute__((target("avx512f,avx512bw")))
static void seg_ymajor_avx512(uint8_t *rgba, int S, const struct seg_frame *f)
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
        const __m256d uc = _mm256_add_pd(_mm256_cvtepi32_pd(_mm_add_epi32(_mm_set1_epi32(u),
                                                                         _mm_setr_epi32(0, 1, 2, 3))), half);
        const __m256d vl = _mm256_add_pd(vv0, _mm256_mul_pd(_mm256_sub_pd(uc, vu0), vm));
        const __m128i va = _mm_add_epi32(_mm256_cvttpd_epi32(_mm256_floor_pd(_mm256_sub_pd(_mm256_sub_pd(vl, vhs), half))),
                                         _mm_set1_epi32(1));
        const __m128i vb = _mm256_cvttpd_epi32(_mm256_floor_pd(_mm256_sub_pd(_mm256_add_pd(vl, vhs), half)));
        int a[4], b[4];
        _mm_storeu_si128((__m128i *)a, va);
        _mm_storeu_si128((__m128i *)b, vb);
        int ok = 1;
        for (int k = 0; k < 4; k++) ok &= (a[k] >= 0) & (a[k] + 4 <= S) & (b[k] - a[k] < 4);
        if (!ok) {
            seg_ymajor_avx2(rgba, S, f, u, u + 3);   /* these four rows the AVX2 way */
            continue;
        }
        /* offsets (va + 0.5) + p - vl in double, rows 0-1 then 2-3 */
        const __m512d base = _mm512_castpd256_pd512(_mm256_add_pd(_mm256_cvtepi32_pd(va), half));
        const __m512d vl8 = _mm512_castpd256_pd512(vl);
        const __m512d o0 = _mm512_sub_pd(_mm512_add_pd(_mm512_permutexvar_pd(lo_rows, base), p4),
                                         _mm512_permutexvar_pd(lo_rows, vl8));
        const __m512d o1 = _mm512_sub_pd(_mm512_add_pd(_mm512_permutexvar_pd(hi_rows, base), p4),
                                         _mm512_permutexvar_pd(hi_rows, vl8));
        const __m512 off = _mm512_castpd_ps(_mm512_insertf64x4(
            _mm512_castpd256_pd512(_mm256_castps_pd(_mm512_cvtpd_ps(o0))), _mm256_castps_pd(_mm512_cvtpd_ps(o1)), 1));
        const __m512 absoff = _mm512_castsi512_ps(_mm512_and_si512(_mm512_castps_si512(off),
                                                                   _mm512_set1_epi32(0x7fffffff)));
        const __m512 cov = _mm512_sub_ps(fr, _mm512_mul_ps(absoff, fw));
        const __m512i al = alpha16_avx512(cov);
        uint8_t *q[4];
        for (int k = 0; k < 4; k++) q[k] = rgba + ((size_t)(u + k) * S + (size_t)a[k]) * 4;
        over16_runs4_avx512(q, al, words);
    }
    seg_ymajor_avx2(rgba, S, f, u, f->uhi);
}

__attribute__((target("avx2")))
static void seg_xmajor_avx2(uint8_t *rgba, int S, const struct seg_frame *f, int tw, int r0, int r1)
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
        tile_plain(rgba, S, f, ut, ue, va, vb);
    }
}

/* seg_xmajor_avx2 with AVX-512 (F, BW): a tile's rows two at a time (tiles
 * of eight columns) or four (tiles of four) as one vector of sixteen
 * pixels, with seg_tile_row_avx2's expressions (the centre line's height
 * at each column once a tile); a last odd row goes the AVX2 way. */
__attribute__((target("avx512f,avx512bw")))
static void seg_xmajor_avx512(uint8_t *rgba, int S, const struct seg_frame *f, int tw, int r0, int r1)
{
    const __m512 fr = _mm512_set1_ps(f->fr), fw = _mm512_set1_ps(f->fw);
    const __m512i absmask = _mm512_set1_epi32(0x7fffffff);
    const __m512i words = _mm512_set1_epi32((int)f->word);
    const size_t stride = (size_t)S * 4;
    for (int ut = f->ulo; ut <= f->uhi; ut += tw) {
        int ue, va, vb;
        tile_span(f, ut, tw, r0, r1, &ue, &va, &vb);
        if (ut + tw > S) {
            tile_plain(rgba, S, f, ut, ue, va, vb);
            continue;
        }
        /* the centre line's height l at the tile's columns, each column
         * twice over (eight lanes: columns 0-7, or 0-3 twice) */
        const __m512d k = tw == 8 ? _mm512_setr_pd(0, 1, 2, 3, 4, 5, 6, 7) : _mm512_setr_pd(0, 1, 2, 3, 0, 1, 2, 3);
        const __m512d l = _mm512_add_pd(_mm512_set1_pd(f->v0),
                                        _mm512_mul_pd(_mm512_sub_pd(_mm512_add_pd(_mm512_set1_pd(ut + 0.5), k),
                                                                    _mm512_set1_pd(f->u0)),
                                                      _mm512_set1_pd(f->m)));
        const int live = f->uhi - ut + 1;   /* columns ut .. uhi are the segment's */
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
                c1 = _mm512_setr_pd((v + 2) + 0.5, (v + 2) + 0.5, (v + 2) + 0.5, (v + 2) + 0.5,
                                    (v + 3) + 0.5, (v + 3) + 0.5, (v + 3) + 0.5, (v + 3) + 0.5);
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
#endif

/* Segment s over the layer rows [r0, r1], as GL rasterises a wide line: an
 * x-major segment lights, in each column whose centre lies between its
 * ends, the pixels of positive coverage (so its ends are vertical, as GL's
 * are); y-major the same with rows. Coverage (seg_cov): reach - distance to
 * the centre line measured across it. With AVX2 a y-major segment's row is
 * one window of 4 or 8 pixels, and an x-major segment is drawn in tiles of
 * 4 or 8 columns, each row of a tile one window; pixels of a window off the
 * segment get alpha 0, which leaves them as they are. The plain path
 * visits the same pixels one by one: the bytes are the same. */
static void draw_segment(uint8_t *rgba, int S, const struct taxis_seg *s, double reach, int r0, int r1)
{
    double x0 = s->x0, y0 = s->y0, x1 = s->x1, y1 = s->y1;
    double dx = x1 - x0, dy = y1 - y0, len = sqrt(dx * dx + dy * dy);
    if (!(len > 1e-9)) { dx = 1.0; dy = 0.0; len = 1.0; x1 = x0; y1 = y0; }
    struct seg_frame f;
    const int xmajor = fabs(dx) >= fabs(dy);
    double u0 = xmajor ? x0 : y0, u1 = xmajor ? x1 : y1, v0 = xmajor ? y0 : x0;
    double du = xmajor ? dx : dy, dv = xmajor ? dy : dx;
    if (u1 < u0) { double t = u0; u0 = u1; u1 = t; v0 = xmajor ? y1 : x1; du = -du; dv = -dv; }
    const double m = du != 0.0 ? dv / du : 0.0;   /* minor per major pixel */
    const double w = fabs(du) / len;              /* across per minor pixel */
    const double hs = reach / w;                  /* minor half extent */
    int ulo = taxis_ifloor(u0 - 0.5), uhi = taxis_ifloor(u1 - 0.5);   /* centres in [u0, u1] */
    ulo += ulo < u0 - 0.5;
    if (ulo < 0) ulo = 0;
    if (uhi > S - 1) uhi = S - 1;
    f.u0 = u0; f.v0 = v0; f.m = m; f.hs = hs;
    f.fr = (float)reach; f.fw = (float)w;
    for (int k = 0; k < 3; k++) f.c[k] = s->rgb[k];
    f.word = f.c[0] | f.c[1] << 8 | f.c[2] << 16 | 0xff000000u;
    const int simd = taxis_raster_avx2();
    if (!xmajor) {
        /* rows u, the pixels across them contiguous */
        if (ulo < r0) ulo = r0;
        if (uhi > r1) uhi = r1;
        f.ulo = ulo; f.uhi = uhi;
#if defined(__x86_64__) && defined(__GNUC__)
        if (simd) {
            if (raster_avx512()) seg_ymajor_avx512(rgba, S, &f);
            else seg_ymajor_avx2(rgba, S, &f, ulo, uhi);
            return;
        }
#endif
        for (int u = ulo; u <= uhi; u++) row_plain(rgba, S, &f, u);
        return;
    }
    /* x-major: the columns whose span can reach the band */
    if (m != 0.0) {
        double a = u0 + (r0 + 0.5 - hs - 1.0 - v0) / m, b = u0 + (r1 + 0.5 + hs + 1.0 - v0) / m;
        if (a > b) { double t = a; a = b; b = t; }
        if (a - 0.5 > ulo) ulo = taxis_ifloor(a - 0.5);
        if (b - 0.5 < uhi) uhi = taxis_ifloor(b - 0.5) + 1;
        if (ulo < 0) ulo = 0;
        if (uhi > S - 1) uhi = S - 1;
    } else if (v0 + hs < r0 - 1.0 || v0 - hs > r1 + 1.0) {
        return;
    }
    f.ulo = ulo; f.uhi = uhi;
    /* steep segments in tiles of four columns (fewer rows a tile) */
    const int tw = fabs(m) > 0.3 ? 4 : 8;
#if defined(__x86_64__) && defined(__GNUC__)
    if (simd) {
        if (raster_avx512()) seg_xmajor_avx512(rgba, S, &f, tw, r0, r1);
        else seg_xmajor_avx2(rgba, S, &f, tw, r0, r1);
        return;
    }
#endif
    for (int ut = ulo; ut <= uhi; ut += tw) {
        int ue, va, vb;
        tile_span(&f, ut, tw, r0, r1, &ue, &va, &vb);
        tile_plain(rgba, S, &f, ut, ue, va, vb);
    }
}

/* Items k0..k1 into their bands: items NULL, counts each band's entries in
 * at[band]; else writes them at items[at[band]++]. */
static void bin_stretch(const int *span, size_t k0, size_t k1, int band, size_t *at, unsigned *items)
{
    for (size_t k = k0; k < k1; k++) {
        const int j0 = span[2 * k], j1 = span[2 * k + 1];
        for (int c = j0 / band; j1 >= j0 && c <= j1 / band; c++) {
            if (items) items[at[c]] = (unsigned)k;
            at[c]++;
        }
    }
}

int taxis_row_bands_fill(struct taxis_row_bands *b, const int *span, size_t n, int band, int rows)
{
    const size_t nb = ((size_t)(rows > 0 ? rows : 0) + (size_t)band - 1) / (size_t)band;
    if (taxis_grow((void **)&b->start, &b->start_cap, nb + 1, sizeof *b->start) != 0)
        return -1;
    b->nb = nb;
    /* Each thread counts, then places, the items of its own stretch of
     * item numbers; band c's entries go thread by thread, so they stay in
     * item order whatever the thread count. */
    const int T = n >= 16384 ? omp_get_max_threads() : 1;
    if (taxis_grow((void **)&b->part, &b->part_cap, (size_t)T * (nb + 1), sizeof *b->part) != 0) return -1;
    size_t *part = b->part;
    memset(part, 0, (size_t)T * (nb + 1) * sizeof *part);
    /* stretch t: items [n t / T, n (t + 1) / T), whatever threads run */
    #pragma omp parallel num_threads(T) if (T > 1)
    for (int t = omp_get_thread_num(); t < T; t += omp_get_num_threads())
        bin_stretch(span, n * (size_t)t / (size_t)T, n * (size_t)(t + 1) / (size_t)T, band,
                    part + (size_t)t * (nb + 1), NULL);
    /* band starts, and each stretch's first place in every band */
    size_t total = 0;
    for (size_t c = 0; c < nb; c++) {
        b->start[c] = total;
        for (int t = 0; t < T; t++) {
            const size_t k = part[(size_t)t * (nb + 1) + c];
            part[(size_t)t * (nb + 1) + c] = total;
            total += k;
        }
    }
    b->start[nb] = total;
    if (taxis_grow((void **)&b->items, &b->items_cap, total ? total : 1, sizeof *b->items) != 0)
        return -1;
    #pragma omp parallel num_threads(T) if (T > 1)
    for (int t = omp_get_thread_num(); t < T; t += omp_get_num_threads())
        bin_stretch(span, n * (size_t)t / (size_t)T, n * (size_t)(t + 1) / (size_t)T, band,
                    part + (size_t)t * (nb + 1), b->items);
    return 0;
}

void taxis_row_bands_free(struct taxis_row_bands *b)
{
    free(b->start);
    free(b->items);
    free(b->part);
    b->start = NULL;
    b->items = NULL;
    b->part = NULL;
    b->start_cap = b->items_cap = b->part_cap = 0;
}

/* Item k's rows: those of the box [xmin, xmax] x [ymin, ymax] (layer
 * pixels) on the S x S layer, none when the box misses it or is not
 * finite; *lo, *hi widen to them. */
static void box_rows(int *span, size_t k, double xmin, double xmax, double ymin, double ymax, int S,
                     int *lo, int *hi)
{
    int j0 = 0, j1 = -1;
    if (isfinite(ymin) && isfinite(ymax) && isfinite(xmin) && isfinite(xmax) && ymax >= 0.0 &&
        ymin < S && xmax >= 0.0 && xmin < S) {
        j0 = ymin < 0.0 ? 0 : (int)ymin;
        j1 = ymax > S - 1 ? S - 1 : (int)ymax;
        if (j0 < *lo) *lo = j0;
        if (j1 > *hi) *hi = j1;
    }
    span[2 * k] = j0;
    span[2 * k + 1] = j1;
}

/* Pixels i0..i1 of one row of disc d (points.frag's coverage and rim):
 * the coverage and colour factor of up to 64 pixels at a time in a
 * branch-free loop (the compiler vectorises it: square roots included,
 * the same IEEE operations as pixel by pixel), then each pixel stored
 * (alpha 1 replaces it, as blend would) or blended. */
enum { DISC_RUN = 64 };

__attribute__((target_clones("avx2", "default")))
static void disc_run(uint8_t *row, const float base[3], float rad, int rim, float cx, float dy,
                     int i0, int i1)
{
    float cov[DISC_RUN], fk[DISC_RUN];
    const float dy2 = dy * dy, outer = rad + 0.5f, inner = rad - 1.6f, rimf = rim ? 1.0f : 0.0f;
    for (int s0 = i0; s0 <= i1; s0 += DISC_RUN) {
        const int m = i1 - s0 + 1 < DISC_RUN ? i1 - s0 + 1 : DISC_RUN;
        for (int c = 0; c < m; c++) {
            const float dx = (float)(s0 + c) + 0.5f - cx, dist = sqrtf(dx * dx + dy2);
            float v = outer - dist, t = dist - inner;
            v = v > 1.0f ? 1.0f : v;
            t = t < 0.0f ? 0.0f : t > 1.0f ? 1.0f : t;
            cov[c] = v;
            fk[c] = 1.0f - 0.65f * (t * rimf);          /* mix(c, 0.35 c, t) */
        }
        for (int c = 0; c < m; c++) {
            if (cov[c] <= 0.0f) continue;
            uint8_t *q = row + (size_t)(s0 + c) * 4;
            const uint32_t col[3] = { (uint32_t)(base[0] * fk[c] + 0.5f), (uint32_t)(base[1] * fk[c] + 0.5f),
                                      (uint32_t)(base[2] * fk[c] + 0.5f) };
            if (cov[c] >= 1.0f) {
                q[0] = (uint8_t)col[0];
                q[1] = (uint8_t)col[1];
                q[2] = (uint8_t)col[2];
                q[3] = 255;
            } else {
                blend(q, col, cov[c]);
            }
        }
    }
}

#if defined(__x86_64__) && defined(__GNUC__)
/* A small disc (reach + 1 pixel within win / 2 of its centre; win 8 or 16)
 * over the layer rows [r0, r1], AVX2: each row is one window of win pixels
 * from column i0, whose coverage and rim factor (disc_run's expressions, eight
 * float lanes) and 'over' (blend's formula, four pixels in sixteen 16-bit
 * lanes) are computed with no branch. A pixel of the window outside the
 * disc gets alpha 0, which leaves it as it is to the bit, and coverage >= 1
 * alpha 255, which gives the colour itself as the plain store does; so
 * the bytes are disc_run's. */
enum { DISC_WIN = 16 };

__attribute__((target("avx2")))
static void draw_disc_win(uint8_t *rgba, int S, const struct taxis_disc *d, float rad, int i0,
                          int win, int r0, int r1)
{
    const float outer = rad + 0.5f, inner = rad - 1.6f, rimf = rad >= 3.0f ? 1.0f : 0.0f;
    const __m256 vout = _mm256_set1_ps(outer), vin = _mm256_set1_ps(inner), one = _mm256_set1_ps(1.0f);
    const __m256 zero = _mm256_setzero_ps(), half = _mm256_set1_ps(0.5f), vcx = _mm256_set1_ps(d->x);
    const __m256 krim = _mm256_set1_ps(0.65f), vrim = _mm256_set1_ps(rimf);
    const __m256 b0 = _mm256_set1_ps((float)d->rgb[0]), b1 = _mm256_set1_ps((float)d->rgb[1]);
    const __m256 b2 = _mm256_set1_ps((float)d->rgb[2]);
    for (int j = r0; j <= r1; j++) {
        const float dy = (float)j + 0.5f - d->y, dy2 = dy * dy;
        uint8_t *q = rgba + ((size_t)j * S + (size_t)i0) * 4;
        for (int h = 0; h < win; h += 8) {
            const __m256 col = _mm256_cvtepi32_ps(_mm256_add_epi32(_mm256_set1_epi32(i0 + h),
                                                   _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7)));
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
__attribute__((target("avx512f,avx512bw")))
static void draw_disc_win16_avx512(uint8_t *rgba, int S, const struct taxis_disc *d, float rad,
                                   int i0, int r0, int r1)
{
    const float outer = rad + 0.5f, inner = rad - 1.6f, rimf = rad >= 3.0f ? 1.0f : 0.0f;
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
#endif

/* Disc d over the layer rows [r0, r1]: on each row the columns of its
 * chord (a pixel spare each side) as one run. */
static void draw_disc(uint8_t *rgba, int S, const struct taxis_disc *d, float rad, int r0, int r1)
{
    const double cx = d->x, cy = d->y, reach = (double)rad + 0.5;
    const int rim = rad >= 3.0f;
    const float base[3] = { d->rgb[0], d->rgb[1], d->rgb[2] };
#if defined(__x86_64__) && defined(__GNUC__)
    const int win = reach + 1.0 < 4.0 ? 8 : DISC_WIN;
    if (reach + 1.0 < 0.5 * win && taxis_raster_avx2()) {
        /* the window [i0, i0 + win) holds every pixel centre within reach
         * of cx, a pixel spare each side */
        const int i0 = taxis_ifloor(cx - 0.5 * win + 0.5);
        if (i0 >= 0 && i0 + win <= S) {
            if (win == 16 && raster_avx512())
                draw_disc_win16_avx512(rgba, S, d, rad, i0, r0, r1);
            else
                draw_disc_win(rgba, S, d, rad, i0, win, r0, r1);
            return;
        }
    }
#endif
    for (int j = r0; j <= r1; j++) {
        const double dy = j + 0.5 - cy, h2 = reach * reach - dy * dy;
        if (h2 <= 0.0) continue;
        const double h = sqrt(h2);
        int i0 = taxis_ifloor(cx - h - 0.5), i1 = taxis_ifloor(cx + h - 0.5) + 1;
        if (i0 < 0) i0 = 0;
        if (i1 > S - 1) i1 = S - 1;
        if (i1 >= i0)
            disc_run(rgba + (size_t)j * S * 4, base, rad, rim, d->x, (float)j + 0.5f - d->y, i0, i1);
    }
}

/* The binned items (segments seg with reach, or discs d with radius:
 * one of seg, d is NULL) drawn band by band on the threads, each band's
 * items in item order on the band's rows. */
static void draw_bands(const struct taxis_link_raster *lr, uint8_t *rgba, int S,
                       const struct taxis_seg *seg, const struct taxis_disc *d, double size)
{
    const struct taxis_row_bands *bd = &lr->bands;
    const float rad = (float)size;
    #pragma omp parallel for schedule(dynamic, 1) if (bd->start[bd->nb] >= 2048)
    for (size_t b = 0; b < bd->nb; b++) {
        int r0 = (int)b * BAND, r1 = r0 + BAND - 1 < S - 1 ? r0 + BAND - 1 : S - 1;
        for (size_t e = bd->start[b]; e < bd->start[b + 1]; e++) {
            unsigned k = bd->items[e];
            int j0 = lr->span[2 * k] > r0 ? lr->span[2 * k] : r0;
            int j1 = lr->span[2 * k + 1] < r1 ? lr->span[2 * k + 1] : r1;
            if (seg) draw_segment(rgba, S, &seg[k], size, j0, j1);
            else draw_disc(rgba, S, &d[k], rad, j0, j1);
        }
    }
}

int taxis_link_raster_discs(struct taxis_link_raster *lr, uint8_t *rgba, int S,
                            const struct taxis_disc *d, size_t n, double radius,
                            int *rows_lo, int *rows_hi)
{
    double reach = radius + 0.5;
    if (taxis_grow((void **)&lr->span, &lr->span_cap, 2 * (n ? n : 1), sizeof *lr->span) != 0)
        return -1;
    int lo = *rows_lo, hi = *rows_hi;
    for (size_t k = 0; k < n; k++)
        box_rows(lr->span, k, d[k].x - reach, d[k].x + reach, d[k].y - reach, d[k].y + reach, S, &lo, &hi);
    if (taxis_row_bands_fill(&lr->bands, lr->span, n, BAND, S) != 0) return -1;
    draw_bands(lr, rgba, S, NULL, d, radius);
    *rows_lo = lo;
    *rows_hi = hi;
    return 0;
}

int taxis_link_raster_draw(struct taxis_link_raster *lr, uint8_t *rgba, int S,
                           const struct taxis_seg *seg, size_t n, double width,
                           int *rows_lo, int *rows_hi)
{
    double reach = 0.5 * width + 0.5;
    if (taxis_grow((void **)&lr->span, &lr->span_cap, 2 * (n ? n : 1), sizeof *lr->span) != 0)
        return -1;
    int lo = S, hi = -1;
    /* a line reaches up to reach / w <= reach sqrt 2 across its major axis
     * (w = 1/sqrt 2 at 45 degrees) */
    const double ext = reach * 1.4142135623730951;
    for (size_t k = 0; k < n; k++) {
        const struct taxis_seg *s = &seg[k];
        box_rows(lr->span, k, fmin(s->x0, s->x1) - ext, fmax(s->x0, s->x1) + ext,
                 fmin(s->y0, s->y1) - ext, fmax(s->y0, s->y1) + ext, S, &lo, &hi);
    }
    if (taxis_row_bands_fill(&lr->bands, lr->span, n, BAND, S) != 0) return -1;
    memset(rgba, 0, (size_t)S * (size_t)S * 4);
    draw_bands(lr, rgba, S, seg, NULL, reach);
    *rows_lo = lo;
    *rows_hi = hi;
    return 0;
}
