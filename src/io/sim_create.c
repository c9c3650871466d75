/* sim_create: a simulation from a scene -- the init file read, the model
 * made from its parameters, the scene kept beside it. */
#include "sim_create.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>

#include "model/sim_internal.h"
#include "scene/positions.h"
#include "scene/scene_internal.h"

int taxis_sim_attach_scene(struct taxis_sim *sim, const struct taxis_scene *s, char *err, size_t errlen)
{
    struct taxis_scene *copy = taxis_scene_copy(s);
    if (!copy) {
        snprintf(err, errlen, "out of memory for a scene");
        errno = ENOMEM;
        return -1;
    }
    copy->model = *taxis_sim_model(sim);
    taxis_sim_keep_scene(sim, copy, taxis_scene_free);
    taxis_sim_count_groups_every(sim, s->dump_every);
    return 0;
}

struct taxis_sim *taxis_sim_create(const struct taxis_scene *s, char *err, size_t errlen)
{
    double *x0 = NULL, *y0 = NULL;
    long n0 = 0;
    if (s->model.init == TAXIS_INIT_FILE) {
        n0 = taxis_read_positions(s->model.init_file, &x0, &y0, err, errlen);
        if (n0 < 0) {
            errno = EINVAL;
            return NULL;
        }
    }
    struct taxis_sim *sim = taxis_sim_create_model(&s->model, x0, y0, n0, err, errlen);
    free(x0);
    free(y0);
    if (sim && taxis_sim_attach_scene(sim, s, err, errlen) != 0) {
        taxis_sim_free(sim);
        errno = ENOMEM;
        return NULL;
    }
    return sim;
}
