/* The CPU link raster (src/linkraster.c) without GL: exact coverage of axis
 * lines worked out by hand, premultiplied 'over' in segment order, clipping,
 * and the same bytes for 1 and 2 threads. */
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "linkraster.h"
#include "check.h"

enum { S = 64 };

static const uint8_t *px(const uint8_t *img, int i, int j) { return img + ((size_t)j * S + i) * 4; }

static void draw(struct taxis_link_raster *lr, uint8_t *img, const struct taxis_seg *g, size_t n,
                 double width)
{
    int lo, hi;
    if (taxis_link_raster_draw(lr, img, S, g, n, width, &lo, &hi) != 0) {
        fprintf(stderr, "test_linkraster: out of memory\n");
        exit(1);
    }
}

int main(void)
{
    struct taxis_link_raster *lr = taxis_link_raster_create();
    uint8_t *img = malloc((size_t)S * S * 4), *two = malloc((size_t)S * S * 4);

    /* Horizontal, width 1.5: coverage = 1.25 - distance to the centre line.
     * Row 20 (centre 20.5, distance 0): 1 -> alpha 255, colour as given;
     * rows 19 and 21 (distance 1): 0.25 -> alpha round(0.25 * 255) = 64,
     * colour 200 * 64 / 255 = 50.2 -> 50; rows 18, 22 (distance 2): none.
     * Columns whose centres lie in (10, 50]: 10..49. */
    struct taxis_seg h = { 10.0f, 20.5f, 50.0f, 20.5f, { 200, 100, 0 } };
    draw(lr, img, &h, 1, 1.5);
    CHECKF(px(img, 30, 20)[0] == 200 && px(img, 30, 20)[1] == 100 && px(img, 30, 20)[2] == 0 &&
           px(img, 30, 20)[3] == 255, "centre row: %d %d %d %d", px(img, 30, 20)[0],
           px(img, 30, 20)[1], px(img, 30, 20)[2], px(img, 30, 20)[3]);
    CHECKF(px(img, 30, 19)[3] == 64 && px(img, 30, 21)[3] == 64, "rows beside: alpha %d %d",
           px(img, 30, 19)[3], px(img, 30, 21)[3]);
    CHECKF(px(img, 30, 19)[0] == 50 && px(img, 30, 19)[1] == 25, "premultiplied colour %d %d",
           px(img, 30, 19)[0], px(img, 30, 19)[1]);
    CHECKF(px(img, 30, 18)[3] == 0 && px(img, 30, 22)[3] == 0, "two rows off: untouched");
    CHECKF(px(img, 10, 20)[3] == 255 && px(img, 49, 20)[3] == 255, "first and last column lit");
    CHECKF(px(img, 9, 20)[3] == 0 && px(img, 50, 20)[3] == 0, "beyond the ends: untouched");
    size_t lit = 0;
    for (size_t k = 0; k < (size_t)S * S; k++) lit += img[4 * k + 3] != 0;
    CHECKF(lit == 3 * 40, "lit pixels %zu, expected 120", lit);

    /* The same line vertical (the y-major path), ends reversed. */
    struct taxis_seg v = { 33.5f, 50.0f, 33.5f, 10.0f, { 200, 100, 0 } };
    draw(lr, img, &v, 1, 1.5);
    CHECKF(px(img, 33, 30)[3] == 255 && px(img, 32, 30)[3] == 64 && px(img, 34, 30)[3] == 64 &&
           px(img, 31, 30)[3] == 0, "vertical: %d %d %d", px(img, 33, 30)[3], px(img, 32, 30)[3],
           px(img, 31, 30)[3]);
    CHECKF(px(img, 33, 10)[3] == 255 && px(img, 33, 49)[3] == 255 && px(img, 33, 9)[3] == 0 &&
           px(img, 33, 50)[3] == 0, "vertical ends");

    /* 'over' in order: a full-coverage white line over a full black one
     * leaves white, the other order black. In the rows beside (alpha 64
     * each): colour 255 * 64 / 255 + 0 = 64, alpha (255 * 64 + 64 * 191) /
     * 255 = 111.9 -> 112. */
    struct taxis_seg pair[2] = { { 5.0f, 40.5f, 30.0f, 40.5f, { 0, 0, 0 } },
                                 { 5.0f, 40.5f, 30.0f, 40.5f, { 255, 255, 255 } } };
    draw(lr, img, pair, 2, 1.5);
    CHECKF(px(img, 15, 40)[0] == 255, "white over black: %d", px(img, 15, 40)[0]);
    CHECKF(px(img, 15, 41)[0] == 64 && px(img, 15, 41)[3] == 112,
           "quarter white over quarter black: %d alpha %d", px(img, 15, 41)[0], px(img, 15, 41)[3]);
    struct taxis_seg rev[2] = { pair[1], pair[0] };
    draw(lr, img, rev, 2, 1.5);
    CHECKF(px(img, 15, 40)[0] == 0 && px(img, 15, 40)[3] == 255, "black over white: %d",
           px(img, 15, 40)[0]);

    /* Clipped at the layer edges, nothing outside written (no crash under
     * the sanitizers), non-finite ends ignored. */
    struct taxis_seg edge[3] = { { -30.0f, -5.0f, 90.0f, 70.0f, { 9, 9, 9 } },
                                 { 60.0f, 2.0f, 200.0f, 2.0f, { 9, 9, 9 } },
                                 { NAN, 1.0f, 3.0f, 4.0f, { 9, 9, 9 } } };
    draw(lr, img, edge, 3, 3.0);
    CHECKF(px(img, 63, 2)[3] == 255, "clipped piece at the right edge");
    CHECKF(px(img, 0, 5)[3] == 0, "nothing far from the lines");

    /* Thread count: 3000 random segments, 1 thread and 2 threads. */
    size_t n = 3000;
    struct taxis_seg *g = malloc(n * sizeof *g);
    unsigned long long x = 42;
    for (size_t k = 0; k < n; k++) {
        float f[4];
        for (int c = 0; c < 4; c++) {
            x = x * 6364136223846793005ULL + 1442695040888963407ULL;
            f[c] = (float)((x >> 11) * (1.0 / 9007199254740992.0) * 80.0 - 8.0);
        }
        g[k] = (struct taxis_seg){ f[0], f[1], f[0] + (f[2] - 36.0f) / 4, f[1] + (f[3] - 36.0f) / 4,
                                   { (uint8_t)k, (uint8_t)(k * 7), (uint8_t)(k * 13) } };
    }
    omp_set_num_threads(1);
    draw(lr, img, g, n, 1.5);
    omp_set_num_threads(2);
    draw(lr, two, g, n, 1.5);
    CHECKF(memcmp(img, two, (size_t)S * S * 4) == 0, "1 and 2 threads differ");

    free(g);
    free(img);
    free(two);
    taxis_link_raster_free(lr);
    if (check_failures) {
        fprintf(stderr, "test_linkraster: %d failure(s)\n", check_failures);
        return 1;
    }
    printf("test_linkraster: ok\n");
    return 0;
}
