/* test_image: PNG write/read round trips (RGB, RGBA, gray-16, palette),
 * atomic writes, and the comparison metrics on synthetic images. */
#include <math.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include "media/image.h"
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
            if (channels == 4) q[3] = (uint8_t)(x + y); /* must be dropped */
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
        for (int k = 0; same && k < w * h; k++) same = memcmp(img.rgb + 3 * k, rgba + 4 * k, 3) == 0;
        CHECKF(same, "RGBA level %d: RGB part not exact", level);
        taxis_image_free(&img);
        remove(path);
    }
    CHECKF(taxis_png_write_rgb("/nonexistent-dir/x.png", rgb, w, h, 1, err, sizeof err) == -1 &&
               strstr(err, "/nonexistent-dir/x.png"),
           "write to a missing dir: %s", err);
    CHECKF(taxis_png_read("/nonexistent-dir/x.png", &img, err, sizeof err) == -1, "read missing");
    free(rgb);
    free(rgba);
}

/* Write a PNG of another colour type with libpng directly. */
static void write_raw(const char *path, int w, int h, int color_type, int depth, const uint8_t *rows_data,
                      size_t stride)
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
    CHECKF(r.max_diff == 0 && r.fraction == 0.0 && r.pass, "identical: max %d frac %g pass %d", r.max_diff,
           r.fraction, r.pass);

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

static uint32_t crc32_of(const uint8_t *p, size_t n)
{
    uint32_t c = 0xffffffffu;
    for (size_t i = 0; i < n; i++) {
        c ^= p[i];
        for (int k = 0; k < 8; k++) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
    }
    return c ^ 0xffffffffu;
}

static void put32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v >> 24);
    p[1] = (uint8_t)(v >> 16);
    p[2] = (uint8_t)(v >> 8);
    p[3] = (uint8_t)v;
}

/* A 68-byte file whose header claims w x h RGB pixels (no pixel data). */
static void write_claim(const char *path, uint32_t w, uint32_t h)
{
    uint8_t b[8 + 25 + 23 + 12];
    memcpy(b, "\x89PNG\r\n\x1a\n", 8);
    put32(b + 8, 13);
    memcpy(b + 12, "IHDR", 4);
    put32(b + 16, w);
    put32(b + 20, h);
    b[24] = 8;
    b[25] = 2;
    b[26] = 0;
    b[27] = 0;
    b[28] = 0; /* 8-bit RGB */
    put32(b + 29, crc32_of(b + 12, 17));
    /* IDAT: an empty zlib stream (a stored final block, Adler-32 of nothing) */
    static const uint8_t z[11] = { 0x78, 0x01, 0x01, 0x00, 0x00, 0xff, 0xff, 0x00, 0x00, 0x00, 0x01 };
    put32(b + 33, 11);
    memcpy(b + 37, "IDAT", 4);
    memcpy(b + 41, z, 11);
    put32(b + 52, crc32_of(b + 37, 15));
    put32(b + 56, 0);
    memcpy(b + 60, "IEND", 4);
    put32(b + 64, crc32_of(b + 60, 4));
    FILE *f = fopen(path, "wb");
    fwrite(b, 1, sizeof b, f);
    fclose(f);
}

/* A PNG whose header claims 30000 x 30000 pixels (2.7 GB of RGB) is
 * refused from the header, before any allocation or decoding, naming
 * the size; one just under the cap gets past the size check (and then
 * fails for its missing data, not for its size). */
static void test_png_caps(void)
{
    char path[256], err[512];
    struct taxis_image img;
    tmp_path(path, sizeof path, "claim.png");
    write_claim(path, 30000, 30000);
    int rc = taxis_png_read(path, &img, err, sizeof err);
    CHECKF(rc == -1 && strstr(err, "30000x30000") && strstr(err, "larger than"), "30000^2 claim: rc %d '%s'",
           rc, err);
    write_claim(path, 70000, 1);
    rc = taxis_png_read(path, &img, err, sizeof err);
    CHECKF(rc == -1, "70000 x 1 accepted");
    /* found by fuzz_png: an sPLT chunk claiming 1 GB made libpng clear
     * that much (8 s, 1 GB resident) before failing */
#ifdef TAXIS_TEST_FUZZ_DIR
    struct rusage ru0, ru1;
    getrusage(RUSAGE_SELF, &ru0);
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    rc = taxis_png_read(TAXIS_TEST_FUZZ_DIR "/corpus/png/regress-splt-1gb.png", &img, err, sizeof err);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    getrusage(RUSAGE_SELF, &ru1);
    double secs = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    CHECKF(rc == -1 && secs < 1.0 && ru1.ru_maxrss - ru0.ru_maxrss < 100000,
           "sPLT of 1 GB: rc %d, %.2f s, %ld KB more resident", rc, secs, ru1.ru_maxrss - ru0.ru_maxrss);
#endif
    write_claim(path, 64, 64);
    rc = taxis_png_read(path, &img, err, sizeof err);
    CHECKF(rc == -1 && !strstr(err, "larger than"), "64^2 claim without data: '%s'", err);
    unlink(path);
}

int main(void)
{
    test_png_caps();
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
