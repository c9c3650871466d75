/* bench_checkpoint: what checkpoints and VTK dumps cost (docs/OUTPUT.md;
 * figures in bench/HISTORY.md).
 *
 *   bench_checkpoint big [N] [DIR]   N agents (default 10^6), detection on,
 *                                    in 20 Gaussian clumps (so that links
 *                                    form), a few steps: the time to capture
 *                                    and write a checkpoint (fsync'ed), its
 *                                    size against the state it holds in
 *                                    memory and against the sim's whole
 *                                    allocation, the time to load it, and
 *                                    the time of one VTK dump
 *   bench_checkpoint paper [REPS] [DIR]  the paper's run (2500 agents, 1000
 *                                    steps) without and with a checkpoint
 *                                    every 100 steps, alternated REPS times
 *                                    (default 5): medians and their ratio
 * DIR (default: a new folder under $TMPDIR) receives the files. */
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "io/checkpoint_internal.h"
#include "model/detect_internal.h"
#include "scene/scene_internal.h"
#include "taxis/sim.h"
#include "io/vtk.h"
#include "model/signal.h"
#include "model/sim_internal.h"
#include "model/sim_work.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* CPU seconds of the process (all threads): a fairer figure than the wall
 * time on a shared machine, though not for the fsync, which waits. */
static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static long file_size(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 ? (long)st.st_size : -1;
}

/* Agents into 20 Gaussian clumps (80%) and uniform (20%). */
static void clump(struct taxis_sim *sim)
{
    struct taxis_rng rng;
    taxis_rng_seed(&rng, 7);
    const double a = sim->model.half_width, sigma = 0.02;
    double cx[20], cy[20];
    for (int k = 0; k < 20; k++) {
        cx[k] = -0.4 + 0.8 * taxis_rng_uniform(&rng);
        cy[k] = -0.4 + 0.8 * taxis_rng_uniform(&rng);
    }
    for (size_t i = 0; i < sim->n; i++) {
        if (i % 5 == 0) continue;
        int k = (int)(i * 20 / sim->n);
        double r = sigma * sqrt(-2.0 * log(1.0 - taxis_rng_uniform(&rng)));
        double t = 2 * M_PI * taxis_rng_uniform(&rng);
        double x = cx[k] + r * cos(t), y = cy[k] + r * sin(t);
        sim->x[i] = x < -a ? -a : x >= a ? a - 1e-12 : x;
        sim->y[i] = y < -a ? -a : y >= a ? a - 1e-12 : y;
    }
}

/* Bytes the state a checkpoint saves takes in memory. */
static double saved_state_bytes(const struct taxis_sim *sim)
{
    const double n = (double)sim->n, np = (double)sim->signal->P * sim->signal->P;
    double b = 9 * 8 * n + 8 * np;
    if (sim->detect) {
        struct taxis_detect_state v;
        taxis_detect_state_view(sim->detect, &v);
        b += 3 * 4 * n + 8 * (n + 1) + (4 + 8) * (double)v.link_start[v.n] +
             (double)v.nst * sizeof(struct taxis_structure);
    }
    return b;
}

/* The sim's whole allocation, as far as it can be counted from outside:
 * the per-agent arrays, the grid and its scratch, the zone lists, and
 * detection's arrays (state, inputs, thresholds, links twice: current and
 * being built, and its scratch, at least 20 ints an agent). */
static double sim_bytes(const struct taxis_sim *sim)
{
    const double n = (double)sim->n, np = (double)sim->signal->P * sim->signal->P;
    double b = 11 * 8 * n + 2 * 8 * np + 8 * n + 40 * n; /* arrays, grid, deposits, neighbours */
    if (sim->detect) {
        struct taxis_detect_state v;
        taxis_detect_state_view(sim->detect, &v);
        b += 4.0 * (double)sim->work->nbr_cap + 8 * 2 * (n + 1) + 12 * n; /* zone CSR */
        b += 2 * (4 + 8) * (double)v.link_start[v.n] + 2 * 8 * (n + 1) + 20 * 4 * n;
    }
    return b;
}

static int big(long n, const char *dir)
{
    char err[2048], path[1200];
    struct taxis_scene s;
    taxis_scene_defaults(&s);
    s.model.count = n;
    s.model.mass = 1.0 / (double)n;
    s.model.detection = 1;
    s.model.learn_after = 0;
    s.model.h_min = 0.0;
    s.render = 0;
    s.video = 0;
    s.model.cfl_action = TAXIS_CFL_CLAMP;
    s.model.rho = 0.05; /* a low threshold: many agents active, many links */
    struct taxis_sim *sim = taxis_sim_create(&s, err, sizeof err);
    if (!sim) {
        fprintf(stderr, "bench: %s\n", err);
        return 1;
    }
    clump(sim);
    if (taxis_sim_prepare(sim, err, sizeof err)) {
        fprintf(stderr, "bench: %s\n", err);
        return 1;
    }
    for (int k = 0; k < 3; k++)
        if (taxis_sim_step(sim, err, sizeof err)) {
            fprintf(stderr, "bench: %s\n", err);
            return 1;
        }
    const size_t links = taxis_detect_link_count(sim->detect);
    struct taxis_checkpoint c = { 0 };
    struct taxis_run_marks m = { 0 };
    snprintf(path, sizeof path, "%s/checkpoint", dir);
    double cap[5], wr[5], ld[5], vt[5], cpu_ck[5], cpu_ld[5], cpu_vt[5];
    for (int r = 0; r < 5; r++) {
        double c0 = cpu_now();
        double t0 = omp_get_wtime();
        if (taxis_checkpoint_capture(&c, sim, &m, err, sizeof err)) {
            fprintf(stderr, "%s\n", err);
            return 1;
        }
        double t1 = omp_get_wtime();
        if (taxis_checkpoint_write(&c, path, err, sizeof err)) {
            fprintf(stderr, "%s\n", err);
            return 1;
        }
        double t2 = omp_get_wtime(), c2 = cpu_now();
        struct taxis_run_marks back;
        struct taxis_sim *again = taxis_checkpoint_resume(path, sim->scene, &back, err, sizeof err);
        double t3 = omp_get_wtime(), c3 = cpu_now();
        if (!again) {
            fprintf(stderr, "bench: %s\n", err);
            return 1;
        }
        taxis_sim_free(again);
        double t4 = omp_get_wtime(), c4 = cpu_now();
        if (taxis_vtk_dump(dir, sim, 1, err, sizeof err)) {
            fprintf(stderr, "%s\n", err);
            return 1;
        }
        double t5 = omp_get_wtime();
        cap[r] = t1 - t0;
        wr[r] = t2 - t1;
        ld[r] = t3 - t2;
        vt[r] = t5 - t4;
        cpu_ck[r] = c2 - c0;
        cpu_ld[r] = c3 - c2;
        cpu_vt[r] = cpu_now() - c4;
    }
    double tot[5];
    for (int r = 0; r < 5; r++) tot[r] = cap[r] + wr[r];
    qsort(cap, 5, sizeof *cap, cmp_double);
    qsort(wr, 5, sizeof *wr, cmp_double);
    qsort(tot, 5, sizeof *tot, cmp_double);
    qsort(ld, 5, sizeof *ld, cmp_double);
    qsort(vt, 5, sizeof *vt, cmp_double);
    qsort(cpu_ck, 5, sizeof *cpu_ck, cmp_double);
    qsort(cpu_ld, 5, sizeof *cpu_ld, cmp_double);
    qsort(cpu_vt, 5, sizeof *cpu_vt, cmp_double);
    snprintf(path, sizeof path, "%s/particles/%06ld.vtu", dir, sim->step);
    const long vtu = file_size(path);
    printf("%ld agents, detection, %zu links, %zu structures, %d thread(s), medians of 5:\n", n, links,
           taxis_detect_structure_count(sim->detect), omp_get_max_threads());
    printf("  checkpoint: capture %.3f s + write and fsync %.3f s = %.3f s (range %.3f-%.3f); "
           "%.1f MB, %.3fx the state it saves in memory, %.3fx the sim's allocation\n",
           cap[2], wr[2], tot[2], tot[0], tot[4], c.len / 1e6, c.len / saved_state_bytes(sim),
           c.len / sim_bytes(sim));
    printf("  load (what --resume adds before its first step): %.3f s (range %.3f-%.3f)\n", ld[2], ld[0],
           ld[4]);
    printf("  VTK dump (.vtu %.1f MB, .vti, .vtp, .pvd): %.3f s (range %.3f-%.3f)\n", vtu / 1e6, vt[2], vt[0],
           vt[4]);
    printf("  CPU seconds (medians): checkpoint %.3f, load %.3f, VTK dump %.3f\n", cpu_ck[2], cpu_ld[2],
           cpu_vt[2]);
    taxis_checkpoint_release(&c);
    taxis_sim_free(sim);
    return 0;
}

/* The paper's run once: seconds; with a checkpoint every `every` steps. */
static double paper_once(long every, const char *path)
{
    char err[2048];
    struct taxis_scene s;
    taxis_scene_defaults(&s);
    s.render = 0;
    s.video = 0;
    s.model.cfl_action = TAXIS_CFL_WARN;
    struct taxis_sim *sim = taxis_sim_create(&s, err, sizeof err);
    struct taxis_checkpoint c = { 0 };
    struct taxis_run_marks m = { 0 };
    double t0 = omp_get_wtime();
    if (!sim || taxis_sim_prepare(sim, err, sizeof err)) return -1;
    for (long k = 1; k <= s.model.steps; k++) {
        if (taxis_sim_step(sim, err, sizeof err)) return -1;
        if (every > 0 && k % every == 0 &&
            (taxis_checkpoint_capture(&c, sim, &m, err, sizeof err) ||
             taxis_checkpoint_write(&c, path, err, sizeof err)))
            return -1;
    }
    double el = omp_get_wtime() - t0;
    taxis_checkpoint_release(&c);
    taxis_sim_free(sim);
    return el;
}

static int paper(int reps, const char *dir)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/checkpoint", dir);
    double *off = malloc(reps * sizeof *off), *on = malloc(reps * sizeof *on);
    double *q = malloc(reps * sizeof *q);
    for (int r = 0; r < reps; r++) {
        off[r] = paper_once(0, path);
        on[r] = paper_once(100, path);
        q[r] = on[r] / off[r];
        if (off[r] < 0 || on[r] < 0) {
            fprintf(stderr, "bench: the run failed\n");
            return 1;
        }
    }
    qsort(off, reps, sizeof *off, cmp_double);
    qsort(on, reps, sizeof *on, cmp_double);
    qsort(q, reps, sizeof *q, cmp_double);
    printf("paper run (2500 agents, 1000 steps, %d thread(s)), %d alternated pairs: without %.3f s, "
           "checkpoint every 100 steps %.3f s (medians); on/off median %.4f (range %.4f-%.4f); "
           "checkpoint %.2f MB\n",
           omp_get_max_threads(), reps, off[reps / 2], on[reps / 2], q[reps / 2], q[0], q[reps - 1],
           file_size(path) / 1e6);
    free(off);
    free(on);
    free(q);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 2 || (strcmp(argv[1], "big") && strcmp(argv[1], "paper"))) {
        fprintf(stderr, "usage: bench_checkpoint big [N] [DIR] | paper [REPS] [DIR]\n");
        return 2;
    }
    char dir[1024];
    if (argc > 3) {
        snprintf(dir, sizeof dir, "%s", argv[3]);
    } else {
        snprintf(dir, sizeof dir, "%s/taxis-bench-ckpt.XXXXXX", getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp");
        if (!mkdtemp(dir)) return 1;
    }
    if (!strcmp(argv[1], "big")) return big(argc > 2 ? atol(argv[2]) : 1000000, dir);
    return paper(argc > 2 ? atoi(argv[2]) : 5, dir);
}
