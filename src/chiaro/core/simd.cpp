#include "chiaro/core/simd.h"

#include "chiaro/core/error.h"

#include <fmt/format.h>
#include <hwy/highway.h>
#include <hwy/targets.h>

namespace chiaro {

namespace {
std::int64_t targetOf(const std::string& name) {
    for (const std::int64_t t : hwy::SupportedAndGeneratedTargets())
        if (name == hwy::TargetName(t)) return t;
    return 0;
}
} // namespace

std::vector<std::string> simdTargets() {
    std::vector<std::string> names;
    // Highway numbers better targets with lower bits; the list comes lowest bit first.
    for (const std::int64_t t : hwy::SupportedAndGeneratedTargets())
        names.emplace_back(hwy::TargetName(t));
    return names;
}

std::string portableSimdTarget() {
    return simdTargets().back();
}

std::string simdTarget() {
    const std::vector<std::int64_t> targets = hwy::SupportedAndGeneratedTargets();
    return targets.empty() ? hwy::TargetName(HWY_STATIC_TARGET) : hwy::TargetName(targets.front());
}

ForceSimdTarget::ForceSimdTarget(const std::string& name) {
    const std::int64_t t = targetOf(name);
    if (t == 0) {
        std::string all;
        for (const std::string& n : simdTargets()) all += (all.empty() ? "" : ", ") + n;
        throw UsageError(fmt::format("SIMD target '{}' is not available here ({})", name, all));
    }
    hwy::SetSupportedTargetsForTest(t);
}

ForceSimdTarget::~ForceSimdTarget() {
    hwy::SetSupportedTargetsForTest(0);
}

} // namespace chiaro
