#pragma once
// Helpers shared by the tests: synthetic images and the path of the shared test data.
#include "chiaro/core/image.h"

#include <cmath>
#include <filesystem>
#include <functional>
#include <gtest/gtest.h>
#include <random>
#include <string>
#include <vector>

namespace chiaro::testing {

/// ../shared/data/<rel>, or empty when the shared data folder is absent.
inline std::filesystem::path sharedData(const std::string& rel) {
    const std::filesystem::path p = std::filesystem::path(CHIARO_SHARED_DATA) / rel;
    return std::filesystem::exists(p) ? p : std::filesystem::path();
}

/// A fresh empty folder under the build tree for one test's files.
inline std::filesystem::path tempDir(const std::string& name) {
    const auto dir = std::filesystem::path(CHIARO_TEST_TMP) / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

/// The robustness tests' mutants of a valid file: its prefixes at every 1/`parts` (the
/// empty one included) and `flips` copies with 1..4 bytes overwritten at random (seeded).
inline std::vector<std::string> truncationsAndFlips(const std::string& good, int parts, int flips,
                                                    unsigned seed) {
    std::mt19937 rng(seed);
    std::vector<std::string> out;
    for (int k = 0; k < parts; ++k)
        out.push_back(good.substr(0, good.size() * std::size_t(k) / std::size_t(parts)));
    for (int k = 0; k < flips; ++k) {
        std::string m = good;
        for (int f = 0; f < 1 + k % 4; ++f) m[rng() % m.size()] = char(rng() % 256);
        out.push_back(m);
    }
    return out;
}

/// An RGB image whose pixel (x, y) is f(x, y).
inline Image makeImage(int w, int h, const std::function<glm::vec3(int, int)>& f) {
    Image img(w, h, 3);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) img.setRgb(x, y, f(x, y));
    return img;
}

/// A grey HDR ramp: luminance spanning `stops` stops left to right, from `base`.
inline Image makeRamp(int w, int h, double base, double stops) {
    return makeImage(w, h, [&](int x, int) {
        return glm::vec3(float(base * std::exp2(stops * x / double(w - 1))));
    });
}

} // namespace chiaro::testing

#define CHIARO_SKIP_WITHOUT(path)                                                                  \
    if ((path).empty()) GTEST_SKIP() << "shared test data absent (../shared/data): skipped"
