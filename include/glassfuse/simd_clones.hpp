#pragma once
// GLASSFUSE_SIMD_CLONES on a function with a hot vectorised loop: on x86-64 it is also compiled
// for AVX2 (twice SSE2's lanes) and the CPU picks the build at load time (an ifunc); every other
// target gets the plain build. Both builds give the same bits: `avx2` does not enable FMA, so no
// multiply-add is contracted differently, and the loops are integer, min/max or plain float ops.
// Only on a function called from its own file: clang 14 exports no plain symbol for a
// multiversioned function, so a call from another file would not link (a public member keeps
// the attribute off and calls a file-local row function that has it).
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define GLASSFUSE_SIMD_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define GLASSFUSE_SIMD_CLONES
#endif
