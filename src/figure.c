/* figure: montage and series plots (being written). */
#include "figure.h"

#include <stdio.h>
#include <stdlib.h>

struct taxis_figure { int unused; };

struct taxis_figure *taxis_figure_create(const struct taxis_scene *s, int width, int height)
{
    (void)s; (void)width; (void)height;
    return calloc(1, sizeof(struct taxis_figure));
}
void taxis_figure_free(struct taxis_figure *f) { free(f); }
int taxis_figure_capture(struct taxis_figure *f, long step, const uint8_t *rgba)
{
    (void)f; (void)step; (void)rgba;
    return 0;
}
int taxis_figure_write(struct taxis_figure *f, const char *path, char *err, size_t errlen)
{
    (void)f;
    snprintf(err, errlen, "%s: montage not written: figure output is not implemented yet", path);
    return -1;
}
int taxis_plot_series(const char *series_csv, const char *dir, const char *font, char *err, size_t errlen)
{
    (void)series_csv; (void)dir; (void)font; (void)err; (void)errlen;
    return 0;
}
