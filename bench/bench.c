/* bench: seconds per step of the simulation core (not a test).
 *
 *   taxis_bench                 the whole matrix: N = 1e3..1e6, uniform and
 *                               aggregated, 1 and 2 threads, detection off/on,
 *                               plus the paper's 1000-step run
 *   taxis_bench N STATE T DET [STEPS]   one configuration
 *   taxis_bench paper T [STEPS]  the paper's run alone (its first STEPS steps)
 *   taxis_bench pair N STATE T [STEPS]  detection's cost: the same state
 *                               without and with it, steps alternated
 *   taxis_bench checkpoint RUNDIR T [STEPS]  STEPS steps (default 10) from
 *                               the checkpoint of a real run (its scene as
 *                               resolved; bench/states.sh makes them)
 *   taxis_bench reading SCENE T [STEPS]  the detection phase of a scene
 *                               under the paper's reading (similarity
 *                               global, pairs all) and under the scene's,
 *                               steps alternated on the same states
 *
 * Each configuration runs in its own process, so its peak memory (maxrss)
 * is its own. Times are medians over the steps after one warm-up step.
 * Each line ends with the process's CPU time (user + system, all threads)
 * and the hypervisor's steal over the measured steps (from /proc/stat,
 * where there is one): the share of the time the CPUs wanted to run that
 * another guest got. On a shared VM steal is what makes a wall time noisy:
 * compare wall times only at a similar, low steal; a 1-thread run's CPU
 * time leaves the steal out. Then the core's clock just after (the host
 * moves it by up to a third), and the time a cache line takes from one
 * core to the other (on a VM it changes as the host moves the vCPUs). */
#include <math.h>
#include <omp.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "model/detect_internal.h"
#include "scene/scene_internal.h"
#include "taxis/checkpoint.h"
#include "taxis/sim.h"
#include "model/neighbours.h"
#include "model/sim_internal.h"
#include "model/waitpolicy.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Ticks of all CPUs (/proc/stat): *busy running this or anything else,
 * *steal wanting to run while the hypervisor ran another guest. -1 where
 * there is no /proc/stat. */
static int cpu_ticks(unsigned long long *busy, unsigned long long *steal)
{
    FILE *f = fopen("/proc/stat", "r");
    if (!f) return -1;
    unsigned long long v[8] = { 0 };
    int k = fscanf(f, "cpu %llu %llu %llu %llu %llu %llu %llu %llu", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5],
                   &v[6], &v[7]);
    fclose(f);
    if (k != 8) return -1;
    *busy = v[0] + v[1] + v[2] + v[5] + v[6]; /* user nice system irq softirq */
    *steal = v[7];
    return 0;
}

/* The core's clock now, GHz, from a chain of dependent 64-bit multiplies
 * (3 cycles each on the x86 cores of this decade), ~10 ms; 0 elsewhere.
 * The host moved it between about 2.1 and 3.0 GHz between windows: with
 * the steal, it is part of why a timing swings. */
static double clock_ghz(void)
{
#if defined(__x86_64__) && defined(__GNUC__)
    unsigned long long v = 3;
    const long iters = 2000000;
    double t0 = omp_get_wtime();
    for (long k = 0; k < iters; k++)
        __asm__ volatile("imul %0, %0\n\timul %0, %0\n\timul %0, %0\n\timul %0, %0" : "+r"(v));
    double t = omp_get_wtime() - t0;
    return t > 0.0 ? 12.0 * (double)iters / t * 1e-9 : 0.0;
#else
    return 0.0;
#endif
}

/* The time of one hand-off of a cache line between two cores, ns: two
 * threads pass a counter back and forth (each waits for the other's
 * increment, so the line crosses for every hand-off), 0 with fewer than
 * two CPUs. On the 2-vCPU AMD VM of 2026-12-18: 210-310 ns in most
 * windows, 59-104 ns in one (a pointer chase took 80-120 ns a line
 * written by the other core, 5-11 ns a line of its own L2), and a 2-thread
 * step's speed depends on how rarely its threads read what the other
 * wrote (src/model/share.h): the paper's run scaled 1.38x to 2 threads in the
 * first, 1.68x in the second. */
static double xcore_ns(void)
{
    if (sysconf(_SC_NPROCESSORS_ONLN) < 2) return 0.0;
    static _Alignas(64) _Atomic long turn;
    const long rounds = 20000;
    atomic_store(&turn, 0);
    double t = 0.0;
#pragma omp parallel num_threads(2)
    {
        const long me = omp_get_thread_num();
        if (omp_get_num_threads() == 2) {
#pragma omp barrier
            double t0 = omp_get_wtime();
            for (long k = me; k < 2 * rounds; k += 2) {
                while (atomic_load_explicit(&turn, memory_order_acquire) != k) {}
                atomic_store_explicit(&turn, k + 1, memory_order_release);
            }
            if (me == 0) t = omp_get_wtime() - t0;
        }
    }
    return t * 1e9 / (2.0 * (double)rounds);
}

/* This process's CPU time so far (user + system, all threads), s: unlike
 * the wall time, it leaves out what the hypervisor stole. */
static double cpu_seconds(void)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec + (double)ru.ru_stime.tv_sec +
           1e-6 * (double)ru.ru_stime.tv_usec;
}

/* The machine at the start of a measurement: the process's CPU time and,
 * where /proc/stat is there (ticks == 0), the CPUs' ticks. */
struct machine_mark {
    int ticks;
    unsigned long long busy, steal;
    double cpu;
};

static struct machine_mark machine_mark(void)
{
    struct machine_mark m;
    m.ticks = cpu_ticks(&m.busy, &m.steal);
    m.cpu = cpu_seconds();
    return m;
}

/* "  steal N%  clock G GHz  xcore T ns": the share of the CPUs' wanted
 * time the hypervisor took since the mark (on a shared VM, what makes a
 * timing noisy), the core's clock now, and a cache line's hand-off time
 * between two cores now. */
static void print_machine(const struct machine_mark *m)
{
    unsigned long long busy, steal;
    if (m->ticks == 0 && cpu_ticks(&busy, &steal) == 0) {
        unsigned long long db = busy - m->busy, ds = steal - m->steal;
        if (db + ds > 0) printf("  steal %.0f%%", 100.0 * (double)ds / (double)(db + ds));
    }
    const double ghz = clock_ghz();
    if (ghz > 0.0) printf("  clock %.2f GHz", ghz);
    const double xc = xcore_ns();
    if (xc > 0.0) printf("  xcore %.0f ns", xc);
}

/* Aggregated state: 80% of the agents in 50 Gaussian clumps at ~50x the mean
 * density, the rest uniform -- what the paper's runs look like after a few
 * hundred steps. A run numbers its agents along the Morton curve of their
 * starting positions (sim.c), and a clump gathers the agents around it, so
 * here clump k (the clumps themselves taken in Morton order) takes the k-th
 * fiftieth of the ids: agents from one stretch of the curve, which lies
 * about where the clump is. */
static void aggregate(struct taxis_sim *sim, unsigned long long seed)
{
    struct taxis_rng rng;
    taxis_rng_seed(&rng, seed);
    double a = sim->model.half_width, px[50], py[50], cx[50], cy[50];
    for (int k = 0; k < 50; k++) {
        px[k] = -0.45 + 0.9 * taxis_rng_uniform(&rng);
        py[k] = -0.45 + 0.9 * taxis_rng_uniform(&rng);
    }
    struct taxis_neighbours *nb = taxis_neighbours_create(50, a, 1);
    taxis_neighbours_build(nb, px, py);
    for (int r = 0; r < 50; r++) {
        cx[r] = px[taxis_neighbours_id(nb, (size_t)r)];
        cy[r] = py[taxis_neighbours_id(nb, (size_t)r)];
    }
    taxis_neighbours_free(nb);
    double sigma = sqrt(0.8 / (50.0 * 50.0 * 2.0 * M_PI)) * 2.0 * a;
    for (size_t i = 0; i < sim->n; i++) {
        if (i % 5 == 0) continue; /* 20% stay uniform */
        int k = (int)(i * 50 / sim->n);
        double u1 = taxis_rng_uniform(&rng), u2 = taxis_rng_uniform(&rng);
        double r = sigma * sqrt(-2.0 * log(1.0 - u1));
        double x = cx[k] + r * cos(2 * M_PI * u2), y = cy[k] + r * sin(2 * M_PI * u2);
        if (x < -a) x += 2 * a;
        if (x >= a) x -= 2 * a;
        if (y < -a) y += 2 * a;
        if (y >= a) y -= 2 * a;
        sim->x[i] = x;
        sim->y[i] = y;
    }
}

/* The benchmark's simulation of n agents, detection on or off. */
static struct taxis_sim *bench_sim(long n, int aggregated, int detect)
{
    char err[2048];
    struct taxis_scene s;
    taxis_scene_defaults(&s);
    s.model.count = n;
    s.model.mass = 1.0 / n;
    s.render = 0;
    s.video = 0;
    s.model.detection = detect;
    s.model.learn_after = 0;
    /* chi = 0 and a tiny Da keep the measured state as built (Courant number
     * << 1: a synthetic clump at Da = 1e-2 would fly apart at c ~ 10-40)
     * while every phase still runs at full cost: V and A are computed, then
     * scaled by chi and Da. */
    s.model.sensitivity = 0.0;
    s.model.diffusivity = 1e-6;
    s.model.cfl_action = TAXIS_CFL_WARN;
    struct taxis_sim *sim = taxis_sim_create(&s, err, sizeof err);
    if (!sim) {
        fprintf(stderr, "bench: %s\n", err);
        return NULL;
    }
    if (aggregated) aggregate(sim, 5);
    return sim;
}

/* Steps sim one warm-up step, then `steps` more, and prints the median
 * wall time a step, the phases' means and the machine's marks on one line
 * that starts with n, state and threads. */
static int measure(struct taxis_sim *sim, const char *state, int threads, int steps)
{
    char err[2048];
    const struct taxis_scene s = *sim->scene;
    const int detect = sim->model.detection;
    double *t = malloc((size_t)steps * sizeof *t);
    double phases[TAXIS_PHASE_COUNT] = { 0 };
    struct machine_mark mark = { -1, 0, 0, 0.0 };
    for (int k = -1; k < steps; k++) {
        if (k == 0) {
            memcpy(phases, sim->phase_seconds, sizeof phases);
            mark = machine_mark();
        }
        double t0 = omp_get_wtime();
        if (taxis_sim_step(sim, err, sizeof err)) {
            fprintf(stderr, "bench: %s\n", err);
            free(t);
            return 1;
        }
        if (k >= 0) t[k] = omp_get_wtime() - t0;
    }
    const double cpu = (cpu_seconds() - mark.cpu) / steps;
    qsort(t, (size_t)steps, sizeof *t, cmp_double);
    const long n = (long)sim->n;
    double umax = sim->stats.max_density, umean = 1.0 / (4 * s.model.half_width * s.model.half_width);
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    printf("%8ld %-10s %d %-3s %9.3f ms/step  (", n, state, threads, detect ? "on" : "off",
           1e3 * t[steps / 2]);
    for (int p = 0; p < TAXIS_PHASE_COUNT; p++) {
        if (p == 1 && !detect) continue;
        printf("%s %.2f%s", taxis_sim_phase_name(p), 1e3 * (sim->phase_seconds[p] - phases[p]) / steps,
               p + 1 < TAXIS_PHASE_COUNT ? " " : "");
    }
    printf(")  cpu %.3f ms/step  max u/mean %.0f  peak %.0f B/agent", 1e3 * cpu, umax / umean,
           ru.ru_maxrss * 1024.0 / n);
    print_machine(&mark);
    printf("\n");
    fflush(stdout);
    free(t);
    return 0;
}

static int one(long n, int aggregated, int threads, int detect, int steps)
{
    omp_set_num_threads(threads);
    struct taxis_sim *sim = bench_sim(n, aggregated, detect);
    if (!sim) return 1;
    const int rc = measure(sim, aggregated ? "aggregated" : "uniform", threads, steps);
    taxis_sim_free(sim);
    return rc;
}

/* A real run's state: the checkpoint of run folder dir (bench/states.sh
 * makes them), with the scene it was run with (dir/scene.resolved.yaml),
 * so every phase runs as in that run from its last saved step on. */
static int from_checkpoint(const char *dir, int threads, int steps)
{
    char err[2048], path[4096];
    omp_set_num_threads(threads);
    struct taxis_scene s;
    snprintf(path, sizeof path, "%s/scene.resolved.yaml", dir);
    if (taxis_scene_load(&s, path, NULL, 0, err, sizeof err) != 0) {
        fprintf(stderr, "bench: %s\n", err);
        return 1;
    }
    snprintf(path, sizeof path, "%s/checkpoint", dir);
    struct taxis_sim *sim = taxis_checkpoint_load(path, &s, err, sizeof err);
    if (!sim) {
        fprintf(stderr, "bench: %s\n", err);
        return 1;
    }
    const char *name = strrchr(dir, '/');
    const int rc = measure(sim, name && name[1] ? name + 1 : dir, threads, steps);
    taxis_sim_free(sim);
    return rc;
}

/* Detection's cost, measured so that the machine's drift cancels: two
 * simulations of the same state, one without detection and one with it,
 * stepped alternately; the ratio of each pair of steps, and its median. */
static int pair(long n, int aggregated, int threads, int steps)
{
    char err[2048];
    omp_set_num_threads(threads);
    struct taxis_sim *off = bench_sim(n, aggregated, 0), *on = bench_sim(n, aggregated, 1);
    if (!off || !on) return 1;
    double *t0 = malloc(3 * (size_t)steps * sizeof *t0), *t1 = t0 + steps, *q = t1 + steps;
    double det = 0.0, z0 = 0.0, z1 = 0.0;
    struct machine_mark mark = { -1, 0, 0, 0.0 };
    for (int k = -1; k < steps; k++) {
        if (k == 0) mark = machine_mark();
        double d0 = on->phase_seconds[1], za = off->phase_seconds[0], zb = on->phase_seconds[0];
        double a = omp_get_wtime();
        int rc = taxis_sim_step(off, err, sizeof err);
        double b = omp_get_wtime();
        rc = rc || taxis_sim_step(on, err, sizeof err);
        double c = omp_get_wtime();
        if (rc) {
            fprintf(stderr, "bench: %s\n", err);
            return 1;
        }
        if (k < 0) continue;
        t0[k] = b - a;
        t1[k] = c - b;
        q[k] = t1[k] / t0[k];
        det += on->phase_seconds[1] - d0;
        z0 += off->phase_seconds[0] - za;
        z1 += on->phase_seconds[0] - zb;
    }
    qsort(t0, (size_t)steps, sizeof *t0, cmp_double);
    qsort(t1, (size_t)steps, sizeof *t1, cmp_double);
    qsort(q, (size_t)steps, sizeof *q, cmp_double);
    printf("%8ld %-10s %d  off %8.3f  on %8.3f ms/step  on/off: median %.3f (range %.3f-%.3f)  "
           "zones %.2f / %.2f ms, detect phase %.2f ms  links %zu",
           n, aggregated ? "aggregated" : "uniform", threads, 1e3 * t0[steps / 2], 1e3 * t1[steps / 2],
           q[steps / 2], q[0], q[steps - 1], 1e3 * z0 / steps, 1e3 * z1 / steps, 1e3 * det / steps,
           on->detect ? taxis_detect_link_count(on->detect) : (size_t)0);
    print_machine(&mark);
    printf("\n");
    fflush(stdout);
    free(t0);
    taxis_sim_free(off);
    taxis_sim_free(on);
    return 0;
}

/* Detection's cost under two readings (docs/MODEL.md 6): scene `path` run
 * twice, once with detection.similarity = global and pairs = all, once as
 * the file says, steps alternated. Detection does not move the agents, so
 * both runs see the same states; the detection phase of each step (the
 * density groups off: output.groups_every = 0, no dumps), and the median
 * of the steps' ratios, over the steps after learn_after. */
static int reading(const char *path, int threads, int steps)
{
    char err[2048];
    omp_set_num_threads(threads);
    struct taxis_scene s, p;
    if (taxis_scene_load(&s, path, NULL, 0, err, sizeof err) != 0) {
        fprintf(stderr, "bench: %s\n", err);
        return 1;
    }
    s.render = s.video = 0;
    s.model.groups_every = s.dump_every = 0;
    p = s;
    p.model.similarity = TAXIS_SIMILARITY_GLOBAL;
    p.model.pairs = TAXIS_PAIRS_ALL;
    struct taxis_sim *a = taxis_sim_create(&p, err, sizeof err), *b = taxis_sim_create(&s, err, sizeof err);
    if (!a || !b) return 1;
    const long skip = s.model.learn_after + 1;
    double *ta = malloc(3 * (size_t)steps * sizeof *ta), *tb = ta + steps, *q = tb + steps;
    for (long k = -skip; k < steps; k++) {
        const double da = a->phase_seconds[TAXIS_PHASE_DETECT], db = b->phase_seconds[TAXIS_PHASE_DETECT];
        if (taxis_sim_step(a, err, sizeof err) || taxis_sim_step(b, err, sizeof err)) {
            fprintf(stderr, "bench: %s\n", err);
            return 1;
        }
        if (k < 0) continue;
        ta[k] = a->phase_seconds[TAXIS_PHASE_DETECT] - da;
        tb[k] = b->phase_seconds[TAXIS_PHASE_DETECT] - db;
        q[k] = tb[k] / ta[k];
    }
    qsort(ta, (size_t)steps, sizeof *ta, cmp_double);
    qsort(tb, (size_t)steps, sizeof *tb, cmp_double);
    qsort(q, (size_t)steps, sizeof *q, cmp_double);
    printf("%s %d  detect phase: paper %.3f  scene's %.3f ms/step  scene's/paper: median %.3f "
           "(quartiles %.3f-%.3f)  links %zu / %zu\n",
           path, threads, 1e3 * ta[steps / 2], 1e3 * tb[steps / 2], q[steps / 2], q[steps / 4],
           q[3 * steps / 4], taxis_detect_link_count(a->detect), taxis_detect_link_count(b->detect));
    free(ta);
    taxis_sim_free(a);
    taxis_sim_free(b);
    return 0;
}

/* The paper's Fig. 3 run: 2500 agents, 1000 steps (or `steps` > 0), no
 * rendering. */
static int paper(int threads, long steps)
{
    char err[2048];
    omp_set_num_threads(threads);
    struct taxis_scene s;
    taxis_scene_defaults(&s);
    s.render = 0;
    s.video = 0;
    s.model.cfl_action = TAXIS_CFL_WARN;
    if (steps > 0) s.model.steps = steps;
    struct taxis_sim *sim = taxis_sim_create(&s, err, sizeof err);
    const struct machine_mark mark = machine_mark();
    const double t0 = omp_get_wtime();
    for (long k = 0; k < s.model.steps; k++)
        if (taxis_sim_step(sim, err, sizeof err)) {
            fprintf(stderr, "bench: %s\n", err);
            return 1;
        }
    double el = omp_get_wtime() - t0;
    printf("paper run: 2500 agents, %ld steps, %d thread(s): %.3f s (%.3f ms/step;", s.model.steps, threads,
           el, el / (double)s.model.steps * 1e3);
    for (int p = 0; p < TAXIS_PHASE_COUNT; p++)
        if (p != 1)
            printf(" %s %.2f", taxis_sim_phase_name(p), 1e3 * sim->phase_seconds[p] / (double)s.model.steps);
    printf(")  cpu %.3f s", cpu_seconds() - mark.cpu);
    print_machine(&mark);
    printf("\n");
    taxis_sim_free(sim);
    return 0;
}

static void run_child(char **argv0, const char *const *args)
{
    fflush(stdout);
    pid_t pid = fork();
    if (pid == 0) {
        char *av[8] = { argv0[0] };
        int k = 1;
        for (; args[k - 1]; k++) av[k] = (char *)args[k - 1];
        av[k] = NULL;
        execv(argv0[0], av);
        _exit(127);
    }
    int st;
    waitpid(pid, &st, 0);
}

int main(int argc, char **argv)
{
    /* a thread count measured is the one asked for: no step falls back to
     * one thread (src/model/team.h) unless TAXIS_ADAPT says otherwise */
    setenv("TAXIS_ADAPT", "off", 0);
    taxis_wait_policy(argv, 1);
    if (argc >= 4 && !strcmp(argv[1], "reading"))
        return reading(argv[2], atoi(argv[3]), argc > 4 ? atoi(argv[4]) : 100);
    if (argc >= 4 && !strcmp(argv[1], "checkpoint"))
        return from_checkpoint(argv[2], atoi(argv[3]), argc > 4 ? atoi(argv[4]) : 10);
    if (argc >= 5) {
        if (!strcmp(argv[1], "pair"))
            return pair(atol(argv[2]), !strcmp(argv[3], "aggregated"), atoi(argv[4]),
                        argc > 5 ? atoi(argv[5]) : 10);
        int steps = argc > 5 ? atoi(argv[5]) : 10;
        return one(atol(argv[1]), !strcmp(argv[2], "aggregated"), atoi(argv[3]), atoi(argv[4]), steps);
    }
    if ((argc == 3 || argc == 4) && !strcmp(argv[1], "paper"))
        return paper(atoi(argv[2]), argc == 4 ? atol(argv[3]) : 0);
    printf("taxis core benchmark: median wall ms per step (phases: mean ms), %d cores\n",
           (int)sysconf(_SC_NPROCESSORS_ONLN));
    const char *sizes[] = { "1000", "10000", "100000", "1000000" };
    const char *steps[] = { "200", "50", "10", "4" };
    for (int z = 0; z < 4; z++)
        for (int agg = 0; agg <= 1; agg++)
            for (int t = 1; t <= 2; t++) {
                const char *args[] = { sizes[z],           agg ? "aggregated" : "uniform",
                                       t == 1 ? "1" : "2", "0",
                                       steps[z],           NULL };
                run_child(argv, args);
            }
    printf("detection (aggregated, 2 threads): peak memory\n");
    for (int z = 1; z < 4; z++)
        for (int d = 0; d <= 1; d++) {
            const char *args[] = { sizes[z], "aggregated", "2", d ? "1" : "0", steps[z], NULL };
            run_child(argv, args);
        }
    printf("detection (aggregated, 2 threads): steps without and with it, alternated\n");
    const char *psteps[] = { "", "100", "20", "6" };
    for (int z = 1; z < 4; z++) {
        const char *args[] = { "pair", sizes[z], "aggregated", "2", psteps[z], NULL };
        run_child(argv, args);
    }
    for (int t = 1; t <= 2; t++) {
        const char *args[] = { "paper", t == 1 ? "1" : "2", NULL };
        run_child(argv, args);
    }
    return 0;
}
