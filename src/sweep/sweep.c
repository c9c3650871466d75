/* sweep: `taxis sweep`. Each run is the taxis binary itself, `taxis run
 * SCENE --out DIR/runs/RUN --set ...`, in a child process: a run is then
 * bit for bit what `taxis run` gives with the same keys, a failing or
 * crashing run cannot take the sweep down, and each child gets its own
 * OpenMP team sized so that jobs x threads never exceeds the cores. On
 * this machine the runs go --jobs at a time; under mpirun every rank runs
 * its share (sweep_mpi.c); with --task one run (a Slurm array task), with
 * --collect none. */
#define _GNU_SOURCE /* nftw, prctl */
#include "sweep.h"

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <limits.h>
#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "model/safefile.h"
#include "model/team.h"
#include "coreslots.h"
#include "run/drawcheck.h"
#include "run/progress.h"
#include "run/rundir.h"
#include "sweep_mpi.h"
#include "sweeptable.h"
#include "io/checkpoint_internal.h"
#include "io/output.h"
#include "io/runfiles.h"

static volatile sig_atomic_t interrupted = 0;
static int this_rank = 0; /* recorded in each run's status */

static void on_signal(int sig) { interrupted = sig; }

static void catch_signals(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal; /* no SA_RESTART: a signal ends the sleep at once */
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}

/* The cores this process may use (its affinity mask: taskset, a Slurm or
 * MPI binding; bounded by a cgroup CPU quota). */
static int cores_here(void) { return taxis_cpus_usable(); }

/* The sweep file's name less its folder, leading dots and extensions
 * (".grid.yaml": "grid"): the default folder out/STEM and the Slurm job's
 * name. A name of dots alone is "sweep", never "" (out/ itself). */
#define TAXIS_STEM_MAX 256
static void sweep_stem(const char *file, char *stem, size_t len)
{
    const char *b = strrchr(file, '/');
    b = b ? b + 1 : file;
    b += strspn(b, ".");
    const int n = (int)strcspn(b, ".");
    if (n == 0) snprintf(stem, len, "sweep");
    else snprintf(stem, len, "%.*s", n < 200 ? n : 200, b);
}

/* ---- the sweep's state on the process that keeps the table ------------ */

struct sweep {
    const struct taxis_sweep *sw;
    const struct taxis_sweep_args *a;
    char dir[TAXIS_PATH_MAX];
    struct taxis_sweep_row *rows; /* the table: one row a run (rank 0 only) */
    long cursor;                  /* the next run index to hand out */
    long todo, started, finished; /* of this invocation */
    long ok, failed, stopped, resumed;
    long continued; /* runs gone on from a checkpoint */
    double t0, table_due, table_cost;
    int dirty; /* rows changed since the table was written */
    int tty;
    char progress[160];
};

static int is_complete(const struct taxis_sweep_row *row)
{
    return row->status == TAXIS_RUN_OK || row->status == TAXIS_RUN_FAILED;
}

/* The next run that is not complete, -1 when none is left or the sweep is
 * stopping. */
static long next_run(void *ctx)
{
    struct sweep *S = ctx;
    if (interrupted) return -1;
    while (S->cursor < S->sw->nruns && is_complete(&S->rows[S->cursor])) S->cursor++;
    if (S->cursor >= S->sw->nruns) return -1;
    S->started++;
    return S->cursor++;
}

static void write_table(struct sweep *S)
{
    char path[TAXIS_PATH_MAX + 32], err[2048];
    double t = taxis_now();
    snprintf(path, sizeof path, "%s/results.csv", S->dir);
    if (taxis_sweep_table_write(S->sw, S->rows, path, err, sizeof err))
        fprintf(stderr, "taxis sweep: %s\n", err);
    /* the table is rewritten at most once a second, and rarely enough that
     * writing it stays a few percent of the time (a long table) */
    S->table_cost = taxis_now() - t;
    S->table_due = taxis_now() + fmax(1.0, 30.0 * S->table_cost);
    S->dirty = 0;
}

static void show_progress(struct sweep *S, int final)
{
    if (S->a->quiet) return;
    long running = S->started - S->finished;
    double el = taxis_now() - S->t0;
    char eta[32] = "";
    if (S->finished > 0 && !final)
        snprintf(eta, sizeof eta, ", ETA %.0fs", el / S->finished * (S->todo - S->finished));
    char line[160];
    char stopped[32] = "";
    if (S->stopped) snprintf(stopped, sizeof stopped, ", %ld interrupted", S->stopped);
    snprintf(line, sizeof line, "sweep: %ld/%ld runs done (%ld ok, %ld failed%s), %ld running%s",
             S->ok + S->failed, S->sw->nruns, S->ok, S->failed, stopped, running, eta);
    if (final) {
        if (S->tty) fprintf(stderr, "\r%-*s\r", (int)strlen(S->progress), "");
        char before[96] = "";
        if (S->resumed && S->continued)
            snprintf(before, sizeof before, " (%ld of them done before, %ld resumed from a checkpoint)",
                     S->resumed, S->continued);
        else if (S->resumed) snprintf(before, sizeof before, " (%ld of them done before)", S->resumed);
        else if (S->continued)
            snprintf(before, sizeof before, " (%ld resumed from a checkpoint)", S->continued);
        fprintf(stderr, "taxis %s in %.1f s%s\n", line, el, before);
    } else if (S->tty && strcmp(line, S->progress)) {
        fprintf(stderr, "\r%s   ", line);
        fflush(stderr);
    }
    snprintf(S->progress, sizeof S->progress, "%s", line);
}

/* A run has ended (here or on another rank): into the table. */
static void take_row(struct sweep *S, long r, const struct taxis_sweep_row *row)
{
    if (r < 0 || r >= S->sw->nruns) return;
    S->rows[r] = *row;
    S->finished++;
    if (row->status == TAXIS_RUN_OK) S->ok++;
    else if (row->status == TAXIS_RUN_FAILED) S->failed++;
    else S->stopped++;
    if (row->status == TAXIS_RUN_FAILED && !S->a->quiet) {
        char name[32];
        taxis_sweep_run_name(S->sw, r, name, sizeof name);
        fprintf(stderr, "%staxis sweep: run %s failed: %s\n", S->tty ? "\r" : "", name, row->message);
    }
    S->dirty = 1;
}

/* The table, once it is due and something changed. */
static void update_table(struct sweep *S)
{
    if (S->dirty && taxis_now() >= S->table_due) write_table(S);
}

static void take_text(void *ctx, long r, const char *text)
{
    struct taxis_sweep_row row;
    char err[512];
    if (taxis_sweep_row_parse(&row, text, strlen(text), err, sizeof err) == 0) take_row(ctx, r, &row);
}

/* ---- one run: a child process ------------------------------------------- */

static int remove_entry(const char *path, const struct stat *st, int flag, struct FTW *ftw)
{
    (void)st;
    (void)flag;
    (void)ftw;
    return remove(path);
}

/* Remove what an unfinished run left, so that the new run starts clean. */
static void remove_tree(const char *path)
{
    struct stat st;
    if (lstat(path, &st) == 0) nftw(path, remove_entry, 16, FTW_DEPTH | FTW_PHYS);
}

struct child {
    pid_t pid;
    long run;
    double start;
    int *slots;   /* its threads' core slots (coreslots.h) */
    int resuming; /* `taxis run --resume`: its exit 2 is a refused checkpoint */
    int lock;     /* the run's lock (lock_run) */
};

/* Run r's lock, DIR/status/RUN.lock, held by the process that starts and
 * ends the run (a sweep, a rank, a --task), so that two of them never run
 * one run at once in one folder; and the run folder's own lock tried, so
 * that a `taxis run --resume` of it by hand is not cleared away. The fd,
 * or -1 with err (who holds it). */
static int lock_run(const struct taxis_sweep *sw, const char *dir, long r, char *err, size_t errlen)
{
    char name[32], path[TAXIS_PATH_MAX + 64], what[TAXIS_PATH_MAX + 64];
    taxis_sweep_run_name(sw, r, name, sizeof name);
    snprintf(path, sizeof path, "%s/status/%s.lock", dir, name);
    snprintf(what, sizeof what, "run %s of %s", name, dir);
    int fd = taxis_lock_take(path, what, err, errlen);
    if (fd < 0) return -1;
    snprintf(path, sizeof path, "%s/runs/%s", dir, name);
    struct stat st;
    if (stat(path, &st) == 0) {
        int run = taxis_rundir_lock(path, err, errlen);
        if (run < 0) {
            close(fd);
            return -1;
        }
        close(run); /* the run it starts takes it */
    }
    return fd;
}

/* The step of the checkpoint that run r's folder holds, if the run can go
 * on from it (`taxis run --resume`): the checkpoint's header reads and the
 * folder's resolved scene is the one this sweep gives run r. The resumed
 * run checks the rest (the build, the whole file, the data files and the
 * movie it counts on) and refuses with exit 2, changing nothing, where
 * they do not fit: the run then starts afresh. -1: start afresh. */
static long resume_step(const struct taxis_sweep *sw, const char *rundir, long r)
{
    char path[TAXIS_PATH_MAX + 96], err[2048];
    taxis_runfile_path(path, sizeof path, rundir, TAXIS_RUNFILE_CHECKPOINT, 0);
    if (access(path, R_OK) != 0) return -1;
    long step = taxis_checkpoint_step(path, err, sizeof err);
    if (step < 0) return -1;
    taxis_runfile_path(path, sizeof path, rundir, TAXIS_RUNFILE_SCENE, 0);
    struct taxis_scene s;
    if (taxis_scene_load(&s, path, NULL, 0, err, sizeof err) != 0) return -1;
    return taxis_sweep_scene_hash(&s) == taxis_sweep_run_hash(sw, r) ? step : -1;
}

/* Start `taxis run` for run r with threads threads; its output goes to
 * DIR/status/RUN.log. An unfinished run goes on from its checkpoint
 * (resume_step; *resuming set) unless `fresh`: then, and when it has
 * none, it starts afresh in an emptied folder. */
static pid_t run_start(const struct taxis_sweep *sw, const char *dir, const char *exe, long r, int threads,
                       int fresh, int *resuming, char *err, size_t errlen)
{
    char name[32], rundir[TAXIS_PATH_MAX + 64], log[TAXIS_PATH_MAX + 64], th[16];
    char buf[(TAXIS_SWEEP_MAX_KEYS + 1) * (TAXIS_SWEEP_VALUE_MAX + 80)];
    const char *sets[2 * TAXIS_SWEEP_MAX_SETS + TAXIS_SWEEP_MAX_KEYS + 2];
    taxis_sweep_run_name(sw, r, name, sizeof name);
    snprintf(rundir, sizeof rundir, "%s/runs/%s", dir, name);
    snprintf(log, sizeof log, "%s/status/%s.log", dir, name);
    snprintf(th, sizeof th, "%d", threads);
    const long from = fresh ? -1 : resume_step(sw, rundir, r);
    int n = taxis_sweep_run_sets(sw, r, sets, (int)(sizeof sets / sizeof *sets), buf, sizeof buf);
    const char **argv = n < 0 ? NULL : malloc((size_t)(2 * n + 10) * sizeof *argv);
    if (!argv) {
        snprintf(err, errlen, "run %s: out of memory", name);
        return -1;
    }
    int k = 0;
    argv[k++] = exe;
    argv[k++] = "run";
    if (from >= 0) {
        argv[k++] = "--resume";
        argv[k++] = rundir;
    } else {
        argv[k++] = sw->scene;
        argv[k++] = "--out";
        argv[k++] = rundir;
        for (int j = 0; j < n; j++) {
            argv[k++] = "--set";
            argv[k++] = sets[j];
        }
    }
    argv[k++] = "--threads";
    argv[k++] = th;
    argv[k++] = "--quiet";
    argv[k] = NULL;
    if (from < 0) remove_tree(rundir);
    *resuming = from >= 0;
    char sdir[TAXIS_PATH_MAX + 16];
    snprintf(sdir, sizeof sdir, "%s/status/%s.yaml", dir, name);
    unlink(sdir); /* no status: the run is not over */
    /* SIGINT and SIGTERM blocked from before the fork until the run has
     * its own handlers (the command unblocks them then): one that
     * comes meanwhile -- the sweep's forward, the terminal's -- waits,
     * pending through exec, instead of reaching the sweep's handler in
     * the child, where it would be lost, or killing a run half-started */
    sigset_t stop, was;
    sigemptyset(&stop);
    sigaddset(&stop, SIGINT);
    sigaddset(&stop, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &stop, &was);
    pid_t parent = getpid(), pid = fork();
    if (pid == 0) {
        signal(SIGINT, SIG_DFL); /* not the sweep's handler, should exec fail */
        signal(SIGTERM, SIG_DFL);
        /* the run ends with this process, even if it is killed outright */
        prctl(PR_SET_PDEATHSIG, SIGTERM);
        if (getppid() != parent) _exit(130);
        /* after a refused resume the log goes on: it holds the refusal */
        int fd = open(log, O_WRONLY | O_CREAT | (fresh ? O_APPEND : O_TRUNC), 0644);
        int nul = open("/dev/null", O_RDONLY);
        if (fd >= 0) {
            dup2(fd, 1);
            dup2(fd, 2);
            close(fd);
        }
        if (nul >= 0) {
            dup2(nul, 0);
            close(nul);
        }
        if (from >= 0)
            dprintf(2, "taxis sweep: run %s resumed from its checkpoint at step %ld\n", name, from);
        else if (fresh) dprintf(2, "taxis sweep: run %s started afresh (its checkpoint was refused)\n", name);
        execv(exe, (char *const *)argv);
        fprintf(stderr, "taxis: cannot start %s: %s\n", exe, strerror(errno));
        _exit(1);
    }
    const int e = errno;
    pthread_sigmask(SIG_SETMASK, &was, NULL); /* a signal held meanwhile is handled now */
    free(argv);
    if (pid < 0) snprintf(err, errlen, "run %s: cannot start a process: %s", name, strerror(e));
    return pid;
}

/* A resumed run that exited 2 had its checkpoint refused (another build,
 * a file short of what it counts): it is started again, afresh. */
static int resume_refused(const struct child *c, int ws)
{
    return c->resuming && WIFEXITED(ws) && WEXITSTATUS(ws) == 2;
}

/* The last "taxis: ..." line of the run's log: what went wrong. */
static void log_message(const char *path, char *msg, size_t len)
{
    FILE *f = taxis_fopen_regular(path);
    char line[1024];
    while (f && fgets(line, sizeof line, f)) {
        line[strcspn(line, "\r\n")] = 0;
        if (!strncmp(line, "taxis: ", 7)) {
            size_t n = strlen(line + 7);
            if (n >= len) n = len - 1; /* the message is cut to the table's width */
            memcpy(msg, line + 7, n);
            msg[n] = 0;
        }
    }
    if (f) fclose(f);
}

/* Run r has ended with wait status ws: its row, written to its status file. */
static void run_end(const struct taxis_sweep *sw, const char *dir, long r, int ws, double wall,
                    struct taxis_sweep_row *row)
{
    char name[32], path[TAXIS_PATH_MAX + 64], err[2048];
    taxis_sweep_run_name(sw, r, name, sizeof name);
    taxis_sweep_row_clear(row);
    row->hash = taxis_sweep_run_hash(sw, r);
    row->wall_seconds = wall;
    row->rank = this_rank;
    int code = WIFEXITED(ws) ? WEXITSTATUS(ws) : -1, sig = WIFSIGNALED(ws) ? WTERMSIG(ws) : 0;
    if (code == 0) row->status = TAXIS_RUN_OK;
    else if (code == 130 || sig == SIGINT || sig == SIGTERM) row->status = TAXIS_RUN_INTERRUPTED;
    else row->status = TAXIS_RUN_FAILED;
    if (row->status == TAXIS_RUN_INTERRUPTED) {
        snprintf(row->message, sizeof row->message, "interrupted by %s",
                 sig == SIGTERM ? "SIGTERM" : "SIGINT");
    } else if (row->status != TAXIS_RUN_OK) {
        snprintf(path, sizeof path, "%s/status/%s.log", dir, name);
        if (sig) snprintf(row->message, sizeof row->message, "killed by signal %d", sig);
        else snprintf(row->message, sizeof row->message, "exit status %d", code);
        log_message(path, row->message, sizeof row->message);
    }
    snprintf(path, sizeof path, "%s/runs/%s", dir, name);
    taxis_sweep_row_summarize(row, path);
    if (taxis_sweep_status_write(dir, name, row, err, sizeof err)) fprintf(stderr, "taxis sweep: %s\n", err);
}

/* ---- the loop: children, messages, progress ---------------------------------- */

static void sleep_a_little(void)
{
    struct timespec ts = { 0, 10 * 1000 * 1000 };
    nanosleep(&ts, NULL);
}

/* Run the sweep's runs, jobs at a time, until none is left (or a signal).
 * S is the table's keeper (NULL on an MPI worker, whose runs come from
 * and go to rank 0). mpi: rank 0 of several. A run starts only once its
 * threads' core slots are free (cores; NULL: no slots). Returns 0, or 1
 * when a run could not even be started. */
static int run_loop(struct sweep *S, const struct taxis_sweep *sw, const char *dir,
                    const struct taxis_sweep_args *a, int jobs, int threads, int mpi,
                    const struct taxis_coreslots *cores)
{
    struct child *kids = calloc((size_t)jobs, sizeof *kids);
    if (!kids) return 1;
    int nkids = 0, exhausted = 0, forwarded = 0, rc = 0;
    long busy = 0; /* runs another process holds */
    char err[TAXIS_MSG_MAX];
    for (;;) {
        if (interrupted && !forwarded) {
            for (int i = 0; i < nkids; i++) kill(kids[i].pid, SIGINT);
            forwarded = 1;
        }
        while (!interrupted && !exhausted && nkids < jobs) {
            int *slots = malloc((size_t)threads * sizeof *slots);
            if (!slots) {
                rc = 1;
                exhausted = 1;
                break;
            }
            if (cores && !taxis_coreslots_take(cores, threads, slots)) {
                free(slots); /* another sweep has the cores: try again shortly */
                break;
            }
            long r = S ? next_run(S) : taxis_mpi_request();
            int resuming = 0, lock = r < 0 ? -1 : lock_run(sw, dir, r, err, sizeof err);
            if (r >= 0 && lock < 0) {
                /* another process runs it: this sweep leaves it to that one */
                fprintf(stderr, "taxis sweep: %s\n", err);
                taxis_coreslots_give(threads, slots);
                free(slots);
                busy++;
                if (S) S->started--;
                continue;
            }
            pid_t pid = r < 0 ? -1 : run_start(sw, dir, a->exe, r, threads, 0, &resuming, err, sizeof err);
            if (pid < 0) {
                if (lock >= 0) close(lock);
                taxis_coreslots_give(threads, slots);
                free(slots);
                if (r >= 0) {
                    fprintf(stderr, "taxis sweep: %s\n", err);
                    rc = 1;
                }
                exhausted = 1;
                break;
            }
            kids[nkids++] = (struct child){ pid, r, taxis_now(), slots, resuming, lock };
            if (S) S->continued += resuming;
        }
        for (int i = 0; i < nkids; i++) {
            int ws;
            if (waitpid(kids[i].pid, &ws, WNOHANG) != kids[i].pid) continue;
            if (resume_refused(&kids[i], ws)) {
                if (S) S->continued--;
                int resuming;
                pid_t pid = interrupted ? -1
                                        : run_start(sw, dir, a->exe, kids[i].run, threads, 1, &resuming, err,
                                                    sizeof err);
                if (pid > 0) { /* on the same core slots, under the same lock */
                    kids[i] = (struct child){ pid, kids[i].run, taxis_now(), kids[i].slots, 0, kids[i].lock };
                    continue;
                }
                if (!interrupted) {
                    fprintf(stderr, "taxis sweep: %s\n", err);
                    rc = 1;
                }
                ws = W_EXITCODE(interrupted ? 130 : 1, 0);
            }
            struct taxis_sweep_row row;
            taxis_coreslots_give(threads, kids[i].slots);
            free(kids[i].slots);
            run_end(sw, dir, kids[i].run, ws, taxis_now() - kids[i].start, &row);
            close(kids[i].lock); /* after its status is written */
            if (S) {
                take_row(S, kids[i].run, &row);
            } else {
                char name[32], text[4096];
                taxis_sweep_run_name(sw, kids[i].run, name, sizeof name);
                taxis_sweep_row_format(&row, name, text, sizeof text);
                taxis_mpi_report(kids[i].run, text);
            }
            kids[i--] = kids[--nkids];
        }
        if (mpi) taxis_mpi_serve(next_run, take_text, S);
        if (S) {
            update_table(S);
            show_progress(S, 0);
        }
        if (nkids == 0 && (exhausted || interrupted)) break;
        sleep_a_little();
    }
    free(kids);
    if (busy && !rc) {
        fprintf(stderr,
                "taxis sweep: %ld run%s left to the process%s running %s: run the sweep again once %s done\n",
                busy, busy > 1 ? "s" : "", busy > 1 ? "es" : "", busy > 1 ? "them" : "it",
                busy > 1 ? "they are" : "it is");
        rc = 2;
    }
    return rc;
}

/* ---- the sweep's folder --------------------------------------------------------- */

static int prepare_dir(const struct taxis_sweep *sw, const char *dir, char *err, size_t errlen)
{
    char path[TAXIS_PATH_MAX + 64];
    snprintf(path, sizeof path, "%s/runs", dir);
    if (taxis_mkdirs(path, err, errlen)) return -1;
    snprintf(path, sizeof path, "%s/status", dir);
    if (taxis_mkdirs(path, err, errlen)) return -1;
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    if (!f) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    int bad = taxis_sweep_write(sw, f);
    if (fclose(f) != 0 || bad || !text) {
        free(text);
        snprintf(err, errlen, "%s/sweep.resolved.yaml: out of memory", dir);
        return -1;
    }
    snprintf(path, sizeof path, "%s/sweep.resolved.yaml", dir);
    int rc = taxis_write_atomic(path, text, len, err, errlen);
    free(text);
    return rc;
}

/* Read every run's status: the rows of the runs already done. A status
 * made with other keys (the sweep file or --set changed since) is refused:
 * its folder would be reused for another run. Returns 0, or 2 with err. */
static int scan_runs(const struct taxis_sweep *sw, const char *dir, struct taxis_sweep_row *rows,
                     int keep_interrupted, long *complete, char *err, size_t errlen)
{
    char name[32], e[2048];
    *complete = 0;
    for (long r = 0; r < sw->nruns; r++) {
        taxis_sweep_row_clear(&rows[r]);
        taxis_sweep_run_name(sw, r, name, sizeof name);
        int got = taxis_sweep_status_read(dir, name, &rows[r], e, sizeof e);
        if (got < 0) {
            snprintf(err, errlen, "%s", e);
            return 2;
        }
        if (got == 0) continue;
        if (rows[r].hash != taxis_sweep_run_hash(sw, r)) {
            snprintf(err, errlen,
                     "%s/runs/%s was run with other keys than this sweep gives it "
                     "(the sweep file, its scene, --set or the taxis version changed): give another --out, "
                     "or remove %s",
                     dir, name, dir);
            return 2;
        }
        if (is_complete(&rows[r])) (*complete)++;
        else if (!keep_interrupted) rows[r].status = TAXIS_RUN_PENDING; /* to run again */
    }
    return 0;
}

static int exit_status(const struct taxis_sweep *sw, const struct taxis_sweep_row *rows)
{
    int rc = 0;
    for (long r = 0; r < sw->nruns; r++) {
        if (rows[r].status == TAXIS_RUN_FAILED) rc = 1;
        if (rows[r].status == TAXIS_RUN_PENDING || rows[r].status == TAXIS_RUN_INTERRUPTED)
            return interrupted ? 130 : 1;
    }
    return rc;
}

/* results.csv, sweep.png and montage.png from the table. */
static void write_outputs(struct sweep *S)
{
    write_table(S);
    char err[TAXIS_MSG_MAX];
    if (taxis_sweep_figures(S->sw, S->rows, S->dir, S->a->metric, err, sizeof err))
        fprintf(stderr, "taxis sweep: figure: %s\n", err);
}

/* ---- the modes ------------------------------------------------------------------- */

static int sweep_init(struct sweep *S, const struct taxis_sweep *sw, const struct taxis_sweep_args *a,
                      const char *dir)
{
    memset(S, 0, sizeof *S);
    S->sw = sw;
    S->a = a;
    snprintf(S->dir, sizeof S->dir, "%s", dir);
    S->rows = calloc((size_t)sw->nruns, sizeof *S->rows);
    S->t0 = taxis_now();
    S->tty = isatty(STDERR_FILENO);
    return S->rows ? 0 : -1;
}

/* --collect: the table and the figures from the status files there. */
static int do_collect(const struct taxis_sweep *sw, const struct taxis_sweep_args *a, const char *dir)
{
    struct sweep S;
    char err[TAXIS_MSG_MAX];
    if (sweep_init(&S, sw, a, dir)) return 1;
    int rc = scan_runs(sw, dir, S.rows, 1, &S.resumed, err, sizeof err);
    if (rc) {
        fprintf(stderr, "taxis sweep: %s\n", err);
        free(S.rows);
        return rc;
    }
    long n[4] = { 0 };
    for (long r = 0; r < sw->nruns; r++) n[S.rows[r].status]++;
    write_outputs(&S);
    if (!a->quiet)
        fprintf(stderr, "taxis sweep: collected %ld runs: %ld ok, %ld failed, %ld interrupted, %ld pending\n",
                sw->nruns, n[TAXIS_RUN_OK], n[TAXIS_RUN_FAILED], n[TAXIS_RUN_INTERRUPTED],
                n[TAXIS_RUN_PENDING]);
    rc = exit_status(sw, S.rows);
    free(S.rows);
    return rc;
}

/* --task I: run I alone in the foreground, with every core given to it. */
static int do_task(const struct taxis_sweep *sw, const struct taxis_sweep_args *a, const char *dir)
{
    char err[TAXIS_MSG_MAX], name[32];
    if (a->task >= sw->nruns) {
        fprintf(stderr, "taxis sweep: --task %ld: the sweep has runs 0 to %ld\n", a->task, sw->nruns - 1);
        return 2;
    }
    long r = a->task;
    taxis_sweep_run_name(sw, r, name, sizeof name);
    struct taxis_sweep_row row;
    int got = taxis_sweep_status_read(dir, name, &row, err, sizeof err);
    if (got < 0) {
        fprintf(stderr, "taxis sweep: %s\n", err);
        return 2;
    }
    if (got == 1 && row.hash != taxis_sweep_run_hash(sw, r)) {
        fprintf(stderr, "taxis sweep: %s/runs/%s was run with other keys than this sweep gives it\n", dir,
                name);
        return 2;
    }
    if (got == 1 && is_complete(&row)) {
        if (!a->quiet)
            fprintf(stderr, "taxis sweep: run %s already %s\n", name, taxis_run_status_name(row.status));
        return row.status == TAXIS_RUN_OK ? 0 : 1;
    }
    int lock = lock_run(sw, dir, r, err, sizeof err);
    if (lock < 0) {
        fprintf(stderr, "taxis sweep: %s\n", err);
        return 2;
    }
    const char *cpt = getenv("SLURM_CPUS_PER_TASK");
    int threads = cpt && atoi(cpt) > 0 ? atoi(cpt) : cores_here();
    if (a->jobs > 0) threads = a->jobs; /* --jobs N with --task: N threads */
    double t0 = taxis_now();
    int ws = 0;
    for (int fresh = 0; fresh < 2; fresh++) {
        struct child c = { 0 };
        c.pid = run_start(sw, dir, a->exe, r, threads, fresh, &c.resuming, err, sizeof err);
        if (c.pid < 0) {
            fprintf(stderr, "taxis sweep: %s\n", err);
            close(lock);
            return 1;
        }
        if (c.resuming && !a->quiet)
            fprintf(stderr, "taxis sweep: run %s resumes from its checkpoint\n", name);
        /* polled, as run_loop does: a signal handled between a check of
         * the flag and a blocking wait would be noticed only when the run
         * ended by itself */
        int forwarded = 0;
        pid_t got;
        while ((got = waitpid(c.pid, &ws, WNOHANG)) == 0 || (got < 0 && errno == EINTR)) {
            if (interrupted && !forwarded) {
                kill(c.pid, SIGINT);
                forwarded = 1;
            }
            sleep_a_little();
        }
        if (!resume_refused(&c, ws)) break;
        if (interrupted) {
            ws = W_EXITCODE(130, 0);
            break;
        }
    }
    run_end(sw, dir, r, ws, taxis_now() - t0, &row);
    close(lock);
    if (!a->quiet)
        fprintf(stderr, "taxis sweep: run %s %s%s%s (%.1f s)\n", name, taxis_run_status_name(row.status),
                row.message[0] ? ": " : "", row.message, row.wall_seconds);
    return row.status == TAXIS_RUN_OK ? 0 : row.status == TAXIS_RUN_FAILED ? 1 : 130;
}

/* The sweep on this machine, or on every rank under mpirun. */
static int do_sweep(const struct taxis_sweep *sw, const struct taxis_sweep_args *a, const char *dir, int rank,
                    int nranks, int local_ranks)
{
    struct sweep S;
    char err[TAXIS_MSG_MAX];
    int rc = 0;
    if (rank == 0) {
        if (sweep_init(&S, sw, a, dir)) rc = 1;
        else if ((rc = scan_runs(sw, dir, S.rows, 0, &S.resumed, err, sizeof err)))
            fprintf(stderr, "taxis sweep: %s\n", err);
    }
    if (nranks > 1) rc = taxis_mpi_share(rc);
    if (rc) {
        if (rank == 0) free(S.rows);
        return rc;
    }
    /* The cores of this rank: its binding, or its share of the host's. */
    int cores = cores_here();
    long online = sysconf(_SC_NPROCESSORS_ONLN);
    if (nranks > 1 && cores >= online && local_ranks > 1)
        cores = cores / local_ranks > 0 ? cores / local_ranks : 1;
    int jobs = a->jobs > 0 ? a->jobs : cores;
    if (rank == 0) {
        S.todo = sw->nruns - S.resumed;
        for (long r = 0; r < sw->nruns; r++) {
            S.ok += S.rows[r].status == TAXIS_RUN_OK;
            S.failed += S.rows[r].status == TAXIS_RUN_FAILED;
        }
        if (nranks == 1 && S.todo < jobs) jobs = S.todo > 0 ? (int)S.todo : 1;
    }
    int threads = cores / jobs > 0 ? cores / jobs : 1;
    /* The slots are the cores of the affinity mask, which ranks on one host
     * may share; a sweep asked for more runs at once than its cores
     * (--jobs above them) gets what it asked, without slots. */
    struct taxis_coreslots slots;
    taxis_coreslots_open(&slots, cores_here());
    const struct taxis_coreslots *use = jobs * threads <= cores ? &slots : NULL;
    if (rank == 0) {
        rc = run_loop(&S, sw, dir, a, jobs, threads, nranks > 1, use);
        /* the workers' last runs */
        while (nranks > 1 && taxis_mpi_serve(next_run, take_text, &S) < nranks - 1) {
            update_table(&S);
            show_progress(&S, 0);
            sleep_a_little();
        }
        write_outputs(&S);
        show_progress(&S, 1);
        int st = exit_status(sw, S.rows);
        rc = rc ? rc : st;
        free(S.rows);
    } else {
        rc = run_loop(NULL, sw, dir, a, jobs, threads, 0, use);
        taxis_mpi_finished();
    }
    return nranks > 1 ? taxis_mpi_share(rc) : rc;
}

/* A word for the shell, single-quoted. */
static void put_shell(FILE *f, const char *s)
{
    fputc('\'', f);
    for (; *s; s++) {
        if (*s == '\'') fputs("'\\''", f);
        else fputc(*s, f);
    }
    fputc('\'', f);
}

/* A path for one of sbatch's --output options, single-quoted, its '%'
 * doubled (Slurm's file name patterns begin with one). */
static void put_shell_output(FILE *f, const char *s)
{
    fputc('\'', f);
    for (; *s; s++) {
        if (*s == '\'') fputs("'\\''", f);
        else if (*s == '%') fputs("%%", f);
        else fputc(*s, f);
    }
    fputc('\'', f);
}

/* The command line of the sweep with one more option (--task ... or
 * --collect), absolute paths, for the script. */
static void put_command(FILE *f, const char *exe, const char *file, const char *dir,
                        const struct taxis_sweep_args *a)
{
    put_shell(f, exe);
    fputs(" sweep ", f);
    put_shell(f, file);
    fputs(" --out ", f);
    put_shell(f, dir);
    for (int j = 0; j < a->nsets; j++) {
        fputs(" --set ", f);
        put_shell(f, a->sets[j]);
    }
    if (a->metric) { /* the collect job's sweep.png plots what was asked */
        fputs(" --metric ", f);
        put_shell(f, a->metric);
    }
}

/* Slurm's bound on a job array's size (its indices are 0 to MaxArraySize
 * - 1): what `scontrol show config` says where Slurm's tools are here,
 * else Slurm's default. 0: job arrays are disabled. */
#define SLURM_DEFAULT_MAX_ARRAY 1001
#define SLURM_MAX_ARRAY_BOUND 4000001L

static long slurm_max_array(void)
{
    /* scontrol retries for a minute when SLURM_CONF names no file */
    const char *conf = getenv("SLURM_CONF");
    if (conf && *conf && access(conf, R_OK) != 0) return SLURM_DEFAULT_MAX_ARRAY;
    FILE *p = popen("scontrol show config 2>/dev/null", "r");
    long m = -1;
    char line[512];
    while (p && fgets(line, sizeof line, p))
        if (sscanf(line, " MaxArraySize = %ld", &m) == 1) break;
    if (p) pclose(p);
    return m >= 0 && m <= SLURM_MAX_ARRAY_BOUND ? m : SLURM_DEFAULT_MAX_ARRAY;
}

/* The text of a value that goes into the script (a path, a --set): any
 * control character -- a newline above all, which would end the line it
 * is quoted on -- is refused. 0, or -1 with err. */
static int script_text(const char *what, const char *s, char *err, size_t errlen)
{
    for (const char *c = s; *c; c++)
        if ((unsigned char)*c < 0x20 || *c == 0x7f) {
            snprintf(err, errlen, "%s holds a control character (byte %d at %ld): it cannot go into a script",
                     what, (unsigned char)*c, (long)(c - s));
            return -1;
        }
    return 0;
}

/* A path on an #SBATCH line: sbatch splits those lines at white space and
 * takes quotes and backslashes as its own, so a path holding one is
 * refused ('%' is escaped by put_sbatch_path). 0, or -1 with err. */
static int sbatch_path(const char *what, const char *s, char *err, size_t errlen)
{
    if (script_text(what, s, err, errlen)) return -1;
    const char *bad = strpbrk(s, " \t\"'\\");
    if (bad) {
        snprintf(err, errlen,
                 "%s '%.900s' holds '%c', which an #SBATCH line cannot carry: give an --out without it", what,
                 s, *bad);
        return -1;
    }
    return 0;
}

/* A path on an #SBATCH --output line, its '%' doubled (Slurm's file name
 * patterns begin with one). */
static void put_sbatch_path(FILE *f, const char *s)
{
    for (; *s; s++) {
        if (*s == '%') fputc('%', f);
        fputc(*s, f);
    }
}

/* ---- what the runs read once they draw ------------------------------------------ */

/* A pair of drawing files checked, so that each is checked once. */
struct drawn {
    char font[TAXIS_PATH_MAX], shader_dir[TAXIS_PATH_MAX];
    int backend, uses;
};
#define DRAWN_KEPT 32

static int is_drawing_key(const char *key)
{
    return !strcmp(key, "render.font") || !strcmp(key, "render.shader_dir");
}

/* Point p's scene from the base (the scene and the sets): its values
 * assigned as its runs' --set gives them (taxis_sweep_run_sets). */
static void point_scene(const struct taxis_sweep *sw, const struct taxis_scene *base, long p,
                        struct taxis_scene *s)
{
    char a[TAXIS_SWEEP_VALUE_MAX + 80], e[TAXIS_MSG_MAX];
    *s = *base;
    for (int k = 0; k < sw->nkeys; k++) {
        snprintf(a, sizeof a, "%s=%s", sw->key[k].name, sw->key[k].values[taxis_sweep_value_index(sw, p, k)]);
        taxis_scene_assign(s, a, e, sizeof e); /* each was checked when the sweep was read */
    }
}

/* What each run reads once it draws (run/drawcheck.h: render.font through
 * FreeType, render.shader_dir's shaders built by GL), checked for every
 * point -- a --task: its run's -- before any run starts, so that a file
 * each of its runs would refuse (exit 2, after the sweep had made its
 * folder, or a resumed run refused and started afresh) is refused here,
 * at the sweep file's line. Only a sweep that names such a file, or whose
 * scene does, loads the media module for it. No GL context to build the
 * shaders in is left to the runs to say. 0, or 2 with err. */
static int check_drawing(const struct taxis_sweep *sw, long task, char *err, size_t errlen)
{
    struct taxis_scene *base = malloc(sizeof *base), *s = malloc(sizeof *s);
    struct drawn *seen = calloc(DRAWN_KEPT, sizeof *seen);
    int nseen = 0, rc = 0, varied = 0;
    if (!base || !s || !seen ||
        taxis_scene_load(base, sw->scene, (const char *const *)sw->sets, sw->nsets, err, errlen) != 0) {
        free(base); /* the sweep's own reading says what is wrong with it */
        free(s);
        free(seen);
        return 0;
    }
    for (int k = 0; k < sw->nkeys; k++) varied |= is_drawing_key(sw->key[k].name);
    const long first = task >= 0 ? taxis_sweep_point(sw, task) : 0,
               last = task >= 0 ? first : sw->npoints - 1;
    for (long p = first; (varied || base->font[0] || base->shader_dir[0]) && p <= last && !rc; p++) {
        point_scene(sw, base, p, s);
        const struct drawn d0 = { .backend = (int)s->backend, .uses = taxis_run_draws(s, 0) };
        int again = 0;
        for (int i = 0; i < nseen && !again; i++)
            again = seen[i].backend == d0.backend && seen[i].uses == d0.uses &&
                    !strcmp(seen[i].font, s->font) && !strcmp(seen[i].shader_dir, s->shader_dir);
        if (again) continue;
        if (taxis_run_check_drawing(s, 0, err, errlen) == 2) {
            taxis_sweep_locate(sw, p, err, errlen);
            rc = 2;
        } else if (nseen < DRAWN_KEPT) {
            seen[nseen] = d0;
            snprintf(seen[nseen].font, sizeof seen[nseen].font, "%s", s->font);
            snprintf(seen[nseen].shader_dir, sizeof seen[nseen].shader_dir, "%s", s->shader_dir);
            nseen++;
        }
    }
    free(base);
    free(s);
    free(seen);
    return rc;
}

/* What --slurm writes into the script, checked before anything is made:
 * the sweep file's path, the folder's (as given and from the working
 * folder), the program's and each --set. 0, or -1 with err. */
static int slurm_check(const struct taxis_sweep_args *a, const char *dir, char *err, size_t errlen)
{
    char cwd[PATH_MAX], abs[PATH_MAX + TAXIS_PATH_MAX + 16];
    if (script_text("the sweep file's path", a->file, err, errlen) ||
        script_text("--out", dir, err, errlen) ||
        script_text("the taxis program's path", a->exe, err, errlen))
        return -1;
    for (int j = 0; j < a->nsets; j++)
        if (script_text("--set", a->sets[j], err, errlen)) return -1;
    if (dir[0] == '/' || !getcwd(cwd, sizeof cwd)) snprintf(abs, sizeof abs, "%s/slurm", dir);
    else snprintf(abs, sizeof abs, "%s/%s/slurm", cwd, dir);
    return sbatch_path("--out's path", abs, err, errlen);
}

/* --slurm: an sbatch script. Its job array runs the first MaxArraySize
 * runs, one a task. Task 0 submits the same script again for each further
 * chunk of at most MaxArraySize runs (its first run as the script's
 * argument: an array's indices cannot pass MaxArraySize - 1), then the
 * --collect job, to start once every task of every chunk has ended
 * (afterany: failed runs are in the table too). The chunks are the very
 * script, so that an edit of its #SBATCH lines holds for every task. */
static int do_slurm(const struct taxis_sweep *sw, const struct taxis_sweep_args *a, const char *dir)
{
    char file[PATH_MAX], adir[PATH_MAX], base[256];
    if (!realpath(a->file, file) || !realpath(dir, adir)) {
        fprintf(stderr, "taxis sweep: %s: %s\n", a->file, strerror(errno));
        return 2;
    }
    const long chunk = slurm_max_array(), n = sw->nruns;
    if (chunk < 1) {
        fprintf(stderr, "taxis sweep: --slurm: this cluster's MaxArraySize is 0: job arrays are "
                        "disabled (scontrol show config)\n");
        return 1;
    }
    /* the job's name: the file's stem in letters Slurm and the shell take
     * as they are */
    sweep_stem(file, base, sizeof base);
    for (char *c = base; *c; c++)
        if (!isalnum((unsigned char)*c) && *c != '-' && *c != '_' && *c != '.') *c = '_';
    char sdir[PATH_MAX + 16], err[1024];
    snprintf(sdir, sizeof sdir, "%s/slurm", adir);
    /* the resolved paths may hold what the given ones did not (a link) */
    if (script_text("the sweep file's path", file, err, sizeof err) ||
        script_text("--out's path", adir, err, sizeof err) ||
        sbatch_path("--out's path", sdir, err, sizeof err)) {
        fprintf(stderr, "taxis sweep: --slurm: %s\n", err);
        return 2;
    }
    if (taxis_mkdirs(sdir, err, sizeof err)) {
        fprintf(stderr, "taxis sweep: %s\n", err);
        return 1;
    }
    FILE *f = stdout;
    const long chunks = (n + chunk - 1) / chunk;
    fprintf(f,
            "#!/bin/bash\n# taxis sweep %s: %ld runs as Slurm job arrays (give this script to sbatch "
            "as it is).\n",
            file, n);
    fprintf(f,
            "# MaxArraySize %ld: %ld array%s of at most %ld tasks; this script runs the first, and "
            "its task 0\n# submits it again for the others (its argument: the array's first run) "
            "and the collect job.\n",
            chunk, chunks, chunks > 1 ? "s" : "", chunk);
    fprintf(f, "#SBATCH --job-name=taxis-%s\n#SBATCH --array=0-%ld\n#SBATCH --cpus-per-task=1\n", base,
            (n < chunk ? n : chunk) - 1);
    fputs("#SBATCH --output=", f);
    put_sbatch_path(f, sdir);
    fputs("/%A_%a.out\n", f);
    fprintf(f, "set -eu\nfirst=${1:-0}\n");
    fprintf(f, "if [ \"$first\" = 0 ] && [ \"$SLURM_ARRAY_TASK_ID\" = 0 ] && mkdir ");
    put_shell(f, sdir);
    fprintf(f, "/collect-\"$SLURM_ARRAY_JOB_ID\" 2>/dev/null; then\n  deps=$SLURM_ARRAY_JOB_ID\n");
    if (chunks > 1) {
        fprintf(f, "  for from in");
        for (long c = 1; c < chunks; c++) fprintf(f, " %ld", c * chunk);
        fprintf(f, "; do\n    last=$((from + %ld))\n    [ \"$last\" -lt %ld ] || last=%ld\n", chunk - 1, n,
                n - 1);
        fprintf(f, "    job=$(sbatch --parsable --array=0-$((last - from)) \"$0\" \"$from\")\n"
                   "    deps=$deps:${job%%%%;*}\n  done\n");
    }
    fprintf(f,
            "  sbatch --quiet --job-name=taxis-%s-collect --dependency=afterany:\"$deps\" \\\n"
            "    --output=",
            base);
    put_shell_output(f, sdir);
    fprintf(f, "/collect-%%j.out --wrap=\"$(cat <<'COLLECT'\n");
    put_command(f, a->exe, file, adir, a);
    fprintf(f, " --collect\nCOLLECT\n)\"\nfi\nexec ");
    put_command(f, a->exe, file, adir, a);
    fprintf(f, " --task \"$((first + SLURM_ARRAY_TASK_ID))\"\n");
    return ferror(f) ? 1 : 0;
}

int taxis_sweep_main(const struct taxis_sweep_args *a)
{
    int rank = 0, nranks = 1, local_ranks = 1, mpi = 0;
    if (taxis_mpi_launched() && !a->slurm && !a->collect && a->task < 0) {
        if (!taxis_mpi_built()) {
            fprintf(stderr, "taxis sweep: started by mpirun, but this taxis was built without MPI "
                            "(each rank would run the whole sweep)\n");
            return 2;
        }
        if (taxis_mpi_start(&rank, &nranks, &local_ranks)) {
            fprintf(stderr, "taxis sweep: MPI_Init failed\n");
            return 1;
        }
        mpi = 1;
        this_rank = rank;
    }
    struct taxis_sweep sw;
    char err[4096], dir[TAXIS_PATH_MAX];
    int rc = taxis_sweep_load(&sw, a->file, a->sets, a->nsets, err, sizeof err) ? 2 : 0;
    if (rc && rank == 0) fprintf(stderr, "taxis sweep: %s\n", err);
    char stem[TAXIS_STEM_MAX];
    sweep_stem(a->file, stem, sizeof stem);
    if (a->out) snprintf(dir, sizeof dir, "%s", a->out);
    else snprintf(dir, sizeof dir, "out/%s", stem);
    if (!rc && rank == 0 && !a->collect && check_drawing(&sw, a->task, err, sizeof err)) {
        fprintf(stderr, "taxis sweep: %s\n", err);
        rc = 2;
    }
    if (!rc && a->slurm && slurm_check(a, dir, err, sizeof err)) {
        if (rank == 0) fprintf(stderr, "taxis sweep: --slurm: %s\n", err);
        rc = 2;
    }
    /* rank 0 makes the folder and, for a sweep or --collect, owns it (a
     * --task owns its run alone); the others see it on the shared file
     * system */
    int lock = -1;
    if (!rc && rank == 0 && !a->slurm && a->task < 0) {
        if (taxis_mkdirs(dir, err, sizeof err)) {
            fprintf(stderr, "taxis sweep: %s\n", err);
            rc = 1;
        } else if ((lock = taxis_rundir_lock(dir, err, sizeof err)) < 0) {
            fprintf(stderr, "taxis sweep: %s\n", err);
            rc = 2;
        }
    }
    if (!rc && rank == 0 && prepare_dir(&sw, dir, err, sizeof err)) {
        fprintf(stderr, "taxis sweep: %s\n", err);
        rc = 1;
    }
    if (mpi) rc = taxis_mpi_agree(rc);
    if (!rc) {
        catch_signals();
        if (a->slurm) rc = do_slurm(&sw, a, dir);
        else if (a->collect) rc = do_collect(&sw, a, dir);
        else if (a->task >= 0) rc = do_task(&sw, a, dir);
        else rc = do_sweep(&sw, a, dir, rank, nranks, local_ranks);
    }
    taxis_sweep_free(&sw);
    if (mpi) taxis_mpi_stop();
    if (lock >= 0) close(lock);
    return rc;
}
