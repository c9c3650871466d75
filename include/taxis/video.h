/* video: in-process H.264 encoding of RGBA frames into a fragmented MP4
 * (libavcodec/libavformat/libswscale), playable even if the run is killed. */
#ifndef TAXIS_VIDEO_H
#define TAXIS_VIDEO_H

#include <stddef.h>
#include <stdint.h>

struct taxis_video;

struct taxis_video_params {
    int width, height;          /* frame size (odd sizes are padded to even) */
    int fps;                    /* frames per second */
    int crf;                    /* quality, x264 CRF (0-51) */
    const char *preset;         /* x264 preset, e.g. "veryfast" */
    const char *codec;          /* encoder name, e.g. "libx264"; fallback if absent */
};

/* Open path for writing. On fallback to another encoder, *note (may be NULL)
 * receives a message to show the user. Returns NULL with err filled. */
struct taxis_video *taxis_video_open(const char *path, const struct taxis_video_params *p,
                                     char *note, size_t notelen, char *err, size_t errlen);
/* Encode one frame: RGBA, stride width*4, row 0 at the top. Returns 0 or -1. */
int taxis_video_write(struct taxis_video *v, const uint8_t *rgba, char *err, size_t errlen);
/* Flush and write the trailer. Returns 0 or -1. Frees v in any case. */
int taxis_video_close(struct taxis_video *v, char *err, size_t errlen);
const char *taxis_video_codec_name(const struct taxis_video *v);
long taxis_video_frames(const struct taxis_video *v);

#endif
