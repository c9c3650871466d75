/* drawcheck: the files a run reads once it draws, checked before it
 * writes anything (drawcheck.h). */
#include "drawcheck.h"

#include <stdio.h>

#include "model/safefile.h"
#include "model/taxis_limits.h"
#include "model/util.h"
#include "render/renderer.h"
#include "render/text.h"
#include "scene/scene_internal.h"

int taxis_run_draws(const struct taxis_scene *s, int reference)
{
    if (!s->render) return 0;
    const int frames = s->png || s->video || reference;
    int uses = 0;
    if ((frames && (s->layers & TAXIS_LAYER_OVERLAYS)) || s->nmontage || s->plots) uses |= TAXIS_DRAWS_FONT;
    if (frames || s->nmontage) uses |= TAXIS_DRAWS_GL;
    return uses;
}

/* The font FreeType reads, at the size the plots use. */
static int check_font(const struct taxis_scene *s, char *err, size_t errlen)
{
    char why[TAXIS_MSG_MAX];
    struct taxis_font *f = taxis_font_load(s->font, 12, why, sizeof why);
    if (f) {
        taxis_font_free(f);
        return 0;
    }
    taxis_scene_key_error(s, "render.font", err, errlen, "'%s' is not a font FreeType can read", s->font);
    return 2;
}

/* Every shader the renderer reads there, then each program built from
 * them in a GL context of the scene's backend. */
static int check_shaders(const struct taxis_scene *s, char *err, size_t errlen)
{
    char why[TAXIS_MSG_MAX];
    const char *name;
    for (int i = 0; (name = taxis_renderer_shader_name(i)); i++) {
        char path[TAXIS_PATH_MAX + 64];
        snprintf(why, sizeof why, "its path is too long");
        if (taxis_path_join(path, sizeof path, s->shader_dir, name) == 0 &&
            taxis_path_readable(path, TAXIS_READ_FILE, why, sizeof why) == 0)
            continue;
        taxis_scene_key_error(s, "render.shader_dir", err, errlen,
                              "the folder must hold every shader (%s): %s", name, why);
        return 2;
    }
    struct taxis_render_options o;
    taxis_render_options_from_scene(&o, s);
    const int rc = taxis_renderer_check_shaders(&o, why, sizeof why);
    if (rc == TAXIS_SHADERS_BAD) {
        taxis_scene_key_error(s, "render.shader_dir", err, errlen, "%s", why);
        return 2;
    }
    if (rc != 0) {
        snprintf(err, errlen, "render.shader_dir: no GL context to build the shaders in: %s", why);
        return 1;
    }
    return 0;
}

int taxis_run_check_drawing(const struct taxis_scene *s, int reference, char *err, size_t errlen)
{
    const int uses = taxis_run_draws(s, reference);
    int rc = 0;
    if ((uses & TAXIS_DRAWS_FONT) && s->font[0]) rc = check_font(s, err, errlen);
    if (!rc && (uses & TAXIS_DRAWS_GL) && s->shader_dir[0]) rc = check_shaders(s, err, errlen);
    return rc;
}
