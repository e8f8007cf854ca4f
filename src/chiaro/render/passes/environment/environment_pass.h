#pragma once
// Image-based lighting's inputs on the GPU, made from an equirect environment (RGB cd/m²):
//   - the radiance as a cube map (a 2×2-sampled resample of the equirect) with its MIP chain;
//   - the GGX-prefiltered cube: level k holds roughness k / (levels - 1) (ibl.glsl);
//   - the split-sum DFG table (RG32F, n.v × roughness), computed once on the CPU;
//   - the nine SH coefficients of the irradiance (projected on the CPU, exact solid angles).
// The CPU references are chiaro/env's; a test holds the GPU chain against prefilterGgx.
// In a frame graph the pass publishes `env.dfg` (the lighting pass reads it, which orders
// the two) and prefilters on the first frame after construction or update(): a static
// environment costs nothing per frame.
#include "chiaro/env/sh9.h"
#include "chiaro/gpu/program.h"
#include "chiaro/render/graph.h"

#include <array>
#include <glm/vec4.hpp>

namespace chiaro::render {

class EnvironmentPass final : public RenderPass {
  public:
    struct Params {
        int size = 256;    ///< the cubes' face size (a power of two, 8..2048)
        int levels = 7;    ///< prefiltered levels (256 → 4 texels at roughness 1)
        int samples = 128; ///< GGX samples per prefiltered texel
        void validate() const;
        bool operator==(const Params&) const = default;
    };
    /// `equirect`: RGB cd/m², 2:1 (chiaro::env::sanitizeEnvironment's checks), reduced to
    /// 4 face widths before upload.
    EnvironmentPass(const Image& equirect, const Params& params);
    /// A new environment (the sky after the sun moved): SH9 now, the cubes on the next frame.
    void update(const Image& equirect);
    /// Prefilters now if the environment changed (execute() calls it; tests may too).
    void prefilter();

    std::string name() const override { return "environment"; }
    void declare(PassBuilder& builder) override;
    void execute(const PassContext& context) override;

    const gpu::TextureCube& radiance() const { return m_radiance; }
    const gpu::TextureCube& specular() const { return m_specular; }
    const gpu::Texture2D& dfg() const { return m_dfg; }
    const env::Sh9& sh9() const { return m_sh9; }
    int levels() const { return m_params.levels; }

  private:
    Params m_params;
    gpu::Program m_toCube, m_prefilter;
    gpu::Texture2D m_equirect, m_dfg;
    gpu::TextureCube m_radiance, m_specular;
    env::Sh9 m_sh9;
    bool m_dirty = true;
};

} // namespace chiaro::render
