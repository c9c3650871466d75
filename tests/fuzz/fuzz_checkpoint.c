/* fuzz_checkpoint: the checkpoint reader on any payload whose checksums
 * are right. The input is a checkpoint's step (8 bytes) and its payload;
 * the harness puts the header of a real checkpoint of its small scene
 * before it and makes both CRC-32s right, so that every input reaches the
 * reader's checks of the values themselves (a crafted file passes the
 * CRCs as easily). Oracle: a refusal names the file; an accepted
 * checkpoint holds its agents inside the domain and runs a step with no
 * sanitizer finding. TAXIS_FUZZ_SEED_OUT=DIR writes the seeds (the real
 * checkpoint's payload at a few steps) into DIR. */
#include <math.h>
#include <zlib.h>

#include "io/checkpoint_internal.h"
#include "scene/scene_internal.h"
#include "taxis/sim.h"
#include "model/sim_internal.h"

#include "fuzz_util.h"
#include "small_scene.h"

/* The header's layout (checkpoint.c): payload_crc at 20, payload_bytes
 * at 24, step at 40; its own CRC-32 in its last 4 of 256 bytes. */
enum { PAYLOAD_CRC = 20, PAYLOAD_BYTES = 24, STEP = 40, HEADER = 256, HEADER_CRC = 252 };

static struct taxis_scene scene;
static unsigned char header[HEADER];

/* The fuzzer's small scene: 40 agents on an 8 x 8 grid, detection on and
 * learning under way by step 4. */
static void make_scene(struct taxis_scene *s)
{
    test_small_scene(s, "fuzz", 40, 0.1, 8, 3, 50);
    s->model.neighbours = 8;
}

static void write_seed(const char *dir, long step, const struct taxis_checkpoint *c)
{
    char path[600];
    snprintf(path, sizeof path, "%s/step%ld", dir, step);
    FILE *f = fopen(path, "wb");
    if (!f) return;
    int64_t st = step;
    fwrite(&st, 8, 1, f);
    fwrite(c->buf + HEADER, 1, c->len - HEADER, f);
    fclose(f);
}

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    char err[1024];
    make_scene(&scene);
    struct taxis_sim *sim = taxis_sim_create(&scene, err, sizeof err);
    if (!sim || taxis_sim_prepare(sim, err, sizeof err) != 0) abort();
    struct taxis_checkpoint c = { 0 };
    struct taxis_run_marks m = { 0 };
    const char *seeds = getenv("TAXIS_FUZZ_SEED_OUT");
    for (long step = 0; step <= 8; step++) {
        if (step > 0 && taxis_sim_step(sim, err, sizeof err) != 0) abort();
        if (taxis_checkpoint_capture(&c, sim, &m, err, sizeof err) != 0) abort();
        if (seeds && (step == 0 || step == 4 || step == 8)) write_seed(seeds, step, &c);
    }
    memcpy(header, c.buf, HEADER);
    taxis_checkpoint_release(&c);
    taxis_sim_free(sim);
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 8 || size > (1u << 22)) return 0;
    unsigned char *b = malloc(HEADER + size - 8);
    if (!b) return 0;
    memcpy(b, header, HEADER);
    memcpy(b + STEP, data, 8);
    memcpy(b + HEADER, data + 8, size - 8);
    const uint64_t payload = size - 8;
    memcpy(b + PAYLOAD_BYTES, &payload, 8);
    uint32_t crc = (uint32_t)crc32(0L, b + HEADER, (uInt)payload);
    memcpy(b + PAYLOAD_CRC, &crc, 4);
    crc = (uint32_t)crc32(0L, b, HEADER_CRC);
    memcpy(b + HEADER_CRC, &crc, 4);
    const char *path = fuzz_file("checkpoint", b, HEADER + payload);
    free(b);

    char err[2048] = "";
    struct taxis_run_marks m = { 0 };
    struct taxis_sim *sim = taxis_checkpoint_resume(path, &scene, &m, err, sizeof err);
    if (!sim) {
        if (!strstr(err, path)) abort();
        return 0;
    }
    const double a = scene.model.half_width;
    for (size_t i = 0; i < sim->n; i++)
        if (!(fabs(sim->x[i]) <= a && fabs(sim->y[i]) <= a)) abort();
    /* a step from it: may stop for the model's own reasons (the CFL guard,
     * a numerical stop), never read or write out of bounds */
    taxis_sim_step(sim, err, sizeof err);
    taxis_run_marks_free(&m);
    taxis_sim_free(sim);
    return 0;
}
