/* colormap: matplotlib's perceptually uniform maps (viridis, magma, inferno)
 * and ColorBrewer's Greys, plus a fixed palette for structure ids.
 *
 * The uniform maps are written as a degree-6 polynomial in t (a smooth fit of
 * the published curves) pinned to the published values at k/255 for
 * k = 0, 25, 51, ..., 255: between anchors the fit's residual is interpolated
 * linearly, so the table is exact at the anchors and smooth in between
 * (|error| < 0.005 elsewhere). Greys is ColorBrewer's 9-class ramp
 * interpolated linearly, as matplotlib does. */
#include "colormap.h"

#include <math.h>

#define NANCHOR 11
static const int anchor_index[NANCHOR] = { 0, 25, 51, 76, 102, 128, 153, 178, 204, 229, 255 };

struct cmap_def {
    double poly[7][3];
    double anchor[NANCHOR][3];
};

static const struct cmap_def viridis = { { { 0.2777273272234177, 0.005407344544966578, 0.3340998053353061 },
                                           { 0.1050930431085774, 1.404613529898575, 1.384590162594685 },
                                           { -0.3308618287255563, 0.214847559468213, 0.09509516302823659 },
                                           { -4.634230498983486, -5.799100973351585, -19.33244095627987 },
                                           { 6.228269936347081, 14.17993336680509, 56.69055260068105 },
                                           { 4.776384997670288, -13.74514537774601, -65.35303263337234 },
                                           { -5.435455855934631, 4.645852612178535, 26.3124352495832 } },
                                         { { 0.267004, 0.004874, 0.329415 },
                                           { 0.282623, 0.140926, 0.457517 },
                                           { 0.253935, 0.265254, 0.529983 },
                                           { 0.206756, 0.371758, 0.553117 },
                                           { 0.163625, 0.471133, 0.558148 },
                                           { 0.127568, 0.566949, 0.550556 },
                                           { 0.134692, 0.658636, 0.517649 },
                                           { 0.266941, 0.748751, 0.440573 },
                                           { 0.477504, 0.821444, 0.318195 },
                                           { 0.741388, 0.873449, 0.149561 },
                                           { 0.993248, 0.906157, 0.143936 } } };

static const struct cmap_def magma = { { { -0.002136485053939582, -0.000749655052795221,
                                           -0.005386127855323933 },
                                         { 0.2516605407371642, 0.6775232436837668, 2.494026599312351 },
                                         { 8.353717279216625, -3.577719514958484, 0.3144679030132573 },
                                         { -27.66873308576866, 14.26473078096533, -13.64921318813922 },
                                         { 52.17613981234068, -27.94360607168351, 12.94416944238394 },
                                         { -50.76852536473588, 29.04658282127291, 4.23415299384598 },
                                         { 18.65570506591883, -11.48977351997711, -5.601961508734096 } },
                                       { { 0.001462, 0.000466, 0.013866 },
                                         { 0.078815, 0.054184, 0.211667 },
                                         { 0.232077, 0.059889, 0.437695 },
                                         { 0.390384, 0.100379, 0.501864 },
                                         { 0.550287, 0.161158, 0.505719 },
                                         { 0.716387, 0.214982, 0.475290 },
                                         { 0.868793, 0.287728, 0.409303 },
                                         { 0.967671, 0.439703, 0.359810 },
                                         { 0.994738, 0.624350, 0.427397 },
                                         { 0.995680, 0.812706, 0.572645 },
                                         { 0.987053, 0.991438, 0.749504 } } };

static const struct cmap_def inferno = { { { 0.0002189403691192265, 0.001651004631001012,
                                             -0.01948089843709184 },
                                           { 0.1065134194856116, 0.5639564367884091, 3.932712388889277 },
                                           { 11.60249308247187, -3.972853965665698, -15.9423941062914 },
                                           { -41.70399613139459, 17.43639888205313, 44.35414519872813 },
                                           { 77.162935699427, -33.40235894210092, -81.80730925738993 },
                                           { -71.31942824499214, 32.62606426397723, 73.20951985803202 },
                                           { 25.13112622477341, -12.24266895238567, -23.07032500287172 } },
                                         { { 0.001462, 0.000466, 0.013866 },
                                           { 0.087411, 0.044556, 0.224813 },
                                           { 0.258234, 0.038571, 0.406485 },
                                           { 0.416331, 0.090203, 0.432943 },
                                           { 0.578304, 0.148039, 0.404411 },
                                           { 0.735683, 0.215906, 0.330245 },
                                           { 0.865006, 0.316822, 0.226055 },
                                           { 0.954506, 0.468744, 0.099874 },
                                           { 0.987622, 0.645320, 0.039886 },
                                           { 0.964394, 0.843848, 0.273391 },
                                           { 0.988362, 0.998364, 0.644924 } } };

/* ColorBrewer Greys (9 classes), light to dark: matplotlib's "Greys". */
static const double greys[9] = { 255, 240, 217, 189, 150, 115, 82, 37, 0 };

static double poly_eval(const struct cmap_def *d, int ch, double t)
{
    double v = 0.0;
    for (int j = 6; j >= 0; j--) v = v * t + d->poly[j][ch];
    return v;
}

static double clamp01(double v) { return v < 0.0 ? 0.0 : v > 1.0 ? 1.0 : v; }

static void uniform_eval(const struct cmap_def *d, double t, double rgb[3])
{
    double x = t * 255.0;
    int a = 0;
    while (a < NANCHOR - 2 && x > anchor_index[a + 1]) a++;
    double t0 = anchor_index[a] / 255.0, t1 = anchor_index[a + 1] / 255.0;
    double f = (t - t0) / (t1 - t0);
    for (int ch = 0; ch < 3; ch++) {
        double r0 = d->anchor[a][ch] - poly_eval(d, ch, t0);
        double r1 = d->anchor[a + 1][ch] - poly_eval(d, ch, t1);
        rgb[ch] = clamp01(poly_eval(d, ch, t) + r0 + (r1 - r0) * f);
    }
}

void taxis_colormap_eval(enum taxis_colormap map, double t, double rgb[3])
{
    t = isfinite(t) ? clamp01(t) : 0.0;
    switch (map) {
    case TAXIS_CMAP_MAGMA: uniform_eval(&magma, t, rgb); return;
    case TAXIS_CMAP_INFERNO: uniform_eval(&inferno, t, rgb); return;
    case TAXIS_CMAP_GREYS: {
        double x = t * 8.0;
        int i = x >= 8.0 ? 7 : (int)x;
        double g = (greys[i] + (greys[i + 1] - greys[i]) * (x - i)) / 255.0;
        rgb[0] = rgb[1] = rgb[2] = g;
        return;
    }
    case TAXIS_CMAP_VIRIDIS:
    default: uniform_eval(&viridis, t, rgb); return;
    }
}

void taxis_colormap_table(enum taxis_colormap map, uint8_t rgba[256 * 4])
{
    for (int k = 0; k < 256; k++) {
        double c[3];
        taxis_colormap_eval(map, k / 255.0, c);
        for (int ch = 0; ch < 3; ch++) rgba[4 * k + ch] = (uint8_t)lround(c[ch] * 255.0);
        rgba[4 * k + 3] = 255;
    }
}

/* Structure palette: Tableau-like distinct, saturated colours readable on
 * both the white background and the heatmaps. */
static const uint8_t palette[][3] = {
    { 31, 119, 180 },  { 255, 127, 14 },  { 44, 160, 44 },   { 214, 39, 40 },   { 148, 103, 189 },
    { 140, 86, 75 },   { 227, 119, 194 }, { 188, 189, 34 },  { 23, 190, 207 },  { 174, 199, 232 },
    { 255, 187, 120 }, { 152, 223, 138 }, { 255, 152, 150 }, { 197, 176, 213 }, { 196, 156, 148 },
    { 247, 182, 210 }, { 219, 219, 141 }, { 158, 218, 229 }, { 0, 92, 49 },     { 153, 0, 0 },
};

void taxis_structure_color(int id, uint8_t rgb[3])
{
    if (id < 0) {
        rgb[0] = rgb[1] = rgb[2] = 150;
        return;
    }
    /* Hash the id (lowbias32) so neighbouring ids get unrelated colours and
     * a structure keeps its colour while it lives. */
    uint32_t h = (uint32_t)id;
    h ^= h >> 16;
    h *= 0x7feb352dU;
    h ^= h >> 15;
    h *= 0x846ca68bU;
    h ^= h >> 16;
    const uint8_t *c = palette[h % (sizeof palette / sizeof palette[0])];
    rgb[0] = c[0];
    rgb[1] = c[1];
    rgb[2] = c[2];
}

const char *taxis_colormap_name(enum taxis_colormap map)
{
    switch (map) {
    case TAXIS_CMAP_MAGMA: return "magma";
    case TAXIS_CMAP_INFERNO: return "inferno";
    case TAXIS_CMAP_GREYS: return "greys";
    default: return "viridis";
    }
}
