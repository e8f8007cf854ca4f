// The screen-space AO estimators' parameters (common/ssao.glsl), shared by the GPU estimate
// pass — one std140 uniform block,
//     SsaoBlock { SsaoSettings uSettings; SsaoCamera uCamera; SsaoFrame uFrameParams; }
// (shaders/passes/ssao/estimate.comp) — and its C++ side, which fills the block
// (chiaro/render/passes/ssao/ssao_pass.h: SsaoEstimateBlock, layout tested against the
// driver's offsets) and replays the estimators on the CPU with the same structs.
#ifndef CHIARO_SSAO_PARAMS_GLSL
#define CHIARO_SSAO_PARAMS_GLSL

// The camera as the estimators need it: the image size in pixels and the view-space
// extent of the NDC square at depth 1 (tan of the half field of view, per axis).
struct SsaoCamera {
    vec2 size;
    vec2 ndcToView;
};

// One struct for the four methods; each reads the fields its comment names.
struct SsaoSettings {
    float radius;       // R: world (= view) units; the reference's max distance
    int samples;        // crytek, hemisphere: points; hbao: directions; gtao: slices
    int steps;          // hbao: steps per direction; gtao: steps per side of a slice
    float bias;         // crytek: epsilon of A(dz), in units of R; hemisphere: depth bias,
                        // units of R; hbao: tangent bias angle (radians)
    float falloff;      // hbao: 1 = attenuation W(r) = 1 - r^2/R^2, 0 = none;
                        // gtao: width of the distance falloff, a fraction of R
    float thickness;    // gtao: horizon relaxation for thin occluders, 0 (off) .. 1
    int normalise;      // crytek: 1 = min(1, 2 A) so that a flat floor gives 1
    int halo;           // crytek, hemisphere: clamp occluder depths with the blurred depth
    int depthMips;      // gtao: fetch far samples from the depth MIP chain
    float maxPixelRadius; // the screen radius is clamped to this many pixels
};

// What changes per frame and per resolution, besides the settings.
struct SsaoFrame {
    float backgroundDepth; // linear depths at or beyond this are sky
    int scale;             // 1 full resolution, 2 half
    int noiseKind;         // kNoise* of common/ssao_noise.glsl
    int frame;             // temporal frame index (0 for a still)
    int iterations;        // > 1: converged still mode
    int writeBent;         // 1: write GTAO's bent normal
};

#endif
