#pragma once
// Durand & Dorsey 2002, "Fast bilateral filtering for the display of high-dynamic-range
// images" (SIGGRAPH 2002): split the log luminance into a base layer (edge-preserving
// blur) and the detail; compress only the base.
//
//   l = ln I, I = (20 R + 40 G + B) / 61 (Durand's intensity, from his web page, as pfstmo;
//           black pixels take the darkest positive value)
//   B = bilateral(l; sigma_s pixels, sigma_r in ln units),   D = l - B
//   cf = min(1, C / (B_99 - B_1))      (B_1, B_99: 1st and 99th percentiles of B, as pfstmo)
//   ln Id = cf (B - B_99) + D + ln 2^EV          (the paper's anchoring: B_99 -> display 1;
//           in a sequence B_99 + ln(adapted / frame log-average): the eye's adaptation)
//   C_d = (C / I)^s Id,  s = saturation · (1 + k1) cf^k2 / (1 + k1 cf^k2), k1 = 1.48, k2 = 0.82
// The last line is the colour correction of Mantiuk et al. 2009 ("Color correction for tone
// mapping"), which pfstmo_durand02 applies too. C is pfstmo's --base-contrast: the range of
// the compressed base layer in ln units (5: 148:1). Debian's pfstmo 2.2 anchors B_99 at 1
// as here (older pfstmo anchored B_1 at e^-4.3); it lets cf exceed 1 (expanding the
// contrast of low-range images), chiaro does not.
//
// The bilateral filter is a bilateral grid (Paris & Durand 2006, Chen, Paris & Durand
// 2007): cells of sigma_s / 2 pixels by sigma_r / 2, the pixels splatted to their spatial
// cell and linearly between two range cells, a separable Gaussian blur of 2 cells in all
// three axes, and the base read back by trilinear interpolation, value over weight. pfstmo
// uses Durand's own approximation (piecewise-linear in intensity, FFT convolutions); the
// two agree to the tolerance of durand_test.cpp. The cell arithmetic and the formulas above
// are shaders/common/durand.glsl's, which the renderer's GPU passes share
// (render/passes/tonemap/durand_gpu.h).
#include "chiaro/core/image.h"
#include "chiaro/tonemap/apply.h"
#include "chiaro/tonemap/luminance_stats.h"

#include <optional>

namespace chiaro {

struct DurandParams {
    std::optional<double> sigmaS; ///< pixels; unset: 2% of the image's long side (the paper's)
    double sigmaR = 0.4;          ///< ln units, > 0 (pfstmo's default)
    double baseContrast = 5.0;    ///< C, ln units, > 0 (pfstmo's default)
    /// Throws ParameterError naming the parameter that is outside its domain.
    void validate() const;
};

/// The bilateral grid's geometry for an image (the range axis's depth depends on the
/// image's range: durandDepth of common/durand.glsl).
struct DurandGridGeometry {
    double sigmaS = 0;                     ///< pixels, as used
    float cell = 1, invCell = 1;           ///< pixels per spatial cell (sigma_s / 2, at least 1)
    int width = 0, height = 0;             ///< spatial cells
    float cellRange = 1, invCellRange = 1; ///< ln units per range cell (sigma_r / 2)
    float spatialSigmaCells = 2; ///< the blur's sigma in spatial cells (2 unless cells are 1 px)
    float rangeSigmaCells = 2;   ///< and in range cells
};
DurandGridGeometry durandGridGeometry(int width, int height, const DurandParams& params);

struct DurandReport {
    double sigmaS = 0;                ///< pixels, as used
    double intensityFloor = 1;        ///< the darkest positive I, which black pixels take
    double baseLow = 0, baseHigh = 0; ///< B_1 and B_99, ln units
    double compression = 1;           ///< cf
    double saturation = 1;            ///< s, as applied
    int gridWidth = 0, gridHeight = 0, gridDepth = 0;
};

/// The base layer B (ln intensity), one channel; for tests and for pictures of the layers.
Image durandBase(const Image& scene, const DurandParams& params, DurandReport* report = nullptr);

/// The operator: linear display RGB in [0, 1].
Image durand(const Image& scene, const DurandParams& params, const LuminanceStats& stats,
             float exposure = 1, float saturation = 1, DurandReport* report = nullptr);

/// Same, writing to `out.display`, or straight to `out.encoded` row by row with an encoder.
/// `anchor` (ln units) moves the anchor to B_99 + anchor: a sequence's ln(adapted / frame
/// log-average), so that the picture follows the eye's adaptation as the global curves'
/// exposure does (0: the still image).
void durand(const Image& scene, const DurandParams& params, const LuminanceStats& stats,
            float exposure, float saturation, DurandReport* report, const DisplayEncoder* encoder,
            DisplayOutput& out, double anchor = 0);

} // namespace chiaro
