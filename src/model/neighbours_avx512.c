/* neighbours_avx512: the zone search's loops for AVX-512 (neighbours_loops.h),
 * the same results as the plain ones in neighbours_zone.c: the same expressions
 * on the same values, eight lanes at a time, the kept ones compressed. */
#include "neighbours_loops.h"

#if TAXIS_X86
#include <immintrin.h>

__attribute__((target("avx512f"))) static size_t split_avx512(const double *v, size_t n, double p,
                                                              double *lo_max, double *hi_min)
{
    const __m512d vp = _mm512_set1_pd(p);
    __m512d lo = _mm512_setzero_pd(), hi = _mm512_set1_pd(INFINITY);
    size_t nl = 0;
    for (size_t i = 0; i < n; i += 8) {
        const size_t left = n - i;
        const __mmask8 in = left >= 8 ? (__mmask8)0xff : (__mmask8)((1u << left) - 1u);
        const __m512d x = _mm512_maskz_loadu_pd(in, v + i);
        const __mmask8 below = _mm512_mask_cmp_pd_mask(in, x, vp, _CMP_LT_OQ);
        lo = _mm512_mask_max_pd(lo, below, lo, x);
        hi = _mm512_mask_min_pd(hi, (__mmask8)(in & ~below), hi, x);
        nl += (size_t)__builtin_popcount((unsigned)below);
    }
    *lo_max = _mm512_reduce_max_pd(lo);
    *hi_min = _mm512_reduce_min_pd(hi);
    return nl;
}

/* Eight a vector, the kept lanes compressed and stored whole at the count
 * (in place: the count never passes the block being read, and RUN_OVERRUN
 * more fit). */
__attribute__((target("avx512f,avx512vl"))) static size_t
keep_zone_avx512(struct taxis_zone_result *res, size_t count, double h, size_t rank)
{
    int *restrict idx = res->idx;
    double *restrict dx = res->dx, *restrict dy = res->dy, *restrict rr = res->r;
    const double *restrict sel = res->sel;
    const __m512d vh = _mm512_set1_pd(h);
    const __m256i vrank = _mm256_set1_epi32((int)rank);
    size_t k = 0;
    for (size_t c = 0; c < count; c += 8) {
        const size_t left = count - c;
        const __mmask8 in = left >= 8 ? (__mmask8)0xff : (__mmask8)((1u << left) - 1u);
        const __m512d r = _mm512_sqrt_pd(_mm512_maskz_loadu_pd(in, sel + c));
        const __m256i j = _mm256_maskz_loadu_epi32(in, idx + c);
        const __mmask8 m = _mm512_mask_cmp_pd_mask(in, r, vh, _CMP_LE_OQ) &
                           _mm256_mask_cmpneq_epi32_mask(in, j, vrank);
        const __m512d vdx = _mm512_maskz_loadu_pd(in, dx + c), vdy = _mm512_maskz_loadu_pd(in, dy + c);
        _mm512_storeu_pd(rr + k, _mm512_maskz_compress_pd(m, r));
        _mm512_storeu_pd(dx + k, _mm512_maskz_compress_pd(m, vdx));
        _mm512_storeu_pd(dy + k, _mm512_maskz_compress_pd(m, vdy));
        _mm256_storeu_si256((__m256i *)(idx + k), _mm256_maskz_compress_epi32(m, j));
        k += (size_t)__builtin_popcount((unsigned)m);
    }
    return k;
}

/* AVX-512: eight a vector, the kept lanes compressed (eight stores at the
 * count: RUN_OVERRUN is 8). */
__attribute__((target("avx512f,avx512vl"), always_inline)) static inline size_t
exact_run_avx512(const struct group_view *g, size_t s, size_t e, double xq, double yq, double R2, size_t cnt,
                 const int shifted)
{
    const __m512d vxq = _mm512_set1_pd(xq), vyq = _mm512_set1_pd(yq), vr2 = _mm512_set1_pd(R2);
    /* the arrays in locals: the stores could alias *g */
    const double *restrict gx = g->gx, *restrict gy = g->gy, *restrict gsx = g->gsx, *restrict gsy = g->gsy;
    const int *restrict grank = g->grank;
    double *restrict odx = g->dx, *restrict ody = g->dy, *restrict osel = g->sel;
    int *restrict idx = g->idx;
    for (size_t k = s; k < e; k += 8) {
        const size_t left = e - k;
        const __mmask8 in = left >= 8 ? (__mmask8)0xff : (__mmask8)((1u << left) - 1u);
        __m512d dx = _mm512_sub_pd(vxq, _mm512_maskz_loadu_pd(in, gx + k));
        __m512d dy = _mm512_sub_pd(vyq, _mm512_maskz_loadu_pd(in, gy + k));
        if (shifted) {
            dx = _mm512_sub_pd(dx, _mm512_maskz_loadu_pd(in, gsx + k));
            dy = _mm512_sub_pd(dy, _mm512_maskz_loadu_pd(in, gsy + k));
        }
        const __m512d d2 = _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy));
        const __mmask8 m = _mm512_mask_cmp_pd_mask(in, d2, vr2, _CMP_LE_OQ);
        _mm512_storeu_pd(odx + cnt, _mm512_maskz_compress_pd(m, dx));
        _mm512_storeu_pd(ody + cnt, _mm512_maskz_compress_pd(m, dy));
        _mm512_storeu_pd(osel + cnt, _mm512_maskz_compress_pd(m, d2));
        const __m256i rk = _mm256_maskz_loadu_epi32(in, grank + k);
        _mm256_storeu_si256((__m256i *)(idx + cnt), _mm256_maskz_compress_epi32(m, rk));
        cnt += (size_t)__builtin_popcount((unsigned)m);
    }
    return cnt;
}

__attribute__((target("avx512f,avx512vl"))) static size_t scan_runs_avx512(const struct taxis_neighbours *nb,
                                                                           size_t q, double R, size_t gn,
                                                                           struct taxis_zone_result *res)
{
    return scan_runs_with(nb, q, R, gn, res, exact_run_avx512);
}

const struct taxis_zone_loops taxis_zone_loops_avx512 = { split_avx512, keep_zone_avx512, scan_runs_avx512 };
#endif
