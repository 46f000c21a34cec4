// Helpers for loops that GCC auto-vectorises (the per-pixel row loops of blending/).
//
// Such a loop lives in its own function with __restrict pointer parameters, so that the
// compiler may assume its arrays do not overlap, and calls only functions that are inlined.
// Baseline x86-64 (SSE2) can neither deinterleave x, y, z triples, round down, nor take the
// minimum of 32-bit integers, so SL_VECTOR_CLONES also builds AVX-512 (x86-64-v4) and AVX2
// clones of the function, the best the CPU has picked at load time. GCC fuses multiplies
// and adds in the clones with FMA (it contracts by default, ISO mode or not), so clones
// agree with scalar code to rounding, not bit for bit.
#pragma once

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define SL_VECTOR_CLONES __attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
#else
#define SL_VECTOR_CLONES
#endif

// For the functions such loops call: they vectorise only when every call is inlined.
#if defined(__GNUC__)
#define SL_INLINE inline __attribute__((always_inline))
#else
#define SL_INLINE inline
#endif
