/* status: what a libtaxis function returns. 0 is success, a positive value
 * a partial result the caller asked for (an interrupt), a negative value a
 * failure; the function's err buffer says why in words. Every public
 * header includes this one. */
#ifndef TAXIS_STATUS_H
#define TAXIS_STATUS_H

/* TAXIS_API marks a function of libtaxis's public API: the library is
 * built with -fvisibility=hidden, so that libtaxis.so exports only the
 * functions so marked; everything else is the library's own. */
#if defined(__GNUC__)
#define TAXIS_API __attribute__((visibility("default")))
#else
#define TAXIS_API
#endif

enum taxis_status {
    TAXIS_OK = 0,
    TAXIS_INTERRUPTED = 1, /* a step or snapshot saw the interrupt flag */
    TAXIS_ERROR = -1,      /* failed; err says why */
    TAXIS_E_KEY = -2,      /* unknown scene key */
    TAXIS_E_VALUE = -3,    /* a value of the wrong type or out of range */
    TAXIS_E_NOMEM = -4,
    TAXIS_E_IO = -5,
    TAXIS_E_HOOK = -6, /* a velocity hook returned non-zero */
};

/* A static English phrase for a status ("ok", "unknown scene key", ...);
 * "unknown status" for any other number. */
TAXIS_API const char *taxis_status_string(int status);

#endif
