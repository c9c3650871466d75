/* test_api: a run through the public headers alone, linked against
 * libtaxis.so, as a binding drives it: the scene of a run folder, the
 * simulation stepped to the last frame, drawn with taxis_render_sim and
 * compared with the frame `taxis run` wrote there, byte for byte; a
 * checkpoint saved half-way, loaded, and stepped on to the same positions
 * bit for bit; a checkpoint refused for another scene.
 *
 *   test_api RUN_DIR STEPS   (RUN_DIR made by taxis run, frames at STEPS) */
#include "taxis/checkpoint.h"
#include "taxis/render.h"
#include "taxis/scene.h"
#include "taxis/sim.h"

#include <png.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"

static struct taxis_sim *run_to(const struct taxis_scene *s, long steps, char *err, size_t n)
{
    struct taxis_sim *sim = taxis_sim_create(s, err, n);
    if (!sim || taxis_sim_prepare(sim, err, n) != TAXIS_OK) return taxis_sim_free(sim), NULL;
    while (taxis_sim_steps_done(sim) < steps)
        if (taxis_sim_step(sim, err, n) != TAXIS_OK) return taxis_sim_free(sim), NULL;
    return sim;
}

static int same_positions(const struct taxis_sim *a, const struct taxis_sim *b)
{
    const double *xa, *ya, *xb, *yb;
    size_t n = taxis_sim_agent_count(a);
    taxis_sim_positions(a, &xa, &ya);
    taxis_sim_positions(b, &xb, &yb);
    return n == taxis_sim_agent_count(b) && !memcmp(xa, xb, n * sizeof *xa) &&
           !memcmp(ya, yb, n * sizeof *ya);
}

static void test_render(const struct taxis_scene *s, const char *dir, long steps)
{
    char err[1024], png[2048];
    struct taxis_sim *sim = run_to(s, steps, err, sizeof err);
    CHECKF(sim != NULL, "%s", err);
    struct taxis_renderer *r = taxis_renderer_for_scene(s, err, sizeof err);
    CHECKF(r != NULL, "%s", err);
    if (!sim || !r) goto end;
    int w, h;
    taxis_renderer_size(r, &w, &h);
    uint8_t *mine = malloc((size_t)w * h * 4), *theirs = malloc((size_t)w * h * 4);
    CHECK(taxis_render_sim(r, sim, mine, err, sizeof err) == TAXIS_OK);
    snprintf(png, sizeof png, "%s/frames/%06ld.png", dir, steps);
    png_image im = { .version = PNG_IMAGE_VERSION };
    int ok = png_image_begin_read_from_file(&im, png);
    CHECKF(ok && (int)im.width == w && (int)im.height == h, "%s: %s", png, im.message);
    if (ok) {
        im.format = PNG_FORMAT_RGBA;
        CHECK(png_image_finish_read(&im, NULL, theirs, 0, NULL));
        long differ = 0;
        for (size_t i = 0; i < (size_t)w * h * 4; i++) differ += mine[i] != theirs[i];
        CHECKF(differ == 0, "%ld bytes differ from %s", differ, png);
        long lit = 0;
        for (size_t i = 0; i < (size_t)w * h * 4; i += 4) lit += mine[i] != mine[0];
        CHECKF(lit > 100, "the frame is flat (%ld pixels differ from the first)", lit);
    }
    free(mine);
    free(theirs);
end:
    taxis_renderer_free(r);
    taxis_sim_free(sim);
}

static void test_checkpoint(const struct taxis_scene *s, const char *dir, long steps)
{
    char err[1024], path[2048];
    snprintf(path, sizeof path, "%s/api.ckpt", dir);
    struct taxis_sim *half = run_to(s, steps / 2, err, sizeof err);
    CHECKF(half != NULL, "%s", err);
    if (!half) return;
    CHECKF(taxis_checkpoint_save(half, path, err, sizeof err) == TAXIS_OK, "%s", err);
    CHECK(taxis_checkpoint_step(path, err, sizeof err) == steps / 2);
    struct taxis_sim *back = taxis_checkpoint_load(path, s, err, sizeof err);
    CHECKF(back != NULL && taxis_sim_steps_done(back) == steps / 2, "%s", err);
    while (back && taxis_sim_steps_done(back) < steps)
        CHECK(taxis_sim_step(back, err, sizeof err) == TAXIS_OK);
    while (taxis_sim_steps_done(half) < steps) CHECK(taxis_sim_step(half, err, sizeof err) == TAXIS_OK);
    CHECK(back && same_positions(half, back));
    /* another scene: refused, saying why */
    struct taxis_scene *other = taxis_scene_copy(s);
    CHECK(taxis_scene_set(other, "agents.mass", "5e-4", err, sizeof err) == TAXIS_OK);
    struct taxis_sim *no = taxis_checkpoint_load(path, other, err, sizeof err);
    CHECKF(no == NULL && strstr(err, "another scene"), "'%s'", err);
    taxis_sim_free(no);
    taxis_scene_free(other);
    taxis_sim_free(back);
    taxis_sim_free(half);
    remove(path);
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: test_api RUN_DIR STEPS\n");
        return 2;
    }
    char err[1024], scene[2048];
    snprintf(scene, sizeof scene, "%s/scene.resolved.yaml", argv[1]);
    struct taxis_scene *s = taxis_scene_create(scene, err, sizeof err);
    if (!s) {
        fprintf(stderr, "test_api: %s\n", err);
        return 2;
    }
    long steps = strtol(argv[2], NULL, 10);
    test_render(s, argv[1], steps);
    test_checkpoint(s, argv[1], steps);
    taxis_scene_free(s);
    if (check_failures) {
        fprintf(stderr, "test_api: %d failed\n", check_failures);
        return 1;
    }
    printf("test_api: all passed\n");
    return 0;
}
