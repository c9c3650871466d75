/* text: renders printable ASCII with FreeType into a coverage atlas and lays
 * strings out as quads; the renderer uploads the atlas and draws the quads. */
#include "text.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <ft2build.h>
#include FT_FREETYPE_H

#include "model/safefile.h"

#define FIRST_CHAR 32
#define LAST_CHAR 126
#define NGLYPH (LAST_CHAR - FIRST_CHAR + 1)
#define ATLAS_W 512

struct glyph {
    int w, h;       /* bitmap size */
    int left, top;  /* bearing: bitmap origin relative to the pen on the baseline */
    double advance; /* pixels */
    int ax, ay;     /* position in the atlas */
};

struct taxis_font {
    struct glyph g[NGLYPH];
    uint8_t *atlas;
    int aw, ah;
    int ascent, line_height;
};

static const char default_font[] = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

/* Depth-limited search for a file called name under dir (no fontconfig). */
static int find_file(const char *dir, const char *name, char *out, size_t outlen, int depth)
{
    if (depth > 6) return 0;
    DIR *d = opendir(dir);
    if (!d) return 0;
    struct dirent *e;
    int found = 0;
    while (!found && (e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.') continue;
        char path[1024];
        if ((size_t)snprintf(path, sizeof path, "%s/%s", dir, e->d_name) >= sizeof path) continue;
        struct stat st;
        if (stat(path, &st) != 0) continue;
        if (S_ISDIR(st.st_mode)) {
            found = find_file(path, name, out, outlen, depth + 1);
        } else if (strcmp(e->d_name, name) == 0) {
            snprintf(out, outlen, "%s", path);
            found = 1;
        }
    }
    closedir(d);
    return found;
}

struct taxis_font *taxis_font_load(const char *path, int pixel_size, char *err, size_t errlen)
{
    char found[1024];
    if (!path || !*path) {
        struct stat st;
        if (stat(default_font, &st) == 0) path = default_font;
        else if (find_file("/usr/share/fonts", "DejaVuSans.ttf", found, sizeof found, 0)) path = found;
        else {
            snprintf(err, errlen,
                     "font: DejaVuSans.ttf not found under /usr/share/fonts "
                     "(install fonts-dejavu-core or set render.font)");
            return NULL;
        }
    }
    FT_Library lib;
    if (FT_Init_FreeType(&lib)) {
        snprintf(err, errlen, "font: FreeType initialisation failed");
        return NULL;
    }
    FT_Face face;
    /* a FIFO or a device would block FreeType's open for ever */
    const int fd = taxis_open_regular(path, O_RDONLY);
    if (fd < 0) {
        snprintf(err, errlen, "font: cannot open %s: %s", path, taxis_open_why(errno));
        FT_Done_FreeType(lib);
        return NULL;
    }
    close(fd);
    if (FT_New_Face(lib, path, 0, &face)) {
        snprintf(err, errlen, "font: cannot open %s", path);
        FT_Done_FreeType(lib);
        return NULL;
    }
    struct taxis_font *f = calloc(1, sizeof *f);
    if (!f || FT_Set_Pixel_Sizes(face, 0, (FT_UInt)pixel_size)) {
        snprintf(err, errlen, "font: cannot use %s at %d px", path, pixel_size);
        free(f);
        FT_Done_Face(face);
        FT_Done_FreeType(lib);
        return NULL;
    }
    f->ascent = (int)(face->size->metrics.ascender >> 6);
    f->line_height = (int)(face->size->metrics.height >> 6);

    /* Two passes: measure and place the glyphs in shelves, then copy the
     * bitmaps. A 2x2 solid block at (0,0) serves rectangles. */
    int x = 4, y = 0, shelf = 4;
    for (int pass = 0; pass < 2; pass++) {
        x = 4;
        y = 0;
        shelf = 4;
        for (int c = FIRST_CHAR; c <= LAST_CHAR; c++) {
            struct glyph *g = &f->g[c - FIRST_CHAR];
            if (FT_Load_Char(face, (FT_ULong)c, FT_LOAD_RENDER)) continue;
            FT_GlyphSlot s = face->glyph;
            int w = (int)s->bitmap.width, h = (int)s->bitmap.rows;
            if (x + w + 1 > ATLAS_W) {
                x = 0;
                y += shelf + 1;
                shelf = 0;
            }
            if (pass == 0) {
                g->w = w;
                g->h = h;
                g->left = s->bitmap_left;
                g->top = s->bitmap_top;
                g->advance = s->advance.x / 64.0;
                g->ax = x;
                g->ay = y;
            } else {
                for (int r = 0; r < h; r++)
                    memcpy(f->atlas + (size_t)(g->ay + r) * ATLAS_W + g->ax,
                           s->bitmap.buffer + (ptrdiff_t)r * s->bitmap.pitch, (size_t)w);
            }
            x += w + 1;
            if (h > shelf) shelf = h;
        }
        if (pass == 0) {
            f->aw = ATLAS_W;
            f->ah = y + shelf + 1;
            f->atlas = calloc((size_t)f->aw * (size_t)f->ah, 1);
            if (!f->atlas) break;
            f->atlas[0] = f->atlas[1] = f->atlas[ATLAS_W] = f->atlas[ATLAS_W + 1] = 255;
        }
    }
    FT_Done_Face(face);
    FT_Done_FreeType(lib);
    if (!f->atlas) {
        snprintf(err, errlen, "font: out of memory");
        free(f);
        return NULL;
    }
    return f;
}

void taxis_font_free(struct taxis_font *f)
{
    if (!f) return;
    free(f->atlas);
    free(f);
}

void taxis_font_atlas(const struct taxis_font *f, const uint8_t **pixels, int *width, int *height)
{
    *pixels = f->atlas;
    *width = f->aw;
    *height = f->ah;
}

int taxis_font_ascent(const struct taxis_font *f) { return f->ascent; }
int taxis_font_line_height(const struct taxis_font *f) { return f->line_height; }

double taxis_font_text_width(const struct taxis_font *f, const char *text)
{
    double w = 0.0;
    for (const unsigned char *p = (const unsigned char *)text; *p; p++)
        if (*p >= FIRST_CHAR && *p <= LAST_CHAR) w += f->g[*p - FIRST_CHAR].advance;
    return w;
}

size_t taxis_font_layout(const struct taxis_font *f, const char *text, double x, double y, float *quads,
                         size_t max_quads)
{
    size_t n = 0;
    /* Pen positions snap to whole pixels so glyph texels map 1:1. */
    x = floor(x + 0.5);
    y = floor(y + 0.5);
    for (const unsigned char *p = (const unsigned char *)text; *p && n < max_quads; p++) {
        if (*p < FIRST_CHAR || *p > LAST_CHAR) continue;
        const struct glyph *g = &f->g[*p - FIRST_CHAR];
        if (g->w > 0 && g->h > 0) {
            float *q = quads + 8 * n++;
            double x0 = floor(x + 0.5) + g->left, y0 = y - g->top;
            q[0] = (float)x0;
            q[1] = (float)y0;
            q[2] = (float)(x0 + g->w);
            q[3] = (float)(y0 + g->h);
            q[4] = (float)g->ax / f->aw;
            q[5] = (float)g->ay / f->ah;
            q[6] = (float)(g->ax + g->w) / f->aw;
            q[7] = (float)(g->ay + g->h) / f->ah;
        }
        x += g->advance;
    }
    return n;
}
