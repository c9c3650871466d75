/* video: in-process H.264 encoding of RGBA frames into a fragmented MP4
 * (libavcodec/libavformat/libswscale), playable even if the run is killed. */
#ifndef TAXIS_VIDEO_H
#define TAXIS_VIDEO_H

#include <stddef.h>
#include <stdint.h>

/*
 * The movie is written directly to its final name, not to a temporary name
 * renamed at the end: it is a fragmented MP4 (one fragment per 1 s GOP,
 * flushed to disk as soon as it closes), so a reader can play it while the
 * run goes on, and a run killed outright (SIGKILL, power loss) still leaves
 * every closed fragment decodable; only the last, open second is lost.
 *
 * Each GOP is encoded by an encoder of its own, opened at its first frame
 * and drained and closed at its last: a GOP's bytes depend on its frames
 * and the parameters only, which is what lets a resumed run
 * (taxis_video_resume) write the same file as one that never stopped.
 *
 * Threads: x264's output depends on its thread count (each frame thread
 * sees less of the frames before it, in motion search and rate control),
 * and libavcodec's automatic count follows the cores the process may use.
 * So the encoder runs TAXIS_VIDEO_THREADS threads unless told otherwise:
 * the movie is then the same bytes on any machine, under any CPU affinity
 * and for any simulation thread count, as the copied GOPs of a resumed
 * run need. (docs/OUTPUT.md has the encode speeds that chose it.)
 *
 * Colour: input is sRGB RGBA; it is converted with BT.709 coefficients to
 * limited-range ("tv") yuv420p and the stream is tagged BT.709 accordingly.
 *
 * Odd sizes: yuv420p needs an even width and height, so an odd frame is
 * padded by replicating its last column and/or row (no scaling); the encoded
 * size is the even size (97x63 -> 98x64).
 *
 * Encoder choice: params.codec (default "libx264"); if it is absent or fails
 * to open, then libx264, libopenh264 and mpeg4 are tried in that order, and
 * *note says which one was used instead and why. mpeg4 is MPEG-4 Part 2, not
 * H.264: the note says so.
 *
 * libav's own logging is set to AV_LOG_ERROR unless TAXIS_AV_LOG is set in
 * the environment (a number sets that av_log level, anything else leaves
 * libav's default).
 *
 * Signals: none of these functions is async-signal-safe. On SIGINT/SIGTERM
 * the caller's handler should only set a flag; the normal end of the run
 * then calls taxis_video_close(), which flushes the encoder and writes the
 * trailer, even after a failed taxis_video_write().
 */

struct taxis_video;

struct taxis_video_params {
    int width, height;  /* frame size (odd sizes are padded to even) */
    int fps;            /* frames per second (> 0); also the GOP length (1 s) */
    int crf;            /* quality, x264 CRF (1-51, else an error); 0 = default 20 (lossless
                                   would need High 4:4:4, which players refuse) */
    const char *preset; /* x264 preset, e.g. "veryfast"; NULL = "ultrafast"; an
                                   unknown name is an error (no fallback) */
    const char *codec;  /* encoder name, e.g. "libx264"; NULL = "libx264"; fallback if absent */
    int threads;        /* encoder threads; 0 = TAXIS_VIDEO_THREADS; -1 = libavcodec's
                                   choice from the cores (the bytes then depend on the machine) */
};

#define TAXIS_VIDEO_THREADS 4

/* Open path for writing. On fallback to another encoder, *note (may be NULL)
 * receives a message to show the user (empty string otherwise). Returns NULL
 * with err filled. */
struct taxis_video *taxis_video_open(const char *path, const struct taxis_video_params *p, char *note,
                                     size_t notelen, char *err, size_t errlen);
/* Go on with the movie at path, written by taxis_video_open with the same
 * params: its first `frames` frames (a whole number of GOPs) are copied,
 * not re-encoded, into path.resume, which then replaces path and takes the
 * next frames. As every GOP has an encoder of its own, the file ends as
 * the one written without a stop, byte for byte. crc (>= 0): what
 * taxis_video_crc said of those frames when they were written; -1: not
 * known. NULL with err if the movie holds fewer frames or is not this
 * run's -- another codec or size, or packets of another CRC (path is left
 * as it was). */
struct taxis_video *taxis_video_resume(const char *path, const struct taxis_video_params *p, long frames,
                                       long crc, char *note, size_t notelen, char *err, size_t errlen);
/* The CRC-32 of the movie's packets of its first `frames` frames (a whole
 * number of GOPs it has closed, encoded or copied), their NAL units less
 * their start codes: the same bits whatever the threads' timing, and the
 * same for a movie resumed and one that never stopped. 0, or -1 when the
 * movie has not closed those GOPs. Not while a frame is being written. */
int taxis_video_crc(const struct taxis_video *v, long frames, uint32_t *crc);
/* Encode one frame: RGBA, stride width*4, row 0 at the top. Returns 0 or -1. */
int taxis_video_write(struct taxis_video *v, const uint8_t *rgba, char *err, size_t errlen);
/* Flush and write the trailer. Returns 0 or -1. Frees v in any case; NULL is
 * a no-op returning 0. */
int taxis_video_close(struct taxis_video *v, char *err, size_t errlen);
/* Name of the encoder actually in use ("libx264", "mpeg4", ...). */
const char *taxis_video_codec_name(const struct taxis_video *v);
/* Frames accepted by taxis_video_write so far. */
long taxis_video_frames(const struct taxis_video *v);
/* Packets (encoded frames) handed to the muxer so far; lags the frames
 * accepted by the encoder's delay (lookahead, B-frames, frame threads). */
long taxis_video_packets(const struct taxis_video *v);
/* Encoded size (the even-padded size). */
void taxis_video_size(const struct taxis_video *v, int *width, int *height);
/* Wall time of the last taxis_video_write, split into colour conversion
 * (padding + sws_scale) and encode+mux (send_frame, receive_packet, write). */
void taxis_video_last_timing(const struct taxis_video *v, double *convert_ms, double *encode_ms);

#endif
