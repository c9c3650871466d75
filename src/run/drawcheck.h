/* drawcheck: the files a run reads only once it draws -- render.font,
 * read by FreeType, and render.shader_dir's shaders, built by GL --
 * checked before the run writes anything, by a new run, a resumed one and
 * a sweep for each of its runs. The scene's own checks (when it is read,
 * by `info` too) tell a file from a folder; only FreeType tells a font
 * from another file, only GL a shader that compiles, and both load the
 * media module (modules.h), which `info` and a run that draws nothing do
 * not. */
#ifndef TAXIS_RUN_DRAWCHECK_H
#define TAXIS_RUN_DRAWCHECK_H

#include <stddef.h>

struct taxis_scene;

/* What a run of s reads of those files (reference: --reference given): */
#define TAXIS_DRAWS_FONT 1 /* render.font: the frames' overlays, the montage's labels, the plots */
#define TAXIS_DRAWS_GL 2   /* render.shader_dir: the frames and the montage's panels */
int taxis_run_draws(const struct taxis_scene *s, int reference);

/* render.font and render.shader_dir as the run of s will read them, where
 * it reads them: 0; 2 when one is wrong (err: "file:line: key: what is
 * wrong", at the key's line in the scene; a shader's error names its file
 * and quotes GL's log); 1 when no GL context could be made to build the
 * shaders in (err says why: the run's first frame would fail the same). */
int taxis_run_check_drawing(const struct taxis_scene *s, int reference, char *err, size_t errlen);

#endif
