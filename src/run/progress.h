/* progress: a progress bar with rate and ETA on a terminal, one summary
 * line otherwise, nothing when quiet. */
#ifndef TAXIS_PROGRESS_H
#define TAXIS_PROGRESS_H

struct taxis_progress {
    long total;
    int tty, quiet;
    double start, last;
};

void taxis_progress_begin(struct taxis_progress *p, long total, int quiet);
void taxis_progress_update(struct taxis_progress *p, long done, long frames);
/* Final line: what was done, how fast. */
void taxis_progress_end(struct taxis_progress *p, long done, long frames, const char *status);
double taxis_now(void);

#endif
