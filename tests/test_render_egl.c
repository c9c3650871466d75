/* test_render_egl: the EGL backend (surfaceless, FBO, flipped readback) must
 * render the same image as OSMesa. Exits 77 (skipped) when no EGL display
 * or desktop-GL context can be had on this machine. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "media/image.h"
#include "render/renderer.h"
#include "model/snapshot.h"

#define W 160
#define H 120

static struct taxis_snapshot *scene(void)
{
    struct taxis_snapshot *s = taxis_snapshot_create(60, 12, 59);
    s->half_width = 0.5;
    s->periodic = 1;
    s->step = 7;
    s->time = 0.007;
    s->structures = 2;
    for (size_t i = 0; i < 60; i++) {
        s->x[i] = -0.48 + 0.016 * i;
        s->y[i] = 0.4 * sin(0.2 * i) + 0.05;
        s->structure[i] = i < 30 ? 1 : 2;
        if (i) {
            s->link_i[i - 1] = (int)i - 1;
            s->link_j[i - 1] = (int)i;
            s->link_w[i - 1] = (double)(i % 7);
        }
    }
    s->link_j[58] = 0; /* one link across the periodic edge */
    s->nlinks = 59;
    for (int k = 0; k < 144; k++) s->signal[k] = (k % 12) * (k / 12);
    return s;
}

static int render(enum taxis_backend b, const struct taxis_snapshot *s, struct taxis_image *img, char *info,
                  size_t infolen, char *err, size_t errlen)
{
    struct taxis_render_options o;
    taxis_render_options_defaults(&o);
    o.width = W;
    o.height = H;
    o.backend = b;
    struct taxis_renderer *r = taxis_renderer_create(&o, err, errlen);
    if (!r) return -1;
    snprintf(info, infolen, "%s", taxis_renderer_gl_info(r));
    const uint8_t *px;
    if (taxis_render_frame(r, s, &px, err, errlen) != 0) {
        taxis_renderer_free(r);
        return -2;
    }
    img->width = W;
    img->height = H;
    img->rgb = malloc((size_t)W * H * 3);
    for (size_t k = 0; k < (size_t)W * H; k++) memcpy(img->rgb + 3 * k, px + 4 * k, 3);
    taxis_renderer_free(r);
    return 0;
}

int main(void)
{
    char err[2048], info[300];
    struct taxis_snapshot *s = scene();
    struct taxis_image a, b;
    if (render(TAXIS_BACKEND_OSMESA, s, &a, info, sizeof info, err, sizeof err) != 0) {
        fprintf(stderr, "test_render_egl: OSMesa: %s\n", err);
        return 1;
    }
    printf("%s\n", info);
    int rc = render(TAXIS_BACKEND_EGL, s, &b, info, sizeof info, err, sizeof err);
    if (rc == -1) {
        printf("test_render_egl: skipped: %s\n", err);
        return 77;
    }
    if (rc != 0) {
        fprintf(stderr, "test_render_egl: EGL frame: %s\n", err);
        return 1;
    }
    printf("%s\n", info);
    struct taxis_diff_tolerance t;
    struct taxis_diff_result r;
    taxis_diff_tolerance_defaults(&t);
    uint8_t *diff = malloc((size_t)W * H * 3);
    taxis_image_compare(&a, &b, &t, &r, diff);
    printf("EGL vs OSMesa: psnr %g dB, ssim %.6f, max diff %d, fraction %g, %s\n", r.psnr, r.ssim, r.max_diff,
           r.fraction, memcmp(a.rgb, b.rgb, (size_t)W * H * 3) == 0 ? "byte-equal" : "not byte-equal");
    if (!r.pass) {
        taxis_png_write_rgb("render_egl_osmesa.png", a.rgb, W, H, 1, err, sizeof err);
        taxis_png_write_rgb("render_egl_actual.png", b.rgb, W, H, 1, err, sizeof err);
        taxis_png_write_rgb("render_egl_diff.png", diff, W, H, 1, err, sizeof err);
        fprintf(stderr, "test_render_egl: EGL image differs (render_egl_*.png written)\n");
        return 1;
    }
    free(diff);
    taxis_image_free(&a);
    taxis_image_free(&b);
    taxis_snapshot_free(s);
    printf("test_render_egl: ok\n");
    return 0;
}
