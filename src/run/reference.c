/* reference: folders of reference frames (see reference.h). */
#include "reference.h"

#include <dirent.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "model/safefile.h"
#include "model/util.h"
#include "io/output.h"
#include "io/runfiles.h"

static int is_dir(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0 && S_ISDIR(st.st_mode);
}

/* NNNNNN.png: six digits (or more), then ".png" and nothing else */
static long frame_step(const char *name)
{
    size_t d = 0;
    while (name[d] >= '0' && name[d] <= '9') d++;
    if (d < 6 || d > 12 || name[d] != '.' || strcmp(name + d + 1, taxis_runfiles[TAXIS_RUNFILE_FRAME].name))
        return -1;
    return strtol(name, NULL, 10);
}

static int by_value(const void *a, const void *b)
{
    long x = *(const long *)a, y = *(const long *)b;
    return (x > y) - (x < y);
}

long taxis_frames_list(const char *dir, long **steps, char *err, size_t errlen)
{
    *steps = NULL;
    DIR *d = opendir(dir);
    if (!d) {
        snprintf(err, errlen, "%s: cannot read the folder: %s", dir, strerror(errno));
        return -1;
    }
    long n = 0, cap = 0;
    for (struct dirent *e; (e = readdir(d)) != NULL;) {
        long s = frame_step(e->d_name);
        if (s < 0) continue;
        if (n == cap) {
            cap = cap ? 2 * cap : 64;
            long *v = realloc(*steps, (size_t)cap * sizeof *v);
            if (!v) {
                closedir(d);
                free(*steps);
                *steps = NULL;
                snprintf(err, errlen, "%s: out of memory", dir);
                return -1;
            }
            *steps = v;
        }
        (*steps)[n++] = s;
    }
    closedir(d);
    if (n) qsort(*steps, (size_t)n, sizeof **steps, by_value);
    return n;
}

int taxis_frames_resolve(const char *path, char *dir, size_t dirlen, int allow_empty, char *err,
                         size_t errlen)
{
    char sub[4096];
    taxis_runfile_path(sub, sizeof sub, path, TAXIS_RUNFILE_FRAMES, 0);
    if (!is_dir(path)) {
        if (allow_empty && access(path, F_OK) != 0) {
            snprintf(dir, dirlen, "%s", path);
            return 0;
        }
        snprintf(err, errlen, "%s: no such folder of reference frames", path);
        return -1;
    }
    snprintf(dir, dirlen, "%s", is_dir(sub) ? sub : path);
    long *steps;
    long n = taxis_frames_list(dir, &steps, err, errlen);
    free(steps);
    if (n < 0) return -1;
    if (n == 0 && !allow_empty) {
        snprintf(err, errlen, "%s: no reference frame (NNNNNN.png) in it", dir);
        return -1;
    }
    return 0;
}

enum { DIFF_PASS, DIFF_FAIL, DIFF_UNREADABLE, DIFF_NO_MEMORY };

/* One frame of each side compared: a DIFF_ value; DIFF_NO_MEMORY with the
 * message on stderr (no verdict). */
static int diff_one(const char *a, const char *b, const char *outdir, long step,
                    const struct taxis_diff_tolerance *tol, struct taxis_diff_result *r, FILE *f)
{
    char pa[4200], pb[4200], err[1024];
    taxis_runfile_step_in(pa, sizeof pa, a, TAXIS_RUNFILE_FRAME, step);
    taxis_runfile_step_in(pb, sizeof pb, b, TAXIS_RUNFILE_FRAME, step);
    struct taxis_image ia = { 0 }, ib = { 0 };
    if (taxis_png_read(pa, &ia, err, sizeof err) || taxis_png_read(pb, &ib, err, sizeof err)) {
        const int oom = errno == ENOMEM;
        if (oom) fprintf(stderr, "taxis diff: %s\n", err);
        else fprintf(f, "%06ld unreadable: %s\n", step, err);
        taxis_image_free(&ia);
        taxis_image_free(&ib);
        return oom ? DIFF_NO_MEMORY : DIFF_UNREADABLE;
    }
    int rc = DIFF_PASS, cmp = -1;
    const int same_size = ia.width == ib.width && ia.height == ib.height;
    uint8_t *diff = outdir && same_size ? taxis_malloc2((size_t)ia.width * ia.height, 3) : NULL;
    if (same_size && (!outdir || diff)) cmp = taxis_image_compare(&ia, &ib, tol, r, diff);
    if (same_size && cmp != 0) { /* no room for the difference image, or for the comparison */
        fprintf(stderr, "taxis diff: out of memory comparing two %dx%d images (frame %06ld)\n", ia.width,
                ia.height, step);
        rc = DIFF_NO_MEMORY;
    } else if (!same_size) {
        fprintf(f, "%06ld FAIL: sizes differ (%dx%d, %dx%d)\n", step, ia.width, ia.height, ib.width,
                ib.height);
        *r = (struct taxis_diff_result){ .psnr = 0, .ssim = 0, .max_diff = 255, .fraction = 1 };
        rc = DIFF_FAIL;
    } else if (!r->pass) {
        fprintf(f, "%06ld FAIL: psnr %.2f dB, ssim %.5f, max diff %d, %.4f%% pixels differ\n", step, r->psnr,
                r->ssim, r->max_diff, 100.0 * r->fraction);
        rc = DIFF_FAIL;
        if (diff) {
            taxis_runfile_step_in(pa, sizeof pa, outdir, TAXIS_RUNFILE_FRAME_DIFF, step);
            if (taxis_png_write_rgb(pa, diff, ia.width, ia.height, 6, err, sizeof err))
                fprintf(f, "%06ld: %s\n", step, err);
        }
    }
    free(diff);
    taxis_image_free(&ia);
    taxis_image_free(&ib);
    return rc;
}

int taxis_frames_diff(const char *a, const char *b, const struct taxis_diff_tolerance *tol,
                      const char *outdir, FILE *f)
{
    char da[4096], db[4096], err[4200];
    long *sa = NULL, *sb = NULL;
    if (taxis_frames_resolve(a, da, sizeof da, 0, err, sizeof err) ||
        taxis_frames_resolve(b, db, sizeof db, 1, err, sizeof err)) {
        fprintf(stderr, "taxis diff: %s\n", err);
        return 2;
    }
    long na = taxis_frames_list(da, &sa, err, sizeof err);
    long nb = taxis_frames_list(db, &sb, err, sizeof err);
    if (na < 0 || nb < 0) {
        fprintf(stderr, "taxis diff: %s\n", err);
        free(sa);
        free(sb);
        return 2;
    }
    if (outdir && taxis_mkdirs(outdir, err, sizeof err)) {
        fprintf(stderr, "taxis diff: %s\n", err);
        free(sa);
        free(sb);
        return 2;
    }
    long compared = 0, failed = 0, missing = 0, worst_step = -1;
    struct taxis_diff_result worst = { 0 };
    int unreadable = 0;
    for (long i = 0, j = 0; i < na || j < nb;) {
        if (j >= nb || (i < na && sa[i] < sb[j])) {
            fprintf(f, "%06ld missing in %s\n", sa[i++], db);
            missing++;
            continue;
        }
        if (i >= na || sb[j] < sa[i]) {
            fprintf(f, "%06ld missing in %s\n", sb[j++], da);
            missing++;
            continue;
        }
        struct taxis_diff_result r;
        int rc = diff_one(da, db, outdir, sa[i], tol, &r, f);
        if (rc == DIFF_NO_MEMORY) { /* no verdict: an error (exit 1), not a FAIL */
            free(sa);
            free(sb);
            return 1;
        }
        if (rc == DIFF_UNREADABLE) unreadable = 1;
        else {
            compared++;
            if (rc) failed++;
            if (worst_step < 0 || r.psnr < worst.psnr) {
                worst = r;
                worst_step = sa[i];
            }
        }
        i++;
        j++;
    }
    fprintf(f, "%ld frames compared, %ld failed, %ld missing", compared, failed, missing);
    if (worst_step >= 0)
        fprintf(f, "; worst frame %06ld: psnr %.2f dB, ssim %.5f, max diff %d, %.4f%% pixels differ",
                worst_step, worst.psnr, worst.ssim, worst.max_diff, 100.0 * worst.fraction);
    int pass = !failed && !missing && !unreadable && compared > 0;
    fprintf(f, "\nresult %s\n", pass ? "pass" : "FAIL");
    free(sa);
    free(sb);
    return unreadable ? 2 : pass ? 0 : 1;
}

/* src copied to dst whole: written as dst.tmp, then renamed */
static int copy_file(const char *src, const char *dst, char *err, size_t errlen)
{
    char tmp[4300];
    snprintf(tmp, sizeof tmp, "%s.tmp", dst);
    FILE *in = taxis_fopen_regular(src), *out = in ? taxis_fopen_fresh(tmp) : NULL;
    int ok = in && out;
    char buf[1 << 16];
    for (size_t k; ok && (k = fread(buf, 1, sizeof buf, in)) > 0;) ok = fwrite(buf, 1, k, out) == k;
    ok = ok && !ferror(in);
    if (in) fclose(in);
    if (out && fclose(out) != 0) ok = 0;
    if (ok && rename(tmp, dst) != 0) ok = 0;
    if (!ok) {
        snprintf(err, errlen, "copying %s to %s: %s", src, dst, taxis_open_why(errno));
        remove(tmp);
        return -1;
    }
    return 0;
}

int taxis_frames_update(const char *frames, const char *refdir, long *copied, long *removed, char *err,
                        size_t errlen)
{
    *copied = *removed = 0;
    long *sf = NULL, *sr = NULL;
    long nf = taxis_frames_list(frames, &sf, err, errlen);
    if (nf < 0) return -1;
    if (taxis_mkdirs(refdir, err, errlen)) {
        free(sf);
        return -1;
    }
    long nr = taxis_frames_list(refdir, &sr, err, errlen);
    if (nr < 0) {
        free(sf);
        return -1;
    }
    char a[4200], b[4200];
    int rc = 0;
    for (long i = 0; i < nf && !rc; i++) {
        taxis_runfile_step_in(a, sizeof a, frames, TAXIS_RUNFILE_FRAME, sf[i]);
        taxis_runfile_step_in(b, sizeof b, refdir, TAXIS_RUNFILE_FRAME, sf[i]);
        rc = copy_file(a, b, err, errlen);
        if (!rc) (*copied)++;
    }
    for (long j = 0, i = 0; j < nr && !rc; j++) {
        while (i < nf && sf[i] < sr[j]) i++;
        if (i < nf && sf[i] == sr[j]) continue;
        taxis_runfile_step_in(b, sizeof b, refdir, TAXIS_RUNFILE_FRAME, sr[j]);
        if (remove(b) != 0) {
            snprintf(err, errlen, "removing %s: %s", b, strerror(errno));
            rc = -1;
        } else {
            (*removed)++;
        }
    }
    free(sf);
    free(sr);
    return rc;
}
