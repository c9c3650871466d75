/* version_media: the media module's own part: the GL, libav, libpng,
 * libyaml and FreeType lines of `taxis --version` (version.h), asked of its
 * libraries, and the table of its functions the command calls
 * (lazy_media.h). */
#include <ft2build.h>
#include FT_FREETYPE_H
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <png.h>
#include <yaml.h>

#include "lazy_media.h"
#include "render/glctx.h"
#include "version.h"

static void av_line(FILE *f, const char *name, unsigned v)
{
    fprintf(f, "  %-11s %u.%u.%u\n", name, v >> 16, (v >> 8) & 255u, v & 255u);
}

void taxis_version_media(FILE *f)
{
    char err[512];
    struct taxis_glctx *c = taxis_glctx_create(TAXIS_BACKEND_OSMESA, 1, 1, err, sizeof err);
    fprintf(f, "  %-11s %s\n", "GL", c ? taxis_glctx_info(c) : err);
    taxis_glctx_free(c);
    av_line(f, "libavcodec", avcodec_version());
    av_line(f, "libavformat", avformat_version());
    fprintf(f, "  %-11s %s\n", "libpng", png_get_libpng_ver(NULL));
    fprintf(f, "  %-11s %s\n", "libyaml", yaml_get_version_string());
    FT_Library ft;
    if (FT_Init_FreeType(&ft) == 0) {
        FT_Int a, b, p;
        FT_Library_Version(ft, &a, &b, &p);
        fprintf(f, "  %-11s %d.%d.%d\n", "FreeType", (int)a, (int)b, (int)p);
        FT_Done_FreeType(ft);
    }
}

const struct taxis_media_fns *taxis_media_fns(void)
{
    static const struct taxis_media_fns fns = {
#define TAXIS_MEDIA_INIT(name) .name = name,
        TAXIS_MEDIA_FUNCTIONS(TAXIS_MEDIA_INIT)
#undef TAXIS_MEDIA_INIT
    };
    return &fns;
}
