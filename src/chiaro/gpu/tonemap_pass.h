#pragma once
// The tone-mapping pass: HDR float texture → display-encoded RGBA8 texture through a
// global operator resolved on the CPU (chiaro::resolveGlobalCurve) — the same curve the
// CPU operators apply. Plus the transfers the tests and the CLI need.
#include "chiaro/core/image.h"
#include "chiaro/gpu/program.h"
#include "chiaro/tonemap/operators.h"

#include <cstdint>
#include <vector>

namespace chiaro::gpu {

/// Uploads an RGB(A) image to an RGBA32F texture; texture row 0 is image row 0 (the top).
Texture2D uploadImage(const Image& image);
/// Reads an RGBA8 texture back as packed RGBA bytes, row 0 first.
std::vector<std::uint8_t> readRgba8(const Texture2D& texture);

class ToneMapPass {
  public:
    ToneMapPass(); ///< compiles its program: needs a current context
    /// Maps `hdr` into `out` (RGBA8, same size). `srgb` applies the sRGB OETF.
    void run(const Texture2D& hdr, const Texture2D& out, const GlobalToneCurve& curve,
             bool srgb = true) const;

  private:
    Program m_program;
};

} // namespace chiaro::gpu
