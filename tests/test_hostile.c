/* test_hostile: what a hostile or careless input does to the scene loader,
 * the init CSV reader and the core: every numeric key bounded, YAML that is
 * deep, repeated, doubled or cut by a NUL rejected (and quickly), strings
 * that reload, unsafe names refused, the pde sub-step count capped, discs
 * whose squared radius underflows, CSV rows with empty fields or too long. */
#include "scene/scene_internal.h"
#include "taxis/sim.h"
#include "model/sim_internal.h"
#include "scene/positions.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "check.h"

static char dir[256];

static struct taxis_scene sa, sb;

static const char *write_bytes(const char *name, const char *data, size_t n)
{
    static char path[4][512];
    static int turn;
    char *p = path[turn++ % 4];
    snprintf(p, 512, "%s/%s", dir, name);
    FILE *f = fopen(p, "wb");
    if (!f || fwrite(data, 1, n, f) != n || fclose(f) != 0) {
        perror(p);
        exit(2);
    }
    return p;
}

static const char *write_text(const char *name, const char *text)
{
    return write_bytes(name, text, strlen(text));
}

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* Load text; it must fail with want in the message. */
static void expect_fail(int at, const char *path, const char *set, const char *want)
{
    char err[2048] = "";
    const char *sets[1] = { set };
    int rc = taxis_scene_load(&sa, path, sets, set ? 1 : 0, err, sizeof err);
    CHECKF(rc == -1, "(line %d) accepted", at);
    CHECKF(rc != -1 || strstr(err, want), "(line %d) got '%s', want '%s' in it", at, err, want);
}

/* Every numeric key of the written scene (a "  key: value" line whose value
 * is a number) refuses a huge value and a hugely negative one with a
 * bound in the message: no numeric key is unbounded. */
static void test_every_number_bounded(void)
{
    char path[600], line[1024], section[64] = "";
    taxis_scene_defaults(&sa);
    snprintf(path, sizeof path, "%s/defaults.yaml", dir);
    FILE *f = fopen(path, "w+");
    CHECKF(f && taxis_scene_write(&sa, f) == 0, "write");
    if (!f) return;
    rewind(f);
    int tried = 0;
    while (fgets(line, sizeof line, f)) {
        char key[64], val[256], full[160], set[256], err[1024];
        if (line[0] != ' ' && sscanf(line, "%63[^:]:", section) == 1) continue;
        if (sscanf(line, " %63[^:]: %255s", key, val) != 2) continue;
        char *end;
        strtod(val, &end);
        if (*end || !strcmp(key, "seed")) /* not a number, or the seed: any integer is a seed */
            continue;
        snprintf(full, sizeof full, "%s.%s", section, key);
        const char *huge[] = { "9e18", "-9e18", "1e300", "-1e300" };
        for (int h = 0; h < 4; h++) {
            snprintf(set, sizeof set, "%s=%s", full, huge[h]);
            taxis_scene_defaults(&sb);
            int rc = taxis_scene_assign(&sb, set, err, sizeof err);
            CHECKF(rc == -1, "--set %s accepted: the key has no bound", set);
            CHECKF(rc == 0 || strstr(err, full), "--set %s: message '%s' lacks the key", set, err);
        }
        tried++;
    }
    fclose(f);
    CHECKF(tried >= 25, "only %d numeric keys found in the written scene", tried);
}

/* 10^5 nested flow sequences: rejected for their depth, in well under a
 * second (libyaml alone takes a minute to load them). */
static void test_deep_yaml(void)
{
    enum { DEPTH = 100000 };
    char *text = malloc(2 * DEPTH + 16);
    size_t n = 0;
    n += (size_t)sprintf(text, "name: ");
    for (int i = 0; i < DEPTH; i++) text[n++] = '[';
    for (int i = 0; i < DEPTH; i++) text[n++] = ']';
    text[n++] = '\n';
    const char *p = write_bytes("deep.yaml", text, n);
    free(text);
    double t0 = now();
    expect_fail(__LINE__, p, NULL, "nested deeper than");
    double t = now() - t0;
    CHECKF(t < 1.0, "a 10^5-deep nesting took %.2f s to reject", t);

    /* block nesting too */
    char blk[64 * 80 + 64] = "";
    size_t m = 0;
    for (int i = 0; i < 70; i++) m += (size_t)snprintf(blk + m, sizeof blk - m, "%*sk%d:\n", i, "", i);
    expect_fail(__LINE__, write_text("deepblock.yaml", blk), NULL, "nested deeper than");
}

static void test_yaml_structure(void)
{
    expect_fail(
        __LINE__,
        write_text("twosec.yaml", "render:\n  width: 64\nagents:\n  count: 10\nrender:\n  height: 64\n"),
        NULL, "duplicate section");
    expect_fail(__LINE__, write_text("twodoc.yaml", "agents:\n  count: 10\n---\nagents:\n  count: 20\n"),
                NULL, "more than one YAML document");
    const char nul[] = "agents:\n  count: 10\n\0agents:\n  count: 20\n";
    expect_fail(__LINE__, write_bytes("nul.yaml", nul, sizeof nul - 1), NULL, "NUL byte");
    const char bad8[] = "figure:\n  caption: \"caf\xc3\x28\"\n";
    expect_fail(__LINE__, write_bytes("bad8.yaml", bad8, sizeof bad8 - 1), NULL, "UTF-8");
    expect_fail(__LINE__, NULL, "figure.caption=caf\xe9", "UTF-8");
    expect_fail(__LINE__, NULL, "figure.caption=\xed\xa0\x80", "UTF-8"); /* a surrogate */
    expect_fail(__LINE__, NULL, "figure.caption=\xc0\xaf", "UTF-8");     /* overlong '/' */
}

/* Strings that are valid UTF-8 but that YAML must escape (C0 and C1
 * controls, U+0080, U+FEFF, a quote, a backslash, non-ASCII) reload
 * to the same scene, and a second write is the same bytes. */
static void test_strings_reload(void)
{
    const char *vals[] = { "\xc2\x80",
                           "a\xc2\x85"
                           "b",
                           "\xef\xbb\xbf"
                           "bom",
                           "tab\there",
                           "q\"uo\\te",
                           "caf\xc3\xa9 \xe2\x80\xa8 \xf0\x9f\x90\x9c",
                           "\x01\x7f",
                           " lead",
                           "trail ",
                           "#hash",
                           "- dash",
                           "null",
                           "~",
                           "yes",
                           "1.5",
                           "[a, b]",
                           "{x: 1}",
                           "'",
                           "&a *a" };
    for (size_t v = 0; v < sizeof vals / sizeof vals[0]; v++) {
        char set[256], err[1024], p1[600], p2[600];
        taxis_scene_defaults(&sa);
        snprintf(set, sizeof set, "figure.caption=%s", vals[v]);
        int rc = taxis_scene_assign(&sa, set, err, sizeof err);
        CHECKF(rc == 0, "caption '%s' refused: %s", vals[v], err);
        if (rc) continue;
        snprintf(p1, sizeof p1, "%s/rt1.yaml", dir);
        snprintf(p2, sizeof p2, "%s/rt2.yaml", dir);
        FILE *f = fopen(p1, "w");
        taxis_scene_write(&sa, f);
        fclose(f);
        rc = taxis_scene_load(&sb, p1, NULL, 0, err, sizeof err);
        CHECKF(rc == 0, "caption %zu: the written scene does not reload: %s", v, err);
        if (rc) continue;
        CHECKF(!strcmp(sb.caption, vals[v]), "caption %zu reloads as '%s'", v, sb.caption);
        f = fopen(p2, "w");
        taxis_scene_write(&sb, f);
        fclose(f);
        char a[65536], b[65536];
        f = fopen(p1, "r");
        size_t na = fread(a, 1, sizeof a, f);
        fclose(f);
        f = fopen(p2, "r");
        size_t nb = fread(b, 1, sizeof b, f);
        fclose(f);
        CHECKF(na == nb && !memcmp(a, b, na), "caption %zu: the second write differs", v);
    }
}

static void test_names(void)
{
    const char *bad[] = { "..", ".", ".hidden", "a/b", "-rf", "tab\tname", "nl\nname", "" };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char set[64], err[1024];
        snprintf(set, sizeof set, "name=%s", bad[i]);
        taxis_scene_defaults(&sa);
        CHECKF(taxis_scene_assign(&sa, set, err, sizeof err) == -1, "name '%s' accepted", bad[i]);
    }
    char text[64];
    snprintf(text, sizeof text, "name: \"..\"\n");
    expect_fail(__LINE__, write_text("dotdot.yaml", text), NULL, "name");
    /* a file whose base name is unsafe gets a safe default name */
    char err[1024];
    const char *p = write_text("..yaml", "agents:\n  count: 10\n");
    CHECKF(taxis_scene_load(&sa, p, NULL, 0, err, sizeof err) == 0, "..yaml: %s", err);
    CHECKF(strcmp(sa.name, ".") && strcmp(sa.name, "..") && sa.name[0] != '.', "name '%s'", sa.name);
}

/* The pde scheme's sub-step count is capped: a huge diffusivity is an
 * error naming the key and the count it would need, not 0 sub-steps or
 * an endless loop. */
static void test_pde_cap(void)
{
    expect_fail(__LINE__, NULL, "signal.diffusivity=1e12", "");
    char err[1024];
    taxis_scene_defaults(&sa);
    taxis_scene_assign(&sa, "signal.scheme=pde", err, sizeof err);
    int rc = taxis_scene_assign(&sa, "signal.diffusivity=1e5", err, sizeof err);
    if (rc == 0) rc = taxis_scene_validate(&sa, err, sizeof err);
    CHECKF(rc != 0 && strstr(err, "signal.diffusivity") && strstr(err, "sub-steps"),
           "pde with Ds = 1e5: rc %d '%s'", rc, err);
    CHECKF(taxis_model_pde_substeps(&sa.model) >= 1, "sub-steps %d", taxis_model_pde_substeps(&sa.model));
}

/* Two discs, one so small its squared radius underflows: every agent is
 * placed, inside a disc, none NaN. */
static void test_tiny_disc(void)
{
    char err[1024];
    const char *sets[] = { "agents.init=disks", "agents.disks=0,0,0.2;0.3,0.3,1e-200", "agents.count=200",
                           "render.enabled=false" };
    int rc = taxis_scene_load(&sa, NULL, sets, 4, err, sizeof err);
    CHECKF(rc == 0, "tiny disc scene: %s", err);
    if (rc) return;
    struct taxis_sim *sim = taxis_sim_create(&sa, err, sizeof err);
    CHECKF(sim != NULL, "sim: %s", err);
    if (!sim) return;
    int placed = 1;
    for (size_t i = 0; i < sim->n; i++) {
        double x = sim->x[i], y = sim->y[i];
        int in0 = x * x + y * y <= 0.2 * 0.2 * (1 + 1e-12);
        int in1 = (x - 0.3) * (x - 0.3) + (y - 0.3) * (y - 0.3) <= 1e-300;
        placed &= isfinite(x) && isfinite(y) && (in0 || in1);
    }
    CHECKF(sim->n == 200 && placed, "tiny disc: %zu agents, every one inside a disc: %d", sim->n, placed);
    taxis_sim_free(sim);
}

/* The init CSV: an empty field is an error (not a shifted column), a
 * row longer than any buffer is one row, not two agents. */
static void test_csv(void)
{
    char err[1024];
    double *x = NULL, *y = NULL;
    const char *p = write_text("empty.csv", "id,x,y\n1,0.1,0.2\n,0.3,0.4\n3,,0.5\n");
    long n = taxis_read_positions(p, &x, &y, err, sizeof err);
    CHECKF(n == -1 && strstr(err, ":4:"), "empty x field: n %ld '%s'", n, err);
    if (n >= 0) {
        free(x);
        free(y);
    }

    p = write_text("shift.csv", "x,y,z\n0.1,,0.7\n");
    n = taxis_read_positions(p, &x, &y, err, sizeof err);
    CHECKF(n == -1 && strstr(err, ":2:"), "empty y field: n %ld '%s'", n, err);
    if (n >= 0) {
        free(x);
        free(y);
    }

    /* a 10^4-byte row: a long comment column then x, y */
    size_t L = 10000;
    char *t = malloc(L + 64);
    size_t m = (size_t)sprintf(t, "note,x,y\n");
    memset(t + m, 'a', L);
    m += L;
    m += (size_t)sprintf(t + m, ",0.25,-0.125\n");
    p = write_bytes("long.csv", t, m);
    free(t);
    n = taxis_read_positions(p, &x, &y, err, sizeof err);
    CHECKF(n == 1, "a long row read as %ld agents (%s)", n, n < 0 ? err : "");
    if (n == 1) CHECKF(x[0] == 0.25 && y[0] == -0.125, "long row: %g %g", x[0], y[0]);
    if (n >= 0) {
        free(x);
        free(y);
    }
}

int main(void)
{
    snprintf(dir, sizeof dir, "%s/taxis-hostile-XXXXXX", getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp");
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return 2;
    }
    test_every_number_bounded();
    test_deep_yaml();
    test_yaml_structure();
    test_strings_reload();
    test_names();
    test_pde_cap();
    test_tiny_disc();
    test_csv();
    char cmd[512];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", dir);
    if (check_failures) {
        fprintf(stderr, "test_hostile: %d failures\n", check_failures);
        return 1;
    }
    printf("test_hostile: ok\n");
    return 0;
}
