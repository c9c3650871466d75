/* util: small internal helpers shared by the core and the renderer. */
#ifndef TAXIS_UTIL_H
#define TAXIS_UTIL_H

#include <ctype.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* dst = "dir/name" in its n bytes. Returns 0, or -1 (dst then "") when it
 * does not fit: a path is never cut short into another one. Every path
 * made of a folder and a name goes through here. */
static inline int taxis_path_join(char *dst, size_t n, const char *dir, const char *name)
{
    int k = snprintf(dst, n, "%s/%s", dir, name);
    if (k < 0 || (size_t)k >= n) {
        if (n) dst[0] = '\0';
        return -1;
    }
    return 0;
}

/* The directory part of path: "." when it has no '/', "/" for a file at
 * the root. */
static inline void taxis_path_dir(const char *path, char *dir, size_t len)
{
    const char *slash = strrchr(path, '/');
    if (!slash) snprintf(dir, len, ".");
    else if (slash == path) snprintf(dir, len, "/");
    else snprintf(dir, len, "%.*s", (int)(slash - path), path);
}

/* *out = a * b; returns -1 (and *out = SIZE_MAX) when the product does not
 * fit a size_t. Every byte count made of a product goes through here or
 * taxis_mul3, so an overflow is an out-of-memory error, never a short
 * buffer. */
static inline int taxis_mul(size_t a, size_t b, size_t *out)
{
    if (b && a > SIZE_MAX / b) {
        *out = SIZE_MAX;
        return -1;
    }
    *out = a * b;
    return 0;
}

static inline int taxis_mul3(size_t a, size_t b, size_t c, size_t *out)
{
    size_t ab;
    return taxis_mul(a, b, &ab) || taxis_mul(ab, c, out) ? (*out = SIZE_MAX, -1) : 0;
}

/* malloc(a * b) that fails (NULL) when the product overflows; never
 * malloc(0): a zero count still gets a valid one-byte block. */
static inline void *taxis_malloc2(size_t a, size_t b)
{
    size_t n;
    if (taxis_mul(a, b, &n)) return NULL;
    return malloc(n ? n : 1);
}

/* realloc(p, a * b) that fails (NULL, p untouched) when the product
 * overflows; never realloc(p, 0), which would free p. */
static inline void *taxis_realloc2(void *p, size_t a, size_t b)
{
    size_t n;
    if (taxis_mul(a, b, &n)) return NULL;
    return realloc(p, n ? n : 1);
}

/* Grows *p (room for *cap elements of elem bytes) to hold need: doubling,
 * never shrinking; allocates on the first call even for need 0. Returns 0,
 * or -1 out of memory (or a byte count past SIZE_MAX) with *p and *cap
 * unchanged. */
static inline int taxis_grow(void **p, size_t *cap, size_t need, size_t elem)
{
    if (*p && need <= *cap) return 0;
    size_t c = *cap ? *cap : 256, bytes;
    while (c < need) {
        if (c > SIZE_MAX / 2) return -1;
        c *= 2;
    }
    if (taxis_mul(c, elem ? elem : 1, &bytes)) return -1;
    void *q = realloc(*p, bytes);
    if (!q) return -1;
    *p = q;
    *cap = c;
    return 0;
}

/* floor(v) as an int for |v| < INT_MAX (no libm call) */
static inline int taxis_ifloor(double v)
{
    int k = (int)v;
    return k - (v < (double)k);
}

/* Whether s[0..n) is well-formed UTF-8 (RFC 3629: no overlong forms, no
 * surrogates, nothing past U+10FFFF). Returns 1, or 0 with *bad (when not
 * NULL) set to the offset of the first byte of the bad sequence. */
static inline int taxis_utf8_check(const char *s, size_t n, size_t *bad)
{
    const unsigned char *u = (const unsigned char *)s;
    for (size_t i = 0; i < n;) {
        unsigned c = u[i];
        size_t len = c < 0x80             ? 1
                     : (c & 0xe0) == 0xc0 ? 2
                     : (c & 0xf0) == 0xe0 ? 3
                     : (c & 0xf8) == 0xf0 ? 4
                                          : 0;
        unsigned long cp = len == 2 ? c & 0x1f : len == 3 ? c & 0x0f : c & 0x07;
        int ok = len > 0 && i + len <= n;
        for (size_t k = 1; ok && k < len; k++) {
            ok = (u[i + k] & 0xc0) == 0x80;
            cp = (cp << 6) | (u[i + k] & 0x3f);
        }
        if (ok && len > 1) {
            static const unsigned long min[5] = { 0, 0, 0x80, 0x800, 0x10000 };
            ok = cp >= min[len] && cp <= 0x10ffff && !(cp >= 0xd800 && cp <= 0xdfff);
        }
        if (!ok) {
            if (bad) *bad = i;
            return 0;
        }
        i += len;
    }
    return 1;
}

static inline int taxis_utf8_valid(const char *s, size_t n) { return taxis_utf8_check(s, n, NULL); }

/* s without its leading and trailing white space (cut in place). */
static inline char *taxis_trim(char *s)
{
    while (isspace((unsigned char)*s)) s++;
    char *e = s + strlen(s);
    while (e > s && isspace((unsigned char)e[-1])) *--e = '\0';
    return s;
}

#endif
