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

#include <taxis/scene.h>
#include <taxis/sim.h>

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: embed SCENE.yaml\n");
        return 2;
    }
    char err[2048];
    struct taxis_scene scene;
    /* --set-like overrides, applied after the file and validated alike */
    const char *const sets[] = { "detection.enabled=true" };
    if (taxis_scene_load(&scene, argv[1], sets, 1, err, sizeof err) != 0) {
        fprintf(stderr, "embed: %s\n", err);
        return 2;
    }
    struct taxis_sim *sim = taxis_sim_create(&scene, err, sizeof err);
    if (!sim) {
        fprintf(stderr, "embed: %s\n", err);
        return 2;
    }
    const long steps = scene.steps < 60 ? scene.steps : 60;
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
