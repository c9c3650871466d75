/* scene_write: the scene written back, every key resolved, as YAML that
 * taxis_scene_load reads back to the same scene -- through libyaml's
 * emitter (yaml_util.c), so that every string returns as it was -- and one
 * key's value as the text taxis_scene_set takes back (taxis_scene_get);
 * each value as its type's entry writes it (scene_types.c). */
#include "scene_keys.h"

#include "yaml_util.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int taxis_scene_write(const struct taxis_scene *s, FILE *f)
{
    char section[32] = "";
    struct taxis_yaml_emit e;

    fputs("# taxis scene, every key resolved (docs/SCENE.md)\n", f);
    taxis_yaml_begin(&e, f);
    taxis_yaml_map(&e, 1);
    for (int i = 0; i < taxis_scene_nkeys; i++) {
        const struct taxis_key *k = &taxis_scene_keys[i];
        const char *dot = strchr(k->name, '.');
        if (!dot) {
            if (section[0]) taxis_yaml_map(&e, 0);
            section[0] = '\0';
            taxis_yaml_scalar(&e, k->name, 0);
        } else {
            size_t n = (size_t)(dot - k->name);
            if (strlen(section) != n || strncmp(section, k->name, n) != 0) {
                if (section[0]) taxis_yaml_map(&e, 0);
                snprintf(section, sizeof section, "%.*s", (int)n, k->name);
                taxis_yaml_scalar(&e, section, 0);
                taxis_yaml_map(&e, 1);
            }
            taxis_yaml_scalar(&e, dot + 1, 0);
        }
        taxis_key_type_ops[k->type].write(s, k, &e);
    }
    if (section[0]) taxis_yaml_map(&e, 0);
    taxis_yaml_map(&e, 0);
    return taxis_yaml_end(&e, f) == 0 ? TAXIS_OK : TAXIS_E_IO;
}

char *taxis_scene_to_yaml(const struct taxis_scene *s)
{
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    if (!f) return NULL;
    int rc = taxis_scene_write(s, f);
    if (fclose(f) != 0 || rc != TAXIS_OK) {
        free(text);
        return NULL;
    }
    return text;
}

/* ---- one key as text (taxis_scene_get) ------------------------------------ */

int taxis_scene_get(const struct taxis_scene *s, const char *key, char *buf, size_t len)
{
    int i = key ? taxis_scene_key_index(key) : -1;
    if (i < 0) return TAXIS_E_KEY;
    if (!buf || len == 0) return TAXIS_ERROR;
    struct taxis_scene_text t = { buf, 0, len, 0 };
    buf[0] = '\0';
    const struct taxis_key *k = &taxis_scene_keys[i];
    taxis_key_type_ops[k->type].get(s, k, &t);
    if (t.over) {
        buf[0] = '\0';
        return TAXIS_ERROR;
    }
    return TAXIS_OK;
}
