#pragma once
// The tone-mapping pass: HDR float texture → display-encoded RGBA8 texture through a
// global operator resolved on the CPU (chiaro::resolveGlobalCurve) — the same curve the
// CPU operators apply. Plus the transfers the tests and the CLI need.
#include "chiaro/core/image.h"
#include "chiaro/gpu/program.h"
#include "chiaro/gpu/transfer.h"
#include "chiaro/render/graph.h"
#include "chiaro/tonemap/operators.h"

#include <cstdint>
#include <vector>

namespace chiaro::render {

/// In a frame graph ("tonemap") it reads its input (`bloomed` or `hdr`), `luminance` and
/// `adaptation`, and produces `display` (RGBA8 sRGB, the output's size, kept for read-back).
class ToneMapPass final : public RenderPass {
  public:
    enum class Dither { None, Ordered, Noise };
    Dither dither = Dither::None; ///< before 8-bit quantisation (Bayer 8×8 or gradient noise)
    ToneMapPass();                ///< compiles its program: needs a current context
    /// The pass of a frame graph: `curve` with auto exposure from the GPU (and Reinhard's
    /// automatic white with `autoWhite`) applied to the resource `input`.
    ToneMapPass(const GlobalToneCurve& curve, bool autoWhite, Dither dither, std::string input);
    /// Maps `hdr` into `out` (RGBA8, same size). `srgb` applies the sRGB OETF.
    void run(const gpu::Texture2D& hdr, const gpu::Texture2D& out, const GlobalToneCurve& curve,
             bool srgb = true) const;
    /// The same with auto exposure from the GPU: `curve.scale` is multiplied by the
    /// adaptation buffer's exposure, and with `autoWhite` Reinhard's Lwhite is the
    /// luminance buffer's high percentile (scaled). Nothing is read back.
    void runAuto(const gpu::Texture2D& hdr, const gpu::Texture2D& out, const GlobalToneCurve& curve,
                 const gpu::Buffer& luminanceResult, const gpu::Buffer& adaptation, bool autoWhite,
                 bool srgb = true) const;

    std::string name() const override { return "tonemap"; }
    void declare(PassBuilder& builder) override;
    void execute(const PassContext& context) override;

  private:
    GlobalToneCurve m_curve;
    bool m_autoWhite = false;
    std::string m_inputName;
    ResourceId m_input, m_luminance, m_adaptation, m_out;
    void dispatch(const gpu::Texture2D& hdr, const gpu::Texture2D& out,
                  const GlobalToneCurve& curve, bool srgb, bool autoExposure, bool autoWhite) const;
    gpu::Program m_program;
};

} // namespace chiaro::render
