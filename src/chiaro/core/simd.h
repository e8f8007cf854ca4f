#pragma once
// SIMD targets and runtime dispatch (Google Highway).
//
// The hot pixel loops (luminance statistics, display encoding, ...) are compiled once per
// x86 target — SCALAR (portable, one lane; EMU128 with some compilers), SSSE3, SSE4, AVX2,
// AVX3 (AVX-512) — and the best
// one the CPU supports is chosen at the first call (HWY_DYNAMIC_DISPATCH), so the binary
// stays plain x86-64 and still uses AVX2 or AVX-512 where present.
//
// Every kernel gives the same bits on every target: it uses only exactly rounded
// operations (add, mul, div, sqrt, conversions; no FMA, which would round once instead of
// twice, and no approximate reciprocals), and sums in a fixed lane layout independent of
// the vector width. Tests hold each target against the portable one (forceSimdTarget).
#include <cstdint>
#include <string>
#include <vector>

namespace chiaro {

/// The targets compiled into this binary that this CPU can run, best first
/// (e.g. {"AVX2", "SSE4", "SSSE3", "SCALAR"}).
std::vector<std::string> simdTargets();

/// The portable target (the last of simdTargets()): the reference the others are held to.
std::string portableSimdTarget();

/// The target the kernels dispatch to now (the best of simdTargets(), unless forced).
std::string simdTarget();

/// Restricts dispatch to one target while alive (tests, benchmarks); throws UsageError
/// for a name not in simdTargets(). Process-wide: not for use while kernels run on other
/// threads.
class ForceSimdTarget {
  public:
    explicit ForceSimdTarget(const std::string& name);
    ~ForceSimdTarget();
    ForceSimdTarget(const ForceSimdTarget&) = delete;
    ForceSimdTarget& operator=(const ForceSimdTarget&) = delete;
};

} // namespace chiaro
