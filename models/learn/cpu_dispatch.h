// SCREENER_CPU_CLONES before a function definition compiles the function for
// AVX2 and for baseline x86-64; the loader picks the one the processor runs
// (GCC/Clang target_clones). Elsewhere it expands to nothing. Without
// -ffp-contract=fast (the project builds in ISO C++ mode) both clones give
// the same bits.
#pragma once

#if defined(__x86_64__) && defined(__GNUC__)
#define SCREENER_CPU_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define SCREENER_CPU_CLONES
#endif
