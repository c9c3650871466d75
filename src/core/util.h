/* util: small internal helpers shared by the core and the renderer. */
#ifndef TAXIS_UTIL_H
#define TAXIS_UTIL_H

#include <ctype.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

/* Grows *p (room for *cap elements of elem bytes) to hold need: doubling,
 * never shrinking; allocates on the first call even for need 0. Returns 0,
 * or -1 out of memory with *p and *cap unchanged. */
static inline int taxis_grow(void **p, size_t *cap, size_t need, size_t elem)
{
    if (*p && need <= *cap) return 0;
    size_t c = *cap ? *cap : 256;
    while (c < need) c *= 2;
    void *q = realloc(*p, c * elem);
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

/* s without its leading and trailing white space (cut in place). */
static inline char *taxis_trim(char *s)
{
    while (isspace((unsigned char)*s)) s++;
    char *e = s + strlen(s);
    while (e > s && isspace((unsigned char)e[-1])) *--e = '\0';
    return s;
}

#endif
