/* scene: every parameter of a run -- the model's, the rendering's, the
 * video's, the output's and the figure's -- as dotted keys (docs/SCENE.md).
 * A scene starts at the defaults, then reads a YAML file, then takes
 * key = value settings, each checked as the command checks --set.
 *
 *     char err[1024];
 *     struct taxis_scene *s = taxis_scene_create("scene.yaml", err, sizeof err);
 *     if (!s || taxis_scene_set(s, "agents.count", "2500", err, sizeof err)
 *         || taxis_scene_validate(s, err, sizeof err)) ... err says why
 *     char v[64];
 *     taxis_scene_get(s, "time.dt", v, sizeof v);        v = "0.001"
 *     taxis_scene_free(s);
 *
 * struct taxis_scene is opaque: a new key changes no layout. Errors fill
 * the caller's err buffer (errlen bytes) as "file:line: key: what is
 * wrong" ("--set: key: ..." for taxis_scene_set). */
#ifndef TAXIS_SCENE_H
#define TAXIS_SCENE_H

#include <stddef.h>
#include <stdio.h>
#include "taxis/status.h"

struct taxis_scene; /* opaque */

/* A new scene: the defaults, then the keys of the YAML file path (NULL or
 * "": the defaults only), then the checks across keys
 * (taxis_scene_validate). The caller owns it (taxis_scene_free). NULL with
 * err filled "file:line: key: ..." (an unknown key names the nearest valid
 * one and the section's keys), or "out of memory". */
TAXIS_API struct taxis_scene *taxis_scene_create(const char *path, char *err, size_t errlen);
/* A copy of s the caller owns, or NULL out of memory. */
TAXIS_API struct taxis_scene *taxis_scene_copy(const struct taxis_scene *s);
/* NULL: nothing. */
TAXIS_API void taxis_scene_free(struct taxis_scene *s);

/* Set key (dotted, "agents.count") to value as `taxis run --set
 * key=value` would: the same parse, bounds and messages; a list is
 * comma-separated ("signal,links"; disks "x,y,r;x,y,r"). A rejected value
 * leaves s unchanged. Cross-key checks are not run: call
 * taxis_scene_validate after the last setting. Returns TAXIS_OK,
 * TAXIS_E_KEY (unknown key: err suggests the nearest) or TAXIS_E_VALUE. */
TAXIS_API int taxis_scene_set(struct taxis_scene *s, const char *key, const char *value, char *err,
                              size_t errlen);
/* Key's value as text that taxis_scene_set takes back to the same value,
 * as the resolved YAML writes it: lists comma-separated (disks "x,y,r;..."),
 * booleans true/false, reals the shortest text that reads back to the same
 * double. Returns TAXIS_OK, TAXIS_E_KEY, or TAXIS_ERROR when len is too
 * small (buf then holds "" when len > 0). */
TAXIS_API int taxis_scene_get(const struct taxis_scene *s, const char *key, char *buf, size_t len);

/* The checks that involve several keys (discs inside the domain, the init
 * file readable, figure.steps within time.steps, ...). Returns TAXIS_OK,
 * or TAXIS_E_VALUE with err filled, naming the key at fault and the fix. */
TAXIS_API int taxis_scene_validate(const struct taxis_scene *s, char *err, size_t errlen);

/* Write the scene to f, every key, as YAML that taxis_scene_create reads
 * back to the same scene (so a run can be repeated bit for bit). Returns
 * TAXIS_OK, or TAXIS_E_IO when f reports a write error. */
TAXIS_API int taxis_scene_write(const struct taxis_scene *s, FILE *f);
/* The same YAML in a string the caller frees with taxis_free; NULL out of
 * memory. */
TAXIS_API char *taxis_scene_to_yaml(const struct taxis_scene *s);
/* Free what a libtaxis function allocated for the caller. NULL: nothing. */
TAXIS_API void taxis_free(void *p);

/* The scene's keys: their number, and key i's (0 <= i < count; NULL
 * outside) dotted name, type and documentation, in the order
 * taxis_scene_write prints them. Types: "bool", "int", "real", "text",
 * "choice", "list" (comma-separated names), "reals" (a list of numbers),
 * "disks" (a list of [x, y, r]), "steps" (a list of integers). The doc is
 * one line: the meaning, the default, the range. All are static strings. */
TAXIS_API int taxis_scene_key_count(void);
TAXIS_API const char *taxis_scene_key_name(int i);
TAXIS_API const char *taxis_scene_key_type(int i);
TAXIS_API const char *taxis_scene_key_doc(int i);

#endif
