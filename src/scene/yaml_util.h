/* yaml_util: what every YAML file taxis reads or writes goes through.
 * Reading: the checks a file passes before libyaml builds its document --
 * a bounded size, text (no NUL byte, valid UTF-8), one document, a bounded
 * nesting depth -- so that no file, however hostile, costs more to refuse
 * than a legal one costs to read. Writing: libyaml's emitter, which quotes
 * and escapes whatever YAML would read back differently (controls, U+0085,
 * U+2028, a BOM, "null", "yes", ...), so that a written file reads back as
 * it was. The scene (scene_yaml.c, scene_write.c) and the sweep file
 * (src/sweep/sweepfile.c) share them. */
#ifndef TAXIS_YAML_UTIL_H
#define TAXIS_YAML_UTIL_H

#include <stddef.h>
#include <stdio.h>

#include <yaml.h>

/* What is wrong with a file: its line (0: the file as a whole), the key a
 * message names ("yaml", the caller's word for the whole file, or NULL:
 * none, "file: message") and the message, for the caller's own
 * "file:line: key: message". */
struct taxis_yaml_problem {
    int line;
    const char *key;
    char msg[256];
    char keyname[128]; /* where key points when it names a key of the file */
};

/* The whole of path into *buf (NUL-terminated, *len bytes; free() it),
 * refusing a file over max_bytes, a NUL byte or bytes that are not UTF-8.
 * what names the kind of file in messages ("scene", "sweep file"), whole
 * is the key of a problem with the file as a whole. Returns 0, or -1 with
 * *pb filled. */
int taxis_yaml_read_text(const char *path, size_t max_bytes, const char *what, const char *whole, char **buf,
                         size_t *len, struct taxis_yaml_problem *pb);

/* Parse the events of buf alone: one document at most, nested at most
 * max_depth deep, no scalar holding a NUL character (a "\0" escape, which
 * would cut its value short without a word), and YAML's own syntax. Stops at the first excess, so a
 * hostile nesting is refused in the time a legal file is read (libyaml's
 * document loader is quadratic in the depth). Returns 0, or -1 with *pb. */
int taxis_yaml_check_structure(const char *buf, size_t len, int max_depth, const char *what,
                               struct taxis_yaml_problem *pb);

/* A YAML document being written to a FILE. Every call after a failure
 * does nothing; taxis_yaml_end says whether all of it was written. */
struct taxis_yaml_emit {
    yaml_emitter_t em;
    int ok;
};

/* Start the stream and its one document (block style, UTF-8 as it is,
 * no line width), after whatever the caller wrote to f before. */
void taxis_yaml_begin(struct taxis_yaml_emit *e, FILE *f);
/* A scalar: plain, or double-quoted (a string that must come back a string). */
void taxis_yaml_scalar(struct taxis_yaml_emit *e, const char *v, int quoted);
/* Open (start 1) or close (0) a flow sequence [a, b] or a block mapping. */
void taxis_yaml_seq(struct taxis_yaml_emit *e, int start);
void taxis_yaml_map(struct taxis_yaml_emit *e, int start);
/* End the document and the stream; 0 when everything was written, else -1. */
int taxis_yaml_end(struct taxis_yaml_emit *e, FILE *f);

#endif
