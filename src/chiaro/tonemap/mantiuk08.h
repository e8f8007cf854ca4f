#pragma once
// Mantiuk, Daly & Kerofsky 2008, "Display adaptive tone mapping" (ACM TOG 27(3), SIGGRAPH
// 2008): the global tone curve that keeps the image's visible contrasts as close as the
// display allows, found by optimisation — the lecture's "alternative to histogram
// adjustment", and the operator that knows the display it maps to.
//
// 1. The display (gamma-gain-offset with ambient light, the paper's eq. 1):
//      Ld(v) = (Lpeak - Lblack) v^gamma + Lblack + k/pi E_amb,     v in [0, 1]
//    with E_amb the ambient illuminance (lux) and k the screen's reflectivity. Its dynamic
//    range d = log10(Ld(1) / Ld(0)) is what the curve may spend.
// 2. The image's contrast statistics (the "conditional density" of the paper, sec. 4): the
//    log10 luminance l, a Gaussian pyramid without subsampling (the 5-tap kernel
//    [.05 .25 .4 .25 .05] à trous, taps 2^f apart, mirrored at the borders), and for band
//    f = 0..F-1 the pair (background b = level f+1, band-pass g = level f - level f+1),
//    counted in a histogram of b (0.1 log10 bins over [-8, 8]: the curve's 161 nodes) by g
//    (0.1 bins over [-0.7, 0.7]). F covers the bands down to 3 cycles/degree at
//    `pixelsPerDegree` (30: 15, 7.5, 3.75, 1.875 cpd).
// 3. The curve: node values y_i (log10 display cd/m²) as the sums of non-negative steps
//    d_l = y_{l+1} - y_l, with sum d_l <= d. Every histogram cell (background node i,
//    contrast (j - i) 0.1) asks that the display contrast between nodes i and j, after the
//    eye's response, equal the scene's:
//      minimise  sum_cells N (T(y_j - y_i, S(y_i)) - T(e (x_j - x_i), S_scene))^2
//    N the cell's count, e the contrast enhancement, T the contrast transducer (Mantiuk et
//    al. 2006: T(G, S) = sign(G) 3.291 ((1 + (S W)^3)^(1/3) - 1) / (0.2599 (3.433 + S W)^0.8),
//    W = 10^|G| - 1), S the sensitivity of Daly's CSF (VDP 1993) at the band's frequency
//    and the display luminance of the background (S_scene: at `sceneAdaptation` cd/m²). The
//    non-linear T is handled as the paper does: T(G) ~ K G with K re-evaluated at the
//    current curve, each step a quadratic programme (constraints d_l >= 0, sum d_l <= d),
//    until no step moves by more than 0.01 log10 (at most 200 rounds).
//    The curve's top is anchored at the display's peak: range left over goes to the bottom.
// 4. Colour: Cd = (C / L)^s Ld(L), with s from the local slope of the curve (Mantiuk et al.
//    2009, "Color correction for tone mapping": s = saturation (1 + 1.48) c^0.82 /
//    (1 + 1.48 c^0.82), c = dy/dx); the output is the display's linear value
//    (Cd - Ld(0)) / (Lpeak - Lblack) in [0, 1], which the file's transfer (sRGB by default)
//    encodes — the model's gamma describes the display, not the file.
//
// Where the paper leaves choices, chiaro follows pfstmo_mantiuk08 (Debian pfstools 2.2,
// Mantiuk's own implementation), so the curves agree (mantiuk08_test.cpp): the thresholds
// that move sub-bin contrasts above 0.0043 log10 into the first contrast bin, one pair of
// ±0.1 cells added wherever a background bin has a flat count (pfstmo's `~gradient_exist`
// is always true), the cells of contrast -0.7 … +0.6 (the loop bound excludes +0.7), the
// background-bin gaps ("frameworks") joined by a cell of 10% of the total count, and K = T(G)
// without the division when |G| < 1e-4. Its quadratic programmes are solved by an interior
// point method (GSL's mg_pdip), chiaro's by an exact active-set method.
//
// Luminance is the input's times nitsPerUnit times 2^EV, in cd/m² (pfstmo takes its input as
// cd/m²: compare with nitsPerUnit 1).
#include "chiaro/core/image.h"
#include "chiaro/tonemap/apply.h"

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace chiaro {

/// The display of step 1. The presets are pfstmo's: lcd (the default), lcd_office,
/// lcd_bright, crt.
struct DisplayModel {
    double gamma = 2.2;         ///< exponent of the display's response, [1, 5]
    double peak = 200;          ///< Lpeak, cd/m², > black
    double black = 0.8;         ///< Lblack: a black pixel with the display on, cd/m², >= 0
    double reflectivity = 0.01; ///< k, diffuse reflectance of the screen, [0, 1]
    double ambientLux = 60;     ///< E_amb, illuminance on the screen, lux, >= 0

    /// Ld(0): black plus the ambient light the screen reflects, cd/m².
    double offset() const;
    /// Ld(v) of step 1, v in [0, 1].
    double luminance(double v) const;
    /// log10(Ld(1) / Ld(0)).
    double dynamicRange() const;
    /// "lcd", "lcd_office", "lcd_bright", "crt", or pfstmo's "g=2.2:l=200:b=0.8:k=0.01:a=60"
    /// (any subset of the keys; the others from lcd). Throws UsageError naming what is wrong.
    static DisplayModel parse(std::string_view spec);
    std::string describe() const; ///< "g=2.2:l=200:b=0.8:k=0.01:a=60"
    void validate() const;        ///< ParameterError naming the field out of its domain
};

struct Mantiuk08Params {
    DisplayModel display;
    double contrastEnhancement = 1; ///< e of step 3, (0, 10]: > 1 exaggerates contrast
    /// Adaptation luminance of the scene's sensitivity S_scene, cd/m²; unset: each
    /// background's own luminance (pfstmo's --scene-y-adapt auto). pfstmo's default is 1000.
    std::optional<double> sceneAdaptation = 1000.0;
    double nitsPerUnit = 179;    ///< cd/m² per input unit, > 0
    double pixelsPerDegree = 30; ///< viewing: pixels per visual degree, (0, 1000]
    void validate() const;       ///< ParameterError naming the parameter out of its domain
};

/// The histogram of step 2.
struct ContrastHistogram {
    static constexpr int kNodes = 161;    ///< backgrounds: log10 L = -8 + 0.1 i
    static constexpr int kContrasts = 15; ///< g = -0.7 + 0.1 j
    static constexpr double kLowest = -8, kStep = 0.1;
    int bands = 0;
    std::vector<double> bandFrequency; ///< cycles per degree, per band
    std::vector<double> count;         ///< [band][contrast][node]
    double total = 0;                  ///< cells of non-zero contrast, over all bands
    bool outOfRange = false;           ///< some background fell outside [-8, 8]
    /// The image's positive luminance range (cd/m², the scale applied); 0 when black.
    double minLuminance = 0, maxLuminance = 0;
    double& at(int band, int contrast, int node) {
        return count[(std::size_t(band) * kContrasts + std::size_t(contrast)) * kNodes +
                     std::size_t(node)];
    }
    double at(int band, int contrast, int node) const {
        return count[(std::size_t(band) * kContrasts + std::size_t(contrast)) * kNodes +
                     std::size_t(node)];
    }
};

/// Step 2 on the image's luminance times `scale` (cd/m² per input unit, exposure included).
ContrastHistogram contrastHistogram(const Image& scene, double scale, double pixelsPerDegree = 30);

/// The tone curve: at log10 L = -8 + 0.1 i, the display's log10 cd/m².
struct Mantiuk08Curve {
    std::array<double, ContrastHistogram::kNodes> y{};
    int iterations = 0;     ///< quadratic programmes solved
    bool converged = false; ///< the last round moved no step by more than 0.01
    int variables = 0;      ///< steps d_l optimised (nodes the image spans)
    int equations = 0;      ///< histogram cells and joins
    /// log10 display cd/m² at log10 world cd/m² `x`, interpolated as pfstmo does (linearly
    /// in Ld over log10 L, constant beyond the ends).
    double displayLuminance(double log10World) const;
};

/// Step 3. Throws ParameterError for parameters out of range.
Mantiuk08Curve mantiuk08Curve(const ContrastHistogram& histogram, const Mantiuk08Params& params);

/// Daly's CSF (sensitivity, 1/threshold contrast) at `cyclesPerDegree` and adaptation
/// luminance `La` cd/m², as the operator uses it (image of 1 deg², viewing distance 0.5 m).
double dalyCsf(double cyclesPerDegree, double La);
/// The contrast transducer T(G, S) of step 3, G in log10 units.
double contrastTransducer(double G, double sensitivity);

/// Third-order Butterworth low-pass of the tone-curve nodes over frames (cut-off 0.5 Hz, the
/// filter pfstmo_mantiuk08 applies at 25, 30 or 60 fps, designed here for any rate), so that
/// a sequence's curve does not flicker; the result is clamped to the display's range.
class Mantiuk08TemporalFilter {
  public:
    Mantiuk08TemporalFilter(double fps, const DisplayModel& display);
    /// The filtered curve after this frame's `raw` one.
    Mantiuk08Curve filter(const Mantiuk08Curve& raw);

  private:
    std::array<double, 4> b_{}, a_{};
    std::vector<std::array<double, ContrastHistogram::kNodes>> x_, y_; ///< newest first
    double yMin_ = 0, yMax_ = 0;
};

struct Mantiuk08Report {
    Mantiuk08Curve curve; ///< as applied (after the temporal filter when there is one)
    DisplayModel display;
    bool outOfRange = false;
    double worldMin = 0, worldMax = 0; ///< log10 cd/m² of the image's positive luminance
    /// {world cd/m², display [0, 1], display cd/m²} over the image's range.
    std::vector<std::array<double, 3>> table;
};

class ToneMapSequence; // sequence.h

/// The operator: linear display RGB in [0, 1], to `out.display`, or straight to
/// `out.encoded` row by row with an encoder. In a sequence the curve goes through its
/// temporal filter (ToneMapSequence::filterCurve).
void mantiuk08(const Image& scene, const Mantiuk08Params& params, float exposure, float saturation,
               Mantiuk08Report* report, const DisplayEncoder* encoder, DisplayOutput& out,
               ToneMapSequence* sequence = nullptr);

Image mantiuk08(const Image& scene, const Mantiuk08Params& params, float exposure = 1,
                float saturation = 1, Mantiuk08Report* report = nullptr);

} // namespace chiaro
