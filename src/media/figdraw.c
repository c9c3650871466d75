/* figdraw: a montage figure drawn on the CPU canvas (PNG) or through cairo
 * (PDF, SVG); see figdraw.h. */
#include "figdraw.h"

#include <cairo-ft.h>
#include <cairo-pdf.h>
#include <cairo.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#include <ft2build.h>
#include FT_FREETYPE_H

#include "canvas.h"
#include "png_dpi.h"
#include "render/text.h"

struct figdraw {
    int fmt;
    double fs, dpi;
    /* PNG: the canvas and the glyph atlas */
    struct taxis_font *font;
    struct taxis_canvas canvas;
    /* PDF, SVG: cairo with the same font file through FreeType */
    FT_Library ftlib;
    FT_Face face;
    cairo_font_face_t *cface;
    cairo_scaled_font_t *scaled;
    cairo_surface_t *surface; /* PDF */
    cairo_t *cr;
    FILE *svg; /* SVG: written as XML, the panels as PNG images encoded by cairo */
    int ascent, line_height;
    char path[1024], tmp[1100];
};

static const char default_font[] = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

static int open_cairo_font(struct figdraw *d, const char *font_path, char *err, size_t errlen)
{
    const char *path = font_path && *font_path ? font_path : default_font;
    if (FT_Init_FreeType(&d->ftlib)) {
        snprintf(err, errlen, "font: FreeType initialisation failed");
        return -1;
    }
    if (FT_New_Face(d->ftlib, path, 0, &d->face)) {
        snprintf(err, errlen, "font: cannot load %s%s", path,
                 path == default_font ? " (install fonts-dejavu-core or give --font)" : "");
        return -1;
    }
    d->cface = cairo_ft_font_face_create_for_ft_face(d->face, 0);
    cairo_matrix_t fm, ctm;
    cairo_matrix_init_scale(&fm, d->fs, d->fs);
    cairo_matrix_init_identity(&ctm);
    cairo_font_options_t *o = cairo_font_options_create();
    /* unhinted metrics: the layout is the same at every scale of the page */
    cairo_font_options_set_hint_metrics(o, CAIRO_HINT_METRICS_OFF);
    cairo_font_options_set_hint_style(o, CAIRO_HINT_STYLE_NONE);
    d->scaled = cairo_scaled_font_create(d->cface, &fm, &ctm, o);
    cairo_font_options_destroy(o);
    if (cairo_scaled_font_status(d->scaled) != CAIRO_STATUS_SUCCESS) {
        snprintf(err, errlen, "font: cairo cannot use %s", path);
        return -1;
    }
    cairo_font_extents_t fe;
    cairo_scaled_font_extents(d->scaled, &fe);
    d->ascent = (int)lround(fe.ascent);
    d->line_height = (int)lround(fe.height);
    return 0;
}

struct figdraw *figdraw_open(int fmt, const char *font_path, double fs, double dpi, char *err, size_t errlen)
{
    struct figdraw *d = calloc(1, sizeof *d);
    if (!d) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    d->fmt = fmt;
    d->fs = fs;
    d->dpi = dpi;
    int rc;
    if (fmt == TAXIS_FIG_PNG) {
        d->font = taxis_font_load(font_path, (int)fs, err, errlen);
        rc = d->font ? 0 : -1;
    } else rc = open_cairo_font(d, font_path, err, errlen);
    if (rc) {
        figdraw_free(d);
        return NULL;
    }
    return d;
}

void figdraw_free(struct figdraw *d)
{
    if (!d) return;
    if (d->font) taxis_font_free(d->font);
    free(d->canvas.rgb);
    if (d->cr) cairo_destroy(d->cr);
    if (d->surface) {
        cairo_surface_destroy(d->surface);
        remove(d->tmp); /* not finished: nothing half-written stays */
    }
    if (d->svg) {
        fclose(d->svg);
        remove(d->tmp);
    }
    if (d->scaled) cairo_scaled_font_destroy(d->scaled);
    if (d->cface) cairo_font_face_destroy(d->cface);
    if (d->face) FT_Done_Face(d->face);
    if (d->ftlib) FT_Done_FreeType(d->ftlib);
    free(d);
}

int figdraw_ascent(const struct figdraw *d) { return d->font ? taxis_font_ascent(d->font) : d->ascent; }

int figdraw_line_height(const struct figdraw *d)
{
    return d->font ? taxis_font_line_height(d->font) : d->line_height;
}

/* The PNG canvas's atlas is printable ASCII: Greek letters spelt out,
 * anything else beyond ASCII as '?'. */
static void ascii_of(const char *s, char *out, size_t len)
{
    static const struct {
        const char *utf8, *ascii;
    } greek[] = { { "χ", "chi" },   { "ρ", "rho" },   { "λ", "lambda" }, { "ν", "nu" },
                  { "μ", "mu" },    { "θ", "theta" }, { "α", "alpha" },  { "β", "beta" },
                  { "Δ", "Delta" }, { "·", "*" },     { "−", "-" },      { "×", "x" } };
    size_t o = 0;
    while (*s && o + 1 < len) {
        if ((unsigned char)*s < 0x80) {
            out[o++] = *s++;
            continue;
        }
        const char *rep = "?";
        size_t skip = 1;
        while ((s[skip] & 0xC0) == 0x80) skip++;
        for (size_t k = 0; k < sizeof greek / sizeof greek[0]; k++)
            if (strlen(greek[k].utf8) == skip && !memcmp(s, greek[k].utf8, skip)) rep = greek[k].ascii;
        for (const char *r = rep; *r && o + 1 < len; r++) out[o++] = *r;
        s += skip;
    }
    out[o] = 0;
}

double figdraw_text_width(const struct figdraw *d, const char *s)
{
    if (d->font) {
        char a[1024];
        ascii_of(s, a, sizeof a);
        return taxis_font_text_width(d->font, a);
    }
    cairo_text_extents_t te;
    cairo_scaled_font_text_extents(d->scaled, s, &te);
    return te.x_advance;
}

int figdraw_begin(struct figdraw *d, const char *path, int W, int H, char *err, size_t errlen)
{
    snprintf(d->path, sizeof d->path, "%s", path);
    if (d->fmt == TAXIS_FIG_PNG) {
        if (taxis_canvas_init(&d->canvas, W, H)) {
            snprintf(err, errlen, "out of memory for a %dx%d figure", W, H);
            return -1;
        }
        return 0;
    }
    snprintf(d->tmp, sizeof d->tmp, "%s.tmp", path);
    double k = 72.0 / (d->dpi > 0 ? d->dpi : TAXIS_FIG_VECTOR_DPI);
    if (d->fmt == TAXIS_FIG_SVG) {
        d->svg = fopen(d->tmp, "w");
        if (!d->svg) {
            snprintf(err, errlen, "%s: cannot create: %s", d->tmp, strerror(errno));
            return -1;
        }
        /* the page in points, drawn in pixels (the viewBox) */
        fprintf(d->svg,
                "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" "
                "version=\"1.1\" width=\"%.6gpt\" height=\"%.6gpt\" viewBox=\"0 0 %d %d\">\n"
                "<rect width=\"%d\" height=\"%d\" fill=\"#ffffff\"/>\n",
                W * k, H * k, W, H, W, H);
        return 0;
    }
    d->surface = cairo_pdf_surface_create(d->tmp, W * k, H * k);
    if (cairo_surface_status(d->surface) != CAIRO_STATUS_SUCCESS) {
        snprintf(err, errlen, "%s: cannot create: %s", d->tmp, strerror(errno));
        return -1;
    }
    d->cr = cairo_create(d->surface);
    cairo_scale(d->cr, k, k);
    cairo_set_source_rgb(d->cr, 1, 1, 1);
    cairo_paint(d->cr);
    cairo_set_font_face(d->cr, d->cface);
    cairo_set_font_size(d->cr, d->fs);
    cairo_font_options_t *o = cairo_font_options_create();
    cairo_font_options_set_hint_metrics(o, CAIRO_HINT_METRICS_OFF);
    cairo_font_options_set_hint_style(o, CAIRO_HINT_STYLE_NONE);
    cairo_set_font_options(d->cr, o);
    cairo_font_options_destroy(o);
    return 0;
}

/* ---- SVG ---------------------------------------------------------------- */

struct bytes {
    unsigned char *p;
    size_t n, cap;
};

static cairo_status_t bytes_write(void *closure, const unsigned char *data, unsigned int len)
{
    struct bytes *b = closure;
    if (b->n + len > b->cap) {
        size_t cap = (b->n + len) * 2;
        unsigned char *p = realloc(b->p, cap);
        if (!p) return CAIRO_STATUS_NO_MEMORY;
        b->p = p;
        b->cap = cap;
    }
    memcpy(b->p + b->n, data, len);
    b->n += len;
    return CAIRO_STATUS_SUCCESS;
}

static void base64(FILE *f, const unsigned char *p, size_t n)
{
    static const char a[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    for (size_t i = 0; i < n; i += 3) {
        unsigned v = (unsigned)p[i] << 16 | (i + 1 < n ? (unsigned)p[i + 1] << 8 : 0) |
                     (i + 2 < n ? p[i + 2] : 0);
        fputc(a[v >> 18 & 63], f);
        fputc(a[v >> 12 & 63], f);
        fputc(i + 1 < n ? a[v >> 6 & 63] : '=', f);
        fputc(i + 2 < n ? a[v & 63] : '=', f);
    }
}

/* The image as an embedded PNG at its own resolution, pixels kept sharp. */
static int svg_image(struct figdraw *d, cairo_surface_t *img, int w, int h, int x, int y)
{
    struct bytes b = { 0 };
    if (cairo_surface_write_to_png_stream(img, bytes_write, &b) != CAIRO_STATUS_SUCCESS) {
        free(b.p);
        return -1;
    }
    fprintf(d->svg,
            "<image x=\"%d\" y=\"%d\" width=\"%d\" height=\"%d\" style=\"image-rendering:pixelated\" "
            "preserveAspectRatio=\"none\" xlink:href=\"data:image/png;base64,",
            x, y, w, h);
    base64(d->svg, b.p, b.n);
    fputs("\"/>\n", d->svg);
    free(b.p);
    return 0;
}

static void svg_colour(char buf[8], const uint8_t col[3])
{
    snprintf(buf, 8, "#%02x%02x%02x", col[0], col[1], col[2]);
}

/* Text as an SVG text element, XML's five special characters escaped. */
static void svg_text(struct figdraw *d, const char *s, double x, double y, int align, const uint8_t col[3])
{
    static const char *const anchor[] = { "start", "middle", "end" };
    char c[8];
    svg_colour(c, col);
    fprintf(d->svg,
            "<text x=\"%.6g\" y=\"%.6g\" font-family=\"%s\" font-size=\"%.6g\" text-anchor=\"%s\" "
            "fill=\"%s\" xml:space=\"preserve\">",
            x, y, d->face->family_name ? d->face->family_name : "DejaVu Sans", d->fs, anchor[align], c);
    for (const char *p = s; *p; p++) {
        if (*p == '<') fputs("&lt;", d->svg);
        else if (*p == '>') fputs("&gt;", d->svg);
        else if (*p == '&') fputs("&amp;", d->svg);
        else if (*p == '"') fputs("&quot;", d->svg);
        else if (*p == '\'') fputs("&apos;", d->svg);
        else fputc(*p, d->svg);
    }
    fputs("</text>\n", d->svg);
}

/* ---- drawing -------------------------------------------------------------- */

static void set_colour(struct figdraw *d, const uint8_t col[3])
{
    cairo_set_source_rgb(d->cr, col[0] / 255.0, col[1] / 255.0, col[2] / 255.0);
}

int figdraw_image(struct figdraw *d, const uint8_t *rgb, int w, int h, int x, int y)
{
    if (d->fmt == TAXIS_FIG_PNG) {
        for (int j = 0; j < h; j++)
            memcpy(d->canvas.rgb + ((size_t)(y + j) * d->canvas.w + x) * 3, rgb + (size_t)j * w * 3,
                   (size_t)w * 3);
        return 0;
    }
    cairo_surface_t *img = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
    if (cairo_surface_status(img) != CAIRO_STATUS_SUCCESS) {
        cairo_surface_destroy(img);
        return -1;
    }
    cairo_surface_flush(img);
    unsigned char *data = cairo_image_surface_get_data(img);
    int stride = cairo_image_surface_get_stride(img);
    for (int j = 0; j < h; j++) {
        uint32_t *row = (uint32_t *)(void *)(data + (size_t)j * stride);
        const uint8_t *p = rgb + (size_t)j * w * 3;
        for (int i = 0; i < w; i++)
            row[i] = (uint32_t)p[3 * i] << 16 | (uint32_t)p[3 * i + 1] << 8 | p[3 * i + 2];
    }
    cairo_surface_mark_dirty(img);
    if (d->svg) {
        int rc = svg_image(d, img, w, h, x, y);
        cairo_surface_destroy(img);
        return rc;
    }
    cairo_set_source_surface(d->cr, img, x, y);
    /* the panel's own pixels: no smoothing between them when zoomed */
    cairo_pattern_set_filter(cairo_get_source(d->cr), CAIRO_FILTER_NEAREST);
    cairo_rectangle(d->cr, x, y, w, h);
    cairo_fill(d->cr);
    cairo_surface_destroy(img);
    return 0;
}

void figdraw_fill(struct figdraw *d, int x0, int y0, int x1, int y1, const uint8_t col[3])
{
    if (d->fmt == TAXIS_FIG_PNG) {
        taxis_canvas_fill(&d->canvas, x0, y0, x1, y1, col);
        return;
    }
    if (d->svg) {
        char c[8];
        svg_colour(c, col);
        fprintf(d->svg, "<rect x=\"%d\" y=\"%d\" width=\"%d\" height=\"%d\" fill=\"%s\"/>\n", x0, y0, x1 - x0,
                y1 - y0, c);
        return;
    }
    set_colour(d, col);
    cairo_rectangle(d->cr, x0, y0, x1 - x0, y1 - y0);
    cairo_fill(d->cr);
}

void figdraw_frame(struct figdraw *d, int x, int y, int w, int h, const uint8_t col[3])
{
    if (d->fmt == TAXIS_FIG_PNG) {
        taxis_canvas_frame(&d->canvas, x, y, w, h, col);
        return;
    }
    if (d->svg) {
        char c[8];
        svg_colour(c, col);
        fprintf(d->svg,
                "<rect x=\"%.1f\" y=\"%.1f\" width=\"%d\" height=\"%d\" fill=\"none\" stroke=\"%s\" "
                "stroke-width=\"1\"/>\n",
                x - 0.5, y - 0.5, w + 1, h + 1, c);
        return;
    }
    set_colour(d, col);
    cairo_set_line_width(d->cr, 1.0);
    cairo_rectangle(d->cr, x - 0.5, y - 0.5, w + 1.0, h + 1.0);
    cairo_stroke(d->cr);
}

int figdraw_text(struct figdraw *d, const char *s, double x, double y, int align, const uint8_t col[3])
{
    if (d->fmt == TAXIS_FIG_PNG) {
        char a[1024];
        ascii_of(s, a, sizeof a);
        return taxis_canvas_text(&d->canvas, d->font, a, x, y, align, 0, col);
    }
    if (d->svg) {
        svg_text(d, s, x, y, align, col);
        return 0;
    }
    set_colour(d, col);
    cairo_move_to(d->cr, x - figdraw_text_width(d, s) * align / 2.0, y);
    cairo_show_text(d->cr, s);
    return cairo_status(d->cr) == CAIRO_STATUS_SUCCESS ? 0 : -1;
}

int figdraw_finish(struct figdraw *d, char *err, size_t errlen)
{
    if (d->fmt == TAXIS_FIG_PNG)
        return taxis_png_write_rgb_dpi(d->path, d->canvas.rgb, d->canvas.w, d->canvas.h, 6, d->dpi, err,
                                       errlen);
    if (d->svg) {
        fputs("</svg>\n", d->svg);
        int bad = ferror(d->svg);
        bad |= fclose(d->svg);
        d->svg = NULL;
        if (bad) {
            snprintf(err, errlen, "%s: write failed: %s", d->tmp, strerror(errno));
            remove(d->tmp);
            return -1;
        }
    } else {
        cairo_destroy(d->cr);
        d->cr = NULL;
        cairo_surface_finish(d->surface);
        cairo_status_t st = cairo_surface_status(d->surface);
        cairo_surface_destroy(d->surface);
        d->surface = NULL;
        if (st != CAIRO_STATUS_SUCCESS) {
            snprintf(err, errlen, "%s: %s", d->tmp, cairo_status_to_string(st));
            remove(d->tmp);
            return -1;
        }
    }
    if (rename(d->tmp, d->path) != 0) {
        snprintf(err, errlen, "%s: cannot rename %s: %s", d->path, d->tmp, strerror(errno));
        remove(d->tmp);
        return -1;
    }
    return 0;
}
