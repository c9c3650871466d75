/* fuzz_sweep: the sweep file reader (src/sweep/sweepfile.c) on any bytes,
 * next to a small scene.yaml it may name. The input's first line, when it
 * starts with "--set ", is also applied as a command-line override.
 * Oracles: a refusal says why; an accepted sweep's runs all have a point,
 * values and a name; and the round trip -- the sweep written as
 * sweep.resolved.yaml reloads, writes back the same text and makes the
 * same runs (the same scene hash for its first and last run). */
#include "sweep/sweep.h"

#include "fuzz_util.h"

static struct taxis_sweep a, b;

/* The sweep written to memory; caller frees. */
static char *written(const struct taxis_sweep *sw, size_t *n)
{
    char *buf = NULL;
    FILE *f = open_memstream(&buf, n);
    if (!f || taxis_sweep_write(sw, f) != 0) abort();
    fclose(f);
    return buf;
}

static void check_runs(const struct taxis_sweep *sw)
{
    if (sw->nruns < 1 || sw->nruns > TAXIS_SWEEP_MAX_RUNS) abort();
    for (long r = 0; r < sw->nruns && r < 64; r++) {
        char name[64];
        long p = taxis_sweep_point(sw, r);
        if (p < 0 || p >= sw->npoints) abort();
        for (int k = 0; k < sw->nkeys; k++) {
            int v = taxis_sweep_value_index(sw, p, k);
            if (v < 0 || v >= sw->key[k].nvalues) abort();
        }
        taxis_sweep_run_name(sw, r, name, sizeof name);
        if (!name[0]) abort();
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static int scene_written;
    if (!scene_written) {
        const char scene[] = "agents:\n  count: 10\ntime:\n  steps: 2\n";
        fuzz_file("scene.yaml", (const uint8_t *)scene, sizeof scene - 1);
        scene_written = 1;
    }
    char err[2048] = "", set[512];
    const char *sets[1] = { set };
    int nsets = fuzz_first_set(data, size, set, sizeof set);
    const char *path = fuzz_file("sweep.yaml", data, size);
    if (taxis_sweep_load(&a, path, sets, nsets, err, sizeof err) != 0) {
        if (!err[0]) abort();
        taxis_sweep_free(&a); /* what a load leaves, freed as sweep.c does */
        return 0;
    }
    check_runs(&a);
    size_t n1, n2;
    char *t1 = written(&a, &n1);
    const char *p2 = fuzz_file("sweep.resolved.yaml", (const uint8_t *)t1, n1);
    if (taxis_sweep_load(&b, p2, NULL, 0, err, sizeof err) != 0) {
        fprintf(stderr, "the resolved sweep does not reload: %s\n--- written:\n%s\n", err, t1);
        abort();
    }
    char *t2 = written(&b, &n2);
    if (n1 != n2 || memcmp(t1, t2, n1) != 0) {
        fprintf(stderr, "the second write differs\n--- first:\n%s\n--- second:\n%s\n", t1, t2);
        abort();
    }
    if (b.nruns != a.nruns || taxis_sweep_run_hash(&a, 0) != taxis_sweep_run_hash(&b, 0) ||
        taxis_sweep_run_hash(&a, a.nruns - 1) != taxis_sweep_run_hash(&b, b.nruns - 1)) {
        fprintf(stderr, "the resolved sweep makes other runs\n--- written:\n%s\n", t1);
        abort();
    }
    free(t1);
    free(t2);
    taxis_sweep_free(&a);
    taxis_sweep_free(&b);
    return 0;
}
