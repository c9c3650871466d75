/* team: the thread count of each step (team.h). */
#define _GNU_SOURCE
#include "team.h"

#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define PERIOD_START 4      /* chosen steps before a probe after a change */
#define PERIOD_TEAM_MOST 32 /* while the team is chosen: a one-thread probe costs < 2 team steps */
#define PERIOD_ONE_MOST 512 /* while one thread is: a team probe can cost many steps */
#define PROBE_SHARE 64      /* a lost team probe of r steps' time waits r x this many steps */
#define MARGIN 0.05         /* the other way must be this much faster to be chosen */

void taxis_team_init(struct taxis_team *tm, size_t n)
{
    memset(tm, 0, sizeof *tm);
    const char *e = getenv("TAXIS_ADAPT");
    tm->mode = e && !strcmp(e, "off")         ? TAXIS_TEAM_FIXED
               : e && !strcmp(e, "alternate") ? TAXIS_TEAM_ALTERNATE
                                              : TAXIS_TEAM_ADAPT;
    /* one thread first where a step is short: a team's first steps pay for
     * starting its threads, which on a busy machine takes many such steps'
     * time; from TAXIS_TEAM_FIRST agents a step on one thread costs more
     * than that, and a run that started on one thread would pay it for
     * its first steps and the preparing zone pass */
    tm->one = tm->mode == TAXIS_TEAM_ADAPT && n < TAXIS_TEAM_FIRST;
    tm->period = PERIOD_START;
    tm->until = PERIOD_START - 1;
}

int taxis_team_chosen(const struct taxis_team *tm, size_t n, int most)
{
    const size_t cap = n / TAXIS_GRAIN;
    if ((size_t)most > cap) most = (int)cap;
    return most <= 1 || (tm->mode == TAXIS_TEAM_ADAPT && tm->one) ? 1 : most;
}

int taxis_team_begin(struct taxis_team *tm, size_t n, int most)
{
    const size_t cap = n / TAXIS_GRAIN;
    if ((size_t)most > cap) most = (int)cap;
    tm->active = 0;
    if (most <= 1) return tm->threads = 1;
    if (tm->mode == TAXIS_TEAM_FIXED) return tm->threads = most;
    if (tm->mode == TAXIS_TEAM_ALTERNATE) {
        tm->one = !tm->one;
        return tm->threads = tm->one ? 1 : most;
    }
    tm->active = 1;
    if (!tm->probing && tm->until <= 0) {
        /* a probe: one step the other way, two for the team's first (the
         * first pays for starting the threads); the fastest counts */
        tm->probing = tm->one && !tm->team_ran ? 2 : 1;
        tm->probe_best = 0.0;
    }
    const int use_one = tm->probing ? !tm->one : tm->one;
    if (!use_one) tm->team_ran = 1;
    return tm->threads = use_one ? 1 : most;
}

static int by_value(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median_recent(const struct taxis_team *tm)
{
    const int k = tm->nrecent < TAXIS_TEAM_RECENT ? tm->nrecent : TAXIS_TEAM_RECENT;
    double v[TAXIS_TEAM_RECENT];
    memcpy(v, tm->recent, (size_t)k * sizeof *v);
    qsort(v, (size_t)k, sizeof *v, by_value);
    return v[k / 2];
}

static void remember(struct taxis_team *tm, double seconds)
{
    tm->recent[tm->nrecent % TAXIS_TEAM_RECENT] = seconds;
    tm->nrecent++;
}

/* The probe just ended took seconds at its fastest step: the other way is
 * chosen when it is faster by MARGIN than the chosen steps' median. */
static void judge_probe(struct taxis_team *tm, double seconds)
{
    const double chosen = tm->nrecent ? median_recent(tm) : seconds;
    if (seconds < (1.0 - MARGIN) * chosen) {
        tm->one = !tm->one;
        tm->switches++;
        tm->nrecent = 0;
        remember(tm, seconds);
        tm->period = PERIOD_START;
    } else if (tm->one) { /* the team lost: wait longer the more it cost */
        const double r = chosen > 0.0 ? seconds / chosen : 1.0;
        int p = 2 * tm->period;
        if (r * PROBE_SHARE > p)
            p = r * PROBE_SHARE < PERIOD_ONE_MOST ? (int)(r * PROBE_SHARE) : PERIOD_ONE_MOST;
        tm->period = p < PERIOD_ONE_MOST ? p : PERIOD_ONE_MOST;
    } else {
        tm->period = 2 * tm->period < PERIOD_TEAM_MOST ? 2 * tm->period : PERIOD_TEAM_MOST;
    }
    tm->until = tm->period;
}

void taxis_team_end(struct taxis_team *tm, double seconds)
{
    if (!tm->active) return;
    if (!tm->probing) {
        remember(tm, seconds);
        tm->until--;
        return;
    }
    if (tm->probe_best == 0.0 || seconds < tm->probe_best) tm->probe_best = seconds;
    if (--tm->probing == 0) judge_probe(tm, tm->probe_best);
}

/* The CPU quota of the cgroup file at path ("QUOTA PERIOD" or "max
 * PERIOD", cgroup v2), rounded up; 0 when none. */
static int quota_cpus(const char *path)
{
    FILE *f = fopen(path, "r");
    if (!f) return 0;
    char q[32] = "";
    long period = 0;
    const int got = fscanf(f, "%31s %ld", q, &period);
    fclose(f);
    if (got != 2 || period <= 0 || !strcmp(q, "max")) return 0;
    const long quota = strtol(q, NULL, 10);
    if (quota <= 0) return 0;
    const long cpus = (quota + period - 1) / period;
    return cpus < 1 ? 1 : cpus > 4096 ? 4096 : (int)cpus;
}

/* The smallest quota on the way from the process's cgroup (v2) to the root;
 * 0 when none. */
static int cgroup_cpus(void)
{
    FILE *f = fopen("/proc/self/cgroup", "r");
    if (!f) return 0;
    char line[4096], dir[4096 + 32] = "";
    while (fgets(line, sizeof line, f))
        if (!strncmp(line, "0::", 3)) {
            line[strcspn(line, "\n")] = '\0';
            snprintf(dir, sizeof dir, "/sys/fs/cgroup%s", line + 3);
            break;
        }
    fclose(f);
    /* dir, then each parent up to the root (whose cpu.max, if any, counts) */
    const size_t root = strlen("/sys/fs/cgroup");
    int most = 0;
    for (size_t len = strlen(dir); len >= root;) {
        char file[sizeof dir + 16];
        snprintf(file, sizeof file, "%.*s/cpu.max", (int)len, dir);
        const int c = quota_cpus(file);
        if (c > 0 && (most == 0 || c < most)) most = c;
        if (len == root) break;
        while (len > root && dir[len - 1] != '/') len--;
        if (len > root) len--; /* the slash before the last name */
    }
    return most;
}

int taxis_cpus_usable(void)
{
    int cpus = 0;
    cpu_set_t set;
    if (sched_getaffinity(0, sizeof set, &set) == 0) cpus = CPU_COUNT(&set);
    if (cpus <= 0) {
        const long c = sysconf(_SC_NPROCESSORS_ONLN);
        cpus = c > 0 ? (int)c : 1;
    }
    const int q = cgroup_cpus();
    return q > 0 && q < cpus ? q : cpus;
}
