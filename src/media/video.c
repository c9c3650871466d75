/* video: RGBA frames -> BT.709 yuv420p -> H.264 (libx264, with fallbacks) ->
 * fragmented MP4, following FFmpeg's doc/examples/mux.c and encode_video.c. */
#include "video.h"
#include "model/taxis_limits.h"
#include "model/safefile.h"
#include "model/util.h"

#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/avutil.h>
#include <libavutil/crc.h>
#include <libavutil/error.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>

#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#define DEFAULT_CODEC "libx264"
#define DEFAULT_PRESET "ultrafast"
#define DEFAULT_CRF 20
/* mpeg4 fallback: fixed quantiser (2 best .. 31 worst). */
#define MPEG4_QSCALE 4
/* libopenh264 fallback: bits per pixel per frame (it has no CRF). */
#define OPENH264_BPP 0.1

struct taxis_video {
    AVFormatContext *fmt;
    AVCodecContext *enc;
    AVStream *st;
    AVFrame *frame; /* the one reusable yuv420p frame */
    AVPacket *pkt;
    struct SwsContext *sws;
    uint8_t *pad;                     /* even-sized RGBA copy, only for odd input sizes */
    int in_w, in_h;                   /* caller's size */
    int w, h;                         /* encoded (even) size */
    int64_t next_pts;                 /* in tb, one tick a frame */
    AVRational tb;                    /* 1/fps, the encoders' time base */
    int gop;                          /* frames a GOP (fps) */
    struct taxis_video_params params; /* to open each GOP's encoder */
    char preset[32], codec[32];
    long packets;
    int header_written;
    int flushed; /* NULL frame sent */
    double convert_ms, encode_ms;
    char codec_name[64];
    /* the CRC-32 of the packets so far (packet_crc), and its value at the
     * end of each GOP: gop_crc[k] covers the first (k + 1) * gop frames */
    uint32_t crc;
    uint32_t *gop_crc;
    long ngops, gop_cap;
};

/* crc on with the packet's NAL units, each less its start code and the
 * zero bytes before the next: the same for the encoder's Annex B packets
 * and for the ones a resume reads back from the MP4 (length-prefixed
 * there, given start codes again, perhaps of another length). Data with
 * no start code (MPEG-4 part 2 passes unchanged) is covered whole. */
static uint32_t packet_crc(uint32_t crc, const uint8_t *d, size_t n)
{
    const AVCRC *table = av_crc_get_table(AV_CRC_32_IEEE_LE);
    size_t i = 0;
    while (i < n) {
        size_t j = i;
        while (j < n && d[j] == 0) j++;
        if (j < n && d[j] == 1 && j - i >= 2) i = j + 1; /* a start code */
        size_t k = i;
        while (k + 2 < n && !(d[k] == 0 && d[k + 1] == 0 && d[k + 2] == 1)) k++;
        const size_t end = k + 2 < n ? k : n;
        size_t e = end;
        while (e > i && d[e - 1] == 0) e--;
        crc = av_crc(table, crc, d + i, e - i);
        i = end > i ? end : n;
    }
    return crc;
}

/* The end of a GOP: the CRC so far kept for it. 0, or -1 out of memory. */
static int keep_gop_crc(struct taxis_video *v)
{
    if (v->ngops == v->gop_cap) {
        const long cap = v->gop_cap ? 2 * v->gop_cap : 64;
        uint32_t *g = realloc(v->gop_crc, (size_t)cap * sizeof *g);
        if (!g) return -1;
        v->gop_crc = g;
        v->gop_cap = cap;
    }
    v->gop_crc[v->ngops++] = v->crc;
    return 0;
}

int taxis_video_crc(const struct taxis_video *v, long frames, uint32_t *crc)
{
    if (!v || frames <= 0 || frames % v->gop != 0 || frames / v->gop > v->ngops) return -1;
    *crc = v->gop_crc[frames / v->gop - 1];
    return 0;
}

/* av_err2str uses a compound literal in a macro argument; this is the same in
 * plain C11 with a caller-owned buffer. */
static const char *averr(int code, char buf[AV_ERROR_MAX_STRING_SIZE])
{
    return av_make_error_string(buf, AV_ERROR_MAX_STRING_SIZE, code);
}

static void seterr(char *err, size_t errlen, const char *fmt, ...)
{
    va_list ap;
    if (!err || errlen == 0) return;
    va_start(ap, fmt);
    vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
}

/* err = "what: libav's message" */
static void seterr_av(char *err, size_t errlen, int code, const char *what)
{
    char buf[AV_ERROR_MAX_STRING_SIZE];
    seterr(err, errlen, "%s: %s", what, averr(code, buf));
}

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

static void quiet_libav(void)
{
    const char *lv = getenv("TAXIS_AV_LOG");
    if (!lv) {
        av_log_set_level(AV_LOG_ERROR);
        return;
    }
    char *end;
    long n = strtol(lv, &end, 10);
    if (end != lv && *end == '\0') av_log_set_level((int)n);
}

/* Configure and open one encoder into v->enc. Returns 0, or an AVERROR with
 * why filled; v->enc is NULL on failure. */
static int open_encoder(struct taxis_video *v, const char *name, const struct taxis_video_params *p,
                        char *why, size_t whylen)
{
    char eb[AV_ERROR_MAX_STRING_SIZE];
    const AVCodec *codec = avcodec_find_encoder_by_name(name);
    int ret;

    if (!codec) {
        seterr(why, whylen, "encoder '%s' is not available in this libavcodec", name);
        return AVERROR_ENCODER_NOT_FOUND;
    }
    if (codec->type != AVMEDIA_TYPE_VIDEO) {
        seterr(why, whylen, "'%s' is not a video encoder", name);
        return AVERROR(EINVAL);
    }
    AVCodecContext *c = avcodec_alloc_context3(codec);
    if (!c) {
        seterr(why, whylen, "encoder '%s': out of memory", name);
        return AVERROR(ENOMEM);
    }
    c->width = v->w;
    c->height = v->h;
    c->time_base = (AVRational){ 1, p->fps };
    c->framerate = (AVRational){ p->fps, 1 };
    c->sample_aspect_ratio = (AVRational){ 1, 1 };
    c->pix_fmt = AV_PIX_FMT_YUV420P;
    c->gop_size = p->fps; /* 1 s GOP = 1 s fragments (x264 defaults to 250) */
    c->color_range = AVCOL_RANGE_MPEG;
    c->color_primaries = AVCOL_PRI_BT709;
    c->color_trc = AVCOL_TRC_BT709;
    c->colorspace = AVCOL_SPC_BT709;
    /* a fixed count unless the caller asks for libavcodec's own choice
     * (video.h: the output depends on it) */
    c->thread_count = p->threads > 0 ? p->threads : p->threads < 0 ? 0 : TAXIS_VIDEO_THREADS;
    if (v->fmt->oformat->flags & AVFMT_GLOBALHEADER) c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;

    ret = 0;
    if (strcmp(name, "libx264") == 0) {
        char crf[16];
        snprintf(crf, sizeof crf, "%d", p->crf > 0 ? p->crf : DEFAULT_CRF);
        const char *preset = p->preset ? p->preset : DEFAULT_PRESET;
        if ((ret = av_opt_set(c->priv_data, "preset", preset, 0)) < 0)
            seterr(why, whylen, "libx264: preset '%s': %s", preset, averr(ret, eb));
        else if ((ret = av_opt_set(c->priv_data, "crf", crf, 0)) < 0)
            seterr(why, whylen, "libx264: crf %s: %s", crf, averr(ret, eb));
    } else if (strcmp(name, "libx265") == 0 && !getenv("TAXIS_AV_LOG")) {
        /* x265 logs to stderr itself, not through av_log. */
        av_opt_set(c->priv_data, "x265-params", "log-level=error", 0);
    } else if (strcmp(name, "mpeg4") == 0) {
        c->flags |= AV_CODEC_FLAG_QSCALE;
        c->global_quality = FF_QP2LAMBDA * MPEG4_QSCALE;
    } else if (strcmp(name, "libopenh264") == 0) {
        c->bit_rate = (int64_t)(OPENH264_BPP * v->w * v->h * p->fps);
    }
    if (ret >= 0 && (ret = avcodec_open2(c, codec, NULL)) < 0)
        seterr(why, whylen, "encoder '%s' failed to open: %s", name, averr(ret, eb));
    if (ret < 0) {
        avcodec_free_context(&c);
        return ret;
    }
    v->enc = c;
    snprintf(v->codec_name, sizeof v->codec_name, "%s", codec->name);
    return 0;
}

/* x264's presets (x264_preset_names, without depending on x264.h): a typo
 * is the caller's error, not a reason to fall back to another encoder. */
static int x264_preset_known(const char *preset)
{
    static const char *const names[] = { "ultrafast", "superfast", "veryfast", "faster",   "fast",
                                         "medium",    "slow",      "slower",   "veryslow", "placebo" };
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
        if (strcmp(preset, names[i]) == 0) return 1;
    return 0;
}

/* Try the requested encoder, then libx264, libopenh264, mpeg4. */
static int open_some_encoder(struct taxis_video *v, const struct taxis_video_params *p, char *note,
                             size_t notelen, char *err, size_t errlen)
{
    const char *wanted = p->codec && *p->codec ? p->codec : DEFAULT_CODEC;
    const char *order[] = { wanted, "libx264", "libopenh264", "mpeg4" };
    char first_why[256] = "", why[256], all[1024] = "";

    if (p->crf < 0 || p->crf > 51) {
        seterr(err, errlen, "video: crf %d is outside 1..51 (0 = default %d)", p->crf, DEFAULT_CRF);
        return -1;
    }
    if (p->preset && !x264_preset_known(p->preset)) {
        seterr(err, errlen,
               "video: unknown x264 preset '%s' (ultrafast, superfast, veryfast, faster, fast, "
               "medium, slow, slower, veryslow, placebo)",
               p->preset);
        return -1;
    }

    for (size_t i = 0; i < sizeof order / sizeof order[0]; i++) {
        int dup = 0;
        for (size_t j = 0; j < i; j++) dup |= strcmp(order[i], order[j]) == 0;
        if (dup) continue;
        why[0] = '\0';
        if (open_encoder(v, order[i], p, why, sizeof why) == 0) {
            if (i > 0 && note && notelen)
                snprintf(note, notelen, "video: %s; using %s instead%s.", first_why, v->codec_name,
                         strcmp(v->codec_name, "mpeg4") == 0 ? " (MPEG-4 Part 2, not H.264)" : "");
            return 0;
        }
        if (i == 0) snprintf(first_why, sizeof first_why, "%s", why);
        size_t n = strlen(all);
        snprintf(all + n, sizeof all - n, "%s%s", n ? "; " : "", why);
    }
    seterr(err, errlen, "no usable video encoder (%s)", all);
    return -1;
}

static void video_free(struct taxis_video *v)
{
    if (!v) return;
    if (v->fmt && !(v->fmt->oformat->flags & AVFMT_NOFILE)) avio_closep(&v->fmt->pb);
    avformat_free_context(v->fmt);
    avcodec_free_context(&v->enc);
    av_frame_free(&v->frame);
    av_packet_free(&v->pkt);
    sws_freeContext(v->sws);
    free(v->pad);
    free(v->gop_crc);
    free(v);
}

static int mux_packet(struct taxis_video *v, AVPacket *pkt, char *err, size_t errlen);

/* A movie's state before anything is opened: the sizes (even, for
 * yuv420p), the time base 1/fps, a GOP a second, the caller's parameters
 * with the preset and codec copied in. */
static struct taxis_video *video_new(const struct taxis_video_params *p)
{
    struct taxis_video *v = calloc(1, sizeof *v);
    if (!v) return NULL;
    v->in_w = p->width;
    v->in_h = p->height;
    v->w = (p->width + 1) & ~1;
    v->h = (p->height + 1) & ~1;
    v->tb = (AVRational){ 1, p->fps };
    v->gop = p->fps;
    v->params = *p;
    snprintf(v->preset, sizeof v->preset, "%s", p->preset ? p->preset : DEFAULT_PRESET);
    snprintf(v->codec, sizeof v->codec, "%s", p->codec && *p->codec ? p->codec : DEFAULT_CODEC);
    v->params.preset = v->preset;
    v->params.codec = v->codec;
    return v;
}

/* The stream, with the encoder's time base, rate and parameters. */
static int add_stream(struct taxis_video *v, const char *path, char *err, size_t errlen)
{
    int ret;
    v->st = avformat_new_stream(v->fmt, NULL);
    if (!v->st) {
        seterr(err, errlen, "%s: cannot add a stream", path);
        return -1;
    }
    v->st->time_base = v->enc->time_base;
    v->st->avg_frame_rate = v->enc->framerate;
    if ((ret = avcodec_parameters_from_context(v->st->codecpar, v->enc)) < 0) {
        seterr_av(err, errlen, ret, "video: stream parameters");
        return -1;
    }
    return 0;
}

/* The one reusable frame, tagged as the encoder is, the packet, and the
 * even-sized copy odd input sizes need. */
static int alloc_frame(struct taxis_video *v, char *err, size_t errlen)
{
    int ret;
    v->frame = av_frame_alloc();
    v->pkt = av_packet_alloc();
    if (!v->frame || !v->pkt) {
        seterr(err, errlen, "video: out of memory");
        return -1;
    }
    v->frame->format = v->enc->pix_fmt;
    v->frame->width = v->w;
    v->frame->height = v->h;
    v->frame->color_range = v->enc->color_range;
    v->frame->color_primaries = v->enc->color_primaries;
    v->frame->color_trc = v->enc->color_trc;
    v->frame->colorspace = v->enc->colorspace;
    if ((ret = av_frame_get_buffer(v->frame, 0)) < 0) {
        seterr_av(err, errlen, ret, "video: frame buffer");
        return -1;
    }
    if (v->w != v->in_w || v->h != v->in_h) {
        v->pad = taxis_malloc2((size_t)v->w * v->h, 4);
        if (!v->pad) {
            seterr(err, errlen, "video: out of memory");
            return -1;
        }
    }
    return 0;
}

/* The RGBA -> yuv420p converter. */
static int open_converter(struct taxis_video *v, char *err, size_t errlen)
{
    /* Same size in and out: swscale only converts and subsamples chroma.
     * SWS_FULL_CHR_H_INP computes chroma at every pixel (in swscale's SIMD
     * input code) and SWS_AREA then averages each 2x2 block. The default
     * instead takes chroma from pixel pairs in scalar C and filters them
     * bilinearly: slower, and farther from the exact 2x2 mean
     * (bench/HISTORY.md has the figures). */
    v->sws = sws_getContext(v->w, v->h, AV_PIX_FMT_RGBA, v->w, v->h, AV_PIX_FMT_YUV420P,
                            SWS_AREA | SWS_FULL_CHR_H_INP, NULL, NULL, NULL);
    if (!v->sws) {
        seterr(err, errlen, "video: cannot create the RGBA -> yuv420p converter");
        return -1;
    }
    /* swscale defaults to BT.601: convert with BT.709, full-range RGB in,
     * limited-range YUV out, matching the stream's tags. */
    int ret = sws_setColorspaceDetails(v->sws, sws_getCoefficients(SWS_CS_ITU709), 1,
                                       sws_getCoefficients(SWS_CS_ITU709), 0, 0, 1 << 16, 1 << 16);
    if (ret < 0) {
        seterr(err, errlen, "video: swscale refused BT.709 colour details");
        return -1;
    }
    return 0;
}

/* The file opened and the header written. */
static int write_header(struct taxis_video *v, const char *path, char *err, size_t errlen)
{
    AVDictionary *opts = NULL;
    int ret;
    if (!(v->fmt->oformat->flags & AVFMT_NOFILE)) {
        /* the file made afresh, never through a link left at its name;
         * "file:" so that a folder named like a protocol ("tcp:...") is a
         * folder */
        const int fd = taxis_create_fresh(path);
        if (fd < 0) {
            seterr(err, errlen, "%s: cannot create: %s", path, strerror(errno));
            return -1;
        }
        close(fd);
        char url[1300];
        snprintf(url, sizeof url, "file:%s", path);
        if ((ret = avio_open(&v->fmt->pb, url, AVIO_FLAG_WRITE)) < 0) {
            seterr_av(err, errlen, ret, path);
            return -1;
        }
    }
    /* Fragmented MP4, one fragment per keyframe (1 s GOP), each flushed as
     * it closes: the file is playable mid-run and after a kill. */
    av_dict_set(&opts, "movflags", "frag_keyframe+empty_moov+default_base_moof", 0);
    av_dict_set(&opts, "flush_packets", "1", 0);
    if ((ret = avformat_write_header(v->fmt, &opts)) < 0) {
        seterr_av(err, errlen, ret, "video: writing the header");
        av_dict_free(&opts);
        return -1;
    }
    v->header_written = 1;
    if (av_dict_count(opts) > 0) {
        const AVDictionaryEntry *e = av_dict_get(opts, "", NULL, AV_DICT_IGNORE_SUFFIX);
        seterr(err, errlen, "video: muxer ignored option '%s'", e ? e->key : "?");
        av_dict_free(&opts);
        return -1;
    }
    av_dict_free(&opts);
    return 0;
}

/* Open a movie written to path, in the container that `name` implies. */
static struct taxis_video *video_open_at(const char *path, const char *name,
                                         const struct taxis_video_params *p, char *note, size_t notelen,
                                         char *err, size_t errlen)
{
    char eb[AV_ERROR_MAX_STRING_SIZE];
    struct taxis_video *v = NULL;
    int ret;

    if (note && notelen) note[0] = '\0';
    quiet_libav();
    if (!path || !p || p->width <= 0 || p->height <= 0 || p->fps <= 0) {
        seterr(err, errlen, "video: invalid parameters (size %dx%d, fps %d)", p ? p->width : 0,
               p ? p->height : 0, p ? p->fps : 0);
        return NULL;
    }
    v = video_new(p);
    if (!v) {
        seterr(err, errlen, "video: out of memory");
        return NULL;
    }
    ret = avformat_alloc_output_context2(&v->fmt, av_guess_format(NULL, name, NULL), NULL, path);
    if (ret < 0 || !v->fmt) {
        seterr(err, errlen, "%s: cannot deduce a container from the name: %s", path,
               averr(ret < 0 ? ret : AVERROR_MUXER_NOT_FOUND, eb));
        goto end;
    }
    if (open_some_encoder(v, p, note, notelen, err, errlen) < 0) goto end;
    if (add_stream(v, path, err, errlen) < 0) goto end;
    if (alloc_frame(v, err, errlen) < 0) goto end;
    if (open_converter(v, err, errlen) < 0) goto end;
    if (write_header(v, path, err, errlen) < 0) goto end;
    return v;

end:
    video_free(v);
    return NULL;
}

struct taxis_video *taxis_video_open(const char *path, const struct taxis_video_params *p, char *note,
                                     size_t notelen, char *err, size_t errlen)
{
    return video_open_at(path, path, p, note, notelen, err, errlen);
}

/* An H.264 sample as the demuxer gives it (NAL units behind big-endian
 * lengths of `size` bytes, avcC) back into the Annex B start codes the
 * encoder gave the muxer, which turns them into lengths again: the muxer
 * then writes the very bytes it wrote the first time. 0, or -1 malformed. */
static int avcc_to_annexb(AVPacket *pkt, int size)
{
    AVPacket *out = av_packet_alloc();
    if (!out || av_new_packet(out, pkt->size + 4 * (pkt->size / (size + 1) + 1)) < 0) {
        av_packet_free(&out);
        return -1;
    }
    const uint8_t *p = pkt->data, *end = pkt->data + pkt->size;
    uint8_t *q = out->data;
    while (p < end) {
        if (end - p < size) goto bad;
        uint32_t len = 0;
        for (int k = 0; k < size; k++) len = len << 8 | *p++;
        if (len > (uint32_t)(end - p)) goto bad;
        static const uint8_t code[4] = { 0, 0, 0, 1 };
        memcpy(q, code, 4);
        memcpy(q + 4, p, len);
        q += 4 + len;
        p += len;
    }
    out->size = (int)(q - out->data);
    if (av_packet_copy_props(out, pkt) < 0) goto bad;
    av_packet_unref(pkt);
    av_packet_move_ref(pkt, out);
    av_packet_free(&out);
    return 0;
bad:
    av_packet_free(&out);
    return -1;
}

/* Copy the first `frames` packets of the movie `from` into v, each GOP's
 * fragment closed as the encoding closed it. 0, or -1 with err. */
static int remux(struct taxis_video *v, const char *from, long frames, char *err, size_t errlen)
{
    AVFormatContext *in = NULL;
    char url[1300];
    snprintf(url, sizeof url, "file:%s", from);
    /* the movie a resume keeps: a regular file (a FIFO would block) */
    const int fd = taxis_open_regular(from, O_RDONLY);
    if (fd < 0) {
        seterr(err, errlen, "%s: cannot open: %s", from, taxis_open_why(errno));
        return -1;
    }
    close(fd);
    int ret = avformat_open_input(&in, url, NULL, NULL);
    if (ret < 0) {
        seterr_av(err, errlen, ret, from);
        return -1;
    }
    int rc = -1, length_size = 0;
    const AVStream *ist = in->nb_streams == 1 ? in->streams[0] : NULL;
    const AVCodecParameters *op = v->st->codecpar;
    if (!ist || ist->codecpar->codec_id != op->codec_id || ist->codecpar->width != op->width ||
        ist->codecpar->height != op->height) {
        seterr(err, errlen, "%s: not the movie of this run (another codec, size or stream count)", from);
        goto end;
    }
    /* the muxer converts the encoder's start codes only where the
     * encoder's extradata is in Annex B form */
    if (op->codec_id == AV_CODEC_ID_H264 && op->extradata_size > 0 && op->extradata[0] != 1) {
        if (ist->codecpar->extradata_size < 5 || ist->codecpar->extradata[0] != 1) {
            seterr(err, errlen, "%s: no avcC record in the movie", from);
            goto end;
        }
        length_size = (ist->codecpar->extradata[4] & 3) + 1;
    }
    AVPacket *pkt = v->pkt;
    for (long k = 0; k < frames; k++) {
        if ((ret = av_read_frame(in, pkt)) < 0) {
            seterr(err, errlen, "%s: holds %ld frames, the checkpoint needs %ld", from, k, frames);
            goto end;
        }
        av_packet_rescale_ts(pkt, ist->time_base, v->tb);
        if (length_size && avcc_to_annexb(pkt, length_size) != 0) {
            av_packet_unref(pkt);
            seterr(err, errlen, "%s: frame %ld is not a well-formed H.264 sample", from, k);
            goto end;
        }
        if (mux_packet(v, pkt, err, errlen) != 0) goto end;
        if ((k + 1) % v->gop == 0) {
            if (keep_gop_crc(v) != 0) {
                seterr(err, errlen, "video: out of memory");
                goto end;
            }
            if ((ret = av_write_frame(v->fmt, NULL)) < 0) {
                seterr_av(err, errlen, ret, "video: closing a fragment");
                goto end;
            }
            avio_flush(v->fmt->pb);
        }
    }
    v->next_pts = frames;
    rc = 0;
end:
    avformat_close_input(&in);
    return rc;
}

struct taxis_video *taxis_video_resume(const char *path, const struct taxis_video_params *p, long frames,
                                       long crc, char *note, size_t notelen, char *err, size_t errlen)
{
    char tmp[TAXIS_FILE_MAX];
    snprintf(tmp, sizeof tmp, "%s.resume", path);
    if (p->fps <= 0 || frames < 0 || frames % p->fps != 0) {
        seterr(err, errlen, "video: resume at frame %ld, not at the end of a GOP of %d", frames, p->fps);
        return NULL;
    }
    struct taxis_video *v = video_open_at(tmp, path, p, note, notelen, err, errlen);
    if (!v) return NULL;
    uint32_t kept;
    int rc = remux(v, path, frames, err, errlen);
    if (rc == 0 && crc >= 0 && frames > 0 &&
        (taxis_video_crc(v, frames, &kept) != 0 || kept != (uint32_t)crc)) {
        seterr(
            err, errlen,
            "%s: not the movie of this run (its first %ld frames are not the ones its checkpoint recorded)",
            path, frames);
        rc = -1;
    }
    if (rc == 0 && rename(tmp, path) != 0) {
        seterr(err, errlen, "%s: cannot rename to %s", tmp, path);
        rc = -1;
    }
    if (rc != 0) {
        v->flushed = 1; /* no trailer for a file that goes */
        video_free(v);
        remove(tmp);
        return NULL;
    }
    return v;
}

/* One packet (pts, dts in v->tb) to the muxer, as the frame's duration. */
static int mux_packet(struct taxis_video *v, AVPacket *pkt, char *err, size_t errlen)
{
    pkt->duration = 1; /* one tick of 1/fps, rescaled below */
    av_packet_rescale_ts(pkt, v->tb, v->st->time_base);
    pkt->stream_index = v->st->index;
    v->crc = packet_crc(v->crc, pkt->data, (size_t)pkt->size);
    int ret = av_interleaved_write_frame(v->fmt, pkt); /* takes the packet's reference */
    if (ret < 0) {
        seterr_av(err, errlen, ret, "video: writing a packet");
        return -1;
    }
    v->packets++;
    return 0;
}

/* Send frame (NULL = flush) and mux every packet the encoder has ready. */
static int encode(struct taxis_video *v, AVFrame *frame, char *err, size_t errlen)
{
    int ret = avcodec_send_frame(v->enc, frame);
    if (ret < 0) {
        seterr_av(err, errlen, ret,
                  frame ? "video: sending a frame to the encoder" : "video: flushing the encoder");
        return -1;
    }
    for (;;) {
        ret = avcodec_receive_packet(v->enc, v->pkt);
        if (ret == AVERROR(EAGAIN) || ret == AVERROR_EOF) return 0;
        if (ret < 0) {
            seterr_av(err, errlen, ret, "video: encoding");
            return -1;
        }
        if (mux_packet(v, v->pkt, err, errlen) != 0) return -1;
    }
}

/* The end of a GOP: the encoder drained and closed, the fragment written
 * and flushed to the file. The next frame opens a fresh encoder, so that
 * a GOP's bytes depend on its frames alone (the rate control carries
 * nothing over): a run resumed at a GOP boundary (taxis_video_resume)
 * encodes the next ones exactly as the run that never stopped. */
static int end_gop(struct taxis_video *v, char *err, size_t errlen)
{
    int rc = encode(v, NULL, err, errlen);
    avcodec_free_context(&v->enc);
    if (rc == 0 && keep_gop_crc(v) != 0) {
        seterr(err, errlen, "video: out of memory");
        rc = -1;
    }
    int ret = av_write_frame(v->fmt, NULL);
    if (ret < 0 && rc == 0) {
        seterr_av(err, errlen, ret, "video: closing a fragment");
        rc = -1;
    }
    avio_flush(v->fmt->pb);
    return rc;
}

/* RGBA into the padded buffer, replicating the last column and row. */
static const uint8_t *pad_rgba(struct taxis_video *v, const uint8_t *rgba)
{
    size_t in_stride = (size_t)v->in_w * 4, stride = (size_t)v->w * 4;
    for (int y = 0; y < v->h; y++) {
        int sy = y < v->in_h ? y : v->in_h - 1;
        uint8_t *row = v->pad + y * stride;
        memcpy(row, rgba + sy * in_stride, in_stride);
        if (v->w > v->in_w) memcpy(row + in_stride, row + in_stride - 4, 4);
    }
    return v->pad;
}

int taxis_video_write(struct taxis_video *v, const uint8_t *rgba, char *err, size_t errlen)
{
    char eb[AV_ERROR_MAX_STRING_SIZE];
    int ret;

    if (!v || !rgba || v->flushed) {
        seterr(err, errlen, "video: write on a %s movie", v ? "closed" : "NULL");
        return -1;
    }
    double t0 = now_ms();
    /* The encoder may still hold a reference to the last frame's buffers. */
    if ((ret = av_frame_make_writable(v->frame)) < 0) {
        seterr(err, errlen, "video: frame not writable: %s", averr(ret, eb));
        return -1;
    }
    const uint8_t *src = v->pad ? pad_rgba(v, rgba) : rgba;
    const uint8_t *const planes[1] = { src };
    const int strides[1] = { v->w * 4 };
    ret = sws_scale(v->sws, planes, strides, 0, v->h, v->frame->data, v->frame->linesize);
    if (ret != v->h) {
        seterr(err, errlen, "video: colour conversion returned %d rows of %d", ret, v->h);
        return -1;
    }
    v->frame->pts = v->next_pts++;
    double t1 = now_ms();
    char why[256];
    if (!v->enc && open_encoder(v, v->codec_name, &v->params, why, sizeof why) < 0) {
        seterr(err, errlen, "video: %s", why);
        return -1;
    }
    ret = encode(v, v->frame, err, errlen);
    if (ret == 0 && v->next_pts % v->gop == 0) ret = end_gop(v, err, errlen);
    double t2 = now_ms();
    v->convert_ms = t1 - t0;
    v->encode_ms = t2 - t1;
    return ret;
}

int taxis_video_close(struct taxis_video *v, char *err, size_t errlen)
{
    char eb[AV_ERROR_MAX_STRING_SIZE];
    int status = 0, ret;

    if (!v) return 0;
    if (v->header_written) {
        if (!v->flushed) {
            v->flushed = 1;
            if (v->enc && encode(v, NULL, err, errlen) < 0) status = -1;
        }
        /* The trailer is written even after an encode error: it closes the
         * last fragment and what was muxed before stays playable. */
        if ((ret = av_write_trailer(v->fmt)) < 0) {
            if (status == 0) seterr(err, errlen, "video: writing the trailer: %s", averr(ret, eb));
            status = -1;
        }
    }
    if (v->fmt && v->fmt->pb && !(v->fmt->oformat->flags & AVFMT_NOFILE)) {
        if ((ret = avio_closep(&v->fmt->pb)) < 0 && status == 0) {
            seterr(err, errlen, "video: closing the file: %s", averr(ret, eb));
            status = -1;
        }
    }
    video_free(v);
    return status;
}

const char *taxis_video_codec_name(const struct taxis_video *v) { return v ? v->codec_name : ""; }

long taxis_video_frames(const struct taxis_video *v) { return v ? (long)v->next_pts : 0; }

long taxis_video_packets(const struct taxis_video *v) { return v ? v->packets : 0; }

void taxis_video_size(const struct taxis_video *v, int *width, int *height)
{
    if (width) *width = v ? v->w : 0;
    if (height) *height = v ? v->h : 0;
}

void taxis_video_last_timing(const struct taxis_video *v, double *convert_ms, double *encode_ms)
{
    if (convert_ms) *convert_ms = v ? v->convert_ms : 0;
    if (encode_ms) *encode_ms = v ? v->encode_ms : 0;
}
