#pragma once
// The glare of the DirectX HDRLighting sample, energy-stated, in cd/m²: a bright pass
// relative to the adapted luminance, star streaks (Kawase: 8 taps × 3 passes per streak,
// steps ×8 per pass, chromatic aberration along the streak) and lens ghosts, composited as
//     out = in + fs · (star − bright) + fg · (ghosts − bright),
// which moves the fractions fs and fg of the bright energy and adds none (bloom is the
// bloom pass's, before this one). The presets of the sample are glare_presets.h.
#include "chiaro/core/glsl.h"
#include "chiaro/gpu/program.h"
#include "chiaro/render/graph.h"
#include "chiaro/render/hdr_target.h"

#include <array>
#include <string>
#include <vector>

namespace chiaro::glsl {
#include "common/glare_params.glsl"
} // namespace chiaro::glsl

namespace chiaro::render {

/// The C++ mirror of the glare shaders' std140 GlareBlock.
struct GlareBlock {
    alignas(16) glsl::GlareParams params;
};

/// One streak of a star: its direction and how fast it fades.
struct StarLine {
    float inclinationDegrees = 0; ///< counter-clockwise on screen from +x
    float attenuation = 0.9f;     ///< per tap of the first pass, a in a^(k·8^pass)
    float sampleLength = 1.0f;    ///< texels (quarter resolution) between taps of pass 0
    int passes = 3;
    bool operator==(const StarLine&) const = default;
};

/// A star shape of the sample's library: cross, cross filter, snow cross, vertical, sunny
/// cross (named by StarShape).
enum class StarShape { None, Cross, CrossFilter, SnowCross, Vertical, SunnyCross };
/// Its streaks, turned by `rotationDegrees` more.
std::vector<StarLine> starLines(StarShape shape, float rotationDegrees = 0);

class GlarePass final : public RenderPass {
  public:
    struct Params {
        float threshold = 5.0f; ///< bright pass T (HDRLighting's), key-scaled units
        float offset = 10.0f;   ///< bright pass O
        float key = 0.18f;      ///< middle grey: x = key · L / La
        /// La in cd/m² for the bright pass; 0: the GPU's adapted luminance.
        float adapted = 0.0f;
        float starFraction = 0.03f;       ///< 0..1
        float ghostFraction = 0.0f;       ///< 0..1, starFraction + ghostFraction <= 1
        std::vector<StarLine> star;       ///< empty: no star
        float chromaticAberration = 0.5f; ///< 0: white streaks; the sample's 0.5 or 1.5
        /// Throws ParameterError for fractions outside 0..1 (or summing above 1), a
        /// negative threshold or offset, more than 8 streaks, a streak's attenuation outside
        /// (0, 1) or passes outside 1..3.
        void validate() const;
        bool operator==(const Params&) const = default;
    };
    /// For frames of width × height; reads `input` (bloomed or hdr), `hdr` and `adaptation`
    /// and produces `glared` (RGBA16F). Publishes glare.bright, glare.star, glare.ghosts.
    GlarePass(int width, int height, const Params& params, std::string input,
              const HdrTarget& target = {});
    /// Runs on textures (tests): `adaptation` may be null when params.adapted > 0.
    void run(const gpu::Texture2D& input, const gpu::Texture2D& hdr, const gpu::Texture2D& out,
             const gpu::Buffer* adaptation) const;
    void setParams(const Params& params);
    const Params& params() const { return m_params; }
    const gpu::Texture2D& star() const { return m_star; }
    const gpu::Texture2D& bright() const { return m_bright; }
    const gpu::Texture2D& ghosts() const { return m_ghost; }
    const gpu::Program& compositeProgram() const { return m_composite; }

    std::string name() const override { return "glare"; }
    void declare(PassBuilder& builder) override;
    void execute(const PassContext& context) override;

  private:
    Params m_params;
    std::string m_inputName;
    HdrTarget m_target;
    HdrTargetInput m_hdr;
    ResourceId m_input, m_adaptation, m_out;
    gpu::Texture2D m_bright, m_lineA, m_lineB, m_star, m_ghost;
    gpu::Program m_brightProgram, m_starProgram, m_ghostProgram, m_composite;
    mutable gpu::Buffer m_block;
};

} // namespace chiaro::render
