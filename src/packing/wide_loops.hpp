#pragma once
// Private to the packing module. OPAPACK_WIDE_LOOPS marks a function whose loops vectorise:
// on x86-64 it gets an AVX2 clone beside the baseline one, picked at load time by the CPU. Only
// for loops whose results do not depend on the width (integers, or float operations in a fixed
// order), so every clone gives the same values. Clang and the sanitizers build the one portable
// version.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
#define OPAPACK_WIDE_LOOPS __attribute__((target_clones("avx2", "default")))
#else
#define OPAPACK_WIDE_LOOPS
#endif
