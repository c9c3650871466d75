/* progress: terminal progress bar on stderr (steps/s and ETA). */
#include "progress.h"

#include <stdio.h>
#include <time.h>
#include <unistd.h>

double taxis_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + ts.tv_nsec * 1e-9;
}

void taxis_progress_begin(struct taxis_progress *p, long total, int quiet)
{
    p->total = total;
    p->quiet = quiet;
    p->tty = isatty(STDERR_FILENO);
    p->start = p->last = taxis_now();
}

void taxis_progress_update(struct taxis_progress *p, long done, long frames)
{
    if (p->quiet || !p->tty) return;
    double now = taxis_now();
    if (now - p->last < 0.1 && done < p->total) return;
    p->last = now;
    double el = now - p->start;
    double rate = el > 0 ? done / el : 0;
    double eta = rate > 0 ? (p->total - done) / rate : 0;
    int width = 30, fill = p->total ? (int)(width * (double)done / p->total) : width;
    char bar[64];
    for (int i = 0; i < width; i++) bar[i] = i < fill ? '#' : '.';
    bar[width] = 0;
    fprintf(stderr, "\r[%s] %ld/%ld steps  %.1f steps/s  %ld frames  ETA %.0fs   ", bar, done, p->total, rate,
            frames, eta);
    fflush(stderr);
}

void taxis_progress_end(struct taxis_progress *p, long done, long frames, const char *status)
{
    if (p->quiet) return;
    double el = taxis_now() - p->start;
    if (p->tty) fprintf(stderr, "\r%80s\r", "");
    fprintf(stderr, "taxis: %s: %ld/%ld steps, %ld frames in %.2f s (%.1f steps/s)\n", status, done, p->total,
            frames, el, el > 0 ? done / el : 0.0);
}
