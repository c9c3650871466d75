/* scene_api: a scene as programs hold it (taxis/scene.h): made, copied and
 * freed on the heap, so that its layout stays the library's own. */
#include "scene_keys.h"

#include <stdlib.h>
#include <string.h>

struct taxis_scene *taxis_scene_create(const char *path, char *err, size_t errlen)
{
    struct taxis_scene *s = malloc(sizeof *s);
    if (!s) {
        if (err && errlen) snprintf(err, errlen, "out of memory for a scene");
        return NULL;
    }
    if (taxis_scene_load(s, path, NULL, 0, err, errlen) != 0) {
        free(s);
        return NULL;
    }
    return s;
}

struct taxis_scene *taxis_scene_copy(const struct taxis_scene *s)
{
    struct taxis_scene *c = malloc(sizeof *c);
    if (c) memcpy(c, s, sizeof *c);
    return c;
}

void taxis_scene_free(struct taxis_scene *s) { free(s); }

void taxis_free(void *p) { free(p); }
