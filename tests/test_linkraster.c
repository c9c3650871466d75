/* The CPU link raster (src/render/linkraster.c) without GL: exact coverage of axis
 * lines worked out by hand, premultiplied 'over' in segment order, clipping,
 * and the same bytes for 1 and 2 threads; then the particle discs drawn
 * over that layer, checked the same way. */
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render/linkraster.h"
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

/* The disc formulas written out plainly, pixel by pixel over the whole
 * layer (points.frag: coverage clamp(r + 1/2 - d, 0, 1), the rim mix for
 * r >= 3; 8-bit premultiplied 'over' with x / 255 rounded), to hold the
 * raster's row-chord and core-fill shortcuts to. */
static uint8_t ref_div255(uint32_t x) { return (uint8_t)((x + 127) / 255); }

static void ref_discs(uint8_t *img, const struct taxis_disc *d, size_t n, float rad)
{
    for (size_t k = 0; k < n; k++)
        for (int j = 0; j < S; j++)
            for (int i = 0; i < S; i++) {
                float dx = (float)i + 0.5f - d[k].x, dy = (float)j + 0.5f - d[k].y;
                float dist = sqrtf(dx * dx + dy * dy), cov = rad + 0.5f - dist;
                if (cov <= 0.0f) continue;
                if (cov > 1.0f) cov = 1.0f;
                float t = rad >= 3.0f ? dist - (rad - 1.6f) : 0.0f;
                t = t < 0.0f ? 0.0f : t > 1.0f ? 1.0f : t;
                float f = 1.0f - 0.65f * t;
                uint32_t a = cov >= 1.0f ? 255u : (uint32_t)(cov * 255.0f + 0.5f), na = 255u - a;
                uint8_t *q = img + ((size_t)j * S + (size_t)i) * 4;
                for (int c = 0; c < 3; c++)
                    q[c] = ref_div255((uint32_t)(d[k].rgb[c] * f + 0.5f) * a + q[c] * na);
                q[3] = ref_div255(255u * a + q[3] * na);
            }
}

/* The segment rule written out plainly, pixel by pixel over the whole
 * layer: in the frame of the major axis u (x when |dx| >= |dy|), the
 * pixels whose major centre lies between the ends get coverage
 * reach - |(v + 1/2) - vl(u)| w, vl(u) = v0 + (u + 1/2 - u0) m the centre
 * line, w = |du| / length, in float from the double offset; 8-bit 'over'.
 * To hold the raster's bands, row windows and column tiles to. */
static void ref_segments(uint8_t *img, const struct taxis_seg *g, size_t n, double width)
{
    const double reach = 0.5 * width + 0.5;
    for (size_t k = 0; k < n; k++) {
        double x0 = g[k].x0, y0 = g[k].y0, x1 = g[k].x1, y1 = g[k].y1;
        double dx = x1 - x0, dy = y1 - y0, len = sqrt(dx * dx + dy * dy);
        if (!(len > 1e-9)) {
            dx = 1.0;
            dy = 0.0;
            len = 1.0;
            x1 = x0;
            y1 = y0;
        }
        const int xmajor = fabs(dx) >= fabs(dy);
        double u0 = xmajor ? x0 : y0, u1 = xmajor ? x1 : y1, v0 = xmajor ? y0 : x0;
        double du = xmajor ? dx : dy, dv = xmajor ? dy : dx;
        if (u1 < u0) {
            double t = u0;
            u0 = u1;
            u1 = t;
            v0 = xmajor ? y1 : x1;
            du = -du;
            dv = -dv;
        }
        const double m = du != 0.0 ? dv / du : 0.0, w = fabs(du) / len;
        const float fr = (float)reach, fw = (float)w;
        for (int j = 0; j < S; j++)
            for (int i = 0; i < S; i++) {
                const int u = xmajor ? i : j, v = xmajor ? j : i;
                if (u + 0.5 < u0 || u + 0.5 > u1) continue;
                const double vl = v0 + (u + 0.5 - u0) * m;
                const float cov = fr - fabsf((float)((v + 0.5) - vl)) * fw;
                if (cov <= 0.0f) continue;
                const uint32_t a = cov >= 1.0f ? 255u : (uint32_t)(cov * 255.0f + 0.5f), na = 255u - a;
                uint8_t *q = img + ((size_t)j * S + (size_t)i) * 4;
                for (int c = 0; c < 3; c++) q[c] = ref_div255(g[k].rgb[c] * a + q[c] * na);
                q[3] = ref_div255(255u * a + q[3] * na);
            }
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
               px(img, 30, 20)[3] == 255,
           "centre row: %d %d %d %d", px(img, 30, 20)[0], px(img, 30, 20)[1], px(img, 30, 20)[2],
           px(img, 30, 20)[3]);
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
               px(img, 31, 30)[3] == 0,
           "vertical: %d %d %d", px(img, 33, 30)[3], px(img, 32, 30)[3], px(img, 31, 30)[3]);
    CHECKF(px(img, 33, 10)[3] == 255 && px(img, 33, 49)[3] == 255 && px(img, 33, 9)[3] == 0 &&
               px(img, 33, 50)[3] == 0,
           "vertical ends");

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
    CHECKF(px(img, 15, 40)[0] == 0 && px(img, 15, 40)[3] == 255, "black over white: %d", px(img, 15, 40)[0]);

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
        g[k] = (struct taxis_seg){ f[0],
                                   f[1],
                                   f[0] + (f[2] - 36.0f) / 4,
                                   f[1] + (f[3] - 36.0f) / 4,
                                   { (uint8_t)k, (uint8_t)(k * 7), (uint8_t)(k * 13) } };
    }
    omp_set_num_threads(1);
    draw(lr, img, g, n, 1.5);
    omp_set_num_threads(2);
    draw(lr, two, g, n, 1.5);
    CHECKF(memcmp(img, two, (size_t)S * S * 4) == 0, "1 and 2 threads differ");
    /* and the same bytes as the plain rule, at several widths (narrow
     * windows, wide ones, and the per-pixel path of lines too wide for
     * them), many segments crossing the layer's edges */
    const double widths[4] = { 1.0, 1.5, 3.0, 6.0 };
    for (int q = 0; q < 4; q++) {
        draw(lr, img, g, 600, widths[q]);
        memset(two, 0, (size_t)S * S * 4);
        ref_segments(two, g, 600, widths[q]);
        size_t bad = 0;
        for (size_t k = 0; k < (size_t)S * S * 4; k++) bad += img[k] != two[k];
        CHECKF(bad == 0, "segments of width %.1f: %zu bytes differ from the plain rule", widths[q], bad);
    }

    /* Enough segments (20000) for the band binning to run on the threads:
     * the same bytes on 1 and 2 threads, and as the plain rule */
    {
        const size_t nbig = 20000;
        struct taxis_seg *gb = malloc(nbig * sizeof *gb);
        for (size_t k = 0; k < nbig; k++) {
            gb[k] = g[k % n];
            gb[k].x0 += (float)(k / n); /* shifted copies, so that the order matters */
            gb[k].rgb[0] = (uint8_t)(k * 5);
        }
        omp_set_num_threads(1);
        draw(lr, img, gb, nbig, 1.5);
        omp_set_num_threads(2);
        draw(lr, two, gb, nbig, 1.5);
        CHECKF(memcmp(img, two, (size_t)S * S * 4) == 0, "20000 segments: 1 and 2 threads differ");
        memset(two, 0, (size_t)S * S * 4);
        ref_segments(two, gb, nbig, 1.5);
        size_t bad = 0;
        for (size_t k = 0; k < (size_t)S * S * 4; k++) bad += img[k] != two[k];
        CHECKF(bad == 0, "20000 segments: %zu bytes differ from the plain rule", bad);
        free(gb);
    }

    /* Discs, over what the layer holds. Radius 2 at the centre of pixel
     * (20, 20), colour (200, 100, 0): coverage clamp(2.5 - d, 0, 1).
     * (20, 20): d = 0, full. (22, 20): d = 2, 0.5 -> alpha 128, colour
     * 200 * 128 / 255 = 100.4 -> 100. (21, 22): d = sqrt 5 = 2.236, 0.264
     * -> alpha 67. (23, 20): d = 3 and (22, 22): d = 2.83, none. */
    struct taxis_disc dk = { 20.5f, 20.5f, { 200, 100, 0 }, 0 };
    int lo = S, hi = -1;
    memset(img, 0, (size_t)S * S * 4);
    CHECK(taxis_link_raster_discs(lr, img, S, &dk, 1, 2.0, &lo, &hi) == 0);
    CHECKF(px(img, 20, 20)[0] == 200 && px(img, 20, 20)[1] == 100 && px(img, 20, 20)[3] == 255,
           "disc centre: %d %d %d", px(img, 20, 20)[0], px(img, 20, 20)[1], px(img, 20, 20)[3]);
    CHECKF(px(img, 22, 20)[3] == 128 && px(img, 22, 20)[0] == 100, "disc edge: alpha %d colour %d",
           px(img, 22, 20)[3], px(img, 22, 20)[0]);
    CHECKF(px(img, 21, 22)[3] == 67, "disc edge, off axis: alpha %d", px(img, 21, 22)[3]);
    CHECKF(px(img, 23, 20)[3] == 0 && px(img, 22, 22)[3] == 0, "outside the disc: untouched");
    CHECKF(lo == 18 && hi == 23, "disc rows %d..%d, expected its reach 20.5 -/+ 2.5: 18..23", lo, hi);
    /* Radius 4 gets the rim: colour c (1 - 0.65 t), t = clamp(d - 2.4, 0,
     * 1). (30, 30): d = 0, 200. (33, 30): d = 3, t = 0.6, 200 * 0.61 = 122,
     * full coverage. (34, 30): d = 4, t = 1: 70, coverage 0.5 -> alpha 128,
     * 70 * 128 / 255 = 35.1 -> 35. */
    struct taxis_disc rim = { 30.5f, 30.5f, { 200, 200, 200 }, 0 };
    memset(img, 0, (size_t)S * S * 4);
    CHECK(taxis_link_raster_discs(lr, img, S, &rim, 1, 4.0, &lo, &hi) == 0);
    CHECKF(px(img, 30, 30)[0] == 200 && px(img, 33, 30)[0] == 122 && px(img, 33, 30)[3] == 255, "rim: %d %d",
           px(img, 30, 30)[0], px(img, 33, 30)[0]);
    CHECKF(px(img, 34, 30)[0] == 35 && px(img, 34, 30)[3] == 128, "rim edge: %d alpha %d", px(img, 34, 30)[0],
           px(img, 34, 30)[3]);
    /* a flat disc (a structure's member over its area): no rim, the base
     * colour to the edge, only the coverage falling off */
    rim.flat = 1;
    memset(img, 0, (size_t)S * S * 4);
    CHECK(taxis_link_raster_discs(lr, img, S, &rim, 1, 4.0, &lo, &hi) == 0);
    CHECKF(px(img, 33, 30)[0] == 200 && px(img, 33, 30)[3] == 255 && px(img, 34, 30)[0] == 100 &&
               px(img, 34, 30)[3] == 128,
           "flat: %d alpha %d, edge %d alpha %d", px(img, 33, 30)[0], px(img, 33, 30)[3], px(img, 34, 30)[0],
           px(img, 34, 30)[3]);
    /* over the links already in the layer, and in order */
    draw(lr, img, pair, 1, 1.5); /* black line on row 40 */
    struct taxis_disc two_discs[2] = { { 15.5f, 40.5f, { 10, 10, 10 }, 0 },
                                       { 15.5f, 40.5f, { 250, 0, 0 }, 0 } };
    CHECK(taxis_link_raster_discs(lr, img, S, two_discs, 2, 2.0, &lo, &hi) == 0);
    CHECKF(px(img, 15, 40)[0] == 250 && px(img, 25, 40)[0] == 0 && px(img, 25, 40)[3] == 255,
           "later disc on top, line beside: %d, %d", px(img, 15, 40)[0], px(img, 25, 40)[0]);
    /* 1 and 2 threads: 3000 random discs over the random segments */
    struct taxis_disc *dd = malloc(n * sizeof *dd);
    for (size_t k = 0; k < n; k++)
        dd[k] = (struct taxis_disc){ g[k].x0, g[k].y1, { (uint8_t)(k * 3), (uint8_t)k, 7 }, 0 };
    omp_set_num_threads(1);
    draw(lr, img, g, n, 1.5);
    CHECK(taxis_link_raster_discs(lr, img, S, dd, n, 3.5, &lo, &hi) == 0);
    omp_set_num_threads(2);
    draw(lr, two, g, n, 1.5);
    CHECK(taxis_link_raster_discs(lr, two, S, dd, n, 3.5, &lo, &hi) == 0);
    CHECKF(memcmp(img, two, (size_t)S * S * 4) == 0, "discs: 1 and 2 threads differ");
    /* and the same bytes as the plain formulas, at radii with and without
     * the rim (4.32 px: the default radius at 1080p), over what the layer
     * holds */
    const float radii[5] = { 1.3f, 3.0f, 4.32f, 5.2f, 5.7f };
    for (int q = 0; q < 5; q++) {
        draw(lr, img, g, n, 1.5);
        memcpy(two, img, (size_t)S * S * 4);
        CHECK(taxis_link_raster_discs(lr, img, S, dd, 400, radii[q], &lo, &hi) == 0);
        ref_discs(two, dd, 400, radii[q]);
        size_t bad = 0;
        for (size_t k = 0; k < (size_t)S * S * 4; k++) bad += img[k] != two[k];
        CHECKF(bad == 0, "discs of radius %.1f: %zu bytes differ from the plain formulas", radii[q], bad);
    }
    free(dd);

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
