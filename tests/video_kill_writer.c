/* video_kill_writer PATH [FPS]: writes a movie forever, in real time, with
 * the default settings, printing "frames_sent packets_muxed" after each
 * frame, until killed. The video_kill test SIGKILLs it and reads PATH back. */
#include "media/video.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define W 160
#define H 120

int main(int argc, char **argv)
{
    char err[512];
    if (argc < 2) {
        fprintf(stderr, "usage: video_kill_writer PATH [FPS]\n");
        return 2;
    }
    int fps = argc > 2 ? atoi(argv[2]) : 30;
    struct taxis_video_params p = {
        .width = W, .height = H, .fps = fps, .crf = 20, .preset = "veryfast", .codec = "libx264"
    };
    struct taxis_video *v = taxis_video_open(argv[1], &p, NULL, 0, err, sizeof err);
    if (!v) {
        fprintf(stderr, "video_kill_writer: %s\n", err);
        return 1;
    }
    uint8_t *rgba = malloc((size_t)W * H * 4);
    if (!rgba) return 1;
    struct timespec tick = { 0, 1000000000L / fps };
    for (long i = 0;; i++) {
        /* A gradient with a bar sweeping across once a second. */
        for (int y = 0; y < H; y++)
            for (int x = 0; x < W; x++) {
                uint8_t *q = rgba + ((size_t)y * W + x) * 4;
                int bar = (x - (int)(i % fps) * W / fps + W) % W < 12;
                q[0] = (uint8_t)(x * 255 / W);
                q[1] = (uint8_t)(y * 255 / H);
                q[2] = bar ? 255 : 64;
                q[3] = 255;
            }
        if (taxis_video_write(v, rgba, err, sizeof err) < 0) {
            fprintf(stderr, "video_kill_writer: %s\n", err);
            break;
        }
        printf("%ld %ld\n", taxis_video_frames(v), taxis_video_packets(v));
        fflush(stdout);
        nanosleep(&tick, NULL);
    }
    free(rgba);
    return taxis_video_close(v, err, sizeof err) < 0;
}
