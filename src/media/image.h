/* image: PNG writing and reading (libpng) and image comparison metrics. */
#ifndef TAXIS_IMAGE_H
#define TAXIS_IMAGE_H

#include <stddef.h>
#include <stdint.h>

struct taxis_image {
    int width, height;
    uint8_t *rgb; /* width*height*3, row 0 at the top */
};

/* Write rows of RGBA (stride width*4, row 0 at the top; alpha dropped),
 * or of RGB (stride width*3), as an 8-bit RGB PNG: to path.tmp, then
 * renamed to path. level: zlib level (1 fast, 9 small). Returns 0, or -1
 * with err filled (the file cannot be written; nothing is left under
 * either name). */
int taxis_png_write_rgba(const char *path, const uint8_t *rgba, int width, int height, int level, char *err,
                         size_t errlen);
int taxis_png_write_rgb(const char *path, const uint8_t *rgb, int width, int height, int level, char *err,
                        size_t errlen);
/* The largest image taxis_png_read decodes, checked from the header before
 * any pixel is: 2^27 pixels (384 MiB of RGB, two 8192 x 8192 frames), and
 * 65535 a side. */
#define TAXIS_PNG_MAX_PIXELS (1u << 27)
#define TAXIS_PNG_MAX_SIDE 65535u
/* Read the PNG at path (any bit depth and colour type, converted to 8-bit
 * RGB) into *img: img->rgb is allocated, the caller's to release with
 * taxis_image_free. Returns 0, or -1 with err filled (no such file, not a
 * PNG, corrupt, larger than the bounds above, or no memory: errno is then
 * ENOMEM, else another value); img->rgb is then NULL. */
int taxis_png_read(const char *path, struct taxis_image *img, char *err, size_t errlen);
/* Free img->rgb and set it to NULL (img itself is the caller's). NULL:
 * nothing. */
void taxis_image_free(struct taxis_image *img);

struct taxis_diff_tolerance {
    double min_psnr;     /* dB, default 40 */
    double min_ssim;     /* default 0.99 */
    int pixel_threshold; /* a pixel "differs" if a channel differs by more, default 16 */
    double max_fraction; /* allowed share of differing pixels, default 2e-5 */
};

struct taxis_diff_result {
    double psnr;     /* dB over all channels, INFINITY if identical */
    double ssim;     /* mean SSIM on luminance (BT.709), 8x8 windows */
    int max_diff;    /* largest channel difference */
    double fraction; /* share of pixels beyond pixel_threshold */
    int pass;
};

/* Defaults: min_psnr 40 dB, min_ssim 0.99, pixel_threshold 16, max_fraction
 * 2e-5 (1 pixel of 256x256, 5 of 512x512). They accept antialiasing and
 * rounding noise between GL backends (a few levels on a few edge pixels)
 * and reject any moved particle, link or heatmap cell. The pixel threshold
 * absorbs the noise; the fraction must be that small because PSNR and SSIM
 * barely see a few changed pixels: a particle moved by 2 px changes about
 * 8 pixels of a 256x256 frame, which leaves PSNR and SSIM above their
 * limits (tests/golden's golden_neg_* cases hold the defaults to
 * rejecting it). */
void taxis_diff_tolerance_defaults(struct taxis_diff_tolerance *t);
/* Compare two images of equal size; a pass needs psnr >= min_psnr, ssim >=
 * min_ssim and fraction <= max_fraction. SSIM: luminance Y = 0.2126 R +
 * 0.7152 G + 0.0722 B, 8x8 windows sliding by 4 pixels, uniform weights,
 * C1 = (0.01 * 255)^2, C2 = (0.03 * 255)^2, mean over the windows.
 * diff_rgb (may be NULL, width*height*3) receives the amplified difference:
 * a dimmed grey of A, turning red in proportion to 8 x the largest channel
 * difference of each pixel. t NULL: the defaults. Returns 0, -1 if sizes
 * differ, -2 out of memory (r is then no verdict). */
int taxis_image_compare(const struct taxis_image *a, const struct taxis_image *b,
                        const struct taxis_diff_tolerance *t, struct taxis_diff_result *r, uint8_t *diff_rgb);

#endif
