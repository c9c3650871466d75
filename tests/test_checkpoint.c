/* test_checkpoint: a state saved after step K and loaded again goes on to
 * the same bits as the run that never stopped (positions, per-agent
 * fields, signal, links, structures and events), with one thread or two,
 * periodic or reflecting, netlogo or pde; a checkpoint that is truncated,
 * corrupt, from another scene or another build is refused with a message
 * saying which, and the file on disk is left as it was. */
#include <omp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "small_scene.h"
#include "io/checkpoint_internal.h"
#include "model/detect_internal.h"
#include "scene/scene_internal.h"
#include "taxis/sim.h"
#include "model/signal.h"
#include "model/sim_internal.h"

static char dir[256];

static void small_scene(struct taxis_scene *s, int reflect, int pde)
{
    test_small_scene(s, "ckpt", 600, 0.06, 40, 4, 40);
    s->model.sensitivity = 0.3;
    s->model.boundary = reflect ? TAXIS_REFLECT : TAXIS_PERIODIC;
    s->model.scheme = pde ? TAXIS_SCHEME_PDE : TAXIS_SCHEME_NETLOGO;
}

static int run_to(struct taxis_sim *sim, long step)
{
    char err[512];
    if (sim->step == 0 && taxis_sim_prepare(sim, err, sizeof err) != 0) return -1;
    while (sim->step < step)
        if (taxis_sim_step(sim, err, sizeof err) != 0) {
            fprintf(stderr, "%s\n", err);
            return -1;
        }
    return 0;
}

#define SAME(a, b, n, what) CHECKF(memcmp((a), (b), (n) * sizeof *(a)) == 0, "%s differs", what)

/* Every field a step writes and the next reads, compared to the bit. */
static void compare(const struct taxis_sim *a, const struct taxis_sim *b, const char *label)
{
    CHECKF(a->step == b->step && a->n == b->n, "%s: step %ld/%ld", label, a->step, b->step);
    if (a->n != b->n) return;
    size_t n = a->n, np = (size_t)a->signal->P * a->signal->P;
    SAME(a->x, b->x, n, "x");
    SAME(a->y, b->y, n, "y");
    SAME(a->u, b->u, n, "u");
    SAME(a->h, b->h, n, "h");
    SAME(a->vx, b->vx, n, "vx");
    SAME(a->vy, b->vy, n, "vy");
    SAME(a->ax, b->ax, n, "ax");
    SAME(a->ay, b->ay, n, "ay");
    SAME(a->signal->s, b->signal->s, np, "signal");
    CHECKF(memcmp(&a->stats, &b->stats, sizeof a->stats) == 0, "%s: series row differs", label);
    if (!a->detect || !b->detect) return;
    SAME(taxis_detect_states(a->detect), taxis_detect_states(b->detect), n, "states");
    SAME(taxis_detect_structure_of(a->detect), taxis_detect_structure_of(b->detect), n, "structure ids");
    size_t la = taxis_detect_link_count(a->detect), lb = taxis_detect_link_count(b->detect);
    CHECKF(la == lb && la > 0, "%s: links %zu/%zu", label, la, lb);
    if (la == lb) {
        int *ai = malloc(la * sizeof *ai), *aj = malloc(la * sizeof *aj);
        int *bi = malloc(la * sizeof *bi), *bj = malloc(la * sizeof *bj);
        double *aw = malloc(la * sizeof *aw), *bw = malloc(la * sizeof *bw);
        taxis_detect_links(a->detect, ai, aj, aw);
        taxis_detect_links(b->detect, bi, bj, bw);
        SAME(ai, bi, la, "link i");
        SAME(aj, bj, la, "link j");
        SAME(aw, bw, la, "link weights");
        free(ai);
        free(aj);
        free(bi);
        free(bj);
        free(aw);
        free(bw);
    }
    size_t sa = taxis_detect_structure_count(a->detect), sb = taxis_detect_structure_count(b->detect);
    CHECKF(sa == sb && sa > 0, "%s: structures %zu/%zu", label, sa, sb);
    if (sa == sb)
        CHECKF(memcmp(taxis_detect_structures(a->detect), taxis_detect_structures(b->detect),
                      sa * sizeof(struct taxis_structure)) == 0,
               "%s: structures differ", label);
    size_t ea = taxis_detect_event_count(a->detect), eb = taxis_detect_event_count(b->detect);
    CHECKF(ea == eb, "%s: events %zu/%zu", label, ea, eb);
    if (ea == eb && ea)
        CHECKF(memcmp(taxis_detect_events(a->detect), taxis_detect_events(b->detect),
                      ea * sizeof(struct taxis_event)) == 0,
               "%s: events differ", label);
}

/* Whether files a and b hold the same bytes. */
static int same_bytes(const char *a, const char *b)
{
    FILE *fa = fopen(a, "rb"), *fb = fopen(b, "rb");
    int same = fa && fb;
    for (int ca = 0, cb = 0; same && ca != EOF;) {
        ca = fgetc(fa);
        cb = fgetc(fb);
        same = ca == cb;
    }
    if (fa) fclose(fa);
    if (fb) fclose(fb);
    return same;
}

/* The checkpoint written straight from the state (taxis_checkpoint_write_now)
 * is the captured one byte for byte. */
static void check_streamed(const struct taxis_sim *sim, const struct taxis_run_marks *m, const char *label)
{
    char err[1024], held[512], streamed[512];
    struct taxis_checkpoint c = { 0 };
    snprintf(held, sizeof held, "%s/held", dir);
    snprintf(streamed, sizeof streamed, "%s/streamed", dir);
    CHECK(taxis_checkpoint_capture(&c, sim, m, err, sizeof err) == 0);
    CHECKF(taxis_checkpoint_write(&c, held, err, sizeof err) == 0, "%s", err);
    CHECKF(taxis_checkpoint_write_now(sim, m, streamed, err, sizeof err) == 0, "%s: %s", label, err);
    CHECKF(same_bytes(held, streamed), "%s: the streamed checkpoint differs from the captured one", label);
    taxis_checkpoint_release(&c);
}

/* Run to 40 steps straight; and to K, save, load (on `threads` threads),
 * run on to 40: the same bits. */
static void resume_case(int reflect, int pde, int threads, long k)
{
    char label[64], path[512], err[1024];
    snprintf(label, sizeof label, "reflect %d pde %d threads %d K %ld", reflect, pde, threads, k);
    struct taxis_scene s;
    small_scene(&s, reflect, pde);
    omp_set_num_threads(1);
    struct taxis_sim *ref = taxis_sim_create(&s, err, sizeof err);
    struct taxis_sim *part = taxis_sim_create(&s, err, sizeof err);
    CHECK(ref && part);
    if (!ref || !part) return;
    CHECK(run_to(ref, s.model.steps) == 0);
    CHECK(run_to(part, k) == 0);
    struct taxis_checkpoint c = { 0 };
    struct taxis_run_marks marks = { .frames = 7,
                                     .series_bytes = 100,
                                     .structures_bytes = 200,
                                     .events_bytes = 300 },
                           back;
    CHECK(taxis_checkpoint_capture(&c, part, &marks, err, sizeof err) == 0);
    check_streamed(part, &marks, label);
    snprintf(path, sizeof path, "%s/checkpoint", dir);
    CHECKF(taxis_checkpoint_write(&c, path, err, sizeof err) == 0, "%s", err);
    CHECK(taxis_checkpoint_step(path, err, sizeof err) == k);
    taxis_sim_free(part);
    omp_set_num_threads(threads);
    struct taxis_sim *resumed = taxis_checkpoint_resume(path, &s, &back, err, sizeof err);
    CHECKF(resumed != NULL, "%s: %s", label, err);
    if (resumed) {
        CHECK(resumed->step == k);
        CHECK(memcmp(&marks, &back, sizeof marks) == 0);
        CHECK(run_to(resumed, s.model.steps) == 0);
        compare(ref, resumed, label);
    }
    taxis_sim_free(resumed);
    taxis_sim_free(ref);
    taxis_checkpoint_release(&c);
    omp_set_num_threads(1);
}

static long file_size(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 ? (long)st.st_size : -1;
}

static void copy_file(const char *from, const char *to, long keep)
{
    FILE *f = fopen(from, "rb"), *g = fopen(to, "wb");
    int ch;
    for (long i = 0; (keep < 0 || i < keep) && (ch = fgetc(f)) != EOF; i++) fputc(ch, g);
    fclose(f);
    fclose(g);
}

static void poke(const char *path, long at, unsigned char xor_with)
{
    FILE *f = fopen(path, "r+b");
    fseek(f, at, SEEK_SET);
    int ch = fgetc(f);
    fseek(f, at, SEEK_SET);
    fputc(ch ^ xor_with, f);
    fclose(f);
}

static void expect_refused(const char *path, const struct taxis_scene *s, const char *word)
{
    char err[1024] = "";
    struct taxis_run_marks m;
    long before = file_size(path);
    struct taxis_sim *sim = taxis_checkpoint_resume(path, s, &m, err, sizeof err);
    CHECKF(sim == NULL, "%s: loaded, expected a refusal naming '%s'", path, word);
    CHECKF(strstr(err, word) != NULL, "%s: message '%s' does not say '%s'", path, err, word);
    CHECK(file_size(path) == before);
    taxis_sim_free(sim);
}

static void refusals(void)
{
    char err[1024], good[512], bad[512];
    struct taxis_scene s;
    small_scene(&s, 0, 0);
    struct taxis_sim *sim = taxis_sim_create(&s, err, sizeof err);
    CHECK(run_to(sim, 12) == 0);
    struct taxis_checkpoint c = { 0 };
    struct taxis_run_marks m = { 0 };
    CHECK(taxis_checkpoint_capture(&c, sim, &m, err, sizeof err) == 0);
    snprintf(good, sizeof good, "%s/good", dir);
    CHECK(taxis_checkpoint_write(&c, good, err, sizeof err) == 0);
    long size = file_size(good);
    CHECK(size == (long)c.len);
    snprintf(bad, sizeof bad, "%s/bad", dir);

    /* whole: loads; time.steps may differ (a finished run extended) */
    struct taxis_scene longer = s;
    longer.model.steps = 500;
    struct taxis_run_marks back;
    struct taxis_sim *ok = taxis_checkpoint_resume(good, &longer, &back, err, sizeof err);
    CHECKF(ok != NULL, "%s", err);
    taxis_sim_free(ok);

    copy_file(good, bad, size - 1);
    expect_refused(bad, &s, "truncated");
    /* one byte more than the header says: not "truncated" */
    copy_file(good, bad, -1);
    {
        FILE *f = fopen(bad, "ab");
        fputc(0, f);
        fclose(f);
    }
    expect_refused(bad, &s, "1 byte past its end");
    copy_file(good, bad, 100);
    expect_refused(bad, &s, "not a taxis checkpoint");
    copy_file(good, bad, -1);
    poke(bad, size / 2, 0x10); /* a bit of the payload */
    expect_refused(bad, &s, "corrupt");
    copy_file(good, bad, -1);
    poke(bad, 40, 0x01); /* a bit of the header */
    expect_refused(bad, &s, "corrupt");
    /* another build: its id differs, the header's checksum right for it */
    copy_file(good, bad, -1);
    {
        FILE *f = fopen(bad, "r+b");
        unsigned char h[256];
        CHECK(fread(h, 1, sizeof h, f) == sizeof h);
        const char *id = taxis_checkpoint_build_id();
        unsigned char *at = NULL;
        for (size_t i = 0; i + strlen(id) <= sizeof h && !at; i++)
            if (!memcmp(h + i, id, strlen(id))) at = h + i;
        CHECK(at != NULL);
        if (at) at[0] = at[0] == 'a' ? 'b' : 'a';
        /* the header's CRC-32 (its last 4 bytes), recomputed with zlib's
         * polynomial, bit by bit */
        uint32_t crc = 0xffffffffu;
        for (int i = 0; i < 252; i++) {
            crc ^= h[i];
            for (int b = 0; b < 8; b++) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
        }
        crc ^= 0xffffffffu;
        memcpy(h + 252, &crc, 4);
        fseek(f, 0, SEEK_SET);
        fwrite(h, 1, sizeof h, f);
        fclose(f);
    }
    expect_refused(bad, &s, "another build");
    /* another scene */
    struct taxis_scene other = s;
    other.model.diffusivity *= 2;
    expect_refused(good, &other, "another scene");
    expect_refused("/nonexistent/checkpoint", &s, "cannot open");
    taxis_checkpoint_release(&c);
    taxis_sim_free(sim);
}

int main(void)
{
    snprintf(dir, sizeof dir, "%s/taxis-ckpt.XXXXXX", getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp");
    if (!mkdtemp(dir)) return 1;
    resume_case(0, 0, 1, 15);
    resume_case(0, 0, 2, 15);
    resume_case(1, 1, 1, 9);
    resume_case(1, 1, 2, 3); /* before learning starts */
    refusals();
    /* a checkpoint of several staging buffers (1 MiB each) */
    struct taxis_scene s;
    small_scene(&s, 0, 0);
    s.model.count = 40000;
    s.model.mass = 1.0 / 40000;
    char err[1024];
    struct taxis_sim *big = taxis_sim_create(&s, err, sizeof err);
    CHECKF(big && taxis_sim_prepare(big, err, sizeof err) == 0, "%s", err);
    struct taxis_run_marks none = { 0 };
    if (big) check_streamed(big, &none, "40000 agents");
    taxis_sim_free(big);
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0) return 1;
    if (check_failures) fprintf(stderr, "%d checks failed\n", check_failures);
    else printf("test_checkpoint: all checks passed\n");
    return check_failures ? 1 : 0;
}
