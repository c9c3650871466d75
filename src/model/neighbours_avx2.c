/* neighbours_avx2: the zone search's loops for AVX2 (neighbours_loops.h),
 * the same results as the plain ones in neighbours_zone.c: the same expressions
 * on the same values, four lanes at a time. */
#include "neighbours_loops.h"

#if TAXIS_X86
#include <immintrin.h>

__attribute__((target("avx2"))) static size_t split_avx2(const double *v, size_t n, double p, double *lo_max,
                                                         double *hi_min)
{
    const __m256d vp = _mm256_set1_pd(p), inf = _mm256_set1_pd(INFINITY);
    __m256d lo = _mm256_setzero_pd(), hi = inf;
    size_t nl = 0;
    for (size_t i = 0; i < n; i += 4) {
        const size_t left = n - i;
        const __m256i lanes = _mm256_cmpgt_epi64(_mm256_set1_epi64x((long long)(left < 4 ? left : 4)),
                                                 _mm256_setr_epi64x(0, 1, 2, 3));
        const __m256d x = _mm256_maskload_pd(v + i, lanes);
        const __m256d in = _mm256_castsi256_pd(lanes);
        const __m256d below = _mm256_and_pd(_mm256_cmp_pd(x, vp, _CMP_LT_OQ), in);
        const __m256d above = _mm256_andnot_pd(below, in);
        lo = _mm256_max_pd(lo, _mm256_and_pd(below, x));
        hi = _mm256_min_pd(hi, _mm256_blendv_pd(inf, x, above));
        nl += (size_t)__builtin_popcount((unsigned)_mm256_movemask_pd(below));
    }
    double l[4], h[4];
    _mm256_storeu_pd(l, lo);
    _mm256_storeu_pd(h, hi);
    double a = l[0] > l[1] ? l[0] : l[1], b = l[2] > l[3] ? l[2] : l[3];
    *lo_max = a > b ? a : b;
    a = h[0] < h[1] ? h[0] : h[1];
    b = h[2] < h[3] ? h[2] : h[3];
    *hi_min = a < b ? a : b;
    return nl;
}

/* Lane permutations packing the set lanes of a 4-bit mask to the front:
 * as 32-bit halves of doubles (8 indices) and as 32-bit ints (4). */
static struct {
    int32_t pd[8], epi32[4], pad[4];
} pack[16];

__attribute__((target("avx2"), always_inline)) static inline size_t
exact_run_avx2(const struct group_view *g, size_t s, size_t e, double xq, double yq, double R2, size_t cnt,
               const int shifted)
{
    const __m256d vxq = _mm256_set1_pd(xq), vyq = _mm256_set1_pd(yq), vr2 = _mm256_set1_pd(R2);
    const __m256i iota = _mm256_setr_epi64x(0, 1, 2, 3);
    /* the arrays in locals: the stores could alias *g */
    const double *restrict gx = g->gx, *restrict gy = g->gy, *restrict gsx = g->gsx, *restrict gsy = g->gsy;
    const int *restrict grank = g->grank;
    double *restrict odx = g->dx, *restrict ody = g->dy, *restrict osel = g->sel;
    int *restrict idx = g->idx;
    for (size_t k = s; k < e; k += 4) {
        const size_t left = e - k;
        const __m256i lanes = _mm256_cmpgt_epi64(_mm256_set1_epi64x((long long)(left < 4 ? left : 4)), iota);
        __m256d dx = _mm256_sub_pd(vxq, _mm256_maskload_pd(gx + k, lanes));
        __m256d dy = _mm256_sub_pd(vyq, _mm256_maskload_pd(gy + k, lanes));
        if (shifted) {
            dx = _mm256_sub_pd(dx, _mm256_maskload_pd(gsx + k, lanes));
            dy = _mm256_sub_pd(dy, _mm256_maskload_pd(gsy + k, lanes));
        }
        const __m256d d2 = _mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy));
        const __m256d keep = _mm256_and_pd(_mm256_cmp_pd(d2, vr2, _CMP_LE_OQ), _mm256_castsi256_pd(lanes));
        const int m = _mm256_movemask_pd(keep);
        const __m256i p = _mm256_loadu_si256((const __m256i *)pack[m].pd);
        _mm256_storeu_pd(odx + cnt, _mm256_castps_pd(_mm256_permutevar8x32_ps(_mm256_castpd_ps(dx), p)));
        _mm256_storeu_pd(ody + cnt, _mm256_castps_pd(_mm256_permutevar8x32_ps(_mm256_castpd_ps(dy), p)));
        _mm256_storeu_pd(osel + cnt, _mm256_castps_pd(_mm256_permutevar8x32_ps(_mm256_castpd_ps(d2), p)));
        const __m128i l32 = _mm256_castsi256_si128(
            _mm256_permutevar8x32_epi32(lanes, _mm256_setr_epi32(0, 2, 4, 6, 0, 2, 4, 6)));
        const __m128 rk = _mm_castsi128_ps(_mm_maskload_epi32(grank + k, l32));
        const __m128 packed = _mm_permutevar_ps(rk, _mm_loadu_si128((const __m128i *)pack[m].epi32));
        _mm_storeu_si128((__m128i *)(idx + cnt), _mm_castps_si128(packed));
        cnt += (size_t)__builtin_popcount((unsigned)m);
    }
    return cnt;
}

__attribute__((target("avx2"))) static size_t scan_runs_avx2(const struct taxis_neighbours *nb, size_t q,
                                                             double R, size_t gn,
                                                             struct taxis_zone_result *res)
{
    return scan_runs_with(nb, q, R, gn, res, exact_run_avx2);
}

/* The permutation table, filled once before the first scan. */
void taxis_zone_loops_avx2_init(void)
{
    for (int m = 0; m < 16; m++) {
        int k = 0;
        for (int b = 0; b < 4; b++)
            if (m >> b & 1) {
                pack[m].pd[2 * k] = 2 * b;
                pack[m].pd[2 * k + 1] = 2 * b + 1;
                pack[m].epi32[k] = b;
                k++;
            }
        for (; k < 4; k++) {
            pack[m].pd[2 * k] = pack[m].pd[2 * k + 1] = 0;
            pack[m].epi32[k] = 0;
        }
    }
}

const struct taxis_zone_loops taxis_zone_loops_avx2 = { split_avx2, taxis_keep_zone_plain, scan_runs_avx2 };
#endif
