/* test_render: the renderer checked on pixels of small frames (OSMesa):
 * heatmap colours, orientation, links (plain and across a periodic edge),
 * particle colours, overlays, shader errors, determinism. */
#include <math.h>
#include <omp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "render/renderer.h"
#include "render/colormap.h"
#include "model/snapshot.h"
#include "check.h"

#ifndef TAXIS_TEST_SHADER_DIR
#define TAXIS_TEST_SHADER_DIR "shaders"
#endif

#define N 128

static const uint8_t *pix(const uint8_t *rgba, int w, double x, double y)
{
    return rgba + ((size_t)(int)y * w + (size_t)(int)x) * 4;
}

static int near_rgb(const uint8_t *p, const uint8_t *q, int tol)
{
    return abs(p[0] - q[0]) <= tol && abs(p[1] - q[1]) <= tol && abs(p[2] - q[2]) <= tol;
}

static int is_white(const uint8_t *p) { return p[0] == 255 && p[1] == 255 && p[2] == 255; }

/* A uniform number in [0, 1) from a 64-bit LCG (the tests' fixed inputs). */
static double lcg_uniform(uint64_t *q)
{
    *q = *q * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(*q >> 11) / 9007199254740992.0;
}

static void base_options(struct taxis_render_options *o, unsigned layers)
{
    taxis_render_options_defaults(o);
    o->width = N;
    o->height = N;
    o->layers = layers;
}

static struct taxis_renderer *make(const struct taxis_render_options *o)
{
    char err[2048];
    struct taxis_renderer *r = taxis_renderer_create(o, err, sizeof err);
    if (!r) {
        fprintf(stderr, "test_render: renderer: %s\n", err);
        exit(1);
    }
    return r;
}

static const uint8_t *draw(struct taxis_renderer *r, const struct taxis_snapshot *s)
{
    char err[1024];
    const uint8_t *px = NULL;
    if (taxis_render_frame(r, s, &px, err, sizeof err) != 0) {
        fprintf(stderr, "test_render: frame: %s\n", err);
        exit(1);
    }
    return px;
}

static void test_heatmap(void)
{
    struct taxis_render_options o;
    base_options(&o, TAXIS_LAYER_SIGNAL);
    o.range_auto = 0;
    o.range_lo = 0.0;
    o.range_hi = 2.0;
    struct taxis_renderer *r = make(&o);
    printf("%s\n", taxis_renderer_gl_info(r));
    CHECKF(strstr(taxis_renderer_gl_info(r), "OSMesa") != NULL, "%s", taxis_renderer_gl_info(r));
    struct taxis_snapshot *s = taxis_snapshot_create(0, 4, 0);
    s->half_width = 0.5;
    /* iy = 3 is the top row: the cell (ix 0, iy 3) is the image's top-left. */
    s->signal[3 * 4 + 0] = 2.0;                 /* t = 1 */
    s->signal[0 * 4 + 3] = 2.0 * 128.0 / 255.0; /* t = 128/255, bottom-right */
    s->signal[0 * 4 + 0] = -5.0;                /* below range: clamped to t = 0 */
    const uint8_t *px = draw(r, s);
    uint8_t c1[3], c0[3], cm[3];
    taxis_render_colormap_rgb(TAXIS_CMAP_VIRIDIS, 1.0, c1);
    taxis_render_colormap_rgb(TAXIS_CMAP_VIRIDIS, 0.0, c0);
    taxis_render_colormap_rgb(TAXIS_CMAP_VIRIDIS, 128.0 / 255.0, cm);
    CHECKF(c1[0] == 253 && c1[1] == 231 && c1[2] == 37, "viridis(1) = %d,%d,%d", c1[0], c1[1], c1[2]);
    CHECKF(c0[0] == 68 && c0[1] == 1 && c0[2] == 84, "viridis(0) = %d,%d,%d", c0[0], c0[1], c0[2]);
    const uint8_t *p = pix(px, N, 16, 16);
    CHECKF(near_rgb(p, c1, 1), "top-left cell %d,%d,%d", p[0], p[1], p[2]);
    /* Whole cell flat (GL_NEAREST): its corners too. */
    CHECKF(near_rgb(pix(px, N, 1, 1), c1, 1) && near_rgb(pix(px, N, 30, 30), c1, 1), "cell flat");
    p = pix(px, N, 112, 112);
    CHECKF(near_rgb(p, cm, 2), "bottom-right cell %d,%d,%d vs %d,%d,%d", p[0], p[1], p[2], cm[0], cm[1],
           cm[2]);
    p = pix(px, N, 16, 112);
    CHECKF(near_rgb(p, c0, 1), "bottom-left cell (clamped) %d,%d,%d", p[0], p[1], p[2]);
    p = pix(px, N, 16, 80);
    CHECKF(near_rgb(p, c0, 1), "zero cell %d,%d,%d", p[0], p[1], p[2]);
    taxis_renderer_free(r);

    /* Density layer uses density_field, magma, auto range. */
    base_options(&o, TAXIS_LAYER_SIGNAL | TAXIS_LAYER_DENSITY);
    o.colormap = TAXIS_CMAP_MAGMA;
    r = make(&o);
    memset(s->density_field, 0, 16 * sizeof(double));
    s->density_field[3 * 4 + 3] = 7.0; /* top-right: the maximum */
    s->density_field[0] = 3.5;         /* bottom-left: halfway */
    px = draw(r, s);
    taxis_render_colormap_rgb(TAXIS_CMAP_MAGMA, 1.0, c1);
    taxis_render_colormap_rgb(TAXIS_CMAP_MAGMA, 0.0, c0);
    taxis_render_colormap_rgb(TAXIS_CMAP_MAGMA, 0.5, cm);
    CHECKF(near_rgb(pix(px, N, 112, 16), c1, 1), "density max top-right");
    CHECKF(near_rgb(pix(px, N, 48, 48), c0, 1), "density min");
    CHECKF(near_rgb(pix(px, N, 16, 112), cm, 3), "density half");
    taxis_renderer_free(r);

    /* Log scale: 1, 10, 100 auto -> t = 0, 0.5, 1. */
    base_options(&o, TAXIS_LAYER_SIGNAL);
    o.scale = TAXIS_SCALE_LOG;
    r = make(&o);
    for (int k = 0; k < 16; k++) s->signal[k] = 10.0;
    s->signal[0] = 1.0;
    s->signal[15] = 100.0;
    px = draw(r, s);
    taxis_render_colormap_rgb(TAXIS_CMAP_VIRIDIS, 0.5, cm);
    taxis_render_colormap_rgb(TAXIS_CMAP_VIRIDIS, 1.0, c1);
    CHECKF(near_rgb(pix(px, N, 48, 48), cm, 3), "log middle");
    CHECKF(near_rgb(pix(px, N, 112, 16), c1, 1), "log max");
    taxis_renderer_free(r);
    taxis_snapshot_free(s);
}

static void test_particles(void)
{
    struct taxis_render_options o;
    base_options(&o, TAXIS_LAYER_PARTICLES);
    o.color_by = TAXIS_COLOR_SINGLE;
    o.particle_rgb[0] = 1.0;
    o.particle_rgb[1] = 0.0;
    o.particle_rgb[2] = 0.0;
    o.particle_radius = 0.06; /* 7.68 px at 128 px for 2a = 1 */
    struct taxis_renderer *r = make(&o);
    struct taxis_snapshot *s = taxis_snapshot_create(1, 4, 0);
    s->half_width = 0.5;
    s->x[0] = -0.35;
    s->y[0] = 0.35; /* near the top-left */
    const uint8_t *px = draw(r, s);
    double x, y;
    taxis_render_domain_to_pixel(r, s->x[0], s->y[0], s->half_width, &x, &y);
    CHECKF(fabs(x - 19.2) < 0.01 && fabs(y - 19.2) < 0.01, "domain_to_pixel %g %g", x, y);
    const uint8_t *p = pix(px, N, x, y);
    CHECKF(p[0] > 200 && p[1] < 60 && p[2] < 60, "particle pixel %d,%d,%d", p[0], p[1], p[2]);
    CHECKF(is_white(pix(px, N, x, N - y)), "vertical mirror must stay background");
    CHECKF(is_white(pix(px, N, N - x, y)), "horizontal mirror must stay background");
    CHECKF(is_white(pix(px, N, x + 12, y)), "outside the disc");
    CHECKF(!is_white(pix(px, N, x + 6, y)), "inside the disc edge");
    taxis_renderer_free(r);

    /* Colour by structure and by state. */
    base_options(&o, TAXIS_LAYER_PARTICLES);
    o.particle_radius = 0.05;
    o.color_by = TAXIS_COLOR_STRUCTURE;
    r = make(&o);
    struct taxis_snapshot *t = taxis_snapshot_create(2, 4, 0);
    t->half_width = 0.5;
    t->x[0] = -0.25;
    t->y[0] = 0.0;
    t->structure[0] = 5;
    t->state[0] = 1;
    t->x[1] = 0.25;
    t->y[1] = 0.0;
    t->structure[1] = -1;
    t->state[1] = 0;
    px = draw(r, t);
    uint8_t c5[3], cn[3];
    taxis_render_structure_rgb(5, c5);
    taxis_render_structure_rgb(-1, cn);
    CHECKF(near_rgb(pix(px, N, 32, 64), c5, 1), "structure 5 colour");
    CHECKF(near_rgb(pix(px, N, 96, 64), cn, 1), "no structure = grey");
    taxis_renderer_free(r);
    o.color_by = TAXIS_COLOR_STATE;
    r = make(&o);
    px = draw(r, t);
    const uint8_t *pa = pix(px, N, 32, 64), *pb = pix(px, N, 96, 64);
    CHECKF(abs(pa[0] - pb[0]) + abs(pa[1] - pb[1]) + abs(pa[2] - pb[2]) > 150,
           "state colours distinct: %d,%d,%d vs %d,%d,%d", pa[0], pa[1], pa[2], pb[0], pb[1], pb[2]);
    taxis_renderer_free(r);
    taxis_snapshot_free(t);
    taxis_snapshot_free(s);
}

static void test_links(enum taxis_link_path path)
{
    struct taxis_render_options o;
    base_options(&o, TAXIS_LAYER_LINKS);
    o.link_width = 2.0;
    o.link_raster = path;
    struct taxis_renderer *r = make(&o);
    struct taxis_snapshot *s = taxis_snapshot_create(2, 4, 1);
    s->half_width = 0.5;
    s->x[0] = -0.3;
    s->y[0] = -0.2;
    s->x[1] = 0.3;
    s->y[1] = 0.2;
    s->nlinks = 1;
    s->link_i[0] = 0;
    s->link_j[0] = 1;
    s->link_w[0] = 0.7;
    const uint8_t *px = draw(r, s);
    /* The segment's centre line passes through the corner of pixel (64, 64):
     * the darkest pixel around it is black (the heaviest link, greys). */
    int darkest = 255;
    for (int dy = -1; dy <= 1; dy++)
        for (int dx = -1; dx <= 1; dx++)
            if (pix(px, N, 64 + dx, 64 + dy)[0] < darkest) darkest = pix(px, N, 64 + dx, 64 + dy)[0];
    CHECKF(darkest < 20, "heaviest link black at its midpoint: %d", darkest);
    double x, y;
    taxis_render_domain_to_pixel(r, 0.15, 0.1, 0.5, &x, &y);
    CHECKF(pix(px, N, x, y)[0] < 60, "link at 3/4: %d", pix(px, N, x, y)[0]);
    CHECKF(is_white(pix(px, N, 64, 30)), "off the link");
    CHECKF(is_white(pix(px, N, 64, 70)), "3 px below the midpoint");

    /* Across the periodic edge: the minimum image goes through x = +-a. */
    s->x[0] = -0.45;
    s->y[0] = 0.0;
    s->x[1] = 0.45;
    s->y[1] = 0.0;
    s->periodic = 1;
    px = draw(r, s);
    int mid_dark = 0;
    for (int i = 20; i < 108; i++) mid_dark += !is_white(pix(px, N, i, 64));
    CHECKF(mid_dark == 0, "periodic link must not cross the frame middle (%d dark)", mid_dark);
    CHECKF(pix(px, N, 2, 64)[0] < 60, "left edge piece: %d", pix(px, N, 2, 64)[0]);
    CHECKF(pix(px, N, 125, 64)[0] < 60, "right edge piece: %d", pix(px, N, 125, 64)[0]);
    s->periodic = 0;
    px = draw(r, s);
    CHECKF(pix(px, N, 64, 64)[0] < 60, "non-periodic: the same link crosses the middle");
    taxis_renderer_free(r);
    taxis_snapshot_free(s);
}

static void test_overlays(void)
{
    struct taxis_render_options o;
    base_options(&o, TAXIS_LAYER_SIGNAL | TAXIS_LAYER_PARTICLES | TAXIS_LAYER_OVERLAYS);
    o.width = 320;
    o.height = 240;
    struct taxis_renderer *r = make(&o);
    struct taxis_snapshot *s = taxis_snapshot_create(1, 8, 0);
    s->half_width = 0.5;
    s->step = 42;
    s->structures = 3;
    for (int k = 0; k < 64; k++) s->signal[k] = k;
    const uint8_t *px = draw(r, s);
    int left, top, side;
    taxis_render_domain_rect(r, &left, &top, &side);
    CHECKF(left >= 0 && top > 0 && side > 100 && left + side < o.width - 40 && top + side <= o.height,
           "layout %d %d %d", left, top, side);
    /* Colorbar: right of the domain, within its rows. */
    int bar = 0;
    for (int x = left + side + 4; x < o.width; x++) bar += !is_white(pix(px, o.width, x, top + side / 2));
    CHECKF(bar >= 8, "colorbar row: %d non-background pixels", bar);
    /* Text above the domain (the step line). */
    int ink = 0;
    for (int y = 0; y < top - 1; y++)
        for (int x = left; x < left + side / 2; x++) ink += pix(px, o.width, x, y)[0] < 128;
    CHECKF(ink > 20, "title text pixels: %d", ink);
    CHECKF(is_white(pix(px, o.width, 0, 0)), "background corner");
    /* The heatmap stays inside its square. */
    CHECKF(!is_white(pix(px, o.width, left + 2, top + 2)), "heatmap inside");
    taxis_renderer_free(r);
    taxis_snapshot_free(s);
}

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    if (f) {
        fputs(text, f);
        fclose(f);
    }
}

static void copy_file(const char *from, const char *to)
{
    FILE *a = fopen(from, "rb"), *b = fopen(to, "wb");
    char buf[4096];
    size_t n;
    while (a && b && (n = fread(buf, 1, sizeof buf, a)) > 0) fwrite(buf, 1, n, b);
    if (a) fclose(a);
    if (b) fclose(b);
}

static void test_shader_errors(void)
{
    char err[4096];
    struct taxis_render_options o;
    base_options(&o, TAXIS_LAYER_PARTICLES);
    o.shader_dir = "/nonexistent-taxis-shaders";
    struct taxis_renderer *r = taxis_renderer_create(&o, err, sizeof err);
    CHECKF(r == NULL, "missing shader dir must fail");
    CHECKF(strstr(err, "heatmap.vert") != NULL, "err names the shader: %s", err);
    taxis_renderer_free(r);

    /* A compile error names the file and carries GL's log. */
    char dir[256], from[512], to[512];
    snprintf(dir, sizeof dir, "/tmp/taxis_test_shaders_%ld", (long)getpid());
    mkdir(dir, 0700);
    const char *names[] = { "heatmap.vert", "heatmap.frag", "points.vert", "links.vert",
                            "links.frag",   "overlay.vert", "overlay.frag" };
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        snprintf(from, sizeof from, "%s/%s", TAXIS_TEST_SHADER_DIR, names[i]);
        snprintf(to, sizeof to, "%s/%s", dir, names[i]);
        copy_file(from, to);
    }
    snprintf(to, sizeof to, "%s/points.frag", dir);
    write_file(to, "#version 330 core\nout vec4 frag;\nvoid main() { frag = undefined_thing; }\n");
    o.shader_dir = dir;
    r = taxis_renderer_create(&o, err, sizeof err);
    CHECKF(r == NULL, "broken shader must fail");
    CHECKF(strstr(err, "points.frag") && strstr(err, "compile") && strstr(err, "undefined_thing"), "err: %s",
           err);
    CHECKF(!strchr(err, '\n'), "GL's log is one line of the message: %s", err);
    taxis_renderer_free(r);
    /* the check a run makes before it writes: the same answer, no renderer */
    CHECKF(taxis_renderer_check_shaders(&o, err, sizeof err) == TAXIS_SHADERS_BAD &&
               strstr(err, "points.frag") && strstr(err, "undefined_thing"),
           "check of a broken shader: %s", err);
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        snprintf(to, sizeof to, "%s/%s", dir, names[i]);
        remove(to);
    }
    snprintf(to, sizeof to, "%s/points.frag", dir);
    remove(to);
    rmdir(dir);

    o.shader_dir = NULL;
    CHECKF(taxis_renderer_check_shaders(&o, err, sizeof err) == 0, "check of the built-in shaders: %s", err);
    setenv("TAXIS_GL_BACKEND", "vulkan", 1);
    r = taxis_renderer_create(&o, err, sizeof err);
    CHECKF(r == NULL && strstr(err, "TAXIS_GL_BACKEND"), "bad backend env: %s", err);
    taxis_renderer_free(r);
    CHECKF(taxis_renderer_check_shaders(&o, err, sizeof err) == -1 && strstr(err, "TAXIS_GL_BACKEND"),
           "check without a context: %s", err);
    unsetenv("TAXIS_GL_BACKEND");
}

/* The CPU link raster and GL lines draw the same picture: 300 links of all
 * directions and weights (some across the periodic edge) over a heatmap.
 * Measured: 384 of the 40000 pixels differ by more than 2 levels, 123 by
 * more than 48, most within 3 px of a link end (GL's end caps follow its
 * line rasteriser); the bounds below leave twice that room. */
static void test_link_paths_agree(void)
{
    struct taxis_render_options o;
    base_options(&o, TAXIS_LAYER_SIGNAL | TAXIS_LAYER_LINKS);
    o.width = 200;
    o.height = 200;
    o.link_colormap = TAXIS_CMAP_VIRIDIS;
    struct taxis_snapshot *s = taxis_snapshot_create(301, 16, 300);
    s->half_width = 0.5;
    s->periodic = 1;
    for (int k = 0; k < 256; k++) s->signal[k] = (k * 13) % 7;
    for (size_t i = 0; i < 301; i++) {
        s->x[i] = -0.5 + fmod(0.6180339887 * i, 1.0);
        s->y[i] = -0.5 + fmod(0.7548776662 * i, 1.0);
    }
    for (size_t k = 0; k < 300; k++) {
        s->link_i[k] = (int)k;
        s->link_j[k] = (int)((k * 7 + 3) % 301);
        s->link_w[k] = 1.0 + (double)(k % 10);
    }
    s->nlinks = 300;
    size_t np = (size_t)o.width * o.height, far = 0, differ = 0;
    uint8_t *cpu = malloc(np * 4);
    o.link_raster = TAXIS_LINK_RASTER_CPU;
    struct taxis_renderer *r = make(&o);
    memcpy(cpu, draw(r, s), np * 4);
    taxis_renderer_free(r);
    o.link_raster = TAXIS_LINK_RASTER_GL;
    r = make(&o);
    const uint8_t *gl = draw(r, s);
    for (size_t k = 0; k < np; k++) {
        int d = 0;
        for (int c = 0; c < 3; c++) {
            int e = abs((int)cpu[4 * k + c] - (int)gl[4 * k + c]);
            if (e > d) d = e;
        }
        differ += d > 2;
        far += d > 48;
    }
    printf("link paths: %zu of %zu pixels differ by > 2, %zu by > 48\n", differ, np, far);
    CHECKF(differ < np / 50, "cpu and gl link layers: %zu of %zu pixels differ by > 2", differ, np);
    CHECKF(far < np / 200, "cpu and gl link layers: %zu pixels differ by > 48", far);
    /* and the links are there: the frame is not just the heatmap */
    o.layers = TAXIS_LAYER_SIGNAL;
    taxis_renderer_free(r);
    r = make(&o);
    const uint8_t *bare = draw(r, s);
    size_t changed = 0;
    for (size_t k = 0; k < np; k++) changed += memcmp(bare + 4 * k, cpu + 4 * k, 3) != 0;
    CHECKF(changed > np / 10, "links changed only %zu pixels", changed);
    taxis_renderer_free(r);
    free(cpu);
    taxis_snapshot_free(s);
}

static void test_deterministic(void)
{
    struct taxis_render_options o;
    base_options(&o, TAXIS_LAYER_SIGNAL | TAXIS_LAYER_LINKS | TAXIS_LAYER_PARTICLES | TAXIS_LAYER_OVERLAYS);
    o.width = 200;
    o.height = 150;
    struct taxis_renderer *r = make(&o);
    struct taxis_snapshot *s = taxis_snapshot_create(50, 10, 49);
    s->half_width = 1.0;
    s->periodic = 1;
    for (size_t i = 0; i < 50; i++) {
        s->x[i] = -0.95 + 0.038 * i;
        s->y[i] = sin(0.3 * i) * 0.9;
        s->structure[i] = (int)(i / 10);
        s->u[i] = (double)i;
        if (i) {
            s->link_i[i - 1] = (int)i - 1;
            s->link_j[i - 1] = (int)i;
            s->link_w[i - 1] = i;
        }
    }
    s->nlinks = 49;
    for (int k = 0; k < 100; k++) s->signal[k] = (k * 37) % 11;
    size_t bytes = (size_t)o.width * o.height * 4;
    uint8_t *first = malloc(bytes);
    memcpy(first, draw(r, s), bytes);
    const uint8_t *second = draw(r, s);
    CHECKF(memcmp(first, second, bytes) == 0, "two draws of one snapshot differ");
    for (size_t k = 0; k < (size_t)o.width * o.height; k++)
        if (second[4 * k + 3] != 255) {
            CHECKF(0, "alpha not opaque at pixel %zu: %d", k, second[4 * k + 3]);
            break;
        }
    free(first);
    taxis_renderer_free(r);
    taxis_snapshot_free(s);
}

/* Draws s with culling and with the option no_cull, on both link and
 * both particle paths: the frames must be equal to the byte; returns how many particles
 * and link pieces the culled frames left out (the smaller of the paths that
 * cull them). */
static void cull_compare(const char *what, const struct taxis_snapshot *s, double radius, size_t *culled_p,
                         size_t *culled_l)
{
    const enum taxis_link_path paths[2] = { TAXIS_LINK_RASTER_CPU, TAXIS_LINK_RASTER_GL };
    *culled_p = *culled_l = (size_t)-1;
    for (int p = 0; p < 4; p++) {
        struct taxis_render_options o;
        base_options(&o, TAXIS_LAYER_SIGNAL | TAXIS_LAYER_LINKS | TAXIS_LAYER_PARTICLES);
        o.width = 240;
        o.height = 200;
        o.particle_radius = radius;
        o.link_raster = paths[p & 1];
        o.particle_raster = paths[p >> 1];
        size_t bytes = (size_t)o.width * o.height * 4, cp = 0, cl = 0, diff = 0;
        uint8_t *culled = malloc(bytes);
        o.no_cull = 0;
        struct taxis_renderer *r = make(&o);
        memcpy(culled, draw(r, s), bytes);
        taxis_render_culled(r, &cp, &cl);
        taxis_renderer_free(r);
        o.no_cull = 1;
        r = make(&o);
        const uint8_t *all = draw(r, s);
        size_t cp0 = 1, cl0 = 1;
        taxis_render_culled(r, &cp0, &cl0);
        o.no_cull = 0;
        for (size_t k = 0; k < bytes; k++) diff += culled[k] != all[k];
        printf("culling, %s (%s links, %s particles): %zu particles, %zu link pieces left out; "
               "%zu bytes differ\n",
               what, p & 1 ? "gl" : "cpu", p >> 1 ? "gl" : "cpu", cp, cl, diff);
        CHECKF(cp0 == 0 && cl0 == 0, "no_cull still culled %zu, %zu", cp0, cl0);
        CHECKF(diff == 0, "%s: culled frame differs from the full one in %zu bytes", what, diff);
        /* culling runs only where GL draws: links on the GL line path,
         * particles wherever GL draws points or lines (the CPU rasters
         * draw a disc or a short link in about the time the test takes) */
        if (!(p & 1)) CHECKF(cl == 0, "%s: CPU links culled (%zu)", what, cl);
        if (p == 0) CHECKF(cp == 0, "%s: all on the CPU, yet %zu particles culled", what, cp);
        if (p != 0 && cp < *culled_p) *culled_p = cp;
        if ((p & 1) && cl < *culled_l) *culled_l = cl;
        taxis_renderer_free(r);
        free(culled);
    }
}

/* Culling hidden particles and links leaves the frame unchanged to the
 * byte: (1) a dense clump (most discs and links inside it hidden) with
 * links leaving it, some across the periodic edge; (2) a lattice of discs
 * with gaps between their opaque interiors, linked to their neighbours,
 * so that links run hidden under discs and show in the gaps. */
static void test_culling_exact(void)
{
    const size_t n = 3000, nl = 4000;
    struct taxis_snapshot *s = taxis_snapshot_create(n, 16, nl);
    s->half_width = 0.5;
    s->periodic = 1;
    for (int k = 0; k < 256; k++) s->signal[k] = (k * 13) % 7;
    uint64_t q = 12345;
    for (size_t i = 0; i < n; i++) {
        double u = lcg_uniform(&q), v = lcg_uniform(&q);
        if (i < 2400) { /* the clump, around a corner of the torus */
            s->x[i] = fmod(0.43 + 0.12 * u + 0.5, 1.0) - 0.5;
            s->y[i] = fmod(0.44 + 0.12 * v + 0.5, 1.0) - 0.5;
        } else {
            s->x[i] = u - 0.5;
            s->y[i] = v - 0.5;
        }
        s->structure[i] = (int)(i % 7);
        s->u[i] = (double)(i % 50);
    }
    for (size_t k = 0; k < nl; k++) {
        s->link_i[k] = (int)(k % n);
        s->link_j[k] = (int)(k < 3500 ? (k * 7 + 1) % 2400 : (k * 11 + 5) % n);
        s->link_w[k] = 1.0 + (double)(k % 13);
    }
    s->nlinks = nl;
    size_t cp, cl;
    cull_compare("clump", s, 0.015, &cp, &cl);
    CHECKF(cp > n / 4 && cl > nl / 4, "clump: culling left out only %zu particles, %zu links", cp, cl);
    taxis_snapshot_free(s);

    /* lattice: discs of 3 px (opaque inside 2.25 px), rows and columns 1.3
     * radii apart on the left half (discs overlap: links hidden) and 2.3
     * radii on the right (gaps: links show between discs), each linked to
     * its right, upper and diagonal neighbours, slightly jittered so that
     * lines fall at every phase */
    const int g = 28;
    const double sp = 0.0345, rad = 0.015;
    s = taxis_snapshot_create((size_t)(g * g), 16, (size_t)(3 * g * g));
    s->half_width = 0.5;
    s->periodic = 0;
    for (int k = 0; k < 256; k++) s->signal[k] = (k * 5) % 9;
    size_t m = 0;
    for (int iy = 0; iy < g; iy++)
        for (int ix = 0; ix < g; ix++) {
            size_t i = (size_t)(iy * g + ix);
            const double c = ix < g / 2 ? 0.0195 : sp;
            const double x0 = ix < g / 2 ? 0.0 : 0.0195 * (g / 2) - sp * (g / 2);
            s->x[i] = -0.48 + x0 + c * ix + 0.002 * sin(1.7 * (double)i);
            s->y[i] = -0.48 + (ix < g / 2 ? 0.0195 : sp) * iy + 0.002 * cos(2.3 * (double)i);
            s->structure[i] = (int)(i % 5);
            if (ix + 1 < g) {
                s->link_i[m] = (int)i;
                s->link_j[m] = (int)i + 1;
                s->link_w[m++] = 1.0 + (double)(i % 4);
            }
            if (iy + 1 < g) {
                s->link_i[m] = (int)i;
                s->link_j[m] = (int)i + g;
                s->link_w[m++] = 2.0;
            }
            if (ix + 1 < g && iy + 1 < g) {
                s->link_i[m] = (int)i;
                s->link_j[m] = (int)i + g + 1;
                s->link_w[m++] = 3.0;
            }
        }
    s->nlinks = m;
    cull_compare("lattice", s, rad, &cp, &cl);
    CHECKF(cl > 0, "lattice: no link left out (the test would not see a wrong footprint)");
    taxis_snapshot_free(s);
}

/* The domain composited on the CPU (the OSMesa default) against the
 * heatlayer pass in GL (compose = gl): heatmap cells of many
 * colours under links and discs that cover only some of the rows, with
 * and without overlays, log and linear scales, an odd frame size and cells
 * that do not divide the domain evenly. */
static void test_compose_paths(void)
{
    const size_t n = 400, nl = 600;
    struct taxis_snapshot *s = taxis_snapshot_create(n, 23, nl);
    s->half_width = 0.5;
    s->periodic = 1;
    for (int k = 0; k < 23 * 23; k++) s->signal[k] = 0.01 + (double)((k * 37) % 101);
    uint64_t q = 99;
    for (size_t i = 0; i < n; i++) {
        double u = lcg_uniform(&q), v = lcg_uniform(&q);
        s->x[i] = u - 0.5;
        s->y[i] = 0.1 + 0.35 * v; /* the upper part only: the layer's rows stop */
        s->structure[i] = (int)(i % 5);
        s->u[i] = (double)(i % 30);
    }
    for (size_t k = 0; k < nl; k++) {
        s->link_i[k] = (int)(k % n);
        s->link_j[k] = (int)((k * 7 + 3) % n);
        s->link_w[k] = 1.0 + (double)(k % 9);
    }
    s->nlinks = nl;
    const int sizes[3][2] = { { 200, 200 }, { 321, 241 }, { 160, 120 } };
    for (int c = 0; c < 3; c++) {
        struct taxis_render_options o;
        base_options(&o, TAXIS_LAYER_SIGNAL | TAXIS_LAYER_LINKS | TAXIS_LAYER_PARTICLES |
                             (c != 2 ? TAXIS_LAYER_OVERLAYS : 0));
        o.width = sizes[c][0];
        o.height = sizes[c][1];
        o.scale = c == 1 ? TAXIS_SCALE_LINEAR : TAXIS_SCALE_LOG;
        o.particle_radius = 0.008;
        size_t bytes = (size_t)o.width * o.height * 4, diff = 0, big = 0;
        o.compose = TAXIS_COMPOSE_GL;
        struct taxis_renderer *r = make(&o);
        uint8_t *ref = malloc(bytes);
        memcpy(ref, draw(r, s), bytes);
        taxis_renderer_free(r);
        o.compose = TAXIS_COMPOSE_CPU;
        r = make(&o);
        const uint8_t *px = draw(r, s);
        o.compose = TAXIS_COMPOSE_AUTO;
        for (size_t k = 0; k < bytes; k++) {
            int d = abs((int)px[k] - (int)ref[k]);
            diff += d != 0;
            big += d > 1;
        }
        printf("compose %dx%d: %zu bytes differ from the GL pass, %zu by more than 1\n", o.width, o.height,
               diff, big);
        CHECKF(big == 0, "CPU composite %dx%d: %zu bytes differ from GL's by more than 1", o.width, o.height,
               big);
        /* and it did draw the domain: a pixel of the heatmap is not white */
        int left, top, side;
        taxis_render_domain_rect(r, &left, &top, &side);
        CHECKF(!is_white(pix(px, o.width, left + side / 2, top + side - 2)), "CPU composite: domain drawn");
        taxis_renderer_free(r);
        free(ref);
    }
    taxis_snapshot_free(s);
}

/* A frame big enough for the renderer's parallel passes (band binning,
 * the occlusion pass's set-up, the particle list, the composite: 30000
 * agents and links) gives the same bytes on 1 and 2 threads, culling on
 * and off alike. */
static void test_threads_big(void)
{
    const size_t n = 30000;
    struct taxis_snapshot *s = taxis_snapshot_create(n, 40, n);
    s->half_width = 0.5;
    s->periodic = 1;
    for (int k = 0; k < 1600; k++) s->signal[k] = 0.1 + (k * 13) % 17;
    uint64_t q = 7;
    for (size_t i = 0; i < n; i++) {
        double u = lcg_uniform(&q), v = lcg_uniform(&q);
        s->x[i] = i % 3 ? u - 0.5 : 0.2 * u; /* a third in a denser patch */
        s->y[i] = i % 3 ? v - 0.5 : 0.2 * v - 0.3;
        s->structure[i] = (int)(i % 11);
        s->u[i] = (double)(i % 40);
        s->link_i[i] = (int)i;
        s->link_j[i] = (int)((i * 7 + 1) % n);
        s->link_w[i] = 1.0 + (double)(i % 5);
    }
    s->nlinks = n;
    struct taxis_render_options o;
    base_options(&o, TAXIS_LAYER_SIGNAL | TAXIS_LAYER_LINKS | TAXIS_LAYER_PARTICLES | TAXIS_LAYER_OVERLAYS);
    o.width = 400;
    o.height = 360;
    o.particle_radius = 0.004;
    const size_t bytes = (size_t)o.width * o.height * 4;
    uint8_t *one = malloc(bytes);
    for (int cull = 0; cull < 2; cull++) {
        o.no_cull = !cull;
        struct taxis_renderer *r = make(&o);
        omp_set_num_threads(1);
        memcpy(one, draw(r, s), bytes);
        omp_set_num_threads(2);
        const uint8_t *two = draw(r, s);
        size_t diff = 0;
        for (size_t k = 0; k < bytes; k++) diff += one[k] != two[k];
        CHECKF(diff == 0, "30000 agents (culling %s): 1 and 2 threads differ in %zu bytes",
               cull ? "on" : "off", diff);
        taxis_renderer_free(r);
    }
    free(one);
    taxis_snapshot_free(s);
}

/* The paths layer: a trail of three points in its structure's colour
 * (the colormap's), nothing off it, and its step across a periodic edge
 * left out. */
static void test_paths(void)
{
    struct taxis_render_options o;
    base_options(&o, TAXIS_LAYER_PATHS);
    struct taxis_renderer *r = make(&o);
    struct taxis_snapshot *s = taxis_snapshot_create(1, 4, 0);
    s->half_width = 0.5;
    s->periodic = 1;
    CHECK(taxis_snapshot_reserve_paths(s, 1, 4) == 0);
    const double tx[4] = { -0.3, 0.0, 0.3, -0.45 }, ty[4] = { -0.2, -0.2, 0.2, 0.2 };
    memcpy(s->path_x, tx, sizeof tx);
    memcpy(s->path_y, ty, sizeof ty);
    s->npaths = 1;
    s->path_start[0] = 0;
    s->path_start[1] = 4;
    s->path_structure[0] = 7;
    uint8_t want[3];
    taxis_structure_color(7, want);
    const uint8_t *px = draw(r, s);
    double x, y;
    taxis_render_domain_to_pixel(r, -0.15, -0.2, 0.5, &x, &y); /* on the first step */
    int full = 0;
    for (int dy = -1; dy <= 1; dy++) full += near_rgb(pix(px, N, x, y + dy), want, 2);
    CHECKF(full >= 1, "trail at (-0.15, -0.2) in structure 7's colour %d %d %d: got %d %d %d", want[0],
           want[1], want[2], pix(px, N, x, y)[0], pix(px, N, x, y)[1], pix(px, N, x, y)[2]);
    taxis_render_domain_to_pixel(r, 0.15, 0.0, 0.5, &x, &y); /* on the second */
    CHECKF(!is_white(pix(px, N, x, y)), "trail at (0.15, 0)");
    taxis_render_domain_to_pixel(r, 0.0, 0.2, 0.5, &x, &y); /* the third, across the edge: none */
    CHECKF(is_white(pix(px, N, x, y)), "the step across the periodic edge is left out");
    taxis_render_domain_to_pixel(r, 0.0, 0.3, 0.5, &x, &y);
    CHECKF(is_white(pix(px, N, x, y)), "off the trail");
    s->npaths = 0;
    px = draw(r, s);
    int drawn = 0;
    for (size_t k = 0; k < (size_t)N * N; k++) drawn += !is_white(px + 4 * k);
    CHECKF(drawn == 0, "no trail: nothing drawn (%d pixels)", drawn);
    s->npaths = 1;
    /* links and particles in GL: the trails still have their raster */
    taxis_renderer_free(r);
    o.layers = TAXIS_LAYER_PATHS | TAXIS_LAYER_LINKS | TAXIS_LAYER_PARTICLES;
    o.link_raster = o.particle_raster = TAXIS_LINK_RASTER_GL;
    r = make(&o);
    px = draw(r, s);
    taxis_render_domain_to_pixel(r, -0.15, -0.2, 0.5, &x, &y);
    full = 0;
    for (int dy = -1; dy <= 1; dy++) full += near_rgb(pix(px, N, x, y + dy), want, 2);
    CHECKF(full >= 1, "trail with links and particles in GL");
    taxis_renderer_free(r);
    taxis_snapshot_free(s);
}

int main(void)
{
    test_heatmap();
    test_particles();
    test_links(TAXIS_LINK_RASTER_CPU);
    test_links(TAXIS_LINK_RASTER_GL);
    test_link_paths_agree();
    test_overlays();
    test_paths();
    test_shader_errors();
    test_deterministic();
    test_culling_exact();
    test_compose_paths();
    test_threads_big();
    if (check_failures) {
        fprintf(stderr, "test_render: %d failure(s)\n", check_failures);
        return 1;
    }
    printf("test_render: ok\n");
    return 0;
}
