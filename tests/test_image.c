/* test_image: PNG write/read round trips (RGB, RGBA, gray-16, palette),
 * atomic writes, and the comparison metrics on synthetic images. */
#include <math.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "taxis/image.h"
#include "check.h"


static void tmp_path(char *buf, size_t len, const char *name)
{
    snprintf(buf, len, "/tmp/taxis_test_image_%ld_%s", (long)getpid(), name);
}

static uint8_t *pattern(int w, int h, int channels)
{
    uint8_t *p = malloc((size_t)w * h * channels);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            uint8_t *q = p + ((size_t)y * w + x) * channels;
            q[0] = (uint8_t)(x * 7 + y);
            q[1] = (uint8_t)(y * 11);
            q[2] = (uint8_t)((x ^ y) * 5);
            if (channels == 4) q[3] = (uint8_t)(x + y);     /* must be dropped */
        }
    return p;
}

static void test_round_trip(void)
{
    char err[512], path[256], tmp[300];
    int w = 37, h = 23;
    uint8_t *rgb = pattern(w, h, 3), *rgba = pattern(w, h, 4);
    struct taxis_image img;
    for (int level = 1; level <= 9; level += 8) {
        tmp_path(path, sizeof path, "rgb.png");
        CHECKF(taxis_png_write_rgb(path, rgb, w, h, level, err, sizeof err) == 0, "%s", err);
        snprintf(tmp, sizeof tmp, "%s.tmp", path);
        CHECKF(access(tmp, F_OK) != 0, "%s left behind", tmp);
        CHECKF(taxis_png_read(path, &img, err, sizeof err) == 0, "%s", err);
        CHECKF(img.width == w && img.height == h, "size %dx%d", img.width, img.height);
        CHECKF(img.rgb && memcmp(img.rgb, rgb, (size_t)w * h * 3) == 0, "RGB level %d not exact", level);
        taxis_image_free(&img);
        remove(path);

        tmp_path(path, sizeof path, "rgba.png");
        CHECKF(taxis_png_write_rgba(path, rgba, w, h, level, err, sizeof err) == 0, "%s", err);
        CHECKF(taxis_png_read(path, &img, err, sizeof err) == 0, "%s", err);
        int same = img.rgb != NULL;
        for (int k = 0; same && k < w * h; k++)
            same = memcmp(img.rgb + 3 * k, rgba + 4 * k, 3) == 0;
        CHECKF(same, "RGBA level %d: RGB part not exact", level);
        taxis_image_free(&img);
        remove(path);
    }
    CHECKF(taxis_png_write_rgb("/nonexistent-dir/x.png", rgb, w, h, 1, err, sizeof err) == -1 &&
              strstr(err, "/nonexistent-dir/x.png"), "write to a missing dir: %s", err);
    CHECKF(taxis_png_read("/nonexistent-dir/x.png", &img, err, sizeof err) == -1, "read missing");
    free(rgb);
    free(rgba);
}

/* Write a PNG of another colour type with libpng directly. */
static void write_raw(const char *path, int w, int h, int color_type, int depth,
                      const uint8_t *rows_data, size_t stride)
{
    FILE *f = fopen(path, "wb");
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png_create_info_struct(png);
    if (setjmp(png_jmpbuf(png))) abort();
    png_init_io(png, f);
    png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, depth, color_type, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    if (color_type == PNG_COLOR_TYPE_PALETTE) {
        png_color pal[3] = { { 255, 0, 0 }, { 0, 255, 0 }, { 10, 20, 30 } };
        png_set_PLTE(png, info, pal, 3);
    }
    png_write_info(png, info);
    for (int y = 0; y < h; y++) png_write_row(png, (png_const_bytep)(rows_data + (size_t)y * stride));
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    fclose(f);
}

static void test_read_formats(void)
{
    char err[512], path[256];
    struct taxis_image img;
    /* 16-bit gray: 0x8000 -> 128 after stripping to 8 bits. */
    uint8_t g16[2 * 3 * 2] = { 0x80, 0x00, 0xff, 0xff, 0x00, 0x00, 0x10, 0x00, 0x20, 0x00, 0x30, 0x00 };
    tmp_path(path, sizeof path, "gray16.png");
    write_raw(path, 3, 2, PNG_COLOR_TYPE_GRAY, 16, g16, 6);
    CHECKF(taxis_png_read(path, &img, err, sizeof err) == 0, "%s", err);
    if (img.rgb) {
        CHECKF(img.rgb[0] == 128 && img.rgb[1] == 128 && img.rgb[2] == 128, "gray16 %d", img.rgb[0]);
        CHECKF(img.rgb[3] == 255 && img.rgb[6] == 0, "gray16 values");
        CHECKF(img.rgb[9] == 16 && img.rgb[15] == 48, "gray16 row 1");
    }
    taxis_image_free(&img);
    remove(path);
    /* Palette, 8-bit indices. */
    uint8_t idx[4] = { 0, 1, 2, 1 };
    tmp_path(path, sizeof path, "pal.png");
    write_raw(path, 2, 2, PNG_COLOR_TYPE_PALETTE, 8, idx, 2);
    CHECKF(taxis_png_read(path, &img, err, sizeof err) == 0, "%s", err);
    if (img.rgb) {
        CHECKF(img.rgb[0] == 255 && img.rgb[1] == 0 && img.rgb[4] == 255, "palette 0/1");
        CHECKF(img.rgb[6] == 10 && img.rgb[7] == 20 && img.rgb[8] == 30, "palette 2");
    }
    taxis_image_free(&img);
    remove(path);
}

static void test_compare(void)
{
    int w = 64, h = 64;
    struct taxis_image a = { w, h, pattern(w, h, 3) }, b = { w, h, pattern(w, h, 3) };
    struct taxis_diff_tolerance t;
    struct taxis_diff_result r;
    taxis_diff_tolerance_defaults(&t);
    CHECKF(t.min_psnr == 40.0 && t.min_ssim == 0.99 && t.pixel_threshold == 16 && t.max_fraction == 2e-5,
          "defaults");
    uint8_t *diff = malloc((size_t)w * h * 3);

    CHECKF(taxis_image_compare(&a, &b, &t, &r, diff) == 0, "compare identical");
    CHECKF(isinf(r.psnr) && r.psnr > 0, "psnr %g", r.psnr);
    CHECKF(r.ssim == 1.0, "ssim %g", r.ssim);
    CHECKF(r.max_diff == 0 && r.fraction == 0.0 && r.pass, "identical: max %d frac %g pass %d",
          r.max_diff, r.fraction, r.pass);

    /* One pixel, one channel, +100: max_diff and fraction exact, PSNR from
     * MSE = 100^2 / (3 N). */
    size_t k = (size_t)20 * w + 30;
    b.rgb[3 * k + 1] = (uint8_t)(a.rgb[3 * k + 1] < 128 ? a.rgb[3 * k + 1] + 100 : a.rgb[3 * k + 1] - 100);
    CHECKF(taxis_image_compare(&a, &b, &t, &r, diff) == 0, "compare one pixel");
    double psnr = 10.0 * log10(255.0 * 255.0 * 3.0 * w * h / 1e4);
    CHECKF(r.max_diff == 100, "max_diff %d", r.max_diff);
    CHECKF(r.fraction == 1.0 / (w * h), "fraction %.9g", r.fraction);
    CHECKF(fabs(r.psnr - psnr) < 1e-9, "psnr %.12g expected %.12g", r.psnr, psnr);
    CHECKF(r.ssim < 1.0 && r.ssim > 0.99, "ssim %g", r.ssim);
    CHECKF(!r.pass, "one pixel beyond the threshold fails the default fraction (1 of %d > 2e-5)", w * h);
    t.max_fraction = 1.0 / (w * h);
    taxis_image_compare(&a, &b, &t, &r, NULL);
    CHECKF(r.pass, "one pixel within max_fraction 1/N");
    taxis_diff_tolerance_defaults(&t);
    CHECKF(diff[3 * k] == 255 && diff[3 * k + 1] < 50, "diff pixel marked (%d,%d,%d)", diff[3 * k],
          diff[3 * k + 1], diff[3 * k + 2]);
    CHECKF(diff[0] == diff[1] && diff[1] == diff[2], "unchanged pixels grey in the diff");

    t.pixel_threshold = 100;
    taxis_image_compare(&a, &b, &t, &r, NULL);
    CHECKF(r.fraction == 0.0, "threshold is 'more than' (got %g)", r.fraction);

    /* Noise everywhere: fails the tolerance, SSIM well below 1. */
    taxis_diff_tolerance_defaults(&t);
    unsigned s = 12345;
    for (size_t i = 0; i < (size_t)w * h * 3; i++) {
        s = s * 1103515245u + 12345u;
        int v = a.rgb[i] + (int)((s >> 16) % 61) - 30;
        b.rgb[i] = (uint8_t)(v < 0 ? 0 : v > 255 ? 255 : v);
    }
    CHECKF(taxis_image_compare(&a, &b, &t, &r, NULL) == 0, "compare noisy");
    CHECKF(isfinite(r.psnr) && r.psnr < 30 && r.ssim < 0.95 && !r.pass, "noisy: psnr %g ssim %g pass %d",
          r.psnr, r.ssim, r.pass);

    struct taxis_image c = { w, h - 1, a.rgb };
    CHECKF(taxis_image_compare(&a, &c, &t, &r, NULL) == -1, "size mismatch");
    free(diff);
    free(a.rgb);
    free(b.rgb);
}

int main(void)
{
    test_round_trip();
    test_read_formats();
    test_compare();
    if (check_failures) {
        fprintf(stderr, "test_image: %d failure(s)\n", check_failures);
        return 1;
    }
    printf("test_image: ok\n");
    return 0;
}
