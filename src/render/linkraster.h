/* linkraster: the link layer rasterised on the CPU into a premultiplied
 * RGBA8 image, composited over the heatmap by one textured quad.
 *
 * llvmpipe sets up every GL line on the calling thread, which makes many
 * short links slow as GL lines; this pass draws the same lines -- the
 * coverage formula of shaders/links.frag, 'over' in link order -- on all
 * threads (bench_render measures both; bench/HISTORY.md has the figures). */
#ifndef TAXIS_LINKRASTER_H
#define TAXIS_LINKRASTER_H

#include <stdatomic.h>
#include <stddef.h>
#include <stdint.h>

/* One segment in layer pixels (x right, y down, pixel (i, j) covers
 * [i, i+1) x [j, j+1)), ends already lengthened as the GL path does. */
struct taxis_seg {
    float x0, y0, x1, y1;
    uint8_t rgb[3];
};

/* Items (segments, discs, ...) binned into bands of rows by their row
 * spans: band b holds items[start[b] .. start[b + 1]), in item order, so a
 * band's pixels are drawn (or tested) by one thread in item order. */
struct taxis_row_bands {
    size_t nb; /* bands */
    size_t *start;
    size_t start_cap; /* nb + 1; start[nb]: entries */
    unsigned *items;
    size_t items_cap;
    size_t *part;
    size_t part_cap; /* per thread and band: counts, then places */
};

/* Bins the n items whose rows are span[2k] .. span[2k + 1] (span[2k + 1] <
 * span[2k]: none) into bands of `band` rows over `rows` rows. Returns 0,
 * or -1 out of memory. */
int taxis_row_bands_fill(struct taxis_row_bands *b, const int *span, size_t n, int band, int rows);
void taxis_row_bands_free(struct taxis_row_bands *b);

struct taxis_link_raster;

struct taxis_link_raster *taxis_link_raster_create(void);
void taxis_link_raster_free(struct taxis_link_raster *lr);
/* A flag polled while drawing (taxis_render_options.interrupt): once it is
 * non-zero, the draws below stop part-way and return 1. NULL: never. */
void taxis_link_raster_set_interrupt(struct taxis_link_raster *lr, const atomic_int *flag);

/* Clears the S x S layer `rgba` (row 0 at the top) to transparent and
 * composites the n segments over it in order. A pixel centre at distance d
 * from a segment's centre line (and between its ends) gets coverage
 * clamp(width/2 + 1/2 - d, 0, 1). Bands of rows run on the OpenMP threads;
 * each pixel is blended by one thread in segment order, so the bytes are the
 * same for any thread count. *rows_lo, *rows_hi get the rows touched
 * (lo > hi: none). Returns 0, or -1 out of memory, or 1 interrupted. */
int taxis_link_raster_draw(struct taxis_link_raster *lr, uint8_t *rgba, int S, const struct taxis_seg *seg,
                           size_t n, double width, int *rows_lo, int *rows_hi);

/* The same segments over what the layer holds (not cleared): *rows_lo,
 * *rows_hi widen to the rows touched. */
int taxis_link_raster_over(struct taxis_link_raster *lr, uint8_t *rgba, int S, const struct taxis_seg *seg,
                           size_t n, double width, int *rows_lo, int *rows_hi);

/* One particle disc: centre in layer pixels, colour (straight, not
 * premultiplied). */
struct taxis_disc {
    float x, y;
    uint8_t rgb[3];
    uint8_t flat; /* 1: no darker rim (a structure's member over its area) */
};

/* Composites the n discs over the S x S layer in order (the layer is not
 * cleared: links drawn first stay under them). A pixel centre at distance
 * d from a disc's centre gets coverage clamp(radius + 1/2 - d, 0, 1), and
 * with radius >= 3 the colour darkens towards 0.35 of itself over the
 * outer 1.6 px (a rim) -- the formulas of shaders/points.frag. Banded over
 * the OpenMP threads like the links, so the bytes are the same for any
 * thread count. *rows_lo, *rows_hi widen to the rows touched. Returns 0,
 * or -1 out of memory, or 1 interrupted. */
int taxis_link_raster_discs(struct taxis_link_raster *lr, uint8_t *rgba, int S, const struct taxis_disc *d,
                            size_t n, double radius, int *rows_lo, int *rows_hi);

#endif
