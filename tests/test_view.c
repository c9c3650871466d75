/* test_view: a snapshot cut to a window of the domain (render.view,
 * taxis_snapshot_view): positions relative to the window's centre times the
 * zoom (minimum image on a torus), the grids cut to the window's patches
 * (wrapped), links that the minimum image about the window parts (the
 * seam opposite it) dropped, the rest kept, across the near seam too. */
#include <math.h>
#include <string.h>

#include "check.h"
#include "scene/scene_internal.h"
#include "model/snapshot.h"
#include "render/renderer.h"

int main(void)
{
    struct taxis_scene sc;
    taxis_scene_defaults(&sc);
    sc.model.patches = 10; /* delta = 0.1 */
    sc.view_all = 0;
    sc.view_x = -0.5; /* on the left edge: patches 9 and 0 */
    sc.view_y = 0.0;
    sc.view_half = 0.1;
    struct taxis_view v;
    CHECK(taxis_scene_view(&sc, &v) == 1 && v.nv == 2 && v.ix0 == -1 && v.iy0 == 4);
    CHECK_NEAR(v.cx, -0.5, 1e-12);
    CHECK_NEAR(v.zoom, 5.0, 1e-12);

    struct taxis_snapshot *s = taxis_snapshot_create(5, 10, 3);
    s->half_width = 0.5;
    s->periodic = 1;
    for (int p = 0; p < 100; p++) {
        s->signal[p] = p;
        s->density_field[p] = 1000 + p;
    }
    /* 0 and 1 on either side of the seam at the window, 2 inside, 3 and 4
     * on either side of x = 0, the seam opposite the window */
    const double x[5] = { 0.49, -0.48, -0.45, 0.01, -0.02 }, y[5] = { 0.02, -0.03, 0.0, 0.3, 0.3 };
    memcpy(s->x, x, sizeof x);
    memcpy(s->y, y, sizeof y);
    s->nlinks = 3;
    s->link_i[0] = 0;
    s->link_j[0] = 1;
    s->link_w[0] = 1.0; /* across the near seam */
    s->link_i[1] = 3;
    s->link_j[1] = 4;
    s->link_w[1] = 2.0; /* parted by the far one */
    s->link_i[2] = 1;
    s->link_j[2] = 2;
    s->link_w[2] = 3.0;
    CHECK(taxis_snapshot_view(s, &v) == 0);

    CHECK(s->patches == 2 && s->periodic == 0);
    /* rows 4, 5; columns 9, 0 */
    CHECK(s->signal[0] == 49 && s->signal[1] == 40 && s->signal[2] == 59 && s->signal[3] == 50);
    CHECK(s->density_field[0] == 1049 && s->density_field[3] == 1050);
    CHECK_NEAR(s->x[0], (0.49 - 1.0 + 0.5) * 5.0, 1e-12); /* minimum image about cx = -0.5 */
    CHECK_NEAR(s->x[1], (-0.48 + 0.5) * 5.0, 1e-12);
    CHECK_NEAR(s->y[1], -0.03 * 5.0, 1e-12);
    CHECK_NEAR(s->x[3], (0.01 - 1.0 + 0.5) * 5.0, 1e-12); /* outside: kept, drawn clipped */
    CHECK_NEAR(s->x[4], (-0.02 + 0.5) * 5.0, 1e-12);
    CHECK(s->nlinks == 2 && s->link_w[0] == 1.0 && s->link_w[1] == 3.0 && s->link_i[1] == 1 &&
          s->link_j[1] == 2);
    taxis_snapshot_free(s);

    if (check_failures) fprintf(stderr, "test_view: %d failures\n", check_failures);
    return check_failures ? 1 : 0;
}
