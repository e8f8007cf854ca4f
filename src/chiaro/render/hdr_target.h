#pragma once
// How the renderer stores its HDR frame (`hdr`, the lighting pass's output), the choice of the
// DirectX 9 HDRFormats sample made in a deferred renderer:
//   - float targets: RGBA16F (the default, 64 bits a pixel), RGBA32F (128), R11F_G11F_B10F (32),
//     written and read by the GPU's own conversions;
//   - packed encodings of shaders/common/hdr_encodings.glsl — RGBE8, RGBM6, RGBM8, RGBD,
//     LogLuv32, LogLuv24, RGB9E5 — 32 bits a pixel in an R32UI texture, encoded by the
//     lighting pass and decoded texel by texel by every pass that reads `hdr`
//     (shaders/common/hdr_target.glsl), on the CPU by the same formulas (read()).
// Pre-exposure (Lagarde & de Rousiers 2014, "Moving Frostbite to PBR" §5.1; Unreal's
// "pre-exposure"): the target holds cd/m² × a factor from the previous frame, so that the codes
// are spent where the display will look: the wide-range storages store the adapted luminance
// at the key (0.18); the fixed-range ones (RGBM's 0..6, RGBD's 0..255, LogLuv24's 2^-12..2^4)
// fit their window to the frame's highlights (common/pre_exposure.glsl). Every reader
// divides it back out; on a camera cut the renderer settles it first (Renderer::render).
// The float formats RGBA16F and RGBA32F keep cd/m² as they are.
#include "chiaro/core/enum_names.h"
#include "chiaro/core/image.h"
#include "chiaro/gpu/gl.h"
#include "chiaro/hdr/encodings.h"
#include "chiaro/render/graph.h"

#include <optional>
#include <string>
#include <vector>

namespace chiaro::render {

enum class HdrStorage {
    Rgba16f,
    Rgba32f,
    R11g11b10f,
    Rgbe8,
    Rgbm6,
    Rgbm8,
    Rgbd,
    LogLuv32,
    LogLuv24,
    Rgb9e5
};

/// As the CLI spells them (--hdr-format).
inline constexpr EnumName<HdrStorage> kHdrStorageNames[] = {{HdrStorage::Rgba16f, "rgba16f"},
                                                            {HdrStorage::Rgba32f, "rgba32f"},
                                                            {HdrStorage::R11g11b10f, "r11g11b10f"},
                                                            {HdrStorage::Rgbe8, "rgbe8"},
                                                            {HdrStorage::Rgbm6, "rgbm6"},
                                                            {HdrStorage::Rgbm8, "rgbm8"},
                                                            {HdrStorage::Rgbd, "rgbd"},
                                                            {HdrStorage::LogLuv32, "logluv32"},
                                                            {HdrStorage::LogLuv24, "logluv24"},
                                                            {HdrStorage::Rgb9e5, "rgb9e5"}};

struct HdrTarget {
    HdrStorage storage = HdrStorage::Rgba16f;
    /// The texels hold cd/m² × a pre-exposure (HdrTargetBlock). Ignored (false) for RGBA16F
    /// and RGBA32F: see HdrTarget::make.
    bool preExposed = false;

    /// `storage`, pre-exposed when asked and the storage is neither RGBA16F nor RGBA32F.
    static HdrTarget make(HdrStorage storage, bool preExpose);
    /// The texture's GL format: the float format, or GL_R32UI for a packed encoding.
    GLenum textureFormat() const;
    /// The encoding of a packed target; unset for the float formats.
    std::optional<hdr::HdrFormat> encoding() const;
    /// Bits a pixel takes in memory (LogLuv24's 24 bits sit in a 32-bit texel).
    int bitsPerPixel() const;
    /// Whether readers need the HdrTargetBlock buffer (`hdr.block`): packed or pre-exposed.
    bool needsBlock() const { return encoding() || preExposed; }
    /// The largest value a float target holds (cd/m² × pre-exposure); the writer clamps to it.
    float largest() const;
    /// The window of a fixed-range storage (RGBM, RGBD, LogLuv24), which the pre-exposure
    /// places (common/pre_exposure.glsl): its largest value, and its floor (RGBM, RGBD: the
    /// rounding error reaches 20%; LogLuv24: its lowest code); both 0 for the wide-range
    /// storages.
    float preExposureTop() const;
    float preExposureFloor() const;
    /// The pre-exposure for the frame after one stored with `previous` whose adaptation gave
    /// `exposure` and `adapted` (cd/m²) and whose high luminance percentile is `high`.
    float nextPreExposure(float exposure, float adapted, float high, float previous) const;
    /// The defines of hdr_target.glsl, for the writer and every reader of `hdr`.
    std::vector<std::string> defines() const;
    /// The HdrTargetBlock buffer's contents for a pre-exposure: the std430 layout of
    /// hdr_target.glsl (pre-exposure, padding, LogLuv24's rows for a LogLuv24 target).
    std::vector<std::uint32_t> block(float preExposure) const;
    /// The target's texture read back as RGB cd/m² (row 0 at the top): packed texels decoded
    /// by the CPU copy of the formulas, then divided by `preExposure` (when pre-exposed).
    Image read(const gpu::Texture2D& texture, float preExposure) const;
    std::string_view name() const { return enumName<HdrStorage>(kHdrStorageNames, storage); }
    bool operator==(const HdrTarget&) const = default;
};

/// The binding of HdrTargetBlock in hdr_target.glsl.
inline constexpr int kHdrTargetBlockBinding = 7;

/// What a pass of a frame graph that reads `hdr` declares and binds: the texture and, when the
/// target needs it, `hdr.block`. The pass compiles its shaders with the target's defines().
class HdrTargetInput {
  public:
    void declare(PassBuilder& builder, const HdrTarget& target);
    /// Binds the block (if any) to kHdrTargetBlockBinding and returns the `hdr` texture.
    const gpu::Texture2D& bind(const PassContext& context) const;

  private:
    ResourceId m_hdr, m_block;
};

} // namespace chiaro::render
