/* compose_x86: the CPU composite's row (render_compose.c) for AVX2, the
 * same bytes as the plain one: four pixels in sixteen 16-bit lanes, the
 * same integer steps. */
#include "render_internal.h"

#if TAXIS_X86
#include <immintrin.h>

__attribute__((target("avx2"))) void taxis_compose_row_avx2(uint8_t *restrict out, const uint8_t *restrict o,
                                                            const uint8_t *restrict h, int S)
{
    const __m128i spread = _mm_setr_epi8(3, 3, 3, 3, 7, 7, 7, 7, 11, 11, 11, 11, 15, 15, 15, 15);
    const __m128i opaque = _mm_set1_epi32((int)0xff000000u);
    const __m256i c255 = _mm256_set1_epi16(255), c128 = _mm256_set1_epi16(128);
    int i = 0;
    for (; i + 4 <= S; i += 4) {
        const __m128i o8 = _mm_loadu_si128((const __m128i *)(o + 4 * i));
        const __m256i ov = _mm256_cvtepu8_epi16(o8);
        const __m256i hv = _mm256_cvtepu8_epi16(_mm_loadu_si128((const __m128i *)(h + 4 * i)));
        const __m256i kv = _mm256_sub_epi16(c255, _mm256_cvtepu8_epi16(_mm_shuffle_epi8(o8, spread)));
        __m256i x = _mm256_add_epi16(_mm256_mullo_epi16(kv, hv), c128);
        x = _mm256_add_epi16(ov, _mm256_srli_epi16(_mm256_add_epi16(x, _mm256_srli_epi16(x, 8)), 8));
        const __m128i px = _mm_packus_epi16(_mm256_castsi256_si128(x), _mm256_extracti128_si256(x, 1));
        _mm_storeu_si128((__m128i *)(out + 4 * i), _mm_or_si128(px, opaque));
    }
    if (i < S) taxis_compose_row_plain(out + 4 * i, o + 4 * i, h + 4 * i, S - i);
}
#endif
