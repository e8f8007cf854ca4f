// Sequences: the adaptation's closed form, and every temporal operator converging on a
// step of brightness to what the still image gives.
#include "chiaro/core/error.h"
#include "chiaro/testing/test_util.h"
#include "chiaro/tonemap/operators.h"
#include "chiaro/tonemap/sequence.h"
#include "chiaro/tonemap/sequence_report.h"

#include <cmath>
#include <gtest/gtest.h>

using namespace chiaro;

TEST(Sequence, AdaptationFollowsTheExponentialInLogLuminance) {
    // From S to a constant T: log2 La(n) = log2 T + (log2 S - log2 T) exp(-n dt / tau), tau
    // the light constant going up, the dark one going down.
    for (auto [S, T] : {std::pair{1.0, 64.0}, {64.0, 1.0}}) {
        ToneMapSequence seq({.fps = 25, .tauLight = 0.4, .tauDark = 4.0});
        EXPECT_DOUBLE_EQ(seq.beginFrame(S), S); // the first frame adapts at once
        const double tau = T > S ? 0.4 : 4.0;
        for (int n = 1; n <= 60; ++n) {
            const double La = seq.beginFrame(T);
            const double expected =
                std::log2(T) + (std::log2(S) - std::log2(T)) * std::exp(-n / 25.0 / tau);
            ASSERT_NEAR(std::log2(La), expected, 1e-4) << S << " -> " << T << " frame " << n;
        }
        seq.reset();
        EXPECT_DOUBLE_EQ(seq.beginFrame(S), S); // a cut
    }
    EXPECT_THROW(ToneMapSequence({.fps = 0}), ParameterError);
    EXPECT_THROW(ToneMapSequence({.fps = 25, .tauLight = -1}), ParameterError);
}

namespace {
/// A textured frame whose luminance is `k` times a fixed pattern.
Image frame(float k) {
    return chiaro::testing::makeImage(96, 64, [k](int x, int y) {
        const float v = k * (0.05f + float((x * 7 + y * 3) % 23) / 23.0f) *
                        (x < 48 ? 1.0f : 20.0f); // a dark and a bright half
        return glm::vec3(v, 0.9f * v, 0.8f * v);
    });
}
double meanDisplay(const ToneMapResult& r) {
    double s = 0;
    for (int y = 0; y < r.display.height(); ++y)
        for (int x = 0; x < r.display.width(); ++x) s += r.display.at(x, y, 1);
    return s / double(r.display.width() * r.display.height());
}
} // namespace

// The scene turns 16 times brighter at frame 5: a still image of the bright scene looks as
// the dark one did (the operators expose for each frame), a sequence first shows the glare
// of the step and then adapts back down to the still's brightness.
TEST(Sequence, EveryTemporalOperatorAdaptsToAStepAndConvergesToTheStill) {
    for (Operator op : {Operator::Reinhard, Operator::Drago, Operator::Aces, Operator::Mantiuk08,
                        Operator::Segmented, Operator::Durand02}) {
        SCOPED_TRACE(std::string(operatorName(op)));
        ToneMapSettings still;
        const double stillBright = meanDisplay(toneMap(frame(16), op, still));
        ToneMapSequence seq({.fps = 25, .tauLight = 0.4, .tauDark = 4.0});
        ToneMapSettings s;
        s.sequence = &seq;
        double first = 0, prev = 0;
        for (int n = 0; n < 5; ++n) first = meanDisplay(toneMap(frame(1), op, s));
        EXPECT_NEAR(first, meanDisplay(toneMap(frame(1), op, still)), 2e-3); // adapted
        std::vector<double> after;
        for (int n = 0; n < 40; ++n) after.push_back(meanDisplay(toneMap(frame(16), op, s)));
        EXPECT_GT(after.front(), stillBright + 0.03) << "the step shows";
        // mantiuk08's curve filter is pfstmo's Butterworth, whose step response overshoots
        // (by 8% of the step); the eye-adaptation of the others approaches without.
        const bool butterworth = op == Operator::Mantiuk08;
        prev = after.front();
        for (double v : after) {
            if (!butterworth) {
                EXPECT_LE(v, prev + 1e-4); // adapting down, monotonically
            }
            EXPECT_GE(v, stillBright - (butterworth ? 0.015 : 2e-3));
            prev = v;
        }
        EXPECT_NEAR(after.back(), stillBright, 0.02) << "adapted after 1.6 s";
    }
}

TEST(Sequence, AConstantSequenceIsTheStillImage) {
    for (Operator op :
         {Operator::Reinhard, Operator::Mantiuk08, Operator::Segmented, Operator::Durand02}) {
        SCOPED_TRACE(std::string(operatorName(op)));
        ToneMapSequence seq;
        ToneMapSettings s;
        s.sequence = &seq;
        const Image f = frame(3);
        const ToneMapResult still = toneMap(f, op, ToneMapSettings{});
        for (int n = 0; n < 6; ++n) {
            const ToneMapResult r = toneMap(f, op, s);
            for (int y = 0; y < f.height(); y += 7)
                for (int x = 0; x < f.width(); x += 5)
                    ASSERT_NEAR(r.display.at(x, y, 1), still.display.at(x, y, 1), 1e-4) << n;
        }
    }
}

TEST(SequenceReport, DisplayMeanFollowsTheAdaptationAndAConstantSequenceHasNoFlicker) {
    // linear: display = a · 2^EV · C / La, so after a 16x brightening at frame 5 the display
    // mean is 16 · m0 · L0 / La(n), La(n) the closed-form exponential in log L (tau 0.4 s).
    const double fps = 25, tau = 0.4;
    ToneMapSequence seq({.fps = fps, .tauLight = tau, .tauDark = 4.0});
    ToneMapSettings s;
    s.key = 0.001; // nothing clips
    s.sequence = &seq;
    std::vector<SequenceFrame> frames;
    for (int n = 0; n < 20; ++n) {
        const ToneMapResult r = toneMap(frame(n < 5 ? 1.0f : 16.0f), Operator::Linear, s);
        frames.push_back({n / fps, r.parameters["frame_log_average"].get<double>(),
                          r.parameters["adapted_luminance"].get<double>(),
                          displayMeanLuminance(r, nullptr)});
    }
    const double m0 = frames[0].displayMean, L0 = frames[0].worldLogAverage,
                 L1 = frames[5].worldLogAverage;
    EXPECT_NEAR(L1 / L0, 16.0, 1e-3);
    std::vector<double> expected(20, m0);
    for (int n = 5; n < 20; ++n) {
        const double la = std::exp2(std::log2(L1) + (std::log2(L0) - std::log2(L1)) *
                                                        std::exp(-(n - 4) / fps / tau));
        expected[n] = 16.0 * m0 * L0 / la;
        EXPECT_NEAR(frames[n].displayMean, expected[n], 2e-4 * expected[n]) << n;
    }
    // Flicker: the input steps once by 4 stops; the display jumps with it and then comes
    // back as the eye adapts, the closed form's total change.
    double total = 0;
    for (int n = 1; n < 20; ++n) total += std::abs(std::log2(expected[n] / expected[n - 1]));
    const SequenceFlicker moving = sequenceFlicker(frames);
    EXPECT_EQ(moving.pairs, 19);
    EXPECT_NEAR(moving.input, 4.0 / 19, 1e-3);
    EXPECT_NEAR(moving.display, total / 19, 1e-3);

    // A constant sequence: the same display every frame, 0 flicker, encoded or not.
    ToneMapSequence still;
    s.sequence = &still;
    EncodeOptions e;
    std::vector<SequenceFrame> flat;
    for (int n = 0; n < 6; ++n) {
        const ToneMapResult r = toneMap(frame(3.0f), Operator::Reinhard, s, &e);
        flat.push_back({n / fps, r.parameters["frame_log_average"].get<double>(),
                        r.parameters["adapted_luminance"].get<double>(),
                        displayMeanLuminance(r, &e)});
    }
    EXPECT_GT(flat[0].displayMean, 0.05);
    const SequenceFlicker none = sequenceFlicker(flat);
    EXPECT_EQ(none.display, 0.0);
    EXPECT_EQ(none.input, 0.0);
    const Image plot = makeSequencePlot(frames, "test");
    EXPECT_EQ(plot.width(), 960);
    EXPECT_EQ(plot.height(), 560);
}

TEST(SequenceReport, DecodedCodesGiveTheFloatDisplaysMean) {
    ToneMapSettings s;
    EncodeOptions e;
    e.bits = 16;
    const ToneMapResult coded = toneMap(frame(2.0f), Operator::Reinhard, s, &e);
    const ToneMapResult linear = toneMap(frame(2.0f), Operator::Reinhard, s);
    EXPECT_NEAR(displayMeanLuminance(coded, &e), displayMeanLuminance(linear, nullptr), 1e-4);
    e.transfer = Transfer::Pq;
    EXPECT_TRUE(std::isnan(displayMeanLuminance(coded, &e)));
}

TEST(Sequence, ReinhardsAutomaticWhiteGlidesWithTheAdaptedRange) {
    // A grey field whose highlights (10% of the pixels) jump from 4x to 256x the grey:
    // the 99th percentile jumps with them. Reinhard's automatic white,
    // 1.5 * 2^(log2 high - log2 low - 5), must follow the adapted range, each end going as
    // the adaptation's closed form: log2 high(n) = log2 H + (log2 H0 - log2 H) exp(-n dt / tau),
    // with the light constant (the highlights got brighter), and not jump with the frame.
    auto frame = [](float highlight) {
        Image img(100, 100, 3);
        for (int y = 0; y < 100; ++y)
            for (int x = 0; x < 100; ++x)
                img.setRgb(x, y, glm::vec3(y < 10 ? highlight : (x % 2 ? 0.5f : 2.0f)));
        return img;
    };
    const Image before = frame(4.0f), after = frame(256.0f);
    const LuminanceStats s0 = computeLuminanceStats(before), s1 = computeLuminanceStats(after);
    ASSERT_GT(s1.high, 30 * s0.high); // the step is in the range, not only the maximum
    const double fps = 25, tau = 0.4;
    ToneMapSequence seq({.fps = fps, .tauLight = tau, .tauDark = 4.0});
    ToneMapSettings settings;
    settings.sequence = &seq;
    const auto whiteOf = [](double low, double high) {
        return 1.5 * std::exp2(std::log2(high) - std::log2(low) - 5);
    };
    const double w0 = toneMap(before, Operator::Reinhard, settings).parameters["white"];
    EXPECT_NEAR(w0, whiteOf(s0.low, s0.high), 1e-5 * w0);
    double previous = w0;
    for (int n = 1; n <= 10; ++n) {
        const ToneMapResult r = toneMap(after, Operator::Reinhard, settings);
        const double decay = std::exp(-n / fps / tau);
        const double high =
            std::exp2(std::log2(s1.high) + (std::log2(s0.high) - std::log2(s1.high)) * decay);
        const double low =
            std::exp2(std::log2(s1.low) + (std::log2(s0.low) - std::log2(s1.low)) * decay);
        const double w = r.parameters["white"];
        EXPECT_NEAR(w, whiteOf(low, high), 1e-4 * w) << "frame " << n;
        EXPECT_GT(w, previous) << "frame " << n; // rises smoothly, never overshoots
        EXPECT_LT(w, whiteOf(s1.low, s1.high)) << "frame " << n;
        previous = w;
    }
}
