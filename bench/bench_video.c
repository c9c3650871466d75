/* bench_video [FRAMES] [OUTDIR] [PRESET]: encodes synthetic 1920x1080 frames with
 * x264 ultrafast on libavcodec's automatic thread count (from the cores)
 * and on 1 to 4 threads, then veryfast and medium on taxis's fixed count
 * (TAXIS_VIDEO_THREADS), and prints the median ms a frame of the colour conversion and of
 * the encode (send + receive + mux), the mean encode ms (x264 returns at once
 * for most frames and blocks for some, so the median alone misleads), and the
 * overall rate including the final flush. PRESET: only that preset's rows. */
#include "media/video.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define W 1920
#define H 1080
#define DOTS 20000

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *a, int n)
{
    qsort(a, (size_t)n, sizeof *a, cmp_double);
    return n % 2 ? a[n / 2] : 0.5 * (a[n / 2 - 1] + a[n / 2]);
}

/* A frame that looks like a render: a smooth field plus drifting dots. */
static void make_frame(uint8_t *rgba, int i)
{
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            uint8_t *p = rgba + ((size_t)y * W + x) * 4;
            p[0] = (uint8_t)((x + i * 3) * 255 / (W + 600));
            p[1] = (uint8_t)(y * 200 / H);
            p[2] = 96;
            p[3] = 255;
        }
    unsigned s = 12345;
    for (int k = 0; k < DOTS; k++) {
        s = s * 1103515245u + 12345u;
        int x = (int)((s >> 8) % W), vx = (int)(s % 7) - 3;
        s = s * 1103515245u + 12345u;
        int y = (int)((s >> 8) % H), vy = (int)(s % 7) - 3;
        x = ((x + vx * i) % W + W) % W;
        y = ((y + vy * i) % H + H) % H;
        for (int dy = 0; dy < 3 && y + dy < H; dy++)
            for (int dx = 0; dx < 3 && x + dx < W; dx++)
                memset(rgba + ((size_t)(y + dy) * W + x + dx) * 4, 255, 3);
    }
}

int main(int argc, char **argv)
{
    int n = argc > 1 ? atoi(argv[1]) : 60;
    const char *dir = argc > 2 ? argv[2] : "/tmp";
    const struct {
        const char *preset;
        int threads;
    } runs[] = { { "ultrafast", -1 }, { "ultrafast", 1 }, { "ultrafast", 2 }, { "ultrafast", 3 },
                 { "ultrafast", 4 },  { "veryfast", 0 },  { "medium", 0 } };
    uint8_t **frames = malloc(sizeof *frames * (size_t)n);
    double *conv = malloc(sizeof *conv * (size_t)n), *enc = malloc(sizeof *enc * (size_t)n);
    char err[512], note[256], path[1024];

    if (n < 1 || !frames || !conv || !enc) return 2;
    /* Frames prepared in RAM first so that only the encoder is timed. */
    for (int i = 0; i < n; i++) {
        if (!(frames[i] = malloc((size_t)W * H * 4))) return 2;
        make_frame(frames[i], i);
    }
    printf("%dx%d, %d frames, crf 20 (ms a frame; wall includes the flush; * taxis's default)\n", W, H, n);
    printf("%-10s %7s %11s %11s %11s %9s %6s %7s\n", "preset", "threads", "convert med", "encode med",
           "encode mean", "wall", "fps", "MB");
    for (size_t k = 0; k < sizeof runs / sizeof runs[0]; k++) {
        if (argc > 3 && strcmp(argv[3], runs[k].preset) != 0) continue;
        snprintf(path, sizeof path, "%s/bench_video_%s.mp4", dir, runs[k].preset);
        struct taxis_video_params p = { .width = W,
                                        .height = H,
                                        .fps = 30,
                                        .crf = 20,
                                        .preset = runs[k].preset,
                                        .codec = "libx264",
                                        .threads = runs[k].threads };
        struct taxis_video *v = taxis_video_open(path, &p, note, sizeof note, err, sizeof err);
        if (!v) {
            fprintf(stderr, "bench_video: %s\n", err);
            return 1;
        }
        double t0 = now_ms();
        for (int i = 0; i < n; i++) {
            if (taxis_video_write(v, frames[i], err, sizeof err) < 0) {
                fprintf(stderr, "bench_video: %s\n", err);
                taxis_video_close(v, NULL, 0);
                return 1;
            }
            taxis_video_last_timing(v, &conv[i], &enc[i]);
        }
        if (taxis_video_close(v, err, sizeof err) < 0) {
            fprintf(stderr, "bench_video: %s\n", err);
            return 1;
        }
        double total = now_ms() - t0, enc_mean = 0;
        for (int i = 0; i < n; i++) enc_mean += enc[i] / n;
        FILE *f = fopen(path, "rb");
        long size = 0;
        if (f && fseek(f, 0, SEEK_END) == 0) size = ftell(f);
        if (f) fclose(f);
        char th[16];
        snprintf(th, sizeof th, "%d%s", runs[k].threads > 0 ? runs[k].threads : TAXIS_VIDEO_THREADS,
                 runs[k].threads == 0 ? "*" : "");
        printf("%-10s %7s %11.2f %11.2f %11.2f %9.2f %6.1f %7.2f\n", runs[k].preset,
               runs[k].threads < 0 ? "auto" : th, median(conv, n), median(enc, n), enc_mean, total / n,
               n * 1e3 / total, size / 1e6);
        remove(path);
    }
    for (int i = 0; i < n; i++) free(frames[i]);
    free(frames);
    free(conv);
    free(enc);
    return 0;
}
