#pragma once
// Ward Larson, Rushmeier, Piatko 1997, "A visibility matching tone reproduction operator
// for high dynamic range scenes" — histogram adjustment, the lecture's "histogram
// approach". Reference implementation: Radiance `pcond`; our options mirror its flags.
//
//  1. World luminance Lw in cd/m^2 (input units x nitsPerUnit; 179 lm/W for Radiance).
//  2. Foveal image: box averages of about 1 degree (pixels per degree = width / fov), never
//     finer than the pixels (a side with fewer pixels than degrees gets a sample a pixel).
//  3. Histogram of brightness B = ln(Lw) of the foveal samples (100 bins), cumulative P.
//  4. Naive mapping: ln Ld = ln Ldmin + (ln Ldmax - ln Ldmin) P(ln Lw).
//  5. Ceiling on each bin so the mapping never exaggerates contrast, repeated until the
//     trimmings are under 2.5% of the original total:
//       linear:  f(b) <= T db / (ln Ldmax - ln Ldmin)           (dLd/dLw <= Ld/Lw)
//       human:   f(b) <= T db Lw dLt(Ld) / (dLt(Lw) Ld (ln Ldmax - ln Ldmin)),
//     with dLt the threshold-versus-intensity function of Ferwerda et al. 1996.
//     If the histogram total falls below 2.5% of the original the scene range fits the
//     display and the mapping is linear instead (max -> Ldmax; with `sensitivity`, Ward
//     1994's contrast-based scale factor, as pcond does).
//  6. Display value (Ld - Ldmin) / (Ldmax - Ldmin), applied through luminance.
// Human-vision options (pcond -s -v -a -c; -h = all four):
//  - acuity: detail finer than the resolvable frequency at the local adaptation
//    (Shaler 1937: 17.25 atan(1.4 log10 La + 0.35) + 25.72 cycles/degree) is blurred,
//    by interpolating in a 2x2 box pyramid;
//  - veil: 8% of the light reaching each foveal sample is replaced by a glare veil, the
//    cos(theta)/theta^2-weighted average of all other samples (Holladay/Moon & Spencer),
//    added to the image as well as to the adaptation;
//  - scotopic: below 5.62 cd/m^2 colour fades linearly to the grey of the scotopic
//    luminance, fully grey below 0.0056 cd/m^2 (mesopic range).
#include "chiaro/core/image.h"
#include "chiaro/tonemap/apply.h"

#include <array>
#include <vector>

namespace chiaro {

/// The samples the histogram counts.
enum class WardSamples {
    /// Radiance pcond's (pcond3.c `comphist`, `mkbrmap`): the foveal samples plus 16 × as
    /// many point samples of the full-resolution image (at most one a pixel), the two sets
    /// weighted equally; the range from the extremes of both (the top × 1.01, within
    /// 1e-7 … 1e7 cd/m²), the bottom bin duplicated below the minimum and half of the next
    /// bin's count moved into it (pcond's "false samples"); trimmed until the trimmings are
    /// under the tolerance of the current total. A sun disc smaller than a foveal sample
    /// still reaches the curve's range. The default.
    Pcond,
    /// The paper's: the foveal samples alone over their own range, trimmed until the
    /// trimmings are under the tolerance of the original total.
    Foveal,
};

struct WardHistogramParams {
    double nitsPerUnit = 179.0; ///< cd/m^2 per input unit, > 0
    double ldmax = 100.0;       ///< display maximum, cd/m^2, > 0
    double contrast = 100.0;    ///< display dynamic range Ldmax / Ldmin, > 1
    double fovDegrees = 40.0;   ///< horizontal field of view, (0, 180)
    int bins = 100;             ///< histogram bins, [10, 10000]
    bool sensitivity = false;   ///< human contrast-sensitivity ceiling (-s)
    bool veil = false;          ///< veiling glare (-v)
    bool acuity = false;        ///< acuity loss (-a)
    bool scotopic = false;      ///< scotopic colour loss (-c)
    double tolerance = 0.025;   ///< trimming tolerance, fraction of the total
    WardSamples samples = WardSamples::Pcond;
    /// Throws ParameterError naming the parameter that is outside its domain.
    void validate() const;
};

struct WardHistogramReport {
    bool linear = false; ///< fell back to linear scaling (the range fits)
    int iterations = 0;
    double trimmedFraction = 0; ///< of the original histogram total
    int fovealWidth = 0, fovealHeight = 0;
    double worldMin = 0, worldMax = 0; ///< foveal luminance range, cd/m^2
    double adaptation = 0;             ///< log-average foveal luminance, cd/m^2
    /// The tone curve: {world cd/m^2, display [0,1], display cd/m^2}.
    std::vector<std::array<double, 3>> curve;
};

/// The fitted mapping from world luminance (cd/m^2) to display luminance (cd/m^2).
class WardMapping {
  public:
    double displayLuminance(double worldNits) const;
    /// (Ld - Ldmin) / (Ldmax - Ldmin); Ld / Ldmax when linear (proportional)
    double displayValue(double worldNits) const;
    bool linear = false;
    double linearScale = 1; ///< Ld = linearScale * Lw when linear
    double ldmin = 1, ldmax = 100;
    double bmin = 0, bmax = 0;      ///< ln of the foveal luminance range
    std::vector<double> cumulative; ///< at bin edges, 0..1
};

/// Fits the mapping on the foveal luminance samples and (WardSamples::Pcond) the point
/// samples of the image (cd/m^2). Exposed for tests.
WardMapping fitWardMapping(const std::vector<float>& fovealNits,
                           const std::vector<float>& pointNits, const WardHistogramParams& params,
                           WardHistogramReport* report = nullptr);

/// Ferwerda et al. 1996 threshold-versus-intensity: the just-noticeable luminance
/// difference (cd/m^2) at adaptation luminance La (cd/m^2).
double thresholdVersusIntensity(double La);

/// Shaler 1937 visual acuity, cycles per degree, at adaptation La (cd/m^2).
double visualAcuity(double La);

Image wardHistogram(const Image& scene, const WardHistogramParams& params, float exposure = 1,
                    float saturation = 1, WardHistogramReport* report = nullptr);

/// Same, writing to `out.display`, or straight to `out.encoded` row by row with an encoder.
void wardHistogram(const Image& scene, const WardHistogramParams& params, float exposure,
                   float saturation, WardHistogramReport* report, const DisplayEncoder* encoder,
                   DisplayOutput& out);

} // namespace chiaro
