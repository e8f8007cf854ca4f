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
#include "chiaro/render/passes/tonemap/durand_gpu.h"
#include "chiaro/tonemap/operators.h"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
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
///
/// With ReinhardLocalParams it is Reinhard 2002's local operator instead of a global curve
/// (shaders/passes/tonemap/local_*.comp, the CPU operator's algorithm step for step): the
/// scaled luminance (the exposure of `curve`, a Reinhard curve, resolved as for the global
/// operator), its half-resolution copy, scales + 1 separable Gaussian blurs (sigma < 2 px at
/// full resolution, the wider ones at half resolution with sigma_h^2 = (sigma^2 - 1) / 4 and
/// read back bilinearly), the scale selection of eq. 7 and eq. 9, then the display encoding.
/// At most 12 scales (13 blurs in texture units 3..15).
///
/// With DurandParams it is Durand & Dorsey 2002's bilateral operator on a bilateral grid
/// instead (durand_gpu.h): the curve gives only its exposure (2^EV) and saturation; the
/// operator anchors itself at the frame's B_99, moved (with the frame from the GPU's
/// buffers) by the adaptation's ln(adapted / measured).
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
    /// The local operator (see above); `curve` is the Reinhard curve whose exposure it takes.
    ToneMapPass(const ReinhardLocalParams& local, const glsl::GlobalCurve& curve, Dither dither,
                std::string input, const HdrTarget& target = {}, DisplaySignal signal = {});
    /// Durand 2002 (see above); `curve` gives the exposure and saturation (a linear curve).
    ToneMapPass(const DurandParams& durand, const glsl::GlobalCurve& curve, Dither dither,
                std::string input, const HdrTarget& target = {}, DisplaySignal signal = {});
    /// Makes a standalone pass (run/runAuto) the local operator; ParameterError past 12 scales.
    void setLocal(const ReinhardLocalParams& local);
    /// Makes a standalone pass Durand 2002's operator.
    void setDurand(const DurandParams& durand);
    /// The Durand operator's state after the last frame (a read-back), if it is one.
    std::optional<DurandGpu::Report> durandReport() const;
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
    void dispatchLocal(const gpu::Texture2D& hdr, const gpu::Texture2D& out);
    /// The local operator's programs, buffers and textures (made on first use, per size).
    struct Local {
        ReinhardLocalParams params;
        gpu::Program luminance, half, blur, select;
        gpu::Buffer blurBlock, localBlock;
        std::vector<gpu::Buffer> taps; ///< per blur, for the size last used
        std::vector<int> radius;
        std::vector<gpu::Texture2D> blurs;
        gpu::Texture2D L, halfL, tmpFull, tmpHalf;
        int width = 0, height = 0, halfMask = 0;
    };
    std::unique_ptr<Local> m_local;
    std::unique_ptr<DurandGpu> m_durand;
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
