/* render_structures: the structures layer -- each detected structure drawn
 * as the paper draws its "artifacts made up with objects links [that] give
 * an impression of continuity": a filled area, the union of discs of twice
 * the particle radius about its members, in the structure's colour shaded
 * by its mean link weight (the heaviest structure of the frame darkest:
 * with learning the oldest, without it about one shade for all). Drawn on
 * the CPU under what the layer already holds (the links), before the
 * particles (render_frame.c). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "render_internal.h"
#include "colormap.h"
#include "core/util.h"

/* How much the heaviest structure is darkened (0: not at all, 1: black). */
static const double SHADE_DEPTH = 0.55;
/* The areas' opacity over the heatmap. */
static const double AREA_ALPHA = 0.65;

static int cmp_int(const void *p, const void *q)
{
    const int a = *(const int *)p, b = *(const int *)q;
    return (a > b) - (a < b);
}

/* Index of id in the ascending ids[0..m), or -1. */
static long id_index(const int *ids, size_t m, int id)
{
    const int *p = bsearch(&id, ids, m, sizeof *ids, cmp_int);
    return p ? (long)(p - ids) : -1;
}

/* The structures' ids in the snapshot, ascending and distinct, into
 * r->st_ids; their count. */
static size_t structure_ids(struct taxis_renderer *r, const struct taxis_snapshot *s)
{
    size_t m = 0;
    for (size_t i = 0; i < s->n; i++)
        if (s->structure[i] >= 0) r->st_ids[m++] = s->structure[i];
    qsort(r->st_ids, m, sizeof *r->st_ids, cmp_int);
    size_t k = 0;
    for (size_t c = 0; c < m; c++)
        if (k == 0 || r->st_ids[c] != r->st_ids[k - 1]) r->st_ids[k++] = r->st_ids[c];
    return k;
}

/* Each structure's mean link weight (over the links both of whose ends
 * are its members) into r->st_w, scaled to the frame's heaviest: 1 is
 * the heaviest, 0 a structure without a link in the snapshot. */
static void structure_weights(struct taxis_renderer *r, const struct taxis_snapshot *s, size_t m)
{
    double *w = r->st_w, *cnt = r->st_w + m, top = 0;
    memset(w, 0, 2 * m * sizeof *w);
    for (size_t k = 0; k < s->nlinks; k++) {
        const int a = s->structure[s->link_i[k]], b = s->structure[s->link_j[k]];
        if (a < 0 || a != b) continue;
        const long c = id_index(r->st_ids, m, a);
        w[c] += s->link_w[k];
        cnt[c] += 1;
    }
    for (size_t c = 0; c < m; c++) {
        w[c] = cnt[c] > 0 ? w[c] / cnt[c] : 0;
        top = w[c] > top ? w[c] : top;
    }
    for (size_t c = 0; c < m; c++) w[c] = top > 0 ? w[c] / top : 0;
}

/* Disc (cx, cy, radius rad, pixels) of structure c into the area buffer
 * (per pixel: coverage 0..255, and the structure's index + 1), keeping at
 * each pixel the greatest coverage: a structure's discs merge into one
 * flat area, without the seams that blending them would leave. */
static void area_disc(struct taxis_renderer *r, double cx, double cy, double rad, uint32_t c, int *lo,
                      int *hi)
{
    const int S = r->dom_s;
    const double reach = rad + 0.5;
    int j0 = (int)floor(cy - reach), j1 = (int)ceil(cy + reach);
    int i0 = (int)floor(cx - reach), i1 = (int)ceil(cx + reach);
    j0 = j0 < 0 ? 0 : j0;
    i0 = i0 < 0 ? 0 : i0;
    j1 = j1 > S - 1 ? S - 1 : j1;
    i1 = i1 > S - 1 ? S - 1 : i1;
    for (int j = j0; j <= j1; j++)
        for (int i = i0; i <= i1; i++) {
            const double dx = i + 0.5 - cx, dy = j + 0.5 - cy, v = reach - sqrt(dx * dx + dy * dy);
            if (v <= 0) continue;
            const uint32_t cov = (uint32_t)lround((v > 1 ? 1 : v) * 255.0);
            uint32_t *p = r->st_area + (size_t)j * S + i;
            if (cov > (*p & 255u)) *p = (c + 1) << 8 | cov;
            if (j < *lo) *lo = j;
            if (j > *hi) *hi = j;
        }
}

/* The area buffer under the layer's pixels: out = layer + (1 - alpha) area,
 * premultiplied. */
static void area_under_layer(struct taxis_renderer *r, const uint8_t (*rgb)[3], int lo, int hi)
{
    const int S = r->dom_s;
    for (int j = lo; j <= hi; j++)
        for (int i = 0; i < S; i++) {
            const uint32_t a = r->st_area[(size_t)j * S + i];
            if (!(a & 255u)) continue;
            uint8_t *q = r->layer + ((size_t)j * S + i) * 4;
            const double alpha = AREA_ALPHA * (a & 255u) / 255.0, keep = 1.0 - q[3] / 255.0;
            const uint8_t *c = rgb[(a >> 8) - 1];
            for (int k = 0; k < 3; k++) q[k] = (uint8_t)lround(q[k] + keep * alpha * c[k]);
            q[3] = (uint8_t)lround(q[3] + keep * alpha * 255.0);
        }
}

int taxis_structures_draw(struct taxis_renderer *r, const struct taxis_snapshot *s)
{
    if (!s->structure || !s->n) return 0;
    const int S = r->dom_s;
    if (taxis_grow((void **)&r->st_ids, &r->st_ids_cap, s->n, sizeof *r->st_ids) != 0 ||
        taxis_grow((void **)&r->st_w, &r->st_w_cap, 2 * s->n, sizeof *r->st_w) != 0 ||
        taxis_grow((void **)&r->st_rgb, &r->st_rgb_cap, s->n, sizeof *r->st_rgb) != 0 ||
        taxis_grow((void **)&r->st_area, &r->st_area_cap, (size_t)S * S, sizeof *r->st_area) != 0)
        return -1;
    const size_t m = structure_ids(r, s);
    if (m == 0) return 0;
    structure_weights(r, s, m);
    for (size_t c = 0; c < m; c++) {
        uint8_t base[3];
        taxis_structure_color(r->st_ids[c], base);
        const double f = 1.0 - SHADE_DEPTH * r->st_w[c];
        for (int k = 0; k < 3; k++) r->st_rgb[c][k] = (uint8_t)lround(base[k] * f);
    }
    memset(r->st_area, 0, (size_t)S * S * sizeof *r->st_area);
    const double rad = 2.0 * r->pt_rad;
    int lo = S, hi = -1;
    for (size_t i = 0; i < s->n; i++) {
        if (s->structure[i] < 0) continue;
        double cx, cy;
        to_dom_px(r, s->half_width, s->x[i], s->y[i], &cx, &cy);
        area_disc(r, cx, cy, rad, (uint32_t)id_index(r->st_ids, m, s->structure[i]), &lo, &hi);
    }
    if (hi < lo) return 0;
    if (!r->layer_on) {
        if (taxis_layer_begin(r) != 0) return -1;
        memset(r->layer, 0, (size_t)S * S * 4);
    }
    area_under_layer(r, (const uint8_t(*)[3])r->st_rgb, lo, hi);
    r->layer_lo = lo < r->layer_lo ? lo : r->layer_lo;
    r->layer_hi = hi > r->layer_hi ? hi : r->layer_hi;
    return 0;
}
