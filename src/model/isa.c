/* isa: which instruction set the tuned loops use (isa.h). */
#include "isa.h"

#include <pthread.h>
#include <stdlib.h>
#include <string.h>

static enum taxis_isa level = TAXIS_ISA_PLAIN;
static pthread_once_t once = PTHREAD_ONCE_INIT;

static enum taxis_isa cpu_level(void)
{
#if TAXIS_X86
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
        __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") &&
        __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx2"))
        return TAXIS_ISA_AVX512;
    if (__builtin_cpu_supports("avx2")) return TAXIS_ISA_AVX2;
#endif
    return TAXIS_ISA_PLAIN;
}

static void decide(void)
{
    enum taxis_isa best = cpu_level(), want = best;
    const char *e = getenv("TAXIS_ISA");
    if (e && !strcmp(e, "plain")) want = TAXIS_ISA_PLAIN;
    else if (e && !strcmp(e, "avx2")) want = TAXIS_ISA_AVX2;
    else if (e && !strcmp(e, "avx512")) want = TAXIS_ISA_AVX512;
    level = want < best ? want : best;
}

enum taxis_isa taxis_isa(void)
{
    pthread_once(&once, decide);
    return level;
}

const char *taxis_isa_name(enum taxis_isa isa)
{
    static const char *const names[TAXIS_ISA_COUNT] = { "plain", "avx2", "avx512" };
    return isa >= 0 && isa < TAXIS_ISA_COUNT ? names[isa] : "plain";
}
