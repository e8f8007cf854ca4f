#pragma once
// Environment maps: the radiance arriving from every direction, as an equirectangular
// (latitude-longitude) image of RGB luminance in cd/m², top row the zenith (+Y), centre
// column looking along -Z (the layout of common/ibl.glsl's equirectDirection).
//
// Units: a file's values times `nitsPerUnit` are cd/m². Default: the EXR's `whiteLuminance`
// attribute (the luminance, in cd/m², of RGB (1, 1, 1)) where present — chiaro render's
// --hdr-out writes 1 — else 179, the Radiance convention (watts/sr/m² to cd/m² at 179 lm/W)
// that chiaro tonemap's --nits uses too.
#include "chiaro/core/image.h"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace chiaro::env {

/// How a file's pixels were laid out.
enum class EnvironmentLayout { Equirect, HorizontalCross, VerticalCross };

struct EnvironmentOptions {
    /// cd/m² per file unit; unset: the file's whiteLuminance, else 179.
    std::optional<double> nitsPerUnit;
    /// Refused above this many pixels, before any are decoded (the header is read first).
    std::uint64_t maxPixels = std::uint64_t(1) << 27; // 128 M: a 16k x 8k equirect
};

struct EnvironmentReport {
    EnvironmentLayout layout = EnvironmentLayout::Equirect;
    int fileWidth = 0, fileHeight = 0;
    double nitsPerUnit = 179;
    std::string nitsSource; ///< "--environment-nits-per-unit", "whiteLuminance" or "default"
    std::uint64_t nonFinite = 0, negative = 0; ///< texel channels set to 0
};

/// Reads an environment: an equirect (2:1) or a cube cross (4:3 horizontal, 3:4 vertical, in
/// the layout of HDRShop and the DirectX samples, each cell seen from inside: +Y above, -Y
/// below, +X +Z -X -Z across from left to right; a vertical cross has -Z below -Y, upside
/// down; see cubeToCross). Crosses are resampled to an equirect of
/// 4 face widths. NaN, infinite and negative values are counted and set to 0. Throws IoError
/// naming the file for a missing or unreadable file, another aspect ratio, a map under 8x4
/// texels or over `maxPixels`.
Image loadEnvironment(const std::filesystem::path& path, const EnvironmentOptions& options = {},
                      EnvironmentReport* report = nullptr);

/// Validates an equirect already in memory (tests, the sky): RGB, 2:1, at least 8x4; clamps
/// NaN and negative values to 0 and returns how many there were. Throws Error naming `what`.
std::uint64_t sanitizeEnvironment(Image& equirect, const std::string& what);

/// The solid angle of one texel of row y of a W x H equirect: (2 pi / W)(cos theta0 -
/// cos theta1), exact; a row's texels sum to the band's area and all rows to 4 pi.
double equirectTexelSolidAngle(int y, int width, int height);

/// An equirect reduced to at most `maxWidth` wide by averaging blocks of 2^k x 2^k texels
/// weighted by their solid angles (so that the radiant power of every block is kept). A map
/// no wider is returned as a copy.
Image downsampleEquirect(const Image& equirect, int maxWidth);

/// The equirect turned by `degrees` about +Y (right-handed: +90 takes what was at -Z to -X),
/// resampled bilinearly; the renderer's --environment-rotation turns it the same way.
Image rotateEquirect(const Image& equirect, float degrees);

/// The unit direction through the centre of texel (x, y) of a width x height equirect.
glm::vec3 equirectTexelDirection(int x, int y, int width, int height);

/// Bilinear sample of an equirect along unit direction d (wrapping in azimuth).
glm::vec3 sampleEquirect(const Image& equirect, glm::vec3 d);

} // namespace chiaro::env
