#pragma once
// PNG chunks that OpenImageIO 2.4 does not write: cICP (PNG Third Edition, 2025), which
// says in ITU-T H.273 code points how the samples are to be shown. It is how an HDR PNG
// (PQ or HLG, BT.2020) is marked; Chrome, Safari and ffmpeg read it.
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace chiaro {

/// H.273 code points: colour primaries, transfer characteristics, matrix coefficients
/// (0: RGB, the only one PNG allows), video full range flag (1).
struct Cicp {
    std::uint8_t primaries = 1, transfer = 13, matrix = 0, fullRange = 1;
    bool operator==(const Cicp&) const = default;
};
inline constexpr Cicp kCicpBt2020Pq{9, 16, 0, 1};
inline constexpr Cicp kCicpBt2020Hlg{9, 18, 0, 1};

/// Marks the PNG file held in `png` with `cicp`: a cICP chunk right after IHDR, and the
/// gAMA, cHRM, sRGB and iCCP chunks dropped (a reader that does not know cICP would
/// otherwise show the samples as sRGB). `name` is for the error: std::runtime_error when
/// `png` is not a PNG file.
void setPngCicp(std::vector<unsigned char>& png, Cicp cicp, const std::string& name);

/// The cICP of a PNG file in memory, if it has one (and is a PNG).
std::optional<Cicp> pngCicp(std::span<const unsigned char> png);

/// The types of the chunks of a PNG file in memory, in order ("IHDR", "cICP", ...).
std::vector<std::string> pngChunkTypes(std::span<const unsigned char> png);

} // namespace chiaro
