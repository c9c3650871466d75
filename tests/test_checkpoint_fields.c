/* test_checkpoint_fields: a checkpoint is input. One whose checksums are
 * right but whose values are not -- an agent at infinity or outside the
 * domain, a zone radius or its guess of 1e300, a NaN density, a learning
 * count past the step, a structure id out of range, a header claiming
 * 3e7 agents in a file of kilobytes -- is refused with a message saying
 * what is wrong, before anything of the claimed size is allocated or any
 * step is run; one crafted within the ranges a run keeps loads and steps. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include "check.h"
#include "small_scene.h"
#include "io/checkpoint_internal.h"
#include "scene/scene_internal.h"
#include "taxis/sim.h"
#include "model/sim_internal.h"

static char dir[256];

/* The header's layout (checkpoint.c): MAGIC (8), version, order,
 * header_bytes, payload_crc (4 each), payload_bytes, scene_hash (8 each),
 * step, agents (8 each); the header's CRC-32 in its last 4 of 256. */
enum { PAYLOAD_CRC = 20, SCENE_HASH = 32, AGENTS = 48, HEADER = 256, HEADER_CRC = 252 };
/* The payload: the SIM section's tag and length (12), its 2 + 10 fields
 * (96), then the agents' arrays x, y, u, h, vx, vy, ax, ay, rguess. */
enum { ARRAYS = HEADER + 12 + 96 };

static unsigned char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    struct stat st;
    CHECK(f && stat(path, &st) == 0);
    unsigned char *b = malloc((size_t)st.st_size);
    *len = fread(b, 1, (size_t)st.st_size, f);
    fclose(f);
    return b;
}

/* good with len bytes at `at` replaced by what, both CRCs made right. */
static void craft(const char *good, const char *bad, size_t at, const void *what, size_t len)
{
    size_t n;
    unsigned char *b = slurp(good, &n);
    CHECK(at + len <= n);
    memcpy(b + at, what, len);
    uint32_t c = (uint32_t)crc32(0L, b + HEADER, (uInt)(n - HEADER));
    memcpy(b + PAYLOAD_CRC, &c, 4);
    c = (uint32_t)crc32(0L, b, HEADER_CRC);
    memcpy(b + HEADER_CRC, &c, 4);
    FILE *f = fopen(bad, "wb");
    CHECK(fwrite(b, 1, n, f) == n);
    fclose(f);
    free(b);
}

/* Where the payload section tagged a,b,c,d of the checkpoint at path
 * begins (past its tag and length), and its length: the sections follow
 * each other, each a 4-byte tag and an 8-byte length. */
static size_t section_of(const char *path, const char tag[4], size_t *len)
{
    size_t n, at = HEADER;
    unsigned char *b = slurp(path, &n);
    while (at + 12 <= n) {
        uint64_t l;
        memcpy(&l, b + at + 4, 8);
        if (!memcmp(b + at, tag, 4)) {
            free(b);
            *len = (size_t)l;
            return at + 12;
        }
        at += 12 + (size_t)l;
    }
    free(b);
    CHECKF(0, "no section %.4s", tag);
    return 0;
}

static void craft_double(const char *good, const char *bad, size_t at, double v)
{
    craft(good, bad, at, &v, 8);
}

static void expect_refused(const char *path, const struct taxis_scene *s, const char *word)
{
    char err[1024] = "";
    struct taxis_run_marks m;
    struct taxis_sim *sim = taxis_checkpoint_resume(path, s, &m, err, sizeof err);
    CHECKF(sim == NULL, "%s: loaded, expected a refusal naming '%s'", word, word);
    CHECKF(sim != NULL || strstr(err, word) != NULL, "message '%s' does not say '%s'", err, word);
    if (sim) taxis_run_marks_free(&m);
    taxis_sim_free(sim);
}

static void expect_steps(const char *path, const struct taxis_scene *s)
{
    char err[1024] = "";
    struct taxis_run_marks m;
    struct taxis_sim *sim = taxis_checkpoint_resume(path, s, &m, err, sizeof err);
    CHECKF(sim != NULL, "a checkpoint within range was refused: %s", err);
    if (!sim) return;
    CHECKF(taxis_sim_step(sim, err, sizeof err) == 0, "its step failed: %s", err);
    taxis_run_marks_free(&m);
    taxis_sim_free(sim);
}

int main(void)
{
    snprintf(dir, sizeof dir, "%s/taxis-ckf.XXXXXX", getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp");
    if (!mkdtemp(dir)) return 1;
    char err[1024], good[512], bad[512];
    struct taxis_scene s;
    test_small_scene(&s, "ckf", 300, 0.06, 20, 2, 40);
    struct taxis_sim *sim = taxis_sim_create(&s, err, sizeof err);
    CHECKF(sim != NULL, "%s", err);
    CHECK(taxis_sim_prepare(sim, err, sizeof err) == 0);
    for (int k = 0; k < 8; k++) CHECK(taxis_sim_step(sim, err, sizeof err) == 0);
    struct taxis_checkpoint c = { 0 };
    struct taxis_run_marks m = { 0 };
    CHECK(taxis_checkpoint_capture(&c, sim, &m, err, sizeof err) == 0);
    snprintf(good, sizeof good, "%s/good", dir);
    snprintf(bad, sizeof bad, "%s/bad", dir);
    CHECK(taxis_checkpoint_write(&c, good, err, sizeof err) == 0);
    const size_t n = (size_t)s.model.count, P = (size_t)s.model.patches;
    const double a = s.model.half_width, x0 = sim->x[0];

    /* the craft itself changes nothing: the same bytes load and step */
    craft_double(good, bad, ARRAYS, x0);
    expect_steps(bad, &s);
    /* an agent moved within the domain: a state a run could hold */
    craft_double(good, bad, ARRAYS, 0.5 * x0);
    expect_steps(bad, &s);

    const char *outside = "outside the domain";
    craft_double(good, bad, ARRAYS, INFINITY);
    expect_refused(bad, &s, outside);
    craft_double(good, bad, ARRAYS + 8 * (n - 1), -INFINITY);
    expect_refused(bad, &s, outside);
    craft_double(good, bad, ARRAYS + 8 * n, NAN); /* y[0] */
    expect_refused(bad, &s, outside);
    craft_double(good, bad, ARRAYS, 1.5 * a);
    expect_refused(bad, &s, outside);
    craft_double(good, bad, ARRAYS + 16 * n, NAN); /* u[0] */
    expect_refused(bad, &s, "density, zone radius");
    craft_double(good, bad, ARRAYS + 24 * n, 1e300); /* h[0] */
    expect_refused(bad, &s, "density, zone radius");
    craft_double(good, bad, ARRAYS + 24 * n + 8, -1.0); /* h[1] */
    expect_refused(bad, &s, "density, zone radius");
    craft_double(good, bad, ARRAYS + 64 * n + 8 * 7, 1e300); /* rguess[7] */
    expect_refused(bad, &s, "zone-radius guess");
    craft_double(good, bad, ARRAYS + 32 * n + 8 * 3, INFINITY); /* vx[3] */
    expect_refused(bad, &s, "velocity");
    craft_double(good, bad, ARRAYS + 72 * n + 12 + 8 * 5, NAN); /* a patch's signal */
    expect_refused(bad, &s, "signal");
    /* detection: its section after SIM's and SIGNAL's */
    const size_t detect = ARRAYS + 72 * n + 12 + 8 * P * P + 12;
    const int64_t huge = INT64_C(1) << 60, minus = -5;
    (void)outside;
    craft(good, bad, detect, &huge, 8); /* learning_steps */
    expect_refused(bad, &s, "learning count");
    craft(good, bad, detect + 8, &minus, 8); /* next_id */
    expect_refused(bad, &s, "next structure id");
    craft_double(good, bad, detect + 16, NAN); /* mu */
    expect_refused(bad, &s, "threshold");
    craft(good, bad, detect + 48, &huge, 8); /* active */
    expect_refused(bad, &s, "active agents");
    /* a structure's centroid (its last record ends the section: id,
     * members, cx, cy, area, ... 8 bytes each) outside the domain */
    size_t dlen, blen;
    const size_t dstart = section_of(good, "DETE", &dlen);
    CHECKF(sim->detect && taxis_detect_structure_count(sim->detect) > 0, "no structure to craft");
    craft_double(good, bad, dstart + dlen - 64 + 16, -1e60);
    expect_refused(bad, &s, "centroid or area");
    craft_double(good, bad, dstart + dlen - 64 + 32, 1e300); /* area */
    expect_refused(bad, &s, "centroid or area");
    /* behaviour: an agent's anchor (anchor_x, anchor_y, then the steps
     * each agent has spent in a structure) outside the domain, or a count
     * past the steps run (a perception grid of the domain bins anchors) */
    const size_t bstart = section_of(good, "BHVR", &blen);
    CHECK(blen == 32 * n);
    craft_double(good, bad, bstart + 8 * 2, -1e60); /* anchor_x[2] */
    expect_refused(bad, &s, "anchor");
    craft_double(good, bad, bstart + 8 * n + 8 * 4, NAN); /* anchor_y[4] */
    expect_refused(bad, &s, "anchor");
    craft(good, bad, bstart + 16 * n, &huge, 8); /* member_steps[0] */
    expect_refused(bad, &s, "steps in a structure");

    /* the header's agent count: against the scene's, and against what the
     * payload can hold before anything of that size is allocated */
    const int64_t many = 30000000;
    craft(good, bad, AGENTS, &many, 8);
    expect_refused(bad, &s, "agents");
    struct taxis_scene big = s;
    big.model.count = (long)many;
    big.model.mass = 1.0 / many;
    const uint64_t h = taxis_checkpoint_scene_hash(&big);
    char mid[512];
    snprintf(mid, sizeof mid, "%s/mid", dir);
    craft(good, mid, SCENE_HASH, &h, 8);
    craft(mid, bad, AGENTS, &many, 8);
    remove(mid);
    /* 1 GiB of address space: a load that allocated for 3e7 agents
     * (2.4 GB) would fail for memory, not say what is wrong */
    struct rlimit lim, cap = { (rlim_t)1 << 30, (rlim_t)1 << 30 };
    getrlimit(RLIMIT_AS, &lim);
    struct rlimit was = lim;
    /* (not under the sanitizers, whose shadow memory needs the address
     * space: TAXIS_SANITIZED, as the CLI tests) */
    if (!getenv("TAXIS_SANITIZED") && (lim.rlim_cur == RLIM_INFINITY || lim.rlim_cur > cap.rlim_cur))
        setrlimit(RLIMIT_AS, &cap);
    expect_refused(bad, &big, "cannot hold 30000000 agents");
    setrlimit(RLIMIT_AS, &was);

    taxis_checkpoint_release(&c);
    taxis_sim_free(sim);
    remove(good);
    remove(bad);
    rmdir(dir);
    if (!check_failures) printf("checkpoint_fields: ok\n");
    return check_failures ? 1 : 0;
}
