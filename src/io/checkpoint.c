/* checkpoint: the run's state in one file, and back (checkpoint.h). */
#include "checkpoint_internal.h"

#include <errno.h>
#include <math.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include "model/detect_internal.h"
#include "scene/scene_internal.h"
#include "taxis/sim.h"
#include "model/snapshot.h"
#include "model/safefile.h"
#include "model/behaviour.h"
#include "model/trails.h"
#include "model/signal.h"
#include "model/sim_internal.h"
#include "file.h"
#include "sim_create.h"
#include "taxis_build_id.h"
#include "model/util.h"

static const char MAGIC[8] = { 'T', 'A', 'X', 'I', 'S', 'C', 'K', 'P' };
enum { HEADER_BYTES = 256, BUILD_ID_BYTES = 80 };
#define BYTE_ORDER_MARK 0x01020304u

/* The fixed header, in this order at these offsets. */
struct header {
    uint32_t version, order, header_bytes, payload_crc;
    uint64_t payload_bytes, scene_hash;
    int64_t step, agents;
    int32_t patches, detection;
    char build_id[BUILD_ID_BYTES];
};
enum { H_CRC = HEADER_BYTES - 4 }; /* CRC-32 of bytes [0, H_CRC) */

/* Section tags of the payload. */
#define TAG(a, b, c, d) ((uint32_t)(a) | (uint32_t)(b) << 8 | (uint32_t)(c) << 16 | (uint32_t)(d) << 24)
#define TAG_SIM TAG('S', 'I', 'M', ' ')
#define TAG_SIGNAL TAG('S', 'I', 'G', 'N')
#define TAG_DETECT TAG('D', 'E', 'T', 'E')
#define TAG_BEHAVIOUR TAG('B', 'H', 'V', 'R')
#define TAG_TRAILS TAG('T', 'R', 'L', 'S')
#define TAG_MARKS TAG('M', 'A', 'R', 'K')
#define TAG_PANELS TAG('P', 'A', 'N', 'L')

/* ---- records ----------------------------------------------------------- */

/* A record of the payload: fields of a struct, in file order, each stored
 * as 8 bytes (an int64 or a double). One table a record, read by the
 * writer and the reader alike, so the two cannot disagree on the layout. */
enum field_type { F_LONG, F_INT, F_SIZE, F_DOUBLE };
struct field {
    size_t off;
    enum field_type type;
};
#define FIELD(T, f, type)    \
    {                        \
        offsetof(T, f), type \
    }
#define COUNT(t) (sizeof t / sizeof t[0])

static const struct field sim_fields[] = {
    FIELD(struct taxis_sim, step, F_LONG),
    FIELD(struct taxis_sim, cfl_warned, F_INT),
};
static const struct field stats_fields[] = {
    FIELD(struct taxis_step_stats, step, F_LONG),
    FIELD(struct taxis_step_stats, time, F_DOUBLE),
    FIELD(struct taxis_step_stats, structures, F_LONG),
    FIELD(struct taxis_step_stats, active, F_LONG),
    FIELD(struct taxis_step_stats, mass, F_DOUBLE),
    FIELD(struct taxis_step_stats, max_density, F_DOUBLE),
    FIELD(struct taxis_step_stats, signal_total, F_DOUBLE),
    FIELD(struct taxis_step_stats, cfl, F_DOUBLE),
    FIELD(struct taxis_step_stats, clamped, F_LONG),
    FIELD(struct taxis_step_stats, differentiated, F_LONG),
};
/* the counts of the detection section, before its arrays */
static const struct field detect_fields[] = {
    FIELD(struct taxis_detect_state, learning_steps, F_LONG),
    FIELD(struct taxis_detect_state, next_id, F_INT),
    FIELD(struct taxis_detect_state, mu, F_DOUBLE),
    FIELD(struct taxis_detect_state, theta, F_DOUBLE),
    FIELD(struct taxis_detect_state, umax, F_DOUBLE),
    FIELD(struct taxis_detect_state, h_low, F_DOUBLE),
    FIELD(struct taxis_detect_state, active, F_SIZE),
    FIELD(struct taxis_detect_state, nlinks, F_SIZE),
    FIELD(struct taxis_detect_state, nst, F_SIZE),
};
static const struct field structure_fields[] = {
    FIELD(struct taxis_structure, id, F_INT),
    FIELD(struct taxis_structure, members, F_INT),
    FIELD(struct taxis_structure, cx, F_DOUBLE),
    FIELD(struct taxis_structure, cy, F_DOUBLE),
    FIELD(struct taxis_structure, area, F_DOUBLE),
    FIELD(struct taxis_structure, mean_weight, F_DOUBLE),
    FIELD(struct taxis_structure, max_weight, F_DOUBLE),
    FIELD(struct taxis_structure, birth_step, F_LONG),
};
/* the scalars of a montage's snapshot, before its arrays */
static const struct field snapshot_fields[] = {
    FIELD(struct taxis_snapshot, step, F_LONG),
    FIELD(struct taxis_snapshot, time, F_DOUBLE),
    FIELD(struct taxis_snapshot, half_width, F_DOUBLE),
    FIELD(struct taxis_snapshot, periodic, F_INT),
    FIELD(struct taxis_snapshot, n, F_SIZE),
    FIELD(struct taxis_snapshot, patches, F_INT),
    FIELD(struct taxis_snapshot, nlinks, F_SIZE),
    FIELD(struct taxis_snapshot, structures, F_INT),
    FIELD(struct taxis_snapshot, mean_density, F_DOUBLE),
};
static const struct field marks_fields[] = {
    FIELD(struct taxis_run_marks, frames, F_LONG),
    FIELD(struct taxis_run_marks, series_bytes, F_LONG),
    FIELD(struct taxis_run_marks, structures_bytes, F_LONG),
    FIELD(struct taxis_run_marks, events_bytes, F_LONG),
    FIELD(struct taxis_run_marks, joins_bytes, F_LONG),
    FIELD(struct taxis_run_marks, series_crc, F_LONG),
    FIELD(struct taxis_run_marks, structures_crc, F_LONG),
    FIELD(struct taxis_run_marks, events_crc, F_LONG),
    FIELD(struct taxis_run_marks, movie_frames, F_LONG),
    FIELD(struct taxis_run_marks, movie_crc, F_LONG),
    FIELD(struct taxis_run_marks, init_hash, F_LONG),
};

/* ---- hashing ----------------------------------------------------------- */

uint64_t taxis_checkpoint_scene_hash(const struct taxis_scene *scene)
{
    /* the scene as resolved, less what a resume may change (time.steps);
     * the init file's path is in (absolute once resolved), its contents
     * are the marks' init_hash (a resume may go on without the file); and
     * the contents of the font and shader files a scene names, which
     * decide the frames after a resume as the keys do ("" is the
     * system's font and the built-in shaders, which the build fixes) */
    struct taxis_scene s = *scene;
    s.model.steps = 0;
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    if (!f) return 0;
    taxis_scene_write(&s, f);
    fclose(f);
    uint64_t h = 0xcbf29ce484222325ULL;
    for (size_t i = 0; i < len; i++) h = (h ^ (unsigned char)text[i]) * 0x100000001b3ULL;
    free(text);
    if (scene->font[0]) h = taxis_fold_file(h, scene->font);
    if (scene->shader_dir[0]) h = taxis_fold_folder(h, scene->shader_dir);
    return h;
}

const char *taxis_checkpoint_build_id(void) { return TAXIS_BUILD_ID; }

/* zlib's crc32 takes lengths as uInt: feed it in pieces. */
static uint32_t crc_of(const unsigned char *p, size_t n)
{
    uLong c = crc32(0L, Z_NULL, 0);
    while (n) {
        uInt k = n > (1u << 30) ? 1u << 30 : (uInt)n;
        c = crc32(c, p, k);
        p += k;
        n -= k;
    }
    return (uint32_t)c;
}

/* ---- writing ------------------------------------------------------------ */

/* Where the bytes go: into c's buffer; or (c NULL) counted only, each
 * section's length noted, then, with fd >= 0, through a staging buffer
 * straight into a file, each section's length taken from the count and
 * the payload's CRC kept on the way. */
#define SECTIONS_MAX 8
#define STAGE_BYTES (1u << 20)
struct out {
    struct taxis_checkpoint *c;
    int fd;     /* the file (c NULL); -1: count only */
    size_t len; /* bytes put (c NULL) */
    uint64_t sec_len[SECTIONS_MAX];
    int nsec;         /* sections begun */
    size_t sec_start; /* the open section's first byte (counting) */
    unsigned char *stage;
    size_t staged;
    uLong crc; /* of the payload flushed so far */
    int failed;
};

static int write_all(int fd, const unsigned char *p, size_t n);

/* The staged bytes into the file (and the payload's CRC). */
static void flush_stage(struct out *o)
{
    if (o->failed || !o->staged) return;
    const size_t done = o->len - o->staged; /* bytes before the staged ones */
    const size_t skip = done < HEADER_BYTES ? HEADER_BYTES - done : 0;
    if (skip < o->staged) o->crc = crc32(o->crc, o->stage + skip, (uInt)(o->staged - skip));
    if (write_all(o->fd, o->stage, o->staged) != 0) o->failed = 1;
    o->staged = 0;
}

static void put(struct out *o, const void *p, size_t n)
{
    struct taxis_checkpoint *c = o->c;
    if (o->failed) return;
    if (!c) { /* counted, or through the staging buffer into the file */
        const unsigned char *q = p;
        while (o->fd >= 0 && n) {
            const size_t k = n < STAGE_BYTES - o->staged ? n : STAGE_BYTES - o->staged;
            memcpy(o->stage + o->staged, q, k);
            o->staged += k;
            o->len += k;
            q += k;
            n -= k;
            if (o->staged == STAGE_BYTES) flush_stage(o);
        }
        o->len += n;
        return;
    }
    if (c->len + n > c->cap) {
        size_t cap = c->cap, need = c->len + n;
        void *b = c->buf;
        if (taxis_grow(&b, &cap, need, 1) != 0) {
            o->failed = 1;
            return;
        }
        c->buf = b;
        c->cap = cap;
    }
    if (n) memcpy(c->buf + c->len, p, n);
    c->len += n;
}

static size_t out_len(const struct out *o) { return o->c ? o->c->len : o->len; }

static void put_i64(struct out *o, int64_t v) { put(o, &v, sizeof v); }
static void put_f64(struct out *o, double v) { put(o, &v, sizeof v); }

/* The fields of record rec, as the table says. */
static void put_record(struct out *o, const void *rec, const struct field *f, size_t nf)
{
    const char *p = rec;
    for (size_t k = 0; k < nf; k++) {
        const char *at = p + f[k].off;
        switch (f[k].type) {
        case F_LONG: {
            long v;
            memcpy(&v, at, sizeof v);
            put_i64(o, v);
            break;
        }
        case F_INT: {
            int v;
            memcpy(&v, at, sizeof v);
            put_i64(o, v);
            break;
        }
        case F_SIZE: {
            size_t v;
            memcpy(&v, at, sizeof v);
            put_i64(o, (int64_t)v);
            break;
        }
        case F_DOUBLE: {
            double v;
            memcpy(&v, at, sizeof v);
            put_f64(o, v);
            break;
        }
        }
    }
}

/* A section: its tag, then its length: patched in by section_end in
 * memory, noted by it when counting, from the count when streaming. */
static size_t section_begin(struct out *o, uint32_t tag)
{
    put(o, &tag, sizeof tag);
    uint64_t len = 0;
    if (!o->c && o->fd >= 0) len = o->nsec < SECTIONS_MAX ? o->sec_len[o->nsec] : 0;
    o->nsec++;
    put(o, &len, sizeof len);
    return out_len(o);
}

static void section_end(struct out *o, size_t start)
{
    if (o->failed) return;
    uint64_t len = out_len(o) - start;
    if (o->c) memcpy(o->c->buf + start - sizeof len, &len, sizeof len);
    else if (o->fd < 0 && o->nsec <= SECTIONS_MAX) o->sec_len[o->nsec - 1] = len;
}

static void put_sim(struct out *o, const struct taxis_sim *sim)
{
    const size_t n = sim->n;
    size_t s = section_begin(o, TAG_SIM);
    put_record(o, sim, sim_fields, COUNT(sim_fields));
    put_record(o, &sim->stats, stats_fields, COUNT(stats_fields));
    const double *arrays[] = {
        sim->x, sim->y, sim->u, sim->h, sim->vx, sim->vy, sim->ax, sim->ay, sim->rguess
    };
    for (size_t k = 0; k < sizeof arrays / sizeof arrays[0]; k++) put(o, arrays[k], n * sizeof(double));
    section_end(o, s);

    s = section_begin(o, TAG_SIGNAL);
    const size_t np = (size_t)sim->signal->P * (size_t)sim->signal->P;
    put(o, sim->signal->s, np * sizeof(double));
    section_end(o, s);
}

static void put_detect(struct out *o, const struct taxis_detect *d)
{
    struct taxis_detect_state v;
    taxis_detect_state_view(d, &v);
    size_t s = section_begin(o, TAG_DETECT);
    put_record(o, &v, detect_fields, COUNT(detect_fields));
    put(o, v.state, v.n * sizeof *v.state);
    put(o, v.structure_of, v.n * sizeof *v.structure_of);
    put(o, v.prev_sidx, v.n * sizeof *v.prev_sidx);
    for (size_t i = 0; i <= v.n; i++) put_i64(o, (int64_t)v.link_start[i]);
    put(o, v.link_j, v.link_start[v.n] * sizeof *v.link_j);
    put(o, v.link_w, v.link_start[v.n] * sizeof *v.link_w);
    for (size_t k = 0; k < v.nst; k++) put_record(o, &v.st[k], structure_fields, COUNT(structure_fields));
    section_end(o, s);
}

/* What the joins and differentiation read of earlier steps: each agent's
 * anchor, its steps in its structure and its type. */
static void put_behaviour(struct out *o, const struct taxis_behaviour *b)
{
    size_t s = section_begin(o, TAG_BEHAVIOUR);
    put(o, b->anchor_x, b->n * sizeof *b->anchor_x);
    put(o, b->anchor_y, b->n * sizeof *b->anchor_y);
    for (size_t i = 0; i < b->n; i++) put_i64(o, b->member_steps[i]);
    for (size_t i = 0; i < b->n; i++) put_i64(o, b->type[i]);
    section_end(o, s);
}

/* The paths layer's trails, when the run keeps them (only then: a run
 * without that layer writes the checkpoint it always did): K, the steps
 * recorded, the positions and each agent's last join. */
static void put_trails(struct out *o, const struct taxis_trails *t)
{
    size_t s = section_begin(o, TAG_TRAILS);
    put_i64(o, t->K);
    put_i64(o, t->first);
    put_i64(o, t->last);
    put(o, t->x, (size_t)t->K * t->n * sizeof *t->x);
    put(o, t->y, (size_t)t->K * t->n * sizeof *t->y);
    for (size_t i = 0; i < t->n; i++) put_i64(o, t->joined_at[i]);
    for (size_t i = 0; i < t->n; i++) put_i64(o, t->joined_to[i]);
    section_end(o, s);
}

/* Which of a snapshot's optional arrays it holds. */
enum { SNAP_U = 1, SNAP_STATE = 2, SNAP_STRUCTURE = 4, SNAP_DENSITY = 8, SNAP_PATHS = 16 };

/* One of the montage's snapshots (figure.steps), as its panel is drawn
 * from it. */
static void put_snapshot(struct out *o, const struct taxis_snapshot *s)
{
    const size_t n = s->n, np = (size_t)s->patches * (size_t)s->patches, nl = s->nlinks;
    put_record(o, s, snapshot_fields, COUNT(snapshot_fields));
    put_i64(o, (s->u ? SNAP_U : 0) | (s->state ? SNAP_STATE : 0) | (s->structure ? SNAP_STRUCTURE : 0) |
                   (s->density_field ? SNAP_DENSITY : 0) | (s->npaths ? SNAP_PATHS : 0));
    put(o, s->x, n * sizeof *s->x);
    put(o, s->y, n * sizeof *s->y);
    if (s->u) put(o, s->u, n * sizeof *s->u);
    if (s->state) put(o, s->state, n * sizeof *s->state);
    if (s->structure) put(o, s->structure, n * sizeof *s->structure);
    put(o, s->signal, np * sizeof *s->signal);
    if (s->density_field) put(o, s->density_field, np * sizeof *s->density_field);
    put(o, s->link_i, nl * sizeof *s->link_i);
    put(o, s->link_j, nl * sizeof *s->link_j);
    put(o, s->link_w, nl * sizeof *s->link_w);
    if (s->npaths) {
        put_i64(o, (int64_t)s->npaths);
        for (size_t k = 0; k <= s->npaths; k++) put_i64(o, (int64_t)s->path_start[k]);
        put(o, s->path_structure, s->npaths * sizeof *s->path_structure);
        put(o, s->path_x, s->path_start[s->npaths] * sizeof *s->path_x);
        put(o, s->path_y, s->path_start[s->npaths] * sizeof *s->path_y);
    }
}

/* Everything but the header's fields: its room, then the sections. */
static void put_all(struct out *o, const struct taxis_sim *sim, const struct taxis_run_marks *marks)
{
    unsigned char zero[HEADER_BYTES] = { 0 };
    put(o, zero, sizeof zero); /* the header, filled last */
    put_sim(o, sim);
    if (sim->detect) put_detect(o, sim->detect);
    if (sim->behaviour) put_behaviour(o, sim->behaviour);
    if (sim->trails) put_trails(o, sim->trails);
    size_t s = section_begin(o, TAG_MARKS);
    put_record(o, marks, marks_fields, COUNT(marks_fields));
    section_end(o, s);
    s = section_begin(o, TAG_PANELS);
    put_i64(o, marks->npanels);
    for (int k = 0; k < marks->npanels; k++) put_snapshot(o, marks->panels[k]);
    section_end(o, s);
}

/* The header of sim's checkpoint of payload bytes with CRC crc, into hdr. */
static void fill_header(unsigned char hdr[HEADER_BYTES], const struct taxis_sim *sim, size_t payload,
                        uint32_t crc)
{
    struct header h;
    memset(&h, 0, sizeof h);
    h.version = TAXIS_CHECKPOINT_VERSION;
    h.order = BYTE_ORDER_MARK;
    h.header_bytes = HEADER_BYTES;
    h.payload_bytes = payload;
    h.payload_crc = crc;
    h.scene_hash = taxis_checkpoint_scene_hash(sim->scene);
    h.step = sim->step;
    h.agents = (int64_t)sim->n;
    h.patches = sim->model.patches;
    h.detection = sim->detect != NULL;
    snprintf(h.build_id, sizeof h.build_id, "%s", TAXIS_BUILD_ID);
    _Static_assert(sizeof MAGIC + sizeof h <= H_CRC, "header too large");
    memset(hdr, 0, HEADER_BYTES);
    memcpy(hdr, MAGIC, sizeof MAGIC);
    memcpy(hdr + sizeof MAGIC, &h, sizeof h);
    uint32_t hc = crc_of(hdr, H_CRC);
    memcpy(hdr + H_CRC, &hc, sizeof hc);
}

int taxis_checkpoint_capture(struct taxis_checkpoint *c, const struct taxis_sim *sim,
                             const struct taxis_run_marks *marks, char *err, size_t errlen)
{
    struct out o = { .c = c, .fd = -1 };
    c->len = 0;
    c->step = sim->step;
    put_all(&o, sim, marks);
    if (o.failed) {
        snprintf(err, errlen, "checkpoint of step %ld: out of memory", sim->step);
        return -1;
    }
    fill_header(c->buf, sim, c->len - HEADER_BYTES, crc_of(c->buf + HEADER_BYTES, c->len - HEADER_BYTES));
    return 0;
}

/* The index of the marks' field at offset off: its place in the section. */
static size_t marks_field_index(size_t off)
{
    for (size_t k = 0; k < COUNT(marks_fields); k++)
        if (marks_fields[k].off == off) return k;
    return 0;
}

int taxis_checkpoint_set_movie(struct taxis_checkpoint *c, long frames, uint32_t crc)
{
    size_t at = HEADER_BYTES;
    for (;;) {
        uint32_t tag;
        uint64_t len;
        if (at + 12 > c->len) return -1;
        memcpy(&tag, c->buf + at, sizeof tag);
        memcpy(&len, c->buf + at + 4, sizeof len);
        if (tag == TAG_MARKS) break;
        at += 12 + (size_t)len;
    }
    /* each field of the marks is 8 bytes (put_record) */
    const int64_t f = frames, v = crc;
    memcpy(c->buf + at + 12 + 8 * marks_field_index(offsetof(struct taxis_run_marks, movie_frames)), &f, 8);
    memcpy(c->buf + at + 12 + 8 * marks_field_index(offsetof(struct taxis_run_marks, movie_crc)), &v, 8);
    const uint32_t pc = crc_of(c->buf + HEADER_BYTES, c->len - HEADER_BYTES);
    memcpy(c->buf + sizeof MAGIC + offsetof(struct header, payload_crc), &pc, sizeof pc);
    const uint32_t hc = crc_of(c->buf, H_CRC);
    memcpy(c->buf + H_CRC, &hc, sizeof hc);
    return 0;
}

void taxis_checkpoint_release(struct taxis_checkpoint *c)
{
    free(c->buf);
    memset(c, 0, sizeof *c);
}

/* ---- the file ------------------------------------------------------------ */

static int write_all(int fd, const unsigned char *p, size_t n)
{
    while (n) {
        ssize_t w = write(fd, p, n > (1u << 30) ? 1u << 30 : n);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) return -1;
        p += w;
        n -= (size_t)w;
    }
    return 0;
}

/* fsync the folder holding path, so that the rename itself is durable. */
static void sync_folder(const char *path)
{
    char dir[TAXIS_PATH_MAX + 16];
    snprintf(dir, sizeof dir, "%s", path);
    char *slash = strrchr(dir, '/');
    if (slash) *slash = 0;
    else snprintf(dir, sizeof dir, ".");
    int fd = open(dir[0] ? dir : "/", O_RDONLY);
    if (fd >= 0) {
        fsync(fd);
        close(fd);
    }
}

/* path.part, written by fill(fd, arg) (0, or -1 with errno), fsync'ed,
 * renamed to path, its folder fsync'ed. 0, or -1 with err. */
static int write_atomically(const char *path, int (*fill)(int fd, void *arg), void *arg, char *err,
                            size_t errlen)
{
    char part[TAXIS_PATH_MAX + 16];
    snprintf(part, sizeof part, "%s.part", path);
    int fd = taxis_create_fresh(part);
    if (fd < 0) {
        snprintf(err, errlen, "%s: cannot write: %s", part, strerror(errno));
        return -1;
    }
    if (fill(fd, arg) != 0 || fsync(fd) != 0) {
        snprintf(err, errlen, "%s: write failed: %s", part, strerror(errno));
        close(fd);
        unlink(part);
        return -1;
    }
    if (close(fd) != 0 || rename(part, path) != 0) {
        snprintf(err, errlen, "%s: cannot rename to %s: %s", part, path, strerror(errno));
        unlink(part);
        return -1;
    }
    sync_folder(path);
    return 0;
}

static int fill_from_buffer(int fd, void *arg)
{
    const struct taxis_checkpoint *c = arg;
    return write_all(fd, c->buf, c->len);
}

int taxis_checkpoint_write(const struct taxis_checkpoint *c, const char *path, char *err, size_t errlen)
{
    return write_atomically(path, fill_from_buffer, (void *)c, err, errlen);
}

struct stream_arg {
    const struct taxis_sim *sim;
    const struct taxis_run_marks *marks;
};

/* The checkpoint straight into fd: a counting pass for the sections'
 * lengths, then the bytes through the staging buffer, then the header. */
static int fill_streamed(int fd, void *arg)
{
    const struct stream_arg *a = arg;
    struct out o = { .fd = -1 };
    put_all(&o, a->sim, a->marks);
    if (o.nsec > SECTIONS_MAX) {
        errno = EOVERFLOW;
        return -1;
    }
    struct out w = { .fd = fd, .crc = crc32(0L, Z_NULL, 0) };
    memcpy(w.sec_len, o.sec_len, sizeof w.sec_len);
    w.stage = malloc(STAGE_BYTES);
    if (!w.stage) {
        errno = ENOMEM;
        return -1;
    }
    put_all(&w, a->sim, a->marks);
    flush_stage(&w);
    free(w.stage);
    if (w.failed) return -1;
    if (w.len != o.len) { /* the state changed between the passes: never */
        errno = EIO;
        return -1;
    }
    unsigned char hdr[HEADER_BYTES];
    fill_header(hdr, a->sim, w.len - HEADER_BYTES, (uint32_t)w.crc);
    return pwrite(fd, hdr, sizeof hdr, 0) == (ssize_t)sizeof hdr ? 0 : -1;
}

int taxis_checkpoint_write_now(const struct taxis_sim *sim, const struct taxis_run_marks *marks,
                               const char *path, char *err, size_t errlen)
{
    struct stream_arg a = { sim, marks };
    return write_atomically(path, fill_streamed, &a, err, errlen);
}

/* ---- reading ------------------------------------------------------------- */

struct in {
    const unsigned char *p, *end;
    int short_read;
};

static void get(struct in *r, void *dst, size_t n)
{
    if (r->short_read || (size_t)(r->end - r->p) < n) {
        r->short_read = 1;
        if (n) memset(dst, 0, n);
        return;
    }
    if (n) memcpy(dst, r->p, n);
    r->p += n;
}

static int64_t get_i64(struct in *r)
{
    int64_t v;
    get(r, &v, sizeof v);
    return v;
}
static double get_f64(struct in *r)
{
    double v;
    get(r, &v, sizeof v);
    return v;
}

/* The fields of record rec, as the table says (put_record's inverse). */
static void get_record(struct in *r, void *rec, const struct field *f, size_t nf)
{
    char *p = rec;
    for (size_t k = 0; k < nf; k++) {
        char *at = p + f[k].off;
        switch (f[k].type) {
        case F_LONG: {
            long v = (long)get_i64(r);
            memcpy(at, &v, sizeof v);
            break;
        }
        case F_INT: {
            int v = (int)get_i64(r);
            memcpy(at, &v, sizeof v);
            break;
        }
        case F_SIZE: {
            size_t v = (size_t)get_i64(r);
            memcpy(at, &v, sizeof v);
            break;
        }
        case F_DOUBLE: {
            double v = get_f64(r);
            memcpy(at, &v, sizeof v);
            break;
        }
        }
    }
}

/* Open section `tag` at r, as the next one: r then spans its bytes. */
static int section(struct in *all, uint32_t tag, struct in *r)
{
    uint32_t t;
    uint64_t len;
    get(all, &t, sizeof t);
    get(all, &len, sizeof len);
    if (all->short_read || t != tag || len > (uint64_t)(all->end - all->p)) return -1;
    r->p = all->p;
    r->end = all->p + len;
    r->short_read = 0;
    all->p += len;
    return 0;
}

/* The whole file in memory, in one allocation of its size. NULL with err. */
static unsigned char *slurp(const char *path, size_t *len, char *err, size_t errlen)
{
    FILE *f = taxis_fopen_regular(path);
    if (!f) {
        snprintf(err, errlen, "%s: cannot open: %s", path, taxis_open_why(errno));
        return NULL;
    }
    struct stat st;
    if (fstat(fileno(f), &st) != 0 || st.st_size < 0) {
        snprintf(err, errlen, "%s: cannot read: %s", path, strerror(errno));
        fclose(f);
        return NULL;
    }
    size_t n = (size_t)st.st_size;
    unsigned char *buf = malloc(n ? n : 1);
    if (!buf) {
        snprintf(err, errlen, "%s: out of memory reading its %zu bytes", path, n);
        fclose(f);
        return NULL;
    }
    size_t got = fread(buf, 1, n, f);
    int bad = ferror(f);
    fclose(f);
    if (bad) {
        snprintf(err, errlen, "%s: read failed", path);
        free(buf);
        return NULL;
    }
    *len = got; /* a shorter read is a truncated file, found by the header */
    return buf;
}

/* The header of buf, checked for format, build and integrity. -1 with err. */
static int check_header(const unsigned char *buf, size_t len, const char *path, struct header *h, char *err,
                        size_t errlen)
{
    if (len < HEADER_BYTES || memcmp(buf, MAGIC, sizeof MAGIC) != 0) {
        snprintf(err, errlen, "%s: not a taxis checkpoint%s", path,
                 len < HEADER_BYTES && len >= sizeof MAGIC && !memcmp(buf, MAGIC, sizeof MAGIC)
                     ? " (truncated header)"
                     : "");
        return -1;
    }
    memcpy(h, buf + sizeof MAGIC, sizeof *h);
    uint32_t hc;
    memcpy(&hc, buf + H_CRC, sizeof hc);
    if (crc_of(buf, H_CRC) != hc) {
        snprintf(err, errlen, "%s: corrupt checkpoint (the header's checksum does not match)", path);
        return -1;
    }
    if (h->order != BYTE_ORDER_MARK || h->version != TAXIS_CHECKPOINT_VERSION ||
        h->header_bytes != HEADER_BYTES) {
        snprintf(err, errlen,
                 "%s: checkpoint format version %u, this taxis reads version %d "
                 "(native byte order)",
                 path, h->order == BYTE_ORDER_MARK ? h->version : 0, TAXIS_CHECKPOINT_VERSION);
        return -1;
    }
    h->build_id[BUILD_ID_BYTES - 1] = 0;
    if (strcmp(h->build_id, TAXIS_BUILD_ID) != 0) {
        snprintf(err, errlen,
                 "%s: written by another build of taxis (build %.12s, this is %.12s): "
                 "its steps would not continue the same bits; resume it with the build that "
                 "wrote it",
                 path, h->build_id, TAXIS_BUILD_ID);
        return -1;
    }
    if (len - HEADER_BYTES < h->payload_bytes) {
        snprintf(err, errlen, "%s: truncated checkpoint (%zu bytes of %llu)", path, len,
                 (unsigned long long)(h->payload_bytes + HEADER_BYTES));
        return -1;
    }
    if (len - HEADER_BYTES > h->payload_bytes) {
        const unsigned long long extra = (unsigned long long)(len - HEADER_BYTES - h->payload_bytes);
        snprintf(err, errlen,
                 "%s: bad checkpoint: %llu byte%s past its end (%zu bytes, its header says %llu)", path,
                 extra, extra == 1 ? "" : "s", len, (unsigned long long)(h->payload_bytes + HEADER_BYTES));
        return -1;
    }
    if (crc_of(buf + HEADER_BYTES, len - HEADER_BYTES) != h->payload_crc) {
        snprintf(err, errlen, "%s: corrupt checkpoint (the payload's CRC-32 does not match)", path);
        return -1;
    }
    return 0;
}

long taxis_checkpoint_step(const char *path, char *err, size_t errlen)
{
    FILE *f = taxis_fopen_regular(path);
    if (!f) {
        snprintf(err, errlen, "%s: cannot open: %s", path, taxis_open_why(errno));
        return -1;
    }
    unsigned char buf[HEADER_BYTES];
    size_t got = fread(buf, 1, sizeof buf, f);
    fclose(f);
    struct header h;
    uint32_t hc = 0;
    if (got == HEADER_BYTES) memcpy(&hc, buf + H_CRC, sizeof hc);
    if (got < HEADER_BYTES || memcmp(buf, MAGIC, sizeof MAGIC) != 0 || crc_of(buf, H_CRC) != hc) {
        snprintf(err, errlen, "%s: not a readable taxis checkpoint", path);
        return -1;
    }
    memcpy(&h, buf + sizeof MAGIC, sizeof h);
    return (long)h.step;
}

static int read_sim(struct in *all, struct taxis_sim *sim)
{
    struct in r;
    if (section(all, TAG_SIM, &r) != 0) return -1;
    get_record(&r, sim, sim_fields, COUNT(sim_fields));
    get_record(&r, &sim->stats, stats_fields, COUNT(stats_fields));
    double *arrays[] = { sim->x, sim->y, sim->u, sim->h, sim->vx, sim->vy, sim->ax, sim->ay, sim->rguess };
    for (size_t k = 0; k < sizeof arrays / sizeof arrays[0]; k++) get(&r, arrays[k], sim->n * sizeof(double));
    if (r.short_read || r.p != r.end) return -1;
    if (section(all, TAG_SIGNAL, &r) != 0) return -1;
    const size_t np = (size_t)sim->signal->P * (size_t)sim->signal->P;
    get(&r, sim->signal->s, np * sizeof(double));
    return r.short_read || r.p != r.end ? -1 : 0;
}

/* ---- the values read, checked as a scene's keys are ---------------------- */

/* A checkpoint is input: its CRCs say that it is whole, not that its
 * values are ones a run makes. Every field is checked against the range
 * a run keeps it in before a step may read it (an agent at infinity, a
 * zone-radius guess of 1e300, a learning count past the step would index
 * out of bounds or overflow). NULL, or what is wrong. */
static int finite_all(const double *v, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!isfinite(v[i])) return 0;
    return 1;
}

static int within(const double *v, size_t n, double lo, double hi)
{
    for (size_t i = 0; i < n; i++)
        if (!(v[i] >= lo && v[i] <= hi)) return 0; /* NaN fails too */
    return 1;
}

static const char *sim_misfit(const struct taxis_sim *sim, long step)
{
    const size_t n = sim->n;
    const double a = sim->model.half_width, far = 8.0 * a; /* past the domain's diagonal */
    const struct taxis_step_stats *st = &sim->stats;
    if (sim->step != step) return "its step differs from its header's";
    if (sim->cfl_warned != 0 && sim->cfl_warned != 1) return "the CFL warning flag is neither 0 nor 1";
    if (!within(sim->x, n, -a, a) || !within(sim->y, n, -a, a)) return "an agent is outside the domain";
    if (!finite_all(sim->u, n) || !within(sim->h, n, 0.0, far) || !within(sim->rguess, n, 0.0, far))
        return "an agent's density, zone radius or zone-radius guess is out of range";
    if (!finite_all(sim->vx, n) || !finite_all(sim->vy, n) || !finite_all(sim->ax, n) ||
        !finite_all(sim->ay, n))
        return "an agent's velocity is not finite";
    const size_t np = (size_t)sim->signal->P * (size_t)sim->signal->P;
    if (!finite_all(sim->signal->s, np)) return "a patch's signal is not finite";
    const double stats_real[] = { st->time, st->mass, st->max_density, st->signal_total, st->cfl };
    if (!finite_all(stats_real, 5) || st->step < 0 || st->step > step || st->structures < 0 ||
        st->structures > (long)n || st->active < 0 || st->active > (long)n || st->clamped < 0 ||
        st->clamped > (long)n)
        return "the step's statistics are out of range";
    return NULL;
}

static const char *detect_misfit(const struct taxis_detect_state *v, long step, double a)
{
    const double reals[] = { v->mu, v->theta, v->umax, v->h_low };
    if (v->learning_steps < 0 || v->learning_steps > step + 1) return "its learning count is out of range";
    if (v->next_id < 0 || !finite_all(reals, 4)) return "its threshold or next structure id is out of range";
    if (v->active > v->n) return "more active agents than agents";
    /* a link joins two agents once: at most n (n - 1) / 2 of them (a zone
     * of radius h_min may hold far more than the nu neighbours) */
    if ((uint64_t)v->nlinks > (uint64_t)v->n * (v->n > 0 ? v->n - 1 : 0) / 2)
        return "more links than pairs of agents";
    for (size_t i = 0; i < v->n; i++)
        if (v->structure_of[i] < -1 || v->structure_of[i] >= v->next_id)
            return "an agent's structure id is out of range";
    if (!finite_all(v->link_w, 2 * v->nlinks)) return "a link's weight is not finite";
    for (size_t k = 0; k < v->nst; k++) {
        const struct taxis_structure *s = &v->st[k];
        const double sr[] = { s->cx, s->cy, s->area, s->mean_weight, s->max_weight };
        if (s->id < 0 || s->id >= v->next_id || s->members < 1 || (size_t)s->members > v->n ||
            !finite_all(sr, 5) || s->birth_step < 0 || s->birth_step > step)
            return "a structure's fields are out of range";
        /* a centroid is a mean of agents inside the domain, an area at
         * most the domain's (behaviour bins centroids on a grid of it) */
        if (!(fabs(s->cx) <= a && fabs(s->cy) <= a) || !(s->area >= 0 && s->area <= 4 * a * a))
            return "a structure's centroid or area is outside the domain";
    }
    return NULL;
}

/* Detection's section into d. -1: malformed (why set) or out of memory. */
static int read_detect(struct in *all, struct taxis_detect *d, size_t n, long step, double a, char *why,
                       size_t whylen)
{
    struct in r;
    if (section(all, TAG_DETECT, &r) != 0) return -1;
    struct taxis_detect_state v;
    memset(&v, 0, sizeof v);
    get_record(&r, &v, detect_fields, COUNT(detect_fields));
    v.n = n;
    /* bound the counts by what the section holds before allocating */
    size_t left = (size_t)(r.end - r.p);
    if (r.short_read || v.nlinks > left / 24 || v.nst > left / 64) return -1;
    int *state = malloc((n ? n : 1) * 3 * sizeof *state);
    size_t *ls = malloc((n + 1) * sizeof *ls);
    int *lj = malloc((2 * v.nlinks + 1) * sizeof *lj);
    double *lw = malloc((2 * v.nlinks + 1) * sizeof *lw);
    struct taxis_structure *st = malloc((v.nst + 1) * sizeof *st);
    int rc = -1;
    if (!state || !ls || !lj || !lw || !st) {
        snprintf(why, whylen, "out of memory");
        goto end;
    }
    get(&r, state, 3 * n * sizeof *state);
    for (size_t i = 0; i <= n; i++) {
        int64_t e = get_i64(&r);
        ls[i] = e < 0 || (uint64_t)e > 2 * v.nlinks ? 2 * v.nlinks + 1 : (size_t)e;
    }
    get(&r, lj, 2 * v.nlinks * sizeof *lj);
    get(&r, lw, 2 * v.nlinks * sizeof *lw);
    for (size_t k = 0; k < v.nst; k++) get_record(&r, &st[k], structure_fields, COUNT(structure_fields));
    if (r.short_read || r.p != r.end) goto end;
    v.state = state;
    v.structure_of = state + n;
    v.prev_sidx = state + 2 * n;
    v.link_start = ls;
    v.link_j = lj;
    v.link_w = lw;
    v.st = st;
    const char *bad = detect_misfit(&v, step, a);
    if (bad) snprintf(why, whylen, "detection state: %s", bad);
    else rc = taxis_detect_state_restore(d, &v, why, whylen);
end:
    free(state);
    free(ls);
    free(lj);
    free(lw);
    free(st);
    return rc;
}

/* (the last step's count of differentiated agents follows from the
 * types). An anchor is where an agent was (inside the domain: perception
 * bins it on a grid of the domain), its steps in a structure at most the
 * steps run (they are counted on). -1: malformed or out of range (why). */
static int read_behaviour(struct in *all, struct taxis_sim *sim, long step, char *why, size_t whylen)
{
    struct taxis_behaviour *b = sim->behaviour;
    const double a = sim->model.half_width;
    struct in r;
    if (section(all, TAG_BEHAVIOUR, &r) != 0) return -1;
    get(&r, b->anchor_x, b->n * sizeof *b->anchor_x);
    get(&r, b->anchor_y, b->n * sizeof *b->anchor_y);
    int in_range = 1;
    for (size_t i = 0; i < b->n; i++) {
        const int64_t steps = get_i64(&r);
        in_range &= steps >= 0 && steps <= step + 1;
        b->member_steps[i] = in_range ? (long)steps : 0;
    }
    for (size_t i = 0; i < b->n; i++) b->type[i] = get_i64(&r) != 0;
    sim->stats.differentiated = sim->model.differentiation ? taxis_behaviour_differentiated(b) : 0;
    if (r.short_read || r.p != r.end) return -1;
    if (!within(b->anchor_x, b->n, -a, a) || !within(b->anchor_y, b->n, -a, a) || !in_range) {
        snprintf(why, whylen,
                 "behaviour: an agent's anchor is outside the domain, or its steps in a "
                 "structure more than the steps run");
        return -1;
    }
    return 0;
}

/* 1 if the next section is `tag` (nothing read). */
static int next_is(const struct in *all, uint32_t tag)
{
    uint32_t t;
    if (all->end - all->p < (ptrdiff_t)sizeof t) return 0;
    memcpy(&t, all->p, sizeof t);
    return t == tag;
}

/* The trails section, when there is one: the simulation keeps them again. */
static int read_trails(struct in *all, struct taxis_sim *sim)
{
    if (!next_is(all, TAG_TRAILS)) return 0;
    struct in r;
    if (section(all, TAG_TRAILS, &r) != 0) return -1;
    const int64_t K = get_i64(&r), first = get_i64(&r), last = get_i64(&r);
    const size_t n = sim->n, left = (size_t)(r.end - r.p);
    if (r.short_read || K < 1 || K > TAXIS_MAX_PATHS_LENGTH || first < 0 || last < first ||
        last != sim->step || (size_t)K * n > left / 8)
        return -1;
    if (taxis_sim_keep_trails(sim, (int)K) != 0) return -1;
    struct taxis_trails *t = sim->trails;
    t->first = (long)first;
    t->last = (long)last;
    get(&r, t->x, (size_t)K * n * sizeof *t->x);
    get(&r, t->y, (size_t)K * n * sizeof *t->y);
    for (size_t i = 0; i < n; i++) {
        const int64_t at = get_i64(&r);
        t->joined_at[i] = at < 0 || at > last ? 0 : (long)at;
    }
    for (size_t i = 0; i < n; i++) {
        const int64_t to = get_i64(&r);
        t->joined_to[i] = to < -1 || to > INT_MAX ? -1 : (int)to;
    }
    return r.short_read || r.p != r.end ? -1 : 0;
}

/* A panel's trails, their counts bounded by what is left. -1: malformed
 * or out of memory. */
static int get_paths(struct in *r, struct taxis_snapshot *s)
{
    const int64_t m = get_i64(r);
    if (r->short_read || m < 1 || (uint64_t)m > (size_t)(r->end - r->p) / 8) return -1;
    const size_t np = (size_t)m;
    size_t *start = malloc((np + 1) * sizeof *start);
    if (!start) return -1;
    for (size_t k = 0; k <= np; k++) {
        const int64_t v = get_i64(r);
        start[k] = v < 0 ? SIZE_MAX : (size_t)v;
        if (r->short_read || (k == 0 ? v != 0 : start[k] < start[k - 1])) r->short_read = 1;
    }
    const size_t points = r->short_read ? 0 : start[np];
    if (r->short_read || points > (size_t)(r->end - r->p) / 16 ||
        taxis_snapshot_reserve_paths(s, np, points) != 0) {
        free(start);
        return -1;
    }
    memcpy(s->path_start, start, (np + 1) * sizeof *start);
    free(start);
    get(r, s->path_structure, np * sizeof *s->path_structure);
    get(r, s->path_x, points * sizeof *s->path_x);
    get(r, s->path_y, points * sizeof *s->path_y);
    if (r->short_read || !finite_all(s->path_x, points) || !finite_all(s->path_y, points)) return -1;
    s->npaths = np;
    return 0;
}

/* A snapshot of the montage's, its counts bounded by what the section
 * holds before anything is allocated. NULL: malformed or out of memory. */
static struct taxis_snapshot *get_snapshot(struct in *r, const struct taxis_scene *scene, size_t agents,
                                           long step)
{
    struct taxis_snapshot h;
    memset(&h, 0, sizeof h);
    get_record(r, &h, snapshot_fields, COUNT(snapshot_fields));
    const int64_t has = get_i64(r);
    const size_t n = h.n, nl = h.nlinks, left = (size_t)(r->end - r->p);
    if (r->short_read || n < 1 || n > left / 16 || h.patches < 1 || h.patches > (1 << 16) ||
        (size_t)h.patches * (size_t)h.patches > left / 8 || nl > left / 16 || has < 0 || has > 31 ||
        h.structures < 0 || (size_t)h.structures > n)
        return NULL;
    /* a panel of this run: its agents, its grid, its domain, a step before */
    if (n != agents || h.patches != scene->model.patches || h.half_width != scene->model.half_width ||
        h.step < 0 || h.step > step || !isfinite(h.time) || !isfinite(h.mean_density))
        return NULL;
    struct taxis_snapshot *s = taxis_snapshot_create(n, h.patches, nl);
    if (!s) return NULL;
    const size_t np = (size_t)h.patches * (size_t)h.patches;
    s->step = h.step;
    s->time = h.time;
    s->half_width = h.half_width;
    s->periodic = h.periodic != 0;
    s->nlinks = nl;
    s->structures = h.structures;
    s->mean_density = h.mean_density;
    get(r, s->x, s->n * sizeof *s->x);
    get(r, s->y, s->n * sizeof *s->y);
    /* an array the snapshot did not hold is absent again */
    if (has & SNAP_U) get(r, s->u, s->n * sizeof *s->u);
    else {
        free(s->u);
        s->u = NULL;
    }
    if (has & SNAP_STATE) get(r, s->state, s->n * sizeof *s->state);
    else {
        free(s->state);
        s->state = NULL;
    }
    if (has & SNAP_STRUCTURE) get(r, s->structure, s->n * sizeof *s->structure);
    else {
        free(s->structure);
        s->structure = NULL;
    }
    get(r, s->signal, np * sizeof *s->signal);
    if (has & SNAP_DENSITY) get(r, s->density_field, np * sizeof *s->density_field);
    else {
        free(s->density_field);
        s->density_field = NULL;
    }
    get(r, s->link_i, s->nlinks * sizeof *s->link_i);
    get(r, s->link_j, s->nlinks * sizeof *s->link_j);
    get(r, s->link_w, s->nlinks * sizeof *s->link_w);
    if ((has & SNAP_PATHS) && get_paths(r, s) != 0) r->short_read = 1;
    for (size_t k = 0; k < s->nlinks && !r->short_read; k++)
        if (s->link_i[k] < 0 || (size_t)s->link_i[k] >= n || s->link_j[k] < 0 || (size_t)s->link_j[k] >= n)
            r->short_read = 1; /* a link to no agent: malformed */
    for (size_t i = 0; i < n && !r->short_read; i++)
        if ((s->state && s->state[i] != 0 && s->state[i] != 1) || (s->structure && s->structure[i] < -1))
            r->short_read = 1;
    if (!r->short_read &&
        (!finite_all(s->x, n) || !finite_all(s->y, n) || (s->u && !finite_all(s->u, n)) ||
         !finite_all(s->signal, np) || (s->density_field && !finite_all(s->density_field, np)) ||
         !finite_all(s->link_w, nl)))
        r->short_read = 1;
    if (r->short_read) {
        taxis_snapshot_free(s);
        return NULL;
    }
    return s;
}

/* The montage's snapshots into marks. -1: malformed, or out of memory. */
static int read_panels(struct in *all, struct taxis_run_marks *marks, const struct taxis_scene *scene,
                       size_t agents, long step)
{
    struct in r;
    if (section(all, TAG_PANELS, &r) != 0) return -1;
    const int64_t count = get_i64(&r);
    if (r.short_read || count < 0 || count > TAXIS_MAX_MONTAGE) return -1;
    if (count == 0) return r.p == r.end ? 0 : -1;
    struct taxis_snapshot **p = calloc((size_t)count, sizeof *p);
    if (!p) return -1;
    marks->panels = p;
    for (int64_t k = 0; k < count; k++) {
        if (!(p[k] = get_snapshot(&r, scene, agents, step))) return -1;
        marks->npanels++;
    }
    return r.p == r.end ? 0 : -1;
}

void taxis_run_marks_free(struct taxis_run_marks *m)
{
    for (int k = 0; k < m->npanels; k++) taxis_snapshot_free(m->panels[k]);
    free((void *)m->panels);
    m->panels = NULL;
    m->npanels = 0;
}

struct taxis_sim *taxis_checkpoint_resume(const char *path, const struct taxis_scene *scene,
                                          struct taxis_run_marks *marks, char *err, size_t errlen)
{
    size_t len = 0;
    unsigned char *buf = slurp(path, &len, err, errlen);
    if (!buf) return NULL;
    struct taxis_sim *sim = NULL;
    struct header h;
    if (check_header(buf, len, path, &h, err, errlen) != 0) goto fail;
    if (h.scene_hash != taxis_checkpoint_scene_hash(scene)) {
        snprintf(err, errlen,
                 "%s: written for another scene than %s (a key other than "
                 "time.steps differs, or the contents of its render.font or render.shader_dir)",
                 path, scene->path[0] ? scene->path : "this one");
        goto fail;
    }
    if (h.agents != scene->model.count || h.patches != scene->model.patches ||
        h.detection != (scene->model.detection != 0) || h.step < 0) {
        snprintf(err, errlen,
                 "%s: its agents (%lld), patches or detection do not match the scene's (%ld agents)", path,
                 (long long)h.agents, scene->model.count);
        goto fail;
    }
    /* the agents' arrays and the signal's grid fit in the payload: checked
     * before anything of their size is allocated */
    const uint64_t least = (uint64_t)h.agents * 9u * sizeof(double) +
                           (uint64_t)scene->model.patches * (uint64_t)scene->model.patches * sizeof(double);
    if (h.payload_bytes < least) {
        snprintf(err, errlen, "%s: bad checkpoint: %llu bytes cannot hold %lld agents", path,
                 (unsigned long long)h.payload_bytes, (long long)h.agents);
        goto fail;
    }
    if (h.step > scene->model.steps) {
        snprintf(err, errlen, "%s: at step %lld, past time.steps = %ld", path, (long long)h.step,
                 scene->model.steps);
        goto fail;
    }
    sim = taxis_sim_create_blank(&scene->model, (size_t)h.agents, err, errlen);
    if (!sim || taxis_sim_attach_scene(sim, scene, err, errlen) != 0) goto fail;
    struct in all = { buf + HEADER_BYTES, buf + len, 0 };
    char why[256] = "malformed section";
    const char *bad = NULL;
    if (read_sim(&all, sim) != 0 || (bad = sim_misfit(sim, (long)h.step)) ||
        (sim->detect && read_detect(&all, sim->detect, sim->n, (long)h.step, scene->model.half_width, why,
                                    sizeof why) != 0) ||
        (sim->behaviour && read_behaviour(&all, sim, (long)h.step, why, sizeof why) != 0) ||
        read_trails(&all, sim) != 0) {
        if (bad) snprintf(why, sizeof why, "%s", bad);
        snprintf(err, errlen, "%s: bad checkpoint: %s", path, why);
        goto fail;
    }
    struct in r;
    if (section(&all, TAG_MARKS, &r) != 0) {
        snprintf(err, errlen, "%s: bad checkpoint: no pipeline marks", path);
        goto fail;
    }
    get_record(&r, marks, marks_fields, COUNT(marks_fields));
    marks->npanels = 0;
    marks->panels = NULL;
    if (r.short_read || sim->step != h.step) {
        snprintf(err, errlen, "%s: bad checkpoint: malformed pipeline marks", path);
        goto fail;
    }
    if (marks->frames < 0 || marks->series_bytes < 0 || marks->structures_bytes < 0 ||
        marks->movie_frames < 0 || marks->movie_frames > marks->frames || marks->events_bytes < 0) {
        snprintf(err, errlen, "%s: bad checkpoint: negative pipeline marks", path);
        goto fail;
    }
    if (read_panels(&all, marks, scene, sim->n, (long)h.step) != 0) {
        taxis_run_marks_free(marks);
        snprintf(err, errlen, "%s: bad checkpoint: malformed montage snapshots (or out of memory)", path);
        goto fail;
    }
    free(buf);
    return sim;
fail:
    taxis_sim_free(sim);
    free(buf);
    return NULL;
}

int taxis_checkpoint_save(const struct taxis_sim *sim, const char *path, char *err, size_t errlen)
{
    struct taxis_checkpoint c = { 0 };
    const struct taxis_run_marks none = { 0 };
    if (taxis_checkpoint_capture(&c, sim, &none, err, errlen) != 0) return TAXIS_E_NOMEM;
    int rc = taxis_checkpoint_write(&c, path, err, errlen);
    taxis_checkpoint_release(&c);
    return rc == 0 ? TAXIS_OK : TAXIS_E_IO;
}

struct taxis_sim *taxis_checkpoint_load(const char *path, const struct taxis_scene *scene, char *err,
                                        size_t errlen)
{
    struct taxis_run_marks marks = { 0 };
    struct taxis_sim *sim = taxis_checkpoint_resume(path, scene, &marks, err, errlen);
    if (sim) taxis_run_marks_free(&marks);
    return sim;
}
