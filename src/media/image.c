/* image: PNG writing (atomically, via path.tmp and rename) and reading with
 * libpng, and the comparison metrics used by golden tests and `taxis diff`. */
#include "image.h"

#include <errno.h>
#include <math.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "model/safefile.h"
#include "model/util.h"
#include "png_dpi.h"

/* ---- writing -------------------------------------------------------------- */

/* Shared writer: channels 3 (RGB) or 4 (RGBA, alpha dropped by libpng);
 * dpi > 0: a pHYs chunk. */
static int png_write(const char *path, const uint8_t *px, int channels, int width, int height, int level,
                     double dpi, char *err, size_t errlen)
{
    if (width < 1 || height < 1 || !px) {
        snprintf(err, errlen, "%s: invalid image %dx%d", path, width, height);
        return -1;
    }
    size_t plen = strlen(path);
    char *tmp = malloc(plen + 5);
    png_bytep *rows = taxis_malloc2((size_t)height, sizeof *rows);
    if (!tmp || !rows) {
        free(tmp);
        free(rows);
        snprintf(err, errlen, "%s: out of memory", path);
        return -1;
    }
    memcpy(tmp, path, plen);
    memcpy(tmp + plen, ".tmp", 5);

    FILE *f = taxis_fopen_fresh(tmp);
    if (!f) {
        snprintf(err, errlen, "%s: cannot create: %s", tmp, strerror(errno));
        free(tmp);
        free(rows);
        return -1;
    }
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    volatile int ok = 0;
    if (png && info && !setjmp(png_jmpbuf(png))) {
        png_init_io(png, f);
        png_set_compression_level(png, level < 0 ? 6 : level > 9 ? 9 : level);
        /* Fast settings (level <= 1) skip filtering, which costs most of
         * the time of a large frame. */
        png_set_filter(png, PNG_FILTER_TYPE_BASE, level <= 1 ? PNG_FILTER_NONE : PNG_ALL_FILTERS);
        png_set_IHDR(png, info, (png_uint_32)width, (png_uint_32)height, 8, PNG_COLOR_TYPE_RGB,
                     PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
        if (dpi > 0) {
            png_uint_32 ppm = (png_uint_32)lround(dpi / 0.0254);
            png_set_pHYs(png, info, ppm, ppm, PNG_RESOLUTION_METER);
        }
        png_write_info(png, info);
        if (channels == 4) png_set_filler(png, 0, PNG_FILLER_AFTER); /* strips the 4th byte */
        for (int y = 0; y < height; y++)
            rows[y] = (png_bytep)(px + (size_t)y * (size_t)width * (size_t)channels);
        png_write_image(png, rows);
        png_write_end(png, NULL);
        ok = 1;
    }
    png_destroy_write_struct(&png, &info);
    free(rows);
    if (fclose(f) != 0) ok = 0;
    if (!ok) {
        snprintf(err, errlen, "%s: PNG write failed", path);
        remove(tmp);
        free(tmp);
        return -1;
    }
    if (rename(tmp, path) != 0) {
        snprintf(err, errlen, "%s: cannot rename %s: %s", path, tmp, strerror(errno));
        remove(tmp);
        free(tmp);
        return -1;
    }
    free(tmp);
    return 0;
}

int taxis_png_write_rgba(const char *path, const uint8_t *rgba, int width, int height, int level, char *err,
                         size_t errlen)
{
    return png_write(path, rgba, 4, width, height, level, 0.0, err, errlen);
}

int taxis_png_write_rgb(const char *path, const uint8_t *rgb, int width, int height, int level, char *err,
                        size_t errlen)
{
    return png_write(path, rgb, 3, width, height, level, 0.0, err, errlen);
}

int taxis_png_write_rgb_dpi(const char *path, const uint8_t *rgb, int width, int height, int level,
                            double dpi, char *err, size_t errlen)
{
    return png_write(path, rgb, 3, width, height, level, dpi, err, errlen);
}

/* ---- reading -------------------------------------------------------------- */

/* The 8-byte signature, then the size from the IHDR chunk that must come
 * first, checked against the cap before libpng reads on (a small file can
 * claim a huge image); f left just after the signature. 0, or -1 with err
 * filled. */
static int check_header(FILE *f, const char *path, char *err, size_t errlen)
{
    unsigned char sig[8], ihdr[16];
    if (fread(sig, 1, 8, f) != 8 || png_sig_cmp(sig, 0, 8) != 0) {
        snprintf(err, errlen, "%s: not a PNG file", path);
        return -1;
    }
    if (fread(ihdr, 1, 16, f) == 16 && !memcmp(ihdr + 4, "IHDR", 4)) {
        uint64_t cw = (uint64_t)ihdr[8] << 24 | (uint64_t)ihdr[9] << 16 | (uint64_t)ihdr[10] << 8 | ihdr[11];
        uint64_t ch = (uint64_t)ihdr[12] << 24 | (uint64_t)ihdr[13] << 16 | (uint64_t)ihdr[14] << 8 |
                      ihdr[15];
        if (cw > TAXIS_PNG_MAX_SIDE || ch > TAXIS_PNG_MAX_SIDE || cw * ch > TAXIS_PNG_MAX_PIXELS) {
            snprintf(err, errlen, "%s: a %llux%llu PNG is larger than taxis reads (%u pixels, %u a side)",
                     path, (unsigned long long)cw, (unsigned long long)ch, (unsigned)TAXIS_PNG_MAX_PIXELS,
                     (unsigned)TAXIS_PNG_MAX_SIDE);
            return -1;
        }
    }
    if (fseek(f, 8, SEEK_SET) != 0) {
        snprintf(err, errlen, "%s: cannot seek: %s", path, strerror(errno));
        return -1;
    }
    return 0;
}

/* libpng's caps on the sides and on one chunk's memory. Only the pixels
 * are read: every ancillary chunk is skipped unread (libpng would
 * otherwise buffer a claimed 1 GB sPLT, say; tRNS would only add the
 * alpha that is stripped). */
static void set_limits(png_structp png)
{
    png_set_user_limits(png, TAXIS_PNG_MAX_SIDE, TAXIS_PNG_MAX_SIDE);
    png_set_chunk_malloc_max(png, 8u << 20);
    static const png_byte ancillary[] = "bKGD\0cHRM\0eXIf\0gAMA\0hIST\0iCCP\0iTXt\0oFFs\0"
                                        "pCAL\0pHYs\0sBIT\0sCAL\0sPLT\0sRGB\0tEXt\0tIME\0"
                                        "tRNS\0zTXt";
    png_set_keep_unknown_chunks(png, PNG_HANDLE_CHUNK_NEVER, NULL, 0);
    png_set_keep_unknown_chunks(png, PNG_HANDLE_CHUNK_NEVER, ancillary, (int)(sizeof ancillary / 5));
}

/* Every colour type and depth normalised to 8-bit RGB. */
static void set_rgb8(png_structp png, png_infop info)
{
    int ct = png_get_color_type(png, info);
    int depth = png_get_bit_depth(png, info);
    if (ct == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
    if (ct == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
    if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
    if (depth == 16) png_set_strip_16(png);
    if (ct == PNG_COLOR_TYPE_GRAY || ct == PNG_COLOR_TYPE_GRAY_ALPHA) png_set_gray_to_rgb(png);
    png_set_strip_alpha(png);
    png_set_interlace_handling(png);
}

/* What decode() got, for the caller to keep or free and to name the error. */
struct decoded {
    png_uint_32 w, h;
    uint8_t *rgb;
    png_bytep *rows;
    int too_large;
    char why[160]; /* libpng's error message, if it raised one */
};

/* libpng's error, kept in the struct decoded (to tell its "Out of memory"
 * from a corrupt file, and to name the fault), then back to decode's
 * setjmp. */
static void png_read_error(png_structp png, png_const_charp msg)
{
    struct decoded *d = png_get_error_ptr(png);
    snprintf(d->why, sizeof d->why, "%s", msg);
    png_longjmp(png, 1);
}

/* No memory (rather than a bad file): no room for the pixels, or libpng
 * found none for its own. */
static int decode_oom(const struct decoded *d)
{
    return strstr(d->why, "emory") || (!d->why[0] && d->w > 0 && d->h > 0 && (!d->rgb || !d->rows));
}

/* libpng's read of f (after the signature) into d->rgb; 1 when every
 * pixel was read. A libpng error jumps back to the setjmp here (0): d is
 * the caller's, so what was set before the jump stays valid, and
 * noinline keeps that setjmp out of the caller's frame. */
__attribute__((noinline)) static int decode(png_structp png, png_infop info, FILE *f, struct decoded *d)
{
    if (setjmp(png_jmpbuf(png))) return 0;
    png_init_io(png, f);
    png_set_sig_bytes(png, 8);
    set_limits(png);
    png_read_info(png, info);
    d->w = png_get_image_width(png, info);
    d->h = png_get_image_height(png, info);
    if ((uint64_t)d->w * d->h > TAXIS_PNG_MAX_PIXELS) { /* checked above; kept as a guard */
        d->too_large = 1;
        png_error(png, "too large");
    }
    set_rgb8(png, info);
    png_read_update_info(png, info);
    if (!(d->w > 0 && d->h > 0 && png_get_rowbytes(png, info) == (size_t)d->w * 3)) return 0;
    d->rgb = taxis_malloc2((size_t)d->w * d->h, 3);
    d->rows = taxis_malloc2(d->h, sizeof *d->rows);
    if (!d->rgb || !d->rows) return 0;
    for (png_uint_32 y = 0; y < d->h; y++) d->rows[y] = d->rgb + (size_t)y * d->w * 3;
    png_read_image(png, d->rows);
    png_read_end(png, NULL);
    return 1;
}

static void decode_error(const char *path, const struct decoded *d, char *err, size_t errlen)
{
    if (d->too_large)
        snprintf(err, errlen, "%s: a %ux%u PNG is larger than the %u pixels taxis reads", path,
                 (unsigned)d->w, (unsigned)d->h, (unsigned)TAXIS_PNG_MAX_PIXELS);
    else if (decode_oom(d))
        snprintf(err, errlen, "%s: out of memory for a %ux%u image", path, (unsigned)d->w, (unsigned)d->h);
    else
        snprintf(err, errlen, "%s: PNG read failed (corrupt or unsupported%s%s)", path, d->why[0] ? ": " : "",
                 d->why);
}

int taxis_png_read(const char *path, struct taxis_image *img, char *err, size_t errlen)
{
    struct decoded d = { 0 };
    png_structp png = NULL;
    png_infop info = NULL;
    int ok = 0;

    img->width = img->height = 0;
    img->rgb = NULL;
    FILE *f = taxis_fopen_regular(path);
    if (!f) {
        snprintf(err, errlen, "%s: cannot open: %s", path, taxis_open_why(errno));
        return -1;
    }
    int oom = 0;
    if (check_header(f, path, err, errlen) != 0) goto end;
    png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &d, png_read_error, NULL);
    info = png ? png_create_info_struct(png) : NULL;
    ok = png && info && decode(png, info, f, &d);
    oom = !png || !info || (!ok && decode_oom(&d));
    if (!png || !info) snprintf(err, errlen, "%s: out of memory for libpng", path);
    else if (!ok) decode_error(path, &d, err, errlen);

end:
    png_destroy_read_struct(&png, &info, NULL);
    fclose(f);
    free(d.rows);
    if (!ok) {
        free(d.rgb);
        /* the caller tells no memory (exit 1) from a bad file (exit 2) */
        errno = oom ? ENOMEM : EINVAL;
        return -1;
    }
    img->width = (int)d.w;
    img->height = (int)d.h;
    img->rgb = d.rgb;
    return 0;
}

void taxis_image_free(struct taxis_image *img)
{
    if (!img) return;
    free(img->rgb);
    img->rgb = NULL;
    img->width = img->height = 0;
}

/* ---- comparison ------------------------------------------------------------ */

void taxis_diff_tolerance_defaults(struct taxis_diff_tolerance *t)
{
    t->min_psnr = 40.0;
    t->min_ssim = 0.99;
    t->pixel_threshold = 16;
    t->max_fraction = 2e-5; /* image.h: why so small */
}

static double luma(const uint8_t *p) { return 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]; /* BT.709 */ }

/* Mean SSIM of the luminance over 8x8 windows sliding by 4 pixels (whole
 * image when smaller than 8), constants of Wang et al. 2004 (K1 0.01,
 * K2 0.03, L 255), uniform weights within a window. */
static double ssim_luma(const struct taxis_image *a, const struct taxis_image *b)
{
    int W = a->width, H = a->height;
    int win = 8, stride = 4;
    int wx = W < win ? W : win, wy = H < win ? H : win;
    const double C1 = (0.01 * 255) * (0.01 * 255), C2 = (0.03 * 255) * (0.03 * 255);
    double *la = taxis_malloc2((size_t)W * H, sizeof *la), *lb = taxis_malloc2((size_t)W * H, sizeof *lb);
    if (!la || !lb) {
        free(la);
        free(lb);
        return NAN;
    }
    for (size_t k = 0; k < (size_t)W * H; k++) {
        la[k] = luma(a->rgb + 3 * k);
        lb[k] = luma(b->rgb + 3 * k);
    }
    double sum = 0.0;
    long count = 0;
    for (int y0 = 0;; y0 += stride) {
        if (y0 + wy > H) y0 = H - wy; /* last window flush with the edge */
        for (int x0 = 0;; x0 += stride) {
            if (x0 + wx > W) x0 = W - wx;
            double ma = 0, mb = 0, vaa = 0, vbb = 0, vab = 0;
            for (int y = y0; y < y0 + wy; y++)
                for (int x = x0; x < x0 + wx; x++) {
                    double p = la[(size_t)y * W + x], q = lb[(size_t)y * W + x];
                    ma += p;
                    mb += q;
                    vaa += p * p;
                    vbb += q * q;
                    vab += p * q;
                }
            double n = (double)wx * wy;
            ma /= n;
            mb /= n;
            vaa = vaa / n - ma * ma;
            vbb = vbb / n - mb * mb;
            vab = vab / n - ma * mb;
            sum += ((2 * ma * mb + C1) * (2 * vab + C2)) / ((ma * ma + mb * mb + C1) * (vaa + vbb + C2));
            count++;
            if (x0 + wx >= W) break;
        }
        if (y0 + wy >= H) break;
    }
    free(la);
    free(lb);
    return sum / count;
}

int taxis_image_compare(const struct taxis_image *a, const struct taxis_image *b,
                        const struct taxis_diff_tolerance *t, struct taxis_diff_result *r, uint8_t *diff_rgb)
{
    struct taxis_diff_tolerance def;
    if (!t) {
        taxis_diff_tolerance_defaults(&def);
        t = &def;
    }
    memset(r, 0, sizeof *r);
    if (a->width != b->width || a->height != b->height || a->width < 1 || a->height < 1) return -1;
    size_t npx = (size_t)a->width * a->height;
    double sq = 0.0;
    size_t differ = 0;
    int maxd = 0;
    for (size_t k = 0; k < npx; k++) {
        const uint8_t *p = a->rgb + 3 * k, *q = b->rgb + 3 * k;
        int pm = 0;
        for (int c = 0; c < 3; c++) {
            int d = abs((int)p[c] - (int)q[c]);
            sq += (double)d * d;
            if (d > pm) pm = d;
        }
        if (pm > maxd) maxd = pm;
        if (pm > t->pixel_threshold) differ++;
        if (diff_rgb) {
            /* Dimmed grey of A, with the difference (x8) in red over it. */
            double g = 0.25 * luma(p) + 160.0;
            int amp = pm * 8 > 255 ? 255 : pm * 8;
            uint8_t *o = diff_rgb + 3 * k;
            if (pm == 0) {
                o[0] = o[1] = o[2] = (uint8_t)g;
            } else {
                o[0] = (uint8_t)(g + (255 - g) * amp / 255.0);
                o[1] = (uint8_t)(g * (1.0 - amp / 255.0));
                o[2] = (uint8_t)(g * (1.0 - amp / 255.0));
            }
        }
    }
    double mse = sq / (3.0 * npx);
    r->psnr = mse == 0.0 ? INFINITY : 10.0 * log10(255.0 * 255.0 / mse);
    r->ssim = mse == 0.0 ? 1.0 : ssim_luma(a, b);
    if (isnan(r->ssim)) return -2; /* out of memory for the luma planes */
    r->max_diff = maxd;
    r->fraction = (double)differ / npx;
    r->pass = r->psnr >= t->min_psnr && r->ssim >= t->min_ssim && r->fraction <= t->max_fraction;
    return 0;
}
