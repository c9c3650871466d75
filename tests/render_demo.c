/* render_demo: writes an example frame (synthetic Gaussian-bump signal,
 * clustered agents with links, overlays), the README's example image; with
 * --bench it times the draw instead.
 *
 *   render_demo OUT.png [WIDTH HEIGHT]
 *   render_demo --bench AGENTS LINKS [WIDTH HEIGHT [FRAMES [LAYER_BITS]]]
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "media/image.h"
#include "render/renderer.h"
#include "model/snapshot.h"

static unsigned long long rng = 88172645463325252ULL;

static double uniform01(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return (double)(rng >> 11) / 9007199254740992.0;
}

static double gauss(void)
{
    double u = uniform01() + 1e-12, v = uniform01();
    return sqrt(-2.0 * log(u)) * cos(6.283185307179586 * v);
}

static double wrap(double x, double a) { return x - 2.0 * a * floor((x + a) / (2.0 * a)); }

/* n agents, a fraction of them in nclusters Gaussian clusters (one of them
 * straddling the periodic edge), the rest uniform; links between members of
 * the same cluster closer than link_r, capped at nlinks_max. */
static struct taxis_snapshot *make_scene(size_t n, int nclusters, size_t nlinks_max, int P)
{
    const double a = 0.5;
    struct taxis_snapshot *s = taxis_snapshot_create(n, P, nlinks_max);
    if (!s) return NULL;
    s->step = 1200;
    s->time = 1.2;
    s->half_width = a;
    s->periodic = 1;
    double cx[64], cy[64], cs[64];
    for (int c = 0; c < nclusters; c++) {
        cx[c] = -0.4 + 0.8 * uniform01();
        cy[c] = -0.4 + 0.8 * uniform01();
        cs[c] = 0.02 + 0.03 * uniform01();
    }
    if (nclusters > 0) {
        cx[0] = 0.49;
        cy[0] = 0.1;
    } /* across the right/left edge */
    size_t clustered = n * 7 / 10;
    for (size_t i = 0; i < n; i++) {
        int c = nclusters > 0 && i < clustered ? (int)(i % (size_t)nclusters) : -1;
        if (c >= 0) {
            s->x[i] = wrap(cx[c] + cs[c] * gauss(), a);
            s->y[i] = wrap(cy[c] + cs[c] * gauss(), a);
        } else {
            s->x[i] = -a + 2 * a * uniform01();
            s->y[i] = -a + 2 * a * uniform01();
        }
        s->structure[i] = c;
        s->state[i] = c >= 0;
        s->u[i] = c >= 0 ? 3.0 + uniform01() : 1.0 + uniform01();
    }
    /* Links: random pairs within a cluster, weight falling with distance.
     * Members of cluster c are the indices i < clustered with i % nclusters == c. */
    size_t m = 0;
    size_t per = nclusters > 0 ? clustered / (size_t)nclusters : 0;
    /* RENDER_DEMO_LINK_MAX=d caps link length (domain units; simulated links
     * join agents within a zone radius, far shorter than 2 cluster sizes). */
    double link_max = getenv("RENDER_DEMO_LINK_MAX") ? atof(getenv("RENDER_DEMO_LINK_MAX")) : 1e9;
    for (size_t tries = 0; per > 1 && m < nlinks_max && tries < 200 * nlinks_max; tries++) {
        size_t i = (size_t)(uniform01() * clustered);
        size_t j = (i % (size_t)nclusters) + (size_t)nclusters * (size_t)(uniform01() * per);
        if (i == j || j >= clustered) continue;
        double dx = s->x[j] - s->x[i], dy = s->y[j] - s->y[i];
        dx -= 2 * a * round(dx / (2 * a));
        dy -= 2 * a * round(dy / (2 * a));
        double d = sqrt(dx * dx + dy * dy);
        if (d > 2.0 * cs[s->structure[i]] || d > link_max) continue;
        s->link_i[m] = (int)i;
        s->link_j[m] = (int)j;
        s->link_w[m] = exp(-d / cs[s->structure[i]]);
        m++;
    }
    s->nlinks = m;
    s->structures = nclusters;
    /* Signal: a sum of periodic Gaussian bumps at the clusters. */
    for (int iy = 0; iy < P; iy++)
        for (int ix = 0; ix < P; ix++) {
            double x = -a + (ix + 0.5) * 2 * a / P, y = -a + (iy + 0.5) * 2 * a / P, v = 0.05;
            for (int c = 0; c < nclusters; c++) {
                double dx = x - cx[c], dy = y - cy[c];
                dx -= 2 * a * round(dx / (2 * a));
                dy -= 2 * a * round(dy / (2 * a));
                double w = 2.5 * cs[c];
                v += (1.0 + (c % 3)) * exp(-(dx * dx + dy * dy) / (2 * w * w));
            }
            s->signal[(size_t)iy * P + ix] = v;
            s->density_field[(size_t)iy * P + ix] = v * 10.0;
        }
    s->mean_density = 1.0;
    return s;
}

static double now_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
}

static double cpu_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static int bench(size_t n, size_t nlinks, int w, int h, int frames, unsigned layers)
{
    char err[2048];
    struct taxis_render_options o;
    taxis_render_options_defaults(&o);
    o.width = w;
    o.height = h;
    if (layers) o.layers = layers;
    /* Experiments: RENDER_DEMO_SHADERS=dir, RENDER_DEMO_RADIUS=r, RENDER_DEMO_LINK_WIDTH=w. */
    o.shader_dir = getenv("RENDER_DEMO_SHADERS");
    if (getenv("RENDER_DEMO_RADIUS")) o.particle_radius = atof(getenv("RENDER_DEMO_RADIUS"));
    if (getenv("RENDER_DEMO_LINK_WIDTH")) o.link_width = atof(getenv("RENDER_DEMO_LINK_WIDTH"));
    struct taxis_snapshot *s = make_scene(n, 40, nlinks, 100);
    struct taxis_renderer *r = taxis_renderer_create(&o, err, sizeof err);
    if (!s || !r) {
        fprintf(stderr, "render_demo: %s\n", r ? "out of memory" : err);
        return 1;
    }
    double *t = calloc((size_t)frames, sizeof *t), *c = calloc((size_t)frames, sizeof *c);
    const uint8_t *px;
    if (taxis_render_frame(r, s, &px, err, sizeof err) != 0) { /* shader JIT */
        fprintf(stderr, "render_demo: %s\n", err);
        return 1;
    }
    for (int f = 0; f < frames; f++) {
        for (size_t i = 0; i < n; i++) s->x[i] = wrap(s->x[i] + 1e-4, 0.5);
        s->step++;
        double t0 = now_ms(), c0 = cpu_ms();
        if (taxis_render_frame(r, s, &px, err, sizeof err) != 0) {
            fprintf(stderr, "render_demo: %s\n", err);
            return 1;
        }
        t[f] = now_ms() - t0;
        c[f] = cpu_ms() - c0;
    }
    /* RENDER_DEMO_SAVE=file.png keeps the last frame (to compare variants). */
    if (getenv("RENDER_DEMO_SAVE") &&
        taxis_png_write_rgba(getenv("RENDER_DEMO_SAVE"), px, w, h, 1, err, sizeof err) != 0)
        fprintf(stderr, "render_demo: %s\n", err);
    qsort(t, (size_t)frames, sizeof *t, cmp_double);
    qsort(c, (size_t)frames, sizeof *c, cmp_double);
    /* CPU time (all threads) is less sensitive than wall time to other
     * processes sharing the cores. */
    printf("%s\n%dx%d agents %zu links %zu: median %.1f ms (min %.1f, max %.1f) over %d frames;"
           " CPU median %.1f ms\n",
           taxis_renderer_gl_info(r), w, h, n, s->nlinks, t[frames / 2], t[0], t[frames - 1], frames,
           c[frames / 2]);
    free(t);
    free(c);
    taxis_renderer_free(r);
    taxis_snapshot_free(s);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc >= 4 && strcmp(argv[1], "--bench") == 0) {
        int w = argc > 5 ? atoi(argv[4]) : 1920, h = argc > 5 ? atoi(argv[5]) : 1080;
        int frames = argc > 6 ? atoi(argv[6]) : 20;
        unsigned layers = argc > 7 ? (unsigned)strtoul(argv[7], NULL, 0) : 0;
        return bench((size_t)atol(argv[2]), (size_t)atol(argv[3]), w, h, frames < 1 ? 1 : frames, layers);
    }
    if (argc != 2 && argc != 4) {
        fprintf(stderr, "usage: render_demo OUT.png [WIDTH HEIGHT]\n"
                        "       render_demo --bench AGENTS LINKS [WIDTH HEIGHT [FRAMES [LAYER_BITS]]]\n");
        return 2;
    }
    char err[2048];
    struct taxis_render_options o;
    taxis_render_options_defaults(&o);
    o.width = argc == 4 ? atoi(argv[2]) : 800;
    o.height = argc == 4 ? atoi(argv[3]) : 600;
    o.particle_radius = 0.005;
    struct taxis_snapshot *s = make_scene(600, 6, 1500, 100);
    struct taxis_renderer *r = taxis_renderer_create(&o, err, sizeof err);
    if (!s || !r) {
        fprintf(stderr, "render_demo: %s\n", r ? "out of memory" : err);
        return 1;
    }
    const uint8_t *px;
    if (taxis_render_frame(r, s, &px, err, sizeof err) != 0 ||
        taxis_png_write_rgba(argv[1], px, o.width, o.height, 6, err, sizeof err) != 0) {
        fprintf(stderr, "render_demo: %s\n", err);
        return 1;
    }
    printf("%s: %s\n", argv[1], taxis_renderer_gl_info(r));
    taxis_renderer_free(r);
    taxis_snapshot_free(s);
    return 0;
}
