#pragma once
// A CT-like head phantom, made here (no scan is bundled): the demo's, the benchmark's and
// the command-line tests' volume. Hounsfield units over a 240 mm field of view (LPS: x to
// the patient's left, y posterior, z superior), as a CT scanner writes them: air −1000,
// fat −90, soft tissue 40, brain 30–40, cerebrospinal fluid 8, cancellous bone ~400,
// cortical bone ~1200. The shapes (skin, a skull with eye sockets, nasal cavity and foramen
// magnum, the jaw and teeth, the brain and its ventricles, the sinuses, seven vertebrae)
// are smooth implicit solids, anti-aliased over one voxel as a scanner's partial-volume
// effect blurs them, plus low-frequency texture and white noise of `noise` HU.
#include "chiaro/core/enum_names.h"
#include "chiaro/volume/volume.h"

#include <cstdint>

namespace chiaro {

/// What to make: the head, or a dense test field for benchmarks.
enum class PhantomKind {
    Head,  ///< the CT head above
    Gyroid ///< sin x cos y + sin y cos z + sin z cos x over 8 periods (scaled to ±1000): a
           ///< surface through every part of the grid
};
inline constexpr EnumName<PhantomKind> kPhantomKindNames[] = {{PhantomKind::Head, "head"},
                                                              {PhantomKind::Gyroid, "gyroid"}};

struct PhantomParams {
    PhantomKind kind = PhantomKind::Head;
    int size = 192;         ///< samples along each axis (16..1024)
    float noise = 12.0f;    ///< standard deviation of the scanner's noise, HU (0..200)
    std::uint32_t seed = 1; ///< of the noise

    /// Throws ParameterError ("size", "noise").
    void validate() const;
};

/// The phantom, sampled at `size`³ (float samples, stored type int16, units mm).
Volume makeHeadPhantom(const PhantomParams& params = {});

} // namespace chiaro
