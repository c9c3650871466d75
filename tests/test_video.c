/* test_video: encodes synthetic frames with taxis_video and reads them back
 * with libavformat/libavcodec. One case per run: test_video CASE OUTDIR [...]. */
#include "media/video.h"

#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/error.h>
#include <libavutil/pixdesc.h>

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "check.h"

#define N_FRAMES 45
#define FPS 30
#define SQ 16 /* side of the moving square */

/* ---- synthetic frames: pure red background, white square moving diagonally */

static void square_pos(int w, int h, int i, int *sx, int *sy)
{
    *sx = i * (w - SQ) / (N_FRAMES - 1);
    *sy = i * (h - SQ) / (N_FRAMES - 1);
}

static void make_frame(uint8_t *rgba, int w, int h, int i)
{
    int sx, sy;
    square_pos(w, h, i, &sx, &sy);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            uint8_t *p = rgba + ((size_t)y * w + x) * 4;
            int in = x >= sx && x < sx + SQ && y >= sy && y < sy + SQ;
            p[0] = 255;
            p[1] = p[2] = in ? 255 : 0;
            p[3] = 255;
        }
}

/* ---- decoding ------------------------------------------------------------ */

struct decoded {
    int frames;
    int width, height;
    enum AVCodecID codec;
    int pix_fmt;
    int colorspace, color_range, color_primaries;
    int decode_errors;
    int read_error;    /* last av_read_frame error other than EOF, 0 if none */
    double duration_s; /* sum of packet durations */
};

typedef void (*frame_fn)(const AVFrame *f, int index, void *ctx);

static const char *averr(int code, char buf[AV_ERROR_MAX_STRING_SIZE])
{
    return av_make_error_string(buf, AV_ERROR_MAX_STRING_SIZE, code);
}

static void drain(AVCodecContext *dec, AVFrame *f, struct decoded *d, frame_fn fn, void *ctx)
{
    while (avcodec_receive_frame(dec, f) >= 0) {
        if (d->frames == 0) {
            d->colorspace = f->colorspace;
            d->color_range = f->color_range;
            d->color_primaries = f->color_primaries;
        }
        if (fn) fn(f, d->frames, ctx);
        d->frames++;
        av_frame_unref(f);
    }
}

static int decode_file(const char *path, struct decoded *d, frame_fn fn, void *ctx)
{
    char eb[AV_ERROR_MAX_STRING_SIZE];
    AVFormatContext *in = NULL;
    AVCodecContext *dec = NULL;
    AVPacket *pkt = av_packet_alloc();
    AVFrame *f = av_frame_alloc();
    int ret, status = -1, si;

    memset(d, 0, sizeof *d);
    if (!pkt || !f) goto end;
    if ((ret = avformat_open_input(&in, path, NULL, NULL)) < 0) {
        fprintf(stderr, "%s: open: %s\n", path, averr(ret, eb));
        goto end;
    }
    if ((ret = avformat_find_stream_info(in, NULL)) < 0) {
        fprintf(stderr, "%s: stream info: %s\n", path, averr(ret, eb));
        goto end;
    }
    const AVCodec *codec = NULL;
    if ((si = av_find_best_stream(in, AVMEDIA_TYPE_VIDEO, -1, -1, &codec, 0)) < 0) {
        fprintf(stderr, "%s: no video stream: %s\n", path, averr(si, eb));
        goto end;
    }
    AVStream *st = in->streams[si];
    d->codec = st->codecpar->codec_id;
    d->width = st->codecpar->width;
    d->height = st->codecpar->height;
    d->pix_fmt = st->codecpar->format;
    if (!(dec = avcodec_alloc_context3(codec)) || avcodec_parameters_to_context(dec, st->codecpar) < 0 ||
        avcodec_open2(dec, codec, NULL) < 0) {
        fprintf(stderr, "%s: cannot open the decoder\n", path);
        goto end;
    }
    for (;;) {
        ret = av_read_frame(in, pkt);
        if (ret < 0) {
            if (ret != AVERROR_EOF) d->read_error = ret;
            break;
        }
        if (pkt->stream_index == si) {
            d->duration_s += pkt->duration * av_q2d(st->time_base);
            if ((ret = avcodec_send_packet(dec, pkt)) < 0) {
                fprintf(stderr, "%s: decode: %s\n", path, averr(ret, eb));
                d->decode_errors++;
            }
            drain(dec, f, d, fn, ctx);
        }
        av_packet_unref(pkt);
    }
    if (avcodec_send_packet(dec, NULL) >= 0) drain(dec, f, d, fn, ctx);
    status = 0;
end:
    avcodec_free_context(&dec);
    avformat_close_input(&in);
    av_packet_free(&pkt);
    av_frame_free(&f);
    return status;
}

/* ---- case: encode / decode ---------------------------------------------- */

struct luma_check {
    int w, h; /* caller's (unpadded) size */
    int bad_square, bad_bg, bad_pad;
    double sq_min, bg_min, bg_max;
};

static double mean_luma(const AVFrame *f, int x0, int y0, int x1, int y1)
{
    double s = 0;
    for (int y = y0; y < y1; y++)
        for (int x = x0; x < x1; x++) s += f->data[0][(size_t)y * f->linesize[0] + x];
    return s / ((double)(x1 - x0) * (y1 - y0));
}

static void check_luma(const AVFrame *f, int i, void *ctx)
{
    struct luma_check *c = ctx;
    int sx, sy;
    square_pos(c->w, c->h, i, &sx, &sy);
    /* Inside the square (3 px margin): white = Y 235 in limited range. */
    double sq = mean_luma(f, sx + 3, sy + 3, sx + SQ - 3, sy + SQ - 3);
    /* Far corner, away from the square: pure red, BT.709 limited Y =
     * 16 + 219 * 0.2126 = 62.6 (BT.601 would give 81.5). */
    int bx = sx > c->w / 2 ? 2 : c->w - 12, by = sy > c->h / 2 ? 2 : c->h - 12;
    double bg = mean_luma(f, bx, by, bx + 10, by + 10);
    if (i == 0 || sq < c->sq_min) c->sq_min = sq;
    if (i == 0 || bg < c->bg_min) c->bg_min = bg;
    if (i == 0 || bg > c->bg_max) c->bg_max = bg;
    c->bad_square += sq < 200;
    c->bad_bg += fabs(bg - 62.6) > 8;
    /* Padding replicates the last column/row: the padded column (or row)
     * must look like its neighbour, here in a background area. */
    if (f->width > c->w) {
        int y0 = sy > c->h / 2 ? 2 : c->h - 12;
        double a = mean_luma(f, c->w - 1, y0, c->w, y0 + 10), b = mean_luma(f, c->w, y0, c->w + 1, y0 + 10);
        c->bad_pad += fabs(a - b) > 6;
    }
    if (f->height > c->h) {
        int x0 = sx > c->w / 2 ? 2 : c->w - 12;
        double a = mean_luma(f, x0, c->h - 1, x0 + 10, c->h), b = mean_luma(f, x0, c->h, x0 + 10, c->h + 1);
        c->bad_pad += fabs(a - b) > 6;
    }
}

static int write_movie(const char *path, const struct taxis_video_params *p, int n, char *note,
                       size_t notelen, char *codec_out, size_t codec_len)
{
    char err[512];
    uint8_t *rgba = malloc((size_t)p->width * p->height * 4);
    struct taxis_video *v = taxis_video_open(path, p, note, notelen, err, sizeof err);
    if (!v || !rgba) {
        fprintf(stderr, "%s: open failed: %s\n", path, v ? "out of memory" : err);
        free(rgba);
        taxis_video_close(v, NULL, 0);
        return -1;
    }
    snprintf(codec_out, codec_len, "%s", taxis_video_codec_name(v));
    for (int i = 0; i < n; i++) {
        make_frame(rgba, p->width, p->height, i);
        if (taxis_video_write(v, rgba, err, sizeof err) < 0) {
            fprintf(stderr, "%s: frame %d: %s\n", path, i, err);
            free(rgba);
            taxis_video_close(v, NULL, 0);
            return -1;
        }
    }
    CHECKF(taxis_video_frames(v) == n, "frames %ld", taxis_video_frames(v));
    free(rgba);
    if (taxis_video_close(v, err, sizeof err) < 0) {
        fprintf(stderr, "%s: close: %s\n", path, err);
        return -1;
    }
    return 0;
}

static void encode_one(const char *dir, int w, int h)
{
    char path[1024], note[256], codec[64];
    snprintf(path, sizeof path, "%s/encode_%dx%d.mp4", dir, w, h);
    struct taxis_video_params p = {
        .width = w, .height = h, .fps = FPS, .crf = 20, .preset = "veryfast", .codec = "libx264"
    };
    if (write_movie(path, &p, N_FRAMES, note, sizeof note, codec, sizeof codec) < 0) {
        check_failures++;
        return;
    }
    CHECKF(strcmp(codec, "libx264") == 0, "codec %s", codec);
    CHECKF(note[0] == '\0', "unexpected note: %s", note);

    struct luma_check lc = { .w = w, .h = h };
    struct decoded d;
    if (decode_file(path, &d, check_luma, &lc) < 0) {
        check_failures++;
        return;
    }
    int ew = (w + 1) & ~1, eh = (h + 1) & ~1;
    printf("%dx%d: %d frames, %dx%d, %s, %s, %.3f s; square Y min %.1f, background Y %.1f..%.1f\n", w, h,
           d.frames, d.width, d.height, avcodec_get_name(d.codec),
           av_get_pix_fmt_name(d.pix_fmt) ? av_get_pix_fmt_name(d.pix_fmt) : "?", d.duration_s, lc.sq_min,
           lc.bg_min, lc.bg_max);
    CHECKF(d.frames == N_FRAMES, "decoded %d frames", d.frames);
    CHECKF(d.width == ew && d.height == eh, "size %dx%d, want %dx%d", d.width, d.height, ew, eh);
    CHECKF(d.codec == AV_CODEC_ID_H264, "codec %s", avcodec_get_name(d.codec));
    CHECKF(d.pix_fmt == AV_PIX_FMT_YUV420P, "pixel format %d", d.pix_fmt);
    CHECKF(d.colorspace == AVCOL_SPC_BT709, "colorspace %d", d.colorspace);
    CHECKF(d.color_primaries == AVCOL_PRI_BT709, "primaries %d", d.color_primaries);
    CHECKF(d.color_range == AVCOL_RANGE_MPEG, "range %d", d.color_range);
    CHECKF(d.decode_errors == 0 && d.read_error == 0, "%d decode errors, read error %d", d.decode_errors,
           d.read_error);
    CHECKF(fabs(d.duration_s - (double)N_FRAMES / FPS) < 1e-6, "duration %.6f s", d.duration_s);
    CHECKF(lc.bad_square == 0, "%d frames with a dark square (min Y %.1f)", lc.bad_square, lc.sq_min);
    CHECKF(lc.bad_bg == 0, "%d frames with background Y off BT.709 red (%.1f..%.1f)", lc.bad_bg, lc.bg_min,
           lc.bg_max);
    CHECKF(lc.bad_pad == 0, "%d padded edges differ from their neighbour", lc.bad_pad);
}

static void case_encode(const char *dir)
{
    encode_one(dir, 96, 64);
    encode_one(dir, 97, 63);
}

/* ---- case: SIGKILL mid-run ------------------------------------------------ */

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + ts.tv_nsec * 1e-9;
}

static void case_kill(const char *dir, const char *writer)
{
    char path[1024], fps_s[16];
    snprintf(path, sizeof path, "%s/killed.mp4", dir);
    snprintf(fps_s, sizeof fps_s, "%d", FPS);
    remove(path);

    int fd[2];
    if (pipe(fd) < 0) {
        perror("pipe");
        check_failures++;
        return;
    }
    pid_t pid = fork();
    if (pid < 0) {
        perror("fork");
        check_failures++;
        return;
    }
    if (pid == 0) {
        close(fd[0]);
        dup2(fd[1], STDOUT_FILENO);
        close(fd[1]);
        execl(writer, writer, path, fps_s, (char *)NULL);
        perror(writer);
        _exit(127);
    }
    close(fd[1]);
    FILE *out = fdopen(fd[0], "r");
    long frames = 0, packets = 0, want = FPS * 5 / 2; /* 2.5 s of frames in the file */
    double t0 = now_s();
    char line[128];
    while (packets < want && now_s() - t0 < 30 && fgets(line, sizeof line, out))
        sscanf(line, "%ld %ld", &frames, &packets);
    kill(pid, SIGKILL);
    int wst;
    waitpid(pid, &wst, 0);
    fclose(out);
    CHECKF(WIFSIGNALED(wst) && WTERMSIG(wst) == SIGKILL, "writer did not die of SIGKILL (status %d)", wst);
    CHECKF(packets >= want, "writer reached only %ld packets (%ld frames)", packets, frames);

    struct decoded d;
    if (decode_file(path, &d, NULL, NULL) < 0) {
        check_failures++;
        return;
    }
    char eb[AV_ERROR_MAX_STRING_SIZE];
    printf("killed after %ld frames sent, %ld packets muxed: decoded %d frames (%dx%d %s), "
           "%d decode errors, read error: %s\n",
           frames, packets, d.frames, d.width, d.height, avcodec_get_name(d.codec), d.decode_errors,
           d.read_error ? averr(d.read_error, eb) : "none");
    /* Fragments close on each keyframe (1 s GOP): with >= 2.5 s muxed, the
     * first two seconds are in closed fragments. */
    CHECKF(d.frames >= 2 * FPS, "only %d frames decodable", d.frames);
    CHECKF(d.decode_errors == 0, "%d decode errors", d.decode_errors);
    CHECKF(d.codec == AV_CODEC_ID_H264, "codec %s", avcodec_get_name(d.codec));
}

/* ---- case: encoder fallback ---------------------------------------------- */

static void case_fallback(const char *dir)
{
    char path[1024], note[256] = "x", codec[64];
    snprintf(path, sizeof path, "%s/fallback.mp4", dir);
    struct taxis_video_params p = { .width = 64, .height = 48, .fps = FPS, .codec = "nosuchcodec" };
    if (write_movie(path, &p, N_FRAMES, note, sizeof note, codec, sizeof codec) < 0) {
        check_failures++;
        return;
    }
    printf("fallback: encoder %s; note: %s\n", codec, note);
    CHECKF(strcmp(codec, "nosuchcodec") != 0 && codec[0], "codec '%s'", codec);
    CHECKF(strstr(note, "nosuchcodec") && strstr(note, codec), "note '%s'", note);
    struct decoded d;
    if (decode_file(path, &d, NULL, NULL) < 0) {
        check_failures++;
        return;
    }
    CHECKF(d.frames == N_FRAMES, "decoded %d frames", d.frames);
    CHECKF(d.decode_errors == 0 && d.read_error == 0, "decode errors");
    if (strcmp(codec, "libx264") == 0 || strcmp(codec, "libopenh264") == 0)
        CHECKF(d.codec == AV_CODEC_ID_H264, "codec %s", avcodec_get_name(d.codec));
}

/* ---- case: errors are reported, not crashes ------------------------------- */

static void case_errors(const char *dir)
{
    char err[512] = "", path[1024];
    struct taxis_video_params p = { .width = 64, .height = 48, .fps = 0 };
    snprintf(path, sizeof path, "%s/errors.mp4", dir);
    CHECKF(taxis_video_open(path, &p, NULL, 0, err, sizeof err) == NULL && err[0], "fps 0 accepted");
    printf("fps 0: %s\n", err);

    p.fps = FPS;
    err[0] = '\0';
    CHECKF(taxis_video_open("/nonexistent-dir/x.mp4", &p, NULL, 0, err, sizeof err) == NULL &&
               strstr(err, "/nonexistent-dir/x.mp4"),
           "bad directory: '%s'", err);
    printf("bad directory: %s\n", err);

    err[0] = '\0';
    snprintf(path, sizeof path, "%s/errors.nosuchcontainer", dir);
    CHECKF(taxis_video_open(path, &p, NULL, 0, err, sizeof err) == NULL && err[0], "bad container");
    printf("bad container: %s\n", err);

    snprintf(path, sizeof path, "%s/errors.mp4", dir);
    p.preset = "bogus";
    err[0] = '\0';
    CHECKF(taxis_video_open(path, &p, NULL, 0, err, sizeof err) == NULL && strstr(err, "bogus"),
           "bad preset: '%s'", err);
    printf("bad preset: %s\n", err);
    p.preset = NULL;
    p.crf = 60;
    err[0] = '\0';
    CHECKF(taxis_video_open(path, &p, NULL, 0, err, sizeof err) == NULL && err[0], "crf 60 accepted");
    printf("crf 60: %s\n", err);
    p.crf = 0;

    CHECKF(taxis_video_close(NULL, err, sizeof err) == 0, "close(NULL)");

    /* Open then close at once: an empty but valid movie. */
    snprintf(path, sizeof path, "%s/empty.mp4", dir);
    struct taxis_video *v = taxis_video_open(path, &p, NULL, 0, err, sizeof err);
    CHECKF(v != NULL, "open: %s", err);
    CHECKF(taxis_video_close(v, err, sizeof err) == 0, "close empty: %s", err);
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: test_video encode|kill|fallback|errors OUTDIR [WRITER]\n");
        return 2;
    }
    const char *c = argv[1], *dir = argv[2];
    if (strcmp(c, "encode") == 0) case_encode(dir);
    else if (strcmp(c, "kill") == 0 && argc >= 4) case_kill(dir, argv[3]);
    else if (strcmp(c, "fallback") == 0) case_fallback(dir);
    else if (strcmp(c, "errors") == 0) case_errors(dir);
    else {
        fprintf(stderr, "test_video: unknown case '%s'\n", c);
        return 2;
    }
    if (check_failures) fprintf(stderr, "test_video %s: %d failure(s)\n", c, check_failures);
    else printf("test_video %s: ok\n", c);
    return check_failures ? 1 : 0;
}
