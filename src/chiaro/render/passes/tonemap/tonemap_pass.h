#pragma once
// The tone-mapping pass: HDR float texture → display-encoded RGBA8 texture through a global
// operator. The curve is the user's choice (chiaro::globalCurve); its per-frame exposure is
// resolved on the GPU by glsl::exposureScale — the function the CPU operators call — from a
// given frame luminance or from the GPU's luminance and adaptation buffers. Its parameters
// are one std140 uniform block (ToneMapBlock, shaders/common/tonemap_params.glsl).
#include "chiaro/core/image.h"
#include "chiaro/gpu/program.h"
#include "chiaro/gpu/transfer.h"
#include "chiaro/io/encode.h"
#include "chiaro/render/graph.h"
#include "chiaro/render/hdr_target.h"
#include "chiaro/tonemap/operators.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace chiaro::glsl {
#include "common/dither.glsl"
#include "common/tonemap_params.glsl"
} // namespace chiaro::glsl

namespace chiaro::render {

/// The C++ mirror of the shader's std140 ToneMapBlock: each struct member starts on a
/// 16-byte boundary, as std140 places structs.
struct ToneMapBlock {
    alignas(16) glsl::GlobalCurve curve;
    alignas(16) glsl::FrameLuminance frame;
    alignas(16) glsl::ToneMapOutput output;
};

/// What the pass writes: an SDR display's sRGB codes in RGBA8 (the default), or an HDR
/// display's PQ or HLG signal (BT.2020, display value 1 = peakNits cd/m²,
/// common/hdr_display.glsl, as `tonemap --display`) in RGBA16.
struct DisplaySignal {
    Transfer transfer = Transfer::Srgb; ///< Srgb, Pq or Hlg
    float peakNits = 1000;
    bool hdr() const { return transfer == Transfer::Pq || transfer == Transfer::Hlg; }
    GLenum format() const { return hdr() ? GL_RGBA16 : GL_RGBA8; }
    bool operator==(const DisplaySignal&) const = default;
};

/// In a frame graph ("tonemap") it reads its input (`bloomed` or `hdr`), `luminance` and
/// `adaptation`, and produces `display` (RGBA8 sRGB, or RGBA16 PQ/HLG for an HDR display;
/// the output's size, persistent: read back).
class ToneMapPass final : public RenderPass {
  public:
    Dither dither = Dither::None; ///< before 8-bit quantisation, as the CPU encoder's
    /// Blue shift of night vision before the curve, for the frame's adaptation luminance
    /// × the curve's nitsPerUnit in cd/m² (1 for every curve but Ward 1994's: the renderer's
    /// frames are in cd/m²; common/blue_shift.glsl, as `tonemap --blue-shift`).
    bool blueShift = false;
    /// Compiles its program (needs a current context) for textures stored as `target` says
    /// (plain float by default; the renderer's `hdr` in any HdrTarget).
    explicit ToneMapPass(const HdrTarget& target = {}, DisplaySignal signal = {});
    /// The pass of a frame graph: `curve` exposed for the GPU's measurement and adaptation,
    /// applied to the resource `input` (`hdr`, stored as `target` says, or a float texture).
    ToneMapPass(const glsl::GlobalCurve& curve, Dither dither, std::string input,
                const HdrTarget& target = {}, DisplaySignal signal = {});
    /// Maps `hdr` into `out` (RGBA8, or RGBA16 for an HDR signal; same size) for a frame of
    /// luminance `frame` (e.g. chiaro::frameLuminance of the CPU statistics). `srgb`
    /// applies the sRGB OETF (SDR only: an HDR signal is always encoded).
    void run(const gpu::Texture2D& hdr, const gpu::Texture2D& out, const glsl::GlobalCurve& curve,
             const glsl::FrameLuminance& frame, bool srgb = true);
    /// The same with the frame luminance of the GPU: the adaptation buffer's adapted
    /// luminance and the luminance buffer's percentiles and maximum. Nothing is read back.
    void runAuto(const gpu::Texture2D& hdr, const gpu::Texture2D& out,
                 const glsl::GlobalCurve& curve, const gpu::Buffer& luminanceResult,
                 const gpu::Buffer& adaptation, bool srgb = true);
    /// The program (tests check the block's layout against ToneMapBlock).
    const gpu::Program& program() const { return m_program; }

    std::string name() const override { return "tonemap"; }
    void declare(PassBuilder& builder) override;
    void execute(const PassContext& context) override;

  private:
    void dispatch(const gpu::Texture2D& hdr, const gpu::Texture2D& out, const ToneMapBlock& block);
    glsl::ToneMapOutput output(bool srgb, int frameSource) const;
    gpu::Program m_program;
    gpu::Buffer m_block; // the uniform buffer, uploaded per dispatch
    gpu::Texture2D m_blueNoise;
    glsl::GlobalCurve m_curve{};
    std::string m_inputName;
    HdrTarget m_target;
    DisplaySignal m_signal;
    HdrTargetInput m_hdr; // when the input is `hdr`
    ResourceId m_input, m_luminance, m_adaptation, m_out;
};

} // namespace chiaro::render
