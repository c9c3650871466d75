/* output: CSV data files of a run, each under `NAME.part` until complete
 * (the files themselves: file.c). */
#include "output.h"

#include <errno.h>
#include <math.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "model/detect_internal.h"
#include "scene/scene_internal.h"
#include "taxis/sim.h"
#include "runfiles.h"
#include "vtk.h"
#include "model/safefile.h"
#include "model/behaviour.h"
#include "model/signal.h"
#include "model/sim_internal.h"
#include "model/util.h"

/* The streams' rows in the run folder's table, in the order of struct
 * taxis_output's files. */
static const enum taxis_runfile_id stream_ids[TAXIS_OUTPUT_STREAMS] = {
    TAXIS_RUNFILE_SERIES, TAXIS_RUNFILE_STRUCTURES_CSV, TAXIS_RUNFILE_EVENTS, TAXIS_RUNFILE_JOINS
};

static const char *stream_name(int k) { return taxis_runfiles[stream_ids[k]].name; }

/* DIR's file of row id (of step), -1 with err if too long. */
static int runfile(char *path, size_t len, const char *dir, enum taxis_runfile_id id, long step, char *err,
                   size_t errlen)
{
    if (taxis_runfile_path(path, len, dir, id, step) == 0) return 0;
    snprintf(err, errlen, "%s: path too long", dir);
    return -1;
}

/* DIR's folder of row id, made if need be. */
static int runfolder(char *path, size_t len, const char *dir, enum taxis_runfile_id id, char *err,
                     size_t errlen)
{
    return runfile(path, len, dir, id, 0, err, errlen) || taxis_mkdirs(path, err, errlen);
}

int taxis_output_open(struct taxis_output *o, const char *dir, int columns, char *err, size_t errlen)
{
    char path[TAXIS_FILE_MAX];
    memset(o, 0, sizeof *o);
    snprintf(o->dir, sizeof o->dir, "%s", dir);
    const int detection = o->detection = (columns & TAXIS_OUTPUT_DETECTION) != 0;
    o->differentiation = (columns & TAXIS_OUTPUT_DIFFERENTIATION) != 0;
    if (runfile(path, sizeof path, dir, stream_ids[0], 0, err, errlen) ||
        taxis_file_open(&o->series, path, err, errlen))
        return -1;
    o->series.keep_rows = 1;
    fprintf(o->series.f,
            "step,time,structures,active,mass,max_density,signal_total,cfl,clamped,groups,ari%s\n",
            o->differentiation ? ",differentiated" : "");
    if (runfile(path, sizeof path, dir, stream_ids[1], 0, err, errlen) ||
        taxis_file_open(&o->structures, path, err, errlen))
        return -1;
    o->structures.keep_rows = 1;
    fprintf(o->structures.f, "step,id,members,cx,cy,area,mean_weight,max_weight,birth_step\n");
    if (runfile(path, sizeof path, dir, stream_ids[2], 0, err, errlen) ||
        taxis_file_open(&o->events, path, err, errlen))
        return -1;
    o->events.keep_rows = 1;
    fprintf(o->events.f, "step,event,id,other\n");
    if (!detection) return 0;
    if (runfile(path, sizeof path, dir, stream_ids[3], 0, err, errlen) ||
        taxis_file_open(&o->joins, path, err, errlen))
        return -1;
    o->joins.keep_rows = 1;
    fprintf(o->joins.f, "step,agent,structure,from_structure,structure_age,structure_members,"
                        "structure_density,distance,closest,youngest,least_dense,smallest\n");
    return 0;
}

/* The streams a run writes: joins.csv only with detection. */
static int stream_count(int detection) { return detection ? TAXIS_OUTPUT_STREAMS : TAXIS_OUTPUT_STREAMS - 1; }

/* The file a resume goes on with: NAME.part if a run was writing it, else
 * NAME if one finished it; its size in *size. 1 = NAME.part, 0 = NAME,
 * -1 neither. */
static int stream_file(const char *dir, const char *name, char *path, size_t len, long *size)
{
    struct stat st;
    /* lstat: a link in a run's folder is not a file the run wrote */
    snprintf(path, len, "%s/%s.part", dir, name);
    if (lstat(path, &st) == 0) {
        *size = (long)st.st_size;
        return S_ISREG(st.st_mode) ? 1 : -2;
    }
    if (taxis_path_join(path, len, dir, name) == 0 && lstat(path, &st) == 0) {
        *size = (long)st.st_size;
        return S_ISREG(st.st_mode) ? 0 : -2;
    }
    return -1;
}

int taxis_output_resume_check(const char *dir, int columns, const long bytes[TAXIS_OUTPUT_STREAMS], char *err,
                              size_t errlen)
{
    char path[TAXIS_FILE_MAX];
    for (int k = 0; k < stream_count(columns & TAXIS_OUTPUT_DETECTION); k++) {
        long size = 0;
        const int got = stream_file(dir, stream_name(k), path, sizeof path, &size);
        if (got == -2) {
            snprintf(err, errlen, "%s: %s", path, taxis_open_why(TAXIS_ENOTREG));
            return -1;
        }
        if (got < 0) {
            snprintf(err, errlen, "%s/%s: missing (the checkpoint needs its first %ld bytes)", dir,
                     stream_name(k), bytes[k]);
            return -1;
        }
        if (size < bytes[k]) {
            snprintf(err, errlen, "%s: %ld bytes, shorter than the %ld the checkpoint recorded", path, size,
                     bytes[k]);
            return -1;
        }
    }
    return 0;
}

int taxis_output_resume(struct taxis_output *o, const char *dir, int columns,
                        const long bytes[TAXIS_OUTPUT_STREAMS], char *err, size_t errlen)
{
    if (taxis_output_resume_check(dir, columns, bytes, err, errlen) != 0) return -1;
    memset(o, 0, sizeof *o);
    snprintf(o->dir, sizeof o->dir, "%s", dir);
    const int detection = o->detection = (columns & TAXIS_OUTPUT_DETECTION) != 0;
    o->differentiation = (columns & TAXIS_OUTPUT_DIFFERENTIATION) != 0;
    struct taxis_file *files[TAXIS_OUTPUT_STREAMS] = { &o->series, &o->structures, &o->events, &o->joins };
    for (int k = 0; k < stream_count(detection); k++) {
        struct taxis_file *tf = files[k];
        char path[TAXIS_FILE_MAX];
        long size;
        int part = stream_file(dir, stream_name(k), path, sizeof path, &size);
        if (taxis_path_join(tf->path, sizeof tf->path, dir, stream_name(k)))
            return snprintf(err, errlen, "%s: path too long", dir), -1;
        snprintf(tf->part, sizeof tf->part, "%s.part", tf->path);
        /* back under the temporary name while rows are added */
        if (!part && rename(tf->path, tf->part) != 0) {
            snprintf(err, errlen, "%s: cannot rename to %s: %s", tf->path, tf->part, strerror(errno));
            return -1;
        }
        const int fd = taxis_open_regular(tf->part, O_WRONLY | O_APPEND);
        /* at the end: ftell counts the bytes from there (O_APPEND alone
         * moves the offset only with the first write) */
        if (fd < 0 || ftruncate(fd, bytes[k]) != 0 || lseek(fd, 0, SEEK_END) != bytes[k] ||
            !(tf->f = fdopen(fd, "a"))) {
            snprintf(err, errlen, "%s: cannot go on writing it: %s", tf->part, taxis_open_why(errno));
            if (fd >= 0 && !tf->f) close(fd);
            return -1;
        }
    }
    return 0;
}

void taxis_output_lengths(const struct taxis_output *o, long bytes[TAXIS_OUTPUT_STREAMS])
{
    bytes[0] = o->series.f ? ftell(o->series.f) : 0;
    bytes[1] = o->structures.f ? ftell(o->structures.f) : 0;
    bytes[2] = o->events.f ? ftell(o->events.f) : 0;
    bytes[3] = o->joins.f ? ftell(o->joins.f) : 0;
}

int taxis_output_flush(struct taxis_output *o)
{
    int rc = 0;
    if (o->series.f && fflush(o->series.f)) rc = -1;
    if (o->structures.f && fflush(o->structures.f)) rc = -1;
    if (o->events.f && fflush(o->events.f)) rc = -1;
    if (o->joins.f && fflush(o->joins.f)) rc = -1;
    return rc;
}

int taxis_output_series(struct taxis_output *o, const struct taxis_step_stats *st)
{
    fprintf(o->series.f, "%ld,%.17g,%ld,%ld,%.17g,%.17g,%.17g,%.17g,%ld,", st->step, st->time, st->structures,
            st->active, st->mass, st->max_density, st->signal_total, st->cfl, st->clamped);
    /* groups and ari only on the steps that count them, else empty cells */
    if (st->groups >= 0) fprintf(o->series.f, "%ld", st->groups);
    fputc(',', o->series.f);
    if (!isnan(st->ari)) fprintf(o->series.f, "%.17g", st->ari);
    if (o->differentiation) fprintf(o->series.f, ",%ld", st->differentiated);
    fputc('\n', o->series.f);
    return taxis_file_check(&o->series);
}

int taxis_output_structures(struct taxis_output *o, const struct taxis_sim *sim)
{
    if (!taxis_sim_detect(sim)) return 0;
    size_t ns = taxis_detect_structure_count(taxis_sim_detect(sim));
    const struct taxis_structure *st = taxis_detect_structures(taxis_sim_detect(sim));
    for (size_t k = 0; k < ns; k++)
        fprintf(o->structures.f, "%ld,%d,%d,%.17g,%.17g,%.17g,%.17g,%.17g,%ld\n", taxis_sim_steps_done(sim),
                st[k].id, st[k].members, st[k].cx, st[k].cy, st[k].area, st[k].mean_weight, st[k].max_weight,
                st[k].birth_step);
    return taxis_file_check(&o->structures);
}

int taxis_output_events(struct taxis_output *o, const struct taxis_sim *sim)
{
    if (!taxis_sim_detect(sim)) return 0;
    size_t ne = taxis_detect_event_count(taxis_sim_detect(sim));
    const struct taxis_event *ev = taxis_detect_events(taxis_sim_detect(sim));
    for (size_t k = 0; k < ne; k++)
        fprintf(o->events.f, "%ld,%s,%d,%d\n", ev[k].step, taxis_event_name(ev[k].kind), ev[k].id,
                ev[k].other);
    return taxis_file_check(&o->events);
}

int taxis_output_joins(struct taxis_output *o, const struct taxis_sim *sim)
{
    size_t nj;
    const struct taxis_join *j = taxis_sim_joins(sim, &nj);
    if (!o->joins.f) return 0;
    for (size_t k = 0; k < nj; k++)
        fprintf(o->joins.f, "%ld,%d,%d,%d,%ld,%d,%.17g,%.17g,%d,%d,%d,%d\n", j[k].step, j[k].agent,
                j[k].structure, j[k].from_structure, j[k].structure_age, j[k].structure_members,
                j[k].structure_density, j[k].distance, !!(j[k].first & TAXIS_JOIN_CLOSEST),
                !!(j[k].first & TAXIS_JOIN_YOUNGEST), !!(j[k].first & TAXIS_JOIN_LEAST_DENSE),
                !!(j[k].first & TAXIS_JOIN_SMALLEST));
    return taxis_file_check(&o->joins);
}

/* The signal's mass: the sum of s_p, in patch order, times the patch
 * area (as series.csv's signal_total). */
static double signal_mass(const struct taxis_sim *sim)
{
    int P;
    const double *s = taxis_sim_signal(sim, &P);
    const double d = taxis_model_patch_size(&taxis_sim_scene(sim)->model);
    double t = 0.0;
    for (size_t p = 0; p < (size_t)P * (size_t)P; p++) t += s[p];
    return t * (d * d);
}

/* particles/NNNNNN.json: what a dump's rows do not say (docs/OUTPUT.md). */
static int write_sidecar(const char *dir, const struct taxis_sim *sim, char *err, size_t errlen)
{
    char path[TAXIS_FILE_MAX];
    struct taxis_file tf;
    if (runfile(path, sizeof path, dir, TAXIS_RUNFILE_DUMP_JSON, taxis_sim_steps_done(sim), err, errlen) ||
        taxis_file_open(&tf, path, err, errlen))
        return -1;
    const struct taxis_scene *s = taxis_sim_scene(sim);
    fprintf(tf.f,
            "{\"step\": %ld, \"time\": %.17g, \"agents\": %zu, \"agent_mass\": %.17g, "
            "\"mass\": %.17g, \"links\": %zu, \"structures\": %zu, \"signal_total\": %.17g, "
            "\"half_width\": %.17g, \"boundary\": \"%s\"}\n",
            taxis_sim_steps_done(sim), taxis_sim_steps_done(sim) * s->model.dt, taxis_sim_agent_count(sim),
            s->model.mass, (double)taxis_sim_agent_count(sim) * s->model.mass,
            taxis_sim_detect(sim) ? taxis_detect_link_count(taxis_sim_detect(sim)) : (size_t)0,
            taxis_sim_detect(sim) ? taxis_detect_structure_count(taxis_sim_detect(sim)) : (size_t)0,
            signal_mass(sim), s->model.half_width,
            s->model.boundary == TAXIS_PERIODIC ? "periodic" : "reflect");
    return taxis_file_commit(&tf, err, errlen);
}

int taxis_output_dump(struct taxis_output *o, const struct taxis_sim *sim, char *err, size_t errlen)
{
    char dir[TAXIS_DIR_MAX], path[1200];
    struct taxis_file tf;
    const long step = taxis_sim_steps_done(sim);
    if (runfolder(dir, sizeof dir, o->dir, TAXIS_RUNFILE_PARTICLES, err, errlen) ||
        write_sidecar(o->dir, sim, err, errlen))
        return -1;
    if ((taxis_sim_scene(sim)->formats & TAXIS_FORMAT_VTK) &&
        taxis_vtk_dump(o->dir, sim, taxis_sim_scene(sim)->dump_every, err, errlen) != 0)
        return -1;
    if (!(taxis_sim_scene(sim)->formats & TAXIS_FORMAT_CSV)) return 0;
    if (runfolder(dir, sizeof dir, o->dir, TAXIS_RUNFILE_PARTICLES, err, errlen) ||
        runfile(path, sizeof path, o->dir, TAXIS_RUNFILE_DUMP_CSV, step, err, errlen) ||
        taxis_file_open(&tf, path, err, errlen))
        return -1;
    const int *state = sim->detect ? taxis_detect_states(sim->detect) : NULL;
    const int *sid = sim->detect ? taxis_detect_structure_of(sim->detect) : NULL;
    /* the type column with differentiation only: dumps without it stay as they were */
    const int *type = taxis_sim_types(sim);
    fprintf(tf.f, "id,x,y,u,h,vx,vy,ax,ay,state,structure%s\n", type ? ",type" : "");
    for (size_t i = 0; i < sim->n; i++) {
        fprintf(tf.f, "%zu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d,%d", i, sim->x[i], sim->y[i],
                sim->u[i], sim->h[i], sim->vx[i], sim->vy[i], sim->ax[i], sim->ay[i], state ? state[i] : 0,
                sid ? sid[i] : -1);
        if (type) fprintf(tf.f, ",%d", type[i]);
        fputc('\n', tf.f);
    }
    if (taxis_file_commit(&tf, err, errlen)) return -1;

    if (runfolder(dir, sizeof dir, o->dir, TAXIS_RUNFILE_LINKS, err, errlen) ||
        runfile(path, sizeof path, o->dir, TAXIS_RUNFILE_LINKS_CSV, step, err, errlen) ||
        taxis_file_open(&tf, path, err, errlen))
        return -1;
    fprintf(tf.f, "i,j,weight\n");
    if (taxis_sim_detect(sim)) {
        size_t nl = taxis_detect_link_count(taxis_sim_detect(sim));
        int *li = taxis_malloc2((nl ? nl : 1), sizeof *li), *lj = taxis_malloc2((nl ? nl : 1), sizeof *lj);
        double *w = taxis_malloc2((nl ? nl : 1), sizeof *w);
        if (!li || !lj || !w) {
            free(li);
            free(lj);
            free(w);
            fclose(tf.f);
            remove(tf.part);
            snprintf(err, errlen, "out of memory writing %s", path);
            return -1;
        }
        taxis_detect_links(taxis_sim_detect(sim), li, lj, w);
        for (size_t k = 0; k < nl; k++) fprintf(tf.f, "%d,%d,%.17g\n", li[k], lj[k], w[k]);
        free(li);
        free(lj);
        free(w);
    }
    return taxis_file_commit(&tf, err, errlen);
}

int taxis_output_close(struct taxis_output *o, char *err, size_t errlen)
{
    int rc = 0;
    if (taxis_file_commit(&o->series, err, errlen)) rc = -1;
    if (taxis_file_commit(&o->structures, err, errlen)) rc = -1;
    if (taxis_file_commit(&o->events, err, errlen)) rc = -1;
    if (taxis_file_commit(&o->joins, err, errlen)) rc = -1;
    return rc;
}
