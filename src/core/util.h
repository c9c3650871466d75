/* util: small internal helpers shared by the core and the renderer. */
#ifndef TAXIS_UTIL_H
#define TAXIS_UTIL_H

#include <stddef.h>
#include <stdlib.h>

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

#endif
