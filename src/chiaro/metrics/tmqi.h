#pragma once
// Tone Mapped image Quality Index (TMQI): Yeganeh & Wang, "Objective quality assessment of
// tone-mapped images", IEEE Transactions on Image Processing 22(2), 2013. A score in
// [0, 1] for a display image made from an HDR one, as the authors' reference code (TMQI
// 1.0) computes it:
//
//   Q = a S^alpha + (1 - a) N^beta,   a = 0.8012, alpha = 0.3046, beta = 0.7088
//
// S, structural fidelity: at 5 scales (2x2 box downsampling between them) the mean over the
// image of the local
//   s = (2 s1' s2' + C1) / (s1'^2 + s2'^2 + C1) . (s12 + C2) / (s1 s2 + C2),
// C1 = 0.01, C2 = 10, with the local standard deviations s1 (HDR), s2 (display) and their
// covariance s12 in an 11x11 Gaussian window (sigma 1.5, only where it fits: MATLAB's
// 'valid'), and s' = Phi((s - u) / (u / 3)) the probability that a contrast is seen: u =
// 128 / (1.4 CSF(f)), CSF the Mannos & Sakrison 1974 fit 100 . 2.6 (0.0192 + 0.114 f)
// exp(-(0.114 f)^1.1) at f = 16, 8, 4, 2, 1 cycles/degree for the scales; the scales
// combine as prod S_l^w_l, w = (0.0448, 0.2856, 0.3001, 0.2363, 0.1333). The HDR luminance
// is first stretched to [0, 2^32 - 1] (min to max), the display's is its code values' luma
// on 0..255 (Rec.709 weights on the encoded values, as the reference code does).
//
// N, statistical naturalness: the product of the brightness likelihood (Gaussian of the
// display luma's mean, mu 115.94, sigma 27.99) and the contrast likelihood (Beta(4.4, 10.1)
// of the mean standard deviation of 11x11 blocks, divided by 64.29), each over its peak.
// The reference code zero-pads the last partial blocks; chiaro uses the whole blocks only.
//
// What it does not capture (docs/tonemapping.md): colour, banding and noise that keep the
// local structure, temporal behaviour, and any preference a viewer has beyond "structure
// preserved, brightness and contrast like a natural image" — a witness, not a judge.
#include "chiaro/core/image.h"

#include <array>

namespace chiaro {

struct TmqiResult {
    double Q = 0;                          ///< the index
    double S = 0;                          ///< structural fidelity
    double N = 0;                          ///< statistical naturalness
    std::array<double, 5> scales{};        ///< S_l, finest first
    double brightness = 0, contrast = 0;   ///< N's two factors
    double meanLuma = 0, meanBlockStd = 0; ///< display luma 0..255: N's statistics
};

/// Smallest side TMQI takes: the 11-pixel window must fit at the fifth scale.
inline constexpr int kTmqiMinSide = 176;

/// `hdr`: scene-referred RGB (any unit). `display`: the tone-mapped image as the file holds
/// it, display-encoded values in [0, 1] (sRGB-coded, not linear), the same size. Throws
/// UsageError for mismatched or too small images.
TmqiResult tmqi(const Image& hdr, const Image& display);

/// Same, for the code values of a file (8 or 16 bits: code / max).
TmqiResult tmqi(const Image& hdr, const EncodedImage& display);
/// Same, for linear display RGB in [0, 1] (what the operators give), sRGB-encoded first as
/// an SDR file would be.
TmqiResult tmqiOfLinearDisplay(const Image& hdr, const Image& displayLinear);
/// The naturalness alone, from the display luma statistics (for tests and explanations).
double tmqiNaturalness(double meanLuma, double meanBlockStd, double* brightness = nullptr,
                       double* contrast = nullptr);

} // namespace chiaro
