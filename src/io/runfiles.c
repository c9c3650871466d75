/* runfiles: the table of a run folder's files (runfiles.h). */
#include "runfiles.h"

#include <stdio.h>
#include <string.h>

#include "model/util.h"

#define FILE_ TAXIS_RUNFILE_FILE
#define FOLDER TAXIS_RUNFILE_FOLDER
#define STEPS TAXIS_RUNFILE_STEPS
#define TOP TAXIS_RUNFILE_TOP
#define KEEPS TAXIS_RESUME_KEEPS
#define CONTINUES TAXIS_RESUME_CONTINUES
#define CUTS TAXIS_RESUME_CUTS
#define REWRITES TAXIS_RESUME_REWRITES
#define REMOVES TAXIS_RESUME_REMOVES

const struct taxis_runfile taxis_runfiles[TAXIS_RUNFILE_COUNT] = {
    [TAXIS_RUNFILE_SCENE] = { "scene.resolved.yaml", FILE_, TOP, "run/run.c", REWRITES, 1 },
    [TAXIS_RUNFILE_SERIES] = { "series.csv", FILE_, TOP, "io/output.c", CONTINUES, 1 },
    [TAXIS_RUNFILE_STRUCTURES_CSV] = { "structures.csv", FILE_, TOP, "io/output.c", CONTINUES, 1 },
    [TAXIS_RUNFILE_EVENTS] = { "events.csv", FILE_, TOP, "io/output.c", CONTINUES, 1 },
    [TAXIS_RUNFILE_JOINS] = { "joins.csv", FILE_, TOP, "io/output.c", CONTINUES, 1 },
    [TAXIS_RUNFILE_MOVIE] = { "movie.mp4", FILE_, TOP, "media/video.c", CUTS, 1 },
    /* the movie cut to its whole seconds, renamed over movie.mp4 */
    [TAXIS_RUNFILE_MOVIE_RESUME] = { "movie.mp4.resume", FILE_, TOP, "media/video.c", REMOVES, 1 },
    [TAXIS_RUNFILE_CHECKPOINT] = { "checkpoint", FILE_, TOP, "io/checkpoint.c", REWRITES, 1 },
    [TAXIS_RUNFILE_FIGURE] = { "figure.png", FILE_, TOP, "figure/figure.c", REWRITES, 1 },
    [TAXIS_RUNFILE_STRUCTURES_PNG] = { "structures.png", FILE_, TOP, "figure/figure.c", REWRITES, 1 },
    [TAXIS_RUNFILE_ACTIVE_PNG] = { "active.png", FILE_, TOP, "figure/figure.c", REWRITES, 1 },
    [TAXIS_RUNFILE_PARTICLES_PVD] = { "particles.pvd", FILE_, TOP, "io/vtk.c", REWRITES, 1 },
    [TAXIS_RUNFILE_SIGNAL_PVD] = { "signal.pvd", FILE_, TOP, "io/vtk.c", REWRITES, 1 },
    [TAXIS_RUNFILE_STRUCTURES_PVD] = { "structures.pvd", FILE_, TOP, "io/vtk.c", REWRITES, 1 },
    /* who owns the folder: it outlives every run (run/rundir.h) */
    [TAXIS_RUNFILE_LOCK] = { ".taxis-lock", FILE_, TOP, "run/rundir.c", KEEPS, 0 },
    [TAXIS_RUNFILE_FRAMES] = { "frames", FOLDER, TOP, "run/run.c", KEEPS, 1 },
    [TAXIS_RUNFILE_PARTICLES] = { "particles", FOLDER, TOP, "io/output.c", KEEPS, 1 },
    [TAXIS_RUNFILE_LINKS] = { "links", FOLDER, TOP, "io/output.c", KEEPS, 1 },
    [TAXIS_RUNFILE_SIGNAL] = { "signal", FOLDER, TOP, "io/vtk.c", KEEPS, 1 },
    [TAXIS_RUNFILE_STRUCTURES] = { "structures", FOLDER, TOP, "io/vtk.c", KEEPS, 1 },
    [TAXIS_RUNFILE_PANELS] = { "panels", FOLDER, TOP, "figure/figure.c", KEEPS, 1 },
    [TAXIS_RUNFILE_FRAME] = { "png", STEPS, TAXIS_RUNFILE_FRAMES, "run/framequeue.c", KEEPS, 1 },
    /* a frame unlike the --reference's */
    [TAXIS_RUNFILE_FRAME_DIFF] = { "diff.png", STEPS, TAXIS_RUNFILE_FRAMES, "run/framequeue.c", KEEPS, 1 },
    [TAXIS_RUNFILE_DUMP_JSON] = { "json", STEPS, TAXIS_RUNFILE_PARTICLES, "io/output.c", KEEPS, 1 },
    [TAXIS_RUNFILE_DUMP_CSV] = { "csv", STEPS, TAXIS_RUNFILE_PARTICLES, "io/output.c", KEEPS, 1 },
    [TAXIS_RUNFILE_DUMP_VTU] = { "vtu", STEPS, TAXIS_RUNFILE_PARTICLES, "io/vtk.c", KEEPS, 1 },
    [TAXIS_RUNFILE_LINKS_CSV] = { "csv", STEPS, TAXIS_RUNFILE_LINKS, "io/output.c", KEEPS, 1 },
    [TAXIS_RUNFILE_SIGNAL_VTI] = { "vti", STEPS, TAXIS_RUNFILE_SIGNAL, "io/vtk.c", KEEPS, 1 },
    [TAXIS_RUNFILE_STRUCTURES_VTP] = { "vtp", STEPS, TAXIS_RUNFILE_STRUCTURES, "io/vtk.c", KEEPS, 1 },
    [TAXIS_RUNFILE_PANEL] = { "png", STEPS, TAXIS_RUNFILE_PANELS, "figure/figure.c", KEEPS, 1 },
    [TAXIS_RUNFILE_PANELS_TXT] = { "panels.txt", FILE_, TAXIS_RUNFILE_PANELS, "figure/figure.c", KEEPS, 1 },
};

const char *const taxis_runfile_temp[] = { ".part", ".tmp", NULL };

int taxis_runfile_name(char *buf, size_t len, enum taxis_runfile_id id, long step)
{
    const struct taxis_runfile *f = &taxis_runfiles[id];
    int k;
    if (f->in == TOP) k = snprintf(buf, len, "%s", f->name);
    else if (f->kind == STEPS)
        k = snprintf(buf, len, "%s/%06ld.%s", taxis_runfiles[f->in].name, step, f->name);
    else k = snprintf(buf, len, "%s/%s", taxis_runfiles[f->in].name, f->name);
    if (k < 0 || (size_t)k >= len) {
        if (len) buf[0] = '\0';
        return -1;
    }
    return 0;
}

int taxis_runfile_path(char *buf, size_t len, const char *dir, enum taxis_runfile_id id, long step)
{
    char name[128];
    return taxis_runfile_name(name, sizeof name, id, step) ? -1 : taxis_path_join(buf, len, dir, name);
}

int taxis_runfile_step_name(char *buf, size_t len, enum taxis_runfile_id id, long step)
{
    const int k = snprintf(buf, len, "%06ld.%s", step, taxis_runfiles[id].name);
    if (k < 0 || (size_t)k >= len) {
        if (len) buf[0] = '\0';
        return -1;
    }
    return 0;
}

int taxis_runfile_step_in(char *buf, size_t len, const char *folder, enum taxis_runfile_id id, long step)
{
    char name[64];
    return taxis_runfile_step_name(name, sizeof name, id, step) ? -1
                                                                : taxis_path_join(buf, len, folder, name);
}

/* rest is "" (1 == final), or one of the temporary suffixes (*temp = 1). */
static int final_or_temp(const char *rest, int *temp)
{
    *temp = 0;
    if (!rest[0]) return 1;
    for (int k = 0; taxis_runfile_temp[k]; k++)
        if (!strcmp(rest, taxis_runfile_temp[k])) return *temp = 1;
    return 0;
}

/* name is NNNNNN.EXT of row f (a step of 6 digits or more: past step
 * 999999 the names grow), perhaps under a temporary name. */
static int step_name(const struct taxis_runfile *f, const char *name, int *temp)
{
    const size_t digits = strspn(name, "0123456789");
    if (digits < 6 || digits > 20 || name[digits] != '.') return 0;
    const char *rest = name + digits + 1;
    const size_t l = strlen(f->name);
    return !strncmp(rest, f->name, l) && final_or_temp(rest + l, temp);
}

int taxis_runfile_match(enum taxis_runfile_id in, const char *name, int *temp)
{
    for (int k = 0; k < TAXIS_RUNFILE_COUNT; k++) {
        const struct taxis_runfile *f = &taxis_runfiles[k];
        if (f->in != in) continue;
        const size_t l = strlen(f->name);
        if (f->kind == STEPS    ? step_name(f, name, temp)
            : f->kind == FOLDER ? (*temp = 0, !strcmp(name, f->name))
                                : !strncmp(name, f->name, l) && final_or_temp(name + l, temp))
            return k;
    }
    return -1;
}
