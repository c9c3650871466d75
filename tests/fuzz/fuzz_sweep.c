/* fuzz_sweep: the sweep file reader (src/cli/sweepfile.c) on any bytes,
 * next to a small scene.yaml it may name. Oracle: a refusal says why; an
 * accepted sweep's runs all have a point, values and a name. */
#include "cli/sweep.h"

#include "fuzz_util.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static int scene_written;
    if (!scene_written) {
        const char scene[] = "agents:\n  count: 10\ntime:\n  steps: 2\n";
        fuzz_file("scene.yaml", (const uint8_t *)scene, sizeof scene - 1);
        scene_written = 1;
    }
    static struct taxis_sweep sw;
    char err[2048] = "";
    const char *path = fuzz_file("sweep.yaml", data, size);
    if (taxis_sweep_load(&sw, path, NULL, 0, err, sizeof err) != 0) {
        if (!err[0]) abort();
        taxis_sweep_free(&sw); /* what a load leaves, freed as sweep.c does */
        return 0;
    }
    if (sw.nruns < 1 || sw.nruns > TAXIS_SWEEP_MAX_RUNS) abort();
    for (long r = 0; r < sw.nruns && r < 64; r++) {
        char name[64];
        long p = taxis_sweep_point(&sw, r);
        if (p < 0 || p >= sw.npoints) abort();
        for (int k = 0; k < sw.nkeys; k++) {
            int v = taxis_sweep_value_index(&sw, p, k);
            if (v < 0 || v >= sw.key[k].nvalues) abort();
        }
        taxis_sweep_run_name(&sw, r, name, sizeof name);
        if (!name[0]) abort();
    }
    taxis_sweep_free(&sw);
    return 0;
}
