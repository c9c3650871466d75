/* render_paths: the paths layer -- the paper's fluxes of agents joining
 * groups, "retraced in the model" (section 3.4): the trail of each agent
 * that joined a structure in the last render.paths_length steps, its
 * positions over those steps as a line in the colour of the structure it
 * joined (the colour the structures layer and render.particle_color:
 * structure give that id). The trails come with the snapshot
 * (model/trails.h); drawn on the CPU over what the layer holds (the
 * structures and links), under the particles (render_frame.c). */
#include <math.h>
#include <string.h>

#include "render_internal.h"
#include "colormap.h"
#include "model/interrupt.h"
#include "model/util.h"

/* A trail's width in pixels. */
static const double PATH_WIDTH = 2.0;

int taxis_paths_draw(struct taxis_renderer *r, const struct taxis_snapshot *s)
{
    if (!s->npaths) return 0;
    const double a = s->half_width;
    const size_t most = s->path_start[s->npaths];
    if (taxis_grow((void **)&r->path_seg, &r->path_seg_cap, most, sizeof *r->path_seg) != 0) return -1;
    size_t m = 0;
    for (size_t k = 0; k < s->npaths; k++) {
        uint8_t rgb[3];
        taxis_structure_color(s->path_structure[k], rgb);
        for (size_t p = s->path_start[k] + 1; p < s->path_start[k + 1]; p++) {
            const double x0 = s->path_x[p - 1], y0 = s->path_y[p - 1], x1 = s->path_x[p], y1 = s->path_y[p];
            /* a step across a periodic edge (or the seam of a window) is
             * longer than half the domain: left out, as links are */
            if (fabs(x1 - x0) > a || fabs(y1 - y0) > a) continue;
            double px0, py0, px1, py1;
            to_dom_px(r, a, x0, y0, &px0, &py0);
            to_dom_px(r, a, x1, y1, &px1, &py1);
            r->path_seg[m++] = (struct taxis_seg){
                (float)px0, (float)py0, (float)px1, (float)py1, { rgb[0], rgb[1], rgb[2] }
            };
        }
    }
    if (m == 0) return 0;
    if (!r->layer_on) {
        if (taxis_layer_begin(r) != 0) return -1;
        memset(r->layer, 0, (size_t)r->dom_s * r->dom_s * 4);
    }
    const int rc = taxis_link_raster_over(r->raster, r->layer, r->dom_s, r->path_seg, m, PATH_WIDTH,
                                          &r->layer_lo, &r->layer_hi);
    return rc > 0 ? TAXIS_RENDER_INTERRUPTED : rc;
}
