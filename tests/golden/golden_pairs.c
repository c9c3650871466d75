/* golden_pairs: renders one hand-built snapshot (a frame like the golden
 * scenes': signal heatmap, links, particles by structure, overlays) and
 * small changes of it, as PNG pairs for `taxis diff` (tests/golden.cmake):
 *   base.png    the snapshot
 *   same.png    the same snapshot by a second renderer (must pass)
 *   patch.png   one patch of the signal raised by a quarter of the range
 *   moved.png   one particle moved by two pixels
 *   cmap.png    the heatmap in magma instead of viridis
 * usage: golden_pairs OUTDIR [SIZE] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "media/image.h"
#include "render/renderer.h"
#include "model/snapshot.h"

#ifndef TAXIS_TEST_SHADER_DIR
#define TAXIS_TEST_SHADER_DIR "shaders"
#endif

#define NAGENTS 240
#define PATCHES 40
#define NLINKS 180

static unsigned long lcg = 12345;

static double urand(void)
{
    lcg = lcg * 6364136223846793005UL + 1442695040888963407UL;
    return (double)(lcg >> 11) / 9007199254740992.0;
}

/* Three clusters of agents linked to their neighbours in the cluster, the
 * rest scattered; a signal of three Gaussian bumps. */
static struct taxis_snapshot *build(void)
{
    struct taxis_snapshot *s = taxis_snapshot_create(NAGENTS, PATCHES, NLINKS);
    if (!s) return NULL;
    const double cx[3] = { -0.25, 0.2, 0.1 }, cy[3] = { 0.2, 0.25, -0.3 };
    s->step = 40;
    s->time = 0.04;
    s->half_width = 0.5;
    s->periodic = 1;
    s->structures = 3;
    s->mean_density = 1.0;
    for (size_t i = 0; i < NAGENTS; i++) {
        int c = i < 120 ? (int)(i % 3) : -1;
        double r = c >= 0 ? 0.06 * sqrt(urand()) : 0.0, a = 6.283185307179586 * urand();
        s->x[i] = c >= 0 ? cx[c] + r * cos(a) : urand() - 0.5;
        s->y[i] = c >= 0 ? cy[c] + r * sin(a) : urand() - 0.5;
        s->u[i] = c >= 0 ? 3.0 : 1.0;
        s->state[i] = c >= 0;
        s->structure[i] = c;
    }
    size_t k = 0;
    for (size_t i = 3; i < 120 && k < NLINKS; i++) {
        s->link_i[k] = (int)i;
        s->link_j[k] = (int)(i - 3); /* same cluster: i = j (mod 3) */
        s->link_w[k] = 0.3 + 0.7 * urand();
        k++;
    }
    s->nlinks = k;
    for (int iy = 0; iy < PATCHES; iy++)
        for (int ix = 0; ix < PATCHES; ix++) {
            double x = -0.5 + (ix + 0.5) / PATCHES, y = -0.5 + (iy + 0.5) / PATCHES, v = 0.05;
            for (int c = 0; c < 3; c++)
                v += (1.0 + c) * exp(-((x - cx[c]) * (x - cx[c]) + (y - cy[c]) * (y - cy[c])) / 0.005);
            s->signal[iy * PATCHES + ix] = v;
        }
    return s;
}

static int render_png(const struct taxis_render_options *o, const struct taxis_snapshot *s, const char *dir,
                      const char *name)
{
    char err[2048], path[1200];
    struct taxis_renderer *r = taxis_renderer_create(o, err, sizeof err);
    if (!r) {
        fprintf(stderr, "golden_pairs: renderer: %s\n", err);
        return -1;
    }
    const uint8_t *rgba;
    int rc = taxis_render_frame(r, s, &rgba, err, sizeof err);
    snprintf(path, sizeof path, "%s/%s", dir, name);
    if (!rc) rc = taxis_png_write_rgba(path, rgba, o->width, o->height, 6, err, sizeof err);
    if (rc) fprintf(stderr, "golden_pairs: %s: %s\n", name, err);
    taxis_renderer_free(r);
    return rc;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: golden_pairs OUTDIR [SIZE]\n");
        return 2;
    }
    const char *dir = argv[1];
    int size = argc > 2 ? atoi(argv[2]) : 256;
    struct taxis_render_options o;
    taxis_render_options_defaults(&o);
    o.width = o.height = size;
    o.shader_dir = TAXIS_TEST_SHADER_DIR;
    o.range_auto = 0; /* fixed range: the patch change moves no tick */
    o.range_lo = 0.0;
    o.range_hi = 3.2;
    struct taxis_snapshot *s = build();
    if (!s) return 1;
    int rc = render_png(&o, s, dir, "base.png") || render_png(&o, s, dir, "same.png");

    /* One patch (a low one, away from the bumps) up by a quarter of the range. */
    int p = 5 * PATCHES + 35;
    double keep = s->signal[p];
    s->signal[p] += 0.25 * (o.range_hi - o.range_lo);
    rc = rc || render_png(&o, s, dir, "patch.png");
    s->signal[p] = keep;

    /* A scattered particle moved by two pixels along x. */
    {
        char err[2048];
        struct taxis_renderer *r = taxis_renderer_create(&o, err, sizeof err);
        int left, top, side;
        if (!r) {
            fprintf(stderr, "golden_pairs: %s\n", err);
            return 1;
        }
        taxis_render_domain_rect(r, &left, &top, &side);
        taxis_renderer_free(r);
        size_t i = 200;
        double keepx = s->x[i];
        s->x[i] += 2.0 * (2.0 * s->half_width) / side;
        rc = rc || render_png(&o, s, dir, "moved.png");
        s->x[i] = keepx;
        printf("domain %d px wide: 2 px = %.5f domain units\n", side, 2.0 / side);
    }

    o.colormap = TAXIS_CMAP_MAGMA;
    rc = rc || render_png(&o, s, dir, "cmap.png");
    taxis_snapshot_free(s);
    return rc ? 1 : 0;
}
