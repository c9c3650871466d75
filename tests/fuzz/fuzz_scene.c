/* fuzz_scene: the scene loader on any bytes, with the round-trip oracle:
 * a scene that loads is written, the written text reloads, and writing the
 * reloaded scene gives the same text (scene.resolved.yaml reruns the run).
 * The input's first line, when it starts with "--set ", is also applied as
 * an override. Crashes, sanitizer reports and a broken round trip abort. */
#include "scene/scene_internal.h"

#include "fuzz_util.h"

static struct taxis_scene a, b;

/* The scene written to memory; caller frees. */
static char *written(const struct taxis_scene *s, size_t *n)
{
    char *buf = NULL;
    FILE *f = open_memstream(&buf, n);
    if (!f || taxis_scene_write(s, f) != 0) abort();
    fclose(f);
    return buf;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char err[2048], set[512];
    const char *sets[1] = { set };
    int nsets = fuzz_first_set(data, size, set, sizeof set);
    const char *path = fuzz_file("scene.yaml", data, size);
    if (taxis_scene_load(&a, path, sets, nsets, err, sizeof err) != 0) {
        if (!err[0]) abort(); /* a refusal always says why */
        return 0;
    }
    size_t n1, n2;
    char *t1 = written(&a, &n1);
    const char *p2 = fuzz_file("resolved.yaml", (const uint8_t *)t1, n1);
    if (taxis_scene_load(&b, p2, NULL, 0, err, sizeof err) != 0) {
        fprintf(stderr, "the written scene does not reload: %s\n--- written:\n%s\n", err, t1);
        abort();
    }
    char *t2 = written(&b, &n2);
    if (n1 != n2 || memcmp(t1, t2, n1) != 0) {
        fprintf(stderr, "the second write differs\n--- first:\n%s\n--- second:\n%s\n", t1, t2);
        abort();
    }
    free(t1);
    free(t2);
    return 0;
}
