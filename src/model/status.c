/* status: the words of each enum taxis_status (taxis/status.h). */
#include "taxis/status.h"

const char *taxis_status_string(int status)
{
    switch (status) {
    case TAXIS_OK: return "ok";
    case TAXIS_INTERRUPTED: return "interrupted";
    case TAXIS_ERROR: return "failed";
    case TAXIS_E_KEY: return "unknown scene key";
    case TAXIS_E_VALUE: return "bad value";
    case TAXIS_E_NOMEM: return "out of memory";
    case TAXIS_E_IO: return "input/output error";
    case TAXIS_E_HOOK: return "a velocity hook failed";
    default: return "unknown status";
    }
}
