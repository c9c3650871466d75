/* isa: which instruction set the tuned loops use, decided in this one
 * place. Each tuned loop of taxis has a plain C reference, named after its
 * equation, and variants for AVX2 and AVX-512 that give the same bytes
 * (tests/isa_check.sh compares whole runs); each module lists its variants
 * in one table indexed by enum taxis_isa.
 *
 * The level is the best this CPU runs (AVX-512: F, BW, CD, DQ and VL, the
 * x86-64-v4 set), or the one named by the environment variable
 *
 *   TAXIS_ISA = plain | avx2 | avx512 | auto   (default auto)
 *
 * where the CPU runs it (a higher one is lowered to what it has). It is
 * meant for tests and measurements: the results do not depend on it. */
#ifndef TAXIS_ISA_H
#define TAXIS_ISA_H

enum taxis_isa { TAXIS_ISA_PLAIN, TAXIS_ISA_AVX2, TAXIS_ISA_AVX512, TAXIS_ISA_COUNT };

/* The level, read once per process. */
enum taxis_isa taxis_isa(void);

/* "plain", "avx2" or "avx512". */
const char *taxis_isa_name(enum taxis_isa isa);

/* 1 where the compiler can build the x86 variants (GCC or Clang on
 * x86-64); elsewhere every table holds the plain loops only. */
#if defined(__x86_64__) && defined(__GNUC__)
#define TAXIS_X86 1
#else
#define TAXIS_X86 0
#endif

#endif
