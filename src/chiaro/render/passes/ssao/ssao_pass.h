#pragma once
// Screen-space ambient occlusion on the GPU: the lecture's family from Crytek's SSAO to
// GTAO, as one pass over the G-buffer with switchable shared machinery.
//
//   prepare    G-buffer view depth     → linear depth + MIP chain (+ blurred depth: halo fix)
//   estimate   depth, normal, noise    → raw AO (full or half resolution), GTAO bent normal
//   upsample   half-res AO, depth      → full-resolution AO (depth-aware)       [half-res]
//   temporal   AO, depth, history      → accumulated AO (reprojected)          [sequences]
//   blur       AO, depth               → AO, depth-aware bilateral, x then y    [default on]
//
// The estimators live in shaders/common/ssao.glsl, shared with the CPU execution in
// ssao_cpu.h. Accessibility as everywhere in chiaro: 1 open, 0 occluded, for occluders
// within `radius` (the ray-traced reference's max distance). The guard band is the
// caller's: render the G-buffer for guardBandCamera() and crop (see Renderer).
#include "chiaro/core/enum_names.h"
#include "chiaro/core/glsl.h"
#include "chiaro/gpu/program.h"
#include "chiaro/render/graph.h"
#include "chiaro/render/passes/gbuffer/gbuffer_pass.h"
#include "chiaro/scene/camera.h"

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace chiaro::glsl {
#include "common/ssao_params.glsl"
} // namespace chiaro::glsl

namespace chiaro::render {

enum class SsaoMethod { Crytek, Hemisphere, Hbao, Gtao };
/// Quality presets, mapped to sample counts per method by SsaoParams::applyQuality.
enum class SsaoQuality { Low, Medium, High, Ultra };
enum class SsaoNoise { Tile4x4, InterleavedGradient, BlueNoise };

inline constexpr EnumName<SsaoMethod> kSsaoMethodNames[] = {{SsaoMethod::Crytek, "crytek"},
                                                            {SsaoMethod::Hemisphere, "hemisphere"},
                                                            {SsaoMethod::Hbao, "hbao"},
                                                            {SsaoMethod::Gtao, "gtao"}};
inline constexpr EnumName<SsaoQuality> kSsaoQualityNames[] = {{SsaoQuality::Low, "low"},
                                                              {SsaoQuality::Medium, "medium"},
                                                              {SsaoQuality::High, "high"},
                                                              {SsaoQuality::Ultra, "ultra"}};
inline constexpr EnumName<SsaoNoise> kSsaoNoiseNames[] = {{SsaoNoise::Tile4x4, "tile4x4"},
                                                          {SsaoNoise::InterleavedGradient, "ign"},
                                                          {SsaoNoise::BlueNoise, "blue-noise"}};

const char* ssaoMethodName(SsaoMethod m); ///< "crytek", "hemisphere", "hbao", "gtao"
/// ParameterError("AO method" / "AO quality" / "AO noise") for a name not in the table.
SsaoMethod parseSsaoMethod(std::string_view name);
SsaoQuality parseSsaoQuality(std::string_view name);
SsaoNoise parseSsaoNoise(std::string_view name);

/// Crytek SSAO: depth only, points in a sphere, A(dz) = 1/(1 + dz²) for dz > ε.
/// Presets (points): low 8, medium 16, high 32, ultra 64.
struct CrytekParams {
    int samples = 32;
    float epsilon = 0.02f; ///< ε of A(dz), with dz in units of the radius
    bool normalise = true; ///< min(1, 2A): flat = 1 (raw Crytek gives ≈ 0.5 on a flat floor)
    bool operator==(const CrytekParams&) const = default;
};
/// Normal-oriented hemisphere SSAO (the ND-buffer version).
/// Presets (points): low 8, medium 16, high 32, ultra 64.
struct HemisphereParams {
    int samples = 32;
    float bias = 0.02f; ///< depth bias, a fraction of the radius
    bool operator==(const HemisphereParams&) const = default;
};
/// HBAO (Bavoil & Sainz 2008). Presets (directions × steps): low 4×3, medium 6×4,
/// high 8×6, ultra 16×8.
struct HbaoParams {
    int directions = 8, steps = 6;
    float tangentBiasDegrees = 10.0f;
    bool attenuation = true; ///< W(r) = 1 − r²/R²
    bool operator==(const HbaoParams&) const = default;
};
/// GTAO (Jimenez et al. 2016). Presets (slices × steps per side): low 1×4, medium 2×4,
/// high 2×6, ultra 4×10. Not XeGTAO's (1×2 … 9×3): with the blur averaging the slices'
/// noise, the bias of too few steps dominates (the horizon is a maximum, which few samples
/// underestimate). On the built-in scene (`chiaro ao eval`, R = 0.5) 2×6 has RMSE 0.049 at
/// the cost of 3×3, whose RMSE is 0.065; see docs/ao.md.
struct GtaoParams {
    int slices = 2, steps = 6;
    float falloff = 0.1f;     ///< width of the distance falloff, a fraction of the radius
    float thickness = 0.0f;   ///< thin-occluder heuristic: horizon relaxation 0 (off) .. 1
    bool depthMips = true;    ///< far samples from the depth MIP chain
    bool multiBounce = false; ///< the lighting pass applies GTAO's multi-bounce fit
    bool operator==(const GtaoParams&) const = default;
};

struct SsaoParams {
    SsaoMethod method = SsaoMethod::Gtao;
    float radius = 0.5f; ///< world units; occluders farther away do not count
    CrytekParams crytek;
    HemisphereParams hemisphere;
    HbaoParams hbao;
    GtaoParams gtao;
    SsaoNoise noise = SsaoNoise::Tile4x4;
    bool blur = true;
    int blurRadius = 4;           ///< taps each side, per direction
    float blurDepthSigma = 0.05f; ///< relative depth difference at which the blur stops
    bool haloFix = false;         ///< Crytek and hemisphere: clip depths with a blurred copy
    bool halfResolution = false;
    bool temporal = false;   ///< accumulate across frames (sequences)
    int temporalFrames = 16; ///< history length cap
    int iterations = 1;      ///< > 1: converged still mode, the mean of that many patterns
    /// GTAO: denoise the bent normals with the AO's blur too (its cost is that of the AO's
    /// blur; the renderer turns it on when its ambient uses the bent normal).
    bool blurBentNormals = false;
    float maxPixelRadius = 256.0f;
    bool operator==(const SsaoParams&) const = default;

    /// Sets the sample counts of every method to the preset's.
    void applyQuality(SsaoQuality q);
    /// Throws UsageError: radius not positive/finite, negative parameters.
    void validate() const;
    /// Clamps sample counts to their documented ranges (samples 1..256, directions and
    /// slices 1..64, steps 1..64, iterations 1..256, blur radius 0..16), returning one
    /// warning per clamped value.
    std::vector<std::string> clampCounts();
};

/// The camera for a G-buffer with `pixels` extra on every side: the same pixel size and
/// centre, a wider field of view (the lecture's "enlarge the field of view").
Camera guardBandCamera(const Camera& camera, int pixels);

/// The depth-aware bilateral blur (shaders/passes/ssao/bilateral_blur.comp), separable: `in` →
/// `tmp` along x, `tmp` → `out` along y. All R16F-writable (RGBA16F with `rgba`) and of
/// one size; `linearDepth` is linear view depth (red) at MIP level `depthLevel`.
class BilateralBlurPass {
  public:
    explicit BilateralBlurPass(bool rgba = false);
    void run(const gpu::Texture2D& in, const gpu::Texture2D& linearDepth, const gpu::Texture2D& tmp,
             const gpu::Texture2D& out, int radius, float depthSigma, int depthLevel = 0) const;

  private:
    bool m_rgba;
    gpu::Program m_program;
};

/// In a frame graph ("ao") it reads gbuffer.viewDepth and gbuffer.normal and publishes its
/// own chain's result as `ao` and GTAO's bent normals as `ao.bentNormals` (the chain's
/// textures depend on the parameters and carry the temporal history, so the pass owns them).
class ScreenSpaceAoPass final : public RenderPass {
  public:
    /// For G-buffers of width × height. Compiles the programs of `params.method`.
    ScreenSpaceAoPass(int width, int height, const SsaoParams& params);
    /// One frame. `cut`: restart the temporal history. Passes are timed into `timers`
    /// when given, as "ao.prepare", "ao.estimate", "ao.upsample", "ao.temporal", "ao.blur".
    void run(const GBufferView& gbuffer, const glm::mat4& view, const glm::mat4& projection,
             bool cut, gpu::GpuTimers* timers = nullptr);

    std::string name() const override { return "ao"; }
    void declare(PassBuilder& builder) override;
    void execute(const PassContext& context) override;
    /// The result (R16F, the G-buffer's size and rows).
    const gpu::Texture2D& ao() const { return *m_result; }
    /// GTAO's bent normals (RGBA16F, view space, not unit length once blurred, at the
    /// estimate's resolution), denoised when `blurBentNormals`.
    const gpu::Texture2D& bentNormals() const { return m_blurRgba ? m_bentBlurred : m_bent; }
    /// The raw estimate before upsampling, temporal accumulation and blur.
    const gpu::Texture2D& rawAo() const { return m_raw; }
    const gpu::Texture2D& linearDepth() const { return m_depth; }
    const gpu::Texture2D& blurredDepth() const { return m_blurredDepth; }
    const SsaoParams& params() const { return m_params; }
    /// New radius, falloff and thickness (what needs no new targets or programs) for the
    /// next frames; throws Error when `params` differs from the pass's in anything else.
    void setParams(const SsaoParams& params);
    /// The estimate's program (tests check its block's layout against SsaoEstimateBlock).
    const gpu::Program& estimateProgram() const { return m_estimate; }
    static constexpr int kDepthLevels = 5;

  private:
    int m_width, m_height;
    SsaoParams m_params;
    gpu::Program m_linear, m_mip, m_depthBlur, m_estimate, m_upsample, m_temporal;
    gpu::Buffer m_estimateBlock; // SsaoEstimateBlock, uploaded per frame
    BilateralBlurPass m_blur;
    std::optional<BilateralBlurPass> m_blurRgba; // the bent normals' blur, when it runs
    gpu::Texture2D m_depth, m_blurredDepth, m_tmpDepth, m_blueNoise;
    gpu::Texture2D m_raw, m_bent, m_full, m_temporalOut, m_blurTmp, m_blurOut;
    gpu::Texture2D m_bentTmp, m_bentBlurred; // when blurBentNormals
    std::array<gpu::Texture2D, 2> m_history, m_historyDepth;
    int m_historyIndex = 0, m_frame = 0;
    bool m_haveHistory = false;
    glm::mat4 m_previousView{1.0f};
    const gpu::Texture2D* m_result = nullptr; // the last stage's output (fixed by the params)
    std::array<ResourceId, kGBufferTargets> m_gbuffer; // the normal and the view depth
};

/// The estimators' settings (common/ssao_params.glsl) for `p`'s method: what the GPU pass
/// uploads and the CPU replay (ssao_cpu.h) passes to the same estimators.
glsl::SsaoSettings shaderSettings(const SsaoParams& p);

/// The C++ mirror of estimate.comp's std140 SsaoBlock: each struct member starts on a
/// 16-byte boundary, as std140 places structs.
struct SsaoEstimateBlock {
    alignas(16) glsl::SsaoSettings settings;
    alignas(16) glsl::SsaoCamera camera;
    alignas(16) glsl::SsaoFrame frame;
};

/// The estimate's block for `p` over a G-buffer of width × height drawn with `projection`
/// (the sky's depth, the camera's NDC-to-view scale); `frame`: the temporal frame index. The
/// GPU pass uploads it; the CPU replay passes its structs to the same estimators.
SsaoEstimateBlock estimateBlock(const SsaoParams& p, int width, int height,
                                const glm::mat4& projection, int frame);

} // namespace chiaro::render
