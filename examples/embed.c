/* embed: the smallest useful program against libtaxis. It loads a scene,
 * turns detection on, runs up to 60 steps and prints how many structures
 * the Hopfield network of agents found, and where the densest agent is.
 * No GL, no video: the model alone.
 *
 *   cc embed.c $(pkg-config --cflags --libs taxis) -o embed
 *   ./embed scenes/default.yaml
 *
 * or with CMake: find_package(taxis) and target_link_libraries(... taxis::taxis)
 * (examples/CMakeLists.txt). */
#include <stdio.h>
#include <stdlib.h>

#include <taxis/scene.h>
#include <taxis/sim.h>

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: embed SCENE.yaml\n");
        return 2;
    }
    char err[2048];
    /* the defaults, then the file; then a setting as --set gives it */
    struct taxis_scene *scene = taxis_scene_create(argv[1], err, sizeof err);
    if (!scene || taxis_scene_set(scene, "detection.enabled", "true", err, sizeof err) != TAXIS_OK ||
        taxis_scene_validate(scene, err, sizeof err) != TAXIS_OK) {
        fprintf(stderr, "embed: %s\n", err);
        taxis_scene_free(scene);
        return 2;
    }
    /* every key reads back as text, e.g. the run's length */
    char text[32];
    taxis_scene_get(scene, "time.steps", text, sizeof text);
    const long scene_steps = strtol(text, NULL, 10);
    struct taxis_sim *sim = taxis_sim_create(scene, err, sizeof err);
    taxis_scene_free(scene); /* the simulation keeps its own copy */
    if (!sim) {
        fprintf(stderr, "embed: %s\n", err);
        return 2;
    }
    const long steps = scene_steps < 60 ? scene_steps : 60;
    int rc = taxis_sim_prepare(sim, err, sizeof err);
    for (long k = 0; k < steps && rc == 0; k++) rc = taxis_sim_step(sim, err, sizeof err);
    if (rc == 0) {
        const struct taxis_step_stats *st = taxis_sim_stats(sim);
        printf("%ld steps, %ld structures, %ld active agents, max density %.4g\n", st->step, st->structures,
               st->active, st->max_density);
        /* the state itself, read-only, one value an agent */
        const double *x, *y, *u = taxis_sim_density(sim);
        taxis_sim_positions(sim, &x, &y);
        size_t densest = 0;
        for (size_t i = 1; i < taxis_sim_agent_count(sim); i++)
            if (u[i] > u[densest]) densest = i;
        printf("densest agent %zu, u = %.4g, now at (%.4f, %.4f)\n", densest, u[densest], x[densest],
               y[densest]);
    } else {
        fprintf(stderr, "embed: %s\n", err);
    }
    taxis_sim_free(sim);
    return rc == 0 ? 0 : 1;
}
