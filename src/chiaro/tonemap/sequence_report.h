#pragma once
// What a tone-mapped sequence did over time, for its summary, its JSON and its plot: per
// frame the world's log-average, the eye's adapted luminance and the display's mean, and a
// flicker metric comparing the display's frame-to-frame change with the input's.
//
// Flicker: the mean over consecutive frames of |log2(m_t / m_(t-1))|, in stops per frame,
// of the display's mean luminance and of the input's log-average. A constant input gives 0
// for both. Operators that normalise each frame by its own statistics hold the display
// still while the input changes, and make the display jump when only part of the scene
// changes (a light switched on in a corner); with the eye's adaptation a step of the input
// shows as a jump followed by an exponential return over the adaptation time. Read the
// display's figure against the input's, and the plot for the shape.
#include "chiaro/core/image.h"
#include "chiaro/io/encode.h"
#include "chiaro/tonemap/operators.h"

#include <span>
#include <string>

namespace chiaro {

struct SequenceFrame {
    double seconds = 0;         ///< the frame's time from the first
    double worldLogAverage = 0; ///< the frame's own log-average, input units
    double adapted = 0;         ///< the eye's adapted luminance, input units
    double displayMean = 0;     ///< mean display luminance, relative (display white = 1)
};

struct SequenceFlicker {
    double display = 0; ///< mean |Δ log2 displayMean| per frame, stops
    double input = 0;   ///< mean |Δ log2 worldLogAverage| per frame, stops
    int pairs = 0;      ///< consecutive frame pairs with positive means on both sides
};

SequenceFlicker sequenceFlicker(std::span<const SequenceFrame> frames);

/// The mean display luminance of a tone-mapped frame, relative to display white: the float
/// display image's, or the codes decoded through `encode`'s transfer (sRGB, gamma,
/// linear). NaN for PQ and HLG signals, whose relative luminance is not on this scale.
double displayMeanLuminance(const ToneMapResult& r, const EncodeOptions* encode);

/// A plot over time: the world's log-average and the adapted luminance (log scale, top) and
/// the display's mean (bottom), display-linear RGB for writeImage.
Image makeSequencePlot(std::span<const SequenceFrame> frames, const std::string& title,
                       int width = 960, int height = 560);

} // namespace chiaro
