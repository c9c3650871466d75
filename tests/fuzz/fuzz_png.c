/* fuzz_png: the PNG reader on any bytes. Oracle: an image it accepts is
 * within the caps, and written back and read again it has the same pixels. */
#include "media/image.h"

#include "fuzz_util.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char err[1024];
    struct taxis_image img = { 0 }, back = { 0 };
    const char *path = fuzz_file("in.png", data, size);
    if (taxis_png_read(path, &img, err, sizeof err) != 0) return 0;
    if (img.width <= 0 || img.height <= 0 ||
        (unsigned long long)img.width * (unsigned long long)img.height > TAXIS_PNG_MAX_PIXELS)
        abort();
    char out[512];
    snprintf(out, sizeof out, "%s/back.png", fuzz_dir());
    if (taxis_png_write_rgb(out, img.rgb, img.width, img.height, 1, err, sizeof err) != 0) abort();
    if (taxis_png_read(out, &back, err, sizeof err) != 0) abort();
    if (back.width != img.width || back.height != img.height ||
        memcmp(back.rgb, img.rgb, (size_t)img.width * (size_t)img.height * 3) != 0)
        abort();
    taxis_image_free(&img);
    taxis_image_free(&back);
    return 0;
}
