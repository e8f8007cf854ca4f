#pragma once
// The resource inspector: draws any texture of the frame graph (G-buffer channels, depth,
// AO, bent normals, HDR luminance in false colour, bloom, the display) as an RGBA8 picture,
// and reads the value under the cursor in the resource's own units.
#include "chiaro/gpu/gl.h"
#include "chiaro/gpu/program.h"
#include "chiaro/render/hdr_target.h"

#include <glm/vec4.hpp>
#include <optional>
#include <string>

namespace chiaro::viewer {

enum class InspectMode { Raw = 0, Grey = 1, FalseColour = 2, Normal = 3, Colour = 4, Heat = 5 };
inline constexpr const char* kInspectModeNames[] = {"raw",    "grey",   "false colour",
                                                    "normal", "colour", "heat"};

struct InspectView {
    InspectMode mode = InspectMode::Raw;
    int channel = 0;
    float lo = 0.0f, hi = 1.0f; ///< grey: the range; false colour: log10 decades; colour: lo = gain
    std::string unit;           ///< what the probe's value is in
};

/// A view that suits the resource: its name and format decide the mode, the range and the unit.
InspectView defaultInspectView(const std::string& name, GLenum format);

class Inspector {
  public:
    Inspector(); ///< compiles its program; needs a current context
    /// Draws `source` into the inspector's RGBA8 target of the source's size; returns it.
    const gpu::Texture2D& draw(const gpu::Texture2D& source, const InspectView& view);
    /// The renderer's `hdr` stored as `target` says (packed or pre-exposed), decoded to cd/m²
    /// as every pass reads it, with `block` its HdrTargetBlock (`hdr.block`).
    const gpu::Texture2D& draw(const gpu::Texture2D& source, const InspectView& view,
                               const render::HdrTarget& target, const gpu::Buffer& block);
    /// The texel (x, y) of `source` (GL's rows, 0 at the bottom): RGBA, or depth in .x.
    static glm::vec4 probe(const gpu::Texture2D& source, int x, int y);
    /// The same of the renderer's `hdr` stored as `target` says, in cd/m².
    static glm::vec4 probe(const gpu::Texture2D& source, int x, int y,
                           const render::HdrTarget& target, float preExposure);

  private:
    const gpu::Texture2D& run(const gpu::Program& program, const gpu::Texture2D& source,
                              const InspectView& view);
    gpu::Program m_program;
    std::optional<render::HdrTarget> m_hdrTarget; // what m_hdrProgram decodes
    gpu::Program m_hdrProgram;
    gpu::Sampler m_sampler;
    gpu::Texture2D m_target;
};

/// "1.23e+03 cd/m² (Y 1.1e+03)" and the like: a probe's value in words.
std::string describeProbe(const std::string& resource, GLenum format, glm::vec4 value,
                          const InspectView& view);

} // namespace chiaro::viewer
