/* test_video_resume: a movie stopped after some frames and resumed at the
 * end of a GOP (taxis_video_resume: the whole GOPs copied, not re-encoded)
 * is the same file, byte for byte, as the movie written without a stop;
 * resuming needs the frames it names (a shorter movie is refused, the file
 * left as it was). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "check.h"

#include "media/video.h"

enum { W = 64, H = 48, FPS = 10 };

/* Frame k: moving gradients and a square, different every frame. */
static void frame(uint8_t *rgba, int k)
{
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            uint8_t *p = rgba + 4 * (y * W + x);
            int in = abs(x - (k * 3) % W) < 8 && abs(y - 20) < 8;
            p[0] = (uint8_t)(x * 4 + k * 7);
            p[1] = (uint8_t)(y * 5 + k * 3);
            p[2] = in ? 255 : (uint8_t)(k * 11);
            p[3] = 255;
        }
}

static int write_frames(struct taxis_video *v, int from, int to)
{
    uint8_t buf[W * H * 4];
    char err[512];
    for (int k = from; k < to; k++) {
        frame(buf, k);
        if (taxis_video_write(v, buf, err, sizeof err)) {
            fprintf(stderr, "%s\n", err);
            return -1;
        }
    }
    return 0;
}

static long slurp(const char *path, unsigned char **buf)
{
    FILE *f = fopen(path, "rb");
    if (!f) return -1;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    *buf = malloc((size_t)n + 1);
    if (fread(*buf, 1, (size_t)n, f) != (size_t)n) n = -1;
    fclose(f);
    return n;
}

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : ".";
    char a[1024], b[1024], err[1024], note[256];
    snprintf(a, sizeof a, "%s/straight.mp4", dir);
    snprintf(b, sizeof b, "%s/resumed.mp4", dir);
    struct taxis_video_params p = { .width = W, .height = H, .fps = FPS, .threads = 2 };
    /* the movie without a stop: 4.5 GOPs; the CRC-32 of its packets of
     * 20 frames (two GOPs), as a checkpoint records it */
    struct taxis_video *v = taxis_video_open(a, &p, note, sizeof note, err, sizeof err);
    uint32_t crc20 = 0, crc40 = 0, got = 0;
    CHECK(v && write_frames(v, 0, 45) == 0);
    CHECK(taxis_video_crc(v, 20, &crc20) == 0 && taxis_video_crc(v, 40, &crc40) == 0 && crc20 != crc40);
    CHECK(taxis_video_crc(v, 50, &got) != 0 && taxis_video_crc(v, 15, &got) != 0); /* not closed, not a GOP */
    CHECK(taxis_video_close(v, err, sizeof err) == 0);
    /* stopped at frame 27 (as an interruption closes it), resumed at 20 */
    v = taxis_video_open(b, &p, note, sizeof note, err, sizeof err);
    CHECK(v && write_frames(v, 0, 27) == 0 && taxis_video_close(v, err, sizeof err) == 0);
    /* more frames than it holds: refused, the file unchanged */
    unsigned char *before = NULL, *after = NULL;
    long nb = slurp(b, &before);
    v = taxis_video_resume(b, &p, 30, -1, note, sizeof note, err, sizeof err);
    CHECK(v == NULL && strstr(err, "holds 27 frames") != NULL);
    long na = slurp(b, &after);
    CHECK(na == nb && nb > 0 && memcmp(before, after, (size_t)nb) == 0);
    free(before);
    free(after);
    /* not at a GOP's end: refused */
    CHECK(taxis_video_resume(b, &p, 15, -1, note, sizeof note, err, sizeof err) == NULL);
    /* another CRC than its packets': not this run's movie, the file unchanged */
    nb = slurp(b, &before);
    CHECK(taxis_video_resume(b, &p, 20, (long)(crc20 ^ 1u), note, sizeof note, err, sizeof err) == NULL);
    CHECK(strstr(err, "not the movie of this run") != NULL);
    na = slurp(b, &after);
    CHECK(na == nb && nb > 0 && memcmp(before, after, (size_t)nb) == 0);
    free(before);
    free(after);
    /* its own CRC: copied (start codes rewritten by the MP4 and back
     * change nothing), and the frames after give the same CRC as the
     * movie that never stopped */
    v = taxis_video_resume(b, &p, 20, (long)crc20, note, sizeof note, err, sizeof err);
    CHECKF(v != NULL, "%s", err);
    if (v) {
        CHECK(taxis_video_frames(v) == 20);
        CHECK(write_frames(v, 20, 40) == 0 && taxis_video_crc(v, 40, &got) == 0 && got == crc40);
        CHECK(write_frames(v, 40, 45) == 0);
        CHECK(taxis_video_close(v, err, sizeof err) == 0);
    }
    unsigned char *x = NULL, *y = NULL;
    long nx = slurp(a, &x), ny = slurp(b, &y);
    CHECK(nx > 0 && nx == ny);
    if (nx > 0 && nx == ny) CHECK(memcmp(x, y, (size_t)nx) == 0);
    fprintf(stderr, "straight %ld bytes, resumed %ld bytes\n", nx, ny);
    free(x);
    free(y);
    if (!check_failures) printf("test_video_resume: all checks passed\n");
    return check_failures ? 1 : 0;
}
