/* png_dpi: a PNG that says its resolution (the pHYs chunk), for figures
 * meant for print. Private to the command's figures (src/media). */
#ifndef TAXIS_PNG_DPI_H
#define TAXIS_PNG_DPI_H

#include <stddef.h>
#include <stdint.h>

/* As taxis_png_write_rgb; dpi > 0 also writes pHYs with
 * round(dpi / 0.0254) pixels per metre on both axes (300 dpi: 11811). */
int taxis_png_write_rgb_dpi(const char *path, const uint8_t *rgb, int width, int height, int level,
                            double dpi, char *err, size_t errlen);

#endif
