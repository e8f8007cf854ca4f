#pragma once
// The hot loops are compiled twice, for AVX2 and for the baseline, and picked at load time
// (GCC's target_clones). Clang (the `fuzz` preset) cannot clone templates, and coverage is
// what matters there: it gets the baseline only.
#if defined(__clang__)
#define CHIARO_AVX2_CLONES
#else
#define CHIARO_AVX2_CLONES __attribute__((target_clones("avx2", "default")))
#endif
