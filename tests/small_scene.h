/* test_small_scene: the C tests' small scene (tests/lib.sh's small_scene is the
 * command's): n agents of equal mass 1/n with zones of at least h_min on a
 * grid of patches x patches, detection learning after learn_after steps,
 * `steps` steps with the CFL guard clamping. A test changes what its case
 * needs after it. */
#ifndef TAXIS_TEST_SMALL_SCENE_H
#define TAXIS_TEST_SMALL_SCENE_H

#include <stdio.h>

#include "scene/scene_internal.h"

static inline void test_small_scene(struct taxis_scene *s, const char *name, long n, double h_min,
                                    int patches, int learn_after, long steps)
{
    taxis_scene_defaults(s);
    snprintf(s->name, sizeof s->name, "%s", name);
    s->model.count = n;
    s->model.mass = 1.0 / (double)n;
    s->model.h_min = h_min;
    s->model.patches = patches;
    s->model.detection = 1;
    s->model.learn_after = learn_after;
    s->model.steps = steps;
    s->model.cfl_action = TAXIS_CFL_CLAMP;
}

#endif
