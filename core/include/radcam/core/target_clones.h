#pragma once

// RADCAM_CLONES before a function with hot loops: GCC compiles it for baseline x86-64 (Debian's
// target, 4-wide SSE), AVX2 and AVX-512, and picks one at load time by the CPU. The loops must
// give the same numbers on every path (no reassociated floating-point sums).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define RADCAM_CLONES __attribute__((target_clones("default", "arch=x86-64-v3", "arch=x86-64-v4")))
#else
#define RADCAM_CLONES
#endif
