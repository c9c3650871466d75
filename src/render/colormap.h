/* colormap: the heatmap/link colour scales (matplotlib's viridis, magma,
 * inferno and Greys) as 256-entry tables, and the structure palette. */
#ifndef TAXIS_COLORMAP_H
#define TAXIS_COLORMAP_H

#include <stdint.h>
#include "scene/render_options.h"

/* 256 RGBA8 entries, entry k for t = k/255 (alpha 255). */
void taxis_colormap_table(enum taxis_colormap map, uint8_t rgba[256 * 4]);
/* Colour at t in [0, 1] (clamped), components in [0, 1]. */
void taxis_colormap_eval(enum taxis_colormap map, double t, double rgb[3]);
/* A distinct colour for a structure id, stable across frames; -1 gives grey. */
void taxis_structure_color(int id, uint8_t rgb[3]);
const char *taxis_colormap_name(enum taxis_colormap map);

#endif
